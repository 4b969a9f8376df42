"""Errors of obstacle avoidance: each names the obstacle or the parameter at fault."""

from __future__ import annotations

from ..errors import PathglideError


class ObstacleError(PathglideError, ValueError):
    """An obstacle cannot be used (no geometry, non-finite, a non-positive size)."""


class InsideObstacleError(PathglideError, ValueError):
    """The start, the goal or a via point lies inside a grown obstacle.

    ``obstacle`` is the obstacle's index in the list, ``depth`` how far inside (scene
    units): moving the point that far away, or lowering the clearance by that much, helps.
    """

    def __init__(self, message: str, parameter: str, obstacle: int, depth: float) -> None:
        super().__init__(message, parameter)
        self.obstacle = obstacle
        self.depth = depth


class NoRouteError(PathglideError, ValueError):
    """No route exists: the goal (or the start) is enclosed by grown obstacles."""
