"""The command line: ``pathglide ...`` and ``blender -b -c pathglide ...``.

The same :func:`main` runs in both: as the ``pathglide`` console command of a Python
environment with the ``bpy`` wheel, and as a Blender command-line subcommand
registered by the extension.  Exit codes: 0 success, 1 a bake failed (stderr names
the object and the reason), 2 bad usage.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import NoReturn

from ..core.errors import PathglideError
from ..core.files import atomic_path, write_text_atomic
from ..core.orientation import METHODS as ORIENTATIONS
from ..core.requests.options import AXIS_CHOICES, INTERPOLATIONS, ROTATION_FORMATS, BakeOptions
from ..core.requests.report import BakeReport
from ..core.requests.shot import load_shot
from ..core.requests.tables import read_orientation_keys, read_table
from ..core.version import __version__

PROG = "pathglide"
EXIT_OK, EXIT_FAILED, EXIT_USAGE = 0, 1, 2


class _UsageError(Exception):
    """Bad usage: exit code 2."""


class _Parser(argparse.ArgumentParser):
    """argparse that raises instead of exiting, so Blender's process is not killed.

    Abbreviated flags are off: ``--up`` must not quietly stand for ``--up-axis``.
    """

    def __init__(self, *args: object, **kwargs: object) -> None:
        kwargs.setdefault("allow_abbrev", False)
        super().__init__(*args, **kwargs)  # type: ignore[arg-type]

    def error(self, message: str) -> NoReturn:
        raise _UsageError(f"{self.prog}: error: {message}\n(run '{self.prog} --help' for usage)")

    def exit(self, status: int = 0, message: str | None = None) -> NoReturn:
        if message:
            sys.stderr.write(message)
        raise SystemExit(status)


def _name_or_point(text: str) -> str | tuple[float, float, float]:
    """``"Target"`` (or ``"+Z"``, ``"Empty:+Z"``) is kept as text; ``"1,2,3"`` is a point."""
    parts = text.split(",")
    if len(parts) == 3:
        try:
            return tuple(float(p) for p in parts)  # type: ignore[return-value]
        except ValueError:
            pass
    return text


def _output_arguments(parser: argparse.ArgumentParser) -> None:
    out = parser.add_mutually_exclusive_group(required=True)
    out.add_argument("-o", "--output", metavar="OUTPUT.blend", help="file to write (the input is never modified)")
    out.add_argument(
        "--in-place", action="store_true",
        help="write the result over the input file instead (atomically; the previous version is kept as INPUT.blend1)",
    )


def build_parser() -> argparse.ArgumentParser:
    """The argument parser (also used to document the command line)."""
    parser = _Parser(
        prog=PROG,
        description="Pathglide: bake objects and cameras along curves, exactly and fast.",
        epilog="Run 'pathglide bake --help' or 'pathglide smooth --help' for their options.",
    )
    parser.add_argument("--version", action="version", version=f"{PROG} {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)

    bake = sub.add_parser(
        "bake",
        help="bake objects along a path into a new .blend file",
        description="Bake objects along a curve as keyframes. The input file is never modified.",
    )
    bake.add_argument("input", metavar="INPUT.blend", help="file to read (never modified)")
    _output_arguments(bake)
    bake.add_argument("--path", metavar="NAME", help="curve object to follow")
    bake.add_argument(
        "--object", metavar="NAME", action="append", dest="objects", default=[],
        help="object to bake (repeatable; globs such as 'Drone*' match the scene's objects)",
    )
    bake.add_argument("--spline", metavar="N", type=int, help="spline index of the path (default: the first)")
    bake.add_argument("--join-splines", action="store_true", help="follow all splines of the path in order")
    bake.add_argument(
        "--family", metavar="NAME[:k=v,...]",
        help="how a mesh path's vertices become a curve: linear (default), catmull-rom, natural-cubic, ...",
    )
    bake.add_argument("--frames", metavar=("START", "END"), type=int, nargs=2, help="frame range (default: the scene's)")
    bake.add_argument(
        "--timing", metavar="NAME[:k=v,...]",
        help="distance-time function or timing preset: constant, sine, sine-cruise:k1=0.2,k2=0.8, parabolic, cubic, "
        "quad-in-out, back-out:overshoot=2, ... (default: sine)",
    )
    bake.add_argument("--timing-keys", metavar="KEYS.csv", help="timing keys t,s[,v[,a]] (normalised) from a CSV file")
    bake.add_argument("--velocity-keys", metavar="KEYS.csv", help="a velocity sketch t,v from a CSV file")
    bake.add_argument("--start", type=int, metavar="FRAME", help="first frame, with --duration, --arrive or --speed")
    bake.add_argument("--duration", type=int, metavar="FRAMES", help="length of the bake in frames")
    bake.add_argument("--arrive", type=int, metavar="FRAME", help="frame at which the object arrives")
    bake.add_argument("--speed", type=float, metavar="UNITS/S", help="average speed; the end frame follows")
    bake.add_argument(
        "--fit-positions", metavar="TRACK.csv",
        help="fit a path and its timing to timed positions t,x,y,z (seconds, world space) instead of --path",
    )
    bake.add_argument("--fit-object", metavar="NAME", help="fit to an animated object's positions at its location keys")
    bake.add_argument("--fit-control-points", type=int, default=0, metavar="N", help="control points of the fit (default: from the data)")
    bake.add_argument("--fit-order", type=int, default=4, metavar="K", help="B-spline order of the fit (default: 4, cubic)")
    bake.add_argument(
        "--orientation", metavar="NAME[:k=v,...]",
        help=f"{', '.join(ORIENTATIONS)} (default: tangent, or look-at with --look-at); "
        "parameters roll, bank, bank_limit, bank_smooth, tilt, ahead, points, ... (see docs/orientation.md)",
    )
    bake.add_argument("--look-at", metavar="NAME|X,Y,Z", type=_name_or_point, help="centre of interest: object, point, or curve (with along=true)")
    bake.add_argument(
        "--up", metavar="AXIS|X,Y,Z|NAME|NAME:AXIS", type=_name_or_point,
        help="up reference: world axis, direction, object (up towards it; a curve: U(s)), or an object's axis",
    )
    bake.add_argument("--forward-axis", choices=AXIS_CHOICES, metavar="AXIS", help="local forward axis (+X ... -Z, AUTO)")
    bake.add_argument("--up-axis", choices=AXIS_CHOICES, metavar="AXIS", help="local up axis (+X ... -Z, AUTO)")
    bake.add_argument("--roll-keys", metavar="KEYS.csv", help="roll keys x,degrees (x: normalised time or distance)")
    bake.add_argument("--orientation-keys", metavar="KEYS.csv", help="orientation keys at,w,x,y,z or at,rx,ry,rz (degrees)")
    bake.add_argument("--orientation-keys-from", metavar="NAME", dest="orientation_keys_object",
                      help="take orientation keys from an object's keyed rotation")
    bake.add_argument("--rotation", choices=ROTATION_FORMATS, help="rotation channels (default: quaternion)")
    bake.add_argument("--interpolation", choices=INTERPOLATIONS, help="key interpolation (default: bezier)")
    bake.add_argument("--replace", action="store_true", help="overwrite existing keys in the baked range")
    bake.add_argument("--preset", metavar="NAME", help="start from a motion preset (see 'pathglide presets')")
    bake.add_argument("--spec", metavar="SHOT.toml", help="bake every [[bake]] of a TOML shot file")
    bake.add_argument("--report", metavar="REPORT.json", help="write a JSON report per object")
    bake.add_argument(
        "--fail-fast", action="store_true",
        help="stop at the first object that cannot be baked and write nothing (default: bake the others, exit 1)",
    )
    bake.set_defaults(func=_cmd_bake)

    smooth = sub.add_parser(
        "smooth",
        help="smooth a measured path into a new curve, saved in a new .blend file",
        description="Smooth a mesh chain, a curve's points, a grease pencil stroke, an object's motion or a CSV "
        "of points into a new curve object. The input file is never modified.",
        epilog="Methods: average, cubic, box, tent, gaussian, bspline; parameters passes, width (sample steps), "
        "ends (clamp, reflect, extrapolate; keep, extrapolate, follow for cubic), points, degree. Example: --method gaussian:width=8",
    )
    smooth.add_argument("input", metavar="INPUT.blend", help="file to read (never modified)")
    _output_arguments(smooth)
    what = smooth.add_mutually_exclusive_group(required=True)
    what.add_argument("--source", metavar="NAME", help="object to smooth (mesh, curve, Curves, grease pencil, or animated object)")
    what.add_argument("--csv", metavar="POINTS.csv", help="points x,y,z or t,x,y,z (world space) instead of an object")
    smooth.add_argument("--method", metavar="NAME[:k=v,...]", default="average", help="smoothing method (default: average)")
    smooth.add_argument("--spline", metavar="N", type=int, help="spline of a curve object (default: the first)")
    smooth.add_argument("--stroke", metavar="N", type=int, help="stroke of a grease pencil's active layer (default: the last)")
    smooth.add_argument("--animation", action="store_true", help="smooth the object's motion, not its points")
    smooth.add_argument("--frames", metavar=("START", "END"), type=int, nargs=2, help="frame range of the motion")
    smooth.add_argument("--curve", choices=("bezier", "poly"), default="bezier", help="spline kind of the new curve")
    smooth.add_argument("--name", metavar="NAME", help="name of the new curve (default: SOURCE.smoothed)")
    smooth.add_argument("--rebake", action="store_true", help="also add a copy of the animated object that follows the smoothed motion")
    smooth.add_argument("--report", metavar="REPORT.json", help="write what was done as JSON")
    smooth.set_defaults(func=_cmd_smooth)

    presets = sub.add_parser("presets", help="list the motion presets", description="List the motion presets.")
    presets.set_defaults(func=_cmd_presets)
    return parser


#: Flags whose values may start with "-" (axes such as -Z, points such as -1,2,3).
_SIGNED_VALUE_FLAGS = ("--up", "--look-at", "--forward-axis", "--up-axis")


def _join_signed_values(args: list[str]) -> list[str]:
    """``--up -Y`` as ``--up=-Y``: argparse would take ``-Y`` for a flag."""
    out: list[str] = []
    i = 0
    while i < len(args):
        a = args[i]
        if a in _SIGNED_VALUE_FLAGS and i + 1 < len(args) and args[i + 1].startswith("-") and not args[i + 1].startswith("--"):
            out.append(f"{a}={args[i + 1]}")
            i += 2
            continue
        out.append(a)
        i += 1
    return out


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit code (never raises for bad input)."""
    args_list = _join_signed_values(list(sys.argv[1:] if argv is None else argv))
    parser = build_parser()
    try:
        args = parser.parse_args(args_list)
    except _UsageError as exc:
        print(exc, file=sys.stderr)
        return EXIT_USAGE
    except SystemExit as exc:  # --help, --version
        return int(exc.code or 0)
    if args.command is None:
        parser.print_help(sys.stderr)
        return EXIT_USAGE
    # Python 3.11's argparse turns "--flag=--" into an empty list; every flag here takes
    # one value (or a fixed number), so an empty list is always a missing value.
    empty = [k for k, v in vars(args).items() if isinstance(v, list) and not v and k != "objects"]
    if empty:
        print(f"{PROG}: error: --{empty[0].replace('_', '-')} needs a value", file=sys.stderr)
        return EXIT_USAGE
    try:
        return int(args.func(args))
    except _UsageError as exc:
        print(f"{PROG}: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except PathglideError as exc:
        print(f"{PROG}: error: {exc}", file=sys.stderr)
        return EXIT_FAILED
    except Exception as exc:  # noqa: BLE001 - the command line must answer with a message
        if os.environ.get("PATHGLIDE_DEBUG"):
            raise
        print(
            f"{PROG}: internal error: {type(exc).__name__}: {exc}\n"
            "(this is a bug in Pathglide; rerun with PATHGLIDE_DEBUG=1 for the traceback and report it)",
            file=sys.stderr,
        )
        return EXIT_FAILED


def console_main() -> None:
    """Entry point of the ``pathglide`` console command."""
    sys.exit(main())


# ---------------------------------------------------------------------------- presets
def _cmd_presets(args: argparse.Namespace) -> int:
    import bpy  # noqa: F401  (the user preset folder lives in Blender's configuration)

    from .settings.presets import all_presets, user_preset_dir

    try:
        presets = all_presets()
    except PathglideError as exc:
        print(f"{PROG}: error: {exc}", file=sys.stderr)
        return EXIT_FAILED
    width = max((len(n) for n in presets), default=4)
    for name, preset in sorted(presets.items()):
        kind = "user" if preset.is_user else "factory"
        settings = ", ".join(f"{k}={v}" for k, v in preset.values.items())
        print(f"{name:<{width}}  {kind:<7}  {preset.description}  [{settings}]")
    print(f"\nUser presets are read from {user_preset_dir()}")
    return EXIT_OK


# ---------------------------------------------------------------------------- bake
_BAKE_FLAGS = ("path", "spline", "frames", "timing", "orientation", "look_at", "up", "forward_axis", "up_axis",
               "roll_keys", "orientation_keys", "orientation_keys_object",
               "rotation", "interpolation", "family", "preset", "start", "duration", "arrive", "speed",
               "timing_keys", "velocity_keys", "fit_positions", "fit_object")


def _options_from_args(args: argparse.Namespace, presets: dict) -> BakeOptions:
    """Bake flags as options; a --preset gives the values the flags leave out."""
    values = {k: getattr(args, k) for k in _BAKE_FLAGS if k != "preset" and getattr(args, k) is not None}
    if "frames" in values:
        values["frames"] = tuple(values["frames"])
    try:
        for key, columns, required in (
            ("timing_keys", ("t", "s", "v", "a"), 2), ("velocity_keys", ("t", "v"), 2), ("fit_positions", ("t", "x", "y", "z"), 4),
            ("roll_keys", ("x", "degrees"), 2),
        ):
            if key in values:
                values[key] = tuple(tuple(r) for r in read_table(values[key], columns, required).tolist())
        if "orientation_keys" in values:
            values["orientation_keys"] = tuple(read_orientation_keys(values["orientation_keys"]))
    except PathglideError as exc:
        raise _UsageError(str(exc)) from None
    if args.fit_positions is not None or args.fit_object is not None:
        values["fit_control_points"], values["fit_order"] = args.fit_control_points, args.fit_order
    if args.replace:
        values["replace"] = True
    if args.join_splines:
        values["join_splines"] = True
    if args.preset is not None:
        if args.preset not in presets:
            known = ", ".join(sorted(presets)) or "none"
            raise _UsageError(f"unknown preset {args.preset!r} (presets: {known})")
        values = {**presets[args.preset].values, **values}
    try:
        return BakeOptions.from_mapping(values, "command line")
    except PathglideError as exc:
        raise _UsageError(str(exc)) from None


def _requests(args: argparse.Namespace) -> list:
    from .bake import BakeRequest
    from .settings.presets import all_presets

    presets = all_presets()
    if args.spec is not None:
        clash = [f"--{k.replace('_', '-')}" for k in _BAKE_FLAGS if getattr(args, k) is not None]
        if args.objects:
            clash.insert(0, "--object")
        if args.replace:
            clash.append("--replace")
        if args.join_splines:
            clash.append("--join-splines")
        if clash:
            raise _UsageError(f"--spec describes the whole bake; drop {', '.join(clash)} or move them into the spec")
        if not Path(args.spec).is_file():
            raise _UsageError(f"the spec file {args.spec!r} does not exist")
        try:
            entries = load_shot(args.spec, presets)
        except PathglideError as exc:
            raise _UsageError(str(exc)) from None
        return [BakeRequest(list(e.objects), e.options, e.where) for e in entries]
    if not args.objects:
        raise _UsageError("name the objects to bake with --object NAME (or use --spec)")
    if args.path is None and args.fit_positions is None and args.fit_object is None:
        raise _UsageError("name the curve to follow with --path NAME (or use --fit-positions, --fit-object or --spec)")
    return [BakeRequest(list(args.objects), _options_from_args(args, presets))]


def _print_report(report: BakeReport) -> None:
    for entry in report.objects:
        for text in entry.info:
            print(f"{PROG}: {entry.object}: {text}", file=sys.stderr)
        for text in entry.warnings:
            print(f"{PROG}: warning: {entry.object}: {text}", file=sys.stderr)
        if entry.status != "baked":
            print(f"{PROG}: error: {entry.object}: {entry.error}", file=sys.stderr)


def _cmd_bake(args: argparse.Namespace) -> int:
    src, dst = _check_files(args, spec=Path(args.spec) if args.spec else None)

    from .bake import BakeError, bake
    from .registration import ensure_registered, unregister_classes

    registered_here = ensure_registered()
    try:
        requests = _requests(args)
        if not _open_input(src):
            return EXIT_FAILED
        try:
            report = bake(requests, keep_going=not args.fail_fast)
        except BakeError as exc:  # --fail-fast: one failure, nothing written
            report = exc.report
            for entry in report.objects:
                if entry.error is None:
                    entry.status = "failed"
                    entry.error = "not baked: another object failed and --fail-fast was given"
        _print_report(report)
        baked = [o for o in report.objects if o.status == "baked"]
        if baked:
            failure = _save_output(dst, backup=args.in_place)
            if failure is not None:
                for entry in baked:
                    entry.status, entry.error = "failed", f"the output file could not be written: {failure}"
                baked = []
        if args.report and not _write_report(args.report, _report_dict(report, src, dst, bool(baked))):
            return EXIT_FAILED
        if baked:
            frames = sorted({o.frames_written for o in baked})
            print(f"Baked {len(baked)} object(s) ({'/'.join(map(str, frames))} frames) into {dst}")
        return EXIT_OK if report.ok else EXIT_FAILED
    finally:
        if registered_here:
            unregister_classes()


# ---------------------------------------------------------------------------- smooth
def _cmd_smooth(args: argparse.Namespace) -> int:
    from ..core.smoothing import SmoothingOptions

    src, dst = _check_files(args)
    if args.csv is not None and (args.spline is not None or args.stroke is not None or args.animation or args.frames or args.rebake):
        raise _UsageError("--spline, --stroke, --animation, --frames and --rebake need --source, not --csv")
    try:
        options = SmoothingOptions.from_text(args.method)
    except PathglideError as exc:
        raise _UsageError(f"--method: {exc}") from None

    import bpy

    from .bake import find_object
    from .bake.smooth import smooth
    from .registration import ensure_registered, unregister_classes
    from .scene.measured import csv_source, read_source

    registered_here = ensure_registered()
    try:
        source = csv_source(args.csv) if args.csv is not None else None
        if not _open_input(src):
            return EXIT_FAILED
        scene = bpy.context.scene
        if source is None:
            obj = find_object(args.source, "source")
            source = read_source(obj, spline=args.spline, stroke=args.stroke, animation=True if args.animation else None,
                                 frames=tuple(args.frames) if args.frames else None, scene=scene)
        result = smooth(source, options, curve=args.curve, name=args.name, rebake=args.rebake, scene=scene)
        for m in result.messages:
            print(f"{PROG}: {'warning: ' if m.level == 'WARNING' else ''}{m.text}", file=sys.stderr)
        if _save_output(dst, backup=args.in_place) is not None:
            return EXIT_FAILED
        if args.report and not _write_report(args.report, {**result.to_dict(), "input": str(src), "output": str(dst)}):
            return EXIT_FAILED
        print(f"Smoothed {len(result.smoothed.points)} points into {result.curve.name!r} in {dst} "
              f"(moved at most {result.smoothed.max_moved:.4g}, RMS {result.smoothed.rms_moved:.4g})")
        return EXIT_OK
    finally:
        if registered_here:
            unregister_classes()


# ---------------------------------------------------------------------------- files
def _check_files(args: argparse.Namespace, spec: Path | None = None) -> tuple[Path, Path]:
    """The input and output of a command that reads one .blend and writes another,
    checked before Blender opens anything: the input exists and is never the output,
    the output and the report (``args.report``) can be written and overwrite nothing
    the command reads."""
    # Absolute paths: Blender resolves a relative path against the folder it started
    # in, Python against the current one; they differ when a script changed folder.
    src = Path(args.input).absolute()
    dst = src if args.in_place else Path(args.output).absolute()
    if args.report is not None:
        args.report = str(Path(args.report).absolute())
    if not src.is_file():
        raise _UsageError(f"the input file {str(src)!r} does not exist")
    if not args.in_place and _same_file(src, dst):
        raise _UsageError(
            "the output must be a different file from the input (the input is never modified; "
            "--in-place writes over it on purpose)"
        )
    _check_writable(dst, "output")
    if args.report is not None:
        for other, what in ((src, "input"), (dst, "output"), (spec, "spec")):
            if other is not None and _same_file(Path(args.report), other):
                raise _UsageError(f"the report must be a different file from the {what}")
        _check_writable(Path(args.report), "report")
    return src, dst


def _open_input(src: Path) -> bool:
    """Open the input .blend; False (the reason on stderr) when Blender cannot."""
    import bpy

    try:
        bpy.ops.wm.open_mainfile(filepath=str(src), load_ui=False)
    except RuntimeError as exc:
        print(f"{PROG}: error: cannot open {str(src)!r}: {str(exc).strip()}", file=sys.stderr)
        return False
    return True


def _save_output(dst: Path, backup: bool = False) -> str | None:
    """Save a copy of the open file to ``dst`` atomically; the reason it failed, or None.

    With ``backup`` (``--in-place``) the file being replaced is first copied to
    ``dst.blend1``, Blender's own name for the previous version.
    """
    import bpy

    try:
        with atomic_path(dst) as tmp:
            bpy.ops.wm.save_as_mainfile(filepath=str(tmp), copy=True, check_existing=False)
            if backup and dst.exists():
                with atomic_path(dst.with_name(dst.name + "1")) as previous:
                    shutil.copy2(dst, previous)
    except (OSError, RuntimeError) as exc:
        print(f"{PROG}: error: cannot write {str(dst)!r}: {str(exc).strip()}", file=sys.stderr)
        return str(exc)
    return None


def _write_report(path: str, data: dict) -> bool:
    """Write a JSON report atomically; False (the reason on stderr) when it cannot be."""
    try:
        write_text_atomic(path, json.dumps(data, indent=2) + "\n")
    except OSError as exc:
        print(f"{PROG}: error: cannot write the report {path!r}: {exc}", file=sys.stderr)
        return False
    return True


def _check_writable(path: Path, what: str) -> None:
    if path.is_dir():
        raise _UsageError(f"the {what} {str(path)!r} is a folder; give a file name")
    folder = path.parent if str(path.parent) else Path(".")
    if folder.exists() and not os.access(folder, os.W_OK | os.X_OK):
        raise _UsageError(f"the {what} folder {str(folder)!r} is not writable")


def _same_file(a: Path, b: Path) -> bool:
    return a.resolve() == b.resolve() or (a.exists() and b.exists() and os.path.samefile(a, b))


def _report_dict(report: BakeReport, src: Path, dst: Path, written: bool) -> dict:
    data = report.to_dict()
    data["input"] = str(src)
    data["output"] = str(dst) if written else None
    return data
