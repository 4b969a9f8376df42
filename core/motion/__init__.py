"""Motion: a path, a timing and an orientation sampled at frames.

- :mod:`.sampling` -- :class:`MotionSpec` in, :class:`Motion` (positions, rotations,
  quaternions, messages) out;
- :mod:`.local` -- world motion to an object's own channels (parent space, deltas);
- :mod:`.bones` -- world motion to a pose bone's own channels (Blender's pose rules).
"""

from .sampling import MAX_FRAME, Motion, MotionSpec, sample

__all__ = ["MAX_FRAME", "Motion", "MotionSpec", "sample"]
