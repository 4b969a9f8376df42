"""Bake records: which keys are Pathglide's, the user's keys they replaced, Clear Bake.

A bake records on the object (``object.pathglide.record``) the channels, frames,
action and slot it wrote, the user's keys it replaced (held exactly) and, on the
first bake, the rotation mode and static transform it changed.  A re-bake and
Clear Bake trust the record only while it describes the object's current action
and slot (:func:`record_matches`).
"""

from __future__ import annotations

import json
from collections.abc import Iterable

import bpy

from ...core.errors import InvalidParameterError
from .. import compat
from ..settings.properties import PATHGLIDE_PG_bake_record, record_channels, settings_of
from . import keyframes


def record_matches(obj: bpy.types.Object) -> bool:
    """Whether the object's bake record describes its current action and slot.

    Only then are the keys in the recorded range Pathglide's own: after the user
    assigns another action or slot (or renames the action) they are the user's.
    """
    rec = settings_of(obj).record
    action = compat.assigned_action(obj)
    if not (rec.is_baked and action is not None and rec.action_name == action.name):
        return False
    slot = compat.slot_identifier(obj)
    if rec.slot_identifier == slot:
        return True
    # Baked in Blender 4.2 (no slots), opened in 4.4+: the legacy action became a
    # slotted one with a single slot, which is the one the keys went into.
    return not rec.slot_identifier and compat.is_only_slot(obj)


def owned_keys(obj: bpy.types.Object) -> tuple[set[tuple[str, int]], float, float] | None:
    """The keys of the object's last bake: (channels, first frame, last frame), if it has any."""
    if not record_matches(obj):
        return None
    rec = settings_of(obj).record
    return set(record_channels(rec)), rec.frame_start, rec.frame_end


def held_keys(rec: PATHGLIDE_PG_bake_record) -> list[dict]:
    """The user's keys a bake replaced, from its record (see keyframes.hold_keys)."""
    return json.loads(rec.held_keys_json) if rec.held_keys_json else []


def take_back(obj: bpy.types.Object) -> None:
    """Remove the recorded bake's keys and put back the user's keys it replaced."""
    rec = settings_of(obj).record
    keyframes.take_back(obj, record_channels(rec), rec.frame_start, rec.frame_end, held_keys(rec))
    rec.held_keys_json = ""


def clear_bake(objects: Iterable[bpy.types.Object]) -> list[str]:
    """Remove Pathglide's keys from objects and restore what the first bake changed.

    Keys outside the baked range and channels Pathglide did not bake are untouched;
    the user's keys a bake replaced (Replace Keys) are put back exactly (values,
    handles and their types, interpolation, easing, key type).  The rotation mode and
    the static location and rotation are restored, a Follow Path constraint the bake
    adopted is unmuted; an action the bake created is removed again once it is empty.  Every object is checked
    before any is changed.

    Returns
    -------
    list of str
        Names of the objects that had a bake to clear.

    Raises
    ------
    InvalidParameterError
        An object is linked from a library, shares its action with another object,
        or no longer uses the action and slot its bake went into; nothing is changed.
    """
    baked = [o for o in objects if settings_of(o).record.is_baked]
    for obj in baked:
        _check_clearable(obj)
    for obj in baked:
        _clear(obj)
    return [o.name for o in baked]


def _check_clearable(obj: bpy.types.Object) -> None:
    """Refuse to clear a bake whose keys may no longer be Pathglide's alone."""
    rec = settings_of(obj).record
    if obj.library is not None:
        raise InvalidParameterError(f"{obj.name!r} is linked from a library; it cannot be changed.", "object")
    if not record_matches(obj):
        action = compat.assigned_action(obj)
        slot = compat.slot_identifier(obj)
        now = f"the action {action.name!r}" if action is not None else "no action"
        if action is not None and slot:
            now += f" (slot {slot!r})"
        raise InvalidParameterError(
            f"{obj.name!r} was baked into the action {rec.action_name!r}"
            + (f" (slot {rec.slot_identifier!r})" if rec.slot_identifier else "")
            + f" but now uses {now}; assign it again to clear the bake. Nothing was changed.",
            "object",
        )
    others = compat.action_other_users(obj)
    if others:
        raise InvalidParameterError(
            f"{obj.name!r} shares its action with {', '.join(map(repr, others))}; clearing would change them "
            "too. Make the action single-user first. Nothing was changed.",
            "object",
        )


def _clear(obj: bpy.types.Object) -> None:
    """Take the bake's keys back, drop an action it created, restore the static values."""
    rec = settings_of(obj).record
    action = compat.assigned_action(obj)
    take_back(obj)
    if rec.created_action and action is not None and compat.action_is_empty(action):
        compat.unassign_action(obj)
        if action.users == 0:
            bpy.data.actions.remove(action)
    ad = obj.animation_data
    if rec.created_animation_data and ad is not None and ad.action is None and not len(ad.drivers) and not len(ad.nla_tracks):
        # The first bake added the animation data; nothing else uses it now.
        obj.animation_data_clear()
    # Static values come back component by component: a user's curve on location X
    # must not keep the baked Y and Z.
    remaining = {(fc.data_path, fc.array_index) for fc in compat.object_fcurves(obj)}
    if rec.previous_rotation_mode:
        obj.rotation_mode = rec.previous_rotation_mode
    for data_path, previous in (
        ("location", rec.previous_location),
        ("rotation_quaternion", rec.previous_rotation_quaternion),
        ("rotation_euler", rec.previous_rotation_euler),
        ("rotation_axis_angle", rec.previous_rotation_axis_angle),
    ):
        prop = getattr(obj, data_path)
        for i in range(len(prop)):
            if (data_path, i) not in remaining:
                prop[i] = previous[i]
    if rec.muted_constraint:
        # A Follow Path constraint the bake adopted acted before it: it acts again.
        muted = obj.constraints.get(rec.muted_constraint)
        if muted is not None:
            muted.mute = False
        rec.muted_constraint = ""
    rec.is_baked = False
    rec.channels = ""
    rec.action_name = ""
    rec.slot_identifier = ""
