"""Orientation along a path, checked in Blender against independent references.

Each test compares what Blender evaluates for the baked object (``matrix_world`` after
``scene.frame_set``) with something Pathglide did not compute: Blender's own Follow
Path constraint, the target's evaluated world position, the curve sampled densely with
``mathutils.geometry.interpolate_bezier`` and measured by chord lengths, closed forms
(coordinated-turn bank angle), and ``mathutils`` rotation differences.
"""

from __future__ import annotations

import hashlib
import json
import math

import bpy
import numpy as np
import pytest
from mathutils import Matrix, Quaternion, Vector
from mathutils.geometry import interpolate_bezier
from scipy import optimize

import pathglide
from pathglide.addon.cli import main
from pathglide.core.errors import InvalidParameterError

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
    """Angle (radians) of the rotation taking the rotation part of m0 to that of m1 (mathutils)."""
    q0 = Matrix(np.asarray(m0)[:3, :3].tolist()).to_quaternion()
    q1 = Matrix(np.asarray(m1)[:3, :3].tolist()).to_quaternion()
    return q0.rotation_difference(q1).angle


def fps() -> float:
    r = bpy.context.scene.render
    return r.fps / r.fps_base


class Dense:
    """A curve object's first Bézier spline sampled densely by Blender's own
    ``interpolate_bezier`` (world space), with cumulative chord lengths."""

    def __init__(self, curve_obj, per_segment: int = 4000):
        self.segs = scenes.stored_segments(curve_obj)
        pts = []
        for k, (p0, h0, h1, p1) in enumerate(self.segs):
            seg = np.array([tuple(v) for v in interpolate_bezier(Vector(p0), Vector(h0), Vector(h1), Vector(p1), per_segment + 1)])
            pts.append(seg if k == 0 else seg[1:])
        self.points = np.concatenate(pts)
        self.cum = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(self.points, axis=0), axis=1))])
        self.length = float(self.cum[-1])
        self.end_tangent = unit(self.segs[-1][3] - self.segs[-1][2])
        self.cyclic = bool(curve_obj.data.splines[0].use_cyclic_u)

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


def planar_s_curve(name="S"):
    flat = lambda a: np.asarray(a, float) * (1, 1, 0)  # noqa: E731
    import reference as ref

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
def follow_path_empty(path, name="Ref"):
    ref = scenes.empty(name)
    c = ref.constraints.new("FOLLOW_PATH")
    c.target = path
    c.use_curve_follow = True
    c.use_fixed_location = True
    c.forward_axis, c.up_axis = "FORWARD_Y", "UP_Z"
    return ref, c


def test_tangent_with_tilt_matches_follow_path_on_a_straight_curve():
    # Parameter and arc length agree on this line, so Follow Path's offset factor is the
    # fraction of the length the baked object has travelled.
    path = straight_curve("Line")
    path.data.twist_mode = "Z_UP"  # Follow Path's up is world +Z, as for 'tangent'
    for bp, deg in zip(path.data.splines[0].bezier_points, (0.0, 60.0)):
        bp.tilt = math.radians(deg)
    ref, con = follow_path_empty(path)
    obj = scenes.empty("Obj")
    rep = pathglide.bake(obj, path, frames=(1, 21), timing="constant")
    assert rep["objects"][0]["orientation"] == "tangent"
    scene = bpy.context.scene
    for f in FRAMES:
        scene.frame_set(f)
        m = np.array(obj.matrix_world)
        con.offset_factor = (f - 1) / 20
        scene.frame_set(f)
        r = np.array(ref.matrix_world)
        np.testing.assert_allclose(m[:3, 3], r[:3, 3], atol=1e-5)
        assert rotation_angle(m, r) < 2e-4, f
    # The tilt really acts: at the end up has turned by 60° about the line.
    assert math.degrees(angle_between_vectors(m[:3, 2], (0, 0, 1))) == pytest.approx(60.0, abs=0.01)


def test_tangent_with_tilt_matches_follow_path_at_the_same_position_on_a_curve():
    path = scenes.bezier_curve("Path")  # a 3D S-curve of three segments
    path.data.twist_mode = "Z_UP"
    path.data.resolution_u = 64  # Follow Path evaluates a polyline of this resolution
    for bp, deg in zip(path.data.splines[0].bezier_points, (0.0, 60.0, 20.0, -30.0)):
        bp.tilt = math.radians(deg)
    ref, con = follow_path_empty(path)
    obj = scenes.empty("Obj")
    pathglide.bake(obj, path, frames=(1, 21), timing="constant")
    scene, layer = bpy.context.scene, bpy.context.view_layer
    tilted = []
    for f in (1, 4, 8, 12, 16, 21):
        scene.frame_set(f)
        m = np.array(obj.matrix_world)

        def gap(x):
            con.offset_factor = x
            layer.update()
            return float(np.linalg.norm(np.array(ref.matrix_world)[:3, 3] - m[:3, 3]))

        x0 = (f - 1) / 20
        best = optimize.minimize_scalar(gap, bounds=(max(0.0, x0 - 0.1), min(1.0, x0 + 0.1)), method="bounded",
                                        options={"xatol": 1e-10})
        gap(best.x)
        assert best.fun < 2e-3  # Follow Path's polyline is this close to the true curve
        r = np.array(ref.matrix_world)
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
    rep = pathglide.bake(cam, path, frames=(1, 30), timing="sine", look_at=target)
    assert rep["objects"][0]["orientation"] == "look-at"
    frames = list(range(1, 31))
    mats = scenes.world_matrices(cam, frames)
    goals = scenes.world_matrices(target, frames)[:, :3, 3]
    assert np.ptp(goals, axis=0).max() > 5  # it really moves
    np.testing.assert_allclose(unit(-mats[:, :3, 2]), unit(goals - mats[:, :3, 3]), atol=1e-5)
    assert np.all(mats[:, 2, 1] > 0)  # +Y (the camera's up) leans to world +Z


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
