"""``method="auto"``: the first certified morph from a fixed list of tries.

The thesis leaves the choice of growing method to the user (8.2.6). Auto
makes it so that the result is *certified* (:func:`growmorph.validity`: the
outline is simple for every t, and every sampled frame is valid for GEOS)
wherever one of the tries is. The tries, in order, for the parts left to
auto (parts named in ``part_methods`` keep their method in every try):

1. geodesic growth with the schedule asked for, if one is;
2. geodesic growth, sequential schedule (the default: vanishing parts and
   growing parts that overlap in space then no longer overlap in time);
3. geodesic growth on twice as dense a C1, sequential (shorter chords on the
   front);
4. the thesis's methods and geodesic chosen per part (fewest crossing frames
   of the part alone, then least travel, then one greedy pass over the whole
   morph), sequential, then with the schedule asked for.

The first certified try wins; when none is, the one whose first invalid time
is latest. The result is deterministic for the same input.
"""

import numpy as np

from ..geometry import crossing_frames
from ..morphs import PathMorph
from .decomposition import Decomposition
from .growing import grow
from .merger import merge

__all__ = ["AUTO_CANDIDATES", "choose"]

#: Methods the per-part choice of the last try picks from.
AUTO_CANDIDATES = ("perimeter", "half-line", "projection", "projection-2", "geodesic")
#: Frames the per-part choice looks at to count crossings.
AUTO_FRAMES = 21


def _score(dec: Decomposition, growth: dict, timing, schedule, interpolation):
    """(frames with proper crossings, total travel) of the morph made of ``growth``."""
    paths = merge(dec, growth, timing, schedule)
    frames = paths.evaluate(np.linspace(0, 1, AUTO_FRAMES), interpolation)
    return int((crossing_frames(frames) > 0).sum()), float(paths.travel().sum())


def _per_part(dec: Decomposition, auto_ids, growth: dict, chosen: dict, options, timing,
              schedule, interpolation):
    """Choose a method for each part in ``auto_ids`` by crossing frames, in place.

    First each part alone with the core (its own crossings, then its travel);
    then, if the whole morph still has crossings (parts sweeping through one
    another), one greedy pass over the parts, largest first, keeping any
    change that lowers the whole morph's score.
    """
    for pid in auto_ids:
        best = min(AUTO_CANDIDATES, key=lambda name: _score(
            dec, {pid: options[pid][name]}, timing, schedule, interpolation))
        growth[pid], chosen[pid] = options[pid][best], best
    if len(dec.parts) < 2 or not auto_ids:
        return
    score = _score(dec, growth, timing, schedule, interpolation)
    for pid in sorted(auto_ids, key=lambda i: -dec.parts[i].area):
        if score[0] == 0:
            break
        for name in AUTO_CANDIDATES:
            if name == chosen[pid]:
                continue
            trial = {**growth, pid: options[pid][name]}
            s = _score(dec, trial, timing, schedule, interpolation)
            if s < score:
                score, growth[pid], chosen[pid] = s, options[pid][name], name


def choose(dec: Decomposition, auto_ids, growth: dict, chosen: dict, *, source, target,
           timing, schedule, interpolation):
    """Run the tries of the module notes; returns (paths, chosen, schedule, validity).

    ``growth``/``chosen`` hold the parts whose method is fixed; they are not
    changed.
    """
    from ..certificate import validity

    def attempt(part_growth, names, sched):
        g = {**growth, **part_growth}
        paths = merge(dec, g, timing, sched)
        v = validity(PathMorph(source, target, paths, "auto", interpolation))
        return paths, {**chosen, **names}, sched, v

    def geodesic_growth(density):
        from .geodesic import geodesic_parts

        parts = [dec.parts[pid] for pid in auto_ids]
        batch = geodesic_parts([(p.c1, p.c0, p.contact == "cut") for p in parts], density)
        return dict(zip(auto_ids, batch))

    schedules = ["sequential"] if schedule in (None, "sequential") else [schedule, "sequential"]
    tried = []
    geo = geodesic_growth(1.0)
    names = {pid: "geodesic" for pid in auto_ids}
    for sched in schedules:
        tried.append(attempt(geo, names, sched))
        if tried[-1][3].certified:
            return tried[-1]
    tried.append(attempt(geodesic_growth(2.0), names, "sequential"))
    if tried[-1][3].certified:
        return tried[-1]
    options = {pid: {name: geo[pid] if name == "geodesic" else
                     grow(name, dec.parts[pid].c1, dec.parts[pid].c0,
                          dec.parts[pid].contact == "cut")
                     for name in AUTO_CANDIDATES} for pid in auto_ids}
    for sched in schedules[::-1]:
        g, c = {}, {}
        _per_part(dec, auto_ids, g, c, options, timing, sched, interpolation)
        tried.append(attempt(g, c, sched))
        if tried[-1][3].certified:
            return tried[-1]
    # none certified: the one that stays valid longest (the first on ties)
    return max(tried, key=lambda r: r[3].first_invalid_t)
