"""Validation of numbers and arrays handed to the core by callers: the one set of checks.

Each check returns the value in the type the core computes with, or raises an error
from :mod:`.errors` (an :class:`~.errors.InvalidParameterError` unless told otherwise)
whose message names the argument in backticks and whose ``parameter`` is its name --
never numpy's own ``ValueError`` about "inhomogeneous shapes", "invalid literal for
int()", an ``IndexError``, a ``RuntimeWarning`` or a silent NaN.

Arrays:

* :func:`real_array` -- numbers (ints and floats of any width, converted to float64),
  in a regular array, of the expected trailing shape, finite unless told otherwise.
  Booleans, complex numbers, strings, ``None`` and ragged lists are refused.  A
  float64 array is not copied, and finiteness costs one sum in the common case.
* :func:`float_array` -- the same, NaN and infinities allowed (the caller judges them).
* :func:`parameters` -- curve parameters or arc lengths: NaN refused, infinities left
  for the caller to clamp.
* :func:`points` -- positions, shape (n, 3), finite and no larger than
  :data:`MAX_COORDINATE`.
* :func:`broadcast_shape` -- the common leading shape of several arrays, or an error
  naming the ones that do not broadcast.
* :func:`index_text` -- " at index (i, j)" of the first True entry of a mask.

Scalars:

* :func:`whole_number` -- an ``int`` in a range (2.0 passes, 2.5, ``True`` and "2" do not);
* :func:`real_number` -- a finite ``float`` (ints converted; booleans, strings refused);
* :func:`flag` -- ``True`` or ``False`` (numpy's booleans too; not 0, 1 or "no");
* :func:`one_of` -- one of a few names (anything else, lists included, refused).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import InvalidParameterError, PathError

Array = NDArray[np.float64]

#: Largest coordinate a position may have, scene units: beyond anything Blender holds
#: (its coordinates are single precision, at most 3.4e38), and small enough that the
#: fourth powers of lengths that curvature takes (``|P'|**4``) cannot overflow.
MAX_COORDINATE = 1e40

#: dtype kinds converted to float64 without a word: signed and unsigned ints, floats.
_NUMERIC_KINDS = "iuf"


def index_text(mask: NDArray[np.bool_]) -> str:
    """``" at index (i, j)"`` of the first True entry of ``mask`` ("" for a 0-d mask)."""
    where = np.argwhere(mask)
    if where.size == 0 or mask.ndim == 0:
        return ""
    return f" at index {tuple(int(i) for i in where[0])}"


def _brief(value: object) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _not_numbers(name: str, what: str, error: type[Exception]) -> Exception:
    return error(f"`{name}` must be numbers (real numbers: ints or floats), got {what}.", name)


def _from_objects(a: NDArray[np.object_], value: object, name: str, error: type[Exception]) -> Array:
    """An object array (Python ints too large for int64, Fractions, mpmath numbers...)
    as float64, or an error: strings, booleans, ``None`` and complex are not numbers."""
    out = np.empty(a.shape, dtype=np.float64)
    flat = out.reshape(-1)
    for i, x in enumerate(a.reshape(-1)):
        if isinstance(x, (str, bytes, bool, np.bool_, complex, np.complexfloating)) or x is None:
            raise _not_numbers(name, f"{_brief(x)} in {_brief(value)}", error)
        try:
            flat[i] = float(x)
        except (TypeError, ValueError, OverflowError):
            raise _not_numbers(name, f"{_brief(x)} in {_brief(value)}", error) from None
    return out


def all_finite(a: Array) -> bool:
    """Whether every entry of a float64 array is finite -- one sum in the common case
    (NaN and infinities always reach the sum; only an overflowing sum of finite
    values needs the entry-by-entry test)."""
    if a.size == 0:
        return True
    with np.errstate(over="ignore", invalid="ignore"):
        total = np.add.reduce(a, axis=None)
    return bool(np.isfinite(total)) or bool(np.isfinite(a).all())


def real_array(
    value: object,
    name: str,
    trailing: tuple[int, ...] = (),
    expected: str | None = None,
    ndim: int | None = None,
    finite: bool = True,
    error: type[Exception] = InvalidParameterError,
) -> Array:
    """``value`` as a float64 array, checked.

    Parameters
    ----------
    value : array_like
        Ints or floats of any width (converted), in a regular array.
    name : str
        The argument's name, for the message and the error's ``parameter``.
    trailing : tuple of int
        Required last dimensions, e.g. ``(4,)`` for quaternions, ``(3, 3)`` for
        matrices; ``()`` accepts any shape.
    expected : str, optional
        The shape as the message should say it, e.g. ``"(..., 4) (w, x, y, z)"``;
        by default ``(..., *trailing)``.
    ndim : int, optional
        Required number of dimensions in all (``trailing`` included).
    finite : bool
        Refuse NaN and infinities (naming the index of the first one).
    error : type
        The error raised (a :class:`~.errors.PathglideError` taking the message and
        the parameter): :class:`~.errors.InvalidParameterError` by default,
        :class:`~.errors.PathError` for a path's points.

    Raises
    ------
    InvalidParameterError
        Not numbers (strings, booleans, complex, ``None``, ragged rows), the wrong
        shape, or a non-finite entry; the message names ``name``.
    """
    if isinstance(value, np.ndarray):
        a: NDArray[np.generic] = value
    else:
        try:
            a = np.asarray(value)
        except (TypeError, ValueError):
            raise error(f"`{name}` must be numbers in a regular array, got {_brief(value)}.", name) from None
    kind = a.dtype.kind
    if kind in _NUMERIC_KINDS:
        out: Array = a.astype(np.float64, copy=False)
    elif kind == "O":
        out = _from_objects(a, value, name, error)  # type: ignore[arg-type]
    else:
        what = {"b": "booleans", "c": "complex numbers", "U": "strings", "S": "bytes"}.get(kind, f"{a.dtype} values")
        raise _not_numbers(name, f"{what}: {_brief(value)}", error)
    shape_ok = out.shape[out.ndim - len(trailing):] == trailing if out.ndim >= len(trailing) else False
    if ndim is not None:
        shape_ok = shape_ok and out.ndim == ndim
    if not shape_ok:
        want = expected if expected is not None else "(" + ", ".join(["..."] + [str(n) for n in trailing]) + ")"
        raise error(f"`{name}` must have shape {want}, got {out.shape}.", name)
    if finite and not all_finite(out):
        raise error(f"`{name}` has a non-finite value{index_text(~np.isfinite(out))}; it must be finite numbers.", name)
    return out


def float_array(value: ArrayLike, name: str, error: type[Exception] = PathError) -> Array:
    """``value`` as a float64 array of any shape, or ``error`` naming ``name`` when it is
    not real numbers (strings, booleans, ``None`` inside, rows of different lengths);
    NaN and infinities are the caller's to judge.  :func:`real_array` with
    ``finite=False``."""
    return real_array(value, name, finite=False, error=error)


def parameters(value: ArrayLike, name: str) -> Array:
    """Curve parameters or arc lengths as a float64 array; NaN is refused (it would
    index out of range deep inside), infinities are left for the caller to clamp."""
    a = real_array(value, name, finite=False)
    if a.size and not all_finite(a) and np.isnan(a).any():
        where = "" if a.ndim == 0 else f" (at index {int(np.flatnonzero(np.isnan(a.ravel()))[0])})"
        raise InvalidParameterError(f"`{name}` is NaN{where}; a parameter must be a number.", name)
    return a


def points(
    value: ArrayLike, name: str = "points", minimum: int = 0, error: type[Exception] = PathError
) -> Array:
    """Positions as a float64 array of shape (n, 3), ``n >= minimum``: finite, and no
    coordinate beyond :data:`MAX_COORDINATE` (the first offending point named)."""
    p = real_array(value, name, (3,), "(n, 3)", ndim=2, finite=False, error=error)
    if len(p) < minimum:
        raise error(f"`{name}` needs at least {minimum} points, got {len(p)}.", name)
    if p.size and not (all_finite(p) and max(p.max(), -p.min()) <= MAX_COORDINATE):
        bad = ~np.isfinite(p).all(axis=1)
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            raise error(f"Point {i} of `{name}` is not finite (NaN or inf): {p[i].tolist()}.", name)
        i = int(np.flatnonzero((np.abs(p) > MAX_COORDINATE).any(axis=1))[0])
        raise error(
            f"Point {i} of `{name}` is {float(np.abs(p[i]).max()):.3g} from the origin; coordinates must be at most "
            f"{MAX_COORDINATE:g} in size.",
            name,
        )
    return p


def broadcast_shape(shapes: Sequence[tuple[str, tuple[int, ...]]]) -> tuple[int, ...]:
    """The broadcast of ``(name, shape)`` pairs, or an error naming the arguments.

    The shapes are the *leading* shapes (a quaternion's ``(..., 4)`` without its 4).
    """
    try:
        return tuple(np.broadcast_shapes(*(s for _, s in shapes)))
    except ValueError:
        pass
    # Name the first pair that does not broadcast with everything before it.
    so_far: tuple[int, ...] = ()
    first = shapes[0][0]
    for arg, shape in shapes:
        try:
            so_far = tuple(np.broadcast_shapes(so_far, shape))
        except ValueError:
            listed = ", ".join(f"`{n}` {s}" for n, s in shapes)
            raise InvalidParameterError(
                f"`{arg}` does not broadcast against `{first}`: leading shapes {listed} (the last axis of a "
                "quaternion or vector excluded) must be equal or 1 where they differ.",
                arg,
            ) from None
    raise AssertionError("unreachable")  # pragma: no cover


# ------------------------------------------------------------------ scalars
def whole_number(value: object, name: str, minimum: int, maximum: int | None = None) -> int:
    """``value`` as an ``int`` in ``[minimum, maximum]``; 2.0 passes, 2.5 and "2" do not."""
    ok = isinstance(value, (int, np.integer, float, np.floating)) and not isinstance(value, (bool, np.bool_))
    if ok and isinstance(value, (float, np.floating)):
        ok = bool(np.isfinite(value)) and float(value).is_integer()
    if ok and isinstance(value, (int, np.integer, float, np.floating)):
        number = int(value)
        if number >= minimum and (maximum is None or number <= maximum):
            return number
    bounds = f"at least {minimum}" if maximum is None else f"from {minimum} to {maximum}"
    raise InvalidParameterError(f"`{name}` must be a whole number {bounds}, got {_brief(value)}.", name)


def real_number(value: object, name: str, error: type[Exception] = InvalidParameterError) -> float:
    """``value`` as a finite ``float``: ints and floats of any width pass; booleans,
    strings, ``None``, arrays, NaN and infinities do not."""
    if isinstance(value, (int, np.integer, float, np.floating)) and not isinstance(value, (bool, np.bool_)):
        try:
            number = float(value)
        except OverflowError:  # a Python int beyond float
            number = math.inf
        if math.isfinite(number):
            return number
    raise error(f"`{name}` must be a finite number, got {_brief(value)}.", name)


def nonnegative(value: object, name: str, what: str = "") -> float:
    """``value`` as a finite ``float`` >= 0 (a length: a clearance, a radius), else an
    :class:`InvalidParameterError` naming ``name`` (and ``what`` it is, if given)."""
    number = real_number(value, name)
    if number < 0:
        raise InvalidParameterError(f"`{name}`{f' ({what})' if what else ''} must be >= 0, got {number}.", name)
    return number


def flag(value: object, name: str) -> bool:
    """``value`` as a ``bool``: ``True``/``False`` (numpy's too); anything else, even 0,
    1 or the text "no", is refused rather than read by its truth."""
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    raise InvalidParameterError(f"`{name}` must be True or False, got {_brief(value)}.", name)


def one_of(value: object, name: str, choices: Iterable[str]) -> str:
    """``value`` if it is one of ``choices`` (names, compared exactly), else an error
    listing them; a value that is not text (a list, a number) is refused the same way."""
    options = tuple(choices)
    if isinstance(value, str) and value in options:
        return value
    raise InvalidParameterError(f"`{name}` must be one of {', '.join(options)}, got {_brief(value)}.", name)
