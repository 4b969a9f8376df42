"""The user interface: panels, operators, menus, timing pictures."""

from . import (
    adopt,
    avoid,
    keys,
    operators,
    orientation,
    panels,
    path_tools,
    presets,
    smoothing,
    surface,
    timing,
)

#: Every class the user interface registers, in registration order (menus and
#: operators before the panels that draw them).
CLASSES = (
    presets.CLASSES + operators.CLASSES + adopt.CLASSES + path_tools.CLASSES + smoothing.CLASSES + timing.CLASSES
    + orientation.CLASSES + panels.CLASSES + surface.CLASSES + avoid.CLASSES + keys.CLASSES
)

#: The entries Pathglide adds to Blender's menus: (menu class name, draw function).
MENUS = (("TOPBAR_MT_file_import", smoothing.draw_import_menu), ("GRAPH_MT_key", keys.draw_key_menu))
