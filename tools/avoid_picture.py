"""Write docs/images/avoid-from-above.svg: a route on the ground seen from above.

A field of pillars (upright boxes turned at random) and boulders (spheres), the shapes
the planner avoids -- each obstacle grown by the clearance, dashed -- and the route
:func:`pathglide.core.avoidance.plan_ground` finds between them.  The route is drawn
from its own Bézier control points (SVG's cubic curves are the same curves), the grown
shapes from the footprints the planner used, so the picture shows exactly what was
planned and proven.  Pure numpy, no plotting library: ``python tools/avoid_picture.py``.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT.parent))

from pathglide.core.avoidance import Box, Footprint, Sphere, plan_ground  # noqa: E402
from pathglide.core.files import write_text_atomic  # noqa: E402

#: Pixels per scene unit, and the margin around the field (scene units).
SCALE = 22.0
BORDER = 1.5
CLEARANCE = 0.4


def field(seed: int = 7) -> tuple[list[Sphere | Box], np.ndarray, np.ndarray]:
    """The obstacles and the two ends of the route, shape (3,) each."""
    rng = np.random.default_rng(seed)
    obstacles: list[Sphere | Box] = []
    while len(obstacles) < 44:
        c = rng.uniform([3.0, -6.0], [29.0, 6.0])
        if any(np.hypot(*(c - o.centre[:2])) < 2.1 for o in obstacles):
            continue
        if len(obstacles) % 3 == 2:
            obstacles.append(Sphere([c[0], c[1], rng.uniform(-0.3, 0.3)], rng.uniform(0.5, 1.0),
                                    name=f"Boulder.{len(obstacles):03d}"))
        else:
            a = rng.uniform(0, math.pi)
            axes = [[math.cos(a), math.sin(a), 0.0], [-math.sin(a), math.cos(a), 0.0], [0.0, 0.0, 1.0]]
            obstacles.append(Box([c[0], c[1], 1.0], axes, [rng.uniform(0.3, 0.9), rng.uniform(0.3, 0.7), 1.5],
                                 name=f"Pillar.{len(obstacles):03d}"))
    return obstacles, np.array([0.0, -1.0, 0.0]), np.array([32.0, 2.0, 0.0])


def _xy(p: np.ndarray, top: float, left: float) -> str:
    """A plane point as SVG pixels (y points down in SVG)."""
    return f"{(p[0] - left) * SCALE:.2f},{(top - p[1]) * SCALE:.2f}"


def _rounded_polygon(f: Footprint, top: float, left: float) -> str:
    """The footprint's boundary: its polygon's edges pushed out by rho, joined by arcs."""
    v, rho = f.vertices, f.rho
    r = f"{rho * SCALE:.2f}"
    if len(v) == 1:
        c = v[0]
        a, b = c + [rho, 0.0], c - [rho, 0.0]
        return f"M{_xy(a, top, left)} A{r},{r} 0 1 0 {_xy(b, top, left)} A{r},{r} 0 1 0 {_xy(a, top, left)} Z"
    parts = []
    k = len(v)
    for i in range(k):
        a, b = v[i], v[(i + 1) % k]
        d = (b - a) / np.linalg.norm(b - a)
        n = np.array([d[1], -d[0]])  # outward for a counter-clockwise polygon
        p0, p1 = a + rho * n, b + rho * n
        parts.append(f"{'M' if i == 0 else 'A' + r + ',' + r + ' 0 0 1'} {_xy(p0, top, left)} L{_xy(p1, top, left)}")
    parts.append(f"A{r},{r} 0 0 1 {_xy(v[0] + rho * _outward(v[0], v[1]), top, left)} Z")
    return " ".join(parts)


def _outward(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    d = (b - a) / np.linalg.norm(b - a)
    return np.array([d[1], -d[0]])


def picture() -> str:
    """The SVG text."""
    obstacles, start, goal = field()
    route = plan_ground(start, goal, obstacles, clearance=CLEARANCE)
    core = [o.footprint(0.0, 0.0) for o in obstacles]
    lo = np.min([start[:2], goal[:2]] + [f.vertices.min(axis=0) - f.rho for f in route.footprints], axis=0) - BORDER
    hi = np.max([start[:2], goal[:2]] + [f.vertices.max(axis=0) + f.rho for f in route.footprints], axis=0) + BORDER
    left, top = float(lo[0]), float(hi[1])
    width, height = (hi - lo) * SCALE
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0f}" height="{height + 50:.0f}" '
           f'viewBox="0 0 {width:.0f} {height + 50:.0f}" font-family="sans-serif" font-size="13">',
           '<rect width="100%" height="100%" fill="#fafafa"/>']
    for f in route.footprints:
        out.append(f'<path d="{_rounded_polygon(f, top, left)}" fill="#f3d9b1" fill-opacity="0.45" '
                   'stroke="#c98a2e" stroke-width="1" stroke-dasharray="4 3"/>')
    for f in core:
        if f is not None:
            out.append(f'<path d="{_rounded_polygon(f, top, left)}" fill="#6b6f76" stroke="#3d4046" '
                       'stroke-width="1"/>')
    c = route.path.control[:, :, :2]
    d = f"M{_xy(c[0, 0], top, left)} " + " ".join(
        f"C{_xy(s[1], top, left)} {_xy(s[2], top, left)} {_xy(s[3], top, left)}" for s in c)
    out.append(f'<path d="{d}" fill="none" stroke="#1f6fd1" stroke-width="2.5"/>')
    for p, label in ((start, "from"), (goal, "to")):
        x, y = (float(t) for t in _xy(p, top, left).split(","))
        out.append(f'<circle cx="{x:.2f}" cy="{y:.2f}" r="5" fill="#1f6fd1"/>')
        out.append(f'<text x="{x + 8:.1f}" y="{y - 8:.1f}" fill="#1f4f91">{label}</text>')
    spheres = sum(isinstance(o, Sphere) for o in obstacles)
    out.append(
        f'<text x="10" y="{height + 20:.0f}" fill="#222">{len(obstacles) - spheres} pillars (boxes) and {spheres} '
        f'boulders (spheres), each grown by the clearance {CLEARANCE:g} (dashed).</text>')
    out.append(
        f'<text x="10" y="{height + 38:.0f}" fill="#222">The shortest route, {route.length:.3f} long '
        f'({route.ratio:.4f} × the straight distance): its clearance is certified along the whole curve.</text>')
    out.append("</svg>")
    return "\n".join(out) + "\n"


if __name__ == "__main__":
    target = ROOT / "docs" / "images" / "avoid-from-above.svg"
    write_text_atomic(target, picture())
    print(f"wrote {target.relative_to(ROOT)}")
