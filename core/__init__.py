"""Pathglide's core: the mathematics of path animation, in numpy alone.

Nothing here imports Blender (``bpy``, ``mathutils``, ``bmesh``, ``gpu``); a test
imports every module in plain CPython to keep it that way.

Modules, in the order data flows through them:

- :mod:`.bezier` -- piecewise cubic Bézier paths, ``evaluate(u, n)``;
- :mod:`.arclength` -- the prepared arc-length table, ``s(u)`` and ``u(s)``;
- :mod:`.timing` -- distance-time functions ``s(t)``;
- :mod:`.frames` and :mod:`.rotation` -- orientation frames, quaternions (w, x, y, z);
- :mod:`.motion` -- :class:`MotionSpec` in, sampled :class:`Motion` out;
- :mod:`.options`, :mod:`.shot`, :mod:`.presets` -- what front ends ask for;
- :mod:`.errors`, :mod:`.messages`, :mod:`.files`, :mod:`.options_text` -- plumbing.
"""

from .arclength import ArcLength
from .bezier import BezierPath
from .errors import InvalidParameterError, PathError, PathglideError, SpecError
from .messages import Message
from .motion import Motion, MotionSpec, sample
from .options import BakeOptions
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
    "PathError",
    "PathglideError",
    "SpecError",
    "make_timing",
    "sample",
    "timing_from_text",
]
