"""What the command line says, and where: messages by level, a progress line on a
terminal, Blender's own chatter kept off standard output, and the JSON report.

- ``--quiet``: errors only.  By default also warnings, notes and a summary line.
  ``--verbose``: also what Blender itself prints while opening and saving files.
- Messages go to standard error; standard output holds the summary line, or the JSON
  report alone with ``--report -``, so it can be piped.
- On a terminal (and not ``--quiet``) a long bake shows one updating progress line on
  standard error; elsewhere nothing extra is printed.
"""

from __future__ import annotations

import contextlib
import ctypes
import json
import os
import sys
import time
from collections.abc import Iterator
from typing import Any, TextIO

from ...core.files import write_text_atomic
from ...core.requests.options import OPTIONS
from ...core.requests.schema import Schema
from .parser import PROG


def _flush_c_stdio() -> None:
    """``fflush(NULL)``: what Blender printed through C's stdio reaches its descriptor now."""
    try:
        ctypes.CDLL(None).fflush(None)
    except (OSError, AttributeError):  # pragma: no cover - no C library to ask
        pass


class Output:
    """How much to say, and the streams to say it on.

    Parameters
    ----------
    quiet, verbose : bool
        ``--quiet`` (errors only) and ``--verbose`` (Blender's own lines too).
    report_to_stdout : bool
        ``--report -``: standard output is the report's, so the summary goes to stderr.
    """

    def __init__(self, quiet: bool = False, verbose: bool = False, report_to_stdout: bool = False) -> None:
        self.quiet, self.verbose, self.report_to_stdout = quiet, verbose, report_to_stdout
        self._progress_shown = False
        self._started = time.monotonic()

    @classmethod
    def from_args(cls, args: Any) -> Output:
        return cls(bool(getattr(args, "quiet", False)), bool(getattr(args, "verbose", False)),
                   getattr(args, "report", None) == "-")

    # ------------------------------------------------------------------ messages
    def _say(self, text: str, stream: TextIO) -> None:
        self.end_progress()
        print(text, file=stream)

    def error(self, text: str, schema: Schema = OPTIONS) -> None:
        """An error (always said), options named by their flags."""
        self._say(f"{PROG}: error: {schema.translate(text, 'cli')}", sys.stderr)

    def warning(self, text: str, schema: Schema = OPTIONS) -> None:
        if not self.quiet:
            self._say(f"{PROG}: warning: {schema.translate(text, 'cli')}", sys.stderr)

    def note(self, text: str, schema: Schema = OPTIONS) -> None:
        if not self.quiet:
            self._say(f"{PROG}: {schema.translate(text, 'cli')}", sys.stderr)

    def summary(self, text: str) -> None:
        """The one line that says what was done: stdout, or stderr when stdout is the report's."""
        if not self.quiet:
            self._say(text, sys.stderr if self.report_to_stdout else sys.stdout)

    # ------------------------------------------------------------------ progress
    @property
    def shows_progress(self) -> bool:
        return not self.quiet and sys.stderr.isatty()

    def progress(self, stage: str, done: int, total: int) -> None:
        """One updating line on a terminal: ``pathglide: writing 12/200 objects, 3.4 s``."""
        if not self.shows_progress:
            return
        words = {"plan": "planning", "sample": "sampling", "write": "writing"}.get(stage, stage)
        line = f"{PROG}: {words} {done}/{total} object(s), {time.monotonic() - self._started:.1f} s"
        sys.stderr.write("\r" + line + "\x1b[K")
        sys.stderr.flush()
        self._progress_shown = True

    def end_progress(self) -> None:
        if self._progress_shown:
            sys.stderr.write("\r\x1b[K")
            sys.stderr.flush()
            self._progress_shown = False

    # ------------------------------------------------------------------ Blender's own lines
    @contextlib.contextmanager
    def blender_speaking(self) -> Iterator[None]:
        """Blender prints to file descriptor 1 ("Read blend: ...", "Info: Saved ..."): off
        standard output always, onto standard error with ``--verbose``, else nowhere."""
        sys.stdout.flush()
        _flush_c_stdio()
        try:
            saved = os.dup(1)
        except OSError:  # no real descriptor (an embedded interpreter): leave it be
            yield
            return
        target = os.dup(2) if self.verbose else os.open(os.devnull, os.O_WRONLY)
        try:
            os.dup2(target, 1)
            yield
        finally:
            try:
                sys.stdout.flush()
            except (OSError, ValueError):  # pragma: no cover - a closed stdout
                pass
            _flush_c_stdio()  # Blender's printf output is buffered in C until flushed
            os.dup2(saved, 1)
            os.close(saved)
            os.close(target)

    # ------------------------------------------------------------------ the report
    def write_report(self, path: str | None, data: dict[str, Any]) -> bool:
        """Write the JSON report (atomically; ``-``: standard output); False when it cannot be."""
        if path is None:
            return True
        text = json.dumps(data, indent=2) + "\n"
        if path == "-":
            self.end_progress()
            sys.stdout.write(text)
            sys.stdout.flush()
            return True
        try:
            write_text_atomic(path, text)
        except OSError as exc:
            self.error(f"cannot write the report {path!r}: {exc}")
            return False
        return True
