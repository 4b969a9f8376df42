"""A pose bone as a follower: its world motion to its own channels (``matrix_basis``).

Blender evaluates a pose bone (``BKE_pose_where_is_bone`` in ``armature.cc``) as, in
column-vector form (``@`` as in ``mathutils``)::

    chan  = T(location) @ R(rotation) @ S(scale)          # no T for a connected bone
    pose  = rotscale @ chan, its translation replaced by loc @ chan's translation,
            then its axis k scaled by post_scale[k]
    world = armature.matrix_world @ pose                  # pose_bone.matrix is `pose`

``rotscale``, ``loc`` (4×4) and ``post_scale`` (3,) are the *parent transform*
(``BKE_bone_parent_transform_calc_from_matrices``): they depend on the bone's rest
matrix, its parent's rest and (evaluated) pose matrices, and the bone's inheritance
flags, never on the bone's own channels.  With ``offs = parent_rest⁻¹ @ rest`` (the
bone's rest matrix in its parent's, ``BKE_bone_offset_matrix_get``):

* a root bone: ``rotscale = rest``; ``loc = rest``, or only its translation (the head)
  without Local Location;
* inherit rotation and Full scale: ``rotscale = loc = parent_pose @ offs``;
* otherwise ``rotscale = M @ offs`` with ``M`` the parent's pose matrix (inherit
  rotation) or rest matrix (no inherit rotation) treated by the scale mode -- None:
  orthonormalised (pose) or kept (rest); Full (no rotation): the rest scaled by the pose's
  axis lengths; Average: times the cube root of the pose's volume change; Fix Shear and
  Aligned: as Blender's ``orthogonalize_m4_stable`` and ``mat4_to_size_fix_shear``;
  None (Legacy): the pose's axes normalised -- and ``loc = parent_pose @ offs``;
* without Local Location, ``loc`` keeps the parent pose's 3×3 part and moves its origin
  to ``parent_pose @ offs``'s: the location is in the parent's pose axes.

So the channels follow from a desired world matrix by undoing each step:
``pose = armature_world⁻¹ @ world``, ``location = loc⁻¹ @ pose's translation`` and
``R = nearest rotation of (armature_world @ rotscale)⁻¹ @ Q``, with ``Q`` the desired world
orientation.  The bone keeps its scale (a follower's scale is the user's): ``R`` does
not depend on it, and the world axes are ``Q``'s axes scaled by whatever the parents, the
armature object and the bone's own scale give.  When that scaling is uneven (a sheared
or unevenly scaled parent space) no rotation keeps the world axes exactly along ``Q``:
the nearest rotation is used and :attr:`BoneMotion.skewed` says so.

Using this from the bake
------------------------
Per bone, once: ``rest = BoneRest(...)`` (``addon/scene/bones.py``'s ``bone_rest``
reads it from a pose bone: ``matrix_local``, the parent's ``matrix_local``, the flags).
Per bake, with everything sampled at the same F frames (one frame loop: the armature's
``matrix_world`` and the parent's ``pose_bone.matrix``)::

    world = world_matrices(sampled.positions, sampled.rotations)  # a core Motion -> (F, 4, 4)
    bone_motion = basis_from_world(rest, world, armature_world, parent_pose, scale)
    bone_motion.locations            # (F, 3) -> pose.bones["NAME"].location (if .uses_location)
    data_name, values = bone_motion.rotation_channels(mode)  # mode: the bone's rotation_mode;
                                     # "rotation_quaternion" (F, 4) or "rotation_euler" (F, 3)
    bone_motion.skewed               # warn: the parent space is sheared / unevenly scaled

Inputs: ``world`` (F, 4, 4), the desired world matrices (their translation and the
nearest rotation of their 3×3 part are used; any scale in them is ignored);
``armature_world`` (4, 4) or (F, 4, 4); ``parent_pose`` (F, 4, 4) or (4, 4) in armature
space, ``None`` for a root bone; ``scale`` (3,) or (F, 3), the bone's own scale (only
``BoneMotion.basis`` uses it).  A connected bone writes no location (``uses_location``
is False) and is refused (:class:`BoneError` naming ``use_connect``) unless the desired
positions are where its head already is.  Errors are :class:`BoneError` (a
:class:`~..errors.PathglideError`) naming the bone and the flag or argument at fault,
with what to do; bad arrays are :class:`~..errors.InvalidParameterError` naming the
argument.  Outside the model: constraints and IK moving the bone, and an armature in Rest
Position (``addon/scene/bones.py``'s ``check_followable`` refuses them), Axis Angle
rotation (:meth:`BoneMotion.rotation_channels` refuses it: bake quaternion or an Euler
order), and the cyclic offset of NLA stride bones on root bones (not read).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import real_array, real_number
from ..errors import InvalidParameterError, PathglideError
from ..rotations.matrices import (
    EULER_ORDERS,
    euler_continuous,
    euler_from_matrix,
    hemisphere_continuous,
    nearest_rotations,
    quaternion_from_matrix,
)

Array = NDArray[np.float64]

#: ``Bone.inherit_scale`` values, as Blender names them.
INHERIT_SCALE_MODES = ("FULL", "FIX_SHEAR", "ALIGNED", "AVERAGE", "NONE", "NONE_LEGACY")

#: Rotation modes whose channels :meth:`BoneMotion.rotation_channels` gives.
ROTATION_MODES = ("QUATERNION", *EULER_ORDERS)

#: Blender's single-precision epsilon, used where it decides a branch
#: (``orthogonalize_m4_stable`` skips near-degenerate shear).
_FLT_EPSILON = float(np.finfo(np.float32).eps)

#: Blender's ``normalize_v3`` treats squared lengths at or below this as zero.
_ZERO_LENGTH_SQ = 1e-35

#: World axes within this (normalised, per component) of the desired ones: not skewed.
_SKEW = 1e-6


class BoneError(PathglideError, ValueError):
    """A bone cannot follow a world motion exactly as asked; ``parameter`` is the flag
    or argument at fault (``use_connect``, ``inherit_scale``, ``rotation_mode``, ...)."""


@dataclasses.dataclass(frozen=True)
class BoneRest:
    """What Blender's pose evaluation needs of a bone besides its parent's pose.

    Attributes
    ----------
    name : str
        The bone's name (for messages).
    matrix_local : ndarray, shape (4, 4)
        ``Bone.matrix_local``: the rest matrix in armature space (head, roll included).
    parent_matrix_local : ndarray, shape (4, 4), or None
        The parent bone's ``matrix_local``; ``None`` for a root bone.
    use_connect : bool
        ``Bone.use_connect``: the head sits on the parent's tail and the location
        channels are ignored.
    use_inherit_rotation : bool
        ``Bone.use_inherit_rotation``.
    inherit_scale : str
        ``Bone.inherit_scale``, one of :data:`INHERIT_SCALE_MODES`.
    use_local_location : bool
        ``Bone.use_local_location``.
    """

    name: str
    matrix_local: Array
    parent_matrix_local: Array | None = None
    use_connect: bool = False
    use_inherit_rotation: bool = True
    inherit_scale: str = "FULL"
    use_local_location: bool = True

    def __post_init__(self) -> None:
        if not isinstance(self.name, str):
            raise InvalidParameterError(f"`name` must be the bone's name (a str), got {self.name!r}.", "name")
        object.__setattr__(self, "matrix_local", _affine(self.matrix_local, "matrix_local", (4, 4)))
        if self.parent_matrix_local is not None:
            parent = _affine(self.parent_matrix_local, "parent_matrix_local", (4, 4))
            _invertible(parent, f"The rest matrix of the parent of bone {self.name!r}", "parent_matrix_local")
            object.__setattr__(self, "parent_matrix_local", parent)
        for flag in ("use_connect", "use_inherit_rotation", "use_local_location"):
            value = getattr(self, flag)
            if not isinstance(value, (bool, np.bool_)):
                raise InvalidParameterError(f"`{flag}` must be True or False, got {value!r}.", flag)
            object.__setattr__(self, flag, bool(value))
        if self.inherit_scale not in INHERIT_SCALE_MODES:
            raise BoneError(
                f"Bone {self.name!r} has inherit_scale {self.inherit_scale!r}, which Pathglide does not know "
                f"(it knows {', '.join(INHERIT_SCALE_MODES)}); set the bone's Inherit Scale to one of them.",
                "inherit_scale",
            )

    @property
    def offset(self) -> Array:
        """The rest matrix in the parent's rest space, ``parent_rest⁻¹ @ rest``, (4, 4)
        (Blender's ``BKE_bone_offset_matrix_get``); ``matrix_local`` for a root bone."""
        if self.parent_matrix_local is None:
            return self.matrix_local
        return np.linalg.inv(self.parent_matrix_local) @ self.matrix_local


@dataclasses.dataclass(frozen=True)
class ParentTransform:
    """What the parent does to a bone's channels at each frame (see the module text).

    Attributes
    ----------
    rotscale : ndarray, shape (F, 4, 4)
        Applied to the channels' rotation and scale.
    loc : ndarray, shape (F, 4, 4)
        Applied to the location, as a point.
    post_scale : ndarray, shape (F, 3)
        Scales the result's axes (1 except with Aligned inherit scale).
    """

    rotscale: Array
    loc: Array
    post_scale: Array


@dataclasses.dataclass(frozen=True)
class BoneMotion:
    """A bone's channels at each frame.

    Attributes
    ----------
    name : str
        The bone's name.
    basis : ndarray, shape (F, 4, 4)
        ``pose_bone.matrix_basis``: ``T(location) @ R @ S(scale)`` (no translation for a
        connected bone).
    locations : ndarray, shape (F, 3)
        ``location`` channel values, scene units (zeros for a connected bone).
    rotations : ndarray, shape (F, 3, 3)
        Rotation channels as matrices (see :meth:`rotation_channels`).
    scale : ndarray, shape (F, 3)
        The bone's own scale, kept.
    uses_location : bool
        False for a connected bone: Blender ignores its location, so none is written.
    skewed : bool
        The parent space (armature object and parents) is sheared or unevenly scaled, so
        the world axes are only close to the desired orientation (the nearest rotation).
    """

    name: str
    basis: Array
    locations: Array
    rotations: Array
    scale: Array
    uses_location: bool
    skewed: bool

    def rotation_channels(self, mode: str) -> tuple[str, Array]:
        """The rotation channel values for a rotation mode.

        Parameters
        ----------
        mode : str
            The bone's ``rotation_mode``: ``"QUATERNION"`` or an Euler order
            (``"XYZ"`` ...).

        Returns
        -------
        data_name : str
            ``"rotation_quaternion"`` or ``"rotation_euler"``.
        values : ndarray, shape (F, 4) or (F, 3)
            Quaternions (w, x, y, z) in one hemisphere from frame to frame, or Euler angles
            (x, y, z, radians) continuous from frame to frame.

        Raises
        ------
        BoneError
            ``"AXIS_ANGLE"`` or another mode (naming ``rotation_mode``).
        """
        if mode == "QUATERNION":
            return "rotation_quaternion", hemisphere_continuous(quaternion_from_matrix(self.rotations))
        if mode in EULER_ORDERS:
            return "rotation_euler", euler_continuous(euler_from_matrix(self.rotations, mode), mode)
        if mode == "AXIS_ANGLE":
            raise BoneError(
                f"Bone {self.name!r} uses Axis Angle rotation; Pathglide bakes quaternion or Euler rotation channels. "
                "Set the bone's rotation mode to Quaternion or an Euler order first.",
                "rotation_mode",
            )
        raise BoneError(
            f"`rotation_mode` of bone {self.name!r} must be one of {', '.join(ROTATION_MODES)}, got {mode!r}.",
            "rotation_mode",
        )


# ---------------------------------------------------------------------------- checks
def _affine(value: ArrayLike, name: str, trailing: tuple[int, int]) -> Array:
    return real_array(value, name, trailing, f"({trailing[0]}, {trailing[1]})", ndim=2)


def _frames_of(value: ArrayLike, name: str, count: int | None) -> Array:
    """(4, 4) or (F, 4, 4) as (F, 4, 4) (F taken from ``count``)."""
    m = real_array(value, name, (4, 4), "(4, 4) or (F, 4, 4)")
    if m.ndim == 2:
        return np.broadcast_to(m, (count if count is not None else 1, 4, 4))
    if m.ndim != 3 or (count is not None and len(m) != count):
        want = f"({count}, 4, 4) or (4, 4)" if count is not None else "(F, 4, 4)"
        raise InvalidParameterError(f"`{name}` must have shape {want}, got {m.shape}.", name)
    return m


def _invertible(m: Array, what: str, name: str) -> None:
    """Refuse 3×3 parts that have no inverse (a zero scale), naming the first frame."""
    lin = m[..., :3, :3]
    det = np.linalg.det(lin)
    size = np.abs(lin).max(axis=(-2, -1)) if lin.size else np.zeros(det.shape)
    bad = ~(np.abs(det) > 1e-12 * size**3)
    if np.any(bad):
        at = f" at frame index {int(np.flatnonzero(bad)[0])}" if bad.ndim else ""
        raise BoneError(f"{what} is scaled to zero{at}; nothing can be undone through it. Give it a non-zero scale.", name)


# ---------------------------------------------------------------------------- Blender's matrix helpers
def _lengths(v: Array) -> Array:
    return np.sqrt(np.einsum("...i,...i->...", v, v))


def _normalised(v: Array) -> tuple[Array, Array]:
    """Unit vectors and lengths (zero vectors stay zero, length 0: ``normalize_v3``)."""
    sq = np.einsum("...i,...i->...", v, v)
    ok = sq > _ZERO_LENGTH_SQ
    length = np.where(ok, np.sqrt(np.where(ok, sq, 1.0)), 0.0)
    return np.where(ok[..., None], v / np.where(ok, length, 1.0)[..., None], 0.0), length


def _axis_lengths(m: Array) -> Array:
    """Lengths of the three axes (columns of the 3×3 part), shape (..., 3) (``mat4_to_size``)."""
    return _lengths(np.swapaxes(m[..., :3, :3], -1, -2))


def _scale_axes(m: Array, scale: Array) -> Array:
    """``m`` with axis k of its 3×3 part times ``scale[..., k]`` (``rescale_m4``)."""
    out = m.copy()
    out[..., :3, :3] *= scale[..., None, :]
    return out


def _sizes_fix_shear(m: Array) -> Array:
    """Axis lengths rescaled to the volume change, shape (..., 3) (``mat4_to_size_fix_shear``)."""
    size = _axis_lengths(m)
    volume = np.prod(size, axis=-1)
    det = np.linalg.det(m[..., :3, :3])
    ok = volume != 0.0
    factor = np.cbrt(np.abs(det) / np.where(ok, volume, 1.0))
    return np.where(ok[..., None], size * factor[..., None], size)


def _orthogonalize_y(m: Array, normalize: bool) -> Array:
    """Blender's ``orthogonalize_m4_stable(m, 1, normalize)`` on stacks, shape (..., 4, 4).

    Y is kept; X and Z are projected off Y (which keeps the determinant), then turned
    symmetrically towards each other until orthogonal, their lengths rescaled by
    ``sqrt(sin(angle))`` to keep the area (or normalised).  A shear whose cosine is at most
    1e-4, or a degenerate one, is left as it is, as Blender does.
    """
    out = np.array(m, dtype=np.float64, copy=True)
    y, x, z = out[..., :3, 1], out[..., :3, 0], out[..., :3, 2]
    len_sq_y = np.einsum("...i,...i->...", y, y)
    has_y = len_sq_y > 0.0
    safe = np.where(has_y, len_sq_y, 1.0)[..., None]
    x = np.where(has_y[..., None], x - y * (np.einsum("...i,...i->...", x, y)[..., None] / safe), x)
    z = np.where(has_y[..., None], z - y * (np.einsum("...i,...i->...", z, y)[..., None] / safe), z)
    if normalize:
        y = np.where(has_y[..., None], y / np.sqrt(safe), y)
    nx, len_x = _normalised(x)
    nz, len_z = _normalised(z)
    cos = np.einsum("...i,...i->...", nx, nz)
    fix = (np.abs(cos) > 1e-4) & (np.abs(cos) < 1.0 - _FLT_EPSILON)
    if np.any(fix):
        angle = np.arccos(np.clip(cos, -1.0, 1.0))
        target = angle + (math.pi / 2 - angle) / 2
        nx2 = nx - nz * cos[..., None]
        nx2_len = _lengths(nx2)
        nx2 = nx2 * (np.sin(target) / np.where(nx2_len > 0, nx2_len, 1.0))[..., None] + nz * np.cos(target)[..., None]
        nz2, _ = _normalised(np.cross(np.cross(nx2, nz), nx2))
        f = fix[..., None]
        nx, nz = np.where(f, nx2, nx), np.where(f, nz2, nz)
        if not normalize:
            keep = np.sqrt(np.sin(angle))
            x = np.where(f, nx2 * (len_x * keep)[..., None], x)
            z = np.where(f, nz2 * (len_z * keep)[..., None], z)
    if normalize:
        x, z = nx, nz
    out[..., :3, 0], out[..., :3, 1], out[..., :3, 2] = x, y, z
    return out


# ---------------------------------------------------------------------------- the parent transform
def parent_transform(bone: BoneRest, parent_pose: ArrayLike | None = None, frames: int | None = None) -> ParentTransform:
    """The parent transform of ``bone`` at each frame (Blender's
    ``BKE_bone_parent_transform_calc_from_matrices``).

    Parameters
    ----------
    bone : BoneRest
    parent_pose : array_like, shape (F, 4, 4) or (4, 4), optional
        The parent's ``pose_bone.matrix`` (armature space, after its constraints) at each
        frame; required for a bone with a parent, ``None`` for a root bone.
    frames : int, optional
        F, when ``parent_pose`` is a single matrix or ``None`` (default 1).

    Returns
    -------
    ParentTransform
        ``rotscale`` and ``loc`` of shape (F, 4, 4), ``post_scale`` (F, 3).
    """
    if not isinstance(bone, BoneRest):
        raise InvalidParameterError(f"`bone` must be a BoneRest, got {type(bone).__name__}.", "bone")
    if bone.parent_matrix_local is None:
        if parent_pose is not None:
            raise InvalidParameterError(
                f"Bone {bone.name!r} has no parent (no parent_matrix_local) but `parent_pose` was given.", "parent_pose"
            )
        n = frames if frames is not None else 1
        rest = np.broadcast_to(bone.matrix_local, (n, 4, 4))
        loc = rest
        if not bone.use_local_location:
            loc = np.broadcast_to(np.eye(4), (n, 4, 4)).copy()
            loc[:, :3, 3] = bone.matrix_local[:3, 3]
        return ParentTransform(rest.copy(), np.array(loc), np.ones((n, 3)))
    if parent_pose is None:
        raise InvalidParameterError(
            f"Bone {bone.name!r} has a parent: `parent_pose` (its pose matrices) is required.", "parent_pose"
        )
    pose = _frames_of(parent_pose, "parent_pose", frames)
    _invertible(pose, f"The pose of the parent of bone {bone.name!r}", "parent_pose")
    n = len(pose)
    offs = bone.offset
    rest = np.broadcast_to(bone.parent_matrix_local, (n, 4, 4))
    mode = bone.inherit_scale
    post = np.ones((n, 3))
    full = bone.use_inherit_rotation and mode == "FULL"
    if full:
        rotscale = pose @ offs
    else:
        if bone.use_inherit_rotation:
            if mode in ("NONE", "AVERAGE"):
                m = _orthogonalize_y(pose, normalize=True)
            elif mode == "ALIGNED":
                m = _orthogonalize_y(pose, normalize=False)
                post = _axis_lengths(m)
                m = _scale_axes(m, np.where(post != 0.0, 1.0 / np.where(post != 0.0, post, 1.0), 1.0))
            elif mode == "NONE_LEGACY":
                lengths = _axis_lengths(pose)
                m = _scale_axes(pose, np.where(lengths > 0.0, 1.0 / np.where(lengths > 0.0, lengths, 1.0), 1.0))
            else:  # FIX_SHEAR keeps the pose's scale and shear here
                m = np.array(pose)
        else:
            m = np.array(rest)
            if mode == "FULL":
                m = _scale_axes(m, _axis_lengths(pose))
            elif mode == "FIX_SHEAR":
                m = _scale_axes(m, _sizes_fix_shear(pose))
            elif mode == "ALIGNED":
                post = _sizes_fix_shear(pose)
        if mode == "AVERAGE":
            m = m.copy()
            m[:, :3, :3] *= np.cbrt(np.abs(np.linalg.det(pose[:, :3, :3])))[:, None, None]
        rotscale = m @ offs
        if mode == "FIX_SHEAR":
            rotscale = _orthogonalize_y(rotscale, normalize=False)
    if not bone.use_local_location:
        loc = np.array(pose)
        loc[:, :3, 3] = pose[:, :3, :3] @ offs[:3, 3] + pose[:, :3, 3]
    elif not full:
        loc = pose @ offs
    else:
        loc = rotscale
    return ParentTransform(np.array(rotscale), np.array(loc), post)


# ---------------------------------------------------------------------------- forward and back
def world_matrices(positions: ArrayLike, rotations: ArrayLike) -> Array:
    """World matrices from a sampled motion's positions and rotations.

    Parameters
    ----------
    positions : array_like, shape (F, 3)
    rotations : array_like, shape (F, 3, 3)

    Returns
    -------
    ndarray, shape (F, 4, 4)
        ``[[R, p], [0, 1]]`` at each frame, for :func:`basis_from_world`.
    """
    p = real_array(positions, "positions", (3,), "(F, 3)", ndim=2)
    r = real_array(rotations, "rotations", (3, 3), "(F, 3, 3)", ndim=3)
    if len(p) != len(r):
        raise InvalidParameterError(
            f"`positions` and `rotations` must have one row per frame each, got {len(p)} and {len(r)}.", "rotations"
        )
    out = np.zeros((len(p), 4, 4))
    out[:, :3, :3] = r
    out[:, :3, 3] = p
    out[:, 3, 3] = 1.0
    return out


def pose_from_basis(bone: BoneRest, basis: ArrayLike, parent_pose: ArrayLike | None = None) -> Array:
    """The bone's pose matrices (``pose_bone.matrix``, armature space) for channel matrices.

    Blender's ``BKE_armature_mat_bone_to_pose`` before constraints; the translation of
    ``basis`` is ignored for a connected bone, as Blender does.

    Parameters
    ----------
    bone : BoneRest
    basis : array_like, shape (F, 4, 4)
        ``matrix_basis`` at each frame.
    parent_pose : array_like, shape (F, 4, 4) or (4, 4), optional
        As for :func:`parent_transform`.

    Returns
    -------
    ndarray, shape (F, 4, 4)
        Multiply by the armature's ``matrix_world`` for world matrices.
    """
    b = real_array(basis, "basis", (4, 4), "(F, 4, 4)", ndim=3)
    pt = parent_transform(bone, parent_pose, len(b))
    location = np.zeros((len(b), 3)) if bone.use_connect else b[:, :3, 3]
    out = pt.rotscale @ b
    out[:, :3, 3] = np.einsum("fij,fj->fi", pt.loc[:, :3, :3], location) + pt.loc[:, :3, 3]
    out[:, 3] = (0.0, 0.0, 0.0, 1.0)
    return _scale_axes(out, pt.post_scale)


def basis_from_world(
    bone: BoneRest,
    world: ArrayLike,
    armature_world: ArrayLike,
    parent_pose: ArrayLike | None = None,
    scale: ArrayLike = (1.0, 1.0, 1.0),
    tolerance: float = 1e-5,
) -> BoneMotion:
    """The bone's channels that make its world motion the desired one.

    Parameters
    ----------
    bone : BoneRest
    world : array_like, shape (F, 4, 4)
        Desired world matrices: the translation is the head's position, the nearest
        rotation of the 3×3 part the orientation (a scale in it is ignored: the bone
        keeps its own).
    armature_world : array_like, shape (4, 4) or (F, 4, 4)
        The armature object's ``matrix_world``.
    parent_pose : array_like, shape (F, 4, 4) or (4, 4), optional
        The parent bone's ``pose_bone.matrix`` at each frame; ``None`` for a root bone.
    scale : array_like, shape (3,) or (F, 3)
        The bone's own ``scale`` (kept; only :attr:`BoneMotion.basis` uses it).
    tolerance : float
        For a connected bone: how far (scene units, relative to the positions' size
        and at least 1 unit) a desired position may be from where its head is.

    Returns
    -------
    BoneMotion

    Raises
    ------
    BoneError
        A connected bone asked to move its head (naming ``use_connect``, the distance and
        the frame); an armature or parent scaled to zero.
    InvalidParameterError
        Arrays of the wrong shape or not finite, naming the argument.
    """
    target = real_array(world, "world", (4, 4), "(F, 4, 4)", ndim=3)
    n = len(target)
    arm = _frames_of(armature_world, "armature_world", n)
    _invertible(arm, "The armature object", "armature_world")
    s = real_array(scale, "scale", (3,), "(3,) or (F, 3)")
    if s.ndim > 2 or (s.ndim == 2 and len(s) != n):
        raise InvalidParameterError(f"`scale` must have shape (3,) or ({n}, 3), got {s.shape}.", "scale")
    s = np.broadcast_to(s, (n, 3))
    tol = real_number(tolerance, "tolerance")
    if not tol > 0:
        raise InvalidParameterError(f"`tolerance` must be a positive distance, got {tol!r}.", "tolerance")
    pt = parent_transform(bone, parent_pose, n)
    q = nearest_rotations(target[:, :3, :3], "world")
    # World from the channels' rotation: armature_world @ rotscale (post_scale only
    # lengthens the axes).
    to_world = arm[:, :3, :3] @ pt.rotscale[:, :3, :3]
    _invertible(to_world, f"The space of bone {bone.name!r} (armature object and parents)", "parent_pose")
    mirrored = np.linalg.det(to_world) < 0
    if np.any(mirrored):
        raise BoneError(
            f"The space of bone {bone.name!r} is mirrored at frame index {int(np.flatnonzero(mirrored)[0])} (a negative "
            "scale on the armature object or a parent bone), so no rotation of the bone can give the path's "
            "orientation. Make the scales positive (Apply Scale on the armature, or fix the parent's scale).",
            "armature_world",
        )
    rot = nearest_rotations(np.linalg.solve(to_world, q), "world")
    axes, _ = _normalised(np.swapaxes(to_world @ rot, -1, -2))
    skewed = bool(np.abs(np.swapaxes(axes, -1, -2) - q).max(initial=0.0) > _SKEW)
    # The head in armature space, then through the parent's location transform.
    head = np.linalg.solve(arm, np.concatenate([target[:, :3, 3], np.ones((n, 1))], axis=1)[..., None])[..., 0]
    if bone.use_connect:
        fixed = np.einsum("fij,fj->fi", arm[:, :3, :3], pt.loc[:, :3, 3]) + arm[:, :3, 3]
        miss = _lengths(fixed - target[:, :3, 3])
        size = max(1.0, float(np.abs(target[:, :3, 3]).max(initial=0.0)))
        if np.any(miss > tol * size):
            i = int(np.argmax(miss))
            raise BoneError(
                f"Bone {bone.name!r} is connected to its parent (use_connect): its head stays on the parent's tail, "
                f"{miss[i]:.4g} units from the desired position at frame index {i}, so it cannot follow the path. "
                "Turn off Connected in the bone's Relations, or make its parent follow instead.",
                "use_connect",
            )
        locations = np.zeros((n, 3))
    else:
        locations = np.linalg.solve(pt.loc[:, :3, :3], (head[:, :3] - pt.loc[:, :3, 3])[..., None])[..., 0]
    basis = np.zeros((n, 4, 4))
    basis[:, :3, :3] = rot * s[:, None, :]
    basis[:, :3, 3] = locations
    basis[:, 3, 3] = 1.0
    return BoneMotion(bone.name, basis, locations, rot, np.array(s), not bone.use_connect, skewed)
