"""The ``look-at`` orientation: forward towards a centre of interest, up as given.

The centre of interest (Parent, *Computer Animation: Algorithms and Techniques*,
ch. 3) is a point, one point per frame (a moving object), or, with ``along=true``, a
point travelling another curve ``C(s)`` at the object's fraction of its own path.
Up is the up reference made orthogonal to the view.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..errors import InvalidParameterError
from ..registry import Parameter
from .context import OrientationContext
from .inputs import checked_vectors
from .method import Directions, register
from .parameters import COMMON, NEAR
from .targets import points_at_fraction
from .view import view_towards

Array = NDArray[np.float64]

PARAMETERS: tuple[Parameter, ...] = COMMON + (
    NEAR,
    Parameter("along", bool, "the target is a curve: the centre of interest travels it with the object"),
)


def look_at_target(context: OrientationContext) -> Array:
    """The centre of interest, shape (3,) or (F, 3).

    Raises
    ------
    InvalidParameterError
        No target was given, or it is not a finite point (or one per frame).
    """
    inputs = context.inputs
    if inputs.look_at_path is not None:
        return points_at_fraction(inputs.look_at_path, context.fraction)
    if inputs.look_at is not None:
        return checked_vectors(inputs.look_at, len(context.s), "look_at")
    raise InvalidParameterError("Orientation 'look-at' needs a target (`look_at`).", "look_at")


def look_at_directions(context: OrientationContext) -> Directions:
    """Forward towards the target (F, 3), up the up reference."""
    target = look_at_target(context)
    return Directions(view_towards(context, target, "look-at target"), context.up,
                      target=np.broadcast_to(target, context.positions.shape).copy())


register("look-at", look_at_directions, PARAMETERS, "forward towards a centre of interest: a point, an object or a curve")
