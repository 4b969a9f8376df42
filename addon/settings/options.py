"""The panel's settings as bake options, and back.

This module is the one place where ``object.pathglide`` (:mod:`.properties`) is
converted to :class:`~...core.requests.options.BakeOptions` (for a bake from the
panel) and from them (so the panel shows what the command line or a script baked).
"""

from __future__ import annotations

import dataclasses
import json
import os
from collections.abc import Mapping
from typing import Any

import bpy
import numpy as np

from ...core.errors import InvalidParameterError
from ...core.orientation import Orientation
from ...core.paths.families import FAMILIES, Family
from ...core.requests.options import OPTIONS, BakeOptions, check_partial
from ...core.requests.timing_presets import TIMING_PRESET_KEYS
from ...core.timing import TIMINGS, KeyedTiming, SineEase, VelocitySketch
from .orientation import apply_orientation, apply_orientation_spec, orientation_values, preset_orientation
from .properties import (
    FROM_IDENT,
    TO_IDENT,
    PATHGLIDE_PG_settings,
    generated_values,
    set_generated_values,
    settings_of,
)


def _float32(value: float) -> float:
    """A panel float as the number it means: Blender stores float32, whose seven
    significant digits say all it holds (0.3 is kept as 0.3, not 0.30000001)."""
    return float(f"{value:.7g}")


#: Track files read (at most 8): (path, mtime_ns, size) and its rows (tuples: shared safely).
_TRACK_READ: dict[str, tuple[tuple[int, int], Any]] = {}


def read_track(path: str) -> Any:
    """The rows of a track file (GPX or CSV) to fit, read again only when the file changed.

    A file is known by its modification time (ns) and size: a track re-recorded is fitted
    anew, and Live Preview, which asks for the options at every poll, does not parse the
    same file each time (6.8 ms for 300 points).  A file that cannot be read is read
    again each time (its error is raised each time).
    """
    try:
        stat = os.stat(path)
        stamp = (stat.st_mtime_ns, stat.st_size)
    except OSError:
        stamp = None
    known = _TRACK_READ.get(path)
    if stamp is not None and known is not None and known[0] == stamp:
        return known[1]
    rows = OPTIONS["fit_positions"].value.from_text(path, "fit_positions")
    if len(_TRACK_READ) >= 8:
        _TRACK_READ.clear()  # a few files at a time keep a poll cheap; no more is kept in memory
    if stamp is not None:
        _TRACK_READ[path] = (stamp, rows)
    return rows


def settings_to_options(settings: PATHGLIDE_PG_settings) -> BakeOptions:
    """The panel's settings as bake options (raises InvalidParameterError if invalid)."""
    path = settings.path
    generated = generated_values(settings)
    fit = None
    if path is None and settings.fit_file.strip():
        fit = read_track(bpy.path.abspath(settings.fit_file.strip()))
    return BakeOptions(
        path=path.name if path is not None else None,
        fit_positions=fit,
        spline=None if generated["join_splines"] else int(settings.spline),
        family=panel_family(settings) if path is not None and path.type == "MESH" else None,
        frames=None if settings.use_scene_range else (int(settings.frame_start), int(settings.frame_end)),
        **timing_values(settings),
        **orientation_values(settings),
        forward_axis=FROM_IDENT["axis"][settings.forward_axis],
        up_axis=FROM_IDENT["axis"][settings.up_axis],
        key_tolerance=_float32(settings.key_tolerance) if settings.use_key_tolerance else None,
        angle_tolerance=_float32(settings.angle_tolerance),
        **generated,
    )


#: The panel property of each family parameter.
_FAMILY_PROPS = {
    "parameterisation": "family_parameterisation", "tension": "family_tension", "continuity": "family_continuity",
    "bias": "family_bias", "degree": "family_degree",
}


def panel_family(settings: PATHGLIDE_PG_settings) -> Family:
    """The panel's interpolation family with the parameters it shows."""
    name = FROM_IDENT["family"][settings.family]
    params: dict[str, Any] = {}
    for parameter in FAMILIES.entry(name).parameters:
        prop = _FAMILY_PROPS.get(parameter.name)
        if prop is None:
            continue  # not in the panel (ends, knots): the family's default
        value = getattr(settings, prop)
        if parameter.name == "parameterisation":
            value = FROM_IDENT["parameterisation"][value]
        elif isinstance(value, float):
            value = _float32(value)
        params[parameter.name] = value
    return FAMILIES.build(name, **params)


def _apply_family(settings: PATHGLIDE_PG_settings, family: Family) -> None:
    ident = TO_IDENT["family"].get(family.name)
    if ident is not None:
        settings.family = ident
    for key, value in family.parameters:
        prop = _FAMILY_PROPS.get(key)
        if prop is not None:
            setattr(settings, prop, str(value).upper() if key == "parameterisation" else value)


def store_options(
    settings: PATHGLIDE_PG_settings,
    options: BakeOptions,
    path: bpy.types.Object | None,
    spline: int,
    target: bpy.types.Object | None,
) -> None:
    """Record the options of a bake on the object, so the panel shows and re-bakes them."""
    # A fit from the panel's track file stays a fit: a re-bake reads the file again
    # (the fitted curve beside it is what it made, not a path to follow).
    if path is not None and not (options.fit_positions is not None and settings.fit_file.strip()):
        settings.path = path
    settings.spline = spline
    # Replace Keys stays as the user set it: the keys in the range are Pathglide's now,
    # and a re-bake from the panel must not quietly replace keys added later.
    set_generated_values(settings, {o.name: getattr(options, o.name) for o in OPTIONS if o.generated and o.name != "replace"})
    if options.family is not None:
        _apply_family(settings, options.family)
    if options.frames is not None:
        settings.use_scene_range = False
        settings.frame_start, settings.frame_end = options.frames
    else:
        settings.use_scene_range = True
    apply_timing_values(settings, {
        "timing": options.timing, "timing_keys": options.timing_keys, "velocity_keys": options.velocity_keys,
    })
    apply_orientation(settings, options, target)
    settings.forward_axis = TO_IDENT["axis"][options.forward_axis]
    settings.up_axis = TO_IDENT["axis"][options.up_axis]
    settings.use_key_tolerance = options.key_tolerance is not None
    settings.angle_tolerance = options.angle_tolerance
    if options.key_tolerance is not None:
        settings.key_tolerance = options.key_tolerance


def show_options(obj: bpy.types.Object, options: BakeOptions) -> None:
    """Show bake options in an object's panel (a segment's, to change and bake it again).

    Objects the options name that are not in the file any more are left as the panel has them.
    """
    def found(name: object) -> bpy.types.Object | None:
        return bpy.data.objects.get(name) if isinstance(name, str) else None

    store_options(settings_of(obj), options, found(options.path), options.spline or 0, found(options.look_at))


def preset_values_to_settings(settings: PATHGLIDE_PG_settings, values: Mapping[str, object], where: str = "preset") -> None:
    """Apply a preset's values (as its file holds them) to the panel settings.

    Raises
    ------
    SpecError
        A value the preset states badly (checked before anything changes).
    """
    typed = check_partial(values, where)
    if any(k in typed for k in TIMING_PRESET_KEYS):
        apply_timing_values(settings, typed)
    if "orientation" in typed or "roll_keys" in typed:
        orientation = typed.get("orientation") or Orientation()
        rows = typed.get("roll_keys")
        apply_orientation_spec(settings, dataclasses.replace(orientation, roll_keys=rows) if rows else orientation)
        settings.roll_keys_json = json.dumps([list(r) for r in rows]) if rows else ""
    for key in ("forward_axis", "up_axis"):
        if key in typed:
            setattr(settings, key, TO_IDENT["axis"][typed[key]])
    set_generated_values(settings, {k: v for k, v in typed.items() if OPTIONS[k].generated})


def settings_to_preset_values(settings: PATHGLIDE_PG_settings) -> dict[str, object]:
    """The panel settings a motion preset stores (how to move, not what or when), as TOML values."""
    values = {
        **{k: v for k, v in timing_values(settings).items() if v is not None},
        **preset_orientation(settings),
        "forward_axis": FROM_IDENT["axis"][settings.forward_axis],
        "up_axis": FROM_IDENT["axis"][settings.up_axis],
        **generated_values(settings),
    }
    motion = OPTIONS.preset_keys("motion")
    return {k: OPTIONS[k].value.to_data(v) for k, v in values.items() if k in motion}


def timing_preset_values(settings: PATHGLIDE_PG_settings) -> dict[str, object]:
    """The panel's timing as a timing preset stores it, as TOML values."""
    return {k: OPTIONS[k].value.to_data(v) for k, v in timing_values(settings).items() if v is not None}


# ---------------------------------------------------------------------------- timing
def _param_props(name: str) -> list[tuple[str, str]]:
    """(parameter, panel property) of a named timing: the property is ``timing_<parameter>``."""
    return [(p.name, f"timing_{p.name}") for p in TIMINGS.entry(name).parameters]


def timing_parameter_props(settings: PATHGLIDE_PG_settings) -> list[str]:
    """Property names of the chosen function's parameters (for the panel)."""
    return [prop for _, prop in _param_props(FROM_IDENT["timing"][settings.timing])]


#: Samples taken of a drawn timing curve (a shape-preserving cubic runs through them).
DRAWN_SAMPLES = 65


def drawn_curve_node(settings: PATHGLIDE_PG_settings) -> bpy.types.ShaderNodeFloatCurve | None:
    tree = settings.timing_curve
    if tree is None:
        return None
    return next((n for n in tree.nodes if n.bl_idname == "ShaderNodeFloatCurve"), None)


def timing_values(settings: PATHGLIDE_PG_settings) -> dict[str, Any]:
    """The panel's timing as BakeOptions fields: ``timing``, ``timing_keys``, ``velocity_keys``.

    Raises
    ------
    InvalidParameterError
        Keys that are not valid JSON rows, or a drawn curve that was never made.
    """
    source = settings.timing_source
    if source == "FUNCTION":
        name = FROM_IDENT["timing"][settings.timing]
        params = {key: _float32(getattr(settings, prop)) for key, prop in _param_props(name)}
        return {"timing": TIMINGS.build(name, **params), "timing_keys": None, "velocity_keys": None}
    if source == "KEYS":
        try:
            rows = tuple(tuple(float(x) for x in row) for row in json.loads(settings.timing_keys_json or "[]"))
        except (ValueError, TypeError):
            raise InvalidParameterError("The timing keys are not readable; import them again.", "timing_keys") from None
        if not rows:
            raise InvalidParameterError("There are no timing keys: apply a timing preset or import a CSV file.", "timing_keys")
        kind = "velocity_keys" if settings.timing_keys_kind == "VELOCITY" else "timing_keys"
        return {"timing": SineEase(), "timing_keys": None, "velocity_keys": None, kind: rows}
    node = drawn_curve_node(settings)
    mapping = node.mapping if node is not None else None  # a float curve node always has its mapping
    if mapping is None:
        raise InvalidParameterError("There is no drawn timing curve yet: press Draw Timing Curve.", "timing")
    mapping.initialize()
    curve = mapping.curves[0]
    t = np.linspace(0.0, 1.0, DRAWN_SAMPLES)
    s = [mapping.evaluate(curve, float(x)) for x in t]
    return {"timing": SineEase(), "timing_keys": tuple(zip(t.tolist(), s)), "velocity_keys": None}


def apply_timing_values(settings: PATHGLIDE_PG_settings, values: Mapping[str, Any]) -> None:
    """Set the panel's timing from typed BakeOptions fields (a preset, a finished bake)."""
    keys = values.get("timing_keys")
    velocity = values.get("velocity_keys")
    timing = values.get("timing")
    # A timing preset named as the timing (``--timing backs-up``) is keys or a sketch itself.
    if keys is None and velocity is None and isinstance(timing, (KeyedTiming, VelocitySketch)):
        keys, velocity = (timing.keys, None) if isinstance(timing, KeyedTiming) else (None, timing.keys)
    rows = velocity if velocity is not None else keys
    if rows is not None:
        settings.timing_keys_kind = "VELOCITY" if velocity is not None else "DISTANCE"
        settings.timing_keys_json = json.dumps([list(map(float, row)) for row in rows])
        settings.timing_source = "KEYS"
        return
    if timing is None or timing.name not in TO_IDENT["timing"]:
        return
    settings.timing = TO_IDENT["timing"][timing.name]
    for key, prop in _param_props(timing.name):
        setattr(settings, prop, float(getattr(timing, key)))
    settings.timing_source = "FUNCTION"
