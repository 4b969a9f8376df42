"""The one bake function, used by the operator, the command line and the Python API.

A bake runs in phases, each a module with its own types, so that bad input changes
nothing and each phase receives only values that are there:

1. **Resolve** (:mod:`.resolve`): names and glob patterns to :class:`~.resolve.Target`
   objects, each with its report.
2. **Plan** (:mod:`.plan`, reads only): check the object (:mod:`.checks`), read its
   path, decide its frames, orientation inputs and core spec: an
   :class:`~.plan.ObjectPlan`.  The only phase that reads the bake options.
3. **Sample** (:mod:`.sample`, reads only): parent spaces and moving inputs over the
   frames (:mod:`.animated`), the core's motion, the object's local channels
   (:mod:`.channels`), and the keys in their way: a :class:`~.sample.Sampled`.
4. **Write** (:mod:`.write`): for each sampled object, write all channels in bulk and
   record what was written (``object.pathglide.record``, see :mod:`.records`) so
   that a re-bake replaces exactly those keys and Clear Bake removes them.

With ``keep_going=False`` (operator, API) nothing is written unless every object
plans and samples cleanly; with ``keep_going=True`` (command line) the objects that
do are written and the others are reported.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import bpy

from ...core.requests.report import BakeReport
from ...core.version import __version__
from .. import compat
from ..scene.context import current_scene
from .plan import plan_all
from .resolve import BakeError, BakeRequest, resolve
from .sample import Sampled, sample_all
from .show_motion import show_segments, shown_message
from .write import write

#: ``progress(stage, done, total)``: stage is "plan", "sample" or "write", counts are objects.
Progress = Callable[[str, int, int], None]


def sample_requests(
    requests: Sequence[BakeRequest], scene: bpy.types.Scene, tell: Progress | None = None
) -> tuple[BakeReport, list[Sampled]]:
    """The first three phases of a bake (they read only): the report so far and what sampled.

    Show Motion uses it alone to find a baked camera's centre of interest again.
    """
    tell = tell or (lambda stage, done, total: None)
    # Scripts often move objects just before baking; matrix_world is only brought up
    # to date by an evaluation, so evaluate before reading anything.
    for view_layer in scene.view_layers:
        view_layer.update()
    report = BakeReport(pathglide=__version__, blender=compat.blender_version_string())
    reports, targets = resolve(requests, scene)
    report.objects.extend(reports)
    tell("plan", 0, len(targets))
    plans = plan_all(targets, scene)
    tell("sample", 0, len(plans))
    return report, sample_all(plans, scene)


def bake(
    requests: Sequence[BakeRequest],
    *,
    scene: bpy.types.Scene | None = None,
    keep_going: bool = False,
    progress: Progress | None = None,
) -> BakeReport:
    """Bake objects along paths; the operator, command line and Python API all call this.

    Parameters
    ----------
    requests : sequence of BakeRequest
    scene : bpy.types.Scene, optional
        Scene whose frame range is the default and whose frames are stepped for
        animated targets and parents; the context scene by default.
    keep_going : bool
        Write the objects that can be baked even when others fail.  Without it, a
        single failure means nothing is written and :class:`BakeError` is raised.
    progress : callable, optional
        Told how far the bake is (the command line's progress line on a terminal).

    Returns
    -------
    BakeReport

    Raises
    ------
    BakeError
        Without ``keep_going``, when any object cannot be baked (its report says why).
    """
    scene = scene or current_scene()
    tell = progress or (lambda stage, done, total: None)
    report, sampled = sample_requests(requests, scene, tell)
    failures = [o for o in report.objects if o.status != "baked" and o.error]
    if failures and not keep_going:
        raise BakeError("Nothing was baked: " + " ".join(o.error or "" for o in failures), report)
    measured: dict[tuple[object, ...], tuple[float, float]] = {}
    showing = []
    for done, s in enumerate(sampled):
        tell("write", done, len(sampled))
        shown = write(s, scene, measured)
        if shown is not None:
            showing.append((s.plan.report, shown))
    # Show Motion reads back what Blender plays: after every object is written, in one frame loop.
    helpers, why_not = show_segments([shown for _, shown in showing], scene)
    for i, ((entry, _), helper) in enumerate(zip(showing, helpers)):
        entry.add_messages([shown_message(helper) if helper is not None else why_not[i]])
    if sampled:
        # The scene shows the bake at the current frame: scripts (and the next tick of Live
        # Preview) read the baked objects where their new keys put them.
        for view_layer in scene.view_layers:
            view_layer.update()
    tell("write", len(sampled), len(sampled))
    return report
