"""The bake: the one function that writes keys, its records, and smoothing."""

from .service import BakeError, BakeRequest, bake, clear_bake, find_object, resolve_objects

__all__ = ["BakeError", "BakeRequest", "bake", "clear_bake", "find_object", "resolve_objects"]
