"""Interpolation families against closed forms and scipy."""

from __future__ import annotations

import mpmath
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.interpolate import BarycentricInterpolator, CubicSpline

from pathglide.core.errors import InvalidParameterError, PathError
from pathglide.core.paths.families import (
    FAMILIES,
    catmull_rom,
    hermite,
    kochanek_bartels,
    lagrange,
    natural_cubic,
    parabolic,
    through_points,
)


def random_points(seed: int, n: int = 7) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.cumsum(rng.normal(size=(n, 3)) + [1.5, 0, 0], axis=0)


INTERPOLATING = [f for f in FAMILIES if f not in ("bspline", "hermite")]


@pytest.mark.parametrize("family", INTERPOLATING)
@pytest.mark.parametrize("cyclic", [False, True])
@given(seed=st.integers(0, 2**31))
def test_interpolating_families_pass_through_every_point(family, cyclic, seed):
    if family == "lagrange" and cyclic:
        return
    p = random_points(seed)
    path, _ = through_points(p, family, cyclic=cyclic)
    assert path.n_segments == (len(p) if cyclic else len(p) - 1)
    np.testing.assert_allclose(path.evaluate(np.arange(len(p), dtype=float)), p, atol=1e-8)
    if cyclic:
        np.testing.assert_allclose(path.evaluate(float(path.n_segments)), p[0], atol=1e-8)


def uniform_catmull_rom(p0, p1, p2, p3, t):
    """The textbook matrix form."""
    t = np.asarray(t)[:, None]
    return 0.5 * ((2 * p1) + (-p0 + p2) * t + (2 * p0 - 5 * p1 + 4 * p2 - p3) * t**2 + (-p0 + 3 * p1 - 3 * p2 + p3) * t**3)


def barry_goldman(p0, p1, p2, p3, t, alpha):
    """The pyramidal (Barry-Goldman) evaluation of a non-uniform Catmull-Rom segment."""
    t0 = 0.0
    t1 = t0 + np.linalg.norm(p1 - p0) ** alpha
    t2 = t1 + np.linalg.norm(p2 - p1) ** alpha
    t3 = t2 + np.linalg.norm(p3 - p2) ** alpha
    x = (t1 + np.asarray(t) * (t2 - t1))[:, None]
    a1 = (t1 - x) / (t1 - t0) * p0 + (x - t0) / (t1 - t0) * p1
    a2 = (t2 - x) / (t2 - t1) * p1 + (x - t1) / (t2 - t1) * p2
    a3 = (t3 - x) / (t3 - t2) * p2 + (x - t2) / (t3 - t2) * p3
    b1 = (t2 - x) / (t2 - t0) * a1 + (x - t0) / (t2 - t0) * a2
    b2 = (t3 - x) / (t3 - t1) * a2 + (x - t1) / (t3 - t1) * a3
    return (t2 - x) / (t2 - t1) * b1 + (x - t1) / (t2 - t1) * b2


@given(st.integers(0, 2**31))
def test_catmull_rom_against_the_matrix_form_and_barry_goldman(seed):
    p = random_points(seed, 6)
    t = np.linspace(0, 1, 7)
    uni = catmull_rom(p, "uniform")
    for seg in range(1, 4):
        np.testing.assert_allclose(uni.evaluate(seg + t), uniform_catmull_rom(*p[seg - 1 : seg + 3], t), atol=1e-9)
    for name, alpha in (("centripetal", 0.5), ("chordal", 1.0)):
        cr = catmull_rom(p, name)
        for seg in range(1, 4):
            np.testing.assert_allclose(cr.evaluate(seg + t), barry_goldman(*p[seg - 1 : seg + 3], t, alpha), atol=1e-8)


def test_catmull_rom_end_rules():
    p = np.array([[0, 0, 0], [1, 0, 0], [3, 1, 0], [4, 0, 0]], float)
    ext = catmull_rom(p, "uniform", ends="extrapolate")
    rep = catmull_rom(p, "uniform", ends="repeat")
    # Extrapolated phantom 2 P0 - P1: start tangent (P1 - P(-1)) / 2 = P1 - P0.
    np.testing.assert_allclose(ext.evaluate(0.0, 1), p[1] - p[0])
    # Repeated end point (Blender's Curves objects): (P1 - P0) / 2.
    np.testing.assert_allclose(rep.evaluate(0.0, 1), (p[1] - p[0]) / 2)
    with pytest.raises(InvalidParameterError, match="`ends` must be"):
        catmull_rom(p, ends="mirror")


def test_kochanek_bartels_zero_is_catmull_rom_and_tension_one_stops():
    p = random_points(3)
    np.testing.assert_allclose(kochanek_bartels(p).control, catmull_rom(p, "uniform").control, atol=1e-12)
    tight = kochanek_bartels(p, tension=1.0)
    np.testing.assert_allclose(tight.evaluate(np.arange(1.0, 6.0), 1), 0, atol=1e-12)
    corner = kochanek_bartels(p, continuity=-1.0)
    # Continuity -1: the incoming tangent is the previous chord, the outgoing one the next chord.
    np.testing.assert_allclose(corner.evaluate_piece(1, 1.0, 1), p[2] - p[1], atol=1e-12)
    np.testing.assert_allclose(corner.evaluate(2.0, 1), p[3] - p[2], atol=1e-12)
    with pytest.raises(InvalidParameterError, match="`bias` must be a number"):
        kochanek_bartels(p, bias=[0.0, 1.0])


def test_hermite_uses_the_given_tangents():
    p = random_points(4, 4)
    m = np.random.default_rng(1).normal(size=(4, 3))
    path = hermite(p, m)
    np.testing.assert_allclose(path.evaluate(np.arange(3.0), 1), m[:3], atol=1e-12)
    np.testing.assert_allclose(path.evaluate_piece(2, 1.0, 1), m[3], atol=1e-12)


@pytest.mark.parametrize("parameterisation, alpha", [("uniform", 0.0), ("centripetal", 0.5), ("chordal", 1.0)])
@pytest.mark.parametrize("cyclic", [False, True])
def test_natural_cubic_against_scipy(parameterisation, alpha, cyclic):
    p = random_points(11, 9)
    path = natural_cubic(p, parameterisation, cyclic=cyclic)
    q = np.concatenate([p, p[:1]]) if cyclic else p
    tau = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(q, axis=0), axis=1) ** alpha)])
    ref = CubicSpline(tau, q, bc_type="periodic" if cyclic else "natural")
    t = np.linspace(0, 1, 5)
    for seg in range(len(tau) - 1):
        x = tau[seg] + t * (tau[seg + 1] - tau[seg])
        np.testing.assert_allclose(path.evaluate(seg + t), ref(x), atol=1e-8)
    # C2 at every joint: second derivatives per unit knot parameter agree.
    h = np.diff(tau)
    for seg in range(1, len(tau) - 1):
        left = path.evaluate_piece(seg - 1, 1.0, 2) / h[seg - 1] ** 2
        right = path.evaluate(float(seg), 2) / h[seg] ** 2
        np.testing.assert_allclose(left, right, atol=1e-7)


def test_parabolic_blending_with_equal_chords_is_uniform_catmull_rom():
    angles = np.linspace(0, np.pi, 8)
    p = np.stack([np.cos(angles), np.sin(angles), np.zeros(8)], axis=1) * 3  # equal chords
    par, cr = parabolic(p), catmull_rom(p, "uniform")
    t = np.linspace(0, 1, 6)
    for seg in range(1, 6):  # interior segments (the ends use one parabola each)
        np.testing.assert_allclose(par.evaluate(seg + t), cr.evaluate(seg + t), atol=1e-12)


def test_parabolic_is_c1():
    p = random_points(5, 8)
    par = parabolic(p)
    for seg in range(1, 7):
        np.testing.assert_allclose(par.evaluate_piece(seg - 1, 1.0, 1) / np.linalg.norm(p[seg] - p[seg - 1]),
                                   par.evaluate(float(seg), 1) / np.linalg.norm(p[seg + 1] - p[seg]), atol=1e-9)


def test_lagrange_against_scipy_and_its_warnings():
    p = random_points(6, 5)
    path, messages = lagrange(p)
    assert not messages
    ref = BarycentricInterpolator(np.arange(5.0), p)
    x = np.linspace(0, 4, 33)
    np.testing.assert_allclose(path.evaluate(x), ref(x), atol=1e-8)
    _, messages = lagrange(random_points(6, 9))
    assert messages and messages[0].level == "WARNING" and "oscillates" in messages[0].text
    with pytest.raises(InvalidParameterError, match="numerically meaningless"):
        lagrange(random_points(1, 40))


@pytest.mark.parametrize("n", [12, 20, 30])
def test_lagrange_of_high_degree_passes_through_its_points_with_derivatives(n):
    # A power or Bernstein expansion of degree 29 cancels catastrophically; the
    # barycentric form must still hit every point and match the polynomial computed
    # in 40-digit arithmetic (scipy's own barycentric evaluation, float64 with a
    # random node order, is itself only good to ~1e-7 of the amplitude at n = 30).
    p = random_points(n, n)
    path, _ = lagrange(p, "chordal")
    tau = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(p, axis=0), axis=1))])
    np.testing.assert_allclose(path.evaluate(np.arange(n, dtype=float)), p, atol=1e-9)
    x = np.linspace(0.0, n - 1.0, 3 * n + 1)[1::3]  # between the points
    seg, t = path.locate(x)
    tx = tau[seg] + t * np.diff(tau)[seg]
    with mpmath.workdps(40):
        nodes = [mpmath.mpf(float(v)) for v in tau]

        def poly(axis, xv):
            total = mpmath.mpf(0)
            for j, xj in enumerate(nodes):
                term = mpmath.mpf(float(p[j, axis]))
                for k, xk in enumerate(nodes):
                    if k != j:
                        term *= (xv - xk) / (xj - xk)
                total += term
            return total

        want = [np.array([[float(mpmath.diff(lambda v, a=a: poly(a, v), mpmath.mpf(float(xv)), order))
                           for a in range(3)] for xv in tx]) for order in (0, 1, 2)]
    for order in (0, 1, 2):
        per_u = want[order] * np.diff(tau)[seg, None] ** order  # derivatives per unit of u
        # Mapping the knots to [0, 1] rounds them; a polynomial oscillating this much
        # (amplitude 5e5 times the data at n = 30) moves with them by ~1e-8 of itself.
        tol = 1e-6 * np.abs(per_u).max()
        np.testing.assert_allclose(path.evaluate(x, order), per_u, rtol=0, atol=tol)


@pytest.mark.parametrize("family, params", [
    ("catmull-rom", {"parameterisation": "centripetal"}),
    ("catmull-rom", {"parameterisation": "uniform"}),
    ("kochanek-bartels", {"tension": [0.1, 0.2, 0.3, 0.4, 0.5]}),
    ("linear", {}),
    ("natural-cubic", {}),
    ("parabolic", {}),
    ("bspline", {"degree": 3}),
])
def test_a_closed_path_listed_with_its_first_point_again_is_the_same_loop(family, params):
    # Closing points (once or repeated) add a zero chord that breaks the knot spacing,
    # or for the uniform families a kink and an extra loop.
    p = random_points(3, 5)
    want, _ = through_points(p, family, cyclic=True, **params)
    for extra in (1, 2):
        q = np.concatenate([p] + [p[:1]] * extra)
        more = {k: (list(v) + [v[0]] * extra if isinstance(v, list) else v) for k, v in params.items()}
        got, messages = through_points(q, family, cyclic=True, **more)
        assert got.n_segments == want.n_segments
        assert any("equal to its first" in m.text for m in messages)
        u = np.linspace(0, want.n_segments, 61)
        np.testing.assert_allclose(got.evaluate(u), want.evaluate(u), atol=1e-12)


@pytest.mark.parametrize("n", [2, 3, 4])
def test_lagrange_of_low_degree_stays_an_exact_polynomial(n):
    # Up to a cubic the Lagrange pieces are Bezier-exact and quadratics have a closed
    # form arc length, as for every other family of that degree.
    from pathglide.core.arclength import ArcLength
    from pathglide.core.paths.conversion import to_cubic_bezier

    p = random_points(n + 10, n)
    path, _ = lagrange(p, "chordal")
    converted = to_cubic_bezier(path)
    assert converted.exact
    u = np.linspace(0, n - 1, 31)
    np.testing.assert_allclose(converted.path.evaluate(u), path.evaluate(u), atol=1e-12)
    np.testing.assert_allclose(path.evaluate(np.arange(n, dtype=float)), p, atol=1e-12)
    if n <= 3:
        assert ArcLength(path).method == "closed-form"


@pytest.mark.parametrize("parameterisation", ["uniform", "centripetal", "chordal"])
def test_catmull_rom_with_repeated_ends_is_scale_invariant(parameterisation):
    p = random_points(4, 6)
    u = np.linspace(0, 5, 51)
    small = catmull_rom(p, parameterisation, ends="repeat").evaluate(u)
    large = catmull_rom(1000.0 * p, parameterisation, ends="repeat").evaluate(u)
    np.testing.assert_allclose(large, 1000.0 * small, rtol=0, atol=1e-9)


def test_repeated_points_are_dropped_and_reported():
    p = np.array([[0, 0, 0], [1, 0, 0], [1, 0, 0], [2, 1, 0]], float)
    path = catmull_rom(p, "centripetal")
    assert path.n_segments == 2 and np.isfinite(path.control).all()
    with pytest.raises(PathError, match="All the points coincide"):
        natural_cubic(np.ones((4, 3)))


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: through_points(np.zeros((3, 3)), "spline"), "Unknown family 'spline'"),
        (lambda: through_points(np.zeros((1, 3)), "linear"), "at least 2 points"),
        (lambda: through_points([[0, 0, 0], [np.nan, 0, 0]], "linear"), "Point 1 of `points` is not finite"),
        (lambda: through_points(random_points(1), "catmull-rom", parameterisation="funky"), "`parameterisation` must be"),
        (lambda: through_points(random_points(1), "lagrange", cyclic=True), "cannot make a closed path"),
        (lambda: through_points(random_points(1), "bspline", degree=0), "`degree` must be a whole number at least 1"),
        (lambda: through_points(random_points(1), "bspline", degree=2.5), "`degree` must be a whole number"),
        (lambda: through_points(random_points(1), "bspline", degree="x"), "`degree` must be a whole number"),
        (lambda: through_points(random_points(1), "bspline", knots=["a"] * 9), "`knots` must be numbers"),
        (lambda: through_points(random_points(1), "kochanek-bartels", tension="a"), "`tension` must be numbers"),
        (lambda: through_points([[0, 0, 0], [1, 1]], "linear"), "`points` must be numbers in a regular array"),
        (lambda: through_points([[0, 0, 0], [1, 0, 0], [0, 0, 0], [0, 0, 0]], "natural-cubic", cyclic=True),
         "A closed path needs at least 3 distinct points, got 2"),
        (lambda: through_points([[0, 0, 0], [1, 0, 0], [0, 0, 0], [0, 0, 0]], "parabolic", cyclic=True),
         "at least 3 distinct points"),
        (lambda: through_points(random_points(1), "natural-cubic", tension=1), "unexpected keyword"),
    ],
)
def test_bad_input(call, match):
    with pytest.raises((InvalidParameterError, PathError), match=match):
        call()


def test_points_closer_than_the_coordinates_resolve_are_dropped_as_repeats():
    """A chord of 1e-200 underflows to length 0; it must count as a repeat, not break the knots."""
    path, _ = through_points([[0, 0, 0], [1e-200, 0, 0], [1, 0, 0]], "catmull-rom")
    assert path.n_segments == 1
    assert np.allclose(path.evaluate([0.0, 1.0]), [[0, 0, 0], [1, 0, 0]])
