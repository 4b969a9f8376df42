"""Write docs/images/show-motion.png: Show Motion's helper, rendered.

A camera is baked along an S-curve with sine timing (it eases in and out), looking at
a target, with ``show_motion=True, motion_marks=12``; the collection "Pathglide Motion"
is made renderable and the scene is rendered with Cycles on the CPU from a camera above
and to the side, so that the markers (dark purple where the camera is slow, yellow where
it is fast), its axes, its lines of view to the target and the legend can be read.
The view transform is Standard, so the helper's emission comes out as the sRGB ramp.

``python tools/motion_picture.py`` (with the bpy wheel, ``.venv/bin/python``) writes the
picture; ``tests/blender/docs/test_motion_render.py`` renders the same scene (4 samples)
through :func:`build_scene` and :func:`render`, and checks its colours.
"""

from __future__ import annotations

import os
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
os.environ.setdefault("BLENDER_USER_RESOURCES", tempfile.mkdtemp(prefix="pathglide-picture-"))

import bpy  # noqa: E402
from mathutils import Vector  # noqa: E402

import pathglide  # noqa: E402
from pathglide.core.files import atomic_path  # noqa: E402

IMAGE = ROOT / "docs" / "images" / "show-motion.png"
#: The picture's size (pixels) and Cycles samples.
WIDTH, HEIGHT, SAMPLES = 960, 540, 32
#: The baked frames and the axes' spacing.
FRAMES = (1, 96)
MARKS = 12
#: The camera's path (Bézier points with automatic handles) and what it looks at.
PATH = [(-10.0, -3.0, 2.0), (-5.0, 3.5, 3.0), (0.0, 0.5, 2.5), (5.0, -3.0, 2.0), (10.0, 3.0, 3.0)]
TARGET = (0.5, 7.0, 0.5)
#: Where the render camera is and what it looks at (the middle of the helper and its legend).
VIEW_FROM = (1.5, -21.0, 25.0)
VIEW_TO = (-0.3, -0.9, 1.0)


def _emission(name: str, rgb: tuple[float, float, float], strength: float = 1.0) -> bpy.types.Material:
    material = bpy.data.materials.new(name)
    material.use_nodes = True
    nodes = material.node_tree.nodes
    nodes.clear()
    emit = nodes.new("ShaderNodeEmission")
    emit.inputs["Color"].default_value = (*rgb, 1.0)
    emit.inputs["Strength"].default_value = strength
    out = nodes.new("ShaderNodeOutputMaterial")
    material.node_tree.links.new(emit.outputs["Emission"], out.inputs["Surface"])
    return material


def build_scene(*, render_helpers: bool = True) -> bpy.types.Object:
    """Factory settings, the baked camera with Show Motion, the render camera and light.

    Parameters
    ----------
    render_helpers : bool
        Enable the render of the collection "Pathglide Motion"; False leaves it as Show
        Motion made it (not rendered).

    Returns
    -------
    bpy.types.Object
        The baked camera ("Cam"), at the scene's first frame.
    """
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = FRAMES
    scene.render.fps = 24

    curve = bpy.data.curves.new("CameraPath", "CURVE")
    curve.dimensions = "3D"  # not rendered (no bevel): the markers draw it
    spline = curve.splines.new("BEZIER")
    spline.bezier_points.add(len(PATH) - 1)
    for point, co in zip(spline.bezier_points, PATH):
        point.co = co
        point.handle_left_type = point.handle_right_type = "AUTO"
    path = bpy.data.objects.new("CameraPath", curve)
    scene.collection.objects.link(path)

    target = bpy.data.objects.new("Target", None)
    target.location = TARGET
    scene.collection.objects.link(target)
    ball = bpy.data.meshes.new("TargetBall")
    ball.from_pydata([(0, 0, 0.35), (0, 0, -0.35), (0.35, 0, 0), (-0.35, 0, 0), (0, 0.35, 0), (0, -0.35, 0)], [],
                     [(0, 2, 4), (0, 4, 3), (0, 3, 5), (0, 5, 2), (1, 4, 2), (1, 3, 4), (1, 5, 3), (1, 2, 5)])
    ball.materials.append(_emission("TargetOrange", (1.0, 0.35, 0.05)))
    marker = bpy.data.objects.new("TargetBall", ball)
    marker.location = TARGET
    scene.collection.objects.link(marker)

    cam = bpy.data.objects.new("Cam", bpy.data.cameras.new("Cam"))
    scene.collection.objects.link(cam)
    pathglide.bake(cam, path, frames=FRAMES, timing="sine", look_at="Target", show_motion=True,
                   motion_marks=MARKS)
    if render_helpers:
        bpy.data.collections["Pathglide Motion"].hide_render = False

    view = bpy.data.objects.new("View", bpy.data.cameras.new("View"))
    view.data.lens = 48
    view.location = VIEW_FROM
    view.rotation_euler = (Vector(VIEW_TO) - Vector(VIEW_FROM)).to_track_quat("-Z", "Y").to_euler()
    scene.collection.objects.link(view)
    scene.camera = view

    world = bpy.data.worlds.new("Dark")
    world.use_nodes = True
    world.node_tree.nodes["Background"].inputs["Color"].default_value = (0.02, 0.02, 0.022, 1.0)
    scene.world = world
    scene.view_settings.view_transform = "Standard"
    scene.view_settings.look = "None"
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.use_denoising = False
    scene.render.dither_intensity = 0.0
    scene.render.image_settings.file_format = "PNG"
    scene.render.image_settings.color_mode = "RGB"
    scene.frame_set(FRAMES[0])
    return cam


def _without_text(png: bytes) -> bytes:
    """A PNG without its text chunks: Blender writes the date and render times there, so
    the same picture would make a different file each time."""
    if png[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("not a PNG file")
    out, at = [png[:8]], 8
    while at < len(png):
        length = int.from_bytes(png[at : at + 4], "big")
        end = at + 12 + length  # length, type, data, CRC
        if png[at + 4 : at + 8] not in (b"tEXt", b"zTXt", b"iTXt"):
            out.append(png[at:end])
        at = end
    return b"".join(out)


def render(path: str | os.PathLike[str], *, width: int = WIDTH, height: int = HEIGHT, samples: int = SAMPLES) -> float:
    """Render the scene's camera view to a PNG at ``path``, atomically.

    Returns
    -------
    float
        The render's wall time, seconds.
    """
    scene = bpy.context.scene
    scene.render.resolution_x, scene.render.resolution_y = width, height
    scene.render.resolution_percentage = 100
    scene.cycles.samples = samples
    with tempfile.TemporaryDirectory(prefix="pathglide-render-") as folder:
        scene.render.filepath = str(Path(folder) / "render.png")
        start = time.perf_counter()
        bpy.ops.render.render(write_still=True)
        took = time.perf_counter() - start
        png = _without_text(Path(scene.render.filepath).read_bytes())
    with atomic_path(path) as tmp:
        tmp.write_bytes(png)
    return took


def main() -> int:
    # pathglide.bake registers the add-on for the process (and unregisters it at exit).
    build_scene()
    took = render(IMAGE)
    print(f"wrote {IMAGE.relative_to(ROOT)} ({WIDTH}x{HEIGHT}, {SAMPLES} samples, render {took:.1f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
