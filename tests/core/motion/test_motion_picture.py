"""Show Motion's picture (core.motion.picture): colours, geometry and what each vertex stands for.

References are independent of the module: the viridis stops as matplotlib publishes
them (hex), the sRGB transfer function's published values, and the geometry read
back from the triangles themselves (centroids, normals, lengths).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from pathglide.core.errors import InvalidParameterError
from pathglide.core.motion.picture import (
    AXIS_MARKER,
    FRAME_MARKER,
    LEGEND,
    LEGEND_CELLS,
    VIEW_LINE,
    frame_speeds,
    motion_picture,
    ramp_colours,
    srgb_to_linear,
)

VIRIDIS = ["#440154", "#3b528b", "#21918c", "#5ec962", "#fde725"]  # matplotlib's viridis at 0, ¼, ½, ¾, 1


def hex_rgb(text: str) -> np.ndarray:
    return np.array([int(text[i:i + 2], 16) for i in (1, 3, 5)]) / 255.0


def picture_of(count: int = 30, every: int = 10, targets: bool = False, seed: int = 0):
    rng = np.random.default_rng(seed)
    positions = np.cumsum(rng.normal(size=(count, 3)), axis=0)
    rotations = Rotation.random(count, random_state=seed).as_matrix()
    speeds = rng.uniform(0.5, 4.0, count)
    frames = np.arange(1.0, count + 1)
    aim = positions + rng.normal(size=(count, 3)) * 5 if targets else None
    return positions, rotations, speeds, frames, aim, motion_picture(
        positions, rotations, speeds, frames, every=every, targets=aim)


def test_the_ramp_passes_through_viridis_and_gets_lighter():
    stops = ramp_colours([0.0, 2.5, 5.0, 7.5, 10.0], 0.0, 10.0)
    np.testing.assert_allclose(stops, [hex_rgb(h) for h in VIRIDIS], atol=1e-12)
    # Slow to fast reads in grey too: the luminance (Rec. 709 weights) rises all the way.
    luminance = ramp_colours(np.linspace(0, 1, 200), 0.0, 1.0) @ [0.2126, 0.7152, 0.0722]
    assert np.all(np.diff(luminance) > 0)


def test_the_ramp_clips_outside_its_range_and_gives_a_constant_speed_the_middle():
    np.testing.assert_allclose(ramp_colours([-5.0, 50.0], 0.0, 10.0), [hex_rgb(VIRIDIS[0]), hex_rgb(VIRIDIS[-1])])
    np.testing.assert_allclose(ramp_colours([3.0, 3.0], 3.0, 3.0), [hex_rgb(VIRIDIS[2])] * 2)


def test_srgb_to_linear_matches_the_published_transfer_function():
    # IEC 61966-2-1: 0.5 -> 0.2140, the linear toe below 0.04045, 1 -> 1.
    np.testing.assert_allclose(srgb_to_linear([0.0, 0.04, 0.5, 1.0]), [0.0, 0.04 / 12.92, 0.21404114, 1.0], rtol=1e-7)


@given(st.lists(st.tuples(st.floats(-100, 100), st.floats(-100, 100), st.floats(-100, 100)), min_size=1,
                max_size=50), st.floats(1, 120))
def test_frame_speeds_travel_the_polyline_through_the_frames(steps, fps):
    positions = np.cumsum([(0.0, 0.0, 0.0), *steps], axis=0)
    speeds = frame_speeds(positions, fps)
    assert speeds.shape == (len(positions),)
    polyline = sum(math.dist(a, b) for a, b in zip(positions[:-1], positions[1:]))
    assert math.isclose(speeds[:-1].sum() / fps, polyline, rel_tol=1e-9, abs_tol=1e-9)
    assert speeds[-1] == speeds[-2]


def test_a_single_frame_has_no_speed():
    np.testing.assert_array_equal(frame_speeds([[3.0, 1.0, 2.0]], 24.0), [0.0])


def test_a_label_joins_the_legend_with_no_speed_or_frame():
    *_, pic = picture_of()
    labelled = pic.with_label([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]], colour=(1, 1, 1))
    assert len(labelled.vertices) == len(pic.vertices) + 3
    np.testing.assert_array_equal(labelled.triangles[-1], [len(pic.vertices) + k for k in range(3)])
    assert (labelled.parts[-3:] == LEGEND).all() and np.isnan(labelled.speeds[-3:]).all()
    assert np.isnan(labelled.frames[-3:]).all() and (labelled.colours[-3:] == 1).all()
    with pytest.raises(InvalidParameterError, match="`triangles`"):
        pic.with_label([[0, 0, 0]], [[0, 1, 2]])


def test_a_marker_sits_on_every_frame_coloured_by_its_speed():
    positions, _, speeds, frames, _, pic = picture_of()
    markers = pic.parts == FRAME_MARKER
    assert markers.sum() == 6 * len(frames)
    centres = pic.vertices[markers].reshape(-1, 6, 3).mean(axis=1)
    np.testing.assert_allclose(centres, positions, atol=1e-12)
    np.testing.assert_array_equal(pic.frames[markers].reshape(-1, 6)[:, 0], frames)
    np.testing.assert_array_equal(pic.speeds[markers].reshape(-1, 6)[:, 0], speeds)
    # Colour against the published stops, interpolated here by hand.
    t = (speeds - speeds.min()) / (speeds.max() - speeds.min())
    stops = np.array([hex_rgb(h) for h in VIRIDIS])
    expected = np.array([[np.interp(x, [0, 0.25, 0.5, 0.75, 1], stops[:, c]) for c in range(3)] for x in t])
    np.testing.assert_allclose(pic.colours[markers].reshape(-1, 6, 3)[:, 0], expected, atol=1e-12)
    assert (pic.low, pic.high) == (speeds.min(), speeds.max())


def test_axes_every_n_frames_point_along_the_rotation_columns():
    positions, rotations, _, frames, _, pic = picture_of(count=31, every=10)
    axes = pic.parts == AXIS_MARKER
    marked = np.arange(0, 31, 10)
    assert axes.sum() == len(marked) * 3 * 6
    bars = pic.vertices[axes].reshape(3, len(marked), 6, 3)  # axis, marker, prism vertex
    for axis in range(3):
        base, tip = bars[axis, :, :3].mean(axis=1), bars[axis, :, 3:].mean(axis=1)
        np.testing.assert_allclose(base, positions[marked], atol=1e-12)
        direction = (tip - base) / np.linalg.norm(tip - base, axis=1, keepdims=True)
        np.testing.assert_allclose(direction, rotations[marked, :, axis], atol=1e-12)
        np.testing.assert_allclose(np.linalg.norm(tip - base, axis=1), 5 * pic.size)
    assert np.isnan(pic.speeds[axes]).all()
    red, green, blue = (pic.colours[axes].reshape(3, -1, 3)[k, 0] for k in range(3))
    assert red.argmax() == 0 and green.argmax() == 1 and blue.argmax() == 2


def test_a_camera_gets_a_line_to_its_centre_of_interest_on_the_marked_frames():
    positions, _, _, _, aim, pic = picture_of(count=25, every=6, targets=True)
    lines = pic.vertices[pic.parts == VIEW_LINE].reshape(-1, 6, 3)
    marked = np.arange(0, 25, 6)
    assert len(lines) == len(marked)
    np.testing.assert_allclose(lines[:, :3].mean(axis=1), positions[marked], atol=1e-12)
    np.testing.assert_allclose(lines[:, 3:].mean(axis=1), aim[marked], atol=1e-12)
    # Without targets there are none.
    assert not (picture_of()[-1].parts == VIEW_LINE).any()


def test_the_legend_runs_from_the_slowest_colour_to_the_fastest():
    *_, pic = picture_of()
    legend = pic.parts == LEGEND
    assert legend.sum() == 8 * LEGEND_CELLS
    cells = pic.vertices[legend].reshape(LEGEND_CELLS, 8, 3).mean(axis=1)
    order = np.argsort(cells[:, 0])
    cell_speeds = pic.speeds[legend].reshape(LEGEND_CELLS, 8)[:, 0][order]
    assert np.all(np.diff(cell_speeds) > 0)
    assert pic.low < cell_speeds[0] < cell_speeds[-1] < pic.high
    np.testing.assert_allclose(pic.legend_end - pic.legend_start, [np.ptp(cells[:, 0]) * LEGEND_CELLS / (LEGEND_CELLS - 1), 0, 0])


@settings(max_examples=40, deadline=None)
@given(st.integers(1, 40), st.integers(1, 12), st.booleans(), st.integers(0, 10_000))
def test_every_triangle_faces_out_of_its_shape_and_indexes_a_vertex(count, every, targets, seed):
    *_, pic = picture_of(count, every, targets, seed)
    assert pic.triangles.min() >= 0 and pic.triangles.max() < len(pic.vertices)
    assert len(pic.vertices) == len(pic.colours) == len(pic.speeds) == len(pic.parts) == len(pic.frames)
    a, b, c = (pic.vertices[pic.triangles[:, k]] for k in range(3))
    normals = np.cross(b - a, c - a)
    assert (np.linalg.norm(normals, axis=1) > 0).all()
    # Each shape's vertices are consecutive: its centre is the mean of the vertices of
    # the run of its part and frame it belongs to; faces point away from it.
    sizes = {FRAME_MARKER: 6, AXIS_MARKER: 6, VIEW_LINE: 6, LEGEND: 8}
    shape = np.empty(len(pic.vertices), dtype=int)
    start, k = 0, 0
    while start < len(pic.vertices):
        n = sizes[int(pic.parts[start])]
        shape[start:start + n] = k
        start, k = start + n, k + 1
    centres = np.array([pic.vertices[shape == i].mean(axis=0) for i in range(k)])
    outward = np.einsum("ij,ij->i", normals, (a + b + c) / 3 - centres[shape[pic.triangles[:, 0]]])
    assert (outward > 0).all()


def test_an_object_that_stays_put_still_gets_a_picture():
    pic = motion_picture(np.zeros((5, 3)), np.tile(np.eye(3), (5, 1, 1)), np.zeros(5), np.arange(5.0))
    assert pic.size > 0 and pic.low == pic.high == 0.0


@pytest.mark.parametrize(("change", "parameter"), [
    ({"positions": np.full((3, 3), np.nan)}, "positions"),
    ({"rotations": np.zeros((2, 3, 3))}, "rotations"),
    ({"speeds": [1.0, -1.0, 2.0]}, "speeds"),
    ({"frames": [1.0, 2.0]}, "frames"),
    ({"every": 0}, "every"),
    ({"targets": np.zeros((3, 2))}, "targets"),
    ({"size": 0.0}, "size"),
])
def test_bad_input_is_refused_by_name(change, parameter):
    arguments = {"positions": np.zeros((3, 3)), "rotations": np.tile(np.eye(3), (3, 1, 1)), "speeds": [1.0, 2.0, 3.0],
                 "frames": [1.0, 2.0, 3.0], **change}
    with pytest.raises(InvalidParameterError) as caught:
        motion_picture(**arguments)
    assert caught.value.parameter == parameter and f"`{parameter}`" in str(caught.value)
