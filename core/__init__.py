"""Pathglide's core: the mathematics of path animation, in numpy alone.

Nothing here imports Blender (``bpy``, ``mathutils``, ``bmesh``, ``gpu``); a test
imports every module in plain CPython to keep it that way.

Modules, in the order data flows through them:

- :mod:`.path` -- the path interface (``evaluate(u, n)`` on the segment grid),
  polynomial pieces, joined paths; :mod:`.bezier`, :mod:`.nurbs` -- Bézier chains,
  B-splines and NURBS (Blender's knots);
- :mod:`.interpolation` -- curves through points (the lecture's families);
  :mod:`.continuity` -- C0/G1/C1/C2 at joints; :mod:`.conversion` -- any path as cubic
  Bézier; :mod:`.chains` -- mesh edge chains in order;
- :mod:`.arclength` -- arc length by every method of the lecture, ``s(u)`` and ``u(s)``;
- :mod:`.timing` -- distance-time functions ``s(t)``;
- :mod:`.smoothing` -- smoothing measured points (neighbour rules, filters, B-spline
  approximation);
- :mod:`.frames` and :mod:`.rotation` -- axes, rotation matrices, conversions;
  :mod:`.quaternion` -- quaternion algebra and interpolation (w, x, y, z): nlerp, slerp,
  de Casteljau Bézier, squad; :mod:`.orientation` -- frames along the path (tangent,
  fixed up, Frenet, rotation-minimising), cameras (look-at, look-ahead), roll, tilt and
  banking, orientation keys; :mod:`.up` -- the up reference as front ends write it;
- :mod:`.motion` -- :class:`MotionSpec` in, sampled :class:`Motion` out;
  :mod:`.local` -- world motion to an object's own channels;
- :mod:`.options`, :mod:`.shot`, :mod:`.presets` -- what front ends ask for;
- :mod:`.report` -- what a bake reports;
- :mod:`.errors`, :mod:`.messages`, :mod:`.files`, :mod:`.options_text` -- plumbing.
"""

from .arclength import ArcLength
from .bezier import BezierPath
from .errors import InvalidParameterError, PathError, PathglideError, SpecError
from .messages import Message
from .motion import Motion, MotionSpec, sample
from .options import BakeOptions
from .orientation import Orientation, OrientationInputs
from .path import Path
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
    "make_timing",
    "sample",
    "timing_from_text",
]
