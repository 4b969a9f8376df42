"""Obstacle avoidance: routes that keep a clearance from obstacles, proven.

- :mod:`.shapes` -- obstacles (:class:`Sphere`, :class:`Box`, :class:`Hull`), their growth by the
  clearance and the mover's radius, and their footprints on the ground plane;
- :mod:`.geometry2d` -- exact vectorised distances (segments, arcs, convex polygons);
- :mod:`.ground` -- the exact shortest line-and-arc route among footprints (a tangent
  visibility graph, built lazily where A* goes);
- :mod:`.spatial` -- a uniform grid of footprints for the segment tests;
- :mod:`.certify` -- the route as G1 cubic Béziers and a proof of its clearance;
- :mod:`.planner` -- :func:`plan_ground`, the entry point on the ground;
- :mod:`.distance3d` -- grown spheres and boxes in 3D (rounded boxes), exact distances;
- :mod:`.space` -- :func:`plan_space`, locally shortest certified routes in free 3D;
- :mod:`.via` -- legs joined at via points by fillets through them, proven clear;
- :mod:`.errors` -- what can go wrong, naming the obstacle or parameter.
"""

from .errors import InsideObstacleError, NoRouteError, ObstacleError
from .planner import GroundRoute, SpaceViaRoute, plan_ground, plan_space_via
from .shapes import Box, Footprint, Hull, Sphere
from .space import SpaceRoute, plan_space

__all__ = ["Box", "Footprint", "GroundRoute", "Hull", "InsideObstacleError", "NoRouteError", "ObstacleError",
           "SpaceRoute", "SpaceViaRoute", "Sphere", "plan_ground", "plan_space", "plan_space_via"]
