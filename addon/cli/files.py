"""The files a command reads and writes: checked before Blender opens anything, the
input opened, the output saved atomically, and its size estimated before it is written."""

from __future__ import annotations

import argparse
import os
import shutil
from pathlib import Path

import bpy

from ...core.files import atomic_path
from .output import Output
from .parser import UsageError

#: Bytes a baked key costs in a saved .blend (its F-Curve point, handles and flags),
#: measured by saving 10 objects x 2000 frames x 7 channels: 72.8 on 4.2 and 4.5, 9.1
#: on 5.0, which compresses files by default (Preferences > Save & Load > Compress).
BYTES_PER_KEY = {False: 73, True: 10}
#: Outputs larger than this are announced before they are written.
LARGE_OUTPUT = 200 * 2**20


def check_files(args: argparse.Namespace, spec: Path | None = None) -> tuple[Path, Path]:
    """The input and output of a command that reads one .blend and writes another,
    checked before Blender opens anything: the input exists and is never the output,
    the output is a ``.blend`` in a folder that exists and can be written, and the report
    (``args.report``, ``-`` for standard output) overwrites nothing the command reads."""
    # Absolute paths: Blender resolves a relative path against the folder it started
    # in, Python against the current one; they differ when a script changed folder.
    src = Path(args.input).absolute()
    dst = src if args.in_place else Path(args.output).absolute()
    if args.report is not None and args.report != "-":
        args.report = str(Path(args.report).absolute())
    if not src.is_file():
        raise UsageError(f"the input file {str(src)!r} does not exist")
    if not args.in_place and same_file(src, dst):
        raise UsageError(
            "the output must be a different file from the input (the input is never modified; "
            "--in-place writes over it on purpose)"
        )
    check_writable(dst, "output")
    if not args.in_place and dst.suffix.lower() != ".blend":
        raise UsageError(f"the output must be a .blend file, got {str(args.output)!r}")
    if args.report is not None and args.report != "-":
        for other, what in ((src, "input"), (dst, "output"), (spec, "spec")):
            if other is not None and same_file(Path(args.report), other):
                raise UsageError(f"the report must be a different file from the {what}")
        check_writable(Path(args.report), "report")
    return src, dst


def check_writable(path: Path, what: str) -> None:
    """A file can be written at ``path``: it is no folder, and its folder exists and is writable."""
    if path.is_dir():
        raise UsageError(f"the {what} {str(path)!r} is a folder; give a file name")
    folder = path.parent if str(path.parent) else Path(".")
    if not folder.is_dir():
        raise UsageError(f"the {what} folder {str(folder)!r} does not exist (make it first)")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise UsageError(f"the {what} folder {str(folder)!r} is not writable")


def same_file(a: Path, b: Path) -> bool:
    return a.resolve() == b.resolve() or (a.exists() and b.exists() and os.path.samefile(a, b))


def open_input(src: Path, out: Output) -> bool:
    """Open the input .blend; False (the reason said) when Blender cannot."""
    try:
        with out.blender_speaking():
            bpy.ops.wm.open_mainfile(filepath=str(src), load_ui=False)
    except RuntimeError as exc:
        out.error(f"cannot open {str(src)!r}: {str(exc).strip()}")
        return False
    return True


def save_output(dst: Path, out: Output, backup: bool = False) -> str | None:
    """Save a copy of the open file to ``dst`` atomically; the reason it failed, or None.

    With ``backup`` (``--in-place``) the file being replaced is first copied to
    ``dst.blend1``, Blender's own name for the previous version.  An interruption
    leaves ``dst`` as it was (the temporary file is removed).
    """
    try:
        with atomic_path(dst) as tmp:
            with out.blender_speaking():
                bpy.ops.wm.save_as_mainfile(filepath=str(tmp), copy=True, check_existing=False)
            if backup and dst.exists():
                with atomic_path(dst.with_name(dst.name + "1")) as previous:
                    shutil.copy2(dst, previous)
    except (OSError, RuntimeError) as exc:
        out.error(f"cannot write {str(dst)!r}: {str(exc).strip()}")
        return str(exc)
    return None


def estimated_size(keys: int) -> int:
    """Bytes that ``keys`` new keys add to a saved file (about; see :data:`BYTES_PER_KEY`)."""
    prefs = bpy.context.preferences
    compressed = prefs is not None and bool(prefs.filepaths.use_file_compression)
    return keys * BYTES_PER_KEY[compressed]


def say_if_large(keys: int, dst: Path, out: Output) -> None:
    """Warn before a very large output is written, with its estimated size."""
    size = estimated_size(keys)
    if size > LARGE_OUTPUT:
        out.warning(
            f"{dst.name} will be about {size / 2**20:,.0f} MB ({keys:,} keys; Blender holds them in memory "
            "while it saves). `step` writes fewer keys."
        )
