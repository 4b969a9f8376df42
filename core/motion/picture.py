"""Show Motion's picture of a baked motion, as triangles: what Motion Paths do not show.

A marker at every frame coloured by the speed from that frame to the next (the
distance to the next marker over a frame's time: the spacing the markers show), the
object's axes every ``every`` frames (local X red, Y green, Z blue), for a camera that
looks at a centre of interest a line to it on the same frames, and a legend: a bar of
the colour ramp from the slowest speed to the fastest, and its two ends as text.
Everything is solid triangles, so that Blender's Solid mode (Color › Attribute) and a
render both show it; ``addon/bake/show_motion.py`` makes it a mesh object.

The ramp is viridis (perceptually uniform, readable with colour blindness, and dark
to light, so slow to fast reads in grey too), given by five stops in sRGB.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import points, real_array, whole_number
from ..errors import InvalidParameterError

Array = NDArray[np.float64]

#: The speed ramp: positions in [0, 1] and sRGB colours (viridis at 0, ¼, ½, ¾, 1).
RAMP_POSITIONS = np.array([0.0, 0.25, 0.5, 0.75, 1.0])
RAMP_COLOURS = np.array([
    [0x44, 0x01, 0x54],
    [0x3B, 0x52, 0x8B],
    [0x21, 0x91, 0x8C],
    [0x5E, 0xC9, 0x62],
    [0xFD, 0xE7, 0x25],
]) / 255.0

#: sRGB colours of the axis markers (local X, Y, Z) and of a camera's line of view.
AXIS_COLOURS = np.array([[0.90, 0.16, 0.16], [0.20, 0.80, 0.22], [0.16, 0.42, 1.00]])
VIEW_COLOUR = np.array([0.95, 0.95, 0.95])

#: What each vertex of the picture belongs to (its ``parts`` entry).
FRAME_MARKER, AXIS_MARKER, VIEW_LINE, LEGEND = 0, 1, 2, 3

#: Cells of the legend's colour bar.
LEGEND_CELLS = 32

# A unit octahedron: the frame marker (six vertices, eight faces, outward winding).
_OCTAHEDRON = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], dtype=np.float64)
_OCTAHEDRON_FACES = np.array([[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]])
# A bar: a triangular prism, three vertices round each end, three sides and two caps.
_PRISM_FACES = np.array([[0, 1, 4], [0, 4, 3], [1, 2, 5], [1, 5, 4], [2, 0, 3], [2, 3, 5], [0, 2, 1], [3, 4, 5]])
# A box (the legend's cells): corners by bits (x, y, z), twelve triangles.
_BOX = np.array([[(i >> 0) & 1, (i >> 1) & 1, (i >> 2) & 1] for i in range(8)], dtype=np.float64)
_BOX_FACES = np.array([
    [0, 2, 3], [0, 3, 1], [4, 5, 7], [4, 7, 6], [0, 1, 5], [0, 5, 4],
    [2, 6, 7], [2, 7, 3], [0, 4, 6], [0, 6, 2], [1, 3, 7], [1, 7, 5],
])


def ramp_colours(speeds: ArrayLike, low: float, high: float) -> Array:
    """The ramp's sRGB colours for speeds between ``low`` and ``high``.

    Parameters
    ----------
    speeds : array_like, shape (N,)
        Scene units per second.
    low, high : float
        The speeds at the ramp's ends; with ``high == low`` (a constant speed) every
        speed gets the ramp's middle colour.

    Returns
    -------
    ndarray, shape (N, 3)
        sRGB colours in [0, 1]; speeds outside the range get the end colours.
    """
    v = np.asarray(speeds, dtype=np.float64)
    t = np.full(v.shape, 0.5) if high <= low else np.clip((v - low) / (high - low), 0.0, 1.0)
    return np.stack([np.interp(t, RAMP_POSITIONS, RAMP_COLOURS[:, c]) for c in range(3)], axis=-1)


def srgb_to_linear(colours: ArrayLike) -> Array:
    """sRGB components in [0, 1] to linear ones (Blender's colour attributes are linear)."""
    c = np.asarray(colours, dtype=np.float64)
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def frame_speeds(positions: ArrayLike, fps: float) -> Array:
    """The speed from each frame to the next, the last frame taking the one before it.

    Parameters
    ----------
    positions : array_like, shape (F, 3)
        Positions at consecutive frames, scene units.
    fps : float
        Frames per second.

    Returns
    -------
    ndarray, shape (F,)
        Scene units per second: the straight distance to the next frame's position over
        a frame's time (0 for a single frame).
    """
    p = points(positions, "positions", error=InvalidParameterError)
    if len(p) < 2:
        return np.zeros(len(p))
    between = np.linalg.norm(np.diff(p, axis=0), axis=1) * fps
    return np.append(between, between[-1])


@dataclasses.dataclass(frozen=True)
class MotionPicture:
    """The triangles of Show Motion and what each vertex stands for.

    Attributes
    ----------
    vertices : ndarray, shape (V, 3)
        World-space positions, scene units.
    triangles : ndarray of int, shape (T, 3)
        Vertex indices, counter-clockwise seen from outside.
    colours : ndarray, shape (V, 3)
        sRGB colours in [0, 1].
    speeds : ndarray, shape (V,)
        The speed a vertex's colour stands for (frame markers and the legend), scene
        units per second; NaN for axis markers and lines of view.
    parts : ndarray of int8, shape (V,)
        :data:`FRAME_MARKER`, :data:`AXIS_MARKER`, :data:`VIEW_LINE` or :data:`LEGEND`.
    frames : ndarray, shape (V,)
        The frame a vertex shows (NaN for the legend).
    low, high : float
        The slowest and fastest speeds: the legend's ends.
    size : float
        Radius of a frame marker, scene units (the axes are five times as long).
    legend_start, legend_end : ndarray, shape (3,)
        The ends of the legend's bar (slow, fast), for its labels.
    """

    vertices: Array
    triangles: NDArray[np.int64]
    colours: Array
    speeds: Array
    parts: NDArray[np.int8]
    frames: Array
    low: float
    high: float
    size: float
    legend_start: Array
    legend_end: Array

    def with_label(self, vertices: ArrayLike, triangles: ArrayLike, colour: ArrayLike = (0.9, 0.9, 0.9)) -> MotionPicture:
        """The picture with a label's triangles added as part of the legend.

        Parameters
        ----------
        vertices : array_like, shape (n, 3)
            World-space positions of the label's vertices.
        triangles : array_like of int, shape (m, 3)
            Indices into ``vertices``.
        colour : array_like, shape (3,)
            sRGB colour of the label.
        """
        v = points(vertices, "vertices", error=InvalidParameterError)
        t = np.asarray(triangles, dtype=np.int64).reshape(-1, 3)
        if t.size and (t.min() < 0 or t.max() >= len(v)):
            raise InvalidParameterError("`triangles` must index `vertices`.", "triangles")
        n = len(v)
        return dataclasses.replace(
            self,
            vertices=np.concatenate([self.vertices, v]),
            triangles=np.concatenate([self.triangles, t + len(self.vertices)]),
            colours=np.concatenate([self.colours, np.tile(np.asarray(colour, dtype=np.float64), (n, 1))]),
            speeds=np.concatenate([self.speeds, np.full(n, np.nan)]),
            parts=np.concatenate([self.parts, np.full(n, LEGEND, dtype=np.int8)]),
            frames=np.concatenate([self.frames, np.full(n, np.nan)]),
        )

    @property
    def label_size(self) -> float:
        """The height of the legend's text, scene units."""
        return 0.15 * float(np.linalg.norm(self.legend_end - self.legend_start))


@dataclasses.dataclass
class _Pieces:
    """Geometry gathered piece by piece, joined once at the end."""

    vertices: list[Array] = dataclasses.field(default_factory=list)
    triangles: list[NDArray[np.int64]] = dataclasses.field(default_factory=list)
    colours: list[Array] = dataclasses.field(default_factory=list)
    speeds: list[Array] = dataclasses.field(default_factory=list)
    parts: list[NDArray[np.int8]] = dataclasses.field(default_factory=list)
    frames: list[Array] = dataclasses.field(default_factory=list)
    count: int = 0

    def add(self, vertices: Array, faces: NDArray[np.int64], colours: Array, speeds: Array, part: int,
            frames: Array) -> None:
        """Add ``k`` copies of one shape: vertices (k, n, 3), faces (m, 3) of one copy,
        colours (k, 3), speeds and frames (k,)."""
        k, n = vertices.shape[:2]
        if k == 0:
            return
        self.vertices.append(vertices.reshape(-1, 3))
        self.triangles.append((faces[None, :, :] + (self.count + n * np.arange(k))[:, None, None]).reshape(-1, 3))
        self.colours.append(np.repeat(colours, n, axis=0))
        self.speeds.append(np.repeat(speeds, n))
        self.parts.append(np.full(k * n, part, dtype=np.int8))
        self.frames.append(np.repeat(frames, n))
        self.count += k * n


def _bars(starts: Array, ends: Array, width: float) -> Array:
    """Triangular prisms from ``starts`` to ``ends`` (k, 3): vertices (k, 6, 3)."""
    axis = ends - starts
    length = np.linalg.norm(axis, axis=1, keepdims=True)
    forward = np.divide(axis, length, out=np.zeros_like(axis), where=length > 0)
    # Any unit vector at right angles to each bar, then a second.
    helper = np.where(np.abs(forward[:, 2:3]) < 0.9, [[0.0, 0.0, 1.0]], [[1.0, 0.0, 0.0]])
    side = np.cross(forward, helper)
    side /= np.linalg.norm(side, axis=1, keepdims=True)
    other = np.cross(forward, side)
    angles = np.radians([90.0, 210.0, 330.0])
    ring = width * (np.cos(angles)[None, :, None] * side[:, None, :] + np.sin(angles)[None, :, None] * other[:, None, :])
    return np.concatenate([starts[:, None, :] + ring, ends[:, None, :] + ring], axis=1)


def motion_picture(
    positions: ArrayLike,
    rotations: ArrayLike,
    speeds: ArrayLike,
    frames: ArrayLike,
    *,
    every: int = 10,
    targets: ArrayLike | None = None,
    size: float | None = None,
) -> MotionPicture:
    """Show Motion's triangles for a motion sampled at F frames.

    Parameters
    ----------
    positions : array_like, shape (F, 3)
        World-space positions at the frames, scene units.
    rotations : array_like, shape (F, 3, 3)
        World-space rotations (columns: the local X, Y, Z axes).
    speeds : array_like, shape (F,)
        The speed at each frame, scene units per second (:func:`frame_speeds`).
    frames : array_like, shape (F,)
        Frame numbers.
    every : int
        An axis marker (and line of view) on the first frame and every ``every`` frames after.
    targets : array_like, shape (F, 3), optional
        A camera's centre of interest at each frame.
    size : float, optional
        Radius of the frame markers, scene units (default: 0.4 % of the largest side of
        the box round the positions and targets).

    Returns
    -------
    MotionPicture

    Raises
    ------
    InvalidParameterError
        Arrays of the wrong shape or not finite, ``every`` below 1, ``size`` not positive.
    """
    p = points(positions, "positions", minimum=1, error=InvalidParameterError)
    count = len(p)
    r = real_array(rotations, "rotations", (count, 3, 3), f"({count}, 3, 3)")
    v = real_array(speeds, "speeds", (count,), f"({count},)")
    f = real_array(frames, "frames", (count,), f"({count},)")
    every = whole_number(every, "every", 1)
    t = None if targets is None else real_array(targets, "targets", (count, 3), f"({count}, 3)")
    if np.any(v < 0):
        raise InvalidParameterError("`speeds` must be speeds (>= 0).", "speeds")
    seen = p if t is None else np.concatenate([p, t])
    lower, upper = seen.min(axis=0), seen.max(axis=0)
    extent = float(np.max(upper - lower))
    if extent <= 0:
        extent = 1.0  # an object that stays put: a picture of unit size
    if size is None:
        size = 0.004 * extent
    elif not np.isfinite(size) or size <= 0:
        raise InvalidParameterError(f"`size` must be a positive length, got {size!r}.", "size")
    low, high = float(v.min()), float(v.max())
    pieces = _Pieces()
    pieces.add(p[:, None, :] + size * _OCTAHEDRON[None], _OCTAHEDRON_FACES, ramp_colours(v, low, high), v,
               FRAME_MARKER, f)
    marked = np.arange(0, count, every)
    nan = np.full(len(marked), np.nan)
    for axis in range(3):
        tips = p[marked] + 5 * size * r[marked, :, axis]
        pieces.add(_bars(p[marked], tips, 0.25 * size), _PRISM_FACES, np.tile(AXIS_COLOURS[axis], (len(marked), 1)),
                   nan, AXIS_MARKER, f[marked])
    if t is not None:
        apart = np.linalg.norm(t[marked] - p[marked], axis=1) > 1e-9 * extent
        lines = marked[apart]
        pieces.add(_bars(p[lines], t[lines], 0.12 * size), _PRISM_FACES, np.tile(VIEW_COLOUR, (len(lines), 1)),
                   np.full(len(lines), np.nan), VIEW_LINE, f[lines])
    start, end = _legend(pieces, lower, upper, extent, size, low, high)
    return MotionPicture(
        vertices=np.concatenate(pieces.vertices),
        triangles=np.concatenate(pieces.triangles),
        colours=np.concatenate(pieces.colours),
        speeds=np.concatenate(pieces.speeds),
        parts=np.concatenate(pieces.parts),
        frames=np.concatenate(pieces.frames),
        low=low,
        high=high,
        size=float(size),
        legend_start=start,
        legend_end=end,
    )


def _legend(pieces: _Pieces, lower: Array, upper: Array, extent: float, size: float, low: float,
            high: float) -> tuple[Array, Array]:
    """The colour bar, flat below the picture's box (seen from above and from the front)."""
    length = 0.4 * extent
    start = np.array([lower[0], lower[1] - 0.1 * extent, lower[2]])
    cell = length / LEGEND_CELLS
    steps = (np.arange(LEGEND_CELLS) + 0.5) / LEGEND_CELLS
    cell_speeds = low + steps * (high - low)
    corners = start + _BOX * np.array([cell, 4 * size, size])
    boxes = corners[None] + (cell * np.arange(LEGEND_CELLS))[:, None, None] * np.array([1.0, 0.0, 0.0])
    pieces.add(boxes, _BOX_FACES, ramp_colours(cell_speeds, low, high), cell_speeds, LEGEND,
               np.full(LEGEND_CELLS, np.nan))
    return start, start + np.array([length, 0.0, 0.0])
