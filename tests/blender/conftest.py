"""Blender tests run against the real bpy wheel.

Every test gets its own ``BLENDER_USER_RESOURCES`` (Blender reads the variable each
time it resolves a user folder; the process also gets one before ``bpy`` is imported)
and starts from factory settings with an empty scene.  Pathglide is registered for the session and unregistered at the end
(Blender 4.2/4.5 can crash at exit otherwise).  After every test, every F-Curve in the
file is checked for non-finite keys: no bake may ever write NaN or inf.
"""

from __future__ import annotations

import os
import shutil
import tempfile

_USER_RESOURCES = tempfile.mkdtemp(prefix="pathglide-user-")
os.environ["BLENDER_USER_RESOURCES"] = _USER_RESOURCES

import bpy  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from pathglide import addon  # noqa: E402
from pathglide.addon.settings.presets import user_preset_dir  # noqa: E402

import scenes  # noqa: E402


@pytest.fixture(scope="session", autouse=True)
def pathglide_registered():
    addon.register()
    try:
        yield
    finally:
        addon.unregister()
        shutil.rmtree(_USER_RESOURCES, ignore_errors=True)


@pytest.fixture(autouse=True)
def factory_scene(tmp_path, monkeypatch):
    monkeypatch.setenv("BLENDER_USER_RESOURCES", str(tmp_path / "blender-user"))
    bpy.ops.wm.read_factory_settings(use_empty=True)
    assert str(user_preset_dir()).startswith(str(tmp_path))
    yield bpy.context.scene
    for obj in bpy.data.objects:
        for fc in scenes.all_fcurves(obj):
            co = np.empty(2 * len(fc.keyframe_points), np.float32)
            fc.keyframe_points.foreach_get("co", co)
            assert np.isfinite(co).all(), f"non-finite key on {obj.name}.{fc.data_path}[{fc.array_index}]"


@pytest.fixture
def blender_version():
    return bpy.app.version
