"""The panel's timing tools: the s(t)/v(t) picture, the drawn curve, keys from CSV, presets.

The picture is drawn by the core (:mod:`...core.timing.plot`) into an image preview
of a ``bpy.utils.previews`` collection, one per object (keyed by its session id, so
renaming objects does not swap their pictures).  The panel redraws a picture when the
timing it shows has changed -- its settings, keys or drawn curve points, compared as a
fingerprint -- so undo and curve edits are followed, and a bake that stores settings
on hundreds of objects draws nothing.  The drawn curve is a float-curve node in a hidden node group (a
CurveMapping cannot be a property of its own).
"""

from __future__ import annotations

import bpy
import bpy.utils.previews
from bpy.props import EnumProperty, StringProperty
from bpy_extras.io_utils import ImportHelper

from ...core.errors import PathglideError
from ...core.requests.options import BakeOptions
from ...core.requests.tables import read_table
from ...core.timing.plot import preview_pixels
from ..settings.options import apply_timing_values, drawn_curve_node, timing_values
from ..settings.properties import KEYS_KIND_ITEMS

PREVIEW_SIZE = (160, 80)
_state: dict[str, object] = {"previews": None}
_drawn: dict[int, object] = {}  # session id -> fingerprint of the timing its picture shows


def register_previews() -> None:
    _state["previews"] = bpy.utils.previews.new()
    _drawn.clear()


def unregister_previews() -> None:
    previews = _state["previews"]
    if previews is not None:
        bpy.utils.previews.remove(previews)  # type: ignore[arg-type]
        _state["previews"] = None


def current_timing(obj: bpy.types.Object):  # noqa: ANN201 - a DistanceFunction
    """The distance-time function the object's settings describe (may raise)."""
    return BakeOptions(**timing_values(obj.pathglide)).timing_function()


def _key(obj: bpy.types.Object) -> str:
    return f"timing:{obj.session_uid}"


def preview_of(obj: bpy.types.Object) -> bpy.types.ImagePreview | None:
    """The object's timing picture as last drawn, or None."""
    previews = _state["previews"]
    return None if previews is None else previews.get(_key(obj))  # type: ignore[attr-defined]


def _fingerprint(obj: bpy.types.Object) -> object:
    """What the picture depends on, cheap to compare on every redraw of the panel."""
    settings = obj.pathglide
    if settings.timing_source == "DRAWN":
        node = drawn_curve_node(settings)
        if node is None:
            return ("DRAWN", None)
        points = node.mapping.curves[0].points
        return ("DRAWN", node.name, tuple((tuple(p.location), p.handle_type) for p in points))
    try:
        return repr(sorted(timing_values(settings).items()))
    except PathglideError as exc:
        return ("error", str(exc))


def refresh_preview(obj: bpy.types.Object) -> int:
    """Redraw the object's timing picture; returns its icon id (0 when unavailable)."""
    previews = _state["previews"]
    if previews is None:
        return 0
    fingerprint = _fingerprint(obj)
    preview = preview_of(obj) or previews.new(_key(obj))  # type: ignore[attr-defined]
    try:
        pixels = preview_pixels(current_timing(obj), *PREVIEW_SIZE)
    except PathglideError:
        return 0
    preview.image_size = PREVIEW_SIZE
    preview.image_pixels_float.foreach_set(pixels)  # bulk: item by item takes 10 ms
    _drawn[obj.session_uid] = fingerprint
    return int(preview.icon_id)


def preview_icon(obj: bpy.types.Object) -> int:
    """Icon id of the object's timing picture, redrawn first if its timing changed."""
    if _state["previews"] is None:
        return 0
    preview = preview_of(obj)
    if preview is None or _drawn.get(obj.session_uid) != _fingerprint(obj):
        return refresh_preview(obj)
    return int(preview.icon_id)


class PATHGLIDE_OT_timing_curve_new(bpy.types.Operator):
    bl_idname = "pathglide.timing_curve_new"
    bl_label = "Draw Timing Curve"
    bl_description = "Make a distance-time curve to draw for the active object (starts as constant speed)"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context: bpy.types.Context) -> bool:
        if context.active_object is None:
            cls.poll_message_set("Select the object whose timing to draw")
            return False
        return True

    def execute(self, context: bpy.types.Context) -> set[str]:
        obj = context.active_object
        settings = obj.pathglide
        if drawn_curve_node(settings) is None:
            tree = bpy.data.node_groups.new(f".pathglide-timing-{obj.name}", "ShaderNodeTree")
            tree.use_fake_user = True
            tree.nodes.new("ShaderNodeFloatCurve")
            settings.timing_curve = tree
        settings.timing_source = "DRAWN"
        self.report({"INFO"}, "Draw the distance (up) against time (across) in the Timing panel.")
        return {"FINISHED"}


class PATHGLIDE_OT_timing_keys_import(bpy.types.Operator, ImportHelper):
    bl_idname = "pathglide.timing_keys_import"
    bl_label = "Import Timing Keys"
    bl_description = "Read timing keys (t, s[, v[, a]]) or a velocity sketch (t, v) from a CSV file"
    bl_options = {"REGISTER", "UNDO"}

    filename_ext = ".csv"
    filter_glob: StringProperty(default="*.csv;*.txt", options={"HIDDEN"})
    kind: EnumProperty(name="Keys", items=KEYS_KIND_ITEMS, default="DISTANCE")

    @classmethod
    def poll(cls, context: bpy.types.Context) -> bool:
        if context.active_object is None:
            cls.poll_message_set("Select the object whose timing to set")
            return False
        return True

    def execute(self, context: bpy.types.Context) -> set[str]:
        settings = context.active_object.pathglide
        velocity = self.kind == "VELOCITY"
        try:
            table = read_table(self.filepath, ("t", "v") if velocity else ("t", "s", "v", "a"), 2)
            rows = tuple(tuple(r) for r in table.tolist())
            values = {"velocity_keys": rows} if velocity else {"timing_keys": rows}
            BakeOptions(**values).timing_function()  # checks the keys before they are kept
        except PathglideError as exc:
            self.report({"ERROR"}, str(exc))
            return {"CANCELLED"}
        apply_timing_values(settings, values)
        self.report({"INFO"}, f"Read {len(rows)} {'velocity ' if velocity else ''}keys from {self.filepath}.")
        return {"FINISHED"}


CLASSES = (PATHGLIDE_OT_timing_curve_new, PATHGLIDE_OT_timing_keys_import)
