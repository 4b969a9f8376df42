"""Benchmark: arc-length parameterisation of the S-curve, u(s) for many s.

For 10^4, 10^5 and 10^6 values of s: the time to build the table plus u(s) for all of
them, and the largest error |length(0, u(s)) - s| against scipy.integrate.quad on an
independent de Casteljau evaluation (checked on 2000 of the queries).  Compared in
the same run: the ``splines`` package's UnitSpeedAdapter, a plain chord table with
``np.interp``, and one row per lecture method.

Run with ``make bench``.  Not a test: nothing is asserted.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "support"))

from timer import best_of  # noqa: E402

from pathglide.core.arclength import METHODS, ArcLength  # noqa: E402
from pathglide.core.paths.bezier import BezierPath  # noqa: E402

import reference as ref  # noqa: E402

SEGMENTS = ref.s_curve_segments()
PATH = BezierPath(SEGMENTS)
L = ref.S_CURVE_LENGTH
CHECK = 2000


#: Arc length at the joints u = 1, 2, where the speed jumps: a table interval across
#: one errs most, so the queries nearest them are always checked.
JOINT_S = [ref.length(SEGMENTS, 0.0, float(j)) for j in (1, 2)]


def max_error(u: np.ndarray, s: np.ndarray) -> float:
    """Largest |length(0, u) - s| by adaptive quadrature, over CHECK queries spread
    over the values of s (the same values whatever the order of the queries) and the
    queries just either side of each joint."""
    order = np.argsort(s, kind="stable")
    spread = order[np.linspace(0, len(s) - 1, min(CHECK, len(s))).astype(int)]
    near = [order[np.clip(np.searchsorted(s[order], js) + k, 0, len(s) - 1)] for js in JOINT_S for k in (-2, -1, 0, 1)]
    pick = np.unique(np.concatenate([spread, near]))
    return max(abs(ref.length(SEGMENTS, 0.0, float(u[i])) - s[i]) for i in pick)


def main() -> int:
    rng = np.random.default_rng(1)
    print("\n## Arc length: table build + u(s), S-curve (length 18.6124822632160)\n")
    print("Errors are |length(0, u(s)) - s| from scipy.integrate.quad on 2000 of the queries and those "
          "nearest the joints; "
          "times are the best of 3.\n")
    print("| method | queries | time (build + queries) | max error | error / length |")
    print("|---|---:|---:|---:|---:|")
    for n in (10**4, 10**5, 10**6):
        s = rng.uniform(0, L, n)
        t, u = best_of(lambda s=s: ArcLength(PATH, tolerance=1e-10).u_of_s(s))
        err = max_error(u, s)
        print(f"| **Pathglide** default (tolerance 1e-10) | {n:,} | {t * 1e3:.1f} ms | {err:.1e} | {err / L:.1e} |")
    # A plain chord table with linear interpolation, as a user would write it.
    s = rng.uniform(0, L, 10**6)

    def chord_table(queries: np.ndarray, uu: np.ndarray) -> np.ndarray:
        pts = PATH.evaluate(uu)
        table = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(pts, axis=0), axis=1))])
        return np.interp(queries * table[-1] / L, table, uu)

    uniform = np.linspace(0, 3, 10**4 + 1)  # u = 2 falls between samples 6666 and 6667
    per_segment = np.concatenate([np.arange(3)[:, None] + np.arange(3334)[None, :] / 3334, [[3.0]]], axis=None)
    sorted_s = np.sort(s)
    for label, queries, uu in (
        ("chord table, 10^4 samples, `np.interp`", s, uniform),
        ("... the same, queries sorted", sorted_s, uniform),
        ("... 10^4 samples with the joints among them", s, per_segment),
    ):
        t, u = best_of(lambda q=queries, uu=uu: chord_table(q, uu))
        err = max_error(u, queries)
        print(f"| {label} | {len(s):,} | {t * 1e3:.1f} ms | {err:.1e} | {err / L:.1e} |")
    t, u = best_of(lambda: ArcLength(PATH, tolerance=1e-10).u_of_s(sorted_s))
    err = max_error(u, sorted_s)
    print(f"| **Pathglide** default, queries sorted | {len(s):,} | {t * 1e3:.1f} ms | {err:.1e} | {err / L:.1e} |")
    try:
        import splines
    except ImportError:
        print("| `splines` UnitSpeedAdapter | - | (package not installed) | - | - |")
    else:
        # The same cubics as Hermite segments (splines' Bernstein has no derivatives).
        tangents = [t for seg in SEGMENTS for t in (3 * (seg[1] - seg[0]), 3 * (seg[3] - seg[2]))]
        curve = splines.CubicHermite([seg[0] for seg in SEGMENTS] + [SEGMENTS[-1][3]], tangents)
        adapter = splines.UnitSpeedAdapter(curve)
        s3 = np.sort(rng.uniform(0, L, 10**3))
        t0 = time.perf_counter()
        pts = np.array([adapter.evaluate(x) for x in s3])
        t = time.perf_counter() - t0
        # The adapter returns points; their arc length is that of the nearest curve point.
        u = np.array([ref.closest(SEGMENTS, p, samples_per_segment=50)[0] for p in pts])
        err = max_error(u, s3)
        print(f"| `splines` {splines.__version__} UnitSpeedAdapter | {len(s3):,} | {t:.1f} s ({t / len(s3) * 1e3:.1f} ms per point) "
              f"| {err:.1e} | {err / L:.1e} |")

    print("\nEvery lecture method at tolerance 1e-8 (and 1e-10), 10^6 queries:\n")
    print("| method | tolerance | table intervals | build | 10^6 queries (with the inverse's set-up) | max error / length |")
    print("|---|---:|---:|---:|---:|---:|")
    s = rng.uniform(0, L, 10**6)
    for tol in (1e-8, 1e-10):
        for method in METHODS:
            if method == "closed-form":
                continue
            t_build, table = best_of(lambda m=method, tol=tol: ArcLength(PATH, tolerance=tol, method=m), 1)
            t_query, u = best_of(lambda tb=table: tb.u_of_s(s), 1)
            err = max_error(u, s)
            name = f"{method} ({table.method})" if method == "auto" else method
            print(f"| {name} | {tol:g} | {len(table.knots) - 1} | {t_build * 1e3:.1f} ms | {t_query * 1e3:.1f} ms "
                  f"| {err / L:.1e} |")
    quad = BezierPath(np.array([[[0, 0, 0], [2, 2, 0], [4, 2, 0], [6, 0, 0]]], float))  # a parabola as a cubic
    t_build, table = best_of(lambda: ArcLength(quad, method="closed-form"))
    print(f"| closed-form (a planar parabola) | exact | 1 | {t_build * 1e3:.2f} ms | - | "
          f"{abs(table.length - ref.length(quad.control)) / table.length:.1e} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
