"""The "no raw exception, no silent NaN" contract of the whole public core (issue #19).

The public core is what the ``__all__`` lists of ``pathglide.core`` and of its packages
export, and what docs/python-api.md names (:func:`public_callables` enumerates it: the
functions, the classes, their public methods, and the functions of
``pathglide.core.quaternion``).  Every one is swept by a contract test -- here, or in
the file :data:`COVERED` names -- and :func:`test_every_public_callable_is_covered`
fails when one is added without being covered.

Each contract test draws random arguments -- shapes (wrong ones too), dtypes (bool,
complex, str, object, int, float32), NaN and infinities, zero and huge magnitudes,
positions at scales 1e-6 .. 1e6 and offsets up to 1e7 -- and requires a finite result
of the right shape or a :class:`~pathglide.core.errors.PathglideError` naming the
argument, within :data:`contract.DEADLINE_MS` per example.  Where the right answer is
known independently it is checked too: a straight path's motion in closed form,
smoothing commuting with translations far from the origin, the ¼·½·¼ rule by hand.
"""

from __future__ import annotations

import dataclasses
import importlib
import inspect
import math
import re
from pathlib import Path

import numpy as np
from contract import (
    BAD_SCALARS,
    OFFSETS,
    SCALES,
    accepted,
    as_float,
    contract_settings,
    dress,
    judged,
    outcome,
    placements,
    refused,
    seeds,
    spoil,
    walk,
)
from hypothesis import given
from hypothesis import strategies as st

import pathglide.core as core
from pathglide.core import (
    ArcLength,
    BakeOptions,
    BezierPath,
    Message,
    MotionSpec,
    Orientation,
    OrientationInputs,
    sample,
)
from pathglide.core.errors import PathglideError
from pathglide.core.orientation import ORIENTATIONS, orient
from pathglide.core.smoothing import METHODS as SMOOTHING
from pathglide.core.smoothing import SmoothingOptions, check_points, default_width, smooth_points
from pathglide.core.timing import make_timing

TESTS = Path(__file__).resolve().parents[1]
EPS = np.finfo(float).eps

# ------------------------------------------------------------------ what is public, what covers it
#: Packages whose ``__all__`` is public (with ``pathglide.core`` itself).
PACKAGES = ("arclength", "keys", "motion", "orientation", "smoothing", "timing")


def public_callables() -> set[str]:
    """Qualified names of every public callable: functions and classes in the
    ``__all__`` lists, the public methods those classes define in the core, and the
    functions of modules exported (``pathglide.core.quaternion``)."""
    names: set[str] = set()
    for module in [core] + [importlib.import_module(f"pathglide.core.{p}") for p in PACKAGES]:
        for name in module.__all__:
            obj = getattr(module, name)
            if inspect.ismodule(obj):
                for fname, fn in vars(obj).items():
                    if inspect.isfunction(fn) and not fname.startswith("_") and fn.__module__ == obj.__name__:
                        names.add(f"{name}.{fname}")
            elif inspect.isclass(obj):
                if issubclass(obj, BaseException):
                    continue
                names.add(obj.__name__)
                for klass in obj.__mro__:
                    if not klass.__module__.startswith("pathglide.core"):
                        continue
                    for attr, value in vars(klass).items():
                        if attr.startswith("_") or isinstance(value, property):
                            continue
                        if inspect.isfunction(value) or isinstance(value, (classmethod, staticmethod)):
                            names.add(f"{obj.__name__}.{attr}")
            elif callable(obj):
                names.add(name)
    # docs/python-api.md: the constructors it shows
    doc = (TESTS.parents[1] / "docs" / "python-api.md").read_text()
    for qualified in re.findall(r"\b([A-Z]\w+\.\w+|quaternion\.\w+)\(", doc):
        names.add(qualified)
    return names


#: Every public callable, and the test file that sweeps it.
COVERED: dict[str, str] = {}


def _cover(path: str, *names: str) -> None:
    for name in names:
        COVERED[name] = path


_cover("arclength/test_arclength_contract.py",
       "ArcLength", "ArcLength.s_of_u", "ArcLength.u_of_s", "ArcLength.segment_lengths",
       "Tabulated", "Tabulated.s_of_u", "Tabulated.u_of_s",
       "BezierPath", "BezierPath.from_spline", "BezierPath.from_polyline", "BezierPath.from_bezier",
       "BezierPath.transformed", "BezierPath.to_spline", "BezierPath.gaps", "BezierPath.evaluate",
       "BezierPath.evaluate_piece", "BezierPath.locate", "BezierPath.pieces", "BezierPath.speed",
       "Path", "Path.evaluate", "Path.transformed", "Path.locate", "Path.pieces", "Path.speed", "Path.evaluate_piece")
_cover("timing/test_timing_contract.py",
       "Constant", "Constant.value", "Constant.derivative", "CubicEase", "CubicEase.value", "CubicEase.derivative",
       "SineEase", "SineEase.value", "SineEase.derivative", "SineCruise", "SineCruise.value", "SineCruise.derivative",
       "Parabolic", "Parabolic.value", "Parabolic.derivative",
       "Easing", "Easing.value", "Easing.derivative", "Easing.parameters",
       "KeyedTiming", "KeyedTiming.value", "KeyedTiming.derivative", "KeyedTiming.parameters", "KeyedTiming.text",
       "KeyedTiming.from_samples",
       "VelocitySketch", "VelocitySketch.value", "VelocitySketch.derivative", "VelocitySketch.parameters",
       "VelocitySketch.text",
       "DistanceFunction", "DistanceFunction.value", "DistanceFunction.derivative", "DistanceFunction.parameters",
       "DistanceFunction.text",
       "as_time", "easing_names", "make_timing", "pchip_slopes", "timing_from_text", "timing_names",
       *(f"{cls}.{m}" for cls in ("Constant", "CubicEase", "SineEase", "SineCruise", "Parabolic") for m in ("parameters", "text")),
       "Easing.text")
_cover("rotations/test_rotations_contract.py", *(
    f"quaternion.{name}" for name in (
        "angle_between", "bezier", "conjugate", "exp", "from_xyzw", "hemisphere_keys", "interpolate_keys",
        "key_angular_velocities", "log", "multiply", "nlerp", "normalised", "rotate", "slerp", "squad",
        "squad_controls", "squad_points", "to_xyzw")))
_cover("keys/test_keys_contract.py",
       "BezierKeys", "BezierKeys.slopes", "KeyFamily", "KeyFamily.value", "KeyFamily.to_text",
       "PoseCurve", "PoseCurve.u_of_s", "PoseCurve.s_of_u", "PoseCurve.evaluate", "PoseCurve.at_fraction",
       "bezier_keys", "evaluate", "retime_poses")
_cover("package/test_public_contract.py",
       "SmoothingOptions", "SmoothingOptions.from_text", "SmoothingOptions.to_text", "Smoothed", "Smoothed.summary",
       "smooth_points", "check_points", "default_width",
       "Orientation", "Orientation.from_text", "Orientation.to_text", "OrientationInputs", "Oriented", "orient",
       "Motion", "MotionSpec", "sample",
       "BakeOptions", "BakeOptions.from_mapping", "BakeOptions.to_mapping", "BakeOptions.field_names",
       "BakeOptions.replaced", "BakeOptions.timing_function", "BakeOptions.orientation_spec", "BakeOptions.axes_for",
       "BakeOptions.motion_spec", "Message", "Message.info", "Message.warning")


#: Public by name but not entry points: the table protocol the arc-length inverse calls
#: with arrays it has already checked (``ArcLength.u_of_s`` and ``s_of_u`` are the entries).
INTERNAL = {
    f"Tabulated.{m}": "the Measure protocol, called by the inverse solvers with checked arrays"
    for m in ("ds_du", "interval_of_s", "interval_of_u", "linear_inverse", "s_in_interval")
}


def test_every_public_callable_is_covered():
    public = public_callables() - set(INTERNAL)
    missing = sorted(public - set(COVERED))
    assert not missing, f"public callables without a contract test (add them to COVERED and sweep them): {missing}"
    stale = sorted(set(COVERED) - public)
    assert not stale, f"COVERED names callables that are no longer public: {stale}"
    for name, path in COVERED.items():  # the covering file really calls it
        text = (TESTS / path).read_text()
        short = name.rsplit(".", 1)[-1]
        assert re.search(rf"\b{re.escape(short)}\b", text), f"{path} does not mention {name}"
    assert len(public) >= 100  # the count the closing note reports


# ------------------------------------------------------------------ smoothing
def smoothing_text(draw, method):
    params = []
    if method != "bspline" and draw(st.booleans()):
        params.append(f"passes={draw(st.integers(1, 3))}")
    if method in ("box", "tent", "gaussian") and draw(st.booleans()):
        params.append(f"width={draw(st.sampled_from([1, 1.5, 3, 8]))}")
    if method in ("box", "tent", "gaussian") and draw(st.booleans()):
        params.append(f"ends={draw(st.sampled_from(['clamp', 'reflect', 'extrapolate']))}")
    if method == "cubic" and draw(st.booleans()):
        params.append(f"ends={draw(st.sampled_from(['keep', 'extrapolate', 'follow']))}")
    if method == "bspline" and draw(st.booleans()):
        params.append(f"degree={draw(st.integers(1, 5))}")
    return method + (":" + ",".join(params) if params else "")


@contract_settings(300)
@given(data=st.data(), method=st.sampled_from(SMOOTHING), closed=st.booleans(),
       spoiled=st.sampled_from([None, None, "points", "options", "closed", "times", "field"]))
def test_smoothing_contract(data, method, closed, spoiled):
    draw = data.draw
    rng = np.random.default_rng(draw(seeds))
    n = draw(st.integers(1, 30))
    scale, offset = draw(placements())
    base = walk(rng, n) * scale
    p = base + offset
    text = smoothing_text(draw, method)
    if spoiled == "points":
        bad, _ = spoil(draw, p)
        refused(outcome(smooth_points, bad, text)[1], "points")
        refused(outcome(check_points, bad)[1], "points")
        return
    if spoiled == "options":
        bad = draw(st.sampled_from(["", "avg", "gaussian:width=-1", "gaussian:width=nan", "box:passes=0",
                                    "box:passes=1.5", "bspline:degree=0", "bspline:degree=99", "tent:ends=loop",
                                    "average:foo=1", None, 3, ["average"], "gaussian:width=1e400"]))
        refused(outcome(smooth_points, p, bad)[1], {"options", "smoothing", "method", "width", "passes", "degree",
                                                    "ends", "foo", "over", "points"})
        return
    if spoiled == "field":
        field = draw(st.sampled_from(["passes", "width", "points", "degree", "ends", "over", "method"]))
        bad = draw(st.sampled_from(BAD_SCALARS + (0, -1, 2.5, "x", 10**9)))
        options, error = outcome(SmoothingOptions, **{"method": method, field: bad})
        if error is None:  # a value that is valid for the field (0 points: the default)
            judged(*outcome(smooth_points, p, options))
            return
        refused(error, {field, "smoothing", "method"})
        return
    if spoiled == "closed":
        refused(outcome(smooth_points, p, text, closed=draw(st.sampled_from([0, 1, "yes", None])))[1], "closed")
        return
    if spoiled == "times":
        p = np.vstack([p, p[-1] + scale * np.arange(1, 5)[:, None]])  # enough points for any method
        t = np.arange(len(p), dtype=float)
        bad, _ = spoil(draw, t, ("nan", "inf", "string", "bool", "complex", "none", "shape", "empty"))
        refused(outcome(smooth_points, p, text, times=bad)[1], "times")
        return
    given_p = dress(draw, p)
    p = as_float(given_p)
    result, error = outcome(smooth_points, given_p, text, closed=closed)
    if error is not None:  # too few points for this method, or a closed loop of one or two
        refused(error, {"points", "closed", "degree", "width", "options", "smoothing"})
        return
    accepted(result, None)
    assert result.points.shape[1] == 3
    judged(*outcome(result.summary))
    accepted((result.moved, result.max_moved, result.rms_moved), None)
    # the same points near the origin: smoothing commutes with translation (to the
    # rounding of the far coordinates)
    near, error = outcome(smooth_points, p - offset, text, closed=closed)
    accepted(near, error)
    size = np.abs(offset).max() + scale * n
    np.testing.assert_allclose(result.points - offset, near.points, rtol=0, atol=256 * EPS * size)
    if text == "average" and not closed and len(result.points) == n and n >= 3:  # ¼·½·¼, ends kept
        want = (p[:-2] + 2 * p[1:-1] + p[2:]) / 4
        np.testing.assert_allclose(result.points[1:-1], want, rtol=0, atol=8 * EPS * size)
    options = SmoothingOptions.from_text(text)
    assert SmoothingOptions.from_text(options.to_text()) == options
    if method in ("box", "tent", "gaussian") and n >= 2:
        steps = np.linalg.norm(np.diff(p, axis=0), axis=1)
        judged(*outcome(default_width, SmoothingOptions(method, over="distance"), steps))
        bad_steps, _ = spoil(draw, steps, ("nan", "inf", "string", "bool", "complex", "none"))
        refused(outcome(default_width, SmoothingOptions(method, over="distance"), bad_steps)[1], "steps")


# ------------------------------------------------------------------ orientation, motion
ORIENTATION_FIELDS = {
    "roll": st.floats(-720, 720), "bank": st.floats(-2, 2), "bank_limit": st.floats(1, 90),
    "bank_smooth": st.floats(0, 5), "bank_rate": st.floats(0, 360), "gravity": st.floats(0.1, 100),
    "points": st.integers(1, 4), "blend": st.floats(0, 1),
}
BAD_FIELDS = {
    "roll": BAD_SCALARS, "bank": BAD_SCALARS, "bank_limit": BAD_SCALARS + (0.0, -5.0, 91.0),
    "bank_smooth": BAD_SCALARS + (-1.0,), "bank_rate": BAD_SCALARS + (-1.0,), "gravity": BAD_SCALARS + (0.0, -9.81),
    "points": BAD_SCALARS + (0, -1, 2.5, 10**9), "blend": BAD_SCALARS + (-0.5, 1.5),
    **{name: tuple(v for v in BAD_SCALARS if v is not None) + extra  # None: the default
       for name, extra in (("near", (-1.0,)), ("ahead", (-1.0,)), ("spacing", (0.0, -1.0)))},
    "tilt": (0, 1, "yes", math.nan),
    "along": (0, 1, "yes", None), "relative": (0, 1, "no", None), "method": ("", "Tangent", None, 3, ["rmf"]),
    "interp": ("", "linear", None, 3), "by": ("", "time", None), "base": ("look-at", "", None),
    "roll_by": ("", "frame", None), "roll_keys": ([[0.0]], [[0.0, math.nan]], "0,1", [[0.5, 1.0], [0.5, 2.0]]),
    "keys": ([[0, 1, 0, 0]], [[0, 0, 0, 0, 0]], [[0, 1, 0, 0, math.nan]], "x"),
}


@contract_settings(200)
@given(data=st.data(), field=st.sampled_from(sorted(BAD_FIELDS)))
def test_orientation_fields(data, field):
    draw = data.draw
    bad = draw(st.sampled_from(BAD_FIELDS[field]))
    refused(outcome(Orientation, **{field: bad})[1], {field, "orientation", "orientation_keys", "roll_keys"})
    method = draw(st.sampled_from([m for m in ORIENTATIONS.names() if m != "keys"]))
    good = {k: draw(v) for k, v in ORIENTATION_FIELDS.items() if draw(st.booleans())}
    o, error = outcome(Orientation, method, **good)  # some parameters belong to other methods: said by name
    if error is None:
        accepted(o, None)
        back = accepted(*outcome(Orientation.from_text, o.to_text()))
        assert back.method == o.method
    else:
        refused(error, set(good))
    text = draw(st.sampled_from(["rmf:bank=x", "tangent:rol=1", "look-ahead:points=0", "frenet:bank=nan", "",
                                 "rmf:bank=1e400", "keys:interp=cubic", None, 3]))
    judged(*outcome(Orientation.from_text, text))
    if not isinstance(text, str):
        refused(outcome(Orientation.from_text, text)[1], {"orientation", "text"})
    for name in ("look_at", "up", "up_points", "tilt", "space"):
        value = draw(st.sampled_from([np.array([1.0, math.nan, 0]), "x", np.zeros((2, 2)), [1, 2, None]]))
        refused(outcome(OrientationInputs, **{name: value})[1], name)


def straight_path(draw):
    scale, offset = draw(placements())
    direction = np.array(draw(st.sampled_from([(1.0, 0, 0), (0.6, 0.8, 0), (0.2, -0.3, 0.9)])))
    a = offset
    b = offset + direction * scale * draw(st.sampled_from([1.0, 3.0, 100.0]))
    return BezierPath.from_polyline(np.stack([a, b])), a, b, scale, offset


@contract_settings(300)
@given(data=st.data(), method=st.sampled_from([m for m in ORIENTATIONS.names() if m != "keys"]),
       timing=st.sampled_from(["constant", "sine", "cubic", "sine-cruise", "quad-in-out", "back-in"]),
       spoiled=st.sampled_from([None, None, None, "frames", "fps", "axes", "world_up", "turn_warning", "timing",
                                "orientation", "path", "arclength", "look_at", "path_motion", "moving"]))
def test_motion_contract(data, method, timing, spoiled):
    draw = data.draw
    path, a, b, scale, offset = straight_path(draw)
    if draw(st.booleans()):  # a curved path far out: only the contract, no closed form
        rng = np.random.default_rng(draw(seeds))
        path = BezierPath.from_polyline(walk(rng, draw(st.integers(2, 5))) * scale + offset)
        a = b = None
    fs = draw(st.integers(-5, 5))
    fe = fs + draw(st.integers(1, 30))
    kwargs = dict(timing=make_timing(timing), orientation=Orientation(method), fps=draw(st.sampled_from([24, 25.0, 60])))
    if spoiled == "frames":
        bad = draw(st.sampled_from([(fs, fs), (fs, fs - 1), (1.5, fe), ("1", fe), (None, fe), (True, fe),
                                    (fs, math.inf), (fs, 10**12)]))
        refused(outcome(MotionSpec, bad[0], bad[1], **kwargs)[1], {"frame_start", "frame_end"})
        return
    if spoiled in ("fps", "turn_warning"):
        bad = draw(st.sampled_from(BAD_SCALARS + ((0.0, -24.0) if spoiled == "fps" else (-1.0,))))
        refused(outcome(MotionSpec, fs, fe, **{**kwargs, spoiled: bad})[1], spoiled)
        return
    if spoiled == "axes":
        which = draw(st.sampled_from(["forward_axis", "up_axis"]))
        bad = draw(st.sampled_from(["+W", "", None, 3, "+Y" if which == "up_axis" else "+Z"]))
        args = {**kwargs, which: bad}
        if which == "up_axis" and bad == "+Y":
            args["forward_axis"] = "-Y"
        refused(outcome(MotionSpec, fs, fe, **args)[1], {"forward_axis", "up_axis"})
        return
    if spoiled == "world_up":
        bad, _ = spoil(draw, np.array([0.0, 0.0, 1.0]), ("nan", "inf", "string", "bool", "complex", "none", "shape"))
        refused(outcome(MotionSpec, fs, fe, world_up=bad, **kwargs)[1], "world_up")
        refused(outcome(MotionSpec, fs, fe, world_up=(0.0, 0.0, 0.0), **kwargs)[1], "world_up")
        return
    if spoiled in ("timing", "orientation"):
        bad = draw(st.sampled_from([None, 3, "warp", ["sine"]]))
        refused(outcome(MotionSpec, fs, fe, **{**kwargs, spoiled: bad})[1], {spoiled, "timing", "orientation"})
        return
    spec = accepted(*outcome(MotionSpec, fs, fe, **kwargs))
    if spoiled == "path":
        refused(outcome(sample, draw(st.sampled_from([None, "path", np.zeros((2, 3))])), spec)[1], "path")
        return
    if spoiled == "arclength":
        refused(outcome(sample, path, spec, arclength=draw(st.sampled_from(["x", 3, path])))[1], "arclength")
        other = ArcLength(BezierPath.from_polyline([[0, 0, 0], [1, 0, 0], [2, 0, 0]]))
        refused(outcome(sample, path, spec, arclength=other)[1], "arclength")
        return
    frames = fe - fs + 1
    shift = np.zeros(3)
    path_motion = None
    if spoiled == "path_motion":
        good = np.broadcast_to(np.eye(4), (frames, 4, 4)).copy()
        bad = draw(st.sampled_from(["nan", "shape", "count", "scale", "none-row"]))
        if bad == "nan":
            good[-1, 0, 3] = math.nan
        elif bad == "scale":
            good[0, :3, :3] *= 2.0
        elif bad == "none-row":
            good[0, 3, 0] = 1.0
        good = good[:, :3] if bad == "shape" else good[:-1] if bad == "count" else good
        refused(outcome(sample, path, spec, path_motion=good)[1], "path_motion")
        return
    if spoiled == "moving":  # a translation by a multiple of the scale: the closed form, moved
        shift = np.array([1.0, -2.0, 0.5]) * scale * draw(st.sampled_from([0.0, 1.0, 100.0]))
        path_motion = np.broadcast_to(np.eye(4), (frames, 4, 4)).copy()
        path_motion[:, :3, 3] = shift
    look_at = None
    if method == "look-at":
        look_at = offset + np.array([0.0, 0.0, 1.0]) * scale * 5
        if spoiled == "look_at":
            bad, _ = spoil(draw, look_at, ("nan", "inf", "string", "bool", "complex", "none", "shape"))
            refused(outcome(sample, path, spec, look_at=bad)[1], {"look_at"})
            return
    motion, error = outcome(sample, path, spec, look_at=look_at, path_motion=path_motion)
    if error is not None:  # e.g. looking at a point the path runs through: said by name
        assert method in ("look-at", "frenet", "fixed-up") or error.parameter is not None, str(error)
        judged(None, error)
        return
    accepted(motion, None)
    assert motion.positions.shape == (frames, 3) and motion.quaternions.shape == (frames, 4)
    np.testing.assert_allclose(np.linalg.norm(motion.quaternions, axis=1), 1.0, atol=1e-12)
    r = motion.rotations
    np.testing.assert_allclose(np.swapaxes(r, 1, 2) @ r, np.broadcast_to(np.eye(3), r.shape), atol=1e-9)
    for value in (motion.speeds, motion.max_speed, motion.mean_speed, motion.max_angular_velocity):
        accepted(value, None)
    if a is not None:  # a straight line: P = a + s(t) (b - a), s the timing in closed form
        t = (np.arange(frames) / (frames - 1))
        want = a + make_timing(timing).value(t)[:, None] * (b - a) + shift
        size = np.abs(offset).max() + scale * 100 + np.abs(shift).max()
        np.testing.assert_allclose(motion.positions, want, rtol=0, atol=1e-9 * np.linalg.norm(b - a) + 64 * EPS * size)
        if method in ("tangent", "fixed-up", "rmf"):
            forward = motion.rotations[:, :, 1]  # +Y is sent forward
            # the handles at thirds are rounded to the far coordinates' precision
            slack = 1e-9 + 64 * EPS * size / np.linalg.norm(b - a)
            np.testing.assert_allclose(forward, np.broadcast_to((b - a) / np.linalg.norm(b - a), forward.shape),
                                       atol=slack)


@contract_settings(120)
@given(data=st.data(), method=st.sampled_from(["tangent", "rmf", "look-ahead"]))
def test_orient_contract(data, method):
    """``orient`` directly: the arguments ``sample`` would give, one of them spoiled."""
    draw = data.draw
    rng = np.random.default_rng(draw(seeds))
    scale = draw(st.sampled_from(SCALES))
    offset = draw(st.sampled_from(OFFSETS))
    path = BezierPath.from_polyline(walk(rng, 4) * scale + offset)
    table = ArcLength(path)
    frames = np.arange(1.0, 11.0)
    s = np.linspace(0, table.length, 10)
    u = table.u_of_s(s)
    positions = path.evaluate(u)
    times = (frames - 1) / 24
    args = dict(table=table, u=u, s=s, positions=positions, frames=frames, times=times, spec=Orientation(method))
    kw = dict(fps=24.0, forward_axis="+Y", up_axis="+Z")
    got = accepted(*outcome(orient, *args.values(), **kw))
    assert got.rotations.shape == (10, 3, 3)
    name = draw(st.sampled_from(["u", "s", "positions", "frames", "times"]))
    bad, _ = spoil(draw, args[name], ("nan", "inf", "string", "bool", "complex", "none", "shape", "empty"))
    result, error = outcome(orient, *{**args, name: bad}.values(), **kw)
    refused(error, {name, "u", "s", "positions", "frames", "times"})
    which = draw(st.sampled_from(["fps", "forward_axis", "up_axis", "world_up", "table", "spec"]))
    value = {"fps": draw(st.sampled_from(BAD_SCALARS + (0.0, -1.0))), "forward_axis": "+W", "up_axis": None,
             "world_up": [0, 0, math.nan], "table": "table", "spec": "rmf:bank=x"}[which]
    if which in ("table", "spec"):
        refused(outcome(orient, *{**args, which: value}.values(), **kw)[1], {which, "orientation", "table", "spec"})
    else:
        refused(outcome(orient, *args.values(), **{**kw, which: value})[1], which)


# ------------------------------------------------------------------ the bake options and messages
OPTION_VALUES = st.sampled_from([None, math.nan, math.inf, "x", "", True, 3, -1, 2.5, [1, 2], {"a": 1}, [[0, 0, 0]],
                                 1e300, "sine", "rmf:bank=nan", (1, 0)])


@contract_settings(300)
@given(data=st.data(), key=st.sampled_from(BakeOptions.field_names()), value=OPTION_VALUES)
def test_bake_options_from_mapping(data, key, value):
    """Any value for any key: options, or an error naming the key (the front ends' entry)."""
    options, error = outcome(BakeOptions.from_mapping, {key: value}, "shot")
    if error is not None:
        # the key, or the parameter inside its value ("rmf:bank=nan" names `bank`)
        assert key in str(error) or error.parameter == key or re.search(r"`\w+`", str(error)), str(error)
        return
    accepted(options.to_mapping(), None)
    again = accepted(*outcome(BakeOptions.from_mapping, options.to_mapping(), "again"))
    assert again.to_mapping() == options.to_mapping()
    judged(*outcome(options.timing_function))
    judged(*outcome(options.orientation_spec))
    judged(*outcome(options.axes_for, data.draw(st.booleans())))
    judged(*outcome(options.motion_spec, 1, 10, False))
    refused(outcome(options.motion_spec, 1, 1, False)[1], {"frame_end", "frame_start", "frames"})
    judged(*outcome(options.replaced, **{key: value}))
    with_bad = outcome(options.replaced, nope=1)[1]
    assert with_bad is not None and "nope" in str(with_bad)


def test_messages():
    for make in (Message.info, Message.warning):
        m = make("text")
        assert m.text == "text"
    for bad in (None, 3, ["x"]):
        for make in (Message.info, Message.warning):
            refused(outcome(make, bad)[1], "text")


def test_reported_cases_give_clear_errors():
    """The issue's raw errors, as a new user meets them, each a PathglideError by name."""
    cases = [
        (lambda: ArcLength(None), "path"),
        (lambda: ArcLength(BezierPath.from_polyline([[0, 0, 0], [1, 0, 0]]), method=["auto"]), "method"),
        (lambda: MotionSpec(1, 10, timing="warp"), "timing"),
        (lambda: sample(BezierPath.from_polyline([[0, 0, 0], [1, 0, 0]]), "spec"), "spec"),
    ]
    for call, name in cases:
        with_error = outcome(call)[1]
        refused(with_error, {name})
    assert all(issubclass(e, PathglideError) for e in (core.PathError, core.InvalidParameterError, core.SpecError))
    assert dataclasses.is_dataclass(MotionSpec)
