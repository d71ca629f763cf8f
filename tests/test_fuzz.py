"""Property tests: random valid files round-trip exactly; random corruptions of a real clip
give a clean BvhError or a valid result, never another exception.

FOOTFALL_FUZZ_EXAMPLES sets the number of cases per property (make fuzz: 10,000)."""

from __future__ import annotations

import os

import numpy as np
from hypothesis import HealthCheck, given, settings, strategies as st

from footfall import bvh
from footfall.bvh import Joint, Skeleton
from footfall.pipeline import Options, ground_motion

from conftest import BUNDLED

EXAMPLES = int(os.environ.get("FOOTFALL_FUZZ_EXAMPLES", "150"))
SETTINGS = settings(max_examples=EXAMPLES, deadline=None, derandomize=EXAMPLES < 1000,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
ROTATIONS = ["Xrotation", "Yrotation", "Zrotation"]
WALK = next(p for p in BUNDLED if "02_01_walk" in p.name)
_walk_lines = WALK.read_bytes().splitlines(keepends=True)
_header_end = next(i for i, l in enumerate(_walk_lines) if l.startswith(b"Frame Time")) + 1
SMALL_CLIP = b"".join(_walk_lines[:_header_end]).replace(b"Frames: 344", b"Frames: 40") + b"".join(
    _walk_lines[_header_end:_header_end + 40])


@st.composite
def skeletons(draw):
    n_joints = draw(st.integers(1, 8))
    joints, column = [], 0
    for index in range(n_joints):
        parent = -1 if index == 0 else draw(st.integers(0, index - 1))
        rotations = draw(st.permutations(ROTATIONS))
        kind = draw(st.sampled_from(["rot", "pos+rot"] if index else ["rot", "pos+rot", "pos+rot"]))
        channels = tuple(rotations) if kind == "rot" else ("Xposition", "Yposition", "Zposition", *rotations)
        offset = np.array(draw(st.lists(st.floats(-50, 50, allow_nan=False), min_size=3, max_size=3)))
        joints.append(dict(name=f"j{index}", parent=parent, offset=offset, channels=channels,
                           first_channel=column, is_end_site=False, line=0))
        column += len(channels)
    # End Sites for leaves, placed after their parent's subtree order does not matter to the format
    ordered = []

    def visit(i, new_parent):
        spec = dict(joints[i], parent=new_parent)
        ordered.append(spec)
        me = len(ordered) - 1
        kids = [k for k, j in enumerate(joints) if j["parent"] == i]
        for k in kids:
            visit(k, me)
        if not kids:
            ordered.append(dict(name=f"{spec['name']}_End", parent=me, offset=np.array([0.0, -1.0, 0.5]),
                                channels=(), first_channel=0, is_end_site=True, line=0))

    visit(0, -1)
    column = 0
    out = []
    for spec in ordered:
        spec["first_channel"] = column
        column += len(spec["channels"])
        out.append(Joint(**spec))
    return Skeleton(joints=tuple(out), n_channels=column)


@SETTINGS
@given(skeleton=skeletons(), data=st.data())
def test_random_valid_files_round_trip_exactly(skeleton, data):
    n_frames = data.draw(st.integers(1, 6))
    values = np.array(data.draw(st.lists(st.floats(-360, 360, allow_nan=False), min_size=n_frames * skeleton.n_channels,
                                         max_size=n_frames * skeleton.n_channels))).reshape(n_frames, skeleton.n_channels)
    text = bvh.format_bvh(skeleton, values, 1 / 30)
    motion = bvh.parse_bvh(text)
    assert [j.name for j in motion.skeleton.joints] == [j.name for j in skeleton.joints]
    assert [j.channels for j in motion.skeleton.joints] == [j.channels for j in skeleton.joints]
    assert np.allclose(motion.values, np.round(values, 6), atol=1e-9)
    root = motion.skeleton.joints[0]
    columns = [root.channel_column(n) for n in bvh.POSITION_CHANNELS]
    if all(c is not None for c in columns):
        assert bvh.render(motion, 0, motion.values[:, columns]) == text


def _corrupt(data: bytes, operations) -> bytes:
    lines = data.splitlines(keepends=True)
    for kind, where, value in operations:
        if kind == "flip" and data:
            position = where % len(data)
            data = data[:position] + bytes([value]) + data[position + 1:]
            lines = data.splitlines(keepends=True)
        elif kind == "truncate":
            data = data[: where % (len(data) + 1)]
            lines = data.splitlines(keepends=True)
        elif kind == "delete" and lines:
            del lines[where % len(lines)]
            data = b"".join(lines)
        elif kind == "duplicate" and lines:
            k = where % len(lines)
            lines.insert(k, lines[k])
            data = b"".join(lines)
    return data


OPERATIONS = st.lists(st.tuples(st.sampled_from(["flip", "truncate", "delete", "duplicate"]),
                                st.integers(0, 10 ** 7), st.integers(0, 255)), min_size=1, max_size=4)


@SETTINGS
@given(operations=OPERATIONS)
def test_corruptions_of_a_real_clip_fail_cleanly_or_ground(operations):
    data = _corrupt(SMALL_CLIP, operations)
    try:
        motion = bvh.parse_bvh(data)
    except bvh.BvhError as error:
        assert str(error) and "\n" not in str(error)
        return
    try:
        result = ground_motion(motion)
    except bvh.BvhError as error:
        assert "\n" not in str(error)
        return
    out = result.to_bytes()
    again = bvh.parse_bvh(out)
    assert again.n_frames == motion.n_frames
    assert np.all(np.isfinite(again.values))


_MOTION = bvh.parse_bvh(SMALL_CLIP)
EDITS = st.lists(st.tuples(st.integers(0, _MOTION.n_frames - 1), st.integers(0, _MOTION.skeleton.n_channels - 1),
                           st.one_of(st.floats(-1e6, 1e6, allow_nan=False), st.just(0.0), st.just(180.0))),
                 min_size=1, max_size=60)


@SETTINGS
@given(edits=EDITS, flatten=st.booleans(), hold_toes=st.booleans())
def test_wild_values_in_a_real_clip_still_ground(edits, flatten, hold_toes):
    values = _MOTION.values.copy()
    for frame, column, value in edits:
        values[frame, column] = value
    if flatten:  # a frozen capture: every frame the same
        values[:] = values[1]
    result = ground_motion(_MOTION.with_values(values), Options(hold_toes=hold_toes))
    assert np.all(np.isfinite(result.translation))
    assert result.grounding.clearance.min() > -1e-6
    again = bvh.parse_bvh(bvh.render(_MOTION.with_values(values), result.carrier, result.translation))
    assert np.all(np.isfinite(again.values))
