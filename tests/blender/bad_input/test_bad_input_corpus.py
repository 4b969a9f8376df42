"""A corpus of bad input, each case run through the public entry points.

Every case is a small named function that builds its scene (from the factory scene of
``conftest.py``) and returns the call to make.  Its expected outcome is

- ``reject``: a :class:`~pathglide.core.errors.PathglideError` (``BakeError``,
  ``InvalidParameterError``, ``SpecError`` ...) whose message matches the case's
  regex -- it names the thing at fault -- and nothing in the file changed: F-Curves,
  transforms, bake records, curve geometry, the current frame, and no data-block was
  added or removed; for the command line, exit code 1 or 2 with the message on stderr,
  no traceback, the input file's bytes unchanged and no output written;
- ``handle``: a correct result (baked, positions on the path, keys finite -- the
  factory-scene fixture checks every F-Curve for non-finite keys after each test) and
  the warning or info message the input deserves.

A case that shows a bug in the code under test is kept, marked ``xfail(strict=True)``
with the reason (``bug=``; see ``BUGS`` below) until the bug is fixed; the 21 this corpus
found on 2026-12-14 are fixed and are plain cases now.  ``CORPUS`` holds every case; ``CASE_IDS`` their
test ids.
"""

from __future__ import annotations

import contextlib
import dataclasses
import hashlib
import io
import re
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import bpy
import numpy as np
import pytest

import pathglide
from pathglide.addon.cli import main as cli_main
from pathglide.core.errors import PathglideError
from pathglide.core.timing import timing_names

import reference as ref
import scenes

REJECT, HANDLE = "reject", "handle"
NAN, INF = float("nan"), float("inf")


# ---------------------------------------------------------------------------- the case model
@dataclasses.dataclass
class Run:
    """What a case's builder returns.

    Attributes
    ----------
    call : callable
        The API call (``pathglide.bake`` / ``smooth`` / ``clear_bake``); for the
        command line, ``argv`` is used instead.
    check : callable, optional
        ``handle``: called with the call's result (or, for the CLI, the stderr text)
        and asserts it is right.  ``reject``: called with the exception.
    argv : list of str, optional
        Command-line arguments for ``pathglide.addon.cli.main``.
    src, dst : Path, optional
        The CLI's input file (its bytes must not change) and output (not written on
        a rejection).
    code : int
        The CLI exit code a rejection must give (2 bad usage, 1 a failed bake).
    """

    call: Callable[[], Any] | None = None
    check: Callable[[Any], None] | None = None
    argv: list[str] | None = None
    src: Path | None = None
    dst: Path | None = None
    code: int = 2


@dataclasses.dataclass(frozen=True)
class Case:
    """One corpus entry: a builder ``f(tmp_path) -> Run``, the outcome, and a regex.

    For ``reject`` the regex must match the error message; for ``handle`` it must match
    one of the report's warnings or info messages (empty: no message required).
    """

    build: Callable[[Path], Run]
    outcome: str
    match: str = ""
    bug: str | None = None

    @property
    def id(self) -> str:
        return self.build.__name__


CASES: list[Case] = []


def case(outcome: str, match: str = "", bug: str | None = None) -> Callable[[Callable[[Path], Run]], Callable[[Path], Run]]:
    """Register the decorated builder as a corpus case."""

    def register(build: Callable[[Path], Run]) -> Callable[[Path], Run]:
        CASES.append(Case(build, outcome, match, bug))
        return build

    return register


def add(name: str, build: Callable[[Path], Run], outcome: str, match: str = "", bug: str | None = None) -> None:
    """Register a generated builder under its own name."""
    build.__name__ = build.__qualname__ = name
    CASES.append(Case(build, outcome, match, bug))


# ---------------------------------------------------------------------------- scene helpers
def later(fn: Callable[..., Any], *args: Any, **kwargs: Any) -> Callable[[], Any]:
    """The call ``fn(*args, **kwargs)`` for later; the arguments (objects the case
    makes) are evaluated now, before the file's state is taken."""
    return lambda: fn(*args, **kwargs)


def drone(name: str = "Drone") -> bpy.types.Object:
    return scenes.empty(name)


def s_curve(name: str = "Path") -> bpy.types.Object:
    return scenes.bezier_curve(name)


def line_segments(points: Sequence[Sequence[float]]) -> np.ndarray:
    """A polyline as cubic Bézier segments with evenly spaced handles, (m, 4, 3)."""
    p = np.asarray(points, dtype=float)
    a, b = p[:-1], p[1:]
    return np.stack([a, a + (b - a) / 3, a + 2 * (b - a) / 3, b], axis=1)


def stored_poly_points(obj: bpy.types.Object) -> np.ndarray:
    sp = obj.data.splines[0]
    return np.array([tuple(pt.co)[:3] for pt in sp.points], dtype=float)


def baked_positions(obj: bpy.types.Object, frames: Sequence[int]) -> np.ndarray:
    """World positions as Blender evaluates the baked keys."""
    return scenes.world_matrices(obj, frames)[:, :3, 3]


def assert_follows(obj, segments, frames, frame_range, rel=1e-6, fraction=None, length=None):
    """Positions at ``frames`` lie on the exact curve (de Casteljau and quadrature from
    tests/support/reference.py) within ``rel`` of its length, at the arc length the
    timing asks for (``fraction(t)``, constant speed by default)."""
    length = ref.length(segments) if length is None else length
    fraction = fraction or (lambda t: t)
    a, b = frame_range
    for f, p in zip(frames, baked_positions(obj, frames)):
        assert np.isfinite(p).all()
        u, dist = ref.closest(segments, p)
        assert dist <= rel * length, f"frame {f}: {dist:.3g} off the path (length {length:.6g})"
        s = ref.length(segments, 0.0, u)
        want = fraction((f - a) / (b - a)) * length
        assert abs(s - want) <= rel * length, f"frame {f}: at arc length {s:.9g}, want {want:.9g}"


def assert_proper_rotations(obj, frames):
    """Orthonormal, right-handed world rotations (no NaN, no skew)."""
    for m in scenes.world_matrices(obj, frames):
        r = m[:3, :3]
        np.testing.assert_allclose(r.T @ r, np.eye(3), atol=1e-5)
        assert np.linalg.det(r) == pytest.approx(1.0, abs=1e-5)


def entry(report: dict) -> dict:
    (only,) = report["objects"]
    assert only["status"] == "baked" and only["error"] is None
    return only


def location_key_frames(obj) -> np.ndarray:
    return scenes.keys(obj, "location", 0)[:, 0]


def save_input(tmp: Path, name: str = "in.blend") -> Path:
    path = tmp / name
    bpy.ops.wm.save_as_mainfile(filepath=str(path), copy=True)
    return path


def cli_scene(tmp: Path) -> tuple[Path, Path]:
    """The command line's input: a curve 'Path', an empty 'Drone', a camera 'Cam'."""
    s_curve("Path")
    drone("Drone")
    scenes.camera("Cam")
    return save_input(tmp), tmp / "out.blend"


def link_from_library(tmp: Path, build: Callable[[], None], names: Sequence[str], kind: str = "objects") -> list:
    """Save a library file made by ``build``, start a fresh file, link ``names`` from it
    (objects are linked into the scene's collection)."""
    build()
    lib = tmp / "library.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(lib), copy=True)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    with bpy.data.libraries.load(str(lib), link=True) as (_src, dst):
        setattr(dst, kind, list(names))
    linked = list(getattr(dst, kind))
    assert all(d is not None and d.library is not None for d in linked)
    if kind == "objects":
        for obj in linked:
            bpy.context.scene.collection.objects.link(obj)
    return linked


# ============================================================================ degenerate curves
@case(REJECT, r"Spline 0 of the curve 'Dots': The path has zero length \(all its points coincide\)")
def poly_all_points_equal(tmp):
    path = scenes.poly_curve("Dots", [(2, -1, 3)] * 4)
    return Run(later(pathglide.bake, drone(), path, frames=(1, 10)))


@case(REJECT, r"Spline 0 of the curve 'Knot': The path has zero length")
def nurbs_all_points_equal(tmp):
    path = scenes.nurbs_curve("Knot", [(1, 1, 1, 1)] * 5)
    return Run(later(pathglide.bake, drone(), path, frames=(1, 10)))


@case(REJECT, r"Spline 0 of the curve 'Path': The path has zero length")
def curve_object_scaled_to_zero(tmp):
    path = s_curve()
    path.scale = (0, 0, 0)
    return Run(later(pathglide.bake, drone(), path, frames=(1, 10)))


@case(HANDLE)
def bezier_with_a_zero_length_segment(tmp):
    # Points 1 and 2 coincide with their handles on them: segment 1 has length zero.
    pts = [(0, 0, 0), (1, 0, 0), (1, 0, 0), (2, 1, 0)]
    left = [(-1, 0, 0), (0.6, 0, 0), (1, 0, 0), (1.6, 0.6, 0)]
    right = [(0.3, 0, 0), (1, 0, 0), (1.4, 0.2, 0), (3, 2, 0)]
    path = scenes.bezier_curve("Gap", pts, left, right)
    obj = drone()

    def check(report):
        e = entry(report)
        segs = scenes.stored_segments(path)
        assert e["path_length"] == pytest.approx(ref.length(segs), rel=1e-9)
        assert_follows(obj, segs, [1, 4, 8, 10, 11, 13, 17, 21], (1, 21))
        assert_proper_rotations(obj, [1, 10, 11, 12, 21])

    return Run(later(pathglide.bake, obj, path, frames=(1, 21), timing="constant"), check)


@case(HANDLE)
def poly_with_repeated_points(tmp):
    pts = [(0, 0, 0), (3, 0, 0), (3, 0, 0), (3, 0, 0), (3, 4, 0)]
    path = scenes.poly_curve("Stutter", pts)
    obj = drone()

    def check(report):
        assert entry(report)["path_length"] == pytest.approx(7.0, rel=1e-12)
        assert_follows(obj, line_segments(pts[:2] + pts[3:]), [1, 5, 9, 13, 15], (1, 15))
        assert_proper_rotations(obj, [1, 7, 8, 9, 15])

    return Run(later(pathglide.bake, obj, path, frames=(1, 15), timing="constant"), check)


@case(HANDLE)
def corner_with_handles_on_their_knots(tmp):
    # Handles on their knots: straight segments whose speed falls to zero at each knot,
    # and a 90 degree corner there.
    pts = [(0, 0, 0), (2, 2, 0), (4, 0, 0)]
    path = scenes.bezier_curve("Corner", pts, pts, pts)
    obj = drone()

    def check(report):
        e = entry(report)
        assert e["path_length"] == pytest.approx(4 * np.sqrt(2), rel=1e-9)
        assert_follows(obj, scenes.stored_segments(path), [1, 3, 6, 11, 16, 21], (1, 21))
        assert_proper_rotations(obj, [1, 10, 11, 12, 21])

    return Run(later(pathglide.bake, obj, path, frames=(1, 21), timing="constant"), check)


@case(HANDLE)
def cusp_inside_a_segment(tmp):
    # P'(1/2) = 0: the curve comes to a point and turns back along itself.
    pts = [(-1, 0, 0), (1, 0, 0)]
    left = [(-2, 0, 0), (-1, 1, 0)]
    right = [(1, 1, 0), (2, 0, 0)]
    path = scenes.bezier_curve("Cusp", pts, left, right)
    obj = drone()

    def check(report):
        segs = scenes.stored_segments(path)
        np.testing.assert_allclose(ref.derivative(segs[0], 0.5), 0, atol=1e-12)
        e = entry(report)
        assert e["path_length"] == pytest.approx(ref.length(segs), rel=1e-8)
        assert_follows(obj, segs, [1, 5, 10, 11, 12, 16, 21], (1, 21))
        assert_proper_rotations(obj, [1, 10, 11, 12, 21])

    return Run(later(pathglide.bake, obj, path, frames=(1, 21), timing="constant"), check)


@case(REJECT, r"Spline 0 of the curve 'Lone' has 1 point\(s\); a path needs at least two")
def poly_with_a_single_point(tmp):
    path = scenes.poly_curve("Lone", [(1, 2, 3)])
    return Run(later(pathglide.bake, drone(), path, frames=(1, 10)))


@case(REJECT, r"Spline 0 of the curve 'Lone'.*1 point\(s\); a NURBS spline needs at least two")
def nurbs_with_a_single_point(tmp):
    path = scenes.nurbs_curve("Lone", [(1, 2, 3, 1)], order=2)
    return Run(later(pathglide.bake, drone(), path, frames=(1, 10)))


@case(HANDLE, r"The path is straight, so the Frenet frame has no normal; the up reference is used")
def straight_line_with_frenet(tmp):
    path = scenes.poly_curve("Line", [(0, 0, 0), (6, 0, 0)])
    obj = drone()

    def check(report):
        entry(report)
        assert_follows(obj, line_segments([(0, 0, 0), (6, 0, 0)]), [1, 4, 10], (1, 10))
        for m in scenes.world_matrices(obj, [1, 5, 10]):
            np.testing.assert_allclose(m[:3, 1], (1, 0, 0), atol=1e-6)  # +Y forward, along the line
            np.testing.assert_allclose(m[:3, 2], (0, 0, 1), atol=1e-6)  # +Z up: the up reference

    return Run(later(pathglide.bake, obj, path, frames=(1, 10), timing="constant", orientation="frenet"), check)


@case(HANDLE, r"The path is straight, so the Frenet frame has no normal")
def straight_bezier_with_frenet_on_a_camera(tmp):
    pts = [(0, 0, 0), (0, 6, 0)]
    path = scenes.bezier_curve("Rail", pts, [(0, -2, 0), (0, 4, 0)], [(0, 2, 0), (0, 8, 0)])
    cam = scenes.camera("Cam")

    def check(report):
        entry(report)
        for m in scenes.world_matrices(cam, [1, 5, 10]):
            np.testing.assert_allclose(-m[:3, 2], (0, 1, 0), atol=1e-6)  # a camera looks down -Z
            np.testing.assert_allclose(m[:3, 1], (0, 0, 1), atol=1e-6)

    return Run(later(pathglide.bake, cam, path, frames=(1, 10), orientation="frenet"), check)


@case(REJECT, r"Spline 0 of the curve 'Ring': The path has zero length")
def closed_curve_of_two_coincident_points(tmp):
    pts = [(1, 1, 1)] * 2
    path = scenes.bezier_curve("Ring", pts, pts, pts, cyclic=True)
    return Run(later(pathglide.bake, drone(), path, frames=(1, 10)))


@case(REJECT, r"Spline 0 of the curve 'Ring': The path has zero length")
def closed_poly_of_two_coincident_points(tmp):
    path = scenes.poly_curve("Ring", [(1, 1, 1), (1, 1, 1)], cyclic=True)
    return Run(later(pathglide.bake, drone(), path, frames=(1, 10)))


@case(HANDLE)
def closed_figure_eight_on_two_coincident_knots(tmp):
    # Two knots in the same place but handles out: two loops, a closed path of length > 0.
    pts = [(0, 0, 0), (0, 0, 0)]
    left = [(1, -1, 0), (-1, 1, 0)]
    right = [(1, 1, 0), (-1, -1, 0)]
    path = scenes.bezier_curve("Eight", pts, left, right, cyclic=True)
    obj = drone()

    def check(report):
        segs = scenes.stored_segments(path)
        assert len(segs) == 2
        e = entry(report)
        assert e["path_length"] == pytest.approx(ref.length(segs), rel=1e-8)
        # (not at frames 11 and 21: back on the knot, where the nearest point is ambiguous)
        assert_follows(obj, segs, [1, 4, 8, 14, 18], (1, 21))
        assert_proper_rotations(obj, [1, 11, 21])

    return Run(later(pathglide.bake, obj, path, frames=(1, 21), timing="constant", orientation="rmf"), check)


# ============================================================================ NaN and inf
_NAN_MESSAGE_BUG = (
    "addon/scene_io.py _legacy_spline: the PathError of BezierPath.from_spline/from_polyline (Bézier and Poly "
    "splines) is not prefixed with 'Spline i of the curve NAME' as NURBS errors are, so the message "
    "('Segment 0 has a non-finite coordinate (NaN or inf).') does not say which curve is at fault"
)


@case(REJECT, r"curve 'Bad'.*non-finite coordinate")
def nan_in_a_bezier_point(tmp):
    path = s_curve("Bad")
    path.data.splines[0].bezier_points[1].co = (NAN, 0, 0)
    return Run(later(pathglide.bake, drone(), path, frames=(1, 10)))


@case(REJECT, r"curve 'Bad'.*non-finite coordinate")
def nan_in_a_bezier_handle(tmp):
    path = s_curve("Bad")
    path.data.splines[0].bezier_points[2].handle_right = (0, NAN, 0)
    return Run(later(pathglide.bake, drone(), path, frames=(1, 10)))


@case(REJECT, r"curve 'Bad'.*non-finite coordinate")
def inf_in_a_poly_point(tmp):
    path = scenes.poly_curve("Bad", [(0, 0, 0), (1, 0, 0), (2, 1, 0)])
    # Assigning inf through RNA clamps it to FLT_MAX; foreach_set stores it as it is.
    co = np.array([0, 0, 0, 1, 1, 0, INF, 1, 2, 1, 0, 1], dtype=np.float32)
    path.data.splines[0].points.foreach_set("co", co)
    assert np.isinf(path.data.splines[0].points[1].co[2])
    return Run(later(pathglide.bake, drone(), path, frames=(1, 10)))


@case(REJECT, r"Spline 0 of the curve 'Bad': Control point 1 is not finite")
def nan_in_a_nurbs_point(tmp):
    path = scenes.nurbs_curve("Bad", [(0, 0, 0, 1), (1, NAN, 0, 1), (2, 1, 0, 1), (3, 1, 0, 1)])
    return Run(later(pathglide.bake, drone(), path, frames=(1, 10)))


@case(REJECT, r"Spline 0 of the curve 'Bad': point 1 has NURBS weight nan; weights must be positive")
def nan_nurbs_weight(tmp):
    path = scenes.nurbs_curve("Bad", [(0, 0, 0, 1), (1, 0, 0, NAN), (2, 1, 0, 1), (3, 1, 0, 1)])
    return Run(later(pathglide.bake, drone(), path, frames=(1, 10)))


@case(REJECT, r"The path 'Path' has a non-finite location, rotation or scale")
def nan_in_the_curve_objects_location(tmp):
    path = s_curve()
    path.location = (NAN, 0, 0)
    return Run(later(pathglide.bake, drone(), path, frames=(1, 10)))


@case(REJECT, r"'Drone'.*location\[0\].*(non-finite|beyond single precision)")
def coordinates_at_plus_and_minus_float_max(tmp):
    # inf assigned through RNA is clamped to FLT_MAX: finite, but positions beyond what
    # a float32 key holds once the object is halfway.
    path = scenes.poly_curve("Huge", [(0, 0, 0), (1, 0, 0)])
    path.data.splines[0].points[0].co = (-INF, 0, 0, 1)
    path.data.splines[0].points[1].co = (INF, 0, 0, 1)
    assert path.data.splines[0].points[1].co[0] == np.finfo(np.float32).max
    return Run(later(pathglide.bake, drone(), path, frames=(1, 10)))


@case(REJECT, r"`path_points` must be at least two finite points")
def nan_in_points_passed_as_the_path(tmp):
    return Run(later(pathglide.bake, drone(), [(0, 0, 0), (1, NAN, 0), (2, 0, 0)], frames=(1, 10)))


@case(REJECT, r"`look_at` must be an object name or a point \(x, y, z\), got \(inf")
def inf_look_at_point(tmp):
    return Run(later(pathglide.bake, scenes.camera("Cam"), s_curve(), frames=(1, 10), look_at=(INF, 0, 0)))


@case(REJECT, r"`up` must be a finite, non-zero direction, got \(0\.0, nan")
def nan_up_direction(tmp):
    return Run(later(pathglide.bake, drone(), s_curve(), frames=(1, 10), up=(0, NAN, 1)))


@case(REJECT, r"Orientation key 0 must be five finite numbers \(at, w, x, y, z\), got \(1\.0, nan")
def nan_in_orientation_keys(tmp):
    return Run(later(pathglide.bake, drone(), s_curve(), frames=(1, 10), orientation="keys",
                                      orientation_keys=[(1, NAN, 0, 0, 0), (10, 1, 0, 0, 0)]))


@case(REJECT, r"Key 0 of the timing keys has no distance s")
def nan_in_timing_keys(tmp):
    return Run(later(pathglide.bake, drone(), s_curve(), frames=(1, 10), timing_keys=[(0, NAN), (1, 1)]))


@case(REJECT, r"Point 1 of the track is not finite")
def nan_in_positions_to_fit(tmp):
    rows = [(0, 0, 0, 0), (1, NAN, 0, 0), (2, 1, 1, 0), (3, 2, 0, 0), (4, 3, 1, 1)]
    return Run(later(pathglide.bake, drone(), frames=(1, 10), fit_positions=rows))


@case(REJECT, r"The time of point 2 of the track is inf")
def infinite_time_in_positions_to_fit(tmp):
    rows = [(0, 0, 0, 0), (1, 1, 0, 0), (float("inf"), 1, 1, 0), (3, 2, 0, 0), (4, 3, 1, 1)]
    return Run(later(pathglide.bake, drone(), frames=(1, 10), fit_positions=rows))


@case(HANDLE, r"1 point\(s\) of the track had no time; interpolated")
def missing_time_in_positions_to_fit(tmp):
    rows = [(0, 0, 0, 0), (1, 1, 0, 0), (NAN, 2, 1, 0), (3, 3, 0, 0), (4, 4, 1, 1), (5, 5, 0, 1)]

    def check(report: Any) -> None:
        assert report.objects[0].status == "baked" and report.objects[0].fit_residual_max < 1.0

    return Run(later(pathglide.bake, drone(), frames=(1, 10), fit_positions=rows, fit_order=2), check)


# ============================================================================ scale
@case(HANDLE)
def coordinates_of_a_million(tmp):
    pts = [(0, 0, 0), (1e6, 0, 0), (1e6, 1e6, 0), (-1e6, 1e6, 1e6)]
    path = scenes.poly_curve("Far", pts)
    obj = drone()

    def check(report):
        exact = stored_poly_points(path)
        length = float(np.linalg.norm(np.diff(exact, axis=0), axis=1).sum())
        e = entry(report)
        assert e["path_length"] == pytest.approx(length, rel=1e-12)
        assert not e["warnings"]
        # float32 keys of a million hold about 0.06: relative accuracy 1e-7 of the length.
        assert_follows(obj, line_segments(exact), [1, 7, 14, 20, 31], (1, 31), rel=1e-7, length=length)

    return Run(later(pathglide.bake, obj, path, frames=(1, 31), timing="constant", turn_warning=0), check)  # corners snap


@case(HANDLE)
def coordinates_of_a_millionth(tmp):
    pts = [(0, 0, 0), (1e-6, 0, 0), (1e-6, 1e-6, 0), (-1e-6, 1e-6, 1e-6)]
    path = scenes.poly_curve("Tiny", pts)
    obj = drone()

    def check(report):
        exact = stored_poly_points(path)  # float32 as Blender stores them
        length = float(np.linalg.norm(np.diff(exact, axis=0), axis=1).sum())
        e = entry(report)
        assert e["path_length"] == pytest.approx(length, rel=1e-9)
        assert not e["warnings"]
        assert_follows(obj, line_segments(exact), [1, 7, 14, 20, 31], (1, 31), rel=1e-6, length=length)
        assert_proper_rotations(obj, [1, 10, 20, 31])

    return Run(later(pathglide.bake, obj, path, frames=(1, 31), timing="constant", turn_warning=0), check)  # corners snap


@case(HANDLE)
def bezier_scaled_down_a_millionfold_by_its_object(tmp):
    path = s_curve("Small")
    path.scale = (1e-6, 1e-6, 1e-6)
    bpy.context.view_layer.update()
    obj = drone()

    def check(report):
        segs = scenes.stored_segments(path)
        length = ref.length(segs)
        assert entry(report)["path_length"] == pytest.approx(length, rel=1e-6)
        assert_follows(obj, segs, [1, 11, 21], (1, 21), rel=1e-6, length=length)

    return Run(later(pathglide.bake, obj, path, frames=(1, 21), timing="constant"), check)


# ============================================================================ frame ranges
@case(HANDLE)
def negative_frame_range(tmp):
    path = s_curve()
    obj = drone()

    def check(report):
        e = entry(report)
        assert (e["frame_start"], e["frame_end"], e["frames_written"]) == (-50, -10, 41)
        np.testing.assert_array_equal(location_key_frames(obj), np.arange(-50, -9))
        assert_follows(obj, scenes.stored_segments(path), [-50, -40, -30, -10], (-50, -10))

    return Run(later(pathglide.bake, obj, path, frames=(-50, -10), timing="constant"), check)


@case(HANDLE)
def frame_range_across_zero(tmp):
    path = s_curve()
    obj = drone()

    def check(report):
        assert entry(report)["frames_written"] == 21
        sine = lambda t: (np.sin(np.pi * t - np.pi / 2) + 1) / 2  # noqa: E731
        assert_follows(obj, scenes.stored_segments(path), [-10, -3, 0, 4, 10], (-10, 10), fraction=sine)

    return Run(later(pathglide.bake, obj, path, frames=(-10, 10)), check)


def _one_frame_error_names_the_frames(exc):
    assert exc.parameter in ("frames", "frame_end", "objects")


@case(REJECT, r"The end frame \(5\) must be after the start frame \(5\)")
def frames_one_frame_long_names_the_frames_parameter(tmp):
    def check(exc):
        assert exc.parameter == "frames"

    return Run(later(pathglide.bake, drone(), s_curve(), frames=(5, 5)), check)


@case(REJECT, r"The end frame \(5\) must be after the start frame \(5\)")
def scene_range_one_frame_long(tmp):
    bpy.context.scene.frame_start = bpy.context.scene.frame_end = 5
    return Run(later(pathglide.bake, drone(), s_curve()), _one_frame_error_names_the_frames)


@case(REJECT, r"`duration` must be at least 1 frame, got 0")
def duration_of_zero_frames(tmp):
    return Run(later(pathglide.bake, drone(), s_curve(), duration=0))


@case(REJECT, r"The arrival frame \(5\) must be after the start frame \(5\)")
def arrival_at_the_start_frame(tmp):
    return Run(later(pathglide.bake, drone(), s_curve(), start=5, arrive=5))


@case(REJECT, r"`frames` must be two whole frame numbers, got \(1\.5, 10\)")
def fractional_frames(tmp):
    return Run(later(pathglide.bake, drone(), s_curve(), frames=(1.5, 10)))


@case(REJECT, r"`frames` must be two whole frame numbers")
def frames_given_as_text(tmp):
    return Run(later(pathglide.bake, drone(), s_curve(), frames="1-10"))


@case(REJECT, r"`frames` .* is outside Blender's frame range")
def frames_beyond_blenders_range_negative(tmp):
    return Run(later(pathglide.bake, drone(), s_curve(), frames=(-2_000_000, 10)))


@case(HANDLE)
def frames_given_as_numpy_integers(tmp):
    path = s_curve()
    obj = drone()

    def check(report):
        assert entry(report)["frames_written"] == 10

    return Run(later(pathglide.bake, obj, path, frames=tuple(np.arange(1, 11)[[0, -1]])), check)


@case(HANDLE)
def one_hundred_thousand_frames(tmp):
    path = s_curve()
    obj = drone()
    timing: dict[str, float] = {}

    def call():
        t0 = time.perf_counter()
        report = pathglide.bake(obj, path, frames=(1, 100_000), timing="constant")
        timing["seconds"] = time.perf_counter() - t0
        return report

    def check(report):
        assert timing["seconds"] < 10.0, f"10^5 frames took {timing['seconds']:.2f} s"
        e = entry(report)
        assert e["frames_written"] == 100_000 and e["max_speed_deviation"] < 1e-6
        frames = location_key_frames(obj)
        assert len(frames) == 100_000 and frames[0] == 1 and frames[-1] == 100_000
        assert_follows(obj, scenes.stored_segments(path), [1, 33_333, 50_000, 99_999, 100_000], (1, 100_000))

    return Run(call, check)


# ============================================================================ timing parameters
def _timing_case(name: str, params: str, match: str, bug: str | None = None) -> None:
    def build(tmp):
        return Run(later(pathglide.bake, drone(), s_curve(), frames=(1, 10), timing=f"{name}:{params}"))

    safe = re.sub(r"\W+", "_", f"{name}_{params}").strip("_")
    add(f"timing_{safe}", build, REJECT, match, bug)


def _bad_timing_parameter(index: int, name: str) -> tuple[str, str]:
    """A bad parameter for every named timing, and the message it must give."""
    if name == "sine-cruise":
        return "k1=1.5", r"`k1` must be between 0 and 1 \(exclusive\), got 1\.5"
    if name == "parabolic":
        return "t1=0.9,t2=0.1", r"`t1` \(0\.9\) must not be after `t2` \(0\.1\)"
    if name.startswith("back-"):
        value, why = [("nan", "must be finite"), ("inf", "must be finite"), ("fast", "must be a number")][index % 3]
        return f"overshoot={value}", rf"Timing '{name}': `overshoot` {why}, got '{value}'"
    if name.startswith("elastic-"):
        return [("amplitude=-1", r"`amplitude` and `period` must not be negative"),
                ("period=-0.5", r"`amplitude` and `period` must not be negative"),
                ("period=1e400", rf"Timing '{name}': `period` must be finite, got '1e400'")][index % 3]
    # Parameter-free functions: a parameter of another function is unknown here.
    key = ("overshoot", "amplitude", "k1", "period", "speed")[index % 5]
    if key == "speed":  # no timing has it
        return f"{key}=0.5", rf"Timing '{re.escape(name)}': unknown parameter 'speed' \(it takes no parameters\)"
    return f"{key}=0.5", rf"Timing '{re.escape(name)}' takes no '{key}' \(it takes no parameters\)"


for _i, _name in enumerate(timing_names()):
    _params, _match = _bad_timing_parameter(_i, _name)
    _timing_case(_name, _params, _match)

_timing_case("sine-cruise", "k2=1", r"`k2` must be between 0 and 1 \(exclusive\), got 1")
_timing_case("parabolic", "t2=nan", r"Timing 'parabolic': `t2` must be finite, got 'nan'")
_timing_case("sine-cruise", "k1=0.2,k1=0.3", r"`timing` parameter 'k1' is given twice")
_timing_case("sine-cruise", "k1", r"`timing` parameters must look like key=value, got 'k1'")
_timing_case("elastic-in", "period=1e-308", r"`period` of elastic-in must be 0")


@case(REJECT, r"Unknown timing 'Sine' \(did you mean 'sine'\?\)")
def timing_name_in_the_wrong_case(tmp):
    return Run(later(pathglide.bake, drone(), s_curve(), frames=(1, 10), timing="Sine"))


@case(REJECT, r"`timing` must be text, got NoneType")
def timing_none(tmp):
    return Run(later(pathglide.bake, drone(), s_curve(), frames=(1, 10), timing=None))


@case(REJECT, r"`overshoot` of back-out must be at most 1000")
def timing_with_a_huge_overshoot_is_refused(tmp):
    path = scenes.poly_curve("Line", [(0, 0, 0), (10, 0, 0)])
    return Run(later(pathglide.bake, drone(), path, frames=(1, 10), timing="back-out:overshoot=-1e308"))


@case(HANDLE, r"The timing 'keys \(2\)' goes past the ends of the path at frames 3-10; the object waits at the end")
def timing_keys_beyond_the_end_of_the_path(tmp):
    path = scenes.poly_curve("Line", [(0, 0, 0), (10, 0, 0)])
    obj = drone()

    def check(report):
        entry(report)
        pos = baked_positions(obj, [1, 2, 3, 10])
        np.testing.assert_allclose(pos[:, 0], [0, 50 / 9, 10, 10], atol=1e-5)  # s = 5 t, held at the end

    return Run(later(pathglide.bake, obj, path, frames=(1, 10), timing_keys=[(0, 0), (1, 5)]), check)


@case(HANDLE, r"The velocity sketch was scaled by 1e\+300 so that it covers exactly the whole path")
def velocity_sketch_of_a_tiny_speed(tmp):
    path = s_curve()
    obj = drone()

    def check(report):
        entry(report)
        assert_follows(obj, scenes.stored_segments(path), [1, 6, 11], (1, 11))

    return Run(later(pathglide.bake, obj, path, frames=(1, 11), velocity_keys=[(0, 1e-300), (1, 1e-300)]), check)


@case(REJECT, r"The velocity sketch covers no distance \(its area is zero or negative\)")
def velocity_sketch_that_cancels_out(tmp):
    return Run(later(pathglide.bake, drone(), s_curve(), frames=(1, 10), velocity_keys=[(0, 1), (0.5, 0), (1, -1)]))


@case(REJECT, r"timing keys need at least two keys, got 1")
def timing_keys_with_one_key(tmp):
    return Run(later(pathglide.bake, drone(), s_curve(), frames=(1, 10), timing_keys=[(0, 0)]))


@case(REJECT, r"`speed` must be a positive number of units per second, got 0")
def speed_of_zero(tmp):
    return Run(later(pathglide.bake, drone(), s_curve(), speed=0))


@case(REJECT, r"(`speed`|frame range)")
def speed_so_small_the_duration_overflows(tmp):
    return Run(later(pathglide.bake, drone(), s_curve(), speed=5e-324))


@case(REJECT, r"would take more than Blender's 1048574 frames; give a higher `speed`")
def speed_so_small_the_end_is_beyond_blenders_frames(tmp):
    return Run(later(pathglide.bake, drone(), s_curve(), speed=1e-9))


# ============================================================================ orientation parameters
_ORIENTATIONS: list[tuple[str, str, dict, str]] = [
    ("tangent_bank_limit_zero", "tangent:bank_limit=0", {}, r"`bank_limit` must be in \(0, 90\] degrees, got 0"),
    ("tangent_unknown_parameter", "tangent:rol=5", {}, r"Orientation 'tangent': unknown parameter 'rol' \(did you mean 'roll'\?\)"),
    ("tangent_roll_by_without_roll_keys", "tangent:roll_by=distance", {}, r"`roll_by` says where roll keys are; there are no roll keys"),
    ("fixed_up_zero_gravity", "fixed-up:gravity=0", {}, r"`gravity` must be positive"),
    ("fixed_up_negative_bank_smooth", "fixed-up:bank_smooth=-1", {}, r"`bank_smooth` must be 0 or more frames, got -1"),
    ("frenet_bank", "frenet:bank=1", {}, r"Orientation 'frenet' takes no 'bank'"),
    ("frenet_infinite_roll", "frenet:roll=inf", {}, r"`roll` must be a finite number, got inf"),
    ("frenet_with_an_up_reference", "frenet", {"up": "+Y"}, r"The Frenet frame takes its up from the curve"),
    ("rmf_tilt_not_a_boolean", "rmf:tilt=maybe", {}, r"`tilt` must be true or false, got 'maybe'"),
    ("rmf_parameter_of_look_ahead", "rmf:points=3", {}, r"Orientation 'rmf' takes no 'points'"),
    ("look_at_negative_near", "look-at:near=-1", {"look_at": (0, 0, 10)}, r"`near` must be a positive distance, got -1"),
    ("look_at_along_a_point", "look-at:along=true", {"look_at": (0, 0, 10)}, r"`along=true` makes the centre of interest travel a curve"),
    ("look_at_unknown_parameter", "look-at:nearr=1", {"look_at": (0, 0, 10)}, r"unknown parameter 'nearr' \(did you mean 'near'\?\)"),
    ("look_at_without_a_target", "look-at", {}, r"Orientation 'look-at' needs a target"),
    ("look_at_along_an_empty", "look-at:along=true", {"look_at": "Target"}, r"`look_at`: 'Target' is the curve the centre of interest travels, but .*empty object"),
    ("look_ahead_zero_points", "look-ahead:points=0", {}, r"`points` must be a whole number from 1 to 1000, got 0"),
    ("look_ahead_fractional_points", "look-ahead:points=2.5", {}, r"`points` must be a whole number, got '2\.5'"),
    ("look_ahead_negative_ahead", "look-ahead:ahead=-3", {}, r"`ahead` must be a positive distance along the path, got -3"),
    ("look_ahead_spacing_without_points", "look-ahead:spacing=1", {}, r"`spacing` separates averaged look-ahead points: give `points` > 1"),
    ("look_ahead_too_many_points", "look-ahead:points=1001", {}, r"`points` must be a whole number from 1 to 1000, got 1001"),
    ("keys_unknown_interpolation", "keys:interp=cubic", {"orientation_keys": [(1, 1, 0, 0, 0), (10, 0, 0, 0, 1)]}, r"`interp` must be one of nlerp, slerp, bezier, squad, got 'cubic'"),
    ("keys_blend_above_one", "keys:blend=2", {"orientation_keys": [(1, 1, 0, 0, 0), (10, 0, 0, 0, 1)]}, r"`blend` must be between 0 and 1, got 2"),
    ("keys_base_look_at", "keys:base=look-at", {"orientation_keys": [(1, 1, 0, 0, 0), (10, 0, 0, 0, 1)]}, r"`base` must be one of tangent, fixed-up, frenet, rmf, got 'look-at'"),
    ("keys_by_time", "keys:by=time", {"orientation_keys": [(1, 1, 0, 0, 0), (10, 0, 0, 0, 1)]}, r"`by` must be one of frame, distance, got 'time'"),
    ("keys_without_keys", "keys", {}, r"Orientation 'keys' needs orientation keys"),
    ("keys_zero_quaternion", "keys", {"orientation_keys": [(1, 0, 0, 0, 0), (10, 1, 0, 0, 0)]}, r"Orientation key 0 is the zero quaternion"),
    ("keys_at_the_same_frame", "keys", {"orientation_keys": [(1, 1, 0, 0, 0), (1, 0, 1, 0, 0)]}, r"Orientation keys must be in increasing frame order; key 1 \(1\) is not after key 0 \(1\)"),
    ("keys_of_three_numbers", "keys", {"orientation_keys": [(1, 0, 0), (10, 1, 0)]}, r"Orientation key 0 must be \(at, w, x, y, z\) or \(at, rx, ry, rz\) in degrees, got 3 numbers"),
    ("keys_from_an_unkeyed_object", "keys", {"orientation_keys_object": "Target"}, r"'Target' has no rotation keys to take orientation keys from"),
    ("keys_given_to_tangent", "tangent", {"orientation_keys": [(1, 1, 0, 0, 0), (10, 1, 0, 0, 0)]}, r"Orientation keys are used by the 'keys' orientation, but orientation is 'tangent'"),
    ("unknown_method_in_the_wrong_case", "Tangent", {}, r"Unknown orientation 'Tangent' \(did you mean 'tangent'\?\)"),
    ("roll_keys_out_of_order", "tangent", {"roll_keys": [(0.5, 0), (0.2, 10)]}, r"Roll keys must be in increasing order; key 1 \(0\.2\) is not after key 0 \(0\.5\)"),
    ("roll_keys_of_three_numbers", "tangent", {"roll_keys": [(0, 0, 0), (1, 10, 0)]}, r"Roll key 0 must be two finite numbers \(x, degrees\)"),
    ("up_zero_vector", "tangent", {"up": (0, 0, 0)}, r"`up` must be a finite, non-zero direction, got \(0\.0, 0\.0, 0\.0\)"),
    ("forward_and_up_on_one_axis", "tangent", {"forward_axis": "+Y", "up_axis": "-Y"}, r"`forward_axis` \(\+Y\) and `up_axis` \(-Y\) must be different axes"),
    ("unknown_up_axis", "tangent", {"up_axis": "+W"}, r"`up_axis` must be one of \+X, \+Y, \+Z, -X, -Y, -Z, got '\+W'"),
]


def _orientation_case(name: str, text: str, kwargs: dict, match: str, bug: str | None = None) -> None:
    def build(tmp):
        drone("Target")
        return Run(later(pathglide.bake, drone(), s_curve(), frames=(1, 10), orientation=text, **kwargs))

    add(f"orientation_{name}", build, REJECT, match, bug)


for _args in _ORIENTATIONS:
    _orientation_case(*_args)

_orientation_case("look_ahead_ahead_beyond_float_range", "look-ahead:ahead=1e308", {}, r"`ahead`")


@case(HANDLE, r"comes within .* of the object at frames 1 .*swings quickly")
def look_at_a_point_on_the_path(tmp):
    path = s_curve()
    cam = scenes.camera("Cam")

    def check(report):
        e = entry(report)
        assert any("the look-at target is at the object" in w for w in e["warnings"])
        assert_follows(cam, scenes.stored_segments(path), [1, 5, 10], (1, 10))
        assert_proper_rotations(cam, [1, 2, 10])
        m = scenes.world_matrices(cam, [10])[0]
        d = -m[:3, 3] / np.linalg.norm(m[:3, 3])
        np.testing.assert_allclose(-m[:3, 2], d, atol=1e-5)  # looks at the origin

    return Run(later(pathglide.bake, cam, path, frames=(1, 10), timing="constant", look_at=(0, 0, 0)), check)


@case(HANDLE, r"At frames 1-10 the view direction is parallel to up; up is carried over")
def vertical_path_with_world_up(tmp):
    path = scenes.poly_curve("Lift", [(0, 0, 0), (0, 0, 5)])
    obj = drone()

    def check(report):
        entry(report)
        assert_follows(obj, line_segments([(0, 0, 0), (0, 0, 5)]), [1, 5, 10], (1, 10))
        assert_proper_rotations(obj, [1, 5, 10])
        for m in scenes.world_matrices(obj, [1, 10]):
            np.testing.assert_allclose(m[:3, 1], (0, 0, 1), atol=1e-6)  # forward +Y goes up the lift

    return Run(later(pathglide.bake, obj, path, frames=(1, 10), timing="constant"), check)


@case(REJECT, r"'Cam' cannot be its own up reference")
def up_reference_is_the_object_itself(tmp):
    cam = scenes.camera("Cam")
    return Run(later(pathglide.bake, cam, s_curve(), frames=(1, 10), up="Cam"))


@case(HANDLE)
def lower_case_forward_axis(tmp):
    path = s_curve()
    obj = drone()

    def check(report):
        entry(report)
        m = scenes.world_matrices(obj, [5])[0]
        segs = scenes.stored_segments(path)
        u, _ = ref.closest(segs, m[:3, 3])
        i = min(int(u), len(segs) - 1)
        t = ref.derivative(segs[i], u - i)
        np.testing.assert_allclose(m[:3, 1], t / np.linalg.norm(t), atol=1e-4)

    return Run(later(pathglide.bake, obj, path, frames=(1, 10), forward_axis="y"), check)


# ============================================================================ API argument types
@case(REJECT, r"`path`")
def path_points_that_are_not_numbers(tmp):
    return Run(later(pathglide.bake, drone(), [("a", 0, 0), (1, 0, 0)], frames=(1, 10)))


@case(REJECT, r"`path`")
def path_points_of_different_lengths(tmp):
    return Run(later(pathglide.bake, drone(), [(0, 0), (1, 0, 0)], frames=(1, 10)))


@case(REJECT, r"`look_at`")
def look_at_point_of_words(tmp):
    return Run(later(pathglide.bake, scenes.camera("Cam"), s_curve(), frames=(1, 10), look_at=("a", "b", "c")))


@case(REJECT, r"`up`")
def up_direction_of_words(tmp):
    return Run(later(pathglide.bake, drone(), s_curve(), frames=(1, 10), up=("a", "b", "c")))


@case(REJECT, r"`objects` must be objects or names, got 5")
def objects_given_as_a_number(tmp):
    return Run(later(pathglide.bake, 5, s_curve(), frames=(1, 10)))


@case(REJECT, r"[Oo]bject")
def no_objects_at_all(tmp):
    return Run(later(pathglide.bake, [], s_curve(), frames=(1, 10)))


@case(REJECT, r"Objects must be given as objects or names, got None")
def none_among_the_objects(tmp):
    return Run(later(pathglide.bake, [drone(), None], s_curve(), frames=(1, 10)))


@case(REJECT, r"No path for 'Drone': choose the curve to follow")
def no_path(tmp):
    return Run(later(pathglide.bake, drone(), None, frames=(1, 10)))


@case(REJECT, r"`path` given as points must have shape \(n, 3\), got \(\)")
def path_given_as_a_number(tmp):
    return Run(later(pathglide.bake, drone(), 5, frames=(1, 10)))


@case(REJECT, r"All the points coincide; there is no path through them")
def path_through_two_equal_points(tmp):
    return Run(later(pathglide.bake, drone(), [(1, 1, 1), (1, 1, 1)], frames=(1, 10)))


@case(REJECT, r"[Ss]cene")
def scene_that_is_not_a_scene(tmp):
    return Run(later(pathglide.bake, drone(), s_curve(), frames=(1, 10), scene=5))


@case(REJECT, r"`spline` must be a spline index \(0, 1, \.\.\.\), got True")
def spline_given_as_a_boolean(tmp):
    return Run(later(pathglide.bake, drone(), s_curve(), frames=(1, 10), spline=True))


@case(REJECT, r"The curve 'Path' has 1 spline\(s\), numbered 0 to 0; there is no spline 10000000000000000000000")
def spline_index_beyond_int64(tmp):
    return Run(later(pathglide.bake, drone(), s_curve(), frames=(1, 10), spline=10**22))


@case(REJECT, r"A fit makes its own path: drop `path` or `fit_positions`")
def fit_and_a_path(tmp):
    return Run(later(pathglide.bake, drone(), s_curve(), frames=(1, 10), fit_positions=[(i, i, 0, 0) for i in range(8)]))


@case(REJECT, r"positions to fit never move")
def fit_to_positions_that_never_move(tmp):
    return Run(later(pathglide.bake, drone(), frames=(1, 10), fit_positions=[(i, 1, 1, 1) for i in range(8)]))


@case(REJECT, r"All 5 positions of the track are at one time \(0 s\)")
def fit_to_positions_at_one_time(tmp):
    rows = [(0, 0, 0, 0), (0, 1, 0, 0), (0, 1, 1, 0), (0, 2, 0, 0), (0, 3, 1, 1)]
    return Run(later(pathglide.bake, drone(), frames=(1, 10), fit_positions=rows))


# ============================================================================ names that do not exist
@case(REJECT, r"There is no object called 'Targte' \(look_at\) \(did you mean 'Target'\?\)")
def look_at_target_misspelled(tmp):
    drone("Target")
    return Run(later(pathglide.bake, scenes.camera("Cam"), s_curve(), frames=(1, 10), look_at="Targte"))


@case(REJECT, r"There is no object called 'Horizn' \(up\) \(did you mean 'Horizon'\?\)")
def up_object_misspelled(tmp):
    drone("Horizon")
    return Run(later(pathglide.bake, drone(), s_curve(), frames=(1, 10), up="Horizn:+Z"))


@case(REJECT, r"There is no object called 'Keyd' \(orientation_keys_object\) \(did you mean 'Keyed'\?\)")
def orientation_keys_object_misspelled(tmp):
    drone("Keyed")
    return Run(later(pathglide.bake, drone(), s_curve(), frames=(1, 10), orientation="keys",
                                      orientation_keys_object="Keyd"))


@case(REJECT, r"There is no object called 'Trackr' \(fit_object\) \(did you mean 'Tracker'\?\)")
def fit_object_misspelled(tmp):
    drone("Tracker")
    return Run(later(pathglide.bake, drone(), frames=(1, 10), fit_object="Trackr"))


@case(REJECT, r"There is no object called 'FlightPth' \(path\) \(did you mean 'FlightPath'\?\)")
def path_misspelled_among_many_objects(tmp):
    s_curve("FlightPath")
    for i in range(20):
        drone(f"Drone.{i:03d}")
    return Run(later(pathglide.bake, "Drone.007", "FlightPth", frames=(1, 10)))


@case(REJECT, r"There is no object called 'Drone\.01' \(object\) \(did you mean 'Drone\.001'\?\)")
def one_of_several_objects_misspelled_bakes_none(tmp):
    s_curve()
    for name in ("Drone.000", "Drone.001"):
        drone(name)
    return Run(later(pathglide.bake, ["Drone.000", "Drone.01"], "Path", frames=(1, 10)))


@case(REJECT, r"There is no object called 'Dron' \(object\) \(did you mean 'Drone'\?\)")
def clear_bake_of_a_misspelled_name(tmp):
    drone()
    return Run(later(pathglide.clear_bake, "Dron"))


@case(REJECT, r"No object in the scene matches 'Bird\*'")
def clear_bake_of_a_glob_matching_nothing(tmp):
    drone()
    return Run(later(pathglide.clear_bake, "Bird*"))


@case(HANDLE)
def clear_bake_of_an_object_never_baked(tmp):
    obj = drone()
    obj.location = (1, 2, 3)

    def check(result):
        assert result == []
        assert tuple(obj.location) == (1, 2, 3) and obj.animation_data is None

    return Run(later(pathglide.clear_bake, obj), check)


@case(REJECT, r"There is no object called 'GSP' \(source\) \(did you mean 'GPS'\?\)")
def smooth_source_misspelled(tmp):
    scenes.mesh_chain("GPS", np.random.default_rng(1).random((20, 3)))
    return Run(later(pathglide.smooth, "GSP"))


# ============================================================================ smoothing
@case(REJECT, r"`width` must be positive \(sample steps\), got 0")
def smooth_with_zero_width(tmp):
    scenes.mesh_chain("GPS", np.random.default_rng(1).random((20, 3)))
    return Run(later(pathglide.smooth, "GPS", "gaussian:width=0"))


@case(REJECT, r"Unknown smoothing method 'median'")
def smooth_with_an_unknown_method(tmp):
    scenes.mesh_chain("GPS", np.random.default_rng(1).random((20, 3)))
    return Run(later(pathglide.smooth, "GPS", "median"))


@case(REJECT, r"'average' smoothing needs at least 3 points, got 2")
def smooth_two_points(tmp):
    scenes.mesh_chain("GPS", np.array([[0, 0, 0], [1, 0, 0]], dtype=float))
    return Run(later(pathglide.smooth, "GPS"))


@case(REJECT, r"All the points coincide")
def smooth_coincident_points(tmp):
    scenes.mesh_chain("GPS", np.zeros((6, 3)))
    return Run(later(pathglide.smooth, "GPS"))


@case(REJECT, r"'GPS'.*not finite")
def smooth_a_mesh_with_a_nan_vertex(tmp):
    scenes.mesh_chain("GPS", np.array([[0, 0, 0], [1, NAN, 0], [2, 0, 0], [3, 1, 0]], dtype=float))
    return Run(later(pathglide.smooth, "GPS"))


@case(REJECT, r"pts\.csv: line 3: no value for 'z' \(need x, y, z\)")
def smooth_csv_with_a_short_row(tmp):
    csv = tmp / "pts.csv"
    csv.write_text("x,y,z\n0,0,0\n1,1\n2,2,2\n", encoding="utf-8")
    return Run(later(pathglide.smooth, csv=csv))


@case(REJECT, r"pts\.csv: data row 3: t = 1 comes before the row above it")
def smooth_csv_with_times_going_back(tmp):
    csv = tmp / "pts.csv"
    csv.write_text("0,0,0,0\n2,1,1,1\n1,2,2,2\n3,3,3,3\n", encoding="utf-8")
    return Run(later(pathglide.smooth, csv=csv))


@case(REJECT, r"`csv`")
def smooth_csv_that_is_not_a_file_name(tmp):
    return Run(later(pathglide.smooth, csv=5))


@case(REJECT, r"Give either `source` \(an object\) or `track` \(a GPX or CSV file\)")
def smooth_source_and_csv(tmp):
    scenes.mesh_chain("GPS", np.random.default_rng(1).random((20, 3)))
    return Run(later(pathglide.smooth, "GPS", csv=tmp / "pts.csv"))


def _gpx(tmp: Path, body: str, name: str = "ride.gpx") -> Path:
    f = tmp / name
    f.write_text('<?xml version="1.0"?>\n<gpx version="1.1" creator="t" xmlns="http://www.topografix.com/GPX/1/1">'
                 f"{body}</gpx>\n", encoding="utf-8")
    return f


def _trkpt(lat: float, lon: float, time: str | None = None) -> str:
    return f'<trkpt lat="{lat}" lon="{lon}">' + (f"<time>{time}</time>" if time else "") + "</trkpt>"


@case(REJECT, r"ride\.gpx: not valid XML at line 1")
def smooth_gpx_that_is_not_xml(tmp):
    f = tmp / "ride.gpx"
    f.write_text("lat,lon\n54.3,18.6\n", encoding="utf-8")
    return Run(later(pathglide.smooth, track=f))


@case(REJECT, r"ride\.gpx: the file has no track points, route points or waypoints")
def smooth_gpx_without_points(tmp):
    return Run(later(pathglide.smooth, track=_gpx(tmp, "<trk><name>Empty</name></trk>")))


@case(REJECT, r"ride\.gpx, line 2: lat=91\.0 is out of range")
def smooth_gpx_with_a_latitude_out_of_range(tmp):
    pts = _trkpt(54.3, 18.6) + _trkpt(91.0, 18.6) + _trkpt(54.4, 18.6)
    return Run(later(pathglide.smooth, track=_gpx(tmp, f"<trk><trkseg>{pts}</trkseg></trk>")))


@case(REJECT, r"The times of ride\.gpx go backwards at point 2")
def smooth_gpx_with_times_going_back(tmp):
    pts = "".join(_trkpt(54.3 + 1e-4 * i, 18.6, f"2026-05-01T10:00:{s:02d}Z") for i, s in enumerate((0, 10, 5, 20)))
    return Run(later(pathglide.smooth, track=_gpx(tmp, f"<trk><trkseg>{pts}</trkseg></trk>")))


@case(HANDLE)
def smooth_gpx_with_an_empty_segment(tmp):
    pts = "".join(_trkpt(54.3 + 1e-4 * i, 18.6 + 1e-5 * i * i) for i in range(12))

    def check(report: dict[str, Any]) -> None:
        assert report["points"] == 12 and report["pieces"] == 1
        assert len(bpy.data.objects[report["curve"]].data.splines) == 1

    return Run(later(pathglide.smooth, track=_gpx(tmp, f"<trk><trkseg></trkseg><trkseg>{pts}</trkseg></trk>")), check)


@case(REJECT, r"`origin`.*latitude 120")
def smooth_gpx_with_an_origin_out_of_range(tmp):
    pts = "".join(_trkpt(54.3 + 1e-4 * i, 18.6) for i in range(12))
    return Run(later(pathglide.smooth, track=_gpx(tmp, f"<trk><trkseg>{pts}</trkseg></trk>"), origin=(120, 0)))


@case(REJECT, r"`origin` places a GPX track")
def smooth_csv_with_an_origin(tmp):
    csv = tmp / "pts.csv"
    csv.write_text("0,0,0\n1,1,1\n2,2,2\n", encoding="utf-8")
    return Run(later(pathglide.smooth, track=csv, origin=(54.3, 18.6)))


@case(REJECT, r"a track is a \.gpx or a \.csv file, not \.kml")
def smooth_a_kml_track(tmp):
    f = tmp / "ride.kml"
    f.write_text("<kml/>", encoding="utf-8")
    return Run(later(pathglide.smooth, track=f))


@case(REJECT, r"ride\.gpx: the points have no times, which a fit needs")
def fit_to_a_gpx_without_times(tmp):
    pts = "".join(_trkpt(54.3 + 1e-4 * i, 18.6) for i in range(12))
    return Run(later(pathglide.bake, drone(), frames=(1, 10), fit_positions=str(_gpx(tmp, f"<trk><trkseg>{pts}</trkseg></trk>"))))


@case(REJECT, r"`glitch_speed`")
def smooth_gpx_with_a_glitch_speed_of_one(tmp):
    return Run(later(pathglide.smooth, track=tmp / "ride.gpx", glitch_speed=1.0))


@case(REJECT, r"'Drone' does not move in frames 1-250; there is no motion to smooth")
def smooth_an_object_that_does_not_move(tmp):
    drone()
    return Run(later(pathglide.smooth, "Drone"))


# ============================================================================ linked libraries
@case(REJECT, r"'LibCam' is linked from the library '.*library\.blend'; make it local")
def linked_camera_as_the_object(tmp):
    (cam,) = link_from_library(tmp, lambda: scenes.camera("LibCam"), ["LibCam"])
    return Run(later(pathglide.bake, cam, s_curve(), frames=(1, 10), look_at=(0, 0, 5)))


@case(REJECT, r"'Drone' is linked from the library '.*library\.blend'; make it local")
def linked_object_baked_in_its_library_is_not_rebaked(tmp):
    def build():
        s_curve()
        pathglide.bake(drone(), "Path", frames=(1, 10))

    (obj,) = link_from_library(tmp, build, ["Drone"])
    assert obj.pathglide.record.is_baked
    return Run(later(pathglide.bake, obj, s_curve("Other"), frames=(1, 10), replace=True))


@case(REJECT, r"'Drone' is linked from a library; it cannot be changed")
def clear_bake_of_a_linked_object_baked_in_its_library(tmp):
    def build():
        s_curve()
        pathglide.bake(drone(), "Path", frames=(1, 10))

    (obj,) = link_from_library(tmp, build, ["Drone"])
    return Run(later(pathglide.clear_bake, obj))


@case(REJECT, r"The action 'KeyedAction' of 'Drone' is linked from a library; make it local")
def local_object_with_a_linked_action(tmp):
    def build():
        keyed = drone("Keyed")
        keyed.keyframe_insert("location", frame=1)

    (action,) = link_from_library(tmp, build, ["KeyedAction"], kind="actions")
    obj = drone()
    obj.animation_data_create().action = action
    return Run(later(pathglide.bake, obj, s_curve(), frames=(1, 10), replace=True))


@case(HANDLE)
def linked_curve_as_the_path(tmp):
    (rail,) = link_from_library(tmp, lambda: s_curve("Rail"), ["Rail"])
    obj = drone()

    def check(report):
        assert entry(report)["path"] == "Rail"
        assert_follows(obj, scenes.stored_segments(rail), [1, 5, 10], (1, 10))

    return Run(later(pathglide.bake, obj, rail, frames=(1, 10), timing="constant"), check)


@case(REJECT, r"The path 'Rail' is an empty object")
def linked_curve_whose_library_is_missing(tmp):
    link_from_library(tmp, lambda: s_curve("Rail"), ["Rail"])
    main = tmp / "main.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(main))
    (tmp / "library.blend").unlink()
    bpy.ops.wm.open_mainfile(filepath=str(main))
    return Run(later(pathglide.bake, drone(), "Rail", frames=(1, 10)))


# ============================================================================ command line: CSV
def _cli_csv_case(name: str, flags: Sequence[str], content: str | bytes, match: str, code: int = 2,
                  outcome: str = REJECT, bug: str | None = None) -> None:
    def build(tmp):
        src, dst = cli_scene(tmp)
        csv = tmp / "keys.csv"
        if isinstance(content, bytes):
            csv.write_bytes(content)
        else:
            csv.write_text(content, encoding="utf-8")
        argv = ["bake", str(src), "-o", str(dst), "--path", "Path", "--object", "Drone", "--frames", "1", "10",
                *[str(csv) if f == "{csv}" else f for f in flags]]
        return Run(argv=argv, src=src, dst=dst, code=code)

    add(f"cli_{name}", build, outcome, match, bug)


_CSV_CASES = [
    ("timing_keys_field_not_a_number", ["--timing-keys", "{csv}"], "t,s\n0,0\n0.5,abc\n1,1\n",
     r"keys\.csv: line 3: s = 'abc' is not a number"),
    ("timing_keys_row_too_long", ["--timing-keys", "{csv}"], "0,0\n0.5,0.5,1,0,9\n1,1\n",
     r"keys\.csv: line 2: 5 fields, expected at most 4"),
    ("timing_keys_nan_after_comments", ["--timing-keys", "{csv}"], "# keys\n\n0,0\n0.5,nan\n1,1\n",
     r"keys\.csv: line 4: s = 'nan' is not finite"),
    ("timing_keys_unknown_column", ["--timing-keys", "{csv}"], "time,s\n0,0\n1,1\n",
     r"keys\.csv: line 1: unknown column 'time' \(columns: t, s, v, a\)"),
    ("timing_keys_empty_file", ["--timing-keys", "{csv}"], "", r"keys\.csv: no rows of numbers"),
    ("timing_keys_not_utf8", ["--timing-keys", "{csv}"], b"\xff\xfe\x00t,s\n",
     r"keys\.csv: cannot read it: 'utf-8' codec can't decode"),
    ("timing_keys_out_of_order", ["--timing-keys", "{csv}"], "0,0\n0.7,0.5\n0.3,1\n",
     r"The timing keys are out of time order: key 2 \(t = 0\.3\) comes before key 1"),
    ("velocity_keys_missing_value", ["--velocity-keys", "{csv}"], "t,v\n0,1\n1,\n",
     r"keys\.csv: line 3: no value for 'v' \(need t, v\)"),
    ("roll_keys_missing_degrees", ["--roll-keys", "{csv}"], "x,degrees\n0,0\n0.5\n1,5\n",
     r"keys\.csv: line 3: no value for 'degrees' \(need x, degrees\)"),
    ("roll_keys_unknown_column", ["--roll-keys", "{csv}"], "x,deg\n0,0\n",
     r"keys\.csv: line 1: unknown column 'deg' \(columns: x, degrees\)"),
    ("roll_keys_column_named_twice", ["--roll-keys", "{csv}"], "x,x\n0,0\n", r"keys\.csv: line 1: a column is named twice"),
    ("roll_keys_inf_with_semicolons", ["--roll-keys", "{csv}"], "0;0\n1;inf\n",
     r"keys\.csv: line 2: degrees = 'inf' is not finite"),
    ("orientation_keys_field_not_a_number", ["--orientation", "keys", "--orientation-keys", "{csv}"],
     "1,1,0,0,0\n5,1,0,zz,0\n", r"keys\.csv: line 2: y = 'zz' is not a number"),
    ("orientation_keys_row_too_long", ["--orientation", "keys", "--orientation-keys", "{csv}"],
     "1,1,0,0,0\n5,1,0,0,0,7\n", r"keys\.csv: line 2: 6 fields, expected at most 5"),
    ("orientation_keys_euler_missing_angle", ["--orientation", "keys", "--orientation-keys", "{csv}"],
     "at,rx,ry,rz\n1,0,0,0\n5,0,,0\n", r"keys\.csv: line 3: no value for 'ry' \(need at, rx, ry, rz\)"),
    ("orientation_keys_tab_separated_text", ["--orientation", "keys", "--orientation-keys", "{csv}"],
     "at\tw\tx\ty\tz\n1\t1\t0\t0\t0\n2\tone\t0\t0\t0\n", r"keys\.csv: line 3: w = 'one' is not a number"),
]
for _name, _flags, _content, _match in _CSV_CASES:
    _cli_csv_case(_name, _flags, _content, _match)
_cli_csv_case("orientation_keys_zero_quaternion", ["--orientation", "keys", "--orientation-keys", "{csv}"],
              "1,0,0,0,0\n5,1,0,0,0\n", r"error: Drone: Orientation key 0 is the zero quaternion", code=1)


@case(REJECT, r"keys\.csv: line 3: no value for 'z' \(need t, x, y, z\)")
def cli_fit_positions_short_row(tmp):
    src, dst = cli_scene(tmp)
    csv = tmp / "keys.csv"
    csv.write_text("t,x,y,z\n0,0,0,0\n1,1,1\n", encoding="utf-8")
    return Run(argv=["bake", str(src), "-o", str(dst), "--object", "Drone", "--fit-positions", str(csv)], src=src, dst=dst)


@case(REJECT, r"keys\.csv: cannot read it: .*No such file or directory")
def cli_timing_keys_file_missing(tmp):
    src, dst = cli_scene(tmp)
    return Run(argv=["bake", str(src), "-o", str(dst), "--path", "Path", "--object", "Drone",
                     "--timing-keys", str(tmp / "keys.csv")], src=src, dst=dst)


@case(HANDLE)
def cli_roll_keys_with_header_in_any_order_comments_and_semicolons(tmp):
    src, dst = cli_scene(tmp)
    csv = tmp / "roll.csv"
    csv.write_text("# roll\ndegrees;x\n\n0;0\n# half way\n30;1\n", encoding="utf-8")

    def check(stderr):
        bpy.ops.wm.open_mainfile(filepath=str(dst))
        obj = bpy.data.objects["Drone"]
        assert len(location_key_frames(obj)) == 10

    return Run(argv=["bake", str(src), "-o", str(dst), "--path", "Path", "--object", "Drone", "--frames", "1", "10",
                     "--roll-keys", str(csv)], src=src, dst=dst, check=check, code=0)


# ============================================================================ command line: flags
def _cli_flag_case(name: str, flags: Sequence[str], match: str, code: int = 2, bug: str | None = None,
                   base: Sequence[str] = ("--path", "Path", "--object", "Drone")) -> None:
    def build(tmp):
        src, dst = cli_scene(tmp)
        return Run(argv=["bake", str(src), "-o", str(dst), *base, *flags], src=src, dst=dst, code=code)

    add(f"cli_{name}", build, REJECT, match, bug)


_cli_flag_case("frames_one_frame_long", ["--frames", "5", "5"], r"The end frame \(5\) must be after the start frame \(5\)")
_cli_flag_case("object_misspelled", [], r"error: Dron: There is no object called 'Dron' \(object\) \(did you mean 'Drone'\?\)",
               code=1, base=("--path", "Path", "--object", "Dron"))
_cli_flag_case("path_misspelled", [], r"There is no object called 'Pth' \(path\) \(did you mean 'Path'\?\)",
               code=1, base=("--path", "Pth", "--object", "Drone"))
# The command line names options by their flags (the Python API by keyword, ```speed```).
_cli_flag_case("look_at_nan_point", ["--look-at", "nan,0,0"], r"--look-at must be an object name or a point \(x, y, z\), got \(nan")
_cli_flag_case("speed_infinite", ["--speed", "inf"], r"--speed must be a positive number of units per second, got inf")
_cli_flag_case("speed_so_small_the_duration_overflows", ["--speed", "5e-324"], r"(--speed|frame range)", code=1)
_cli_flag_case("timing_empty", ["--timing", ""], r"--timing needs a name, got ''")
_cli_flag_case("orientation_misspelled", ["--orientation", "look-ahaed"],
               r"Unknown orientation 'look-ahaed' \(did you mean 'look-ahead'\?\)")
# A one-value flag given twice would silently keep the last.
_cli_flag_case("bone_given_twice", ["--bone", "Hand", "--bone", "Foot"],
               r"--bone is given twice \(Hand and Foot\); it takes one value\. .*one \[\[bake\]\] entry each")
_cli_flag_case("frames_given_twice", ["--frames", "1", "10", "--frames", "5", "20"],
               r"--frames is given twice \(1 10 and 5 20\); it takes one value")


# ============================================================================ command line: TOML spec
def _spec_case(name: str, text: str | bytes, match: str, code: int = 2, bug: str | None = None,
               outcome: str = REJECT) -> None:
    def build(tmp):
        src, dst = cli_scene(tmp)
        spec = tmp / "shot.toml"
        if isinstance(text, bytes):
            spec.write_bytes(text)
        else:
            spec.write_text(text, encoding="utf-8")
        return Run(argv=["bake", str(src), "-o", str(dst), "--spec", str(spec)], src=src, dst=dst, code=code)

    add(f"spec_{name}", build, outcome, match, bug)


_BAKE = '[[bake]]\nobjects = ["Drone"]\npath = "Path"\n'
_spec_case("unknown_key_suggests_the_closest", _BAKE + 'timming = "sine"\n',
           r"shot\.toml, \[\[bake\]\] 1: unknown key 'timming' \(did you mean 'timing'\?\)")
_spec_case("unknown_key_in_defaults", '[defaults]\npaht = "Path"\n' + _BAKE,
           r"shot\.toml, \[defaults\]: unknown key 'paht' \(did you mean 'path'\?\)")
_spec_case("unknown_top_level_table", '[[bakes]]\nobjects = ["Drone"]\npath = "Path"\n',
           r"shot\.toml: unknown top-level key 'bakes' \(did you mean 'bake'\?\)")
_spec_case("unterminated_string_gives_its_line", _BAKE + 'timing = "sine\n',
           r"shot\.toml: invalid TOML: .*\(at line 4, column \d+\)")
_spec_case("double_equals_gives_its_line", '[[bake]]\nobjects = ["Drone"]\n\npath = = "Path"\n',
           r"shot\.toml: invalid TOML: .*\(at line 4, column 8\)")
_spec_case("duplicate_key_gives_its_line", _BAKE + 'path = "Path"\n', r"shot\.toml: invalid TOML: .*\(at line 4, column \d+\)")
_spec_case("not_utf8", b"\xff\xfe[[bake]]\n", r"shot\.toml: cannot read the spec file: 'utf-8' codec can't decode")
_spec_case("empty_file", "", r"shot\.toml: no \[\[bake\]\] tables; add at least one")
_spec_case("objects_in_defaults", '[defaults]\nobjects = ["Drone"]\n' + _BAKE,
           r"shot\.toml: \[defaults\] cannot set 'objects'; give it in each \[\[bake\]\]")
_spec_case("objects_empty_list", '[[bake]]\nobjects = []\npath = "Path"\n',
           r"shot\.toml, \[\[bake\]\] 1: 'objects' must be a name or a list of names")
_spec_case("frames_one_frame_long", _BAKE + "frames = [5, 5]\n",
           r"shot\.toml, \[\[bake\]\] 1: The end frame \(5\) must be after the start frame \(5\)")
_spec_case("frames_of_dates", _BAKE + "frames = [1979-05-27, 2]\n",
           r"shot\.toml, \[\[bake\]\] 1: `frames` must be two whole frame numbers")
_spec_case("look_at_two_numbers", _BAKE + "look_at = [1, 2]\n",
           r"shot\.toml, \[\[bake\]\] 1: `look_at` must be an object name or a point \(x, y, z\), got \(1\.0, 2\.0\)")
_spec_case("timing_as_a_table", _BAKE + '[bake.timing]\nname = "sine"\n',
           r"shot\.toml, \[\[bake\]\] 1: `timing` must be text, got dict")
_spec_case("preset_misspelled", _BAKE + 'preset = "ease-in-ot"\n',
           r"shot\.toml, \[\[bake\]\] 1: unknown preset 'ease-in-ot' \(did you mean 'ease-in-out'\?\)")
_spec_case("roll_keys_of_words", _BAKE + 'roll_keys = [["a", "b"]]\n',
           r"shot\.toml, \[\[bake\]\] 1: `roll_keys` must be rows of numbers")
_spec_case("orientation_keys_csv_missing", _BAKE + 'orientation = "keys"\norientation_keys = "missing.csv"\n',
           r"missing\.csv: cannot read it")
_spec_case("second_table_bad", _BAKE + '\n[[bake]]\nobjects = ["Cam"]\npath = "Path"\nlook_at = "Drone"\nrotation = "matrix"\n',
           r"shot\.toml, \[\[bake\]\] 2: `rotation` must be one of quaternion, euler, got 'matrix'")
_spec_case("objects_misspelled", '[[bake]]\nobjects = ["Dron"]\npath = "Path"\n',
           r"shot\.toml, \[\[bake\]\] 1: There is no object called 'Dron' \(object\) \(did you mean 'Drone'\?\)", code=1)
_spec_case("forward_axis_without_sign", _BAKE + 'forward_axis = "Y"\n', "", outcome=HANDLE)
_spec_case("speed_so_small_the_duration_overflows", _BAKE + "speed = 5e-324\n", r"(speed|frame range)", code=1)


# ============================================================================ keys within a tolerance
@case(REJECT, r"`key_tolerance` must be a positive distance, got 0")
def key_tolerance_zero(tmp):
    return Run(later(pathglide.bake, drone(), s_curve(), frames=(1, 50), key_tolerance=0))


@case(REJECT, r"`key_tolerance` must be a positive distance, got -0\.001")
def key_tolerance_negative(tmp):
    return Run(later(pathglide.bake, drone(), s_curve(), frames=(1, 50), key_tolerance=-1e-3))


@case(REJECT, r"`key_tolerance` must be a positive distance, got nan")
def key_tolerance_nan(tmp):
    return Run(later(pathglide.bake, drone(), s_curve(), frames=(1, 50), key_tolerance=NAN))


@case(REJECT, r"`key_tolerance` must be a positive distance, got inf")
def key_tolerance_infinite(tmp):
    return Run(later(pathglide.bake, drone(), s_curve(), frames=(1, 50), key_tolerance=INF))


@case(REJECT, r"A `key_tolerance` of 1000 is as large as the motion of 'Drone' itself \(it stays within 7\.\d+ of one "
              r"point\).*well below 3\.\d+")
def key_tolerance_as_large_as_the_motion(tmp):
    return Run(later(pathglide.bake, drone(), s_curve(), frames=(1, 50), key_tolerance=1e3))


@case(REJECT, r"`angle_tolerance` must be a positive angle below 90 degrees, got 90")
def key_tolerance_angle_of_a_quarter_turn(tmp):
    return Run(later(pathglide.bake, drone(), s_curve(), frames=(1, 50), key_tolerance=1e-3, angle_tolerance=90))


@case(REJECT, r"`angle_tolerance` must be a positive angle below 90 degrees, got nan")
def key_tolerance_angle_nan(tmp):
    return Run(later(pathglide.bake, drone(), s_curve(), frames=(1, 50), key_tolerance=1e-3, angle_tolerance=NAN))


@case(REJECT, r"Give a key every `step` frames or keys within `key_tolerance`, not both")
def key_tolerance_with_a_step(tmp):
    return Run(later(pathglide.bake, drone(), s_curve(), frames=(1, 50), key_tolerance=1e-3, step=5))


@case(REJECT, r"`key_tolerance` writes Bézier keys with fitted handles: drop `interpolation` linear")
def key_tolerance_with_linear_keys(tmp):
    return Run(later(pathglide.bake, drone(), s_curve(), frames=(1, 50), key_tolerance=1e-3, interpolation="linear"))


@case(REJECT, r"`key_tolerance` fits keys to the exact motion between frames, and 'Drone''s is known only at frames: "
              r"its parent moves")
def key_tolerance_with_a_moving_parent(tmp):
    parent = drone("Parent")
    _keyed_transform(parent, [(1, (0, 0, 0), (0, 0, 0)), (50, (0, 0, 3), (0, 0, 0))])
    obj = drone()
    obj.parent = parent
    return Run(later(pathglide.bake, obj, s_curve(), frames=(1, 50), key_tolerance=1e-3))


_cli_flag_case("key_tolerance_negative", ["--key-tolerance", "-1"], r"--key-tolerance must be a positive distance, got -1")
_cli_flag_case("key_tolerance_not_a_number", ["--key-tolerance", "fine"],
               r"--key-tolerance must be a positive distance, got 'fine'")
_cli_flag_case("angle_tolerance_zero", ["--key-tolerance", "1e-3", "--angle-tolerance", "0"],
               r"--angle-tolerance must be a positive angle below 90 degrees, got 0")
_spec_case("key_tolerance_as_text", _BAKE + 'key_tolerance = "fine"\n',
           r"shot\.toml, \[\[bake\]\] 1: `key_tolerance` must be a positive distance, got 'fine'")


# ============================================================================ moving and deforming paths
def _keyed_transform(obj, rows):
    obj.rotation_mode = "XYZ"
    for f, loc, rot in rows:
        obj.location, obj.rotation_euler = loc, rot
        obj.keyframe_insert("location", frame=f)
        obj.keyframe_insert("rotation_euler", frame=f)
    bpy.context.scene.frame_set(1)


@case(REJECT, r"The path 'Path' changes shape during the bake: at frame \d+ its evaluated curve is up to .* "
              r"deformed by its shape keys\. .*cannot be followed exactly")
def path_deformed_by_an_animated_shape_key(tmp):
    path = s_curve()
    path.shape_key_add(name="Basis")
    key = path.shape_key_add(name="Lift")
    for pt in key.data:
        pt.co = (pt.co[0], pt.co[1], pt.co[2] + 1.0)
    key.value = 0.0  # a new key's value is not 0 on every version
    key.keyframe_insert("value", frame=1)
    key.value = 1.0
    key.keyframe_insert("value", frame=20)
    bpy.context.scene.frame_set(1)
    return Run(later(pathglide.bake, drone(), path, frames=(1, 20)))


@case(REJECT, r"The path 'Path' moves during the bake, and at frame \d+ its motion scales it by [\d.]+ compared with "
              r"frame 1: .*Keep the scale of the path and of its parents fixed")
def path_scaled_by_its_animation(tmp):
    path = s_curve()
    path.keyframe_insert("scale", frame=1)
    path.scale = (2, 2, 2)
    path.keyframe_insert("scale", frame=20)
    bpy.context.scene.frame_set(1)
    return Run(later(pathglide.bake, drone(), path, frames=(1, 20)))


@case(REJECT, r"Its path 'Path' is its own child, so baking 'Drone' would move the path it follows")
def path_parented_to_its_follower(tmp):
    path = s_curve()
    obj = drone()
    path.parent = obj
    return Run(later(pathglide.bake, obj, path, frames=(1, 20)))


@case(HANDLE, r"The path moves: the object follows it where it is at each frame")
def path_on_a_moving_parent(tmp):
    ship = drone("Ship")
    _keyed_transform(ship, [(1, (0, 0, 0), (0, 0, 0)), (20, (3, 2, 1), (0.2, 0.1, 1.2))])
    path = s_curve()
    path.parent = ship
    obj = drone()

    def check(report):
        entry(report)
        local = scenes.stored_segments(path) @ np.linalg.inv(np.array(path.matrix_world))[:3, :3].T
        local += np.linalg.inv(np.array(path.matrix_world))[:3, 3]
        worlds = scenes.world_matrices(path, [1, 7, 20])
        for f, w, p in zip([1, 7, 20], worlds, baked_positions(obj, [1, 7, 20])):
            back = np.linalg.inv(w) @ np.append(p, 1.0)  # in the path's space at that frame: on the curve
            assert ref.closest(local, back[:3])[1] < 1e-5, f"frame {f}"
        assert_proper_rotations(obj, [1, 7, 20])

    return Run(later(pathglide.bake, obj, path, frames=(1, 20)), check)


# ============================================================================ chained segments
def _two_roads() -> tuple[bpy.types.Object, bpy.types.Object, bpy.types.Object]:
    return s_curve("RoadA"), scenes.poly_curve("RoadB", [(8, 0, 0), (12, 3, 0), (16, 3, 1)]), drone()


def _segment_ranges(obj) -> list[tuple[int, int]]:
    return [(seg.frame_start, seg.frame_end) for seg in obj.pathglide.segments]


@case(REJECT, r"'Drone' has a segment on frames 1-40 written as rotation_quaternion, and this bake writes "
              r"rotation_euler; one rotation mode serves both\. Bake with the same `rotation`")
def segment_beside_another_in_the_other_rotation_format(tmp):
    a, b, obj = _two_roads()
    pathglide.bake(obj, a, frames=(1, 40))
    return Run(later(pathglide.bake, obj, b, frames=(50, 90), rotation="euler"))


@case(HANDLE, r"'Drone' was baked on frames 1-60 \(along 'RoadA'\); this bake of frames 40-100 overlaps that "
              r"segment and replaces it: its keys on frames 1-60 are taken back, so there are no baked keys outside 40-100")
def overlapping_segment_is_replaced_and_said(tmp):
    a, b, obj = _two_roads()
    pathglide.bake(obj, a, frames=(1, 60))

    def check(report):
        assert entry(report)["replaced_segments"] == [[1, 60]]
        assert _segment_ranges(obj) == [(40, 100)]
        np.testing.assert_array_equal(location_key_frames(obj), np.arange(40, 101))

    return Run(later(pathglide.bake, obj, b, frames=(40, 100)), check)


@case(HANDLE, r"Frame 40 is shared with the segment on frames 1-40 \(along 'RoadA'\): this bake's key replaces "
              r"that segment's there, which now covers frames 1-39")
def segment_sharing_a_boundary_frame_takes_it(tmp):
    a, b, obj = _two_roads()
    pathglide.bake(obj, a, frames=(1, 40))

    def check(report):
        assert _segment_ranges(obj) == [(1, 39), (40, 80)]
        np.testing.assert_array_equal(location_key_frames(obj), np.arange(1, 81))  # one key a frame, none lost
        np.testing.assert_allclose(baked_positions(obj, [40])[0], (8, 0, 0), atol=1e-5)  # road B's start

    return Run(later(pathglide.bake, obj, b, frames=(40, 80)), check)


@case(HANDLE, r"`join` is blend, but no segment of 'Drone' ends on frame 0, the frame before this bake")
def blend_with_no_segment_before(tmp):
    a, _, obj = _two_roads()

    def check(report):
        assert entry(report)["blend_frames"] == 0
        assert_follows(obj, scenes.stored_segments(a), [1, 5, 30], (1, 30), fraction=lambda t: t)

    return Run(later(pathglide.bake, obj, a, frames=(1, 30), timing="constant", join="blend"), check)


@case(REJECT, r"`join` must be one of keep, blend, got 'smooth'")
def join_misspelled(tmp):
    a, _, obj = _two_roads()
    return Run(later(pathglide.bake, obj, a, frames=(1, 30), join="smooth"))


@case(REJECT, r"`blend_frames` must be a whole number of at least 1, got 0")
def blend_frames_zero(tmp):
    a, _, obj = _two_roads()
    return Run(later(pathglide.bake, obj, a, frames=(1, 30), join="blend", blend_frames=0))


@case(REJECT, r"`frame` must be a whole number from -\d+ to \d+, got 'ten'")
def clear_bake_of_a_frame_given_as_words(tmp):
    a, _, obj = _two_roads()
    pathglide.bake(obj, a, frames=(1, 30))
    return Run(later(pathglide.clear_bake, obj, frame="ten"))


@case(REJECT, r"`frame` must be a whole number from -\d+ to \d+, got True")
def clear_bake_of_a_frame_given_as_a_switch(tmp):
    a, _, obj = _two_roads()
    pathglide.bake(obj, a, frames=(1, 30))
    return Run(later(pathglide.clear_bake, obj, frame=True))


@case(HANDLE)
def clear_bake_of_a_frame_no_segment_covers(tmp):
    a, b, obj = _two_roads()
    pathglide.bake(obj, a, frames=(1, 30))
    pathglide.bake(obj, b, frames=(41, 70))
    before = scenes.fcurve_snapshot()

    def check(result):
        assert result == [] and scenes.fcurve_snapshot() == before
        assert _segment_ranges(obj) == [(1, 30), (41, 70)]

    return Run(later(pathglide.clear_bake, obj, frame=35), check)


def _cli_clear_case(name: str, flags: Sequence[str], match: str, code: int = 2) -> None:
    def build(tmp):
        a, b, obj = _two_roads()
        pathglide.bake(obj, a, frames=(1, 30))
        pathglide.bake(obj, b, frames=(31, 60))
        src, dst = save_input(tmp), tmp / "out.blend"
        return Run(argv=["clear", str(src), "-o", str(dst), "--object", "Drone", *flags], src=src, dst=dst, code=code)

    add(f"cli_clear_{name}", build, REJECT, match)


_cli_clear_case("frame_of_words", ["--frame", "ten"], r"--frame: invalid int value: 'ten'")
_cli_clear_case("frame_without_a_value", ["--frame"], r"--frame: expected one argument")


# ---------------------------------------------------------------------------- bones
def _rig(connect: bool = False, mode: str = "QUATERNION") -> bpy.types.Object:
    """An armature 'Rig' (rotated) with Root -> Hand -> Tip, and a curve 'Path'."""
    data = bpy.data.armatures.new("Rig")
    rig = scenes.link(bpy.data.objects.new("Rig", data))
    rig.rotation_euler = (0.3, 0.0, 0.7)
    bpy.context.view_layer.objects.active = rig
    bpy.ops.object.mode_set(mode="EDIT")
    root = data.edit_bones.new("Root")
    root.head, root.tail = (0.0, 0.0, 0.0), (0.0, 0.0, 1.0)
    hand = data.edit_bones.new("Hand")
    hand.head, hand.tail = (0.0, 0.0, 1.0) if connect else (0.2, 0.0, 1.2), (0.0, 0.8, 1.4)
    hand.parent, hand.use_connect = root, connect
    tip = data.edit_bones.new("Tip")
    tip.head, tip.tail, tip.parent = (0.0, 0.8, 1.4), (0.0, 1.4, 1.5), hand
    bpy.ops.object.mode_set(mode="OBJECT")
    rig.pose.bones["Hand"].rotation_mode = mode
    rig.pose.bones["Hand"].location = (0.1, 0.2, 0.3)
    s_curve()
    return rig


@case(REJECT, r"'Rig' has no bone called 'Hnad'.*'Hand'")
def bone_unknown_suggests_the_closest(tmp):
    rig = _rig()
    return Run(later(pathglide.bake, rig, "Path", bone="Hnad", frames=(1, 10)))


@case(REJECT, r"'Drone' is not an armature; it has no bone 'Hand'")
def bone_of_an_object_that_is_not_an_armature(tmp):
    s_curve()
    return Run(later(pathglide.bake, drone(), "Path", bone="Hand", frames=(1, 10)))


@case(REJECT, r"`bone` must be a pose bone's name, got ''")
def bone_given_as_an_empty_name(tmp):
    rig = _rig()
    return Run(later(pathglide.bake, rig, "Path", bone="", frames=(1, 10)))


@case(REJECT, r"Bone 'Hand' of 'Rig' has constraints \('Copy Location'\) that would move it off the path")
def bone_with_a_constraint(tmp):
    rig = _rig()
    rig.pose.bones["Hand"].constraints.new("COPY_LOCATION")
    return Run(later(pathglide.bake, rig, "Path", bone="Hand", frames=(1, 10)))


@case(REJECT, r"Bone 'Hand' of 'Rig' is in the IK chain of 'Tip' \('IK'\)")
def bone_in_an_ik_chain(tmp):
    rig = _rig()
    ik = rig.pose.bones["Tip"].constraints.new("IK")
    ik.chain_count = 2
    return Run(later(pathglide.bake, rig, "Path", bone="Hand", frames=(1, 10)))


@case(REJECT, r"Bone 'Hand' of 'Rig' is connected to its parent \(use_connect\)")
def bone_connected_to_its_parent(tmp):
    rig = _rig(connect=True)
    return Run(later(pathglide.bake, rig, "Path", bone="Hand", frames=(1, 10)))


@case(REJECT, r"Bone 'Hand' of 'Rig' uses Axis Angle rotation.*Quaternion or an Euler order")
def bone_in_axis_angle_mode(tmp):
    rig = _rig(mode="AXIS_ANGLE")
    return Run(later(pathglide.bake, rig, "Path", bone="Hand", frames=(1, 10), rotation="euler"))


@case(REJECT, r"The armature 'Rig' shows its Rest Position")
def bone_of_an_armature_in_rest_position(tmp):
    rig = _rig()
    rig.data.pose_position = "REST"
    return Run(later(pathglide.bake, rig, "Path", bone="Hand", frames=(1, 10)))


@case(REJECT, r"a bone \(`bone`\) cannot adopt it")
def bone_with_adopt_follow_path(tmp):
    rig = _rig()
    return Run(later(pathglide.bake, rig, bone="Hand", adopt_follow_path=True))


@case(REJECT, r"`bone` must be a pose bone's name, got 3")
def clear_bake_of_a_bone_given_as_a_number(tmp):
    rig = _rig()
    pathglide.bake(rig, "Path", bone="Hand", frames=(1, 10))
    return Run(later(pathglide.clear_bake, rig, bone=3))


@case(REJECT, r"Rig › Hnad: 'Rig' has no bone called 'Hnad' \(did you mean 'Hand'\?\)")
def cli_bone_unknown(tmp):
    _rig()
    src, dst = save_input(tmp), tmp / "out.blend"
    return Run(argv=["bake", str(src), "-o", str(dst), "--object", "Rig", "--bone", "Hnad", "--path", "Path"],
               src=src, dst=dst, code=1)


@case(REJECT, r"Its parent bone 'Hand' is baked in the same run.*bake 'Hand' first, then 'Tip'")
def cli_spec_bone_and_its_parent_in_one_run(tmp):
    _rig()
    src, dst, spec = save_input(tmp), tmp / "out.blend", tmp / "shot.toml"
    spec.write_text("".join(f'[[bake]]\nobjects = ["Rig"]\nbone = "{b}"\npath = "Path"\nframes = [1, 10]\n\n'
                            for b in ("Hand", "Tip")))
    return Run(argv=["bake", str(src), "-o", str(dst), "--spec", str(spec), "--fail-fast"], src=src, dst=dst, code=1)


# ============================================================================ the corpus
# ---------------------------------------------------------------------------- routes around obstacles
def _obstacles(name: str = "Pillars", boxes: Sequence[tuple[float, float]] = ((4.0, 0.0),),
               size: float = 2.0) -> bpy.types.Collection:
    """A collection of upright cubes (``size`` wide, 4 high) at ``boxes`` (x, y), named
    Block0, Block1, ..., and the ends 'Start' (0, 0, 1) and 'Goal' (10, 0, 1)."""
    col = bpy.data.collections.new(name)
    bpy.context.scene.collection.children.link(col)
    for i, (x, y) in enumerate(boxes):
        me = bpy.data.meshes.new(f"Block{i}")
        h = size / 2
        verts = [(x + sx * h, y + sy * h, z) for sx in (-1, 1) for sy in (-1, 1) for z in (0.0, 4.0)]
        me.from_pydata(verts, [], [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)])
        col.objects.link(bpy.data.objects.new(f"Block{i}", me))
    for n, loc in (("Start", (0.0, 0.0, 1.0)), ("Goal", (10.0, 0.0, 1.0))):
        drone(n).location = loc
    bpy.context.view_layer.update()
    return col


@case(REJECT, r"The `from_` is inside obstacle 0 \('Block0'\) grown by 0\.5 \(clearance 0\.5 \+ radius 0\), by 0\.2\b")
def avoid_start_inside_a_grown_obstacle(tmp):
    _obstacles(boxes=[(5.8, 0.0)])  # its face at x = 4.8, grown by the clearance to x = 4.3
    bpy.data.objects["Start"].location = (4.5, 0.0, 1.0)  # 0.2 inside that
    return Run(later(pathglide.avoid, "Start", "Goal", "Pillars", clearance=0.5, ground=True))


@case(REJECT, r"No route from `from_` to `to` keeps 0\.5 .*the goal or the start is enclosed")
def avoid_goal_enclosed_by_obstacles(tmp):
    # Four walls round the goal, gaps of 0.4 between them (closed by the clearance).
    walls = [(8.0, 0.0), (12.0, 0.0), (10.0, 2.0), (10.0, -2.0)]
    _obstacles(boxes=walls, size=1.6)
    return Run(later(pathglide.avoid, "Start", "Goal", "Pillars", clearance=0.5, ground=True))


@case(HANDLE)
def avoid_empty_collection_gives_a_straight_route(tmp):
    _obstacles(boxes=[])
    bpy.data.collections["Pillars"].name = "Nothing"

    def check(made):
        curve, report = made
        seg = scenes.stored_segments(curve)
        assert report["ratio"] == pytest.approx(1.0) and report["obstacles"] == []
        np.testing.assert_allclose(seg[0, 0], (0, 0, 1), atol=1e-6)
        np.testing.assert_allclose(seg[-1, 3], (10, 0, 1), atol=1e-6)
        assert report["length"] == pytest.approx(10.0)
        assert "info: No obstacles in the collection 'Nothing': the route is straight." in report["messages"]

    return Run(later(pathglide.avoid, "Start", "Goal", "Nothing"), check)


@case(REJECT, r"The obstacle 'Marker' \(empty\) has no geometry to avoid; take it out of `obstacles`")
def avoid_obstacle_without_geometry(tmp):
    col = _obstacles()
    marker = drone("Marker")
    bpy.context.scene.collection.objects.unlink(marker)
    col.objects.link(marker)
    return Run(later(pathglide.avoid, "Start", "Goal", "Pillars"))


@case(REJECT, r"`clearance` must be a length >= 0, got -0\.5")
def avoid_negative_clearance(tmp):
    _obstacles()
    return Run(later(pathglide.avoid, "Start", "Goal", "Pillars", clearance=-0.5))


@case(REJECT, r"--clearance must be a length >= 0, got -0\.5")
def cli_avoid_negative_clearance(tmp):
    _obstacles()
    src, dst = save_input(tmp), tmp / "out.blend"
    return Run(argv=["avoid", str(src), "-o", str(dst), "--from", "Start", "--to", "Goal", "--obstacles", "Pillars",
                     "--clearance", "-0.5"], src=src, dst=dst)


@case(REJECT, r"The --to is inside obstacle 0 \('Block0'\) grown by 0\.5")
def cli_avoid_goal_inside_an_obstacle(tmp):
    _obstacles(boxes=[(10.0, 0.0)])
    src, dst = save_input(tmp), tmp / "out.blend"
    return Run(argv=["avoid", str(src), "-o", str(dst), "--from", "Start", "--to", "Goal", "--obstacles", "Pillars",
                     "--ground"], src=src, dst=dst, code=1)


def _param(c: Case):
    marks = [pytest.mark.xfail(strict=True, reason=c.bug)] if c.bug else []
    return pytest.param(c, id=c.id, marks=marks)


CORPUS = [_param(c) for c in CASES]
CASE_IDS = [c.id for c in CASES]
BUGS = {c.id: c.bug for c in CASES if c.bug}
COUNTS = {REJECT: sum(c.outcome == REJECT for c in CASES), HANDLE: sum(c.outcome == HANDLE for c in CASES)}
assert len(set(CASE_IDS)) == len(CASE_IDS), "case names must be unique"


# ---------------------------------------------------------------------------- state of the file
_ID_COLLECTIONS = (
    "objects", "curves", "meshes", "cameras", "lights", "actions", "collections", "libraries", "node_groups",
    "materials", "hair_curves", "grease_pencils", "grease_pencils_v3", "texts", "images", "worlds", "scenes",
)


def datablocks() -> dict[str, list]:
    """Every data-block by kind: name and library."""
    out = {}
    for kind in _ID_COLLECTIONS:
        coll = getattr(bpy.data, kind, None)
        if coll is not None:
            out[kind] = sorted((i.name, i.library.filepath if i.library else "") for i in coll)
    return out


def _curve_geometry() -> dict:
    out = {}
    for cu in bpy.data.curves:
        splines = []
        for sp in cu.splines:
            pts = sp.bezier_points if sp.type == "BEZIER" else sp.points
            rows = [tuple(p.co) + ((tuple(p.handle_left) + tuple(p.handle_right)) if sp.type == "BEZIER" else ())
                    for p in pts]
            splines.append((sp.type, sp.use_cyclic_u, rows))
        out[cu.name] = splines
    return out


def file_state() -> str:
    """Everything a rejected call must leave alone, as text (NaN compares equal as text)."""
    scene = bpy.context.scene
    objects = {}
    for obj in bpy.data.objects:
        rec = obj.pathglide.record
        objects[obj.name] = (
            np.array(obj.matrix_world, dtype=float).round(9).tolist(),
            tuple(obj.location), tuple(obj.rotation_quaternion), tuple(obj.rotation_euler), obj.rotation_mode,
            rec.is_baked, rec.frame_start, rec.frame_end, rec.channels, rec.action_name, rec.previous_rotation_mode,
            [(seg.bone, seg.frame_start, seg.frame_end, seg.channels_json, seg.action_name, seg.slot_identifier,
              seg.held_keys_json, seg.options_json) for seg in obj.pathglide.segments],
        )
    bones = {
        (obj.name, pb.name): (tuple(pb.location), tuple(pb.rotation_quaternion), tuple(pb.rotation_euler),
                              tuple(pb.rotation_axis_angle), pb.rotation_mode)
        for obj in bpy.data.objects if obj.pose is not None for pb in obj.pose.bones
    }
    kept = {obj.name: [(b.bone, b.rotation_mode) for b in obj.pathglide.record.bones] for obj in bpy.data.objects}
    return repr((scenes.fcurve_snapshot(), datablocks(), objects, bones, kept, _curve_geometry(),
                 scene.frame_current, scene.frame_start, scene.frame_end))


def _messages(report: Any) -> list[str]:
    if hasattr(report, "to_dict"):  # a BakeReport
        report = report.to_dict()
    if isinstance(report, dict) and "objects" in report:
        return [m for o in report["objects"] for m in o.get("warnings", []) + o.get("info", [])]
    if isinstance(report, dict):
        return list(report.get("messages", []))
    return []


def _digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


# ---------------------------------------------------------------------------- the test
def _run_cli(c: Case, run: Run) -> None:
    assert run.argv is not None and run.src is not None and run.dst is not None
    before = _digest(run.src)
    err, out = io.StringIO(), io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
        code = cli_main(run.argv)
    stderr = err.getvalue()
    assert "Traceback" not in stderr and "internal error" not in stderr, stderr
    assert _digest(run.src) == before, "the input file changed"
    if c.outcome == REJECT:
        assert code == run.code, f"exit {code}, expected {run.code}: {stderr}"
        assert re.search(c.match, stderr), f"{c.match!r} not in: {stderr}"
        assert not run.dst.exists(), "a rejected bake wrote its output"
    else:
        assert code == 0, stderr
        assert run.dst.exists()
        if c.match:
            assert re.search(c.match, stderr), stderr
        if run.check:
            run.check(stderr)


@pytest.mark.parametrize("c", CORPUS)
def test_bad_input_corpus(c: Case, tmp_path):
    run = c.build(tmp_path)
    if run.argv is not None:
        _run_cli(c, run)
        return
    assert run.call is not None
    # A bake first brings matrix_world up to date (so does this): only the call's own
    # changes may show.
    for view_layer in bpy.context.scene.view_layers:
        view_layer.update()
    before_state = file_state()
    if c.outcome == REJECT:
        with pytest.raises(PathglideError, match=c.match) as info:
            run.call()
        assert file_state() == before_state, "a rejected call changed the file"
        if run.check:
            run.check(info.value)
    else:
        result = run.call()
        if c.match:
            messages = _messages(result)
            assert any(re.search(c.match, m) for m in messages), f"{c.match!r} not among {messages}"
        assert run.check is not None
        run.check(result)


def test_corpus_counts():
    assert len(CORPUS) == len(CASES) == COUNTS[REJECT] + COUNTS[HANDLE]
    assert COUNTS[REJECT] >= 100 and COUNTS[HANDLE] >= 15
    # every named timing and every orientation method has a bad-parameter case
    for name in timing_names():
        assert any(i.startswith("timing_" + re.sub(r"\W+", "_", name)) for i in CASE_IDS), name
    for method in ("tangent", "fixed_up", "frenet", "rmf", "look_at", "look_ahead", "keys"):
        assert any(i.startswith(f"orientation_{method}") for i in CASE_IDS), method
