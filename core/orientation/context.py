"""What every orientation method works from: the samples, the path and the requests.

:func:`.orient.orient` builds one :class:`OrientationContext` per call and hands it
to the method (:mod:`.method`); the method reads what it needs and appends what it
decided to :attr:`OrientationContext.messages`.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from numpy.typing import NDArray

from ..arclength import ArcLength
from ..checks import real_array
from ..errors import InvalidParameterError
from ..messages import Message, frame_ranges_text
from ..paths.path import Path
from ..rotations.frames import runs
from .inputs import OrientationInputs
from .spec import Orientation

Array = NDArray[np.float64]


@dataclasses.dataclass
class OrientationContext:
    """The F samples of one orientation, and what it was asked for.

    Attributes
    ----------
    table : ArcLength
        The path's arc-length table.
    u, s : ndarray, shape (F,)
        Path parameter and arc length of each sample.
    positions : ndarray, shape (F, 3)
    frames, times : ndarray, shape (F,)
        Frame numbers and normalised time of each sample.
    tangent : ndarray, shape (F, 3)
        Unit direction of travel, filled from the neighbours where it is undefined.
    up : ndarray, shape (3,) or (F, 3)
        The up reference (:func:`.inputs.up_reference`).
    inputs : OrientationInputs
    spec : Orientation
    messages : list of Message
        What was decided for the user, appended to by the method.
    """

    table: ArcLength
    u: Array
    s: Array
    positions: Array
    frames: Array
    times: Array
    tangent: Array
    up: Array
    inputs: OrientationInputs
    spec: Orientation
    messages: list[Message]

    @property
    def path(self) -> Path:
        """The path being travelled."""
        return self.table.path

    @property
    def length(self) -> float:
        """The path's length ``L``, scene units."""
        return self.table.length

    @property
    def fraction(self) -> Array:
        """Each sample's fraction ``s / L`` of the path length, shape (F,)."""
        return self.s / self.length

    def frames_text(self, mask: NDArray[np.bool_]) -> str:
        """The frames where ``mask`` (F,) is true, as ranges (:func:`frames_text`)."""
        return frame_ranges_text([(int(self.frames[a]), int(self.frames[b])) for a, b in runs(mask)])


def frames_text(frames: Array, mask: NDArray[np.bool_]) -> str:
    """The frame numbers (F,) where ``mask`` (F,) is true, as ranges: ``"3-7, 12"`` (five at most).

    Raises
    ------
    InvalidParameterError
        ``frames`` not finite numbers of shape (F,), ``mask`` not booleans of that shape.
    """
    f = real_array(frames, "frames", ndim=1, expected="(F,)")
    spans = runs(mask)
    if spans and spans[-1][1] >= len(f):
        raise InvalidParameterError(f"`mask` must have one entry per frame ({len(f)}).", "mask")
    return frame_ranges_text([(int(f[a]), int(f[b])) for a, b in spans])


def check_context(context: object) -> OrientationContext:
    """``context`` if it is an :class:`OrientationContext` (what every method takes), else
    an error naming it."""
    if not isinstance(context, OrientationContext):
        raise InvalidParameterError(f"`context` must be an OrientationContext, got {type(context).__name__}.", "context")
    return context
