"""Offsets, laps and cycles in the core sampler, against arc length by scipy quadrature."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import quad

from pathglide.core.errors import InvalidParameterError
from pathglide.core.motion.sampling import MotionSpec, sample
from pathglide.core.paths.bezier import BezierPath
from pathglide.core.timing import Constant

LOOP = np.array([(0, 0, 0), (4, 0, 0.5), (5, 4, 1), (0, 5, 0), (-2, 2, -0.5)], dtype=float)


def smooth_path(cyclic: bool) -> BezierPath:
    """Bézier points through LOOP with Catmull-Rom handles (a C1 path, closed or open)."""
    d = (np.roll(LOOP, -1, axis=0) - np.roll(LOOP, 1, axis=0)) / 6.0
    return BezierPath.from_spline(LOOP, LOOP - d, LOOP + d, cyclic=cyclic)


def closed_path() -> BezierPath:
    return smooth_path(True)


def quad_length(path: BezierPath, u: float) -> float:
    """Arc length from u = 0 to ``u`` by scipy quadrature of the speed, piece by piece."""
    total, whole = 0.0, int(np.floor(u))
    for i in range(whole + 1):
        hi = min(u, i + 1.0)
        if hi > i:
            total += quad(lambda x: float(np.linalg.norm(path.evaluate(np.array([x]), 1)[0])), i, hi,
                          epsabs=1e-12, epsrel=1e-12)[0]
    return total


def test_offset_and_laps_wrap_on_a_closed_path():
    path = closed_path()
    length = quad_length(path, float(path.n_segments))
    motion = sample(path, MotionSpec(1, 31, timing=Constant(), laps=2, offset=1.0))
    for i in (0, 7, 15, 22, 30):
        want = np.mod(1.0 + 2 * length * i / 30, length)
        assert quad_length(path, float(motion.parameters[i])) == pytest.approx(want, abs=1e-8)
    assert motion.distances[-1] == pytest.approx(1.0 + 2 * length, rel=1e-9)  # travelled, through the seams
    assert motion.mean_speed == pytest.approx(2 * length / 30 * 24, rel=1e-9)


def test_cycle_period_is_one_frame_more():
    path = closed_path()
    cyc = sample(path, MotionSpec(1, 24, timing=Constant(), cycle=True, orientation="rmf"))
    ref_motion = sample(path, MotionSpec(1, 25, timing=Constant(), orientation="rmf"))
    np.testing.assert_allclose(cyc.positions, ref_motion.positions[:24], atol=1e-12)
    np.testing.assert_allclose(ref_motion.positions[24], cyc.positions[0], atol=1e-9)
    np.testing.assert_allclose(ref_motion.rotations[24], cyc.rotations[0], atol=1e-6)


def test_negative_offset_on_an_open_path_waits_at_the_start():
    path = smooth_path(False)
    motion = sample(path, MotionSpec(1, 21, timing=Constant(), offset=-2.0))
    assert motion.distances[0] == 0.0 and np.all(np.diff(motion.distances) >= 0)
    assert any("waits at the start" in m.text for m in motion.messages)


@pytest.mark.parametrize("field", ["laps", "cycle"])
def test_laps_and_cycle_need_a_closed_path(field):
    path = smooth_path(False)
    with pytest.raises(InvalidParameterError, match=f"`{field}` needs a closed path"):
        sample(path, MotionSpec(1, 21, **{field: 2 if field == "laps" else True}))


def test_spec_checks_its_new_fields():
    with pytest.raises(InvalidParameterError, match="`laps` must be"):
        MotionSpec(1, 10, laps=0)
    with pytest.raises(InvalidParameterError, match="`delay` shifts the timing within a cycle"):
        MotionSpec(1, 10, delay=2.0)
