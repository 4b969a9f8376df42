"""Show Motion: a helper object that shows a segment's baked motion, coloured by speed.

A bake with ``show_motion`` makes one mesh object per segment (in the collection
"Pathglide Motion"), from the picture :func:`core.motion.picture.motion_picture` draws
of the exact motion it baked: a marker per frame coloured by the speed from that frame
to the next (the speeds of the report), the axes every ``motion_marks`` frames, a
camera's line to its centre of interest, and a legend (a colour bar, and two text
objects giving its range).  The segment holds the object (``motion_object``), so a
re-bake of the segment replaces it and Clear Bake removes it; no other code writes it.

It is not rendered until the user enables the collection's render (its camera icon in
the Outliner: ``hide_render`` of "Pathglide Motion", set when the collection is made);
in the viewport it
shows in Solid mode with Viewport Shading › Color › Attribute (its colour attribute
"Speed" is the active one) and in Material Preview and renders through its material.
"""

from __future__ import annotations

import json
from typing import cast

import bpy
import numpy as np

from ...core.motion.picture import MotionPicture, frame_speeds, motion_picture, srgb_to_linear
from ...core.motion.sampling import Motion
from .. import compat
from ..scene.meshes import fill_triangles, set_point_colours, set_point_values
from ..scene.objects import MOTION_OWNER as OWNER
from ..scene.objects import is_motion_helper
from ..settings.properties import PATHGLIDE_PG_bake_segment, settings_of

#: Where the helper objects go (a child of the scene's collection).
COLLECTION = "Pathglide Motion"
#: The material that shows the colour attribute in Material Preview and renders, and
#: the legend's text's (white: readable lit or unlit, on the dark and grey backgrounds).
MATERIAL = "Pathglide Motion"
TEXT_MATERIAL = "Pathglide Motion Text"
#: The colour attribute; ``speed``, ``part`` and ``frame`` are float/int attributes beside it.
COLOURS = "Speed"


def show_motion(
    segment: PATHGLIDE_PG_bake_segment, obj: bpy.types.Object, label: str, motion: Motion, every: int,
    scene: bpy.types.Scene, collection: bpy.types.Collection,
) -> bpy.types.Object:
    """Make (or remake) the helper of a segment from the motion it baked.

    Parameters
    ----------
    segment : PATHGLIDE_PG_bake_segment
        The segment just written; it takes the helper (``motion_object``).
    label : str
        What the helper is named after: ``"Car"``, or ``"Rig.Hand"`` for a bone.
    motion : Motion
        The world motion baked (F frames).
    every : int
        The axes (and line of view) every this many frames.
    collection : bpy.types.Collection
        The collection the helpers' collection goes into (the scene's).

    Returns
    -------
    bpy.types.Object
        The helper.
    """
    targets = motion.targets if len(motion.targets) else None
    picture = motion_picture(motion.positions, motion.rotations, frame_speeds(motion.distances, motion.fps),
                             motion.frames, every=every, targets=targets)
    drop_motion(segment, obj)
    mesh = bpy.data.meshes.new(f"{label}.motion")
    fill_triangles(mesh, picture.vertices, picture.triangles)
    set_point_colours(mesh, COLOURS, srgb_to_linear(picture.colours))
    set_point_values(mesh, "speed", picture.speeds)
    set_point_values(mesh, "part", picture.parts.astype(np.int32))
    set_point_values(mesh, "frame", picture.frames)
    mesh.materials.append(_material())
    helper = bpy.data.objects.new(f"{label}.motion", mesh)
    _helpers(collection).objects.link(helper)
    helper[OWNER] = obj.name
    helper["speed_low"], helper["speed_high"] = picture.low, picture.high
    helper["speed_unit"] = _speed_unit(scene)
    helper["frames"] = [int(motion.frames[0]), int(motion.frames[-1])]
    _legend_labels(helper, picture, _speed_unit(scene))
    segment.motion_object = helper
    return helper


def drop_motion(segment: PATHGLIDE_PG_bake_segment, obj: bpy.types.Object) -> None:
    """Remove the helper of a segment of ``obj``, its legend and their data (nothing if it has none).

    A copy of the object (Shift D) copies its segments and their helper: while another
    object's segment still holds the helper, this one only lets go of it.
    """
    helper = segment.motion_object
    if helper is None:
        return
    segment.motion_object = None
    if any(s.motion_object == helper for o in bpy.data.objects if o != obj for s in settings_of(o).segments):
        return
    for part in [*helper.children, helper]:
        if not is_motion_helper(part):
            continue  # an object the user parented to it: left, unparented by Blender
        data = part.data
        bpy.data.objects.remove(part)
        if data is not None and data.users == 0:
            if isinstance(data, bpy.types.Mesh):
                bpy.data.meshes.remove(data)
            else:
                bpy.data.curves.remove(cast(bpy.types.Curve, data))


def _helpers(collection: bpy.types.Collection) -> bpy.types.Collection:
    """The collection "Pathglide Motion" under ``collection``, made on first use (not rendered)."""
    helpers = bpy.data.collections.get(COLLECTION)
    if helpers is None or helpers.library is not None:
        helpers = bpy.data.collections.new(COLLECTION)
        helpers.hide_render = True
    if helpers not in collection.children_recursive:  # the user may have moved it
        collection.children.link(helpers)
    return helpers


def _material(name: str = MATERIAL) -> bpy.types.Material:
    """An emission of the colour attribute (or, for the text, white): the colours exactly, lit or not."""
    material = bpy.data.materials.get(name)
    if material is not None and material.library is None:
        return material
    material = bpy.data.materials.new(name)
    tree = compat.material_node_tree(material)
    nodes, links = tree.nodes, tree.links
    nodes.clear()
    emission = nodes.new("ShaderNodeEmission")
    output = nodes.new("ShaderNodeOutputMaterial")
    emission.location, output.location = (-150, 0), (100, 0)
    links.new(emission.outputs["Emission"], output.inputs["Surface"])
    if name == TEXT_MATERIAL:
        cast(bpy.types.NodeSocketColor, emission.inputs["Color"]).default_value = (0.9, 0.9, 0.9, 1.0)
        material.diffuse_color = (0.9, 0.9, 0.9, 1.0)  # Solid mode's material colour
        return material
    colour = cast(bpy.types.ShaderNodeVertexColor, nodes.new("ShaderNodeVertexColor"))
    colour.layer_name = COLOURS
    colour.location = (-400, 0)
    links.new(cast(bpy.types.Node, colour).outputs["Color"], emission.inputs["Color"])
    return material


def _speed_unit(scene: bpy.types.Scene) -> str:
    """``"m/s"`` in a metric scene at scale 1, else ``"units/s"``."""
    units = scene.unit_settings
    return "m/s" if units.system == "METRIC" and abs(units.scale_length - 1.0) < 1e-9 else "units/s"


def _legend_labels(helper: bpy.types.Object, picture: MotionPicture, unit: str) -> None:
    """Two text objects under the legend's bar: the slowest speed and the fastest."""
    size = 1.2 * float(picture.legend_end[0] - picture.legend_start[0]) / 8
    below = np.array([0.0, -1.4 * size, 0.0])
    for name, text, at, right in (
        ("slow", f"{picture.low:.3g}", picture.legend_start, False),
        ("fast", f"{picture.high:.3g} {unit}", picture.legend_end, True),
    ):
        curve = cast(bpy.types.TextCurve, bpy.data.curves.new(f"{helper.name} {name}", "FONT"))
        curve.body, curve.size = text, size
        curve.align_x = "RIGHT" if right else "LEFT"
        curve.materials.append(_material(TEXT_MATERIAL))
        label = bpy.data.objects.new(f"{helper.name} {name}", curve)
        for collection in helper.users_collection:
            collection.objects.link(label)
        label.parent = helper
        label.location = tuple(at + below)
        label[OWNER] = helper[OWNER]


def motion_helpers(obj: bpy.types.Object) -> list[bpy.types.Object]:
    """The helpers of the object's segments, in the segments' order."""
    return [s.motion_object for s in settings_of(obj).segments if s.motion_object is not None]


def hide_motion(obj: bpy.types.Object) -> int:
    """Remove the object's Show Motion helpers, and keep its segments from making them again.

    The keys are not touched; the segments' stored options (what Bake Segment Again
    uses) and the panel's Show Motion are switched off.

    Returns
    -------
    int
        How many helpers were removed.
    """
    settings = settings_of(obj)
    removed = 0
    for segment in settings.segments:
        removed += segment.motion_object is not None
        drop_motion(segment, obj)
        if segment.options_json:
            stored = json.loads(segment.options_json)
            stored.pop("show_motion", None)
            segment.options_json = json.dumps(stored)
    settings.show_motion = False
    return removed
