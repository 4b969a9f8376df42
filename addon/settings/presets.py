"""Where presets live: the factory ones in the package, the user's in Blender's configuration.

One user folder for every front end -- the panel, ``blender -c pathglide`` and the
``pathglide`` command of a Python with the ``bpy`` wheel -- so a preset saved in the
panel is one the command line can name: ``<config>/pathglide/presets/<kind>`` in the
running Blender version's configuration (``bpy.utils.user_resource("CONFIG")``).

Presets saved by version 0.1.0 from the panel went to the extension's own user folder;
they are still read from there, below the ones in the configuration.
"""

from __future__ import annotations

from pathlib import Path

import bpy

from ...core.requests.presets import Preset, load_presets

# "bl_ext.user_default.pathglide" inside Blender, "pathglide" in a Python environment.
_PACKAGE = (__package__ or "").rpartition(".")[0].rpartition(".")[0]


def user_preset_dir(kind: str = "motion", create: bool = False) -> Path:
    """Folder of the user's presets of a kind, the same for every front end."""
    return Path(bpy.utils.user_resource("CONFIG", path=f"pathglide/presets/{kind}", create=create))


def _extension_preset_dir(kind: str) -> Path | None:
    """Where version 0.1.0 saved the panel's presets (only when running as an extension)."""
    try:
        return Path(bpy.utils.extension_path_user(_PACKAGE, path=f"presets/{kind}", create=False))
    except ValueError:
        return None  # not an installed extension: the bpy wheel, ``python -m``


def all_presets(kind: str = "motion") -> dict[str, Preset]:
    """Factory and user presets of a kind by name (user presets override factory ones)."""
    presets = {}
    legacy = _extension_preset_dir(kind)
    if legacy is not None and legacy.is_dir():
        presets.update({n: p for n, p in load_presets(user_dir=legacy, kind=kind).items() if p.is_user})
    found = load_presets(user_dir=user_preset_dir(kind), kind=kind)
    # Factory presets first, then 0.1.0's extension folder, then the configuration's.
    return {**{n: p for n, p in found.items() if not p.is_user}, **presets, **{n: p for n, p in found.items() if p.is_user}}
