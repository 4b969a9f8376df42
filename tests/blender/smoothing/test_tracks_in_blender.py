"""Measured tracks (GPX, CSV) smoothed in real Blender: through the API, the command line,
the operator and File › Import.  The ride (``tracks.ride``) knows where the rider really
was, so the curve is judged against the truth, not against the code that made it."""

from __future__ import annotations

import hashlib
import json
import math
from pathlib import Path

import bpy
import numpy as np
import pytest
from sample_tracks import sample_track
from tracks import Ride, ride, to_gpx

import pathglide
from pathglide.addon.cli import main
from pathglide.core.errors import PathglideError

import scenes


def spline_points(spline: bpy.types.Spline) -> np.ndarray:
    if spline.type == "BEZIER":
        co = np.empty(3 * len(spline.bezier_points), np.float32)
        spline.bezier_points.foreach_get("co", co)
        return co.reshape(-1, 3).astype(np.float64)
    co = np.empty(4 * len(spline.points), np.float32)
    spline.points.foreach_get("co", co)
    return co.reshape(-1, 4)[:, :3].astype(np.float64)


def all_points(obj: bpy.types.Object) -> np.ndarray:
    return np.concatenate([spline_points(sp) for sp in obj.data.splines])


def written(tmp_path: Path, r: Ride | None = None, name: str = "lake.gpx") -> tuple[Ride, Path]:
    r = r or ride()
    f = tmp_path / name
    f.write_text(to_gpx(r), encoding="utf-8")
    return r, f


def distance_to(points: np.ndarray, polyline: np.ndarray) -> np.ndarray:
    """Distance of each point to a dense polyline (its nearest vertex), shape (n,)."""
    d = np.linalg.norm(points[:, None, :2] - polyline[None, :, :2], axis=2)
    return d.min(axis=1)


def dense_truth(r: Ride) -> np.ndarray:
    """The lake shore the rider followed, densely: a circle of radius 700 m."""
    a = np.linspace(0.0, 2 * np.pi, 20_000)
    return np.column_stack([700 * np.cos(a), 700 * np.sin(a), np.zeros_like(a)])


# ---------------------------------------------------------------------------- the API
def test_a_gpx_ride_becomes_one_spline_per_piece_nearer_the_shore_than_the_receiver(tmp_path):
    r, f = written(tmp_path)
    report = pathglide.smooth(track=f, method="gaussian:over=time")
    curve = bpy.data.objects[report["curve"]]
    # 7 receiver segments, and 2 pauses inside them: 9 pieces, never smoothed across.
    assert report["pieces"] == 9 and len(curve.data.splines) == 9
    assert report["points"] == len(r.times) - 1  # the glitch left out
    assert any("glitch" in m and "point(s) 150" in m for m in report["messages"])
    assert any("2 gap(s)" in m for m in report["messages"])
    # The report lists them too: the six new segments and the two pauses, and the glitch.
    assert report["glitches"] == [r.glitch]
    assert sorted(g["point"] for g in report["gaps"] if "without a point" in g["why"]) == r.pauses
    assert len(report["gaps"]) == 8
    # The first point of the file is the origin (x east, y north, z up, metres): back to
    # the ride's own frame, centred on the lake.
    points = all_points(curve) + r.logged[0]
    shore = dense_truth(r)
    logged_error = distance_to(np.delete(r.logged, r.glitch, axis=0), shore)
    smoothed_error = distance_to(points, shore)
    assert smoothed_error.max() < 12.0  # the glitch, 700 m out, is not on the curve
    assert np.sqrt(np.mean(smoothed_error**2)) < 0.75 * np.sqrt(np.mean(logged_error**2))
    # No spline bridges a pause: the ends of consecutive splines are as far apart as the
    # rider went while the receiver was off (about 11 m walked in each 8 s step).
    ends = [(spline_points(sp)[0], spline_points(sp)[-1]) for sp in curve.data.splines]
    for (_, end), (start, _) in zip(ends, ends[1:]):
        assert np.linalg.norm(start - end) > 2.0


def test_a_rule_by_index_on_an_uneven_track_says_so(tmp_path):
    r = ride()
    r.times[1::2] += 5.0  # steps of about 13 s and 3 s in turn
    f = tmp_path / "uneven.gpx"
    f.write_text(to_gpx(r), encoding="utf-8")
    report = pathglide.smooth(track=f)  # average, by index
    notes = [m for m in report["messages"] if "unevenly spaced in time" in m]
    assert len(notes) == 1 and "gaussian:over=time" in notes[0]
    report = pathglide.smooth(track=f, method="gaussian:over=time")
    assert not any("unevenly spaced" in m for m in report["messages"])


def test_joined_pieces_are_one_spline_through_every_piece(tmp_path):
    r, f = written(tmp_path)
    apart = bpy.data.objects[pathglide.smooth(track=f, method="tent:over=distance")["curve"]]
    joined = bpy.data.objects[pathglide.smooth(track=f, method="tent:over=distance", join_pieces=True)["curve"]]
    assert len(apart.data.splines) == 9 and len(joined.data.splines) == 1
    # Joining adds bridges; it does not move the pieces.
    np.testing.assert_allclose(spline_points(joined.data.splines[0]), all_points(apart), atol=1e-3)
    poly = bpy.data.objects[pathglide.smooth(track=f, method="tent:over=distance", join_pieces=True, curve="poly")["curve"]]
    assert len(poly.data.splines) == 1 and poly.data.splines[0].type == "POLY"
    assert len(poly.data.splines[0].points) == len(r.times) - 1


def test_origin_places_the_track_in_the_world(tmp_path):
    r, f = written(tmp_path)
    lat0, lon0 = 54.35, 18.64  # where to_gpx put the ride's (0, 0)
    report = pathglide.smooth(track=f, origin=(lat0, lon0, 100.0), curve="poly")
    pts = all_points(bpy.data.objects[report["curve"]])
    # Around the origin the tangent plane and to_gpx's degrees-to-metres agree to 0.5 %
    # (to_gpx uses a sphere of 111.32 km per degree).
    np.testing.assert_allclose(pts[0, :2], r.logged[0, :2], rtol=5e-3, atol=2.0)
    with pytest.raises(PathglideError, match="`origin`"):
        pathglide.smooth(track=f, origin="north")


def test_a_track_without_times_is_split_at_its_jumps(tmp_path):
    t = np.linspace(0, 1, 60)
    pts = np.column_stack([100 * t, 10 * np.sin(6 * t), np.zeros_like(t)])
    pts[30:] += [500.0, 0.0, 0.0]  # the receiver lost the signal in a tunnel
    csv = tmp_path / "tunnel.csv"
    csv.write_text("x,y,z\n" + "".join(f"{x!r},{y!r},{z!r}\n" for x, y, z in pts), encoding="utf-8")
    report = pathglide.smooth(track=csv)
    assert report["pieces"] == 2 and len(bpy.data.objects[report["curve"]].data.splines) == 2
    assert any("gap" in m for m in report["messages"])
    # The same CSV given as `csv` (the older name) is the same request.
    assert pathglide.smooth(csv=csv)["pieces"] == 2
    with pytest.raises(PathglideError, match="`csv` is the same as `track`"):
        pathglide.smooth(track=csv, csv=csv)


def test_bad_cleaning_thresholds_and_a_bad_file_change_nothing(tmp_path):
    _, f = written(tmp_path)
    before = set(bpy.data.objects.keys())
    with pytest.raises(PathglideError, match="`gap_time`"):
        pathglide.smooth(track=f, gap_time=-1)
    with pytest.raises(PathglideError, match="`spline`.* need `source`"):
        pathglide.smooth(track=f, spline=1)
    f.write_text("<gpx><trk><trkseg><trkpt lat='1' lon='2'></trkseg></trk></gpx>", encoding="utf-8")
    with pytest.raises(PathglideError, match="lake.gpx: not valid XML at line 1"):
        pathglide.smooth(track=f)
    assert set(bpy.data.objects.keys()) == before and len(bpy.data.curves) == 0


# ---------------------------------------------------------------------------- the command line
def test_cli_smooths_a_gpx_into_a_new_file_and_the_input_is_untouched(tmp_path, capsys):
    r, f = written(tmp_path)
    src = tmp_path / "in.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(src), copy=True)
    sha = hashlib.sha256(src.read_bytes()).hexdigest()
    out, rep = tmp_path / "out.blend", tmp_path / "report.json"
    code = main(["smooth", str(src), "--track", str(f), "--method", "bspline", "--join-pieces",
                 "--glitch-speed", "0", "--glitch-offset", "0", "-o", str(out), "--report", str(rep)])
    assert code == 0
    text = capsys.readouterr()
    assert f"Smoothed {len(r.times)} points into 'lake.smoothed'" in text.out
    report = json.loads(rep.read_text())
    assert report["pieces"] == 9 and report["points"] == len(r.times)  # glitches not looked for: kept
    assert hashlib.sha256(src.read_bytes()).hexdigest() == sha
    bpy.ops.wm.open_mainfile(filepath=str(out))
    assert len(bpy.data.objects["lake.smoothed"].data.splines) == 1
    # With the glitch kept, the B-spline is pulled towards it (700 m out): the default
    # that leaves it out is what keeps the curve on the shore.
    pts = all_points(bpy.data.objects["lake.smoothed"]) + r.logged[0]
    assert distance_to(pts, dense_truth(r)).max() > 20.0


def test_cli_names_a_bad_track_and_writes_nothing(tmp_path, capsys):
    src = tmp_path / "in.blend"
    f = tmp_path / "ride.gpx"
    f.write_text('<?xml version="1.0"?>\n<kml/>\n', encoding="utf-8")
    out = tmp_path / "out.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(src), copy=True)
    assert main(["smooth", str(src), "--track", str(f), "-o", str(out)]) == 1
    assert "ride.gpx: not a GPX file (its root element is <kml>" in capsys.readouterr().err
    assert not out.exists()
    assert main(["smooth", str(src), "--track", str(f), "--origin", "54.3", "-o", str(out)]) == 2
    assert "--origin" in capsys.readouterr().err


# ---------------------------------------------------------------------------- the operator
def test_operator_reads_a_track_into_the_active_curve(tmp_path):
    _, f = written(tmp_path)
    assert bpy.ops.pathglide.smooth_track(filepath=str(f), method="GAUSSIAN", over="TIME", join_pieces=True) == {"FINISHED"}
    curve = bpy.context.view_layer.objects.active
    assert curve.name == "lake.smoothed" and len(curve.data.splines) == 1 and curve.select_get()
    # A bad file: cancelled, nothing added.
    bad = tmp_path / "bad.gpx"
    bad.write_text("", encoding="utf-8")
    count = len(bpy.data.objects)
    with pytest.raises(RuntimeError, match="bad.gpx: the file is empty"):
        bpy.ops.pathglide.smooth_track(filepath=str(bad))
    assert len(bpy.data.objects) == count


def test_file_import_menu_offers_the_track(tmp_path):
    from pathglide.addon.ui.smoothing import draw_import_menu

    assert draw_import_menu in bpy.types.TOPBAR_MT_file_import._dyn_ui_initialize()


def test_track_curve_survives_save_and_reopen(tmp_path):
    _, f = written(tmp_path)
    report = pathglide.smooth(track=f)
    before = all_points(bpy.data.objects[report["curve"]])
    path = tmp_path / "saved.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(path))
    bpy.ops.wm.open_mainfile(filepath=str(path))
    np.testing.assert_array_equal(all_points(bpy.data.objects[report["curve"]]), before)
    assert math.isfinite(float(before.sum()))


# ---------------------------------------------------------------------------- fitting a track
def test_a_gpx_ride_fitted_and_baked_in_real_time_and_as_a_time_lapse(tmp_path):
    r, f = written(tmp_path)
    bpy.context.scene.render.fps = 25
    rider = scenes.empty("Rider")
    entry = pathglide.bake(rider, fit_positions=str(f), frames=(1, 251), step=10)["objects"][0]
    span = r.times[-1] - r.times[0]
    assert entry["time_lapse"] == pytest.approx(span / 10.0)  # 250 frames at 25 fps: 10 s
    assert any(f"a time-lapse, {span / 10:.4g}x" in m for m in entry["info"])
    assert 3.0 < entry["fit_residual_rms"] < 6.0 and entry["fit_residual_max"] < 20.0
    assert any("glitch" in m for m in entry["warnings"])
    # In real time (no frames given): the recording's seconds at the scene's rate.
    entry = pathglide.bake(scenes.empty("Live"), fit_positions=str(f), start=1, step=250)["objects"][0]
    assert entry["frame_end"] == 1 + round(span * 25) and entry["time_lapse"] == pytest.approx(1.0, abs=1e-4)


def test_hold_waits_at_a_pause_and_bridge_keeps_moving(tmp_path):
    r, f = written(tmp_path)
    bpy.context.scene.render.fps = 1  # a frame per recorded second
    pause_end = r.pauses[0]  # the first point after a 10-minute pause
    mid = int(round((r.times[pause_end - 1] + r.times[pause_end]) / 2 - r.times[0])) + 1
    held, moving = scenes.empty("Held"), scenes.empty("Moving")
    pathglide.bake(held, fit_positions=str(f), fit_gaps="hold", start=1, frames=None)
    pathglide.bake(moving, fit_positions=str(f), start=1)
    before = int(r.times[pause_end - 1] - r.times[0]) + 2
    at = lambda obj, frame: scenes.world_matrices(obj, [frame])[0, :3, 3]  # noqa: E731
    # Half way through the pause the held rider is still where the recording stopped;
    # the bridging one is half way across.
    assert np.linalg.norm(at(held, mid) - at(held, before)) < 0.5
    assert np.linalg.norm(at(moving, mid) - at(moving, before)) > 2.0


def test_the_cli_fits_a_gpx_and_reports_the_residual(tmp_path, capsys):
    _, f = written(tmp_path)
    scenes.empty("Rider")
    src, out, rep = tmp_path / "in.blend", tmp_path / "out.blend", tmp_path / "report.json"
    bpy.ops.wm.save_as_mainfile(filepath=str(src), copy=True)
    assert main(["bake", str(src), "-o", str(out), "--object", "Rider", "--fit-positions", str(f), "--frames", "1", "120",
                 "--step", "10", "--report", str(rep)]) == 0
    entry = json.loads(rep.read_text())["objects"][0]
    assert entry["fit_residual_max"] > 0 and entry["time_lapse"] > 1
    # The receiver's 7 segments, two of them split at a pause: 9 pieces.
    assert any("in 9 pieces (bridge over the gaps)" in m for m in entry["info"])


def test_the_panel_fits_a_track_file(tmp_path):
    _, f = written(tmp_path)
    rider = scenes.empty("Rider")
    bpy.context.view_layer.objects.active = rider
    assert not bpy.ops.pathglide.bake.poll()
    rider.pathglide.fit_file = str(f)
    rider.pathglide.fit_gaps = "HOLD"
    rider.pathglide.step = 50
    assert bpy.ops.pathglide.bake.poll()
    assert bpy.ops.pathglide.bake() == {"FINISHED"}
    assert rider.pathglide.record.is_baked and "RiderFitPath" in bpy.data.objects
    # The panel still says what was baked: the track, not the curve it made; a re-bake
    # fits it again and refills that curve instead of adding another.
    assert rider.pathglide.path is None and rider.pathglide.fit_file == str(f)
    assert bpy.ops.pathglide.bake() == {"FINISHED"}
    assert [o.name for o in bpy.data.objects if o.name.startswith("RiderFitPath")] == ["RiderFitPath"]
    rider.pathglide.fit_file = str(tmp_path / "missing.gpx")
    with pytest.raises(RuntimeError, match="missing.gpx"):
        bpy.ops.pathglide.bake()


# ---------------------------------------------------------------------------- public tracks
def test_a_public_ride_smoothed_stays_near_its_kept_points():
    """cerknicko-jezero.gpx: a ride round a Slovenian lake in 8 segments with pauses.
    Each piece's smoothed curve stays within 35 m of the points it smooths, 8 m RMS (a
    Gaussian over 2 typical steps, 18 s, moves them by about the receiver's noise and the
    corners it cuts; measured 2026-12-17: 28 m, the start of a segment driven at 2 s steps)."""
    report = pathglide.smooth(track=sample_track("cerknicko-jezero.gpx"), method="gaussian:over=time")
    curve = bpy.data.objects[report["curve"]]
    assert report["pieces"] == len(curve.data.splines) >= 8
    assert report["max_moved"] < 35.0 and report["rms_moved"] < 8.0
    assert any("glitch(es) in cerknicko-jezero.gpx at point(s) 236" in m for m in report["messages"])
    assert any("the path is its tracks; its 7 waypoint(s) are not part of it" in m for m in report["messages"])


def test_the_same_ride_as_csv(tmp_path):
    """The ride as a CSV (its own metres, t,x,y,z): split at its two pauses (a CSV has no
    segments), the glitch found; with a piece column, a fit keeps the segments apart."""
    r = ride()
    csv = tmp_path / "lake.csv"
    csv.write_text("t,x,y,z\n" + "".join(f"{t!r},{x!r},{y!r},{z!r}\n" for t, (x, y, z) in zip(r.times, r.logged)))
    report = pathglide.smooth(track=csv, method="gaussian:over=time")
    assert report["pieces"] == 3 and report["points"] == len(r.times) - 1
    assert any("point(s) 150" in m for m in report["messages"])
    pieces = tmp_path / "lake-pieces.csv"
    pieces.write_text("t,x,y,z,piece\n" + "".join(
        f"{t!r},{x!r},{y!r},{z!r},{k}\n" for t, (x, y, z), k in zip(r.times, r.logged, r.segments)))
    entry = pathglide.bake(scenes.empty("Rider"), fit_positions=str(pieces), frames=(1, 100), step=10)["objects"][0]
    assert any("in 9 pieces" in m for m in entry["info"]) and entry["fit_residual_max"] < 20.0
