"""What the panel's curve-making tools share (Path on Surface, Avoid Obstacles).

Each tool keeps its settings on the scene, says what is still missing (the button is
greyed out with that reason), and makes a curve with one function of the bake
package that the command line and the Python API call too.  The operator and the
sub-panel of each are the same apart from that, so they are written once here.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any, cast

import bpy

from ...core.errors import PathglideError
from .context import OperatorResult, layout_of, select_only


@dataclasses.dataclass(frozen=True)
class CurveTool:
    """One curve-making tool.

    Attributes
    ----------
    settings : callable
        The scene's settings of the tool (a property group).
    missing : callable
        What the settings still need, or None.
    draw_settings : callable
        Draws the settings into a layout (the panel and the operator's redo panel).
    make : callable
        ``make(settings, scene, collection)``: makes the curve; returns a result with
        ``curve`` and ``messages``; raises :class:`PathglideError`, changing nothing.
    translate : callable
        Names options in a message by their panel labels.
    """

    settings: Callable[[bpy.types.Scene], Any]
    missing: Callable[[Any], str | None]
    draw_settings: Callable[[bpy.types.UILayout, Any], None]
    make: Callable[[Any, bpy.types.Scene, bpy.types.Collection | None], Any]
    translate: Callable[[str], str]

    def poll(self, cls: type[bpy.types.Operator], context: bpy.types.Context) -> bool:
        scene = context.scene
        why = "No scene" if scene is None else self.missing(self.settings(scene))
        if why is not None:
            cls.poll_message_set(why)
            return False
        return True

    def draw_operator(self, op: bpy.types.Operator, context: bpy.types.Context) -> None:
        if context.scene is not None:
            self.draw_settings(layout_of(op), self.settings(context.scene))

    def execute(self, op: bpy.types.Operator, context: bpy.types.Context) -> OperatorResult:
        """Make the curve, replay the messages, select the curve."""
        scene = context.scene
        assert scene is not None, "poll() asked for a scene"
        try:
            result = self.make(self.settings(scene), scene, context.collection)
        except PathglideError as exc:
            op.report({"ERROR"}, self.translate(str(exc)))
            return {"CANCELLED"}
        for m in result.messages:
            op.report({"WARNING" if m.level == "WARNING" else "INFO"}, self.translate(m.text))
        select_only(context, result.curve)
        return {"FINISHED"}

    def draw_panel(self, panel: bpy.types.Panel, context: bpy.types.Context, operator: str, icon: str) -> None:
        """The settings, the button, and why the button is greyed out."""
        layout = layout_of(panel)
        if context.scene is None:
            return
        settings = self.settings(context.scene)
        self.draw_settings(layout, settings)
        why = self.missing(settings)
        row = layout.row()
        row.scale_y = 1.3
        row.operator(operator, icon=cast(Any, icon))  # an icon name (the stubs list them all)
        if why is not None:
            layout.label(text=why, icon="INFO")
