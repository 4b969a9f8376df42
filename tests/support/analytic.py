"""Curves with closed-form geometry, as :class:`~pathglide.core.path.Path` objects, for tests.

Every quantity here is written out by hand from the curve's formula (no Pathglide
numerics): positions and derivatives, arc length, Frenet frame, curvature, torsion and
the rotation-minimising frame of a helix; circles (a helix with zero pitch); an S-curve
made of two half circles that turn opposite ways.

The helix of radius ``a`` and pitch ``b`` (per radian) is

    P(θ) = (a cos θ, a sin θ, b θ),   θ = 2π u,  u in [0, turns]  (one piece per turn)

with ``c = sqrt(a² + b²)``, arc length ``s = c θ``, curvature ``κ = a / c²``, torsion
``τ = b / c²`` and

    T = (-a sin θ, a cos θ, b) / c,   N = (-cos θ, -sin θ, 0),   B = (b sin θ, -b cos θ, a) / c.

A rotation-minimising vector is ``r(s) = cos φ N + sin φ B`` with ``φ = φ0 - τ s``
(``r' = -κ cos φ T + (-φ' - τ)(sin φ N - cos φ B)`` is along ``T`` exactly when
``φ' = -τ``).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pathglide.core.paths.path import Path

Array = NDArray[np.float64]


class _Affine(Path):
    """A path with closed-form local geometry, placed by an affine map (x -> M x + o)."""

    def __init__(self, matrix: ArrayLike | None = None) -> None:
        m = np.eye(4) if matrix is None else np.asarray(matrix, dtype=np.float64)
        self._m = m

    def _local(self, u: Array, n: int) -> Array:  # pragma: no cover - abstract
        raise NotImplementedError

    def _u(self, u: ArrayLike) -> Array:
        return np.clip(np.asarray(u, dtype=np.float64), 0.0, float(self.n_segments))

    def evaluate(self, u: ArrayLike, n: int = 0) -> Array:
        local = self._local(self._u(u), n)
        out = local @ self._m[:3, :3].T
        if n == 0:
            out = out + self._m[:3, 3]
        return out


class Helix(_Affine):
    """``(a cos θ, a sin θ, b θ)``, ``θ = 2π u`` (counter-clockwise seen from +Z)."""

    def __init__(self, a: float = 2.0, b: float = 0.5, turns: int = 3, cyclic: bool = False,
                 matrix: ArrayLike | None = None) -> None:
        super().__init__(matrix)
        self.a, self.b, self.turns = float(a), float(b), int(turns)
        self._cyclic = bool(cyclic)

    @property
    def n_segments(self) -> int:
        return self.turns

    @property
    def cyclic(self) -> bool:
        return self._cyclic

    def transformed(self, matrix: ArrayLike) -> Helix:
        return Helix(self.a, self.b, self.turns, self._cyclic, np.asarray(matrix, float) @ self._m)

    def _local(self, u: Array, n: int) -> Array:
        w = 2.0 * math.pi
        th = w * u
        a, b = self.a, self.b
        k = w**n
        # d^n/dθ^n of (cos, sin) is (cos, sin)(θ + nπ/2).
        x = a * np.cos(th + n * math.pi / 2)
        y = a * np.sin(th + n * math.pi / 2)
        z = {0: b * th, 1: np.full_like(th, b * w)}.get(n, np.zeros_like(th))
        if n == 0:
            return np.stack([x, y, z], axis=-1)
        return np.stack([k * x, k * y, z], axis=-1)

    # ---------------------------------------------------------- closed forms (local)
    @property
    def c(self) -> float:
        return math.hypot(self.a, self.b)

    @property
    def length(self) -> float:
        return 2.0 * math.pi * self.turns * self.c

    @property
    def curvature(self) -> float:
        return self.a / self.c**2

    @property
    def torsion(self) -> float:
        return self.b / self.c**2

    def theta_of_s(self, s: ArrayLike) -> Array:
        return np.asarray(s, dtype=np.float64) / self.c

    def frenet(self, s: ArrayLike) -> tuple[Array, Array, Array]:
        """(T, N, B), each (F, 3), at arc lengths s (untransformed helix)."""
        th = self.theta_of_s(s)
        a, b, c = self.a, self.b, self.c
        t = np.stack([-a * np.sin(th), a * np.cos(th), np.full_like(th, b)], -1) / c
        nn = np.stack([-np.cos(th), -np.sin(th), np.zeros_like(th)], -1)
        bb = np.stack([b * np.sin(th), -b * np.cos(th), np.full_like(th, a)], -1) / c
        return t, nn, bb

    def rmf(self, s: ArrayLike, phi0: float) -> Array:
        """``cos φ N + sin φ B`` with ``φ = phi0 - τ s``, shape (F, 3)."""
        _, nn, bb = self.frenet(s)
        phi = phi0 - self.torsion * np.asarray(s, dtype=np.float64)
        return np.cos(phi)[:, None] * nn + np.sin(phi)[:, None] * bb


def circle(radius: float = 10.0, centre: ArrayLike = (0.0, 0.0, 0.0)) -> Helix:
    """A closed horizontal circle, counter-clockwise seen from +Z, starting at (R, 0, 0)."""
    m = np.eye(4)
    m[:3, 3] = centre
    return Helix(radius, 0.0, 1, cyclic=True, matrix=m)


class SCurve(_Affine):
    """Two half circles of radius R in the plane z = 0 that turn opposite ways.

    Piece 0 turns left (counter-clockwise) about (0, 0) from (0, -R) to (0, R); piece 1
    turns right (clockwise) about (0, 2R) from (0, R) to (0, 3R).  Tangent-continuous,
    the curvature vector jumps from (0, 0) to (0, 2R) at the joint ``u = 1``,
    ``s = πR``; the binormal goes from +Z to -Z there.
    """

    def __init__(self, radius: float = 5.0, matrix: ArrayLike | None = None) -> None:
        super().__init__(matrix)
        self.radius = float(radius)

    @property
    def n_segments(self) -> int:
        return 2

    @property
    def cyclic(self) -> bool:
        return False

    def transformed(self, matrix: ArrayLike) -> SCurve:
        return SCurve(self.radius, np.asarray(matrix, float) @ self._m)

    @property
    def length(self) -> float:
        return 2.0 * math.pi * self.radius

    def _local(self, u: Array, n: int) -> Array:
        r = self.radius
        seg = np.minimum(np.floor(u), 1.0)
        t = u - seg
        first = seg == 0
        # Piece 0: φ = -π/2 + π t about (0, 0); piece 1: φ = -π/2 - π t about (0, 2R).
        sign = np.where(first, 1.0, -1.0)
        phi = -math.pi / 2 + sign * math.pi * t
        rate = sign * math.pi
        x = r * np.cos(phi + n * math.pi / 2) * rate**n
        y = r * np.sin(phi + n * math.pi / 2) * rate**n
        if n == 0:
            y = y + np.where(first, 0.0, 2.0 * r)
        return np.stack([x, y, np.zeros_like(x)], axis=-1)
