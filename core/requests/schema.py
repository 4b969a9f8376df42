"""The option schema: each option of a request declared once, every front end built from it.

An options dataclass (:class:`~.options.BakeOptions`, :class:`~.smooth.SmoothOptions`)
declares each field with :func:`option`: its default, its value kind (:mod:`.values`),
its help text and unit, its name in each front end and whether presets may set it.
From that one declaration:

- the command line's flags (:meth:`Schema.add_arguments`, :meth:`Schema.from_cli`);
- the TOML keys of shot files and presets (:meth:`Schema.read`, :meth:`Schema.to_data`,
  :meth:`Schema.preset_keys`), and the reference page ``docs/options.md``
  (:func:`reference`);
- the Python API's keywords, signature and docstring (:meth:`Schema.read`,
  :meth:`Schema.signature`, :meth:`Schema.docstring`);
- the panel's simple properties (``addon/settings/properties.py`` builds them with the
  option's label, help and default; a test holds the others to the schema);
- messages in each front end's words (:meth:`Schema.translate`: ```speed``` becomes
  ``--speed`` on the command line, "Speed" in the panel, ``speed=`` in Python).

Adding an option is its field here plus the code that uses it.
"""

from __future__ import annotations

import argparse
import dataclasses
import inspect
import re
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any, Literal

from ..errors import PathglideError, SpecError
from ..registry import did_you_mean
from .values import Value

Frontend = Literal["cli", "panel", "python", "toml"]

#: Sections options are grouped in (command-line help, the API docstring, docs).
SECTIONS = {
    "path": "What to follow",
    "frames": "When",
    "timing": "Speed along the path",
    "orientation": "Orientation",
    "keys": "The keys written",
    "display": "What is shown",
    "source": "What to smooth",
    "smoothing": "How to smooth",
    "surface": "Where the path runs",
    "surface_result": "What is made",
    "avoid": "What to avoid",
    "avoid_result": "The route made",
    "channels": "Which keys",
    "interpolation": "How they are interpolated",
    "key_timing": "Speed over the key poses",
}


@dataclasses.dataclass(frozen=True)
class Option:
    """One option, as every front end knows it.

    Attributes
    ----------
    name : str
        The field name, the TOML key and the Python keyword (``"fit_order"``).
    value : Value
        How values are checked and read (:mod:`.values`).
    help : str
        One sentence: command-line help, API docstring, panel tooltip.
    section : str
        A key of :data:`SECTIONS`.
    unit : str
        The unit of a number (``"frames"``, ``"scene units per second"``), if any.
    flag : str or None
        The command-line flag; ``""`` derives ``--fit-order`` from the name, None
        means the option is not on the command line.
    metavar : str
        The command line's placeholder (default: the value kind's).
    panel : str or None
        The property of ``object.pathglide`` that shows the option, or None.
    label : str
        The panel's label for it.
    place : str
        The sub-panel it is in (``"Bake"``); messages in the panel name the control as
        ``"Bake › Replace Keys"``.
    generated : bool
        The panel property is made from this declaration (label, help, default), and
        read and set with it.
    preset : str or None
        Which presets may set it: ``"timing"`` (timing and motion presets),
        ``"motion"`` (motion presets), or None (what and when are never in a preset).
    """

    name: str
    value: Value[Any]
    help: str
    section: str
    unit: str = ""
    flag: str | None = ""
    metavar: str = ""
    panel: str | None = None
    label: str = ""
    place: str = ""
    generated: bool = False
    preset: str | None = None

    @property
    def cli_flag(self) -> str | None:
        """The flag, derived from the name unless given; None when not on the command line."""
        if self.flag is None:
            return None
        return self.flag or "--" + self.name.replace("_", "-")

    @property
    def title(self) -> str:
        """The panel's label, or the name in words."""
        return self.label or self.name.replace("_", " ").title()

    def spelled(self, frontend: Frontend) -> str | None:
        """The option's name in a front end (``--replace``, ``"Replace Keys"``), or None
        when that front end has no control of its own for it."""
        if frontend == "cli":
            return self.cli_flag
        if frontend == "panel" and self.panel:
            return f'"{self.place} › {self.title}"' if self.place else f'"{self.title}"'
        return None


def option(
    default: Any,
    value: Value[Any],
    help: str,  # noqa: A002 - the word the schema uses
    section: str,
    **front_ends: Any,
) -> Any:
    """Declare a field of an options dataclass as an option (see the module).

    ``front_ends`` are the other :class:`Option` attributes (``unit``, ``flag``,
    ``metavar``, ``panel``, ``label``, ``place``, ``generated``, ``preset``).
    """
    if section not in SECTIONS:
        raise ValueError(f"unknown section {section!r}")
    spec = {"value": value, "help": help, "section": section, **front_ends}
    return dataclasses.field(default=default, metadata={"option": spec})


class _GivenOnce(argparse.Action):
    """argparse's ``store``, refusing a second occurrence of the flag."""

    def __call__(self, parser: argparse.ArgumentParser, namespace: argparse.Namespace, values: Any,
                 option_string: str | None = None) -> None:
        before = getattr(namespace, self.dest, None)
        if before is not None:
            shown = " ".join(map(str, before)) if isinstance(before, list) else before
            now = " ".join(map(str, values)) if isinstance(values, list) else values
            parser.error(f"{option_string} is given twice ({shown} and {now}); it takes one value. To bake with "
                         "several values (several bones, paths ...), give one [[bake]] entry each in a --spec file.")
        setattr(namespace, self.dest, values)


class Schema:
    """The options of one request type, in declaration order."""

    def __init__(self, cls: type) -> None:
        self.cls = cls
        self.options: dict[str, Option] = {}
        self.defaults: dict[str, Any] = {}
        for f in dataclasses.fields(cls):
            spec = f.metadata.get("option")
            if spec is None:
                continue
            self.options[f.name] = Option(name=f.name, **spec)
            self.defaults[f.name] = f.default
        self._by_flag = {o.cli_flag: o for o in self.options.values() if o.cli_flag}

    def __iter__(self) -> Any:
        return iter(self.options.values())

    def __getitem__(self, name: str) -> Option:
        return self.options[name]

    def __contains__(self, name: object) -> bool:
        return name in self.options

    def names(self) -> tuple[str, ...]:
        return tuple(self.options)

    def preset_keys(self, kind: str) -> tuple[str, ...]:
        """The options a preset of ``kind`` (``"motion"``, ``"timing"``) may set."""
        kinds = {"timing": ("timing",), "motion": ("timing", "motion")}[kind]
        return tuple(o.name for o in self.options.values() if o.preset in kinds)

    # ------------------------------------------------------------------ checking (inside)
    def check_fields(self, instance: Any) -> None:
        """Check and normalise every field of a new instance (``__post_init__`` calls it)."""
        for name, opt in self.options.items():
            value = getattr(instance, name)
            if value is None:
                continue
            object.__setattr__(instance, name, opt.value.check(value, name))

    # ------------------------------------------------------------------ reading (edges)
    def read(
        self,
        data: Mapping[str, Any],
        where: str,
        base_dir: Path | None = None,
        unknown: str = "key",
        error: type[PathglideError] = SpecError,
    ) -> dict[str, Any]:
        """Typed values from a mapping of TOML values or Python arguments.

        Only the keys given are read (``None`` is kept for options whose default is
        None, and refused by the others); rules between options are left to the
        dataclass.

        Parameters
        ----------
        data : mapping
            Option names to values: text is parsed, lists become tuples, a CSV
            file name (for a table) becomes rows, read relative to ``base_dir``.
        where : str
            What the mapping is (``"shot.toml, [[bake]] 2"``), prefixing messages
            (``""``: no prefix, for the Python API, whose caller knows).
        unknown : str
            What an unknown name is called in its message (``"key"``, ``"keyword"``).
        error : type
            The exception raised (its ``parameter`` names the option).

        Raises
        ------
        SpecError (or ``error``)
            An unknown name (the closest suggested) or a bad value.
        """
        out: dict[str, Any] = {}
        for key, raw in data.items():
            opt = self.options.get(key)
            if opt is None:
                hint = did_you_mean(key, self.options, "known " + unknown + "s")
                raise error(f"{_prefix(where)}unknown {unknown} {key!r}{hint}.", key)
            try:
                # None is "not given" where that is the default; elsewhere a value is needed.
                none_ok = raw is None and self.defaults[key] is None
                out[key] = None if none_ok else opt.value.from_data(raw, key, base_dir)
            except PathglideError as exc:
                raise error(f"{_prefix(where)}{exc}", exc.parameter) from None
        return out

    def build(self, values: Mapping[str, Any], where: str, base: Any = None, error: type[PathglideError] = SpecError) -> Any:
        """An instance from typed values (defaults, or ``base``'s values, for the rest)."""
        try:
            return dataclasses.replace(base, **values) if base is not None else self.cls(**values)
        except PathglideError as exc:
            raise error(f"{_prefix(where)}{exc}", exc.parameter) from None

    def from_mapping(self, data: Mapping[str, Any], where: str, base_dir: Path | None = None, base: Any = None) -> Any:
        """:meth:`read` then :meth:`build`: a TOML table as options."""
        return self.build(self.read(data, where, base_dir), where, base)

    # ------------------------------------------------------------------ writing
    def to_data(self, instance: Any, names: Iterable[str] | None = None) -> dict[str, Any]:
        """Fields as TOML-friendly values; ``None`` is left out."""
        out: dict[str, Any] = {}
        for name in names or self.options:
            value = getattr(instance, name)
            if value is not None:
                out[name] = self.options[name].value.to_data(value)
        return out

    def changed(self, instance: Any) -> dict[str, Any]:
        """The fields that differ from their defaults, as TOML-friendly values."""
        return self.to_data(instance, [n for n in self.options if getattr(instance, n) != self.defaults[n]])

    # ------------------------------------------------------------------ command line
    def add_arguments(self, parser: Any) -> None:
        """Add a flag per option to an argparse parser, grouped by section."""
        groups: dict[str, Any] = {}
        for opt in self.options.values():
            flag = opt.cli_flag
            if flag is None:
                continue
            if opt.section not in groups:
                groups[opt.section] = parser.add_argument_group(SECTIONS[opt.section].lower())
            kwargs: dict[str, Any] = {"dest": opt.name, "help": self.help_text(opt), "default": None}
            kwargs.update(opt.value.argparse())
            if kwargs.get("action") != "store_true":
                kwargs.setdefault("metavar", opt.metavar or opt.value.metavar)
            # A flag that takes one value, given twice, would keep the last silently.
            kwargs.setdefault("action", _GivenOnce)
            groups[opt.section].add_argument(flag, **kwargs)

    def help_text(self, opt: Option) -> str:
        """The help of an option with its unit and its default."""
        text = opt.help
        if opt.unit:
            text += f" ({opt.unit})"
        default = self.defaults[opt.name]
        if default is not None and default is not False:
            text += f" [default: {opt.value.to_data(default)}]"
        return text.replace("%", "%%")

    def given(self, args: Any) -> dict[str, Any]:
        """The options given on the command line, as argparse left them."""
        return {name: getattr(args, name) for name in self.options if getattr(args, name, None) is not None}

    def from_cli(self, args: Any, where: str = "command line") -> dict[str, Any]:
        """Typed values of the flags given (CSV file names read relative to the current folder).

        Raises
        ------
        PathglideError
            A bad value, or a CSV file that cannot be read.
        """
        out: dict[str, Any] = {}
        for name, raw in self.given(args).items():
            out[name] = self.options[name].value.from_cli(raw, name)
        return out

    # ------------------------------------------------------------------ Python API
    def signature(self, leading: Iterable[inspect.Parameter] = (), trailing: Iterable[inspect.Parameter] = ()) -> inspect.Signature:
        """A keyword-only parameter per option (with its default), between the given ones."""
        params = list(leading)
        taken = {p.name for p in params} | {p.name for p in trailing}
        params += [
            inspect.Parameter(name, inspect.Parameter.KEYWORD_ONLY, default=self.defaults[name])
            for name in self.options
            if name not in taken
        ]
        return inspect.Signature(params + list(trailing))

    def docstring(self, skip: Iterable[str] = ()) -> str:
        """The numpydoc ``Parameters`` entries of every option, grouped by section."""
        lines: list[str] = []
        skipped = set(skip)
        section = None
        for opt in self.options.values():
            if opt.name in skipped:
                continue
            if opt.section != section:
                section = opt.section
                lines.append(f"    .. {SECTIONS[section]}")
            lines.append(f"    {opt.name} : {opt.value.python}, default {self.defaults[opt.name]!r}")
            lines.append(f"        {opt.help}" + (f" ({opt.unit})." if opt.unit else ""))
        return "\n".join(lines)

    # ------------------------------------------------------------------ messages
    def translate(self, message: str, frontend: Frontend) -> str:
        """A message with every ```option``` spelled as ``frontend`` spells it."""
        if frontend in ("python", "toml"):
            return message

        def spell(match: re.Match[str]) -> str:
            opt = self.options.get(match.group(1))
            spelled = opt.spelled(frontend) if opt is not None else None
            return spelled or match.group(0)

        return re.sub(r"`([a-z_]+)`", spell, message)


def _prefix(where: str) -> str:
    return f"{where}: " if where else ""


_SCHEMAS: dict[type, Schema] = {}


def schema_of(cls: type) -> Schema:
    """The schema of an options dataclass (made once)."""
    if cls not in _SCHEMAS:
        _SCHEMAS[cls] = Schema(cls)
    return _SCHEMAS[cls]
