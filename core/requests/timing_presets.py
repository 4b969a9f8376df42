"""The timing a request describes, and factory timing presets named as timings.

A timing is stated three ways -- a named function (``timing``), keys
(``timing_keys``) or a velocity sketch (``velocity_keys``) -- and keys win over the
function.  :func:`effective_timing` is that rule, used by bake options and timing
presets alike.

``--timing backs-up`` names a factory timing preset (``presets/timing/*.toml``).  Such
names are resolved here, where text arrives, by :data:`FACTORY_TIMINGS`: a registry
filled from the preset files the first time a name is looked up.
"""

from __future__ import annotations

import tomllib
from pathlib import Path

from ..errors import InvalidParameterError, SpecError
from ..registry import Registry
from ..timing import TIMINGS, DistanceFunction, KeyedTiming, SineEase, VelocitySketch
from .values import Table

#: Folder of the factory presets shipped with the package (one subfolder per kind).
FACTORY_PRESET_ROOT = Path(__file__).resolve().parents[2] / "presets"

#: Keys of a smooth distance-time curve (normalised): rows (t, s[, v[, a]]).
TIMING_KEYS = Table(("t", "s", "v", "a"), 2)
#: A velocity sketch: rows (t, v), scaled to cover the path exactly.
VELOCITY_KEYS = Table(("t", "v"), 2)
#: What a timing preset may set.
TIMING_PRESET_KEYS = ("timing", "timing_keys", "velocity_keys")

Rows = tuple[tuple[float, ...], ...]


def effective_timing(
    timing: DistanceFunction | None, timing_keys: Rows | None = None, velocity_keys: Rows | None = None
) -> DistanceFunction:
    """The distance-time function: keys or a sketch when given, else ``timing`` (sine by default).

    Raises
    ------
    InvalidParameterError
        Both keys and a sketch, or keys the function refuses.
    """
    if timing_keys is not None and velocity_keys is not None:
        raise InvalidParameterError("Give timing keys or velocity keys, not both.", "velocity_keys")
    if timing_keys is not None:
        return KeyedTiming(timing_keys)
    if velocity_keys is not None:
        return VelocitySketch(velocity_keys)
    return timing if timing is not None else SineEase()


def read_timing_preset(path: Path) -> DistanceFunction:
    """The distance-time function a timing preset file sets.

    Raises
    ------
    SpecError
        Unreadable TOML, or a timing the file states badly.
    """
    where = f"preset {path.name}"
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError) as exc:
        raise SpecError(f"{where}: cannot read it: {exc}.", str(path)) from None
    try:
        timing = TIMINGS.parse(data["timing"]) if isinstance(data.get("timing"), str) else None
        keys = TIMING_KEYS.from_data(data["timing_keys"], "timing_keys", path.parent) if "timing_keys" in data else None
        sketch = VELOCITY_KEYS.from_data(data["velocity_keys"], "velocity_keys", path.parent) if "velocity_keys" in data else None
        return effective_timing(timing, keys, sketch)
    except InvalidParameterError as exc:
        raise SpecError(f"{where}: {exc}", exc.parameter) from None


class _FactoryTimings(Registry[DistanceFunction]):
    """The factory timing presets, read from their files on first use."""

    def __init__(self, folder: Path) -> None:
        super().__init__("timing", "timing preset")
        self.folder = folder
        self._loaded = False

    def _load(self) -> None:
        if self._loaded:
            return
        self._loaded = True
        for path in sorted(self.folder.glob("*.toml")):
            timing = read_timing_preset(path)
            self.add(path.stem, lambda timing=timing: timing, (), path.stem)

    def names(self) -> list[str]:
        self._load()
        return super().names()

    def __contains__(self, name: object) -> bool:
        self._load()
        return super().__contains__(name)

    def lookup(self, name: str) -> DistanceFunction | None:
        """The timing of the factory preset called ``name``, or None."""
        return self.build(name) if name in self else None


#: Factory timing presets by name (``"backs-up"``).
FACTORY_TIMINGS = _FactoryTimings(FACTORY_PRESET_ROOT / "timing")
