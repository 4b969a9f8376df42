"""Named methods and their parameters: timing functions, orientation methods, path
families, smoothing methods -- one registry each, one way to build from a name.

A :class:`Registry` maps a name (``"sine-cruise"``) to a builder and the parameters it
takes, each with a type.  Code builds typed values with :meth:`Registry.build`
(``TIMINGS.build("sine-cruise", k1=0.2)``); the front ends, where text arrives (the
command line, TOML files, strings given to the Python API), use the one parser of the
``NAME[:key=value,...]`` syntax, :meth:`Registry.parse`
(``TIMINGS.parse("sine-cruise:k1=0.2")``).  Adding a method is one registration: the
command line, the shot files, the API and the messages all learn it from there.

Messages name the method and the parameter, and suggest the closest name::

    Unknown timing 'sin-cruise' (did you mean 'sine-cruise'?).
    Timing 'sine' takes no 'k1' (it takes no parameters).
    Orientation 'tangent': unknown parameter 'rol' (did you mean 'roll'?).
    Timing 'back-out': `overshoot` must be a number, got 'fast'.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
from collections.abc import Callable, Iterable, Iterator, Mapping
from typing import Any, Generic, TypeVar

from .errors import InvalidParameterError

T = TypeVar("T")

#: Words accepted for a true or false parameter, in any case.
TRUE_WORDS = ("true", "yes", "on", "1")
FALSE_WORDS = ("false", "no", "off", "0")


def did_you_mean(word: str, choices: Iterable[str], what: str = "choices") -> str:
    """A parenthesised hint for an unknown name: the closest choice, or all of them.

    ``did_you_mean("timming", ["timing", "path"])`` gives ``" (did you mean 'timing'?)"``.
    """
    options = sorted(choices)
    close = difflib.get_close_matches(word, options, n=1)
    if close:
        return f" (did you mean {close[0]!r}?)"
    if len(options) <= 12:
        return f" ({what}: {', '.join(options)})"
    return ""


def parse_choice(text: str, what: str) -> tuple[str, dict[str, str]]:
    """Split ``"name:key=value,key=value"`` into the name and its raw parameters.

    The grammar alone; :meth:`Registry.parse` also converts and checks the values.

    Parameters
    ----------
    text : str
        The option text, e.g. ``"sine-cruise:k1=0.2,k2=0.8"``.
    what : str
        The option's name (``"timing"``), used in error messages.

    Returns
    -------
    name : str
    params : dict of str to str
        Values are left as text.

    Raises
    ------
    InvalidParameterError
        Empty name, a parameter without ``=``, an empty key, or a repeated key.
    """
    if not isinstance(text, str):
        raise InvalidParameterError(f"`{what}` must be text, got {type(text).__name__}.", what)
    name, sep, rest = text.strip().partition(":")
    name = name.strip()
    if not name:
        raise InvalidParameterError(f"`{what}` needs a name, got {text!r}.", what)
    params: dict[str, str] = {}
    if sep:
        for item in rest.split(","):
            key, eq, value = item.partition("=")
            key = key.strip()
            if not eq or not key:
                raise InvalidParameterError(
                    f"`{what}` parameters must look like key=value, got {item.strip()!r} in {text!r}.",
                    what,
                )
            if key in params:
                raise InvalidParameterError(f"`{what}` parameter {key!r} is given twice.", what)
            params[key] = value.strip()
    return name, params


@dataclasses.dataclass(frozen=True)
class Parameter:
    """One parameter of a registered method.

    Attributes
    ----------
    name : str
        As written in text (``"bank_limit"``) and as the builder's keyword.
    kind : type
        ``float``, ``int``, ``bool`` or ``str``: how text is converted.
    help : str
        One line for documentation and tooltips.
    """

    name: str
    kind: type = float
    help: str = ""

    def convert(self, text: str, where: str) -> Any:
        """The parameter's value from text; ``where`` prefixes messages."""
        if self.kind is bool:
            low = text.lower()
            if low in TRUE_WORDS:
                return True
            if low in FALSE_WORDS:
                return False
            raise InvalidParameterError(f"{where}: `{self.name}` must be true or false, got {text!r}.", self.name)
        if self.kind is str:
            return text
        try:
            number = float(text)
        except ValueError:
            raise InvalidParameterError(f"{where}: `{self.name}` must be a number, got {text!r}.", self.name) from None
        if self.kind is int:
            if not number.is_integer():
                raise InvalidParameterError(f"{where}: `{self.name}` must be a whole number, got {text!r}.", self.name)
            return int(number)
        if not math.isfinite(number):
            raise InvalidParameterError(f"{where}: `{self.name}` must be finite, got {text!r}.", self.name)
        return number


@dataclasses.dataclass(frozen=True)
class Entry(Generic[T]):
    """A registered method: its name, builder, parameters and description."""

    name: str
    build: Callable[..., T]
    parameters: tuple[Parameter, ...] = ()
    description: str = ""

    @property
    def parameter_names(self) -> tuple[str, ...]:
        return tuple(p.name for p in self.parameters)


class Registry(Generic[T]):
    """Methods of one kind by name (see the module).

    Parameters
    ----------
    option : str
        The option whose values these are (``"timing"``, ``"orientation"``), named by
        messages about an unknown method.
    label : str
        How messages call one method (``"timing"``, ``"smoothing method"``).
    """

    def __init__(self, option: str, label: str | None = None) -> None:
        self.option = option
        self.label = label or option
        self._entries: dict[str, Entry[T]] = {}

    # ------------------------------------------------------------------ registering
    def add(
        self, name: str, build: Callable[..., T], parameters: Iterable[Parameter] = (), description: str = ""
    ) -> Entry[T]:
        """Register ``build`` under ``name``; ``build(**params)`` makes the value."""
        if name in self._entries:
            raise ValueError(f"{self.label} {name!r} is registered twice")
        entry = Entry(name, build, tuple(parameters), description)
        self._entries[name] = entry
        return entry

    # ------------------------------------------------------------------ looking up
    def __contains__(self, name: object) -> bool:
        return name in self._entries

    def __iter__(self) -> Iterator[str]:
        return iter(self._entries)

    def __len__(self) -> int:
        return len(self._entries)

    def names(self) -> list[str]:
        """Every registered name, in registration order."""
        return list(self._entries)

    def entry(self, name: str) -> Entry[T]:
        """The entry called ``name``; an unknown name is an error suggesting the closest."""
        if not isinstance(name, str) or name not in self._entries:
            raise InvalidParameterError(
                f"Unknown {self.label} {name!r}{did_you_mean(str(name), self._entries, self.label + 's')}.", self.option
            )
        return self._entries[name]

    def where(self, name: str) -> str:
        """How messages name one method: ``"Timing 'sine'"``."""
        return f"{self.label[:1].upper()}{self.label[1:]} {name!r}"

    def check_parameters(self, name: str, keys: Iterable[str]) -> Entry[T]:
        """The entry, after checking that it takes every parameter in ``keys``."""
        entry = self.entry(name)
        allowed = entry.parameter_names
        everywhere = {p for e in self._entries.values() for p in e.parameter_names}
        for key in keys:
            if key in allowed:
                continue
            if key in everywhere:
                takes = ", ".join(allowed) if allowed else "no parameters"
                raise InvalidParameterError(f"{self.where(name)} takes no {key!r} (it takes {takes}).", key)
            hint = did_you_mean(key, allowed, "parameters") if allowed else " (it takes no parameters)"
            raise InvalidParameterError(f"{self.where(name)}: unknown parameter {key!r}{hint}.", key)
        return entry

    # ------------------------------------------------------------------ building
    def build(self, name: str, **params: Any) -> T:
        """The value of method ``name`` with typed parameters (not text)."""
        return self.check_parameters(name, params).build(**params)

    def parse_parameters(self, text: str) -> tuple[str, dict[str, Any]]:
        """``NAME[:key=value,...]`` as the name and typed, checked parameters."""
        name, raw = parse_choice(text, self.option)
        entry = self.check_parameters(name, raw)
        kinds = {p.name: p for p in entry.parameters}
        return name, {key: kinds[key].convert(value, self.where(name)) for key, value in raw.items()}

    def parse(self, text: str, **extra: Any) -> T:
        """Build from text ``NAME[:key=value,...]`` -- the one parser of that syntax.

        ``extra`` adds parameters that text cannot carry (keys given as rows).

        Raises
        ------
        InvalidParameterError
            An unknown name or parameter (the closest suggested), a parameter the
            method does not take, a value of the wrong kind, or one the method
            refuses.
        """
        name, params = self.parse_parameters(text)
        return self._entries[name].build(**params, **extra)


def format_parameters(name: str, params: Mapping[str, Any]) -> str:
    """The text form ``NAME[:key=value,...]`` of a method and its parameters.

    Floats are written with 17 significant digits (they read back exactly), booleans
    as ``true``/``false``.
    """
    parts = []
    for key, value in params.items():
        if isinstance(value, bool):
            text = "true" if value else "false"
        elif isinstance(value, float):
            text = f"{value:.17g}"
        else:
            text = str(value)
        parts.append(f"{key}={text}")
    return name + (":" + ",".join(parts) if parts else "")
