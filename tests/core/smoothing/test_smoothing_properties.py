"""Properties of smoothing (hypothesis): every method and end rule keeps straight lines
straight and commutes with translation.  Strategies: ``tests/support/strategies.py``."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from strategies import examples, seeds, unit

from pathglide.core.errors import InvalidParameterError
from pathglide.core.smoothing import smooth_points

#: Every smoothing method with every end rule it has (None: the method has no choice).
SMOOTHING_RULES = [("average", None), ("bspline", None)] + [("cubic", e) for e in ("keep", "extrapolate", "follow")] + [
    (m, e) for m in ("box", "tent", "gaussian") for e in ("clamp", "reflect", "extrapolate")
]


@st.composite
def smoothing_text(draw, method, ends):
    """The options text of ``method`` with ``ends`` and random parameters."""
    passes = draw(st.integers(1, 3))
    if method == "average":
        return f"average:passes={passes}"
    if method == "cubic":
        return f"cubic:passes={passes},ends={ends}"
    if method == "bspline":
        degree = draw(st.integers(1, 4))
        return f"bspline:degree={degree},points={draw(st.integers(degree + 1, degree + 4))}"
    return f"{method}:passes={passes},width={draw(st.floats(0.3, 4.0)):.4g},ends={ends}"


@pytest.mark.parametrize("method, ends", SMOOTHING_RULES)
@settings(max_examples=examples(8))
@given(data=st.data(), closed=st.booleans(), offsets=st.lists(st.floats(-50, 50), min_size=10, max_size=30), seed=seeds)
def test_smoothing_keeps_straight_lines_straight(method, ends, data, closed, offsets, seed):
    """Every method and end rule: points on a line stay on it; evenly spaced ones on an open line stay put (where the rule is exact for lines)."""
    text = data.draw(smoothing_text(method, ends))
    keeps_linear = ends in (None, "keep", "extrapolate", "follow")  # clamp and reflect bend the ends of a line
    rng = np.random.default_rng(seed)
    direction = unit(rng.normal(size=3))
    base = rng.normal(size=3) * 10
    x = np.array(offsets)
    assume(np.ptp(x) > 1.0)
    if text.startswith("bspline"):
        assume(len(np.unique(x)) > int(text.rsplit("=", 1)[1]) + 1)
    p = base + x[:, None] * direction
    try:
        out = smooth_points(p, text, closed=closed).points - base
    except InvalidParameterError as exc:
        # bspline: a knot span with no data (points bunched up) is refused by name, not fitted
        assume(not (method == "bspline" and exc.parameter == "points"))
        raise
    off_line = out - (out @ direction)[:, None] * direction
    assert np.abs(off_line).max() <= 1e-9 * (1 + np.abs(x).max())
    if keeps_linear and not closed:
        even = base + np.linspace(-20.0, 35.0, len(x))[:, None] * direction
        np.testing.assert_allclose(smooth_points(even, text).points, even, atol=1e-9 * 50)


@pytest.mark.parametrize("method, ends", SMOOTHING_RULES)
@settings(max_examples=examples(6))
@given(data=st.data(), closed=st.booleans(), n=st.integers(12, 40), seed=seeds)
def test_smoothing_is_translation_equivariant(method, ends, data, closed, n, seed):
    """Every method and end rule, open or closed: smooth(p + c) = smooth(p) + c."""
    text = data.draw(smoothing_text(method, ends))
    rng = np.random.default_rng(seed)
    p = np.cumsum(rng.normal(size=(n, 3)), axis=0)
    c = rng.normal(size=3) * 100
    a = smooth_points(p, text, closed=closed).points + c
    b = smooth_points(p + c, text, closed=closed).points
    np.testing.assert_allclose(a, b, atol=1e-9 * (1 + np.abs(p + c).max()))
