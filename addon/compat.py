"""Every difference between the supported Blender versions lives here.

Supported: Blender 4.2 LTS, 4.5 LTS and 5.0.

Policy
------
* Detect features, not version numbers, wherever an API difference can be detected:
  ``SLOTTED_ACTIONS`` is true from Blender 4.4 on, where actions have layers and slots
  and an object animates through its assigned *slot*.
* Never touch ``Action.fcurves`` on slotted Blender: on 4.4/4.5 it is a legacy proxy
  with traps (``fcurves.new`` on an assigned action creates a slot the object does not
  use, and the object silently does not animate); on 5.0 it is gone.
* Nothing outside this module checks ``bpy.app.version`` or reaches for an
  API that exists only on some versions.

Channels are read and written through the object's assigned action and slot:

==============  ============================  ================================================
Blender         F-Curves of an object         create an F-Curve
==============  ============================  ================================================
4.2             ``action.fcurves``            ``action.fcurves.new(path, index=, action_group=)``
4.4, 4.5, 5.0   channelbag of assigned slot   ``action.fcurve_ensure_for_datablock(obj, ...)``
==============  ============================  ================================================
"""

from __future__ import annotations

from typing import Any, cast

import bpy
from bpy_extras import anim_utils

#: Layered actions with slots (Blender 4.4 and later).
SLOTTED_ACTIONS: bool = hasattr(bpy.types, "ActionSlot")

#: ``fcurve_ensure_for_datablock`` takes ``group_name`` (Blender 5.0; not 4.4/4.5).
_ENSURE_TAKES_GROUP: bool = SLOTTED_ACTIONS and (
    # A type's ``bl_rna`` is its Struct (the stubs say BlenderRNA, which has no functions).
    "group_name" in cast(bpy.types.Struct, bpy.types.Action.bl_rna).functions["fcurve_ensure_for_datablock"].parameters
)


#: Whether a ``PointerProperty`` may have a ``poll`` callback.  Measured: on Blender
#: 4.2 (the bpy wheel) a registered poll callback makes the process crash at exit
#: (signal 11) even after the class is unregistered; 4.5 and 5.0 are fine.  Without
#: poll the picker lists every object and the bake itself rejects non-curves.
POINTER_POLL_SAFE: bool = bpy.app.version[:2] != (4, 2)


def pointer_poll(function: Any) -> dict[str, Any]:
    """``poll=function`` for a PointerProperty where that is safe, else nothing."""
    return {"poll": function} if POINTER_POLL_SAFE else {}


def blender_version_string() -> str:
    """``"4.5.17"``: the running Blender's version."""
    return ".".join(str(v) for v in bpy.app.version)


# ---------------------------------------------------------------------------- actions
def assigned_action(obj: bpy.types.Object) -> bpy.types.Action | None:
    """The action an object animates with, or None."""
    ad = obj.animation_data
    return ad.action if ad is not None else None


def ensure_action(obj: bpy.types.Object, name: str) -> tuple[bpy.types.Action, bool]:
    """The object's action, creating and assigning a new one if it has none.

    On slotted Blender the object also gets a slot of that action if it has none, so
    the slot (and its identifier) is known before any F-Curve is written.

    Returns
    -------
    action : bpy.types.Action
    created : bool
        True when this call created the action.
    """
    ad = obj.animation_data or obj.animation_data_create()
    action = ad.action
    created = action is None
    if action is None:
        # Assign before creating any F-Curve: on slotted Blender the F-Curves must go
        # into the channelbag of the slot the object uses (see the module docstring).
        action = ad.action = bpy.data.actions.new(name)
    if SLOTTED_ACTIONS and ad.action_slot is None:
        ad.action_slot = action.slots.new(id_type="OBJECT", name=obj.name)
    return action, created


def _channelbag(obj: bpy.types.Object) -> Any:
    ad = obj.animation_data
    if ad is None or ad.action is None or ad.action_slot is None:
        return None
    return anim_utils.action_get_channelbag_for_slot(ad.action, ad.action_slot)


def object_fcurves(obj: bpy.types.Object) -> list[bpy.types.FCurve]:
    """The F-Curves that animate ``obj`` (its assigned action and slot), maybe empty."""
    action = assigned_action(obj)
    if action is None:
        return []
    if not SLOTTED_ACTIONS:
        return list(action.fcurves)
    bag = _channelbag(obj)
    return list(bag.fcurves) if bag is not None else []


def find_fcurve(obj: bpy.types.Object, data_path: str, index: int) -> bpy.types.FCurve | None:
    """The F-Curve animating ``data_path[index]`` of ``obj``, or None."""
    action = assigned_action(obj)
    if action is None:
        return None
    if not SLOTTED_ACTIONS:
        return action.fcurves.find(data_path, index=index)
    bag = _channelbag(obj)
    return bag.fcurves.find(data_path, index=index) if bag is not None else None


def ensure_fcurve(obj: bpy.types.Object, data_path: str, index: int, group: str) -> bpy.types.FCurve:
    """The F-Curve for ``data_path[index]`` in the object's action, created if needed.

    The object must already have an action (:func:`ensure_action`).
    """
    action = assigned_action(obj)
    if action is None:
        raise RuntimeError(f"{obj.name!r} has no action; call ensure_action first")
    existing = find_fcurve(obj, data_path, index)
    if existing is not None:
        return existing
    if not SLOTTED_ACTIONS:
        return action.fcurves.new(data_path, index=index, action_group=group)
    if _ENSURE_TAKES_GROUP:
        # Blender 5.0 only: the stubs are 4.5's.
        return action.fcurve_ensure_for_datablock(obj, data_path, index=index, group_name=group)  # type: ignore[call-arg]
    fcurve = action.fcurve_ensure_for_datablock(obj, data_path, index=index)
    bag = _channelbag(obj)
    if bag is not None:
        fcurve.group = bag.groups.get(group) or bag.groups.new(group)
    return fcurve


def remove_fcurve(obj: bpy.types.Object, fcurve: bpy.types.FCurve) -> None:
    """Remove one of the object's F-Curves from its action."""
    action = assigned_action(obj)
    if action is None:
        return
    if not SLOTTED_ACTIONS:
        action.fcurves.remove(fcurve)
        return
    bag = _channelbag(obj)
    if bag is not None:
        bag.fcurves.remove(fcurve)


def action_other_users(obj: bpy.types.Object) -> list[str]:
    """Names of other data-blocks animated by the same channels as ``obj``.

    On 4.2 that is every other user of the action; on slotted Blender, every other
    user of the object's slot (other slots of the same action are independent).
    """
    ad = obj.animation_data
    if ad is None or ad.action is None:
        return []
    if SLOTTED_ACTIONS:
        slot = ad.action_slot
        if slot is None:
            return []
        return [idb.name for idb in slot.users() if idb != obj]
    action = ad.action
    if action.users - int(action.use_fake_user) <= 1:
        return []
    # Other users: an object with it as its action, or playing it in an NLA strip.
    others = []
    for o in bpy.data.objects:
        oad = o.animation_data
        if o == obj or oad is None:
            continue
        if oad.action == action or any(st.action == action for tr in oad.nla_tracks for st in tr.strips):
            others.append(o.name)
    if not others:
        others.append(f"{action.users - 1} other data-block(s)")
    return others


def is_only_slot(obj: bpy.types.Object) -> bool:
    """Whether the object's assigned slot is the only slot of its action (always True
    without slots, on 4.2)."""
    if not SLOTTED_ACTIONS:
        return True
    ad = obj.animation_data
    if ad is None or ad.action is None or ad.action_slot is None:
        return False
    return len(ad.action.slots) == 1


def slot_identifier(obj: bpy.types.Object) -> str:
    """Identifier of the object's assigned action slot (``""`` on 4.2 or without one)."""
    if not SLOTTED_ACTIONS:
        return ""
    ad = obj.animation_data
    slot = ad.action_slot if ad is not None else None
    return slot.identifier if slot is not None else ""


def action_is_empty(action: bpy.types.Action) -> bool:
    """True when the action holds no F-Curves at all (in any slot)."""
    if not SLOTTED_ACTIONS:
        return len(action.fcurves) == 0
    for layer in action.layers:
        for strip in layer.strips:
            for bag in getattr(strip, "channelbags", ()):
                if len(bag.fcurves):
                    return False
    return True


def unassign_action(obj: bpy.types.Object) -> None:
    """Detach the action from ``obj`` (slot assignment goes with it)."""
    ad = obj.animation_data
    if ad is not None:
        ad.action = None



# ---------------------------------------------------------------------------- grease pencil
# 4.2 has the legacy Grease Pencil (object type GPENCIL; layer.active_frame.strokes,
# points with ``co``).  From 4.3 the new one (object type GREASEPENCIL) keeps strokes
# as curves in a drawing: ``layer.current_frame().drawing`` with a ``position`` point
# attribute and ``curve_offsets``.  Both are read in bulk, in object space.
GREASE_PENCIL_TYPES = ("GPENCIL", "GREASEPENCIL")


def grease_pencil_strokes(obj: bpy.types.Object) -> tuple[str, list[tuple[Any, bool]]]:
    """Strokes of the active layer at the current frame, in object space (the layer's
    own transform applied).

    Returns
    -------
    layer : str
        The layer's name.
    strokes : list of (ndarray of shape (n, 3), bool)
        Points and whether the stroke is closed (cyclic), in drawing order.

    Raises
    ------
    LookupError
        No active layer, or no drawing at the current frame (the message says which).
    """
    import numpy as np

    # Either generation of grease pencil (4.2's GPENCIL is not in the 4.5 stubs).
    data: Any = obj.data
    kind: str = obj.type
    layer = data.layers.active
    if layer is None:
        raise LookupError(f"the grease pencil {obj.name!r} has no active layer")
    if kind == "GPENCIL":
        frame = layer.active_frame
        if frame is None:
            raise LookupError(f"layer {layer.info!r} of {obj.name!r} has no drawing at the current frame")
        strokes = []
        matrix = np.array(layer.matrix_layer, dtype=np.float64) if hasattr(layer, "matrix_layer") else np.eye(4)
        for stroke in frame.strokes:
            co = np.empty(3 * len(stroke.points))
            stroke.points.foreach_get("co", co)
            strokes.append((co.reshape(-1, 3) @ matrix[:3, :3].T + matrix[:3, 3], bool(stroke.use_cyclic)))
        return layer.info, strokes
    frame = layer.current_frame()
    if frame is None or frame.drawing is None:
        raise LookupError(f"layer {layer.name!r} of {obj.name!r} has no drawing at the current frame")
    drawing = frame.drawing
    if len(drawing.strokes) == 0:
        # An empty drawing still reports one curve offset, which foreach_get refuses.
        return layer.name, []
    position = drawing.attributes.get("position")
    count = len(position.data) if position is not None else 0
    co = np.empty(3 * count)
    if count and position is not None:
        position.data.foreach_get("vector", co)
    offsets = np.empty(len(drawing.curve_offsets), dtype=np.int64)
    drawing.curve_offsets.foreach_get("value", offsets)
    cyclic_attr = drawing.attributes.get("cyclic")
    cyclic = np.zeros(max(len(offsets) - 1, 0), dtype=bool)
    if cyclic_attr is not None and len(cyclic):
        cyclic_attr.data.foreach_get("value", cyclic)
    # The layer's own transform (translation, rotation, scale, parent) maps to object space.
    matrix = np.array(layer.matrix_local, dtype=np.float64)
    co = co.reshape(-1, 3) @ matrix[:3, :3].T + matrix[:3, 3]
    return layer.name, [(co[a:b], bool(c)) for a, b, c in zip(offsets[:-1], offsets[1:], cyclic)]


def material_node_tree(material: bpy.types.Material) -> bpy.types.ShaderNodeTree:
    """The material's node tree, made to be used: 5.0 gives every material one and
    deprecates ``use_nodes``; before it, ``use_nodes`` makes it."""
    if material.node_tree is None:
        material.use_nodes = True
    tree = material.node_tree
    assert tree is not None
    return tree
