"""Benchmark: paths on surfaces against exact polyhedral geodesics, in one process.

For an icosphere of 20 480 and 81 920 triangles and a 200 x 200 terrain (a mountain
between the ends, ripples; 79 202 triangles), prints

- what preparing the mesh costs: ``TriangleMesh.from_arrays``, then the first geodesic
  on the new mesh against the same path asked again (the difference is what the first
  path builds and caches on the mesh: edges, their faces, pieces, normals, the graph);
- for each method, over 10 pairs of random points inside faces: its length relative to
  the exact geodesic (median and worst) and its time per path (median and slowest);
- beside them, potpourri3d's EdgeFlip (FlipOut) and pygeodesic's exact MMP geodesic on
  the same pairs (the points inserted as vertices: the same surface), set-up and per
  path.

``descent`` has no end: it runs from each pair's start, its length is not compared.
``uv`` needs a UV map or a NURBS surface, which these meshes have not.

Run with ``make bench``.  Not a test: nothing is asserted.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "support"))

import meshes  # noqa: E402

from pathglide.core.errors import PathError  # noqa: E402
from pathglide.core.surfaces.mesh import TriangleMesh  # noqa: E402
from pathglide.core.surfaces.route import surface_path  # noqa: E402

PAIRS = 10
METHODS = ("geodesic", "plane", "greedy", "descent")


def clock(fn):  # type: ignore[no-untyped-def]
    t0 = time.perf_counter()
    out = fn()
    return time.perf_counter() - t0, out


def ms(t: float) -> str:
    return f"{t * 1e3:.1f} ms" if t < 1 else f"{t:.2f} s"


def bench_mesh(name: str, v: np.ndarray, f: np.ndarray, prep_rows: list[str], rows: list[str]) -> None:
    # The exact reference: its set-up, then each pair (timed one by one).
    import potpourri3d as pp3d
    import pygeodesic.geodesic as pg

    rng = np.random.default_rng(1)
    face, w, pos = meshes.random_surface_points(rng, v, f, 2 * PAIRS)
    sv, sf, ids = meshes.split_at(v, f, face, pos)
    t_pg_setup, solver = clock(lambda: pg.PyGeodesicAlgorithmExact(sv, sf))
    exact, t_pg = [], []
    for i in range(PAIRS):
        t, (d, _) = clock(lambda i=i: solver.geodesicDistance(int(ids[2 * i]), int(ids[2 * i + 1])))
        exact.append(d)
        t_pg.append(t)
    exact_arr = np.array(exact)
    t_ef_setup, flip = clock(lambda: pp3d.EdgeFlipGeodesicSolver(sv, sf))
    ef_len, t_ef = [], []
    for i in range(PAIRS):
        t, p = clock(lambda i=i: flip.find_geodesic_path(int(ids[2 * i]), int(ids[2 * i + 1])))
        ef_len.append(meshes.polyline_length(p))
        t_ef.append(t)

    # Pathglide: preparation, then every method.
    t_prep, mesh = clock(lambda: TriangleMesh.from_arrays(v, f, name))
    t_first, _ = clock(lambda: surface_path(mesh, pos[0], pos[1]))
    t_again, _ = clock(lambda: surface_path(mesh, pos[0], pos[1]))
    prep_rows.append(f"| {name} | {len(f):,} | {ms(t_prep)} | {ms(t_first)} | {ms(t_again)} | "
                     f"{ms(max(t_first - t_again, 0.0))} |")

    def row(method: str, lengths: list[float], times: list[float], failed: int, note: str = "") -> None:
        ok = [i for i, x in enumerate(lengths) if x == x]
        if method == "descent" or not ok:
            rel = worst = "-"
        else:
            r = np.array([lengths[i] for i in ok]) / exact_arr[ok] - 1.0
            rel, worst = f"{np.median(r):+.2e}", f"{r.max():+.2e}"
        t = np.array(times) if times else np.array([np.nan])
        rows.append(f"| {name} | {method} | {rel} | {worst} | {ms(float(np.median(t)))} | {ms(float(t.max()))} | "
                    f"{failed}/{PAIRS}{note} |")

    for method in METHODS:
        lengths, times, failed = [], [], 0
        for i in range(PAIRS):
            a, b = pos[2 * i], pos[2 * i + 1]
            try:
                if method == "descent":
                    t, path = clock(lambda a=a: surface_path(mesh, a, method="descent"))
                else:
                    t, path = clock(lambda a=a, b=b, method=method: surface_path(mesh, a, b, method))
            except PathError:
                failed += 1
                lengths.append(float("nan"))
                continue
            except Exception as e:  # a crash is a finding: count it, say what
                failed += 1
                lengths.append(float("nan"))
                print(f"  {name} {method} pair {i}: {type(e).__name__}: {e}", file=sys.stderr)
                continue
            lengths.append(path.walk.length)
            times.append(t)
        row(method, lengths, times, failed)
    row("EdgeFlip (potpourri3d)", ef_len, t_ef, 0, f"; set-up {ms(t_ef_setup)}")
    row("exact MMP (pygeodesic)", exact, t_pg, 0, f"; set-up {ms(t_pg_setup)}")


def main() -> int:
    cases = [
        ("icosphere 20 480", *meshes.icosphere(5)),
        ("icosphere 81 920", *meshes.icosphere(6)),
        ("terrain 200 x 200", *meshes.terrain(200)),
    ]
    prep_rows: list[str] = []
    rows: list[str] = []
    for name, v, f in cases:
        bench_mesh(name, v, f, prep_rows, rows)
    print("\n## Surface paths: preparing the mesh\n")
    print("| mesh | triangles | `from_arrays` | first geodesic | same path again | built by the first path |")
    print("|---|---:|---:|---:|---:|---:|")
    print("\n".join(prep_rows))
    print(f"\n## Surface paths: length relative to exact and time per path ({PAIRS} random pairs)\n")
    print("| mesh | method | median length/exact - 1 | worst | median time | slowest | refused |")
    print("|---|---|---:|---:|---:|---:|---:|")
    print("\n".join(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
