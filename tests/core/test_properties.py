"""Property-based tests of the pure-numpy core: invariants that hold for any valid input.

Every property is checked against something independent of the code under test:
de Casteljau's algorithm and ``scipy.integrate.quad`` of the speed (``tests/support/
reference.py``), ``scipy.spatial.transform.Rotation``, ``scipy.interpolate``, a
non-negative least-squares test of convex-hull membership, closed-form bounds (the
chord, the control polygon, the sagitta of a polyline), or the geometry of the input
itself (points on a line, a similarity transform, a reversed curve).

Paths are built from random control points.  Points come from a random walk whose
steps have a length in [0.3, 3] (so neighbouring points never coincide and nothing
has to be filtered); the degenerate cases that remain (a closed path whose closing
chord vanishes, a velocity sketch that covers no distance, a singular affine map) are
removed with ``assume``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import Phase, assume, given, settings
from hypothesis import strategies as st
from scipy import integrate
from scipy.interpolate import CubicHermiteSpline, PchipInterpolator
from scipy.optimize import nnls
from scipy.spatial.transform import Rotation

from pathglide.core.arclength import ArcLength
from pathglide.core.errors import InvalidParameterError
from pathglide.core.motion.sampling import MotionSpec, sample
from pathglide.core.orientation import METHODS as ORIENTATION_METHODS
from pathglide.core.orientation import Orientation
from pathglide.core.paths.bezier import BezierPath
from pathglide.core.paths.families import catmull_rom, through_points
from pathglide.core.paths.nurbs import BSplinePath, blender_nurbs, check_blender_nurbs
from pathglide.core.paths.path import CompositePath
from pathglide.core.rotations.frames import rotation_from_forward_up
from pathglide.core.rotations.matrices import (
    EULER_ORDERS,
    euler_continuous,
    euler_from_matrix,
    matrix_from_quaternion,
    quaternion_from_matrix,
)
from pathglide.core.rotations.quaternion import slerp
from pathglide.core.smoothing import smooth_points
from pathglide.core.timing import Constant, KeyedTiming, VelocitySketch, timing_from_text, timing_names

import reference as ref


# ============================================================================ strategies
def examples(n: int) -> int:
    """``n`` examples under the ``ci`` profile (60 by default), proportionally more under ``long``."""
    return max(1, n * settings.default.max_examples // 60)


seeds = st.integers(0, 2**32 - 1)
#: For the xfail properties, whose every example fails: skip the (slow, pointless) shrinking.
NO_SHRINK = (Phase.explicit, Phase.generate)
AXES = {"+X": (0, 1.0), "+Y": (1, 1.0), "+Z": (2, 1.0), "-X": (0, -1.0), "-Y": (1, -1.0), "-Z": (2, -1.0)}
AXIS_PAIRS = [(f, u) for f in AXES for u in AXES if f[1] != u[1]]


@st.composite
def walks(draw, min_points=2, max_points=7):
    """Points of a random walk, shape (n, 3): steps of length 0.3 .. 3 in any direction."""
    n = draw(st.integers(min_points, max_points))
    start = np.array(draw(st.tuples(*[st.floats(-10, 10)] * 3)))
    steps = []
    for _ in range(n - 1):
        length = draw(st.floats(0.3, 3.0))
        theta = draw(st.floats(0.0, math.pi))
        phi = draw(st.floats(0.0, 2 * math.pi))
        steps.append(length * np.array([math.sin(theta) * math.cos(phi), math.sin(theta) * math.sin(phi), math.cos(theta)]))
    return np.vstack([start, start + np.cumsum(steps, axis=0)]) if steps else start[None, :]


#: Every way the core makes a cubic Bézier chain from points.
BEZIER_FAMILIES = (
    "polyline", "spline", "catmull-rom:uniform", "catmull-rom:centripetal", "catmull-rom:chordal",
    "catmull-rom:centripetal:repeat", "kochanek-bartels", "natural-cubic", "parabolic", "hermite",
)


@st.composite
def bezier_paths(draw, family=None, cyclic=None, min_points=2, max_points=6):
    """(BezierPath, family) from random points by ``family`` (default: any of :data:`BEZIER_FAMILIES`)."""
    family = family or draw(st.sampled_from(BEZIER_FAMILIES))
    closed = draw(st.booleans()) if cyclic is None else cyclic
    p = draw(walks(max(min_points, 3 if closed else 2), max_points))
    if closed:
        assume(np.linalg.norm(p[-1] - p[0]) > 0.3)
    rng = np.random.default_rng(draw(seeds))
    if family == "polyline":
        path = BezierPath.from_polyline(p, cyclic=closed)
    elif family == "spline":
        out = p + rng.normal(size=p.shape)
        back = p + rng.normal(size=p.shape)
        path = BezierPath.from_spline(p, back, out, cyclic=closed)
    elif family.startswith("catmull-rom"):
        parts = family.split(":")
        ends = parts[2] if len(parts) > 2 else "extrapolate"
        path = catmull_rom(p, parts[1], cyclic=closed, ends=ends)
    elif family == "kochanek-bartels":
        tcb = {k: float(draw(st.floats(-0.9, 0.9))) for k in ("tension", "continuity", "bias")}
        path, _ = through_points(p, "kochanek-bartels", cyclic=closed, **tcb)
    elif family == "hermite":
        path, _ = through_points(p, "hermite", cyclic=closed, tangents=rng.normal(size=p.shape) * 2)
    else:
        path, _ = through_points(p, family, cyclic=closed)
    assert isinstance(path, BezierPath)
    return path, family


#: "lagrange": up to 4 points (polynomial pieces); "lagrange-barycentric": 5 to 8 (the barycentric form).
PATH_KINDS = ("bezier", "bspline", "nurbs", "lagrange", "lagrange-barycentric", "composite")


@st.composite
def any_paths(draw, kind=None):
    """(path, name): a Bézier chain, a B-spline, a NURBS, a Lagrange polynomial or a joined path."""
    kind = kind or draw(st.sampled_from(PATH_KINDS))
    if kind == "bezier":
        return draw(bezier_paths())
    rng = np.random.default_rng(draw(seeds))
    if kind == "bspline":
        degree = draw(st.integers(1, 4))
        p = draw(walks(degree + 1, degree + 5))
        path, _ = through_points(p, "bspline", degree=degree, knots=draw(st.sampled_from(["clamped", "uniform"])))
        return path, f"bspline:{degree}"
    if kind == "nurbs":
        degree = draw(st.integers(1, 4))
        p = draw(walks(degree + 1, degree + 5))
        return BSplinePath(p, _clamped_knots(rng, len(p), degree), degree, rng.uniform(0.2, 5.0, len(p))), "nurbs"
    if kind.startswith("lagrange"):
        p = draw(walks(2, 4) if kind == "lagrange" else walks(5, 8))
        path, _ = through_points(p, "lagrange", parameterisation=draw(st.sampled_from(["uniform", "chordal"])))
        return path, kind
    a, _ = draw(bezier_paths(cyclic=False))
    w = draw(walks(3, 5))
    p = w - w[0] + a.evaluate(float(a.n_segments))  # starts where the first part ends
    b, _ = through_points(p, "bspline", degree=2)
    return CompositePath([a, b]), "composite"


def _clamped_knots(rng, n, degree, repeated=False):
    inner = np.sort(rng.uniform(0.0, 1.0, n - degree - 1))
    if repeated and inner.size:
        inner = np.round(inner * 3) / 3  # inner knots of higher multiplicity
    return np.concatenate([np.zeros(degree + 1), inner, np.ones(degree + 1)])


def control_polygon_length(path: BezierPath) -> float:
    return float(np.linalg.norm(np.diff(path.control, axis=1), axis=-1).sum())


def reference_length(path, u0=0.0, u1=None) -> float:
    """Independent length: de Casteljau + quad for Bézier chains, quad of |P'| otherwise."""
    if isinstance(path, BezierPath):
        return ref.length(path.control, u0, u1)
    m = path.n_segments
    u1 = float(m) if u1 is None else u1
    total = 0.0
    for i in range(m):
        a, b = max(u0, i), min(u1, i + 1)
        if b > a:
            total += integrate.quad(lambda u: float(path.speed(u)), a, b, epsabs=1e-13, epsrel=1e-12, limit=200)[0]
    return total


def unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def in_convex_hull(points, x, tol=1e-9):
    """Whether x is a convex combination of ``points`` (k, 3), to ``tol`` of their size:
    non-negative least squares on ``[P^T; 1] lam = [x; 1]``."""
    centre = points.mean(axis=0)
    size = max(float(np.abs(points - centre).max()), 1e-300)
    a = np.vstack([((points - centre) / size).T, np.full(len(points), 1e3)])
    b = np.concatenate([(x - centre) / size, [1e3]])
    _, residual = nnls(a, b)
    return residual <= tol


# ============================================================================ arc length
ARC_METHODS = ("auto", "gauss-legendre", "gauss-legendre-adaptive", "table-linear", "table-cubic", "adaptive-subdivision")


@pytest.mark.parametrize("method", ARC_METHODS)
@settings(max_examples=examples(12))
@given(drawn=any_paths())
def test_arc_length_is_monotone_ends_at_the_length_and_inverts(method, drawn):
    """s(0) = 0, s(m) = length (= quad of |P'|), s is non-decreasing, and u(s(u)) = u where |P'(u)| > 0."""
    path, _ = drawn
    tolerance = 1e-10 if method.startswith(("auto", "gauss")) else 1e-6
    table = ArcLength(path, tolerance=tolerance, method=method)
    length = table.length
    want = reference_length(path)
    if method != "gauss-legendre":  # the fixed rule promises no accuracy (its estimate is only reported)
        assert abs(length - want) <= 20 * tolerance * want + 1e-12
    m = path.n_segments
    u = np.linspace(0.0, m, 40 * m + 1)
    s = table.s_of_u(u)
    assert s[0] == 0.0
    assert s[-1] == pytest.approx(length, rel=1e-14, abs=1e-14)
    assert np.all(np.diff(s) >= -1e-12 * length)
    back = table.u_of_s(s)
    speed = path.speed(u)
    moving = speed > 1e-2 * length
    # an error ds in s is an error ds / |P'| in u
    du = np.abs(back - u)[moving] * speed[moving]
    assert du.max(initial=0.0) <= 20 * tolerance * length + 1e-12
    np.testing.assert_allclose(table.s_of_u(back), s, rtol=0, atol=20 * tolerance * length)


@pytest.mark.parametrize("family", BEZIER_FAMILIES)
@settings(max_examples=examples(8))
@given(data=st.data())
def test_bezier_length_lies_between_the_chord_and_the_control_polygon(family, data):
    """|P(m) - P(0)| <= length <= control polygon length; for a polyline, length = polygon length."""
    path, _ = data.draw(bezier_paths(family))
    length = ArcLength(path).length
    chord = float(np.linalg.norm(path.evaluate(float(path.n_segments)) - path.evaluate(0.0)))
    polygon = control_polygon_length(path)
    slack = 1e-10 * polygon
    assert chord - slack <= length <= polygon + slack
    # each segment separately too (the bound is per Bézier segment)
    segs = ArcLength(path).segment_lengths()
    seg_chord = np.linalg.norm(path.control[:, 3] - path.control[:, 0], axis=1)
    seg_polygon = np.linalg.norm(np.diff(path.control, axis=1), axis=-1).sum(axis=1)
    assert np.all(seg_chord - slack <= segs) and np.all(segs <= seg_polygon + slack)
    if family == "polyline":
        assert length == pytest.approx(polygon, rel=1e-12)
        np.testing.assert_allclose(segs, seg_chord, rtol=1e-12)


@settings(max_examples=examples(40))
@given(bezier_paths(), st.floats(0.1, 10.0), seeds, st.lists(st.floats(0, 1), min_size=1, max_size=6))
def test_similarity_scales_the_length_and_reversal_keeps_it(drawn, scale, seed, fractions):
    """L(k R P + c) = k L(P) for a rotation/reflection R; the reversed curve has s_rev(m - u) = L - s(u)."""
    path, _ = drawn
    rng = np.random.default_rng(seed)
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    matrix = np.eye(4)
    matrix[:3, :3] = scale * q
    matrix[:3, 3] = rng.normal(size=3) * 20
    table = ArcLength(path)
    moved = ArcLength(BezierPath(path.control @ matrix[:3, :3].T + matrix[:3, 3]))
    assert moved.length == pytest.approx(scale * table.length, rel=1e-9)
    m = path.n_segments
    reverse = ArcLength(BezierPath(path.control[::-1, ::-1]))
    assert reverse.length == pytest.approx(table.length, rel=1e-9)
    u = np.array(fractions) * m
    np.testing.assert_allclose(reverse.s_of_u(m - u), table.length - table.s_of_u(u), atol=1e-9 * table.length)


# ============================================================================ motion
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


NON_REVERSING = [n for n in timing_names() if not timing_from_text(n).may_reverse]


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


@settings(max_examples=examples(20))
@given(seed=seeds, log_angle=st.floats(-8.9, 0.0), axes=st.sampled_from(AXIS_PAIRS))
def test_frames_stay_orthonormal_when_forward_is_nearly_up(seed, log_angle, axes):
    """rotation_from_forward_up: R^T R = I, det R = 1 and the forward column is forward, at any angle to up above the parallel threshold."""
    rng = np.random.default_rng(seed)
    up = unit(rng.normal(size=3))
    side = unit(np.cross(up, rng.normal(size=3)))
    # the drawn angle and a ladder down to just above the 1e-9 threshold, so every example covers the range
    angles = np.concatenate([[10.0**log_angle], 10.0 ** -np.arange(1.0, 9.0, 0.5)])
    forward = unit(np.cos(angles)[:, None] * up + np.sin(angles)[:, None] * side)
    rot, filled = rotation_from_forward_up(forward, up, *axes)
    assert not filled.any()
    (fi, fs), _ = AXES[axes[0]], AXES[axes[1]]
    np.testing.assert_allclose(rot[:, :, fi] * fs, forward, atol=1e-15)
    np.testing.assert_allclose(np.linalg.det(rot), 1.0, atol=1e-12)
    np.testing.assert_allclose(np.einsum("fji,fjk->fik", rot, rot), np.broadcast_to(np.eye(3), rot.shape), atol=1e-12)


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


# ============================================================================ timing
def _easing_parameters(draw, name):
    kind = name.rsplit("-in", 1)[0].rsplit("-out", 1)[0]
    if kind == "back":
        return f"{name}:overshoot={draw(st.floats(0.0, 4.0)):.6g}"
    if kind == "elastic":
        # (period 0 is Blender's default; below 1e-4 it is refused, and near 1e-4 the wave is too fast for the check)
        period = draw(st.one_of(st.just(0.0), st.floats(0.01, 1.0)))
        return f"{name}:amplitude={draw(st.sampled_from([0.0, 0.0, 0.5, 1.0, 2.5])):g},period={period:.6g}"
    if name == "sine-cruise":
        k1 = draw(st.floats(0.01, 0.98))
        return f"sine-cruise:k1={k1:.6g},k2={draw(st.floats(k1, 0.99)):.6g}"
    if name == "parabolic":
        t1 = draw(st.floats(0.01, 0.98))
        return f"parabolic:t1={t1:.6g},t2={draw(st.floats(t1, 0.99)):.6g}"
    return name


@st.composite
def named_timings(draw, name):
    """The named distance function with random parameters, as its text."""
    return _easing_parameters(draw, name)


def breakpoints(f):
    """Where the formulas of a named function change (their seams)."""
    pts = [0.0, 0.5, 1.0]
    p = f.parameters()
    pts += [float(v) for k, v in p.items() if k in ("k1", "k2", "t1", "t2")]
    bands = [1 / 2.75, 2 / 2.75, 2.5 / 2.75]
    for b in bands:  # the bounce bands, in every mode's own time
        pts += [b, 1 - b, b / 2, 1 - b / 2, 0.5 - b / 2, 0.5 + b / 2]
    if "period" in p:
        period = p["period"] or (0.45 if f.name.endswith("in-out") else 0.3)
        pts += [period / 4, 1 - period / 4, 0.5 - period / 8, 0.5 + period / 8]
    return np.clip(np.array(pts), 0.0, 1.0)


def assert_continuous(f, where, h=1e-12, lipschitz=1e3, holder=4.0):
    """|s(t + h) - s(t)| <= L h + C sqrt(h) on both sides of every point (a jump breaks any such bound)."""
    bound = lipschitz * h + holder * math.sqrt(h)
    t = np.asarray(where, dtype=float)
    s = f.value(t)
    for side in (-h, h):
        near = np.clip(t + side, 0.0, 1.0)
        step = np.abs(f.value(near) - s)
        bad = np.flatnonzero(step > bound)
        assert not bad.size, f"{f.text()}: jump of {step[bad[0]]:.3g} at t = {t[bad[0]]!r} (side {side:+g})"


def elastic_with_amplitude(f):
    return f.name.startswith("elastic") and f.parameters().get("amplitude", 0.0) > 0


@pytest.mark.parametrize("name", timing_names())
@settings(max_examples=examples(6))
@given(data=st.data(), ts=st.lists(st.floats(0.0, 1.0), min_size=1, max_size=30))
def test_every_named_distance_function_is_continuous_and_runs_from_0_to_1(name, data, ts):
    """s(0) = 0, s(1) = 1, finite, and no jump between close t (seams included) for every named function and parameters."""
    f = timing_from_text(data.draw(named_timings(name)))
    assert f.value(0.0) == pytest.approx(0.0, abs=1e-12)
    assert f.value(1.0) == pytest.approx(1.0, abs=1e-12)
    where = np.concatenate([np.array(ts), breakpoints(f)])
    assert np.isfinite(f.value(np.linspace(0, 1, 2001))).all()
    if elastic_with_amplitude(f):
        # its one-sided limits at t = 0 / 1 are tested by the (xfail) property below
        where = where[(where > 1e-9) & (where < 1 - 1e-9)]
    assert_continuous(f, where)
    if not f.may_reverse:  # the ones that may not go back also stay within [0, 1]
        s = f.value(np.linspace(0, 1, 2001))
        assert s.min() >= -1e-12 and s.max() <= 1 + 1e-12


@pytest.mark.parametrize("name", ["elastic-in", "elastic-out", "elastic-in-out"])
@settings(max_examples=examples(10))
@given(amplitude=st.sampled_from([0.5, 1.0, 2.5]), period=st.floats(0.05, 1.0))
def test_elastic_easings_with_an_amplitude_jump_at_most_as_blender_does(name, amplitude, period):
    """With amplitude >= 1 Blender's elastic (BLI_easing_elastic_*, no fade-in) leaves its tail of
    amplitude * 2^-10 at the pinned ends; Pathglide matches Blender, so the step at an end is
    bounded by exactly that, and s(0) = 0, s(1) = 1 hold exactly."""
    f = timing_from_text(f"{name}:amplitude={amplitude:g},period={period:.6g}")
    assert f.value(np.array([0.0, 1.0])).tolist() == [0.0, 1.0]
    bound = max(amplitude, 1.0) * 2.0**-10 * (0.5 if name.endswith("in-out") else 1.0) * 1.001 + 1e-9
    inside = f.value(np.array([1e-12, 1.0 - 1e-12]))
    assert abs(inside[0]) <= bound and abs(inside[1] - 1.0) <= bound


@st.composite
def timing_keys(draw):
    """Keys (t, s[, v[, a]]) from (0, 0) to (1, 1), strictly increasing times, s anywhere in [-0.5, 1.5]."""
    n = draw(st.integers(2, 7))
    inner = sorted(draw(st.lists(st.floats(0.02, 0.98), min_size=n - 2, max_size=n - 2, unique=True)))
    t = [0.0, *inner, 1.0]
    assume(np.diff(t).min() > 1e-3)
    s = [0.0, *draw(st.lists(st.floats(-0.5, 1.5), min_size=n - 2, max_size=n - 2)), 1.0]
    columns = draw(st.sampled_from([2, 3, 4]))
    rows = []
    for ti, si in zip(t, s):
        row = [ti, si]
        if columns >= 3:
            row.append(draw(st.one_of(st.just(math.nan), st.floats(-3, 3))))
        if columns == 4:
            row.append(draw(st.one_of(st.just(math.nan), st.floats(-20, 20))))
        rows.append(tuple(row))
    return tuple(rows)


@settings(max_examples=examples(80))
@given(timing_keys(), st.lists(st.floats(0.0, 1.0), min_size=1, max_size=20))
def test_keyed_timing_is_continuous_runs_from_0_to_1_and_hits_its_keys(keys, ts):
    """KeyedTiming: s(0) = 0, s(1) = 1, s(t_i) = s_i from both sides, s'(t_i) = v_i where given, no jumps; cubic = scipy Hermite."""
    f = KeyedTiming(keys)
    table = np.full((len(keys), 4), np.nan)
    for i, k in enumerate(keys):
        table[i, : len(k)] = k
    t, s, v, a = table.T
    assert f.value(0.0) == pytest.approx(0.0, abs=1e-12) and f.value(1.0) == pytest.approx(1.0, abs=1e-12)
    for side in (-1e-13, 0.0, 1e-13):
        np.testing.assert_allclose(f.value(np.clip(t + side, 0, 1)), s, atol=1e-9)
    given_v = np.isfinite(v)
    np.testing.assert_allclose(f.derivative(t)[given_v], v[given_v], atol=1e-9)
    h = np.diff(t).min()
    slopes = np.abs(np.concatenate([np.nan_to_num(v), np.diff(s) / np.diff(t), np.nan_to_num(a) * h]))
    lipschitz = 10.0 * (slopes.max() + 1.0)  # a Hermite piece's slope is a few times its data's slopes
    assert_continuous(f, np.concatenate([t, ts]), h=1e-12, lipschitz=lipschitz)
    if not np.isfinite(a).any():
        x = np.linspace(0, 1, 301)
        if given_v.all():
            want = CubicHermiteSpline(t, s, v)(x)
        elif not given_v.any():
            want = PchipInterpolator(t, s)(x)
        else:
            return
        np.testing.assert_allclose(f.value(x), want, atol=1e-10)


@st.composite
def velocity_keys(draw, non_negative=False):
    n = draw(st.integers(2, 8))
    t = sorted(draw(st.lists(st.floats(0.0, 1.0), min_size=n, max_size=n, unique=True)))
    assume(np.diff(t).min() > 1e-3)
    low = 0.0 if non_negative else -2.0
    v = draw(st.lists(st.floats(low, 3.0), min_size=n, max_size=n))
    return tuple(zip(t, v))


def sketch_distance(keys, x):
    """Independent: quad of the held-and-linear velocity, normalised by its total."""
    t, v = np.array(keys).T

    def vel(y):
        return float(np.interp(y, t, v))

    brk = list(t)
    total = integrate.quad(vel, 0.0, 1.0, points=brk, limit=200, epsabs=1e-14)[0]
    if x is None:
        return None, total
    return np.array([integrate.quad(vel, 0.0, xi, points=[b for b in brk if b < xi] or None, limit=200, epsabs=1e-14)[0]
                     for xi in x]) / total, total


@settings(max_examples=examples(60))
@given(st.booleans().flatmap(lambda forward_only: velocity_keys(forward_only)), st.lists(st.floats(0.0, 1.0), min_size=1, max_size=10))
def test_velocity_sketch_is_continuous_runs_from_0_to_1_and_integrates_its_keys(keys, ts):
    """VelocitySketch: s(0) = 0, s(1) = 1, s(t) = integral of v / its total (quad), no jumps; monotone when v >= 0."""
    t, v = np.array(keys).T
    _, net = sketch_distance(keys, None)
    assume(net > 1e-3 * max(1.0, np.abs(v).max()))
    f = VelocitySketch(keys)
    assert f.value(0.0) == pytest.approx(0.0, abs=1e-14) and f.value(1.0) == pytest.approx(1.0, rel=1e-12)
    x = np.concatenate([np.array(ts), t])
    want, _ = sketch_distance(keys, x)
    np.testing.assert_allclose(f.value(x), want, atol=1e-9 * max(1.0, np.abs(want).max()))
    assert f.scale == pytest.approx(1.0 / net, rel=1e-9)
    assert_continuous(f, np.concatenate([x, [0.0, 1.0]]), lipschitz=10 * np.abs(v).max() / net + 1)
    if (v >= 0).all():
        assert not f.may_reverse
        assert np.all(np.diff(f.value(np.linspace(0, 1, 2001))) >= -1e-15)


@pytest.mark.parametrize("name", NON_REVERSING)
@settings(max_examples=examples(4))
@given(data=st.data(), ts=st.lists(st.floats(0.0, 1.0), min_size=2, max_size=50))
def test_timings_that_may_not_reverse_are_monotone(name, data, ts):
    """For every function with may_reverse False (any parameters): t <= t' implies s(t) <= s(t'), and s' >= 0."""
    text = data.draw(named_timings(name))
    f = timing_from_text(text)
    assert not f.may_reverse
    x = np.sort(np.concatenate([np.array(ts), np.linspace(0.0, 1.0, 4001), breakpoints(f)]))
    s = f.value(x)
    assert np.all(np.diff(s) >= -1e-15), f"{text} goes back at t = {x[np.argmin(np.diff(s))]}"
    assert np.all(f.derivative(x[(x > 0) & (x < 1)]) >= -1e-12)


# ============================================================================ rotations
@st.composite
def unit_quaternions(draw):
    """Random unit quaternions, with half turns (w = 0) and near-identity ones over-represented."""
    rng = np.random.default_rng(draw(seeds))
    kind = draw(st.sampled_from(["random", "half-turn", "tiny", "near-half-turn"]))
    axis = unit(rng.normal(size=3))
    if kind == "random":
        return unit(rng.normal(size=4))
    angle = {"half-turn": math.pi, "tiny": 10 ** rng.uniform(-12, -3), "near-half-turn": math.pi - 10 ** rng.uniform(-12, -3)}[kind]
    q = np.concatenate([[math.cos(angle / 2)], math.sin(angle / 2) * axis])
    return q * rng.choice([-1.0, 1.0])


@settings(max_examples=examples(100))
@given(unit_quaternions())
def test_rotation_matrix_and_quaternion_round_trips(q):
    """Half turns and tiny turns included: M -> q -> M gives M back, q -> M is scipy's matrix, and M -> q gives +-q (w >= 0)."""
    want = Rotation.from_quat(q[[1, 2, 3, 0]]).as_matrix()
    np.testing.assert_allclose(matrix_from_quaternion(quaternion_from_matrix(want)), want, atol=1e-14)
    m = matrix_from_quaternion(q)
    np.testing.assert_allclose(m, want, atol=1e-14)
    back = quaternion_from_matrix(m)
    sign = 1.0 if float(np.dot(back, q)) >= 0 else -1.0
    np.testing.assert_allclose(back, sign * q, atol=1e-13)
    assert back[0] >= 0.0
    np.testing.assert_allclose(np.linalg.norm(back), 1.0, atol=1e-15)


@pytest.mark.parametrize("order", EULER_ORDERS)
@settings(max_examples=examples(15))
@given(first=st.floats(-math.pi + 1e-6, math.pi - 1e-6), middle=st.floats(-math.pi / 2 + 1e-4, math.pi / 2 - 1e-4),
       last=st.floats(-math.pi + 1e-6, math.pi - 1e-6))
def test_euler_angles_in_the_principal_range_round_trip(order, first, middle, last):
    """For every order: angles with |middle| < pi/2 and the others in (-pi, pi) come back from scipy's matrix unchanged."""
    seq = order.lower()
    by_role = {seq[0]: first, seq[1]: middle, seq[2]: last}
    e = np.array([by_role["x"], by_role["y"], by_role["z"]])
    m = Rotation.from_euler(seq, [first, middle, last]).as_matrix()
    got = euler_from_matrix(m, order)
    # 1/cos(middle) amplifies rounding of the outer angles near gimbal lock
    np.testing.assert_allclose(got, e, atol=1e-12 / math.cos(middle) + 1e-13)


@pytest.mark.parametrize("order", EULER_ORDERS)
@settings(max_examples=examples(10))
@given(seed=seeds, n=st.integers(2, 40), step=st.floats(0.01, 3.0))
def test_euler_continuous_never_steps_more_than_pi_and_keeps_the_rotations(order, seed, n, step):
    """euler_continuous: every angle moves at most pi per frame, the first frame is kept, the rotations are unchanged."""
    rng = np.random.default_rng(seed)
    rv = np.cumsum(rng.normal(size=(n, 3)) * step, axis=0)  # a random walk of rotations, small or large steps
    m = Rotation.from_rotvec(rv).as_matrix()
    raw = euler_from_matrix(m, order) + 2 * math.pi * rng.integers(-2, 3, size=(n, 3))
    e = euler_continuous(raw, order)
    assert np.all(np.abs(np.diff(e, axis=0)) <= math.pi + 1e-9)
    np.testing.assert_array_equal(e[0], raw[0])
    seq = order.lower()
    back = Rotation.from_euler(seq, np.stack([e[:, "xyz".index(c)] for c in seq], axis=1)).as_matrix()
    np.testing.assert_allclose(back, m, atol=1e-9)


@settings(max_examples=examples(100))
@given(unit_quaternions(), unit_quaternions(), st.floats(0.0, 1.0))
def test_slerp_lies_on_the_great_arc(q0, q1, u):
    """angle(q0, q) + angle(q, q1) = angle(q0, q1) (scipy's rotation angles), q unit and in the plane of q0, q1."""
    q = slerp(q0, q1, u)
    r0, r1, r = (Rotation.from_quat(x[[1, 2, 3, 0]]) for x in (q0, q1, q))
    total = (r0.inv() * r1).magnitude()
    parts = (r0.inv() * r).magnitude() + (r.inv() * r1).magnitude()
    assert parts == pytest.approx(total, abs=1e-9)
    assert (r0.inv() * r).magnitude() == pytest.approx(u * total, abs=1e-9)
    np.testing.assert_allclose(np.linalg.norm(q), 1.0, atol=1e-14)
    basis = np.stack([q0, q1], axis=1)
    coef, *_ = np.linalg.lstsq(basis, q, rcond=None)
    if abs(abs(float(np.dot(q0, q1))) - 1.0) > 1e-6:  # the plane is defined
        np.testing.assert_allclose(basis @ coef, q, atol=1e-9)


# ============================================================================ smoothing
#: Every smoothing method with every end rule it has (None: the method has no choice).
SMOOTHING_RULES = [("average", None), ("bspline", None)] + [("cubic", e) for e in ("keep", "extrapolate", "follow")] + [
    (m, e) for m in ("box", "tent", "gaussian") for e in ("clamp", "reflect", "extrapolate")
]


@st.composite
def smoothing_text(draw, method, ends):
    """The options text of ``method`` with ``ends`` and random parameters."""
    passes = draw(st.integers(1, 3))
    if method == "average":
        return f"average:passes={passes}"
    if method == "cubic":
        return f"cubic:passes={passes},ends={ends}"
    if method == "bspline":
        degree = draw(st.integers(1, 4))
        return f"bspline:degree={degree},points={draw(st.integers(degree + 1, degree + 4))}"
    return f"{method}:passes={passes},width={draw(st.floats(0.3, 4.0)):.4g},ends={ends}"


@pytest.mark.parametrize("method, ends", SMOOTHING_RULES)
@settings(max_examples=examples(8))
@given(data=st.data(), closed=st.booleans(), offsets=st.lists(st.floats(-50, 50), min_size=10, max_size=30), seed=seeds)
def test_smoothing_keeps_straight_lines_straight(method, ends, data, closed, offsets, seed):
    """Every method and end rule: points on a line stay on it; evenly spaced ones on an open line stay put (where the rule is exact for lines)."""
    text = data.draw(smoothing_text(method, ends))
    keeps_linear = ends in (None, "keep", "extrapolate", "follow")  # clamp and reflect bend the ends of a line
    rng = np.random.default_rng(seed)
    direction = unit(rng.normal(size=3))
    base = rng.normal(size=3) * 10
    x = np.array(offsets)
    assume(np.ptp(x) > 1.0)
    if text.startswith("bspline"):
        assume(len(np.unique(x)) > int(text.rsplit("=", 1)[1]) + 1)
    p = base + x[:, None] * direction
    try:
        out = smooth_points(p, text, closed=closed).points - base
    except InvalidParameterError as exc:
        # bspline: a knot span with no data (points bunched up) is refused by name, not fitted
        assume(not (method == "bspline" and exc.parameter == "points"))
        raise
    off_line = out - (out @ direction)[:, None] * direction
    assert np.abs(off_line).max() <= 1e-9 * (1 + np.abs(x).max())
    if keeps_linear and not closed:
        even = base + np.linspace(-20.0, 35.0, len(x))[:, None] * direction
        np.testing.assert_allclose(smooth_points(even, text).points, even, atol=1e-9 * 50)


@pytest.mark.parametrize("method, ends", SMOOTHING_RULES)
@settings(max_examples=examples(6))
@given(data=st.data(), closed=st.booleans(), n=st.integers(12, 40), seed=seeds)
def test_smoothing_is_translation_equivariant(method, ends, data, closed, n, seed):
    """Every method and end rule, open or closed: smooth(p + c) = smooth(p) + c."""
    text = data.draw(smoothing_text(method, ends))
    rng = np.random.default_rng(seed)
    p = np.cumsum(rng.normal(size=(n, 3)), axis=0)
    c = rng.normal(size=3) * 100
    a = smooth_points(p, text, closed=closed).points + c
    b = smooth_points(p + c, text, closed=closed).points
    np.testing.assert_allclose(a, b, atol=1e-9 * (1 + np.abs(p + c).max()))


# ============================================================================ B-splines, NURBS
@settings(max_examples=examples(60))
@given(st.integers(1, 5), st.integers(0, 5), seeds, st.booleans(), st.booleans(), st.booleans())
def test_bspline_and_nurbs_pieces_stay_in_their_local_convex_hull(degree, extra, seed, rational, repeated, uniform):
    """Any degree, knots and positive weights: the curve over knot span j lies in the hull of control points j-d .. j."""
    rng = np.random.default_rng(seed)
    n = degree + 1 + extra
    ctrl = rng.normal(size=(n, 3)) * 5
    knots = np.arange(n + degree + 1, dtype=float) if uniform else _clamped_knots(rng, n, degree, repeated)
    weights = rng.uniform(0.1, 10.0, n) if rational else None
    path = BSplinePath(ctrl, knots, degree, weights)
    spans = [j for j in range(degree, n) if knots[j + 1] > knots[j]]
    assert path.n_segments == len(spans)
    for i, j in enumerate(spans):
        for frac in np.linspace(0.0, 1.0, 9):
            x = path.evaluate(i + frac * (1 - 1e-15))
            assert in_convex_hull(ctrl[j - degree : j + 1], x), (i, j, frac)


@settings(max_examples=examples(60))
@given(st.integers(2, 8), st.integers(2, 6), seeds, st.booleans(), st.booleans(), st.booleans(), st.booleans())
def test_blender_nurbs_stay_in_the_convex_hull_of_their_points(n, order, seed, cyclic, endpoint, bezier, rational):
    """Every Blender knot option (cyclic, endpoint, Bézier) and weights: every point of the curve is in the control points' hull."""
    assume(check_blender_nurbs(n, order, cyclic, endpoint, bezier) is None)
    rng = np.random.default_rng(seed)
    pts = rng.normal(size=(n, 3)) * 5
    w = rng.uniform(0.1, 10.0, n) if rational else np.ones(n)
    path = blender_nurbs(pts, w, order, cyclic, endpoint, bezier)
    for u in np.linspace(0.0, path.n_segments, 6 * path.n_segments + 1):
        assert in_convex_hull(pts, path.evaluate(u)), u


# ============================================================================ every path type
@pytest.mark.parametrize("kind", PATH_KINDS)
@settings(max_examples=examples(12))
@given(data=st.data(), seed=seeds,
       fractions=st.lists(st.one_of(st.just(0.0), st.floats(1e-9, 1.0)), min_size=1, max_size=8))  # tiny u: see below
def test_transformed_paths_are_the_transformed_curves(kind, data, seed, fractions):
    """Any path type and any invertible affine map M: M(P)(u) = M P(u), and its derivatives are the linear part times P^(n)(u)."""
    path, _ = data.draw(any_paths(kind))
    rng = np.random.default_rng(seed)
    a = rng.normal(size=(3, 3)) * 2
    assume(abs(np.linalg.det(a)) > 0.1)
    matrix = np.eye(4)
    matrix[:3, :3] = a
    matrix[:3, 3] = rng.normal(size=3) * 10
    moved = path.transformed(matrix)
    assert type(moved) is type(path)
    assert moved.n_segments == path.n_segments
    u = np.array(fractions) * path.n_segments
    scale = 1 + np.abs(path.evaluate(u)).max()
    np.testing.assert_allclose(moved.evaluate(u), path.evaluate(u) @ a.T + matrix[:3, 3], rtol=0, atol=1e-9 * scale * 10)
    for order in (1, 2):
        d = path.evaluate(u, order)
        np.testing.assert_allclose(moved.evaluate(u, order), d @ a.T, rtol=0, atol=1e-8 * (1 + np.abs(d).max()) * 10)
    assert ArcLength(moved).length > 0


def check_finite_and_continuous_near_joints(path, offset, n):
    m = path.n_segments
    joints = np.arange(m, dtype=float)  # each piece's start, approached from inside the piece
    # the drawn offset and a ladder through the whole range of doubles, subnormals included
    offsets = np.concatenate([[offset], 10.0 ** -np.arange(1.0, 324.0), [5e-324]])
    grid = (joints[:, None] + np.linspace(0.0, 1.0, 65)[None, :]).ravel()
    bound = 10.0 * np.linalg.norm(path.evaluate(np.minimum(grid, m), n + 1), axis=-1).max()
    at = path.evaluate(joints, n)
    near = path.evaluate(joints[None, :] + offsets[:, None], n)  # (offsets, joints, 3)
    bad = ~np.isfinite(near).all(axis=(1, 2))
    assert not bad.any(), f"P^({n}) not finite at u = j + {offsets[bad][0]!r}"
    # |P^(n)(j + d) - P^(n)(j)| <= d max |P^(n+1)| on the piece (sampled, with a safety factor)
    gap = np.linalg.norm(near - at[None], axis=-1).max(axis=1)
    assert np.all(gap <= bound * offsets + 1e-9 * (1 + np.abs(at).max()))


@pytest.mark.parametrize("kind", [k for k in PATH_KINDS if k != "lagrange-barycentric"])
@settings(max_examples=examples(15))
@given(data=st.data(), n=st.sampled_from([0, 1, 2]), offset=st.floats(0.0, 1e-3))
def test_paths_are_finite_and_continuous_just_inside_every_piece(kind, data, offset, n):
    """Any path type: P^(n)(j + d) is finite and within Lipschitz reach of P^(n)(j) for every joint j and tiny d >= 0."""
    path, _ = data.draw(any_paths(kind))
    check_finite_and_continuous_near_joints(path, offset, n)


@pytest.mark.filterwarnings("ignore:overflow:RuntimeWarning")
@settings(max_examples=examples(15))
@given(data=st.data(), n=st.sampled_from([0, 1, 2]), offset=st.floats(0.0, 1e-3))
def test_lagrange_paths_are_finite_and_continuous_just_inside_every_piece(data, offset, n):
    """The same for Lagrange paths through 5 to 8 points (the barycentric form): P^(n)(j + d) finite and close to P^(n)(j)."""
    path, _ = data.draw(any_paths("lagrange-barycentric"))
    check_finite_and_continuous_near_joints(path, offset, n)
