"""Orientation along a path (lecture 3.1, 3.2): frames, cameras, roll and banking.

- :mod:`.spec` — :class:`Orientation`, the method and its parameters, from text;
  :data:`ORIENTATIONS`, the registry of methods;
- :mod:`.parameters` — the parameters several methods share (roll, banking, ``near``);
- :mod:`.method` — a method as a unit (its directions, its finishing step), registered
  by name;
- :mod:`.inputs` — what an orientation needs from the scene, and the up reference;
- :mod:`.context` — the samples and requests every method works from;
- :mod:`.tangents` — direction of travel and curvature vectors;
- :mod:`.tangent` — the ``tangent`` and ``fixed-up`` methods;
- :mod:`.frenet` — the Frenet frame, undefined stretches filled, flips found; the
  ``frenet`` method;
- :mod:`.rmf` — rotation-minimising frames by double reflection, closed loops closed;
  the ``rmf`` method;
- :mod:`.targets` — look-ahead points and points on other curves (centres of interest);
- :mod:`.view` — forward towards a centre of interest, with its warnings;
- :mod:`.look_at` — the ``look-at`` method;
- :mod:`.look_ahead` — the ``look-ahead`` method;
- :mod:`.keys` — the ``keys`` method: keyed rotations, relative to or blended with a
  path frame;
- :mod:`.roll` — banking from curvature and speed, roll keys, tilt, added on top;
- :mod:`.up` — the up reference as the front ends write it;
- :mod:`.space` — a moving path: world-space inputs taken into the path's space;
- :mod:`.orient` — all of it composed into one rotation per sample.

Importing this package registers every method, in the order of :data:`METHODS`.
"""

# Each method module registers its methods; the import order is the order of METHODS.
# isort: off
from . import tangent, frenet, rmf, look_at, look_ahead, keys  # noqa: F401
# isort: on
from .inputs import OrientationInputs
from .orient import Oriented, orient
from .spec import BASES, ORIENTATIONS, Orientation

#: Every orientation method's name, in registration order.
METHODS: tuple[str, ...] = tuple(ORIENTATIONS.names())

__all__ = [
    "BASES", "METHODS", "ORIENTATIONS", "Orientation", "OrientationInputs", "Oriented", "orient",
]
