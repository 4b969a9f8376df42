"""Orientation of an object at every sample: a path frame, a centre of interest,
orientation keys, then roll (constant, keyed, the curve's tilt, banking) on top.

The result is a right-handed rotation per sample that sends the object's forward
axis where the method says it should look and its up axis as close to the method's
up as that allows.  :func:`orient` builds the samples' context, asks the method
(:mod:`.method`, registered by name) for its directions, turns them into rotations,
lets the method finish them, and adds roll (:func:`.roll.roll_on_top`).  Every
choice made for the user (a stretch where a direction was undefined, a flip, a twist
spread over a loop) comes back as a message naming the frames.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..arclength import ArcLength
from ..checks import parameters, points, real_array, real_number
from ..errors import InvalidParameterError
from ..messages import Message
from ..rotations.frames import fill_from_neighbours, parse_axis, rotation_from_forward_up
from .context import OrientationContext, frames_text
from .inputs import OrientationInputs, up_reference
from .method import method_named
from .roll import roll_on_top
from .space import inputs_in_space
from .spec import Orientation
from .tangents import path_tangents

Array = NDArray[np.float64]

__all__ = ["OrientationInputs", "Oriented", "orient"]


@dataclasses.dataclass
class Oriented:
    """Rotations at F samples and what was decided on the way.

    Attributes
    ----------
    rotations : ndarray, shape (F, 3, 3)
    roll : ndarray, shape (F,)
        Total roll added about forward, radians (0 without roll, tilt or banking).
    bank : ndarray, shape (F,)
        The banking part of it, radians.
    messages : list of Message
    targets : ndarray, shape (F, 3) or (0, 3)
        The centre of interest at each sample (look-at, look-ahead), in the space of
        ``positions``; no rows for methods without one.
    """

    rotations: Array
    roll: Array
    bank: Array
    messages: list[Message]
    targets: Array = dataclasses.field(default_factory=lambda: np.zeros((0, 3)))


def _filled_tangent(table: ArcLength, u: Array, frames: Array, messages: list[Message]) -> Array:
    """Unit direction of travel at F samples (F, 3), held from the neighbours where undefined."""
    tangent, ok = path_tangents(table.path, u, table.length)
    if not ok.any():  # pragma: no cover - a path of positive length has a tangent
        raise InvalidParameterError("The path has no direction of travel anywhere.", "path")
    if not ok.all():
        messages.append(Message.warning(
            f"At frames {frames_text(frames, ~ok)} the path has no direction; the neighbouring frames' "
            "orientation is held."
        ))
        tangent = fill_from_neighbours(tangent, ok)
    return tangent


def orient(
    table: ArcLength,
    u: Array,
    s: Array,
    positions: Array,
    frames: Array,
    times: Array,
    spec: Orientation,
    *,
    fps: float,
    forward_axis: str,
    up_axis: str,
    world_up: ArrayLike = (0.0, 0.0, 1.0),
    inputs: OrientationInputs | None = None,
) -> Oriented:
    """Rotations of an object at F samples along a path.

    Parameters
    ----------
    table : ArcLength
        The path's arc-length table.
    u, s : ndarray, shape (F,)
        Path parameter and arc length of each sample.
    positions : ndarray, shape (F, 3)
    frames, times : ndarray, shape (F,)
        Frame numbers and normalised time of each sample.
    spec : Orientation
    fps : float
        Frames per second (banking uses the real speed).
    forward_axis, up_axis : str
        Local axes sent forward and up (``"+Y"``, ``"-Z"``, ...).
    world_up : array_like, shape (3,)
        Up reference when ``inputs`` gives none.
    inputs : OrientationInputs, optional
        With ``space``: ``table`` and ``positions`` are in the space of a moving
        path, the other inputs in world space (taken into the path's space at each
        sample, :mod:`.space`), and the rotations returned are in the path's space.

    Returns
    -------
    Oriented

    Raises
    ------
    InvalidParameterError
        A look-at target missing or at the object on every frame; ``keys`` without
        keys, or bad keys; a ``space`` that is not rigid or not one per sample.
    """
    if not isinstance(table, ArcLength):
        raise InvalidParameterError(f"`table` must be an ArcLength, got {type(table).__name__}.", "table")
    if not isinstance(spec, Orientation):
        raise InvalidParameterError(f"`spec` must be an Orientation, got {type(spec).__name__}.", "spec")
    if inputs is not None and not isinstance(inputs, OrientationInputs):
        raise InvalidParameterError(f"`inputs` must be OrientationInputs, got {type(inputs).__name__}.", "inputs")
    u = parameters(u, "u")
    if u.ndim != 1 or len(u) == 0:
        raise InvalidParameterError(f"`u` must have shape (F,) with F >= 1, got {u.shape}.", "u")
    count = len(u)
    s, frames, times = (real_array(a, name, (), f"({count},)", ndim=1) for a, name in ((s, "s"), (frames, "frames"), (times, "times")))
    positions = points(positions, "positions", error=InvalidParameterError)
    for a, name in ((s, "s"), (frames, "frames"), (times, "times"), (positions, "positions")):
        if len(a) != count:
            raise InvalidParameterError(f"`{name}` has {len(a)} samples; `u` has {count}, one per sample.", name)
    if not np.isfinite(u).all():
        raise InvalidParameterError("`u` must be finite parameters of the samples.", "u")
    fps = real_number(fps, "fps")
    if fps <= 0:
        raise InvalidParameterError(f"`fps` must be a positive number of frames per second, got {fps!r}.", "fps")
    parse_axis(forward_axis, "forward_axis")
    parse_axis(up_axis, "up_axis")
    world_up = real_array(world_up, "world_up", (3,), "(3,)", ndim=1)
    inputs = inputs or OrientationInputs()
    if inputs.space is not None:
        if len(inputs.space) != count:
            raise InvalidParameterError(
                f"`space` has {len(inputs.space)} transforms; `u` has {count}, one per sample.", "space"
            )
        inputs = inputs_in_space(inputs, s / table.length, world_up)
    messages: list[Message] = []
    up = up_reference(inputs, positions, s / table.length, np.asarray(world_up, dtype=np.float64))
    tangent = _filled_tangent(table, u, frames, messages)
    context = OrientationContext(table, u, s, positions, frames, times, tangent, up, inputs, spec, messages)

    method = method_named(spec.method)
    directions = method.directions(context)
    rotations, filled = rotation_from_forward_up(directions.forward, directions.up, forward_axis, up_axis)
    if filled.any() and not directions.quiet:
        messages.append(Message.warning(
            f"At frames {context.frames_text(filled)} the view direction is parallel to up; up is carried over "
            "from the neighbouring frames (the object may turn quickly about it)."
        ))
    if method.finish is not None:
        rotations = method.finish(context, rotations)

    rotations, roll, bank = roll_on_top(context, rotations, fps, forward_axis, up_axis)
    targets = np.zeros((0, 3)) if directions.target is None else np.asarray(directions.target, dtype=np.float64)
    return Oriented(rotations=rotations, roll=roll, bank=bank, messages=messages, targets=targets)
