"""Benchmark: fitting timed positions, and evaluating distance-time functions.

Prints the time to fit 10^5 timed positions with 50 control points (Pathglide's
banded normal equations against scipy's ``make_lsq_spline``, same knots, same data,
with the largest difference between their control points), and the time to evaluate
each kind of s(t) at 10^6 times.

Run with ``make bench``.  Not a test: nothing is asserted.
"""

from __future__ import annotations

import functools
import sys

import numpy as np
import timer

from pathglide.core.timing import KeyedTiming, VelocitySketch, make_timing
from pathglide.core.tracks.fitting import fit_positions

best_of = functools.partial(timer.best_of, repeats=5)


def main() -> int:
    rng = np.random.default_rng(0)
    j = 100_000
    t = np.sort(rng.uniform(0, 600, j))
    t[0], t[-1] = 0.0, 600.0
    p = np.stack([300 * np.cos(t / 90), 200 * np.sin(t / 70), 0.1 * t], axis=1) + rng.normal(0, 2.0, (j, 3))
    t_ours, fit = best_of(lambda: fit_positions(t, p, control_points=50, order=4))
    print("\n## Fitting 10^5 timed positions with 50 control points (cubic), best of 5\n")
    print("| method | time | max control-point difference | residual RMS |")
    print("|---|---:|---:|---:|")
    print(f"| **Pathglide** `fit_positions` (banded normal equations, Cholesky) | {t_ours * 1e3:.1f} ms | - | {fit.rms:.3f} |")
    try:
        from scipy.interpolate import make_lsq_spline
    except ImportError:
        print("| scipy `make_lsq_spline` | (scipy not installed) | - | - |")
    else:
        t_scipy, ref = best_of(lambda: make_lsq_spline(t, p, fit.knots, k=3))
        diff = float(np.abs(ref.c - fit.control).max())
        rms = float(np.sqrt(np.mean(np.sum((ref(t) - p) ** 2, axis=1))))
        print(f"| scipy `make_lsq_spline` (banded QR) | {t_scipy * 1e3:.1f} ms | {diff:.1e} | {rms:.3f} |")

    x = rng.uniform(0, 1, 10**6)
    print("\n## Evaluating s(t) at 10^6 times, best of 5\n")
    print("| timing | s(t) | v(t) |")
    print("|---|---:|---:|")
    timings = {
        "constant": make_timing("constant"),
        "sine": make_timing("sine"),
        "sine-cruise:k1=0.2,k2=0.8": make_timing("sine-cruise", k1=0.2, k2=0.8),
        "parabolic": make_timing("parabolic"),
        "quad-in-out (Blender easing)": make_timing("quad-in-out"),
        "bounce-out (Blender easing)": make_timing("bounce-out"),
        "elastic-out (Blender easing)": make_timing("elastic-out"),
        "keys, 20 (cubic Hermite)": KeyedTiming(tuple(zip(np.linspace(0, 1, 20), np.linspace(0, 1, 20) ** 2))),
        "keys, 20 with accelerations (quintic)": KeyedTiming(tuple(
            (float(a), float(a * a), float(2 * a), 2.0) for a in np.linspace(0, 1, 20))),
        "velocity sketch, 20 keys": VelocitySketch(tuple(zip(np.linspace(0, 1, 20), 1 + np.sin(np.linspace(0, 6, 20))))),
    }
    for name, f in timings.items():
        tv, _ = best_of(lambda f=f: f.value(x))
        td, _ = best_of(lambda f=f: f.derivative(x))
        print(f"| {name} | {tv * 1e3:.1f} ms | {td * 1e3:.1f} ms |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
