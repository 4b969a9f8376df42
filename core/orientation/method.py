"""An orientation method as a unit: where it looks, and how it finishes the rotations.

A method computes, from an :class:`~.context.OrientationContext`, the forward and up
directions at every sample (:class:`Directions`); :func:`.orient.orient` turns them
into rotations and, if the method has one, applies its finishing step to them (the
``keys`` method replaces them by its keyed rotations).  Roll, tilt and banking are
added on top for every method.

Adding a method is one module with one call of :func:`register`: it names the
method, gives its parameters (:mod:`.parameters` holds the shared ones) and its
functions; the text parser, the messages and the dispatch learn it from there.
"""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Callable, Iterable

import numpy as np
from numpy.typing import NDArray

from ..registry import Parameter
from .context import OrientationContext
from .spec import ORIENTATIONS, Orientation

Array = NDArray[np.float64]


@dataclasses.dataclass(frozen=True)
class Directions:
    """Where a method sends the object's axes at F samples.

    Attributes
    ----------
    forward : ndarray, shape (F, 3)
        Unit forward directions.
    up : ndarray, shape (3,) or (F, 3)
        Up references; only their part orthogonal to ``forward`` is used.
    quiet : bool
        The rotations built from these are replaced by the finishing step, so
        nothing is reported about them (a view parallel to up).
    target : ndarray, shape (F, 3), or None
        The centre of interest the forward direction points at, for the methods that
        have one (look-at, look-ahead); what Show Motion draws a camera's line to.
    """

    forward: Array
    up: Array
    quiet: bool = False
    target: Array | None = None


#: ``directions(context)``: the method's forward and up at every sample.
DirectionsFunction = Callable[[OrientationContext], Directions]
#: ``finish(context, rotations)``: rotations (F, 3, 3) in, rotations (F, 3, 3) out.
FinishFunction = Callable[[OrientationContext, Array], Array]


@dataclasses.dataclass(frozen=True)
class OrientationMethod:
    """A registered orientation method (see the module).

    Attributes
    ----------
    name : str
    directions : callable
        ``directions(context) -> Directions``.
    finish : callable, optional
        ``finish(context, rotations) -> rotations``, applied before roll.
    """

    name: str
    directions: DirectionsFunction
    finish: FinishFunction | None = None


_METHODS: dict[str, OrientationMethod] = {}


def register(
    name: str,
    directions: DirectionsFunction,
    parameters: Iterable[Parameter],
    description: str,
    finish: FinishFunction | None = None,
) -> OrientationMethod:
    """Register an orientation method: its name and parameters in :data:`.spec.ORIENTATIONS`
    (whose builder makes ``Orientation(method=name, **params)``), its functions for
    :func:`method_named`.
    """
    ORIENTATIONS.add(name, functools.partial(Orientation, method=name), parameters, description)
    unit = OrientationMethod(name, directions, finish)
    _METHODS[name] = unit
    return unit


def method_named(name: str) -> OrientationMethod:
    """The registered method called ``name`` (an unknown name is an error naming the closest)."""
    ORIENTATIONS.entry(name)
    return _METHODS[name]
