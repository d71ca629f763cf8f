"""bvhio interop: a footfall Motion from a bvhio container, and a grounded result (or any
Motion) as one.

bvhio is not footfall's reader or writer: it keeps float32 values and re-derives Euler angles
from quaternions (README "bvhio"). These hand a motion across for a pipeline built on bvhio.
Angles in degrees, positions in file units; bvhio's rotations are quaternions, composed in each
joint's channel order (intrinsic, as BVH); frames 0-based.
"""

from __future__ import annotations

import numpy as np

from .bvh import POSITION_CHANNELS, Joint, Motion, Skeleton, format_bvh, parse_bvh


def from_bvhio(container) -> Motion:
    """The Motion in a ``bvhio.BvhContainer`` (``bvhio.readAsBvh``'s answer), read as footfall
    reads a file. Its values carry bvhio's float32 precision, and its Euler angles are re-derived
    from bvhio's quaternions in each joint's channel order (the same rotations, perhaps other
    angles, e.g. 190 as -170): load the file with ``footfall.load`` when there is one."""
    from scipy.spatial.transform import Rotation

    joints: list[Joint] = []
    columns: list[np.ndarray] = []
    frames = int(container.FrameCount)
    pending = [(container.Root, -1)]
    while pending:  # depth first, children in order: the file's joint order
        bvh_joint, parent = pending.pop()
        channels = tuple(bvh_joint.Channels)
        first = sum(len(j.channels) for j in joints)
        joints.append(Joint(bvh_joint.Name, parent, np.array(bvh_joint.Offset, dtype=float), channels, first,
                            False, 0))
        index = len(joints) - 1
        keys = bvh_joint.Keyframes[:frames]
        order = "".join(c[0] for c in channels if c.endswith("rotation"))
        angles = (Rotation.from_quat([[k.Rotation.x, k.Rotation.y, k.Rotation.z, k.Rotation.w] for k in keys])
                  .as_euler(order, degrees=True) if order and keys else np.zeros((len(keys), 0)))
        positions = np.array([list(k.Position) for k in keys], dtype=float).reshape(len(keys), 3)
        for name in channels:
            columns.append(positions[:, POSITION_CHANNELS.index(name)] if name in POSITION_CHANNELS
                           else angles[:, order.index(name[0])])
        if not bvh_joint.Children:
            joints.append(Joint("End Site", index, np.array(bvh_joint.EndSite, dtype=float), (), first + len(channels),
                                True, 0))
        pending.extend((child, index) for child in reversed(bvh_joint.Children))
    skeleton = Skeleton(tuple(joints), sum(len(j.channels) for j in joints))
    values = np.column_stack(columns) if columns else np.zeros((frames, 0))
    return parse_bvh(format_bvh(skeleton, values, float(container.FrameTime)), path=None)


def to_bvhio(what):
    """A ``bvhio.BvhContainer`` of a grounded ``footfall.Result`` (its translation filled in) or
    of any Motion: joints, offsets, channels and End Sites as footfall reads them, each frame a
    bvhio Pose (position, quaternion from the joint's angles in its channel order)."""
    import bvhio
    import glm
    from scipy.spatial.transform import Rotation
    from SpatialTransform import Pose

    motion = what.motion if hasattr(what, "grounding") else what
    skeleton, values = motion.skeleton, motion.values
    made: dict[int, object] = {}
    for index, spec in enumerate(skeleton.joints):
        if spec.is_end_site:
            made[spec.parent].EndSite = glm.vec3(*spec.offset)
            continue
        joint = bvhio.BvhJoint(spec.name, glm.vec3(*spec.offset))
        joint.Channels = list(spec.channels)
        local = np.tile(spec.offset, (motion.n_frames, 1))
        for axis, name in enumerate(POSITION_CHANNELS):
            if name in spec.channels:
                local[:, axis] = values[:, spec.channel_column(name)]
        order = "".join(c[0] for c in spec.channels if c.endswith("rotation"))
        angles = values[:, [spec.channel_column(c + "rotation") for c in order]]
        quats = (Rotation.from_euler(order, angles, degrees=True).as_quat() if order
                 else np.tile([0.0, 0.0, 0.0, 1.0], (motion.n_frames, 1)))
        joint.Keyframes = [Pose(glm.vec3(*p), glm.quat(q[3], q[0], q[1], q[2])) for p, q in zip(local, quats)]
        made[index] = joint
        if spec.parent >= 0:
            made[spec.parent].Children.append(joint)
    return bvhio.BvhContainer(made[0], motion.n_frames, motion.frame_time)
