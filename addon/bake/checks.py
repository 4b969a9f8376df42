"""Checks: objects and channels Pathglide must not write, and what it warns about.

Each check reads only.  A check raises :class:`~...core.errors.InvalidParameterError`
naming the object (and channel) at fault when a bake would break something the
user has -- linked data, another object's animation, keys it did not make -- and
returns warnings for what the bake leaves acting on top of its keys.
"""

from __future__ import annotations

from collections.abc import Sequence

import bpy

from ...core.errors import InvalidParameterError
from ...core.messages import Message
from .. import compat
from . import keyframes

#: Constraints that set an object's location or rotation outright, so they override
#: (fight) baked keys: a Follow Path or Track To left on an object being baked.
OVERRIDING_CONSTRAINTS = frozenset({
    "FOLLOW_PATH", "TRACK_TO", "DAMPED_TRACK", "LOCKED_TRACK", "COPY_LOCATION", "COPY_ROTATION",
    "COPY_TRANSFORMS", "CHILD_OF", "CLAMP_TO", "PIVOT", "SHRINKWRAP", "ARMATURE", "TRANSFORM", "OBJECT_SOLVER",
    "FOLLOW_TRACK", "CAMERA_SOLVER",
})


def check_object(obj: bpy.types.Object, adopted: str | None = None, constraints: bool = True) -> list[Message]:
    """Refuse objects Pathglide must not write to; return warnings for the rest.

    ``adopted`` names a Follow Path constraint the bake adopts (and mutes): it does
    not fight the bake.  ``constraints=False`` skips the warnings about the object's
    constraints (a bone baked on an armature inherits them; they do not fight it).

    Raises
    ------
    InvalidParameterError
        The object is linked, in NLA tweak mode, has a linked or shared action, or
        animated delta transforms.
    """
    if obj.library is not None:
        raise InvalidParameterError(
            f"{obj.name!r} is linked from the library {obj.library.filepath!r}; make it local "
            "(Object > Relations > Make Local, or a library override) to bake it.",
            "object",
        )
    ad = obj.animation_data
    messages = _check_animation(obj, ad) if ad is not None else []
    return messages + (_constraint_warnings(obj, adopted) if constraints else [])


def _check_animation(obj: bpy.types.Object, ad: bpy.types.AnimData) -> list[Message]:
    """Refuse animation data the bake cannot own; warn about NLA tracks."""
    name = obj.name
    if ad.use_tweak_mode:
        raise InvalidParameterError(f"{name!r} is in NLA tweak mode; leave tweak mode before baking.", "object")
    action = ad.action
    if action is not None and action.library is not None:
        raise InvalidParameterError(
            f"The action {action.name!r} of {name!r} is linked from a library; make it local to bake.",
            "object",
        )
    others = compat.action_other_users(obj)  # none without an action
    if others and action is not None:
        raise InvalidParameterError(
            f"{name!r} shares its animation (action {action.name!r}) with {', '.join(map(repr, others))}; "
            "baking would move them too. Make the action single-user first.",
            "object",
        )
    messages: list[Message] = []
    if len(ad.nla_tracks):
        messages.append(Message.warning(
            f"{name!r} has NLA tracks; the bake goes into its active action and the NLA still blends on top."
        ))
    animated = {fc.data_path for fc in compat.object_fcurves(obj)} | {d.data_path for d in ad.drivers}
    deltas = sorted(p for p in animated if p.startswith("delta_"))
    if deltas:
        raise InvalidParameterError(
            f"{name!r} has animated delta transforms ({', '.join(deltas)}); Pathglide compensates static "
            "deltas only. Apply or remove that animation first.",
            "object",
        )
    return messages


def _constraint_warnings(obj: bpy.types.Object, adopted: str | None = None) -> list[Message]:
    """Warnings for active constraints: those that fight the bake, and the others."""
    name = obj.name
    active = [c for c in obj.constraints if c.enabled and c.influence > 0 and c.name != adopted]
    fighting = [c for c in active if c.type in OVERRIDING_CONSTRAINTS]
    messages: list[Message] = []
    if fighting:
        names = ", ".join(f"{c.name!r} ({c.type.replace('_', ' ').title()})" for c in fighting)
        adopt = (
            " To bake what its Follow Path does instead, adopt it (`adopt_follow_path`): the bake mutes it."
            if any(c.type == "FOLLOW_PATH" for c in fighting) else ""
        )
        messages.append(Message.warning(
            f"{name!r} has constraints that override its location or rotation: {names}. They fight the bake "
            "(the baked keys are world-space motion along the path); mute them or set their influence to 0." + adopt
        ))
    others = [c for c in active if c not in fighting]
    if others:
        kinds = ", ".join(sorted({c.type.replace("_", " ").title() for c in others}))
        messages.append(Message.warning(
            f"{name!r} has constraints ({kinds}); they still act on top of the baked keys."
        ))
    return messages


def check_channels(obj: bpy.types.Object, paths: Sequence[tuple[str, int]]) -> None:
    """Refuse channels whose keys would not be the motion: driven, muted or modified.

    Parameters
    ----------
    paths : sequence of (data_path, index)
        The channels the bake writes.
    """
    ad = obj.animation_data
    if ad is not None and len(ad.drivers):
        for data_path, index in paths:
            if ad.drivers.find(data_path, index=index) is not None:
                raise InvalidParameterError(
                    f"{data_path}[{index}] of {obj.name!r} is driven by a driver, which would override the baked "
                    "keys; remove the driver first.",
                    "object",
                )
    for data_path, index in paths:
        fc = compat.find_fcurve(obj, data_path, index)
        if fc is not None and (fc.mute or len(fc.modifiers)):
            why = "is muted" if fc.mute else f"has F-Curve modifiers ({', '.join(m.type.title() for m in fc.modifiers)})"
            raise InvalidParameterError(
                f"{data_path}[{index}] of {obj.name!r} {why}, which would change the baked motion; "
                "remove that first.",
                "object",
            )


def check_keys_in_the_way(
    obj: bpy.types.Object,
    paths: Sequence[tuple[str, int]],
    start: int,
    end: int,
    replace: bool,
    owned: Sequence[tuple[set[tuple[str, int]], float, float]] = (),
) -> list[Message]:
    """Refuse (unless ``replace``) when the user's own keys are in frames ``start..end``.

    Keys of the segments the bake replaces (``owned``, see
    :meth:`.segments.SegmentPlan.owned`) are not the user's.  Keys a segment replaced
    are held in it, not in the curves: they were given up once and need no Replace
    Keys again (the bake puts back those outside its range).

    Returns
    -------
    list of Message
        With ``replace``: a warning saying how many keys are replaced.
    """
    found = keyframes.keys_in_range(obj, paths, start, end, exclude=owned)
    if found and not replace:
        detail = ", ".join(f"{label} ({n} key{'s' if n > 1 else ''})" for label, n in found.items())
        raise InvalidParameterError(
            f"{obj.name!r} already has keys in frames {start}-{end} on {detail}. "
            "Nothing was changed. Turn on Replace Keys (--replace, replace=True) to overwrite them, "
            "or bake other frames.",
            "replace",
        )
    if not found:
        return []
    return [Message.warning(
        f"Replaced {sum(found.values())} existing key(s) of {obj.name!r} in frames "
        f"{start}-{end}; Clear Bake puts them back exactly."
    )]


def rotation_keys_left(obj: bpy.types.Object, baked: set[str], rotation_mode: str) -> list[Message]:
    """A warning when keys stay on a rotation channel the new rotation mode ignores.

    Parameters
    ----------
    baked : set of str
        Data paths the bake writes (``"rotation_quaternion"``...).
    rotation_mode : str
        The object's rotation mode after the bake.
    """
    for fc in compat.object_fcurves(obj):
        path = fc.data_path
        if path.startswith("rotation_") and path not in baked and len(fc.keyframe_points):
            return [Message.warning(
                f"{obj.name!r} keeps its keys on {path}, which no longer act once its rotation mode is "
                f"{rotation_mode.title()}."
            )]
    return []
