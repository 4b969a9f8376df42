"""The ``look-ahead`` orientation: forward towards the path itself, further on.

The centre of interest is the path point ``ahead`` units further along, ``P(s + Δs)``
(continued along the end tangent past the end of an open path), or the average of
``points`` such points ``spacing`` apart, which steadies a shaking camera (Parent,
*Computer Animation: Algorithms and Techniques*, ch. 3).  Up is the up reference
made orthogonal to the view.
"""

from __future__ import annotations

import math

from ..errors import InvalidParameterError
from ..registry import Parameter
from .context import OrientationContext
from .method import Directions, register
from .parameters import COMMON, NEAR, Number
from .targets import look_ahead_points
from .view import view_towards

PARAMETERS: tuple[Parameter, ...] = COMMON + (
    Number("ahead", float, "distance along the path to the (first) point ahead (default 10 % of the path length)"),
    Parameter("points", int, "how many points ahead are averaged (1: no averaging)"),
    Number("spacing", float, "distance between averaged points (default: ahead / points)"),
    NEAR,
)


def ahead_and_spacing(context: OrientationContext) -> tuple[float, float]:
    """The distance to the first point ahead and between points, defaults filled in.

    Raises
    ------
    InvalidParameterError
        The points are so far ahead that they are lost in rounding, or (one point on
        a closed path) a whole number of laps ahead: the object itself.
    """
    spec, length = context.spec, context.length
    ahead = spec.ahead if spec.ahead is not None else 0.1 * length
    spacing = spec.spacing if spec.spacing is not None else ahead / spec.points
    if ahead + spacing * (spec.points - 1) > 1e6 * length:
        raise InvalidParameterError(
            f"`ahead` ({ahead:g}) is more than a million times the path length ({length:g}); the look-ahead "
            "point would be lost in rounding.",
            "ahead",
        )
    if context.path.cyclic and spec.points == 1 and abs(math.remainder(ahead, length)) < 1e-9 * length:
        raise InvalidParameterError(
            f"`ahead` ({ahead:g}) is a whole number of laps of the closed path ({length:g}): the look-ahead "
            "point would be the object itself.",
            "ahead",
        )
    return ahead, spacing


def look_ahead_directions(context: OrientationContext) -> Directions:
    """Forward towards the (averaged) point ahead (F, 3), up the up reference."""
    ahead, spacing = ahead_and_spacing(context)
    target = look_ahead_points(context.table, context.s, ahead, context.spec.points, spacing)
    return Directions(view_towards(context, target, "look-ahead point"), context.up, target=target)


register("look-ahead", look_ahead_directions, PARAMETERS, "forward towards the path itself, further on")
