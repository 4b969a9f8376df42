"""Registering Pathglide's classes, the ``Object.pathglide`` and ``Scene.pathglide_surface``
settings with Blender.

Blender calls :func:`..register` when the extension is enabled; scripts and the
command line in a Python with the ``bpy`` wheel call :func:`ensure_registered`, which
does the same unless some copy of Pathglide is registered already.  The ``blender -c
pathglide`` command is registered by the package (:mod:`pathglide.addon`), not here,
so the command line can register the classes it needs without importing itself.
"""

from __future__ import annotations

import atexit
import sys
from types import ModuleType

import bpy

from .settings import avoid as avoid_settings
from .settings import properties
from .settings import surface as surface_settings
from .ui import CLASSES, MENUS, preview
from .ui import timing as timing_ui

_CLASSES: tuple[type, ...] = properties.CLASSES + surface_settings.CLASSES + avoid_settings.CLASSES + CLASSES
_state: dict[str, bool] = {"registered": False, "atexit": False}


# What bpy.utils.register_classes_factory makes (its stub says it returns None).
def _register_classes() -> None:
    for cls in _CLASSES:
        bpy.utils.register_class(cls)


def _unregister_classes() -> None:
    for cls in reversed(_CLASSES):
        bpy.utils.unregister_class(cls)


def register_classes() -> None:
    """Register every class, the ``Object.pathglide`` settings, the timing pictures, Live
    Preview's switch and file-load handler (:mod:`.ui.preview`) and the menu entries (File › Import).

    Either order of a script works: baking first (which registers this copy through
    :func:`ensure_registered`) and then enabling the extension finds this copy
    registered and leaves it so; enabling another copy (the ``bl_ext`` one after the
    ``pathglide`` package of a Python environment, or the other way round) takes over
    from the copy registered before, instead of failing with "already registered".
    """
    if _state["registered"]:
        return
    for other in _other_registered_copies():
        other.unregister_classes()
    _register_classes()
    properties.register_properties()
    surface_settings.register_properties()
    avoid_settings.register_properties()
    timing_ui.register_previews()
    preview.register()
    for menu, draw in MENUS:
        getattr(bpy.types, menu).append(draw)
    _state["registered"] = True


def unregister_classes() -> None:
    """Undo :func:`register_classes`, in reverse order."""
    for menu, draw in reversed(MENUS):
        getattr(bpy.types, menu).remove(draw)
    preview.unregister()
    timing_ui.unregister_previews()
    avoid_settings.unregister_properties()
    surface_settings.unregister_properties()
    properties.unregister_properties()
    _unregister_classes()
    _state["registered"] = False


def _other_registered_copies() -> list[ModuleType]:
    """The registration modules of other copies of Pathglide that are registered now."""
    own = sys.modules[__name__]
    return [
        module for name, module in list(sys.modules.items())
        if name.endswith(".addon.registration") and module is not own
        and getattr(module, "is_registered", lambda: False)()
    ]


def is_registered() -> bool:
    """Whether this copy of Pathglide is registered in the running Blender."""
    return _state["registered"]


def ensure_registered(at_exit: bool = False) -> bool:
    """Register unless this copy (or another enabled copy) already is.

    Blender 4.2/4.5 can crash at exit while classes are still registered, so
    ``at_exit=True`` unregisters again when Python exits.

    Returns
    -------
    bool
        True when this call registered (the caller may then :func:`unregister_classes`).
    """
    if _state["registered"] or hasattr(bpy.types.Object, "pathglide"):
        return False
    register_classes()
    if at_exit and not _state["atexit"]:
        atexit.register(_unregister_at_exit)
        _state["atexit"] = True
    return True


def _unregister_at_exit() -> None:
    if _state["registered"]:
        unregister_classes()
