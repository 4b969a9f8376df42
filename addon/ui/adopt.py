"""Adopt Follow Path: bake what an object's Follow Path constraint does, then mute it.

The operator asks the one bake for ``adopt_follow_path`` (see
:mod:`..bake.adopt`) with the panel's frame range and its Bake settings (rotation,
interpolation, key step, turn warning, Replace Keys); the path, timing and orientation
come from the constraint, and the panel shows them after the bake.
"""

from __future__ import annotations

import bpy

from ...core.requests.options import BakeOptions
from ..bake import BakeRequest
from ..scene.follow_path import follow_path_constraints
from ..settings.properties import generated_values, settings_of
from .context import OperatorResult, active_object
from .operators import active_local_poll, bake_and_say

#: The panel settings an adopting bake takes (the rest come from the constraint).
_BAKE_SETTINGS = ("rotation", "interpolation", "step", "turn_warning", "replace")


def adopt_options(obj: bpy.types.Object) -> BakeOptions:
    """The panel's frame range and Bake settings of ``obj``, adopting its Follow Path."""
    settings = settings_of(obj)
    values = generated_values(settings)
    frames = None if settings.use_scene_range else (int(settings.frame_start), int(settings.frame_end))
    return BakeOptions(adopt_follow_path=True, frames=frames, **{k: values[k] for k in _BAKE_SETTINGS})


class PATHGLIDE_OT_adopt_follow_path(bpy.types.Operator):
    bl_idname = "pathglide.adopt_follow_path"
    bl_label = "Adopt Follow Path"
    bl_description = (
        "Bake what the Follow Path constraint of the active object (and of each selected object with one) does -- "
        "its path, timing, offset and axes -- exactly on the true curve, and mute the constraint (Clear Bake "
        "unmutes it)"
    )
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context: bpy.types.Context) -> bool:
        obj = active_local_poll(cls, context, "Select an object with a Follow Path constraint")
        if obj is None:
            return False
        if not follow_path_constraints(obj):
            cls.poll_message_set("The active object has no Follow Path constraint to adopt")
            return False
        return True

    def execute(self, context: bpy.types.Context) -> OperatorResult:
        active = active_object(context)
        objects = [active] + [o for o in context.selected_objects if o != active and follow_path_constraints(o)]
        # One request each: every object follows its own constraint (no formation).
        requests = [BakeRequest([o], adopt_options(o)) for o in objects]
        return bake_and_say(self, context, requests, infos=True, done="Adopted the Follow Path of")


CLASSES = (PATHGLIDE_OT_adopt_follow_path,)
