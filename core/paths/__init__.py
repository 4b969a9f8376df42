"""Paths: the curves objects travel along, all behind one interface.

- :mod:`.path` -- the :class:`Path` interface (``evaluate(u, n)`` on the segment grid),
  polynomial pieces, joined paths;
- :mod:`.bezier`, :mod:`.nurbs` -- Bézier chains, B-splines and NURBS (Blender's knots);
- :mod:`.families` -- curves through points, the lecture's interpolation families;
- :mod:`.chains` -- mesh edge chains in order;
- :mod:`.continuity` -- C0/G1/C1/C2 at the joints;
- :mod:`.conversion` -- any path as an exact (or fitted) cubic Bézier chain.
"""
