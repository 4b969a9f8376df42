"""The Frenet frame along a path, with its failures handled.

``T = P'/|P'|``, ``B = (P' × P'')/|P' × P''|``, ``N = B × T``.  The lecture's frame
is ``w = T``, ``u = (P'' × P')/|P'' × P'| = -B`` and ``v = u × w = -N``: Pathglide sends
the object's forward axis to ``w`` and its up axis to ``v``, which for a camera (−Z
forward, +Y up) gives the columns ``(u, v, -w)`` the lecture prescribes.

Where ``P'' ∥ P'`` (straight stretches, inflection points) ``N`` is undefined; the
frame is interpolated across such a stretch from the defined frames on either side
(slerp by arc length, then made orthogonal to the actual tangent) and held past the
ends.  Where the binormal reverses between neighbouring samples (an S-bend: the
curve turns the other way) the normal flips; :func:`frenet_frames` reports where.

The ``frenet`` orientation (:func:`frenet_directions`) sends forward along ``T`` and
up along ``v = -N``, away from the centre of curvature (Parent, *Computer
Animation: Algorithms and Techniques*, ch. 3, on the Frenet frame and its
failures).  It takes roll and tilt but no banking: its up is already square to the
turn, so banking about forward would have no lateral curvature to act on.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from numpy.typing import NDArray

from ..checks import real_array, real_number
from ..errors import InvalidParameterError
from ..messages import Message
from ..rotations.frames import perpendicular_to, runs
from ..rotations.matrices import matrix_from_quaternion, quaternion_from_matrix
from ..rotations.quaternion import slerp
from .context import OrientationContext, check_context
from .method import Directions, register
from .parameters import ROLL

Array = NDArray[np.float64]

#: Curvature times path length below which the normal counts as undefined.
STRAIGHT = 1e-6


@dataclasses.dataclass
class FrenetFrames:
    """Frenet frames at F samples.

    Attributes
    ----------
    tangent, normal, binormal : ndarray, shape (F, 3)
        Right-handed orthonormal: ``binormal = tangent × normal``.
    defined : ndarray of bool, shape (F,)
        False where the normal was interpolated or held (straight, inflection).
    flips : ndarray of int
        Sample indices where the normal flips side relative to the previous defined
        sample (the binormals point more than 90° apart).
    """

    tangent: Array
    normal: Array
    binormal: Array
    defined: NDArray[np.bool_]
    flips: NDArray[np.intp]

    @property
    def up(self) -> Array:
        """The lecture's up ``v = -N``, shape (F, 3)."""
        return -self.normal


def frenet_frames(tangent: Array, d1: Array, d2: Array, s: Array, scale: float) -> FrenetFrames | None:
    """Frenet frames from the first two derivatives at F samples.

    Parameters
    ----------
    tangent : ndarray, shape (F, 3)
        Unit tangents (``P'/|P'|``, with zero-speed samples already resolved).
    d1, d2 : ndarray, shape (F, 3)
        ``P'(u)`` and ``P''(u)`` at the samples.
    s : ndarray, shape (F,)
        Arc length of each sample, used to interpolate across undefined stretches.
    scale : float
        The path length (``κ · scale < 1e-6`` counts as straight).

    Returns
    -------
    FrenetFrames, or None when the normal is undefined at every sample (the path is
    straight).

    Raises
    ------
    InvalidParameterError
        Arrays of other shapes or with non-finite values, ``tangent`` not of unit
        length, ``scale`` not a positive number; the message names the argument.
    """
    t = real_array(tangent, "tangent", (3,), "(F, 3)", ndim=2)
    f = len(t)
    a, b = (real_array(v, name, (3,), f"({f}, 3)", ndim=2) for v, name in ((d1, "d1"), (d2, "d2")))
    arc = real_array(s, "s", ndim=1, expected=f"({f},)")
    for name, v in (("d1", a), ("d2", b), ("s", arc)):
        if len(v) != f:
            raise InvalidParameterError(f"`{name}` must have {f} rows (one per tangent), got {len(v)}.", name)
    if f and not np.allclose(np.einsum("ij,ij->i", t, t), 1.0, rtol=0.0, atol=1e-9):
        raise InvalidParameterError("`tangent` must be unit vectors (P'/|P'|).", "tangent")
    size = real_number(scale, "scale")
    if not size > 0:
        raise InvalidParameterError(f"`scale` must be positive, got {size:g}.", "scale")
    return _frenet_frames(t, a, b, arc, size)


def _frenet_frames(tangent: Array, d1: Array, d2: Array, s: Array, scale: float) -> FrenetFrames | None:
    """:func:`frenet_frames` of checked arguments."""
    cross = np.cross(d1, d2)
    speed = np.linalg.norm(d1, axis=1)
    cnorm = np.linalg.norm(cross, axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        kappa = np.where(speed > 0, cnorm / np.where(speed > 0, speed, 1.0) ** 3, 0.0)
    defined = kappa * scale > STRAIGHT
    if not defined.any():
        return None
    binormal = np.zeros_like(tangent)
    binormal[defined] = cross[defined] / cnorm[defined, None]
    # Keep B exactly orthogonal to the tangent used (which may come from P'' at a cusp).
    binormal -= np.einsum("ij,ij->i", binormal, tangent)[:, None] * tangent
    normal = np.cross(binormal, tangent)
    good = np.flatnonzero(defined)
    nb = np.linalg.norm(normal[good], axis=1)
    normal[good] /= nb[:, None]
    binormal[good] = np.cross(tangent[good], normal[good])

    flips = good[1:][np.einsum("ij,ij->i", binormal[good[1:]], binormal[good[:-1]]) < 0]
    if not defined.all():
        normal = _fill(tangent, normal, binormal, defined, s)
        binormal = np.cross(tangent, normal)
    return FrenetFrames(tangent, normal, binormal, defined, flips)


def _fill(tangent: Array, normal: Array, binormal: Array, defined: NDArray[np.bool_], s: Array) -> Array:
    """Normals across undefined runs: slerped between the frames that bound them."""
    out = normal.copy()
    frames = np.stack([tangent, normal, binormal], axis=-1)  # columns T, N, B
    n = len(defined)
    for a, b in runs(~defined):
        before, after = a - 1, b + 1
        if before < 0 and after >= n:  # pragma: no cover - excluded by the caller
            continue
        if before < 0 or after >= n:
            # Held past the ends of the defined part.
            src = after if before < 0 else before
            out[a : b + 1] = normal[src]
        else:
            q0, q1 = quaternion_from_matrix(frames[[before, after]])
            span = s[after] - s[before]
            frac = np.clip((s[a : b + 1] - s[before]) / span, 0.0, 1.0) if span != 0 else np.linspace(0, 1, b - a + 3)[1:-1]
            out[a : b + 1] = matrix_from_quaternion(slerp(q0, q1, frac))[:, :, 1]
        # Orthogonal to the actual tangent of each filled sample.
        out[a : b + 1] = perpendicular_to(tangent[a : b + 1], out[a : b + 1])
    return out


def frenet_directions(context: OrientationContext) -> Directions:
    """Forward ``T`` and up ``-N`` at F samples, saying where the frame was filled or flips.

    On a straight path (no normal anywhere) up is the up reference instead.
    """
    context = check_context(context)
    path, u = context.path, context.u
    ff = _frenet_frames(context.tangent, path.evaluate(u, 1), path.evaluate(u, 2), context.s, context.length)
    if ff is None:
        context.messages.append(Message.warning(
            "The path is straight, so the Frenet frame has no normal; the up reference is used instead."
        ))
        return Directions(context.tangent, context.up)
    if not ff.defined.all():
        context.messages.append(Message.info(
            f"At frames {context.frames_text(~ff.defined)} the path is straight or inflects (P'' ∥ P'); the "
            "Frenet frame is interpolated from its neighbours there."
        ))
    if ff.flips.size:
        frames = context.frames
        context.messages.append(Message.warning(
            f"The Frenet normal flips at frame{'s' if ff.flips.size > 1 else ''} "
            f"{', '.join(str(int(frames[i])) for i in ff.flips[:5])}{' ...' if ff.flips.size > 5 else ''}, "
            "where the path turns the other way (an S-bend); 'rmf' or 'fixed-up' keep up steady."
        ))
    return Directions(context.tangent, ff.up)


register("frenet", frenet_directions, ROLL, "the Frenet frame: forward along T, up along -N (away from the turn)")
