"""The Blender side of Pathglide: everything that imports ``bpy``.

Layers, each importing only those below it (``tests/core/package/test_layers.py`` holds it):

- :mod:`.ui` -- panels, operators, menus, timing pictures;
- :mod:`.cli` and :mod:`.api` -- ``pathglide ...`` / ``blender -c pathglide ...`` and
  ``pathglide.bake(...)`` for scripts;
- :mod:`.bake` -- the one bake (plan, sample, write, segments, Clear Bake) and smoothing;
- :mod:`.settings` -- what Pathglide keeps in the file: each object's settings, bake
  segments and record, and their conversion to bake options; user presets;
- :mod:`.scene` -- reading paths, transforms and keys from the scene, making curves;
- :mod:`.compat` -- every difference between Blender 4.2, 4.5 and 5.0.

:mod:`.registration` registers the classes; this module adds ``blender -c pathglide``.
"""

from __future__ import annotations

import bpy

from . import cli, registration
from .registration import ensure_registered, is_registered

__all__ = ["ensure_registered", "is_registered", "register", "unregister"]

_cli: list[object] = []


def register() -> None:
    """Register the classes, the ``Object.pathglide`` settings and ``blender -c pathglide``."""
    registration.register_classes()
    if not _cli:
        # It returns the handle unregister_cli_command takes (the stubs say None).
        _cli.append(bpy.utils.register_cli_command("pathglide", cli.main))  # type: ignore[func-returns-value]


def unregister() -> None:
    """Undo :func:`register`, in reverse order."""
    while _cli:
        bpy.utils.unregister_cli_command(_cli.pop())
    registration.unregister_classes()
