"""Benchmark: smoothing 10^6 points by each method, beside scipy where it has one.

Pathglide's filters integrate the linearly interpolated data against the filter
(exact weights), scipy.ndimage samples the filter; both are timed on the same
array in the same process.  The B-spline approximation is timed against scipy's
``make_lsq_spline`` with the same knots and parameters.

Run with ``make bench``.  Not a test: nothing is asserted.
"""

from __future__ import annotations

import functools
import sys

import numpy as np
import timer

from pathglide.core.smoothing import smooth_points
from pathglide.core.smoothing.approximation import chord_parameters
from pathglide.core.smoothing.kernels import kernel_weights

best_of = functools.partial(timer.best_of, repeats=3)


def main() -> int:
    n = 10**6
    rng = np.random.default_rng(0)
    t = np.linspace(0, 200 * np.pi, n)
    p = np.stack([t, 20 * np.sin(t / 7), 5 * np.cos(t / 3)], axis=1) + rng.normal(0, 0.3, (n, 3))
    try:
        from scipy import ndimage
        from scipy.interpolate import make_lsq_spline
    except ImportError:
        ndimage = make_lsq_spline = None
    print("\n## Smoothing 10^6 points (x, y, z), one pass, best of 3\n")
    print("| method | Pathglide | scipy | scipy call |")
    print("|---|---:|---:|---|")
    rows = [
        ("average (¼ ½ ¼)", "average", lambda: ndimage.convolve1d(p, [0.25, 0.5, 0.25], axis=0, mode="nearest"), "convolve1d"),
        ("cubic rule", "cubic", lambda: ndimage.convolve1d(p, np.array([-1, 4, 6, 4, -1]) / 12, axis=0, mode="nearest"), "convolve1d"),
        ("box, width 9", "box:width=9", lambda: ndimage.uniform_filter1d(p, 9, axis=0, mode="nearest"), "uniform_filter1d"),
        ("tent, radius 4", "tent:width=4", lambda: ndimage.convolve1d(p, kernel_weights("tent", 4.0), axis=0, mode="nearest"), "convolve1d"),
        ("Gaussian, σ = 8", "gaussian:width=8", lambda: ndimage.gaussian_filter1d(p, 8, axis=0, mode="nearest"), "gaussian_filter1d"),
        ("Gaussian, σ = 80 (FFT)", "gaussian:width=80", lambda: ndimage.gaussian_filter1d(p, 80, axis=0, mode="nearest"), "gaussian_filter1d"),
    ]
    for label, method, ref, call in rows:
        ours, _ = best_of(lambda method=method: smooth_points(p, method))
        theirs = f"{best_of(ref)[0] * 1e3:.1f} ms" if ndimage is not None else "-"
        print(f"| {label} | {ours * 1e3:.1f} ms | {theirs} | `{call}` |")
    ours, r = best_of(lambda: smooth_points(p, "bspline:points=200"))
    if make_lsq_spline is not None:
        x = chord_parameters(p, closed=False)
        theirs, ref = best_of(lambda: make_lsq_spline(x, p, r.curve.knots, k=3))
        diff = float(np.abs(ref(x) - r.points).max())
        print(f"| B-spline, 200 control points | {ours * 1e3:.1f} ms | {theirs * 1e3:.1f} ms | `make_lsq_spline` (fitted points differ by {diff:.1e}) |")
    else:
        print(f"| B-spline, 200 control points | {ours * 1e3:.1f} ms | - | - |")
    print(f"\nGaussian σ = 8 moved the points by at most {smooth_points(p, 'gaussian:width=8').max_moved:.3f} "
          f"(noise σ = 0.3 per axis).")
    return 0


if __name__ == "__main__":
    sys.exit(main())
