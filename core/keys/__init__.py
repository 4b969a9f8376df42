"""Key values of any animated property, interpolated by the lecture's families.

An F-Curve is a function of time, ``value(frame)``, given at its keys.  This package
makes the in-betweens of the lecture's families for such functions -- Catmull-Rom
(cardinal, with tension), Kochanek-Bartels (tension, continuity, bias, per key),
natural cubic spline, Hermite with given slopes, parabolic blending, B-spline
(approximating) and Lagrange -- and says how to write each back as Blender Bézier keys
that reproduce it: exactly for the cubic families (handles a third of the way along
each interval make each segment the family's cubic in time), within a stated tolerance
for the others (the fewest extra keys).

The contract the Blender side builds on (numpy only; no bpy):

* :mod:`.families` -- ``KEY_FAMILIES``, a :class:`~..registry.Registry` of the families
  by name (``KEY_FAMILIES.parse("kochanek-bartels:tension=0.5")``), each building a
  :class:`~.families.KeyFamily` (frozen: ``name``, ``parameters`` as (name, value)
  pairs; ``KeyFamily()`` is Catmull-Rom).  ``KEY_FAMILY_NAMES``, ``TCB_NAMES``; the
  conventions (uneven spacing of Kochanek-Bartels: the 1984 paper's adjustment) in
  its docstring.
* :mod:`.slopes` -- ``bezier_keys(frames, values, family, ends="natural",
  tolerance=1e-4, key_params=None) -> BezierKeys``: for ``frames`` (n,) strictly
  increasing and ``values`` (n,) or (n, c) (c channels keyed at the same frames), the
  keys to write: ``co`` (k, c, 2), ``handle_left`` / ``handle_right`` (k, c, 2) as
  (frame, value), whether they are exact, the largest error when not, messages; also
  ``inserted`` (k,) (keys added between the given ones, Lagrange) and ``changed``
  (False for fewer than 2 keys: nothing to interpolate, nothing to write).  ``ends``
  is one of ``ENDS`` (natural, clamped, extrapolate, not-a-knot); ``key_params`` takes
  per-key values, ``KEY_PARAMS[family.name]`` lists them (``tension``, ``continuity``,
  ``bias``; Hermite ``slopes`` or ``slopes_in`` / ``slopes_out``; ``start_slope`` /
  ``end_slope`` of clamped ends).  Bad input raises
  :class:`~..errors.InvalidParameterError` naming the argument (and the key).
  ``evaluate(keys, frames, extrapolation="constant") -> (..., c)`` evaluates Bézier
  keys as Blender does (to check what was written).
* :mod:`.poses` -- several channels as one curve in value space (chord-length
  parameter), moved through at a chosen timing between chosen frames:
  ``retime_poses(frames, values, family, timing, start_frame, end_frame,
  sample_frames, ends="natural", key_params=None)`` -> values (m, c) at
  ``sample_frames`` (m,); :class:`~.poses.PoseCurve` is that curve, with its arc
  length.
* rotations are interpolated by :func:`..rotations.quaternion.interpolate_keys`
  (``pathglide.core.quaternion``: slerp, squad, bezier) as they are for orientation keys.
"""

from __future__ import annotations

from .evaluation import evaluate
from .families import KEY_FAMILIES, KEY_FAMILY_NAMES, TCB_NAMES, KeyFamily
from .poses import PoseCurve, retime_poses
from .slopes import ENDS, KEY_PARAMS, BezierKeys, bezier_keys

__all__ = [
    "ENDS", "KEY_FAMILIES", "KEY_FAMILY_NAMES", "KEY_PARAMS", "TCB_NAMES", "BezierKeys", "KeyFamily", "PoseCurve",
    "bezier_keys", "evaluate", "retime_poses",
]
