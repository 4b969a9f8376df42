"""Placement: parent spaces and animated input objects, sampled in one frame loop.

Part of the sample phase.  An object's keys are local to its parent space, and a
moving look-at target or up object must be known at every baked frame; both are
read by stepping the scene once per frame for all the plans that share a frame
range (:func:`~..scene.transforms.world_matrices_over_frames`), not once per object.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence

import bpy
import numpy as np
from numpy.typing import NDArray

from ...core.errors import InvalidParameterError, PathglideError
from ..scene.transforms import (
    ancestors,
    has_plain_parent,
    is_animated,
    parent_space,
    world_matrices_over_frames,
)
from .plan import ObjectPlan


@dataclasses.dataclass(frozen=True)
class Placement:
    """Where an object sits over its frames.

    Attributes
    ----------
    parent_space : ndarray, shape (4, 4) or (F, 4, 4)
        The matrix mapping its local transform to world space; one per frame when
        the parent moves (or is not a plain object parent).
    worlds : mapping of bpy.types.Object to ndarray, shape (F, 4, 4)
        World matrices of its look-at target and up object at each frame, for
        those that move and are not baked in the same run; the others are read as
        they are (:attr:`bpy.types.Object.matrix_world`) or from their bake.
    """

    parent_space: NDArray[np.float64]
    worlds: Mapping[bpy.types.Object, NDArray[np.float64]]


def place(plans: Sequence[ObjectPlan], scene: bpy.types.Scene) -> dict[bpy.types.Object, Placement]:
    """Placements of the plans that can be placed; the others' reports say why not.

    A parent, target or up object moved by an object baked in the same run would be
    sampled before that object moves: such plans fail with a message instead.  A
    parent space that breaks at some frame fails every plan still placed.
    """
    in_batch = {p.obj for p in plans}
    static: dict[bpy.types.Object, NDArray[np.float64]] = {}
    for p in plans:
        try:
            _refuse_moved_by_batch(p, in_batch)
            # Validates the parent space now, so one object's problem fails only it.
            static[p.obj] = parent_space(p.obj)
        except PathglideError as exc:
            p.target.fail(str(exc))
    placed = [p for p in plans if p.obj in static]
    try:
        return _over_frames(placed, scene, in_batch, static)
    except PathglideError as exc:
        for p in placed:
            p.target.fail(str(exc))
        return {}


def _inputs_of(p: ObjectPlan) -> list[tuple[bpy.types.Object, str, str]]:
    """The plan's input objects, each with its role and parameter, for messages."""
    out = []
    for other, role, parameter in ((p.look_at_object, "look-at target", "look_at"), (p.up_object, "up object", "up")):
        if other is not None:
            out.append((other, role, parameter))
    return out


def _refuse_moved_by_batch(p: ObjectPlan, in_batch: set[bpy.types.Object]) -> None:
    """Refuse a plan whose parent, or an input object's parent, is baked in the same run."""
    obj = p.obj
    baked_ancestors = [a for a in ancestors(obj) if a in in_batch]
    if baked_ancestors:
        a = baked_ancestors[0].name
        raise InvalidParameterError(
            f"Its parent {a!r} is baked in the same run; bake {a!r} first, then {obj.name!r}.", "object"
        )
    for other, role, parameter in _inputs_of(p):
        if other not in in_batch:
            moved_by = [a for a in ancestors(other) if a in in_batch]
            if moved_by:
                raise InvalidParameterError(
                    f"Its {role} {other.name!r} is a child of {moved_by[0].name!r}, which is baked "
                    f"in the same run; bake {moved_by[0].name!r} first.",
                    parameter,
                )


def _over_frames(
    plans: Sequence[ObjectPlan],
    scene: bpy.types.Scene,
    in_batch: set[bpy.types.Object],
    static: Mapping[bpy.types.Object, NDArray[np.float64]],
) -> dict[bpy.types.Object, Placement]:
    """One frame loop per frame range for the moving parents and input objects."""
    groups: dict[tuple[int, int], tuple[list[bpy.types.Object], list[bpy.types.Object]]] = {}
    for p in plans:
        targets, children = groups.setdefault(_range(p), ([], []))
        for other, _, _ in _inputs_of(p):
            if other not in in_batch and is_animated(other) and other not in targets:
                targets.append(other)
        if p.obj.parent is not None and is_animated(p.obj.parent) or not has_plain_parent(p.obj):
            children.append(p.obj)
    out: dict[bpy.types.Object, Placement] = {}
    for (start, end), (targets, children) in groups.items():
        frames = range(start, end + 1)
        worlds = world_matrices_over_frames(scene, targets, frames, "world")
        parents = world_matrices_over_frames(scene, children, frames, "parent")
        for p in plans:
            if _range(p) == (start, end):
                moving = {o: worlds[o.name] for o, _, _ in _inputs_of(p) if o.name in worlds}
                out[p.obj] = Placement(parents.get(p.obj.name, static[p.obj]), moving)
    return out


def _range(p: ObjectPlan) -> tuple[int, int]:
    return p.spec.frame_start, p.spec.frame_end
