"""The package's version, read from the extension manifest (the one place it is written)."""

from __future__ import annotations

import tomllib
from pathlib import Path

#: The manifest sits at the package root, beside ``core/``.
MANIFEST = Path(__file__).resolve().parents[1] / "blender_manifest.toml"


def read_version() -> str:
    """The ``version`` of ``blender_manifest.toml`` (``"0+unknown"`` if it cannot be read)."""
    try:
        return str(tomllib.loads(MANIFEST.read_text(encoding="utf-8"))["version"])
    except (OSError, KeyError, tomllib.TOMLDecodeError):
        return "0+unknown"


__version__ = read_version()
