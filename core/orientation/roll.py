"""Roll about the forward direction: banking into turns, roll keys, the curve's tilt.

Roll angles are right-handed about the forward direction (positive turns the up
axis clockwise as seen from behind), the same sense as a Blender curve's tilt.

Banking (lecture 3.1: the normal points into the turn; a plane tilts towards it):
a coordinated turn at speed ``v`` on a curve of curvature ``κ`` needs the bank angle
``atan(v² κ / g)``, the angle whose tangent is the centripetal over the gravitational
acceleration.  Pathglide scales it (``bank``; negative banks away from the turn,
centrifugal), smooths it over time with a Gaussian and limits it — Maya's Bank, Bank
Scale and Bank Limit, but from the speed the object actually has at each frame.

:func:`roll_on_top` adds all of it to the rotations of any orientation method, about
the object's own forward direction.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..checks import index_text, real_array, real_number
from ..errors import InvalidParameterError
from ..messages import Message
from ..rotations.frames import parse_axis, rotation_from_forward_up
from ..smoothing.kernels import _convolve, kernel_weights
from .context import OrientationContext, check_context
from .tangents import curvature_vectors


def _rows(value: object, name: str, count: int | None = None) -> Array:
    """Finite vectors (F, 3), ``F == count`` when given."""
    a = real_array(value, name, (3,), "(F, 3)" if count is None else f"({count}, 3)", ndim=2)
    if count is not None and len(a) != count:
        raise InvalidParameterError(f"`{name}` must have {count} rows, got {len(a)}.", name)
    return a


def _samples(value: object, name: str, count: int | None = None) -> Array:
    """Finite numbers (F,), ``F == count`` when given."""
    a = real_array(value, name, ndim=1, expected="(F,)" if count is None else f"({count},)")
    if count is not None and len(a) != count:
        raise InvalidParameterError(f"`{name}` must have {count} entries, got {len(a)}.", name)
    return a

Array = NDArray[np.float64]


def bank_angles(
    curvature: Array,
    forward: Array,
    up: Array,
    speed: Array,
    scale: float,
    limit_degrees: float,
    smooth_frames: float,
    gravity: float,
) -> Array:
    """Roll angles (radians, right-handed about forward) that bank into each turn.

    Parameters
    ----------
    curvature : ndarray, shape (F, 3)
        Curvature vectors of the path (towards the centre, length κ).
    forward, up : ndarray, shape (F, 3)
        The unrolled frame's unit forward and up directions.
    speed : ndarray, shape (F,)
        Speed along the path, scene units per second.
    scale : float
        1 for a coordinated turn, negative to bank away from the turn.
    limit_degrees : float
        Largest bank angle.
    smooth_frames : float
        Gaussian standard deviation in frames (0: no smoothing).
    gravity : float
        Scene units per second squared.

    Returns
    -------
    ndarray, shape (F,)

    Raises
    ------
    InvalidParameterError
        Arrays of other shapes or not finite; ``limit_degrees`` not in (0, 90],
        ``smooth_frames`` negative, ``gravity`` not positive, any of them not a
        finite number.
    """
    c = _rows(curvature, "curvature")
    f = len(c)
    fwd, up_ = _rows(forward, "forward", f), _rows(up, "up", f)
    v = _samples(speed, "speed", f)
    scale = real_number(scale, "scale")
    limit = real_number(limit_degrees, "limit_degrees")
    if not 0 < limit <= 90:
        raise InvalidParameterError(f"`limit_degrees` must be in (0, 90], got {limit:g}.", "limit_degrees")
    smooth = real_number(smooth_frames, "smooth_frames")
    if smooth < 0:
        raise InvalidParameterError(f"`smooth_frames` must be 0 or more, got {smooth:g}.", "smooth_frames")
    g = real_number(gravity, "gravity")
    if not g > 0:
        raise InvalidParameterError(f"`gravity` must be positive, got {g:g}.", "gravity")
    return _bank_angles(c, fwd, up_, v, scale, limit, smooth, g)


def _bank_angles(
    curvature: Array, forward: Array, up: Array, speed: Array, scale: float, limit_degrees: float,
    smooth_frames: float, gravity: float,
) -> Array:
    """:func:`bank_angles` of checked arguments."""
    side = np.cross(up, forward)  # towards the left of the direction of view
    lateral = np.einsum("ij,ij->i", curvature, side)  # signed curvature, + turning left
    # atan2 of the accelerations: a tiny gravity or a huge v² κ gives ±90° (then the
    # limit), never an overflow; scale multiplies the angle, as Maya's Bank Scale does.
    with np.errstate(over="ignore"):
        centripetal = speed * speed * lateral
    bank = scale * np.arctan2(np.nan_to_num(centripetal, nan=0.0), gravity)
    if smooth_frames > 0 and len(bank) > 1:
        bank = _convolve(bank[:, None], kernel_weights("gaussian", smooth_frames), "clamp", False)[:, 0]
    limit = np.radians(limit_degrees)
    # Tilting up towards +side is a negative right-handed turn about forward.
    return -np.clip(bank, -limit, limit)


def limit_rate(angles: Array, step: float) -> Array:
    """Angles (F,) changed as little as needed so that no two neighbours differ by more than ``step``.

    The average of a forward and a backward slew-rate limiter, so the ramp that replaces
    a jump is centred on it rather than lagging behind.  Each pass is two running
    extrema (``maximum.accumulate`` of ``a + i·step`` limits the fall, ``minimum`` of
    ``a - i·step`` the rise), vectorised; a sequence that already keeps the limit is
    returned unchanged, and values stay within the input's range.

    Parameters
    ----------
    angles : array_like, shape (F,)
        Finite.
    step : float
        Largest change between neighbours; 0 (or less) means no limit.

    Raises
    ------
    InvalidParameterError
        ``angles`` not finite numbers of shape (F,), ``step`` not a finite number.
    """
    a = _samples(angles, "angles")
    size = real_number(step, "step")
    if size <= 0 or len(a) < 2:
        return a
    if np.ptp(a) <= size:
        return a  # no two samples differ by more than the step
    return _limit_rate(a, size)


def _limit_rate(angles: Array, step: float) -> Array:
    """:func:`limit_rate` of checked arguments (a limit that acts)."""
    i = np.arange(len(angles)) * step

    def forward(a: Array) -> Array:
        fallen = np.maximum.accumulate(a + i) - i
        return np.minimum.accumulate(fallen - i) + i

    return 0.5 * (forward(angles) + forward(angles[::-1])[::-1])


def roll_from_keys(keys: Array, at: Array) -> Array:
    """Roll (radians) from keys ``(x, degrees)`` (n, 2) at positions ``at`` (F,).

    Cubic Hermite with Catmull-Rom slopes (flat at the ends), held outside the keys: a
    smooth roll through every key with no overshoot between two equal keys.

    Raises
    ------
    InvalidParameterError
        ``keys`` not finite numbers of shape (n, 2), n >= 1, with increasing ``x``;
        ``at`` not numbers of shape (F,) (infinities are held at the ends, NaN refused).
    """
    k = real_array(keys, "keys", (2,), "(n, 2)", ndim=2)
    if len(k) == 0:
        raise InvalidParameterError("`keys` is empty; give at least one roll key.", "keys")
    back = ~(np.diff(k[:, 0]) > 0)
    if back.any():
        raise InvalidParameterError(f"`keys` must be in increasing x; key{index_text(back)} (+1) is not after the one before.", "keys")
    where = real_array(at, "at", ndim=1, expected="(F,)", finite=False)
    if np.isnan(where).any():
        raise InvalidParameterError(f"`at` is NaN{index_text(np.isnan(where))}.", "at")
    return _roll_from_keys(k, where)


def _roll_from_keys(keys: Array, at: Array) -> Array:
    """:func:`roll_from_keys` of checked arguments."""
    x, y = keys[:, 0], np.radians(keys[:, 1])
    if len(x) == 1:
        return np.full(at.shape, y[0])
    slopes = np.zeros_like(y)
    slopes[1:-1] = (y[2:] - y[:-2]) / (x[2:] - x[:-2])
    seg = np.clip(np.searchsorted(x, at, side="right") - 1, 0, len(x) - 2)
    h = x[seg + 1] - x[seg]
    t = np.clip((at - x[seg]) / h, 0.0, 1.0)
    t2, t3 = t * t, t * t * t
    return (
        (2 * t3 - 3 * t2 + 1) * y[seg]
        + (t3 - 2 * t2 + t) * h * slopes[seg]
        + (-2 * t3 + 3 * t2) * y[seg + 1]
        + (t3 - t2) * h * slopes[seg + 1]
    )


def apply_roll(forward: Array, up: Array, angle: Array) -> Array:
    """``up`` (F, 3) turned by ``angle`` (F,) radians, right-handed about unit ``forward`` (F, 3).

    Raises
    ------
    InvalidParameterError
        Arrays of other shapes or not finite; the message names the argument.
    """
    fwd = _rows(forward, "forward")
    return _apply_roll(fwd, _rows(up, "up", len(fwd)), _samples(angle, "angle", len(fwd)))


def _apply_roll(forward: Array, up: Array, angle: Array) -> Array:
    """:func:`apply_roll` of checked arguments."""
    c, s = np.cos(angle)[:, None], np.sin(angle)[:, None]
    return c * up + s * np.cross(forward, up)


def curve_tilt(context: OrientationContext) -> Array:
    """The path curve's tilt at the samples (F,), radians: its joints' tilt, linear in ``u``.

    Raises
    ------
    InvalidParameterError
        Not one finite tilt per joint of the path.
    """
    context = check_context(context)
    joints = context.path.n_segments + 1
    knots = real_array(context.inputs.tilt, "tilt", finite=False)
    if knots.shape != (joints,):
        raise InvalidParameterError(f"`tilt` needs one value per joint ({joints}), got shape {knots.shape}.", "tilt")
    if not np.isfinite(knots).all():
        raise InvalidParameterError(f"`tilt` has a non-finite value{index_text(~np.isfinite(knots))}.", "tilt")
    return np.interp(context.u, np.arange(joints, dtype=np.float64), knots)


def set_roll(context: OrientationContext) -> Array:
    """Constant roll, roll keys and the curve's tilt (where used) at F samples, radians."""
    spec = check_context(context).spec
    roll = np.full(len(context.s), np.radians(spec.roll))
    if spec.roll_keys is not None:
        x = context.times if spec.roll_by == "time" else context.fraction
        roll = roll + _roll_from_keys(np.asarray(spec.roll_keys, dtype=np.float64), x)
    if spec.uses_tilt and context.inputs.tilt is not None:
        roll = roll + curve_tilt(context)
    return roll


def banking(context: OrientationContext, view: Array, view_up: Array, fps: float) -> Array:
    """Bank angles (F,), radians, at the speed the samples travel; the peak reported.

    Parameters
    ----------
    context : OrientationContext
    view, view_up : ndarray, shape (F, 3)
        The unrolled object's forward and up directions.
    fps : float
        Frames per second, for the speed and the roll rate.

    Raises
    ------
    InvalidParameterError
        ``view``, ``view_up`` not finite (F, 3), ``fps`` not a positive number.
    """
    context = check_context(context)
    spec, s, frames = context.spec, context.s, context.frames
    f = len(s)
    view, view_up = _rows(view, "view", f), _rows(view_up, "view_up", f)
    fps = _fps(fps)
    # On a closed path s wraps at the seam (laps, offsets): the speed is that of the unwrapped distance.
    travelled = np.unwrap(s, period=context.length) if context.path.cyclic and len(s) > 1 else s
    speed = np.abs(np.gradient(travelled)) * fps if len(s) > 1 else np.zeros(1)
    free = _bank_angles(
        curvature_vectors(context.path, context.u), view, view_up, speed,
        spec.bank, spec.bank_limit, spec.bank_smooth, spec.gravity,
    )
    step = np.radians(spec.bank_rate) / fps
    bank = _limit_rate(free, step) if spec.bank_rate > 0 and len(free) > 1 and np.ptp(free) > step else free
    held = np.abs(bank - free) > 1e-9
    if held.any():
        fastest = float(np.degrees(np.abs(np.diff(free)).max()) * fps)
        context.messages.append(Message.info(
            f"Banking rolls at most {spec.bank_rate:g}°/s (`bank_rate`): it was held back at frames "
            f"{context.frames_text(held)}, where it would have rolled up to {fastest:.3g}°/s (the path's curvature "
            "jumps there; `bank_smooth` spreads it further)."
        ))
    peak = int(np.argmax(np.abs(bank)))
    limited = np.isclose(abs(bank[peak]), np.radians(spec.bank_limit))
    context.messages.append(Message.info(
        f"Banking reaches {np.degrees(abs(bank[peak])):.3g}° at frame {int(frames[peak])}"
        + (f" (limited to {spec.bank_limit:g}°)." if limited else ".")
    ))
    return bank


def roll_on_top(
    context: OrientationContext, rotations: Array, fps: float, forward_axis: str, up_axis: str
) -> tuple[Array, Array, Array]:
    """Rotations (F, 3, 3) turned about the object's forward axis by roll, tilt and banking.

    Returns
    -------
    rotations : ndarray, shape (F, 3, 3)
    roll : ndarray, shape (F,)
        The total roll added, radians.
    bank : ndarray, shape (F,)
        Its banking part (zero without ``bank``).

    Raises
    ------
    InvalidParameterError
        ``rotations`` not finite (F, 3, 3), ``fps`` not a positive number, an axis
        name that is not one of ``+X`` ... ``-Z``.
    """
    context = check_context(context)
    rotations = real_array(rotations, "rotations", (3, 3), f"({len(context.s)}, 3, 3)", ndim=3)
    if len(rotations) != len(context.s):
        raise InvalidParameterError(f"`rotations` must have {len(context.s)} rows, got {len(rotations)}.", "rotations")
    fps = _fps(fps)
    fi, fs = parse_axis(forward_axis, "forward_axis")
    ui, us = parse_axis(up_axis, "up_axis")
    view = rotations[:, :, fi] * fs
    view_up = rotations[:, :, ui] * us
    roll = set_roll(context)
    bank = np.zeros(len(context.s))
    if context.spec.bank:
        bank = banking(context, view, view_up, fps)
        roll = roll + bank
    if np.any(roll):
        rotations, _ = rotation_from_forward_up(view, _apply_roll(view, view_up, roll), forward_axis, up_axis)
    return rotations, roll, bank


#: Highest frame rate, frames per second (Blender's is at most 32767).
MAX_FPS = 1e6


def _fps(fps: object) -> float:
    """Frames per second: a positive finite number up to :data:`MAX_FPS`."""
    number = real_number(fps, "fps")
    if not 0 < number <= MAX_FPS:
        raise InvalidParameterError(
            f"`fps` must be a positive number of frames per second, at most {MAX_FPS:g}, got {number:g}.", "fps"
        )
    return number
