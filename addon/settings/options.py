"""The panel's settings as bake options, and back.

This module is the one place where ``object.pathglide`` (:mod:`.properties`) is
converted to :class:`~...core.requests.options.BakeOptions` (for a bake from the
panel) and from them (so the panel shows what the command line or a script baked).
"""

from __future__ import annotations

import json

import bpy
import numpy as np

from ...core.errors import InvalidParameterError
from ...core.orientation import PLACEHOLDER_KEYS, Orientation
from ...core.paths.families import family_from_text
from ...core.registry import parse_choice
from ...core.requests.options import BakeOptions
from .orientation import (
    apply_orientation,
    apply_orientation_spec,
    orientation_text_for_preset,
    orientation_values,
)
from .properties import FROM_IDENT, TO_IDENT, PATHGLIDE_PG_settings


def settings_to_options(settings: PATHGLIDE_PG_settings) -> BakeOptions:
    """The panel's settings as bake options (raises InvalidParameterError if invalid)."""
    path = settings.path
    return BakeOptions(
        path=path.name if path is not None else None,
        spline=None if settings.join_splines else int(settings.spline),
        join_splines=bool(settings.join_splines),
        family=family_text(settings) if path is not None and path.type == "MESH" else None,
        frames=None if settings.use_scene_range else (int(settings.frame_start), int(settings.frame_end)),
        **timing_values(settings),
        **orientation_values(settings),
        forward_axis=FROM_IDENT["axis"][settings.forward_axis],
        up_axis=FROM_IDENT["axis"][settings.up_axis],
        rotation=FROM_IDENT["rotation"][settings.rotation],
        interpolation=FROM_IDENT["interpolation"][settings.interpolation],
        replace=bool(settings.replace),
    )


def family_text(settings: PATHGLIDE_PG_settings) -> str:
    """The panel's family settings as ``NAME[:key=value,...]``."""
    name = FROM_IDENT["family"][settings.family]
    params = {
        "catmull-rom": {"parameterisation": FROM_IDENT["parameterisation"][settings.family_parameterisation]},
        "natural-cubic": {"parameterisation": FROM_IDENT["parameterisation"][settings.family_parameterisation]},
        "lagrange": {"parameterisation": FROM_IDENT["parameterisation"][settings.family_parameterisation]},
        "kochanek-bartels": {
            "tension": settings.family_tension, "continuity": settings.family_continuity, "bias": settings.family_bias,
        },
        "bspline": {"degree": settings.family_degree},
    }.get(name, {})
    return name + (":" + ",".join(f"{k}={v}" for k, v in params.items()) if params else "")


def store_options(
    settings: PATHGLIDE_PG_settings,
    options: BakeOptions,
    path: bpy.types.Object | None,
    spline: int,
    target: bpy.types.Object | None,
) -> None:
    """Record the options of a bake on the object, so the panel shows and re-bakes them."""
    if path is not None:
        settings.path = path
    settings.spline = spline
    settings.join_splines = options.join_splines
    if options.family is not None:
        name, params = family_from_text(options.family)
        ident = {v: k for k, v in FROM_IDENT["family"].items()}.get(name)
        if ident is not None:
            settings.family = ident
        for key, prop in (("tension", "family_tension"), ("continuity", "family_continuity"), ("bias", "family_bias"), ("degree", "family_degree")):
            if key in params:
                setattr(settings, prop, params[key])
        if "parameterisation" in params:
            settings.family_parameterisation = str(params["parameterisation"]).upper()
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
    settings.rotation = TO_IDENT["rotation"][options.rotation]
    settings.interpolation = TO_IDENT["interpolation"][options.interpolation]


def preset_values_to_settings(settings: PATHGLIDE_PG_settings, values: dict[str, object]) -> None:
    """Apply a preset's values (core names) to the panel settings."""
    if any(k in values for k in ("timing", "timing_keys", "velocity_keys")):
        apply_timing_values(settings, values)
    if "orientation" in values or "roll_keys" in values:
        keys = values.get("roll_keys")
        rows = tuple(tuple(float(x) for x in r) for r in keys) if keys else None  # type: ignore[union-attr]
        text = str(values.get("orientation", "tangent"))
        dummy = PLACEHOLDER_KEYS if text.split(":")[0].strip() == "keys" else None
        apply_orientation_spec(settings, Orientation.from_text(text, roll_keys=rows, keys=dummy))
        settings.roll_keys_json = json.dumps([list(r) for r in rows]) if rows else ""
    if "forward_axis" in values:
        settings.forward_axis = TO_IDENT["axis"][str(values["forward_axis"]).upper()]
    if "up_axis" in values:
        settings.up_axis = TO_IDENT["axis"][str(values["up_axis"]).upper()]
    if "rotation" in values:
        settings.rotation = TO_IDENT["rotation"][str(values["rotation"])]
    if "interpolation" in values:
        settings.interpolation = TO_IDENT["interpolation"][str(values["interpolation"])]


def settings_to_preset_values(settings: PATHGLIDE_PG_settings) -> dict[str, object]:
    """The panel settings a preset stores (how to move, not what or when)."""
    return {
        **{k: v for k, v in timing_values(settings).items() if v is not None},
        **orientation_text_for_preset(settings),
        "forward_axis": FROM_IDENT["axis"][settings.forward_axis],
        "up_axis": FROM_IDENT["axis"][settings.up_axis],
        "rotation": FROM_IDENT["rotation"][settings.rotation],
        "interpolation": FROM_IDENT["interpolation"][settings.interpolation],
    }


# ---------------------------------------------------------------------------- timing
_TIMING_PARAMS = {
    "sine-cruise": (("k1", "timing_k1"), ("k2", "timing_k2")),
    "parabolic": (("t1", "timing_t1"), ("t2", "timing_t2")),
}


def _param_props(name: str) -> tuple[tuple[str, str], ...]:
    if name in _TIMING_PARAMS:
        return _TIMING_PARAMS[name]
    if name.startswith("back-"):
        return (("overshoot", "timing_overshoot"),)
    if name.startswith("elastic-"):
        return (("amplitude", "timing_amplitude"), ("period", "timing_period"))
    return ()


def timing_parameter_props(settings: PATHGLIDE_PG_settings) -> list[str]:
    """Property names of the chosen function's parameters (for the panel)."""
    return [prop for _, prop in _param_props(FROM_IDENT["timing"][settings.timing])]


#: Samples taken of a drawn timing curve (a shape-preserving cubic runs through them).
DRAWN_SAMPLES = 65


def drawn_curve_node(settings: PATHGLIDE_PG_settings) -> bpy.types.Node | None:
    tree = settings.timing_curve
    if tree is None:
        return None
    return next((n for n in tree.nodes if n.bl_idname == "ShaderNodeFloatCurve"), None)


def timing_values(settings: PATHGLIDE_PG_settings) -> dict[str, object]:
    """The panel's timing as BakeOptions fields: ``timing``, ``timing_keys``, ``velocity_keys``.

    Raises
    ------
    InvalidParameterError
        Keys that are not valid JSON rows, or a drawn curve that was never made.
    """
    source = settings.timing_source
    if source == "FUNCTION":
        name = FROM_IDENT["timing"][settings.timing]
        params = {key: getattr(settings, prop) for key, prop in _param_props(name)}
        # Blender stores these as float32: seven digits say all they hold.
        text = name + (":" + ",".join(f"{k}={v:.7g}" for k, v in params.items()) if params else "")
        return {"timing": text, "timing_keys": None, "velocity_keys": None}
    if source == "KEYS":
        try:
            rows = tuple(tuple(float(x) for x in row) for row in json.loads(settings.timing_keys_json or "[]"))
        except (ValueError, TypeError):
            raise InvalidParameterError("The timing keys are not readable; import them again.", "timing_keys") from None
        if not rows:
            raise InvalidParameterError("There are no timing keys: apply a timing preset or import a CSV file.", "timing_keys")
        kind = "velocity_keys" if settings.timing_keys_kind == "VELOCITY" else "timing_keys"
        return {"timing": "sine", "timing_keys": None, "velocity_keys": None, kind: rows}
    node = drawn_curve_node(settings)
    if node is None:
        raise InvalidParameterError("There is no drawn timing curve yet: press Draw Timing Curve.", "timing")
    mapping = node.mapping
    mapping.initialize()
    curve = mapping.curves[0]
    t = np.linspace(0.0, 1.0, DRAWN_SAMPLES)
    s = [mapping.evaluate(curve, float(x)) for x in t]
    return {"timing": "sine", "timing_keys": tuple(zip(t.tolist(), s)), "velocity_keys": None}


def apply_timing_values(settings: PATHGLIDE_PG_settings, values: dict[str, object]) -> None:
    """Set the panel's timing from BakeOptions fields (a preset, a finished bake)."""
    keys = values.get("timing_keys")
    velocity = values.get("velocity_keys")
    if keys is not None or velocity is not None:
        settings.timing_keys_kind = "VELOCITY" if velocity is not None else "DISTANCE"
        settings.timing_keys_json = json.dumps([list(map(float, row)) for row in (velocity if velocity is not None else keys)])
        settings.timing_source = "KEYS"
        return
    text = values.get("timing")
    if text is None:
        return
    name, params = parse_choice(str(text), "timing")
    if name not in TO_IDENT["timing"]:
        return  # a factory timing preset named as a timing: keep the panel as it is
    settings.timing = TO_IDENT["timing"][name]
    for key, prop in _param_props(name):
        if key in params:
            setattr(settings, prop, float(params[key]))
    settings.timing_source = "FUNCTION"
