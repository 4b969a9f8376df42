"""The core runs in plain CPython: no module of it may import Blender."""

from __future__ import annotations

import pkgutil
import subprocess
import sys
from pathlib import Path

import pathglide.core

CORE_DIR = Path(pathglide.core.__file__).parent
BLENDER_MODULES = ("bpy", "mathutils", "bmesh", "bpy_extras", "gpu", "gpu_extras", "aud", "bl_math")


def core_modules() -> list[str]:
    return sorted(m.name for m in pkgutil.walk_packages([str(CORE_DIR)], prefix="pathglide.core."))


def test_core_has_the_expected_modules():
    names = {m.removeprefix("pathglide.core.") for m in core_modules()}
    assert {"paths.bezier", "arclength", "timing", "rotations.matrices", "rotations.frames", "motion", "requests.options"} <= names


def test_every_core_module_imports_without_blender():
    # Blocking a name in sys.modules makes any import of it raise ImportError.
    code = "\n".join(
        [
            "import sys",
            *(f"sys.modules[{m!r}] = None" for m in BLENDER_MODULES),
            "import importlib",
            f"for name in {core_modules()!r}:",
            "    importlib.import_module(name)",
            f"leaked = [m for m in {BLENDER_MODULES!r} if sys.modules.get(m) is not None]",
            "assert not leaked, leaked",
            "print('ok', len(" + repr(core_modules()) + "))",
        ]
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert result.stdout.startswith("ok")


def test_package_root_imports_without_blender():
    code = "import sys; sys.modules['bpy'] = None; import pathglide; print(pathglide.__version__)"
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == pathglide.__version__
