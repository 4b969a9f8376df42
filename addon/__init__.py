"""The Blender side of Pathglide: everything that imports ``bpy``.

- :mod:`.compat` -- every difference between Blender 4.2, 4.5 and 5.0;
- :mod:`.scene_io` -- curves to core paths, world matrices over frames;
- :mod:`.keyframes` -- bulk keyframe writing and removal;
- :mod:`.bake` -- the one bake function (operator, CLI and API all call it);
- :mod:`.properties` -- per-object settings and the bake record;
- :mod:`.operators`, :mod:`.panels`, :mod:`.presets`, :mod:`.path_tools`, :mod:`.timing_ui`,
  :mod:`.orientation_ui`, :mod:`.smoothing` -- the user interface;
- :mod:`.cli` -- ``pathglide ...`` and ``blender -c pathglide ...``;
- :mod:`.api` -- ``pathglide.bake(...)`` for scripts.
"""

from __future__ import annotations

import atexit

import bpy

from . import cli, operators, orientation_ui, panels, path_tools, presets, properties, smoothing, timing_ui

_CLASSES = (
    properties.CLASSES + presets.CLASSES + operators.CLASSES + path_tools.CLASSES + smoothing.CLASSES + timing_ui.CLASSES
    + orientation_ui.CLASSES + panels.CLASSES
)
_register_classes, _unregister_classes = bpy.utils.register_classes_factory(_CLASSES)
_state: dict[str, object] = {"registered": False, "cli": None, "atexit": False}


def register() -> None:
    """Register classes, the ``Object.pathglide`` settings and ``blender -c pathglide``."""
    _register_classes()
    properties.register_properties()
    timing_ui.register_previews()
    _state["cli"] = bpy.utils.register_cli_command("pathglide", cli.main)
    _state["registered"] = True


def unregister() -> None:
    """Undo :func:`register`, in reverse order."""
    if _state["cli"] is not None:
        bpy.utils.unregister_cli_command(_state["cli"])
        _state["cli"] = None
    timing_ui.unregister_previews()
    properties.unregister_properties()
    _unregister_classes()
    _state["registered"] = False


def is_registered() -> bool:
    """Whether this copy of Pathglide is registered in the running Blender."""
    return bool(_state["registered"])


def ensure_registered(at_exit: bool = False) -> bool:
    """Register unless this copy (or another enabled copy) already is.

    Scripts that ``import pathglide`` in a plain Python with the ``bpy`` wheel call
    this through the API.  Blender 4.2/4.5 can crash at exit while classes are still
    registered, so ``at_exit=True`` unregisters again when Python exits.

    Returns
    -------
    bool
        True when this call registered (the caller may then unregister).
    """
    if _state["registered"] or hasattr(bpy.types.Object, "pathglide"):
        return False
    register()
    if at_exit and not _state["atexit"]:
        atexit.register(_unregister_at_exit)
        _state["atexit"] = True
    return True


def _unregister_at_exit() -> None:
    if _state["registered"]:
        unregister()
