"""``pathglide batch``: bake a whole show, each shot in its own process.

A shot list (:mod:`...core.requests.shot_list`) names the shots; each is baked by a
``pathglide bake INPUT -o OUTPUT --spec SPEC`` of its own (a Blender process), ``--jobs``
at once, so a shot that fails, crashes Blender or hangs past ``--timeout`` costs that
shot only.  Outputs are written atomically by the bake itself; a shot stopped half way
leaves its output as it was (its temporary file is removed), and the inputs never
change.

While it runs: on a terminal one updating line; elsewhere (a farm's log) one JSON line
per finished shot on standard output.  The report (``--report``) lists every shot.  Exit
0 when every shot baked (or was already done), 1 when any failed, 2 for a bad shot
list or bad flags -- found before any shot starts.
"""

from __future__ import annotations

import argparse
import concurrent.futures
import dataclasses
import json
import os
import signal
import stat
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path
from typing import Any

import bpy

from ...core.errors import SpecError
from ...core.requests.shot_list import Shot, ShotList, read_shot_list
from ...core.version import __version__
from .files import check_writable
from .output import Output
from .parser import PROG, UsageError

EXIT_OK, EXIT_FAILED, EXIT_USAGE = 0, 1, 2
#: After asking a shot's process to stop (as Ctrl-C does), how long it may take to
#: clean up before it is killed.
GRACE_SECONDS = 5.0


@dataclasses.dataclass
class ShotResult:
    """How one shot went (one row of the report).

    ``status``: ``baked``, ``failed`` (the bake said why), ``crashed`` (Blender died),
    ``timed-out``, ``skipped`` (``--skip-done``: its output was newer than its input and
    spec), ``not-run`` (the batch was stopped first).
    """

    shot: Shot
    status: str = "not-run"
    seconds: float = 0.0
    message: str | None = None
    objects_baked: int | None = None
    objects_failed: int | None = None

    def to_dict(self) -> dict[str, Any]:
        return {
            "shot": self.shot.index, "name": self.shot.name, "input": str(self.shot.input),
            "output": str(self.shot.output), "spec": str(self.shot.spec), "status": self.status,
            "seconds": round(self.seconds, 3), "message": self.message,
            "objects_baked": self.objects_baked, "objects_failed": self.objects_failed,
        }


def worker_command() -> list[str]:
    """How to run ``pathglide`` in a new process: the Blender executable with the
    extension's command (``blender -b -c pathglide``) inside Blender, this Python with the
    ``bpy`` wheel otherwise."""
    binary = bpy.app.binary_path
    if binary and Path(binary).resolve() != Path(sys.executable).resolve():
        return [binary, "--background", "--command", "pathglide"]
    return [sys.executable, "-m", str(__package__)]


def is_done(shot: Shot) -> bool:
    """Its output exists and is newer than its input and its spec."""
    try:
        made = shot.output.stat().st_mtime
        return made > shot.input.stat().st_mtime and made > shot.spec.stat().st_mtime
    except OSError:
        return False


def stale_temporaries(output: Path) -> list[Path]:
    """Temporary files an interrupted save of ``output`` may have left (see
    :func:`...core.files.atomic_path`)."""
    return sorted(output.parent.glob(f".{output.stem}.*.tmp{output.suffix}"))


class _Runner:
    """Runs shots in processes, ``jobs`` at once, and can stop them all."""

    def __init__(self, jobs: int, timeout: float | None, verbose: bool) -> None:
        self.jobs, self.timeout, self.verbose = jobs, timeout, verbose
        self._running: dict[int, subprocess.Popen[bytes]] = {}
        self._lock = threading.Lock()
        self.stopping = threading.Event()

    def run(self, shot: Shot, result: ShotResult) -> ShotResult:
        if self.stopping.is_set():
            return result
        if not shot.input.is_file():
            result.status, result.message = "failed", f"the input file {str(shot.input)!r} does not exist"
            return result
        if not shot.spec.is_file() and not _is_fifo(shot.spec):
            result.status, result.message = "failed", f"the spec file {str(shot.spec)!r} does not exist"
            return result
        with tempfile.TemporaryDirectory(prefix="pathglide-batch-") as tmp:
            report = Path(tmp) / "report.json"
            errors = Path(tmp) / "stderr.txt"
            argv = [*worker_command(), "bake", str(shot.input), "-o", str(shot.output), "--spec", str(shot.spec),
                    "--report", str(report), "--quiet"]
            started = time.monotonic()
            with open(errors, "wb") as err:
                # A session of its own: a stop reaches the process and anything it started.
                proc = subprocess.Popen(argv, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=err,
                                        start_new_session=True)
                with self._lock:
                    self._running[shot.index] = proc
                    # A stop that came after the check above but before this line did not
                    # see the process (stop_all sets the flag before it takes the lock).
                    stop_now = self.stopping.is_set()
                if stop_now:
                    _stop(proc)
                try:
                    code = proc.wait(timeout=self.timeout)
                    timed_out = False
                except subprocess.TimeoutExpired:
                    _stop(proc)
                    code, timed_out = proc.returncode, True
                finally:
                    with self._lock:
                        self._running.pop(shot.index, None)
            result.seconds = time.monotonic() - started
            stderr = errors.read_text(encoding="utf-8", errors="replace")
            _read_child_report(report, result)
        for leftover in stale_temporaries(shot.output):
            leftover.unlink(missing_ok=True)
        if timed_out:
            result.status = "timed-out"
            result.message = f"did not finish in {self.timeout:g} s and was stopped; its output was not written"
        elif self.stopping.is_set() and code != 0:
            result.status, result.message = "not-run", "stopped with the batch"
        elif code == 0:
            result.status = "baked"
        elif code < 0 or code > 2 and code != 130:
            result.status = "crashed"
            how = f"signal {-code}" if code < 0 else f"exit code {code}"
            result.message = f"Blender stopped abnormally ({how})" + _last_lines(stderr)
        else:
            result.status = "failed"
            result.message = _first_error(stderr) or f"the bake failed (exit code {code})"
        return result

    def stop_all(self) -> None:
        """Ask every running shot to stop (and kill it if it does not)."""
        self.stopping.set()
        with self._lock:
            running = list(self._running.values())
        for proc in running:
            _stop(proc)


def _is_fifo(path: Path) -> bool:
    try:
        return stat.S_ISFIFO(path.stat().st_mode)
    except OSError:
        return False


def _stop(proc: subprocess.Popen[bytes]) -> None:
    """Ask the process's session to stop (SIGTERM, which the command line takes as
    Ctrl-C: the bake removes its temporary file), then kill it if it has not stopped
    within :data:`GRACE_SECONDS`."""
    for sig, wait in ((signal.SIGTERM, GRACE_SECONDS), (signal.SIGKILL, None)):
        try:
            os.killpg(proc.pid, sig)
        except (ProcessLookupError, PermissionError):
            return
        try:
            proc.wait(timeout=wait)
            return
        except subprocess.TimeoutExpired:
            continue


def _read_child_report(path: Path, result: ShotResult) -> None:
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return
    objects = data.get("objects", [])
    result.objects_baked = sum(1 for o in objects if o.get("status") == "baked")
    result.objects_failed = sum(1 for o in objects if o.get("status") != "baked")
    errors = [f"{o.get('object')}: {o.get('error')}" for o in objects if o.get("error")]
    if errors:
        result.message = "; ".join(errors[:3]) + (f" (and {len(errors) - 3} more)" if len(errors) > 3 else "")


def _first_error(stderr: str) -> str | None:
    for line in stderr.splitlines():
        if line.startswith(f"{PROG}: error: ") or line.startswith(f"{PROG}: "):
            return line.split(": ", 2)[-1] if ": error: " in line else line[len(PROG) + 2:]
    return None


def _last_lines(stderr: str, count: int = 3) -> str:
    lines = [ln for ln in stderr.splitlines() if ln.strip()]
    return (": " + " | ".join(lines[-count:])) if lines else ""


# ---------------------------------------------------------------------------- the command
def cmd_batch(args: argparse.Namespace) -> int:
    out = Output.from_args(args)
    if args.range:
        try:
            count = len(read_shot_list(args.shot_list).shots)
        except SpecError as exc:
            raise UsageError(str(exc)) from None
        print(f"0-{count - 1}")
        return EXIT_OK
    listed = _checked(args)
    chosen = listed.shots if args.shot == -1 else (listed.shots[args.shot],)
    results = {s.index: ShotResult(s) for s in chosen}
    to_run = []
    for shot in chosen:
        if args.skip_done and is_done(shot):
            results[shot.index].status, results[shot.index].message = "skipped", "already done (its output is newer)"
        else:
            to_run.append(shot)
    runner = _Runner(args.jobs, args.timeout, out.verbose)
    progress = _Progress(out, len(chosen), len(chosen) - len(to_run), args.jobs)
    started = time.monotonic()
    # A farm cancels a task with SIGTERM, a user with Ctrl-C: both only ask the loop below
    # to stop.  Raising from the handler instead (KeyboardInterrupt) can land inside the
    # thread pool's bookkeeping with a future's lock held, and the batch then waits for
    # ever on the shot that finishes into it.
    stop = threading.Event()
    previous: dict[signal.Signals, Any] = {}
    if threading.current_thread() is threading.main_thread():
        for sig in (signal.SIGTERM, signal.SIGINT):
            previous[sig] = signal.signal(sig, lambda signum, frame: stop.set())
    pool = concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs, thread_name_prefix="pathglide-shot")
    try:
        futures = {pool.submit(runner.run, s, results[s.index]): s for s in to_run}
        pending = set(futures)
        while pending and not stop.is_set():
            done, pending = concurrent.futures.wait(pending, timeout=0.2, return_when=concurrent.futures.FIRST_COMPLETED)
            for f in done:
                progress.finished(f.result())
            progress.tick(running=min(len(pending), args.jobs))
    except KeyboardInterrupt:  # not the main thread: the handlers above are not installed
        stop.set()
    finally:
        interrupted = stop.is_set()
        if interrupted:
            runner.stop_all()
        pool.shutdown(wait=True, cancel_futures=True)
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    progress.end()
    wall = time.monotonic() - started
    rows = [results[s.index] for s in chosen]
    counts = {status: sum(1 for r in rows if r.status == status)
              for status in ("baked", "skipped", "failed", "crashed", "timed-out", "not-run")}
    report = {
        "pathglide": __version__, "shot_list": str(listed.path), "jobs": args.jobs, "timeout": args.timeout,
        "seconds": round(wall, 3), "counts": counts, "ok": counts["baked"] + counts["skipped"] == len(rows),
        "shots": [r.to_dict() for r in rows],
    }
    for r in rows:
        if r.status in ("failed", "crashed", "timed-out"):
            out.error(f"shot {r.shot.index} ({r.shot.name}): {r.status}: {r.message}")
    if not out.write_report(args.report, report):
        return EXIT_FAILED
    summary = ", ".join(f"{n} {status}" for status, n in counts.items() if n)
    out.summary(f"{len(rows)} shot(s) in {_clock(wall)}: {summary}")
    if interrupted:
        print(f"{PROG}: batch interrupted; finished shots are kept, the others can be resumed with --skip-done",
              file=sys.stderr)
        return 130
    return EXIT_OK if report["ok"] else EXIT_FAILED


def _checked(args: argparse.Namespace) -> ShotList:
    """The shot list and flags, every problem found before any shot starts."""
    if args.jobs < 1:
        raise UsageError(f"--jobs must be 1 or more, got {args.jobs}")
    if args.timeout is not None and not args.timeout > 0:
        raise UsageError(f"--timeout must be a positive number of seconds, got {args.timeout:g}")
    try:
        listed = read_shot_list(args.shot_list)
    except SpecError as exc:
        raise UsageError(str(exc)) from None
    if not -1 <= args.shot < len(listed.shots):
        raise UsageError(f"--shot {args.shot}: the list has {len(listed.shots)} shot(s), numbered 0 to "
                         f"{len(listed.shots) - 1} (-1: all)")
    for shot in listed.shots if args.shot == -1 else (listed.shots[args.shot],):
        try:
            check_writable(shot.output, f"output of shot {shot.index} (line {shot.line})")
        except UsageError as exc:
            raise UsageError(f"{listed.path.name}: {exc}") from None
    if args.report not in (None, "-"):
        check_writable(Path(args.report).absolute(), "report")
    return listed


class _Progress:
    """One updating line on a terminal; one JSON line per finished shot elsewhere."""

    def __init__(self, out: Output, total: int, skipped: int, jobs: int) -> None:
        self.out, self.total, self.jobs = out, total, jobs
        self.counts = {"baked": 0, "failed": 0, "skipped": skipped}
        self.started = time.monotonic()
        self.durations: list[float] = []
        self.tty = out.shows_progress
        self.shown = False

    def finished(self, result: ShotResult) -> None:
        key = "baked" if result.status == "baked" else "skipped" if result.status == "skipped" else "failed"
        self.counts[key] += 1
        if result.status in ("baked", "failed", "crashed", "timed-out"):
            self.durations.append(result.seconds)
        if not self.tty and not self.out.quiet and not self.out.report_to_stdout:
            print(json.dumps(result.to_dict()), flush=True)

    def tick(self, running: int) -> None:
        if not self.tty:
            return
        done = sum(self.counts.values())
        elapsed = time.monotonic() - self.started
        left = ""
        if self.durations and done < self.total:
            mean = sum(self.durations) / len(self.durations)
            left = f", ~{_clock(mean * (self.total - done) / self.jobs)} left"
        line = (f"{PROG}: {done}/{self.total} shots: {self.counts['baked']} baked, {self.counts['failed']} failed, "
                f"{running} running, {_clock(elapsed)} elapsed{left}")
        sys.stderr.write("\r" + line + "\x1b[K")
        sys.stderr.flush()
        self.shown = True

    def end(self) -> None:
        if self.shown:
            sys.stderr.write("\r\x1b[K")
            sys.stderr.flush()


def _clock(seconds: float) -> str:
    s = int(round(seconds))
    return f"{s // 3600}:{s % 3600 // 60:02d}:{s % 60:02d}" if s >= 3600 else f"{s // 60}:{s % 60:02d}"


__all__ = ["ShotResult", "cmd_batch", "is_done", "stale_temporaries", "worker_command"]
