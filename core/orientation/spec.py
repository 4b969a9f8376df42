"""How an object is oriented along its path: the method and its parameters.

Every front end states an orientation as text, ``NAME[:key=value,...]`` (the CLI's
``--orientation``, the TOML ``orientation`` key, the panel writes the same fields),
and :meth:`Orientation.from_text` turns it into one frozen, hashable value.  The
names and the parameters each method takes are registered in :data:`ORIENTATIONS`,
each method by its own module (:mod:`.tangent`, :mod:`.frenet`, :mod:`.rmf`,
:mod:`.look_at`, :mod:`.look_ahead`, :mod:`.keys`); this module checks the values.

Methods:

``tangent``
    Forward along the direction of travel, up towards the up reference (world +Z by
    default), the curve's own tilt added — Blender's Follow Path on a curve whose
    Twist Method is Z-Up (its Minimum twist is ``rmf``).
``fixed-up``
    The same with the up reference as given and no tilt unless asked for.
``frenet``
    The lecture's Frenet frame: forward ``w = P'``, up ``v = u × w = -N`` (away from
    the centre of curvature), side ``u = -B``.
``rmf``
    Rotation-minimising frame (double reflection): no spin about the tangent.
``look-at``
    Forward towards a centre of interest (a point, an object, or a point travelling
    another curve with ``along=true``).
``look-ahead``
    Forward towards the path itself, ``ahead`` units further on, optionally the
    average of ``points`` such points ``spacing`` apart.
``keys``
    Orientation keys at frames or distances, interpolated by ``interp``; optionally
    relative to, or blended with, a path frame ``base``.

Every method takes ``roll`` (degrees), roll keys and ``tilt`` on top, and every one
but ``frenet`` banking (``bank``, ``bank_limit``, ``bank_smooth``, ``bank_rate``, ``gravity``).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Iterable
from typing import Any

import numpy as np

from ..checks import real_number
from ..errors import InvalidParameterError
from ..registry import Registry, did_you_mean, format_parameters
from ..rotations.quaternion import METHODS as QUATERNION_METHODS

#: Every orientation method by name, with its parameters.  Each method registers
#: itself in its own module (:func:`.method.register`); importing
#: :mod:`pathglide.core.orientation` imports them all.
ORIENTATIONS: Registry[Orientation] = Registry("orientation")
#: Path frames that ``keys`` can ride on or blend with.
BASES = ("tangent", "fixed-up", "frenet", "rmf")
KEYS_BY = ("frame", "distance")
ROLL_BY = ("time", "distance")
#: Widest Gaussian smoothing of the bank angle, frames (its kernel has 8 million taps).
MAX_BANK_SMOOTH = 1e6
#: Largest roll of a roll key, degrees (a million turns).
MAX_ROLL_DEGREES = 3.6e8
#: Closest two roll keys may be, in their normalised position.
MIN_ROLL_KEY_STEP = 1e-9


@dataclasses.dataclass(frozen=True)
class Orientation:
    """One orientation method with its parameters (see the module for the methods).

    Attributes
    ----------
    method : str
        A registered method (:data:`ORIENTATIONS`).
    roll : float
        Constant roll about the forward direction, degrees; positive turns the up
        axis clockwise as seen from behind (right-hand rule about forward).
    bank : float
        Bank scale: 0 is off, 1 banks by ``atan(v² κ / g)`` into the turn (the angle
        a coordinated turn needs at the actual speed ``v``), negative values bank
        away from it (centrifugal).
    bank_limit : float
        Largest bank angle, degrees, in (0, 90].
    bank_smooth : float
        Standard deviation, in frames, of a Gaussian smoothing of the bank angle
        (0: none).
    bank_rate : float
        Fastest the bank angle may change, degrees per second (0: no limit).  Where
        the curvature jumps (a Bézier joint, G1 but not G2) the bank would otherwise
        roll in a single frame; by default it rolls at most 90°/s, as a person
        watching can follow.
    gravity : float
        ``g`` in scene units per second squared (9.81 for metres).
    tilt : bool or None
        Add the path curve's own tilt as roll.  ``None`` means yes for ``tangent``
        (as Follow Path does) and no otherwise.
    near : float or None
        ``look-at``/``look-ahead``: warn when the centre of interest comes closer
        than this (scene units); ``None`` is 2 % of the path length.
    along : bool
        ``look-at``: the target is a curve and the centre of interest travels it,
        at the same fraction of its length as the object along its path.
    ahead : float or None
        ``look-ahead``: distance along the path to the (first) look-ahead point,
        scene units; ``None`` is 10 % of the path length.  Past the end of an open
        path the point continues along the end tangent.
    points : int
        ``look-ahead``: how many points are averaged (1: no averaging).
    spacing : float or None
        ``look-ahead``: distance between averaged points; ``None`` spreads them
        over ``ahead`` (``ahead / points``).
    interp : str
        ``keys``: one of ``nlerp``, ``slerp``, ``bezier`` (default), ``squad``.
    by : str
        ``keys``: key positions are ``frame`` numbers or ``distance`` along the path
        (scene units).
    base : str
        ``keys``: the path frame used by ``relative`` and ``blend``.
    blend : float
        ``keys``: 0 uses the keys alone, 1 the base frame alone; in between slerps.
    relative : bool
        ``keys``: keys are rotations relative to the base frame, so they ride along.
    seam : float
        ``rmf`` on a closed path: where the frame starts from the up reference and its
        closing twist is spread from, a fraction of the length in [0, 1) from the
        path's start.
    roll_keys : tuple of (x, degrees) or None
        A roll function: extra roll interpolated (smoothly, Catmull-Rom) between
        keys at normalised time or distance ``x`` in [0, 1] (see ``roll_by``).
    roll_by : {"time", "distance"}
    keys : tuple of (at, w, x, y, z) or None
        ``keys``: the orientation keys (world rotations, or relative to the base).
        ``None`` until bake time when an object's keyed rotation gives them;
        :func:`.orient.orient` refuses a ``keys`` orientation still without keys.
    """

    method: str = "tangent"
    roll: float = 0.0
    bank: float = 0.0
    bank_limit: float = 60.0
    bank_smooth: float = 0.0
    bank_rate: float = 90.0
    gravity: float = 9.81
    tilt: bool | None = None
    near: float | None = None
    along: bool = False
    ahead: float | None = None
    points: int = 1
    spacing: float | None = None
    interp: str = "bezier"
    by: str = "frame"
    base: str = "tangent"
    blend: float = 0.0
    relative: bool = False
    seam: float = 0.0
    roll_keys: tuple[tuple[float, float], ...] | None = None
    roll_by: str = "time"
    keys: tuple[tuple[float, ...], ...] | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.method, str) or self.method not in ORIENTATIONS:
            raise InvalidParameterError(
                f"Unknown orientation {self.method!r}{did_you_mean(str(self.method), ORIENTATIONS, 'orientations')}.",
                "orientation",
            )
        for name in ("roll", "bank", "bank_limit", "bank_smooth", "bank_rate", "gravity", "blend", "seam"):
            object.__setattr__(self, name, _finite(getattr(self, name), name))
        if not 0 < self.bank_limit <= 90:
            raise InvalidParameterError(f"`bank_limit` must be in (0, 90] degrees, got {self.bank_limit:g}.", "bank_limit")
        if self.bank_smooth < 0:
            raise InvalidParameterError(f"`bank_smooth` must be 0 or more frames, got {self.bank_smooth:g}.", "bank_smooth")
        if self.bank_smooth > MAX_BANK_SMOOTH:
            raise InvalidParameterError(
                f"`bank_smooth` must be at most {MAX_BANK_SMOOTH:g} frames, got {self.bank_smooth:g}.", "bank_smooth"
            )
        if self.bank_rate < 0:
            raise InvalidParameterError(
                f"`bank_rate` must be 0 (no limit) or more degrees per second, got {self.bank_rate:g}.", "bank_rate"
            )
        if not self.gravity > 0:
            raise InvalidParameterError(f"`gravity` must be positive (scene units per s²), got {self.gravity:g}.", "gravity")
        if not 0 <= self.blend <= 1:
            raise InvalidParameterError(f"`blend` must be between 0 and 1, got {self.blend:g}.", "blend")
        if not 0 <= self.seam < 1:
            raise InvalidParameterError(f"`seam` must be a fraction of the length in [0, 1), got {self.seam:g}.", "seam")
        for name in ("near", "spacing"):
            value = getattr(self, name)
            if value is not None:
                if not _finite(value, name) > 0:
                    raise InvalidParameterError(f"`{name}` must be a positive distance, got {value:g}.", name)
                object.__setattr__(self, name, float(value))
        if self.ahead is not None:
            object.__setattr__(self, "ahead", _finite(self.ahead, "ahead"))
            if not self.ahead > 0:
                raise InvalidParameterError(
                    f"`ahead` must be a positive distance along the path, got {self.ahead:g}.", "ahead"
                )
        if self.spacing is not None and self.points == 1:
            raise InvalidParameterError("`spacing` separates averaged look-ahead points: give `points` > 1 too.", "spacing")
        if self.roll_by != "time" and self.roll_keys is None:
            raise InvalidParameterError("`roll_by` says where roll keys are; there are no roll keys.", "roll_by")
        if self.method == "frenet" and self.bank:
            raise InvalidParameterError(
                "Frenet's up already points away from each turn, so it takes no `bank`; bank 'rmf' or 'fixed-up' "
                "instead.",
                "bank",
            )
        if isinstance(self.points, (bool, np.bool_)) or not isinstance(self.points, (int, np.integer)) \
                or not 1 <= self.points <= 1000:
            raise InvalidParameterError(f"`points` must be a whole number from 1 to 1000, got {self.points!r}.", "points")
        object.__setattr__(self, "points", int(self.points))
        for name in ("tilt", "along", "relative"):
            value = getattr(self, name)
            if not (isinstance(value, (bool, np.bool_)) or (name == "tilt" and value is None)):
                raise InvalidParameterError(f"`{name}` must be true or false, got {value!r}.", name)
            object.__setattr__(self, name, None if value is None else bool(value))
        for name, allowed in (("interp", QUATERNION_METHODS), ("by", KEYS_BY), ("base", BASES), ("roll_by", ROLL_BY)):
            value = getattr(self, name)
            if not isinstance(value, str) or value not in allowed:
                raise InvalidParameterError(f"`{name}` must be one of {', '.join(allowed)}, got {value!r}.", name)
        if self.method != "keys" and self.keys:
            raise InvalidParameterError(
                f"Orientation keys are used by the 'keys' orientation, not {self.method!r} (`orientation_keys`).",
                "orientation_keys"
            )
        if self.keys is not None:
            object.__setattr__(self, "keys", _rows(
                self.keys, 5, "orientation_keys",
                lambda i, row: f"Orientation key {i} must be five finite numbers (at, w, x, y, z), got {row!r} "
                "(`orientation_keys`).",
            ))
        if self.roll_keys is not None:
            rows = _rows(
                self.roll_keys, 2, "roll_keys",
                lambda i, row: f"Roll key {i} must be two finite numbers (x, degrees), got {row!r} (`roll_keys`).",
            )
            if len(rows) < 1:
                raise InvalidParameterError("`roll_keys` is empty.", "roll_keys")
            for i, (_x, degrees) in enumerate(rows):
                if abs(degrees) > MAX_ROLL_DEGREES:
                    raise InvalidParameterError(
                        f"Roll key {i} rolls {degrees:g} degrees; at most {MAX_ROLL_DEGREES:g} (`roll_keys`).", "roll_keys"
                    )
            xs = [r[0] for r in rows]
            for i in range(1, len(xs)):
                if not xs[i] > xs[i - 1]:
                    raise InvalidParameterError(
                        f"Roll keys must be in increasing order; key {i} ({xs[i]:g}) is not after key {i - 1} ({xs[i - 1]:g}) "
                        "(`roll_keys`).",
                        "roll_keys",
                    )
                if xs[i] - xs[i - 1] < MIN_ROLL_KEY_STEP * max(1.0, abs(xs[i])):
                    raise InvalidParameterError(
                        f"Roll keys {i - 1} and {i} are {xs[i] - xs[i - 1]:.3g} apart; at least {MIN_ROLL_KEY_STEP:g} "
                        "(`roll_keys`).",
                        "roll_keys",
                    )
            object.__setattr__(self, "roll_keys", rows)

    # ------------------------------------------------------------------ derived
    @property
    def uses_tilt(self) -> bool:
        """Whether the curve's tilt is added (``tilt``, defaulting per method)."""
        return self.method == "tangent" if self.tilt is None else self.tilt

    @property
    def frame_method(self) -> str:
        """The path frame computed underneath (``keys`` rides on its ``base``)."""
        return self.base if self.method == "keys" else self.method

    # ------------------------------------------------------------------ text
    @classmethod
    def from_text(cls, text: str, **extra: Any) -> Orientation:
        """``"rmf:bank=1,bank_limit=30"`` as an orientation; ``extra`` adds keys.

        The one parser of that syntax, :meth:`Registry.parse` of :data:`ORIENTATIONS`.

        Raises
        ------
        InvalidParameterError
            Unknown method or parameter (with the closest one suggested), a parameter
            the method does not take, a value of the wrong kind.
        """
        return ORIENTATIONS.parse(text, **extra)

    def to_text(self) -> str:
        """The text form with the method's parameters that differ from their defaults."""
        defaults = {f.name: f.default for f in dataclasses.fields(self)}
        changed = {
            p.name: getattr(self, p.name)
            for p in ORIENTATIONS.entry(self.method).parameters
            if getattr(self, p.name) != defaults[p.name]
        }
        return format_parameters(self.method, changed)


def _finite(value: object, name: str) -> float:
    """A finite number (ints and floats of any width; not booleans), as a float."""
    return real_number(value, name)


def _rows(
    value: object, width: int, name: str, message: Callable[[int, object], str]
) -> tuple[tuple[float, ...], ...]:
    """Rows of ``width`` finite numbers (ints or floats, not booleans) as a tuple of float
    tuples (hashable, as a frozen orientation must be); ``message(i, row)`` for a bad row."""
    if isinstance(value, (str, bytes)) or not isinstance(value, Iterable):
        raise InvalidParameterError(f"`{name}` must be rows of {width} numbers, got {value!r:.60}.", name)
    out = []
    for i, row in enumerate(value):
        cells = tuple(row) if isinstance(row, Iterable) and not isinstance(row, (str, bytes)) else (row,)
        ok = len(cells) == width and all(
            isinstance(c, (int, float, np.integer, np.floating)) and not isinstance(c, (bool, np.bool_))
            and math.isfinite(c) for c in cells
        )
        if not ok:
            raise InvalidParameterError(message(i, row if isinstance(row, tuple) else cells), name)
        out.append(tuple(float(c) for c in cells))
    return tuple(out)
