"""What the panels and operators take from Blender, typed as Blender gives it to them.

The bpy stubs type a panel's ``layout`` and the context's ``active_object``,
``collection``, ``view_layer`` and ``window_manager`` as optional: they can be None
outside ``draw``, without a selection, in a window-less context.  Here they are read
where Blender has set them: a layout while drawing, an active object once ``poll``
has checked for it, the rest in an operator run from the user interface.
"""

from __future__ import annotations

from typing import Literal, TypeVar, cast

import bpy

T = TypeVar("T")

#: What ``execute`` and ``invoke`` of an operator return.
OperatorResult = set[Literal["RUNNING_MODAL", "CANCELLED", "FINISHED", "PASS_THROUGH", "INTERFACE"]]


def present(value: T | None, what: str) -> T:
    """``value``, which Blender sets where it is read (``what`` says what it is)."""
    assert value is not None, f"Blender gives {what} here"
    return value


def layout_of(ui: bpy.types.Panel | bpy.types.Menu | bpy.types.Operator) -> bpy.types.UILayout:
    """The layout a panel, menu or operator dialog draws into (inside ``draw``)."""
    return present(ui.layout, "a layout while drawing")


def active_object(context: bpy.types.Context) -> bpy.types.Object:
    """The active object, where ``poll`` made sure there is one."""
    return present(context.active_object, "the active object poll() asked for")


def select_only(context: bpy.types.Context, obj: bpy.types.Object) -> None:
    """Make ``obj`` the only selected object and the active one (a curve an operator made)."""
    for other in context.selected_objects:
        other.select_set(False)
    obj.select_set(True)
    if context.view_layer is not None:
        context.view_layer.objects.active = obj


def active_bone(obj: bpy.types.Object | None) -> str | None:
    """The bone the Bake panel bakes: the active bone of an armature in Pose Mode, else None.

    The armature's panel settings (path, timing, orientation) are used for its bones:
    the bone baked is the active one, named on the panel ("Bone: Hand").
    """
    if obj is None or obj.type != "ARMATURE" or obj.mode != "POSE" or obj.pose is None:
        return None
    active = cast(bpy.types.Armature, obj.data).bones.active
    if active is None or active.name not in obj.pose.bones:
        return None
    return str(active.name)
