"""Key interpolation options: what ``pathglide interpolate``, ``pathglide.interpolate_keys``
and the Graph Editor's Interpolate Keys ask for.

Each field of :class:`InterpolateOptions` is an option of the schema (:mod:`.schema`);
the command line's flags and the Python API's keywords are made from it.  The family is
a :class:`~..keys.families.KeyFamily` of :data:`~..keys.families.KEY_FAMILIES`
(``"kochanek-bartels:tension=0.5,continuity=0,bias=0"`` as text); a channel is written
as Blender writes a data path, with an optional array index (:func:`parse_channel`).
"""

from __future__ import annotations

import dataclasses
import math
import re
from pathlib import Path
from typing import Any

from ..datapaths import bone_prefix
from ..errors import InvalidParameterError
from ..keys.families import KEY_FAMILIES, TCB_NAMES, KeyFamily
from ..keys.slopes import ENDS
from ..timing import DistanceFunction
from .schema import Schema, option, schema_of
from .timing_presets import FACTORY_TIMINGS
from .values import Choice, FrameRange, Name, Named, Number, Table, Value, timing_value

#: How rotation channels (quaternion, Euler, axis-angle) are interpolated as rotations
#: (:func:`..rotations.quaternion.interpolate_keys`).
ROTATION_METHODS = ("bezier", "squad", "slerp")
#: End conditions of the cubic families (:func:`..keys.slopes.bezier_keys`).
KEY_ENDS = ENDS
#: Per-key parameters of Kochanek-Bartels keys, each within [-1, 1].
TCB = TCB_NAMES

Rows = tuple[tuple[float, ...], ...]

_CHANNEL = re.compile(r"^(?P<path>.*?)(?:\[(?P<index>\d+)\])?$")


def parse_channel(text: str, name: str = "channels") -> tuple[str, int | None]:
    """A channel as (data path, index or None): ``"location[2]"`` -> ``("location", 2)``,
    ``'["joint"]'`` -> ``('["joint"]', None)``, ``"rotation_quaternion"`` -> (..., None).

    A trailing ``[N]`` of digits is the array index; a quoted key (``["joint"]``) is part of
    the path.

    Raises
    ------
    InvalidParameterError
        Empty text, or a path with spaces around it or unbalanced brackets or quotes.
    """
    if not isinstance(text, str) or not text.strip():
        raise InvalidParameterError(f"`{name}` must be data paths such as 'location[2]', got {text!r}.", name)
    if text != text.strip():
        raise InvalidParameterError(f"`{name}`: {text!r} has spaces around it.", name)
    match = _CHANNEL.match(text)
    assert match is not None  # the pattern matches any text
    path, index = match.group("path"), match.group("index")
    if not path or path.count("[") != path.count("]") or path.count('"') % 2:
        raise InvalidParameterError(
            f"`{name}`: {text!r} is not a data path (write it as Blender does: location[2], [\"joint\"], "
            'pose.bones["Forearm"].rotation_euler[0]).', name,
        )
    return path, (int(index) if index is not None else None)


class Channels(Value[tuple[str, ...]]):
    """Data paths with optional indices; on the command line a repeatable flag."""

    python = "str or sequence of str"
    metavar = "DATA_PATH[INDEX]"

    def check(self, value: Any, name: str) -> tuple[str, ...]:
        items = (value,) if isinstance(value, str) else value
        if not isinstance(items, (list, tuple)) or not items:
            raise InvalidParameterError(f"`{name}` must be one or more data paths such as 'location[2]', got {value!r}.", name)
        for item in items:
            parse_channel(item, name)
        return tuple(dict.fromkeys(items))

    def from_cli(self, value: Any, name: str) -> tuple[str, ...]:
        return self.check(list(value), name)

    def from_data(self, value: Any, name: str, base_dir: Path | None = None) -> tuple[str, ...]:
        return self.check(value, name)

    def to_data(self, value: tuple[str, ...]) -> Any:
        return list(value)

    def argparse(self) -> dict[str, Any]:
        return {"action": "append"}


class KeyParams(Table):
    """Per-key Kochanek-Bartels parameters: rows (frame, tension, continuity, bias)."""

    def __init__(self) -> None:
        super().__init__(("frame", "tension", "continuity", "bias"), 4, exact=True)

    def check(self, value: Any, name: str) -> Rows:
        rows = super().check(value, name)
        if not rows:
            raise InvalidParameterError(f"`{name}` is empty: give rows frame,tension,continuity,bias.", name)
        frames = [r[0] for r in rows]
        for row in rows:
            if not all(math.isfinite(x) for x in row):
                raise InvalidParameterError(f"`{name}`: the row for frame {row[0]:g} is not finite.", name)
            for key, number in zip(TCB, row[1:]):
                if not -1.0 <= number <= 1.0:
                    raise InvalidParameterError(
                        f"`{name}`: {key} of the key at frame {row[0]:g} must lie within [-1, 1], got {number:g}.", name
                    )
        if len(set(frames)) != len(frames):
            twice = sorted({f for f in frames if frames.count(f) > 1})
            raise InvalidParameterError(f"`{name}` gives frame {twice[0]:g} twice.", name)
        return rows


@dataclasses.dataclass(frozen=True)
class InterpolateOptions:
    """Which keys to re-interpolate, by which family, and at what speed (each field is an option)."""

    object: str | None = option(
        None, Name(), "the object whose F-Curves are re-interpolated", "channels",
    )
    bone: str | None = option(
        None, Name("a bone name"), "a pose bone of the armature: channels are the bone's "
        "(location[0] stands for pose.bones[\"NAME\"].location[0]); without `channels`, every F-Curve of the bone",
        "channels",
    )
    channels: tuple[str, ...] | None = option(
        None, Channels(), "F-Curves to re-interpolate, as Blender writes their data paths: location[2], "
        "rotation_quaternion, [\"joint\"], pose.bones[\"Forearm\"].rotation_euler[0], data.energy (the object's data), "
        "data.shape_keys.key_blocks[\"Smile\"].value; without an index, every index of the path (default: every "
        "F-Curve of the object)", "channels", flag="--channel",
    )
    family: KeyFamily = option(
        KeyFamily(), Named(KEY_FAMILIES.parse, KeyFamily, "catmull-rom", to_text=lambda f: f.to_text()),
        "the interpolation family and its parameters: catmull-rom (cardinal with tension=T), "
        "kochanek-bartels:tension=T,continuity=C,bias=B (each within [-1, 1]), natural-cubic, hermite (the slopes "
        "of the keys' handles), parabolic, bspline (approximating: the curve no longer passes through the keys), "
        "lagrange (one polynomial: it oscillates past a few keys), linear",
        "interpolation",
    )
    ends: str = option(
        "natural", Choice(KEY_ENDS),
        "end conditions of the cubic families: natural (no curvature at the end keys), clamped (flat: zero slope), "
        "extrapolate (a phantom key continues the end interval in a straight line) or not-a-knot (the end "
        "segments are one cubic with their neighbours; for parabolic, Overhauser's end parabolas)", "interpolation",
    )
    key_params: Rows | None = option(
        None, KeyParams(), "per-key Kochanek-Bartels parameters: rows frame,tension,continuity,bias (each within "
        "[-1, 1]); keys without a row take the family's", "interpolation", metavar="KEYS.csv",
    )
    tolerance: float = option(
        1e-4, Number(positive=True, what="a positive number"),
        "families that are not cubic (lagrange): the largest error of the Bézier keys written, relative to the "
        "channel's range of values (the fewest extra keys that reach it)", "interpolation",
    )
    rotation: str = option(
        "bezier", Choice(ROTATION_METHODS),
        "rotation channels (quaternion, Euler, axis-angle) are interpolated as rotations, written one key per "
        "frame: bezier (de Casteljau-slerp Bézier through the keys), squad or slerp", "interpolation",
    )
    timing: DistanceFunction | None = option(
        None, timing_value(FACTORY_TIMINGS.lookup),
        "speed control: move the channels together through their key poses (one curve in value space) at this "
        "distance-time function between `frames`, baked one key per frame: constant (constant speed in value "
        "space), sine, sine-cruise:k1=0.2,k2=0.8, ...", "key_timing",
    )
    frames: tuple[int, int] | None = option(
        None, FrameRange(), "speed control: the first and last frame of the move through the key poses",
        "key_timing",
    )

    def __post_init__(self) -> None:
        INTERPOLATE_OPTIONS.check_fields(self)
        if self.object is None or not self.object.strip():
            raise InvalidParameterError("Name the object whose keys to interpolate (`object`).", "object")
        if (self.timing is None) != (self.frames is None):
            given, missing = ("timing", "frames") if self.frames is None else ("frames", "timing")
            raise InvalidParameterError(
                f"Speed control over the key poses needs both `timing` and `frames`; `{given}` was given without "
                f"`{missing}`.", missing,
            )

    @property
    def retimed(self) -> bool:
        """Whether the channels move through their key poses at a timing of their own."""
        return self.timing is not None

    @property
    def channel_paths(self) -> list[tuple[str, int | None]]:
        """The channels as (full data path, index or None), the bone's prefix added."""
        prefix = bone_prefix(self.bone) + "." if self.bone is not None else ""
        out = []
        for text in self.channels or ():
            path, index = parse_channel(text)
            if prefix and not path.startswith(("pose.bones[", "data.")):
                path = prefix + path
            out.append((path, index))
        return out


#: The schema of key interpolation options.
INTERPOLATE_OPTIONS: Schema = schema_of(InterpolateOptions)
