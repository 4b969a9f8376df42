"""The ``NAME[:key=value,...]`` syntax shared by ``--timing``, ``--orientation`` and specs."""

from __future__ import annotations

import difflib
from collections.abc import Iterable

from .errors import InvalidParameterError


def parse_choice(text: str, what: str) -> tuple[str, dict[str, str]]:
    """Split ``"name:key=value,key=value"`` into the name and its raw parameters.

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
        Values are left as text; the consumer converts and validates them.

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
