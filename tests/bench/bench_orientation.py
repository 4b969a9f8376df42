"""Benchmark: quaternion interpolation and orientation frames.

- slerp of 10^6 parameters between two keys, and through 50 keys (Pathglide's
  ``interpolate_keys`` vs scipy's ``Slerp``, same keys, same times, same process);
  Bézier (de Casteljau with slerp) and squad through the same keys;
- the rotation of every sample for 10^5 samples along a 3D curve, for each
  orientation method (what ``motion.sample`` spends after positions are known).

Run with ``make bench``.  Not a test: nothing is asserted.
"""

from __future__ import annotations

import functools
import sys

import numpy as np
import timer

from pathglide.core.arclength import ArcLength
from pathglide.core.orientation import Orientation, OrientationInputs, orient
from pathglide.core.paths.families import catmull_rom
from pathglide.core.rotations import quaternion

best_of = functools.partial(timer.best_of, repeats=3)


def _slerp_rows() -> None:
    n = 10**6
    rng = np.random.default_rng(0)
    try:
        from scipy.spatial.transform import Rotation, Slerp
    except ImportError:
        Rotation = Slerp = None
    print("\n## Quaternion interpolation, 10^6 parameters, best of 3\n")
    print("| what | Pathglide | scipy `Slerp` | largest difference |")
    print("|---|---:|---:|---:|")
    for count in (2, 50):
        keys = rng.normal(size=(count, 4))
        keys /= np.linalg.norm(keys, axis=1, keepdims=True)
        times = np.sort(rng.uniform(0, 1, count))
        times[0], times[-1] = 0.0, 1.0
        at = rng.uniform(0, 1, n)
        if count == 2:
            ours, q = best_of(lambda keys=keys, at=at: quaternion.slerp(keys[0], keys[1], at))
        else:
            ours, q = best_of(lambda keys=keys, times=times, at=at: quaternion.interpolate_keys(keys, times, at, "slerp"))
        if Slerp is not None:
            rot = Rotation.from_quat(quaternion.to_xyzw(keys))
            theirs, ref = best_of(lambda times=times, rot=rot, at=at: Slerp(times, rot)(at))
            diff = float(np.degrees(quaternion.angle_between(q, quaternion.from_xyzw(ref.as_quat()))).max())
            print(f"| slerp, {count} keys | {ours * 1e3:.1f} ms | {theirs * 1e3:.1f} ms | {diff:.1e}° |")
        else:
            print(f"| slerp, {count} keys | {ours * 1e3:.1f} ms | - | - |")
    keys = rng.normal(size=(50, 4))
    keys /= np.linalg.norm(keys, axis=1, keepdims=True)
    times = np.linspace(0, 1, 50)
    at = rng.uniform(0, 1, n)
    for method in ("nlerp", "bezier", "squad"):
        ours, _ = best_of(lambda method=method: quaternion.interpolate_keys(keys, times, at, method))
        print(f"| {method}, 50 keys | {ours * 1e3:.1f} ms | - | - |")


def _frame_rows() -> None:
    n = 10**5
    rng = np.random.default_rng(1)
    points = np.cumsum(rng.normal(size=(40, 3)) * [4, 4, 1], axis=0)
    table = ArcLength(catmull_rom(points))
    s = np.linspace(0, table.length, n)
    u = table.u_of_s(s)
    positions = table.path.evaluate(u)
    frames = np.arange(n, dtype=np.float64)
    times = frames / (n - 1)
    keys = tuple((float(f), *map(float, q)) for f, q in zip(
        np.linspace(0, n - 1, 12), rng.normal(size=(12, 4)) / 2.0 + [1, 0, 0, 0]
    ))
    cases = [
        ("tangent", Orientation("tangent"), None),
        ("fixed-up", Orientation("fixed-up"), None),
        ("frenet", Orientation("frenet"), None),
        ("rmf", Orientation("rmf"), None),
        ("rmf, banked", Orientation("rmf", bank=1.0, bank_smooth=5.0), None),
        ("look-at a point", Orientation("look-at"), OrientationInputs(look_at=np.array([0.0, 0.0, 50.0]))),
        ("look-ahead, 8 points averaged", Orientation("look-ahead", points=8), None),
        ("keys (Bézier), 12 keys", Orientation("keys", keys=keys), None),
    ]
    print("\n## Orientation of 10^5 samples along a 40-point 3D curve, best of 3\n")
    print("| method | time | per sample |")
    print("|---|---:|---:|")
    for label, spec, inputs in cases:
        t, _ = best_of(lambda spec=spec, inputs=inputs: orient(
            table, u, s, positions, frames, times, spec, fps=24.0, forward_axis="-Z", up_axis="+Y", inputs=inputs
        ))
        print(f"| {label} | {t * 1e3:.1f} ms | {t / n * 1e9:.0f} ns |")


def main() -> int:
    _slerp_rows()
    _frame_rows()
    return 0


if __name__ == "__main__":
    sys.exit(main())
