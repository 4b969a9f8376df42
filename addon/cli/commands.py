"""The commands: ``bake``, ``clear``, ``show-motion``, ``smooth``, ``surface-path``, ``interpolate``, ``restore-keys``,
``batch`` (:mod:`.batch`) and ``presets``.

Each reads its flags into typed options (the schema, :mod:`...core.requests`), checks the
files before Blender opens anything, calls the same function the panel and the Python
API call, and returns an exit code: 0 done, 1 something could not be done (said), 2 bad
usage.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from pathlib import Path
from typing import Any

from ...core.checks import whole_number
from ...core.errors import PathglideError
from ...core.requests.avoid import AVOID_OPTIONS, AvoidOptions
from ...core.requests.interpolate import INTERPOLATE_OPTIONS, InterpolateOptions, parse_channel
from ...core.requests.options import OPTIONS, BakeOptions, check_partial
from ...core.requests.presets import find_preset
from ...core.requests.report import BakeReport
from ...core.requests.schema import Schema
from ...core.requests.shot import load_shot
from ...core.requests.smooth import SMOOTH_OPTIONS, SmoothOptions
from ...core.requests.surface_path import SURFACE_PATH_OPTIONS, SurfacePathOptions
from ..bake import BakeError, BakeRequest, bake, clear_bake, resolve_objects
from ..bake.avoid import avoid
from ..bake.interpolate import interpolate_as_asked, restore
from ..bake.segments import segments_of
from ..bake.show import baked_objects, show_baked_motion
from ..bake.show_motion import helper_summary, hide_motion, speed_range
from ..bake.smooth import smooth_as_asked
from ..bake.surface import surface_path
from ..registration import ensure_registered, unregister_classes
from ..scene.context import current_scene
from ..scene.measured import source_of
from ..scene.objects import find_object
from ..settings.presets import all_presets, user_preset_dir
from .batch import cmd_batch
from .files import check_files, open_input, save_output, say_if_large
from .output import Output
from .parser import UsageError

EXIT_OK, EXIT_FAILED, EXIT_USAGE = 0, 1, 2


def usage(exc: PathglideError, schema: Schema = OPTIONS) -> UsageError:
    """A usage error whose message spells options as flags (```speed``` as ``--speed``)."""
    return UsageError(schema.translate(str(exc), "cli"))


class _Registered:
    """The classes registered for the command's length (Blender 4.2/4.5 can crash at exit otherwise)."""

    def __enter__(self) -> None:
        self.here = ensure_registered()

    def __exit__(self, *exc: object) -> None:
        if self.here:
            unregister_classes()


# ---------------------------------------------------------------------------- bake
def _options_from_args(args: argparse.Namespace, presets: dict[str, Any]) -> BakeOptions:
    """Bake flags as options; a --preset gives the values the flags leave out."""
    try:
        values = OPTIONS.from_cli(args)
        if args.preset is not None:
            preset = find_preset(presets, args.preset)
            values = {**check_partial(preset.values, f"preset {preset.name!r}"), **values}
        return BakeOptions(**values)
    except PathglideError as exc:
        raise usage(exc) from None


def _requests(args: argparse.Namespace) -> list[BakeRequest]:
    presets = all_presets()
    if args.spec is not None:
        clash = [str(OPTIONS[name].cli_flag) for name in OPTIONS.given(args)]
        if args.preset is not None:
            clash.insert(0, "--preset")
        if args.objects:
            clash.insert(0, "--object")
        if clash:
            raise UsageError(f"--spec describes the whole bake; drop {', '.join(clash)} or move them into the spec")
        if not Path(args.spec).is_file():
            raise UsageError(f"the spec file {args.spec!r} does not exist")
        try:
            entries = load_shot(args.spec, presets)
        except PathglideError as exc:
            raise UsageError(str(exc)) from None
        return [BakeRequest(list(e.objects), e.options, e.where) for e in entries]
    if not args.objects:
        raise UsageError("name the objects to bake with --object NAME (or use --spec)")
    options = _options_from_args(args, presets)
    if not options.names_a_path:
        raise UsageError("name the curve to follow with --path NAME (or use --fit-positions, --fit-object or --spec)")
    return [BakeRequest(list(args.objects), options)]


def _say_report(report: BakeReport, out: Output) -> None:
    """The report's messages, options named by their flags (the JSON report keeps the keys)."""
    for entry in report.objects:
        for text in entry.info:
            out.note(f"{entry.label}: {text}")
        for text in entry.warnings:
            out.warning(f"{entry.label}: {text}")
        if entry.status != "baked":
            out.error(f"{entry.label}: {entry.error}")


def _report_dict(report: BakeReport, src: Path, dst: Path, written: bool) -> dict[str, Any]:
    data = report.to_dict()
    data["input"] = str(src)
    data["output"] = str(dst) if written else None
    return data


def cmd_bake(args: argparse.Namespace) -> int:
    out = Output.from_args(args)
    src, dst = check_files(args, spec=Path(args.spec) if args.spec else None)
    with _Registered():
        requests = _requests(args)
        if not open_input(src, out):
            return EXIT_FAILED
        try:
            report = bake(requests, keep_going=not args.fail_fast, progress=out.progress)
        except BakeError as exc:  # --fail-fast: one failure, nothing written
            report = exc.report
            for entry in report.objects:
                if entry.error is None:
                    entry.status = "failed"
                    entry.error = "not baked: another object failed and --fail-fast was given"
        out.end_progress()
        _say_report(report, out)
        baked = [o for o in report.objects if o.status == "baked"]
        if baked:
            say_if_large(sum(o.keys_written * 7 for o in baked), dst, out)
            failure = save_output(dst, out, backup=args.in_place)
            if failure is not None:
                for entry in baked:
                    entry.status, entry.error = "failed", f"the output file could not be written: {failure}"
                baked = []
        if not out.write_report(args.report, _report_dict(report, src, dst, bool(baked))):
            return EXIT_FAILED
        if baked:
            frames = sorted({o.frames_written for o in baked})
            steps = sorted({o.step for o in baked if o.step > 1})
            keys = f", a key every {'/'.join(map(str, steps))} frames" if steps else ""
            out.summary(f"Baked {len(baked)} object(s) ({'/'.join(map(str, frames))} frames{keys}) into {dst}")
        return EXIT_OK if report.ok else EXIT_FAILED


def _saved(args: argparse.Namespace, out: Output, src: Path, dst: Path, data: dict[str, Any], empty: str | None,
           summary: str) -> int:
    """The end of a command that changes a file: with ``empty`` (nothing to do) a warning and
    no file written; else the output saved, the report written and the summary said."""
    if empty is not None:
        out.warning(empty)
        return EXIT_OK if out.write_report(args.report, {**data, "input": str(src), "output": None}) else EXIT_FAILED
    if save_output(dst, out, backup=args.in_place) is not None:
        return EXIT_FAILED
    if not out.write_report(args.report, {**data, "input": str(src), "output": str(dst)}):
        return EXIT_FAILED
    out.summary(summary)
    return EXIT_OK


# ---------------------------------------------------------------------------- clear
def cmd_clear(args: argparse.Namespace) -> int:
    out = Output.from_args(args)
    src, dst = check_files(args)
    with _Registered():
        if not open_input(src, out):
            return EXIT_FAILED
        scene = current_scene()
        try:
            objects = resolve_objects(args.objects, scene) if args.objects else list(scene.objects)
            cleared = clear_bake(objects, args.frame, args.bone)
        except PathglideError as exc:
            out.error(str(exc))
            return EXIT_FAILED
        there = (f" of bone {args.bone!r}" if args.bone else "") + (f" on frame {args.frame}" if args.frame is not None else "")
        what = f"the segment on frame {args.frame}" if args.frame is not None else "the bake"
        return _saved(args, out, src, dst, {"cleared": cleared},
                      None if cleared else f"no object had a Pathglide bake{there} to clear; nothing was written",
                      f"Cleared {what} of {len(cleared)} object(s) into {dst}: {', '.join(cleared)}")


# ---------------------------------------------------------------------------- show-motion
def cmd_show_motion(args: argparse.Namespace) -> int:
    out = Output.from_args(args)
    src, dst = check_files(args)
    with _Registered():
        if not open_input(src, out):
            return EXIT_FAILED
        scene = current_scene()
        try:
            objects = baked_objects(args.objects, scene) if args.objects else \
                [o for o in scene.objects if segments_of(o) and o.library is None]
            if args.hide:
                removed = sum(hide_motion(o) for o in objects)
                data: dict[str, Any] = {"removed": removed}
                what = f"Removed {removed} Show Motion helper(s) of {len(objects)} object(s)"
            else:
                every = whole_number(args.every, "every", 1)
                helpers, messages = show_baked_motion(objects, every, scene) if objects else ([], [])
                for m in messages:
                    if m.level == "WARNING":
                        out.warning(m.text)
                data = {"helpers": [helper_summary(h) for h in helpers]}
                what = f"Show Motion for {len(objects)} object(s), {speed_range(helpers)}"
        except PathglideError as exc:
            out.error(str(exc))
            return EXIT_FAILED
        return _saved(args, out, src, dst, data,
                      None if objects else "no object has a Pathglide bake to show; nothing was written",
                      f"{what} into {dst}")


# ---------------------------------------------------------------------------- smooth
def cmd_smooth(args: argparse.Namespace) -> int:
    out = Output.from_args(args)
    src, dst = check_files(args)
    try:
        options = SmoothOptions(**SMOOTH_OPTIONS.from_cli(args))
    except PathglideError as exc:
        raise usage(exc, SMOOTH_OPTIONS) from None
    with _Registered():
        # A bad track file fails before the .blend is read.
        source = source_of(options) if options.track_file is not None else None
        if not open_input(src, out):
            return EXIT_FAILED
        result = smooth_as_asked(options, source or source_of(options, current_scene()), current_scene())
        for m in result.messages:
            (out.warning if m.level == "WARNING" else out.note)(m.text, SMOOTH_OPTIONS)
        if save_output(dst, out, backup=args.in_place) is not None:
            return EXIT_FAILED
        if not out.write_report(args.report, {**result.to_dict(), "input": str(src), "output": str(dst)}):
            return EXIT_FAILED
        out.summary(f"Smoothed {len(result.smoothed.points)} points into {result.curve.name!r} in {dst} "
                    f"(moved at most {result.smoothed.max_moved:.4g}, RMS {result.smoothed.rms_moved:.4g})")
        return EXIT_OK


# ---------------------------------------------------------------------------- requests
def _request_command(
    args: argparse.Namespace, schema: Schema, make: Callable[..., Any], run: Callable[[Any], Any],
    summary: Callable[[Any, Any, dict[str, Any], Path], str], head: Callable[[Any], dict[str, Any]] = lambda o: {},
) -> int:
    """A command that reads one request's options from the schema, opens the input, runs
    the request, says its messages, saves the output and writes the report:
    ``surface-path`` and ``interpolate``.  ``head`` gives report entries put first."""
    out = Output.from_args(args)
    src, dst = check_files(args)
    try:
        options = make(**schema.from_cli(args))
    except PathglideError as exc:
        raise usage(exc, schema) from None
    with _Registered():
        if not open_input(src, out):
            return EXIT_FAILED
        try:
            result = run(options)
        except PathglideError as exc:
            out.error(str(exc), schema)
            return EXIT_FAILED
        for m in result.messages:
            (out.warning if m.level == "WARNING" else out.note)(m.text, schema)
        if save_output(dst, out, backup=args.in_place) is not None:
            return EXIT_FAILED
        report = result.to_dict()
        if not out.write_report(args.report, {**head(options), **report, "input": str(src), "output": str(dst)}):
            return EXIT_FAILED
        out.summary(summary(options, result, report, dst))
        return EXIT_OK


def _surface_summary(options: SurfacePathOptions, result: Any, report: dict[str, Any], dst: Path) -> str:
    prepared = f"prepared in {report['prepare_seconds']:.3g} s" if report["prepared"] else "already prepared"
    return (f"Made {result.curve.name!r} on {report['surface']!r} by {report['method']} in {dst}: length "
            f"{report['length']:.6g}, {report['points']} points (the surface {prepared}, read in "
            f"{report['read_seconds']:.3g} s; the path {report['path_seconds']:.3g} s)")


def cmd_surface_path(args: argparse.Namespace) -> int:
    return _request_command(args, SURFACE_PATH_OPTIONS, SurfacePathOptions,
                            lambda options: surface_path(options, scene=current_scene()), _surface_summary)


def _avoid_summary(options: AvoidOptions, result: Any, report: dict[str, Any], dst: Path) -> str:
    mover = report.get("mover")
    if mover is not None:
        near = (f", smallest clearance {mover['min_clearance']:.4g} at frame {mover['min_clearance_frame']:.4g}"
                if mover["min_clearance"] is not None else "")
        return (f"Made {result.curve.name!r} and baked {options.object!r} along it over frames "
                f"{mover['frames'][0]:g}-{mover['frames'][1]:g} in {dst}: past {len(mover['moving_obstacles'])} moving "
                f"obstacle(s){near} (asked {options.clearance:g}; planned in {mover['plan_seconds']:.3g} s)")
    return (f"Made {result.curve.name!r} around {len(report['obstacles'])} obstacle(s) in {dst}: length "
            f"{report['length']:.6g} ({report['ratio']:.4f} of the straight distance), smallest clearance "
            f"{report['min_clearance']:.4g} (asked {options.clearance:g}; planned in {report['plan_seconds']:.3g} s)")


def cmd_avoid(args: argparse.Namespace) -> int:
    return _request_command(args, AVOID_OPTIONS, AvoidOptions,
                            lambda options: avoid(options, scene=current_scene()), _avoid_summary)


def _interpolate_summary(options: InterpolateOptions, result: Any, report: dict[str, Any], dst: Path) -> str:
    return (f"Interpolated {len(result.channels)} channel(s) of {options.object!r} by {result.family} into "
            f"{dst} ({report['keys_written']} keys)")


def cmd_interpolate(args: argparse.Namespace) -> int:
    return _request_command(args, INTERPOLATE_OPTIONS, InterpolateOptions, interpolate_as_asked,
                            _interpolate_summary, head=lambda options: {"object": options.object})


def cmd_restore_keys(args: argparse.Namespace) -> int:
    out = Output.from_args(args)
    src, dst = check_files(args)
    try:
        channels = [parse_channel(c) for c in args.channels or ()]
    except PathglideError as exc:
        raise usage(exc, INTERPOLATE_OPTIONS) from None
    with _Registered():
        if not open_input(src, out):
            return EXIT_FAILED
        try:
            obj = find_object(args.object, "object")
            restored = restore(obj, channels, args.bone)
        except PathglideError as exc:
            out.error(str(exc), INTERPOLATE_OPTIONS)
            return EXIT_FAILED
        return _saved(args, out, src, dst, {"object": args.object, "restored": restored},
                      None if restored else f"{args.object!r} has no re-interpolated keys to restore; nothing was written",
                      f"Restored the original keys of {len(restored)} channel(s) of {args.object!r} into {dst}")


# ---------------------------------------------------------------------------- presets
def cmd_presets(args: argparse.Namespace) -> int:
    out = Output()
    try:
        kinds = {kind: all_presets(kind) for kind in ("motion", "timing")}
    except PathglideError as exc:
        out.error(str(exc))
        return EXIT_FAILED
    width = max((len(n) for presets in kinds.values() for n in presets), default=4)
    lines = []
    for kind, presets in kinds.items():
        lines.append(f"{kind.title()} presets ({'--preset NAME' if kind == 'motion' else '--timing NAME'}):")
        for name, preset in sorted(presets.items()):
            origin = "user" if preset.is_user else "factory"
            settings = ", ".join(f"{k}={v}" for k, v in preset.values.items())
            lines.append(f"  {name:<{width}}  {origin:<7}  {preset.label}: {preset.description}  [{settings}]")
    lines.append(f"\nUser presets are read from {user_preset_dir('motion')} and {user_preset_dir('timing')}")
    print("\n".join(lines))
    return EXIT_OK


COMMANDS = {"bake": cmd_bake, "clear": cmd_clear, "smooth": cmd_smooth, "surface-path": cmd_surface_path,
            "avoid": cmd_avoid,
            "interpolate": cmd_interpolate, "restore-keys": cmd_restore_keys, "show-motion": cmd_show_motion, "batch": cmd_batch, "presets": cmd_presets}
