"""The command line: ``pathglide ...`` and ``blender -b -c pathglide ...``.

The same :func:`main` runs in both: as the ``pathglide`` console command of a Python
environment with the ``bpy`` wheel, and as a Blender command-line subcommand
registered by the extension.  Exit codes: 0 success, 1 something could not be done
(stderr names the object and the reason), 2 bad usage, 130 interrupted (Ctrl-C).

- :mod:`.parser` -- the commands and their flags (the options' flags come from the schema);
- :mod:`.commands` -- ``bake``, ``clear``, ``smooth``, ``presets``;
- :mod:`.files` -- the input and output files, checked first, written atomically;
- :mod:`.output` -- messages by level, the progress line, the JSON report.
"""

from __future__ import annotations

import argparse
import os
import signal
import sys
from collections.abc import Sequence

from ...core.errors import PathglideError
from .commands import COMMANDS, EXIT_FAILED, EXIT_OK, EXIT_USAGE
from .parser import PROG, UsageError, join_signed_values
from .parser import build_parser as _build_parser

EXIT_INTERRUPTED = 130

__all__ = ["EXIT_FAILED", "EXIT_INTERRUPTED", "EXIT_OK", "EXIT_USAGE", "PROG", "build_parser", "console_main", "main"]


def build_parser() -> argparse.ArgumentParser:
    """The argument parser (also used to document the command line)."""
    return _build_parser(COMMANDS)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit code (never raises for bad input)."""
    try:
        return _run(join_signed_values(list(sys.argv[1:] if argv is None else argv)))
    except KeyboardInterrupt:
        # Output files are written atomically: an interruption leaves no half-written one.
        print(f"\n{PROG}: interrupted; no file was left half-written", file=sys.stderr)
        return EXIT_INTERRUPTED


def _run(args_list: list[str]) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(args_list)
    except UsageError as exc:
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
    except UsageError as exc:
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
    """Entry point of the ``pathglide`` console command.

    SIGTERM (how a farm or ``pathglide batch`` stops a process) is taken as Ctrl-C, so an
    interrupted save still removes its temporary file; SIGINT itself may arrive ignored
    (a background job of a non-interactive shell inherits that).
    """
    signal.signal(signal.SIGTERM, _interrupt)
    code = main()
    # Everything the command writes is written (atomically) and closed by now.  The bpy
    # wheel's own C++ destructors can then hang at process exit (seen on 4.5: its
    # delayed-close thread and the global state that waits for it), which a farm or
    # `pathglide batch` would take for a hung shot; so the process leaves without them.
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)


def _interrupt(signum: int, frame: object) -> None:
    raise KeyboardInterrupt
