"""``python -m pathglide.addon.cli``: the command line in a Python with the ``bpy`` wheel
(how ``pathglide batch`` starts a process per shot)."""

from . import console_main

console_main()
