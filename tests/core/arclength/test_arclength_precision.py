"""Arc length that is right anywhere in space, or says why, in bounded time (issue #19).

References are independent of the code under test: mpmath quadrature (30 digits) of
the speed of the curve the path's floats hold exactly, each piece split where its
squared speed turns (so a cusp is a break point), for lengths; scipy.integrate.quad
of the de Casteljau hodograph of ``reference.py`` (on the curve rescaled to unit
size, so that no absolute tolerance dominates; 2e-14 relative, and mpmath wherever
quad is less sure of itself) for ``s`` at the parameters ``u(s)`` returns.

What "the same curve, translated" may differ by: the coordinates ``c + o`` are
rounded, by ``delta = max |fl(c + o) - (c + o)|`` per coordinate.  The length of a
cubic Bézier piece moves by at most the length of the perturbation curve (the
triangle inequality on ``|P' + E'|``), which is at most its control polygon,
``3 * 2 sqrt(3) delta``: so ``A = 6 sqrt(3) delta`` per piece is added to every
comparison with the un-translated curve (and nothing is added when the comparison is
with the curve the translated floats hold).
"""

from __future__ import annotations

import math
import time
import warnings
from fractions import Fraction

import mpmath as mp
import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from scipy import integrate
from strategies import examples

from pathglide.core.arclength import MAX_INTERVALS, METHODS, MIN_TOLERANCE, ArcLength
from pathglide.core.arclength.frames import piece_frames
from pathglide.core.arclength.measure import cumulative_lengths
from pathglide.core.errors import InvalidParameterError, PathError
from pathglide.core.paths.bezier import BezierPath
from pathglide.core.paths.families import catmull_rom, through_points
from pathglide.core.paths.nurbs import BSplinePath
from pathglide.core.paths.path import PolynomialPath

import reference as ref

EPS = float(np.finfo(float).eps)
#: Generous wall-clock bound for one build (the slowest, subdivision at its interval
#: budget, takes about half a second here).
BUILD_SECONDS = 2.0
NUMERIC = [m for m in METHODS if m != "closed-form"]


# --------------------------------------------------------------------- references
def _turning_points(hodograph: np.ndarray) -> list[float]:
    """Parameters in (0, 1) where |P'|^2 turns, P' = sum_k B_k^2(t) d_k (floats: only
    where to split the integral, not its value)."""
    d0, d1, d2 = hodograph
    a0, a1, a2 = d0, 2 * (d1 - d0), d0 - 2 * d1 + d2  # P' = a0 + a1 t + a2 t^2
    deriv = [2 * a2 @ a2, 3 * a1 @ a2, a1 @ a1 + 2 * a0 @ a2, a0 @ a1]  # (|P'|^2)' / 2
    if not np.any(deriv):
        return []
    return sorted(r.real for r in np.roots(np.trim_zeros(deriv, "f")) if abs(r.imag) < 1e-9 and 0 < r.real < 1)


def mp_piece(ctrl: np.ndarray, t1: float = 1.0) -> mp.mpf:
    """Length of one cubic Bézier piece from t = 0 to t1, its floats taken exactly."""
    p = [[mp.mpf(float(x)) for x in point] for point in ctrl]
    d = [[3 * (p[k + 1][i] - p[k][i]) for i in range(3)] for k in range(3)]

    def speed(t: mp.mpf) -> mp.mpf:
        return mp.sqrt(sum(((1 - t) ** 2 * d[0][i] + 2 * t * (1 - t) * d[1][i] + t**2 * d[2][i]) ** 2 for i in range(3)))

    hodograph = 3 * np.diff(np.asarray(ctrl, dtype=float), axis=0)
    cuts = [0.0, *[x for x in _turning_points(hodograph) if x < t1], t1]
    return mp.quad(speed, [mp.mpf(x) for x in cuts])


def mp_length(control: np.ndarray) -> mp.mpf:
    """Length of a chain of cubic Bézier pieces (m, 4, 3), exactly as its floats say."""
    with mp.workdps(30):
        return sum((mp_piece(seg) for seg in control), mp.mpf(0))


_WHOLE_PIECES: dict[bytes, list[mp.mpf]] = {}


def mp_s(control: np.ndarray, u: float) -> float:
    """Arc length of the chain from 0 to global parameter u, by mpmath (the whole
    pieces' lengths computed once per chain)."""
    i = min(int(u), len(control) - 1)
    key = np.ascontiguousarray(control).tobytes()
    with mp.workdps(30):
        if key not in _WHOLE_PIECES:
            _WHOLE_PIECES[key] = [mp_piece(seg) for seg in control]
        whole = sum(_WHOLE_PIECES[key][:i], mp.mpf(0))
        return float(whole + (mp_piece(control[i], u - i) if u > i else 0))


def scipy_s(control: np.ndarray, u: float) -> float:
    """Arc length of the chain from 0 to u by scipy (on the chain moved to the origin
    and rescaled to unit size, so that no absolute tolerance dominates; each piece
    split where its squared speed turns); by mpmath wherever quad reports an error
    above 2e-14 relative or any warning (it can miss by 1e-9 next to a near-cusp)."""
    rebased = control - control[0, 0]
    size = float(np.abs(rebased).max()) or 1.0
    unit = rebased / size
    total = 0.0
    for i in range(min(int(u), len(unit) - 1) + 1):
        t1 = min(u - i, 1.0)
        if t1 <= 0:
            continue
        cuts = [t for t in _turning_points(3 * np.diff(unit[i], axis=0)) if t < t1]
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            try:
                value, error = integrate.quad(lambda t, seg=unit[i]: float(np.linalg.norm(ref.derivative(seg, t))),
                                              0.0, t1, epsabs=0.0, epsrel=2e-14, limit=200, points=cuts or None)
            except integrate.IntegrationWarning:
                value, error = math.nan, math.inf
        if not error <= 2e-14 * max(abs(value), 1e-300):
            with mp.workdps(30):
                value = float(mp_piece(unit[i], t1))
        total += value
    return size * total


def coordinate_rounding(held: np.ndarray, exact: np.ndarray, offset: np.ndarray) -> float:
    """``max |held - (exact + offset)|``, exactly (the rounding of the coordinates)."""
    worst = Fraction(0)
    for h, c, o in zip(held.ravel(), exact.ravel(), np.broadcast_to(offset, exact.shape).ravel(), strict=True):
        worst = max(worst, abs(Fraction(float(h)) - Fraction(float(c)) - Fraction(float(o))))
    return float(worst)


def curve_allowance(delta: float, pieces: int) -> float:
    """How much rounding each coordinate by ``delta`` may move the length of a chain of
    cubic pieces (see the module docstring)."""
    return 6 * math.sqrt(3) * delta * pieces


def timed(path, tolerance, method, **options):
    t0 = time.perf_counter()
    try:
        table = ArcLength(path, tolerance=tolerance, method=method, **options)
    except MemoryError:  # pragma: no cover - the failure this guards against
        pytest.fail(f"{method} at tolerance {tolerance:g} ran out of memory")
    elapsed = time.perf_counter() - t0
    assert elapsed < BUILD_SECONDS, f"{method} at tolerance {tolerance:g} took {elapsed:.2f} s"
    assert len(table.knots) - 1 <= MAX_INTERVALS + path.n_segments
    return table


# ------------------------------------------------------------------ the building blocks
def test_prefix_sums_are_correctly_rounded_however_many_terms():
    rng = np.random.default_rng(7)
    x = rng.uniform(0.0, 1.0, 10**5) ** 6  # many small terms after a few large ones
    got = cumulative_lengths(x)
    assert got[0] == 0.0 and np.all(np.diff(got) >= 0)
    for i in rng.choice(len(x), 25, replace=False):
        exact = math.fsum(x[: i + 1])
        assert abs(got[i + 1] - exact) <= math.ulp(exact)  # within an ulp of the exact sum
    plain = np.cumsum(x)
    assert abs(plain[-1] - math.fsum(x)) > abs(got[-1] - math.fsum(x))  # the premise: cumsum drifts


@pytest.mark.parametrize("offset", [0.0, 1e3, 1e7])
def test_a_chord_is_accurate_to_itself_however_short_and_far(offset):
    # Chords of 1e-9 in parameter on a piece a millimetre long: the difference of two
    # absolute positions at 1e7 would keep no digit of them at all.
    control = np.array([[[0, 0, 0], [0.4, 0.3, 0], [0.8, -0.2, 0.1], [1, 0, 0]]]) * 1e-3 + offset
    frames = piece_frames(BezierPath(control))
    ta = np.array([0.0, 0.25, 0.5, 0.999999999])
    tb = ta + 1e-9
    got, rounding = frames.chords(np.zeros(4, dtype=np.intp), ta, tb)
    with mp.workdps(40):
        p = [[mp.mpf(float(x)) for x in point] for point in control[0]]

        def at(t):
            t = mp.mpf(float(t))
            return [sum(mp.binomial(3, k) * (1 - t) ** (3 - k) * t**k * p[k][i] for k in range(4)) for i in range(3)]

        want = [float(mp.sqrt(sum((x - y) ** 2 for x, y in zip(at(b), at(a), strict=True)))) for a, b in zip(ta, tb, strict=True)]
    np.testing.assert_allclose(got, want, rtol=8 * EPS, atol=0)
    assert np.all(np.abs(got - want) <= rounding)


def test_an_exact_translation_changes_nothing_at_all():
    # Coordinates on a 2^-10 grid moved by 2^20: every float is exact, so every
    # method measures each piece in its own frame from identical numbers.
    rng = np.random.default_rng(3)
    control = np.round(rng.normal(size=(3, 4, 3)) * 4 * 1024) / 1024
    control[1:, 0] = control[:-1, 3]
    moved = control + 2.0**20
    assert np.array_equal(moved - 2.0**20, control)  # the premise
    s = np.linspace(0.0, 1.0, 37)
    for method in NUMERIC:
        here, there = ArcLength(BezierPath(control), 1e-8, method), ArcLength(BezierPath(moved), 1e-8, method)
        assert there.length == here.length and there.error_estimate == here.error_estimate, method
        assert np.array_equal(there.knots, here.knots), method
        assert np.array_equal(there.u_of_s(s * here.length), here.u_of_s(s * here.length)), method


# ------------------------------------------------------------------ the two reproductions
def test_a_small_curve_far_from_the_origin_is_measured_as_at_the_origin():
    # The cross-check: at 1e6 this was 1.6e-2 wrong with an estimate of 4e-4 (and
    # 1.26 M intervals); at 1e5 right.
    base = np.array([[[0, 0, 0], [0.4, 0.3, 0], [0.8, -0.2, 0.1], [1, 0, 0]]]) * 1e-3
    for offset in (0.0, 1e5, 1e6, 1e7):
        control = base + offset
        want = mp_length(control)
        for method in NUMERIC:
            table = timed(BezierPath(control), 1e-6, method)
            err = abs(mp.mpf(table.length) - want)
            assert err <= table.error_estimate, (offset, method)
            if method != "gauss-legendre":
                assert table.converged and err <= 1e-6 * want, (offset, method)
                assert len(table.knots) < 10**4, (offset, method)


@pytest.mark.parametrize("tolerance", [9.9e-16, 1e-16, 1e-17, 1e-20, 1e-300])
@pytest.mark.parametrize("method", METHODS)
def test_a_tolerance_below_what_float64_reaches_is_refused_by_name(method, tolerance):
    # The cross-check: 1e-17 took 26 s and 4.6 M intervals and reported converged (on
    # this Catmull-Rom, a MemoryError after 76 s).  Now refused at once, by name.
    path = catmull_rom(np.array([[0, 0, 0], [1, 2, 0], [3, 1, 1], [4, 3, 0], [6, 0, 2]], float))
    t0 = time.perf_counter()
    with pytest.raises(InvalidParameterError, match=r"`tolerance` .* smallest is 1e-15 relative to the length") as info:
        ArcLength(path, tolerance=tolerance, method=method)
    assert info.value.parameter == "tolerance"
    assert time.perf_counter() - t0 < 0.5


def test_the_smallest_tolerance_is_accepted_and_reached_where_rounding_allows():
    assert MIN_TOLERANCE == 1e-15
    # A straight uniform polyline: its speeds are exact, so rounding is the sum's alone.
    line = BezierPath.from_polyline(np.array([[0, 0, 0], [3, 4, 0], [3, 4, 12]], float))
    table = ArcLength(line, tolerance=MIN_TOLERANCE, method="gauss-legendre-adaptive")
    assert table.converged and abs(table.length - 17.0) <= 1e-15 * 17.0


# --------------------------------------------------------------- translation: property
#: The tightest tolerance the slower methods are given here (to keep the property quick).
TIGHTEST = {"table-linear": 1e-7, "table-cubic": 1e-7, "adaptive-subdivision": 1e-6}


@st.composite
def far_chains(draw):
    """(control, offset): a chain of 1-2 cubic pieces of size 1e-6..1e3 and an offset
    of up to 1e7 in a random direction."""
    m = draw(st.integers(1, 2))
    scale = 10.0 ** draw(st.floats(-6, 3))
    raw = draw(arrays(np.float64, (m, 4, 3), elements=st.floats(-1, 1, allow_nan=False, allow_subnormal=False)))
    control = raw * scale
    control[1:, 0] = control[:-1, 3]
    polygon = float(np.linalg.norm(np.diff(control, axis=1), axis=-1).sum())
    assume(polygon > 1e-3 * scale)
    direction = np.array(draw(st.tuples(*[st.floats(-1, 1, allow_nan=False)] * 3)))
    assume(np.linalg.norm(direction) > 0.1)
    offset = direction / np.linalg.norm(direction) * 10.0 ** draw(st.floats(-3, 7))
    return control, offset


@settings(max_examples=examples(15))
@given(far_chains(), st.sampled_from([1e-4, 1e-7, 1e-10, 1e-13]), st.lists(st.floats(0, 1), min_size=1, max_size=3))
def test_every_method_is_independent_of_translation(drawn, tolerance, fractions):
    """For every method: length and u(s) of the translated chain agree with the chain at
    the origin within ``4 * max(tolerance * L, error_estimate) + A`` (A: the
    coordinates' rounding, above; 8 epsilons and scipy's 2e-13 of slack besides), and
    each length is within its own ``error_estimate`` of mpmath on the floats it was
    given (and, where converged, within twice the tolerance)."""
    control, offset = drawn
    moved = control + offset
    delta = coordinate_rounding(moved, control, offset)
    allowance = curve_allowance(delta, len(control))
    try:
        want_here, want_there = mp_length(control), mp_length(moved)
    except ZeroDivisionError:  # pragma: no cover
        return
    assume(want_here > 0)
    length = float(want_here)
    assert abs(float(want_there) - length) <= allowance * (1 + 1e-9) + 4 * EPS * length  # the reference agrees
    for method in NUMERIC:
        tol = max(tolerance, TIGHTEST.get(method, 0.0))
        try:
            here = timed(BezierPath(control), tol, method)
            there = timed(BezierPath(moved), tol, method)
        except PathError:
            return  # a chain of zero length (tested elsewhere)
        # Honest estimates, against the curve each was given.
        for table, want in ((here, want_here), (there, want_there)):
            err = abs(mp.mpf(table.length) - want)
            assert err <= table.error_estimate, (method, tol, float(err / want), table.error_estimate / float(want))
            if table.converged and method != "gauss-legendre":
                assert err <= 2 * tol * want, (method, tol)
        # The same length, to a small multiple of the tolerance plus the coordinates' rounding.
        slack = 4 * max(tol * length, here.error_estimate, there.error_estimate) + allowance + 8 * EPS * length
        assert abs(there.length - here.length) <= slack, (method, tol, abs(there.length - here.length) / length)
        # And the same u(s): s at the parameter each returns, from scipy on the chain
        # at the origin, matches the s asked for -- or, for the fixed rule (whose
        # estimate is of the length, not of s(u) inside its few intervals), matches s
        # at the parameter the rule returns at the origin.
        s = np.array(fractions) * min(here.length, there.length)
        got_here = np.array([scipy_s(control, float(x)) for x in here.u_of_s(s)])
        got_there = np.array([scipy_s(control, float(x)) for x in there.u_of_s(s)])
        want_s = got_here if method == "gauss-legendre" else s
        for got in (got_here, got_there):
            assert np.all(np.abs(got - want_s) <= slack + 2e-13 * length), (method, tol, np.abs(got - want_s).max() / length)


@settings(max_examples=examples(15))
@given(arrays(np.float64, (2, 3, 3), elements=st.floats(-1, 1, allow_nan=False)), st.floats(-6, 3), st.floats(-3, 7))
def test_the_closed_form_is_independent_of_translation(raw, log_scale, log_offset):
    """Quadratic pieces: the closed form on the translated curve is within its estimate
    of mpmath on the power coefficients it holds (which do not depend on the offset
    but for the rounding of forming them)."""
    control = raw * 10.0**log_scale
    control[1, 0] = control[0, 2]
    offset = np.array([1.0, -0.6, 0.3]) * 10.0**log_offset
    path = PolynomialPath.from_bezier(control + offset)
    try:
        table = ArcLength(path, method="closed-form")
    except PathError:
        return
    c = path.coefficients
    with mp.workdps(30):
        want = mp.mpf(0)
        for piece in c:
            b = [mp.mpf(float(x)) for x in piece[1]]
            a = [mp.mpf(float(x)) for x in piece[2]]
            sq = [b[0] ** 2 + b[1] ** 2 + b[2] ** 2, 4 * sum(a[i] * b[i] for i in range(3)), 4 * sum(x * x for x in a)]
            turn = [-sq[1] / (2 * sq[2])] if sq[2] > 0 and 0 < -sq[1] / (2 * sq[2]) < 1 else []
            want += mp.quad(lambda t, q=sq: mp.sqrt(q[0] + q[1] * t + q[2] * t * t), [0, *turn, 1])
    assert abs(mp.mpf(table.length) - want) <= table.error_estimate


@pytest.mark.parametrize("kind", ["bspline", "nurbs", "lagrange"])
def test_paths_that_are_not_bezier_are_measured_where_they_start(kind):
    """B-splines, NURBS and Lagrange polynomials are translated as a whole to their
    start: a millionth of their position away from the origin, they are measured as
    the curve their floats hold (scipy on that curve's own speed, at the origin; 1e-12
    of slack for scipy)."""
    pts = np.random.default_rng(11).normal(size=(6, 3)) * 1e-2

    def make(p):
        if kind == "bspline":
            return through_points(p, "bspline", degree=3)[0]
        if kind == "nurbs":
            knots = np.array([0, 0, 0, 0, 1, 2, 3, 3, 3, 3], float)
            return BSplinePath(p, knots, 3, weights=np.array([1, 3, 0.5, 2, 1, 0.7]))
        return through_points(p, "lagrange")[0]

    offset = 1e6
    held = (pts + offset) - offset  # exact: what the translated floats hold
    origin = make(held)
    want = sum(integrate.quad(lambda u, p=origin: float(p.speed(u)), i, i + 1, epsabs=0, epsrel=1e-12, limit=200)[0]
               for i in range(origin.n_segments))
    for method in ("auto", "table-linear", "adaptive-subdivision"):
        table = timed(make(pts + offset), 1e-8, method)
        err = abs(table.length - want)
        assert err <= table.error_estimate + 1e-12 * want, (kind, method)
        assert not table.converged or err <= 2e-8 * want, (kind, method)


# ------------------------------------------------------------ tolerances: right or refused
SWEEP = [1e-3, 1e-6, 1e-9, 1e-12, 1e-15, 5e-16, 1e-17, 1e-20]
SWEEP_PATHS = {
    "s-curve": ref.s_curve_segments(),
    "catmull-rom": catmull_rom(np.array([[0, 0, 0], [1, 2, 0], [3, 1, 1], [4, 3, 0], [6, 0, 2]], float)).control,
    "small-far": np.array([[[0, 0, 0], [0.4, 0.3, 0], [0.8, -0.2, 0.1], [1, 0, 0]]]) * 1e-3 + 1e6,
    "cusp": np.array([[[0, 0, 0], [2, 2, 0], [-1, 2, 0], [1, 0, 0]]], float),
}
_SWEEP_WANT: dict[str, mp.mpf] = {}


@pytest.mark.parametrize("name", list(SWEEP_PATHS))
@pytest.mark.parametrize("method", NUMERIC)
def test_every_tolerance_gives_a_right_or_honest_answer_or_is_refused(method, name):
    """From 1e-3 to 1e-20: refused by name below the floor; otherwise, in bounded time
    and intervals, a length within ``error_estimate`` of mpmath and -- when
    ``converged`` -- within the tolerance (twice it for the chord tables, whose
    estimate is Richardson's), and u(s) that meets it."""
    control = np.asarray(SWEEP_PATHS[name])
    if name not in _SWEEP_WANT:
        _SWEEP_WANT[name] = mp_length(control)
    want = _SWEEP_WANT[name]
    path = BezierPath(control)
    budget_hit = False
    for tolerance in SWEEP:
        if method == "adaptive-subdivision" and tolerance == 1e-12:
            continue  # the same interval budget as at 1e-15, half a second each
        if tolerance < MIN_TOLERANCE:
            with pytest.raises(InvalidParameterError) as info:
                ArcLength(path, tolerance=tolerance, method=method)
            assert info.value.parameter == "tolerance"
            continue
        table = timed(path, tolerance, method)
        err = abs(mp.mpf(table.length) - want)
        assert err <= table.error_estimate, (tolerance, float(err / want), table.error_estimate / float(want))
        factor = 2 if method.startswith("table") else 1
        if table.converged and method != "gauss-legendre":
            assert err <= factor * tolerance * want, tolerance
        budget_hit |= len(table.knots) - 1 >= MAX_INTERVALS // 2
        # u(s) within its bound (a few queries; bisection's cost is per query).
        # (mpmath where the tolerance is finer than scipy's ~1e-13, scipy elsewhere).
        s = np.array([0.3, 0.7]) * table.length
        u = table.u_of_s(s)
        reference_s = mp_s if tolerance <= 1e-12 else scipy_s
        got = np.array([reference_s(control, float(x)) for x in u])
        bound = factor * max(tolerance * float(want), table.error_estimate) + 8 * EPS * float(want)
        if tolerance > 1e-12:
            bound += 2e-13 * float(want)
        assert np.all(np.abs(got - s) <= bound), (tolerance, np.abs(got - s).max() / float(want))
    if method == "adaptive-subdivision":
        assert budget_hit  # the premise: the budget, not memory, stopped it


def test_refinement_that_stops_helping_says_so():
    # Subdivision cannot reach 1e-15 (its chords' second-order error needs ~1e8
    # intervals): it stops at the budget, says it did not converge, and its
    # estimate is honest.
    control = ref.s_curve_segments()
    table = timed(BezierPath(control), 1e-15, "adaptive-subdivision")
    assert not table.converged
    assert len(table.knots) - 1 <= MAX_INTERVALS
    assert abs(mp.mpf(table.length) - mp_length(control)) <= table.error_estimate
