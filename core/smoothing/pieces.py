"""Smoothing a track piece by piece: a gap is never smoothed over.

A track split at its gaps (:mod:`.cleaning`) is smoothed one piece at a time, each with
its own times, so that a pause with the receiver off does not pull the points on either
side towards each other.  A piece too short for the method is kept as recorded (and
said so); a piece of one point cannot be a spline and is left out (and said so).  When
the longest piece cannot be smoothed with the options, that is an error about the
options, not about the track.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..errors import PathError, PathglideError
from ..messages import Message
from ..tracks.cleaning import TrackPiece
from . import Smoothed, SmoothingOptions, default_width, smooth_points
from .irregular import chord_coordinate, spacing_varies
from .kernels import FILTERS

_MAX_NOTES = 4


@dataclasses.dataclass
class SmoothedPiece:
    """One piece of a track and what smoothing made of it.

    Attributes
    ----------
    piece : TrackPiece
    smoothed : Smoothed
        For a piece kept as recorded, its points unchanged (``kept`` says why).
    kept : str or None
        Why the piece was not smoothed (too short for the method), or None.
    """

    piece: TrackPiece
    smoothed: Smoothed
    kept: str | None = None


@dataclasses.dataclass
class SmoothedTrack:
    """A track smoothed piece by piece.

    Attributes
    ----------
    pieces : list of SmoothedPiece
        In the order of the track; pieces of one point are not among them.
    messages : list of Message
    """

    pieces: list[SmoothedPiece]
    messages: list[Message]

    def combined(self) -> Smoothed:
        """Every piece's points one after another, as one :class:`Smoothed` (for the
        distances moved and the report); ``curve`` is None."""
        first = self.pieces[0].smoothed
        return Smoothed(
            np.concatenate([p.smoothed.points for p in self.pieces]),
            np.concatenate([p.smoothed.original for p in self.pieces]),
            False, first.options, None, list(self.messages),
        )


def _span(piece: TrackPiece) -> str:
    return f"points {int(piece.index[0])}-{int(piece.index[-1])}"


def smooth_track(pieces: tuple[TrackPiece, ...] | list[TrackPiece], options: SmoothingOptions,
                 source: str = "the track") -> SmoothedTrack:
    """Smooth each piece of a track on its own.

    Parameters
    ----------
    pieces : sequence of TrackPiece
        From :func:`.cleaning.clean_track`.
    options : SmoothingOptions
        Applied to each piece (``bspline``'s ``points`` is per piece; 0 chooses from
        each piece's size).  ``bspline`` and the filters over time get the piece's
        times; for a rule by index the report says when the times are uneven.
    source : str
        What the track is, for messages.

    Raises
    ------
    PathglideError
        The longest piece cannot be smoothed with the options (the core's message, with
        the piece named when there are several).
    """
    usable = [p for p in pieces if len(p.points) >= 2]
    messages: list[Message] = []
    dropped = [p for p in pieces if len(p.points) < 2]
    if dropped:
        where = ", ".join(str(int(p.index[0])) for p in dropped[:5]) + (" ..." if len(dropped) > 5 else "")
        messages.append(Message.warning(
            f"{len(dropped)} piece(s) of {source} have a single point (point {where}); they were left out."
        ))
    if not usable:
        raise PathError(f"{source} has no piece of two points or more to smooth.", "source")
    if options.method in FILTERS and options.over != "index" and options.width is None:
        # One width for the whole track, from all its steps: a short piece's few steps
        # would choose another, and the pieces would be smoothed differently.
        steps = [np.diff(p.times if options.over == "time" and p.times is not None else chord_coordinate(p.points))
                 for p in usable]
        width, note = default_width(options, np.concatenate(steps))
        options = dataclasses.replace(options, width=width)
        messages.append(note)
    longest = max(range(len(usable)), key=lambda k: len(usable[k].points))
    # Times go where they are used: bspline's parameters and smoothing over time.  A
    # rule by index is told once, for the whole track, when the sampling is uneven.
    use_times = options.method == "bspline" or (options.method in FILTERS and options.over == "time")
    by_index = options.method != "bspline" and (options.method not in FILTERS or options.over == "index")
    timed = [np.diff(p.times) for p in usable if p.times is not None]
    if by_index and timed:
        uneven = spacing_varies(np.concatenate([[0.0], np.cumsum(np.concatenate(timed))]))
        if uneven is not None:
            hint = "`over=time` (a filter: box, tent, gaussian) smooths by time instead" if options.method in FILTERS \
                else "a filter over time (gaussian:over=time) smooths by time instead"
            messages.append(Message.info(
                f"The points of {source} are unevenly spaced in time (steps from {uneven[0]:.3g} s to {uneven[1]:.3g} s); "
                f"{options.method!r} weighs neighbours by how many samples away they are, not how far in time -- {hint}."
            ))
    out: list[SmoothedPiece] = []
    said: dict[Message, list[int]] = {}  # what the core said, and of which pieces: 40 pieces say it once
    for k, piece in enumerate(usable):
        times = piece.times if use_times else None
        try:
            smoothed = smooth_points(piece.points, options, times=times)
        except PathglideError as exc:
            if k == longest:
                if len(usable) > 1:
                    raise type(exc)(f"Piece {k} of {source} ({_span(piece)}, the longest): {exc}", exc.parameter) from None
                raise
            reason = str(exc)
            out.append(SmoothedPiece(piece, Smoothed(piece.points, piece.points, False, options), reason))
            messages.append(Message.warning(
                f"Piece {k} of {source} ({_span(piece)}, {len(piece.points)} points) was kept as recorded: {reason}"
            ))
            continue
        out.append(SmoothedPiece(piece, smoothed))
        for m in smoothed.messages:
            said.setdefault(m, []).append(k)
    notes = [m if len(usable) == 1 else Message(m.level, f"{_pieces(ks, len(usable))}: {m.text}") for m, ks in said.items()]
    if len(notes) > _MAX_NOTES:
        notes = [*notes[:_MAX_NOTES], Message.info(f"... and {len(notes) - _MAX_NOTES} more like these.")]
    messages += notes
    if len(out) > 1:
        messages.append(Message.info(f"Smoothed in {len(out)} pieces, each on its own (a gap is never smoothed over)."))
    return SmoothedTrack(out, messages)


def _pieces(ks: list[int], count: int) -> str:
    if len(ks) == count:
        return "Every piece"
    shown = ", ".join(map(str, ks[:6])) + (" ..." if len(ks) > 6 else "")
    return f"Piece {shown}" if len(ks) == 1 else f"Pieces {shown}"


__all__ = ["SmoothedPiece", "SmoothedTrack", "smooth_track"]
