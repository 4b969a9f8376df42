"""The argument contract of ``pathglide.core.arclength`` and of the paths it measures (issue #19).

Paths (:class:`BezierPath` built three ways, and a Catmull-Rom curve through points)
are drawn at scales 1e-6 .. 1e6 and offsets up to 1e7; tolerances from 1e-3 to 1e-20;
every method and inverse by name, and wrong names, wrong types, wrong options.

* Valid: the length is finite and agrees with ``scipy.integrate.quad`` of the speed
  (formed from the control points' differences, which are exact far from the origin),
  within the reported ``error_estimate``; ``u(s)`` inverts ``s(u)``; every example
  within the deadline (bounded time and memory for any tolerance).
* Invalid: a ``PathglideError`` naming the argument.  A tolerance below
  ``MIN_TOLERANCE`` is refused by name.
"""

from __future__ import annotations

import math

import numpy as np
from contract import (
    BAD_SCALARS,
    accepted,
    as_float,
    contract_settings,
    dress,
    judged,
    outcome,
    placements,
    refused,
    seeds,
    spoil,
    walk,
)
from hypothesis import given
from hypothesis import strategies as st
from scipy.integrate import quad

from pathglide.core import ArcLength, BezierPath
from pathglide.core.arclength import INVERSE_METHODS, METHODS, MIN_TOLERANCE, Tabulated
from pathglide.core.paths.families import catmull_rom
from pathglide.core.paths.path import Path

EPS = np.finfo(float).eps
#: ``ArcLength`` options per method, with a valid and some invalid values each.
OPTIONS = {
    "order": (5, [0, -1, 2.5, "5", True, None, 10**6]),
    "intervals": (4, [0, -3, 1.5, "4", None, 2**40]),
    "max_level": (8, [-1, 0.5, "8", None]),
    "samples": (64, [0, -5, 2.5, "64", None, 2**40]),
    "max_samples": (4096, [0, -1, 1.5, "x", None]),
    "min_depth": (2, [-1, 1.5, "2", None]),
    "max_depth": (12, [-1, 1.5, "12", None, 10**6]),
}
METHOD_OPTIONS = {
    "auto": ("order", "intervals", "max_level"),
    "table-linear": ("samples", "max_samples"),
    "table-cubic": ("samples", "max_samples"),
    "adaptive-subdivision": ("min_depth", "max_depth"),
    "gauss-legendre": ("order", "intervals"),
    "gauss-legendre-adaptive": ("order", "intervals", "max_level"),
    "closed-form": (),
}


@st.composite
def paths(draw, max_points=5):
    """``(path, control (m, 4, 3) float64, scale, offset)``: a random chain placed far or near."""
    rng = np.random.default_rng(draw(seeds))
    scale, offset = draw(placements())
    n = draw(st.integers(2, max_points))
    p = walk(rng, n) * scale + offset
    kind = draw(st.sampled_from(["bezier", "spline", "polyline", "catmull-rom"]))
    cyclic = draw(st.booleans()) and n >= 3 and kind != "bezier"
    if kind == "catmull-rom":
        path = catmull_rom(p, cyclic=cyclic)
    elif kind == "polyline":
        path = BezierPath.from_polyline(dress(draw, p), cyclic=cyclic)
    elif kind == "spline":
        hl = p + rng.normal(size=p.shape) * scale
        hr = p + rng.normal(size=p.shape) * scale
        path = BezierPath.from_spline(dress(draw, p), dress(draw, hl), dress(draw, hr), cyclic=cyclic)
    else:
        c = np.stack([p[:-1], p[:-1] + rng.normal(size=p[:-1].shape) * scale,
                      p[1:] + rng.normal(size=p[1:].shape) * scale, p[1:]], axis=1)
        path = BezierPath(dress(draw, c))
    return path, np.asarray(path.control), scale, offset


def reference_length(control):
    """The length of a cubic chain by scipy's adaptive quadrature of the speed, from the
    differences of the control points (exact for points close together however far out)."""
    total = 0.0
    for c in control:
        d = np.diff(c, axis=0)  # (3, 3): P'(t) = 3 [(1-t)^2 d0 + 2t(1-t) d1 + t^2 d2]
        size = np.abs(d).max()
        if size == 0:
            continue
        dd = d / size

        def speed(t, dd=dd):
            v = 3 * ((1 - t) ** 2 * dd[0] + 2 * t * (1 - t) * dd[1] + t * t * dd[2])
            return math.sqrt(v @ v)

        value, _ = quad(speed, 0.0, 1.0, epsabs=0.0, epsrel=2e-14, limit=400)
        total += value * size
    return total


def tolerances():
    return st.one_of(st.floats(3.0, 20.0).map(lambda e: 10.0 ** -e), st.sampled_from([1e-3, 1e-10, 1e-15, 1e-16, 1e-20]))


@contract_settings(400)
@given(data=st.data(), method=st.sampled_from(METHODS), inverse=st.sampled_from(INVERSE_METHODS),
       spoiled=st.sampled_from([None, None, None, "tolerance", "method", "inverse", "option", "path"]))
def test_arclength_contract(data, method, inverse, spoiled):
    draw = data.draw
    path, control, scale, offset = draw(paths())
    tolerance = draw(tolerances())
    options = {}
    if METHOD_OPTIONS[method] and draw(st.booleans()):
        name = draw(st.sampled_from(METHOD_OPTIONS[method]))
        options[name] = OPTIONS[name][0]
    if spoiled == "tolerance":
        bad = draw(st.sampled_from(BAD_SCALARS + (0.0, -1e-6, 1e-16, 1e-300, 5e-324)))
        refused(outcome(ArcLength, path, bad, method=method, inverse=inverse)[1], "tolerance")
        return
    if spoiled == "method":
        bad = draw(st.sampled_from(["", "Auto", "gauss", None, 3, ["auto"]]))
        refused(outcome(ArcLength, path, max(tolerance, 1e-10), method=bad)[1], "method")
        return
    if spoiled == "inverse":
        bad = draw(st.sampled_from(["", "Newton", None, 1.0, ("hybrid",)]))
        refused(outcome(ArcLength, path, max(tolerance, 1e-10), inverse=bad)[1], "inverse")
        return
    if spoiled == "option":
        names = METHOD_OPTIONS[method]
        if names:
            name = draw(st.sampled_from(names))
            bad = draw(st.sampled_from(OPTIONS[name][1]))
            refused(outcome(ArcLength, path, 1e-6, method=method, **{name: bad})[1], name)
        refused(outcome(ArcLength, path, 1e-6, method=method, resolution=3)[1], {"resolution", "options", "method"})
        return
    if spoiled == "path":
        bad = draw(st.sampled_from([None, control, "path", 3.0]))
        refused(outcome(ArcLength, bad, 1e-6)[1], {"path"})
        return
    table, error = outcome(ArcLength, path, tolerance, method=method, inverse=inverse, **options)
    if tolerance < MIN_TOLERANCE:
        refused(error, "tolerance")
        return
    if method == "closed-form" and error is not None:
        refused(error, "method")  # a cubic piece has no closed form: said by name
        return
    accepted(table, error)
    want = reference_length(control)
    rounding = 64 * EPS * (np.abs(offset).max() + 10 * scale) * path.n_segments
    err = abs(table.length - want)
    assert err <= 2 * table.error_estimate + 1e-12 * want + rounding, (
        f"length {table.length!r} vs {want!r}: off by {err:.3g}, estimate {table.error_estimate:.3g}")
    if table.converged and method not in ("gauss-legendre", "closed-form"):  # the fixed rule does not aim at it
        assert table.error_estimate <= tolerance * table.length * 1.0001 + rounding
    lengths = table.segment_lengths()
    assert lengths.shape == (path.n_segments,) and np.all(lengths >= 0)
    np.testing.assert_allclose(lengths.sum(), table.length, rtol=1e-12, atol=rounding)
    # u(s) and s(u): any shape, clamped, inverse of each other to the tolerance
    rng = np.random.default_rng(draw(seeds))
    shape = tuple(draw(st.lists(st.integers(0, 4), max_size=2)))
    s = rng.uniform(-0.2, 1.2, size=shape) * table.length
    if s.size and draw(st.booleans()):
        s.flat[0] = draw(st.sampled_from([np.inf, -np.inf, 0.0, table.length]))
    given_s = dress(draw, s, allow_int=False)
    s = as_float(given_s).reshape(shape)
    u = accepted(*outcome(table.u_of_s, given_s))
    assert u.shape == shape and np.all((u >= 0) & (u <= path.n_segments))
    back = accepted(*outcome(table.s_of_u, u))
    clamped = np.clip(s, 0.0, table.length)
    slack = max(tolerance, 1e-10) * table.length * 4 + 8 * EPS * table.length + rounding
    np.testing.assert_allclose(back, clamped, rtol=0, atol=slack)


@contract_settings(150)
@given(data=st.data(), which=st.sampled_from(["u_of_s", "s_of_u", "evaluate", "speed", "locate"]))
def test_query_arguments_are_checked(data, which):
    draw = data.draw
    path, _, _, _ = draw(paths(max_points=3))
    table = ArcLength(path)
    value, how = spoil(draw, np.array([0.1, 0.5]) * (path.n_segments if which != "u_of_s" else table.length),
                       ("nan", "string", "bool", "complex", "none", "ragged", "object-text"))
    fn = {"u_of_s": table.u_of_s, "s_of_u": table.s_of_u, "evaluate": path.evaluate, "speed": path.speed,
          "locate": path.locate}[which]
    name = "s" if which == "u_of_s" else "u"
    refused(outcome(fn, value)[1], name)


# ------------------------------------------------------------------ the paths themselves
def casteljau(control, u, n):
    """Position (n = 0) or first derivative (n = 1) of a cubic chain at global ``u``, from
    control-point differences relative to the first point of each segment (in float64,
    for points close together exact far out)."""
    m = len(control)
    uu = np.clip(u, 0.0, m)
    i = np.minimum(uu.astype(int), m - 1)
    t = (uu - i)[..., None]
    c = control[i]
    d = np.diff(c, axis=-2)
    if n == 1:
        return 3 * ((1 - t) ** 2 * d[..., 0, :] + 2 * t * (1 - t) * d[..., 1, :] + t * t * d[..., 2, :])
    rel = c - c[..., :1, :]
    pos = 3 * (1 - t) ** 2 * t * rel[..., 1, :] + 3 * (1 - t) * t * t * rel[..., 2, :] + t ** 3 * rel[..., 3, :]
    return c[..., 0, :] + pos


@contract_settings(300)
@given(data=st.data(), order=st.sampled_from([0, 0, 1, 2, 3, 4, 33, 2.0, -1, 2.5, "1", True, None, 10**9]),
       spoiled=st.sampled_from([None, None, "u", "control", "points", "handles", "cyclic", "matrix", "segment"]))
def test_path_contract(data, order, spoiled):
    draw = data.draw
    path, control, scale, offset = draw(paths())
    rng = np.random.default_rng(draw(seeds))
    m = path.n_segments
    assert isinstance(path, Path)  # the interface every method below belongs to
    if spoiled == "control":
        bad, _ = spoil(draw, control)
        refused(outcome(BezierPath, bad)[1], "control")
        return
    if spoiled in ("points", "handles"):
        p = control[:, 0]
        bad, _ = spoil(draw, p)
        args = [bad, p, p] if spoiled == "points" else [p, p, bad]
        refused(outcome(BezierPath.from_spline, *args)[1], {"points", "handles_left", "handles_right"})
        refused(outcome(BezierPath.from_polyline, bad)[1], "points")
        return
    if spoiled == "cyclic":
        bad = draw(st.sampled_from([0, 1, "yes", None, 1.0]))
        refused(outcome(BezierPath.from_polyline, control[:, 0], bad)[1], "cyclic")
        refused(outcome(BezierPath, control, bad)[1], "cyclic")
        return
    if spoiled == "matrix":
        bad, _ = spoil(draw, np.eye(4), ("nan", "inf", "string", "bool", "complex", "none", "ragged", "shape", "empty"))
        refused(outcome(path.transformed, bad)[1], "matrix")
        return
    if spoiled == "segment":
        bad = draw(st.sampled_from([[-1], [m], [0.5], ["0"], [True], [None], [np.nan]]))
        refused(outcome(path.evaluate_piece, bad, [0.5])[1], "segment")
        t_bad, _ = spoil(draw, np.array([0.5]), ("nan", "inf", "string", "bool", "complex", "none"))
        refused(outcome(path.evaluate_piece, [0], t_bad)[1], "t")
        return
    shape = tuple(draw(st.lists(st.integers(0, 3), max_size=2)))
    u = rng.uniform(-0.5, m + 0.5, size=shape)
    if u.size and draw(st.booleans()):
        u.flat[-1] = draw(st.sampled_from([np.inf, -np.inf, 0.0, float(m), 1e300]))
    if spoiled == "u":
        bad, _ = spoil(draw, np.atleast_1d(u), ("nan", "string", "bool", "complex", "none", "ragged", "object-text"))
        refused(outcome(path.evaluate, bad)[1], "u")
        return
    given_u = dress(draw, u, allow_int=False)
    u = np.asarray(given_u, dtype=np.float64).reshape(shape)  # float32 u as the path sees it
    got, error = outcome(path.evaluate, given_u, order)
    valid = isinstance(order, int) and not isinstance(order, bool) and 0 <= order <= 32  # whole ints only
    if not valid:
        refused(error, "n")
        return
    accepted(got, error)
    assert got.shape == shape + (3,)
    size = np.abs(offset).max() + 10 * scale
    if order <= 1:
        want = casteljau(control, u, int(order))
        np.testing.assert_allclose(got, want, rtol=0, atol=64 * EPS * size * (3 if order else 1))
    elif order >= 4:
        assert np.all(got == 0)
    accepted(*outcome(path.speed, u))
    seg, t = accepted(*outcome(path.locate, u))
    assert seg.shape == shape and np.all((t >= 0) & (t <= 1))
    accepted(*outcome(path.evaluate_piece, seg, t, int(order)))
    accepted(*outcome(path.gaps))
    accepted(*outcome(path.to_spline))
    assert path.grid.shape == (m + 1,) and path.knot_widths.shape == (m,)
    matrix = np.eye(4)
    matrix[:3, :3] = rng.normal(size=(3, 3)) * draw(st.sampled_from([1.0, 1e-3, 1e3]))
    matrix[:3, 3] = -offset
    moved = accepted(*outcome(path.transformed, matrix))
    assert moved.n_segments == m
    again = accepted(*outcome(BezierPath.from_bezier, control))  # any degree; here the same cubics
    np.testing.assert_allclose(again.evaluate(u, 0), path.evaluate(u, 0), rtol=0, atol=64 * EPS * size)
    pieces = accepted(*outcome(path.pieces, seg, t))
    np.testing.assert_array_equal(pieces[0], seg)


@contract_settings(150)
@given(data=st.data(), spoiled=st.sampled_from([None, "u", "s", "order", "length"]))
def test_tabulated_contract(data, spoiled):
    draw = data.draw
    rng = np.random.default_rng(draw(seeds))
    n = draw(st.integers(2, 8))
    u = np.cumsum(rng.uniform(0.1, 1.0, n)) - 0.1
    u[0] = 0.0
    s = np.concatenate([[0.0], np.cumsum(rng.uniform(0.1, 2.0, n - 1))]) * draw(st.sampled_from([1.0, 1e-6, 1e6]))
    if spoiled in ("u", "s"):
        bad, _ = spoil(draw, u if spoiled == "u" else s, ("nan", "inf", "string", "bool", "complex", "none", "ragged",
                                                            "shape", "empty"))
        args = (bad, s) if spoiled == "u" else (u, bad)
        refused(outcome(Tabulated, *args)[1], {"u", "s"})
        return
    if spoiled == "order":
        refused(outcome(Tabulated, u[::-1].copy(), s)[1], {"u", "s"})
        return
    if spoiled == "length":
        refused(outcome(Tabulated, u[:-1], s)[1], {"u", "s"})
        return
    given_u, given_s = dress(draw, u), dress(draw, s)
    u, s = as_float(given_u), as_float(given_s)  # as the table sees them (float32 rounded)
    table = accepted(*outcome(Tabulated, given_u, given_s))
    q = rng.uniform(-1, s[-1] + 1, size=5)
    got = accepted(*outcome(table.u_of_s, q))
    np.testing.assert_allclose(got, np.interp(q, s, u), rtol=1e-12, atol=1e-12 * u[-1])
    accepted(*outcome(table.s_of_u, got))
    judged(*outcome(table.u_of_s, [np.inf, -np.inf]))
    refused(outcome(table.u_of_s, [np.nan])[1], "s")


def test_a_tolerance_beyond_float64_is_refused_quickly():
    """The reported cases: 1e-17 on a small curve far out, and on a 5-point Catmull-Rom."""
    c = np.array([[[0, 0, 0], [.4, .3, 0], [.8, -.2, .1], [1, 0, 0]]]) * 1e-3 + 1e6
    refused(outcome(ArcLength, BezierPath(c), tolerance=1e-17)[1], "tolerance")
    path = catmull_rom(np.array([[0, 0, 0], [1, 2, 0], [3, 1, 1], [4, 4, 0], [6, 0, 2.0]]))
    refused(outcome(ArcLength, path, tolerance=1e-17)[1], "tolerance")
    table = accepted(*outcome(ArcLength, BezierPath(c), 1e-6, method="adaptive-subdivision"))
    assert abs(table.length - reference_length(c)) <= max(table.error_estimate, 1e-6 * table.length)
