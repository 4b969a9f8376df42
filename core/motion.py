"""Sampled motion along a path: positions and orientations for every frame.

This is where the core's parts meet: the distance-time function gives the distance
travelled at each frame, the arc-length table turns distance into the path parameter,
the path gives position and tangent, and :mod:`.frames` turns directions into
rotations.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .arclength import ArcLength
from .errors import InvalidParameterError
from .frames import fill_from_neighbours, parse_axis, rotation_from_forward_up, runs, unit_directions
from .messages import Message, frame_ranges_text
from .path import Path
from .rotation import hemisphere_continuous, quaternion_from_matrix
from .timing import DistanceFunction, SineEase

#: Orientation modes of the foundation; more arrive with the orientation work.
ORIENTATIONS = ("tangent", "look-at")

#: Blender's frame limit (MAXFRAME); keys beyond it cannot be edited in Blender, and
#: float32 key times stop resolving whole frames far beyond it (2**24).
MAX_FRAME = 1048574


@dataclasses.dataclass(frozen=True)
class MotionSpec:
    """How one object moves along one path, in frames.

    Attributes
    ----------
    frame_start, frame_end : int
        First and last frame, inclusive; one sample per frame.  ``frame_end`` must be
        greater than ``frame_start``.
    timing : DistanceFunction
        Normalised distance as a function of normalised time; ``s(0)`` is at the
        start of the path at ``frame_start``, ``s(1)`` at its end at ``frame_end``.
    orientation : {"tangent", "look-at"}
        ``tangent``: the forward axis follows the path's direction of travel.
        ``look-at``: the forward axis points at a target (see :func:`sample`).
    forward_axis, up_axis : str
        Local axes sent forward and up, e.g. ``"+Y"``/``"+Z"`` (Follow Path's default)
        or ``"-Z"``/``"+Y"`` (cameras and lights).
    world_up : tuple of 3 float
        Reference up direction in world space (Blender's world up is +Z).
    """

    frame_start: int
    frame_end: int
    timing: DistanceFunction = SineEase()
    orientation: str = "tangent"
    forward_axis: str = "+Y"
    up_axis: str = "+Z"
    world_up: tuple[float, float, float] = (0.0, 0.0, 1.0)

    def __post_init__(self) -> None:
        for name in ("frame_start", "frame_end"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
                raise InvalidParameterError(f"`{name}` must be a whole frame number, got {value!r}.", name)
            if abs(value) > MAX_FRAME:
                raise InvalidParameterError(
                    f"`{name}` ({value}) is outside Blender's frame range (-{MAX_FRAME} to {MAX_FRAME}).", name
                )
        if self.frame_end <= self.frame_start:
            raise InvalidParameterError(
                f"The end frame ({self.frame_end}) must be after the start frame ({self.frame_start}).",
                "frame_end",
            )
        if not isinstance(self.timing, DistanceFunction):
            raise InvalidParameterError(
                f"`timing` must be a DistanceFunction, got {type(self.timing).__name__}.", "timing"
            )
        if self.orientation not in ORIENTATIONS:
            raise InvalidParameterError(
                f"Unknown orientation {self.orientation!r}; choose one of: {', '.join(ORIENTATIONS)}.",
                "orientation",
            )
        fi, _ = parse_axis(self.forward_axis, "forward_axis")
        ui, _ = parse_axis(self.up_axis, "up_axis")
        if fi == ui:
            raise InvalidParameterError(
                f"The forward axis ({self.forward_axis}) and the up axis ({self.up_axis}) must differ.",
                "up_axis",
            )
        up = np.asarray(self.world_up, dtype=np.float64)
        if up.shape != (3,) or not np.isfinite(up).all() or not np.linalg.norm(up) > 0:
            raise InvalidParameterError(f"`world_up` must be a non-zero 3D vector, got {self.world_up!r}.", "world_up")

    @property
    def frames(self) -> NDArray[np.float64]:
        """Frame numbers, shape (F,), ``F = frame_end - frame_start + 1``."""
        return np.arange(self.frame_start, self.frame_end + 1, dtype=np.float64)


@dataclasses.dataclass
class Motion:
    """One object's sampled motion; every array has one row per frame.

    Attributes
    ----------
    frames : ndarray, shape (F,)
        Frame numbers.
    times : ndarray, shape (F,)
        Normalised time in [0, 1].
    distances : ndarray, shape (F,)
        Arc length travelled, scene units.
    parameters : ndarray, shape (F,)
        Path parameter ``u`` at each frame.
    positions : ndarray, shape (F, 3)
        World-space positions, on the path.
    rotations : ndarray, shape (F, 3, 3)
        World-space rotation matrices (columns: local X, Y, Z axes).
    quaternions : ndarray, shape (F, 4)
        The same rotations as unit quaternions **w, x, y, z**, hemisphere-continuous.
    path_length : float
        Length of the whole path, scene units.
    max_speed_deviation : float
        Largest difference between the distance covered in a frame and the distance
        the timing asks for, relative to the largest per-frame distance.
    messages : list of Message
    """

    frames: NDArray[np.float64]
    times: NDArray[np.float64]
    distances: NDArray[np.float64]
    parameters: NDArray[np.float64]
    positions: NDArray[np.float64]
    rotations: NDArray[np.float64]
    quaternions: NDArray[np.float64]
    path_length: float
    max_speed_deviation: float
    messages: list[Message]


def _tangents(path: Path, u: NDArray[np.float64], scale: float) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """Unit direction of travel at ``u``, shape (F, 3), and where it is defined."""
    fwd, ok = unit_directions(path.evaluate(u, 1), scale)
    if not ok.all():
        # Where the speed is zero (a handle on its knot, coincident control points),
        # P'(u) ~ (u - u0) P''(u0): the direction of travel is +-P''(u0).  Leaving a
        # segment's start it is +P'', arriving at a segment's end it is -P''.
        bad = np.flatnonzero(~ok)
        _, t = path.locate(u[bad])
        sign = np.where(t < 0.5, 1.0, -1.0)[:, None]
        for order in (2, 3):
            d, d_ok = unit_directions(sign * path.evaluate(u[bad], order), scale)
            fwd[bad[d_ok]] = d[d_ok]
            ok[bad[d_ok]] = True
            bad, sign = bad[~d_ok], sign[~d_ok]
            if not bad.size:
                break
    return fwd, ok


def sample(
    path: Path,
    spec: MotionSpec,
    *,
    arclength: ArcLength | None = None,
    look_at: ArrayLike | None = None,
) -> Motion:
    """Sample an object's motion along a path at every frame of ``spec``.

    Parameters
    ----------
    path : Path
        The path in world space.
    spec : MotionSpec
    arclength : ArcLength, optional
        A prepared table of ``path`` (pass one to share it between objects).
    look_at : array_like, shape (3,) or (F, 3), optional
        World-space target for ``orientation="look-at"``: a point, or one point per
        frame (a moving target).  Required for that orientation, ignored otherwise.

    Returns
    -------
    Motion

    Raises
    ------
    InvalidParameterError
        ``look_at`` missing or of the wrong shape; the target coincides with the
        object on every frame.
    """
    table = arclength if arclength is not None else ArcLength(path)
    if table.path is not path:
        raise InvalidParameterError("`arclength` was prepared for a different path.", "arclength")
    frames = spec.frames
    times = (frames - spec.frame_start) / float(spec.frame_end - spec.frame_start)
    timing = spec.timing
    fraction = timing.value(times)
    messages: list[Message] = []
    if not timing.may_reverse:
        back = np.flatnonzero(np.diff(fraction) < -1e-12)
        if back.size:
            i = int(back[0]) + 1
            raise InvalidParameterError(
                f"The timing {timing.text()!r} goes backwards at t = {times[i]:.4g} (frame {frames[i]:g}); choose a "
                "timing that only moves forward, or keys that go back on purpose.",
                "timing",
            )
    beyond = (fraction < 0) | (fraction > 1)
    if beyond.any():
        spans = [(int(frames[a]), int(frames[b])) for a, b in runs(beyond)]
        messages.append(Message.warning(
            f"The timing {timing.text()!r} goes past the ends of the path at frames {frame_ranges_text(spans)}; "
            "the object waits at the end there."
        ))
        fraction = np.clip(fraction, 0.0, 1.0)
    if hasattr(timing, "scale"):
        messages.append(Message.info(
            f"The velocity sketch was scaled by {timing.scale:.6g} so that it covers exactly the whole path."
        ))
    if not getattr(table, "converged", True):
        messages.append(Message.warning(
            f"The arc length did not reach its tolerance (estimated error {table.error_estimate:.3g} of "
            f"{table.length:.6g}); the path has a sharp kink or extreme weights."
        ))
    distances = fraction * table.length
    u = table.u_of_s(distances)
    positions = path.evaluate(u)
    scale = table.length

    if spec.orientation == "tangent":
        forward, ok = _tangents(path, u, scale)
        if not ok.any():  # pragma: no cover - a path of positive length has a tangent
            raise InvalidParameterError("The path has no direction of travel anywhere.", "path")
    else:
        if look_at is None:
            raise InvalidParameterError("Orientation 'look-at' needs a target (`look_at`).", "look_at")
        target = np.asarray(look_at, dtype=np.float64)
        if target.shape not in ((3,), (len(frames), 3)) or not np.isfinite(target).all():
            raise InvalidParameterError(
                f"`look_at` must be a finite point, shape (3,) or ({len(frames)}, 3), got shape {target.shape}.",
                "look_at",
            )
        forward, ok = unit_directions(target - positions, scale)
        if not ok.any():
            raise InvalidParameterError(
                "The look-at target is at the object's position on every frame.", "look_at"
            )
    if not ok.all():
        bad = runs(~ok)
        what = "the path has no direction" if spec.orientation == "tangent" else "the look-at target is at the object"
        messages.append(Message.warning(
            f"At frames {frame_ranges_text([(int(frames[a]), int(frames[b])) for a, b in bad])} "
            f"{what}; the orientation of the neighbouring frames is held."
        ))
        forward = fill_from_neighbours(forward, ok)

    rotations, filled = rotation_from_forward_up(forward, spec.world_up, spec.forward_axis, spec.up_axis)
    if filled.any():
        spans = [(int(frames[a]), int(frames[b])) for a, b in runs(filled)]
        messages.append(Message.info(
            f"At frames {frame_ranges_text(spans)} the forward direction is parallel to world up; "
            "up is carried over from the neighbouring frames."
        ))
    quaternions = hemisphere_continuous(quaternion_from_matrix(rotations))

    achieved = np.diff(table.s_of_u(u))
    wanted = np.diff(distances)
    biggest = float(np.max(np.abs(wanted))) if wanted.size else 0.0
    deviation = float(np.max(np.abs(achieved - wanted)) / biggest) if biggest > 0 else 0.0
    if not math.isfinite(deviation):  # pragma: no cover - defensive
        deviation = math.inf
    return Motion(
        frames=frames,
        times=times,
        distances=distances,
        parameters=u,
        positions=positions,
        rotations=rotations,
        quaternions=quaternions,
        path_length=table.length,
        max_speed_deviation=deviation,
        messages=messages,
    )
