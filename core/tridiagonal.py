"""Tridiagonal linear systems, by the Thomas algorithm (the spline families' slopes).

Natural cubic splines -- of paths through points and of key values in time -- give
their slopes or second derivatives by a tridiagonal system whose matrix is diagonally
dominant, so elimination without pivoting is stable and takes O(n).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray


def solve_tridiagonal(
    lower: Sequence[float] | ArrayLike, diag: Sequence[float] | ArrayLike, upper: Sequence[float] | ArrayLike,
    rhs: ArrayLike,
) -> NDArray[np.float64]:
    """``x`` with ``lower[i] x[i-1] + diag[i] x[i] + upper[i] x[i+1] = rhs[i]``.

    Parameters
    ----------
    lower, diag, upper : sequence of float, length n
        The three diagonals (``lower[0]`` and ``upper[n-1]`` are not used).
    rhs : array_like, shape (n,) or (n, k)
        One or several right-hand sides (columns).

    Returns
    -------
    ndarray, shape of ``rhs``

    Only for diagonally dominant matrices (no pivoting); the callers' are.
    """
    lo, di, up = (np.asarray(x, dtype=np.float64) for x in (lower, diag, upper))
    r = np.asarray(rhs, dtype=np.float64)
    n = len(di)
    c = np.zeros(n)
    d = np.zeros_like(r)
    c[0] = up[0] / di[0] if n > 1 else 0.0
    d[0] = r[0] / di[0]
    for i in range(1, n):
        denom = di[i] - lo[i] * c[i - 1]
        c[i] = up[i] / denom if i < n - 1 else 0.0
        d[i] = (r[i] - lo[i] * d[i - 1]) / denom
    x = np.empty_like(r)
    x[-1] = d[-1]
    for i in range(n - 2, -1, -1):
        x[i] = d[i] - c[i] * x[i + 1]
    return x


__all__ = ["solve_tridiagonal"]
