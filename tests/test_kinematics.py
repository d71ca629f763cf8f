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


def _turning(motion, frame: int, rate: float, n_frames: int):
    """``motion``'s pose at ``frame`` held for ``n_frames`` while the whole body turns about the
    world's vertical (+Y) at ``rate`` rad/s: the root's rotation channels re-derived for
    Ry(rate t) R0 (scipy), every other value kept."""
    root = motion.skeleton.joints[0]
    names = [c for c in root.channels if c.endswith("rotation")]
    columns = [root.first_channel + root.channels.index(c) for c in names]
    order = "".join(c[0] for c in names)
    start = Rotation.from_euler(order, motion.values[frame, columns], degrees=True)
    dt = motion.frame_time
    values = np.tile(motion.values[frame], (n_frames, 1))
    turned = Rotation.from_euler("Y", rate * dt * np.arange(n_frames)[:, None]) * start
    values[:, columns] = turned.as_euler(order, degrees=True)
    return motion.with_values(values)


def test_angular_momentum_of_a_body_turning_whole(monkeypatch):
    """A rigid body turning at omega about the vertical has, about its centre of mass, the
    angular momentum sum m u x (omega x u) / M (u: each point mass from the COM): the bundled
    run's pose at frame 50 turned at 2 rad/s, its segments as point masses at their midpoints.
    Central differences leave (omega dt)^2 / 6 of it; the ends (one-sided) are left out. Split
    in two halves on two threads it is the same (the frames at the split get their velocities
    across it); in axes scaled by 2 it is four times it, mirrored in z its x and y turn over."""
    from footfall import kinematics
    from footfall.body import segment_masses

    motion = _turning(bvh.load(RUN), 50, 2.0, 40)
    segments = segment_masses(motion.skeleton, 0)
    pose = forward_kinematics(motion, 0, segments=segments, spin=True)
    masses = np.array([m for _, _, m in segments])
    middle = np.stack([0.5 * (pose.at(p) + pose.at(c)) for p, c, _ in segments], axis=1)
    u = middle - np.einsum("s,fsj->fj", masses, middle)[:, None] / masses.sum()
    omega = np.array([0.0, 2.0, 0.0])
    expected = np.einsum("s,fsj->fj", masses, np.cross(u, np.cross(omega, u))) / masses.sum()
    spin = kinematics.spin_in(pose.spin, np.eye(3), motion.frame_time)
    inner = slice(1, -1)
    assert np.abs(spin[inner] - expected[inner]).max() < 1e-4 * np.abs(expected[inner, 1]).max()
    # 6.5 CMU units^2 / s: a radius of gyration about the vertical of 0.10 m, a standing adult's
    assert 0.08 < np.sqrt(expected[inner, 1].min() / 2.0) * 0.05644 < 0.15
    monkeypatch.setattr(kinematics, "PARALLEL_ABOVE", 10)
    split = forward_kinematics(motion, 0, segments=segments, spin=True).spin
    assert np.allclose(split, pose.spin, rtol=0, atol=1e-9)
    assert np.allclose(kinematics.spin_in(pose.spin, 2 * np.eye(3), motion.frame_time), 4 * spin)
    assert np.allclose(kinematics.spin_in(pose.spin, np.diag([1.0, 1.0, -1.0]), motion.frame_time),
                       spin * [-1.0, -1.0, 1.0])
