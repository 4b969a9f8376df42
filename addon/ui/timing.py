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

from typing import TYPE_CHECKING, Any

import bpy
import bpy.utils.previews
from bpy.props import EnumProperty, StringProperty
from bpy_extras.io_utils import ImportHelper

from ...core.errors import PathglideError
from ...core.requests.options import BakeOptions
from ...core.tables import read_table
from ...core.timing import DistanceFunction
from ...core.timing.plot import preview_pixels
from ..settings.options import apply_timing_values, drawn_curve_node, timing_values
from ..settings.properties import KEYS_KIND_ITEMS, settings_of
from .context import OperatorResult, active_object

PREVIEW_SIZE = (160, 80)
_state: dict[str, bpy.utils.previews.ImagePreviewCollection | None] = {"previews": None}
_drawn: dict[int, object] = {}  # session id -> fingerprint of the timing its picture shows


def register_previews() -> None:
    _state["previews"] = bpy.utils.previews.new()
    _drawn.clear()


def unregister_previews() -> None:
    previews = _state["previews"]
    if previews is not None:
        bpy.utils.previews.remove(previews)
        _state["previews"] = None


def current_timing(obj: bpy.types.Object) -> DistanceFunction:
    """The distance-time function the object's settings describe (may raise)."""
    return BakeOptions(**timing_values(settings_of(obj))).timing_function()


def _key(obj: bpy.types.Object) -> str:
    return f"timing:{obj.session_uid}"


def preview_of(obj: bpy.types.Object) -> bpy.types.ImagePreview | None:
    """The object's timing picture as last drawn, or None."""
    previews = _state["previews"]
    return None if previews is None else previews.get(_key(obj))


def _fingerprint(obj: bpy.types.Object) -> object:
    """What the picture depends on, cheap to compare on every redraw of the panel."""
    settings = settings_of(obj)
    if settings.timing_source == "DRAWN":
        node = drawn_curve_node(settings)
        mapping = node.mapping if node is not None else None  # a float curve node always has its mapping
        if node is None or mapping is None:
            return ("DRAWN", None)
        points = mapping.curves[0].points
        return ("DRAWN", node.name, tuple((p.location.to_tuple(), p.handle_type) for p in points))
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
    preview = preview_of(obj) or previews.new(_key(obj))
    try:
        pixels = preview_pixels(current_timing(obj), *PREVIEW_SIZE)
    except PathglideError:
        return 0
    preview.image_size = PREVIEW_SIZE
    # Bulk: item by item takes 10 ms.  (A float array; the stubs say one float.)
    preview.image_pixels_float.foreach_set(pixels)  # type: ignore[attr-defined]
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

    def execute(self, context: bpy.types.Context) -> OperatorResult:
        obj = active_object(context)
        settings = settings_of(obj)
        if drawn_curve_node(settings) is None:
            tree = bpy.data.node_groups.new(f".pathglide-timing-{obj.name}", "ShaderNodeTree")
            tree.use_fake_user = True
            tree.nodes.new("ShaderNodeFloatCurve")
            settings.timing_curve = tree
        settings.timing_source = "DRAWN"
        self.report({"INFO"}, "Draw the distance (up) against time (across) in the Timing panel.")
        return {"FINISHED"}


# The ignore: ImportHelper's stub has check() return None (it returns a bool, as Operator's).
class PATHGLIDE_OT_timing_keys_import(bpy.types.Operator, ImportHelper):  # type: ignore[misc]
    bl_idname = "pathglide.timing_keys_import"
    bl_label = "Import Timing Keys"
    bl_description = "Read timing keys (t, s[, v[, a]]) or a velocity sketch (t, v) from a CSV file"
    bl_options = {"REGISTER", "UNDO"}

    filename_ext = ".csv"
    filter_glob: StringProperty(default="*.csv;*.txt", options={"HIDDEN"})
    kind: EnumProperty(name="Keys", items=KEYS_KIND_ITEMS, default="DISTANCE")
    if TYPE_CHECKING:
        filepath: str  # ImportHelper's property, which its stub leaves out

    @classmethod
    def poll(cls, context: bpy.types.Context) -> bool:
        if context.active_object is None:
            cls.poll_message_set("Select the object whose timing to set")
            return False
        return True

    def execute(self, context: bpy.types.Context) -> OperatorResult:
        settings = settings_of(active_object(context))
        velocity = self.kind == "VELOCITY"
        try:
            table = read_table(self.filepath, ("t", "v") if velocity else ("t", "s", "v", "a"), 2)
            rows = tuple(tuple(r) for r in table.tolist())
            values: dict[str, Any] = {"velocity_keys": rows} if velocity else {"timing_keys": rows}
            BakeOptions(**values).timing_function()  # checks the keys before they are kept
        except PathglideError as exc:
            self.report({"ERROR"}, str(exc))
            return {"CANCELLED"}
        apply_timing_values(settings, values)
        self.report({"INFO"}, f"Read {len(rows)} {'velocity ' if velocity else ''}keys from {self.filepath}.")
        return {"FINISHED"}


CLASSES = (PATHGLIDE_OT_timing_curve_new, PATHGLIDE_OT_timing_keys_import)
