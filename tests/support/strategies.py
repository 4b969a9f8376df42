"""Hypothesis strategies and helpers shared by the property tests of the core
(``tests/core/*/test_*_properties.py``): invariants that hold for any valid input.

Every property is checked against something independent of the code under test:
de Casteljau's algorithm and ``scipy.integrate.quad`` of the speed (``tests/support/
reference.py``), ``scipy.spatial.transform.Rotation``, ``scipy.interpolate``, a
non-negative least-squares test of convex-hull membership, closed-form bounds (the
chord, the control polygon, the sagitta of a polyline), or the geometry of the input
itself (points on a line, a similarity transform, a reversed curve).

Paths are built from random control points.  Points come from a random walk whose
steps have a length in [0.3, 3] (so neighbouring points never coincide and nothing
has to be filtered); the degenerate cases that remain (a closed path whose closing
chord vanishes, a velocity sketch that covers no distance, a singular affine map) are
removed with ``assume``.

Strategies and helpers used by one subject only live in that subject's property file.
"""

from __future__ import annotations

import math

import numpy as np
from hypothesis import Phase, assume, settings
from hypothesis import strategies as st

from pathglide.core.paths.bezier import BezierPath
from pathglide.core.paths.families import catmull_rom, through_points
from pathglide.core.paths.nurbs import BSplinePath
from pathglide.core.paths.path import CompositePath
from pathglide.core.timing import timing_from_text, timing_names


def examples(n: int) -> int:
    """``n`` examples under the ``ci`` profile (60 by default), proportionally more under ``long``."""
    return max(1, n * settings.default.max_examples // 60)


seeds = st.integers(0, 2**32 - 1)
#: For the xfail properties, whose every example fails: skip the (slow, pointless) shrinking.
NO_SHRINK = (Phase.explicit, Phase.generate)
AXES = {"+X": (0, 1.0), "+Y": (1, 1.0), "+Z": (2, 1.0), "-X": (0, -1.0), "-Y": (1, -1.0), "-Z": (2, -1.0)}
AXIS_PAIRS = [(f, u) for f in AXES for u in AXES if f[1] != u[1]]


@st.composite
def walks(draw, min_points=2, max_points=7):
    """Points of a random walk, shape (n, 3): steps of length 0.3 .. 3 in any direction."""
    n = draw(st.integers(min_points, max_points))
    start = np.array(draw(st.tuples(*[st.floats(-10, 10)] * 3)))
    steps = []
    for _ in range(n - 1):
        length = draw(st.floats(0.3, 3.0))
        theta = draw(st.floats(0.0, math.pi))
        phi = draw(st.floats(0.0, 2 * math.pi))
        steps.append(length * np.array([math.sin(theta) * math.cos(phi), math.sin(theta) * math.sin(phi), math.cos(theta)]))
    return np.vstack([start, start + np.cumsum(steps, axis=0)]) if steps else start[None, :]


#: Every way the core makes a cubic Bézier chain from points.
BEZIER_FAMILIES = (
    "polyline", "spline", "catmull-rom:uniform", "catmull-rom:centripetal", "catmull-rom:chordal",
    "catmull-rom:centripetal:repeat", "kochanek-bartels", "natural-cubic", "parabolic", "hermite",
)


@st.composite
def bezier_paths(draw, family=None, cyclic=None, min_points=2, max_points=6):
    """(BezierPath, family) from random points by ``family`` (default: any of :data:`BEZIER_FAMILIES`)."""
    family = family or draw(st.sampled_from(BEZIER_FAMILIES))
    closed = draw(st.booleans()) if cyclic is None else cyclic
    p = draw(walks(max(min_points, 3 if closed else 2), max_points))
    if closed:
        assume(np.linalg.norm(p[-1] - p[0]) > 0.3)
    rng = np.random.default_rng(draw(seeds))
    if family == "polyline":
        path = BezierPath.from_polyline(p, cyclic=closed)
    elif family == "spline":
        out = p + rng.normal(size=p.shape)
        back = p + rng.normal(size=p.shape)
        path = BezierPath.from_spline(p, back, out, cyclic=closed)
    elif family.startswith("catmull-rom"):
        parts = family.split(":")
        ends = parts[2] if len(parts) > 2 else "extrapolate"
        path = catmull_rom(p, parts[1], cyclic=closed, ends=ends)
    elif family == "kochanek-bartels":
        tcb = {k: float(draw(st.floats(-0.9, 0.9))) for k in ("tension", "continuity", "bias")}
        path, _ = through_points(p, "kochanek-bartels", cyclic=closed, **tcb)
    elif family == "hermite":
        path, _ = through_points(p, "hermite", cyclic=closed, tangents=rng.normal(size=p.shape) * 2)
    else:
        path, _ = through_points(p, family, cyclic=closed)
    assert isinstance(path, BezierPath)
    return path, family


#: "lagrange": up to 4 points (polynomial pieces); "lagrange-barycentric": 5 to 8 (the barycentric form).
PATH_KINDS = ("bezier", "bspline", "nurbs", "lagrange", "lagrange-barycentric", "composite")


@st.composite
def any_paths(draw, kind=None):
    """(path, name): a Bézier chain, a B-spline, a NURBS, a Lagrange polynomial or a joined path."""
    kind = kind or draw(st.sampled_from(PATH_KINDS))
    if kind == "bezier":
        return draw(bezier_paths())
    rng = np.random.default_rng(draw(seeds))
    if kind == "bspline":
        degree = draw(st.integers(1, 4))
        p = draw(walks(degree + 1, degree + 5))
        path, _ = through_points(p, "bspline", degree=degree, knots=draw(st.sampled_from(["clamped", "uniform"])))
        return path, f"bspline:{degree}"
    if kind == "nurbs":
        degree = draw(st.integers(1, 4))
        p = draw(walks(degree + 1, degree + 5))
        return BSplinePath(p, clamped_knots(rng, len(p), degree), degree, rng.uniform(0.2, 5.0, len(p))), "nurbs"
    if kind.startswith("lagrange"):
        p = draw(walks(2, 4) if kind == "lagrange" else walks(5, 8))
        path, _ = through_points(p, "lagrange", parameterisation=draw(st.sampled_from(["uniform", "chordal"])))
        return path, kind
    a, _ = draw(bezier_paths(cyclic=False))
    w = draw(walks(3, 5))
    p = w - w[0] + a.evaluate(float(a.n_segments))  # starts where the first part ends
    b, _ = through_points(p, "bspline", degree=2)
    return CompositePath([a, b]), "composite"


def clamped_knots(rng, n, degree, repeated=False):
    inner = np.sort(rng.uniform(0.0, 1.0, n - degree - 1))
    if repeated and inner.size:
        inner = np.round(inner * 3) / 3  # inner knots of higher multiplicity
    return np.concatenate([np.zeros(degree + 1), inner, np.ones(degree + 1)])



def unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)



NON_REVERSING = [n for n in timing_names() if not timing_from_text(n).may_reverse]
