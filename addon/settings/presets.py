"""Where presets live: the factory ones in the package, the user's in Blender's
configuration (the extension's user folder)."""

from __future__ import annotations

from pathlib import Path

import bpy

from ...core.requests.presets import Preset, load_presets

# "bl_ext.user_default.pathglide" inside Blender, "pathglide" in a Python environment.
_PACKAGE = __package__.rpartition(".")[0]


def user_preset_dir(kind: str = "motion", create: bool = False) -> Path:
    """Folder of the user's presets of a kind."""
    try:
        return Path(bpy.utils.extension_path_user(_PACKAGE, path=f"presets/{kind}", create=create))
    except ValueError:
        # Not running as an installed extension (the bpy wheel, `python -m`):
        # keep user presets in Blender's user configuration instead.
        return Path(bpy.utils.user_resource("CONFIG", path=f"pathglide/presets/{kind}", create=create))


def all_presets(kind: str = "motion") -> dict[str, Preset]:
    """Factory and user presets of a kind by name (user presets override factory ones)."""
    return load_presets(user_dir=user_preset_dir(kind), kind=kind)
