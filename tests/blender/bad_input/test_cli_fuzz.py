"""Fuzzing the command line: ``main(argv)`` answers every argv with an exit code.

Arguments are random mixes of the real flags of ``pathglide bake`` and ``pathglide
smooth`` (read from ``build_parser()``, so a new flag is fuzzed too) with values that
are sometimes meaningful (timings, orientations, object names of the input file,
existing CSV files) and sometimes not (negative and huge numbers, ``nan``, empty
strings, unicode, names and paths that do not exist), and random TOML shot files
(a valid skeleton with random keys and values, or garbage).

The property, for every example: ``main`` does not raise, returns 0, 1 or 2, prints
no Python traceback and no ``internal error`` (``main``'s mark of an unexpected
exception) -- neither from Python nor from Blender's C code (``capfd``) -- and the
input file's bytes are unchanged (with ``--in-place``, which writes over the input on
purpose, the previous version must be kept byte for byte as ``input.blend1``).

Each example loads at most one .blend (a few milliseconds on this machine: ~4 ms for a
usage error, ~8 ms to open the input and fail, ~14-22 ms for a bake that is written);
``max_examples`` keeps the file well under a minute on Blender 4.5.

Three bugs the fuzz found are replayed below as regression cases (fixed 2026-12-14):
``--speed``/``speed =`` below 1e-300 (an OverflowError in addon/bake.py _frame_range);
an axis written without its sign or in lower case in a shot file (a KeyError in
addon/properties.py store_options, after the keys were written); and ``FLAG=--``
(argparse on Python 3.11 turns the value ``--`` into ``[]``).  They are still kept out of
the generated values, so the fuzz spends its examples elsewhere.
"""

from __future__ import annotations

import argparse
import contextlib
import hashlib
import io
import json
import math
from pathlib import Path

import bpy
import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from pathglide.addon.cli import build_parser, main
from pathglide.core.orientation import METHODS as ORIENTATIONS
from pathglide.core.requests.options import BakeOptions
from pathglide.core.timing import timing_names

import scenes

EXIT_CODES = (0, 1, 2)
_FUZZ = settings(
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow, HealthCheck.data_too_large],
)


def fuzz(examples: int) -> settings:
    """The session's profile (derandomised in CI), with this many examples."""
    return settings(_FUZZ, max_examples=examples)


#: Examples per test, for the whole file in about 30-40 s on Blender 4.5 (4 / 8 / 14-22 ms per
#: usage error / failed bake / written bake); ``HYPOTHESIS_PROFILE=long`` runs ten times as many.
_SCALE = 10 if settings.default.max_examples > 100 else 1
EXAMPLES = {k: n * _SCALE for k, n in {"bake": 700, "spec": 400, "smooth": 250, "tokens": 150}.items()}


# ---------------------------------------------------------------------------- the input file
class Files:
    """The input .blend and the files flags can name, all under one tmp folder."""

    def __init__(self, root: Path) -> None:
        self.root = root
        scenes.bezier_curve("Path")
        drone = scenes.empty("Drone")
        scenes.camera("Cam")
        # Keys on the drone: a bake over them must be refused (or --replace), and
        # --fit-object / --orientation-keys-from have something to read.
        for frame, loc, rot in ((1, (0, 0, 0), (0, 0, 0)), (12, (2, 1, 0), (0, 0.5, 1)), (24, (4, 0, 1), (0.3, 0, 2))):
            drone.location, drone.rotation_euler = loc, rot
            drone.keyframe_insert("location", frame=frame)
            drone.keyframe_insert("rotation_euler", frame=frame)
        bpy.context.scene.frame_end = 30
        self.input = root / "input.blend"
        bpy.ops.wm.save_as_mainfile(filepath=str(self.input), copy=True)
        self.pristine = self.input.read_bytes()
        self.digest = hashlib.sha256(self.pristine).hexdigest()
        (root / "out").mkdir()
        (root / "data").mkdir()
        self.sandbox = root / "cwd"
        self.sandbox.mkdir()
        texts = {
            "timing.csv": "t,s\n0,0\n0.5,0.6\n1,1\n",
            "velocity.csv": "t,v\n0,0\n0.5,2\n1,0\n",
            "roll.csv": "x,degrees\n0,0\n1,45\n",
            "quat.csv": "at,w,x,y,z\n1,1,0,0,0\n20,0.7071,0,0,0.7071\n",
            "euler.csv": "at,rx,ry,rz\n1,0,0,0\n20,0,0,90\n",
            "track.csv": "t,x,y,z\n" + "".join(f"{i / 4},{i},{(i % 3) * 0.5},0\n" for i in range(12)),
            "points.csv": "x,y,z\n" + "".join(f"{i},{(i * i) % 5},0\n" for i in range(10)),
            "bad.csv": "t,s\n0,0\n0.5,oops\n1,1\n",
            "empty.csv": "",
            "ünï ✈.csv": "t,s\n0,0\n1,1\n",
            "shot.toml": '[[bake]]\nobjects = ["Cam"]\npath = "Path"\nframes = [1, 20]\n',
        }
        for name, text in texts.items():
            (root / "data" / name).write_text(text, encoding="utf-8")
        (root / "data" / "binary.csv").write_bytes(b"\xff\xfe\x00\x01garbage")
        self.existing = [str(root / "data" / n) for n in (*texts, "binary.csv")]
        self.missing = [str(root / "data" / "missing.csv"), str(root / "nodir" / "x.csv"), str(root / "data" / "ghost.toml")]

    def unchanged(self) -> bool:
        return hashlib.sha256(self.input.read_bytes()).hexdigest() == self.digest


@pytest.fixture
def files(tmp_path):
    return Files(tmp_path)


def _event(text: str) -> None:
    """A hypothesis event when inside a property (the replayed cases run outside one)."""
    try:
        event(text)
    except Exception:  # noqa: BLE001 - hypothesis refuses events outside a test
        pass


def run_main(argv: list[str], files: Files, capfd) -> tuple[int, str]:
    """Run main and check the property; returns the exit code and stderr.

    The input's bytes stay the same -- unless ``--in-place`` asked for it to be
    written over, and then the previous version is kept as ``input.blend1``, byte
    for byte (the input is put back for the next example).
    """
    assert all(confined(a) or a.startswith(str(files.root)) for a in argv[1:] if "=" not in a), argv
    err, out = io.StringIO(), io.StringIO()
    capfd.readouterr()
    # In a sandbox folder: relative junk paths (``-o nan``) are written there.
    with contextlib.chdir(files.sandbox), contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
        code = main(argv)  # must not raise
    fd = capfd.readouterr()  # also what Blender's C code printed
    stderr = err.getvalue() + fd.err + fd.out
    assert code in EXIT_CODES, f"exit {code!r} for {argv!r}"
    assert "Traceback" not in stderr, f"{argv!r}:\n{stderr}"
    assert "internal error" not in stderr, f"{argv!r}:\n{stderr}"
    if not files.unchanged():
        assert "--in-place" in argv and code in (0, 1), f"the input file changed: {argv!r}"
        backup = files.input.with_name(files.input.name + "1")
        assert backup.read_bytes() == files.pristine, "--in-place did not keep the previous version"
        files.input.write_bytes(files.pristine)
        backup.unlink()
        _event("written in place")
    _event(f"exit {code}")  # the spread of outcomes: pytest --hypothesis-show-statistics
    return code, stderr


# ---------------------------------------------------------------------------- values
SPECIAL = (
    "", " ", "-", "--", "nan", "NaN", "-nan", "inf", "-inf", "1e308", "-1e308", "1e400", "5e-300", "0", "-0", "-1",
    "1", "2", "10", "0.5", "-0.5", "1e-9", "9" * 30, "-" + "9" * 30, "0x10", "1_000", "１２", "٣", "½", "é", "✈",
    "Drone", "Path", "Cam", "Dron", "Pth", "Drone*", "*", "?", "[", "[a-", "Path:+Z", "Cam:-Y", "Drone:Q", ":+Z",
    "+Z", "-Y", "X", "z", "AUTO", "0,0,1", "0,0,0", "1,2", "1,2,3,4", "nan,0,0", "inf,1,1", "a,b,c", "Ünïcødé ✈",
    "key=value", "sine:", ":", "=", ",", "a=1,a=2",
)
OBJECT_NAMES = ("Drone", "Path", "Cam", "Dron", "drone", "Drone*", "*", "C?m", "[PD]*", "Ghost", "", "Ünïcødé ✈")


def confined(text: str) -> bool:
    """Junk may become a file name (``-o``, ``--report`` write; the CSV flags read): it
    stays relative and inside the sandbox folder main runs in (see run_main)."""
    return not text.startswith(("/", "~")) and ".." not in text


def junk() -> st.SearchStrategy[str]:
    return st.one_of(
        st.sampled_from(SPECIAL),
        st.integers(-(10**25), 10**25).map(str),
        st.floats(allow_nan=True, allow_infinity=True).map(repr),
        st.text(st.characters(exclude_categories=("Cs",), exclude_characters="\x00"), max_size=12).filter(confined),
    )


def with_params(names: list[str], params: dict[str, list[str]]) -> st.SearchStrategy[str]:
    """``NAME[:k=v,...]`` texts from real names and parameter keys, values often bad."""
    values = st.one_of(st.sampled_from(("0", "1", "0.25", "0.8", "-1", "2", "1000", "true", "false")), junk())

    @st.composite
    def build(draw):
        name = draw(st.sampled_from(names))
        keys = draw(st.lists(st.sampled_from(params.get(name, []) + ["roll", "bogus", ""]), max_size=3))
        if not keys:
            return name
        return name + ":" + ",".join(f"{k}={draw(values)}" for k in keys)

    return build()


TIMINGS = with_params(
    timing_names() + ["backs-up", "Sine"],
    {"sine-cruise": ["k1", "k2"], "parabolic": ["t1", "t2"], **{n: ["overshoot"] for n in timing_names() if n.startswith("back-")},
     **{n: ["amplitude", "period"] for n in timing_names() if n.startswith("elastic-")}},
)
_COMMON = ["roll", "bank", "bank_limit", "bank_smooth", "gravity", "tilt", "roll_by"]
ORIENTATION_TEXTS = with_params(
    list(ORIENTATIONS) + ["spin"],
    {"tangent": _COMMON, "fixed-up": _COMMON, "frenet": ["roll", "tilt"], "rmf": _COMMON,
     "look-at": _COMMON + ["near", "along"], "look-ahead": _COMMON + ["ahead", "points", "spacing", "near"],
     "keys": _COMMON + ["interp", "by", "base", "blend", "relative"]},
)
FAMILIES = with_params(
    ["linear", "catmull-rom", "kochanek-bartels", "natural-cubic", "bspline", "parabolic", "lagrange", "hermite"],
    {"catmull-rom": ["parameterisation", "ends"], "kochanek-bartels": ["tension", "continuity", "bias"],
     "bspline": ["degree", "knots"], "natural-cubic": ["parameterisation"], "lagrange": ["parameterisation"]},
)
METHODS = with_params(
    ["average", "cubic", "box", "tent", "gaussian", "bspline", "median"],
    {m: ["passes", "width", "ends", "points", "degree"] for m in ("average", "cubic", "box", "tent", "gaussian", "bspline")},
)
PRESETS = ("constant-speed", "ease-in-out", "banked-flight", "camera-look-at", "camera-orbit", "camera-chase",
           "camera-fly-through", "camera-dolly-rail", "nope", "")
AXES = ("+X", "+Y", "+Z", "-X", "-Y", "-Z", "AUTO", "y", "Z", "+W", "")


def _numbers(lo: int, hi: int) -> st.SearchStrategy[str]:
    return st.integers(lo, hi).map(str)


def _speed() -> st.SearchStrategy[str]:
    # Not below 1e-300: the known OverflowError (see the module docstring).
    def known_bug(text: str) -> bool:
        try:
            v = float(text)
        except ValueError:
            return False
        return 0 < v < 1e-300

    return st.one_of(st.floats(1e-3, 1e4).map(repr), junk()).filter(lambda t: not known_bug(t))


def value_strategy(dest: str, files: Files, plausible: bool) -> st.SearchStrategy[str]:
    """Values for a flag's destination: what a user might type (right or wrong), or,
    unless ``plausible``, now and then junk."""
    existing, missing = files.existing, files.missing
    good = [str(files.root / "out" / "o.blend"), str(files.root / "out" / "sub" / "ö ✈.blend")]
    outputs = good * 4 + [str(files.root / "out"), str(files.input), str(files.root / "out" / "r.json"), ""]
    paths = st.sampled_from(existing + missing + [str(files.input), str(files.root), ""])
    specific: dict[str, st.SearchStrategy[str]] = {
        "output": st.sampled_from(outputs), "report": st.sampled_from(outputs),
        "path": st.sampled_from(("Path",) * 6 + OBJECT_NAMES), "objects": st.sampled_from(("Cam",) * 5 + OBJECT_NAMES),
        "fit_object": st.sampled_from(OBJECT_NAMES), "orientation_keys_object": st.sampled_from(OBJECT_NAMES),
        "source": st.sampled_from(OBJECT_NAMES), "name": st.sampled_from(OBJECT_NAMES + ("Path.smoothed", "New")),
        "look_at": st.sampled_from(("Drone", "Cam", "Path", "1,2,3", "0,0,0", "-1,5,2", "nan,0,0", "Ghost", "")),
        "up": st.sampled_from(("+Z", "-Y", "Z", "0,0.2,1", "0,0,0", "Drone", "Drone:+Z", "Path", "Cam:-X", "Ghost:+Q")),
        "spline": _numbers(-3, 3), "stroke": _numbers(-3, 3), "start": _numbers(-50, 50),
        "duration": _numbers(-5, 200), "arrive": _numbers(-50, 200), "frames": _numbers(-30, 60),
        "fit_control_points": _numbers(-2, 30), "fit_order": _numbers(0, 8), "speed": _speed(),
        "timing": TIMINGS, "orientation": ORIENTATION_TEXTS, "family": FAMILIES, "method": METHODS,
        "preset": st.sampled_from(PRESETS), "forward_axis": st.sampled_from(AXES), "up_axis": st.sampled_from(AXES),
        "rotation": st.sampled_from(("quaternion", "euler", "matrix", "")),
        "interpolation": st.sampled_from(("bezier", "linear", "constant")),
        "curve": st.sampled_from(("bezier", "poly", "nurbs")),
        "csv": st.sampled_from([str(files.root / "data" / "points.csv"), str(files.root / "data" / "track.csv")]
                               + existing + missing),
        **{k: paths for k in ("timing_keys", "velocity_keys", "fit_positions", "roll_keys", "orientation_keys", "spec")},
    }
    base = specific.get(dest)
    if base is None:
        return junk()
    return base if plausible else st.one_of(base, base, base, junk())


def flag_actions(command: str) -> list[argparse.Action]:
    """The optional flags of a subcommand, as build_parser defines them."""
    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return [a for a in sub.choices[command]._actions if a.option_strings and a.dest != "help"]


@st.composite
def argv_for(draw, command: str, files: Files, actions: list[argparse.Action]) -> list[str]:
    # Half the examples are what a user might type (right or wrong); the others add junk.
    plausible = draw(st.booleans())
    event("plausible" if plausible else "with junk")
    argv = [command]
    if draw(st.integers(0, 9)) < 9:  # usually the input, sometimes another file or nothing
        argv.append(draw(st.sampled_from([str(files.input)] * 6 + files.existing[:2] + files.missing[:1] + [""])))
    # The flags a command needs, usually; then any others.
    by_dest = {a.dest: a for a in actions}
    core = {"bake": (("output", 9), ("path", 8), ("objects", 9)), "smooth": (("output", 9),)}
    chosen = [by_dest[dest] for dest, tenths in core.get(command, ()) if draw(st.integers(0, 9)) < tenths]
    if command == "smooth":
        what = draw(st.sampled_from(("source", "source", "csv", "")))
        chosen += [by_dest[what]] if what else []
    extra = [a for a in actions if a.dest != "in_place" or draw(st.integers(0, 3)) == 3]  # --in-place: now and then
    chosen += draw(st.lists(st.sampled_from(extra), max_size=3 if plausible else 6))
    chosen = draw(st.permutations(chosen))
    for action in chosen:
        flag = draw(st.sampled_from(action.option_strings))
        if action.nargs == 0:
            argv.append(flag)
            continue
        count = action.nargs if isinstance(action.nargs, int) else 1
        values = [draw(value_strategy(action.dest, files, plausible)) for _ in range(count)]
        # FLAG=VALUE now and then -- but not FLAG=--, a known bug (see the module docstring)
        if count == 1 and values[0] != "--" and draw(st.booleans()) and draw(st.booleans()):
            argv.append(f"{flag}={values[0]}")
        else:
            argv.extend([flag, *values])
    if not plausible and draw(st.integers(0, 7)) == 7:  # a stray token somewhere after the command
        argv.insert(draw(st.integers(1, len(argv))), draw(junk()))
    return argv


# ---------------------------------------------------------------------------- TOML
FIELDS = list(BakeOptions.field_names())


def toml_string(text: str) -> str:
    return json.dumps(text, ensure_ascii=False)  # a TOML basic string (a raw DEL makes it invalid: fine too)


def toml_number(x: float) -> str:
    if math.isnan(x):
        return "nan"
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return repr(x)


def toml_values(files: Files) -> st.SearchStrategy[str]:
    def is_known_bug(text: str) -> bool:  # speed below 1e-300, see the module docstring
        try:
            v = float(text)
        except ValueError:
            return False
        return 0 < v < 1e-300

    scalars = st.one_of(
        st.sampled_from(OBJECT_NAMES + ("sine", "constant", "rmf:bank=1", "look-at", "keys", "+Z", "AUTO", "quaternion",
                                        "euler", "bezier", "linear", "catmull-rom", "timing.csv", "roll.csv", "quat.csv",
                                        "missing.csv", "ease-in-out", "camera-look-at")).map(toml_string),
        TIMINGS.map(toml_string), ORIENTATION_TEXTS.map(toml_string), junk().map(toml_string),
        st.integers(-(2**63), 2**63 - 1).map(str), st.integers(-3, 60).map(str),
        st.floats(allow_nan=True, allow_infinity=True).map(toml_number).filter(lambda t: not is_known_bug(t)),
        st.sampled_from(("true", "false", "1979-05-27", "07:32:00", "1979-05-27T07:32:00Z")),
    )
    return st.recursive(
        scalars,
        lambda inner: st.one_of(
            st.lists(inner, max_size=5).map(lambda xs: "[" + ", ".join(xs) + "]"),
            st.dictionaries(st.sampled_from(FIELDS + ["x", "name"]), inner, max_size=3).map(
                lambda d: "{" + ", ".join(f"{k} = {v}" for k, v in d.items()) + "}"
            ),
        ),
        max_leaves=8,
    )


def key_values(key: str, files: Files, plausible: bool = False) -> st.SearchStrategy[str]:
    """Values that mean something for a shot-file key (as TOML), else any value."""
    q = toml_string
    meaningful = {
        "path": st.sampled_from(('"Path"', '"Cam"', '"Pth"')),
        "spline": st.sampled_from(("0", "1", "-1")),
        "frames": st.sampled_from(("[1, 20]", "[-10, 10]", "[5, 5]", "[20, 1]", "[1, 2000000]")),
        "timing": TIMINGS.map(q), "orientation": ORIENTATION_TEXTS.map(q), "family": FAMILIES.map(q),
        "look_at": st.sampled_from(('"Drone"', '"Path"', '"Cam"', "[1, 2, 3]", "[0, 0, 0]", '"Dron"')),
        "up": st.sampled_from(('"+Z"', '"Drone"', '"Drone:+Z"', '"Path"', "[0, 0.2, 1]", "[0, 0, 0]")),
        "roll_keys": st.sampled_from(("[[0, 0], [1, 30]]", '"roll.csv"', '"bad.csv"', "[[1, 0], [0, 30]]", "[]")),
        "orientation_keys": st.sampled_from(('"quat.csv"', '"euler.csv"', "[[1, 0, 0, 0], [20, 0, 0, 90]]",
                                             "[[1, 0, 0, 0, 0], [20, 1, 0, 0, 0]]", '"missing.csv"')),
        "orientation_keys_object": st.sampled_from(('"Drone"', '"Cam"', '"Ghost"')),
        "rotation": st.sampled_from(('"quaternion"', '"euler"', '"matrix"')),
        "interpolation": st.sampled_from(('"bezier"', '"linear"', '"constant"')),
        "replace": st.sampled_from(("true", "false", '"yes"')),
        "join_splines": st.sampled_from(("true", "false")),
        "path_points": st.sampled_from(("[[0, 0, 0], [4, 2, 1], [9, 0, 3]]", "[[0, 0, 0], [0, 0, 0]]",
                                        "[[0, 0, 0], [1, 2]]", '"points.csv"')),
        "timing_keys": st.sampled_from(('"timing.csv"', "[[0, 0], [0.5, 0.7], [1, 1]]", "[[0, 0]]", '"bad.csv"')),
        "velocity_keys": st.sampled_from(('"velocity.csv"', "[[0, 0], [0.5, 1], [1, 0]]", "[[0, 0], [1, 0]]")),
        "fit_positions": st.sampled_from(('"track.csv"', "[[0, 0, 0, 0], [1, 1, 0, 0]]", '"empty.csv"')),
        "fit_object": st.sampled_from(('"Drone"', '"Cam"')),
        "fit_control_points": st.sampled_from(("0", "4", "6", "100")),
        "fit_order": st.sampled_from(("2", "4", "1", "9")),
        "start": st.sampled_from(("1", "-5", "10")),
        "duration": st.sampled_from(("10", "0", "48")),
        "arrive": st.sampled_from(("20", "1", "-3")),
        "speed": st.sampled_from(("2.5", "0", "-1", "1e-9", "1e300", "nan", "inf")),
        "forward_axis": st.sampled_from(('"+X"', '"-Z"', '"AUTO"', '"+W"', '""')),  # canonical: see the docstring
        "up_axis": st.sampled_from(('"+Y"', '"+Z"', '"AUTO"', '"+W"')),
        "objects": st.sampled_from(('["Cam"]', '"Cam"', '["Drone"]', '["Cam", "Drone"]', '["C*"]', '["Ghost"]', "[]")),
        "preset": st.sampled_from(tuple(q(p) for p in PRESETS) + ("5",)),
    }.get(key)
    if key in ("forward_axis", "up_axis"):
        return meaningful  # type: ignore[return-value]
    anything = toml_values(files)
    if meaningful is None:
        return anything
    return meaningful if plausible else st.one_of(meaningful, meaningful, meaningful, anything)


#: Keys a plausible shot file sets (the others need more set up: fits, keys, points).
PLAUSIBLE_KEYS = ("path", "spline", "frames", "timing", "orientation", "look_at", "up", "forward_axis", "up_axis",
                  "roll_keys", "rotation", "interpolation", "replace", "start", "duration", "arrive", "speed")


@st.composite
def spec_text(draw, files: Files) -> str:
    """A shot file: a valid skeleton with random keys and values, or garbage."""
    kind = draw(st.sampled_from(("skeleton", "skeleton", "skeleton", "skeleton", "skeleton", "skeleton", "garbage",
                                 "truncated")))
    if kind == "garbage":
        return draw(st.text(st.characters(exclude_categories=("Cs",)), max_size=80))
    plausible = draw(st.booleans())
    event("plausible" if plausible else "with junk")
    fields = [f for f in FIELDS if not plausible or f in PLAUSIBLE_KEYS]
    keys = st.sampled_from(fields + ["preset", "preset"] + ([] if plausible else ["timming", "look_att", "", "x.y"]))
    lines = []
    if draw(st.booleans()):
        lines.append("[defaults]")
        for key in draw(st.lists(st.sampled_from(fields + ([] if plausible else ["objects", "paht"])), max_size=3, unique=True)):
            lines.append(f"{key} = {draw(key_values(key, files, plausible))}")
    for _ in range(draw(st.integers(1, 3))):
        lines.append("[[bake]]")
        table: dict[str, str] = {}
        for key, tenths in (("objects", 9), ("path", 7), ("frames", 5)):
            if draw(st.integers(0, 9)) < tenths:
                table[key] = draw(key_values(key, files, plausible))
        for key in draw(st.lists(keys, max_size=2 if plausible else 4, unique=True)):
            table[key] = draw(key_values(key, files, plausible))
        lines.extend(f"{k} = {v}" if k else f"= {v}" for k, v in table.items())
    text = "\n".join(lines) + "\n"
    if kind == "truncated":
        text = text[: draw(st.integers(0, len(text)))]
    return text


# ---------------------------------------------------------------------------- the tests
@fuzz(EXAMPLES["bake"])
@given(data=st.data())
def test_bake_flags_never_crash(files, capfd, data):
    argv = data.draw(argv_for("bake", files, flag_actions("bake")), label="argv")
    run_main(argv, files, capfd)


@fuzz(EXAMPLES["spec"])
@given(data=st.data())
def test_spec_files_never_crash(files, capfd, data):
    spec = files.root / "data" / "fuzz.toml"
    text = data.draw(spec_text(files), label="spec")
    spec.write_text(text, encoding="utf-8")
    out = str(files.root / "out" / data.draw(st.sampled_from(("spec.blend", "ö ✈.blend")), label="out"))
    argv = ["bake", str(files.input), "-o", out, "--spec", str(spec)]
    if data.draw(st.booleans(), label="report"):
        argv += ["--report", str(files.root / "out" / "report.json")]
    if data.draw(st.integers(0, 5), label="clash") == 5:
        argv += data.draw(st.sampled_from((["--object", "Cam"], ["--replace"], ["--timing", "sine"])), label="flag")
    code, stderr = run_main(argv, files, capfd)
    if code == 2:
        assert "pathglide: error:" in stderr or "usage:" in stderr, stderr


@fuzz(EXAMPLES["smooth"])
@given(data=st.data())
def test_smooth_flags_never_crash(files, capfd, data):
    argv = data.draw(argv_for("smooth", files, flag_actions("smooth")), label="argv")
    run_main(argv, files, capfd)


@fuzz(EXAMPLES["tokens"])
@given(data=st.data())
def test_random_tokens_never_crash(files, capfd, data):
    """Any tokens at all: subcommands, flags of the wrong subcommand, --help, --version."""
    every_flag = sorted({f for c in ("bake", "smooth") for a in flag_actions(c) for f in a.option_strings})
    token = st.one_of(
        st.sampled_from(["bake", "smooth", "presets", "frobnicate", "--version", "-h", "--help", str(files.input),
                         *every_flag]),
        junk(),
    )
    first = st.one_of(st.sampled_from(("bake", "smooth", "presets")), token)
    argv = data.draw(st.tuples(first, st.lists(token, max_size=7)).map(lambda t: [t[0], *t[1]]), label="argv")
    code, _ = run_main(argv, files, capfd)
    if argv[:1] == ["presets"] and len(argv) == 1:
        assert code == 0


def test_the_fuzzed_flags_are_the_parsers_flags():
    bake = {f for a in flag_actions("bake") for f in a.option_strings}
    smooth = {f for a in flag_actions("smooth") for f in a.option_strings}
    assert {"--path", "--object", "--frames", "--timing", "--orientation", "--spec", "--report", "--look-at", "--up",
            "--timing-keys", "--roll-keys", "--orientation-keys", "--speed", "--replace"} <= bake
    assert {"--source", "--csv", "--method", "--frames", "--curve", "--rebake"} <= smooth


# ---------------------------------------------------------------------------- known bugs, replayed
@pytest.mark.parametrize(
    "args, spec",
    [
        pytest.param(["--path", "Path", "--object", "Cam", "--speed", "5e-324"], None, id="speed-5e-324"),
        pytest.param([], '[[bake]]\nobjects = ["Cam"]\npath = "Path"\nforward_axis = "y"\n', id="spec-forward-axis-y"),
        *[pytest.param(args, None, id=args[-1])
          for args in (["--path", "Path", "--object", "Cam", "--report=--"],
                       ["--path", "Path", "--object", "Cam", "--timing-keys=--"],
                       ["--path", "Path", "--object", "Cam", "--preset=--"],
                       ["--spec=--"])],
    ],
)
def test_known_bugs_left_out_of_the_fuzz(files, capfd, args, spec):
    argv = ["bake", str(files.input), "-o", str(files.root / "out" / "o.blend"), *args]
    if spec is not None:
        path = files.root / "data" / "known.toml"
        path.write_text(spec, encoding="utf-8")
        argv += ["--spec", str(path)]
    run_main(argv, files, capfd)


def test_known_bug_output_given_as_double_dash(files, capfd):
    run_main(["bake", str(files.input), "--output=--", "--path", "Path", "--object", "Cam"], files, capfd)


def test_known_bug_smooth_source_given_as_double_dash(files, capfd):
    run_main(["smooth", str(files.input), "-o", str(files.root / "out" / "o.blend"), "--source=--"], files, capfd)
