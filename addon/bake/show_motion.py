"""Show Motion: a helper object per segment that shows the motion Blender plays, coloured by speed.

A helper is one mesh object (in its scene's collection "Pathglide Motion", which is not
rendered until the user enables it), the picture :func:`core.motion.picture.motion_picture`
draws of the segment's motion **as Blender evaluates the keys**: the object's world
matrix at each of the segment's frames, read in one frame loop for every helper made
together (:func:`show_segments`).  So the markers are where the object is at each frame
whatever wrote the keys (a blended join, a key every few frames, keys within a tolerance,
the user's edits since), and their speeds are the spacing the markers show.  The line of
view goes to the centre of interest of the bake's orientation (``Motion.targets``).

The segment holds its helper (``motion_object``): baking the segment again replaces it,
Clear Bake and a bake that replaces the segment remove it.  A helper is *owned* by the
object named in its ``pathglide_motion_of`` property; a copy of the object (Shift D)
shares the pointer without owning it, so the copy's clear only lets go.  Helpers whose
owner no longer holds them (the object deleted, the helper unlinked) are swept away
whenever helpers are made or removed.

In the viewport the colours show in Solid mode with Viewport Shading › Color › Attribute
(the colour attribute "Speed" is the active one); Material Preview and renders show them
through an emission material.
"""

from __future__ import annotations

import dataclasses
import json
from collections.abc import Callable, Iterable, Sequence
from typing import cast

import bpy
import numpy as np
from numpy.typing import NDArray

from ...core.messages import Message
from ...core.motion.picture import MotionPicture, frame_speeds, motion_picture, srgb_to_linear
from .. import compat
from ..scene.arrays import as_array
from ..scene.keyed import keyed_world_matrices
from ..scene.meshes import fill_triangles, set_point_colours, set_point_values, text_triangles
from ..scene.objects import MOTION_OWNER as OWNER
from ..scene.objects import is_motion_helper
from ..scene.transforms import over_frames
from ..settings.properties import PATHGLIDE_PG_bake_segment, settings_of

#: The helpers' collection in each scene (made on first use, not rendered).
COLLECTION = "Pathglide Motion"
#: The custom property marking a scene's helpers' collection.
COLLECTION_MARK = "pathglide_motion"
#: The material that shows the colour attribute in Material Preview and renders.
MATERIAL = "Pathglide Motion"
#: The colour attribute; ``speed``, ``part`` and ``frame`` are float/int attributes beside it.
COLOURS = "Speed"


@dataclasses.dataclass(frozen=True)
class Showing:
    """One segment to show.

    Attributes
    ----------
    obj : bpy.types.Object
        The baked object (an armature for a bone).
    bone : str
        The pose bone of the segment, ``""`` for the object itself.
    frame_start, frame_end : int
        The segment's frames.
    every : int
        The axes (and line of view) every this many frames.
    targets : ndarray, shape (F, 3), or None
        The centre of interest at each of the segment's frames, world space.
    """

    obj: bpy.types.Object
    bone: str
    frame_start: int
    frame_end: int
    every: int
    targets: NDArray[np.float64] | None = None

    @property
    def frames(self) -> range:
        return range(self.frame_start, self.frame_end + 1)

    @property
    def label(self) -> str:
        """What the helper is named after: ``"Car"``, or ``"Rig.Hand"`` for a bone."""
        return f"{self.obj.name}.{self.bone}" if self.bone else self.obj.name


def show_segments(
    showing: Sequence[Showing], scene: bpy.types.Scene
) -> tuple[list[bpy.types.Object | None], dict[int, Message]]:
    """Make (or remake) the helpers of these segments from Blender's evaluation of their keys.

    An object moved by its own keys alone is read from its F-Curves
    (:func:`~..scene.keyed.keyed_world_matrices`); the others in one loop over the
    frames of all of them.  An object Blender does not evaluate in the scene (hidden in
    the viewport, in a hidden or excluded collection, not in the scene) or a bone no
    longer there gets no helper and a warning.

    Returns
    -------
    helpers : list of bpy.types.Object or None
        In the order of ``showing``; ``None`` where none was made.
    why_not : dict of int to Message
        For each place of ``showing`` without a helper, the warning that says why.
    """
    sweep_helpers()
    worlds: dict[int, NDArray[np.float64]] = {}
    stepped: list[int] = []
    why_not: dict[int, Message] = {}
    evaluated: set[bpy.types.Object] | None = None  # read only if some object needs the frame loop
    for i, s in enumerate(showing):
        pose = s.obj.pose
        if s.bone and (pose is None or pose.bones.get(s.bone) is None):
            why_not[i] = (Message.warning(
                f"Show Motion: {s.obj.name!r} has no bone {s.bone!r} (renamed since the bake?): the segment on "
                f"frames {s.frame_start}-{s.frame_end} is not shown. Bake it again."))
            continue
        keyed = None if s.bone else keyed_world_matrices(s.obj, np.array(s.frames, dtype=np.float64))
        if keyed is not None:
            worlds[i] = keyed
            continue
        if evaluated is None:
            evaluated = _evaluated_objects(scene)
        if s.obj in evaluated:
            stepped.append(i)
        else:
            why_not[i] = (Message.warning(
                f"Show Motion: {s.obj.name!r} is not evaluated in the scene {scene.name!r} (hidden in the viewport, in "
                "a hidden or excluded collection, or not in the scene), so where Blender puts it cannot be read: it "
                "is not shown."))
    if stepped:
        frames = sorted({f for i in stepped for f in showing[i].frames})
        read = over_frames(scene, frames, {i: _world_reader(showing[i]) for i in stepped})
        at = {f: k for k, f in enumerate(frames)}
        for i in stepped:
            worlds[i] = read[i][[at[f] for f in showing[i].frames]]
    fps = scene.render.fps / scene.render.fps_base
    helpers = [_make_helper(s, worlds[i], fps, scene) if i in worlds else None for i, s in enumerate(showing)]
    return helpers, why_not


def _evaluated_objects(scene: bpy.types.Scene) -> set[bpy.types.Object]:
    """The objects the scene's depsgraph evaluates (its view layer's; the context's if it is the scene's)."""
    view_layer = bpy.context.view_layer if bpy.context.scene == scene else scene.view_layers[0]
    if view_layer is None:
        return set()
    # Objects removed since the last evaluation (replaced helpers) must leave the depsgraph
    # before its IDs are read: reading a stale one crashes Blender.
    view_layer.update()
    depsgraph = view_layer.depsgraph
    if depsgraph is None:
        return set()
    return {cast(bpy.types.Object, i.original) for i in depsgraph.ids if isinstance(i, bpy.types.Object)}


def speed_range(helpers: Sequence[bpy.types.Object]) -> str:
    """``"speeds 0.2 to 11.6 m/s"`` over these helpers (what their legends span)."""
    lows = [float(h.get("speed_low", np.nan)) for h in helpers]
    highs = [float(h.get("speed_high", np.nan)) for h in helpers]
    if not helpers or np.isnan(lows + highs).any():
        return "speeds unknown"
    return f"speeds {min(lows):.3g} to {max(highs):.3g} {helpers[0].get('speed_unit', 'units/s')}"


def helper_summary(helper: bpy.types.Object) -> dict[str, object]:
    """A helper as the API and ``--report`` give it: name, object, frames and speed range."""
    owner = helper.get(OWNER)
    return {"name": helper.name, "object": owner.name if isinstance(owner, bpy.types.ID) else owner,
            "frames": list(helper.get("frames", [])), "speed_low": helper.get("speed_low"),
            "speed_high": helper.get("speed_high"), "speed_unit": helper.get("speed_unit")}


def shown_message(helper: bpy.types.Object) -> Message:
    """What a bake says of the helper it made."""
    return Message.info(
        f"Show Motion: {helper.name!r} shows the speed from {helper['speed_low']:.3g} to {helper['speed_high']:.3g} "
        f"{helper['speed_unit']} (Viewport Shading › Color › Attribute in Solid mode)."
    )


def _world_reader(s: Showing) -> Callable[[], NDArray[np.float64]]:
    """Reads the world matrix of the segment's object, or of its pose bone, shape (4, 4)."""
    pose = s.obj.pose
    if s.bone and pose is not None:
        bone = pose.bones[s.bone]
        return lambda: as_array(s.obj.matrix_world) @ as_array(bone.matrix)
    return lambda: as_array(s.obj.matrix_world)


def _make_helper(s: Showing, worlds: NDArray[np.float64], fps: float, scene: bpy.types.Scene) -> bpy.types.Object:
    segment = segment_of(s)
    positions = worlds[:, :3, 3]
    axes = worlds[:, :3, :3]
    lengths = np.linalg.norm(axes, axis=1, keepdims=True)
    rotations = np.divide(axes, lengths, out=np.tile(np.eye(3), (len(axes), 1, 1)), where=lengths > 0)
    picture = motion_picture(positions, rotations, frame_speeds(positions, fps), np.array(s.frames, float),
                             every=s.every, targets=s.targets)
    unit = _speed_unit(scene)
    picture = _with_labels(picture, unit)
    drop_motion(segment, s.obj)
    mesh = bpy.data.meshes.new(f"{s.label}.motion")
    fill_triangles(mesh, picture.vertices, picture.triangles)
    set_point_colours(mesh, COLOURS, srgb_to_linear(picture.colours))
    set_point_values(mesh, "speed", picture.speeds)
    set_point_values(mesh, "part", picture.parts.astype(np.int32))
    set_point_values(mesh, "frame", picture.frames)
    mesh.materials.append(_material())
    helper = bpy.data.objects.new(f"{s.label}.motion", mesh)
    _helpers(scene).objects.link(helper)
    helper[OWNER] = s.obj  # a pointer: it follows a rename, and a copy is not the owner
    helper["speed_low"], helper["speed_high"], helper["speed_unit"] = picture.low, picture.high, unit
    helper["frames"] = [s.frame_start, s.frame_end]
    segment.motion_object = helper
    return helper


def segment_of(s: Showing) -> PATHGLIDE_PG_bake_segment:
    """The segment item, looked up afresh (items move when others are added)."""
    for item in settings_of(s.obj).segments:
        if item.bone == s.bone and item.frame_start == s.frame_start and item.frame_end == s.frame_end:
            return item
    raise LookupError(f"{s.obj.name!r} has no segment on frames {s.frame_start}-{s.frame_end}")


def _with_labels(picture: MotionPicture, unit: str) -> MotionPicture:
    """The legend's two ends as text (part of the mesh), under its bar's ends."""
    size = picture.label_size
    below = np.array([0.0, -1.4 * size, 0.0])
    for text, at, align in ((f"{picture.low:.3g}", picture.legend_start, "LEFT"),
                            (f"{picture.high:.3g} {unit}", picture.legend_end, "RIGHT")):
        vertices, triangles = text_triangles(text, size, align)
        picture = picture.with_label(vertices + at + below, triangles)
    return picture


def drop_motion(segment: PATHGLIDE_PG_bake_segment, obj: bpy.types.Object) -> None:
    """Let go of a segment's helper, and remove it unless another holder owns it.

    A copy of the object (Shift D) copies its segments and their helper: the helper goes
    with its owner's segment (or with any holder's once the owner holds it no more).
    """
    helper = segment.motion_object
    if helper is None:
        return
    segment.motion_object = None
    owner = helper.get(OWNER)
    if isinstance(owner, bpy.types.Object) and owner != obj and helper in _held_by(owner):
        return
    remove_helpers([helper])


def _held_by(obj: bpy.types.Object) -> list[bpy.types.Object]:
    return [s.motion_object for s in settings_of(obj).segments if s.motion_object is not None]


def motion_helpers(obj: bpy.types.Object) -> list[bpy.types.Object]:
    """The helpers of the object's segments that are in a scene, in the segments' order."""
    return [h for h in _held_by(obj) if h.users_collection]


def remove_helpers(helpers: Iterable[bpy.types.Object]) -> None:
    """Remove helper objects and their meshes (in one batch: removing one by one is slow)."""
    helpers = [h for h in helpers if is_motion_helper(h) and h.library is None]
    if not helpers:
        return
    meshes = [h.data for h in helpers if h.data is not None]
    bpy.data.batch_remove(helpers)
    bpy.data.batch_remove([m for m in meshes if m.users == 0])


def sweep_helpers() -> None:
    """Remove the local helpers no object in a scene holds any more (their object deleted,
    or them unlinked); a library's are the library's."""
    held = {h for o in bpy.data.objects if o.users_collection or o.library is not None
            for h in _held_by(o) if h.users_collection or h.library is not None}
    remove_helpers([o for o in bpy.data.objects if is_motion_helper(o) and o.library is None and o not in held])


def tidy_helpers() -> None:
    """After clearing: sweep, then drop the helpers' collections left empty and an unused material.

    Only Clear Bake and Hide Motion tidy up; a re-bake keeps the collection (and the
    render switch the user may have turned on there).
    """
    sweep_helpers()
    empty = [c for c in bpy.data.collections
             if COLLECTION_MARK in c.keys() and c.library is None and not c.all_objects and not c.children]
    material = bpy.data.materials.get(MATERIAL)
    unused: list[bpy.types.ID] = [material] if material is not None and material.library is None and material.users == 0 else []
    if empty or unused:
        bpy.data.batch_remove([*empty, *unused])


def hide_motion(obj: bpy.types.Object) -> int:
    """Remove the object's Show Motion helpers, and keep its segments from making them again.

    The keys and the panel's settings are not touched (with Live Preview on, a setting
    changed would bake); the segments' stored options (what Bake Segment Again uses)
    are switched off.

    Returns
    -------
    int
        How many helpers were removed.
    """
    settings = settings_of(obj)
    removed = len(motion_helpers(obj))
    for segment in settings.segments:
        drop_motion(segment, obj)
        set_stored_show_motion(segment, None)
    tidy_helpers()
    return removed


def set_stored_show_motion(segment: PATHGLIDE_PG_bake_segment, every: int | None) -> None:
    """Switch Show Motion in a segment's stored options (what baking it again uses)."""
    if not segment.options_json:
        return
    stored = json.loads(segment.options_json)
    stored.pop("show_motion", None)
    stored.pop("motion_marks", None)
    if every is not None:
        stored["show_motion"], stored["motion_marks"] = True, every
    segment.options_json = json.dumps(stored)


def _helpers(scene: bpy.types.Scene) -> bpy.types.Collection:
    """The scene's helpers' collection, made on first use (not rendered)."""
    for collection in scene.collection.children_recursive:
        if COLLECTION_MARK in collection.keys() and collection.library is None:
            return collection
    helpers = bpy.data.collections.new(COLLECTION)
    helpers[COLLECTION_MARK] = True
    helpers.hide_render = True
    scene.collection.children.link(helpers)
    return helpers


def _material() -> bpy.types.Material:
    """An emission of the colour attribute: the colours exactly, lit or not."""
    material = bpy.data.materials.get(MATERIAL)
    if material is not None and material.library is None:
        return material
    material = bpy.data.materials.new(MATERIAL)
    tree = compat.material_node_tree(material)
    nodes, links = tree.nodes, tree.links
    nodes.clear()
    colour = cast(bpy.types.ShaderNodeVertexColor, nodes.new("ShaderNodeVertexColor"))
    colour.layer_name = COLOURS
    emission = nodes.new("ShaderNodeEmission")
    output = nodes.new("ShaderNodeOutputMaterial")
    colour.location, emission.location, output.location = (-400, 0), (-150, 0), (100, 0)
    links.new(cast(bpy.types.Node, colour).outputs["Color"], emission.inputs["Color"])
    links.new(emission.outputs["Emission"], output.inputs["Surface"])
    return material


def _speed_unit(scene: bpy.types.Scene) -> str:
    """``"m/s"`` in a metric scene at scale 1, else ``"units/s"``."""
    units = scene.unit_settings
    return "m/s" if units.system == "METRIC" and abs(units.scale_length - 1.0) < 1e-9 else "units/s"
