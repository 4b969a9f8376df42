"""Orientation of an object at every sample: a path frame, a centre of interest,
orientation keys, then roll (constant, keyed, the curve's tilt, banking) on top.

The result is a right-handed rotation per sample that sends the object's forward
axis where the method says it should look and its up axis as close to the method's
up as that allows.  Every choice made for the user (a stretch where a direction was
undefined, a flip, a twist spread over a loop) comes back as a message naming the
frames.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..arclength import ArcLength
from ..errors import InvalidParameterError
from ..messages import Message, frame_ranges_text
from ..rotations.frames import (
    fill_from_neighbours,
    parse_axis,
    rotation_from_forward_up,
    runs,
    unit_directions,
)
from ..rotations.matrices import matrix_from_quaternion, quaternion_from_matrix
from ..rotations.quaternion import interpolate_keys, slerp
from .frenet import frenet_frames
from .rmf import rmf_normals
from .roll import apply_roll, bank_angles, roll_from_keys
from .spec import Orientation
from .tangents import curvature_vectors, path_tangents
from .targets import look_ahead_points, points_at_fraction

Array = NDArray[np.float64]


@dataclasses.dataclass
class OrientationInputs:
    """What an orientation needs from the scene, resolved to numbers.

    Attributes
    ----------
    look_at : ndarray, shape (3,) or (F, 3), optional
        Centre of interest for ``look-at``: a point, or one per frame (a moving
        object).
    look_at_path : ArcLength, optional
        With ``along=true``: the curve the centre of interest travels, ``C(s)``, at
        the object's fraction of its own path.
    up : ndarray, shape (3,) or (F, 3), optional
        Up reference direction (world +Z when nothing is given), or one per frame
        (an object's axis).
    up_points : ndarray, shape (3,) or (F, 3), optional
        An up function ``U(s)`` as points: up is ``U(s) - P(s)`` (the lecture's
        ``u = w × (U(s) − P(s))``).
    up_path : ArcLength, optional
        ``U(s)`` as a curve, at the object's fraction of its own path.
    tilt : ndarray, shape (m + 1,), optional
        The path curve's tilt (radians) at its joints ``u = 0 .. m``, interpolated
        linearly in ``u`` as Blender's default tilt interpolation does.
    """

    look_at: Array | None = None
    look_at_path: ArcLength | None = None
    up: Array | None = None
    up_points: Array | None = None
    up_path: ArcLength | None = None
    tilt: Array | None = None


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
    """

    rotations: Array
    roll: Array
    bank: Array
    messages: list[Message]


def _spans(frames: Array, mask: NDArray[np.bool_]) -> str:
    return frame_ranges_text([(int(frames[a]), int(frames[b])) for a, b in runs(mask)])


def _vectors(value: ArrayLike, count: int, name: str) -> Array:
    a = np.asarray(value, dtype=np.float64)
    if a.shape not in ((3,), (count, 3)) or not np.isfinite(a).all():
        raise InvalidParameterError(
            f"`{name}` must be a finite point or direction, shape (3,) or ({count}, 3), got shape {a.shape}"
            + ("" if np.isfinite(a).all() else " with non-finite values") + ".",
            name,
        )
    return a


def _up_reference(
    spec: Orientation, inputs: OrientationInputs, positions: Array, fraction: Array, world_up: Array
) -> Array:
    """Up reference per sample, shape (3,) or (F, 3)."""
    count = len(positions)
    if inputs.up_path is not None:
        return points_at_fraction(inputs.up_path, fraction) - positions
    if inputs.up_points is not None:
        return _vectors(inputs.up_points, count, "up") - positions
    if inputs.up is not None:
        up = _vectors(inputs.up, count, "up")
        if not (np.linalg.norm(up, axis=-1) > 0).all():
            raise InvalidParameterError("`up` must be a non-zero direction.", "up")
        return up
    return world_up


def _look_direction(
    target: Array, positions: Array, frames: Array, near: float, length: float, messages: list[Message], what: str
) -> Array:
    offset = target - positions
    distance = np.linalg.norm(offset, axis=1)
    # Closer than 1e-9 of the path (or of the farthest target) is "at the object".
    scale = max(float(distance.max(initial=0.0)), length, 1e-300)
    forward, ok = unit_directions(offset, scale)
    if not ok.any():
        raise InvalidParameterError(f"The {what} is at the object's position on every frame.", "look_at")
    close = distance < near
    if close.any():
        messages.append(Message.warning(
            f"The {what} comes within {near:.3g} of the object at frames {_spans(frames, close)} "
            f"(closest {float(distance.min()):.3g}); the view swings quickly there."
        ))
    if not ok.all():
        messages.append(Message.warning(
            f"At frames {_spans(frames, ~ok)} the {what} is at the object; the neighbouring frames' direction is held."
        ))
        forward = fill_from_neighbours(forward, ok)
    return forward


def _keys(spec: Orientation, frames: Array, s: Array, messages: list[Message]) -> Array:
    """Interpolated key rotations (F, 3, 3); keys checked and normalised here."""
    rows = np.asarray(spec.keys, dtype=np.float64)
    q = rows[:, 1:]
    norm = np.linalg.norm(q, axis=1)
    zero = np.flatnonzero(norm < 1e-9)
    if zero.size:
        raise InvalidParameterError(
            f"Orientation key {int(zero[0])} is the zero quaternion, which is no rotation.", "orientation_keys"
        )
    off = np.flatnonzero(np.abs(norm - 1.0) > 1e-6)
    if off.size:
        messages.append(Message.info(
            f"Orientation key {int(off[0])} was not of unit length (|q| = {norm[off[0]]:.6g})"
            + (f", nor were {off.size - 1} more" if off.size > 1 else "")
            + "; normalised."
        ))
    at = rows[:, 0]
    bad = np.flatnonzero(~(np.diff(at) > 0))
    if bad.size:
        i = int(bad[0]) + 1
        raise InvalidParameterError(
            f"Orientation keys must be in increasing {spec.by} order; key {i} ({at[i]:g}) is not after key {i - 1} "
            f"({at[i - 1]:g}).",
            "orientation_keys",
        )
    where = frames if spec.by == "frame" else s
    return matrix_from_quaternion(interpolate_keys(q / norm[:, None], at, where, spec.interp))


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

    Returns
    -------
    Oriented

    Raises
    ------
    InvalidParameterError
        A look-at target missing or at the object on every frame; bad keys.
    """
    inputs = inputs or OrientationInputs()
    path, length = table.path, table.length
    messages: list[Message] = []
    fraction = s / length
    world = np.asarray(world_up, dtype=np.float64)
    up_ref = _up_reference(spec, inputs, positions, fraction, world)

    tangent, ok = path_tangents(path, u, length)
    if not ok.any():  # pragma: no cover - a path of positive length has a tangent
        raise InvalidParameterError("The path has no direction of travel anywhere.", "path")
    if not ok.all():
        messages.append(Message.warning(
            f"At frames {_spans(frames, ~ok)} the path has no direction; the neighbouring frames' orientation is held."
        ))
        tangent = fill_from_neighbours(tangent, ok)

    method = spec.frame_method
    forward, up = tangent, up_ref
    keys_alone = spec.method == "keys" and not spec.relative and spec.blend == 0
    if keys_alone:
        method = "none"  # no path frame needed: its warnings would be about nothing shown
    if method == "frenet":
        ff = frenet_frames(tangent, path.evaluate(u, 1), path.evaluate(u, 2), s, length)
        if ff is None:
            messages.append(Message.warning(
                "The path is straight, so the Frenet frame has no normal; the up reference is used instead."
            ))
        else:
            up = ff.up
            if not ff.defined.all():
                messages.append(Message.info(
                    f"At frames {_spans(frames, ~ff.defined)} the path is straight or inflects (P'' ∥ P'); the "
                    "Frenet frame is interpolated from its neighbours there."
                ))
            if ff.flips.size:
                messages.append(Message.warning(
                    f"The Frenet normal flips at frame{'s' if ff.flips.size > 1 else ''} "
                    f"{', '.join(str(int(frames[i])) for i in ff.flips[:5])}{' ...' if ff.flips.size > 5 else ''}, "
                    "where the path turns the other way (an S-bend); 'rmf' or 'fixed-up' keep up steady."
                ))
    elif method == "rmf":
        hint = up_ref if up_ref.ndim == 1 else up_ref[int(np.argmin(s))]
        up, twist = rmf_normals(table, s, positions, tangent, hint)
        if twist:
            messages.append(Message.info(
                f"The closed path twists the rotation-minimising frame by {np.degrees(twist):.3g}° per loop; the "
                "twist is spread evenly so the frame closes."
            ))
    elif method in ("look-at", "look-ahead"):
        near = spec.near if spec.near is not None else 0.02 * length
        if method == "look-at":
            if inputs.look_at_path is not None:
                target = points_at_fraction(inputs.look_at_path, fraction)
            elif inputs.look_at is not None:
                target = _vectors(inputs.look_at, len(s), "look_at")
            else:
                raise InvalidParameterError("Orientation 'look-at' needs a target (`look_at`).", "look_at")
            what = "look-at target"
        else:
            ahead = spec.ahead if spec.ahead is not None else 0.1 * length
            spacing = spec.spacing if spec.spacing is not None else ahead / spec.points
            if ahead + spacing * (spec.points - 1) > 1e6 * length:
                raise InvalidParameterError(
                    f"`ahead` ({ahead:g}) is more than a million times the path length ({length:g}); the look-ahead "
                    "point would be lost in rounding.",
                    "ahead",
                )
            if path.cyclic and spec.points == 1 and abs(math.remainder(ahead, length)) < 1e-9 * length:
                raise InvalidParameterError(
                    f"`ahead` ({ahead:g}) is a whole number of laps of the closed path ({length:g}): the look-ahead "
                    "point would be the object itself.",
                    "ahead",
                )
            target = look_ahead_points(table, s, ahead, spec.points, spacing)
            what = "look-ahead point"
        forward = _look_direction(np.broadcast_to(target, positions.shape), positions, frames, near, length, messages, what)

    rotations, filled = rotation_from_forward_up(forward, up, forward_axis, up_axis)
    if filled.any() and not keys_alone:
        messages.append(Message.warning(
            f"At frames {_spans(frames, filled)} the view direction is parallel to up; up is carried over from the "
            "neighbouring frames (the object may turn quickly about it)."
        ))

    if spec.method == "keys":
        keyed = _keys(spec, frames, s, messages)
        if spec.relative:
            keyed = rotations @ keyed
        if spec.blend > 0:
            q = slerp(quaternion_from_matrix(keyed), quaternion_from_matrix(rotations), spec.blend)
            keyed = matrix_from_quaternion(q)
        rotations = keyed

    # Roll on top, about the object's own forward direction.
    fi, fs = parse_axis(forward_axis, "forward_axis")
    ui, us = parse_axis(up_axis, "up_axis")
    view = rotations[:, :, fi] * fs
    view_up = rotations[:, :, ui] * us
    roll = np.full(len(s), np.radians(spec.roll))
    if spec.roll_keys is not None:
        x = times if spec.roll_by == "time" else fraction
        roll = roll + roll_from_keys(np.asarray(spec.roll_keys, dtype=np.float64), x)
    if spec.uses_tilt and inputs.tilt is not None:
        knots = np.asarray(inputs.tilt, dtype=np.float64)
        if knots.shape != (path.n_segments + 1,):
            raise InvalidParameterError(
                f"`tilt` needs one value per joint ({path.n_segments + 1}), got shape {knots.shape}.", "tilt"
            )
        roll = roll + np.interp(u, np.arange(path.n_segments + 1, dtype=np.float64), knots)
    bank = np.zeros(len(s))
    if spec.bank:
        speed = np.abs(np.gradient(s)) * fps if len(s) > 1 else np.zeros(1)
        bank = bank_angles(
            curvature_vectors(path, u), view, view_up, speed, spec.bank, spec.bank_limit, spec.bank_smooth, spec.gravity
        )
        roll = roll + bank
        peak = int(np.argmax(np.abs(bank)))
        messages.append(Message.info(
            f"Banking reaches {np.degrees(abs(bank[peak])):.3g}° at frame {int(frames[peak])}"
            + (f" (limited to {spec.bank_limit:g}°)." if np.isclose(abs(bank[peak]), np.radians(spec.bank_limit)) else ".")
        ))
    if np.any(roll):
        rotations, _ = rotation_from_forward_up(view, apply_roll(view, view_up, roll), forward_axis, up_axis)
    return Oriented(rotations=rotations, roll=roll, bank=bank, messages=messages)
