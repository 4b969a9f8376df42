"""Blender tests' file and command-line helpers: save a copy of the scene, fingerprint a
file (to prove an input was left alone), run the ``pathglide`` command line in-process."""

from __future__ import annotations

import contextlib
import hashlib
import io
from pathlib import Path

import bpy

from pathglide.addon.cli import main


def save(tmp_path: Path, name: str = "scene.blend") -> Path:
    """The current scene saved as a copy (the session keeps its own file path)."""
    path = tmp_path / name
    bpy.ops.wm.save_as_mainfile(filepath=str(path), copy=True)
    return path


def digest(path: Path) -> str:
    """The file's SHA-256, to show it was not modified."""
    return hashlib.sha256(path.read_bytes()).hexdigest()


def cli(*argv: str) -> tuple[int, str]:
    """Run ``pathglide ARGV...`` in this process: its exit code and everything it printed."""
    err, out = io.StringIO(), io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
        code = main(list(argv))
    return code, err.getvalue() + out.getvalue()
