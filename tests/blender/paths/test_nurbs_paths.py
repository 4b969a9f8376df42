"""NURBS paths match what Blender draws, for every order and knot option."""

from __future__ import annotations

import itertools

import bpy
import numpy as np
import pytest
from scipy.spatial import cKDTree

import pathglide
from pathglide.addon.scene.paths import read_path
from pathglide.core.paths.nurbs import check_blender_nurbs

import reference as ref
import scenes


def nurbs_object(points, weights, order, cyclic, endpoint, bezier, resolution=32):
    cu = bpy.data.curves.new("N", "CURVE")
    cu.dimensions = "3D"
    cu.resolution_u = resolution
    sp = cu.splines.new("NURBS")
    sp.points.add(len(points) - 1)
    for pt, p, w in zip(sp.points, points, weights):
        pt.co = (*p, w)
    sp.order_u = order
    sp.use_cyclic_u, sp.use_endpoint_u, sp.use_bezier_u = cyclic, endpoint, bezier
    return scenes.link(bpy.data.objects.new("N", cu))


def blender_drawn_points(obj) -> np.ndarray:
    """The vertices Blender evaluates for the curve (what the viewport draws)."""
    depsgraph = bpy.context.evaluated_depsgraph_get()
    ev = obj.evaluated_get(depsgraph)
    mesh = ev.to_mesh()
    co = np.empty(3 * len(mesh.vertices))
    mesh.vertices.foreach_get("co", co)
    ev.to_mesh_clear()
    return co.reshape(-1, 3) @ np.array(obj.matrix_world, dtype=float)[:3, :3].T + np.array(obj.matrix_world, dtype=float)[:3, 3]


CASES = [
    (n, k, c, e, b)
    for n, k in ((4, 2), (4, 3), (5, 4), (6, 4), (7, 5), (9, 6))
    for c, e, b in itertools.product((False, True), repeat=3)
    if check_blender_nurbs(n, k, c, e, b) is None
]


@pytest.mark.parametrize("n, k, cyclic, endpoint, bezier", CASES)
def test_nurbs_path_passes_through_every_point_blender_draws(n, k, cyclic, endpoint, bezier):
    rng = np.random.default_rng(n * 100 + k * 10 + 4 * cyclic + 2 * endpoint + bezier)
    points = rng.uniform(-3, 3, (n, 3))
    weights = rng.uniform(0.3, 3.0, n)
    obj = nurbs_object(points, weights, k, cyclic, endpoint, bezier)
    drawn = blender_drawn_points(obj)
    assert len(drawn) > 8
    src = read_path(obj)
    dist = ref.distance_to_path(src.path, drawn, samples=200_000)
    ours = src.path.evaluate(np.linspace(0, src.path.n_segments, 200_001))
    scale = np.abs(points).max()
    assert dist.max() < 2e-6 * scale, dist.max()  # float32 coordinates
    # And the other way round: our path does not run where Blender draws nothing.
    back, _ = cKDTree(drawn).query(ours[::2000])
    step = np.linalg.norm(np.diff(drawn, axis=0), axis=1).max()
    assert back.max() < step


def test_bake_along_a_nurbs_curve_moves_at_constant_speed():
    from scipy import integrate, optimize
    from scipy.interpolate import BSpline

    from pathglide.core.paths.nurbs import blender_knots

    points = np.array([(0, 0, 0), (4, 0, 1), (4, 4, 0), (0, 6, 2), (-3, 3, 0)], float)
    weights = np.array([1, 2, 0.5, 1, 1], float)
    obj = nurbs_object(points, weights, 4, False, True, False)
    follower = scenes.empty()
    report = pathglide.bake(follower, obj, frames=(1, 41), timing="constant")
    assert report["objects"][0]["max_speed_deviation"] < 1e-6
    pos = scenes.world_matrices(follower, range(1, 42, 5))[:, :3, 3]
    # Independent reference: the rational curve as a quotient of scipy B-splines.
    knots = blender_knots(5, 4, endpoint=True)
    num, den = BSpline(knots, points * weights[:, None], 3), BSpline(knots, weights, 3)

    def curve(x):
        return num(x) / np.expand_dims(den(x), -1)

    def speed(x):
        d, d1 = den(x), den(x, 1)
        return float(np.linalg.norm((num(x, 1) * d - num(x) * d1) / d**2))

    xs = np.linspace(knots[3], knots[5], 4001)
    samples = curve(xs)
    params = []
    for p in pos:
        k = int(np.argmin(np.linalg.norm(samples - p, axis=1)))
        res = optimize.minimize_scalar(lambda x, p=p: float(np.sum((curve(x) - p) ** 2)),
                                       bounds=(xs[max(k - 1, 0)], xs[min(k + 1, len(xs) - 1)]), method="bounded",
                                       options={"xatol": 1e-12})
        params.append(res.x)
    s = [integrate.quad(speed, knots[3], x, epsabs=1e-12, limit=200)[0] for x in params]
    total = integrate.quad(speed, knots[3], knots[5], epsabs=1e-12, limit=200)[0]
    np.testing.assert_allclose(s, np.arange(0, 41, 5) / 40 * total, atol=2e-5 * total)
