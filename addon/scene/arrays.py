"""Bulk reads of Blender data into float64 numpy arrays."""

from __future__ import annotations

import bpy
import numpy as np
from numpy.typing import NDArray


def as_array(value: object) -> NDArray[np.float64]:
    """A mathutils Matrix or Vector as a float64 array.

    Blender stores single precision; on 5.0 ``np.array(matrix)`` is float32, and
    products of float32 arrays would lose the precision the core computes in.
    """
    return np.array(value, dtype=np.float64)


def point_array(collection: bpy.types.bpy_prop_collection, attr: str, width: int) -> NDArray[np.float64]:
    """``attr`` of every item of a collection in one ``foreach_get``, shape (n, width)."""
    out = np.empty(len(collection) * width, dtype=np.float64)
    collection.foreach_get(attr, out)
    return out.reshape(-1, width)
