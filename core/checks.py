"""Validation of numbers and arrays handed to the core by callers.

Each check returns the value in the type the core computes with, or raises an error
from :mod:`.errors` that names the parameter -- never numpy's own ``ValueError`` about
"inhomogeneous shapes" or "invalid literal for int()", which tell a user nothing.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import InvalidParameterError, PathError


def whole_number(value: object, name: str, minimum: int, maximum: int | None = None) -> int:
    """``value`` as an ``int`` in ``[minimum, maximum]``; 2.0 passes, 2.5 and "2" do not."""
    ok = isinstance(value, (int, np.integer, float, np.floating)) and not isinstance(value, bool)
    if ok and isinstance(value, (float, np.floating)):
        ok = bool(np.isfinite(value)) and float(value).is_integer()
    if ok and isinstance(value, (int, np.integer, float, np.floating)):
        number = int(value)
        if number >= minimum and (maximum is None or number <= maximum):
            return number
    bounds = f"at least {minimum}" if maximum is None else f"from {minimum} to {maximum}"
    raise InvalidParameterError(f"`{name}` must be a whole number {bounds}, got {value!r}.", name)


def float_array(value: ArrayLike, name: str, error: type = PathError) -> NDArray[np.float64]:
    """``value`` as a float64 array, or ``error`` naming ``name`` when it is not numbers
    (strings, ``None`` inside, rows of different lengths)."""
    try:
        return np.array(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise error(f"`{name}` must be numbers in a regular array, got {_brief(value)}.", name) from None


def parameters(value: ArrayLike, name: str) -> NDArray[np.float64]:
    """Curve parameters or arc lengths as a float64 array; NaN is refused (it would
    index out of range deep inside), infinities are left for the caller to clamp."""
    a = np.asarray(float_array(value, name, InvalidParameterError), dtype=np.float64)
    if np.isnan(a).any():
        where = "" if a.ndim == 0 else f" (at index {int(np.flatnonzero(np.isnan(a.ravel()))[0])})"
        raise InvalidParameterError(f"`{name}` is NaN{where}; a parameter must be a number.", name)
    return a


def _brief(value: object) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."
