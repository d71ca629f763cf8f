"""Forward kinematics against two independent references: scipy's intrinsic Euler
rotations, and bvhio (float32) world positions."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from footfall import bvh
from footfall.kinematics import forward_kinematics

from conftest import BUNDLED

RUN = next(p for p in BUNDLED if "09_06_run" in p.name)
DAZ = next(p for p in BUNDLED if "daz" in p.name)


def _scipy_world(motion, joint):
    """Reference FK: chain of scipy from_euler (intrinsic, listed order), positions replace offsets."""
    skeleton, values = motion.skeleton, motion.values
    n = motion.n_frames
    rotation = np.broadcast_to(np.eye(3), (n, 3, 3))
    position = np.zeros((n, 3))
    for index in reversed(skeleton.ancestors(joint)):
        spec = skeleton.joints[index]
        local = np.tile(spec.offset, (n, 1))
        for k, name in enumerate(spec.channels):
            if name.endswith("position"):
                local[:, "XYZ".index(name[0])] = values[:, spec.first_channel + k]
        position = position + np.einsum("fij,fj->fi", rotation, local)
        names = [c for c in spec.channels if c.endswith("rotation")]
        if names:
            columns = [spec.first_channel + spec.channels.index(c) for c in names]
            order = "".join(c[0] for c in names)
            rotation = rotation @ Rotation.from_euler(order, values[:, columns], degrees=True).as_matrix()
    return position


@pytest.mark.parametrize("path", [RUN, DAZ], ids=lambda p: p.name)
def test_positions_match_scipy_intrinsic_euler(path):
    motion = bvh.load(path)
    pose = forward_kinematics(motion, carrier=-1)  # nothing left out
    for joint in range(len(motion.skeleton.joints)):
        assert np.abs(pose.positions[:, joint] - _scipy_world(motion, joint)).max() < 1e-9


def test_carrier_translation_is_left_out_and_rotation_kept():
    motion = bvh.load(RUN)
    full = forward_kinematics(motion, carrier=-1).positions
    relative = forward_kinematics(motion, carrier=0).positions
    assert np.abs(full - relative - motion.values[:, None, :3]).max() < 1e-9
    assert np.abs(relative[:, 0]).max() == 0.0  # the carrier itself sits at the origin


def test_positions_match_bvhio():
    bvhio = pytest.importorskip("bvhio")
    motion = bvh.load(RUN)
    pose = forward_kinematics(motion, carrier=-1)
    root = bvhio.readAsHierarchy(str(RUN))
    names = [j.name for j in motion.skeleton.joints]
    for frame in (1, 40, 141):
        root.loadPose(frame)
        for joint, _, _ in root.layout():
            if joint.Name in names:
                ours = pose.positions[frame, names.index(joint.Name)]
                theirs = np.array(list(joint.PositionWorld))
                assert np.abs(ours - theirs).max() < 1e-3  # bvhio works in float32


def test_position_channels_replace_the_offset():
    data = (b"HIERARCHY\nROOT A\n{\nOFFSET 100 100 100\nCHANNELS 3 Xposition Yposition Zposition\n"
            b"JOINT B\n{\nOFFSET 50 50 50\nCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n"
            b"End Site\n{\nOFFSET 0 1 0\n}\n}\n}\nMOTION\nFrames: 1\nFrame Time: 0.01\n1 2 3 0 0 0 0 0 90\n")
    motion = bvh.parse_bvh(data)
    pose = forward_kinematics(motion, carrier=-1)
    assert pose.positions[0, 0].tolist() == [1, 2, 3]  # not 101 102 103
    assert pose.positions[0, 1].tolist() == [1, 2, 3]  # B's channels (0 0 0) replace its offset
    assert np.allclose(pose.positions[0, 2], [1, 2, 4])  # Xrotation 90 turns +Y into +Z
