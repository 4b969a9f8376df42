"""Orientation along a path, checked in Blender against independent references.

Each test compares what Blender evaluates for the baked object (``matrix_world`` after
``scene.frame_set``) with something Pathglide did not compute: Blender's own Follow
Path constraint, the target's evaluated world position, the curve sampled densely (the
Bernstein form in float64) and measured by chord lengths, closed forms
(coordinated-turn bank angle), and ``mathutils`` rotation differences.
"""

from __future__ import annotations

import hashlib
import json
import math

import bpy
import numpy as np
import pytest
from mathutils import Euler, Matrix, Vector
from scipy import optimize

import pathglide
from pathglide.core.errors import InvalidParameterError

import reference as ref
import scenes


# ---------------------------------------------------------------------------- helpers
def unit(v):
    v = np.asarray(v, float)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def angle_between_vectors(a, b):
    """Angles (radians) between rows of a and b."""
    a, b = unit(a), unit(b)
    return np.arctan2(np.linalg.norm(np.cross(a, b), axis=-1), np.einsum("...i,...i->...", a, b))


def rotation_angle(m0, m1) -> float:
    """Angle (radians) of the rotation taking the rotation part of m0 to that of m1.

    In float64 from the relative rotation's trace and skew part (mathutils works in
    single precision, which cannot resolve angles below about 1e-3 rad)."""
    return relative_rotation(m0, m1)[1]


def relative_rotation(m0, m1):
    """Unit axis (world) and angle (radians) of ``R1 R0ᵀ``."""
    r = np.asarray(m1, float)[:3, :3] @ np.asarray(m0, float)[:3, :3].T
    skew = np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]]) / 2
    angle = math.atan2(float(np.linalg.norm(skew)), (np.trace(r) - 1) / 2)
    n = np.linalg.norm(skew)
    return (skew / n if n > 0 else np.zeros(3)), angle


def fps() -> float:
    r = bpy.context.scene.render
    return r.fps / r.fps_base


class Dense:
    """A curve object's first Bézier spline sampled densely in world space, with
    cumulative chord lengths: the Bernstein form evaluated in float64 (Pathglide uses
    the power basis).  ``mathutils.geometry.interpolate_bezier`` is no reference here:
    it forward-differences in single precision, and with 4000 steps its last point
    misses the curve's end by 1e-4."""

    def __init__(self, curve_obj, per_segment: int = 4000):
        self.segs = scenes.stored_segments(curve_obj)
        self.per_segment = per_segment
        t = np.linspace(0.0, 1.0, per_segment + 1)
        pts, where = [], []
        for k, seg in enumerate(self.segs):
            first = 0 if k == 0 else 1
            pts.append(self._bernstein(seg, t[first:], 0))
            where.extend((k, x) for x in t[first:])
        self.points = np.concatenate(pts)
        self.where = where
        self.cum = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(self.points, axis=0), axis=1))])
        self.length = float(self.cum[-1])
        self.end_tangent = unit(self.segs[-1][3] - self.segs[-1][2])
        self.cyclic = bool(curve_obj.data.splines[0].use_cyclic_u)

    @staticmethod
    def _bernstein(seg, t, order):
        """Point (order 0), first or second derivative of a cubic segment at t (n,)."""
        t = np.asarray(t, float)[:, None]
        p0, h0, h1, p1 = seg
        if order == 0:
            return (1 - t) ** 3 * p0 + 3 * (1 - t) ** 2 * t * h0 + 3 * (1 - t) * t**2 * h1 + t**3 * p1
        if order == 1:
            return 3 * ((1 - t) ** 2 * (h0 - p0) + 2 * (1 - t) * t * (h1 - h0) + t**2 * (p1 - h1))
        return 6 * ((1 - t) * (h1 - 2 * h0 + p0) + t * (p1 - 2 * h1 + h0))

    def derivatives_near(self, x):
        """P' and P'' (float64, closed form) at the dense sample closest to x."""
        x = np.asarray(x, float)
        i = int(np.argmin(np.linalg.norm(self.points - x, axis=1)))
        k, t0 = self.where[i]
        step = 1.0 / self.per_segment
        seg = self.segs[k]
        best = optimize.minimize_scalar(
            lambda t: float(np.sum((self._bernstein(seg, [t], 0)[0] - x) ** 2)),
            bounds=(max(0.0, t0 - step), min(1.0, t0 + step)), method="bounded", options={"xatol": 1e-12},
        )
        return self._bernstein(seg, [best.x], 1)[0], self._bernstein(seg, [best.x], 2)[0]

    def tangent_near(self, x):
        return unit(self.derivatives_near(x)[0])

    def curvature_near(self, x):
        """Curvature vector (towards the centre, length κ) at the point closest to x."""
        d1, d2 = self.derivatives_near(x)
        return np.cross(np.cross(d1, d2), d1) / np.dot(d1, d1) ** 2

    def at(self, s):
        """Points at arc lengths s; past the end of an open curve along its end tangent."""
        s = np.atleast_1d(np.asarray(s, float))
        if self.cyclic:
            s = np.mod(s, self.length)
        inside = np.clip(s, 0.0, self.length)
        out = np.stack([np.interp(inside, self.cum, self.points[:, i]) for i in range(3)], axis=1)
        over = s > self.length
        out[over] += (s[over] - self.length)[:, None] * self.end_tangent
        return out

    def arc_length_of(self, x) -> float:
        """Arc length of the curve point closest to x (projected on the polyline)."""
        x = np.asarray(x, float)
        i = int(np.argmin(np.linalg.norm(self.points - x, axis=1)))
        best = (np.inf, 0.0)
        for j in (i - 1, i):
            if 0 <= j < len(self.points) - 1:
                a, b = self.points[j], self.points[j + 1]
                t = float(np.clip(np.dot(x - a, b - a) / np.dot(b - a, b - a), 0.0, 1.0))
                d = float(np.linalg.norm(a + t * (b - a) - x))
                if d < best[0]:
                    best = (d, self.cum[j] + t * (self.cum[j + 1] - self.cum[j]))
        return best[1]


def straight_curve(name="Line", start=(0.0, 0.0, 0.0), end=(10.0, 0.0, 0.0)):
    """A one-segment Bézier line with handles at thirds: parameter proportional to length."""
    a, b = np.array(start, float), np.array(end, float)
    d = b - a
    return scenes.bezier_curve(name, [a, b], [a - d / 3, a + 2 * d / 3], [a + d / 3, b + d / 3])


def circle_curve(name="Circle", radius=10.0, n=8):
    """A counter-clockwise (seen from +Z) closed Bézier circle of n arcs, z = 0."""
    k = 4.0 / 3.0 * math.tan(math.pi / (2 * n)) * radius
    th = np.arange(n) * 2 * math.pi / n
    p = np.stack([radius * np.cos(th), radius * np.sin(th), np.zeros(n)], axis=1)
    t = np.stack([-np.sin(th), np.cos(th), np.zeros(n)], axis=1)
    return scenes.bezier_curve(name, p, p - k * t, p + k * t, cyclic=True)


def helix_curve(name="Helix", radius=4.0, pitch=0.8, turns=2, per_turn=8):
    """A helix (x, y, z) = (r cos t, r sin t, c t) as cubic Hermite arcs in Bézier form."""
    t = np.linspace(0.0, 2 * math.pi * turns, turns * per_turn + 1)
    p = np.stack([radius * np.cos(t), radius * np.sin(t), pitch * t], axis=1)
    d = np.stack([-radius * np.sin(t), radius * np.cos(t), np.full_like(t, pitch)], axis=1) * (t[1] - t[0]) / 3
    return scenes.bezier_curve(name, p, p - d, p + d)


def helix_length(radius, pitch, turns):
    return 2 * math.pi * turns * math.hypot(radius, pitch)


def planar_s_curve(name="S"):
    """The S-curve of the test suite, flattened onto z = 0 (it turns left, then right)."""
    flat = lambda a: np.asarray(a, float) * (1, 1, 0)  # noqa: E731
    return scenes.bezier_curve(name, flat(ref.S_CURVE_POINTS), flat(ref.S_CURVE_LEFT), flat(ref.S_CURVE_RIGHT))


def all_keys_finite(obj) -> bool:
    for fc in scenes.all_fcurves(obj):
        co = np.empty(2 * len(fc.keyframe_points), np.float32)
        fc.keyframe_points.foreach_get("co", co)
        if not np.isfinite(co).all():
            return False
    return True


def refused(call, *words):
    """Run call, expect a Pathglide refusal; return the message (checked for words)."""
    with pytest.raises((pathglide.BakeError, InvalidParameterError)) as info:
        call()
    text = str(info.value)
    for w in words:
        assert w.lower() in text.lower(), f"{w!r} not in {text!r}"
    return text


FRAMES = [1, 6, 11, 16, 21]


# ---------------------------------------------------------------------------- 1 tangent vs Follow Path
def follow_path_empty(path, name="Guide"):
    """An empty on Blender's Follow Path constraint (Follow Curve, forward Y, up Z), placed
    by its offset factor.  Made before the bake so the curve's path cache exists."""
    guide = scenes.empty(name)
    c = guide.constraints.new("FOLLOW_PATH")
    c.target = path
    c.use_curve_follow = True
    c.use_fixed_location = True
    c.forward_axis, c.up_axis = "FORWARD_Y", "UP_Z"
    return guide, c


def test_tangent_with_tilt_matches_follow_path_on_a_straight_curve():
    # Parameter and arc length agree on this line, so Follow Path's offset factor is the
    # fraction of the length the baked object has travelled.
    path = straight_curve("Line")
    path.data.twist_mode = "Z_UP"  # Follow Path's up is world +Z, as for 'tangent'
    for bp, deg in zip(path.data.splines[0].bezier_points, (0.0, 60.0)):
        bp.tilt = math.radians(deg)
    guide, con = follow_path_empty(path)
    obj = scenes.empty("Obj")
    rep = pathglide.bake(obj, path, frames=(1, 21), timing="constant")
    assert rep["objects"][0]["orientation"] == "tangent"
    scene = bpy.context.scene
    for f in FRAMES:
        scene.frame_set(f)
        m = np.array(obj.matrix_world)
        con.offset_factor = (f - 1) / 20
        scene.frame_set(f)
        r = np.array(guide.matrix_world)
        np.testing.assert_allclose(m[:3, 3], r[:3, 3], atol=1e-5)
        assert rotation_angle(m, r) < 2e-4, f
    # The tilt really acts: at the end up has turned by 60° about the line.
    assert math.degrees(angle_between_vectors(m[:3, 2], (0, 0, 1))) == pytest.approx(60.0, abs=0.01)
    # 'fixed-up' ignores the tilt unless asked to add it.
    plain, tilted = scenes.empty("Plain"), scenes.empty("Tilted")
    pathglide.bake(plain, path, frames=(1, 21), timing="constant", orientation="fixed-up")
    pathglide.bake(tilted, path, frames=(1, 21), timing="constant", orientation="fixed-up:tilt=true")
    np.testing.assert_allclose(scenes.world_matrices(plain, FRAMES)[:, :3, 2], np.broadcast_to((0, 0, 1.0), (5, 3)),
                               atol=1e-6)
    np.testing.assert_allclose(scenes.world_matrices(tilted, FRAMES), scenes.world_matrices(obj, FRAMES), atol=1e-6)


def test_tangent_with_tilt_matches_follow_path_at_the_same_position_on_a_curve():
    path = scenes.bezier_curve("Path")  # a 3D S-curve of three segments
    path.data.twist_mode = "Z_UP"
    path.data.resolution_u = 64  # Follow Path evaluates a polyline of this resolution
    for bp, deg in zip(path.data.splines[0].bezier_points, (0.0, 60.0, 20.0, -30.0)):
        bp.tilt = math.radians(deg)
    guide, con = follow_path_empty(path)
    obj = scenes.empty("Obj")
    pathglide.bake(obj, path, frames=(1, 21), timing="constant")
    scene, layer = bpy.context.scene, bpy.context.view_layer
    tilted = []
    for f in (1, 4, 8, 12, 16, 21):
        scene.frame_set(f)
        m = np.array(obj.matrix_world)

        def gap(x, goal=m[:3, 3]):
            con.offset_factor = x
            layer.update()
            return float(np.linalg.norm(np.array(guide.matrix_world)[:3, 3] - goal))

        x0 = (f - 1) / 20
        best = optimize.minimize_scalar(gap, bounds=(max(0.0, x0 - 0.1), min(1.0, x0 + 0.1)), method="bounded",
                                        options={"xatol": 1e-10})
        gap(best.x)
        assert best.fun < 2e-3  # Follow Path's polyline is this close to the true curve
        r = np.array(guide.matrix_world)
        # Follow Path's tangent comes from its polyline: a few hundredths of a degree.
        assert math.degrees(rotation_angle(m, r)) < 0.15, f
        tilted.append(math.degrees(angle_between_vectors(m[:3, 2], (0, 0, 1))))
    assert max(tilted) > 25  # the tilt is really part of what is compared


# ---------------------------------------------------------------------------- 2 look-at an animated object
def test_camera_looks_at_an_animated_target_on_every_frame():
    path = scenes.bezier_curve("Path")
    pivot = scenes.empty("Pivot")  # the target is carried by a turning parent as well
    pivot.location = (3.0, 2.0, 1.0)
    for f, rz in ((1, 0.0), (30, 2.0)):
        pivot.rotation_euler = (0.0, 0.0, rz)
        pivot.keyframe_insert("rotation_euler", index=2, frame=f)
    target = scenes.empty("Target")
    target.parent = pivot
    scenes.keyframe_location(target, [1, 12, 30], [(6, 0, 0), (2, 9, 4), (-5, 3, -2)])
    cam = scenes.camera()
    spot = scenes.link(bpy.data.objects.new("Spot", bpy.data.lights.new("Spot", "SPOT")))
    rolled = scenes.camera("Rolled")
    rep = pathglide.bake([cam, spot], path, frames=(1, 30), timing="sine", look_at=target)
    assert [o["orientation"] for o in rep["objects"]] == ["look-at", "look-at"]
    pathglide.bake(rolled, path, frames=(1, 30), timing="sine", orientation="look-at:roll=30", look_at=target)
    frames = list(range(1, 31))
    goals = scenes.world_matrices(target, frames)[:, :3, 3]
    assert np.ptp(goals, axis=0).max() > 5  # it really moves
    for obj in (cam, spot):  # cameras and lights look down their -Z with +Y up
        mats = scenes.world_matrices(obj, frames)
        np.testing.assert_allclose(unit(-mats[:, :3, 2]), unit(goals - mats[:, :3, 3]), atol=1e-5)
        assert np.all(mats[:, 2, 1] > 0)  # +Y leans to world +Z
    # Roll: right-handed about the view, so clockwise as seen from behind the camera.
    for m, r in zip(scenes.world_matrices(cam, frames[::5]), scenes.world_matrices(rolled, frames[::5])):
        view = Vector(-m[:3, 2])
        turned = Matrix.Rotation(math.radians(30), 3, view) @ Vector(m[:3, 1])
        np.testing.assert_allclose(r[:3, 1], np.array(turned), atol=1e-5)
        np.testing.assert_allclose(r[:3, 2], m[:3, 2], atol=1e-5)


# ---------------------------------------------------------------------------- 3 look-ahead
def test_look_ahead_points_at_the_path_further_on_and_past_the_end_along_the_end_tangent():
    path = scenes.bezier_curve("Path")
    cam = scenes.camera()
    ahead = 2.5
    rep = pathglide.bake(cam, path, frames=(1, 25), timing="sine", orientation=f"look-ahead:ahead={ahead}")
    assert rep["objects"][0]["orientation"] == "look-ahead:ahead=2.5"
    dense = Dense(path)
    frames = list(range(1, 26))
    mats = scenes.world_matrices(cam, frames)
    past_end = 0
    for m in mats:
        s = dense.arc_length_of(m[:3, 3])
        goal = dense.at(s + ahead)[0]
        past_end += s + ahead > dense.length
        np.testing.assert_allclose(unit(-m[:3, 2]), unit(goal - m[:3, 3]), atol=2e-5)
    assert past_end >= 3  # the last frames look past the end of the open path
    # On the last frame the camera looks exactly along the end tangent.
    np.testing.assert_allclose(unit(-mats[-1, :3, 2]), dense.end_tangent, atol=2e-5)


def test_look_ahead_averages_points_spaced_along_the_path():
    path = scenes.bezier_curve("Path")
    cam = scenes.camera()
    pathglide.bake(cam, path, frames=(1, 20), timing="constant", orientation="look-ahead:ahead=1,points=4,spacing=0.75")
    dense = Dense(path)
    for m in scenes.world_matrices(cam, [1, 5, 10, 15, 20]):
        s = dense.arc_length_of(m[:3, 3])
        goal = dense.at(s + 1.0 + 0.75 * np.arange(4)).mean(axis=0)
        np.testing.assert_allclose(unit(-m[:3, 2]), unit(goal - m[:3, 3]), atol=2e-5)


def test_look_ahead_on_a_closed_path_wraps_around():
    circle = circle_curve("Loop", 6.0)
    cam = scenes.camera()
    pathglide.bake(cam, circle, frames=(1, 33), timing="constant", orientation="look-ahead:ahead=5")
    dense = Dense(circle)
    mats = scenes.world_matrices(cam, range(1, 34, 4))
    for m in mats:
        s = dense.arc_length_of(m[:3, 3])
        np.testing.assert_allclose(unit(-m[:3, 2]), unit(dense.at(s + 5.0)[0] - m[:3, 3]), atol=2e-5)
    # Back at the start, the camera looks at the loop's point 5 units in, not beyond its end.
    np.testing.assert_allclose(unit(-mats[-1, :3, 2]), unit(dense.at(5.0)[0] - dense.points[0]), atol=2e-5)


def test_tangent_follows_or_reports_a_non_linear_tilt_interpolation():
    path = straight_curve("Line")
    path.data.twist_mode = "Z_UP"
    spline = path.data.splines[0]
    spline.tilt_interpolation = "EASE"
    for bp, deg in zip(spline.bezier_points, (0.0, 60.0)):
        bp.tilt = math.radians(deg)
    guide, con = follow_path_empty(path)
    obj = scenes.empty("Obj")
    rep = pathglide.bake(obj, path, frames=(1, 21), timing="constant")
    messages = rep["objects"][0]["info"] + rep["objects"][0]["warnings"]
    said = any("interpolation" in m.lower() for m in messages)
    scene, worst = bpy.context.scene, 0.0
    for f in FRAMES:
        scene.frame_set(f)
        m = np.array(obj.matrix_world)
        con.offset_factor = (f - 1) / 20
        scene.frame_set(f)
        worst = max(worst, rotation_angle(m, np.array(guide.matrix_world)))
    assert worst < 2e-4 or said, f"{math.degrees(worst):.3g}° from Follow Path and no message: {messages}"


# ---------------------------------------------------------------------------- 4 COI along a curve, up references
def in_plane(y, d, a):
    """|y · n| where n is the unit normal of the plane spanned by d and a."""
    n = unit(np.cross(d, a))
    return abs(float(np.dot(unit(y), n)))


def test_centre_of_interest_travels_a_curve_at_the_same_fraction_with_up_towards_an_object():
    rail = scenes.bezier_curve("Rail", [(0, -10, 3), (12, 0, 5)], [(-2, -12, 3), (10, -4, 5)], [(3, -8, 3), (14, 3, 5)])
    coi = scenes.bezier_curve("Subject")  # the S-curve, travelled by the centre of interest
    sky = scenes.empty("Sky")
    scenes.keyframe_location(sky, [1, 30], [(0, 0, 40), (20, 10, 30)])
    cam = scenes.camera()
    pathglide.bake(cam, rail, frames=(1, 30), timing="sine", orientation="look-at:along=true", look_at="Subject",
                   up="Sky")
    rail_d, coi_d = Dense(rail), Dense(coi)
    frames = list(range(1, 31, 3)) + [30]
    mats = scenes.world_matrices(cam, frames)
    skies = scenes.world_matrices(sky, frames)[:, :3, 3]
    for m, u in zip(mats, skies):
        fraction = rail_d.arc_length_of(m[:3, 3]) / rail_d.length
        goal = coi_d.at(fraction * coi_d.length)[0]
        d = unit(goal - m[:3, 3])
        np.testing.assert_allclose(unit(-m[:3, 2]), d, atol=2e-5)
        up = u - m[:3, 3]
        assert in_plane(m[:3, 1], d, up) < 1e-5
        assert np.dot(m[:3, 1], up) > 0
    # The ends of the two curves face each other at the first and last frames.
    np.testing.assert_allclose(unit(-mats[0, :3, 2]), unit(coi_d.points[0] - rail_d.points[0]), atol=2e-5)
    np.testing.assert_allclose(unit(-mats[-1, :3, 2]), unit(coi_d.points[-1] - rail_d.points[-1]), atol=2e-5)


def test_up_along_an_object_axis_follows_the_object_as_it_turns():
    path = scenes.bezier_curve("Path")
    horizon = scenes.empty("Horizon")
    horizon.rotation_mode = "XYZ"
    for f, rot in ((1, (0.0, 0.0, 0.0)), (15, (0.5, 0.0, 0.3)), (30, (-0.4, 0.6, 1.0))):
        horizon.rotation_euler = rot
        horizon.keyframe_insert("rotation_euler", frame=f)
    target = scenes.empty("Target")
    target.location = (0.0, 6.0, -6.0)
    cam = scenes.camera()
    pathglide.bake(cam, path, frames=(1, 30), timing="constant", look_at=target, up="Horizon:+Z")
    frames = list(range(1, 31))
    mats = scenes.world_matrices(cam, frames)
    axes = scenes.world_matrices(horizon, frames)[:, :3, 2]
    assert math.degrees(angle_between_vectors(axes[0], axes[-1])) > 30  # the up axis really turns
    worst = 0.0
    for m, z in zip(mats, axes):
        d = unit(np.array(target.location) - m[:3, 3])
        np.testing.assert_allclose(unit(-m[:3, 2]), d, atol=1e-5)
        worst = max(worst, in_plane(m[:3, 1], d, z))
        assert np.dot(m[:3, 1], z) > 0
    assert worst < 1e-5


def test_up_towards_a_curve_uses_its_point_at_the_same_fraction():
    path = scenes.bezier_curve("Path")
    high = straight_curve("High", (-20.0, 0.0, 30.0), (20.0, 10.0, 10.0))  # U(s)
    obj = scenes.empty()
    pathglide.bake(obj, path, frames=(1, 25), timing="sine", orientation="fixed-up", up="High")
    dense, high_d = Dense(path), Dense(high)
    for m in scenes.world_matrices(obj, range(1, 26, 4)):
        fraction = dense.arc_length_of(m[:3, 3]) / dense.length
        up = high_d.at(fraction * high_d.length)[0] - m[:3, 3]
        fwd = dense.tangent_near(m[:3, 3])
        np.testing.assert_allclose(m[:3, 1], fwd, atol=1e-5)
        np.testing.assert_allclose(m[:3, 2], unit(up - np.dot(up, fwd) * fwd), atol=1e-5)


def test_a_target_coming_near_gives_a_warning_with_the_frames():
    line = straight_curve("Line", (-5.0, 0.0, 0.0), (5.0, 0.0, 0.0))
    cam = scenes.camera()
    # The camera passes 0.5 from the point at frames 10-12 (x = -0.5, 0, 0.5).
    rep = pathglide.bake(cam, line, frames=(1, 21), timing="constant", orientation="look-at:near=1",
                         look_at=(0.0, 0.5, 0.0))
    (warning,) = [w for w in rep["objects"][0]["warnings"] if "within" in w]
    assert "frames 10-12" in warning and "closest 0.5" in warning


# ---------------------------------------------------------------------------- 5 banking
BANK_FRAMES = (1, 217)  # 9 s at the factory 24 fps


@pytest.mark.parametrize("bank, limit, sign", [(1.0, None, 1), (-1.0, None, -1), (1.0, 5.0, 1)])
def test_banking_on_a_circle_is_the_coordinated_turn_angle(bank, limit, sign):
    radius, g = 10.0, 9.81
    circle = circle_curve("Circle", radius)
    obj = scenes.empty("Plane")
    text = f"tangent:bank={bank:g}" + (f",bank_limit={limit:g}" if limit else "")
    rep = pathglide.bake(obj, circle, frames=BANK_FRAMES, timing="constant", orientation=text)
    assert any("Banking reaches" in m for m in rep["objects"][0]["info"])
    dense = Dense(circle)
    v = dense.length / ((BANK_FRAMES[1] - BANK_FRAMES[0]) / fps())
    circle_angle = math.degrees(math.atan(v * v / (radius * g)))
    assert 20 < circle_angle < 30  # a real bank, far from the limit
    frames = list(range(BANK_FRAMES[0], BANK_FRAMES[1] + 1, 12))
    for m in scenes.world_matrices(obj, frames):
        pos, fwd, up = m[:3, 3], m[:3, 1], m[:3, 2]
        np.testing.assert_allclose(fwd, dense.tangent_near(pos), atol=1e-5)  # banking turns about forward only
        centre_dir = unit(-pos * (1, 1, 0))
        # The coordinated-turn angle with this Bézier circle's own curvature here, and with
        # the circle's radius (the eight arcs' curvature is within 0.15 % of 1 / r).
        exact = math.degrees(math.atan(v * v * np.linalg.norm(dense.curvature_near(pos)) / g))
        tilt = math.degrees(angle_between_vectors(up, (0, 0, 1)))
        if limit is None:
            assert tilt == pytest.approx(exact, abs=2e-3)
            assert tilt == pytest.approx(circle_angle, abs=0.1)
        else:
            assert tilt == pytest.approx(limit, abs=2e-3)
        assert sign * np.dot(up, centre_dir) > 0  # into the turn (bank > 0) or out of it


# ---------------------------------------------------------------------------- 6 rotation-minimising frames
def test_rmf_on_a_planar_curve_keeps_world_up():
    path = planar_s_curve()
    obj = scenes.empty()
    pathglide.bake(obj, path, frames=(1, 40), timing="sine", orientation="rmf")
    mats = scenes.world_matrices(obj, range(1, 41))
    np.testing.assert_allclose(mats[:, :3, 2], np.broadcast_to((0.0, 0.0, 1.0), (40, 3)), atol=1e-5)
    dense = Dense(path)
    for m in mats[::3]:  # forward is still the direction of travel
        np.testing.assert_allclose(m[:3, 1], dense.tangent_near(m[:3, 3]), atol=1e-5)


def test_rmf_on_a_helix_turns_smoothly_without_spinning_about_the_tangent():
    path = helix_curve()
    obj = scenes.empty()
    pathglide.bake(obj, path, frames=(1, 200), timing="constant", orientation="rmf")
    mats = scenes.world_matrices(obj, range(1, 201))
    steps, twists, turns = [], [], []
    for a, b in zip(mats[:-1], mats[1:]):
        axis, angle = relative_rotation(a, b)
        tangent = unit(a[:3, 1] + b[:3, 1])
        steps.append(math.degrees(angle))
        twists.append(math.degrees(angle) * abs(float(np.dot(axis, tangent))))
        turns.append(math.degrees(angle_between_vectors(a[:3, 1], b[:3, 1])))
    steps, twists, turns = map(np.array, (steps, twists, turns))
    # Curvature 4 / (4² + 0.8²) at 51.9 / 199 units per frame: 3.5° a frame, steadily (the
    # Hermite arcs' curvature ripples by a few per cent), never a jump.
    np.testing.assert_allclose(steps, math.degrees(4 / 16.64 * helix_length(4.0, 0.8, 2) / 199), rtol=0.06)
    assert np.abs(np.diff(steps)).max() < 0.1
    # A rotation-minimising frame turns only as much as its tangent does: no spin about it.
    np.testing.assert_allclose(steps, turns, rtol=1e-3, atol=2e-3)
    assert twists.max() < 0.01 * steps.max()
    # A helix has torsion τ = c / (r² + c²): the Frenet frame also spins about the tangent,
    # turning sqrt(κ² + τ²) / κ = sqrt(1 + (c / r)²) times as fast as the RMF.
    fr = scenes.empty("Frenet")
    pathglide.bake(fr, path, frames=(1, 200), timing="constant", orientation="frenet")
    fmats = scenes.world_matrices(fr, range(1, 201))
    fsteps = np.array([math.degrees(rotation_angle(a, b)) for a, b in zip(fmats[:-1], fmats[1:])])
    assert fsteps.mean() / steps.mean() == pytest.approx(math.sqrt(1 + (0.8 / 4.0) ** 2), rel=2e-3)


# ---------------------------------------------------------------------------- 7 Frenet
def test_frenet_on_an_s_curve_warns_that_the_normal_flips():
    path = planar_s_curve()
    obj = scenes.empty()
    rep = pathglide.bake(obj, path, frames=(1, 60), timing="constant", orientation="frenet")
    warnings = rep["objects"][0]["warnings"]
    flips = [w for w in warnings if "flip" in w.lower()]
    assert len(flips) == 1, warnings
    dense = Dense(path)
    mats = scenes.world_matrices(obj, range(1, 61))
    side = []
    for m in mats:
        pos, fwd, up = m[:3, 3], m[:3, 1], m[:3, 2]
        np.testing.assert_allclose(fwd, dense.tangent_near(pos), atol=1e-5)
        k = dense.curvature_near(pos)
        if np.linalg.norm(k) * dense.length > 1e-2:  # away from the inflection
            np.testing.assert_allclose(up, -unit(k), atol=1e-5)  # up = -N: away from the centre
        side.append(np.sign(np.cross(fwd, up)[2]))  # -B: which way the S turns
    side = np.array(side)
    changes = np.flatnonzero(side[1:] != side[:-1]) + 2  # frame numbers where the side changes
    assert len(changes) == 1
    assert f"frame {int(changes[0])}" in flips[0]


# ---------------------------------------------------------------------------- 8 orientation keys
def key_rotations(obj, frames_and_eulers):
    obj.rotation_mode = "XYZ"
    for f, rot in frames_and_eulers:
        obj.rotation_euler = [math.radians(a) for a in rot]
        obj.keyframe_insert("rotation_euler", frame=f)


def test_keys_from_an_object_pass_through_its_rotations_smoothly():
    path = scenes.bezier_curve("Path")
    keyer = scenes.empty("Keyer")
    key_rotations(keyer, [(1, (0, 0, 0)), (20, (40, -30, 90)), (40, (-20, 60, 200))])
    obj = scenes.empty("Obj")
    rep = pathglide.bake(obj, path, frames=(1, 40), timing="constant", orientation="keys",
                         orientation_keys_object=keyer)
    assert rep["objects"][0]["orientation"] == "keys"
    for f in (1, 20, 40):
        (baked,) = scenes.world_matrices(obj, [f])
        (wanted,) = scenes.world_matrices(keyer, [f])
        assert rotation_angle(baked, wanted) < 1e-4, f
    mats = scenes.world_matrices(obj, range(1, 41))
    steps = np.degrees([rotation_angle(a, b) for a, b in zip(mats[:-1], mats[1:])])
    assert steps.max() < 15 and steps.min() > 0.5  # it turns all the way, never by a jump
    # Its angular velocity changes smoothly, also through the key at frame 20 (0.3° a frame
    # at most; slerp between the same keys changes it by 1.8° there).
    assert np.abs(np.diff(steps)).max() < 0.5


def test_an_object_cannot_take_orientation_keys_from_itself():
    path = scenes.bezier_curve("Path")
    keyer = scenes.empty("Keyer")
    key_rotations(keyer, [(1, (0, 0, 0)), (20, (40, -30, 90))])
    before = scenes.fcurve_snapshot()
    text = refused(lambda: pathglide.bake(keyer, path, frames=(1, 20), orientation="keys", orientation_keys_object="Keyer"),
                   "Keyer", "own rotation")
    assert "orientation_keys_object" in text or "orientation keys" in text
    assert scenes.fcurve_snapshot() == before
    assert not keyer.pathglide.record.is_baked


def test_euler_orientation_keys_and_keys_relative_to_the_path_frame():
    path = planar_s_curve()
    rows = [(1, 0, 0, 0), (15, 30, 0, 45), (30, 0, -20, 90)]  # frame, XYZ Euler degrees
    keyed = {f: Euler([math.radians(a) for a in rot], "XYZ").to_matrix() for f, *rot in rows}
    world = scenes.empty("World")
    pathglide.bake(world, path, frames=(1, 30), timing="sine", orientation="keys:interp=squad", orientation_keys=rows)
    ride = scenes.empty("Ride")
    pathglide.bake(ride, path, frames=(1, 30), timing="sine", orientation="keys:relative=true,base=rmf",
                   orientation_keys=rows)
    half = scenes.empty("Half")
    pathglide.bake(half, path, frames=(1, 30), timing="sine", orientation="keys:blend=0.5,base=fixed-up",
                   orientation_keys=rows)
    dense = Dense(path)
    for f, m in keyed.items():
        mw, mr, mh = (scenes.world_matrices(o, [f])[0] for o in (world, ride, half))
        assert rotation_angle(mw, np.array(m)) < 1e-4
        # On a plane the rotation-minimising frame is the tangent frame with world +Z up.
        t = dense.tangent_near(mr[:3, 3])
        base = np.column_stack([np.cross(t, (0, 0, 1)), t, (0, 0, 1)])
        assert rotation_angle(mr, base @ np.array(m)) < 1e-4
        halfway = Matrix(base.tolist()).to_quaternion().slerp(m.to_quaternion(), 0.5)
        assert rotation_angle(mh, np.array(halfway.to_matrix())) < 1e-4


# ---------------------------------------------------------------------------- 9 the report's fastest turn
def test_max_angular_velocity_is_the_fastest_turn_of_the_baked_object():
    path = scenes.bezier_curve("Path")
    target = scenes.empty("Target")
    scenes.keyframe_location(target, [1, 40], [(8, 0, 0), (-6, 4, 3)])
    cam = scenes.camera()
    rep = pathglide.bake(cam, path, frames=(1, 40), timing="sine", look_at=target, orientation="look-at:roll=10")
    entry = rep["objects"][0]
    mats = scenes.world_matrices(cam, range(1, 41))
    rates = np.degrees([rotation_angle(a, b) for a, b in zip(mats[:-1], mats[1:])]) * fps()
    assert rates.max() > 20  # a real turn
    assert entry["max_angular_velocity"] == pytest.approx(rates.max(), rel=1e-2)
    fastest = 1 + int(np.argmax(rates))  # the turn from this frame to the next
    assert entry["max_angular_velocity_frame"] in (fastest, fastest + 1)


# ---------------------------------------------------------------------------- 10 bad input
def refused_unchanged(call, *words):
    """The call is refused with a message holding words, and the file is unchanged."""
    before = scenes.fcurve_snapshot()
    actions = len(bpy.data.actions)
    text = refused(call, *words)
    assert scenes.fcurve_snapshot() == before
    assert len(bpy.data.actions) == actions
    return text


def test_a_centre_of_interest_at_the_camera_on_every_frame_is_refused():
    rail = scenes.bezier_curve("Rail")
    cam = scenes.camera()
    cam.location = (1.0, 2.0, 3.0)
    # Travelling the camera's own path at the same fraction: always where the camera is.
    refused_unchanged(lambda: pathglide.bake(cam, rail, frames=(1, 20), orientation="look-at:along=true", look_at="Rail"),
                      "look-at target", "every frame")
    assert tuple(cam.location) == (1.0, 2.0, 3.0) and cam.animation_data is None


def test_along_needs_a_curve_not_a_point():
    rail = scenes.bezier_curve("Rail")
    cam = scenes.camera()
    with pytest.raises(InvalidParameterError) as info:
        pathglide.bake(cam, rail, frames=(1, 20), orientation="look-at:along=true", look_at=(0.0, 0.0, 5.0))
    assert info.value.parameter == "look_at"
    assert "along=true" in str(info.value) and "look_at" in str(info.value)
    assert cam.animation_data is None and not bpy.data.actions


def test_an_unknown_orientation_is_refused_with_a_hint(tmp_path, capsys):
    from pathglide.addon.cli import main

    path = scenes.bezier_curve("Path")
    obj = scenes.empty()
    with pytest.raises(InvalidParameterError) as info:
        pathglide.bake(obj, path, frames=(1, 20), orientation="tangnet:roll=5")
    assert info.value.parameter == "orientation"
    assert "'tangnet'" in str(info.value) and "did you mean 'tangent'" in str(info.value)
    assert obj.animation_data is None and not bpy.data.actions
    src, out = tmp_path / "in.blend", tmp_path / "out.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(src), copy=True)
    capsys.readouterr()
    assert main(["bake", str(src), "-o", str(out), "--path", "Path", "--object", "Follower", "--orientation", "look-ahaed"]) == 2
    err = capsys.readouterr().err
    assert "look-ahaed" in err and "did you mean 'look-ahead'" in err and "Traceback" not in err
    assert not out.exists()


def test_an_unknown_up_object_is_refused_with_a_hint():
    path = scenes.bezier_curve("Path")
    scenes.empty("Sky")
    obj = scenes.empty()
    obj.location = (5.0, 5.0, 5.0)
    text = refused_unchanged(lambda: pathglide.bake(obj, path, frames=(1, 20), up="Skyy"), "'Skyy'", "(up)", "'Sky'")
    assert "did you mean" in text
    assert tuple(obj.location) == (5.0, 5.0, 5.0) and obj.animation_data is None


@pytest.mark.parametrize("rows, words", [
    ([(1, 1, 0, 0, 0), (20, 0, 0, 0, 0)], ("orientation key 1", "zero quaternion")),
    ([(1, 1, 0, 0, 0), (20, 0, 0, 0, 1), (10, 0, 1, 0, 0)], ("increasing", "key 2 (10)", "key 1 (20)")),
    ([(1, 0, 0, 0), (1, 0, 0, 90)], ("increasing", "key 1 (1)")),
])
def test_bad_orientation_keys_are_refused(rows, words):
    path = scenes.bezier_curve("Path")
    obj = scenes.empty()
    refused_unchanged(lambda: pathglide.bake(obj, path, frames=(1, 20), orientation="keys", orientation_keys=rows),
                      "orientation key", *words)
    assert obj.animation_data is None


def test_view_parallel_to_up_on_one_frame_warns_and_keeps_the_keys_finite():
    line = straight_curve("Line", (-5.0, 0.0, 0.0), (5.0, 0.0, 0.0))
    cam = scenes.camera()
    # At frame 11 the camera is right below the point it looks at: the view is world up.
    rep = pathglide.bake(cam, line, frames=(1, 21), timing="constant", look_at=(0.0, 0.0, 10.0))
    warnings = rep["objects"][0]["warnings"]
    assert any("parallel to up" in w and "11" in w for w in warnings), warnings
    assert all_keys_finite(cam)
    mats = scenes.world_matrices(cam, range(1, 22))
    assert np.isfinite(mats).all()
    np.testing.assert_allclose(unit(-mats[:, :3, 2]), unit(np.array([0.0, 0.0, 10.0]) - mats[:, :3, 3]), atol=1e-5)
    # Up at frame 11 is a neighbour's made orthogonal to the view (straight up there). Up
    # does turn over there, by the nature of the reference: world +Z seen from either side
    # of the point is -X before and +X after.
    assert np.dot(mats[9, :3, 1], (-1, 0, 0)) > 0.99 and np.dot(mats[11, :3, 1], (1, 0, 0)) > 0.99
    borrowed = [unit(mats[i, :3, 1] * (1, 1, 0)) for i in (9, 11)]
    assert max(float(np.dot(mats[10, :3, 1], b)) for b in borrowed) == pytest.approx(1.0, abs=1e-5)


def test_view_parallel_to_up_on_every_frame_warns_and_keeps_the_keys_finite():
    line = straight_curve("Shaft", (0.0, 0.0, 0.0), (0.0, 0.0, 10.0))
    obj = scenes.empty()
    rep = pathglide.bake(obj, line, frames=(1, 21), timing="constant", orientation="fixed-up")
    warnings = rep["objects"][0]["warnings"]
    assert any("parallel to up" in w for w in warnings), warnings
    assert all_keys_finite(obj)
    mats = scenes.world_matrices(obj, range(1, 22))
    np.testing.assert_allclose(mats[:, :3, 1], np.broadcast_to((0.0, 0.0, 1.0), (21, 3)), atol=1e-6)
    np.testing.assert_allclose(np.linalg.det(mats[:, :3, :3]), 1.0, atol=1e-5)
    np.testing.assert_allclose(mats[1:, :3, :3], mats[:-1, :3, :3], atol=1e-6)  # one steady orientation


# ---------------------------------------------------------------------------- 11 command line
def digest(path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def test_cli_look_ahead_with_a_report(tmp_path, capsys):
    from pathglide.addon.cli import main

    scenes.bezier_curve("FlightPath")
    scenes.camera("Cam")
    src, out, rep = tmp_path / "in.blend", tmp_path / "out.blend", tmp_path / "report.json"
    bpy.ops.wm.save_as_mainfile(filepath=str(src), copy=True)
    before = digest(src)
    code = main(["bake", str(src), "-o", str(out), "--path", "FlightPath", "--object", "Cam", "--frames", "1", "30",
                 "--timing", "constant", "--orientation", "look-ahead:ahead=2,points=3", "--report", str(rep)])
    assert code == 0, capsys.readouterr().err
    assert digest(src) == before
    report = json.loads(rep.read_text())
    (entry,) = report["objects"]
    assert entry["orientation"] == "look-ahead:ahead=2,points=3"
    assert math.isfinite(entry["max_angular_velocity"]) and entry["max_angular_velocity"] > 0
    assert 1 <= entry["max_angular_velocity_frame"] <= 30
    bpy.ops.wm.open_mainfile(filepath=str(out))
    cam, path = bpy.data.objects["Cam"], bpy.data.objects["FlightPath"]
    dense = Dense(path)
    mats = scenes.world_matrices(cam, range(1, 31))
    for m in mats[::4]:  # three points 2, 2 + 2/3 and 2 + 4/3 ahead, averaged
        s = dense.arc_length_of(m[:3, 3])
        goal = dense.at(s + 2.0 + 2.0 / 3.0 * np.arange(3)).mean(axis=0)
        np.testing.assert_allclose(unit(-m[:3, 2]), unit(goal - m[:3, 3]), atol=2e-5)
    rates = np.degrees([rotation_angle(a, b) for a, b in zip(mats[:-1], mats[1:])]) * fps()
    assert entry["max_angular_velocity"] == pytest.approx(rates.max(), rel=1e-2)


def test_cli_orientation_keys_roll_keys_and_up(tmp_path, capsys):
    from pathglide.addon.cli import main

    scenes.bezier_curve("FlightPath")
    scenes.empty("Drone")
    keyer = scenes.empty("Keyer")
    key_rotations(keyer, [(1, (0, 0, 0)), (30, (0, 45, 90))])
    scenes.camera("Cam")
    src = tmp_path / "in.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(src), copy=True)
    before = digest(src)
    keys_csv, roll_csv = tmp_path / "keys.csv", tmp_path / "roll.csv"
    keys_csv.write_text("1,0,0,0\n15,30,0,45\n30,0,-20,90\n", encoding="utf-8")  # four columns: Euler degrees
    roll_csv.write_text("x,degrees\n0,0\n1,90\n", encoding="utf-8")
    out1, out2, out3 = (tmp_path / f"out{i}.blend" for i in range(3))
    assert main(["bake", str(src), "-o", str(out1), "--path", "FlightPath", "--object", "Drone", "--frames", "1", "30",
                 "--orientation", "keys", "--orientation-keys", str(keys_csv)]) == 0, capsys.readouterr().err
    assert main(["bake", str(src), "-o", str(out2), "--path", "FlightPath", "--object", "Drone", "--frames", "1", "30",
                 "--orientation", "keys", "--orientation-keys-from", "Keyer"]) == 0, capsys.readouterr().err
    assert main(["bake", str(src), "-o", str(out3), "--path", "FlightPath", "--object", "Cam", "--frames", "1", "30",
                 "--orientation", "fixed-up", "--up", "0,0.3,1", "--roll-keys", str(roll_csv)]) == 0, capsys.readouterr().err
    assert digest(src) == before
    bpy.ops.wm.open_mainfile(filepath=str(out1))
    drone = bpy.data.objects["Drone"]
    for f, rot in ((1, (0, 0, 0)), (15, (30, 0, 45)), (30, (0, -20, 90))):
        (m,) = scenes.world_matrices(drone, [f])
        assert rotation_angle(m, np.array(Euler([math.radians(a) for a in rot], "XYZ").to_matrix())) < 1e-4
    bpy.ops.wm.open_mainfile(filepath=str(out2))
    drone, keyer = bpy.data.objects["Drone"], bpy.data.objects["Keyer"]
    for f in (1, 30):
        assert rotation_angle(scenes.world_matrices(drone, [f])[0], scenes.world_matrices(keyer, [f])[0]) < 1e-4
    bpy.ops.wm.open_mainfile(filepath=str(out3))
    cam = bpy.data.objects["Cam"]
    dense = Dense(bpy.data.objects["FlightPath"])
    for f, roll in ((1, 0.0), (30, 90.0)):  # roll keys at normalised time 0 and 1
        (m,) = scenes.world_matrices(cam, [f])
        view = dense.tangent_near(m[:3, 3])
        np.testing.assert_allclose(-m[:3, 2], view, atol=1e-5)
        up = unit((0.0, 0.3, 1.0))
        unrolled = unit(up - np.dot(up, view) * view)  # the up reference, made orthogonal to the view
        # Positive roll turns up clockwise seen from behind: right-handed about the view.
        turned = Matrix.Rotation(math.radians(roll), 3, Vector(view)) @ Vector(unrolled)
        np.testing.assert_allclose(m[:3, 1], np.array(turned), atol=1e-5)


def test_cli_orientation_keys_with_an_euler_header(tmp_path, capsys):
    from pathglide.addon.cli import main

    scenes.bezier_curve("FlightPath")
    scenes.empty("Drone")
    src, out, keys_csv = tmp_path / "in.blend", tmp_path / "out.blend", tmp_path / "keys.csv"
    bpy.ops.wm.save_as_mainfile(filepath=str(src), copy=True)
    keys_csv.write_text("at,rx,ry,rz\n1,0,0,0\n30,0,-20,90\n", encoding="utf-8")
    code = main(["bake", str(src), "-o", str(out), "--path", "FlightPath", "--object", "Drone", "--frames", "1", "30",
                 "--orientation", "keys", "--orientation-keys", str(keys_csv)])
    assert code == 0, capsys.readouterr().err
    bpy.ops.wm.open_mainfile(filepath=str(out))
    (m,) = scenes.world_matrices(bpy.data.objects["Drone"], [30])
    assert rotation_angle(m, np.array(Euler((0.0, math.radians(-20), math.radians(90)), "XYZ").to_matrix())) < 1e-4
