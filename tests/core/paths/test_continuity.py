"""Continuity at joints in the lecture's terms (C0 / G1 / C1 / C2, and gaps)."""

from __future__ import annotations

import numpy as np

from pathglide.core.paths.bezier import BezierPath
from pathglide.core.paths.continuity import joint_continuity, summary
from pathglide.core.paths.families import catmull_rom, linear, natural_cubic
from pathglide.core.paths.nurbs import BSplinePath


def levels(path):
    return [j.level for j in joint_continuity(path)]


POINTS = np.array([[0, 0, 0], [2, 1, 0], [4, 0, 1], [5, 3, 0], [7, 2, 2]], float)


def test_each_family_has_its_continuity():
    assert set(levels(natural_cubic(POINTS))) == {"C2"}
    assert set(levels(catmull_rom(POINTS, "uniform"))) == {"C1"}
    assert set(levels(linear(POINTS))) == {"C0"}
    knots = [0, 0, 0, 0, 1, 2, 3, 3, 3, 3]
    cubic = BSplinePath(np.random.default_rng(0).normal(size=(6, 3)), knots, 3)
    assert set(levels(cubic)) == {"C2"}


def test_bezier_joints_g1_and_corners_and_gaps():
    p = np.array([[0, 0, 0], [3, 0, 0], [6, 0, 0]], float)
    # Aligned handles of different lengths at the middle point: G1.
    g1 = BezierPath.from_spline(p, p - [[1, 0, 0], [1, 0, 0], [1, 0, 0]], p + [[1, 0, 0], [2, 0, 0], [1, 0, 0]])
    assert levels(g1) == ["G1"]
    corner = BezierPath.from_spline(p, p - [[0, 1, 0]] * 3, p + [[1, 0, 0]] * 3)
    (joint,) = joint_continuity(corner)
    assert joint.level == "C0" and abs(joint.angle - 90.0) < 1e-9
    ctrl = np.array([[[0, 0, 0], [1, 0, 0], [2, 0, 0], [3, 0, 0]], [[3, 1, 0], [4, 1, 0], [5, 1, 0], [6, 1, 0]]], float)
    assert levels(BezierPath(ctrl)) == ["gap"]
    assert summary(joint_continuity(corner)) == "C0 at joint 1 (90.0°)"


def test_the_closing_joint_of_a_cyclic_path():
    assert levels(natural_cubic(POINTS, cyclic=True)) == ["C2"] * 5
    assert len(joint_continuity(catmull_rom(POINTS, cyclic=True))) == 5


def test_summary_wording():
    assert summary(joint_continuity(natural_cubic(POINTS))) == "C2 at all 3 joints"
    assert summary([]) == "no joints (a single piece)"


def test_handles_on_the_knot_do_not_hide_a_corner():
    # With a handle on its knot a side's first derivative vanishes and the curve
    # arrives along -P'': a 90-degree turn there is a corner, not "G1" or "C1".
    p0, p1, p2 = np.array([0, 0, 0.0]), np.array([1, 0, 0.0]), np.array([1, 1, 0.0])
    one = BezierPath(np.array([[p0, p0 + [0.3, 0, 0], p1, p1], [p1, p1 + [0, 0.3, 0], p2 - [0, 0.3, 0], p2]]))
    both = BezierPath(np.array([[p0, p0 + [0.3, 0, 0], p1, p1], [p1, p1, p2 - [0, 0.3, 0], p2]]))
    for path in (one, both):
        (joint,) = joint_continuity(path)
        assert joint.level == "C0" and abs(joint.angle - 90.0) < 1e-9
    # Straight on with both handles on the knot: the direction carries on.
    p2 = np.array([2, 0, 0.0])
    straight = BezierPath(np.array([[p0, p0 + [0.3, 0, 0], p1, p1], [p1, p1, p2 - [0.3, 0, 0], p2]]))
    (joint,) = joint_continuity(straight)
    assert joint.level in ("G1", "C1", "C2") and joint.angle < 1e-6
