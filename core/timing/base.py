"""The distance-time function interface: s(t), normalised to [0, 1] on both axes.

``t`` is normalised time (0 at the first baked frame, 1 at the last), ``s`` the
normalised distance along the path (0 at its start, 1 at its end); the motion layer
maps them to frames and arc length.  Every function is a small immutable object with
:meth:`DistanceFunction.value` and :meth:`DistanceFunction.derivative`, vectorised
over ``t``; equal parameters compare (and hash) equal, so sampled motions can be
shared between objects.
"""

from __future__ import annotations

import dataclasses
from abc import ABC, abstractmethod
from typing import ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import index_text, real_array
from ..errors import InvalidParameterError


class DistanceFunction(ABC):
    """Base class of distance-time functions ``s(t)``."""

    #: Name used by the panel, the command line and spec files.
    name: ClassVar[str] = ""
    #: One line for menus and ``pathglide presets``.
    description: ClassVar[str] = ""

    @property
    def may_reverse(self) -> bool:
        """True when going backwards is part of what the user chose (a preset, keys
        that go back); otherwise a backward step is reported as an error."""
        return False

    @abstractmethod
    def value(self, t: ArrayLike) -> NDArray[np.float64]:
        """Normalised distance ``s(t)``; ``t`` of shape (...) gives shape (...)."""

    @abstractmethod
    def derivative(self, t: ArrayLike) -> NDArray[np.float64]:
        """Normalised speed ``ds/dt``; ``t`` of shape (...) gives shape (...)."""

    def __call__(self, t: ArrayLike) -> NDArray[np.float64]:
        return self.value(t)

    def parameters(self) -> dict[str, object]:
        """The function's parameters by name (empty for parameter-free functions)."""
        # Every concrete distance function is a dataclass; this base class is not.
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}  # type: ignore[arg-type]

    def text(self) -> str:
        """The ``NAME[:key=value,...]`` form accepted by ``timing_from_text``."""
        params = {k: v for k, v in self.parameters().items() if isinstance(v, (int, float))}
        if not params:
            return self.name
        return self.name + ":" + ",".join(f"{k}={v:g}" for k, v in params.items())


def as_time(t: ArrayLike) -> NDArray[np.float64]:
    """Normalised time ``t`` (shape (...)) clamped to [0, 1] (a function holds its ends
    outside; infinities too).

    Raises
    ------
    InvalidParameterError
        ``t`` not numbers (strings, booleans, ragged rows), or NaN (its index named).
    """
    tt = np.clip(real_array(t, "t", finite=False), 0.0, 1.0)
    # Clamped values sum without overflow: only a NaN makes the sum NaN.
    if tt.size and np.isnan(np.add.reduce(tt, axis=None)):
        raise InvalidParameterError(f"`t` is NaN{index_text(np.isnan(tt))}; a time must be a number.", "t")
    return tt
