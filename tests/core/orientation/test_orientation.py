"""Orientation along a path: Frenet and rotation-minimising frames, cameras, banking.

References are independent of the code under test: the closed-form Frenet frame and
rotation-minimising frame of a helix (``analytic``), the rotation-minimising frame of
any curve integrated as the ODE ``r' = -(r · T') T`` with ``scipy.integrate.solve_ivp``,
torsion ``(P' × P'') · P''' / |P' × P''|²`` from de Casteljau derivatives, points at an
arc length found with ``scipy.integrate.quad`` of the speed (``reference``), the bank
angle ``atan(v² κ / g)`` written out for a circle of known radius and speed, and twist
rates measured by central differences of the frames.
"""

from __future__ import annotations

import math

import analytic
import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from scipy import integrate

from pathglide.core.arclength import ArcLength
from pathglide.core.errors import InvalidParameterError
from pathglide.core.motion.sampling import MotionSpec, sample
from pathglide.core.orientation import METHODS, ORIENTATIONS, Orientation, OrientationInputs
from pathglide.core.orientation.frenet import frenet_frames
from pathglide.core.orientation.rmf import grid_size, rmf_normals
from pathglide.core.orientation.roll import bank_angles
from pathglide.core.orientation.tangents import curvature_vectors, path_tangents
from pathglide.core.orientation.targets import look_ahead_points, points_along, points_at_fraction
from pathglide.core.paths.bezier import BezierPath
from pathglide.core.paths.families import catmull_rom
from pathglide.core.rotations.frames import AXES
from pathglide.core.timing import Constant

import reference as ref

AXIS_PAIRS = [(f, u) for f in AXES for u in AXES if AXES[f][0] != AXES[u][0]]
Z = np.array([0.0, 0.0, 1.0])
#: Non-planar points for closed and open test curves.
KNOTS = np.array([[0, 0, 0], [4, 1, 2], [6, 5, -1], [3, 8, 3], [-2, 6, 1], [-3, 2, -2]], dtype=float)


def unit(v):
    v = np.asarray(v, float)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def dot(a, b):
    return np.einsum("...i,...i->...", a, b)


def messages(motion, level=None):
    return [m.text for m in motion.messages if level is None or m.level == level]


def frame_inputs(table, s):
    """Parameters, positions and unit tangents at arc lengths s, from the path itself."""
    u = table.u_of_s(s)
    return u, table.path.evaluate(u), unit(table.path.evaluate(u, 1))


def assert_rotations(rot, atol=1e-12):
    assert np.all(np.isfinite(rot))
    np.testing.assert_allclose(np.swapaxes(rot, -1, -2) @ rot, np.broadcast_to(np.eye(3), rot.shape), atol=atol)
    np.testing.assert_allclose(np.linalg.det(rot), 1.0, atol=atol)


# ------------------------------------------------------------------ de Casteljau references
def bezier_derivative(path: BezierPath, u: float, order: int) -> np.ndarray:
    """order-th derivative of a Bézier chain at u, by de Casteljau on the hodographs."""
    m = path.n_segments
    i = min(int(math.floor(u)), m - 1)
    c = np.asarray(path.control[i], float)
    for _ in range(order):
        c = (len(c) - 1) * np.diff(c, axis=0)
    return ref.de_casteljau(c, u - i)


def torsion(path: BezierPath, u: float) -> float:
    d1, d2, d3 = (bezier_derivative(path, u, k) for k in (1, 2, 3))
    c = np.cross(d1, d2)
    return float(c @ d3 / (c @ c))


def rmf_by_ode(path: BezierPath, r0: np.ndarray, at_u: np.ndarray | None = None):
    """Integrate r' = -(r · dT/du) T piece by piece; r at the end and at ``at_u``."""
    def rhs(u, r):
        p1, p2 = bezier_derivative(path, u, 1), bezier_derivative(path, u, 2)
        sp = np.linalg.norm(p1)
        t = p1 / sp
        dt = (p2 * sp * sp - p1 * (p1 @ p2)) / sp**3
        return -(r @ dt) * t

    r = np.array(r0, float)
    at_u = np.array([] if at_u is None else at_u, float)
    out = np.zeros((len(at_u), 3))
    for i in range(path.n_segments):
        sol = integrate.solve_ivp(rhs, (i, i + 1), r, method="DOP853", rtol=1e-12, atol=1e-13, dense_output=True)
        inside = (at_u >= i) & (at_u <= i + 1)
        if inside.any():
            out[inside] = sol.sol(at_u[inside]).T
        r = sol.y[:, -1]
    return r, out


def s_curve_path() -> BezierPath:
    return BezierPath.from_spline(ref.S_CURVE_POINTS, ref.S_CURVE_LEFT, ref.S_CURVE_RIGHT)


# ------------------------------------------------------------------ helix: closed forms
HELIX = analytic.Helix(a=2.0, b=0.5, turns=3)


def test_helix_table_and_tangents_and_curvature_match_closed_forms():
    table = ArcLength(HELIX)
    assert table.length == pytest.approx(HELIX.length, rel=1e-12)
    s = np.linspace(0.0, HELIX.length, 181)
    u, _, _ = frame_inputs(table, s)
    t_ref, n_ref, _ = HELIX.frenet(s)
    tangent, ok = path_tangents(HELIX, u, table.length)
    assert ok.all()
    np.testing.assert_allclose(tangent, t_ref, atol=1e-12)
    np.testing.assert_allclose(curvature_vectors(HELIX, u), HELIX.curvature * n_ref, atol=1e-12)


def test_frenet_frame_of_a_helix():
    table = ArcLength(HELIX)
    s = np.linspace(0.0, HELIX.length, 181)
    u = table.u_of_s(s)
    t_ref, n_ref, b_ref = HELIX.frenet(s)
    ff = frenet_frames(t_ref, HELIX.evaluate(u, 1), HELIX.evaluate(u, 2), s, table.length)
    assert ff.defined.all() and ff.flips.size == 0
    np.testing.assert_allclose(ff.normal, n_ref, atol=1e-9)
    np.testing.assert_allclose(ff.binormal, b_ref, atol=1e-9)
    np.testing.assert_allclose(ff.up, -n_ref, atol=1e-9)


def test_frenet_orientation_of_a_helix_through_sample():
    # +Y forward along T, +Z up along v = -N (away from the axis), +X = Y × Z = -B.
    frames = 97
    motion = sample(HELIX, MotionSpec(1, frames, timing=Constant(), orientation="frenet"))
    s = np.linspace(0.0, HELIX.length, frames)
    t_ref, n_ref, b_ref = HELIX.frenet(s)
    rot = motion.rotations
    np.testing.assert_allclose(rot[:, :, 1], t_ref, atol=1e-8)
    np.testing.assert_allclose(rot[:, :, 2], -n_ref, atol=1e-8)
    np.testing.assert_allclose(rot[:, :, 0], -b_ref, atol=1e-8)
    assert not messages(motion)


@pytest.mark.parametrize("hint", [(0.0, 0.0, 1.0), (1.0, 0.3, -0.2), (0.0, -1.0, 0.0)])
def test_rmf_of_a_helix_is_the_closed_form(hint):
    # r(s) = cos φ N + sin φ B, φ = φ0 - τ s, φ0 from the hint at s = 0.
    table = ArcLength(HELIX)
    s = np.concatenate([np.linspace(0.0, HELIX.length, 157), np.random.default_rng(1).uniform(0, HELIX.length, 40)])
    t_ref, n_ref, b_ref = HELIX.frenet(s)
    u = table.u_of_s(s)
    h = np.asarray(hint)
    r0 = h - (h @ t_ref[0]) * t_ref[0]
    phi0 = math.atan2(r0 @ b_ref[0], r0 @ n_ref[0])
    r, twist = rmf_normals(table, s, HELIX.evaluate(u), t_ref, h)
    assert twist == 0.0
    np.testing.assert_allclose(r, HELIX.rmf(s, phi0), atol=1e-8)
    if hint == (0.0, 0.0, 1.0):
        assert phi0 == pytest.approx(math.pi / 2)  # r(0) = B(0), written out in analytic.py


def test_rmf_error_falls_as_the_fourth_power_of_the_grid_step():
    table = ArcLength(HELIX)
    s = np.linspace(0.0, HELIX.length, 101)
    t_ref, _, _ = HELIX.frenet(s)
    want = HELIX.rmf(s, math.pi / 2)
    errors = []
    for nodes in (129, 257, 513):
        r, _ = rmf_normals(table, s, HELIX.evaluate(table.u_of_s(s)), t_ref, Z, nodes=nodes)
        errors.append(np.abs(r - want).max())
    ratios = np.array(errors[:-1]) / np.array(errors[1:])
    assert np.all((ratios > 12) & (ratios < 20)), ratios  # 2⁴ = 16


def test_rmf_of_a_rotated_helix_through_sample():
    # Moved off the axes the closed form moves with it; up hint is the moved +Z.
    angle = 0.7
    m = np.eye(4)
    m[:3, :3] = np.array([[1, 0, 0], [0, math.cos(angle), -math.sin(angle)], [0, math.sin(angle), math.cos(angle)]])
    m[:3, 3] = (5.0, -2.0, 1.0)
    helix = HELIX.transformed(m)
    frames = 121
    spec = MotionSpec(1, frames, timing=Constant(), orientation="rmf", world_up=tuple(m[:3, 2]))
    motion = sample(helix, spec)
    s = np.linspace(0.0, HELIX.length, frames)
    want_up = HELIX.rmf(s, math.pi / 2) @ m[:3, :3].T
    want_fwd = HELIX.frenet(s)[0] @ m[:3, :3].T
    np.testing.assert_allclose(motion.rotations[:, :, 1], want_fwd, atol=1e-9)
    np.testing.assert_allclose(motion.rotations[:, :, 2], want_up, atol=1e-8)


# ------------------------------------------------------------------ RMF: no twist
def planar_paths():
    pts = np.array([[0, 0, 0], [3, 2, 0], [5, -1, 0], [8, 1, 0], [7, 5, 0], [2, 6, 0]], float)
    left = pts + np.array([[-1, 0.5, 0], [-1, -1, 0], [-1, -0.5, 0], [-0.5, -1.5, 0], [1.5, -1, 0], [1, 0.2, 0]])
    right = 2 * pts - left
    return [BezierPath.from_spline(pts, left, right), catmull_rom(pts), catmull_rom(pts, cyclic=True)]


@pytest.mark.parametrize("path", planar_paths(), ids=["bezier", "catmull-rom", "closed-catmull-rom"])
def test_rmf_of_a_planar_curve_keeps_plane_normal_up(path):
    table = ArcLength(path)
    s = np.linspace(0.0, table.length, 301)
    _, pos, tan = frame_inputs(table, s)
    r, twist = rmf_normals(table, s, pos, tan, Z)
    np.testing.assert_allclose(r, np.broadcast_to(Z, r.shape), atol=1e-12)
    assert twist == pytest.approx(0.0, abs=1e-12)
    # a tilted hint keeps its angle to the plane's normal (the frame only turns about Z)
    hint = unit([1.0, -0.5, 0.8])
    r, _ = rmf_normals(table, s, pos, tan, hint)
    np.testing.assert_allclose(r @ Z, np.full(len(s), r[0] @ Z), atol=1e-10)
    np.testing.assert_allclose(dot(r, tan), 0.0, atol=1e-13)
    motion = sample(path, MotionSpec(1, 60, orientation="rmf"))
    np.testing.assert_allclose(motion.rotations[:, :, 2], np.broadcast_to(Z, (60, 3)), atol=1e-12)


def _twist_rates(table, s, h, frame):
    """Central-difference rate of turn about the tangent of (T, r, T × r), per unit length."""
    r_minus, r_plus = frame(table, s - h), frame(table, s + h)
    _, _, tan = frame_inputs(table, s)
    r = frame(table, s)
    return dot((r_plus - r_minus) / (2 * h), np.cross(tan, r))


def _rmf(table, s):
    _, pos, tan = frame_inputs(table, s)
    return rmf_normals(table, s, pos, tan, Z)[0]


def _frenet_normal(table, s):
    u, _, tan = frame_inputs(table, s)
    return frenet_frames(tan, table.path.evaluate(u, 1), table.path.evaluate(u, 2), s, table.length).normal


def test_rmf_has_no_twist_rate_on_a_space_curve_while_frenet_turns_at_the_torsion():
    path = catmull_rom(KNOTS)
    table = ArcLength(path)
    nodes = grid_size(path.n_segments)
    hg = table.length / (nodes - 1)
    k = np.random.default_rng(0).integers(1, nodes - 2, size=25)
    s = (k + 0.5) * hg  # mid-cell: the stencil stays within one cell of the grid
    rates = [np.abs(_twist_rates(table, s, h, _rmf)).max() for h in (hg / 4, hg / 8, hg / 16)]
    assert rates[0] < 0.5 * (hg / 4) ** 2
    assert 3.0 < rates[0] / rates[1] < 5.0 and 3.0 < rates[1] / rates[2] < 5.0  # O(h²): the difference's own error
    # The same measurement of the Frenet frame gives the torsion (so it can fail).
    tau = np.array([torsion(path, u) for u in table.u_of_s(s)])
    assert np.abs(tau).max() > 0.2
    np.testing.assert_allclose(_twist_rates(table, s, hg / 16, _frenet_normal), tau, rtol=1e-4, atol=1e-6)


def test_rmf_matches_the_integrated_rotation_minimising_ode():
    path = catmull_rom(KNOTS)
    table = ArcLength(path)
    s = np.linspace(0.0, table.length, 41)
    u, pos, tan = frame_inputs(table, s)
    r0 = Z - (Z @ tan[0]) * tan[0]
    _, want = rmf_by_ode(path, unit(r0), u)
    r, twist = rmf_normals(table, s, pos, tan, Z)
    assert twist == 0.0
    # The default grid (1025 nodes) is within 1e-7; the curvature jumps at the
    # Catmull-Rom joints (C1 only), so refining converges a little slower than h⁴.
    np.testing.assert_allclose(r, want, atol=1e-7)
    fine, _ = rmf_normals(table, s, pos, tan, Z, nodes=4097)
    np.testing.assert_allclose(fine, want, atol=1e-9)


# ------------------------------------------------------------------ closed paths
def rmf_by_ode_from(path: BezierPath, r0: np.ndarray, first: int, at_u: np.ndarray):
    """Integrate r' = -(r · dT/du) T once round a closed path from the joint ``u = first``;
    r at the end (back at ``first``) and at ``at_u`` (each on its way round)."""
    def rhs(u, r):
        p1, p2 = bezier_derivative(path, u, 1), bezier_derivative(path, u, 2)
        sp = np.linalg.norm(p1)
        return -(r @ ((p2 * sp * sp - p1 * (p1 @ p2)) / sp**3)) * (p1 / sp)

    m = path.n_segments
    r, out = np.array(r0, float), np.zeros((len(at_u), 3))
    for i in [*range(first, m), *range(first)]:
        sol = integrate.solve_ivp(rhs, (i, i + 1), r, method="DOP853", rtol=1e-12, atol=1e-13, dense_output=True)
        inside = ((at_u >= i) & (at_u < i + 1)) | ((at_u == m) & (i == m - 1))
        if inside.any():
            out[inside] = sol.sol(at_u[inside]).T
        r = sol.y[:, -1]
    return r, out


def test_a_closed_rmf_starts_at_its_seam_and_spreads_the_twist_from_there():
    path = catmull_rom(KNOTS, cyclic=True)
    table = ArcLength(path)
    length = table.length
    j = 2  # the seam at a joint, so the reference integrates whole pieces
    at = float(table.s_of_u(np.array([float(j)]))[0])
    s = np.linspace(0.0, length, 61)
    u, pos, tan = frame_inputs(table, s)
    r, twist = rmf_normals(table, s, pos, tan, Z, seam=at / length)
    t_seam = path_tangents(path, np.array([float(j)]), 1.0)[0][0]
    r0 = unit(Z - (Z @ t_seam) * t_seam)
    r_end, r_open = rmf_by_ode_from(path, r0, j, u)
    want_twist = math.atan2(np.cross(r0, r_end) @ t_seam, r0 @ r_end)
    assert twist == pytest.approx(want_twist, abs=1e-8)
    d = np.mod(s - at, length)
    angle = -want_twist * d / length
    closed = np.cos(angle)[:, None] * r_open + np.sin(angle)[:, None] * np.cross(tan, r_open)
    np.testing.assert_allclose(r, closed, atol=1e-7)
    np.testing.assert_allclose(r[0], r[-1], atol=1e-12)  # no seam at the path's own start
    # The seam is where the frame starts from the up reference, made orthogonal.
    at_seam, _ = rmf_normals(table, np.array([at]), path.evaluate(np.array([float(j)])), t_seam[None], Z, seam=at / length)
    np.testing.assert_allclose(at_seam[0], r0, atol=1e-12)
    # Seam 0 is the default; on an open path the seam does nothing.
    np.testing.assert_array_equal(rmf_normals(table, s, pos, tan, Z, seam=0.0)[0], rmf_normals(table, s, pos, tan, Z)[0])
    open_path = catmull_rom(KNOTS)
    open_table = ArcLength(open_path)
    so = np.linspace(0.0, open_table.length, 21)
    _, po, to = frame_inputs(open_table, so)
    np.testing.assert_array_equal(rmf_normals(open_table, so, po, to, Z, seam=0.4)[0],
                                  rmf_normals(open_table, so, po, to, Z)[0])
    for bad in (-0.1, 1.0, float("nan")):
        with pytest.raises(InvalidParameterError, match="`seam`"):
            rmf_normals(table, s, pos, tan, Z, seam=bad)
    with pytest.raises(InvalidParameterError, match="`seam`"):
        Orientation("rmf", seam=1.5)
    assert Orientation.from_text("rmf:seam=0.25").to_text() == "rmf:seam=0.25"


def test_closed_rmf_closes_and_reports_the_open_frames_twist():
    path = catmull_rom(KNOTS, cyclic=True)
    table = ArcLength(path)
    length = table.length
    s = np.linspace(0.0, length, 61)
    u, pos, tan = frame_inputs(table, s)
    np.testing.assert_allclose(tan[0], tan[-1], atol=1e-12)
    r, twist = rmf_normals(table, s, pos, tan, Z)
    np.testing.assert_allclose(r[0], r[-1], atol=1e-12)  # closure
    # The un-closed frame, integrated once round, comes back turned by the twist.
    r0 = unit(Z - (Z @ tan[0]) * tan[0])
    r_end, r_open = rmf_by_ode(path, r0, u)
    want_twist = math.atan2(np.cross(r0, r_end) @ tan[0], r0 @ r_end)
    assert abs(want_twist) > 0.05
    assert twist == pytest.approx(want_twist, abs=1e-8)
    # ... and the closed frame is the open one turned back by the fraction travelled.
    angle = -want_twist * s / length
    closed = np.cos(angle)[:, None] * r_open + np.sin(angle)[:, None] * np.cross(tan, r_open)
    np.testing.assert_allclose(r, closed, atol=1e-7)
    motion = sample(path, MotionSpec(1, 50, timing=Constant(), orientation="rmf"))
    np.testing.assert_allclose(motion.rotations[0], motion.rotations[-1], atol=1e-12)
    assert any(f"{np.degrees(want_twist):.3g}° per loop" in t for t in messages(motion, "INFO"))


def test_closed_planar_and_untwisted_loops_report_nothing():
    motion = sample(analytic.circle(4.0), MotionSpec(1, 30, timing=Constant(), orientation="rmf"))
    assert not messages(motion)
    np.testing.assert_allclose(motion.rotations[:, :, 2], np.broadcast_to(Z, (30, 3)), atol=1e-12)


# ------------------------------------------------------------------ every method: rotations
def orientation_for(method: str, bank: float = 0.0, roll: float = 0.0) -> Orientation:
    if method == "keys":
        keys = ((1.0, 1.0, 0.0, 0.0, 0.0), (12.0, 0.0, 0.6, 0.0, 0.8), (24.0, 0.5, 0.5, -0.5, 0.5))
        return Orientation(method="keys", keys=keys, bank=bank, roll=roll)
    if method == "frenet":
        bank = 0.0  # Frenet takes no bank (its up is already square to the turn)
    return Orientation(method=method, bank=bank, roll=roll)


@settings(max_examples=50, deadline=None)
@given(
    points=arrays(np.float64, st.tuples(st.integers(2, 6), st.just(3)), elements=st.floats(-10, 10, width=64)),
    axes=st.sampled_from(AXIS_PAIRS),
    method=st.sampled_from(METHODS),
    bank=st.sampled_from([0.0, 1.0, -0.5]),
    roll=st.floats(-180, 180),
    cyclic=st.booleans(),
)
def test_every_method_gives_right_handed_orthonormal_rotations(points, axes, method, bank, roll, cyclic):
    assume(not cyclic or len(points) >= 3)
    chords = np.diff(np.concatenate([points, points[:1]]) if cyclic else points, axis=0)
    assume(np.linalg.norm(chords, axis=1).min() > 0.05 and np.ptp(points, axis=0).max() > 1.0)
    path = catmull_rom(points, cyclic=cyclic)
    spec = MotionSpec(1, 24, timing=Constant(), orientation=orientation_for(method, bank, roll),
                      forward_axis=axes[0], up_axis=axes[1])
    motion = sample(path, spec, look_at=(0.0, 0.0, 25.0))
    assert_rotations(motion.rotations, 1e-10)
    assert np.all(np.isfinite(motion.quaternions))
    np.testing.assert_allclose(np.linalg.norm(motion.quaternions, axis=1), 1.0, atol=1e-12)


@pytest.mark.parametrize("method", METHODS)
def test_every_axis_pair_sends_forward_and_up_where_the_method_says(method):
    # Whatever the local axes, the world directions are the same: the matrices differ
    # only by which column carries them.
    path = catmull_rom(KNOTS)
    base = sample(path, MotionSpec(1, 20, timing=Constant(), orientation=orientation_for(method)), look_at=(1, 2, 20))
    fwd, up = base.rotations[:, :, 1], base.rotations[:, :, 2]
    for f, u in AXIS_PAIRS:
        spec = MotionSpec(1, 20, timing=Constant(), orientation=orientation_for(method), forward_axis=f, up_axis=u)
        rot = sample(path, spec, look_at=(1, 2, 20)).rotations
        assert_rotations(rot)
        (fi, fs), (ui, us) = AXES[f], AXES[u]
        if method == "keys":  # keys are world rotations: the axes do not move them
            np.testing.assert_allclose(rot, base.rotations, atol=1e-12)
        else:
            np.testing.assert_allclose(rot[:, :, fi] * fs, fwd, atol=1e-12)
            np.testing.assert_allclose(rot[:, :, ui] * us, up, atol=1e-12)


# ------------------------------------------------------------------ cameras
def test_camera_look_at_a_point():
    path = s_curve_path()
    target = np.array([10.0, 0.0, 5.0])
    motion = sample(path, MotionSpec(1, 30, orientation="look-at", forward_axis="-Z", up_axis="+Y"), look_at=target)
    view = target - motion.positions
    np.testing.assert_allclose(-motion.rotations[:, :, 2], unit(view), atol=1e-12)
    # +Y is world up made orthogonal to the view
    up = Z - dot(unit(view), Z)[:, None] * unit(view)
    np.testing.assert_allclose(motion.rotations[:, :, 1], unit(up), atol=1e-12)
    assert_rotations(motion.rotations)


def test_camera_looks_at_a_point_travelling_another_curve():
    # along=true: the target is at the object's fraction of the other curve's length; on
    # a polyline that point is a linear interpolation by hand.
    corners = np.array([[0.0, 20, 0], [10, 20, 0], [10, 30, 4]])
    chord = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(corners, axis=0), axis=1))])
    other = ArcLength(BezierPath.from_polyline(corners))
    path = s_curve_path()
    spec = MotionSpec(1, 25, timing=Constant(), orientation="look-at:along=true", forward_axis="-Z", up_axis="+Y")
    motion = sample(path, spec, inputs=OrientationInputs(look_at_path=other))
    frac = np.linspace(0.0, 1.0, 25)
    target = np.stack([np.interp(frac * chord[-1], chord, corners[:, k]) for k in range(3)], axis=1)
    np.testing.assert_allclose(points_at_fraction(other, frac), target, atol=1e-9)
    np.testing.assert_allclose(-motion.rotations[:, :, 2], unit(target - motion.positions), atol=1e-9)


class QuadPoints:
    """Points of the S-curve at arc lengths from quad of the speed, continued past the end."""

    def __init__(self):
        self.segs = ref.s_curve_segments()
        self.length = ref.S_CURVE_LENGTH
        last = self.segs[-1]
        self.end_tangent = unit(ref.derivative(last, 1.0))
        self.start_tangent = unit(ref.derivative(self.segs[0], 0.0))

    def __call__(self, s: float) -> np.ndarray:
        if s > self.length:
            return ref.point(self.segs, 3.0) + (s - self.length) * self.end_tangent
        if s < 0:
            return ref.point(self.segs, 0.0) + s * self.start_tangent
        return ref.point(self.segs, ref.u_at_length(self.segs, s))


def test_look_ahead_points_at_the_path_ahead_and_past_the_end():
    at = QuadPoints()
    frames = 9
    spec = MotionSpec(1, frames, timing=Constant(), orientation="look-ahead:ahead=3", forward_axis="-Z", up_axis="+Y")
    motion = sample(s_curve_path(), spec)
    s = np.linspace(0.0, at.length, frames)
    here = np.array([at(x) for x in s])
    np.testing.assert_allclose(motion.positions, here, atol=1e-8)
    ahead = np.array([at(x + 3.0) for x in s])
    np.testing.assert_allclose(-motion.rotations[:, :, 2], unit(ahead - here), atol=1e-8)
    np.testing.assert_allclose(motion.targets, ahead, atol=1e-8)  # the centre of interest Show Motion draws
    # on the last frame the point ahead is 3 units along the end tangent
    np.testing.assert_allclose(-motion.rotations[-1, :, 2], at.end_tangent, atol=1e-12)


@pytest.mark.parametrize("text, offsets", [
    ("look-ahead:ahead=2,points=4,spacing=0.5", [2.0, 2.5, 3.0, 3.5]),
    ("look-ahead:ahead=4,points=3", [4.0, 4 + 4 / 3, 4 + 8 / 3]),  # spacing defaults to ahead / points
])
def test_look_ahead_averages_its_points(text, offsets):
    at = QuadPoints()
    frames = 7
    spec = MotionSpec(1, frames, timing=Constant(), orientation=text, forward_axis="-Z", up_axis="+Y")
    motion = sample(s_curve_path(), spec)
    s = np.linspace(0.0, at.length, frames)
    target = np.array([np.mean([at(x + d) for d in offsets], axis=0) for x in s])
    np.testing.assert_allclose(-motion.rotations[:, :, 2], unit(target - motion.positions), atol=1e-8)
    np.testing.assert_allclose(motion.targets, target, atol=1e-8)
    table = ArcLength(s_curve_path())
    spacing = offsets[1] - offsets[0]
    np.testing.assert_allclose(look_ahead_points(table, s, offsets[0], len(offsets), spacing), target, atol=1e-8)


@pytest.mark.parametrize("text", ["tangent", "frenet", "rmf:bank=1", "fixed-up"])
def test_methods_without_a_centre_of_interest_give_no_targets(text):
    motion = sample(s_curve_path(), MotionSpec(1, 5, orientation=Orientation.from_text(text)))
    assert motion.targets.shape == (0, 3)


def test_a_fixed_look_at_point_is_the_target_on_every_frame():
    spec = MotionSpec(1, 6, orientation=Orientation("look-at"), forward_axis="-Z", up_axis="+Y")
    motion = sample(s_curve_path(), spec, look_at=[2.0, -3.0, 1.0])
    np.testing.assert_array_equal(motion.targets, np.tile([2.0, -3.0, 1.0], (6, 1)))


def test_points_along_wraps_closed_paths_and_extends_open_ones():
    corners = np.array([[0.0, 0, 0], [3, 0, 0], [3, 4, 0]])
    open_table = ArcLength(BezierPath.from_polyline(corners))
    np.testing.assert_allclose(
        points_along(open_table, np.array([-2.0, 0.0, 1.5, 5.0, 7.0, 10.0])),
        [[-2, 0, 0], [0, 0, 0], [1.5, 0, 0], [3, 2, 0], [3, 4, 0], [3, 7, 0]], atol=1e-12,
    )
    closed = ArcLength(BezierPath.from_polyline(corners, cyclic=True))  # perimeter 12
    np.testing.assert_allclose(points_along(closed, np.array([13.5, -1.0])), [[1.5, 0, 0], [0.6, 0.8, 0]], atol=1e-12)
    np.testing.assert_allclose(points_at_fraction(open_table, np.array([-1.0, 0.5, 2.0])),
                               [[0, 0, 0], [3, 0.5, 0], [3, 4, 0]], atol=1e-12)


# ------------------------------------------------------------------ banking
RADIUS, FRAMES, FPS, G = 10.0, 241, 24.0, 9.81
SPEED = 2 * math.pi * RADIUS / ((FRAMES - 1) / FPS)  # one lap at constant speed


def bank_on_circle(text):
    """Signed tilt of the up axis towards the centre of a left-turning circle, and the motion."""
    motion = sample(analytic.circle(RADIUS), MotionSpec(1, FRAMES, timing=Constant(), orientation=text, fps=FPS))
    up = motion.rotations[:, :, 2]
    inward = -motion.positions / RADIUS
    return np.arctan2(dot(up, inward), up[:, 2]), motion


@pytest.mark.parametrize("method", ["tangent", "rmf", "fixed-up"])
def test_banking_tilts_into_a_left_turn_by_the_coordinated_turn_angle(method):
    want = math.atan(SPEED**2 / (RADIUS * G))  # 21.9°: v² κ / g with κ = 1/R
    assert 0.3 < want < 0.5
    tilt, motion = bank_on_circle(f"{method}:bank=1")
    np.testing.assert_allclose(tilt, want, atol=1e-9)
    np.testing.assert_allclose(motion.roll, -want, atol=1e-9)  # right-handed about forward
    np.testing.assert_allclose(motion.rotations[:, :, 1], unit(np.cross(Z, motion.positions)), atol=1e-12)
    assert any("Banking reaches 21.9°" in t for t in messages(motion, "INFO"))
    assert_rotations(motion.rotations)


def test_banking_scale_sign_and_gravity():
    base = SPEED**2 / (RADIUS * G)
    tilt, _ = bank_on_circle("tangent:bank=-1")
    np.testing.assert_allclose(tilt, -math.atan(base), atol=1e-9)  # away from the turn
    tilt, _ = bank_on_circle("tangent:bank=0.5,gravity=4.905")
    np.testing.assert_allclose(tilt, 0.5 * math.atan(2 * base), atol=1e-9)  # scale multiplies the angle


def test_bank_limit_caps_the_angle():
    tilt, motion = bank_on_circle("rmf:bank=1,bank_limit=10")
    np.testing.assert_allclose(tilt, math.radians(10), atol=1e-12)
    assert any("limited to 10°" in t for t in messages(motion))


def test_smoothed_banking_stays_within_its_limit_and_spreads_the_change():
    path = analytic.SCurve(5.0)  # left half circle then right half circle
    frames, fps = 241, 24.0
    speed = path.length / ((frames - 1) / fps)
    want = math.atan(speed**2 / (5.0 * G))
    limit = math.degrees(want) * 0.7
    text = f"tangent:bank=1,bank_limit={limit}"
    raw = sample(path, MotionSpec(1, frames, timing=Constant(), fps=fps, orientation=text + ",bank_rate=0"))
    smooth = sample(path, MotionSpec(1, frames, timing=Constant(), fps=fps, orientation=text + ",bank_smooth=6"))
    by_default = sample(path, MotionSpec(1, frames, timing=Constant(), fps=fps, orientation=text))
    for motion in (raw, smooth, by_default):
        assert np.abs(motion.roll).max() <= math.radians(limit) + 1e-12
        # far from the joint (frame 121) both are at the limit, left (negative roll) then right
        np.testing.assert_allclose(motion.roll[:90], -math.radians(limit), atol=1e-12)
        np.testing.assert_allclose(motion.roll[-90:], math.radians(limit), atol=1e-12)
    assert np.abs(np.diff(raw.roll)).max() == pytest.approx(2 * math.radians(limit), abs=1e-9)
    assert np.abs(np.diff(smooth.roll)).max() < 0.25 * np.abs(np.diff(raw.roll)).max()
    # By default the bank rolls no faster than 90°/s (bank_rate), and the report says where it was held back.
    assert np.degrees(np.abs(np.diff(by_default.roll)).max()) * fps <= 90.0 + 1e-9
    assert any("Banking rolls at most 90°/s" in t and "frames 1" in t for t in messages(by_default))
    assert not any("rolls at most" in t for t in messages(raw))


def test_bank_angles_formula_on_its_own():
    # Left turn (curvature vector on the left of forward) at v: roll = -atan(v² κ / g).
    fwd = np.array([[0.0, 1.0, 0.0]] * 3)
    up = np.array([[0.0, 0.0, 1.0]] * 3)
    curv = np.array([[-0.5, 0, 0], [0.0, 0, 0], [0.25, 0, 0]])  # left, straight, right
    speed = np.array([3.0, 3.0, 2.0])
    got = bank_angles(curv, fwd, up, speed, 1.0, 90.0, 0.0, 9.81)
    np.testing.assert_allclose(got, [-math.atan(4.5 / 9.81), 0.0, math.atan(1.0 / 9.81)], atol=1e-15)


# ------------------------------------------------------------------ Frenet: flips, straight stretches
def test_frenet_on_an_s_curve_reports_the_flip():
    path = analytic.SCurve(5.0)
    frames = 40  # the joint (s = L/2) falls between frames 20 and 21
    motion = sample(path, MotionSpec(1, frames, timing=Constant(), orientation="frenet"))
    warnings = [t for t in messages(motion, "WARNING") if "flips" in t]
    assert len(warnings) == 1 and "frame 21" in warnings[0]
    # up = -N: away from each half circle's centre
    s = np.linspace(0.0, path.length, frames)
    centre = np.where((s < path.length / 2)[:, None], [0.0, 0, 0], [0.0, 10, 0])
    np.testing.assert_allclose(motion.rotations[:, :, 2], unit(motion.positions - centre), atol=1e-9)
    table = ArcLength(path)
    u, _, tan = frame_inputs(table, s)
    ff = frenet_frames(tan, path.evaluate(u, 1), path.evaluate(u, 2), s, table.length)
    assert ff.flips.tolist() == [20]
    np.testing.assert_allclose(ff.binormal[:20], np.tile(Z, (20, 1)), atol=1e-12)
    np.testing.assert_allclose(ff.binormal[20:], np.tile(-Z, (20, 1)), atol=1e-12)


def test_frenet_fills_a_straight_stretch_inside_a_curve():
    # turn (in z = 0), straight along +x for u in [1, 2), turn up into +z
    ctrl = np.array([
        [(-3, -2, 0), (-3, -0.5, 0), (-1.5, 0, 0), (0, 0, 0)],
        [(0, 0, 0), (1, 0, 0), (2, 0, 0), (3, 0, 0)],
        [(3, 0, 0), (4, 0, 0), (5, 0, 1), (5, 0, 2.5)],
    ], dtype=float)
    path = BezierPath(ctrl)
    table = ArcLength(path)
    s = np.linspace(0.0, table.length, 200)
    u, _, _ = frame_inputs(table, s)
    tan, ok = path_tangents(path, u, table.length)
    ff = frenet_frames(tan, path.evaluate(u, 1), path.evaluate(u, 2), s, table.length)
    straight = (u >= 1) & (u < 2)
    assert straight.sum() > 30
    np.testing.assert_array_equal(ff.defined, ~straight)
    n = ff.normal
    np.testing.assert_allclose(dot(n, tan), 0.0, atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(n, axis=1), 1.0, atol=1e-12)
    np.testing.assert_allclose(ff.binormal, np.cross(tan, n), atol=1e-12)
    # continuous: the fill turns the normal from -y to +z in equal small steps (equal
    # inside the run; the steps onto the defined neighbours add the curve's own turn)
    a, b = np.flatnonzero(straight)[[0, -1]]
    steps = np.arccos(np.clip(dot(n[1:], n[:-1]), -1, 1))
    across = np.arccos(np.clip(n[a - 1] @ n[b + 1], -1, 1))
    assert across == pytest.approx(math.pi / 2, abs=0.1)
    even = across / (b - a + 2)
    np.testing.assert_allclose(steps[a : b], even, rtol=0.02)
    assert steps[a - 1 : b + 1].max() < 1.5 * even
    assert steps.max() < math.radians(3)
    motion = sample(path, MotionSpec(1, 60, timing=Constant(), orientation="frenet"))
    assert any("interpolated" in t for t in messages(motion, "INFO"))
    assert_rotations(motion.rotations)


# ------------------------------------------------------------------ bad input and degenerate cases
@pytest.mark.parametrize("text, match", [
    ("spin", "Unknown orientation 'spin'"),
    ("rnf", r"Unknown orientation 'rnf' \(did you mean 'rmf'\?\)"),
    ("rmf:bnk=1", r"unknown parameter 'bnk' \(did you mean 'bank'\?\)"),
    ("rmf:ahead=3", r"Orientation 'rmf' takes no 'ahead'"),
    ("rmf:bank=yes", "`bank` must be a number, got 'yes'"),
    ("rmf:bank_limit=100", r"`bank_limit` must be in \(0, 90\]"),
    ("look-ahead:points=2.5", "`points` must be a whole number"),
])
def test_orientation_text_errors_name_the_culprit(text, match):
    with pytest.raises(InvalidParameterError, match=match):
        Orientation.from_text(text)


def test_orientation_text_parses_and_round_trips():
    o = Orientation.from_text("rmf:bank=1,bank_limit=30")
    assert (o.method, o.bank, o.bank_limit) == ("rmf", 1.0, 30.0)
    assert Orientation.from_text(o.to_text()) == o
    assert MotionSpec(1, 5, orientation="rmf:bank=1,bank_limit=30").orientation == o


@pytest.mark.parametrize("text", [
    "tangent:roll=12.5,tilt=false", "fixed-up:bank=1,bank_limit=30,bank_smooth=2,gravity=3.5", "frenet:roll=-7,tilt=true",
    "look-at:near=0.5,along=true", "look-ahead:ahead=3,points=4,spacing=0.25,near=1",
    "keys:interp=squad,by=distance,base=rmf,blend=0.25,relative=true",
])
def test_every_methods_parameters_round_trip_through_text(text):
    o = Orientation.from_text(text)
    assert o.to_text() == text  # the registered parameters, in order, defaults left out
    assert Orientation.from_text(o.to_text()) == o


def test_the_registry_names_every_method_and_its_parameters():
    assert METHODS == tuple(ORIENTATIONS.names())
    assert METHODS == ("tangent", "fixed-up", "frenet", "rmf", "look-at", "look-ahead", "keys")
    assert ORIENTATIONS.build("rmf", bank=1.0) == Orientation(method="rmf", bank=1.0)
    with pytest.raises(InvalidParameterError, match=r"Orientation 'frenet' takes no 'bank' \(it takes roll, roll_by, tilt\)"):
        ORIENTATIONS.build("frenet", bank=1.0)


def test_keys_may_come_at_bake_time_but_orient_needs_them():
    # An object's keyed rotation gives the keys at bake time, so the spec may have none...
    spec = Orientation(method="keys")
    assert spec.keys is None and spec.to_text() == "keys"
    assert Orientation.from_text("keys:relative=true").keys is None
    # ... but orienting without them is refused.
    with pytest.raises(InvalidParameterError, match=r"Orientation 'keys' needs orientation keys \(`orientation_keys`, "
                       r"or an object whose rotation is keyed\)\.") as info:
        sample(s_curve_path(), MotionSpec(1, 10, timing=Constant(), orientation=spec))
    assert info.value.parameter == "orientation_keys"


def test_look_at_target_on_the_object_every_frame_is_refused():
    path = s_curve_path()
    spec = MotionSpec(1, 12, timing=Constant(), orientation="look-at")
    positions = sample(path, MotionSpec(1, 12, timing=Constant())).positions
    with pytest.raises(InvalidParameterError, match="at the object's position on every frame"):
        sample(path, spec, look_at=positions)


def test_frenet_on_a_straight_path_falls_back_to_up():
    path = BezierPath.from_polyline([[0.0, 0, 0], [3, 3, 0]])
    motion = sample(path, MotionSpec(1, 10, timing=Constant(), orientation="frenet"))
    assert any("straight" in t for t in messages(motion, "WARNING"))
    want = np.stack([unit([1.0, -1, 0]), unit([1.0, 1, 0]), Z], axis=1)  # columns X, Y, Z
    np.testing.assert_allclose(motion.rotations, np.broadcast_to(want, (10, 3, 3)), atol=1e-12)


@pytest.mark.parametrize("method", ["tangent", "fixed-up", "frenet", "rmf", "look-ahead"])
def test_vertical_straight_path_is_finite_for_every_frame_method(method):
    path = BezierPath.from_polyline([[1.0, 2, 0], [1.0, 2, 5]])
    text = method if method == "frenet" else f"{method}:bank=1"  # Frenet takes no bank
    motion = sample(path, MotionSpec(1, 10, timing=Constant(), orientation=text))
    assert_rotations(motion.rotations)
    np.testing.assert_allclose(motion.rotations[:, :, 1], np.broadcast_to(Z, (10, 3)), atol=1e-12)
    assert np.all(np.isfinite(motion.roll)) and np.all(np.isfinite(motion.quaternions))


def test_view_parallel_to_up_warns_and_stays_finite():
    # The camera passes right under its target at frame 6: the view is world up there.
    path = BezierPath.from_polyline([[-5.0, 0, 0], [5.0, 0, 0]])
    spec = MotionSpec(1, 11, timing=Constant(), orientation="look-at", forward_axis="-Z", up_axis="+Y")
    motion = sample(path, spec, look_at=(0.0, 0.0, 10.0))
    assert any("parallel to up" in t and "frames 6" in t for t in messages(motion, "WARNING"))
    assert_rotations(motion.rotations)
    np.testing.assert_allclose(-motion.rotations[5, :, 2], Z, atol=1e-12)
    # up at frame 6 is carried over from frame 5 (made orthogonal to the view)
    np.testing.assert_allclose(motion.rotations[5, :, 1], unit(motion.rotations[4, :, 1] * [1, 1, 0]), atol=1e-12)


def test_zero_speed_start_and_closed_frenet_stay_finite():
    # A handle on its knot (P'(0) = 0) and a closed loop under Frenet and RMF.
    ctrl = np.array([[[0, 0, 0], [0, 0, 0], [1, 1, 0.5], [2, 0, 0]]], float)
    for path in (BezierPath(ctrl), catmull_rom(KNOTS, cyclic=True)):
        for method in ("frenet", "rmf", "look-ahead"):
            motion = sample(path, MotionSpec(1, 15, orientation=method))
            assert_rotations(motion.rotations)


def test_frenet_refuses_bank_and_look_ahead_refuses_nonpositive_or_whole_lap_distances():
    with pytest.raises(InvalidParameterError, match="takes no 'bank'"):
        Orientation.from_text("frenet:bank=1")
    with pytest.raises(InvalidParameterError, match="positive distance"):
        Orientation.from_text("look-ahead:ahead=0")
    with pytest.raises(InvalidParameterError, match="`points` > 1"):
        Orientation.from_text("look-ahead:spacing=2")
    loop = analytic.circle(3.0)
    lap = ArcLength(loop).length
    with pytest.raises(InvalidParameterError, match="whole number of laps"):
        sample(loop, MotionSpec(1, 10, timing=Constant(), orientation=f"look-ahead:ahead={lap!r}"))


def test_rmf_closes_a_closed_polygon_with_a_corner_at_its_start():
    """A skew quadrilateral transported through its corners comes back untwisted: the
    closing twist is measured after carrying the end frame through the seam."""
    corners = np.array([(0, 0, 0), (10, 0, 3), (10, 10, 0), (0, 10, 3)], dtype=float)
    path = BezierPath.from_polyline(corners, cyclic=True)
    table = ArcLength(path)
    # Independent transport: at each corner turn r by the shortest rotation between the
    # edge directions (straight edges do not turn it), written out with Rodrigues.
    edges = np.roll(corners, -1, axis=0) - corners
    d = edges / np.linalg.norm(edges, axis=1, keepdims=True)
    r = Z - np.dot(Z, d[0]) * d[0]
    r /= np.linalg.norm(r)
    for k in range(1, 5):
        a, b = d[k - 1], d[k % 4]
        axis = np.cross(a, b)
        s, c = np.linalg.norm(axis), np.dot(a, b)
        axis /= s
        r = r * c + np.cross(axis, r) * s + axis * np.dot(axis, r) * (1 - c)
    expected = math.atan2(np.dot(np.cross(Z - np.dot(Z, d[0]) * d[0], r), d[0]), np.dot(Z - np.dot(Z, d[0]) * d[0], r))
    s_at = np.array([0.0])
    _, twist = rmf_normals(table, s_at, path.evaluate(table.u_of_s(s_at)), path_tangents(path, table.u_of_s(s_at), 1.0)[0], Z)
    assert abs(twist - expected) < 1e-9


def test_rmf_u_turn_keeps_the_object_upright():
    path = BezierPath.from_polyline([[0.0, 0, 0], [10, 0, 0], [0, 0, 0]])
    motion = sample(path, MotionSpec(1, 21, timing=Constant(), orientation="rmf"))
    np.testing.assert_allclose(motion.rotations[:, :, 2], np.broadcast_to(Z, (21, 3)), atol=1e-9)
