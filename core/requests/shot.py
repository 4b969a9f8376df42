"""Shot files: many bakes described in one TOML file (``pathglide bake --spec``).

A shot file (every key optional unless marked; unknown keys are errors that name the key)::

    [defaults]                  # values for every [[bake]] below
    path = "FlightPath"
    frames = [1, 240]
    timing = "sine"

    [[bake]]                    # one or more
    objects = ["Drone*"]        # required: names or globs (* ? [...])
    preset = "ease-in-out"      # a preset's values, before this table's own
    orientation = "look-at"     # any bake option, by its name (docs/options.md)
    look_at = "Target"
    roll_keys = "roll.csv"      # rows inline, or a CSV file relative to this file

Values given in ``[[bake]]`` override the preset, which overrides ``[defaults]``.
"""

from __future__ import annotations

import dataclasses
import tomllib
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from ..errors import SpecError
from ..registry import did_you_mean
from .options import BakeOptions, check_partial, read_options
from .presets import Preset, find_preset

_TOP_KEYS = ("defaults", "bake")
_ENTRY_ONLY = ("objects", "preset")


@dataclasses.dataclass(frozen=True)
class ShotEntry:
    """One ``[[bake]]`` table.

    Attributes
    ----------
    objects : tuple of str
        Object names or glob patterns.
    options : BakeOptions
    where : str
        ``"shot.toml, [[bake]] 2"``, for messages.
    """

    objects: tuple[str, ...]
    options: BakeOptions
    where: str


def parse_shot(
    text: str, source: str = "spec", presets: Mapping[str, Preset] | None = None, base_dir: Path | None = None
) -> list[ShotEntry]:
    """Parse a shot file's text.

    Parameters
    ----------
    text : str
        TOML.
    source : str
        File name for messages.
    presets : mapping of str to Preset, optional
        Presets that ``preset = "..."`` may name.
    base_dir : Path, optional
        Folder that CSV file names (``timing_keys = "keys.csv"``) are relative to.

    Raises
    ------
    SpecError
        Invalid TOML (with line and column), an unknown key (with the closest known
        key), a missing ``objects`` or ``path``, or an invalid value.
    """
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise SpecError(f"{source}: invalid TOML: {exc}.", source) from None
    for key in data:
        if key not in _TOP_KEYS:
            raise SpecError(f"{source}: unknown top-level key {key!r}{did_you_mean(key, _TOP_KEYS, 'known keys')}.", key)
    defaults_table = data.get("defaults", {})
    if not isinstance(defaults_table, dict):
        raise SpecError(f"{source}: [defaults] must be a table.", "defaults")
    for key in _ENTRY_ONLY:
        if key in defaults_table:
            raise SpecError(f"{source}: [defaults] cannot set {key!r}; give it in each [[bake]].", key)
    check_partial(defaults_table, f"{source}, [defaults]", base_dir)

    tables = data.get("bake")
    if not isinstance(tables, list) or not tables:
        raise SpecError(f"{source}: no [[bake]] tables; add at least one.", "bake")
    entries = []
    for number, table in enumerate(tables, start=1):
        where = f"{source}, [[bake]] {number}"
        if not isinstance(table, dict):
            raise SpecError(f"{where}: must be a table.", "bake")
        table = dict(table)
        objects = table.pop("objects", None)
        if isinstance(objects, str):
            objects = [objects]
        if not isinstance(objects, list) or not objects or not all(isinstance(o, str) and o for o in objects):
            raise SpecError(f"{where}: 'objects' must be a name or a list of names.", "objects")
        preset_values: Mapping[str, Any] = {}
        preset_name = table.pop("preset", None)
        if preset_name is not None:
            preset_values = find_preset(presets or {}, preset_name, where).values
        # Later tables win: [defaults] < preset < this [[bake]].
        merged = {**defaults_table, **preset_values, **table}
        options = read_options(merged, where, base_dir=base_dir)
        if not options.names_a_path:
            raise SpecError(
                f"{where}: no 'path'; name the curve to follow (or give 'path_points', 'fit_positions' or "
                "'fit_object') here or in [defaults].",
                "path",
            )
        entries.append(ShotEntry(tuple(objects), options, where))
    return entries


def load_shot(path: str | Path, presets: Mapping[str, Preset] | None = None) -> list[ShotEntry]:
    """Read and parse a shot file (see :func:`parse_shot`)."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise SpecError(f"{p}: cannot read the spec file: {exc}.", str(p)) from None
    return parse_shot(text, p.name, presets, p.parent)
