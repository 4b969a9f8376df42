"""Walking a mesh's edges as one chain of vertices (an edge loop, a GPS track).

Pure graph code on arrays: the Blender layer passes the vertex count and the edge
list, and gets back the vertices in path order, or an error that names a vertex.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import real_array, whole_number
from ..errors import InvalidParameterError, PathError


def walk_chain(n_vertices: int, edges: ArrayLike, start: int | None = None) -> tuple[NDArray[np.intp], bool]:
    """Order the vertices of a mesh whose edges form one chain or one loop.

    Parameters
    ----------
    n_vertices : int
        At least 0.
    edges : array_like of int, shape (E, 2)
        Vertex index pairs, each in ``0 .. n_vertices - 1`` (a flat array of
        ``2 E`` indices is read as pairs); repeated edges count once.
    start : int, optional
        Vertex to start from: an end of an open chain, any vertex of a loop.  By
        default the end with the lower index, or vertex 0 of a loop.

    Returns
    -------
    order : ndarray of int, shape (n,)
        Vertex indices along the chain.
    closed : bool
        True for a loop (the path closes from the last vertex back to the first).

    Raises
    ------
    PathError
        An empty mesh, no edges, a vertex with three or more edges (a branch), more
        than one connected part, or a start that is not an end; the message names the
        vertex.
    InvalidParameterError
        ``n_vertices`` not a whole number >= 0, ``edges`` not pairs of vertex indices
        in range, ``start`` not a whole number.
    """
    n = whole_number(n_vertices, "n_vertices", 0)
    if n == 0:
        raise PathError("The mesh has no vertices.", "path")
    e = _edges(edges, n)
    e = e[e[:, 0] != e[:, 1]]
    if len(e) == 0:
        raise PathError(f"The mesh has {n} vertices but no edges, so they do not form a chain.", "path")
    e = np.unique(np.sort(e, axis=1), axis=0)
    degree = np.bincount(e.ravel(), minlength=n)
    branch = np.flatnonzero(degree > 2)
    if branch.size:
        v = int(branch[0])
        raise PathError(f"Vertex {v} has {int(degree[v])} edges: the mesh branches there; a path needs one chain.", "path")
    # Adjacency of a graph of degree <= 2: two neighbour slots per vertex.
    nb = np.full((n, 2), -1, dtype=np.intp)
    fill = np.zeros(n, dtype=np.intp)
    for a, b in e:
        nb[a, fill[a]] = b
        fill[a] += 1
        nb[b, fill[b]] = a
        fill[b] += 1
    ends = np.flatnonzero(degree == 1)
    closed = ends.size == 0
    if start is None:
        first = int(ends.min()) if not closed else int(np.flatnonzero(degree == 2).min())
    else:
        first = whole_number(start, "start", -(2**62))
        if not 0 <= first < n:
            raise PathError(f"The start vertex {first} does not exist (the mesh has {n} vertices; `start`).", "start")
        if not closed and degree[first] != 1:
            raise PathError(
                f"Vertex {first} is not an end of the chain; start at vertex {int(ends[0])} or {int(ends[1])} (`start`).",
                "start",
            )
        if degree[first] == 0:
            raise PathError(f"Vertex {first} has no edges (`start`).", "start")
    order = [first]
    seen = np.zeros(n, dtype=bool)
    seen[first] = True
    # From a loop's start, go towards the neighbour with the lower index.
    prev, cur = -1, first
    if closed:
        nxt = int(nb[first].min())
    else:
        nxt = int(nb[first, 0])
    while nxt != -1 and not seen[nxt]:
        order.append(nxt)
        seen[nxt] = True
        prev, cur = cur, nxt
        a, b = nb[cur]
        nxt = int(b if a == prev else a)
    unreached = np.flatnonzero(~seen)
    if unreached.size:
        v = int(unreached[0])
        what = "has no edges" if degree[v] == 0 else f"is not connected to vertex {first}"
        raise PathError(f"Vertex {v} {what}: the mesh has more than one part; a path needs one chain.", "path")
    return np.array(order, dtype=np.intp), bool(closed)


def _edges(edges: ArrayLike, n: int) -> NDArray[np.intp]:
    """Edge index pairs, shape (E, 2): whole numbers in ``0 .. n - 1``."""
    e = real_array(edges, "edges")
    if e.ndim == 1 and e.size % 2 == 0:
        e = e.reshape(-1, 2)
    if e.ndim != 2 or e.shape[1] != 2:
        raise InvalidParameterError(f"`edges` must be vertex index pairs, shape (E, 2), got {e.shape}.", "edges")
    bad = (e < 0) | (e > n - 1) | (e != np.floor(e))
    if bad.any():
        i = int(np.flatnonzero(bad.any(axis=1))[0])
        raise InvalidParameterError(
            f"`edges` must be vertex indices from 0 to {n - 1}; edge {i} is {e[i].tolist()}.", "edges"
        )
    return e.astype(np.intp)
