"""A file baked with Pathglide in Blender 4.2 opens in 4.5 and 5.0 with its settings
and bakes intact, and Clear Bake and re-baking still work there.

The file is made by ``tests/support/round_trip_producer.py`` run with the Python of a
4.2 venv, named by ``PATHGLIDE_BPY_4_2`` (``.ci/run`` sets it; CI also sets
``PATHGLIDE_REQUIRE_ROUND_TRIP=1`` so a missing producer fails instead of skipping).
"""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import bpy
import numpy as np
import pytest
from round_trip_producer import segments, user_keys

import pathglide
from pathglide.addon.bake import BakeRequest, bake
from pathglide.addon.settings.options import settings_to_options

import scenes

PRODUCER = Path(__file__).resolve().parents[2] / "support" / "round_trip_producer.py"


@pytest.fixture(scope="module")
def made_in_4_2(tmp_path_factory):
    python = os.environ.get("PATHGLIDE_BPY_4_2")
    if not python or not Path(python).exists():
        if os.environ.get("PATHGLIDE_REQUIRE_ROUND_TRIP"):
            pytest.fail("PATHGLIDE_BPY_4_2 must name the Python of a bpy 4.2 venv for the round trip")
        pytest.skip("set PATHGLIDE_BPY_4_2 to the Python of a bpy 4.2 venv to run the round trip")
    folder = tmp_path_factory.mktemp("round-trip")
    blend, facts = folder / "made-in-4.2.blend", folder / "facts.json"
    env = {**os.environ, "BLENDER_USER_RESOURCES": str(folder / "user")}
    done = subprocess.run([python, str(PRODUCER), str(blend), str(facts)], capture_output=True, text=True,
                          timeout=300, env=env)
    assert done.returncode == 0, done.stderr[-2000:]
    data = json.loads(facts.read_text())
    assert data["blender"].startswith("4.2")
    return blend, data


def test_settings_records_and_motion_survive(made_in_4_2):
    blend, facts = made_in_4_2
    bpy.ops.wm.open_mainfile(filepath=str(blend), load_ui=False)
    for name, expected in facts["settings"].items():
        s = bpy.data.objects[name].pathglide
        for key, value in expected.items():
            got = getattr(s, key)
            got = got.name if isinstance(got, bpy.types.ID) else got
            assert got == pytest.approx(value) if isinstance(value, float) else got == value, (name, key)
    for name, expected in facts["records"].items():
        assert segments(bpy.data.objects[name]) == expected
    for name, worlds in facts["worlds"].items():
        np.testing.assert_allclose(scenes.world_matrices(bpy.data.objects[name], facts["frames"]), worlds, atol=1e-6)


def test_clear_and_re_bake_work_on_the_old_file(made_in_4_2):
    blend, facts = made_in_4_2
    bpy.ops.wm.open_mainfile(filepath=str(blend), load_ui=False)
    plane, cam = bpy.data.objects["Plane"], bpy.data.objects["Cam"]
    assert pathglide.clear_bake(plane) == ["Plane"]
    after = user_keys(plane)
    before = facts["plane_before"]
    assert after.keys() == before.keys()
    for channel, want in before.items():
        assert after[channel]["co"] == pytest.approx(want["co"]) and after[channel]["interpolation"] == want["interpolation"]
        assert after[channel]["left"] == pytest.approx(want["left"])
    # Re-bake the camera from the settings the old file carries: the same motion.
    bake([BakeRequest([cam], settings_to_options(cam.pathglide))])
    np.testing.assert_allclose(scenes.world_matrices(cam, facts["frames"]), facts["worlds"]["Cam"], atol=1e-5)
