"""The decomposition's parts and their chains as one compiled pass (see :mod:`.decomposition`).

:func:`chain_parts` does, on the arrangement's half-edge arrays, what the
decomposition's Python steps do with sets and dictionaries:

1. the parts: edge-connected components of the source's faces other than
   the core (vanishing parts), then of the target's (growing parts), each
   grown from its lowest face;
2. each core edge labelled with the part on its other side (a face in a
   vanishing and a growing part counts for the vanishing one), and the
   runs of equal labels along the core; a part's contact chain C0 is its
   longest run (the first of the longest);
3. each part's free chain C1: its outline from ``v_I0`` to ``v_I1``, walked
   along the part's boundary half-edges (those whose twin is not in the
   part; a part of one face: all of its half-edges).

It handles the common case only and says so when a decomposition is not
one: then ``status`` is not :data:`CHAIN_PARTS` and the caller runs the
Python steps, which know the rest (one shape around the other, a part
touching the core in a point, a vertex where a part's outline touches
itself, a half-edge in two faces, an outline that does not contain its
contact chain, which they report). In the common case the chains are those
of the Python steps: without a vertex where the outline touches itself,
every boundary vertex has one successor, and the chain is the walk from
``v_I0`` to ``v_I1``.

Functions are written plain and compiled at import by
:func:`growmorph._jit.kernel` (``NUMBA_DISABLE_JIT=1`` runs them as Python).
"""

import numpy as np

from .._jit import kernel

__all__ = ["CHAIN_PARTS", "chain_parts_compiled"]

#: ``status`` of a decomposition made of parts that all meet the core along a chain.
CHAIN_PARTS = 0
#: ``status`` when the Python steps must decide (see the module notes).
OTHER_CASE = 1


def _components(twin_face, face_half, member, core_face, comp_of, faces_out, comp_start,
                n_comps, n_filled):
    """Edge-connected components of the faces with ``member`` (the core left out).

    Writes each face's component into ``comp_of`` (-1: none), the faces of
    component ``c`` into ``faces_out[comp_start[c]:comp_start[c + 1]]``
    (the seed first, then in the order reached), numbering components from
    ``n_comps``; returns the new component and face counts.
    """
    n_faces = member.shape[0]
    for seed in range(n_faces):
        if not member[seed] or seed == core_face or comp_of[seed] >= 0:
            continue
        comp_of[seed] = n_comps
        faces_out[n_filled] = seed
        read = n_filled
        n_filled += 1
        while read < n_filled:
            f = faces_out[read]
            read += 1
            for h in range(face_half[f], face_half[f + 1]):
                g = twin_face[h]
                if g >= 0 and g != core_face and member[g] and comp_of[g] < 0:
                    comp_of[g] = n_comps
                    faces_out[n_filled] = g
                    n_filled += 1
        n_comps += 1
        comp_start[n_comps] = n_filled
    return n_comps, n_filled


_components_compiled = kernel(_components)


def chain_parts(ids, ring_start, face_start, head, twin_face, in_a, in_b, core_face, core_low,
                n_points):
    """Parts, contact chains and free chains when every part meets the core along a chain.

    Parameters
    ----------
    ids, ring_start, face_start, head, twin_face
        The arrangement's arrays (:class:`growmorph.arrangement.Arrangement`).
    in_a, in_b : (F,) bool
    core_face : int
        Its outer cycle has no holes.
    core_low : int
        Position in the core's cycle of the core ring's first vertex.
    n_points : int
        Vertex ids are below it.

    Returns
    -------
    status : int
        :data:`CHAIN_PARTS`, else the other outputs are empty.
    kinds : (P,) int64
        0 vanishing, 1 growing, per part (vanishing ones first).
    starts, edges : (P,) int64
        The part's contact chain: core edges ``starts .. starts + edges - 1``.
    c1_start, c1_ids : (P + 1,) and (L,) int64
        Part ``p``'s free chain is ``c1_ids[c1_start[p]:c1_start[p + 1]]``.
    part_face_start, part_faces : (P + 1,) and (G,) int64
        The faces of each part.
    """
    n_faces = in_a.shape[0]
    empty = np.zeros(0, np.int64)
    face_half = np.empty(n_faces + 1, np.int64)
    for f in range(n_faces + 1):
        face_half[f] = ring_start[face_start[f]]
    # 1. the parts: vanishing first
    comp_a = np.full(n_faces, -1, np.int64)
    comp_b = np.full(n_faces, -1, np.int64)
    part_faces = np.empty(2 * n_faces, np.int64)
    part_face_start = np.zeros(2 * n_faces + 1, np.int64)
    n_a, filled = _components_compiled(twin_face, face_half, in_a, core_face, comp_a,
                                       part_faces, part_face_start, 0, 0)
    n_parts, filled = _components_compiled(twin_face, face_half, in_b, core_face, comp_b,
                                           part_faces, part_face_start, n_a, filled)
    for f in range(n_faces):
        if comp_b[f] >= 0:
            comp_b[f] -= n_a  # numbered within its kind
    # 2. core edge labels and each part's longest run
    shell_lo = ring_start[face_start[core_face]]
    n = ring_start[face_start[core_face] + 1] - shell_lo
    cyc = np.empty(n, np.int64)
    labels = np.empty(n, np.int64)
    for i in range(n):
        h = shell_lo + (core_low + i) % n
        cyc[i] = ids[h]
        g = twin_face[h]
        labels[i] = -1
        if g >= 0:
            if comp_a[g] >= 0:
                labels[i] = comp_a[g]
            elif comp_b[g] >= 0:
                labels[i] = n_a + comp_b[g]
    starts = np.full(n_parts, -1, np.int64)
    edges = np.zeros(n_parts, np.int64)
    first_change = -1
    for i in range(n):
        if labels[i] != labels[i - 1]:
            first_change = i
            break
    if first_change < 0:  # one label all around: one shape inside the other, or no parts
        if n_parts > 0:
            return (OTHER_CASE, empty, empty, empty, empty, empty, empty, empty)
    else:
        s = first_change
        while True:
            e = s + 1  # the next change after s, cyclically
            while labels[e % n] == labels[(e - 1) % n]:
                e += 1
            e = e % n
            lab = labels[s]
            length = (e - s) % n
            if length == 0:
                length = n
            if lab >= 0 and length > edges[lab]:
                starts[lab] = s
                edges[lab] = length
            if e == first_change:
                break
            s = e
    for p in range(n_parts):
        if starts[p] < 0:  # touches the core in a point, or not at all
            return (OTHER_CASE, empty, empty, empty, empty, empty, empty, empty)
    # 3. free chains along each part's boundary
    succ = np.full(n_points, -1, np.int64)
    c1_start = np.zeros(n_parts + 1, np.int64)
    c1_ids = np.empty(2 * ids.shape[0] + n_parts, np.int64)  # parts of both kinds share faces
    kinds = np.zeros(n_parts, np.int64)
    for p in range(n_parts):
        if p >= n_a:
            kinds[p] = 1
        comp_of = comp_a if p < n_a else comp_b
        own = p if p < n_a else p - n_a
        lo, hi = part_face_start[p], part_face_start[p + 1]
        single = hi - lo == 1
        n_bnd = 0
        pinch = False
        for k in range(lo, hi):
            f = part_faces[k]
            for h in range(face_half[f], face_half[f + 1]):
                g = twin_face[h]
                if single or g < 0 or comp_of[g] != own:
                    u = ids[h]
                    if succ[u] >= 0:
                        pinch = True
                    succ[u] = head[h]
                    n_bnd += 1
        v0, after0 = cyc[starts[p]], cyc[(starts[p] + 1) % n]
        v1, before1 = cyc[(starts[p] + edges[p]) % n], cyc[(starts[p] + edges[p] - 1) % n]
        at = c1_start[p]
        length = 0
        ok = not pinch and succ[after0] == v0 and succ[v1] == before1
        if ok:
            w = v0
            c1_ids[at] = w
            length = 1
            while w != v1:
                w = succ[w]
                if w < 0 or w == v0 or length > n_bnd:
                    ok = False
                    break
                c1_ids[at + length] = w
                length += 1
        for k in range(lo, hi):  # clear the successors for the next part
            f = part_faces[k]
            for h in range(face_half[f], face_half[f + 1]):
                succ[ids[h]] = -1
        if not ok:
            return (OTHER_CASE, empty, empty, empty, empty, empty, empty, empty)
        c1_start[p + 1] = at + length
    return (CHAIN_PARTS, kinds, starts, edges, c1_start, c1_ids[:c1_start[n_parts]].copy(),
            part_face_start[:n_parts + 1].copy(), part_faces[:filled].copy())


chain_parts_compiled = kernel(chain_parts)
