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
    spin: np.ndarray | None = None  # (frames, 3) angular momentum about the COM per unit mass and per frame
    # (file axes and units, time in frames), when asked for with the segments (forward_kinematics)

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
                       keep_rotations: tuple[int, ...] = (), keep_positions=None, segments=None,
                       spin: bool = False) -> Pose:
    """World positions with ``carrier``'s local translation set to zero (its rotation kept).

    ``joints`` limits the work to those joints and their ancestors (default: all);
    ``keep_positions`` the joints whose positions are returned (default: all evaluated);
    ``segments``, (parent, child, mass) triples, makes it also return the centre of mass
    (the sum of mass * segment midpoint, in segment order); ``spin`` with them, the angular
    momentum about it per unit mass (each segment a point mass at its midpoint: sum m r x v / M
    - c x v_c, velocities by central differences per frame). The carrier's translation moves
    every point alike and leaves that unchanged, so the pose alone gives it.
    A point below the carrier then sits at ``positions + carrier_parent_rotation @ t``
    for a carrier translation ``t``. Frames are independent, so a long clip is computed in
    two halves on two threads (numpy releases the GIL): the same numbers, sooner (the two
    frames where the halves meet get their velocities from a pass over the four around them).
    """
    n_frames = motion.values.shape[0]
    spin = bool(spin and segments)
    if n_frames <= PARALLEL_ABOVE or (os.cpu_count() or 1) < 2:
        return _forward_kinematics(motion, carrier, joints, keep_rotations, keep_positions, segments, spin=spin)
    from concurrent.futures import ThreadPoolExecutor

    half = n_frames // 2
    probe = _forward_kinematics(motion.with_values(motion.values[:1]), carrier, joints, keep_rotations,
                                keep_positions, segments)  # which arrays there will be
    kept = {j: np.empty((n_frames, 3)) for j in probe.kept}
    rotations = {j: np.empty((n_frames, 3, 3)) for j in probe.rotations}
    com = None if probe.com is None else np.zeros((n_frames, 3))
    turning = np.zeros((n_frames, 3)) if spin else None
    identity = probe.carrier_parent_rotation.strides[0] == 0
    parent = np.broadcast_to(np.eye(3), (n_frames, 3, 3)) if identity else np.empty((n_frames, 3, 3))

    def run(rows: slice) -> None:
        _forward_kinematics(motion.with_values(motion.values[rows]), carrier, joints, keep_rotations, keep_positions,
                            segments, out=({j: a[rows] for j, a in kept.items()},
                                           {j: a[rows] for j, a in rotations.items()},
                                           None if com is None else com[rows], None if identity else parent[rows],
                                           None if turning is None else turning[rows]), spin=spin)

    with ThreadPoolExecutor(max_workers=2) as pool:  # each half writes its rows: no copies to join
        list(pool.map(run, [slice(0, half), slice(half, n_frames)]))
    if turning is not None:  # the frames either side of the split, from central differences across it
        across = _forward_kinematics(motion.with_values(motion.values[half - 2:half + 2]), carrier, joints, (),
                                     [], segments, spin=True)
        turning[half - 1:half + 1] = across.spin[1:3]
    return Pose(kept=kept, carrier_parent_rotation=parent, rotations=rotations, com=com, spin=turning)


def _forward_kinematics(motion: Motion, carrier: int, joints: list[int] | None = None,
                        keep_rotations: tuple[int, ...] = (), keep_positions=None, segments=None,
                        out=None, spin: bool = False) -> Pose:
    """forward_kinematics on one thread; ``out`` = (positions, rotations, com, parent rotation,
    spin) arrays to write the results into instead of new ones."""
    out_kept, out_rotations, out_com, out_parent, out_spin = out or ({}, {}, None, None, None)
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
    moment = np.zeros((n_frames, 3)) if spin and segments else None  # sum m r x v, then the spin
    com_velocity = np.zeros((n_frames, 3)) if moment is not None else None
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
            middle = [0.5 * (world_position[parent_of_segment][axis] + position[axis]) for axis in range(3)]
            for axis in range(3):
                com[:, axis] += mass * middle[axis]
            if moment is not None:
                _add_moment(moment, com_velocity, middle, mass, n_frames)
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
    turning = None
    if moment is not None:
        total = float(sum(mass for _, _, mass in segments))
        turning = out_spin if out_spin is not None else np.empty((n_frames, 3))
        turning[:] = moment / total - np.cross(com / total, com_velocity / total)
    return Pose(kept=kept_positions, carrier_parent_rotation=parent_rotation, rotations=kept, com=com,
                spin=turning)


def _add_moment(moment: np.ndarray, com_velocity: np.ndarray, middle: list, mass: float, n_frames: int) -> None:
    """moment += mass * r x v and com_velocity += mass * v for one segment's midpoint ``middle``
    (three per-frame arrays, or constants), v by central differences in frames (np.gradient)."""
    if n_frames < 2:
        return
    r = [np.broadcast_to(np.asarray(c, float), (n_frames,)) for c in middle]
    v = [np.gradient(c) if c.strides[0] else np.zeros(n_frames) for c in r]
    moment[:, 0] += mass * (r[1] * v[2] - r[2] * v[1])
    moment[:, 1] += mass * (r[2] * v[0] - r[0] * v[2])
    moment[:, 2] += mass * (r[0] * v[1] - r[1] * v[0])
    for axis in range(3):
        com_velocity[:, axis] += mass * v[axis]


def spin_in(spin: np.ndarray, axes: np.ndarray, frame_time: float) -> np.ndarray:
    """A Pose's spin (file axes and units, per frame) in the frame ``axes`` maps positions to
    (3x3, e.g. file units to canonical metres) and per second: a cross product of two mapped
    vectors is det(A) A^-T of theirs."""
    axes = np.asarray(axes, float)
    return spin @ (np.linalg.det(axes) * np.linalg.inv(axes)) / frame_time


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
