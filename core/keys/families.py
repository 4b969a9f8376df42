"""The lecture's interpolation families as functions of time: :data:`KEY_FAMILIES`.

A key family says how the in-betweens of keys ``(frame, value)`` are made; the
parameter of every curve here is the frame (time), not a chord length.  A family is a
typed, frozen :class:`KeyFamily` (its name and its parameters), built from a name by
the registry ``KEY_FAMILIES`` (``KEY_FAMILIES.build("kochanek-bartels", tension=0.5)``,
or from text where text arrives: ``KEY_FAMILIES.parse("kochanek-bartels:tension=0.5")``).
Values given per key (tension, continuity and bias of each key, Hermite slopes, the
end slopes of clamped ends) are not parameters of the family but ``key_params`` of
:func:`~.slopes.bezier_keys`.

=================  ========  =======  ==========  =========================================
family             passes    control  written as  slope at key ``i`` (value per frame)
=================  ========  =======  ==========  =========================================
linear             yes       local    exact       the chord of each side (a corner)
catmull-rom        yes       local    exact       ``(1 - T)(y[i+1] - y[i-1]) / (t[i+1] - t[i-1])``
kochanek-bartels   yes       local    exact       KB 1984, adjusted for uneven spacing (below)
natural-cubic      yes       global   exact       the C2 spline in time (tridiagonal solve)
hermite            yes       local    exact       given (``key_params["slopes"]``)
parabolic          yes       local    exact       the parabola through keys i-1, i, i+1, at t[i]
bspline            no        local    exact       uniform cubic B-spline of the (frame, value) points
lagrange           yes       global   tolerance   one polynomial through all keys (oscillates)
=================  ========  =======  ==========  =========================================

Kochanek-Bartels for unevenly spaced keys (the 1984 paper's adjustment): with
``dy[i] = y[i+1] - y[i]``, ``dt[i] = t[i+1] - t[i]`` and per key ``T, C, B``, the
paper's tangents per unit segment parameter are
``TD = (1-T)(1+C)(1+B)/2 dy[i-1] + (1-T)(1-C)(1-B)/2 dy[i]`` (outgoing) and
``TS = (1-T)(1-C)(1+B)/2 dy[i-1] + (1-T)(1+C)(1-B)/2 dy[i]`` (incoming); they are
scaled by ``2 dt[i] / (dt[i-1] + dt[i])`` (outgoing) and ``2 dt[i-1] / (dt[i-1] + dt[i])``
(incoming), and a tangent per segment parameter divided by its segment's length is a
slope per frame, so both slopes are ``TD`` and ``TS`` times ``2 / (dt[i-1] + dt[i])``.
With ``T = C = B = 0`` this is the central difference ``(y[i+1] - y[i-1]) / (t[i+1] - t[i-1])``,
which is what ``catmull-rom`` uses (its cardinal ``tension`` scales it by ``1 - T``), so
``catmull-rom:tension=T`` is ``kochanek-bartels:tension=T``.  (The ``splines`` library
and Barry-Goldman's non-uniform Catmull-Rom weight the two chords the other way round,
``(dt[i] v[i-1] + dt[i-1] v[i]) / (dt[i-1] + dt[i])``: that is the parabola's slope of
the ``parabolic`` family; the two agree for evenly spaced keys.)  With continuity
``C != 0`` the incoming and outgoing slopes differ: the key has a corner, which Bézier
keys hold with free handles.

The parabolic family (Overhauser's parabolic blending in time) blends, on each
interval, the parabola through keys ``i-1, i, i+1`` and the one through ``i, i+1, i+2``
with a weight linear in time.  That blend is exactly the cubic Hermite segment with, at
each key, the slope of the parabola centred there -- so it is written like the other
cubic families.  (Its classic ends, the end parabolas themselves, are ``ends="not-a-knot"``.)
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any

from ..checks import real_number
from ..errors import InvalidParameterError
from ..registry import Parameter, Registry, format_parameters

#: Every key family, in the order menus list them.
KEY_FAMILY_NAMES = (
    "catmull-rom", "kochanek-bartels", "natural-cubic", "hermite", "parabolic", "bspline", "lagrange", "linear",
)
#: Families whose Bézier keys are exactly the family's curve (every segment a cubic).
CUBIC_FAMILIES = ("catmull-rom", "kochanek-bartels", "natural-cubic", "hermite", "parabolic", "bspline", "linear")
#: Families whose curve passes through the keys (all but the approximating B-spline).
INTERPOLATING_FAMILIES = tuple(name for name in KEY_FAMILY_NAMES if name != "bspline")
#: The shape parameters of Kochanek-Bartels (and ``tension`` of Catmull-Rom): each in [-1, 1].
TCB_NAMES = ("tension", "continuity", "bias")

_TENSION = Parameter("tension", float, "-1 to 1: 1 stops at the keys (flat), 0 Catmull-Rom, -1 loosens")
_CONTINUITY = Parameter("continuity", float, "-1 to 1: 0 smooth, -1/1 a corner at each key")
_BIAS = Parameter("bias", float, "-1 to 1: leans each key's tangent towards the key before (1) or after (-1)")

#: The parameters of each family, by name.
FAMILY_PARAMETERS: dict[str, tuple[Parameter, ...]] = {
    "catmull-rom": (_TENSION,),
    "kochanek-bartels": (_TENSION, _CONTINUITY, _BIAS),
    "natural-cubic": (),
    "hermite": (),
    "parabolic": (),
    "bspline": (),
    "lagrange": (),
    "linear": (),
}

DESCRIPTIONS = {
    "catmull-rom": "a smooth curve through the keys (cardinal: with tension), local control",
    "kochanek-bartels": "Catmull-Rom with tension, continuity and bias (TCB keys)",
    "natural-cubic": "the C2 cubic spline through the keys (global control)",
    "hermite": "cubic segments with the slope given at each key",
    "parabolic": "blended parabolas through the keys (Overhauser)",
    "bspline": "a smooth curve near the keys (they are its control points; keys move)",
    "lagrange": "one polynomial through all the keys (oscillates past a few)",
    "linear": "straight lines between the keys",
}


def tcb_value(value: object, name: str, where: str = "") -> float:
    """A tension, continuity or bias: a finite number in [-1, 1], or an error naming it."""
    number = real_number(value, name)
    if not -1.0 <= number <= 1.0:
        raise InvalidParameterError(f"{where}`{name}` must be between -1 and 1, got {number:g}.", name)
    return number


@dataclasses.dataclass(frozen=True)
class KeyFamily:
    """An interpolation family of key values in time, and its parameters.

    Attributes
    ----------
    name : str
        One of :data:`KEY_FAMILY_NAMES` (``"kochanek-bartels"``).
    parameters : tuple of (str, float)
        The family's own parameters (``(("tension", 0.5),)``), in the order the family
        declares them (:data:`FAMILY_PARAMETERS`); those not given are 0.  Checked on
        construction: a name the family does not take, or a value outside [-1, 1], is
        an :class:`~..errors.InvalidParameterError` naming it.
    """

    name: str = "catmull-rom"
    parameters: tuple[tuple[str, float], ...] = ()

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or self.name not in KEY_FAMILY_NAMES:
            KEY_FAMILIES.entry(self.name if isinstance(self.name, str) else repr(self.name))  # raises, suggesting
        try:
            given = dict(self.parameters)
        except (TypeError, ValueError):
            raise InvalidParameterError(
                f"`parameters` must be (name, value) pairs, got {self.parameters!r}.", "parameters"
            ) from None
        entry = KEY_FAMILIES.check_parameters(self.name, given)
        where = f"{KEY_FAMILIES.where(self.name)}: "
        order = entry.parameter_names
        checked = tuple((key, tcb_value(given[key], key, where)) for key in order if key in given)
        object.__setattr__(self, "parameters", checked)

    def value(self, name: str) -> float:
        """The parameter ``name`` (0 when not given)."""
        return dict(self.parameters).get(name, 0.0)

    @property
    def cubic(self) -> bool:
        """Whether Bézier keys hold the family exactly (every segment a cubic in time)."""
        return self.name in CUBIC_FAMILIES

    @property
    def interpolating(self) -> bool:
        """Whether the curve passes through the keys (all but ``bspline``)."""
        return self.name in INTERPOLATING_FAMILIES

    @property
    def description(self) -> str:
        return DESCRIPTIONS[self.name]

    def to_text(self) -> str:
        """The text form ``NAME[:key=value,...]`` (:data:`KEY_FAMILIES` reads it back)."""
        return format_parameters(self.name, dict(self.parameters))


def _builder(name: str) -> Callable[..., KeyFamily]:
    def build(**params: Any) -> KeyFamily:
        return KeyFamily(name, tuple(params.items()))

    return build


#: The key families by name; each builds a :class:`KeyFamily`.
KEY_FAMILIES: Registry[KeyFamily] = Registry("family", "key family")
for _name in KEY_FAMILY_NAMES:
    KEY_FAMILIES.add(_name, _builder(_name), FAMILY_PARAMETERS[_name], DESCRIPTIONS[_name])


def key_family(family: object) -> KeyFamily:
    """``family`` as a :class:`KeyFamily`: one already, or text parsed by
    :data:`KEY_FAMILIES` (``"catmull-rom:tension=0.2"``); anything else is an error
    naming ``family``."""
    if isinstance(family, KeyFamily):
        return family
    if isinstance(family, str):
        return KEY_FAMILIES.parse(family)
    raise InvalidParameterError(
        f"`family` must be a KeyFamily or its text (e.g. 'catmull-rom'), got {type(family).__name__}.", "family"
    )
