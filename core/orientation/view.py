"""Forward towards a centre of interest, for the camera orientations.

``look-at`` and ``look-ahead`` both look from the object at ``P(s)`` towards a
centre of interest (Parent, *Computer Animation: Algorithms and Techniques*, ch. 3):
forward is ``(COI - P) / |COI - P|``.  Where the centre of interest is at the object
the direction is undefined and held from the neighbouring frames; where it comes
close the view swings quickly, which is reported.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..errors import InvalidParameterError
from ..messages import Message
from ..rotations.frames import fill_from_neighbours, unit_directions
from .context import OrientationContext

Array = NDArray[np.float64]


def near_distance(context: OrientationContext) -> float:
    """Distance under which a centre of interest is reported close: ``near``, else 2 % of L."""
    near = context.spec.near
    return near if near is not None else 0.02 * context.length


def view_towards(context: OrientationContext, target: Array, what: str) -> Array:
    """Unit directions from the samples' positions to ``target``, shape (F, 3).

    Parameters
    ----------
    context : OrientationContext
    target : ndarray, shape (3,) or (F, 3)
        The centre of interest.
    what : str
        How messages call it (``"look-at target"``).

    Raises
    ------
    InvalidParameterError
        The target is at the object on every frame.
    """
    positions = context.positions
    near = near_distance(context)
    offset = np.broadcast_to(target, positions.shape) - positions
    distance = np.linalg.norm(offset, axis=1)
    # Closer than 1e-9 of the path (or of the farthest target) is "at the object".
    scale = max(float(distance.max(initial=0.0)), context.length, 1e-300)
    forward, ok = unit_directions(offset, scale)
    if not ok.any():
        raise InvalidParameterError(f"The {what} is at the object's position on every frame.", "look_at")
    close = distance < near
    if close.any():
        context.messages.append(Message.warning(
            f"The {what} comes within {near:.3g} of the object at frames {context.frames_text(close)} "
            f"(closest {float(distance.min()):.3g}); the view swings quickly there."
        ))
    if not ok.all():
        context.messages.append(Message.warning(
            f"At frames {context.frames_text(~ok)} the {what} is at the object; the neighbouring frames' "
            "direction is held."
        ))
        forward = fill_from_neighbours(forward, ok)
    return forward
