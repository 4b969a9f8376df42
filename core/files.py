"""Writing output files atomically: a reader sees the old file or the new one, never half.

Each output is written to a temporary file in the destination folder, flushed, and
renamed over the destination (``os.replace`` is atomic within one file system).  A
crash or an error leaves the destination as it was and removes the temporary file.
"""

from __future__ import annotations

import contextlib
import os
import uuid
from collections.abc import Iterator
from pathlib import Path


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; on success rename it to ``path``.

    The caller writes the whole file to the yielded path (for example Blender's
    ``save_as_mainfile``); if the block raises (an interruption too), the temporary
    file is removed and ``path`` is untouched.  The folder must exist: a missing one
    is more often a typing mistake than a wish.
    """
    dest = Path(path)
    if not dest.parent.is_dir():
        raise FileNotFoundError(f"the folder {str(dest.parent)!r} does not exist")
    # The temporary file is not created here: Blender keeps a backup ("name.blend1")
    # of any file it saves over, and there must be nothing to back up.
    # It keeps the destination's suffix, which Blender may insist on (".blend").
    tmp = dest.with_name(f".{dest.stem}.{uuid.uuid4().hex[:12]}.tmp{dest.suffix}")
    try:
        yield tmp
        if not tmp.exists() or tmp.stat().st_size == 0:
            raise OSError(f"nothing was written to {dest}")
        os.replace(tmp, dest)
    finally:
        tmp.unlink(missing_ok=True)


def write_text_atomic(path: str | os.PathLike[str], text: str) -> None:
    """Write a UTF-8 text file atomically (see :func:`atomic_path`)."""
    with atomic_path(path) as tmp:
        with open(tmp, "x", encoding="utf-8") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
