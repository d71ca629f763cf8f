"""bvhio interop, checked against bvhio itself: a container read by bvhio grounds as the file
does, and a grounded result handed to bvhio writes a file footfall reads back as the result."""

from __future__ import annotations

import numpy as np
import pytest

import footfall
from footfall.kinematics import forward_kinematics

from conftest import BUNDLED, DATA

bvhio = pytest.importorskip("bvhio")
SAMPLE = DATA / "sample_walk_in_place.bvh"
DAZ_RUN = next(p for p in BUNDLED if "09_01_run__daz" in p.name)  # root ZYX, every other joint ZXY


@pytest.mark.parametrize("path", [SAMPLE, DAZ_RUN], ids=lambda p: p.name)
def test_a_bvhio_container_is_the_motion_of_its_file(path):
    """World positions agree to bvhio's float32 (1e-5 of a 17-unit hip height), the angles
    re-derived from its quaternions in each joint's own order; the grounding moves under 1 mm."""
    motion = footfall.from_bvhio(bvhio.readAsBvh(str(path)))
    original = footfall.load(path)
    assert [j.name for j in motion.skeleton.joints] == [j.name for j in original.skeleton.joints]
    assert [j.channels for j in motion.skeleton.joints] == [j.channels for j in original.skeleton.joints]
    ours = forward_kinematics(motion, 0).positions
    theirs = forward_kinematics(original, 0).positions
    scale = np.abs(theirs).max()
    assert np.abs(ours - theirs).max() < 1e-5 * scale
    grounded, reference = footfall.ground(motion), footfall.ground(original)
    assert np.abs(grounded.grounding.translation - reference.grounding.translation).max() < 1e-3


def test_a_grounded_result_goes_to_bvhio_and_back(tmp_path):
    result = footfall.ground(footfall.load(SAMPLE))
    container = footfall.to_bvhio(result)
    assert container.FrameCount == 344 and container.Root.Name == "Hips"
    path = tmp_path / "via_bvhio.bvh"
    bvhio.writeBvh(str(path), container)
    again = footfall.load(path)
    carrier = again.skeleton.joints[0]
    columns = [carrier.channel_column(n) for n in ("Xposition", "Yposition", "Zposition")]
    assert np.abs(again.values[:, columns] - result.translation).max() < 1e-4  # bvhio's float32, ~20 units
    world = forward_kinematics(again, 0).positions
    assert np.abs(world - forward_kinematics(result.motion, 0).positions).max() < 1e-4
