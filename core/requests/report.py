"""The bake report: what happened to each object, as the API returns it and ``--report`` writes it.

``pathglide.bake`` returns a :class:`BakeReport` and ``pathglide.BakeError.report`` is
one too: read it by attribute (``report.objects[0].path_length``) or by key, as its
JSON (``report["objects"][0]["path_length"]``); :meth:`BakeReport.to_dict` gives the
JSON itself.

JSON form (one entry per object)::

    {
      "pathglide": "0.1.0", "blender": "4.5.17", "ok": true,
      "objects": [
        {"object": "Drone.001", "status": "baked", "path": "FlightPath", "spline": 0,
         "frame_start": 1, "frame_end": 250, "frames_written": 250, "step": 1,
         "keys_written": 250, "max_error_between_keys": 0.0, "max_angle_error_between_keys": 0.0,
         "path_length": 18.61248226, "max_speed_deviation": 3.1e-12,
         "orientation": "rmf:bank=1", "max_angular_velocity": 41.2,
         "max_angular_velocity_frame": 118,
         "warnings": [], "info": [], "error": null}
      ]
    }
"""

from __future__ import annotations

import dataclasses
from typing import Any, Literal

from ..messages import Message

Status = Literal["baked", "failed"]


class _ReadsAsItsJson:
    """Read a report by key, as its JSON form (``report["ok"]``), as well as by attribute."""

    def to_dict(self) -> dict[str, Any]:
        raise NotImplementedError

    def __getitem__(self, key: str) -> Any:
        if key not in self.keys():
            raise KeyError(key)
        return getattr(self, key)

    def keys(self) -> list[str]:
        """The keys of the JSON form."""
        return list(self.to_dict())

    def get(self, key: str, default: Any = None) -> Any:
        return self[key] if key in self.keys() else default


@dataclasses.dataclass
class ObjectReport(_ReadsAsItsJson):
    """Outcome for one object.

    Attributes
    ----------
    object : str
        The object's name.
    bone : str or None
        The pose bone baked (``object`` is its armature); ``None`` for the object itself.
    status : {"baked", "failed"}
    path : str or None
        Name of the curve followed.
    spline : int or None
    frame_start, frame_end : int or None
    frames_written : int
        Frames baked (0 when failed).
    step : int
        A key every ``step`` frames (and on the last).
    keys_written : int
        Keys written per channel.
    max_error_between_keys : float or None
        Largest distance between the keyed motion and the exact one, at the frames
        without keys (scene units of the object's own space; 0 with a key per frame).
    max_angle_error_between_keys : float or None
        Largest angle between the keyed rotation and the exact one there, degrees.
        With a key tolerance both are the largest errors of Blender's curves at every
        frame, half frame and eighth of a frame.
    key_tolerance, angle_tolerance : float or None
        The tolerances the keys were fitted within (scene units, degrees); ``None``
        without ``key_tolerance``.
    max_half_frame_error, max_half_frame_angle_error : float or None
        How far Blender's curves between the keys are from the exact motion at the
        half frames (where motion blur samples), scene units and degrees; ``None``
        where the motion is known only at frames (a moving parent, path or target).
    path_length : float or None
        Length of the followed path, scene units.
    max_speed_deviation : float or None
        Largest relative difference between the distance covered in a frame and the
        distance the timing asks for.
    timing : str or None
        The distance-time function baked, as text.
    orientation : str or None
        The orientation baked, as text.
    max_speed, mean_speed : float or None
        Fastest speed along the path and distance over time, scene units per second.
    max_bank_angle : float or None
        Largest bank angle, degrees (0 without banking).
    max_bank_angle_frame : int or None
        Its frame.
    max_angular_velocity : float or None
        Fastest turn of the object from one frame to the next, degrees per second:
        whether a camera move is comfortable to watch.
    max_angular_velocity_frame : int or None
        The frame at which that turn starts.
    fit_residual_max, fit_residual_rms : float or None
        A fitted path: largest and RMS distance of the recorded positions from it at
        their times, scene units.
    time_lapse : float or None
        A fitted path: recorded seconds per second of animation (1 plays the recording
        in real time, 10 ten times faster).
    segments : list of [int, int]
        The frame ranges of the object's segments after the bake (this one among them).
    replaced_segments : list of [int, int]
        The frame ranges of the segments this bake overlapped and replaced.
    blend_frames : int
        Frames blended into the segment before (``join="blend"``; 0: none).
    blend_max_shift : float or None
        How far the blend moved the location from this bake's own path, at most.
    warnings, info : list of str
    error : str or None
        Why the object was not baked.
    """

    object: str
    bone: str | None = None
    status: Status = "failed"
    path: str | None = None
    spline: int | None = None
    frame_start: int | None = None
    frame_end: int | None = None
    frames_written: int = 0
    step: int = 1
    keys_written: int = 0
    max_error_between_keys: float | None = None
    max_angle_error_between_keys: float | None = None
    key_tolerance: float | None = None
    angle_tolerance: float | None = None
    max_half_frame_error: float | None = None
    max_half_frame_angle_error: float | None = None
    path_length: float | None = None
    max_speed_deviation: float | None = None
    timing: str | None = None
    orientation: str | None = None
    max_speed: float | None = None
    mean_speed: float | None = None
    max_bank_angle: float | None = None
    max_bank_angle_frame: int | None = None
    max_angular_velocity: float | None = None
    max_angular_velocity_frame: int | None = None
    fit_residual_max: float | None = None
    fit_residual_rms: float | None = None
    time_lapse: float | None = None
    segments: list[list[int]] = dataclasses.field(default_factory=list)
    replaced_segments: list[list[int]] = dataclasses.field(default_factory=list)
    blend_frames: int = 0
    blend_max_shift: float | None = None
    warnings: list[str] = dataclasses.field(default_factory=list)
    info: list[str] = dataclasses.field(default_factory=list)
    error: str | None = None

    def add_messages(self, messages: list[Message]) -> None:
        for m in messages:
            target = self.warnings if m.level == "WARNING" else self.info
            if m.text not in target:
                target.append(m.text)

    @property
    def label(self) -> str:
        """``"Rig"``, or ``"Rig › Hand"`` for a bone: what messages name."""
        return f"{self.object} › {self.bone}" if self.bone else self.object

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)


@dataclasses.dataclass
class BakeReport(_ReadsAsItsJson):
    """Outcome of one bake call (one or many objects)."""

    objects: list[ObjectReport] = dataclasses.field(default_factory=list)
    pathglide: str = ""
    blender: str = ""

    @property
    def ok(self) -> bool:
        """True when every object was baked (and there was at least one)."""
        return bool(self.objects) and all(o.status == "baked" for o in self.objects)

    @property
    def failures(self) -> list[ObjectReport]:
        return [o for o in self.objects if o.status != "baked"]

    def to_dict(self) -> dict[str, Any]:
        return {
            "pathglide": self.pathglide,
            "blender": self.blender,
            "ok": self.ok,
            "objects": [o.to_dict() for o in self.objects],
        }
