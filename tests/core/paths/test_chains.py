"""Mesh edge chains walked in order; branches and separate parts are named by vertex."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from pathglide.core.errors import PathError
from pathglide.core.paths.chains import walk_chain


@given(st.integers(2, 60), st.integers(0, 2**31), st.booleans())
def test_shuffled_chains_and_loops_are_walked_in_order(n, seed, loop):
    rng = np.random.default_rng(seed)
    order = rng.permutation(n)  # the true chain visits the vertices in this order
    edges = np.stack([order[:-1], order[1:]], axis=1)
    if loop and n >= 3:
        edges = np.vstack([edges, [order[-1], order[0]]])
    edges = edges[rng.permutation(len(edges))]
    edges = np.where(rng.random((len(edges), 1)) < 0.5, edges, edges[:, ::-1])  # random edge directions
    walked, closed = walk_chain(n, edges)
    assert closed == (loop and n >= 3)
    assert sorted(walked.tolist()) == list(range(n))
    pos = np.empty(n, int)
    pos[order] = np.arange(n)
    steps = np.abs(np.diff(pos[walked]))
    assert set(steps.tolist()) <= ({1, n - 1} if closed else {1})


def test_start_and_default_direction():
    edges = [(0, 1), (1, 2), (2, 3)]
    assert walk_chain(4, edges)[0].tolist() == [0, 1, 2, 3]
    assert walk_chain(4, edges, start=3)[0].tolist() == [3, 2, 1, 0]
    loop = edges + [(3, 0)]
    assert walk_chain(4, loop)[0].tolist() == [0, 1, 2, 3]
    assert walk_chain(4, loop, start=2)[0].tolist() == [2, 1, 0, 3]
    assert walk_chain(4, edges + edges)[0].tolist() == [0, 1, 2, 3]  # repeated edges count once


@pytest.mark.parametrize(
    "n, edges, start, match",
    [
        (0, [], None, "no vertices"),
        (3, [], None, "3 vertices but no edges"),
        (4, [(0, 1), (1, 2), (1, 3)], None, "Vertex 1 has 3 edges: the mesh branches there"),
        (4, [(0, 1), (2, 3)], None, "Vertex 2 is not connected to vertex 0"),
        (3, [(0, 1)], None, "Vertex 2 has no edges"),
        (3, [(0, 1), (1, 2)], 1, "Vertex 1 is not an end of the chain; start at vertex 0 or 2"),
        (3, [(0, 1), (1, 2)], 7, "start vertex 7 does not exist"),
    ],
)
def test_errors_name_the_vertex(n, edges, start, match):
    with pytest.raises(PathError, match=match):
        walk_chain(n, edges, start)
