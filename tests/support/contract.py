"""The harness of the "no raw exception, no silent NaN" contract tests of the public core
(``tests/core/*/test_*_contract.py``, issue #19).

Every call is made through :func:`outcome`: it returns ``(result, None)`` or ``(None,
error)`` for a :class:`~pathglide.core.errors.PathglideError`; anything else raised --
numpy's ``ValueError``/``IndexError``/``TypeError``, a ``MemoryError``, a
``RuntimeWarning`` (made an error here) -- fails the test.  :func:`accepted` then
checks that every number reachable from the result is finite; :func:`refused` that an
error names the argument at fault (``parameter`` and backticks in the message).

Values: :func:`dress` hands a valid float64 array over as float64, float32, ints or
nested lists (when that is exact enough); :func:`spoil` corrupts one (NaN, infinity,
strings, booleans, complex numbers, ``None`` inside, ragged rows, the wrong shape,
nothing at all, a huge magnitude); :data:`BAD_SCALARS` are what a scalar option must
refuse.  Positions come at scales 1e-6 .. 1e6 and offsets up to 1e7 (:func:`placed`).
"""

from __future__ import annotations

import dataclasses
import math
import re
import warnings

import numpy as np
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st
from strategies import examples

from pathglide.core.errors import PathglideError

#: Every example must finish in this time (hypothesis fails a slower one, after
#: re-running it to be sure): bounded time is part of the contract.
DEADLINE_MS = 2000


def contract_settings(n: int):
    """Hypothesis settings for a contract test of ``n`` examples (ci profile)."""
    return settings(max_examples=examples(n), deadline=DEADLINE_MS, suppress_health_check=[HealthCheck.too_slow])


# ------------------------------------------------------------------ the three verdicts
def outcome(fn, *args, **kwargs):
    """``(result, None)`` or ``(None, error)`` for a PathglideError; anything else
    raised (warnings included, made errors here) fails the test."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            return fn(*args, **kwargs), None
        except PathglideError as error:
            return None, error


def names_parameter(error) -> bool:
    """The message names the error's parameter: in backticks, or as the word a
    registry's messages use (``Unknown timing 'warp'``)."""
    text, name = str(error), error.parameter
    return name is not None and (f"`{name}`" in text or re.search(rf"\b{re.escape(name)}\b", text) is not None)


def refused(error, names):
    """The error exists, and names one of ``names`` as its parameter and in its message."""
    names = {names} if isinstance(names, str) else set(names)
    assert error is not None, f"a corrupted {sorted(names)} was accepted"
    assert error.parameter in names, (error.parameter, sorted(names), str(error))
    assert names_parameter(error), str(error)
    return error


def finite_everywhere(value, where="result", depth=0):
    """Every float reachable from ``value`` (arrays, numbers, tuples, lists, dicts,
    dataclasses, Pathglide objects' attributes) is finite."""
    if depth > 4 or value is None or isinstance(value, (str, bytes, bool, type)):
        return
    if isinstance(value, np.ndarray):
        if value.dtype.kind in "fc":
            assert np.isfinite(value).all(), f"a non-finite value in {where}{_first_bad(value)}"
        return
    if isinstance(value, (float, np.floating)):
        assert math.isfinite(value), f"{where} is {value}"
        return
    if isinstance(value, (int, np.integer)):
        return
    if isinstance(value, (tuple, list)):
        for i, part in enumerate(value):
            finite_everywhere(part, f"{where}[{i}]", depth + 1)
        return
    if isinstance(value, dict):
        for key, part in value.items():
            finite_everywhere(part, f"{where}[{key!r}]", depth + 1)
        return
    if dataclasses.is_dataclass(value):
        for field in dataclasses.fields(value):
            finite_everywhere(getattr(value, field.name), f"{where}.{field.name}", depth + 1)
        return
    if type(value).__module__.startswith("pathglide.") and hasattr(value, "__dict__"):
        for key, part in vars(value).items():
            finite_everywhere(part, f"{where}.{key}", depth + 1)


def _first_bad(a):
    where = np.argwhere(~np.isfinite(a))
    return f" at {tuple(int(i) for i in where[0])}" if len(where) and a.ndim else ""


def accepted(result, error, where="result"):
    """Valid arguments gave a result, and every number in it is finite."""
    assert error is None, f"valid arguments refused: {error}"
    finite_everywhere(result, where)
    return result


def judged(result, error, where="result"):
    """Arguments that may or may not be valid: a finite result or a named error."""
    if error is None:
        finite_everywhere(result, where)
    else:
        assert error.parameter is None or names_parameter(error), str(error)
    return result


# ------------------------------------------------------------------ values
seeds = st.integers(0, 2**32 - 1)


def as_float(x):
    return np.asarray(x, dtype=np.float64)


def dress(draw, a, allow_int=True):
    """The float64 array ``a`` as float64, float32, ints or nested lists (when exact enough:
    float32 and ints only where they keep the value to 1e-6 of its size)."""
    a = np.asarray(a, dtype=np.float64)
    kinds = ["float64"] if a.size == 0 and a.ndim > 1 else ["float64", "list"]  # [[]] would lose the shape
    if a.size and np.abs(a).max() < 1e30:
        columns = a.reshape(-1, a.shape[-1]) if a.ndim else a.reshape(1, 1)
        spreads = np.ptp(columns, axis=0)
        spread = float(spreads[spreads > 0].min()) if (spreads > 0).any() else float(np.abs(a).max()) or 1.0
        if np.abs(a.astype(np.float32) - a).max() <= 1e-6 * spread:  # float32 keeps the points apart
            kinds.append("float32")
    if allow_int and a.size and np.abs(a).max() < 1e15 and np.array_equal(np.rint(a), a):
        kinds.append("int")
    kind = draw(st.sampled_from(kinds))
    if kind == "float32":
        return a.astype(np.float32)
    if kind == "int":
        return a.astype(np.int64)
    if kind == "list":
        return a.tolist()
    return a


#: The ways an array argument is spoiled.
SPOILS = ("nan", "inf", "string", "bool", "complex", "none", "ragged", "shape", "empty", "object-text", "huge")


def spoil(draw, value, options=SPOILS):
    """``value`` (a valid numeric array, at least 1-d) spoiled one way among ``options``;
    returns ``(spoiled, how)``."""
    a = as_float(value).copy()
    how = draw(st.sampled_from(options))
    if a.size == 0 and how in ("nan", "inf", "none", "huge", "object-text"):
        how = "string"
    index = tuple(int(draw(st.integers(0, n - 1))) for n in a.shape) if a.size else ()
    if how in ("nan", "inf", "huge"):
        a[index] = {"nan": np.nan, "inf": draw(st.sampled_from([np.inf, -np.inf])), "huge": 1e300}[how]
        return a, how
    if how == "string":
        return a.astype(str), how
    if how == "bool":
        return a != 0, how
    if how == "complex":
        return a + 1j, how
    if how in ("none", "object-text"):
        o = a.astype(object)
        o[index] = None if how == "none" else "1"
        return o, how
    if how == "ragged":
        rows = np.atleast_2d(a).reshape(-1, a.shape[-1] if a.ndim else 1).tolist()
        return rows + [rows[0] + [1.0]], how
    if how == "shape":
        if a.ndim == 0:
            return a[None, None], how
        return (a[..., :-1] if a.shape[-1] > 1 and draw(st.booleans()) else np.concatenate([a, a[..., :1]], axis=-1)), how
    if how == "empty":
        return np.zeros((0,) + a.shape[1:]), how
    raise AssertionError(how)  # pragma: no cover


#: Scalars no numeric option accepts.
BAD_SCALARS = (math.nan, math.inf, -math.inf, "1", True, None, [1.0], 1j, np.array([1.0, 2.0]))


def bad_scalar():
    return st.sampled_from(BAD_SCALARS)


#: Scales and offsets of positions: a millimetre a thousand kilometres out, a continent.
SCALES = (1.0, 1e-6, 1e-3, 1e3, 1e6)
OFFSETS = (0.0, 1.0, 1e3, 1e6, 1e7, -1e7)


@st.composite
def placements(draw):
    """``(scale, offset vector)``: where a random curve is put."""
    scale = draw(st.sampled_from(SCALES))
    offset = draw(st.sampled_from(OFFSETS))
    direction = draw(st.sampled_from([(1.0, 1.0, 1.0), (1.0, 0.0, 0.0), (0.3, -0.7, 1.0)]))
    return scale, offset * np.asarray(direction)


def walk(rng, n, step=(0.3, 3.0)):
    """``n`` points of a random walk with steps of length ``step``, shape (n, 3), from 0."""
    d = rng.normal(size=(max(n - 1, 0), 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    d *= rng.uniform(*step, size=(len(d), 1))
    return np.vstack([np.zeros((1, 3)), np.cumsum(d, axis=0)])
