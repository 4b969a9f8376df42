"""Shot files (``--spec``): schema, precedence, and errors that name the key and line."""

from __future__ import annotations

import pytest

from pathglide.core.errors import SpecError
from pathglide.core.requests.presets import load_presets
from pathglide.core.requests.shot import load_shot, parse_shot
from pathglide.core.timing import Constant, SineEase

SHOT = """
[defaults]
path = "Flight"
frames = [1, 120]
timing = "constant"

[[bake]]
objects = ["Drone*", "Lead"]

[[bake]]
objects = "Cam"
preset = "camera-look-at"
look_at = "Lead"
frames = [10, 100]
"""


def test_defaults_preset_and_entry_precedence():
    entries = parse_shot(SHOT, "shot.toml", load_presets())
    assert [e.objects for e in entries] == [("Drone*", "Lead"), ("Cam",)]
    first, cam = entries[0].options, entries[1].options
    assert (first.path, first.frames, first.timing) == ("Flight", (1, 120), Constant())
    # The preset overrides [defaults]; the entry overrides the preset.
    assert cam.timing == SineEase() and cam.forward_axis == "-Z" and cam.frames == (10, 100)
    assert cam.orientation_method == "look-at" and cam.look_at == "Lead"
    assert entries[1].where == "shot.toml, [[bake]] 2"


def test_defaults_may_ask_for_look_at_before_the_target_is_named():
    text = '[defaults]\npath = "P"\norientation = "look-at"\n[[bake]]\nobjects = ["C"]\nlook_at = "T"\n'
    (entry,) = parse_shot(text, "s.toml")
    assert entry.options.look_at == "T"


@pytest.mark.parametrize(
    "text, match",
    [
        ('[[bake]]\nobjects = ["A"]\npath = "P"\ntimming = "sine"\n', r"s.toml, \[\[bake\]\] 1: unknown key 'timming' \(did you mean 'timing'\?\)"),
        ('[defaults]\npaht = "P"\n[[bake]]\nobjects = ["A"]\n', r"s.toml, \[defaults\]: unknown key 'paht'"),
        ('[[bakes]]\nobjects = ["A"]\n', "unknown top-level key 'bakes' \\(did you mean 'bake'\\?\\)"),
        ('[[bake]]\npath = "P"\n', "'objects' must be a name or a list of names"),
        ('[[bake]]\nobjects = ["A"]\n', "no 'path'"),
        ('[defaults]\npath = "P"\n', r"no \[\[bake\]\] tables"),
        ('[[bake]]\nobjects = ["A"]\npath = "P"\nframes = [9, 1]\n', "The end frame"),
        ('[[bake]]\nobjects = ["A"]\npath = "P"\npreset = "nope"\n', "unknown preset 'nope'"),
        ('[defaults]\nobjects = ["A"]\n[[bake]]\nobjects = ["A"]\npath = "P"\n', r"\[defaults\] cannot set 'objects'"),
        ('[[bake]]\nobjects = ["A"\npath = "P"\n', r"invalid TOML: Unclosed array \(at line 3"),
    ],
)
def test_errors_name_the_key_or_line(text, match):
    with pytest.raises(SpecError, match=match):
        parse_shot(text, "s.toml", load_presets())


def test_load_shot_reads_files(tmp_path):
    path = tmp_path / "shot.toml"
    path.write_text(SHOT, encoding="utf-8")
    assert len(load_shot(path, load_presets())) == 2
    with pytest.raises(SpecError, match="cannot read the spec file"):
        load_shot(tmp_path / "missing.toml")


def test_a_fit_is_something_to_follow(tmp_path):
    """A [[bake]] may fit a path to positions (inline or a CSV file) or to an object, instead of naming a path."""
    (tmp_path / "track.csv").write_text("t,x,y,z\n0,0,0,0\n1,1,0,0\n2,2,1,0\n3,3,1,1\n")
    text = (
        '[[bake]]\nobjects = ["A"]\nfit_positions = "track.csv"\n'
        '[[bake]]\nobjects = ["B"]\nfit_positions = [[0, 0, 0, 0], [1, 1, 0, 0], [2, 2, 1, 0]]\n'
        '[[bake]]\nobjects = ["C"]\nfit_object = "KeyedEmpty"\n'
    )
    a, b, c = parse_shot(text, "s.toml", base_dir=tmp_path)
    assert a.options.fit_positions[-1] == (3.0, 3.0, 1.0, 1.0)
    assert len(b.options.fit_positions) == 3 and c.options.fit_object == "KeyedEmpty"
