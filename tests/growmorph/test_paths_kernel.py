"""Linear evaluation by the compiled frame loop (growmorph._paths_kernel), bit for bit.

The oracle, :func:`slot_table_positions`, is the array arithmetic the loop
replaced, written out whole: a table of every knot's motion (start time,
point, velocity), the number of knots passed per frame by
``np.searchsorted``, and ``P0 + (t - T0) * V`` with 2D points as complex
numbers. The loop must give its bits (NaN where it gives NaN, whatever the
NaN's sign), for 2D and other dimensions, with segments of no duration,
padding, stacked vertices, signed zeros and non-finite values.

One exception, in 2D only, where numpy's own bits depend on the machine:
its SIMD complex product fuses ``x dt - y 0`` into one rounding (FMA, on
x86 from AVX2 on), its baseline loop rounds ``x dt`` first, as the loop
does. The two differ only when ``x dt`` underflows to ``-0`` while ``y 0``
is ``-0`` (fused ``-0``, rounded ``+0``), and that survives ``+ x0`` only
where ``x0`` is ``-0``: the sign of a zero x. There the loop must give the
rounded product's bits (:func:`assert_slot_table_bits`); everywhere else
the complex oracle's, whichever loop numpy picked.
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from growmorph import VertexPaths


def slot_table(vp, ts):
    """The slot table read at the sorted ``ts``: ``P0``, ``V`` (T, M, D) and ``t - T0`` (T, M)."""
    m, k = vp.times.shape
    d = vp.dim
    first = np.searchsorted(ts, vp.times, side="left")  # (M, K): frame each knot counts from
    passed = (first[None] <= np.arange(len(ts))[:, None, None]).sum(axis=2)  # (T, M)
    h = np.zeros((m, k))
    h[:, :-1] = np.diff(vp.times, axis=1)
    step = np.zeros_like(vp.points)
    step[:, :-1] = np.diff(vp.points, axis=1)
    vel = np.zeros_like(step)
    with np.errstate(over="ignore"):
        np.divide(step, h[..., None], out=vel, where=h[..., None] > 0)
    t0 = np.concatenate([vp.times[:, :1], vp.times], axis=1)  # slot s: s knots passed
    p0 = np.concatenate([vp.points[:, :1], vp.points], axis=1)
    v = np.concatenate([np.zeros((m, 1, d)), vel], axis=1)
    rows = np.arange(m)[None, :]
    return p0[rows, passed], v[rows, passed], ts[:, None] - t0[rows, passed]


def slot_table_positions(vp, ts):
    """``(T, M, D)`` linear positions at the sorted ``ts``, as the numpy slot table gave them."""
    p0, v, dt = slot_table(vp, ts)
    with np.errstate(invalid="ignore", over="ignore"):
        if vp.dim == 2:
            pc = np.ascontiguousarray(p0).view(np.complex128)[..., 0]
            vc = np.ascontiguousarray(v).view(np.complex128)[..., 0]
            out = vc * dt
            out += pc
            return out.view(np.float64).reshape(p0.shape)
        return p0 + v * dt[..., None]


def rounded_complex_positions(vp, ts):
    """2D slot-table positions with each product of ``v (dt + 0j)`` rounded on its own.

    ``(x dt - y 0) + x0`` and ``(x 0 + y dt) + y0``: numpy's complex
    product in its baseline loop, with no fused multiply-add.
    """
    p0, v, dt = slot_table(vp, ts)
    out = np.empty_like(p0)
    with np.errstate(invalid="ignore", over="ignore", under="ignore"):
        out[..., 0] = (v[..., 0] * dt - v[..., 1] * 0.0) + p0[..., 0]
        out[..., 1] = (v[..., 0] * 0.0 + v[..., 1] * dt) + p0[..., 1]
    return out


def assert_same_bits(got, want):
    """Equal bit for bit, except that any NaN matches any NaN (a NaN's sign is not a number)."""
    assert got.shape == want.shape
    nan = np.isnan(want)
    np.testing.assert_array_equal(np.isnan(got), nan)
    np.testing.assert_array_equal(got[~nan].view(np.int64), want[~nan].view(np.int64))


def assert_slot_table_bits(got, vp, ts):
    """``got`` has the slot table's bits at ``ts``, a fused x product's zero aside (module notes).

    Where numpy's complex product (fused or not on this machine) and the
    rounded one differ, the difference must be the sign of a zero x, and
    ``got`` must have the rounded product's bits there.
    """
    want = slot_table_positions(vp, ts)
    if vp.dim == 2:
        rounded = rounded_complex_positions(vp, ts)
        np.testing.assert_array_equal(np.isnan(rounded), np.isnan(want))
        fused = ~np.isnan(want) & (want.view(np.int64) != rounded.view(np.int64))
        assert not fused[..., 1].any()
        assert (want[fused] == 0).all() and np.signbit(want[fused]).all()
        assert not np.signbit(rounded[fused]).any()
        want = np.where(fused, rounded, want)
    assert_same_bits(got, want)


def padded_paths(rng, m, k, d, zero_durations=False):
    """Random paths padded with their last knot, as the class stores them."""
    times = np.sort(rng.uniform(0, 1, (m, k)), axis=1)
    if zero_durations and k > 2:
        times[::2, 2] = times[::2, 1]
    counts = rng.integers(2, k + 1, m)
    points = rng.normal(size=(m, k, d))
    for r in range(m):
        times[r, counts[r]:] = times[r, counts[r] - 1]
        points[r, counts[r]:] = points[r, counts[r] - 1]
    return VertexPaths(times, points, counts)


def frame_times(rng, vp, n):
    """Sorted frames: a grid past both ends and every knot time."""
    return np.sort(np.concatenate([np.linspace(-0.2, 1.2, n), vp.times.ravel()]))


@pytest.mark.parametrize("d", [1, 2, 3, 4])
@pytest.mark.parametrize("seed", range(8))
def test_the_loop_gives_the_slot_tables_bits(seed, d):
    rng = np.random.default_rng(seed)
    vp = padded_paths(rng, int(rng.integers(1, 40)), int(rng.integers(2, 8)), d,
                      zero_durations=seed % 2 == 0)
    for n in (1, 21, 500):
        ts = frame_times(rng, vp, n)
        assert_slot_table_bits(vp.evaluate(ts), vp, ts)


@pytest.mark.parametrize("d", [2, 3])
def test_the_slot_tables_bits_on_a_morph_with_stacked_vertices(d):
    # stacked vertices share knots (geodesic growth) and must coincide to the
    # last bit at every frame; a vertex at rest must not move at all
    rng = np.random.default_rng(5)
    base = padded_paths(rng, 30, 6, d, zero_durations=True)
    rep = np.repeat(np.arange(30), 3)
    vp = VertexPaths(base.times[rep], base.points[rep], base.counts[rep])
    ts = frame_times(rng, vp, 1000)
    out = vp.evaluate(ts)
    assert_slot_table_bits(out, vp, ts)
    np.testing.assert_array_equal(out[:, 0::3], out[:, 1::3])
    np.testing.assert_array_equal(out[:, 0::3], out[:, 2::3])
    still = VertexPaths(np.tile([0.0, 0.3, 1.0], (4, 1)),
                        np.repeat(base.points[:4, :1], 3, axis=1))
    np.testing.assert_array_equal(still.evaluate(ts),
                                  np.broadcast_to(still.start(), (len(ts), 4, d)))


finite = st.floats(-4, 4, allow_nan=False, width=64) | st.sampled_from([0.0, -0.0, 1.0, -1.0])
knot_time = st.sampled_from([0.0, -0.0, 0.25, 0.5, 1.0]) | st.floats(-0.5, 1.5, allow_nan=False)


@st.composite
def paths_and_frames(draw):
    m = draw(st.integers(1, 6))
    k = draw(st.integers(2, 5))
    d = draw(st.sampled_from([1, 2, 3]))
    times = np.array(draw(st.lists(knot_time, min_size=m * k, max_size=m * k)))
    times = np.sort(times.reshape(m, k), axis=1)
    points = np.array(draw(st.lists(finite, min_size=m * k * d, max_size=m * k * d)))
    points = points.reshape(m, k, d)
    counts = np.array(draw(st.lists(st.integers(2, k), min_size=m, max_size=m)))
    for r in range(m):
        times[r, counts[r]:] = times[r, counts[r] - 1]
        points[r, counts[r]:] = points[r, counts[r] - 1]
    ts = np.sort(np.array(draw(st.lists(knot_time, min_size=0, max_size=30)) + list(times.ravel())))
    return VertexPaths(times, points, counts), ts


@settings(max_examples=300, deadline=None)
@given(paths_and_frames())
def test_any_paths_give_the_slot_tables_bits_and_each_frame_its_own(case):
    """The slot table's bits, but for the sign of a zero x where numpy fused ``x dt - y 0``.

    Tiny knot times (hypothesis finds 1e-235, 5e-324) make ``x dt``
    underflow; numpy's FMA loop then keeps the exact product's sign and
    its baseline loop does not, so that one zero is the machine's, not the
    contract's: there the loop must give the rounded product's bits
    (:func:`assert_slot_table_bits`, pinned by
    ``test_2d_rounds_x_dt_before_subtracting_y_0_where_it_underflows``).
    """
    vp, ts = case
    out = vp.evaluate(ts)
    assert_slot_table_bits(out, vp, ts)
    # a frame does not depend on the frames asked for with it (the loop carries
    # each vertex's motion from frame to frame)
    for i in range(0, len(ts), 7):
        assert_same_bits(vp.evaluate(ts[i:i + 1]), out[i:i + 1])


def test_2d_keeps_the_complex_products_signed_zeros():
    # numpy multiplied the complex velocity by (t - T0) + 0j: at t = T0 the
    # x coordinate is vx 0 - vy 0 = -0 - (-0) = +0, not vx 0 = -0; and the
    # y coordinate -0 + -0 = -0. Per coordinate both would be -0.0 + -0.0.
    vp = VertexPaths([[0.0, 1.0]], [[[-0.0, -0.0], [-1.0, -1.0]]])
    got = vp.evaluate([0.0])[0, 0]
    assert got.tolist() == [0.0, 0.0] and np.signbit(got).tolist() == [False, True]
    assert np.signbit(VertexPaths(vp.times, vp.points[..., [0, 1, 0]]).evaluate([0.0])[0, 0]).all()


@pytest.mark.parametrize("t", [1.3903870278863481e-235, 5e-324])
def test_2d_rounds_x_dt_before_subtracting_y_0_where_it_underflows(t):
    # found by hypothesis: from x0 = -0 with V = (-8.9e-308, -4), x dt
    # underflows to -0 and y 0 is -0. Each product rounded (numpy's baseline
    # loop, and the loop on every machine), x = (-0 - -0) + -0 = +0; numpy's
    # fused loop (FMA) keeps the exact product's sign: (-0) + -0 = -0. Per
    # coordinate (3D) x0 + x dt is -0 + -0 = -0.
    vp = VertexPaths([[0.0, 0.25]], [[[-0.0, 1.0], [-2.2250738585072014e-308, 0.0]]])
    got = vp.evaluate([0.0, t, 0.25])
    assert got[1, 0, 0] == 0 and not np.signbit(got[1, 0, 0]) and got[1, 0, 1] == 1.0
    assert_slot_table_bits(got, vp, np.array([0.0, t, 0.25]))
    spatial = VertexPaths(vp.times, vp.points[..., [0, 1, 0]]).evaluate([t])[0, 0]
    assert np.signbit(spatial).tolist() == [True, False, True]


def test_an_infinite_velocity_spoils_both_coordinates_in_2d_only():
    # a step of 1 over 1e-310 overflows; at the knot (t - T0 = 0) inf * 0 is
    # NaN, and the complex product carries it into y as well (vx 0 + vy 0)
    with np.errstate(over="ignore"):
        for d, want_nan in ((2, [True, True]), (3, [True, False, False])):
            pts = np.zeros((1, 2, d))
            pts[0, 1, 0] = 1.0
            vp = VertexPaths([[0.0, 1e-310]], pts)
            got = vp.evaluate([-0.5, 0.0, 0.5])
            assert np.isnan(got[1, 0]).tolist() == want_nan
            np.testing.assert_array_equal(got[[0, 2], 0], pts[0])  # rests either side


@pytest.mark.parametrize("d", [2, 3])
def test_nan_and_infinite_frames(d):
    # a NaN frame is NaN (t - T0 is); at t = +-inf the vertex rests, but its
    # velocity 0 times an infinite t - T0 is NaN too
    rng = np.random.default_rng(2)
    vp = padded_paths(rng, 12, 5, d)
    ts = np.array([-np.inf, 0.3, np.inf, np.nan, np.nan])
    got = vp.evaluate(ts)
    assert_slot_table_bits(got, vp, ts)
    assert np.isnan(got[[0, 2, 3, 4]]).all() and np.isfinite(got[1]).all()


@pytest.mark.parametrize("d", [2, 3])
def test_knot_times_out_of_order_are_counted_one_by_one(d):
    # outside the contract (times decrease, or a NaN knot), kept as numpy
    # counted them: the number of knots at or before t picks the slot
    rng = np.random.default_rng(4)
    vp0 = padded_paths(rng, 10, 5, d)
    times = vp0.times.copy()
    times[::2] = times[::2, ::-1]
    times[1, 2] = np.nan
    vp = VertexPaths(times, vp0.points)  # every knot counts: no padding
    ts = np.sort(np.concatenate([frame_times(rng, vp, 50), [np.nan]]))
    assert_slot_table_bits(vp.evaluate(ts), vp, ts)


@pytest.mark.parametrize("d", [2, 3])
def test_knots_past_a_paths_count_are_never_read(d):
    # padding that is not the last knot repeated (later times, other points)
    # changes nothing: the path rests at its last counted knot
    pts = np.repeat(np.array([[0.0], [1.0], [5.0], [9.0]]), d, axis=1)
    vp = VertexPaths([[0.0, 0.5, 0.7, 0.9]], pts[None], counts=[2])
    got = vp.evaluate([0.25, 0.5, 0.8, 1.0])[:, 0]
    np.testing.assert_array_equal(got, np.repeat([[0.5], [1], [1], [1]], d, axis=1))


@pytest.mark.parametrize("d", [2, 3])
@pytest.mark.parametrize("order", ["sorted", "shuffled"])
def test_frames_are_t_m_d_float64_c_contiguous(d, order):
    rng = np.random.default_rng(6)
    vp = padded_paths(rng, 9, 4, d)
    ts = np.linspace(0, 1, 300)
    if order == "shuffled":
        rng.shuffle(ts)
    out = vp.evaluate(ts)
    assert out.shape == (300, 9, d) and out.dtype == np.float64 and out.flags.c_contiguous
    strided = vp.evaluate(np.linspace(0, 1, 600)[::2])  # a strided view of the times
    assert_same_bits(strided, vp.evaluate(np.linspace(0, 1, 600)[::2].copy()))
