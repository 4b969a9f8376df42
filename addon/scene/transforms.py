"""World matrices: of one object now, of many over frames, and the space of a parent.

Stepping frames is the one change made to the scene here; the current frame is always
restored.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Hashable, Iterable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from typing import TypeVar, cast

import bpy
import numpy as np
from numpy.typing import NDArray

from ...core.errors import PathError
from .arrays import as_array

#: The keys of :func:`over_frames`' reads (object names, (kind, name) pairs ...).
Key = TypeVar("Key", bound=Hashable)


def to_world(obj: bpy.types.Object, local: NDArray[np.float64]) -> NDArray[np.float64]:
    """Points in the object's space to world space, shape (n, 3) -> (n, 3)."""
    mw = as_array(obj.matrix_world)
    return local @ mw[:3, :3].T + mw[:3, 3]


def ancestors(obj: bpy.types.Object) -> list[bpy.types.Object]:
    """The object's parent, grandparent, ... (nearest first)."""
    out: list[bpy.types.Object] = []
    o = obj.parent
    while o is not None and o not in out:
        out.append(o)
        o = o.parent
    return out


def has_plain_parent(obj: bpy.types.Object) -> bool:
    """True when ``matrix_world = parent.matrix_world @ matrix_parent_inverse @ basis``.

    That holds for an object parent, except a curve with Path Animation, which
    offsets its children along itself.
    """
    parent = obj.parent
    if parent is None:
        return True
    if obj.parent_type != "OBJECT":
        return False
    return not (parent.type == "CURVE" and cast(bpy.types.Curve, parent.data).use_path)


def is_animated(obj: bpy.types.Object) -> bool:
    """Whether the object's world transform may change over time.

    Conservative: any animation data (action, drivers, NLA), constraint, or a parent
    that is animated or is not a plain object parent counts.
    """
    for o in [obj, *ancestors(obj)]:
        ad = o.animation_data
        if ad is not None and (ad.action is not None or len(ad.drivers) or len(ad.nla_tracks)):
            return True
        if len(o.constraints) or not has_plain_parent(o):
            return True
    return False


def world_matrices_over_frames(
    scene: bpy.types.Scene,
    objects: Sequence[bpy.types.Object],
    frames: Iterable[int],
    what: str = "world",
) -> dict[str, NDArray[np.float64]]:
    """World matrices of objects at each frame, shape (F, 4, 4) per object name.

    Steps the scene through the frames once (:func:`over_frames`) and restores the
    current frame afterwards.

    Parameters
    ----------
    what : {"world", "parent"}
        ``world``: each object's ``matrix_world``; ``parent``: the matrix of the
        object's parent space (:func:`parent_space`).
    """
    frames = list(frames)
    if not frames:
        return {o.name: np.empty((0, 4, 4)) for o in objects}
    reads = {o.name: _matrix_reader(o, what) for o in objects}
    return over_frames(scene, frames, reads)


def _matrix_reader(obj: bpy.types.Object, what: str) -> Callable[[], NDArray[np.float64]]:
    if what == "parent":
        return lambda: parent_space(obj)
    return lambda: as_array(obj.matrix_world)


def over_frames(
    scene: bpy.types.Scene,
    frames: Iterable[float],
    reads: Mapping[Key, Callable[[], NDArray[np.float64]]],
) -> dict[Key, NDArray[np.float64]]:
    """Values read at each frame, stacked, shape (F, ...) per key: one frame loop for all.

    Steps the scene through the frames (one depsgraph evaluation per frame for every
    read together) and restores the current frame afterwards.  Nothing is stepped
    when there is nothing to read.  A frame with a fractional part is set as a sub-frame.

    Parameters
    ----------
    reads : mapping of key to callable
        Each called once per frame, after the frame is set; it returns an array of
        the same shape every frame (a matrix, a parent space, a measure).
    """
    frames = list(frames)
    if not reads:
        return {}
    rows: dict[Key, list[NDArray[np.float64]]] = {k: [] for k in reads}
    original = (scene.frame_current, scene.frame_subframe)
    try:
        for f in frames:
            whole = math.floor(f)
            scene.frame_set(int(whole), subframe=float(f - whole))
            for key, read in reads.items():
                rows[key].append(read())
    finally:
        scene.frame_set(original[0], subframe=original[1])
    return {k: np.array(v, dtype=np.float64) if v else np.zeros((0,)) for k, v in rows.items()}


@contextmanager
def at_frame(scene: bpy.types.Scene, frame: float | None) -> Iterator[None]:
    """Within the block the scene is at ``frame`` (a fractional part is a sub-frame); the
    current frame is restored after it.  ``None``, or the current frame, steps nothing."""
    original = (scene.frame_current, scene.frame_subframe)
    if frame is None or math.isclose(frame, original[0] + original[1]):
        yield
        return
    whole = math.floor(frame)
    try:
        scene.frame_set(int(whole), subframe=float(frame - whole))
        yield
    finally:
        scene.frame_set(original[0], subframe=original[1])


def parent_space(obj: bpy.types.Object) -> NDArray[np.float64]:
    """The matrix that maps the object's local transform to world space, shape (4, 4).

    ``matrix_world = parent_space @ matrix_basis`` (before the object's own
    constraints).  For an object parent it is ``parent.matrix_world @
    matrix_parent_inverse``; for bone, vertex and other parent types, and a curve
    parent with Path Animation, it is recovered from the evaluated world matrix, which
    needs the object to have no constraints.

    Raises
    ------
    PathError
        Such a parent together with constraints on the object, or a zero scale.
    """
    if obj.parent is None:
        return np.eye(4)
    if has_plain_parent(obj):
        return as_array(obj.parent.matrix_world) @ as_array(obj.matrix_parent_inverse)
    if len(obj.constraints):
        kind = "curve (with Path Animation)" if obj.parent_type == "OBJECT" else obj.parent_type.lower()
        raise PathError(
            f"{obj.name!r} has a {kind} parent and constraints; Pathglide cannot tell its parent space "
            "apart from its constraints. Mute the constraints or parent it to a plain object.",
            "object",
        )
    basis = as_array(obj.matrix_basis)
    try:
        return as_array(obj.matrix_world) @ np.linalg.inv(basis)
    except np.linalg.LinAlgError:
        raise PathError(f"{obj.name!r} has a zero scale; its parent space is undefined.", "object") from None
