"""Smoothing measured paths (a GPS or mocap track, a drawn stroke, a shaky camera).

One entry point, :func:`smooth_points`, with the method and its parameters in a
:class:`SmoothingOptions`; the text form ``"gaussian:width=8,ends=reflect"`` is read
by :meth:`SmoothingOptions.from_text` (the registry :data:`SMOOTHING_METHODS`).
Methods (smoothing of paths, after Denisiuk, *Animacja komputerowa: interpolacja*, and
Parent, *Computer Animation: Algorithms and Techniques*, ch. 3):

========== ==================================================== =========================
method     what                                                 parameters
========== ==================================================== =========================
average    ¼·½·¼ neighbour averaging                            passes
cubic      the cubic neighbour rule with the parabola end rule  passes, ends (keep,
                                                                extrapolate, follow)
box        convolution with a box filter                        passes, width, ends
tent       convolution with a tent filter                       passes, width, ends
gaussian   convolution with a Gaussian filter                   passes, width, ends
bspline    least-squares B-spline (does not pass through data)  points, degree
========== ==================================================== =========================

Convolution ends are ``clamp``, ``reflect`` or ``extrapolate`` (the default: keeps
the end points and straight lines).  Every result reports how far the points moved.
"""

from __future__ import annotations

import dataclasses
import functools
from typing import ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import flag, real_array, whole_number
from ..checks import points as checked_points
from ..errors import InvalidParameterError, PathError
from ..messages import Message
from ..paths.nurbs import BSplinePath
from ..registry import Parameter, Registry
from .approximation import approximate
from .irregular import OVER, chord_coordinate, local_linear, spacing_varies
from .kernels import FILTER_ENDS, FILTERS, _convolve, kernel_weights
from .neighbours import CUBIC_ENDS, _average_pass, _cubic_pass

_MIN_POINTS = {"average": 3, "cubic": 5, "box": 2, "tent": 2, "gaussian": 2, "bspline": 2}
_DEFAULT_WIDTH = {"box": 3.0, "tent": 2.0, "gaussian": 2.0}


@dataclasses.dataclass(frozen=True)
class SmoothingOptions:
    """How to smooth a sequence of points.

    Attributes
    ----------
    method : str
        One of :data:`METHODS`.
    passes : int
        Times the rule or filter is applied (not for ``bspline``), at least 1.
    width : float, optional
        Filter width: the box's full width, the tent's radius, the Gaussian's standard
        deviation -- in sample steps (``over=index``), seconds (``time``) or scene units
        (``distance``).  ``None`` takes 3, 2 and 2 steps (typical steps of the data for
        ``time`` and ``distance``).
    over : {"index", "time", "distance"}
        Filters only: what the width measures.  ``index`` is the lecture's rule for
        evenly sampled points; ``time`` and ``distance`` suit uneven samples (a track
        that pauses, a receiver that logs faster when it moves), see :mod:`.irregular`.
    ends : str, optional
        ``cubic``: ``keep`` (default), ``extrapolate`` or ``follow``; filters: ``clamp``,
        ``reflect`` or ``extrapolate`` (default).  Unused for a closed path.
    points : int
        ``bspline``: control points; 0 picks ``max(degree + 1, n // 10)`` up to 200.
    degree : int
        ``bspline``: polynomial degree, 1 to 9 (default 3, cubic).
    """

    method: str = "average"
    passes: int = 1
    width: float | None = None
    ends: str | None = None
    points: int = 0
    degree: int = 3
    over: str = "index"

    FIELDS: ClassVar[tuple[str, ...]] = ("passes", "width", "ends", "points", "degree", "over")

    def __post_init__(self) -> None:
        SMOOTHING_METHODS.entry(self.method)  # an unknown method names the closest
        for name in ("ends", "over"):
            value = getattr(self, name)
            if not (isinstance(value, str) or (name == "ends" and value is None)):
                raise InvalidParameterError(f"`{name}` must be text, got {value!r}.", name)
        object.__setattr__(self, "passes", whole_number(self.passes, "passes", 1, 10_000))
        object.__setattr__(self, "points", whole_number(self.points, "points", 0))
        object.__setattr__(self, "degree", whole_number(self.degree, "degree", 1, 9))
        if self.over not in OVER:
            raise InvalidParameterError(f"`over` must be one of {', '.join(OVER)}, got {self.over!r}.", "over")
        if self.over != "index" and self.method not in FILTERS:
            raise InvalidParameterError(f"`over` is for the filters ({', '.join(FILTERS)}), not {self.method!r}.", "over")
        if self.over != "index" and self.ends not in (None, "extrapolate"):
            raise InvalidParameterError(
                f"`ends` applies to smoothing by index; over {self.over} the ends are kept by the local line fit "
                "(as `extrapolate` does).",
                "ends",
            )
        if self.method in FILTERS and self.over != "index" and self.width is None:
            pass  # chosen from the data's typical step (smooth_points)
        elif self.method in FILTERS:
            width = _DEFAULT_WIDTH[self.method] if self.width is None else self.width
            if isinstance(width, (bool, np.bool_)) or not isinstance(width, (int, float, np.integer, np.floating)):
                raise InvalidParameterError(f"`width` must be a number ({_UNIT[self.over]}), got {width!r}.", "width")
            number = float(width) if abs(width) < 1e308 else float("inf")
            if not (np.isfinite(number) and number > 0):
                raise InvalidParameterError(f"`width` must be positive ({_UNIT[self.over]}), got {width!r}.", "width")
            object.__setattr__(self, "width", number)
        elif self.width is not None:
            raise InvalidParameterError(f"`width` is for the filters ({', '.join(FILTERS)}), not {self.method!r}.", "width")
        allowed = CUBIC_ENDS if self.method == "cubic" else FILTER_ENDS if self.method in FILTERS else ()
        if allowed:
            ends = allowed[0] if self.method == "cubic" and self.ends is None else self.ends or "extrapolate"
            if ends not in allowed:
                raise InvalidParameterError(
                    f"`ends` of {self.method!r} must be one of {', '.join(allowed)}, got {ends!r}.", "ends"
                )
            object.__setattr__(self, "ends", ends)
        elif self.ends is not None:
            raise InvalidParameterError(f"{self.method!r} has no `ends` choice (its end points stay).", "ends")

    @classmethod
    def from_text(cls, text: str) -> SmoothingOptions:
        """``"gaussian:width=8,ends=reflect,passes=2"`` as options (the CLI's ``--method``)."""
        return SMOOTHING_METHODS.parse(text)

    def to_text(self) -> str:
        """The text form, with every parameter of the method (round-trips :meth:`from_text`);
        ``over`` when it is not ``index``, ``width`` when it is set."""
        parts = []
        for k in SMOOTHING_METHODS.entry(self.method).parameter_names:
            value = getattr(self, k)
            if (k == "over" and value == "index") or value is None:
                continue
            parts.append(f"{k}={value:g}" if isinstance(value, float) else f"{k}={value}")
        return f"{self.method}:{','.join(parts)}"


_PASSES = Parameter("passes", int, "times the rule or filter is applied")
_WIDTH = Parameter("width", float, "filter width in sample steps")
_ENDS = Parameter("ends", str, "what happens at the ends of an open path")
_OVER = Parameter("over", str, "what the width measures: index (sample steps), time (seconds), distance (units)")
_UNIT = {"index": "sample steps", "time": "seconds", "distance": "scene units along the path"}

#: Every smoothing method and the parameters it takes.
SMOOTHING_METHODS: Registry[SmoothingOptions] = Registry("method", "smoothing method")
for _name, _params, _what in (
    ("average", (_PASSES,), "the lecture's 1/4-1/2-1/4 neighbour averaging"),
    ("cubic", (_PASSES, _ENDS), "the lecture's cubic neighbour rule, with the parabola end rule"),
    ("box", (_PASSES, _WIDTH, _ENDS, _OVER), "convolution with a box filter"),
    ("tent", (_PASSES, _WIDTH, _ENDS, _OVER), "convolution with a tent filter"),
    ("gaussian", (_PASSES, _WIDTH, _ENDS, _OVER), "convolution with a Gaussian filter"),
    ("bspline", (Parameter("points", int, "control points (0: chosen from the data)"),
                 Parameter("degree", int, "polynomial degree, 1 to 9")),
     "least-squares B-spline approximation (does not pass through the data)"),
):
    SMOOTHING_METHODS.add(_name, functools.partial(SmoothingOptions, _name), _params, _what)

#: The method names, in order.
METHODS = tuple(SMOOTHING_METHODS.names())


@dataclasses.dataclass
class Smoothed:
    """A smoothed sequence of points and what it cost.

    Attributes
    ----------
    points : ndarray, shape (n, 3)
        The smoothed position of each input point (for ``bspline``, the curve at the
        point's parameter).
    original : ndarray, shape (n, 3)
    closed : bool
    options : SmoothingOptions
    curve : BSplinePath or None
        ``bspline`` only: the approximating curve itself.
    messages : list of Message
    """

    points: NDArray[np.float64]
    original: NDArray[np.float64]
    closed: bool
    options: SmoothingOptions
    curve: BSplinePath | None = None
    messages: list[Message] = dataclasses.field(default_factory=list)

    @property
    def moved(self) -> NDArray[np.float64]:
        """Distance each point moved, shape (n,)."""
        return np.linalg.norm(self.points - self.original, axis=1)

    @property
    def max_moved(self) -> float:
        return float(self.moved.max())

    @property
    def rms_moved(self) -> float:
        return float(np.sqrt(np.mean(self.moved**2)))

    def summary(self) -> str:
        """``"gaussian:width=8,... moved points by at most 0.12 (RMS 0.034)"``."""
        return f"{self.options.to_text()} moved the points by at most {self.max_moved:.4g} (RMS {self.rms_moved:.4g})"


def check_points(points: ArrayLike, name: str = "points") -> NDArray[np.float64]:
    """Points as an (n, 3) float array: numbers, finite, at most
    :data:`~..checks.MAX_COORDINATE` in size; a row at fault is refused by its index.

    No copy for a float64 array (the input is never written to): 10^6 points cost a
    finiteness check, not a duplicate.
    """
    return checked_points(points, name)


def smooth_points(
    points: ArrayLike,
    options: SmoothingOptions | str = SmoothingOptions(),
    closed: bool = False,
    times: ArrayLike | None = None,
) -> Smoothed:
    """Smooth a sequence of points by one of :data:`METHODS`.

    Parameters
    ----------
    points : array_like, shape (n, 3)
        In order along the path (any unit).
    options : SmoothingOptions or str
        Or its text form, ``"tent:width=1.5,passes=3"``.
    closed : bool
        The points form a loop: no ends, every rule wraps around.  Give the loop
        without repeating its first point at the end (a repeated one is dropped).
    times : array_like, shape (n,), optional
        When each point was recorded (non-decreasing).  ``bspline`` is then
        parameterised by them instead of chord length, so that the smoothed point ``i``
        is where the object should be at time ``i``; the filters need them for
        ``over=time``, and say when they vary enough that smoothing by index weighs
        neighbours unevenly.

    Returns
    -------
    Smoothed

    Raises
    ------
    PathError
        Points of the wrong shape, non-finite rows, fewer points than the method
        needs.
    InvalidParameterError
        A width wider than the data, more control points than points, times that
        decrease.
    """
    opts = SmoothingOptions.from_text(options) if isinstance(options, str) else options
    if not isinstance(opts, SmoothingOptions):
        raise InvalidParameterError(
            f"`options` must be SmoothingOptions or their text, got {type(options).__name__}.", "options"
        )
    closed = flag(closed, "closed")
    p = check_points(points)
    messages: list[Message] = []
    if closed and len(p) > 1 and np.array_equal(p[0], p[-1]):
        p = p[:-1]
        messages.append(Message.info("The loop's last point repeats its first; it was dropped."))
    method = opts.method
    need = max(_MIN_POINTS[method], opts.degree + 1 if method == "bspline" else 0)
    if len(p) < need:
        raise PathError(f"{method!r} smoothing needs at least {need} points, got {len(p)} in `points`.", "points")
    if method in FILTERS and opts.over == "index":
        span = len(p) if closed else len(p) - 1
        if opts.width > span:  # type: ignore[operator]  # not None over the index (__post_init__)
            raise InvalidParameterError(
                f"`width` {opts.width:g} is wider than the data ({len(p)} points span {span} sample steps).", "width"
            )
    if times is not None and method not in FILTERS and method != "bspline":
        raise InvalidParameterError(
            "`times` applies to 'bspline' and the filters (the neighbour rules take one point per sample).", "times"
        )
    stamps = None if times is None else _check_times(times, len(p))
    out = p
    curve = None
    if method == "average":
        for _ in range(opts.passes):
            out = _average_pass(out, closed)
    elif method == "cubic":
        for _ in range(opts.passes):
            out = _cubic_pass(out, closed, opts.ends or "keep")
    elif method in FILTERS and opts.over != "index":
        if closed:
            raise InvalidParameterError(f"`over={opts.over}` smooths an open track; a closed loop is smoothed by index.", "over")
        if opts.over == "time":
            if stamps is None:
                raise InvalidParameterError("`over=time` needs the times the points were recorded (t,x,y,z or GPX).", "over")
            coordinate = stamps
        else:
            coordinate = chord_coordinate(p)
        width = opts.width
        if width is None:
            width, note = default_width(opts, np.diff(coordinate))
            messages.append(note)
        out = local_linear(p, coordinate, method, width, opts.passes)
    elif method in FILTERS:
        if stamps is not None and (uneven := spacing_varies(stamps)) is not None:
            messages.append(Message.info(
                f"The points are unevenly spaced in time (steps from {uneven[0]:.3g} s to {uneven[1]:.3g} s); smoothing "
                "by index weighs them unevenly -- `over=time` smooths by time instead."
            ))
        weights = kernel_weights(method, opts.width)  # type: ignore[arg-type]  # as above
        for _ in range(opts.passes):
            out = _convolve(out, weights, opts.ends or "extrapolate", closed)
    else:
        params = stamps
        if params is not None and closed:
            raise InvalidParameterError("`times` cannot parameterise a closed loop.", "times")
        distinct = len(p) if params is not None else int(1 + np.count_nonzero(np.any(np.diff(p, axis=0) != 0, axis=1)))
        if distinct == 1:
            raise InvalidParameterError(
                "All the points are at the same place: there is no path to approximate (`points`).", "points"
            )
        m = opts.points or min(200, max(opts.degree + 1, len(p) // 10))
        if m < opts.degree + 1:
            raise InvalidParameterError(
                f"`points` ({m}) must be at least degree + 1 ({opts.degree + 1}).", "points"
            )
        if m > distinct:
            raise InvalidParameterError(
                f"`points` ({m}) is more than the {distinct} distinct points can fix; ask for at most {distinct}.", "points"
            )
        if not opts.points:
            messages.append(Message.info(f"B-spline approximation with {m} control points (set `points` to choose)."))
        curve, out = approximate(p, m, opts.degree, closed, params)
    return Smoothed(out, p, closed, opts, curve, messages)


def default_width(options: SmoothingOptions, steps: NDArray[np.float64]) -> tuple[float, Message]:
    """The width a filter smoothing over time or distance takes when none is given: its
    default number of typical steps (the median positive step).

    Parameters
    ----------
    options : SmoothingOptions
        Of a filter (``box``, ``tent``, ``gaussian``).
    steps : array_like, shape (k,)
        The steps of the coordinate smoothed over (seconds or scene units), finite.

    Returns
    -------
    width : float
    note : Message
        Says the width chosen, for the user.

    Raises
    ------
    InvalidParameterError
        ``options`` not a filter's, ``steps`` not finite numbers of shape (k,).
    """
    if not isinstance(options, SmoothingOptions) or options.method not in FILTERS:
        raise InvalidParameterError(f"`options` must be a filter's ({', '.join(FILTERS)}).", "options")
    steps = real_array(steps, "steps", ndim=1, expected="(k,)")
    positive = steps[steps > 0]
    typical = float(np.median(positive)) if positive.size else 1.0
    width = _DEFAULT_WIDTH[options.method] * typical
    return width, Message.info(
        f"Width {width:.4g} {_UNIT[options.over]}: {_DEFAULT_WIDTH[options.method]:g} typical steps (set `width` to choose)."
    )


def _check_times(times: ArrayLike, count: int) -> NDArray[np.float64]:
    """Times, one per point, finite and non-decreasing."""
    params = real_array(times, "times", finite=False)
    if params.shape != (count,) or not np.isfinite(params).all():
        raise InvalidParameterError(f"`times` must be {count} finite numbers, one per point.", "times")
    back = np.flatnonzero(np.diff(params) < 0)
    if back.size:
        raise InvalidParameterError(f"`times` decrease at point {int(back[0]) + 1}.", "times")
    return params


__all__ = ["METHODS", "SMOOTHING_METHODS", "Smoothed", "SmoothingOptions", "check_points", "default_width", "smooth_points"]
