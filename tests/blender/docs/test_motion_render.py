"""The picture in docs/keys.md (docs/images/show-motion.png): Show Motion's helper, rendered.

The scene is the one ``tools/motion_picture.py`` renders for the docs (its ``build_scene``
and ``render``), rendered here with 4 samples; the markers are checked in the committed
picture too.  It is rendered at the picture's own size
(960×540, about 0.4 s): at 240×135 a frame marker is about 1.3 pixels across and the
legend's bar 3 pixels high, too small to find a pixel that is one marker's colour alone.

The expected colours are worked out here, not read from the helper: the speed at each
frame from Blender's own evaluation of the baked camera (``frame_set`` and
``matrix_world`` at f and f + 1, |Δp| · fps, the last frame taking the one before it),
scaled between the slowest and fastest of those speeds, through the ramp's stops as
docs/keys.md publishes them (viridis: 0x440154, 0x3b528b, 0x21918c, 0x5ec962, 0xfde725 at
0, ¼, ½, ¾, 1).  The pixel is found by projecting the camera's position into the render
camera (``world_to_camera_view``).  The view transform is Standard, so the PNG's bytes are
the ramp's sRGB colours.
"""

from __future__ import annotations

from pathlib import Path

import bpy
import numpy as np
import pytest
from bpy_extras.object_utils import world_to_camera_view
from mathutils import Vector

from repo_tools import ROOT, load_tool

IMAGE = ROOT / "docs" / "images" / "show-motion.png"
STOPS = np.array([0x440154, 0x3B528B, 0x21918C, 0x5EC962, 0xFDE725])
STOP_RGB = np.stack([(STOPS >> 16) & 255, (STOPS >> 8) & 255, STOPS & 255], axis=1) / 255.0
STOP_AT = np.array([0.0, 0.25, 0.5, 0.75, 1.0])
#: One 8-bit step of rounding, and a little more for the 4 samples' antialiasing.
TOLERANCE = 3 / 255


def _tool():
    return load_tool("motion_picture")


def ramp(t: np.ndarray) -> np.ndarray:
    """The published ramp at t in [0, 1], shape (N,) -> (N, 3) sRGB."""
    return np.stack([np.interp(t, STOP_AT, STOP_RGB[:, c]) for c in range(3)], axis=-1)


def _positions(obj: bpy.types.Object, frames: range) -> np.ndarray:
    """World positions of ``obj`` at ``frames``, as Blender evaluates them, shape (F, 3)."""
    scene = bpy.context.scene
    out = []
    for f in frames:
        scene.frame_set(f)
        out.append(np.array(obj.matrix_world.translation))
    return np.array(out)


def _pixels(path: Path) -> np.ndarray:
    """A PNG's pixels, shape (H, W, 3), row 0 at the bottom (as world_to_camera_view counts)."""
    image = bpy.data.images.load(str(path))
    try:
        w, h = image.size
        px = np.empty(w * h * 4, np.float32)
        image.pixels.foreach_get(px)
    finally:
        bpy.data.images.remove(image)
    return px.reshape(h, w, 4)[:, :, :3]


def _pixel_at(px: np.ndarray, where: np.ndarray) -> np.ndarray:
    """The pixel a world point falls in, shape (3,)."""
    scene = bpy.context.scene
    co = world_to_camera_view(scene, scene.camera, Vector(where))
    h, w = px.shape[:2]
    assert 0 < co.x < 1 and 0 < co.y < 1 and co.z > 0, f"{where} is outside the render camera's view"
    return px[int(co.y * h), int(co.x * w)]


@pytest.fixture
def rendered(tmp_path):
    """The docs' scene rendered with the helpers on; the camera's positions and speeds."""
    tool = _tool()
    cam = tool.build_scene()
    frames = range(tool.FRAMES[0], tool.FRAMES[1] + 1)
    p = _positions(cam, frames)
    speeds = np.linalg.norm(np.diff(p, axis=0), axis=1) * bpy.context.scene.render.fps
    speeds = np.append(speeds, speeds[-1])
    tool.render(tmp_path / "on.png", samples=4)
    return tool, frames, p, speeds, _pixels(tmp_path / "on.png")


def _chosen(tool, frames: range, speeds: np.ndarray) -> dict[str, int]:
    """Indices of the frames looked at: the slowest (the first, at rest), the fastest, and
    those nearest a quarter, a half and three quarters of the way, on the way up (off the
    frames that carry the axes, whose bars would cover a neighbour's marker)."""
    t = (speeds - speeds.min()) / (speeds.max() - speeds.min())
    fastest = int(np.argmax(speeds))
    free = np.array([(i % tool.MARKS) not in (0, 1, tool.MARKS - 1) for i in range(len(frames))])
    rising = np.arange(len(frames)) < fastest
    out = {"slowest": 0, "fastest": fastest}
    for name, q in (("quarter", 0.25), ("middle", 0.5), ("three quarters", 0.75)):
        out[name] = int(np.argmin(np.where(free & rising, np.abs(t - q), np.inf)))
    return out


def test_the_markers_are_the_colours_of_the_speeds_blender_evaluates(rendered):
    tool, frames, p, speeds, px = rendered
    # Sine timing: at rest at the first frame, fastest half way.
    assert speeds[0] == pytest.approx(speeds.min(), abs=1e-6 * speeds.max())
    assert abs(int(np.argmax(speeds)) - len(frames) / 2) <= 2
    t = (speeds - speeds.min()) / (speeds.max() - speeds.min())
    # The render here, and the picture in the docs (the same scene at 32 samples).
    for image, pixels in (("render", px), (IMAGE.name, _pixels(IMAGE))):
        for name, i in _chosen(tool, frames, speeds).items():
            got = _pixel_at(pixels, p[i])
            want = ramp(t[i : i + 1])[0]
            assert np.abs(got - want).max() <= TOLERANCE, (
                f"{image}: {name} (frame {frames[i]}, {speeds[i]:.3f} units/s, t = {t[i]:.3f}): "
                f"rendered {np.round(got * 255)}, expected {np.round(want * 255)}")
    # What an animator reads: dark purple where slow, yellow where fast.
    slow, fast = _pixel_at(px, p[0]), _pixel_at(px, p[int(np.argmax(speeds))])
    assert slow.max() < 0.4 and slow[2] > slow[1], slow
    assert fast[0] > 0.9 and fast[1] > 0.85 and fast[2] < 0.25, fast


def test_the_legend_bar_runs_from_the_slowest_colour_to_the_fastest(rendered):
    """The bar's end cells, found from the helper's mesh (``part`` 3, ``speed``); the colours
    from the published ramp over each end cell's share of it (one of 32 cells)."""
    _, _, _, speeds, px = rendered
    helper = bpy.data.objects["Cam.motion"]
    mesh = helper.data
    n = len(mesh.vertices)
    co = np.empty(3 * n, np.float32)
    mesh.vertices.foreach_get("co", co)
    part = np.empty(n, np.int32)
    mesh.attributes["part"].data.foreach_get("value", part)
    speed = np.empty(n, np.float32)
    mesh.attributes["speed"].data.foreach_get("value", speed)
    world = np.array(helper.matrix_world)
    co = co.reshape(-1, 3) @ world[:3, :3].T + world[:3, 3]
    legend = (part == 3) & ~np.isnan(speed)  # the bar's cells (the labels' outlines have no speed)
    # The legend's range is the range of the speeds: its labels say so.
    assert helper["speed_low"] == pytest.approx(speeds.min(), rel=1e-3)
    assert helper["speed_high"] == pytest.approx(speeds.max(), rel=1e-3)
    share = np.linspace(0.0, 1.0 / 32, 50)
    for name, end, along in (("slow", speed[legend].min(), share), ("fast", speed[legend].max(), 1.0 - share)):
        cell = co[legend & (speed == end)]
        assert len(cell) == 8, f"the {name} end cell is a box of 8 corners, got {len(cell)}"
        got = _pixel_at(px, cell.mean(axis=0))
        off = np.abs(ramp(along) - got).max(axis=1).min()
        assert off <= TOLERANCE, f"the legend's {name} end rendered {np.round(got * 255)}, off the ramp by {off * 255:.1f}/255"


def test_not_rendered_until_the_collection_is_enabled(tmp_path):
    """As Show Motion makes it, the collection's render is off: the markers' pixels are the
    world's background (its linear grey through Standard's sRGB curve)."""
    tool = _tool()
    cam = tool.build_scene(render_helpers=False)
    assert bpy.data.collections["Pathglide Motion"].hide_render
    frames = range(tool.FRAMES[0], tool.FRAMES[1] + 1)
    p = _positions(cam, frames)
    tool.render(tmp_path / "off.png", samples=4)
    px = _pixels(tmp_path / "off.png")
    grey = np.array(bpy.context.scene.world.node_tree.nodes["Background"].inputs["Color"].default_value[:3])
    background = np.where(grey <= 0.0031308, 12.92 * grey, 1.055 * grey ** (1 / 2.4) - 0.055)
    for i in (0, len(frames) // 2, len(frames) - 1):
        got = _pixel_at(px, p[i])
        assert np.abs(got - background).max() <= 2 / 255, f"frame {frames[i]}: {np.round(got * 255)}"
    # And the same scene with the render on does show it there (the check above can fail).
    bpy.data.collections["Pathglide Motion"].hide_render = False
    tool.render(tmp_path / "on.png", samples=4)
    assert np.abs(_pixel_at(_pixels(tmp_path / "on.png"), p[len(frames) // 2]) - background).max() > 0.3


def test_the_picture_is_in_the_docs():
    assert IMAGE.is_file() and IMAGE.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", (
        "run `.venv/bin/python tools/motion_picture.py` and commit docs/images/show-motion.png")
    assert "images/show-motion.png" in (ROOT / "docs" / "keys.md").read_text(encoding="utf-8")
