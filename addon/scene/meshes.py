"""Making meshes from arrays: triangles and per-vertex attributes, written in bulk."""

from __future__ import annotations

from typing import Literal, cast

import bpy
import numpy as np
from numpy.typing import NDArray


def fill_triangles(mesh: bpy.types.Mesh, vertices: NDArray[np.float64], triangles: NDArray[np.int64]) -> None:
    """Replace a mesh's geometry by triangles.

    Parameters
    ----------
    vertices : ndarray, shape (V, 3)
        Positions in the object's space, scene units.
    triangles : ndarray of int, shape (T, 3)
        Vertex indices of each triangle.
    """
    mesh.clear_geometry()
    mesh.vertices.add(len(vertices))
    mesh.vertices.foreach_set("co", np.asarray(vertices, dtype=np.float32).ravel())
    mesh.loops.add(triangles.size)
    mesh.loops.foreach_set("vertex_index", np.asarray(triangles, dtype=np.int32).ravel())
    mesh.polygons.add(len(triangles))
    mesh.polygons.foreach_set("loop_start", np.arange(0, triangles.size, 3, dtype=np.int32))
    mesh.update()


def set_point_colours(mesh: bpy.types.Mesh, name: str, linear_rgb: NDArray[np.float64]) -> None:
    """A float colour attribute on the vertices, made the one Solid mode and renders show.

    Parameters
    ----------
    linear_rgb : ndarray, shape (V, 3)
        Scene-linear colours (Blender's colour attributes are linear; opaque).
    """
    attr = cast(bpy.types.FloatColorAttribute,
                mesh.color_attributes.get(name) or mesh.color_attributes.new(name, "FLOAT_COLOR", "POINT"))
    rgba = np.column_stack([linear_rgb, np.ones(len(linear_rgb))]).astype(np.float32)
    attr.data.foreach_set("color", rgba.ravel())
    mesh.color_attributes.active_color = attr
    index = mesh.color_attributes.active_color_index
    if index is not None:
        mesh.color_attributes.render_color_index = index


def set_point_values(mesh: bpy.types.Mesh, name: str, values: NDArray[np.generic]) -> None:
    """A float (or, for integer arrays, int) attribute on the vertices, shape (V,)."""
    integer = np.issubdtype(values.dtype, np.integer)
    attr = cast(bpy.types.FloatAttribute,
                mesh.attributes.get(name) or mesh.attributes.new(name, "INT" if integer else "FLOAT", "POINT"))
    attr.data.foreach_set("value", values.astype(np.int32 if integer else np.float32))


def text_triangles(text: str, size: float, align: str = "LEFT") -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """Blender's own font outline of a text, as triangles in the XY plane.

    Parameters
    ----------
    size : float
        The text's size (Blender's font size), scene units.
    align : {"LEFT", "CENTER", "RIGHT"}
        Where the origin is along the line.

    Returns
    -------
    vertices : ndarray, shape (V, 3)
    triangles : ndarray of int, shape (T, 3)
    """
    curve = cast(bpy.types.TextCurve, bpy.data.curves.new("pathglide text", "FONT"))
    curve.body, curve.size = text, size
    curve.align_x = cast(Literal['LEFT', 'CENTER', 'RIGHT', 'JUSTIFY', 'FLUSH'], align)
    holder = bpy.data.objects.new("pathglide text", curve)
    try:
        mesh = bpy.data.meshes.new_from_object(holder)
    finally:
        bpy.data.objects.remove(holder)
        bpy.data.curves.remove(curve)
    try:
        mesh.calc_loop_triangles()
        vertices = np.empty(3 * len(mesh.vertices), np.float32)
        mesh.vertices.foreach_get("co", vertices)
        triangles = np.empty(3 * len(mesh.loop_triangles), np.int32)
        mesh.loop_triangles.foreach_get("vertices", triangles)
    finally:
        bpy.data.meshes.remove(mesh)
    return vertices.reshape(-1, 3).astype(np.float64), triangles.reshape(-1, 3).astype(np.int64)
