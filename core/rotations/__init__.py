"""Rotations: one home for matrices, Euler angles, quaternions and frames from axes.

- :mod:`.matrices` -- rotation matrices, Euler angles (every order), conversions,
  continuity of Euler and quaternion sequences;
- :mod:`.quaternion` -- quaternion algebra and interpolation (w, x, y, z): nlerp,
  slerp, de Casteljau Bézier, squad;
- :mod:`.frames` -- axis names, a right-handed frame from a forward and an up
  direction, filling undefined directions from their neighbours.

Their arguments are checked where they enter by the core's shared checks
(:mod:`..checks`: numbers of the right shape, finite, broadcasting), every error
naming the argument.
"""
