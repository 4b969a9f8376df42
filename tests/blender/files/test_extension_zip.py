"""The extension zip: validated by Blender's own tool, clean, installable, and it bakes."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]
SUPPORT = ROOT / "tests" / "support"


@pytest.fixture(scope="module")
def extension_zip(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("dist")
    res = subprocess.run(
        [sys.executable, str(ROOT / "tools" / "build_extension.py"), "--output-dir", str(out)],
        capture_output=True, text=True, timeout=300,
    )
    assert res.returncode == 0, res.stdout + res.stderr
    zips = list(out.glob("pathglide-*.zip"))
    assert len(zips) == 1
    return zips[0]


def test_zip_holds_only_the_extension(extension_zip):
    import pathglide

    assert extension_zip.name == f"pathglide-{pathglide.__version__}.zip"
    names = zipfile.ZipFile(extension_zip).namelist()
    assert "blender_manifest.toml" in names and "__init__.py" in names
    assert "core/arclength/inverse.py" in names and "addon/bake/__init__.py" in names and "presets/motion/ease-in-out.toml" in names
    for bad in ("tests/", "__pycache__", ".venv", ".git", "demo/", "docs/", "tools/", "Makefile", "pyproject.toml", ".pyc"):
        assert not any(bad in n for n in names), bad


def test_zip_installs_enables_and_bakes_in_a_fresh_blender(extension_zip, tmp_path):
    env = {**os.environ, "BLENDER_USER_RESOURCES": str(tmp_path / "user")}
    res = subprocess.run(
        [sys.executable, str(SUPPORT / "zip_install_bake.py"), str(extension_zip), str(tmp_path)],
        capture_output=True, text=True, timeout=300, env=env, cwd=tmp_path,
    )
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-3000:]  # includes: no crash at exit
    line = next(x for x in res.stdout.splitlines() if x.startswith("RESULT "))
    seen = json.loads(line[len("RESULT "):])
    assert seen["install"] == ["FINISHED"]
    assert "/extensions/user_default/pathglide/" in seen["module_file"]
    assert seen["api_ok"] and seen["operator"] == ["FINISHED"]
    assert seen["api_position"] == pytest.approx([10.0, 0.0, 0.0], abs=1e-5)
    assert seen["operator_position"] == pytest.approx([10.0, 0.0, 0.0], abs=1e-5)
    assert seen["panel"] == "Pathglide"
    assert seen["cli_main"] == 0 and seen["cli_bake"] == 0
    assert (tmp_path / "from-zip-cli.blend").exists()
    assert seen["unregistered"]


@pytest.mark.parametrize("order", ["bake-then-enable", "enable-then-bake", "with-the-package"])
def test_a_script_may_bake_and_enable_in_either_order(extension_zip, tmp_path, order):
    """After an install in an earlier process, a script's next start: no "already registered"."""
    env = {**os.environ, "BLENDER_USER_RESOURCES": str(tmp_path / "user")}
    install = (
        "import bpy, sys, addon_utils; bpy.ops.wm.read_factory_settings(use_empty=True); "
        "bpy.ops.extensions.package_install_files(filepath=sys.argv[1], repo='user_default', enable_on_install=True); "
        "addon_utils.disable('bl_ext.user_default.pathglide', default_set=True)"
    )
    res = subprocess.run([sys.executable, "-c", install, str(extension_zip)], capture_output=True, text=True,
                         timeout=300, env=env, cwd=tmp_path)
    assert res.returncode == 0, res.stderr[-2000:]
    res = subprocess.run([sys.executable, str(SUPPORT / "zip_script_orders.py"), order], capture_output=True,
                         text=True, timeout=300, env=env, cwd=tmp_path)
    out = res.stdout + res.stderr
    assert res.returncode == 0, out[-3000:]  # includes: no crash at exit
    assert "already registered" not in out and "Traceback" not in out, out[-3000:]
    seen = json.loads(next(x for x in res.stdout.splitlines() if x.startswith("RESULT "))[len("RESULT "):])
    assert seen["first"] and seen["enabled"] and seen["again"] and seen["unregistered"], seen
