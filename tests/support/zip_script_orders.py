# ruff: noqa: I001  (bpy must be imported first: it puts Blender's modules on sys.path)
"""Run in a fresh process, after the extension zip was installed (and left disabled) in an
earlier one -- the next start of a script with the bpy wheel.

Usage: python zip_script_orders.py ORDER
ORDER ``bake-then-enable``: import the extension's module and bake (which registers it),
then enable it with addon_utils; ``enable-then-bake``: the other way round;
``with-the-package``: bake with the ``pathglide`` package of the Python environment
first, then enable the installed extension, which takes over.
Prints one JSON line; exits 0 only if every step worked.
"""

import importlib
import json
import sys

import bpy
import addon_utils

order = sys.argv[1]
name = "bl_ext.user_default.pathglide"
seen: dict[str, object] = {"order": order}


def scene() -> tuple[object, object]:
    cu = bpy.data.curves.new("Path", "CURVE")
    sp = cu.splines.new("POLY")
    sp.points.add(1)
    sp.points[1].co = (10, 0, 0, 1)
    path = bpy.data.objects.new("Path", cu)
    obj = bpy.data.objects.new("A", None)
    for o in (path, obj):
        bpy.context.scene.collection.objects.link(o)
    return obj, path


obj, path = scene()
if order == "bake-then-enable":
    ext = importlib.import_module(name)
    seen["first"] = ext.bake(obj, path, frames=(1, 5))["ok"]
    addon_utils.enable(name, default_set=True)
elif order == "enable-then-bake":
    addon_utils.enable(name, default_set=True)
    ext = importlib.import_module(name)
    seen["first"] = ext.bake(obj, path, frames=(1, 5))["ok"]
else:
    import pathglide

    seen["first"] = pathglide.bake(obj, path, frames=(1, 5))["ok"]
    addon_utils.enable(name, default_set=True)
    ext = importlib.import_module(name)
seen["enabled"] = name in {m.__name__ for m in addon_utils.modules() if addon_utils.check(m.__name__)[1]}
seen["again"] = ext.bake(obj, path, frames=(1, 5), replace=True)["ok"]
addon_utils.disable(name, default_set=True)
seen["unregistered"] = not hasattr(bpy.types.Object, "pathglide")
print("RESULT " + json.dumps(seen))
