"""The picture in docs/avoidance.md: current, and showing a route that really keeps clear."""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET

import numpy as np

from reference import dense_bezier
from repo_tools import ROOT, load_tool

IMAGE = ROOT / "docs" / "images" / "avoid-from-above.svg"


def _tool():
    return load_tool("avoid_picture")


def test_the_picture_is_up_to_date():
    assert IMAGE.read_text(encoding="utf-8") == _tool().picture(), (
        "run `python tools/avoid_picture.py` and commit docs/images/avoid-from-above.svg")
    assert "avoid-from-above.svg" in (ROOT / "docs" / "avoidance.md").read_text(encoding="utf-8")


def test_the_route_drawn_keeps_the_clearance_from_every_obstacle_drawn():
    """Read back from the SVG's own numbers (pixels), not from the planner."""
    tool = _tool()
    obstacles, start, goal = tool.field()
    svg = ET.parse(IMAGE).getroot()
    ns = "{http://www.w3.org/2000/svg}"
    routes = [p.get("d") for p in svg.iter(f"{ns}path") if p.get("stroke") == "#1f6fd1"]
    assert len(routes) == 1
    numbers = np.array([float(v) for v in re.findall(r"-?\d+\.\d+", routes[0])]).reshape(-1, 2)
    # Back to scene units: the first point is the start.
    scale = tool.SCALE
    pts = numbers / scale * [1.0, -1.0]
    pts += start[:2] - pts[0]
    assert np.allclose(pts[-1], goal[:2], atol=2e-3)
    control = np.concatenate([pts[0][None], pts[1:]]).reshape(-1, 2)
    segments = np.stack([control[3 * i:3 * i + 4] for i in range((len(control) - 1) // 3)])
    flat = np.concatenate([segments, np.zeros(segments.shape[:2] + (1,))], axis=-1)
    curve, _, _ = dense_bezier(flat, per_segment=400)
    # Distances in 3D to each obstacle's own shape, written out here (not the core's).
    smallest = np.inf
    for ob in obstacles:
        if hasattr(ob, "radius"):
            d = np.linalg.norm(curve - ob.centre, axis=1) - ob.radius
        else:
            local = (curve - ob.centre) @ np.asarray(ob.axes).T
            d = np.linalg.norm(np.maximum(np.abs(local) - ob.half_sizes, 0.0), axis=1)
        smallest = min(smallest, float(d.min()))
    # 0.01 px of rounding in the file is 0.01 / SCALE scene units, at each of 4 controls.
    assert smallest >= tool.CLEARANCE - 4 * 0.01 / scale
    # And the route is not trivially far: it touches the clearance somewhere.
    assert smallest <= tool.CLEARANCE + 1e-2
