"""Timing past moving obstacles: path–velocity decomposition with a proven clearance.

The route is fixed (a static route, or the straight line); what is planned is *when* the
mover is where along it.  In the plane of time ``t`` and arc length ``s`` each moving
obstacle forbids the cells where the route's point ``P(s)`` is closer than the growth
(clearance + mover radius) to the obstacle's ball at time ``t``.  A monotone distance-time
function from ``(t0, 0)`` to ``(t1, L)`` that keeps out of the forbidden region is searched
on a grid (dynamic programming, the cost being the squared departure from the average
speed: the mover goes at an even pace where it can, waits for an obstacle to pass or goes
ahead of it where it must), then made smooth (a shape-preserving cubic through few keys).

The proof.  An obstacle is known at its samples (sub-frames) and moves along the chord
between two samples (the model: straight, even motion between samples).  The grid's value
``F[j, i]`` is the distance from ``P(s_i)`` to every ball at ``t_j``, minus the growth,
minus half the longest chord next to ``t_j`` (the obstacle is never farther than that from
one of the two samples around any time).  A timing is accepted when, for every interval
``[t_j, t_{j+1}]``, the cells covering ``[s(t_j), s(t_{j+1})]`` hold ``F >= ds/2 + slack`` in
both rows: ``s(t)`` is monotone, so it stays in that span, and any ``s`` of the span is
within ``ds/2`` of a covering cell (arc length >= chord).  So the mover keeps the clearance
at *every* time, not only at samples, by at least :attr:`PlannedTiming.certified`.

Times are in the caller's unit (frames in Pathglide), speeds in scene units per that unit.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..arclength import ArcLength
from ..checks import nonnegative, one_of, real_array, real_number
from ..errors import InvalidParameterError, PathglideError
from ..paths.path import Path
from ..timing.keyed import KeyedTiming
from .errors import ObstacleError
from .planner import GroundRoute, SpaceViaRoute, plan_ground, plan_space_via
from .shapes import Box, GroundObstacle, Sphere
from .space import SpaceRoute, plan_space

Array = NDArray[np.float64]

#: Without a speed limit the search allows this many times the average speed.
DEFAULT_SPEED_FACTOR = 4.0
#: Largest number of arc-length cells and of time rows (the grid's memory and time).
MAX_CELLS = 3000
MAX_ROWS = 2400
#: Cells the mover may cross in one time row at the speed limit (the speed's resolution).
STEPS_PER_ROW = 10
#: Fewest time rows over the range.
MIN_ROWS = 100


class NoTimingError(PathglideError, ValueError):
    """No timing on the route keeps the clearance from the moving obstacles.

    ``obstacle`` is the index of the obstacle that blocks (-1 when the speed limit alone
    makes the route impossible), ``time`` when it blocks, ``distance`` where along the route.
    """

    def __init__(self, message: str, parameter: str, obstacle: int = -1, time: float = float("nan"),
                 distance: float = float("nan")) -> None:
        super().__init__(message, parameter)
        self.obstacle = obstacle
        self.time = time
        self.distance = distance


@dataclass(frozen=True)
class MovingObstacle:
    """An obstacle whose ball moves: its centre sampled at times (sub-frames).

    Parameters
    ----------
    times : array_like, shape (k,)
        Strictly increasing sample times (frames), ``k >= 1``.
    centres : array_like, shape (k, 3)
        The ball's centre at each time; between samples it moves along the chord.
    radius : float
        The ball's radius (>= 0): the obstacle is rigid, its enclosing sphere moves.
    name : str
        Shown in messages.
    """

    times: Array
    centres: Array
    radius: float
    name: str = ""

    def __post_init__(self) -> None:
        t = real_array(self.times, "times", ndim=1, expected="(k,)", error=ObstacleError)
        c = real_array(self.centres, "centres", error=ObstacleError)
        if c.shape != (len(t), 3) or len(t) == 0:
            raise ObstacleError(f"`centres` must have shape ({len(t)}, 3) (one per time), got {c.shape}.", "centres")
        if len(t) > 1 and not (np.diff(t) > 0).all():
            raise ObstacleError(f"The sample `times` of the obstacle {self.name!r} must increase strictly.", "times")
        r = real_number(self.radius, "radius", error=ObstacleError)
        if r < 0:
            raise ObstacleError(f"`radius` of the moving obstacle {self.name!r} must be >= 0, got {r}.", "radius")
        object.__setattr__(self, "times", t)
        object.__setattr__(self, "centres", c)
        object.__setattr__(self, "radius", r)

    def at(self, t: ArrayLike) -> Array:
        """The centre at times ``t`` (m,) -> (m, 3), linear between samples, held outside."""
        tt = np.asarray(t, dtype=np.float64)
        return np.stack([np.interp(tt, self.times, self.centres[:, a]) for a in range(3)], axis=-1)

    @property
    def moves(self) -> bool:
        return bool(len(self.times) > 1 and np.ptp(self.centres, axis=0).max() > 0)


@dataclass(frozen=True)
class PlannedTiming:
    """A timing along a route that keeps the clearance from moving obstacles.

    Attributes
    ----------
    timing : KeyedTiming
        Normalised ``s(t)``: ``t = (time - t0) / (t1 - t0)``, ``s`` = arc length / ``length``.
    keys : tuple of (t, s)
        Its keys (normalised), monotone.
    t0, t1, length : float
        The time range and the route's length.
    certified : float
        A proven lower bound, over every time in ``[t0, t1]``, of the distance from the mover's
        centre to every grown obstacle ball (>= 0: the clearance holds everywhere; see the module).
    certified_time, certified_distance : float
        Where that bound is smallest; ``certified_obstacle`` the obstacle (-1 without any).
    min_clearance : float
        The smallest clearance on a dense sampling (distance to the ball minus the mover's
        radius), at ``min_clearance_time`` from ``min_clearance_obstacle``.
    max_speed : float
        The limit searched within (units per time unit); ``peak_speed`` the timing's own
        largest speed (sampled densely).
    rows, cells : int
        The grid searched.
    notes : tuple of str
    unevenness : float
        The grid timing's departure from an even pace, ``Σ (speed - average)² dt`` over
        ``average² (t1 - t0)`` (0: an even pace; what the search makes least).
    method : str
        ``search`` or ``greedy`` (see :func:`plan_timing`).
    """

    timing: KeyedTiming
    keys: tuple[tuple[float, float], ...]
    t0: float
    t1: float
    length: float
    certified: float
    certified_time: float
    certified_distance: float
    certified_obstacle: int
    min_clearance: float
    min_clearance_time: float
    min_clearance_obstacle: int
    max_speed: float
    peak_speed: float
    rows: int
    cells: int
    notes: tuple[str, ...] = field(default=())
    unevenness: float = 0.0
    method: str = "search"

    def distance(self, time: ArrayLike) -> Array:
        """Arc length along the route at ``time`` (m,) -> (m,)."""
        t = (np.asarray(time, dtype=np.float64) - self.t0) / (self.t1 - self.t0)
        return self.timing.value(t) * self.length


def _label(obstacles: Sequence[MovingObstacle], k: int) -> str:
    name = obstacles[k].name if 0 <= k < len(obstacles) else ""
    return f"The obstacle {name!r}" if name else f"Obstacle {k}"


def _time_grid(obstacles: Sequence[MovingObstacle], t0: float, t1: float, target: float) -> Array:
    """The rows: every sample time in ``(t0, t1)`` and the ends, intervals subdivided so no
    obstacle moves more than ``target`` between rows (its margin is half that)."""
    times = [np.array([t0, t1])]
    for ob in obstacles:
        times.append(ob.times[(ob.times > t0) & (ob.times < t1)])
    t = np.unique(np.concatenate(times))
    # At least MIN_ROWS rows, so the timing has room to change pace.
    pieces = np.maximum(1, np.ceil(np.diff(t) * MIN_ROWS / (t1 - t0) - 1e-9)).astype(int)
    if target > 0 and obstacles:
        chords = np.zeros(len(t) - 1)
        for ob in obstacles:
            c = ob.at(t)
            chords = np.maximum(chords, np.linalg.norm(np.diff(c, axis=0), axis=1))
        pieces = np.maximum(pieces, np.ceil(chords / target)).astype(int)
    # Fewer rows than asked keeps the proof (the margins are the rows' own chords), only wider.
    while pieces.sum() + 1 > MAX_ROWS and pieces.max() > 1:
        pieces = np.maximum(1, pieces // 2)
    if pieces.max() > 1:
        parts = [np.linspace(t[j], t[j + 1], pieces[j] + 1)[:-1] for j in range(len(t) - 1)]
        t = np.concatenate([*parts, t[-1:]])
    return t


def _free_values(points: Array, obstacles: Sequence[MovingObstacle], t: Array,
                 growth: float) -> tuple[Array, NDArray[np.int32]]:
    """``F`` (rows, cells) -- the distance from each route point to every grown ball at each
    row, minus half the obstacle's longest chord next to the row -- and the obstacle that
    sets it (rows, cells) int."""
    rows, cells = len(t), len(points)
    best = np.full((rows, cells), np.inf)
    who = np.full((rows, cells), -1, dtype=np.int32)
    for k, ob in enumerate(obstacles):
        c = ob.at(t)
        chord = np.linalg.norm(np.diff(c, axis=0), axis=1)
        half = 0.5 * np.maximum(np.concatenate([[0.0], chord]), np.concatenate([chord, [0.0]]))
        for a in range(0, rows, 256):
            b = min(rows, a + 256)
            d2 = np.zeros((b - a, cells))
            for axis in range(3):
                diff = points[None, :, axis] - c[a:b, axis, None]
                d2 += diff * diff
            d = np.sqrt(d2) - ((ob.radius + growth) + half[a:b, None])
            closer = d < best[a:b]
            best[a:b] = np.where(closer, d, best[a:b])
            who[a:b] = np.where(closer, k, who[a:b])
    return best, who


def _runs(free: NDArray[np.bool_]) -> NDArray[np.int32]:
    """For each cell, how many free cells start there (itself included), along each row."""
    rows, cells = free.shape
    run = np.zeros((rows, cells + 1), dtype=np.int32)
    for i in range(cells - 1, -1, -1):
        run[:, i] = np.where(free[:, i], run[:, i + 1] + 1, 0)
    return run[:, :cells]


def _search(free: NDArray[np.bool_], dt: Array, ds: float, speed: float, average: float,
            kmax: int) -> tuple[NDArray[np.intp] | None, NDArray[np.intp]]:
    """The grid timing: cell index per row from cell 0 at the first row to the last cell at
    the last, at most ``kmax`` cells a row (and the speed limit), every cell swept free in
    both rows, least sum of ``(speed - average)^2 dt``.  Returns ``(path or None, furthest)``:
    ``furthest[j]`` the furthest cell reachable at row ``j`` (-1 where none)."""
    rows, cells = free.shape
    run = _runs(free)
    cost = np.full(cells, np.inf)
    if free[0, 0]:
        cost[0] = 0.0
    back = np.zeros((rows, cells), dtype=np.int16)
    furthest = np.full(rows, -1, dtype=np.intp)
    furthest[0] = 0 if free[0, 0] else -1
    kk = np.arange(kmax + 1)
    # Many grid timings cost the same (an average of 2.5 cells a row is any mix of 2 and 3):
    # a pull towards the even pace, too small to outweigh any real difference, picks the
    # most even of them.
    where = np.arange(cells) * ds
    elapsed = np.concatenate([[0.0], np.cumsum(dt)])
    quantum = (ds / float(dt.max())) ** 2 * float(dt.min())
    tie = 1e-3 * quantum / ((ds * cells) ** 2 * float(elapsed[-1]))
    for j in range(rows - 1):
        limit = min(kmax, cells - 1, int(math.floor(speed * dt[j] / ds + 1e-9)))
        # A move of k cells from i is allowed when cells i..i+k are free in both rows.
        reach = np.minimum(run[j], run[j + 1]) - 1
        # Windows over the cells padded in front: column m is the move k = limit - m into each cell.
        pad_cost = np.concatenate([np.full(limit, np.inf), cost])
        pad_reach = np.concatenate([np.full(limit, -1), reach])
        win_cost = np.lib.stride_tricks.sliding_window_view(pad_cost, limit + 1)
        win_reach = np.lib.stride_tricks.sliding_window_view(pad_reach, limit + 1)
        k = kk[limit::-1]
        step = ((k * ds / dt[j] - average) ** 2) * dt[j]
        cand = np.where(win_reach >= k, win_cost + step, np.inf)
        m = np.argmin(cand, axis=1)
        cost = cand[np.arange(cells), m] + tie * (where - average * elapsed[j + 1]) ** 2 * dt[j]
        back[j + 1] = k[m]
        finite = np.flatnonzero(np.isfinite(cost))
        furthest[j + 1] = finite[-1] if finite.size else -1
        if not finite.size:
            break
    if not np.isfinite(cost[-1]):
        return None, furthest
    path = np.zeros(rows, dtype=np.intp)
    i = cells - 1
    for j in range(rows - 1, -1, -1):
        path[j] = i
        i -= int(back[j, i])
    return path, furthest


def _greedy(free: NDArray[np.bool_], dt: Array, ds: float, speed: float,
            kmax: int) -> tuple[NDArray[np.intp] | None, NDArray[np.intp]]:
    """The lecture's baseline on the same grid: each row, the pace that arrives on time
    (what is left over the rows left); when that is blocked, slow down or wait for the
    obstacle to pass; when waiting is blocked too, go ahead of it as fast as allowed; stuck
    otherwise.  Returns ``(path or None, furthest)`` as :func:`_search`."""
    rows, cells = free.shape
    run = _runs(free)
    path = np.zeros(rows, dtype=np.intp)
    furthest = np.full(rows, -1, dtype=np.intp)
    if not free[0, 0]:
        return None, furthest
    i = 0
    furthest[0] = 0
    for j in range(rows - 1):
        limit = min(kmax, cells - 1 - i, int(math.floor(speed * dt[j] / ds + 1e-9)))
        reach = min(int(run[j, i]), int(run[j + 1, i])) - 1
        pace = min(limit, int(math.ceil((cells - 1 - i) / (rows - 1 - j) - 1e-9)))
        order = [pace, *range(pace - 1, -1, -1), *range(pace + 1, limit + 1)]
        step = next((k for k in order if k <= reach), None)
        if step is None:
            return None, furthest
        i += step
        path[j + 1] = furthest[j + 1] = i
    return (path, furthest) if i == cells - 1 else (None, furthest)


def _simplify(t: Array, s: Array, tolerance: float) -> NDArray[np.intp]:
    """Indices of a Douglas–Peucker simplification of the polyline (t, s) (vertical error)."""
    keep = np.zeros(len(t), dtype=bool)
    keep[[0, -1]] = True
    stack = [(0, len(t) - 1)]
    while stack:
        a, b = stack.pop()
        if b <= a + 1:
            continue
        x = t[a + 1:b]
        line = s[a] + (s[b] - s[a]) * (x - t[a]) / (t[b] - t[a])
        err = np.abs(s[a + 1:b] - line)
        m = int(np.argmax(err))
        if err[m] > tolerance:
            keep[a + 1 + m] = True
            stack += [(a, a + 1 + m), (a + 1 + m, b)]
    return np.flatnonzero(keep)


def _swept_bound(timing: KeyedTiming, t: Array, t0: float, span: float, length: float, values: Array,
                 ds: float) -> tuple[float, int, int]:
    """The proven bound (module) of a timing over the grid: ``min F - ds/2`` over the cells
    covering each interval's span in both its rows, with the row and cell where it is least."""
    s = timing.value((t - t0) / span) * length
    lo = np.floor(s[:-1] / ds + 1e-9).astype(int)
    hi = np.ceil(s[1:] / ds - 1e-9).astype(int)
    cells = values.shape[1]
    lo, hi = np.clip(lo, 0, cells - 1), np.clip(np.maximum(hi, lo), 0, cells - 1)
    width = int((hi - lo).max()) + 1
    idx = lo[:, None] + np.arange(width)[None, :]
    valid = idx <= hi[:, None]
    idx = np.minimum(idx, cells - 1)
    j = np.arange(len(t) - 1)[:, None]
    both = np.minimum(values[j, idx], values[j + 1, idx])
    both = np.where(valid, both, np.inf)
    flat = int(np.argmin(both))
    r, w = divmod(flat, width)
    return float(both[r, w]) - 0.5 * ds, r, int(idx[r, w])


def _peak_speed(timing: KeyedTiming, span: float, length: float, n: int) -> float:
    u = np.linspace(0.0, 1.0, n)
    return float(np.abs(timing.derivative(u)).max()) * length / span


def _blocked(values: Array, who: NDArray[np.int32], free: NDArray[np.bool_], furthest: NDArray[np.intp], t: Array, ds: float,
             speed: float, kmax: int, obstacles: Sequence[MovingObstacle], unit: str) -> NoTimingError:
    """The error naming the obstacle and the time that stop every timing."""
    rows, cells = free.shape
    reached = furthest >= 0
    if not reached[0]:
        k = int(who[0, 0])
        return NoTimingError(
            f"{_label(obstacles, k)} is within the clearance of the start at {unit} {t[0]:g} "
            f"(by {-values[0, 0] + 0.5 * ds:.4g}): the mover cannot set out; move the start or the obstacle, or "
            "lower the clearance.", "start", k, float(t[0]), 0.0)
    last = int(np.flatnonzero(reached)[-1])
    if last == rows - 1 and not free[-1, -1]:
        k = int(who[-1, -1])
        return NoTimingError(
            f"{_label(obstacles, k)} is within the clearance of the goal at {unit} {t[-1]:g}: the "
            "mover cannot arrive then; move the goal or change the frame range.", "goal", k, float(t[-1]), float(ds * (cells - 1)))
    # The first row where every reachable state has fallen too far behind to arrive in
    # time at the speed limit (or none is left): what stands just ahead of the furthest.
    steps = np.minimum(kmax, np.floor(speed * np.diff(t) / ds + 1e-9))
    cells_needed = (cells - 1) - np.concatenate([np.cumsum(steps[::-1])[::-1], [0.0]])
    fatal = np.flatnonzero(furthest < cells_needed)
    j = int(fatal[0]) if fatal.size else rows - 1
    p = max(j - 1, 0)
    start = max(int(furthest[p]), 0) + 1
    window = values[p:j + 1, start:min(cells, start + kmax + 1)]
    if window.size == 0:
        start, window = cells - 1, values[p:j + 1, cells - 1:]
    r, c = np.unravel_index(int(np.argmin(window)), window.shape)
    row, cell = p + int(r), start + int(c)
    k = int(who[row, cell])
    return NoTimingError(
        f"{_label(obstacles, k)} blocks the route at {unit} {t[row]:.4g}, "
        f"{cell * ds:.4g} along it: no timing within the speed limit (`max_speed`) gets past it and arrives on "
        "the last frame; allow a higher speed, a longer frame range, or a route around it.",
        "max_speed", k, float(t[row]), float(cell * ds))


def plan_timing(
    path: Path,
    obstacles: Sequence[MovingObstacle],
    t0: float,
    t1: float,
    clearance: float = 0.0,
    radius: float = 0.0,
    max_speed: float | None = None,
    slack: float = 0.0,
    unit: str = "frame",
    method: str = "search",
    per_second: float = 0.0,
) -> PlannedTiming:
    """A timing along ``path`` from ``t0`` to ``t1`` keeping the clearance from moving obstacles.

    Parameters
    ----------
    path : Path
        The route, from the start (``s = 0`` at ``t0``) to the goal (``s = L`` at ``t1``).
    obstacles : sequence of MovingObstacle
    t0, t1 : float
        The time range, ``t1 > t0`` (frames).
    clearance, radius : float
        As :func:`~.planner.plan_ground`: the mover's centre keeps ``clearance + radius``
        from every ball.
    max_speed : float, optional
        Largest speed along the route (units per time unit); default
        :data:`DEFAULT_SPEED_FACTOR` times the average speed.
    slack : float
        Extra distance the proof must keep (>= 0): room for what evaluates the timing
        differently (keys interpolated between frames).
    unit : str
        The time unit's word in messages.
    per_second : float
        Time units a second (the frame rate): when > 0, speeds in messages are given in
        scene units per second (as the caller's ``max_speed`` option is); else per ``unit``.
    method : {"search", "greedy"}
        ``search``: the least departure from an even pace over every timing of the grid;
        ``greedy``: the lecture's baseline (keep the pace that arrives on time, wait when
        blocked, go ahead when waiting is blocked), which can miss timings the search finds.

    Returns
    -------
    PlannedTiming

    Raises
    ------
    InvalidParameterError
        Times not finite or not increasing, a negative clearance, radius or slack, a
        speed limit that is not positive.
    NoTimingError
        No timing exists: the average speed alone is over the limit (``max_speed``), an
        obstacle is on the start at ``t0`` or the goal at ``t1``, or it blocks the route
        (named, with the time and where along the route).
    """
    if not isinstance(path, Path):
        raise InvalidParameterError(f"`path` must be a Path, got {type(path).__name__}.", "path")
    t0, t1 = real_number(t0, "t0"), real_number(t1, "t1")
    if not t1 > t0:
        raise InvalidParameterError(f"The time range must increase: `t1` ({t1:g}) <= `t0` ({t0:g}).", "t1")
    c, r, sl = nonnegative(clearance, "clearance"), nonnegative(radius, "radius"), nonnegative(slack, "slack")
    method = one_of(method, "method", ("search", "greedy"))
    obstacles = list(obstacles)
    for i, ob in enumerate(obstacles):
        if not isinstance(ob, MovingObstacle):
            raise ObstacleError(f"`obstacles` item {i} is a {type(ob).__name__}, not a MovingObstacle.", "obstacles")
    growth = c + r
    table = ArcLength(path, tolerance=1e-9)
    length = float(table.length)
    span = t1 - t0
    average = length / span
    if max_speed is None:
        vmax = DEFAULT_SPEED_FACTOR * average
    else:
        vmax = real_number(max_speed, "max_speed")
        if not vmax > 0:
            raise InvalidParameterError(f"`max_speed` must be > 0, got {vmax:g}.", "max_speed")

    def speed(v: float) -> str:
        return f"{v * per_second:.4g} units per second" if per_second > 0 else f"{v:.4g} per {unit}"

    if average > vmax * (1 + 1e-12):
        raise NoTimingError(
            f"The route is {length:.6g} long: covering it from {unit} {t0:g} to {t1:g} needs an average speed of "
            f"{speed(average)}, over the speed limit {speed(vmax)} (`max_speed`); allow more frames or a "
            "higher speed.", "max_speed", -1, t0, 0.0)
    notes: list[str] = []
    # Rows: an obstacle moves at most a quarter of the growth (or of the ball) between rows.
    smallest = min((ob.radius for ob in obstacles), default=0.0)
    t = _time_grid(obstacles, t0, t1, 0.25 * max(growth, smallest, 1e-3 * length))
    dt = np.diff(t)
    # Cells: a whole number of them per row at the speed limit on the shortest row, so the
    # grid's speeds reach the limit; small next to the growth; at most MAX_CELLS if it can.
    reach = vmax * float(dt.min())
    ds_lo = length / (MAX_CELLS - 1)
    steps = STEPS_PER_ROW if reach / STEPS_PER_ROW >= ds_lo else max(1, int(reach // ds_lo))
    ds0 = reach / steps
    ds = max(min(ds_lo, ds0), min(ds0, 0.25 * max(growth, 1e-6), length / 64))
    cells = int(math.ceil(length / ds - 1e-9)) + 1
    ds = length / (cells - 1)
    if np.floor(vmax * dt / ds + 1e-9).sum() < cells - 1:
        raise NoTimingError(
            f"The route is {length:.6g} long: covering it from {unit} {t0:g} to {t1:g} needs an average speed of "
            f"{speed(average)}, the speed limit itself ({speed(vmax)}, `max_speed`): there is no room to "
            "wait for anything; allow more frames or a higher speed.", "max_speed", -1, t0, 0.0)
    u = table.u_of_s(np.linspace(0.0, length, cells))
    points = path.evaluate(u)
    values, who = _free_values(points, obstacles, t, growth)
    need = 0.5 * ds + sl
    free = values >= need
    kmax = max(1, int(math.ceil(vmax * float(dt.max()) / ds)))
    # PCHIP may overshoot a grid speed by up to 1.5x between keys: search tighter if it does.
    limit = vmax
    found: tuple[KeyedTiming, float, float] | None = None
    for _attempt in range(4):
        if method == "greedy":
            grid, furthest = _greedy(free, dt, ds, limit, kmax)
        else:
            grid, furthest = _search(free, dt, ds, limit, average, kmax)
        if grid is None:
            if found is not None:
                break
            raise _blocked(values, who, free, furthest, t, ds, limit, kmax, obstacles, unit)
        tn, sn = (t - t0) / span, grid * ds / length
        sn[-1] = 1.0
        timing = None
        for tol in (2.0, 0.5, 0.0):
            idx = _simplify(tn, sn, tol * ds / length) if tol > 0 else np.arange(len(tn))
            candidate = KeyedTiming(tuple(zip(tn[idx].tolist(), sn[idx].tolist())))
            bound, _, _ = _swept_bound(candidate, t, t0, span, length, values, ds)
            if bound >= sl - 1e-12:
                timing = candidate
                break
        assert timing is not None  # every row's key: the grid path itself, swept free
        peak = _peak_speed(timing, span, length, 64 * len(t))
        speeds = np.diff(grid) * ds / dt
        found = (timing, peak, float(((speeds - average) ** 2 * dt).sum() / (average**2 * span)))
        if peak <= vmax * (1 + 1e-6):
            break
        limit *= vmax / peak * 0.98
        if average > limit:
            break
    assert found is not None
    timing, peak, unevenness = found
    if peak > vmax * (1 + 1e-6):
        notes.append(f"The smooth timing peaks at {speed(peak)}, {peak / vmax - 1:.2%} over the speed limit.")
    bound, row, cell = _swept_bound(timing, t, t0, span, length, values, ds)
    certified_obstacle = int(who[row, cell]) if obstacles else -1
    # A dense measure, independent of the grid: 8 samples a row.
    dense = np.linspace(t0, t1, 8 * (len(t) - 1) + 1)
    pos = path.evaluate(table.u_of_s(timing.value((dense - t0) / span) * length))
    min_c, min_t, min_k = np.inf, t0, -1
    for k, ob in enumerate(obstacles):
        d = np.linalg.norm(pos - ob.at(dense), axis=1) - ob.radius - r
        m = int(np.argmin(d))
        if d[m] < min_c:
            min_c, min_t, min_k = float(d[m]), float(dense[m]), k
    return PlannedTiming(
        timing, tuple((float(a), float(b)) for a, b in timing.keys), t0, t1, length, float(bound),
        float(t[row]), float(cell * ds), certified_obstacle, float(min_c), min_t, min_k, float(vmax), float(peak),
        len(t), cells, tuple(notes), unevenness, method)


@dataclass(frozen=True)
class MovingRoute:
    """A route and its timing planned together.

    Attributes
    ----------
    route : GroundRoute or SpaceRoute
        The route among the still obstacles (and, after a detour, the blocking obstacle's
        positions around the time it blocked, taken as still spheres).
    timing : PlannedTiming
    detours : tuple of str
        The obstacles routed around (in order), empty when the first route had a timing.
    extra : tuple of Sphere
        The still spheres the detours added, after ``still`` in the route planner's list
        (a route's obstacle index past ``still`` is one of them).
    """

    route: GroundRoute | SpaceRoute | SpaceViaRoute
    timing: PlannedTiming
    detours: tuple[str, ...]
    extra: tuple[Sphere, ...] = ()


#: Routes tried past the first: each goes round the obstacle that blocked the one before.
MAX_DETOURS = 3
#: Positions of a blocking obstacle taken as still spheres for a detour.
DETOUR_SPHERES = 9


def _swept_spheres(ob: MovingObstacle, time: float, reach: float, name: str) -> list[Sphere]:
    """The obstacle's balls around ``time``: the positions it passes while it is within
    ``reach`` of where it was then (at most :data:`DETOUR_SPHERES`)."""
    here = ob.at([time])[0]
    near = np.flatnonzero(np.linalg.norm(ob.centres - here, axis=1) <= reach)
    if near.size == 0:
        return [Sphere(here, ob.radius, name=name)]
    pick = near[np.unique(np.linspace(0, near.size - 1, min(DETOUR_SPHERES, near.size)).round().astype(int))]
    return [Sphere(c, ob.radius, name=name) for c in ob.centres[pick]]


def plan_moving(
    start: ArrayLike,
    goal: ArrayLike,
    still: Sequence[GroundObstacle],
    moving: Sequence[MovingObstacle],
    t0: float,
    t1: float,
    clearance: float = 0.0,
    radius: float = 0.0,
    max_speed: float | None = None,
    ground: bool = False,
    slack: float = 0.0,
    unit: str = "frame",
    via: Sequence[ArrayLike] = (),
    turn_radius: float = 0.0,
    per_second: float = 0.0,
) -> MovingRoute:
    """The route among the still obstacles and a timing past the moving ones.

    The route is :func:`~.planner.plan_ground` (``ground``; through ``via``, with
    ``turn_radius``) or :func:`~.space.plan_space` (:func:`~.planner.plan_space_via` through
    ``via``) among ``still``; :func:`plan_timing` times it.  When no timing exists and an obstacle
    blocks, the route is planned again around that obstacle's positions near the time it
    blocks (taken as still spheres) and timed again, up to :data:`MAX_DETOURS` times.
    ``slack`` (scene units) is kept beyond ``clearance`` both by the timing and by the route
    from the still obstacles.  ``per_second`` as :func:`plan_timing` (speeds in messages).

    Raises
    ------
    NoTimingError
        The first route's error when no route tried has a timing.
    InvalidParameterError, InsideObstacleError, NoRouteError
        As the planners (for the still obstacles).
    """
    # The route keeps the slack from the still obstacles too: the baked motion leaves the
    # route between frames as it leaves the planned timing.
    room = clearance + slack

    def route_among(obstacles: Sequence[GroundObstacle]) -> GroundRoute | SpaceRoute | SpaceViaRoute:
        if ground:
            return plan_ground(start, goal, obstacles, clearance=room, radius=radius, via=via,
                               turn_radius=turn_radius)
        solids = [o for o in obstacles if isinstance(o, Sphere | Box)]
        if len(solids) < len(obstacles):
            raise ObstacleError("In 3D the obstacles must be spheres or boxes (a convex hull only on the ground).",
                                "still")
        if len(via):
            return plan_space_via(start, goal, solids, clearance=room, radius=radius, via=via)
        return plan_space(start, goal, solids, clearance=room, radius=radius)

    obstacles: list[GroundObstacle] = list(still)
    route = route_among(obstacles)
    first: NoTimingError | None = None
    detours: list[str] = []
    for _attempt in range(MAX_DETOURS + 1):
        try:
            timing = plan_timing(route.path, moving, t0, t1, clearance, radius, max_speed, slack, unit,
                                 per_second=per_second)
            extra = tuple(o for o in obstacles[len(still):] if isinstance(o, Sphere))
            return MovingRoute(route, timing, tuple(detours), extra)
        except NoTimingError as exc:
            first = first or exc
            if exc.obstacle < 0 or _attempt == MAX_DETOURS:
                break
            ob = moving[exc.obstacle]
            name = ob.name or f"obstacle {exc.obstacle}"
            reach = 2.0 * (ob.radius + clearance + radius)
            obstacles += _swept_spheres(ob, exc.time, reach, name)
            try:
                route = route_among(obstacles)
            except PathglideError:
                break
            detours.append(name)
    assert first is not None
    raise first


__all__ = ["DEFAULT_SPEED_FACTOR", "MovingObstacle", "MovingRoute", "NoTimingError", "PlannedTiming", "plan_moving",
           "plan_timing"]
