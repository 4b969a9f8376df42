"""The ``tangent`` and ``fixed-up`` orientations: forward along the path, up as given.

Forward is the direction of travel ``T = P'/|P'|``; up is the up reference (world +Z
by default, or an up direction, object or curve) made orthogonal to it.  ``tangent``
is Blender's Follow Path on a curve whose Twist Method is Z-Up, so it adds the
curve's own tilt by default; ``fixed-up`` is the same frame with the tilt left out
unless asked for (``tilt=true``).

The two are one module because they share all their code: they differ only in that
default, which :attr:`.spec.Orientation.uses_tilt` decides.
"""

from __future__ import annotations

from .context import OrientationContext
from .method import Directions, register
from .parameters import COMMON


def along_the_path(context: OrientationContext) -> Directions:
    """Forward along the (filled) tangent (F, 3), up the up reference (3,) or (F, 3)."""
    return Directions(context.tangent, context.up)


register(
    "tangent", along_the_path, COMMON,
    "forward along the path, up towards the up reference, the curve's tilt added (Follow Path, Z-Up)",
)
register(
    "fixed-up", along_the_path, COMMON,
    "forward along the path, up towards the up reference as given (no tilt unless asked for)",
)
