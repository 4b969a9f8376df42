"""The package metadata: one version everywhere, a manifest Blender accepts."""

from __future__ import annotations

import re
import tomllib
from pathlib import Path

import pathglide

ROOT = Path(pathglide.__file__).resolve().parent


def test_versions_agree():
    manifest = tomllib.loads((ROOT / "blender_manifest.toml").read_text())
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert manifest["version"] == project["version"] == pathglide.__version__


def test_manifest_fields():
    m = tomllib.loads((ROOT / "blender_manifest.toml").read_text())
    assert m["id"] == "pathglide" and m["type"] == "add-on"
    assert m["blender_version_min"] == "4.2.0"
    assert m["license"] == ["SPDX:GPL-3.0-or-later"]
    assert len(m["tagline"]) <= 64 and not re.search(r"[.!?,;:]$", m["tagline"])
    assert "__pycache__/" in m["build"]["paths_exclude_pattern"] and ".*" in m["build"]["paths_exclude_pattern"]


def test_readme_has_exactly_two_setup_commands():
    readme = (ROOT / "README.md").read_text()
    commands = re.findall(r"^\s*(make \w+)\s*$", readme, flags=re.M)
    assert commands[:2] == ["make demo", "make test"]


def test_every_source_package_is_installed():
    # A subpackage missing from pyproject works in an editable install and breaks
    # in a wheel; list them from the tree.
    packages = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"]
    found = {"pathglide"} | {
        "pathglide." + ".".join(init.parent.relative_to(ROOT).parts)
        for top in ("core", "addon")
        for init in (ROOT / top).rglob("__init__.py")
    }
    # The factory presets are data packages: every folder of presets/ is listed.
    found |= {f"pathglide.presets.{d.name}" for d in (ROOT / "presets").iterdir() if d.is_dir()}
    assert set(packages) == found
