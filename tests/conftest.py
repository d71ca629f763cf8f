"""Shared test helpers. Real clips: data/ (always here) and ../shared/data (skipped when absent)."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest

from footfall import bvh
from footfall.pipeline import strip_bytes

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "data"
SHARED = ROOT.parent / "shared" / "data"
# the bundled clips on a flat floor, T-pose first; ODD: the others (the monkey-bar excerpt, the walk over steps)
ODD = sorted(p for p in DATA.glob("cmu_*.bvh") if "excerpt" in p.name or "terrain" in p.name)
BUNDLED = sorted(p for p in DATA.glob("cmu_*.bvh") if p not in ODD)
SHARED_CLIPS = sorted(SHARED.glob("*.bvh")) if SHARED.is_dir() else []

needs_shared = pytest.mark.skipif(not SHARED_CLIPS, reason="../shared/data is not beside this checkout")


def manifest(folder: Path = DATA) -> dict[str, dict]:
    with open(folder / "manifest.csv", newline="") as handle:
        return {row["file"]: row for row in csv.DictReader(handle)}


def flights_of(row: dict) -> list[tuple[int, int]]:
    return [tuple(map(int, part.split("-"))) for part in filter(None, row["flight_frames"].split(";"))]


def stripped(path: Path) -> bvh.Motion:
    """The clip with its carrier's translation zeroed, parsed back."""
    return bvh.parse_bvh(strip_bytes(bvh.load(path)), path=str(path))


def true_translation(motion: bvh.Motion) -> np.ndarray:
    return motion.values[:, :3].copy()


def frame_tokens(data: bytes) -> list[list[bytes]]:
    motion = bvh.parse_bvh(data)
    return [line.split() for line in motion.text.frames_block.splitlines()]


def bones_along_x(motion: bvh.Motion, metres_per_unit: float, step: int = 4, skip: int = 1) -> bvh.Motion:
    """The same motion as another studio exports it (Bandai Namco's, Maya's, MotionBuilder's): each
    joint's axes turned so its X runs down its longest bone (plus a 17 degree twist), the turn
    folded into its rotation channels, so the zero-angle pose is a straight line, not a stance; a
    joint_Root on the floor carrying the horizontal translation, the hips' position channels their
    height; six channels on every joint, ZXY order, centimetres; every ``step``-th frame after the
    first ``skip`` (a T-pose frame 0 would not survive the turn as a reference pose)."""
    from scipy.spatial.transform import Rotation

    skeleton, values = motion.skeleton, motion.values[::step][skip:]
    n_frames, n_joints, to_cm = len(values), len(skeleton.joints), metres_per_unit * 100.0
    twist = Rotation.from_euler("x", 17.0, degrees=True).as_matrix()

    def axes(index: int) -> np.ndarray:  # columns: the joint's new axes in its old frame
        bones = [skeleton.joints[c].offset for c in skeleton.children(index)
                 if np.linalg.norm(skeleton.joints[c].offset) > 1e-9]
        if not bones:
            return np.eye(3)
        x = max(bones, key=np.linalg.norm)
        x = x / np.linalg.norm(x)
        y = np.cross([0.0, 0.0, 1.0] if abs(x[2]) < 0.9 else [1.0, 0.0, 0.0], x)
        y /= np.linalg.norm(y)
        return np.column_stack([x, y, np.cross(x, y)]) @ twist

    turned = [axes(i) for i in range(n_joints)]
    six = ("Xposition", "Yposition", "Zposition", "Zrotation", "Xrotation", "Yrotation")
    joints = [bvh.Joint("joint_Root", -1, np.zeros(3), six, 0, False, 0)]
    root = np.zeros((n_frames, 6))
    columns, width = [root], 6
    for index, joint in enumerate(skeleton.joints):
        parent_axes = turned[joint.parent] if joint.parent >= 0 else np.eye(3)
        offset = parent_axes.T @ joint.offset * to_cm
        if joint.is_end_site:
            joints.append(bvh.Joint(joint.name, joint.parent + 1, offset, (), width, True, 0))
            continue
        joints.append(bvh.Joint(joint.name, joint.parent + 1, offset, six, width, False, 0))
        width += 6
        names = [c for c in joint.channels if c.endswith("rotation")]
        local = Rotation.from_euler("".join(c[0] for c in names),
                                    values[:, [joint.channel_column(c) for c in names]], degrees=True).as_matrix()
        angles = Rotation.from_matrix(parent_axes.T @ local @ turned[index]).as_euler("ZXY", degrees=True)
        if joint.parent < 0:
            t = values[:, [joint.channel_column(c) for c in ("Xposition", "Yposition", "Zposition")]] * to_cm
            root[:, 0], root[:, 2] = t[:, 0], t[:, 2]
            position = np.column_stack([np.zeros(n_frames), t[:, 1], np.zeros(n_frames)])
        else:
            position = np.tile(offset, (n_frames, 1))
        columns.append(np.column_stack([position, angles]))
    converted = bvh.Skeleton(tuple(joints), width)
    return bvh.parse_bvh(bvh.format_bvh(converted, np.column_stack(columns), motion.frame_time * step))


import sys  # noqa: E402  (the benchmarks' variant builders: the same clips as other exporters write them)

sys.path.insert(0, str(ROOT / "benchmarks"))
