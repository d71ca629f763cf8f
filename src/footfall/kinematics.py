"""Forward kinematics over all frames at once.

Stage 2 of footfall. File axes and units; angles in degrees; arrays are
(frames, ...). Rotation channels compose intrinsically in the listed order
(``Zrotation Yrotation Xrotation`` is Rz @ Ry @ Rx, as scipy's "ZYX"); position
channels replace a joint's OFFSET. Column vectors: world = R_parent @ local + p_parent.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .bvh import Motion, Skeleton

_AXIS = {"X": 0, "Y": 1, "Z": 2}


def elementary_rotations(axis: str, degrees: np.ndarray) -> np.ndarray:
    """(frames, 3, 3) rotation matrices about one axis."""
    radians = np.deg2rad(degrees)
    c, s = np.cos(radians), np.sin(radians)
    out = np.zeros(radians.shape + (3, 3))
    i = _AXIS[axis]
    j, k = (i + 1) % 3, (i + 2) % 3
    out[..., i, i] = 1.0
    out[..., j, j] = c
    out[..., k, k] = c
    out[..., j, k] = -s
    out[..., k, j] = s
    return out


def local_rotations(skeleton: Skeleton, values: np.ndarray, joint: int) -> np.ndarray | None:
    """The joint's (frames, 3, 3) local rotation, or None when it has no rotation channel."""
    spec = skeleton.joints[joint]
    rotation = None
    for k, name in enumerate(spec.channels):
        if name.endswith("rotation"):
            step = elementary_rotations(name[0], values[:, spec.first_channel + k])
            rotation = step if rotation is None else rotation @ step
    return rotation


def local_translations(skeleton: Skeleton, values: np.ndarray, joint: int) -> np.ndarray:
    """(frames, 3) local translation: the OFFSET, with any position channel replacing its component."""
    spec = skeleton.joints[joint]
    translation = np.broadcast_to(spec.offset, (values.shape[0], 3))
    positioned = [(k, name) for k, name in enumerate(spec.channels) if name.endswith("position")]
    if positioned:
        translation = translation.copy()
        for k, name in positioned:
            translation[:, _AXIS[name[0]]] = values[:, spec.first_channel + k]
    return translation


@dataclass(frozen=True)
class Pose:
    """World positions of joints, with one joint's own translation left out."""

    positions: np.ndarray  # (frames, joints, 3), NaN for joints not evaluated
    carrier_parent_rotation: np.ndarray  # (frames, 3, 3): maps the carrier's local translation to world
    rotations: dict[int, np.ndarray]  # world rotations kept on request


def forward_kinematics(motion: Motion, carrier: int, joints: list[int] | None = None,
                       keep_rotations: tuple[int, ...] = ()) -> Pose:
    """World positions with ``carrier``'s local translation set to zero (its rotation kept).

    ``joints`` limits the work to those joints and their ancestors (default: all).
    A point below the carrier then sits at ``positions + carrier_parent_rotation @ t``
    for a carrier translation ``t``.
    """
    skeleton, values = motion.skeleton, motion.values
    n_frames, n_joints = values.shape[0], len(skeleton.joints)
    wanted = np.zeros(n_joints, bool)
    for j in (range(n_joints) if joints is None else joints):
        wanted[skeleton.ancestors(j)] = True
    parents = skeleton.parents
    last_use = np.full(n_joints, -1)
    for j in range(n_joints):
        if wanted[j] and parents[j] >= 0:
            last_use[parents[j]] = j
    positions = np.full((n_frames, n_joints, 3), np.nan)
    world_rotation: dict[int, np.ndarray | None] = {}  # None means identity
    kept: dict[int, np.ndarray] = {}
    carrier_parent_rotation = np.broadcast_to(np.eye(3), (n_frames, 3, 3))
    for j in range(n_joints):  # parents come before children in file order
        if not wanted[j]:
            continue
        parent = parents[j]
        translation = local_translations(skeleton, values, j)
        if j == carrier:
            translation = np.zeros((n_frames, 3))
        parent_rotation = world_rotation.get(parent) if parent >= 0 else None
        if j == carrier and parent_rotation is not None:
            carrier_parent_rotation = parent_rotation
        if parent < 0:
            positions[:, j] = translation
        elif parent_rotation is None:
            positions[:, j] = positions[:, parent] + translation
        else:
            positions[:, j] = positions[:, parent] + np.einsum("fij,fj->fi", parent_rotation, translation)
        local = local_rotations(skeleton, values, j)
        if local is None:
            rotation = parent_rotation
        elif parent_rotation is None:
            rotation = local
        else:
            rotation = parent_rotation @ local
        world_rotation[j] = rotation
        if j in keep_rotations:
            kept[j] = np.broadcast_to(np.eye(3), (n_frames, 3, 3)) if rotation is None else rotation
        if parent >= 0 and last_use[parent] == j and parent not in keep_rotations:
            world_rotation.pop(parent, None)  # free memory: no later joint needs it
    return Pose(positions=positions, carrier_parent_rotation=np.asarray(carrier_parent_rotation), rotations=kept)
