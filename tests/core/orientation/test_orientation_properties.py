"""Properties of orientation along a path (hypothesis): unit, hemisphere-continuous
quaternions for every method; the forward axis along the tangent.  Strategies:
``tests/support/strategies.py``."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from scipy.spatial.transform import Rotation
from strategies import AXES, AXIS_PAIRS, bezier_paths, examples, seeds, unit

from pathglide.core.motion.sampling import MotionSpec, sample
from pathglide.core.orientation import METHODS as ORIENTATION_METHODS
from pathglide.core.orientation import Orientation
from pathglide.core.timing import Constant

import reference as ref


def orientation_keys(rng, frames, count):
    at = np.sort(rng.choice(np.arange(1, frames + 1), size=min(count, frames), replace=False)).astype(float)
    q = unit(rng.normal(size=(len(at), 4)))
    return tuple((float(a), *map(float, row)) for a, row in zip(at, q))


@pytest.mark.parametrize("method", ORIENTATION_METHODS)
@settings(max_examples=examples(10))
@given(
    drawn=bezier_paths(min_points=3),
    axes=st.sampled_from(AXIS_PAIRS),
    extra=st.sampled_from(["", "roll=30", "bank=1", "bank=-0.5,bank_smooth=2", "roll=-90,tilt=false"]),
    seed=seeds,
    frames=st.integers(4, 30),
)
def test_sampled_quaternions_are_unit_hemisphere_continuous_and_match_the_matrices(method, drawn, axes, extra, seed, frames):
    """For every orientation method: |q| = 1, q[i] . q[i-1] >= 0, and q is the rotation matrix (scipy)."""
    path, _ = drawn
    rng = np.random.default_rng(seed)
    if method == "frenet":
        extra = extra if "bank" not in extra else ""
    params = dict(p.split("=") for p in extra.split(",") if p)
    values = {k: (v == "true") if v in ("true", "false") else float(v) for k, v in params.items()}
    if method == "keys":
        orientation = Orientation(method="keys", keys=orientation_keys(rng, frames, int(rng.integers(1, 6))), **values)
    else:
        orientation = Orientation(method=method, **values)
    spec = MotionSpec(1, frames, timing=Constant(), orientation=orientation, forward_axis=axes[0], up_axis=axes[1])
    target = path.evaluate(0.5 * path.n_segments) + rng.normal(size=3) * 5 + np.array([0.0, 0.0, 30.0])
    motion = sample(path, spec, look_at=target)
    q = motion.quaternions
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-12)
    assert np.all(np.einsum("ij,ij->i", q[1:], q[:-1]) >= 0.0)
    want = Rotation.from_quat(q[:, [1, 2, 3, 0]]).as_matrix()
    # (1e-6 kept from before the fix of 2026-12-14, when a forward within ~1e-6 rad of up lost orthogonality)
    np.testing.assert_allclose(motion.rotations, want, atol=1e-6)



@pytest.mark.parametrize("method", ["tangent", "fixed-up", "rmf"])
@settings(max_examples=examples(15))
@given(drawn=bezier_paths(), axes=st.sampled_from(AXIS_PAIRS), roll=st.floats(-180, 180), frames=st.integers(3, 25))
def test_path_frames_send_the_forward_axis_along_the_tangent(method, drawn, axes, roll, frames):
    """tangent / fixed-up / rmf (any roll): the forward axis is P'(u)/|P'(u)| (hodograph) and up is orthogonal to it."""
    path, _ = drawn
    spec = MotionSpec(1, frames, timing=Constant(), orientation=Orientation(method=method, roll=roll),
                      forward_axis=axes[0], up_axis=axes[1])
    motion = sample(path, spec)
    (fi, fs), (ui, us) = AXES[axes[0]], AXES[axes[1]]
    c = path.control
    d = []
    for x in motion.parameters:
        i = min(int(np.floor(x)), path.n_segments - 1)
        d.append(ref.derivative(c[i], x - i))
    d = np.array(d)
    speed = np.linalg.norm(d, axis=1)
    moving = speed > 1e-3 * motion.path_length
    forward = motion.rotations[:, :, fi] * fs
    up = motion.rotations[:, :, ui] * us
    np.testing.assert_allclose(forward[moving], unit(d[moving]), atol=1e-9)
    # (1e-6 kept from before the fix of 2026-12-14, see test_frames_stay_orthonormal_when_forward_is_nearly_up)
    np.testing.assert_allclose(np.einsum("ij,ij->i", forward, up), 0.0, atol=1e-6)


@given(
    arrays(np.float64, st.integers(2, 60), elements=st.floats(-3, 3)),
    st.floats(1e-3, 1.0),
)
def test_the_bank_rate_limit_keeps_its_bound_and_changes_nothing_it_need_not(angles, step):
    from pathglide.core.orientation.roll import limit_rate

    out = limit_rate(angles, step)
    assert np.abs(np.diff(out)).max() <= step * (1 + 1e-9) + 1e-12
    assert out.min() >= angles.min() - 1e-12 and out.max() <= angles.max() + 1e-12
    np.testing.assert_allclose(limit_rate(out, step), out, atol=1e-12)  # a limited sequence stays as it is
    ramp = np.cumsum(np.full(len(angles), step * 0.5))
    np.testing.assert_allclose(limit_rate(ramp, step), ramp, rtol=0, atol=1e-12)
