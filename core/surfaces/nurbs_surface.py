"""A NURBS surface P(u, v), exactly as Blender defines it (legacy Surface objects).

The surface is the tensor product of two NURBS bases, each with the knot vector Blender
builds for its direction (:func:`..paths.nurbs.blender_knots`: order, cyclic, endpoint
and Bézier options per direction), over the drawn range of each::

    P(u, v) = sum_ij N_i(u) M_j(v) w_ij P_ij / sum_ij N_i(u) M_j(v) w_ij

Control points come as Blender stores them in ``spline.points``: u varies fastest
(index ``j * point_count_u + i``), each ``co`` is (x, y, z, w).  Parameters of the
public methods are normalised: u and v run over [0, 1] across the drawn surface.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import flag, real_array, whole_number
from ..errors import PathError
from ..paths.nurbs import blender_knots, check_blender_nurbs
from .mesh import TriangleMesh

Array = NDArray[np.float64]


def _basis(knots: Array, degree: int, x: Array, n: int) -> tuple[Array, Array]:
    """B-spline basis functions and their first derivatives at knot parameters ``x``
    (m,): two arrays of shape (m, n) (Cox--de Boor recursion, all points at once)."""
    t = knots
    m = len(x)
    # Degree 0: the span holding x (the last non-empty span is closed at its right end).
    spans = len(t) - 1
    b = np.zeros((m, spans))
    idx = np.clip(np.searchsorted(t, x, side="right") - 1, 0, spans - 1)
    last = np.flatnonzero(t[1:] > t[:-1]).max()
    idx = np.where(x >= t[last + 1], last, idx)
    # Skip empty spans to the left (repeated knots).
    b[np.arange(m), idx] = 1.0
    db = np.zeros_like(b)
    for p in range(1, degree + 1):
        k = spans - p
        left_den = t[p:p + k] - t[:k]
        right_den = t[p + 1:p + 1 + k] - t[1:1 + k]
        with np.errstate(divide="ignore", invalid="ignore"):
            a = np.where(left_den > 0, (x[:, None] - t[:k]) / left_den, 0.0)
            c = np.where(right_den > 0, (t[p + 1:p + 1 + k] - x[:, None]) / right_den, 0.0)
            da = np.where(left_den > 0, p / left_den, 0.0)
            dc = np.where(right_den > 0, p / right_den, 0.0)
        if p == degree:
            db = da * b[:, :k] - dc * b[:, 1:k + 1]
        b = a * b[:, :k] + c * b[:, 1:k + 1]
    return b[:, :n], db[:, :n]


class _Direction:
    """The knots, degree, wrap and drawn range of one direction of the surface."""

    def __init__(self, count: int, order: int, cyclic: bool, endpoint: bool, bezier: bool, which: str) -> None:
        why = check_blender_nurbs(count, order, cyclic, endpoint, bezier)
        if why is not None:
            raise PathError(f"The NURBS surface cannot be drawn in {which}: {why}.", f"order_{which}")
        self.degree = order - 1
        self.knots = blender_knots(count, order, cyclic, endpoint, bezier)
        self.wrap = np.arange(count + (self.degree if cyclic else 0)) % count
        used = len(self.wrap)
        self.lo, self.hi = float(self.knots[self.degree]), float(self.knots[used])
        self.cyclic = cyclic

    def basis(self, s: Array) -> tuple[Array, Array]:
        """Basis (m, used) and its derivative by the normalised parameter ``s`` in [0, 1]."""
        x = self.lo + np.clip(s, 0.0, 1.0) * (self.hi - self.lo)
        b, db = _basis(self.knots, self.degree, x, len(self.wrap))
        return b, db * (self.hi - self.lo)


class NurbsSurface:
    """A Blender NURBS surface (see the module).

    Parameters
    ----------
    points : array_like, shape (count_u * count_v, 4)
        ``spline.points[i].co`` in Blender's order (u fastest), world space, w the weight.
    count_u, count_v : int
        ``point_count_u``, ``point_count_v``.
    order_u, order_v : int
    cyclic_u, cyclic_v, endpoint_u, endpoint_v, bezier_u, bezier_v : bool
        The spline's ``use_cyclic_u`` ... options.
    name : str
        For messages.
    """

    def __init__(
        self, points: ArrayLike, count_u: int, count_v: int, order_u: int, order_v: int,
        cyclic_u: bool = False, cyclic_v: bool = False, endpoint_u: bool = False, endpoint_v: bool = False,
        bezier_u: bool = False, bezier_v: bool = False, name: str = "the surface",
    ) -> None:
        nu = whole_number(count_u, "count_u", 2)
        nv = whole_number(count_v, "count_v", 2)
        co = real_array(points, "points", (4,), "(count_u * count_v, 4) x, y, z, w", ndim=2, error=PathError)
        if len(co) != nu * nv:
            raise PathError(f"{name}: {len(co)} control points for a {nu} x {nv} grid.", "points")
        if (co[:, 3] <= 0).any():
            raise PathError(f"{name}: control point {int(np.flatnonzero(co[:, 3] <= 0)[0])} has a weight <= 0.", "points")
        self.name = name
        self.u = _Direction(nu, whole_number(order_u, "order_u", 2), flag(cyclic_u, "cyclic_u"),
                            flag(endpoint_u, "endpoint_u"), flag(bezier_u, "bezier_u"), "u")
        self.v = _Direction(nv, whole_number(order_v, "order_v", 2), flag(cyclic_v, "cyclic_v"),
                            flag(endpoint_v, "endpoint_v"), flag(bezier_v, "bezier_v"), "v")
        grid = co.reshape(nv, nu, 4)[self.v.wrap][:, self.u.wrap]  # (used_v, used_u, 4)
        w = grid[..., 3:4]
        self._hom = np.concatenate([grid[..., :3] * w, w], axis=-1)  # homogeneous (w x, w y, w z, w)

    def derivatives(self, u: ArrayLike, v: ArrayLike) -> tuple[Array, Array, Array]:
        """P, dP/du and dP/dv at normalised parameters ``u``, ``v`` (m,): each (m, 3)."""
        uu = np.atleast_1d(np.asarray(u, dtype=np.float64))
        vv = np.atleast_1d(np.asarray(v, dtype=np.float64))
        bu, dbu = self.u.basis(uu)
        bv, dbv = self.v.basis(vv)
        h = self._hom
        s = np.einsum("mj,mi,jik->mk", bv, bu, h)
        su = np.einsum("mj,mi,jik->mk", bv, dbu, h)
        sv = np.einsum("mj,mi,jik->mk", dbv, bu, h)
        w, wu, wv = s[:, 3:4], su[:, 3:4], sv[:, 3:4]
        p = s[:, :3] / w
        return p, (su[:, :3] - wu * p) / w, (sv[:, :3] - wv * p) / w

    def evaluate(self, u: ArrayLike, v: ArrayLike) -> Array:
        """Points (m, 3) at normalised parameters (m,) each."""
        return self.derivatives(u, v)[0]

    def normals(self, u: ArrayLike, v: ArrayLike) -> Array:
        """Unit normals dP/du x dP/dv, shape (m, 3) (zero where the surface degenerates)."""
        _, pu, pv = self.derivatives(u, v)
        n = np.cross(pu, pv)
        length = np.linalg.norm(n, axis=1, keepdims=True)
        return np.divide(n, length, out=np.zeros_like(n), where=length > 0)

    def closest(self, point: ArrayLike, start: tuple[float, float] | None = None) -> tuple[float, float]:
        """The normalised (u, v) of the surface point nearest ``point`` (3,): the best of a
        grid, then Gauss--Newton steps on the distance."""
        p = real_array(point, "point", (3,), ndim=1)
        if start is None:
            g = np.linspace(0.0, 1.0, 33)
            gu, gv = (a.ravel() for a in np.meshgrid(g, g))
            k = int(np.argmin(np.linalg.norm(self.evaluate(gu, gv) - p, axis=1)))
            uv = np.array([gu[k], gv[k]])
        else:
            uv = np.array(start, dtype=np.float64)
        for _ in range(30):
            q, pu, pv = self.derivatives(uv[:1], uv[1:])
            jac = np.column_stack([pu[0], pv[0]])
            step, *_ = np.linalg.lstsq(jac, p - q[0], rcond=None)
            new = np.clip(uv + step, 0.0, 1.0)
            if np.abs(new - uv).max() < 1e-13:
                uv = new
                break
            uv = new
        return float(uv[0]), float(uv[1])

    def tessellate(self, res_u: int = 64, res_v: int = 64) -> tuple[TriangleMesh, Array]:
        """A triangle mesh of the surface (res_u + 1) x (res_v + 1) points, for the methods
        that need a mesh, and the (u, v) of each vertex: shapes -, (n, 2)."""
        ru = whole_number(res_u, "res_u", 1)
        rv = whole_number(res_v, "res_v", 1)
        gu, gv = np.meshgrid(np.linspace(0, 1, ru + 1), np.linspace(0, 1, rv + 1))
        uv = np.column_stack([gu.ravel(), gv.ravel()])
        pts = self.evaluate(uv[:, 0], uv[:, 1])
        i, j = np.meshgrid(np.arange(ru), np.arange(rv))
        a = (j * (ru + 1) + i).ravel()
        b, c, d = a + 1, a + ru + 1, a + ru + 2
        faces = np.concatenate([np.column_stack([a, b, d]), np.column_stack([a, d, c])])
        # A closed direction's last row of points is its first: one vertex, so paths cross the seam.
        same = np.arange(len(pts)).reshape(rv + 1, ru + 1)
        if self.u.cyclic:
            same[:, ru] = same[:, 0]
        if self.v.cyclic:
            same[rv, :] = same[0, :]
        faces = same.ravel()[faces]
        return TriangleMesh.from_arrays(pts, faces, self.name), uv


__all__ = ["NurbsSurface"]
