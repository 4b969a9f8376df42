"""The bake: the one function that writes keys, its records, and smoothing."""

from .records import clear_bake
from .resolve import BakeError, BakeRequest, find_object, resolve_objects
from .service import bake

__all__ = ["BakeError", "BakeRequest", "bake", "clear_bake", "find_object", "resolve_objects"]
