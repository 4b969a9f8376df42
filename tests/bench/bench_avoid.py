"""Benchmark: routes on the ground among 10, 100 and 1 000 obstacles.

For random fields of spheres (discs on the ground), upright boxes turned at random, and
both mixed, at a constant density (the field's side grows with the square root of the
count), prints the planning time of ``plan_ground`` (best of a few runs: wall time, and
the process's CPU time, which other jobs on a shared machine disturb less), the route's
length relative to the straight distance, to the independent exact disc reference of the
tests (``tests/support/disc_routes.py``, plain Python: slow, run up to 100 discs) and to
the exhaustive tangent graph (``tests/support/ground_full_graph.py``, the search before the
lazy one: run up to 100 obstacles, and at 1 000 with ``PATHGLIDE_BENCH_FULL=1``, 20-80 s
each), the certified margin and the sampled minimum clearance.  Routes in 3D, beside OMPL, are
in ``bench_avoid_space.py``.

Run with ``.venv/bin/python tests/bench/bench_avoid.py``.  Not a test: nothing is asserted.
"""

from __future__ import annotations

import math
import os
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "support"))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from disc_routes import shortest_route_among_discs  # noqa: E402
from ground_full_graph import shortest_route_full_graph  # noqa: E402
from timer import best_of  # noqa: E402

from pathglide.core.avoidance import Box, NoRouteError, Sphere, plan_ground  # noqa: E402

CLEARANCE = 0.3
REFERENCE_UP_TO = 100
FULL_GRAPH_UP_TO = 1000 if os.environ.get("PATHGLIDE_BENCH_FULL") else 100


def field(n: int, kind: str, seed: int) -> tuple[list, list[float], list[float]]:
    rng = np.random.default_rng(seed)
    side = 8.0 * math.sqrt(n)
    obs: list = []
    for i in range(n):
        c = rng.uniform(0, side, 2)
        if kind == "discs" or (kind == "mixed" and i % 2 == 0):
            obs.append(Sphere([*c, 0.0], rng.uniform(0.5, 2.0)))
        else:
            q = rng.uniform(0, np.pi)
            axes = [[math.cos(q), math.sin(q), 0], [-math.sin(q), math.cos(q), 0], [0, 0, 1]]
            obs.append(Box([*c, 0.0], axes, [*rng.uniform(0.4, 1.6, 2), 1.0]))
    return obs, [-3.0, -3.0, 0.0], [side + 3, side + 3, 0.0]


def best_cpu(fn, repeats: int) -> float:
    """Shortest CPU time of the process over ``repeats`` calls of ``fn`` (seconds)."""
    best = math.inf
    for _ in range(repeats):
        t0 = time.process_time()
        fn()
        best = min(best, time.process_time() - t0)
    return best


def main() -> None:
    repeats = 5
    print(f"Ground routes, clearance {CLEARANCE}; times best of {repeats}")
    print(f"{'obstacles':>9} {'kind':>6} {'wall s':>8} {'cpu s':>7} {'len/straight':>12} {'len/ref - 1':>12} "
          f"{'len/full - 1':>12} {'full s':>7} {'certified':>10} {'sampled min':>11}")
    for n in (10, 100, 1000):
        for kind in ("discs", "boxes", "mixed"):
            obs, s, g = field(n, kind, seed=n)

            def run(s=s, g=g, obs=obs):
                return plan_ground(s, g, obs, clearance=CLEARANCE)

            try:
                t, route = best_of(run, repeats)
            except NoRouteError:
                print(f"{n:>9} {kind:>6}   no route")
                continue
            cpu = best_cpu(run, repeats)
            rel = ""
            if kind == "discs" and n <= REFERENCE_UP_TO:
                ref = shortest_route_among_discs(tuple(s[:2]), tuple(g[:2]),
                                                 [(o.centre[0], o.centre[1], o.radius + CLEARANCE) for o in obs])
                rel = f"{route.length / ref - 1:12.2e}"
            full, full_t = "", ""
            if n <= FULL_GRAPH_UP_TO:
                t0 = time.perf_counter()
                found = shortest_route_full_graph(np.array([s[:2], g[:2]]), route.footprints)
                full_t = f"{time.perf_counter() - t0:7.2f}"
                full = f"{route.length / found[1] - 1:12.2e}" if found else "none"
            print(f"{n:>9} {kind:>6} {t:8.3f} {cpu:7.3f} {route.ratio:12.4f} {rel:>12} {full:>12} {full_t:>7} "
                  f"{route.certificate.margin:10.2e} {route.min_clearance:11.5f}")


if __name__ == "__main__":
    main()
