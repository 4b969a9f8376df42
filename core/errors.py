"""Exception types raised by the Pathglide core.

Every error names the thing at fault (a parameter, a file and line, an object) in its
message, so front ends can show it to the user unchanged.  The Blender layer maps these
to ``self.report({'ERROR'}, ...)`` in operators and to exit codes in the command line.
"""

from __future__ import annotations


class PathglideError(Exception):
    """Base class of every error Pathglide raises on purpose.

    Parameters
    ----------
    message : str
        A sentence the user can act on.
    parameter : str, optional
        The name of the parameter, key or object at fault, when there is one.
    """

    def __init__(self, message: str, parameter: str | None = None) -> None:
        super().__init__(message)
        self.parameter = parameter


class InvalidParameterError(PathglideError, ValueError):
    """A parameter has a value outside its domain (``tolerance <= 0``, unknown name...)."""


class PathError(PathglideError, ValueError):
    """A path cannot be used: empty, a single point, zero length, non-finite points."""


class SpecError(PathglideError, ValueError):
    """A shot spec or preset file is malformed (unknown key, wrong type, bad TOML)."""
