"""Pathglide's core: the mathematics of path animation, in numpy alone.

Nothing here imports Blender (``bpy``, ``mathutils``, ``bmesh``, ``gpu``); a test
imports every module in plain CPython to keep it that way.

Packages, in the order data flows through them (each imports only the ones before
it and the plumbing; ``tests/core/package/test_layers.py`` holds that):

- :mod:`.paths` -- the path interface (``evaluate(u, n)`` on the segment grid), Bézier
  chains, B-splines and NURBS, curves through points (the lecture's families), mesh
  edge chains, continuity at joints, conversion to cubic Bézier, joined paths;
- :mod:`.rotations` -- rotation matrices and Euler angles, quaternions (w, x, y, z) and
  their interpolation (nlerp, slerp, de Casteljau Bézier, squad), frames from axes;
- :mod:`.arclength` -- arc length by every method of the lecture, ``s(u)`` and ``u(s)``;
- :mod:`.timing` -- distance-time functions ``s(t)`` and their picture;
- :mod:`.tracks` -- paths and timing fitted to measured positions;
- :mod:`.smoothing` -- smoothing measured points (neighbour rules, filters, B-spline
  approximation);
- :mod:`.orientation` -- frames along the path (tangent, fixed up, Frenet,
  rotation-minimising), cameras (look-at, look-ahead), roll, tilt and banking,
  orientation keys, the up reference;
- :mod:`.motion` -- :class:`MotionSpec` in, sampled :class:`Motion` out; world motion to
  an object's own channels;
- :mod:`.requests` -- what the front ends ask for (bake options, shot files, presets,
  CSV tables) and what a bake reports.

Plumbing every package may use: :mod:`.errors`, :mod:`.messages`, :mod:`.checks`,
:mod:`.registry`, :mod:`.files`, :mod:`.version`.
"""

from .arclength import ArcLength
from .errors import InvalidParameterError, PathError, PathglideError, SpecError
from .messages import Message
from .motion.sampling import Motion, MotionSpec, sample
from .orientation import Orientation, OrientationInputs
from .paths.bezier import BezierPath
from .paths.path import Path
from .requests.options import BakeOptions
from .rotations import quaternion  # documented as pathglide.core.quaternion
from .timing import DistanceFunction, make_timing, timing_from_text

__all__ = [
    "ArcLength",
    "BakeOptions",
    "BezierPath",
    "DistanceFunction",
    "InvalidParameterError",
    "Message",
    "Motion",
    "MotionSpec",
    "Orientation",
    "OrientationInputs",
    "Path",
    "PathError",
    "PathglideError",
    "SpecError",
    "quaternion",
    "make_timing",
    "sample",
    "timing_from_text",
]
