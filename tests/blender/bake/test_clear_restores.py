"""Clear Bake restores the object's animation exactly, whatever it was (hypothesis).

Random prior animation — keys on location and rotation channels at random frames,
with random interpolation, easing, handle types and key types, in a named action or
none, in any rotation mode — is baked over (replacing keys in the range) up to three
times over random ranges in either rotation format: each bake that overlaps a segment
replaces it, one that does not is added beside the others (or refused, changing
nothing, when it would write the other rotation channels).  While baked, the user's
keys outside every segment are exactly as they were; clearing one segment leaves the
others' keys exactly and gives back the keys it held; clearing them all gives back
everything: the action and slot, every F-Curve with its group and extrapolation,
every key's frame, value, handles and their types, interpolation, easing, key type
and elastic/back parameters, the rotation mode and the evaluated transform.  Runs on
every supported Blender version.
"""

from __future__ import annotations

import bpy
import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

import pathglide
from pathglide.addon import compat
from pathglide.addon.bake import keyframes
from pathglide.addon.bake.segments import segments_of

import scenes

INTERPOLATIONS = ("CONSTANT", "LINEAR", "BEZIER", "SINE", "BACK", "ELASTIC", "BOUNCE", "EXPO")
EASINGS = ("AUTO", "EASE_IN", "EASE_OUT", "EASE_IN_OUT")
HANDLES = ("FREE", "ALIGNED", "VECTOR", "AUTO", "AUTO_CLAMPED")
KEY_TYPES = ("KEYFRAME", "BREAKDOWN", "MOVING_HOLD", "EXTREME", "JITTER")
MODES = ("XYZ", "ZXY", "QUATERNION", "AXIS_ANGLE")
CHANNELS = [("location", i) for i in range(3)] + [("rotation_euler", i) for i in range(3)] + [
    ("rotation_quaternion", i) for i in range(4)
]

finite = st.floats(-50, 50, allow_nan=False, width=32)
key = st.fixed_dictionaries({
    "value": finite,
    "interpolation": st.sampled_from(INTERPOLATIONS),
    "easing": st.sampled_from(EASINGS),
    "left": st.sampled_from(HANDLES),
    "right": st.sampled_from(HANDLES),
    "type": st.sampled_from(KEY_TYPES),
    "back": st.floats(0, 3, width=32),
    "handle_dy": finite,
})
channel = st.tuples(
    st.sampled_from(CHANNELS),
    st.dictionaries(st.integers(-20, 120), key, min_size=1, max_size=6),
)
bake_range = st.tuples(st.integers(-10, 80), st.integers(1, 60)).map(lambda r: (r[0], r[0] + r[1]))
scenario = st.fixed_dictionaries({
    "mode": st.sampled_from(MODES),
    "action_name": st.one_of(st.none(), st.just("UserAction")),
    "channels": st.lists(channel, max_size=4, unique_by=lambda c: c[0]),
    "bakes": st.lists(st.tuples(bake_range, st.sampled_from(["quaternion", "euler"])), min_size=1, max_size=3),
    "clear_one": st.one_of(st.none(), st.integers(0, 2)),
    "extrapolation": st.sampled_from(["CONSTANT", "LINEAR"]),
})


def animate(obj: bpy.types.Object, s: dict) -> None:
    obj.rotation_mode = s["mode"]
    obj.location = (0.5, -1.0, 2.0)
    obj.rotation_euler = (0.1, 0.2, 0.3)
    if not s["channels"]:
        return
    obj.animation_data_create()
    if s["action_name"]:
        obj.animation_data.action = bpy.data.actions.new(s["action_name"])
    for (data_path, index), keys in s["channels"]:
        for frame, k in sorted(keys.items()):
            # The user's way: keyframe_insert, then edit the key in the Graph Editor.
            prop = getattr(obj, data_path)
            prop[index] = k["value"]
            obj.keyframe_insert(data_path, index=index, frame=frame)
        fc = scenes.fcurve(obj, data_path, index)
        fc.extrapolation = s["extrapolation"]
        for kp, (_, k) in zip(fc.keyframe_points, sorted(keys.items())):
            kp.interpolation, kp.easing, kp.type, kp.back = k["interpolation"], k["easing"], k["type"], k["back"]
            kp.handle_left_type, kp.handle_right_type = k["left"], k["right"]
            if k["left"] == "FREE":
                kp.handle_left = (kp.co[0] - 1.0, kp.co[1] + k["handle_dy"])
        fc.update()


def state(obj: bpy.types.Object) -> dict:
    """Everything a bake and its Clear could change, compared exactly."""
    scene = bpy.context.scene
    scene.frame_set(scene.frame_current)
    action = compat.assigned_action(obj)
    out: dict = {
        "action": action.name if action is not None else None,
        "slot": compat.slot_identifier(obj),
        "actions": sorted(a.name for a in bpy.data.actions),
        "mode": obj.rotation_mode,
        "basis": np.array(obj.matrix_basis).round(6).tolist(),
        "curves": {},
    }
    for fc in scenes.all_fcurves(obj):
        kp = fc.keyframe_points
        n = len(kp)
        curve = {"group": fc.group.name if fc.group else None, "extrapolation": fc.extrapolation}
        for name, width in (("co", 2), ("handle_left", 2), ("handle_right", 2)):
            buf = np.empty(width * n, np.float32)
            kp.foreach_get(name, buf)
            curve[name] = buf.tolist()
        for name in keyframes.KEY_ENUMS:
            curve[name] = [getattr(k, name) for k in kp]
        for name in keyframes.KEY_FLOATS:
            buf = np.empty(n, np.float32)
            kp.foreach_get(name, buf)
            curve[name] = buf.tolist()
        out["curves"][(fc.data_path, fc.array_index)] = curve
    return out


def outside(curve: dict, ranges) -> dict:
    """The keys of a curve state outside every (start, end) of ``ranges``, every property."""
    frames = curve["co"][0::2]
    keep = [i for i, f in enumerate(frames) if not any(a - 1e-4 <= f <= b + 1e-4 for a, b in ranges)]
    return pick(curve, keep)


def inside(curve: dict, start: int, end: int) -> dict:
    frames = curve["co"][0::2]
    return pick(curve, [i for i, f in enumerate(frames) if start - 1e-4 <= f <= end + 1e-4])


def pick(curve: dict, keep: list[int]) -> dict:
    out = {"group": curve["group"], "extrapolation": curve["extrapolation"]}
    for name in ("co", "handle_left", "handle_right"):
        out[name] = [curve[name][2 * i + j] for i in keep for j in (0, 1)]
    for name in keyframes.KEY_ENUMS + keyframes.KEY_FLOATS:
        out[name] = [curve[name][i] for i in keep]
    return out


def segment_ranges(obj) -> dict:
    """(start, end) of every segment, by the channels it wrote."""
    out: dict = {}
    for seg in segments_of(obj):
        for channel in seg.channels:
            out.setdefault(channel, []).append((seg.frame_start, seg.frame_end))
    return out


def assert_users_keys_outside_segments(obj, before: dict) -> None:
    """The user's keys outside every segment, and channels no segment writes, are as they were."""
    now, ranges = state(obj), segment_ranges(obj)
    for channel, curve in before["curves"].items():
        assert outside(now["curves"][channel], ranges.get(channel, [])) == outside(curve, ranges.get(channel, []))
    assert set(now["curves"]) <= set(before["curves"]) | set(ranges)


# Each example is a whole Blender scene: 40 in CI, a quarter of the profile's count under
# HYPOTHESIS_PROFILE=long (500).
@settings(max_examples=40 if settings.default.max_examples <= 60 else settings.default.max_examples // 4)
@given(scenario)
def test_bake_then_clear_gives_back_the_animation_exactly(s):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    path = scenes.bezier_curve("Path")
    obj = scenes.empty("Subject")
    animate(obj, s)
    before = state(obj)
    for (start, end), rotation in s["bakes"]:
        prior = state(obj)
        try:
            pathglide.bake(obj, path, frames=(start, end), rotation=rotation, replace=True)
        except pathglide.BakeError as exc:
            # A segment that stays writes the other rotation channels: refused, nothing changed.
            assert "one rotation mode serves both" in str(exc)
            assert state(obj) == prior
            continue
        assert_users_keys_outside_segments(obj, before)
    segments = segments_of(obj)
    assert segments and obj.pathglide.record.is_baked
    if s["clear_one"] is not None and len(segments) > 1:
        gone = segments[s["clear_one"] % len(segments)]
        prior = state(obj)
        assert pathglide.clear_bake(obj, frame=gone.frame_start) == ["Subject"]
        # The other segments' keys are exactly as they were, and the keys of yours the
        # cleared one held are back.
        now = state(obj)
        for seg in segments_of(obj):
            for channel in seg.channels:
                assert inside(now["curves"][channel], seg.frame_start, seg.frame_end) == inside(
                    prior["curves"][channel], seg.frame_start, seg.frame_end)
        assert len(segments_of(obj)) == len(segments) - 1
        assert_users_keys_outside_segments(obj, before)
    assert pathglide.clear_bake(obj) == ["Subject"]
    assert state(obj) == before


def test_the_property_can_fail():
    """The comparison sees a single changed handle: without held keys, data is lost."""
    path = scenes.bezier_curve("Path")
    obj = scenes.empty("Subject")
    animate(obj, {"mode": "XYZ", "action_name": None, "extrapolation": "CONSTANT", "channels": [
        (("location", 0), {10: {"value": 1.0, "interpolation": "BEZIER", "easing": "AUTO", "left": "FREE",
                                "right": "AUTO", "type": "KEYFRAME", "back": 1.0, "handle_dy": 3.0}}),
    ]})
    before = state(obj)
    pathglide.bake(obj, path, frames=(1, 20), replace=True)
    obj.pathglide.segments[0].held_keys_json = ""  # what a bake that does not hold keys would leave
    pathglide.clear_bake(obj)
    assert state(obj) != before
