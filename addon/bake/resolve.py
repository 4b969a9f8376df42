"""Resolve: from requests (objects, names, glob patterns) to the objects a bake targets.

The first phase of :func:`..bake`: it reads nothing but names.  Every object gets
its :class:`~...core.requests.report.ObjectReport` here, so the report lists the
objects in the order they were asked for, with the ones that could not be found.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import bpy

from ...core.errors import PathglideError
from ...core.requests.options import BakeOptions
from ...core.requests.report import BakeReport, ObjectReport
from ..scene.objects import resolve_objects


class BakeError(PathglideError):
    """A bake that did not happen; ``report`` says what failed for each object."""

    def __init__(self, message: str, report: BakeReport) -> None:
        super().__init__(message, "objects")
        self.report = report


@dataclasses.dataclass
class BakeRequest:
    """Objects to bake with one set of options.

    Attributes
    ----------
    objects : sequence of str or bpy.types.Object
        Objects, names, or glob patterns (``"Drone*"``) matched in the scene.
    options : BakeOptions
    where : str
        Where the request came from (a shot file entry), prefixed to its errors.
    place : (rank, count, lead), optional
        A place in a formation to keep (a segment baked again on its own).
    """

    objects: Sequence[str | bpy.types.Object]
    options: BakeOptions
    where: str = ""
    place: tuple[int, int, str] | None = None


@dataclasses.dataclass(frozen=True)
class Target:
    """One object to bake, with the options it was asked for.

    Attributes
    ----------
    obj : bpy.types.Object
    options : BakeOptions
        Read by the plan phase only (:mod:`.plan`); later phases carry it to
        :func:`~..settings.options.store_options` untouched.
    report : ObjectReport
        The object's entry in the bake report, filled in by every phase.
    prefix : str
        Where the request came from (``"shot.toml [[bake]] 2: "``), for messages.
    request : int
        Which request it came from: the objects of one request are one formation.
    place : (rank, count, lead), optional
        Its place in a formation, when the request gives it.
    """

    obj: bpy.types.Object
    options: BakeOptions
    report: ObjectReport
    prefix: str = ""
    request: int = 0
    place: tuple[int, int, str] | None = None

    @property
    def bone(self) -> str:
        """The pose bone baked (``options.bone``), ``""`` for the object itself."""
        return self.options.bone or ""

    @property
    def key(self) -> tuple[bpy.types.Object, str]:
        """What one bake moves: the object, or one of its bones (the object and each of
        its bones are baked apart, each into its own segments)."""
        return self.obj, self.bone

    def fail(self, message: str) -> None:
        """Mark the object failed; a later failure replaces an earlier message."""
        self.report.status = "failed"
        self.report.error = self.prefix + message


def resolve(requests: Sequence[BakeRequest], scene: bpy.types.Scene) -> tuple[list[ObjectReport], list[Target]]:
    """Every object the requests name, each once.

    Each name is resolved on its own, so one unknown name fails only itself; an
    object named twice in one request is baked once, and an object (or a bone of it)
    that an earlier request already bakes fails (two sets of options cannot both be its
    keys).  The object and each of its bones are separate targets.

    Returns
    -------
    reports : list of ObjectReport
        One per name that failed and per object, in the order asked for.
    targets : list of Target
        The objects to plan, in the same order; their reports are among ``reports``.
    """
    reports: list[ObjectReport] = []
    targets: list[Target] = []
    taken: set[tuple[bpy.types.Object, str]] = set()
    for number, req in enumerate(requests):
        prefix = f"{req.where}: " if req.where else ""
        in_request: set[bpy.types.Object] = set()
        for item in req.objects:
            try:
                objects = resolve_objects([item], scene)
            except PathglideError as exc:
                label = item if isinstance(item, str) else getattr(item, "name", repr(item))
                reports.append(ObjectReport(object=label, error=prefix + str(exc)))
                continue
            for obj in objects:
                if obj in in_request:
                    continue  # overlapping names or globs within one request
                in_request.add(obj)
                report = ObjectReport(object=obj.name, bone=req.options.bone)
                target = Target(obj, req.options, report, prefix, number, req.place)
                reports.append(target.report)
                if target.key in taken:
                    what = f"The bone {target.bone!r} of {obj.name!r}" if target.bone else repr(obj.name)
                    target.fail(f"{what} is already baked by an earlier entry of this bake.")
                    continue
                taken.add(target.key)
                targets.append(target)
    return reports, targets
