"""Presets: small TOML files of bake settings, read by the panel, CLI and tests.

Two kinds.  A *motion* preset sets how to move (never what or when)::

    label = "Ease In and Out"
    description = "Starts and stops smoothly, facing along the path"
    timing = "sine"
    orientation = "tangent"

A *timing* preset sets only the distance-time function: a named one, or keys::

    label = "Backs Up"
    timing_keys = [[0, 0], [0.3, 0.45], [0.5, 0.3], [1, 1]]

Factory presets ship in the package's ``presets/<kind>`` folders; user presets live
in the extension's user folder and take precedence over a factory preset of the same
name.
"""

from __future__ import annotations

import dataclasses
import json
import math
import re
import tomllib
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from ..errors import SpecError
from ..files import write_text_atomic
from ..registry import did_you_mean
from .options import OPTIONS, BakeOptions, check_partial, read_options
from .timing_presets import FACTORY_PRESET_ROOT

FACTORY_PRESET_DIR = FACTORY_PRESET_ROOT / "motion"

#: Fields of BakeOptions each kind of preset may set (the schema says which).
KIND_KEYS = {kind: OPTIONS.preset_keys(kind) for kind in ("motion", "timing")}
PRESET_KEYS = KIND_KEYS["motion"]
_TIMING_KEYS = KIND_KEYS["timing"]
_META_KEYS = ("label", "description")
#: Keys of presets saved before the up reference arrived: ``forward``/``up`` were the
#: local axes then (a preset cannot name objects, so ``up`` is never the reference).
_LEGACY_KEYS = {"forward": "forward_axis", "up": "up_axis"}


@dataclasses.dataclass(frozen=True)
class Preset:
    """One preset.

    Attributes
    ----------
    name : str
        Identifier: the file name without ``.toml`` (``"ease-in-out"``).
    label : str
        Name shown in menus.
    description : str
        One sentence for tooltips and ``pathglide presets``.
    values : dict
        The BakeOptions fields it sets.
    path : Path
        The file it was read from.
    is_user : bool
        True for a user preset (removable), False for a factory one.
    """

    name: str
    label: str
    description: str
    values: Mapping[str, Any]
    path: Path
    is_user: bool

    def apply(self, options: BakeOptions) -> BakeOptions:
        """``options`` with this preset's values; raises SpecError if they clash.

        A preset that sets the timing replaces all of it (a named function, keys or a
        sketch), so keys from before do not linger.
        """
        values = dict(self.values)
        if any(k in values for k in _TIMING_KEYS):
            values = {"timing": "sine", "timing_keys": None, "velocity_keys": None, **values}
        return read_options(values, f"preset {self.name!r}", base=options)


def load_preset(path: Path, is_user: bool = False, kind: str = "motion") -> Preset:
    """Read one preset file.

    Raises
    ------
    SpecError
        Invalid TOML (with its line), an unknown key, or an invalid value.
    """
    path = Path(path)
    where = f"preset {path.name}"
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise SpecError(f"{where}: invalid TOML: {exc}.", str(path)) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise SpecError(f"{where}: cannot read it: {exc}.", str(path)) from None
    values = {_LEGACY_KEYS.get(k, k): v for k, v in data.items() if k not in _META_KEYS}
    allowed = KIND_KEYS[kind]
    for key in values:
        if key not in allowed:
            raise SpecError(
                f"{where}: key {key!r} cannot be set by a {kind} preset (allowed: {', '.join(allowed + _META_KEYS)}).",
                key,
            )
    for key in _META_KEYS:
        if key in data and not isinstance(data[key], str):
            raise SpecError(f"{where}: {key!r} must be text.", key)
    check_partial(values, where, path.parent)
    name = path.stem
    label = data.get("label") or name.replace("-", " ").title()
    return Preset(name, label, data.get("description", ""), values, path, is_user)


def load_presets(factory_dir: Path | None = None, user_dir: Path | None = None, kind: str = "motion") -> dict[str, Preset]:
    """Every preset of a kind by name, factory first, then user presets (which override).

    A broken user preset file is skipped rather than hiding every other preset; use
    :func:`load_preset` on it to see the error.
    """
    if kind not in KIND_KEYS:
        raise SpecError(f"Unknown preset kind {kind!r}; choose one of {', '.join(KIND_KEYS)}.", "kind")
    factory = Path(factory_dir) if factory_dir is not None else FACTORY_PRESET_ROOT / kind
    found: dict[str, Preset] = {}
    for folder, is_user in ((factory, False), (Path(user_dir) if user_dir else None, True)):
        if folder is None or not folder.is_dir():
            continue
        for path in sorted(folder.glob("*.toml")):
            try:
                found[path.stem] = load_preset(path, is_user, kind)
            except SpecError:
                if not is_user:
                    raise
    return found


def find_preset(presets: Mapping[str, Preset], wanted: object, where: str = "") -> Preset:
    """The preset called ``wanted``: by its name (``"camera-chase"``) or its label
    (``"Camera: Chase (Look Ahead)"``, in any case).

    Raises
    ------
    SpecError
        No such preset; the closest name is suggested.
    """
    prefix = f"{where}: " if where else ""
    if isinstance(wanted, str):
        if wanted in presets:
            return presets[wanted]
        by_label = {p.label.casefold(): p for p in presets.values()}
        if wanted.strip().casefold() in by_label:
            return by_label[wanted.strip().casefold()]
    known = "none" if not presets else ", ".join(sorted(presets))
    hint = did_you_mean(str(wanted), presets, "presets") if presets else f" (presets: {known})"
    raise SpecError(f"{prefix}unknown preset {wanted!r}{hint}.", "preset")


def preset_file_name(label: str) -> str:
    """A safe file stem for a preset label: ``"My Chase!"`` -> ``"my-chase"``."""
    stem = re.sub(r"[^\w]+", "-", label.strip().lower(), flags=re.UNICODE).strip("-")
    if not stem:
        raise SpecError(f"A preset name must contain a letter or digit, got {label!r}.", "name")
    return stem


def _toml_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        if isinstance(value, float) and not math.isfinite(value):
            raise SpecError(f"Cannot store {value!r} in a preset.", "value")
        return repr(value)
    if isinstance(value, str):
        # JSON string escapes are valid TOML basic-string escapes.
        return json.dumps(value, ensure_ascii=False)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    raise SpecError(f"Cannot store a {type(value).__name__} in a preset.", "value")


def dump_toml(values: Mapping[str, Any]) -> str:
    """A flat TOML document (scalars and lists only)."""
    return "".join(f"{key} = {_toml_value(value)}\n" for key, value in values.items())


def save_preset(directory: Path, label: str, values: Mapping[str, Any], description: str = "", kind: str = "motion") -> Path:
    """Write a user preset; returns its path.  Keys the kind does not hold are dropped."""
    kept = {k: v for k, v in values.items() if k in KIND_KEYS[kind] and v is not None}
    name = preset_file_name(label)
    path = Path(directory) / f"{name}.toml"
    check_partial(kept, f"preset {path.name}")
    meta = {"label": label.strip(), "description": description}
    Path(directory).mkdir(parents=True, exist_ok=True)  # the user's preset folder, on first use
    write_text_atomic(path, dump_toml({**meta, **kept}))
    return path


def remove_preset(preset: Preset) -> None:
    """Delete a user preset's file (factory presets cannot be removed)."""
    if not preset.is_user:
        raise SpecError(f"{preset.label!r} is a factory preset; only user presets can be removed.", "preset")
    Path(preset.path).unlink(missing_ok=True)

