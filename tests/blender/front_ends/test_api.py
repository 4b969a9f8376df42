"""The Python API: keywords mirror the CLI; the report equals the --report JSON."""

from __future__ import annotations

import json

import bpy
import pytest

import pathglide
from pathglide.addon.cli import main

import scenes


def test_api_report_is_the_cli_report(tmp_path):
    scenes.bezier_curve("Path")
    scenes.empty("Drone")
    src = tmp_path / "in.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(src), copy=True)
    rep = tmp_path / "r.json"
    assert main(["bake", str(src), "-o", str(tmp_path / "o.blend"), "--path", "Path", "--object", "Drone",
                 "--frames", "1", "30", "--timing", "constant", "--report", str(rep)]) == 0
    cli = json.loads(rep.read_text())
    bpy.ops.wm.open_mainfile(filepath=str(src))
    api = pathglide.bake("Drone", "Path", frames=(1, 30), timing="constant")
    for key in ("input", "output"):
        cli.pop(key)
    assert api.to_dict() == cli
    # One type for what bake returns and what BakeError carries, read by key as its JSON too.
    assert isinstance(api, pathglide.core.requests.report.BakeReport)
    assert api["objects"][0]["path_length"] == api.objects[0].path_length == cli["objects"][0]["path_length"]
    assert api["ok"] is True and api.get("missing") is None


def test_bake_error_carries_the_report():
    path = scenes.bezier_curve("Path")
    with pytest.raises(pathglide.BakeError) as info:
        pathglide.bake(["Ghost"], path, frames=(1, 5))
    (entry,) = info.value.report.objects
    assert entry.object == "Ghost" and "no object called 'Ghost'" in entry.error


def test_objects_and_names_are_both_accepted():
    path = scenes.bezier_curve("Path")
    obj = scenes.empty("E")
    assert pathglide.bake(obj, "Path", frames=(1, 5))["ok"]
    assert pathglide.bake(["E"], path, frames=(1, 5), look_at=[0, 0, 10])["ok"]
    assert obj.pathglide.orientation == "LOOK_AT"
    with pytest.raises(pathglide.core.errors.InvalidParameterError, match=r"`path` given as points must have shape \(n, 3\), got \(\)"):
        pathglide.bake(obj, 42, frames=(1, 5))
