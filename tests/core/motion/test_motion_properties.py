"""Properties of sampled motion (hypothesis): constant timing covers equal distances, baked
positions lie on the path.  Strategies: ``tests/support/strategies.py``."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from strategies import BEZIER_FAMILIES, NON_REVERSING, bezier_paths, examples

from pathglide.core.motion.sampling import MotionSpec, sample
from pathglide.core.timing import Constant, timing_from_text

import reference as ref


@pytest.mark.parametrize("family", BEZIER_FAMILIES)
@settings(max_examples=examples(3))
@given(data=st.data(), frames=st.integers(3, 16))
def test_constant_timing_covers_the_same_distance_every_frame(family, data, frames):
    """With constant timing the arc length between consecutive frames (quad of |P'|) is L / (F - 1)."""
    path, _ = data.draw(bezier_paths(family))
    motion = sample(path, MotionSpec(1, frames, timing=Constant()))
    u = motion.parameters
    steps = np.array([ref.length(path.control, u[i], u[i + 1]) for i in range(frames - 1)])
    total = ref.length(path.control)
    np.testing.assert_allclose(steps, total / (frames - 1), rtol=0, atol=1e-8 * total)
    assert motion.max_speed_deviation < 1e-6





@pytest.mark.parametrize("timing", NON_REVERSING)
@settings(max_examples=examples(2))
@given(drawn=bezier_paths(), frames=st.integers(2, 30))
def test_baked_positions_lie_on_the_path(timing, drawn, frames):
    """Every baked position is P(u) for its parameter (de Casteljau), on a dense polyline of the curve, at the asked-for distance."""
    path, _ = drawn
    f = timing_from_text(timing)
    motion = sample(path, MotionSpec(1, frames, timing=f))
    u = motion.parameters
    np.testing.assert_array_equal(motion.positions, path.evaluate(u))
    want = np.array([ref.point(path.control, x) for x in u])
    np.testing.assert_allclose(motion.positions, want, rtol=0, atol=1e-9 * (1 + np.abs(want).max()))
    # within the sagitta bound of a dense polyline through the curve
    n = 200
    grid = np.linspace(0.0, path.n_segments, n * path.n_segments + 1)
    poly = np.array([ref.point(path.control, x) for x in grid])
    second = 6.0 * np.linalg.norm(path.control[:, 2:] - 2 * path.control[:, 1:-1] + path.control[:, :-2], axis=-1).max()
    bound = second / (8.0 * n * n) + 1e-9
    a, b = poly[:-1], poly[1:]
    ab = b - a
    den = np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-300)
    for x in motion.positions:
        t = np.clip(np.einsum("ij,ij->i", x - a, ab) / den, 0.0, 1.0)
        assert np.linalg.norm(a + t[:, None] * ab - x, axis=1).min() <= bound
    # the ends and the distance travelled
    np.testing.assert_allclose(motion.positions[[0, -1]], path.evaluate([0.0, float(path.n_segments)]), atol=1e-9)
    np.testing.assert_allclose(motion.distances, f.value(motion.times) * motion.path_length, rtol=1e-14, atol=1e-14)
    for i in np.linspace(0, frames - 1, min(frames, 4)).astype(int):
        assert ref.length(path.control, 0.0, u[i]) == pytest.approx(motion.distances[i], abs=1e-8 * motion.path_length)
