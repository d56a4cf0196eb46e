"""The stable sorts of :mod:`growmorph._counting_sort` against numpy's."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from growmorph._counting_sort import (
    INSERTION_MOVES,
    bucket_order_compiled,
    float_order_compiled,
    sort_run_compiled,
)

SPECIAL = st.sampled_from([np.nan, np.inf, -np.inf, 0.0, -0.0, 1e308, -1e308, 5e-324])


@settings(max_examples=300, deadline=None)
@given(st.lists(st.one_of(st.floats(allow_nan=True, allow_infinity=True), SPECIAL), max_size=80))
def test_float_order_is_numpys_stable_argsort(keys):
    keys = np.array(keys, dtype=np.float64)
    assert float_order_compiled(keys).tolist() == np.argsort(keys, kind="stable").tolist()


@pytest.mark.parametrize("keys", [
    np.zeros(200),                                       # one value: no moves at all
    np.r_[np.arange(300.0)[::-1] * 1e-12, 1.0],          # bunched and reversed: merge sort
    np.r_[np.arange(30.0)[::-1] * 1e-12, 1.0],           # bunched and reversed, short
    np.r_[np.random.default_rng(0).random(500) * 1e-9, -1.0, 1.0],
    np.repeat(np.arange(7.0)[::-1], 40),                 # few values, many of each
    np.array([np.nan, 1.0, np.inf, np.nan, -np.inf, 1.0]),
    np.array([-1e308, 1e308, 0.0]),                      # the range overflows to inf
])
def test_float_order_on_keys_bunched_in_one_bucket(keys):
    assert float_order_compiled(keys).tolist() == np.argsort(keys, kind="stable").tolist()


def test_a_bucket_sorts_right_on_either_side_of_the_insertion_budget():
    # a reversed run of n keys needs n (n - 1) / 2 moves: within the budget
    # below 2 * INSERTION_MOVES + 1 keys, past it above; both sort right
    for n in (2 * INSERTION_MOVES, 2 * INSERTION_MOVES + 2, 200):
        keys = np.r_[np.arange(float(n))[::-1] * 1e-15, 1.0]
        assert float_order_compiled(keys).tolist() == np.argsort(keys, kind="stable").tolist()


@settings(max_examples=100, deadline=None)
@given(st.lists(st.integers(0, 9), max_size=60))
def test_bucket_order_is_a_stable_sort_by_key(keys):
    keys = np.array(keys, dtype=np.int64)
    start, order = bucket_order_compiled(keys, 10)
    assert order.tolist() == np.argsort(keys, kind="stable").tolist()
    assert start.tolist() == [int((keys < k).sum()) for k in range(11)]


@settings(max_examples=100, deadline=None)
@given(st.lists(st.floats(-5, 5), max_size=60), st.integers(0, 60), st.integers(0, 60))
def test_sort_run_sorts_its_run_stably_and_leaves_the_rest(keys, a, b):
    keys = np.array(keys, dtype=np.float64)
    first, last = sorted((min(a, len(keys)), min(b, len(keys))))
    order = np.arange(len(keys))[::-1].copy()
    want = order.copy()
    run = want[first:last]
    want[first:last] = run[np.argsort(keys[run], kind="stable")]
    sort_run_compiled(order, first, last, keys)
    assert order.tolist() == want.tolist()


def test_the_merge_sort_past_the_budget_keeps_equal_keys_in_their_order():
    # triples of equal keys, reversed and bunched in one bucket: far past the
    # budget, and only a stable sort keeps each triple in order
    keys = np.r_[np.repeat(np.arange(30.0)[::-1], 3) * 1e-12, 1.0]
    assert float_order_compiled(keys).tolist() == np.argsort(keys, kind="stable").tolist()
