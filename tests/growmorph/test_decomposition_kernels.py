"""The compiled parts and chains against the decomposition's Python steps (the oracle).

The Python steps stay for the cases the compiled pass leaves to them, so
they can be compared on every pair where the pass answers, and the pass
must decline the others.
"""

import numpy as np
import pytest
from hypothesis import given, settings

from growmorph.arrangement import arrange
from growmorph.core_increment import decomposition as dec
from growmorph.core_increment._decomposition_kernels import CHAIN_PARTS, chain_parts_compiled
from growmorph.geometry import as_ring

from ..conftest import overlapping_polygons, square
from .test_decomposition_mutants import TRIANGLE, with_lobe_at_corner


def python_steps(a, b):
    """(compiled parts or None, the Python steps' parts) of two rings."""
    arr = arrange(a, b)
    both = dec._overlap_faces(arr)
    core_face = dec._choose_core(arr, both, None)
    cyc, low = dec._core_cycle(arr, core_face)
    fast = dec._chain_parts(arr, core_face, cyc, low)
    kinds, comps = dec._parts_by_kind(arr, core_face)
    labels = dec._core_edge_labels(arr, cyc, comps)
    if labels[0] >= 0 and (labels == labels[0]).all():
        return fast, None
    return fast, dec._contact_parts(arr, cyc, kinds, comps, dec._label_runs(labels))


def assert_same_parts(fast, slow):
    assert fast is not None and len(fast) == len(slow)
    for p, q in zip(fast, slow):
        assert (p.id, p.kind, p.span, p.contact) == (q.id, q.kind, q.span, q.contact)
        assert p.c0.tobytes() == q.c0.tobytes() and p.c0.shape == q.c0.shape
        assert p.c1.tobytes() == q.c1.tobytes() and p.c1.shape == q.c1.shape
        # the same faces' areas, summed over a set whose order may differ in the last bit
        assert p.area == pytest.approx(q.area, rel=1e-14)


def test_two_squares_known_chains():
    fast, slow = python_steps(as_ring(square()), as_ring(square(1, 1)))
    assert_same_parts(fast, slow)
    assert [(p.kind, p.span, p.c0.tolist(), p.c1.tolist()) for p in fast] == [
        ("grow", (1, 3), [[2.0, 1.0], [2.0, 2.0], [1.0, 2.0]],
         [[2.0, 1.0], [3.0, 1.0], [3.0, 3.0], [1.0, 3.0], [1.0, 2.0]]),
        ("vanish", (3, 5), [[1.0, 2.0], [1.0, 1.0], [2.0, 1.0]],
         [[1.0, 2.0], [0.0, 2.0], [0.0, 0.0], [2.0, 0.0], [2.0, 1.0]]),
    ]


@settings(max_examples=80, deadline=None)
@given(overlapping_polygons(wobble=True))
def test_random_overlaps_like_the_python_steps(pair):
    a, b = (as_ring(r) for r in pair)
    fast, slow = python_steps(a, b)
    if slow is not None and all(p.contact == "chain" for p in slow) and fast is not None:
        assert_same_parts(fast, slow)
    elif slow is not None and any(p.contact != "chain" for p in slow):
        assert fast is None  # a point contact: the Python steps decide


def test_glyph_pairs_like_the_python_steps(dev_pairs):
    answered = 0
    for p in dev_pairs[:20]:
        a, b = as_ring(p["source"]), as_ring(p["target"])
        try:
            fast, slow = python_steps(a, b)
        except Exception:  # noqa: BLE001 (pairs that do not overlap)
            continue
        if fast is not None:
            assert_same_parts(fast, slow)
            answered += 1
    assert answered >= 10  # the common case is the compiled one


def test_multi_face_part_like_the_python_steps():
    # a comb over a bar: the bar's parts have several faces between the teeth
    comb = np.array([[0, 0], [10, 0], [10, 3], [9, 3], [9, 1], [7, 1], [7, 3], [6, 3], [6, 1],
                     [4, 1], [4, 3], [3, 3], [3, 1], [1, 1], [1, 3], [0, 3]], float)
    bar = np.array([[-1, 2], [11, 2], [11, 2.5], [-1, 2.5]], float)
    a, b = as_ring(comb), as_ring(bar)
    fast, slow = python_steps(a, b)
    assert_same_parts(fast, slow)
    arr = arrange(a, b)
    sizes = [len(c) for c in dec._parts_by_kind(arr, dec._overlap_faces(arr)[0])[1]]
    assert max(sizes) > 1


def test_containment_is_left_to_the_python_steps():
    a, b = as_ring(square(0, 0, 4)), as_ring(square(1, 1, 1))
    fast, slow = python_steps(a, b)
    assert fast is None and slow is None
    assert dec.decompose_rings(a, b).parts[0].contact == "cut"


def compiled_status(a, b):
    arr = arrange(a, b)
    core_face = int(dec._overlap_faces(arr)[0])
    _, low = dec._core_cycle(arr, core_face)
    return chain_parts_compiled(arr.ids, arr.ring_start, arr.face_start, arr.head,
                                arr.twin_face, arr.in_a, arr.in_b, core_face, low,
                                len(arr.points))[0]


def test_a_point_contact_is_left_to_the_python_steps():
    a, b = with_lobe_at_corner(TRIANGLE), square(-1, -1, 3)
    assert compiled_status(a, b) != CHAIN_PARTS
    assert [p.contact for p in dec.decompose_rings(a, b).parts] == ["point", "chain"]


def test_an_outline_through_a_vertex_twice_is_left_to_the_python_steps():
    # the notch case of the mutant tests: a two-face part whose outline passes (2, 4) twice
    a = np.array([[0, 0], [4, 0], [4, 4], [2, 4], [2.5, 3], [1.5, 3], [2, 4], [0, 4]], float)
    b = np.array([[-1, -1], [5, -1], [5, 5], [3, 5], [3, 2], [3.5, 2], [3.5, 4.5],
                  [4.5, 4.5], [4.5, 1], [-1, 1]], float)
    assert compiled_status(a, b) != CHAIN_PARTS
    assert all(p.contact == "chain" for p in dec.decompose_rings(a, b).parts)
