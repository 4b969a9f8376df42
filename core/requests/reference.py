"""The reference page of every option (``docs/options.md``), made from the schema.

``make docs`` writes it; a test checks that the committed page is what the schema
says, so the page cannot fall behind an option.
"""

from __future__ import annotations

from .avoid import AVOID_OPTIONS
from .interpolate import INTERPOLATE_OPTIONS
from .options import OPTIONS
from .schema import SECTIONS, Schema
from .smooth import SMOOTH_OPTIONS
from .surface_path import SURFACE_PATH_OPTIONS

_INTRO = """# Options

Every option of a bake, of smoothing, of a path on a surface and of key interpolation, as each front end spells it: the Python
keyword and the TOML key of shot files and presets (the same name), the command-line
flag, and the panel's control.  Text values (`sine-cruise:k1=0.2`) are read where text
arrives; Python also takes the typed values (`Orientation("rmf", bank=1)`).  Rows can be
given inline or as a CSV file (relative to the shot file in TOML).

This page is made from the option schema (`core/requests/options.py`,
`core/requests/smooth.py`, `core/requests/surface_path.py`, `core/requests/avoid.py`, `core/requests/interpolate.py`) by `make docs`; do not edit it by hand.
"""


def _cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def _table(schema: Schema, title: str) -> list[str]:
    lines = [f"## {title}"]
    section = None
    for opt in schema:
        if opt.section != section:
            section = opt.section
            lines += ["", f"### {SECTIONS[section]}", "",
                      "| option | flag | panel | type | default | what it does |", "|---|---|---|---|---|---|"]
        default = schema.defaults[opt.name]
        data = None if default is None else opt.value.to_data(default)
        shown = "" if data is None else f"`{str(data).lower() if isinstance(data, bool) else data}`"
        flag = f"`{opt.cli_flag}`" if opt.cli_flag else "–"
        panel = (f"{opt.place} › {opt.title}" if opt.place else opt.title) if opt.panel else "–"
        unit = f" ({opt.unit})" if opt.unit else ""
        lines.append(
            f"| `{opt.name}` | {flag} | {panel} | {_cell(opt.value.python)} | {shown} | {_cell(opt.help)}{unit} |"
        )
    return lines + [""]


def reference() -> str:
    """The Markdown of ``docs/options.md``."""
    lines = [_INTRO]
    lines += _table(OPTIONS, "Bake (`pathglide bake`, `pathglide.bake`, `[[bake]]` tables, the panel)")
    lines += _table(SMOOTH_OPTIONS, "Smoothing (`pathglide smooth`, `pathglide.smooth`)")
    lines += _table(SURFACE_PATH_OPTIONS, "Paths on surfaces (`pathglide surface-path`, `pathglide.surface_path`, the panel's Path on Surface)")
    lines += _table(AVOID_OPTIONS, "Routes around obstacles (`pathglide avoid`, `pathglide.avoid`, the panel's Avoid Obstacles)")
    lines += _table(INTERPOLATE_OPTIONS, "Key interpolation (`pathglide interpolate`, `pathglide.interpolate_keys`)")
    return "\n".join(lines).rstrip("\n") + "\n"
