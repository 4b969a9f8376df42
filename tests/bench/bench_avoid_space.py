"""Benchmark: routes in free 3D among 10, 100 and 1 000 spheres and boxes, beside OMPL.

Each field scatters its obstacles round the segment from the start to the goal (centres
along it, offsets normal with 12 % of its length), so the straight line is blocked and
the route has to weave; spheres of radius 0.5-1.6, boxes turned at random with half
sizes 0.3-1.3; clearance 0.3.  For each: our planning time (wall, best of 3; 1 for
1 000; and the process's CPU time per run, steadier on a shared machine), length, ratio to the straight distance, certified margin and sampled clearance; then
OMPL's RRT* and PRM* given :data:`OMPL_SECONDS` each (``tests/support/ompl_reference.py``,
in this same process) and the ratio of our length to the better of the two (< 1: ours
is shorter).

Run with ``.venv/bin/python tests/bench/bench_avoid_space.py [--ompl-seconds S]``.  Not a
test: nothing is asserted.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "support"))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from ompl_reference import available, best_length  # noqa: E402
from timer import best_of  # noqa: E402

from pathglide.core.avoidance import Box, NoRouteError, Sphere, plan_space  # noqa: E402

CLEARANCE = 0.3
OMPL_SECONDS = 10.0


def field(n: int, kind: str, seed: int) -> tuple[np.ndarray, np.ndarray, list]:
    """Start, goal and ``n`` obstacles scattered round the segment between them; none
    encloses an end (those are left out)."""
    rng = np.random.default_rng(seed)
    length = 6.0 * n ** (1 / 3) + 6.0
    s, g = np.zeros(3), np.array([length, 0.0, 0.0])
    obs: list = []
    while len(obs) < n:
        c = np.array([rng.uniform(0.15, 0.85) * length, 0.0, 0.0]) + rng.normal(size=3) * 0.12 * length
        if kind == "spheres":
            ob: Sphere | Box = Sphere(c, rng.uniform(0.5, 1.6))
        else:
            q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
            ob = Box(c, q, rng.uniform(0.3, 1.3, 3))
        if (ob.distance(np.stack([s, g])) > CLEARANCE + 0.5).all():
            obs.append(ob)
    return s, g, obs


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--ompl-seconds", type=float, default=OMPL_SECONDS)
    args, _ = parser.parse_known_args()
    have = available()
    print(f"3D routes (plan_space), clearance {CLEARANCE}; OMPL RRT*/PRM* {args.ompl_seconds:g} s each"
          + ("" if have else " (ompl not installed: skipped)"))
    print(f"{'obstacles':>9} {'kind':>7} {'time s':>7} {'cpu s':>7} {'length':>9} {'ratio':>7} {'certified':>9} "
          f"{'sampled':>8} {'RRT*':>9} {'PRM*':>9} {'ours/OMPL':>9}")
    for n in (10, 100, 1000):
        for kind in ("spheres", "boxes"):
            s, g, obs = field(n, kind, seed=n + (kind == "boxes"))
            try:
                c0 = time.process_time()
                t, route = best_of(lambda s=s, g=g, obs=obs: plan_space(s, g, obs, clearance=CLEARANCE),
                                   1 if n >= 1000 else 3)
                cpu = (time.process_time() - c0) / (1 if n >= 1000 else 3)
            except NoRouteError:
                print(f"{n:>9} {kind:>7}   no route")
                continue
            line = (f"{n:>9} {kind:>7} {t:7.3f} {cpu:7.3f} {route.length:9.4f} {route.ratio:7.4f} {route.margin:9.2e} "
                    f"{route.min_clearance:8.4f}")
            if have:
                ref = best_length(s, g, obs, CLEARANCE, args.ompl_seconds)
                rel = route.length / ref["best"] if math.isfinite(ref["best"]) else math.nan
                line += f" {ref['RRTstar']:9.4f} {ref['PRMstar']:9.4f} {rel:9.4f}"
            print(line, flush=True)


if __name__ == "__main__":
    main()
    sys.stdout.flush()
    # ompl's bindings print a page of reference-leak warnings at interpreter exit
    os._exit(0)
