"""The command line's argument parser: the commands, their own flags, and the options'
flags made from the schema."""

from __future__ import annotations

import argparse
import os
import sys
from typing import Any, NoReturn

from ...core.requests.avoid import AVOID_OPTIONS
from ...core.requests.interpolate import INTERPOLATE_OPTIONS
from ...core.requests.options import OPTIONS
from ...core.requests.schema import Schema
from ...core.requests.smooth import SMOOTH_OPTIONS
from ...core.requests.surface_path import SURFACE_PATH_OPTIONS
from ...core.requests.values import Axis, NameOrPoint, Up
from ...core.version import __version__

PROG = "pathglide"


class UsageError(Exception):
    """Bad usage: exit code 2."""


class Parser(argparse.ArgumentParser):
    """argparse that raises instead of exiting, so Blender's process is not killed.

    Abbreviated flags are off: ``--up`` must not quietly stand for ``--up-axis``.
    """

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        kwargs.setdefault("allow_abbrev", False)
        super().__init__(*args, **kwargs)

    def error(self, message: str) -> NoReturn:
        raise UsageError(f"{self.prog}: error: {message}\n(run '{self.prog} --help' for usage)")

    def exit(self, status: int = 0, message: str | None = None) -> NoReturn:
        if message:
            sys.stderr.write(message)
        raise SystemExit(status)


def _files(parser: argparse.ArgumentParser, report_help: str) -> None:
    """INPUT.blend, -o/--in-place, --report, and how much the command says."""
    parser.add_argument("input", metavar="INPUT.blend", help="file to read (never modified)")
    out = parser.add_mutually_exclusive_group(required=True)
    out.add_argument("-o", "--output", metavar="OUTPUT.blend", help="file to write (the input is never modified)")
    out.add_argument(
        "--in-place", action="store_true",
        help="write the result over the input file instead (atomically; the previous version is kept as INPUT.blend1)",
    )
    parser.add_argument("--report", metavar="REPORT.json", help=report_help + " ('-': to standard output)")
    talk = parser.add_mutually_exclusive_group()
    talk.add_argument("-q", "--quiet", action="store_true", help="print errors only")
    talk.add_argument("-v", "--verbose", action="store_true", help="also print what Blender says (opening, saving)")


def _request(sub: Any, commands: dict[str, Any], name: str, schema: Schema, report_help: str, **texts: str) -> None:
    """A command whose flags are one request's options (``smooth``, ``surface-path``,
    ``interpolate``): the files, the schema's flags, its function."""
    parser = sub.add_parser(name, **texts)
    _files(parser, report_help)
    schema.add_arguments(parser)
    parser.set_defaults(func=commands[name])


def _objects(parser: argparse.ArgumentParser, what: str) -> None:
    parser.add_argument(
        "--object", metavar="NAME", action="append", dest="objects", default=[],
        help=f"object to {what} (repeatable; globs such as 'Drone*' match the scene's objects)",
    )


def build_parser(commands: dict[str, Any]) -> argparse.ArgumentParser:
    """The argument parser; ``commands`` maps each command's name to its function."""
    parser = Parser(
        prog=PROG,
        description="Pathglide: bake objects and cameras along curves, exactly and fast.",
        epilog="Run 'pathglide COMMAND --help' for a command's options.",
    )
    parser.add_argument("--version", action="version", version=f"{PROG} {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)

    bake = sub.add_parser(
        "bake",
        help="bake objects along a path into a new .blend file",
        description="Bake objects along a curve as keyframes. The input file is never modified.",
    )
    _files(bake, "write a JSON report per object")
    _objects(bake, "bake")
    bake.add_argument(
        "--preset", metavar="NAME", help="start from a motion preset, by name or label (see 'pathglide presets')"
    )
    bake.add_argument("--spec", metavar="SHOT.toml", help="bake every [[bake]] of a TOML shot file")
    bake.add_argument(
        "--fail-fast", action="store_true",
        help="stop at the first object that cannot be baked and write nothing (default: bake the others, exit 1)",
    )
    OPTIONS.add_arguments(bake)
    bake.set_defaults(func=commands["bake"])

    clear = sub.add_parser(
        "clear",
        help="remove Pathglide's bakes from objects, into a new .blend file",
        description="Clear the bakes of objects: Pathglide's keys go, the animation they replaced comes back. "
        "The input file is never modified.",
    )
    _files(clear, "write the names of the objects cleared as JSON")
    _objects(clear, "clear (default: every baked object)")
    clear.add_argument(
        "--frame", type=int, metavar="FRAME", default=None,
        help="clear only the segment whose frames include FRAME (an object's other segments keep their keys)",
    )
    clear.add_argument(
        "--bone", metavar="NAME", default=None,
        help="clear only the bake of this pose bone of the armature (its other bones and its own bake are kept)",
    )
    clear.set_defaults(func=commands["clear"])

    show = sub.add_parser(
        "show-motion",
        help="show baked objects' motion (Show Motion helpers, from their keys) in a new .blend file",
        description="Make the Show Motion helper of every segment of baked objects: a marker at every baked frame "
        "where Blender puts the object, coloured by speed, with a legend, its axes every N frames and a camera's "
        "line to its centre of interest. No key changes. With --hide, remove them instead. The input file is "
        "never modified.",
    )
    _files(show, "write the helpers made (names, frames, speed ranges) as JSON")
    _objects(show, "show (default: every baked object)")
    show.add_argument("--every", type=int, metavar="N", default=10,
                      help="the axes (and a camera's line to its centre of interest) every N frames (default 10)")
    show.add_argument("--hide", action="store_true", help="remove the objects' helpers instead (keys are kept)")
    show.set_defaults(func=commands["show-motion"])

    _request(
        sub, commands, "smooth", SMOOTH_OPTIONS, "write what was done as JSON",
        help="smooth a measured path into a new curve, saved in a new .blend file",
        description="Smooth a mesh chain, a curve's points, a grease pencil stroke, an object's motion or a "
        "measured track (GPX or CSV) into a new curve object. The input file is never modified.",
        epilog="Example: --method gaussian:width=8",
    )

    _request(
        sub, commands, "surface-path", SURFACE_PATH_OPTIONS, "write what was made as JSON (method, length, points, snap distances, times)",
        help="make a path on a mesh or NURBS surface into a new curve, saved in a new .blend file",
        description="Make a path on a surface -- the shortest (geodesic), a plane cut, a greedy walk, a segment in "
        "(u, v), or steepest descent -- into a new curve object (one Poly spline in world space) that every bake "
        "can follow. The input file is never modified.",
        epilog="Example: --surface Terrain --from Car --to 40,12,0 --offset 0.3",
    )

    _request(
        sub, commands, "avoid", AVOID_OPTIONS,
        "write what was made as JSON (length, ratio, smallest clearance and where, shapes, times)",
        help="make a route around obstacles into a new curve (and bake a mover past moving ones), saved in a new "
        ".blend file",
        description="Make a route from one object or point to another, through via points, that keeps a clearance "
        "from every obstacle of a collection -- on the ground the shortest such route, in 3D a locally shortest "
        "one, proven along the whole curve -- into a new curve object (one Bezier spline in world space) that "
        "every bake can follow. With --object and --frames, obstacles that move are sampled over the frames, "
        "the route's timing keeps the clearance from them at every frame and sub-frame, and the object is baked "
        "along it. The input file is never modified.",
        epilog="Examples: --from Start --to Goal --obstacles Pillars --clearance 0.5 --ground;  "
        "--from Walker --to Across --obstacles Traffic --object Walker --frames 1 120 --ground",
    )

    _request(
        sub, commands, "interpolate", INTERPOLATE_OPTIONS, "write what was done per channel as JSON",
        help="re-interpolate an object's keys by a family of the lecture, into a new .blend file",
        description="Re-interpolate the keys of an object's F-Curves (any property: transforms, bones, custom "
        "properties, its data's and shape keys' values) by an interpolation family: the keys stay where they are "
        "and their Bézier handles make each segment the family's cubic. Rotation channels are interpolated as "
        "rotations, one key per frame; with --timing and --frames the channels move through their key poses at "
        "that timing. The original keys are kept ('pathglide restore-keys' gives them back). The input file is "
        "never modified.",
        epilog='Example: --object Arm --bone Forearm --channel rotation_euler --family '
        'kochanek-bartels:tension=0.5,continuity=0,bias=0',
    )

    restore = sub.add_parser(
        "restore-keys",
        help="give back the keys 'pathglide interpolate' replaced, into a new .blend file",
        description="Restore the original keys of an object's re-interpolated F-Curves exactly (values, handles "
        "and their types, interpolation). The input file is never modified.",
    )
    _files(restore, "write the channels restored as JSON")
    restore.add_argument("--object", metavar="NAME", required=True, help="the object whose keys to restore")
    restore.add_argument("--bone", metavar="NAME", help="only the channels of this pose bone")
    restore.add_argument("--channel", metavar="DATA_PATH[INDEX]", action="append", dest="channels",
                         help="only these channels (repeatable; default: every re-interpolated channel)")
    restore.set_defaults(func=commands["restore-keys"])

    batch = sub.add_parser(
        "batch",
        help="bake every shot of a shot list, each in its own process, several at once",
        description="Bake the shots of a TOML shot list ([[shot]] input, output, spec), each in its own Blender "
        "process: a shot that fails, crashes or hangs costs that shot only. Inputs are never modified; outputs "
        "are written atomically. Exit 0 when every shot baked, 1 when any failed, 2 for a bad shot list.",
        epilog="See docs/farm.md for the shot list and the Open Job Description farm template.",
    )
    batch.add_argument("shot_list", metavar="SHOTS.toml", help="the shot list")
    batch.add_argument("--jobs", "-j", type=int, default=os.cpu_count() or 1, metavar="N",
                       help="shots baked at once (default: the number of cores, %(default)s here)")
    batch.add_argument("--skip-done", action="store_true",
                       help="skip shots whose output is newer than their input and spec (resume after a failure)")
    batch.add_argument("--timeout", type=float, metavar="S", help="stop a shot that runs longer than S seconds")
    batch.add_argument("--shot", type=int, default=-1, metavar="I",
                       help="bake only shot I of the list (from 0; a farm task per shot); -1 (default): all")
    batch.add_argument("--report", metavar="REPORT.json", help="write every shot's outcome as JSON ('-': to standard output)")
    batch.add_argument("--range", action="store_true",
                       help="print the list's shots as a range (0-23) for a farm's task per shot, and exit")
    talk = batch.add_mutually_exclusive_group()
    talk.add_argument("-q", "--quiet", action="store_true", help="print errors only")
    talk.add_argument("-v", "--verbose", action="store_true", help="say more")
    batch.set_defaults(func=commands["batch"])

    presets = sub.add_parser(
        "presets", help="list the motion and timing presets", description="List the motion and timing presets."
    )
    presets.set_defaults(func=commands["presets"])
    return parser


#: Flags whose values may start with "-" (axes such as -Z, points such as -1,2,3).
SIGNED_VALUE_FLAGS = tuple(dict.fromkeys(
    str(o.cli_flag) for schema in (OPTIONS, SURFACE_PATH_OPTIONS) for o in schema
    if o.cli_flag and isinstance(o.value, (Axis, NameOrPoint, Up))
))


def join_signed_values(args: list[str]) -> list[str]:
    """``--up -Y`` as ``--up=-Y``: argparse would take ``-Y`` for a flag."""
    out: list[str] = []
    i = 0
    while i < len(args):
        a = args[i]
        if a in SIGNED_VALUE_FLAGS and i + 1 < len(args) and args[i + 1].startswith("-") and not args[i + 1].startswith("--"):
            out.append(f"{a}={args[i + 1]}")
            i += 2
            continue
        out.append(a)
        i += 1
    return out
