"""Measured tracks: positions recorded over time (GPS, mocap, a keyed empty).

- :mod:`.fitting` -- a least-squares B-spline path and its timing fitted to timed
  positions (lecture 2.2).
"""
