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
from typing import Any, NoReturn

from ..core.errors import PathglideError
from ..core.files import atomic_path, write_text_atomic
from ..core.requests.options import OPTIONS, BakeOptions, check_partial
from ..core.requests.presets import find_preset
from ..core.requests.report import BakeReport
from ..core.requests.schema import Schema
from ..core.requests.shot import load_shot
from ..core.requests.smooth import SMOOTH_OPTIONS, SmoothOptions
from ..core.requests.values import Axis, NameOrPoint, Up
from ..core.version import __version__

PROG = "pathglide"
EXIT_OK, EXIT_FAILED, EXIT_USAGE = 0, 1, 2


class _UsageError(Exception):
    """Bad usage: exit code 2."""


class _Parser(argparse.ArgumentParser):
    """argparse that raises instead of exiting, so Blender's process is not killed.

    Abbreviated flags are off: ``--up`` must not quietly stand for ``--up-axis``.
    """

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        kwargs.setdefault("allow_abbrev", False)
        super().__init__(*args, **kwargs)

    def error(self, message: str) -> NoReturn:
        raise _UsageError(f"{self.prog}: error: {message}\n(run '{self.prog} --help' for usage)")

    def exit(self, status: int = 0, message: str | None = None) -> NoReturn:
        if message:
            sys.stderr.write(message)
        raise SystemExit(status)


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
    bake.add_argument(
        "--object", metavar="NAME", action="append", dest="objects", default=[],
        help="object to bake (repeatable; globs such as 'Drone*' match the scene's objects)",
    )
    bake.add_argument(
        "--preset", metavar="NAME", help="start from a motion preset, by name or label (see 'pathglide presets')"
    )
    bake.add_argument("--spec", metavar="SHOT.toml", help="bake every [[bake]] of a TOML shot file")
    bake.add_argument("--report", metavar="REPORT.json", help="write a JSON report per object")
    bake.add_argument(
        "--fail-fast", action="store_true",
        help="stop at the first object that cannot be baked and write nothing (default: bake the others, exit 1)",
    )
    OPTIONS.add_arguments(bake)
    bake.set_defaults(func=_cmd_bake)

    smooth = sub.add_parser(
        "smooth",
        help="smooth a measured path into a new curve, saved in a new .blend file",
        description="Smooth a mesh chain, a curve's points, a grease pencil stroke, an object's motion or a CSV "
        "of points into a new curve object. The input file is never modified.",
        epilog="Example: --method gaussian:width=8",
    )
    smooth.add_argument("input", metavar="INPUT.blend", help="file to read (never modified)")
    _output_arguments(smooth)
    smooth.add_argument("--report", metavar="REPORT.json", help="write what was done as JSON")
    SMOOTH_OPTIONS.add_arguments(smooth)
    smooth.set_defaults(func=_cmd_smooth)

    presets = sub.add_parser(
        "presets", help="list the motion and timing presets", description="List the motion and timing presets."
    )
    presets.set_defaults(func=_cmd_presets)
    return parser


#: Flags whose values may start with "-" (axes such as -Z, points such as -1,2,3).
_SIGNED_VALUE_FLAGS = tuple(
    str(o.cli_flag) for o in OPTIONS if o.cli_flag and isinstance(o.value, (Axis, NameOrPoint, Up))
)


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
    from .settings.presets import all_presets, user_preset_dir

    try:
        kinds = {kind: all_presets(kind) for kind in ("motion", "timing")}
    except PathglideError as exc:
        print(f"{PROG}: error: {exc}", file=sys.stderr)
        return EXIT_FAILED
    width = max((len(n) for presets in kinds.values() for n in presets), default=4)
    for kind, presets in kinds.items():
        print(f"{kind.title()} presets ({'--preset NAME' if kind == 'motion' else '--timing NAME'}):")
        for name, preset in sorted(presets.items()):
            origin = "user" if preset.is_user else "factory"
            settings = ", ".join(f"{k}={v}" for k, v in preset.values.items())
            print(f"  {name:<{width}}  {origin:<7}  {preset.label}: {preset.description}  [{settings}]")
    print(f"\nUser presets are read from {user_preset_dir('motion')} and {user_preset_dir('timing')}")
    return EXIT_OK


# ---------------------------------------------------------------------------- bake
def _usage(exc: PathglideError, schema: Schema = OPTIONS) -> _UsageError:
    """A usage error whose message spells options as flags (```speed``` as ``--speed``)."""
    return _UsageError(schema.translate(str(exc), "cli"))


def _options_from_args(args: argparse.Namespace, presets: dict) -> BakeOptions:
    """Bake flags as options; a --preset gives the values the flags leave out."""
    try:
        values = OPTIONS.from_cli(args)
        if args.preset is not None:
            preset = find_preset(presets, args.preset)
            values = {**check_partial(preset.values, f"preset {preset.name!r}"), **values}
        return BakeOptions(**values)
    except PathglideError as exc:
        raise _usage(exc) from None


def _requests(args: argparse.Namespace) -> list:
    from .bake import BakeRequest
    from .settings.presets import all_presets

    presets = all_presets()
    if args.spec is not None:
        clash = [str(OPTIONS[name].cli_flag) for name in OPTIONS.given(args)]
        if args.preset is not None:
            clash.insert(0, "--preset")
        if args.objects:
            clash.insert(0, "--object")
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
    options = _options_from_args(args, presets)
    if not options.names_a_path:
        raise _UsageError("name the curve to follow with --path NAME (or use --fit-positions, --fit-object or --spec)")
    return [BakeRequest(list(args.objects), options)]


def _print_report(report: BakeReport) -> None:
    """The report's messages on stderr, options named by their flags (the JSON report keeps the keys)."""
    def say(text: str | None) -> str:
        return OPTIONS.translate(str(text), "cli")

    for entry in report.objects:
        for text in entry.info:
            print(f"{PROG}: {entry.object}: {say(text)}", file=sys.stderr)
        for text in entry.warnings:
            print(f"{PROG}: warning: {entry.object}: {say(text)}", file=sys.stderr)
        if entry.status != "baked":
            print(f"{PROG}: error: {entry.object}: {say(entry.error)}", file=sys.stderr)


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
            steps = sorted({o.step for o in baked if o.step > 1})
            keys = f", a key every {'/'.join(map(str, steps))} frames" if steps else ""
            print(f"Baked {len(baked)} object(s) ({'/'.join(map(str, frames))} frames{keys}) into {dst}")
        return EXIT_OK if report.ok else EXIT_FAILED
    finally:
        if registered_here:
            unregister_classes()


# ---------------------------------------------------------------------------- smooth
def _cmd_smooth(args: argparse.Namespace) -> int:
    src, dst = _check_files(args)
    try:
        options = SmoothOptions(**SMOOTH_OPTIONS.from_cli(args))
    except PathglideError as exc:
        raise _usage(exc, SMOOTH_OPTIONS) from None

    import bpy

    from .bake.smooth import smooth
    from .registration import ensure_registered, unregister_classes
    from .scene.measured import csv_source, object_source

    registered_here = ensure_registered()
    try:
        source = csv_source(options.csv) if options.csv is not None else None
        if not _open_input(src):
            return EXIT_FAILED
        if source is None:
            source = object_source(options, bpy.context.scene)
        result = smooth(source, options.method, curve=options.curve, name=options.name, rebake=options.rebake,
                        scene=bpy.context.scene)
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
