"""Argument checks shared by the rotation modules (candidates for :mod:`..checks`).

Each check returns the value as the float64 array the code computes with, or raises
an :class:`~..errors.InvalidParameterError` whose message names the argument and says
what was expected -- never numpy's own ``ValueError``, ``IndexError`` or a silent NaN.

* :func:`real_array` -- numbers (ints and floats of any width, converted to float64),
  in a regular array, of the expected trailing shape, finite unless told otherwise.
  Booleans, complex numbers, strings, ``None`` and ragged lists are refused.
* :func:`broadcast_shape` -- the common leading shape of several arrays, or an error
  naming the ones that do not broadcast.
* :func:`index_text` -- " at index (i, j)" of the first True entry of a mask.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from ..errors import InvalidParameterError

Array = NDArray[np.float64]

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


def _from_objects(a: NDArray[np.object_], value: object, name: str) -> Array:
    """An object array (Python ints too large for int64, Fractions, mpmath numbers...)
    as float64, or an error: strings, booleans, ``None`` and complex are not numbers."""
    out = np.empty(a.shape, dtype=np.float64)
    flat = out.reshape(-1)
    for i, x in enumerate(a.reshape(-1)):
        if isinstance(x, (str, bytes, bool, np.bool_)) or x is None:
            raise InvalidParameterError(f"`{name}` must be real numbers, got {_brief(x)} in {_brief(value)}.", name)
        try:
            flat[i] = float(x)
        except (TypeError, ValueError, OverflowError):
            raise InvalidParameterError(f"`{name}` must be real numbers, got {_brief(x)} in {_brief(value)}.", name) from None
    return out


def real_array(
    value: object,
    name: str,
    trailing: tuple[int, ...] = (),
    expected: str | None = None,
    ndim: int | None = None,
    finite: bool = True,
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
            raise InvalidParameterError(
                f"`{name}` must be numbers in a regular array, got {_brief(value)}.", name
            ) from None
    kind = a.dtype.kind
    if kind in _NUMERIC_KINDS:
        out: Array = a.astype(np.float64, copy=False)
    elif kind == "O":
        out = _from_objects(a, value, name)  # type: ignore[arg-type]
    else:
        what = {"b": "booleans", "c": "complex numbers", "U": "strings", "S": "bytes"}.get(kind, f"{a.dtype} values")
        raise InvalidParameterError(f"`{name}` must be real numbers, got {what}: {_brief(value)}.", name)
    shape_ok = out.shape[out.ndim - len(trailing):] == trailing if out.ndim >= len(trailing) else False
    if ndim is not None:
        shape_ok = shape_ok and out.ndim == ndim
    if not shape_ok:
        want = expected if expected is not None else "(" + ", ".join(["..."] + [str(n) for n in trailing]) + ")"
        raise InvalidParameterError(f"`{name}` must have shape {want}, got {out.shape}.", name)
    if finite and out.size:
        if not np.isfinite(out).all():
            raise InvalidParameterError(
                f"`{name}` has a non-finite value{index_text(~np.isfinite(out))}; it must be finite numbers.", name
            )
    return out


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
