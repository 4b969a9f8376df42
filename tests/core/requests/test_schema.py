"""The option schema: one declaration per option, and every front end made from it."""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

import pathglide
from pathglide.core.errors import InvalidParameterError, SpecError
from pathglide.core.orientation import Orientation
from pathglide.core.orientation.up import UpReference
from pathglide.core.paths.families import Family
from pathglide.core.requests.options import OPTIONS, BakeOptions, read_options
from pathglide.core.requests.schema import SECTIONS, Schema, option
from pathglide.core.requests.smooth import SMOOTH_OPTIONS, SmoothOptions
from pathglide.core.requests.values import Choice, Name, Switch, Whole
from pathglide.core.smoothing import SmoothingOptions
from pathglide.core.timing import KeyedTiming, SineCruise

ROOT = Path(pathglide.__file__).resolve().parent


@pytest.mark.parametrize("cls, schema", [(BakeOptions, OPTIONS), (SmoothOptions, SMOOTH_OPTIONS)])
def test_every_field_is_an_option_with_help_and_a_section(cls, schema):
    assert [f.name for f in dataclasses.fields(cls)] == list(schema.names())
    for opt in schema:
        assert opt.help and opt.section in SECTIONS, opt.name
        assert opt.cli_flag is None or opt.cli_flag.startswith("--")
    flags = [o.cli_flag for o in schema if o.cli_flag]
    assert len(flags) == len(set(flags)), "two options share a flag"


def test_a_new_option_is_one_declaration():
    """What a contributor writes for a new option, and what the front ends get from it."""

    @dataclasses.dataclass(frozen=True)
    class Toy:
        laps: int = option(1, Whole(1), "how many times round a closed path", "path", unit="laps")
        cycle: bool = option(False, Switch(), "the motion loops seamlessly", "frames")
        mode: str = option("soft", Choice(("soft", "hard")), "how hard", "keys", flag="--how")
        label: str | None = option(None, Name("a label"), "a label", "keys", flag=None)

        def __post_init__(self) -> None:
            TOY.check_fields(self)

    TOY = Schema(Toy)
    parser = argparse.ArgumentParser(prog="toy")
    TOY.add_arguments(parser)
    args = parser.parse_args(["--laps", "3", "--cycle", "--how", "hard"])
    assert Toy(**TOY.from_cli(args)) == Toy(laps=3, cycle=True, mode="hard")
    assert "--label" not in parser.format_help() and "(laps) [default: 1]" in parser.format_help()
    assert Toy(**TOY.read({"laps": 2, "mode": "soft"}, "toy.toml")) == Toy(laps=2)
    with pytest.raises(SpecError, match=r"toy.toml: unknown key 'lap' \(did you mean 'laps'\?\)"):
        TOY.read({"lap": 2}, "toy.toml")
    with pytest.raises(InvalidParameterError, match="`laps` must be a whole number of at least 1, got 0"):
        Toy(laps=0)
    assert [p.name for p in TOY.signature().parameters.values()] == ["laps", "cycle", "mode", "label"]
    assert "laps : int, default 1" in TOY.docstring()
    assert TOY.translate("`laps` must be positive; `cycle` too; `other` stays", "cli") == (
        "--laps must be positive; --cycle too; `other` stays"
    )


def test_messages_name_the_option_as_each_front_end_does():
    message = "`replace` is off and `speed` is too high; `bank` belongs to the orientation."
    assert OPTIONS.translate(message, "cli") == "--replace is off and --speed is too high; `bank` belongs to the orientation."
    assert OPTIONS.translate(message, "panel").startswith('"Bake › Replace Keys" is off and `speed`')
    assert OPTIONS.translate(message, "python") == message
    assert OPTIONS.translate("`orientation_keys_object`", "cli") == "--orientation-keys-from"


def test_text_is_read_at_the_edges_and_typed_inside():
    o = read_options(
        {"timing": "sine-cruise:k1=0.3", "orientation": "rmf:bank=1", "family": "catmull-rom:parameterisation=chordal",
         "up": "Empty:+Z", "look_at": None, "frames": [1, 9]},
        "shot.toml",
    )
    assert o.timing == SineCruise(k1=0.3) and o.orientation == Orientation("rmf", bank=1.0)
    assert o.family == Family("catmull-rom", (("parameterisation", "chordal"),))
    assert o.up == UpReference(object="Empty", axis="+Z") and o.frames == (1, 9)
    # A timing preset is a name where text arrives; inside it is the function itself.
    assert isinstance(read_options({"timing": "backs-up"}, "x").timing, KeyedTiming)
    with pytest.raises(InvalidParameterError, match="`orientation` must be an Orientation"):
        BakeOptions(orientation="rmf")  # type: ignore[arg-type]


ROUND_TRIP = [
    {"path": "P", "spline": 2, "frames": [3, 40], "timing": "parabolic:t1=0.2,t2=0.7"},
    {"path": "P", "orientation": "look-ahead:ahead=2,points=4", "forward_axis": "-Z", "up_axis": "+Y"},
    {"path": "P", "orientation": "look-at", "look_at": [1.0, 2.0, 3.0], "up": [0.0, 0.2, 1.0]},
    {"path": "P", "orientation": "keys:interp=squad", "orientation_keys": [[1, 1, 0, 0, 0], [9, 0, 0, 0, 1]]},
    {"path_points": [[0, 0, 0], [1, 2, 3], [4, 0, 1]], "family": "kochanek-bartels:tension=0.5,bias=-0.25"},
    {"fit_positions": [[0, 0, 0, 0], [1, 1, 0, 0], [2, 2, 1, 0]], "fit_order": 3, "start": 5, "speed": 2.5},
    {"path": "P", "timing_keys": [[0, 0], [0.5, 0.3], [1, 1]], "roll_keys": [[0, 0], [1, 30]], "rotation": "euler",
     "interpolation": "linear", "replace": True, "join_splines": True},
]


@pytest.mark.parametrize("data", ROUND_TRIP)
def test_toml_round_trip(data):
    options = read_options(data, "shot.toml")
    again = read_options(OPTIONS.to_data(options), "again")
    assert again == options
    assert read_options(OPTIONS.changed(options), "changed") == options


@given(st.sampled_from(["constant", "sine", "cubic", "quad-in-out", "back-out:overshoot=2.5", "sine-cruise:k1=0.1,k2=0.6"]),
       st.sampled_from(["tangent", "rmf:bank=1,bank_smooth=2", "fixed-up:roll=15", "frenet", "look-ahead:points=3"]))
def test_typed_values_and_their_text_agree(timing, orientation):
    options = read_options({"path": "P", "timing": timing, "orientation": orientation}, "x")
    data = OPTIONS.to_data(options)
    assert read_options({"timing": data["timing"]}, "x").timing == options.timing
    assert Orientation.from_text(data["orientation"]) == options.orientation


def test_smoothing_options():
    o = SmoothOptions(**SMOOTH_OPTIONS.read({"source": "GPS", "method": "gaussian:width=8"}, "x"))
    assert o.method == SmoothingOptions("gaussian", width=8.0) and o.curve == "bezier"
    with pytest.raises(InvalidParameterError, match="Give either `source`"):
        SmoothOptions()
    with pytest.raises(InvalidParameterError, match="`spline`, `frames` need `source`, not a track file"):
        SmoothOptions(csv="points.csv", spline=1, frames=(1, 5))


def test_presets_may_set_only_how_to_move():
    assert OPTIONS.preset_keys("timing") == ("timing", "timing_keys", "velocity_keys")
    motion = set(OPTIONS.preset_keys("motion"))
    assert {"orientation", "roll_keys", "rotation"} <= motion
    assert not motion & {"path", "frames", "look_at", "up", "orientation_keys_object", "replace"}


def test_the_options_reference_is_up_to_date():
    from pathglide.core.requests.reference import reference

    page = (ROOT / "docs" / "options.md").read_text(encoding="utf-8")
    assert page == reference(), "run `make docs` (tools/options_reference.py) and commit docs/options.md"
    for opt in OPTIONS:
        assert f"`{opt.name}`" in page


def test_defaults_are_those_of_the_dataclass():
    o = BakeOptions()
    assert o.timing == OPTIONS.defaults["timing"] and o.fit_order == 4
    assert read_options({}, "x") == o
