"""Every front end is made from the option schema: the command line, the Python API, the panel."""

from __future__ import annotations

import inspect

import bpy
import pytest

import pathglide
from pathglide.addon.cli import build_parser
from pathglide.addon.settings.properties import PATHGLIDE_PG_settings, tooltip
from pathglide.core.requests.options import OPTIONS
from pathglide.core.requests.smooth import SMOOTH_OPTIONS
from pathglide.core.requests.surface_path import SURFACE_PATH_OPTIONS

import scenes


def _actions(command: str) -> dict[str, object]:
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")  # noqa: SLF001 - argparse has no public way
    return {a.dest: a for a in sub.choices[command]._actions}  # noqa: SLF001


@pytest.mark.parametrize("command, schema", [("bake", OPTIONS), ("smooth", SMOOTH_OPTIONS),
                                             ("surface-path", SURFACE_PATH_OPTIONS)])
def test_the_command_line_has_one_flag_per_option_from_the_schema(command, schema):
    actions = _actions(command)
    for opt in schema:
        if opt.cli_flag is None:
            assert opt.name not in actions, opt.name
            continue
        action = actions[opt.name]
        assert action.option_strings == [opt.cli_flag]
        assert action.help.startswith(opt.help.replace("%", "%%"))
        assert action.default is None  # "not given": the dataclass's default applies
    extra = {d for d in actions if d not in schema} - {"help", "input", "output", "in_place", "objects", "preset",
                                                        "spec", "report", "fail_fast", "func", "quiet",
                                                        "verbose"}
    assert not extra, f"flags not in the schema: {extra}"


@pytest.mark.parametrize("function, schema, leading", [
    (pathglide.bake, OPTIONS, ["objects", "path", "preset"]),
    (pathglide.smooth, SMOOTH_OPTIONS, ["source", "method"]),
    (pathglide.surface_path, SURFACE_PATH_OPTIONS, ["surface", "from_", "to"]),
])
def test_the_python_api_takes_every_option_as_a_keyword(function, schema, leading):
    params = inspect.signature(function).parameters
    assert list(params)[: len(leading)] == leading and list(params)[-1] == "scene"
    for opt in schema:
        if opt.name in leading:
            continue
        assert params[opt.name].kind is inspect.Parameter.KEYWORD_ONLY
        assert params[opt.name].default == schema.defaults[opt.name]
        assert f"{opt.name} : " in (function.__doc__ or "") or opt.name == "path_points"


def test_an_unknown_keyword_names_the_closest_option():
    scenes.bezier_curve("Path")
    scenes.empty("Drone")
    with pytest.raises(pathglide.core.errors.InvalidParameterError, match=r"unknown keyword 'timming' \(did you mean 'timing'\?\)"):
        pathglide.bake("Drone", "Path", timming="sine")


def test_the_panel_shows_options_with_the_schema_s_words():
    props = PATHGLIDE_PG_settings.bl_rna.properties
    for opt in OPTIONS:
        if opt.panel is None:
            continue
        assert opt.panel in props, f"{opt.name}: no panel property {opt.panel!r}"
        if opt.generated:
            prop = props[opt.panel]
            assert prop.name == opt.title and prop.description == tooltip(opt)
            default = OPTIONS.defaults[opt.name]
            assert prop.default == (default.upper() if isinstance(default, str) else default)
            if getattr(opt.value, "minimum", None) is not None:
                assert prop.hard_min == opt.value.minimum


def test_the_panel_reads_and_shows_its_generated_options():
    from pathglide.addon.settings.options import settings_to_options, store_options

    path = scenes.bezier_curve("Path")
    obj = scenes.empty("Drone")
    settings = obj.pathglide
    settings.path = path
    settings.rotation, settings.interpolation, settings.join_splines = "EULER", "LINEAR", True
    options = settings_to_options(settings)
    assert (options.rotation, options.interpolation, options.join_splines) == ("euler", "linear", True)
    other = scenes.empty("Other")
    store_options(other.pathglide, options, path, 0, None)
    assert (other.pathglide.rotation, other.pathglide.interpolation) == ("EULER", "LINEAR")


def test_panel_errors_use_the_panel_s_labels():
    path = scenes.bezier_curve("Path")
    cam = scenes.camera("Cam")
    bpy.context.view_layer.objects.active = cam
    cam.pathglide.path = path
    cam.pathglide.orientation = "LOOK_AT"  # and no target chosen
    with pytest.raises(RuntimeError, match='needs a target .*: set "Centre of Interest › Target"'):
        bpy.ops.pathglide.bake()
