"""Blender data path strings, made in the core: escaped names and bone prefixes.

Blender quotes names inside data paths (``pose.bones["Hand.L"].location``) and
escapes a few characters in them, as ``bpy.utils.escape_identifier`` does; a name
with a quote or a backslash written unescaped names a property that does not exist.
"""

from __future__ import annotations

# What bpy.utils.escape_identifier escapes (Blender's BLI_str_escape), measured on 4.2-5.0.
_ESCAPES = {"\\": "\\\\", '"': '\\"', "\a": "\\a", "\b": "\\b", "\t": "\\t", "\n": "\\n", "\f": "\\f", "\r": "\\r"}
_TABLE = str.maketrans(_ESCAPES)


def escape_identifier(name: str) -> str:
    """``name`` escaped for use between quotes in a data path, as Blender escapes it."""
    return name.translate(_TABLE)


def bone_prefix(name: str) -> str:
    """``pose.bones["NAME"]`` for a bone called ``name`` (escaped), without the trailing dot."""
    return f'pose.bones["{escape_identifier(name)}"]'
