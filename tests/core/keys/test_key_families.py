"""The registry of key families: names, parameters, text, and their checks."""

from __future__ import annotations

import dataclasses

import pytest

from pathglide.core.errors import InvalidParameterError
from pathglide.core.keys import KEY_FAMILIES, KEY_FAMILY_NAMES, KEY_PARAMS, KeyFamily
from pathglide.core.keys.families import CUBIC_FAMILIES, key_family


def test_every_family_is_registered_with_its_parameters():
    assert KEY_FAMILIES.names() == list(KEY_FAMILY_NAMES)
    assert set(KEY_PARAMS) == set(KEY_FAMILY_NAMES)
    assert KEY_FAMILIES.entry("kochanek-bartels").parameter_names == ("tension", "continuity", "bias")
    assert KEY_FAMILIES.entry("catmull-rom").parameter_names == ("tension",)
    assert set(CUBIC_FAMILIES) == set(KEY_FAMILY_NAMES) - {"lagrange"}


def test_text_round_trip_and_typed_values():
    family = KEY_FAMILIES.parse("kochanek-bartels:bias=-0.25,tension=0.5")
    assert family == KeyFamily("kochanek-bartels", (("tension", 0.5), ("bias", -0.25)))  # declared order
    assert family.value("continuity") == 0.0 and family.value("bias") == -0.25
    assert KEY_FAMILIES.parse(family.to_text()) == family
    assert KEY_FAMILIES.build("catmull-rom", tension=1) == KeyFamily("catmull-rom", (("tension", 1.0),))
    assert KeyFamily() == KEY_FAMILIES.parse("catmull-rom")
    assert key_family("linear") == KeyFamily("linear")
    assert dataclasses.is_dataclass(KeyFamily)
    with pytest.raises(dataclasses.FrozenInstanceError):
        family.name = "linear"  # type: ignore[misc]
    assert not KEY_FAMILIES.parse("bspline").interpolating and KEY_FAMILIES.parse("hermite").cubic
    assert all(KEY_FAMILIES.entry(n).description for n in KEY_FAMILY_NAMES)


@pytest.mark.parametrize("text, name, match", [
    ("kochanek-bartels:tension=1.5", "tension", "`tension` must be between -1 and 1, got 1.5"),
    ("kochanek-bartels:bias=-2", "bias", "`bias` must be between -1 and 1"),
    ("catmull-rom:continuity=0.2", "continuity", "takes no 'continuity'"),
    ("catmull-rom:tenson=0.2", "tenson", "did you mean 'tension'"),
    ("catmul-rom", "family", "did you mean 'catmull-rom'"),
    ("kochanek-bartels:tension=x", "tension", "must be a number"),
    ("kochanek-bartels:tension=nan", "tension", "finite"),
])
def test_bad_text_is_named(text, name, match):
    with pytest.raises(InvalidParameterError, match=match) as info:
        KEY_FAMILIES.parse(text)
    assert info.value.parameter == name


def test_bad_construction_is_named():
    with pytest.raises(InvalidParameterError, match="did you mean") as info:
        KeyFamily("natural")
    assert info.value.parameter == "family"
    with pytest.raises(InvalidParameterError, match="`tension` must be a finite number") as info:
        KeyFamily("catmull-rom", (("tension", "0.5"),))  # type: ignore[arg-type]
    with pytest.raises(InvalidParameterError, match="`parameters`"):
        KeyFamily("catmull-rom", 3)  # type: ignore[arg-type]
    with pytest.raises(InvalidParameterError, match="`family`"):
        key_family(None)
