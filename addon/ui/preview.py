"""Live Preview: while it is on, a change of the active object's Pathglide settings or of
its path bakes it again at once, so tuning feels like a constraint.

What it bakes
-------------
What the Bake button bakes for that object alone: the options of
:func:`.operators.panel_options`, one :class:`~..bake.BakeRequest`, through the one
:func:`~..bake.bake` -- except that it never replaces keys (``replace=False`` even with
Replace Keys on: a key added since refuses the bake, said in the panel, rather than
being deleted by a preview).  The bake is the only thing written: what the preview remembers
(which object it watches, the fingerprint of that object's inputs at its last bake, the
last error) lives in this module's memory, never in the file.  The switch itself is a
window-manager property whose value is this memory too (its ``get``/``set`` read and
write :data:`STATE`), so a file never holds it and opening a file never bakes by
itself: loading a file turns the preview off.

The object watched is the active object when it has a path (or a track to fit); while
another object is active -- the path itself in Edit Mode, the centre of interest being
moved -- the object watched before stays watched, so editing its path or its targets
bakes it again.  An object newly watched is only fingerprinted, not baked: selecting
is not an edit.  The bone is part of what is watched (Pose Mode's active bone of the
active armature): another bone, or leaving Pose Mode, is a new watch, not a bake.

When it bakes
-------------
Two things call :func:`preview_tick`, which writes only when something changed: a timer
that polls every :data:`POLL` seconds while the preview is on (:func:`_on_poll`; a change
of a setting Pathglide defines makes Blender evaluate nothing -- measured from Python on
4.5 -- so no handler would hear of it), and, for edits that Blender evaluates (moving a control point, the path or a
target), :func:`_on_depsgraph_update`, which writes nothing (a handler that writes would
run inside the evaluation it caused) and schedules :func:`_on_timer` with
``bpy.app.timers`` (first interval 0), so a drag bakes at every step.  Both tick each
scene and view layer a window shows, in a context of that window.  The tick compares a
*fingerprint* of what the bake reads (:func:`fingerprint`: the typed bake options, the
scene's frame range and rate, the path's control points, splines and world matrix (a
Curves object's attributes), the look-at and up objects, an up surface's mesh, the
orientation keys object's keys, the parents) with the one taken after the last preview
bake and bakes only when they differ; after a refused bake, the object's own keys too,
so deleting the key in the way tries again.  A track file to fit is read again only
when its modification time or size changed (:func:`..settings.options.read_track`).  The preview's own bake causes depsgraph updates: they are
ignored while it runs, and the tick they schedule afterwards finds the fingerprint
taken after the bake unchanged, so a bake never causes another.  An object whose world
transform is animated (:func:`~..scene.transforms.is_animated`) contributes its keys, not
its matrix at the current frame, so scrubbing or playing the timeline does not bake; its
constraints' and drivers' targets are not followed (press Bake after moving them).

Errors -- a linked object, invalid settings, a refused bake -- change nothing and are
kept as the status the panel shows under the switch, in the panel's words; no
exception ever leaves a handler or the timer (one would be printed at every update).

Undo
----
The preview's bake makes no undo step of its own; Blender's global (memfile) undo stores
settings and keys together in the next step the user makes.  A step can therefore hold
settings with the keys of the bake before them (the step of a property change is stored
before the timer bakes).  After an undo or redo (:func:`_on_undo_redo`) every view
layer is marked (``PreviewState.force``): the object watched next there -- whichever
the restored state makes active -- if it is baked in the restored state and its baked
keys are those of a bake the preview saw (a digest of them is remembered after each
preview bake, at first sight and after a Bake button's bake), is baked once more with
the restored settings: that makes its keys the bake of the settings shown, whatever
step was restored, and is a no-op when they were already consistent.  Keys edited by
hand are not baked over; the panel says so.  An undo back to before the
object was baked leaves it unbaked (it then has no segments).  Undo cannot be run
headless (``ed.undo`` does not poll in the ``bpy`` module), so this argument is not
covered by a test; the tests call :func:`preview_tick` and the handlers directly, and
emulate what an undo restores.
"""

from __future__ import annotations

import dataclasses
import hashlib
import pickle
import time
from typing import Any

import bpy
import numpy as np
from bpy.app.handlers import persistent
from bpy.props import BoolProperty

from ...core.errors import PathglideError
from ...core.requests.options import BakeOptions
from .. import compat
from ..bake import BakeError, BakeRequest, bake
from ..bake.segments import segments_of
from ..scene.transforms import ancestors, is_animated
from ..settings.properties import has_path, settings_of
from .context import active_bone
from .operators import failure_messages, panel_options, panel_words

#: Seconds between two polls of the settings (:func:`_on_poll`), at least.
POLL = 0.1

#: Digests of an object's baked keys remembered (the last ones), to tell a bake from a hand edit.
REMEMBERED = 32

#: Where a preview is kept: a scene (by ``session_uid``, which survives undo and renames) and a view layer.
Where = tuple[int, str]


@dataclasses.dataclass
class Watch:
    """What the preview knows of one view layer: the object it watches and its inputs.

    Attributes
    ----------
    uid : int
        ``session_uid`` of the object watched (kept across undo, unlike a Python reference).
    name : str
        Its name, to find it quickly (the uid decides).
    fingerprint : bytes or None
        The digest of its inputs after its last preview bake (or when it was first watched).
    status : str
        The last error, in the panel's words; empty when the last tick went well.
    force : bool
        Bake at the next tick even when nothing changed (set after undo and redo).
    settings_error : bool
        The status is about the settings (not a refused bake): it goes once the settings
        are valid again, even if they are then as they were at the last bake.
    bone : str
        The pose bone baked (``""``: the object itself).  Part of what is watched: another
        bone, or leaving Pose Mode, starts a new watch (not a bake).
    failed : bytes or None
        After a refused bake, the digest of the object's own keys then: the bake is tried
        again once they change (a key in the way removed) or the inputs do.
    """

    uid: int
    name: str
    fingerprint: bytes | None = None
    status: str = ""
    settings_error: bool = False
    bone: str = ""
    failed: bytes | None = None


@dataclasses.dataclass
class PreviewState:
    """Everything Live Preview remembers, in memory only (never in the file).

    ``bakes`` and ``ticks`` count the preview's bakes and ticks since it was last turned
    on (the tests read them); ``pending`` is the set of view layers a scheduled timer will
    tick; ``force`` those an undo or redo restored (their object watched next is baked
    again if its keys are a bake's); ``baked_keys`` the digests of each object's baked
    keys after the bakes the preview saw (by ``session_uid``), and ``bakes_seen`` the
    highest bake count (``record.bakes``) it saw of each.
    """

    on: bool = False
    watches: dict[Where, Watch] = dataclasses.field(default_factory=dict)
    pending: set[Where] = dataclasses.field(default_factory=set)
    force: set[Where] = dataclasses.field(default_factory=set)
    baked_keys: dict[int, list[bytes]] = dataclasses.field(default_factory=dict)
    bakes_seen: dict[int, int] = dataclasses.field(default_factory=dict)
    baking: bool = False
    bakes: int = 0
    ticks: int = 0


STATE = PreviewState()


# ---------------------------------------------------------------------------- switching


def live_preview_on() -> bool:
    """Whether Live Preview is on."""
    return STATE.on


def set_live_preview(on: bool) -> None:
    """Turn Live Preview on or off.  On installs the update handlers; off removes them,
    cancels a scheduled tick and forgets every watched object."""
    if on == STATE.on:
        return
    STATE.on = bool(on)
    STATE.watches.clear()
    STATE.pending.clear()
    STATE.force.clear()
    STATE.baked_keys.clear()
    STATE.bakes_seen.clear()
    STATE.bakes = STATE.ticks = 0
    if on:
        _add_handler(bpy.app.handlers.depsgraph_update_post, _on_depsgraph_update)
        _add_handler(bpy.app.handlers.undo_post, _on_undo_redo)
        _add_handler(bpy.app.handlers.redo_post, _on_undo_redo)
        if not bpy.app.timers.is_registered(_on_poll):
            bpy.app.timers.register(_on_poll, first_interval=POLL, persistent=True)
    else:
        _remove_update_handlers()


def _get_switch(_self: bpy.types.WindowManager) -> bool:
    return STATE.on


def _set_switch(_self: bpy.types.WindowManager, value: bool) -> None:
    set_live_preview(value)


def status_for(scene: bpy.types.Scene, view_layer: bpy.types.ViewLayer) -> tuple[str, str]:
    """The name of the object the preview watches in this view layer and its last error
    (``("", "")`` when it watches none)."""
    try:
        watch = STATE.watches.get(_where(scene, view_layer))
    except ReferenceError:  # a scene or view layer removed: nothing is watched there
        return ("", "")
    return (watch.name, watch.status) if watch is not None else ("", "")


# ---------------------------------------------------------------------------- the tick


def preview_tick(scene: bpy.types.Scene, view_layer: bpy.types.ViewLayer) -> str:
    """Bake the watched object of ``view_layer`` again if its inputs changed.

    The timer calls this after changes; tests call it directly (timers never run in the
    ``bpy`` module).  Never raises.

    Returns
    -------
    str
        What it did: ``"off"``, ``"idle"`` (no object to watch), ``"watching"`` (an
        object newly watched, fingerprinted and not baked), ``"unchanged"``,
        ``"baked"``, or ``"failed"`` (the watch's status says why; nothing changed).
    """
    if not STATE.on or STATE.baking:
        return "off"
    STATE.ticks += 1
    try:
        where = _where(scene, view_layer)
    except ReferenceError:  # the scene (or view layer) was removed: forget what was watched in it
        _drop_removed_scenes()
        return "idle"
    try:
        return _tick(scene, view_layer, where)
    except Exception as exc:  # noqa: BLE001 -- a handler must never raise; say it in the panel instead
        watch = STATE.watches.get(where)
        if watch is not None:
            watch.status = f"Live Preview: {type(exc).__name__}: {exc}"
        return "failed"


def _tick(scene: bpy.types.Scene, view_layer: bpy.types.ViewLayer, where: Where) -> str:
    watch = STATE.watches.get(where)
    active = view_layer.objects.active
    obj = active if active is not None and has_path(active) else _watched_object(view_layer, watch)
    if obj is None:
        STATE.force.discard(where)  # an undo's mark is for the object the restored state shows, not a later one
        return "idle"
    uid = obj.session_uid
    # The bone baked is watched too: the active object's active bone in Pose Mode, and while
    # another object is active, the bone watched before.  Another bone (or leaving Pose
    # Mode) is a new watch, fingerprinted and not baked: it is not an edit.
    if obj == active:
        bone = active_bone(obj) or ""
    else:
        bone = watch.bone if watch is not None and watch.uid == uid else ""
    if watch is None or watch.uid != uid or watch.bone != bone:
        watch = STATE.watches[where] = Watch(uid, obj.name, bone=bone)
    watch.name = obj.name
    force = where in STATE.force
    STATE.force.discard(where)
    if obj.library is not None:
        watch.status, watch.settings_error = f"{obj.name!r} is linked from a library; make it local to preview it", True
        return "failed"
    try:
        options = panel_options(obj, active=False)
    except PathglideError as exc:
        # The fingerprint is kept: putting the setting back as it was bakes nothing.
        watch.status, watch.settings_error = f"{obj.name}: {panel_words(str(exc))}", True
        return "failed"
    # Never Replace Keys: a key the user added since is in the way and refuses the bake
    # (said under the switch) rather than being deleted by a preview.
    replace_on = options.replace
    options = dataclasses.replace(options, bone=bone or None, replace=False)
    before = fingerprint(obj, options, scene)
    if watch.settings_error:
        watch.status, watch.settings_error = "", False
    if not force:
        _note_bake_button(obj)
    forced = False
    if force and segments_of(obj):
        # After undo or redo: bake again only if the keys are a bake's (see "Undo").
        forced = _keys_digest(obj) in STATE.baked_keys.get(uid, ())
        if not forced:
            watch.status = (
                f"After undo, {obj.name!r} was not baked again: its baked keys differ from the preview's "
                "bakes (edited by hand?). Press Bake to make them follow its settings"
            )
    if watch.fingerprint is None:
        watch.fingerprint = before
        if not forced:
            if not force:
                watch.status = ""
                _remember_keys(obj)  # as the last bake left them (selecting does not edit)
            return "watching"
    elif not forced and before == watch.fingerprint and (watch.failed is None or watch.failed == _own_keys(obj)):
        return "unchanged"
    STATE.baking = True
    try:
        bake([BakeRequest([obj], options)], scene=scene)
        watch.status = ""
        STATE.bakes += 1
        done = "baked"
    except BakeError as exc:
        watch.status = " ".join(failure_messages(exc))
        if replace_on:
            watch.status += " Live Preview never replaces keys, even with Replace Keys on: press Bake to replace them."
        done = "failed"
    except PathglideError as exc:
        watch.status = panel_words(str(exc))
        done = "failed"
    except Exception as exc:  # noqa: BLE001 -- not retried at every poll (the fingerprint below); said in the panel
        watch.status = f"Live Preview could not bake {obj.name!r}: {type(exc).__name__}: {exc}"
        done = "failed"
    finally:
        STATE.baking = False
    # Taken after the bake, so whatever the bake itself changed does not count as a change.
    watch.fingerprint = fingerprint(obj, options, scene)
    if done == "baked":
        watch.failed = None
        _remember_keys(obj)
        STATE.bakes_seen[uid] = max(STATE.bakes_seen.get(uid, 0), settings_of(obj).record.bakes)
    else:
        # Tried again when the object's own keys change (the key in the way removed).
        watch.failed = _own_keys(obj)
    return done


def _where(scene: bpy.types.Scene, view_layer: bpy.types.ViewLayer) -> Where:
    return (scene.session_uid, view_layer.name)


def _drop_removed_scenes() -> None:
    """Forget the watches (and pending ticks) of scenes that are not in the file any more."""
    live = {scene.session_uid for scene in bpy.data.scenes}
    if any(where[0] not in live for where in STATE.watches):
        STATE.watches = {where: w for where, w in STATE.watches.items() if where[0] in live}
    STATE.force = {where for where in STATE.force if where[0] in live}


# ---------------------------------------------------------------------------- the object's own keys


def _own_keys(obj: bpy.types.Object) -> bytes:
    """A digest of all the keys of the object's own F-Curves (a refused bake waits for them to change)."""
    digest = hashlib.blake2b(digest_size=16)
    _keys(obj, digest)
    return digest.digest()


def _keys_digest(obj: bpy.types.Object) -> bytes:
    """A digest of the object's keys on the channels its segments baked (what a hand edit changes)."""
    channels = {channel for segment in segments_of(obj) for channel in segment.channels}
    digest = hashlib.blake2b(digest_size=16)
    fcurves = sorted(
        (fc for fc in compat.object_fcurves(obj) if (fc.data_path, fc.array_index) in channels),
        key=lambda fc: (fc.data_path, fc.array_index),
    )
    for fc in fcurves:
        digest.update(f"{fc.data_path}[{fc.array_index}]".encode())
        for attr in ("co", "handle_left", "handle_right"):
            _floats(fc.keyframe_points, attr, 2, digest)
    return digest.digest()


def _remember_keys(obj: bpy.types.Object) -> None:
    """Remember the object's keys now as a bake's (the last :data:`REMEMBERED` of them)."""
    if not segments_of(obj):
        return
    known = STATE.baked_keys.setdefault(obj.session_uid, [])
    digest = _keys_digest(obj)
    if digest in known:
        known.remove(digest)
    known.append(digest)
    del known[:-REMEMBERED]


def _note_bake_button(obj: bpy.types.Object) -> None:
    """A bake the preview did not make (the Bake button, a script): remember its keys.

    Known by the object's bake count going past the highest one seen (an undo takes it
    back, and keys restored by an undo are not taken for a bake's)."""
    count = settings_of(obj).record.bakes
    uid = obj.session_uid
    seen = STATE.bakes_seen.get(uid)
    if seen is None or count > seen:
        STATE.bakes_seen[uid] = count
        if seen is not None:
            _remember_keys(obj)


def _watched_object(view_layer: bpy.types.ViewLayer, watch: Watch | None) -> bpy.types.Object | None:
    """The object watched before, if it is still in the view layer and still has a path."""
    if watch is None:
        return None
    obj = view_layer.objects.get(watch.name)
    if obj is None or obj.session_uid != watch.uid:
        obj = next((o for o in view_layer.objects if o.session_uid == watch.uid), None)
    if obj is None:
        # Deleted (or out of the view layer): forget it rather than look for it at every poll.
        STATE.watches = {k: w for k, w in STATE.watches.items() if w is not watch}
        return None
    return obj if has_path(obj) else None


# ---------------------------------------------------------------------------- fingerprints


def fingerprint(obj: bpy.types.Object, options: BakeOptions, scene: bpy.types.Scene) -> bytes:
    """A digest (16 bytes) of what a bake of ``obj`` with ``options`` reads.

    The options (pickled: every typed value, arrays included), the scene's frame range
    and frame rate, and for the path, the look-at and up objects and the parents of all
    of them (and of ``obj``): their geometry (curves' splines and control points, a mesh
    path's vertices and edges, a Curves object's points) and their world matrix, or,
    when their world transform is animated, their keys instead.  ``obj``'s own channels
    are left out: they are what the bake writes.
    """
    digest = hashlib.blake2b(digest_size=16)
    try:
        digest.update(pickle.dumps(options, protocol=pickle.HIGHEST_PROTOCOL))
    except (pickle.PicklingError, TypeError, AttributeError):
        digest.update(repr(options).encode())
    render = scene.render
    digest.update(repr((scene.frame_start, scene.frame_end, render.fps, render.fps_base)).encode())
    digest.update(repr((obj.parent_type, obj.parent_bone)).encode())
    digest.update(np.asarray(obj.matrix_parent_inverse, dtype=np.float64).tobytes())
    inputs = _inputs(obj, options)
    up = options.up_reference
    # Geometry read by the bake: the path's, and an up surface's (its normals give up).
    shaped = {options.path, up.surface if up is not None else None}
    keys_from = _object(options.orientation_keys_object)
    for other in dict.fromkeys([*inputs, *ancestors(obj), *(a for o in inputs for a in ancestors(o))]):
        digest.update(other.name.encode() + b"\0")
        if other in inputs and other.type in ("CURVE", "CURVES") or other.name in shaped:
            _geometry(other, digest)
        if is_animated(other) or other == keys_from:
            _keys(other, digest)  # the orientation keys object's keys are read as they are
        if not is_animated(other):
            digest.update(np.asarray(other.matrix_world, dtype=np.float64).tobytes())
    return digest.digest()


def _object(name: object) -> bpy.types.Object | None:
    return bpy.data.objects.get(name) if isinstance(name, str) and name else None


def _inputs(obj: bpy.types.Object, options: BakeOptions) -> list[bpy.types.Object]:
    """The path, look-at, up (object or surface) and orientation keys objects the options
    name (those that exist)."""
    names: list[object] = [options.path, options.look_at, options.orientation_keys_object]
    up = options.up_reference
    if up is not None:
        names += [up.object, up.surface]
    out: list[bpy.types.Object] = []
    for name in names:
        other = _object(name)
        if other is not None and other != obj and other not in out:
            out.append(other)
    return out


def _floats(items: bpy.types.bpy_prop_collection, attr: str, width: int, digest: hashlib.blake2b) -> None:
    values = np.empty(len(items) * width, dtype=np.float32)
    items.foreach_get(attr, values)
    digest.update(values.tobytes())


def _geometry(obj: bpy.types.Object, digest: hashlib.blake2b) -> None:
    """The data a path is read from: as drawn (control points, also in Edit Mode), not evaluated."""
    data = obj.data
    if isinstance(data, bpy.types.Curve):
        digest.update(data.dimensions.encode())
        for sp in data.splines:
            digest.update(repr((sp.type, sp.use_cyclic_u, sp.order_u, sp.use_endpoint_u, sp.use_bezier_u)).encode())
            for attr, width in (("co", 3), ("handle_left", 3), ("handle_right", 3), ("tilt", 1)):
                _floats(sp.bezier_points, attr, width, digest)
            for attr, width in (("co", 4), ("tilt", 1)):
                _floats(sp.points, attr, width, digest)
        digest.update(repr((data.resolution_u, data.twist_mode, data.use_path)).encode())
    elif isinstance(data, bpy.types.Mesh):
        _floats(data.vertices, "co", 3, digest)
        for items, attr in ((data.edges, "vertices"), (data.loops, "vertex_index"), (data.polygons, "loop_start")):
            width = 2 if attr == "vertices" else 1
            indices = np.empty(width * len(items), dtype=np.int32)
            items.foreach_get(attr, indices)
            digest.update(indices.tobytes())
    elif isinstance(data, bpy.types.Curves):
        offsets = np.empty(len(data.curve_offset_data), dtype=np.int32)
        data.curve_offset_data.foreach_get("value", offsets)
        digest.update(offsets.tobytes())
        # Every attribute, not only the positions: cyclic, curve_type, resolution,
        # handles, weights... are read by the bake.
        for attribute in sorted(data.attributes, key=lambda a: a.name):
            _attribute(attribute, digest)


#: Per data type of a generic attribute: the field to read and its width.
_ATTRIBUTE_FIELDS = {
    "FLOAT": ("value", 1, np.float32), "INT": ("value", 1, np.int32), "INT8": ("value", 1, np.int32),
    "BOOLEAN": ("value", 1, np.bool_), "FLOAT_VECTOR": ("vector", 3, np.float32),
    "FLOAT2": ("vector", 2, np.float32), "FLOAT_COLOR": ("color", 4, np.float32),
    "QUATERNION": ("value", 4, np.float32),
}


def _attribute(attribute: bpy.types.Attribute, digest: hashlib.blake2b) -> None:
    """A generic attribute's name, domain and values (types not listed: name and domain only)."""
    digest.update(f"{attribute.name}:{attribute.domain}:{attribute.data_type}".encode())
    field = _ATTRIBUTE_FIELDS.get(attribute.data_type)
    if field is None:
        return
    attr, width, dtype = field
    # Every subtype of Attribute has ``data``; the stubs give it to none.
    items = attribute.data  # type: ignore[attr-defined]
    values = np.empty(len(items) * width, dtype=dtype)
    items.foreach_get(attr, values)
    digest.update(values.tobytes())


def _keys(obj: bpy.types.Object, digest: hashlib.blake2b) -> None:
    """The keys animating an object (its matrix now would change with the frame)."""
    for fc in compat.object_fcurves(obj):
        digest.update(f"{fc.data_path}[{fc.array_index}]{fc.mute}".encode())
        for attr in ("co", "handle_left", "handle_right"):
            _floats(fc.keyframe_points, attr, 2, digest)


# ---------------------------------------------------------------------------- handlers and timer


@persistent
def _on_depsgraph_update(scene: bpy.types.Scene, depsgraph: bpy.types.Depsgraph) -> None:
    """Schedule a tick for the view layer that changed; write nothing here."""
    if not STATE.on or STATE.baking:
        return
    try:
        if depsgraph.view_layer is not None:
            _schedule(_where(scene, depsgraph.view_layer))
    except Exception:  # noqa: BLE001, S110 -- a handler must never raise (it would print at every update)
        pass


@persistent
def _on_undo_redo(*_args: object) -> None:
    """After undo or redo: bake the object watched next in each view layer once more, if
    its keys are a bake's (see the module's "Undo")."""
    try:
        wheres = set(STATE.watches)
        wm = bpy.context.window_manager
        for window in wm.windows if wm is not None else ():
            wheres.add(_where(window.scene, window.view_layer))
        for where in wheres:
            STATE.force.add(where)
            _schedule(where)
    except Exception:  # noqa: BLE001, S110 -- as above
        pass


@persistent
def _on_load(*_args: object) -> None:
    """A file was opened (or the factory settings read): the preview is off."""
    set_live_preview(False)


def _schedule(where: Where) -> None:
    STATE.pending.add(where)
    if not bpy.app.timers.is_registered(_on_timer):
        bpy.app.timers.register(_on_timer, first_interval=0.0)


def _on_timer() -> None:
    """Tick every view layer that changed since the last tick (one shot)."""
    pending, STATE.pending = STATE.pending, set()
    try:
        _tick_windows(pending)
    except Exception:  # noqa: BLE001, S110 -- a timer that raises is printed and unregistered; stay quiet
        pass


def _on_poll() -> float:
    """Tick the view layer of every window, every :data:`POLL` seconds or so.

    Changing a setting that Pathglide defines (``object.pathglide``) does not make
    Blender evaluate the depsgraph (measured on 4.5: no ``depsgraph_update_post`` after
    such a change from Python), so the update handler alone would miss most settings;
    an idle tick costs microseconds (see ``make bench``).  The interval grows with the
    tick's own cost (a track re-read from its file at each tick), so the preview never
    takes more than about 5 % of the time.
    """
    started = time.perf_counter()
    try:
        _tick_windows(None)
    except Exception:  # noqa: BLE001, S110 -- as above; and keep polling
        pass
    return max(POLL, 20.0 * (time.perf_counter() - started))


def _tick_windows(only: set[Where] | None) -> None:
    """Tick each (scene, view layer) a window shows -- with ``only``, those of them in it --
    in a context of that window, so the bake has what an operator would."""
    _drop_removed_scenes()
    wm = bpy.context.window_manager
    seen: set[Where] = set()
    for window in wm.windows if wm is not None else ():
        scene, view_layer = window.scene, window.view_layer
        where = _where(scene, view_layer)
        if where in seen or (only is not None and where not in only):
            continue
        seen.add(where)
        with bpy.context.temp_override(window=window):
            preview_tick(scene, view_layer)
    # A view layer no window shows (a script's): tick it as it is.
    for scene in bpy.data.scenes:
        for view_layer in scene.view_layers:
            where = _where(scene, view_layer)
            if only is not None and where in only and where not in seen:
                preview_tick(scene, view_layer)


def _add_handler(handlers: list[Any], function: Any) -> None:
    if function not in handlers:
        handlers.append(function)


def _remove(handlers: list[Any], function: Any) -> None:
    while function in handlers:
        handlers.remove(function)


def _remove_update_handlers() -> None:
    _remove(bpy.app.handlers.depsgraph_update_post, _on_depsgraph_update)
    _remove(bpy.app.handlers.undo_post, _on_undo_redo)
    _remove(bpy.app.handlers.redo_post, _on_undo_redo)
    for timer in (_on_timer, _on_poll):
        if bpy.app.timers.is_registered(timer):
            bpy.app.timers.unregister(timer)


def handlers_installed() -> list[str]:
    """The names of the handler lists holding one of the preview's functions (for tests and checks)."""
    lists: dict[str, tuple[list[Any], Any]] = {
        "depsgraph_update_post": (bpy.app.handlers.depsgraph_update_post, _on_depsgraph_update),
        "undo_post": (bpy.app.handlers.undo_post, _on_undo_redo),
        "redo_post": (bpy.app.handlers.redo_post, _on_undo_redo),
        "load_post": (bpy.app.handlers.load_post, _on_load),
    }
    names = [name for name, (handlers, function) in lists.items() if function in handlers]
    timers = {"timer": _on_timer, "poll": _on_poll}
    return names + [name for name, timer in timers.items() if bpy.app.timers.is_registered(timer)]


def register() -> None:
    """Add the switch (``WindowManager.pathglide_live_preview``) and the file-load handler."""
    bpy.types.WindowManager.pathglide_live_preview = BoolProperty(  # type: ignore[attr-defined,func-returns-value]
        name="Live Preview",
        description=(
            "While on, a change of the active object's Pathglide settings, of its path or of its look-at and up "
            "objects bakes it again at once (as the Bake button would, for that object alone). Not saved in the "
            "file: opening a file turns it off"
        ),
        get=_get_switch,
        set=_set_switch,
    )
    _add_handler(bpy.app.handlers.load_post, _on_load)


def unregister() -> None:
    """Turn the preview off and remove every handler, the timer and the switch."""
    set_live_preview(False)
    _remove_update_handlers()
    _remove(bpy.app.handlers.load_post, _on_load)
    del bpy.types.WindowManager.pathglide_live_preview  # type: ignore[attr-defined]
