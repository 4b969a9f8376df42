"""Shot lists: a whole show of bakes in one TOML file (``pathglide batch``).

A shot list names shots, each a ``.blend`` to bake into another with a shot file of
``pathglide bake --spec`` (:mod:`.shot`)::

    [defaults]                  # optional, for every shot
    spec = "bake.toml"

    [[shot]]                    # one or more
    input = "shots/sh010.blend" # required
    output = "baked/sh010.blend" # required, a .blend
    spec = "sh010.toml"         # optional: overrides the default

Paths are relative to the shot list's folder.  Everything a list states badly is found
before any shot starts, each message naming the key and its line: not TOML, an unknown
key, a shot without ``input`` or ``output`` or with no spec at all, two shots writing
one output, an output that is some shot's input.  What only running can tell (an input
that is missing or not a .blend, a spec naming an object that is not there) fails that
shot alone.
"""

from __future__ import annotations

import dataclasses
import os
import re
import tomllib
from pathlib import Path
from typing import Any

from ..errors import SpecError
from ..registry import did_you_mean

_TOP_KEYS = ("defaults", "shot")
_DEFAULT_KEYS = ("spec",)
_SHOT_KEYS = ("input", "output", "spec")


@dataclasses.dataclass(frozen=True)
class Shot:
    """One ``[[shot]]`` of a list.

    Attributes
    ----------
    index : int
        Its place in the list, from 0 (``pathglide batch --shot``).
    input, output, spec : Path
        Absolute.
    line : int
        Where its ``[[shot]]`` starts in the list, for messages.
    """

    index: int
    input: Path
    output: Path
    spec: Path
    line: int

    @property
    def name(self) -> str:
        """``sh010``: the input's name without ``.blend``, for progress lines."""
        return self.input.stem


@dataclasses.dataclass(frozen=True)
class ShotList:
    """The shots of a list, in order, and where the list is."""

    path: Path
    shots: tuple[Shot, ...]


def parse_shot_list(text: str, folder: Path, source: str = "shots.toml") -> ShotList:
    """Read a shot list's text; relative paths are relative to ``folder``.

    Raises
    ------
    SpecError
        Not TOML (line and column), an unknown key (its line and the closest known key), a
        shot without ``input`` or ``output``, or without a spec, an output that is not a
        ``.blend``, two shots writing one output, an output that is an input.
    """
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise SpecError(f"{source}: not TOML: {exc}.", "shot_list") from None
    lines = _TableLines(text)
    for key in data:
        if key not in _TOP_KEYS:
            raise SpecError(f"{source}, line {lines.top(key)}: unknown table or key {key!r}"
                            f"{did_you_mean(key, _TOP_KEYS)}; a shot list has [defaults] and [[shot]].", key)
    defaults = data.get("defaults", {})
    if not isinstance(defaults, dict):
        raise SpecError(f"{source}: `defaults` must be a table ([defaults]).", "defaults")
    _check_keys(defaults, _DEFAULT_KEYS, source, lambda k: lines.key("defaults", 0, k), "[defaults]")
    raw = data.get("shot")
    if not isinstance(raw, list) or not raw or not all(isinstance(s, dict) for s in raw):
        raise SpecError(f"{source}: no shots; add one or more [[shot]] tables with `input` and `output`.", "shot")
    default_spec = defaults.get("spec")
    shots: list[Shot] = []
    for i, entry in enumerate(raw):
        line = lines.table("shot", i)
        where = f"{source}, line {line} ([[shot]] {i})"
        _check_keys(entry, _SHOT_KEYS, source, lambda k, i=i: lines.key("shot", i, k), f"[[shot]] {i}")
        for key in ("input", "output"):
            if key not in entry:
                raise SpecError(f"{where}: no `{key}`; every shot needs `input` and `output` (.blend files).", key)
        spec = entry.get("spec", default_spec)
        if spec is None:
            raise SpecError(f"{where}: no `spec`; give the shot one, or a default in [defaults].", "spec")
        paths = {}
        for key, value in (("input", entry["input"]), ("output", entry["output"]), ("spec", spec)):
            if not isinstance(value, str) or not value.strip():
                raise SpecError(f"{where}: `{key}` must be a file name, got {value!r}.", key)
            paths[key] = Path(os.path.abspath(folder / value))
        if paths["output"].suffix.lower() != ".blend":
            raise SpecError(f"{where}: `output` must be a .blend file, got {entry['output']!r}.", "output")
        shots.append(Shot(i, paths["input"], paths["output"], paths["spec"], line))
    _check_outputs(shots, source)
    return ShotList(folder / source, tuple(shots))


def read_shot_list(path: str | os.PathLike[str]) -> ShotList:
    """Read a shot list file (see :func:`parse_shot_list`)."""
    p = Path(os.path.abspath(path))
    try:
        text = p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise SpecError(f"{p.name}: cannot read it: {exc}.", "shot_list") from None
    listed = parse_shot_list(text, p.parent, p.name)
    return ShotList(p, listed.shots)


def _check_keys(table: dict[str, Any], known: tuple[str, ...], source: str, line_of: Any, what: str) -> None:
    for key in table:
        if key not in known:
            raise SpecError(f"{source}, line {line_of(key)}: unknown key {key!r} in {what}{did_you_mean(key, known)} "
                            f"(a shot takes {', '.join(_SHOT_KEYS)}).", key)


def _check_outputs(shots: list[Shot], source: str) -> None:
    """No two shots write one file, and no shot writes another's input (or its own)."""
    by_output: dict[str, Shot] = {}
    inputs = {os.path.normcase(str(s.input)): s for s in shots}
    for shot in shots:
        key = os.path.normcase(str(shot.output))
        if key in by_output:
            first = by_output[key]
            raise SpecError(
                f"{source}, line {shot.line}: shots {first.index} (line {first.line}) and {shot.index} both write "
                f"{str(shot.output)!r}; give each its own output.", "output")
        by_output[key] = shot
        if key in inputs:
            other = inputs[key]
            what = "its own input" if other.index == shot.index else f"the input of shot {other.index} (line {other.line})"
            raise SpecError(f"{source}, line {shot.line}: shot {shot.index} writes {what}; inputs are never changed.",
                            "output")


class _TableLines:
    """Where tables and keys are in a TOML text (tomllib keeps no positions): the line of
    the ``k``-th ``[[name]]`` or ``[name]`` header and of a key inside it."""

    _HEADER = re.compile(r"^\s*(\[\[?)\s*([A-Za-z0-9_.-]+)\s*\]\]?")
    _KEY = re.compile(r"^\s*([A-Za-z0-9_-]+|\"[^\"]*\"|'[^']*')\s*=")

    def __init__(self, text: str) -> None:
        # (table, occurrence, key) -> line; the top level is table "" occurrence 0.
        self._keys: dict[tuple[str, int, str], int] = {}
        self._tables: dict[tuple[str, int], int] = {}
        counts: dict[str, int] = {}
        table, k = "", 0
        for number, line in enumerate(text.splitlines(), start=1):
            header = self._HEADER.match(line)
            if header:
                table = header.group(2)
                k = counts.get(table, 0)
                counts[table] = k + 1
                self._tables.setdefault((table, k), number)
                continue
            key = self._KEY.match(line)
            if key:
                self._keys.setdefault((table, k, key.group(1).strip("\"'")), number)

    def table(self, name: str, k: int) -> int:
        return self._tables.get((name, k), 0)

    def key(self, table: str, k: int, key: str) -> int:
        return self._keys.get((table, k, key), self.table(table, k))

    def top(self, key: str) -> int:
        return self._keys.get(("", 0, key)) or self._tables.get((key, 0), 0)


__all__ = ["Shot", "ShotList", "parse_shot_list", "read_shot_list"]
