"""The ``keys`` orientation: keyed rotations, alone or riding on a path frame.

Orientation keys ``(at, w, x, y, z)`` at frame numbers or distances along the path
(``by``) are interpolated by ``interp`` (nlerp, slerp, Bézier or squad:
:func:`..rotations.quaternion.interpolate_keys`).  With ``relative=true`` the keys are
rotations relative to a path frame ``base`` (tangent, fixed-up, frenet or rmf), so
they ride along with it; ``blend`` slerps from the keyed rotation (0) to the base
frame (1).  On a moving path (:mod:`.space`) keys stay world rotations, and relative
keys ride on the moving path's frame.

The keys may come at bake time (from an object's keyed rotation), so an
:class:`~.spec.Orientation` may have none; :func:`keys_directions` refuses it then.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..checks import real_array
from ..errors import InvalidParameterError
from ..messages import Message
from ..registry import Parameter
from ..rotations.matrices import matrix_from_quaternion, quaternion_from_matrix
from ..rotations.quaternion import interpolate_keys, slerp
from .context import OrientationContext, check_context
from .method import Directions, method_named, register
from .parameters import COMMON, Number
from .space import space_rotations

Array = NDArray[np.float64]

PARAMETERS: tuple[Parameter, ...] = COMMON + (
    Parameter("interp", str, "key interpolation: nlerp, slerp, bezier (default) or squad"),
    Parameter("by", str, "key positions are 'frame' numbers or 'distance' along the path"),
    Parameter("base", str, "the path frame used by relative and blend: tangent, fixed-up, frenet or rmf"),
    Number("blend", float, "0 uses the keys alone, 1 the base frame alone; in between slerps"),
    Parameter("relative", bool, "keys are rotations relative to the base frame, so they ride along"),
)


def rides_on_base(context: OrientationContext) -> bool:
    """Whether the base frame is used (``relative``, or ``blend`` above 0)."""
    spec = check_context(context).spec
    return spec.relative or spec.blend > 0


def keys_directions(context: OrientationContext) -> Directions:
    """The base frame's directions, or (keys alone) the tangent and up, unreported.

    Raises
    ------
    InvalidParameterError
        The orientation still has no keys.
    """
    if not check_context(context).spec.keys:
        raise InvalidParameterError(
            "Orientation 'keys' needs orientation keys (`orientation_keys`, or an object whose rotation is keyed).",
            "orientation_keys",
        )
    if not rides_on_base(context):
        # No path frame is needed: its warnings would be about nothing shown.
        return Directions(context.tangent, context.up, quiet=True)
    return method_named(context.spec.base).directions(context)


def keyed_rotations(context: OrientationContext) -> Array:
    """The keys interpolated at the samples, shape (F, 3, 3); keys checked and normalised.

    Raises
    ------
    InvalidParameterError
        A zero quaternion, or keys not in increasing order; no keys.
    """
    spec = check_context(context).spec
    if not spec.keys:
        raise InvalidParameterError("Orientation 'keys' has no keys (`orientation_keys`).", "orientation_keys")
    rows = np.asarray(spec.keys, dtype=np.float64)  # checked by Orientation: finite rows of five
    q = rows[:, 1:]
    # Lengths scaled by the largest component: 1e200 keys neither overflow nor vanish.
    size = np.abs(q).max(axis=1)
    norm = size * np.linalg.norm(q / np.where(size > 0, size, 1.0)[:, None], axis=1)
    zero = np.flatnonzero(norm < 1e-9)
    if zero.size:
        raise InvalidParameterError(
            f"Orientation key {int(zero[0])} is the zero quaternion, which is no rotation (`orientation_keys`).",
            "orientation_keys",
        )
    off = np.flatnonzero(np.abs(norm - 1.0) > 1e-6)
    if off.size:
        context.messages.append(Message.info(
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
            f"({at[i - 1]:g}) in `orientation_keys`.",
            "orientation_keys",
        )
    where = context.frames if spec.by == "frame" else context.s
    return matrix_from_quaternion(interpolate_keys(q / norm[:, None], at, where, spec.interp))


def keys_finish(context: OrientationContext, rotations: Array) -> Array:
    """The keyed rotations (F, 3, 3), relative to or blended with the base ``rotations`` (F, 3, 3).

    Raises
    ------
    InvalidParameterError
        ``rotations`` not finite (F, 3, 3); the keys as :func:`keyed_rotations`.
    """
    context = check_context(context)
    rotations = real_array(rotations, "rotations", (3, 3), f"({len(context.s)}, 3, 3)", ndim=3)
    if len(rotations) != len(context.s):
        raise InvalidParameterError(f"`rotations` must have {len(context.s)} rows, got {len(rotations)}.", "rotations")
    keyed = keyed_rotations(context)
    space = space_rotations(context.inputs)
    if space is not None and not context.spec.relative:
        # Keys are world rotations; the base frame is in the moving path's space.
        keyed = np.swapaxes(space, 1, 2) @ keyed
    if context.spec.relative:
        keyed = rotations @ keyed
    if context.spec.blend > 0:
        keyed = matrix_from_quaternion(
            slerp(quaternion_from_matrix(keyed), quaternion_from_matrix(rotations), context.spec.blend)
        )
    return keyed


register(
    "keys", keys_directions, PARAMETERS,
    "orientation keys at frames or distances, optionally relative to or blended with a path frame",
    keys_finish,
)
