"""Forward kinematics over all frames at once.

Stage 2 of footfall. File axes and units; angles in degrees; arrays are
(frames, ...). Rotation channels compose intrinsically in the listed order
(``Zrotation Yrotation Xrotation`` is Rz @ Ry @ Rx, as scipy's "ZYX"); position
channels replace a joint's OFFSET. Column vectors: world = R_parent @ local + p_parent.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import os
import warnings

import numpy as np

from .bvh import Motion, Skeleton

_AXIS = {"X": 0, "Y": 1, "Z": 2}


# Rotations are kept component-major: a 3x3 list of per-frame vectors, or the exact scalars
# 0.0 and 1.0 where an elementary rotation has them, so products skip what cannot change.


def _elementary_entries(axis: str, degrees: np.ndarray) -> list[list]:
    radians = np.deg2rad(degrees)
    c, s = np.cos(radians), np.sin(radians)
    i = _AXIS[axis]
    j, k = (i + 1) % 3, (i + 2) % 3
    m: list[list] = [[0.0] * 3 for _ in range(3)]
    m[i][i] = 1.0
    m[j][j], m[k][k], m[j][k], m[k][j] = c, c, -s, s
    return m


def _product(a: list[list], b: list[list]) -> list[list]:
    out: list[list] = [[0.0] * 3 for _ in range(3)]
    for i in range(3):
        for j in range(3):
            total = None
            for k in range(3):
                x, y = a[i][k], b[k][j]
                if (isinstance(x, float) and x == 0.0) or (isinstance(y, float) and y == 0.0):
                    continue
                term = y if isinstance(x, float) and x == 1.0 else (x if isinstance(y, float) and y == 1.0 else x * y)
                total = term if total is None else total + term
            out[i][j] = 0.0 if total is None else total
    return out


def _apply(rotation: list[list] | None, vector: list) -> list:
    if rotation is None:
        return vector
    out = []
    for i in range(3):
        total = None
        for k in range(3):
            x, y = rotation[i][k], vector[k]
            if (isinstance(x, float) and x == 0.0) or (isinstance(y, float) and y == 0.0):
                continue
            term = y if isinstance(x, float) and x == 1.0 else x * y
            total = term if total is None else total + term
        out.append(0.0 if total is None else total)
    return out


def _stacked(rotation: list[list] | None, n_frames: int, out: np.ndarray | None = None) -> np.ndarray:
    out = np.empty((n_frames, 3, 3)) if out is None else out
    for i in range(3):
        for j in range(3):
            out[:, i, j] = (1.0 if i == j else 0.0) if rotation is None else rotation[i][j]
    return out


def _local_entries(skeleton: Skeleton, values: np.ndarray, joint: int) -> list[list] | None:
    spec = skeleton.joints[joint]
    rotation = None
    for k, name in enumerate(spec.channels):
        if name.endswith("rotation"):
            step = _elementary_entries(name[0], values[:, spec.first_channel + k])
            rotation = step if rotation is None else _product(rotation, step)
    return rotation


def _translation_entries(skeleton: Skeleton, values: np.ndarray, joint: int) -> list:
    spec = skeleton.joints[joint]
    vector = [float(v) for v in spec.offset]
    for k, name in enumerate(spec.channels):
        if name.endswith("position"):
            vector[_AXIS[name[0]]] = values[:, spec.first_channel + k]
    return vector


@dataclass(frozen=True)
class Pose:
    """World positions of joints, with one joint's own translation left out."""

    kept: dict[int, np.ndarray]  # joint -> (frames, 3) world position, for the joints kept
    carrier_parent_rotation: np.ndarray  # (frames, 3, 3): maps the carrier's local translation to world
    rotations: dict[int, np.ndarray]  # world rotations kept on request
    com: np.ndarray | None = None  # (frames, 3) mass-weighted segment midpoints, when segments were given

    def at(self, joint: int) -> np.ndarray:
        return self.kept[joint]

    def at_many(self, joints) -> np.ndarray:
        return np.stack([self.kept[j] for j in joints], axis=1)

    @property
    def positions(self) -> np.ndarray:
        """(frames, joints, 3) for every joint (NaN where not kept); for tests and small clips."""
        n_frames = next(iter(self.kept.values())).shape[0] if self.kept else 0
        out = np.full((n_frames, max(self.kept, default=-1) + 1, 3), np.nan)
        for joint, position in self.kept.items():
            out[:, joint] = position
        return out


PARALLEL_ABOVE = 20000  # frames: longer clips are split in two halves computed on two threads


def forward_kinematics(motion: Motion, carrier: int, joints: list[int] | None = None,
                       keep_rotations: tuple[int, ...] = (), keep_positions=None, segments=None) -> Pose:
    """World positions with ``carrier``'s local translation set to zero (its rotation kept).

    ``joints`` limits the work to those joints and their ancestors (default: all);
    ``keep_positions`` the joints whose positions are returned (default: all evaluated);
    ``segments``, (parent, child, mass) triples, makes it also return the centre of mass
    (the sum of mass * segment midpoint, in segment order).
    A point below the carrier then sits at ``positions + carrier_parent_rotation @ t``
    for a carrier translation ``t``. Frames are independent, so a long clip is computed in
    two halves on two threads (numpy releases the GIL): the same numbers, sooner.
    """
    n_frames = motion.values.shape[0]
    if n_frames <= PARALLEL_ABOVE or (os.cpu_count() or 1) < 2:
        return _forward_kinematics(motion, carrier, joints, keep_rotations, keep_positions, segments)
    from concurrent.futures import ThreadPoolExecutor

    half = n_frames // 2
    probe = _forward_kinematics(motion.with_values(motion.values[:1]), carrier, joints, keep_rotations,
                                keep_positions, segments)  # which arrays there will be
    kept = {j: np.empty((n_frames, 3)) for j in probe.kept}
    rotations = {j: np.empty((n_frames, 3, 3)) for j in probe.rotations}
    com = None if probe.com is None else np.zeros((n_frames, 3))
    identity = probe.carrier_parent_rotation.strides[0] == 0
    parent = np.broadcast_to(np.eye(3), (n_frames, 3, 3)) if identity else np.empty((n_frames, 3, 3))

    def run(rows: slice) -> None:
        _forward_kinematics(motion.with_values(motion.values[rows]), carrier, joints, keep_rotations, keep_positions,
                            segments, out=({j: a[rows] for j, a in kept.items()},
                                           {j: a[rows] for j, a in rotations.items()},
                                           None if com is None else com[rows], None if identity else parent[rows]))

    with ThreadPoolExecutor(max_workers=2) as pool:  # each half writes its rows: no copies to join
        list(pool.map(run, [slice(0, half), slice(half, n_frames)]))
    return Pose(kept=kept, carrier_parent_rotation=parent, rotations=rotations, com=com)


def _forward_kinematics(motion: Motion, carrier: int, joints: list[int] | None = None,
                        keep_rotations: tuple[int, ...] = (), keep_positions=None, segments=None,
                        out=None) -> Pose:
    """forward_kinematics on one thread; ``out`` = (positions, rotations, com, parent rotation)
    arrays to write the results into instead of new ones."""
    out_kept, out_rotations, out_com, out_parent = out or ({}, {}, None, None)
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
    keep = set(range(n_joints)) if keep_positions is None else set(keep_positions)
    kept_positions: dict[int, np.ndarray] = {}
    segment_of = {child: (parent, mass) for parent, child, mass in (segments or ())}
    com = (out_com if out_com is not None else np.zeros((n_frames, 3))) if segments else None
    if segments:
        order = [child for _, child, _ in segments]
        if order != sorted(order):
            raise ValueError("segments must be listed in file order of their child joints")
        for parent, child, _ in segments:
            wanted[skeleton.ancestors(child)] = True
        last_use = np.full(n_joints, -1)
        for j in range(n_joints):
            if wanted[j] and parents[j] >= 0:
                last_use[parents[j]] = j
    world_rotation: dict[int, list | None] = {}  # None means identity
    world_position: dict[int, list] = {}
    kept: dict[int, np.ndarray] = {}
    carrier_parent_rotation = None
    zero = [0.0, 0.0, 0.0]
    for j in range(n_joints):  # parents come before children in file order
        if not wanted[j]:
            continue
        parent = parents[j]
        translation = zero if j == carrier else _translation_entries(skeleton, values, j)
        parent_rotation = world_rotation.get(parent) if parent >= 0 else None
        if j == carrier:
            carrier_parent_rotation = parent_rotation
        if parent < 0:
            position = translation
        else:
            moved = _apply(parent_rotation, translation)
            position = [p + q for p, q in zip(world_position[parent], moved)]
        world_position[j] = position
        if j in keep:
            stacked = out_kept[j] if j in out_kept else np.empty((n_frames, 3))
            for axis in range(3):
                stacked[:, axis] = position[axis]
            kept_positions[j] = stacked
        if j in segment_of:  # com += mass * 0.5 * (parent + child), in segment order
            parent_of_segment, mass = segment_of[j]
            for axis in range(3):
                com[:, axis] += mass * 0.5 * (world_position[parent_of_segment][axis] + position[axis])
        local = _local_entries(skeleton, values, j)
        if local is None:
            rotation = parent_rotation
        elif parent_rotation is None:
            rotation = local
        else:
            rotation = _product(parent_rotation, local)
        world_rotation[j] = rotation
        if j in keep_rotations:
            kept[j] = _stacked(rotation, n_frames, out_rotations.get(j))
        if parent >= 0 and last_use[parent] == j:
            world_rotation.pop(parent, None)  # free memory: no later joint needs it
            world_position.pop(parent, None)
    parent_rotation = (np.broadcast_to(np.eye(3), (n_frames, 3, 3)) if carrier_parent_rotation is None
                       else _stacked(carrier_parent_rotation, n_frames, out_parent))
    return Pose(kept=kept_positions, carrier_parent_rotation=parent_rotation, rotations=kept, com=com)


SPIN_CHUNK_FRAMES = 20000  # frames whose segment positions angular_momentum holds at once


def angular_momentum(motion: Motion, carrier: int, segments, frame_time: float, axes: np.ndarray) -> np.ndarray:
    """(frames, 3) the body's angular momentum about its centre of mass per unit of its mass:
    each segment a point mass at its midpoint (``segments``: (parent, child, mass), as
    forward_kinematics takes them), sum of m (r - c) x (v - v_c) over the total mass, which is
    sum m r x v / M - c x v_c (velocities by central differences, np.gradient). Positions are
    turned by ``axes`` (3x3: file axes and units to the frame wanted, e.g. canonical metres) first.
    The carrier's own translation moves every point alike and leaves it unchanged, so the pose
    alone gives it. Computed SPIN_CHUNK_FRAMES at a time, one frame of overlap either side."""
    n_frames = motion.n_frames
    joints = sorted({j for parent, child, _ in segments for j in (parent, child)})
    masses = np.array([m for _, _, m in segments], float)
    total = float(masses.sum())
    out = np.zeros((n_frames, 3))
    if n_frames < 2 or not len(segments) or not total > 0:
        return out
    for start in range(0, n_frames, SPIN_CHUNK_FRAMES):
        stop = min(n_frames, start + SPIN_CHUNK_FRAMES)
        lo, hi = max(0, start - 1), min(n_frames, stop + 1)
        pose = forward_kinematics(motion.with_values(motion.values[lo:hi]), carrier, joints=joints,
                                  keep_positions=joints)
        moment, com, com_velocity = (np.zeros((hi - lo, 3)) for _ in range(3))
        for (parent, child, mass) in segments:
            middle = 0.5 * (pose.kept[parent] + pose.kept[child]) @ axes.T
            velocity = np.gradient(middle, frame_time, axis=0)
            moment += mass * np.cross(middle, velocity)
            com += mass * middle
            com_velocity += mass * velocity
        spin = moment / total - np.cross(com / total, com_velocity / total)
        out[start:stop] = spin[start - lo:start - lo + (stop - start)]
    return out


def world_positions(motion: Motion, joints: list[int] | None = None) -> np.ndarray:
    """(frames, joints, 3) every joint's (or ``joints``') world position, End Sites included, in
    the file's axes and units, the motion's own translation applied (carrier -1: none left out)."""
    wanted = list(range(len(motion.skeleton.joints))) if joints is None else list(joints)
    pose = forward_kinematics(motion, -1, joints=wanted, keep_positions=wanted)
    return pose.at_many(wanted)


def _hermite(values: np.ndarray, k: int) -> np.ndarray:
    """(n - 1) * k + 1 rows: ``values`` (n, ...) on a cubic Hermite spline with Catmull-Rom
    tangents (C1, through every row; one-sided at the ends), k rows per interval. In numpy:
    scipy.interpolate's import alone takes ~0.6 s, more than a short clip's grounding."""
    tangent = np.gradient(values, axis=0)
    s = np.arange(k) / k
    basis = np.stack([2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s, -2 * s**3 + 3 * s**2, s**3 - s**2])  # (4, k)
    ends = np.stack([values[:-1], tangent[:-1], values[1:], tangent[1:]])  # (4, n - 1, ...)
    rows = np.swapaxes(np.tensordot(basis.T, ends, axes=(1, 0)), 0, 1)  # (n - 1, k, ...)
    return np.concatenate([rows.reshape((-1,) + values.shape[1:]), values[-1:]])


def interpolated(motion: Motion, k: int, first: int = 0) -> Motion:
    """The motion with k frames in each frame interval from frame ``first`` on (the frames before it,
    a reference pose, kept as they are): the pose between frames for a grounding at a finer rate.
    Each joint's rotation on scipy's RotationSpline (C2: its angular velocity continuous), its
    angles re-derived in the joint's own channel order on the branch nearest the input's (at
    gimbal lock another triple for the same rotation: only the rotation is grounded on); position
    channels on a cubic (_hermite). Frame f >= first of the input is frame first + (f - first) * k,
    exactly; only the values and the frame time change (the file's text is the input's)."""
    from scipy.spatial.transform import Rotation, RotationSpline

    source = motion.values[first:]
    times = np.arange(len(source), dtype=float)
    fine = np.arange((len(source) - 1) * k + 1) / k
    values = _hermite(source, k)
    for joint in motion.skeleton.joints:
        names = [name for name in joint.channels if name.endswith("rotation")]
        if not names:
            continue
        columns = [joint.channel_column(name) for name in names]
        order = "".join(name[0] for name in names)
        turns = Rotation.from_euler(order, source[:, columns], degrees=True)
        with warnings.catch_warnings():  # gimbal lock: other angles for the same rotation, all FK needs
            warnings.simplefilter("ignore", UserWarning)
            angles = RotationSpline(times, turns)(fine).as_euler(order, degrees=True)
        values[:, columns] = angles + 360.0 * np.round((values[:, columns] - angles) / 360.0)
    values[::k] = source  # the input's frames, exactly
    return replace(motion, values=np.concatenate([motion.values[:first], values]), frame_time=motion.frame_time / k)
