"""Obstacles from the scene: each object's evaluated mesh in world space, as a sphere or a box.

:func:`read_obstacles` resolves the ``obstacles`` option (a collection, recursively, or
object names separated by commas), reads each object as the depsgraph evaluates it
(modifiers applied; meshes, curves, text and metaballs through ``to_mesh``) and models it
as the core's :class:`~...core.avoidance.Sphere` -- its vertices' smallest enclosing
sphere -- or :class:`~...core.avoidance.Box` -- the object's own axes (its world matrix,
made orthonormal) around its vertices, exact for a box-shaped mesh -- or
:class:`~...core.avoidance.Hull` -- the convex hull of its vertices, the tightest convex
shape.  ``auto`` takes the one of sphere and box of smaller volume.  Each encloses every
vertex, so each encloses the mesh.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping

import bpy
import numpy as np
from numpy.typing import NDArray

from ...core.avoidance import Box, Hull, ObstacleError, Sphere
from ...core.avoidance.enclosing import enclosing_sphere, oriented_box
from ...core.errors import InvalidParameterError
from ...core.registry import did_you_mean
from .objects import is_motion_helper

Array = NDArray[np.float64]


@dataclasses.dataclass(frozen=True)
class SceneObstacle:
    """One obstacle as read: its name, its vertices (n, 3, world) and the shape used."""

    name: str
    vertices: Array
    shape: Sphere | Box | Hull

    @property
    def kind(self) -> str:
        return "sphere" if isinstance(self.shape, Sphere) else "hull" if isinstance(self.shape, Hull) else "box"


def world_vertices(obj: bpy.types.Object, depsgraph: bpy.types.Depsgraph) -> Array:
    """The evaluated vertices of ``obj`` in world space, (n, 3); (0, 3) without geometry."""
    ev = obj.evaluated_get(depsgraph)
    try:
        mesh = ev.to_mesh()
    except RuntimeError:
        return np.zeros((0, 3))
    if mesh is None:
        return np.zeros((0, 3))
    try:
        co = np.empty(len(mesh.vertices) * 3, dtype=np.float64)
        mesh.vertices.foreach_get("co", co)
    finally:
        ev.to_mesh_clear()
    m = np.array(ev.matrix_world, dtype=np.float64)
    local = co.reshape(-1, 3)
    return local @ m[:3, :3].T + m[:3, 3]


def model(name: str, vertices: Array, matrix: Array, shape: str) -> Sphere | Box | Hull:
    """The obstacle's shape: ``sphere``, ``box`` (along the rows of ``matrix[:3, :3].T``,
    the object's axes), ``hull`` (the vertices' convex hull) or ``auto`` (the smaller
    volume of sphere and box)."""
    if shape == "hull":
        return Hull(vertices, name=name)
    centre, radius = enclosing_sphere(vertices, name)
    sphere = Sphere(centre, radius, name=name)
    frame = np.asarray(matrix, float)[:3, :3].T
    if not np.isfinite(frame).all() or np.linalg.matrix_rank(frame) < 3:
        frame = np.eye(3)
    b_centre, axes, half = oriented_box(vertices, frame, name)
    box = Box(b_centre, axes, half, name=name)
    if shape == "sphere":
        return sphere
    if shape == "box":
        return box
    return box if 8 * float(np.prod(half)) <= 4 / 3 * math.pi * radius**3 else sphere


def obstacle_objects(text: str, skip: Mapping[str, str]) -> tuple[list[bpy.types.Object], str, list[str]]:
    """The objects ``obstacles`` names: ``(objects, what, notes)``; those in ``skip`` (name
    -> what it is: an end, the mover, a via marker, a route) are left out with a note."""
    collection = bpy.data.collections.get(text)
    notes: list[str] = []
    objects: list[bpy.types.Object] = []
    if collection is not None:
        objects = list(collection.all_objects)
        what = f"the collection {text!r}"
    else:
        names = [n.strip() for n in text.split(",") if n.strip()]
        for n in names:
            obj = bpy.data.objects.get(n)
            if obj is None:
                known = [c.name for c in bpy.data.collections] + [o.name for o in bpy.data.objects]
                raise InvalidParameterError(
                    f"There is no collection or object called {n!r} (`obstacles`){did_you_mean(n, known, 'names')}.",
                    "obstacles",
                )
            objects.append(obj)
        what = ", ".join(repr(n) for n in names)
    # Show Motion's pictures are not things in the way.
    pictures = [o.name for o in objects if is_motion_helper(o)]
    if pictures:
        notes.append(f"{', '.join(map(repr, pictures))} {'is a' if len(pictures) == 1 else 'are'} Show Motion "
                     f"picture{'' if len(pictures) == 1 else 's'} in `obstacles`; not avoided.")
    objects = [o for o in objects if not is_motion_helper(o)]
    kept = [o for o in objects if o.name not in skip]
    for o in objects:
        if o.name in skip:
            notes.append(f"{o.name!r} is in `obstacles` but is {skip[o.name]}; it is not avoided.")
    return kept, what, notes


def read_obstacles(text: str, shape: str, depsgraph: bpy.types.Depsgraph,
                   skip: Mapping[str, str] | None = None) -> tuple[list[SceneObstacle], list[str]]:
    """The obstacles ``text`` names, modelled (see the module), and notes.

    Raises
    ------
    InvalidParameterError
        ``obstacles`` names nothing that exists.
    ObstacleError
        An obstacle without geometry (an empty, a camera, a mesh of no vertices), named.
    """
    objects, what, notes = obstacle_objects(text, skip or {})
    if not objects:
        notes.append(f"No obstacles in {what}: the route is straight.")
    found: list[SceneObstacle] = []
    for obj in objects:
        verts = world_vertices(obj, depsgraph)
        if len(verts) == 0:
            raise ObstacleError(
                f"The obstacle {obj.name!r} ({obj.type.lower()}) has no geometry to avoid; take it out of `obstacles`. "
                "Nothing was changed.", "obstacles",
            )
        if not np.isfinite(verts).all():
            raise ObstacleError(f"The obstacle {obj.name!r} has vertices that are not finite.", "obstacles")
        m = np.array(obj.evaluated_get(depsgraph).matrix_world, dtype=np.float64)
        found.append(SceneObstacle(obj.name, verts, model(obj.name, verts, m, shape)))
    return found, notes


__all__ = ["SceneObstacle", "model", "obstacle_objects", "read_obstacles", "world_vertices"]
