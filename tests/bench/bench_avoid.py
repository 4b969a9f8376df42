"""Benchmark: routes on the ground among 10, 100 and 1 000 obstacles.

For random fields of spheres (discs on the ground), upright boxes turned at random, and
both mixed, at a constant density (the field's side grows with the square root of the
count), prints the planning time (best of a few runs), the route's length relative to
the straight distance and, for discs, relative to the independent exact reference of
the tests (``tests/support/disc_routes.py``, plain Python: slow, run up to 100 discs),
the certified margin and the sampled minimum clearance.  Routes in 3D, beside OMPL, are
in ``bench_avoid_space.py``.

Run with ``.venv/bin/python tests/bench/bench_avoid.py``.  Not a test: nothing is asserted.
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "support"))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from disc_routes import shortest_route_among_discs  # noqa: E402
from timer import best_of  # noqa: E402

from pathglide.core.avoidance import Box, NoRouteError, Sphere, plan_ground  # noqa: E402

CLEARANCE = 0.3
REFERENCE_UP_TO = 100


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


def main() -> None:
    print(f"Ground routes, clearance {CLEARANCE}; time best of 3 (1 for 1000)")
    print(f"{'obstacles':>9} {'kind':>6} {'time s':>8} {'len/straight':>12} {'len/ref - 1':>12} "
          f"{'ref s':>7} {'certified':>10} {'sampled min':>11}")
    for n in (10, 100, 1000):
        for kind in ("discs", "boxes", "mixed"):
            obs, s, g = field(n, kind, seed=n)
            try:
                t, route = best_of(lambda s=s, g=g, obs=obs: plan_ground(s, g, obs, clearance=CLEARANCE),
                                   1 if n >= 1000 else 3)
            except NoRouteError:
                print(f"{n:>9} {kind:>6}   no route")
                continue
            rel, ref_t = "", ""
            if kind == "discs" and n <= REFERENCE_UP_TO:
                t0 = time.perf_counter()
                ref = shortest_route_among_discs(tuple(s[:2]), tuple(g[:2]),
                                                 [(o.centre[0], o.centre[1], o.radius + CLEARANCE) for o in obs])
                ref_t = f"{time.perf_counter() - t0:7.2f}"
                rel = f"{route.length / ref - 1:12.2e}"
            print(f"{n:>9} {kind:>6} {t:8.3f} {route.ratio:12.4f} {rel:>12} {ref_t:>7} "
                  f"{route.certificate.margin:10.2e} {route.min_clearance:11.5f}")


if __name__ == "__main__":
    main()
