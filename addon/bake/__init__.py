"""The bake: the one function that writes keys, its records, and smoothing."""

from ..scene.objects import find_object, resolve_objects
from .records import clear_bake
from .resolve import BakeError, BakeRequest
from .service import bake

__all__ = ["BakeError", "BakeRequest", "bake", "clear_bake", "find_object", "resolve_objects"]
