"""Orientation along a path (lecture 3.1, 3.2): frames, cameras, roll and banking.

- :mod:`.spec` — :class:`Orientation`, the method and its parameters, from text;
- :mod:`.tangents` — direction of travel and curvature vectors;
- :mod:`.frenet` — the Frenet frame, undefined stretches filled, flips found;
- :mod:`.rmf` — rotation-minimising frames by double reflection, closed loops closed;
- :mod:`.targets` — look-ahead points and points on other curves (centres of interest);
- :mod:`.roll` — banking from curvature and speed, roll keys, tilt;
- :mod:`.orient` — all of it composed into one rotation per sample.
"""

from .orient import OrientationInputs, Oriented, orient
from .spec import BASES, METHODS, PLACEHOLDER_KEYS, Orientation

__all__ = ["BASES", "METHODS", "PLACEHOLDER_KEYS", "Orientation", "OrientationInputs", "Oriented", "orient"]
