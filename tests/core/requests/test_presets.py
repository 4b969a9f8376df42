"""Presets as data: the factory files, user presets, and their errors."""

from __future__ import annotations

import numpy as np
import pytest

from pathglide.core.errors import SpecError
from pathglide.core.requests.options import BakeOptions
from pathglide.core.requests.presets import (
    FACTORY_PRESET_DIR,
    PRESET_KEYS,
    dump_toml,
    load_preset,
    load_presets,
    remove_preset,
    save_preset,
)


def test_factory_presets_load_and_apply():
    presets = load_presets()
    assert {"constant-speed", "ease-in-out", "camera-look-at"} <= set(presets)
    for preset in presets.values():
        assert not preset.is_user and preset.label and preset.description
        assert set(preset.values) <= set(PRESET_KEYS)
    applied = presets["camera-look-at"].apply(BakeOptions(path="P", look_at="T"))
    assert applied.orientation_method == "look-at" and applied.forward_axis == "-Z"


def test_user_presets_save_override_and_remove(tmp_path):
    path = save_preset(tmp_path, "Ease In and Out", {"timing": "constant", "path": "ignored"}, "mine")
    assert path.name == "ease-in-and-out.toml"
    presets = load_presets(FACTORY_PRESET_DIR, tmp_path)
    mine = presets["ease-in-and-out"]
    assert mine.is_user and mine.values == {"timing": "constant"} and mine.description == "mine"
    remove_preset(mine)
    assert "ease-in-and-out" not in load_presets(FACTORY_PRESET_DIR, tmp_path)
    with pytest.raises(SpecError, match="factory preset"):
        remove_preset(presets["ease-in-out"])


def test_unicode_names_and_values_round_trip(tmp_path):
    path = save_preset(tmp_path, "Кран «вверх»", {"timing": "sine"}, 'quote " and \\ backslash')
    preset = load_preset(path, is_user=True)
    assert preset.label == "Кран «вверх»" and preset.description == 'quote " and \\ backslash'


@pytest.mark.parametrize(
    "text, match",
    [
        ('timing = "sine"\npath = "P"\n', "key 'path' cannot be set by a motion preset"),
        ('timing = "warp"\n', "Unknown timing 'warp'"),
        ('timing = "sine"\nlabel = 3\n', "'label' must be text"),
        ("timing = \n", "invalid TOML"),
    ],
)
def test_bad_preset_files(tmp_path, text, match):
    path = tmp_path / "bad.toml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(SpecError, match=match):
        load_preset(path)


def test_broken_user_preset_does_not_hide_the_others(tmp_path):
    (tmp_path / "broken.toml").write_text("timing = \n", encoding="utf-8")
    assert "broken" not in load_presets(FACTORY_PRESET_DIR, tmp_path)
    assert "ease-in-out" in load_presets(FACTORY_PRESET_DIR, tmp_path)


def test_names_without_letters_are_rejected(tmp_path):
    with pytest.raises(SpecError, match="letter or digit"):
        save_preset(tmp_path, "!!!", {"timing": "sine"})


def test_dump_toml_values():
    assert dump_toml({"a": True, "b": 1.5, "c": [1, 2], "d": "x"}) == 'a = true\nb = 1.5\nc = [1, 2]\nd = "x"\n'
    with pytest.raises(SpecError):
        dump_toml({"a": float("nan")})


def test_the_six_lecture_timing_presets():
    from pathglide.core.requests.options import BakeOptions, read_options
    from pathglide.core.requests.timing_presets import FACTORY_TIMINGS

    factory_timing = FACTORY_TIMINGS.lookup

    presets = load_presets(kind="timing")
    assert {"starts-and-ends-abruptly", "backs-up", "stalls", "smooth-start-and-stop",
            "starts-part-way-arrives-early", "waits-then-stops-short"} <= set(presets)
    t = np.linspace(0, 1, 2001)
    s = {name: factory_timing(name).value(t) for name in presets}
    assert np.all(np.diff(s["starts-and-ends-abruptly"]) > 0)
    assert np.diff(s["backs-up"]).min() < 0 and factory_timing("backs-up").may_reverse
    stall = s["stalls"][(t > 0.36) & (t < 0.59)]
    assert np.ptp(stall) < 1e-12 and stall[0] == pytest.approx(0.45)
    assert s["starts-part-way-arrives-early"][0] == pytest.approx(0.25)
    assert np.all(s["starts-part-way-arrives-early"][t >= 0.75] == pytest.approx(1.0))
    waits = s["waits-then-stops-short"]
    assert np.all(waits[t <= 0.3] == 0) and waits[-1] == pytest.approx(0.8)
    assert np.all(np.diff(waits) >= -1e-15)
    # By name wherever a timing is asked for, and applied as a preset.
    assert read_options({"timing": "backs-up"}, "x").timing_function().may_reverse
    applied = presets["stalls"].apply(BakeOptions())
    assert applied.timing_keys is not None and applied.timing_function().value(0.5) == pytest.approx(0.45)


def test_keys_and_sketches_in_options():
    import math

    from pathglide.core.errors import InvalidParameterError
    from pathglide.core.requests.options import BakeOptions

    o = BakeOptions.from_mapping({"velocity_keys": [[0, 0], [0.5, 2], [1, 0]]}, "spec")
    assert o.timing_function().scale == pytest.approx(1.0)
    assert math.isclose(o.timing_function().value(1.0), 1.0)
    with pytest.raises(InvalidParameterError, match="not both"):
        BakeOptions(timing_keys=((0, 0), (1, 1)), velocity_keys=((0, 1), (1, 1)))
    with pytest.raises(InvalidParameterError, match="out of time order"):
        BakeOptions(timing_keys=((0, 0), (0.6, 0.5), (0.4, 1)))


def test_presets_saved_before_the_up_reference_keep_their_local_axes(tmp_path):
    """Old presets wrote the local axes as `forward`/`up`; they load as forward_axis/up_axis."""
    f = tmp_path / "old-camera.toml"
    f.write_text('label = "Old"\ntiming = "sine"\norientation = "tangent"\nforward = "-Z"\nup = "+Y"\n')
    preset = load_preset(f, is_user=True)
    assert preset.values == {"timing": "sine", "orientation": "tangent", "forward_axis": "-Z", "up_axis": "+Y"}
