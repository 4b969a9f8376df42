"""Pathglide: exact, fast path animation for Blender.

Objects and cameras travel along curves at a speed you choose, facing where you want,
and the result is baked as keyframes.  Three ways in, one bake:

- the **sidebar panel** (3D viewport, N panel, tab "Pathglide");
- the **command line**: ``pathglide bake ...`` in a Python environment with the
  ``bpy`` module, or ``blender -b -c pathglide bake ...``;
- **Python**: ``pathglide.bake(objects, path, frames=(1, 250), timing="sine")``.

This file is the extension's entry point (``register``/``unregister``) and the
package's public API.  Nothing here imports Blender until it is needed, so
``pathglide.core`` works in plain CPython.
"""

from __future__ import annotations

from importlib import import_module
from typing import Any

# Public names imported on first use: the ones that need Blender, and the version (so
# that importing this file on its own, as test collectors do, imports nothing else).
_LAZY = {
    "__version__": ".core.version",
    "bake": ".addon.api",
    "clear_bake": ".addon.api",
    "show_motion": ".addon.api",
    "hide_motion": ".addon.api",
    "smooth": ".addon.api",
    "surface_path": ".addon.api",
    "avoid": ".addon.api",
    "interpolate_keys": ".addon.api",
    "restore_keys": ".addon.api",
    "live_preview": ".addon.api",
    "BakeError": ".addon.bake",
    "main": ".addon.cli",
}

__all__ = ["register", "unregister", *sorted(_LAZY)]


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        return getattr(import_module(_LAZY[name], __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def register() -> None:
    """Register the extension's classes with Blender (called by Blender)."""
    from .addon import register as _register

    _register()


def unregister() -> None:
    """Unregister everything :func:`register` registered (called by Blender)."""
    from .addon import unregister as _unregister

    _unregister()
