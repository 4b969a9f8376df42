"""Sampled motion along a path: positions and orientations for every frame.

This is where the core's parts meet: the distance-time function gives the distance
travelled at each frame, the arc-length table turns distance into the path parameter,
the path gives position and tangent, and :mod:`..rotations.frames` turns directions into
rotations.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..arclength import ArcLength
from ..checks import real_array
from ..errors import InvalidParameterError
from ..messages import Message, frame_ranges_text
from ..orientation import Orientation, OrientationInputs, orient
from ..orientation.space import rigid_motion
from ..paths.path import Path
from ..rotations.frames import parse_axis, runs
from ..rotations.matrices import hemisphere_continuous, quaternion_from_matrix
from ..rotations.quaternion import angle_between
from ..timing import DistanceFunction, SineEase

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
    orientation : Orientation or str
        How the object faces (see :mod:`.orientation`); text such as
        ``"rmf:bank=1"`` is parsed.
    forward_axis, up_axis : str
        Local axes sent forward and up, e.g. ``"+Y"``/``"+Z"`` (Follow Path's default)
        or ``"-Z"``/``"+Y"`` (cameras and lights).
    world_up : tuple of 3 float
        Reference up direction in world space (Blender's world up is +Z).
    fps : float
        Frames per second: banking needs real speeds, the report angular velocity.
    turn_warning : float
        Warn where the object turns faster than this, degrees per second (0: never): a
        snap at a polyline's corner or a spin at a fit's end is otherwise only a number.
    offset : float
        Arc length added to the distance the timing gives, scene units: a start
        distance, and a follower's place in a formation (``offset - k * spacing``).
        On an open path the result is held within ``[0, L]`` (an object behind the
        start waits there until it has room; past the end it waits at the end); on a
        closed path it wraps modulo ``L``.
    laps : int
        Times round a closed path: the timing runs over ``laps * L``, wrapping.
    cycle : bool
        Periodic motion (closed paths only): the timing runs over ``F`` frames
        (``frame_end + 1 - frame_start``) instead of ``F - 1``, so the frame after the
        last would be the first again; position and rotation are then periodic.
    delay : float
        With ``cycle``, frames the timing is shifted by, wrapping within the period
        (a staggered follower of a loop).  Without ``cycle`` it must be 0: a stagger
        without a cycle shifts the frame range instead.
    """

    frame_start: int
    frame_end: int
    timing: DistanceFunction = SineEase()
    orientation: Orientation = Orientation()
    forward_axis: str = "+Y"
    up_axis: str = "+Z"
    world_up: tuple[float, float, float] = (0.0, 0.0, 1.0)
    fps: float = 24.0
    turn_warning: float = 360.0
    offset: float = 0.0
    laps: int = 1
    cycle: bool = False
    delay: float = 0.0

    def __post_init__(self) -> None:
        self._check_placement()
        for name in ("frame_start", "frame_end"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
                raise InvalidParameterError(f"`{name}` must be a whole frame number, got {value!r}.", name)
            if abs(int(value)) > MAX_FRAME:
                raise InvalidParameterError(
                    f"`{name}` ({value}) is outside Blender's frame range (-{MAX_FRAME} to {MAX_FRAME}).", name
                )
        if self.frame_end <= self.frame_start:
            raise InvalidParameterError(
                f"The end frame ({self.frame_end}) must be after the start frame ({self.frame_start}): "
                "`frame_end` must be greater than `frame_start`.",
                "frame_end",
            )
        if not isinstance(self.timing, DistanceFunction):
            raise InvalidParameterError(
                f"`timing` must be a DistanceFunction, got {type(self.timing).__name__}.", "timing"
            )
        if isinstance(self.orientation, str):
            object.__setattr__(self, "orientation", Orientation.from_text(self.orientation))
        if not isinstance(self.orientation, Orientation):
            raise InvalidParameterError(
                f"`orientation` must be an Orientation or its text, got {type(self.orientation).__name__}.",
                "orientation",
            )
        if isinstance(self.fps, bool) or not isinstance(self.fps, (int, float)) or not (math.isfinite(self.fps) and self.fps > 0):
            raise InvalidParameterError(f"`fps` must be a positive number of frames per second, got {self.fps!r}.", "fps")
        if isinstance(self.turn_warning, bool) or not isinstance(self.turn_warning, (int, float)) or not (
            math.isfinite(self.turn_warning) and self.turn_warning >= 0
        ):
            raise InvalidParameterError(
                f"`turn_warning` must be 0 (never) or more degrees per second, got {self.turn_warning!r}.", "turn_warning"
            )
        fi, _ = parse_axis(self.forward_axis, "forward_axis")
        ui, _ = parse_axis(self.up_axis, "up_axis")
        if fi == ui:
            raise InvalidParameterError(
                f"The forward axis ({self.forward_axis}) and the up axis ({self.up_axis}) must differ (`up_axis`).",
                "up_axis",
            )
        up = real_array(self.world_up, "world_up", (3,), "(3,)", ndim=1)
        if not np.abs(up).max() > 0:
            raise InvalidParameterError(f"`world_up` must be a non-zero 3D vector, got {self.world_up!r}.", "world_up")

    def _check_placement(self) -> None:
        if isinstance(self.offset, bool) or not isinstance(self.offset, (int, float)) or not math.isfinite(self.offset):
            raise InvalidParameterError(f"`offset` must be a finite distance, got {self.offset!r}.", "offset")
        if isinstance(self.laps, bool) or not isinstance(self.laps, (int, np.integer)) or self.laps < 1:
            raise InvalidParameterError(f"`laps` must be a whole number of laps, 1 or more, got {self.laps!r}.", "laps")
        if not isinstance(self.cycle, bool):
            raise InvalidParameterError(f"`cycle` must be true or false, got {self.cycle!r}.", "cycle")
        if isinstance(self.delay, bool) or not isinstance(self.delay, (int, float)) or not (
            math.isfinite(self.delay) and self.delay >= 0
        ):
            raise InvalidParameterError(f"`delay` must be 0 or more frames, got {self.delay!r}.", "delay")
        if self.delay and not self.cycle:
            raise InvalidParameterError(
                "`delay` shifts the timing within a cycle; without `cycle` shift the frame range instead.", "delay"
            )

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
        Arc length travelled, scene units, from the path's start: with an offset, and on
        a closed path counted on through the seam (laps; the place on the path is this
        modulo :attr:`path_length`).
    parameters : ndarray, shape (F,)
        Path parameter ``u`` at each frame.
    positions : ndarray, shape (F, 3)
        World-space positions, on the path (a moving path: where it is at that frame).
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
    angular_velocity : ndarray, shape (F - 1,)
        Rotation from each frame to the next, degrees per second.
    roll : ndarray, shape (F,)
        Roll added about forward (constant, keyed, tilt, banking), radians.
    bank : ndarray, shape (F,)
        The banking part of the roll, radians (zero without banking).
    fps : float
        Frames per second of the samples.
    targets : ndarray, shape (F, 3) or (0, 3)
        World-space centre of interest at each frame, for orientations that look at one
        (look-at, look-ahead); no rows otherwise.  Show Motion draws a camera's line to it.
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
    angular_velocity: NDArray[np.float64] = dataclasses.field(default_factory=lambda: np.zeros(0))
    roll: NDArray[np.float64] = dataclasses.field(default_factory=lambda: np.zeros(0))
    bank: NDArray[np.float64] = dataclasses.field(default_factory=lambda: np.zeros(0))
    fps: float = 24.0
    targets: NDArray[np.float64] = dataclasses.field(default_factory=lambda: np.zeros((0, 3)))

    @property
    def speeds(self) -> NDArray[np.float64]:
        """Speed along the path from each frame to the next, scene units per second, shape (F - 1,)."""
        return np.abs(np.diff(self.distances)) * self.fps

    @property
    def max_speed(self) -> float:
        """Fastest speed along the path, scene units per second (0 for a single frame)."""
        return float(self.speeds.max(initial=0.0))

    @property
    def mean_speed(self) -> float:
        """Distance travelled over time taken, scene units per second (0 for a single frame)."""
        return float(self.speeds.mean()) if len(self.frames) > 1 else 0.0

    @property
    def max_bank_angle(self) -> float:
        """Largest bank angle, degrees (0 without banking)."""
        return float(np.degrees(np.abs(self.bank).max(initial=0.0)))

    @property
    def max_bank_angle_frame(self) -> int | None:
        """The frame of the largest bank angle, or None without banking."""
        if not self.bank.size or not np.any(self.bank):
            return None
        return int(self.frames[int(np.argmax(np.abs(self.bank)))])

    @property
    def max_angular_velocity(self) -> float:
        """Fastest turn, degrees per second (0 for a single frame)."""
        return float(self.angular_velocity.max(initial=0.0))

    @property
    def max_angular_velocity_frame(self) -> int | None:
        """Frame at which the fastest turn starts."""
        if not self.angular_velocity.size:
            return None
        return int(self.frames[int(np.argmax(self.angular_velocity))])


def sample(
    path: Path,
    spec: MotionSpec,
    *,
    arclength: ArcLength | None = None,
    look_at: ArrayLike | None = None,
    inputs: OrientationInputs | None = None,
    path_motion: ArrayLike | None = None,
    at: ArrayLike | None = None,
) -> Motion:
    """Sample an object's motion along a path at every frame of ``spec``.

    Parameters
    ----------
    path : Path
        The path in world space (or, with ``path_motion``, in its own space).
    spec : MotionSpec
    arclength : ArcLength, optional
        A prepared table of ``path`` (pass one to share it between objects).
    look_at : array_like, shape (3,) or (F, 3), optional
        World-space target for ``orientation="look-at"``: a point, or one point per
        frame (a moving target).  Required for that orientation, ignored otherwise.
        Shorthand for ``inputs.look_at``.
    inputs : OrientationInputs, optional
        Up references, a centre-of-interest curve, the curve's tilt
        (see :class:`~.orientation.OrientationInputs`), in world space.
    path_motion : array_like, shape (F, 4, 4), optional
        A path that moves: its rigid transform at each frame, ``world = M_f @ p``
        for a point ``p`` of ``path`` (a rail on a moving ship).  The timing,
        distances and speeds are along ``path`` itself (the distance travelled along
        the rail); positions and rotations are mapped to world by each frame's
        transform, and the orientation is worked out in the path's space with the
        world-space inputs taken into it (:mod:`..orientation.space`): the path's
        own frames turn with it, world up stays world up.
    at : array_like, shape (N,), optional
        Frame times to sample instead of the spec's frames, sub-frames allowed
        (increasing, within the frame range): the exact motion between frames, for
        a fit of few keys.  Per-frame inputs (moving targets, ``path_motion``) must
        then have one row per time.

    Returns
    -------
    Motion

    Raises
    ------
    InvalidParameterError
        ``look_at`` missing or of the wrong shape; the target coincides with the
        object on every frame; ``path_motion`` not one rigid transform per frame.
    """
    if not isinstance(path, Path):
        raise InvalidParameterError(f"`path` must be a Path (such as BezierPath), got {type(path).__name__}.", "path")
    if not isinstance(spec, MotionSpec):
        raise InvalidParameterError(f"`spec` must be a MotionSpec, got {type(spec).__name__}.", "spec")
    if arclength is not None and not isinstance(arclength, ArcLength):
        raise InvalidParameterError(
            f"`arclength` must be an ArcLength of `path`, got {type(arclength).__name__}.", "arclength"
        )
    if inputs is not None and not isinstance(inputs, OrientationInputs):
        raise InvalidParameterError(f"`inputs` must be OrientationInputs, got {type(inputs).__name__}.", "inputs")
    table = arclength if arclength is not None else ArcLength(path)
    if table.path is not path:
        raise InvalidParameterError("`arclength` was prepared for a different path.", "arclength")
    space: tuple[NDArray[np.float64], NDArray[np.float64]] | None = None
    if path_motion is not None:
        space = rigid_motion(path_motion, "path_motion")
        count = len(spec.frames) if at is None else int(np.size(at))
        if len(space[0]) != count:
            raise InvalidParameterError(
                f"`path_motion` has {len(space[0])} transforms; the spec has {count} frames, one each.",
                "path_motion",
            )
    closed = path.cyclic
    for name, asked in (("laps", spec.laps != 1), ("cycle", spec.cycle)):
        if asked and not closed:
            raise InvalidParameterError(
                f"`{name}` needs a closed path (a cyclic spline), and this path is open: its ends are apart, so "
                "the motion cannot go round again; close the curve (Toggle Cyclic) or drop it.",
                name,
            )
    frames = spec.frames if at is None else _times_within(at, spec)
    period = float(spec.frame_end - spec.frame_start + (1 if spec.cycle else 0))
    times = (frames - spec.frame_start - spec.delay) / period
    wraps = np.zeros_like(times)
    if spec.cycle and spec.delay:
        wraps = np.floor(times)
        times = times - wraps
    timing = spec.timing
    fraction = timing.value(times)
    messages: list[Message] = []
    if spec.cycle:
        ends = timing.derivative(np.array([0.0, 1.0]))
        if abs(float(ends[1] - ends[0])) > 1e-9 * max(1.0, float(np.abs(ends).max())):
            messages.append(Message.info(
                f"The loop is seamless in position and rotation, but the timing {timing.text()!r} ends at "
                f"{ends[1]:.3g}x and starts at {ends[0]:.3g}x the mean speed, so the speed changes at the seam; "
                "`timing` constant keeps one speed all the way round."
            ))
        elif float(np.abs(ends).max()) < 1e-9:
            messages.append(Message.info(
                f"The timing {timing.text()!r} comes to rest at its ends, so the loop pauses at the seam; "
                "`timing` constant keeps one speed all the way round."
            ))
    if not timing.may_reverse:
        back = np.flatnonzero(np.diff(fraction + wraps) < -1e-12)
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
    length = table.length
    distances = spec.offset + (fraction + wraps) * (spec.laps * length)
    if closed:
        # Wrapped into [0, L], a whole lap ending at L (not 0): without an offset or laps
        # the distances are unchanged, and the last frame is at u = m.
        along = np.mod(distances, length)
        along[(along == 0) & (distances > 0)] = length
    else:
        along = _held_on_open_path(distances, length, frames, spec.offset, messages)
        distances = along
    u = table.u_of_s(along)
    positions = path.evaluate(u)
    if look_at is not None:
        inputs = dataclasses.replace(inputs or OrientationInputs(), look_at=real_array(look_at, "look_at", finite=False))
    if space is not None:
        inputs = dataclasses.replace(inputs or OrientationInputs(), space=space[0])
    oriented = orient(
        table, u, along, positions, frames, times, spec.orientation,
        fps=spec.fps, forward_axis=spec.forward_axis, up_axis=spec.up_axis, world_up=spec.world_up, inputs=inputs,
    )
    messages.extend(oriented.messages)
    rotations, targets = oriented.rotations, oriented.targets
    if space is not None:
        matrices, turns = space
        positions = np.einsum("fij,fj->fi", matrices[:, :3, :3], positions) + matrices[:, :3, 3]
        if len(targets):
            targets = np.einsum("fij,fj->fi", matrices[:, :3, :3], targets) + matrices[:, :3, 3]
        rotations = turns @ rotations
        messages.append(_world_speed_note(positions, distances, frames, spec.fps))
    quaternions = hemisphere_continuous(quaternion_from_matrix(rotations))
    angular = np.degrees(angle_between(quaternions[:-1], quaternions[1:])) * spec.fps
    if spec.turn_warning > 0 and angular.size and angular.max() > spec.turn_warning:
        fast = np.append(angular > spec.turn_warning, False)
        peak = int(np.argmax(angular))
        messages.append(Message.warning(
            f"The object turns faster than {spec.turn_warning:g}°/s at frames "
            f"{frame_ranges_text([(int(frames[a]), int(frames[b])) for a, b in runs(fast)])} (up to "
            f"{angular[peak]:.4g}°/s at frame {int(frames[peak])}): a snap or a spin. A smooth path (a curve, or "
            "the catmull-rom family for a mesh), gentler timing or more frames slow it; `turn_warning` sets this "
            "threshold."
        ))

    # Where the distance wraps (a closed path), the error is taken modulo the length.
    error = table.s_of_u(u) - along
    if closed:
        error = np.mod(error + 0.5 * length, length) - 0.5 * length
    achieved = np.diff(distances + error)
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
        angular_velocity=angular,
        roll=oriented.roll,
        bank=oriented.bank,
        fps=spec.fps,
        targets=targets,
    )


def _times_within(at: ArrayLike, spec: MotionSpec) -> NDArray[np.float64]:
    """Sample times (N,) checked: finite, increasing, within the spec's frame range."""
    times = real_array(at, "at", ndim=1)
    if not len(times) or np.any(np.diff(times) <= 0) or times[0] < spec.frame_start or times[-1] > spec.frame_end:
        raise InvalidParameterError(
            f"`at` must be increasing frame times within {spec.frame_start}-{spec.frame_end}.", "at"
        )
    return times


def _world_speed_note(
    positions: NDArray[np.float64], distances: NDArray[np.float64], frames: NDArray[np.float64], fps: float
) -> Message:
    """What the speeds mean on a moving path: along it; the world speed adds its motion."""
    along = np.abs(np.diff(distances)) * fps
    world = np.linalg.norm(np.diff(positions, axis=0), axis=1) * fps
    if not world.size:
        return Message.info("The path moves: the object follows it where it is at each frame.")
    i = int(np.argmax(world))
    return Message.info(
        f"The path moves: the object follows it where it is at each frame. The timing and the speeds reported "
        f"are along the path (up to {along.max():.4g} units per second); in the world, with the path's own "
        f"motion, the object moves at up to {world[i]:.4g} units per second (frames {int(frames[i])}-"
        f"{int(frames[i + 1])}), {world.mean():.4g} on average."
    )


def _held_on_open_path(
    distances: NDArray[np.float64], length: float, frames: NDArray[np.float64], offset: float, messages: list[Message]
) -> NDArray[np.float64]:
    """Distances (F,) held within ``[0, length]`` of an open path, with a note where they are.

    Only an ``offset`` (a start distance, a place in a formation) moves an object
    beyond the ends: behind the start it waits at the start until it has room, past
    the end it waits at the end.
    """
    if offset == 0:
        return distances
    before, after = distances < 0, distances > length
    if before.any():
        spans = [(int(frames[a]), int(frames[b])) for a, b in runs(before)]
        messages.append(Message.info(
            f"Its place ({offset:.6g} along the path) is behind the start at frames {frame_ranges_text(spans)}: it "
            "waits at the start of the open path until it has room."
        ))
    if after.any():
        spans = [(int(frames[a]), int(frames[b])) for a, b in runs(after)]
        messages.append(Message.info(
            f"Its place ({offset:.6g} along the path) is past the end at frames {frame_ranges_text(spans)}: it waits "
            "at the end of the open path there."
        ))
    return np.clip(distances, 0.0, length)
