"""Messages the core returns to its callers (it never prints or reports itself).

The operator replays them with ``self.report``; the command line prints them to
stderr and writes them into its JSON report.
"""

from __future__ import annotations

import dataclasses
from typing import Literal

from .errors import InvalidParameterError

Level = Literal["INFO", "WARNING"]


@dataclasses.dataclass(frozen=True)
class Message:
    """One thing the user should know about a result.

    Attributes
    ----------
    level : {"INFO", "WARNING"}
        ``INFO`` for choices made on the user's behalf, ``WARNING`` for results that
        may not be what the user wants.
    text : str
        A sentence naming the object, frame or parameter concerned.
    """

    level: Level
    text: str

    def __post_init__(self) -> None:
        if self.level not in ("INFO", "WARNING"):
            raise InvalidParameterError(f"`level` must be INFO or WARNING, got {self.level!r}.", "level")
        if not isinstance(self.text, str):
            raise InvalidParameterError(f"`text` must be text (a str), got {type(self.text).__name__}.", "text")

    @classmethod
    def info(cls, text: str) -> Message:
        return cls("INFO", text)

    @classmethod
    def warning(cls, text: str) -> Message:
        return cls("WARNING", text)

    def __str__(self) -> str:
        return f"{self.level.lower()}: {self.text}"


def frame_ranges_text(frames: list[tuple[int, int]]) -> str:
    """``[(3, 5), (9, 9)]`` -> ``"3-5, 9"`` (at most five ranges, then "...")."""
    parts = [f"{a}" if a == b else f"{a}-{b}" for a, b in frames[:5]]
    if len(frames) > 5:
        parts.append("...")
    return ", ".join(parts)
