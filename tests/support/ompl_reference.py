"""Test-only reference for routes in 3D: the best of OMPL's RRT* and PRM* (PyPI ``ompl``
2.0.1, installed by the Makefile with ``--no-deps``; see NO_DEPS_REFS).

Independent of the code under test: its own point distances to spheres and boxes (a few
lines, below), OMPL's own planners, sampler, nearest neighbours and path simplifier.

- The state space is the box around the start, the goal and the grown obstacles,
  widened by a quarter of its diagonal, so the planners can go round the outside.
- A state is valid when it keeps the growth (clearance + radius) from every obstacle:
  all obstacles at once in numpy.
- A motion is valid when every point along it at :data:`RESOLUTION` of the smallest
  grown obstacle's size is valid, checked in one vectorised call per motion (a
  ``MotionValidator`` subclass instead of OMPL's state-by-state Python callbacks).
- Each planner runs for ``seconds`` minimising path length, then OMPL simplifies its
  path (shortcuts and smoothing, re-checked) and its length is taken.

Sampled motion checks can graze an obstacle by up to the sagitta between samples, which
can only make OMPL's routes *shorter* than the truth: the comparison errs against us.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

#: Motion-check step as a fraction of the smallest grown obstacle's radius (or size).
RESOLUTION = 0.02


def available() -> bool:
    try:
        import ompl.base  # noqa: F401
        import ompl.geometric  # noqa: F401
    except ImportError:
        return False
    return True


@dataclass(frozen=True)
class Obstacles:
    """Grown obstacles as arrays: spheres (centre, radius) and boxes (centre, axes rows,
    half sizes, rounding)."""

    sc: np.ndarray
    sr: np.ndarray
    bc: np.ndarray
    ba: np.ndarray
    bh: np.ndarray
    growth: float

    @classmethod
    def grown(cls, obstacles: Sequence[object], growth: float) -> Obstacles:
        sc, sr, bc, ba, bh = [], [], [], [], []
        for ob in obstacles:
            if hasattr(ob, "radius"):
                sc.append(np.asarray(ob.centre, float))
                sr.append(float(ob.radius) + growth)
            else:
                bc.append(np.asarray(ob.centre, float))
                ba.append(np.asarray(ob.axes, float))
                bh.append(np.asarray(ob.half_sizes, float))
        return cls(np.array(sc).reshape(-1, 3), np.array(sr), np.array(bc).reshape(-1, 3),
                   np.array(ba).reshape(-1, 3, 3), np.array(bh).reshape(-1, 3), growth)

    def clearance(self, p: np.ndarray) -> np.ndarray:
        """Smallest distance of points (n, 3) to the grown obstacles' surfaces, negative
        inside (for boxes: inside the box itself counts as -growth)."""
        out = np.full(len(p), np.inf)
        if len(self.sr):
            out = np.minimum(out, (np.linalg.norm(p[:, None] - self.sc[None], axis=2) - self.sr[None]).min(axis=1))
        if len(self.bh):
            local = np.einsum("bij,nbj->nbi", self.ba, p[:, None] - self.bc[None])
            outside = np.linalg.norm(np.maximum(np.abs(local) - self.bh[None], 0.0), axis=2)
            out = np.minimum(out, (outside - self.growth).min(axis=1))
        return out

    def smallest(self) -> float:
        sizes = list(self.sr) + [float(np.linalg.norm(h)) + self.growth for h in self.bh]
        return min(sizes) if sizes else 1.0

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        lo = [self.sc - self.sr[:, None]] if len(self.sr) else []
        hi = [self.sc + self.sr[:, None]] if len(self.sr) else []
        if len(self.bh):
            ext = np.einsum("bij,bi->bj", np.abs(self.ba), self.bh) + self.growth
            lo.append(self.bc - ext)
            hi.append(self.bc + ext)
        return (np.concatenate(lo).min(axis=0) if lo else np.zeros(3),
                np.concatenate(hi).max(axis=0) if hi else np.zeros(3))


def best_length(start: Sequence[float], goal: Sequence[float], obstacles: Sequence[object], growth: float,
                seconds: float, planners: Sequence[str] = ("RRTstar", "PRMstar")) -> dict[str, float]:
    """Length of each planner's simplified route (``inf`` when it found none), and
    ``"best"``, the smallest."""
    from ompl import base as ob
    from ompl import geometric as og
    from ompl import util as ou

    ou.setLogLevel(ou.LOG_ERROR)
    obs = Obstacles.grown(obstacles, growth)
    s, g = np.asarray(start, float), np.asarray(goal, float)
    lo, hi = obs.bounds()
    lo, hi = np.minimum(lo, np.minimum(s, g)), np.maximum(hi, np.maximum(s, g))
    widen = 0.25 * float(np.linalg.norm(hi - lo))
    lo, hi = lo - widen, hi + widen
    step = RESOLUTION * obs.smallest()

    def valid(state: object) -> bool:
        p = np.array([[state[0], state[1], state[2]]])  # type: ignore[index]
        return bool(obs.clearance(p)[0] >= 0)

    class Motion(ob.MotionValidator):  # type: ignore[misc]
        def checkMotion(self, s1: object, s2: object, *rest: object) -> bool:  # noqa: N802 (OMPL's name)
            a = np.array([s1[0], s1[1], s1[2]])  # type: ignore[index]
            b = np.array([s2[0], s2[1], s2[2]])  # type: ignore[index]
            n = max(2, math.ceil(float(np.linalg.norm(b - a)) / step) + 1)
            t = np.linspace(0.0, 1.0, n)[:, None]
            return bool((obs.clearance(a + t * (b - a)) >= 0).all())

    out: dict[str, float] = {}
    for name in planners:
        space = ob.RealVectorStateSpace(3)
        bounds = ob.RealVectorBounds(3)
        for k in range(3):
            bounds.setLow(k, float(lo[k]))
            bounds.setHigh(k, float(hi[k]))
        space.setBounds(bounds)
        ss = og.SimpleSetup(space)
        ss.setStateValidityChecker(valid)
        si = ss.getSpaceInformation()
        motion = Motion(si)
        si.setMotionValidator(motion)
        a, b = space.allocState(), space.allocState()
        for k in range(3):
            a[k], b[k] = float(s[k]), float(g[k])
        ss.setStartAndGoalStates(a, b)
        ss.setOptimizationObjective(ob.PathLengthOptimizationObjective(si))
        ss.setPlanner(getattr(og, name)(si))
        solved = ss.solve(float(seconds))
        if not solved or not ss.haveExactSolutionPath():
            out[name] = math.inf
            continue
        ss.simplifySolution(1.0)
        path = ss.getSolutionPath()
        pts = np.array([[path.getState(i)[k] for k in range(3)] for i in range(path.getStateCount())])
        # the simplified path is re-checked here, independently of OMPL's own checks
        seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
        dense = np.concatenate([p0 + np.linspace(0, 1, max(2, math.ceil(d / step) + 1))[:, None] * (p1 - p0)
                                for p0, p1, d in zip(pts[:-1], pts[1:], seg)])
        out[name] = float(seg.sum()) if (obs.clearance(dense) >= -1e-9).all() else math.inf
    out["best"] = min(out.values(), default=math.inf)
    return out
