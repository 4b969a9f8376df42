# ruff: noqa: I001  (bpy must be imported first: it puts Blender's modules on sys.path)
"""Run in a fresh process: install the extension zip into bpy, enable it, and bake with it.

Usage: python zip_install_bake.py ZIP WORKDIR
Prints one JSON line with what it saw; exits 0 only if everything worked.  The
process's own BLENDER_USER_RESOURCES is set by the caller.
"""

import importlib
import json
import sys

import bpy
import addon_utils

zip_path, workdir = sys.argv[1], sys.argv[2]
bpy.ops.wm.read_factory_settings(use_empty=True)
result = bpy.ops.extensions.package_install_files(filepath=zip_path, repo="user_default", enable_on_install=True)
module_name = "bl_ext.user_default.pathglide"
ext = importlib.import_module(module_name)
seen = {"install": sorted(result), "module_file": ext.__file__, "version": ext.__version__}

cu = bpy.data.curves.new("Path", "CURVE")
sp = cu.splines.new("POLY")
sp.points.add(2)
for p, c in zip(sp.points, [(0, 0, 0, 1), (10, 0, 0, 1), (10, 10, 0, 1)]):
    p.co = c
path = bpy.data.objects.new("Path", cu)
bpy.context.scene.collection.objects.link(path)
a = bpy.data.objects.new("ByAPI", None)
b = bpy.data.objects.new("ByOperator", None)
for o in (a, b):
    bpy.context.scene.collection.objects.link(o)

report = ext.bake(a, path, frames=(1, 21), timing="constant")
seen["api_ok"] = report["ok"]
b.pathglide.path = path
b.pathglide.use_scene_range = False
b.pathglide.frame_start, b.pathglide.frame_end = 1, 21
b.pathglide.timing = "CONSTANT"
bpy.context.view_layer.objects.active = b
seen["operator"] = sorted(bpy.ops.pathglide.bake())
bpy.context.scene.frame_set(11)
seen["api_position"] = list(a.matrix_world.translation)
seen["operator_position"] = list(b.matrix_world.translation)
seen["panel"] = bpy.types.VIEW3D_PT_pathglide.bl_category
seen["cli_main"] = ext.addon.cli.main(["--version"])
out = f"{workdir}/from-zip.blend"
bpy.ops.wm.save_as_mainfile(filepath=out, copy=True)
seen["cli_bake"] = ext.addon.cli.main(["bake", out, "-o", f"{workdir}/from-zip-cli.blend", "--path", "Path",
                                      "--object", "ByAPI", "--frames", "1", "21", "--timing", "constant"])
addon_utils.disable(module_name, default_set=True)
seen["unregistered"] = not hasattr(bpy.types.Object, "pathglide")
print("RESULT " + json.dumps(seen))
