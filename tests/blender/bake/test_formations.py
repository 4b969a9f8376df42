"""Formations, offsets, laps and cycles (`spacing`, `stagger`, `offset`, `laps`, `cycle`).

Gaps are measured on the baked keys against an independent evaluation of the curve
Blender stores: its Bézier control points (``scenes.stored_segments``) evaluated here
by the Bernstein form on a dense grid, and arc length as the polyline's length.
"""

from __future__ import annotations

import bpy
import numpy as np
import pytest

import pathglide
from pathglide.addon.cli import main
from pathglide.core.errors import InvalidParameterError

import reference as ref
import scenes

LOOP = [(0, 0, 0), (4, 0, 0.5), (5, 4, 1), (0, 5, 0), (-2, 2, -0.5)]
DENSE = 40000  # samples per segment: arc length by the polyline to ~1e-8, places to ~L/(2·m·DENSE)


def dense_polyline(curve_obj):
    """Points (N, 3) and arc length (N,) of the stored Bézier spline, by the Bernstein form."""
    pts, _, s = ref.dense_bezier(scenes.stored_segments(curve_obj), DENSE)
    return pts, s


def arc_lengths(positions, pts, s):
    """Arc length (F,) of each position (F, 3), by the nearest point of the dense polyline."""
    return np.array([s[np.argmin(((pts - p) ** 2).sum(axis=1))] for p in positions])


def baked(obj, frames):
    m = scenes.world_matrices(obj, frames)
    return m[:, :3, 3], m[:, :3, :3]


def wagons(*numbers):
    return [scenes.empty(f"Wagon.{n}") for n in numbers]


def test_spacing_keeps_gaps_in_arc_length_in_natural_name_order():
    path = scenes.bezier_curve("Track")
    wagons(10, 1, 2)  # created out of order: natural name order decides, Wagon.2 before Wagon.10
    report = pathglide.bake("Wagon*", path, frames=(1, 60), timing="sine", spacing=0.75)
    pts, s = dense_polyline(path)
    tol = 2 * s[-1] / (len(s) - 1) + 1e-5
    frames = list(range(1, 61))
    lead = arc_lengths(baked(bpy.data.objects["Wagon.1"], frames)[0], pts, s)
    assert lead[0] == pytest.approx(0.0, abs=tol) and lead[-1] == pytest.approx(s[-1], abs=tol)
    for k, name in ((1, "Wagon.2"), (2, "Wagon.10")):
        follower = arc_lengths(baked(bpy.data.objects[name], frames)[0], pts, s)
        # Exactly k·D behind wherever there is room; held at the start (open path) before.
        expected = np.maximum(lead - k * 0.75, 0.0)
        np.testing.assert_allclose(follower, expected, atol=tol)
        assert np.any(lead - k * 0.75 < 0) and np.any(follower > tol)
    entry = {o.object: o for o in report.objects}
    assert any("waits at the start" in m for m in entry["Wagon.10"].info)
    assert any("behind 'Wagon.1'" in m for m in entry["Wagon.2"].info)


def test_stagger_shifts_each_follower_by_f_frames():
    path = scenes.bezier_curve("Track")
    wagons(1, 2, 3)
    report = pathglide.bake("Wagon*", path, frames=(1, 40), timing="sine", stagger=7)
    ranges = {o.object: (o.frame_start, o.frame_end) for o in report.objects}
    assert ranges == {"Wagon.1": (1, 40), "Wagon.2": (8, 47), "Wagon.3": (15, 54)}
    lead, lead_rot = baked(bpy.data.objects["Wagon.1"], range(1, 41))
    for k in (1, 2):
        pos, rot = baked(bpy.data.objects[f"Wagon.{k + 1}"], range(1 + 7 * k, 41 + 7 * k))
        np.testing.assert_allclose(pos, lead, atol=1e-5)
        np.testing.assert_allclose(rot, lead_rot, atol=1e-5)
        before, _ = baked(bpy.data.objects[f"Wagon.{k + 1}"], [1])
        np.testing.assert_allclose(before[0], lead[0], atol=1e-5)  # waits at the start until its turn


def test_offset_per_object_in_a_spec_file(tmp_path):
    path = scenes.bezier_curve("Track")
    scenes.empty("Car")
    scenes.empty("Van")
    src = tmp_path / "in.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(src), copy=True)
    spec = tmp_path / "shot.toml"
    spec.write_text(
        '[defaults]\npath = "Track"\nframes = [1, 30]\ntiming = "constant"\n\n'
        '[[bake]]\nobjects = ["Car"]\noffset = 1.5\n\n[[bake]]\nobjects = ["Van"]\noffset = 3.25\n',
        encoding="utf-8",
    )
    out = tmp_path / "out.blend"
    assert main(["bake", str(src), "-o", str(out), "--spec", str(spec)]) == 0
    bpy.ops.wm.open_mainfile(filepath=str(out))
    path = bpy.data.objects["Track"]
    pts, s = dense_polyline(path)
    tol = 2 * s[-1] / (len(s) - 1) + 1e-5
    length = s[-1]
    for name, offset in (("Car", 1.5), ("Van", 3.25)):
        got = arc_lengths(baked(bpy.data.objects[name], range(1, 31))[0], pts, s)
        expected = np.minimum(offset + length * np.arange(30) / 29, length)  # then waits at the end
        np.testing.assert_allclose(got, expected, atol=tol)


@pytest.mark.parametrize("orientation", ["tangent", "rmf"])
def test_laps_are_continuous_through_the_seam(orientation):
    path = scenes.auto_bezier_curve("Loop", LOOP, cyclic=True)
    scenes.empty("Runner")
    report = pathglide.bake("Runner", path, frames=(1, 121), timing="constant", laps=3, orientation=orientation)
    pts, s = dense_polyline(path)
    length = s[-1]
    assert report.objects[0].path_length == pytest.approx(length, rel=1e-6)
    pos, rot = baked(bpy.data.objects["Runner"], range(1, 122))
    steps = np.linalg.norm(np.diff(pos, axis=0), axis=1)
    # Constant speed: 3 laps in 120 frame steps, chords of equal arcs, none jumping at the seam.
    arc = 3 * length / 120
    assert steps.max() <= arc * (1 + 1e-4) and steps.min() > 0.8 * arc
    np.testing.assert_allclose(pos[0], pos[40], atol=1e-4)  # a lap every 40 frames
    np.testing.assert_allclose(pos[0], pos[120], atol=1e-4)
    np.testing.assert_allclose(rot[0], rot[40], atol=2e-3)
    angles = np.degrees(np.arccos(np.clip((np.einsum("fij,fij->f", rot[:-1], rot[1:]) - 1) / 2, -1, 1)))
    median = np.median(angles)
    assert angles.max() < 4 * median + 0.5  # no snap at the seams (frames 40-41, 80-81)


def test_cycle_first_frame_is_the_frame_after_the_last():
    path = scenes.auto_bezier_curve("Loop", LOOP, cyclic=True)
    scenes.empty("Loop.A")
    scenes.empty("Loop.B")
    pathglide.bake("Loop.A", path, frames=(1, 48), timing="constant", cycle=True, laps=2, orientation="rmf")
    # The same motion without the cycle over one more frame: its frame 49 is the cycle's frame 1 again.
    pathglide.bake("Loop.B", path, frames=(1, 49), timing="constant", laps=2, orientation="rmf")
    pos_a, rot_a = baked(bpy.data.objects["Loop.A"], range(1, 49))
    pos_b, rot_b = baked(bpy.data.objects["Loop.B"], range(1, 50))
    np.testing.assert_allclose(pos_a, pos_b[:48], atol=1e-5)
    np.testing.assert_allclose(pos_b[48], pos_a[0], atol=1e-4)
    np.testing.assert_allclose(rot_b[48], rot_a[0], atol=2e-3)
    assert bpy.data.objects["Loop.A"].pathglide.cycle  # kept in the panel's settings


def test_cycle_with_stagger_is_a_phase_within_the_loop():
    path = scenes.auto_bezier_curve("Loop", LOOP, cyclic=True)
    wagons(1, 2)
    report = pathglide.bake("Wagon*", path, frames=(1, 48), timing="constant", cycle=True, stagger=6)
    assert {(o.frame_start, o.frame_end) for o in report.objects} == {(1, 48)}
    lead, _ = baked(bpy.data.objects["Wagon.1"], range(1, 49))
    follower, _ = baked(bpy.data.objects["Wagon.2"], range(1, 49))
    np.testing.assert_allclose(follower, np.roll(lead, 6, axis=0), atol=1e-4)


def refused(match, *args, **kwargs):
    before = scenes.fcurve_snapshot()
    with pytest.raises((pathglide.BakeError, InvalidParameterError), match=match):
        pathglide.bake(*args, **kwargs)
    assert scenes.fcurve_snapshot() == before


def test_bad_input_is_refused_and_changes_nothing():
    path = scenes.bezier_curve("Track")
    wagons(1, 2, 3)
    refused(r"`laps` needs a closed path, and 'Track' is open", "Wagon*", path, frames=(1, 20), laps=2)
    refused(r"`cycle` needs a closed path", "Wagon*", path, frames=(1, 20), cycle=True)
    refused(r"`spacing` \(10\) for 3 objects makes a formation 20 long, not shorter than the open path 'Track'",
            "Wagon*", path, frames=(1, 20), spacing=10)
    refused(r"`offset` \(99\) is longer than the open path 'Track'", "Wagon*", path, frames=(1, 20), offset=99)
    for name in ("spacing", "stagger", "offset"):
        refused(rf"`{name}` must be", "Wagon*", path, frames=(1, 20), **{name: -1})
    refused(r"`laps` must be a whole number of at least 1", "Wagon*", path, frames=(1, 20), laps=0)


def test_spacing_with_one_object_is_a_note():
    path = scenes.bezier_curve("Track")
    scenes.empty("Solo")
    report = pathglide.bake("Solo", path, frames=(1, 20), spacing=2, stagger=3)
    (entry,) = report.objects
    assert entry.status == "baked" and (entry.frame_start, entry.frame_end) == (1, 20)
    assert any("with one object they change nothing" in m for m in entry.info)


def test_cli_flags(tmp_path):
    scenes.auto_bezier_curve("Loop", LOOP, cyclic=True)
    wagons(1, 2)
    src = tmp_path / "in.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(src), copy=True)
    out = tmp_path / "out.blend"
    assert main(["bake", str(src), "-o", str(out), "--path", "Loop", "--object", "Wagon*", "--frames", "1", "40",
                 "--timing", "constant", "--spacing", "1.25", "--laps", "2", "--cycle", "--offset", "0.5"]) == 0
    bpy.ops.wm.open_mainfile(filepath=str(out))
    pts, s = dense_polyline(bpy.data.objects["Loop"])
    tol = 2 * s[-1] / (len(s) - 1) + 1e-5
    a = arc_lengths(baked(bpy.data.objects["Wagon.1"], range(1, 41))[0], pts, s)
    b = arc_lengths(baked(bpy.data.objects["Wagon.2"], range(1, 41))[0], pts, s)
    gap = np.mod(a - b, s[-1])
    np.testing.assert_allclose(gap, 1.25, atol=tol)
    assert a[0] == pytest.approx(0.5, abs=tol)
    assert main(["bake", str(src), "-o", str(out), "--path", "Loop", "--object", "Wagon*", "--spacing", "-1"]) == 2
