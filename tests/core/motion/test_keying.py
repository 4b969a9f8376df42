"""Keys every N frames: which frames get keys, and the error measured between them."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from pathglide.core.errors import InvalidParameterError
from pathglide.core.motion.keying import errors_between_keys, key_indices


@given(st.integers(1, 500), st.integers(1, 60))
def test_keys_start_and_end_the_range_and_are_step_apart(count, step):
    keyed = key_indices(count, step)
    assert keyed[0] == 0 and keyed[-1] == count - 1
    gaps = np.diff(keyed)
    assert (gaps[:-1] == step).all() and 1 <= (gaps[-1] if len(gaps) else step) <= step
    assert len(keyed) == math.ceil((count - 1) / step) + 1 if count > 1 else len(keyed) == 1


def test_examples():
    np.testing.assert_array_equal(key_indices(30, 10), [0, 10, 20, 29])
    np.testing.assert_array_equal(key_indices(31, 10), [0, 10, 20, 30])
    np.testing.assert_array_equal(key_indices(5, 1), [0, 1, 2, 3, 4])
    with pytest.raises(InvalidParameterError, match="`step` must be a whole number of at least 1, got 0"):
        key_indices(10, 0)


def test_errors_are_the_largest_distance_and_angle():
    exact = np.zeros((3, 3))
    keyed = np.array([[0, 0, 0], [0.3, 0.4, 0], [0, 0, 0.1]])
    half = math.radians(10) / 2
    qa = np.tile([1.0, 0, 0, 0], (3, 1))
    # A 10° turn about Z, and an unnormalised copy of the identity (interpolated keys are not unit).
    qb = np.array([[2.0, 0, 0, 0], [math.cos(half), 0, 0, math.sin(half)], [1, 0, 0, 0]])
    distance, angle = errors_between_keys(exact, keyed, qa, qb)
    assert distance == pytest.approx(0.5) and angle == pytest.approx(10.0)
    with pytest.raises(InvalidParameterError, match="must be \\(F, 3\\)"):
        errors_between_keys(exact, keyed[:2], qa, qb)
