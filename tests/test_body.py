"""Inference of units, up axis, carrier joint and reference frame, on real clips and on
real clips transformed into other conventions (metres, Z-up, a static ROOT above Hips, another
studio's skeleton: bones along each joint's X, a joint_Root on the floor, six channels a joint)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from footfall import bvh
from footfall.body import choose_carrier, infer_body, leg_root, rest_stands, segment_masses, _rest_positions
from footfall.evaluate import evaluate_file
from footfall.pipeline import Options, ground_motion, strip_bytes

from conftest import BUNDLED, bones_along_x

WALK = next(p for p in BUNDLED if "02_01_walk" in p.name)
DAZ = next(p for p in BUNDLED if "daz" in p.name)
RUN = next(p for p in BUNDLED if "09_06_run" in p.name)
JUMP = next(p for p in BUNDLED if "02_04_jump" in p.name and "daz" not in p.name)
DAZ_RUN = next(p for p in BUNDLED if "09_01_run__daz" in p.name)


def scaled(motion: bvh.Motion, factor: float) -> bvh.Motion:
    """The same capture in other units: offsets and position channels times ``factor``."""
    joints = tuple(replace(j, offset=j.offset * factor) for j in motion.skeleton.joints)
    skeleton = replace(motion.skeleton, joints=joints)
    values = motion.values.copy()
    for j in joints:
        for k, name in enumerate(j.channels):
            if name.endswith("position"):
                values[:, j.first_channel + k] *= factor
    return bvh.parse_bvh(bvh.format_bvh(skeleton, values, motion.frame_time))


def z_up_under_static_root(path) -> bytes:
    """The clip re-rooted under a static 'joint_Root' turned +90 deg about X (so +Y becomes +Z)."""
    motion = bvh.load(path)
    header = b"".join(motion.text.header_lines)
    start = header.index(b"ROOT")
    end = header.index(b"MOTION")
    body = header[start:end].replace(b"ROOT", b"JOINT", 1)
    wrapped = (b"HIERARCHY\nROOT joint_Root\n{\n\tOFFSET 0 0 0\n"
               b"\tCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n" + body + b"}\n")
    lines = [b"0 0 0 0 0 90 " + line for line in motion.text.frames_block.splitlines()]
    return wrapped + header[end:] + b"\n".join(lines) + b"\n"


def test_units_of_the_real_clips():
    assert infer_body(bvh.load(WALK)).unit_name == "cmu"
    assert infer_body(bvh.load(DAZ)).unit_name == "cm"


@pytest.mark.parametrize("factor,unit", [(0.0254 / 0.45, "m"), (25.4 / 0.45, "mm"), (1 / 0.45, "in")])
def test_units_of_a_rescaled_capture(factor, unit):
    assert infer_body(scaled(bvh.load(WALK), factor)).unit_name == unit


@pytest.mark.parametrize("factor", [0.0254 / 0.45, 25.4 / 0.45])
def test_grounding_is_the_same_in_any_units(factor):
    """The bundled run (flights included) rescaled to metres and to millimetres: the same
    trajectory in metres, the same flights."""
    run = next(p for p in BUNDLED if "09_06_run" in p.name)
    motion = bvh.load(run)
    plain = ground_motion(motion).grounding
    other = ground_motion(scaled(motion, factor)).grounding
    assert other.flights == plain.flights and len(plain.flights) >= 2
    assert np.abs(other.translation - plain.translation).max() < 1e-6


def _renamed(path, rename) -> bvh.Motion:
    """The stripped clip with every ROOT/JOINT renamed by ``rename(index, name)``."""
    import re
    raw = strip_bytes(bvh.load(path))
    count = iter(range(10_000))
    return bvh.parse_bvh(re.sub(rb"((?:ROOT|JOINT) )(\S+)", lambda m: m.group(1) + rename(next(count), m.group(2)), raw))


def test_a_name_prefix_changes_nothing():
    """Mixamo-style 'mixamorig:' names: the same feet, masses and trajectory, to the bit."""
    for path in (WALK, DAZ):
        plain = ground_motion(_renamed(path, lambda i, name: name))
        prefixed = ground_motion(_renamed(path, lambda i, name: b"mixamorig:" + name))
        assert np.array_equal(prefixed.grounding.translation, plain.grounding.translation)
        assert [p.joint for p in prefixed.body.contact_points] == [p.joint for p in plain.body.contact_points]


def test_feet_found_by_geometry_when_no_joint_is_named():
    """Joints named j0, j1, ...: the feet are still the ankle and toe chains (not the head or
    the knee), a warning says so, and the walk keeps its path."""
    for path in (WALK, DAZ):
        plain = ground_motion(_renamed(path, lambda i, name: name))
        generic = ground_motion(_renamed(path, lambda i, name: b"j%d" % i))
        assert sorted(p.joint for p in generic.body.contact_points) == sorted(p.joint for p in plain.body.contact_points)
        assert any("farthest down" in w for w in generic.warnings)
        assert any("centre of mass weighs every segment alike" in w for w in generic.warnings)
    walk_plain = ground_motion(_renamed(WALK, lambda i, name: name)).grounding.translation
    walk_generic = ground_motion(_renamed(WALK, lambda i, name: b"j%d" % i)).grounding.translation
    path_m = lambda t: np.linalg.norm(np.diff(t[1:, [0, 2]], axis=0), axis=1).sum()
    assert abs(path_m(walk_generic) - path_m(walk_plain)) / path_m(walk_plain) < 0.02


def test_a_file_without_end_sites_still_has_feet():
    """Some exporters omit End Sites: the chains then end at the toe joints, which are the feet's
    ends (before, every leaf, head and hands included, became a paper-style contact: 86 % drift)."""
    import re
    from footfall.evaluate import score, truth_from
    raw = strip_bytes(bvh.load(WALK))
    bare = bvh.parse_bvh(re.sub(rb"\s*End Site\s*\{[^{}]*\}", b"", raw))
    assert not any(j.is_end_site for j in bare.skeleton.joints)
    result = ground_motion(bare)
    names = {p.name for p in result.body.contact_points}
    # the toe joints, now the chains' ends, are the balls of the feet: their toes come back
    assert names == {"LeftFoot", "LeftToeBase", "LeftToeBase (toes)", "RightFoot", "RightToeBase",
                     "RightToeBase (toes)"}
    truth = truth_from(bvh.load(WALK), Options())[0]
    assert score(truth, result.grounding.translation, 0.0)["drift_pct"] < 8.0


def _without_end_sites(path) -> bvh.Motion:
    import re
    return bvh.parse_bvh(re.sub(rb"\s*End Site\s*\{[^{}]*\}", b"", strip_bytes(bvh.load(path))))


def test_a_foot_without_toes_pivots_on_their_tip():
    """The run with its toe segments cut off (the chains end at the balls of the feet) grounds
    like the full skeleton: without the virtual toes its push-offs pinned the ball, which rolls
    forward as the heel lifts (drift 32.8 % against 4.3 % with toes; with them 4.6 %)."""
    from footfall.evaluate import score, truth_from
    truth = truth_from(bvh.load(RUN), Options())[0]
    full = score(truth, ground_motion(bvh.parse_bvh(strip_bytes(bvh.load(RUN)))).grounding.translation, 0.0)
    cut = ground_motion(_without_end_sites(RUN))
    toes = [p for p in cut.body.contact_points if p.name.endswith("(toes)")]
    assert [p.kind for p in toes] == ["toe tip", "toe tip"]
    cut_score = score(truth, cut.grounding.translation, 0.0)
    assert cut_score["drift_pct"] < full["drift_pct"] + 2.0
    assert cut_score["h_rmse_m"] < 1.5 * full["h_rmse_m"]


def test_missing_toes_only_where_the_foot_ends_at_its_ball():
    """A foot that ends at the ball (under BALL_REACH shank lengths from the ankle) gets toes
    TOE_LENGTH of its ankle-to-ball length long, flat and forward in the rest pose; a foot that
    ends at its toe tip, or that has a toe joint, gets none."""
    from footfall.body import TOE_LENGTH, _missing_toes, _rest_positions
    motion = bvh.load(RUN)
    skeleton = motion.skeleton
    rest = _rest_positions(motion, 0)
    up = np.array([0.0, 1.0, 0.0])
    ankle, ball, tip = (skeleton.index(n) for n in ("LeftFoot", "LeftToeBase", "LeftToeBase_End"))
    toes = _missing_toes(skeleton, (ankle, ball), rest, up)
    reach = rest[ball] - rest[ankle]
    assert abs(toes @ up) < 1e-12  # flat
    assert np.isclose(np.linalg.norm(toes), TOE_LENGTH * np.linalg.norm(reach))
    assert toes @ reach > 0  # forward
    assert _missing_toes(skeleton, (ankle, tip), rest, up) is None  # ends at the toe tip
    assert _missing_toes(skeleton, (ankle, ball, tip), rest, up) is None  # has its toes


def test_fingers_weigh_as_part_of_the_hand():
    """DAZ's skeleton names its middle finger "rMid1": it matched no segment class and took two
    trunk shares (6 % of the body in each hand, swinging with the arms). Every segment below a
    hand is the hand's: each hand weighs de Leva's 0.61 %, and the whole body 1."""
    motion = bvh.load(next(p for p in BUNDLED if "daz" in p.name))
    skeleton = motion.skeleton
    masses = segment_masses(skeleton, choose_carrier(skeleton, motion.values).value)
    assert sum(m for _, _, m in masses) == pytest.approx(1.0)
    for hand in ("lHand", "rHand"):
        index = skeleton.index(hand)
        below = sum(m for parent, _, m in masses if skeleton.is_descendant(parent, index))
        assert below == pytest.approx(0.0061, abs=1e-4), hand


def test_knees_rest_on_their_kneecaps():
    """--contacts all adds the knees with a pad of 0.12 shank lengths (the kneecap's front, ~5 cm
    before the joint centre), so a kneeling body does not sink its knees into the floor."""
    motion = bvh.load(next(p for p in BUNDLED if "02_01_walk" in p.name))
    body = infer_body(motion, contacts="all")
    knees = [p for p in body.contact_points if p.kind == "knee"]
    assert len(knees) == 2
    for knee in knees:
        assert 0.04 < knee.radius * float(body.units.value) < 0.06, knee


def test_units_override():
    body = infer_body(bvh.load(WALK), units="cm")
    assert body.units.value == 0.01 and "given" in body.units.how


def test_reference_pose_detected_only_where_there_is_one():
    assert infer_body(bvh.load(WALK)).tpose_frame.value == 0
    assert infer_body(bvh.load(DAZ)).tpose_frame.value is None


def test_a_blend_in_from_the_rest_pose_is_left_out():
    """The DAZ release blends from its rest pose over frames 0-3; the same blend written into
    the CMU walk (its first 5 motion frames interpolated from zero angles) is found too."""
    daz = infer_body(bvh.load(DAZ))
    assert daz.motion_start == 4 and "blend" in daz.tpose_frame.how
    motion = bvh.load(WALK)
    values = motion.values[1:].copy()
    rotations = [j.first_channel + k for j in motion.skeleton.joints for k, c in enumerate(j.channels)
                 if c.endswith("rotation")]
    for i in range(5):
        values[i, rotations] = values[5, rotations] * i / 5.0
    blended = bvh.parse_bvh(bvh.format_bvh(motion.skeleton, values, motion.frame_time))
    assert infer_body(blended).motion_start == 5
    assert infer_body(bvh.parse_bvh(bvh.format_bvh(motion.skeleton, motion.values[1:], motion.frame_time))).motion_start == 0


def test_a_set_pose_and_one_pose_is_a_reference_and_a_still_pose():
    """Two frames, a whole-degree T-pose and one pose (a pose library's or a single image's
    solve): the set pose alone tells the reference, and the one pose stands still, where the
    two frames were pinned against each other as motion (0.29 m in one frame, 17 m/s). Two
    frames of motion (no set pose) are still too few to tell."""
    import footfall
    motion = bvh.load(WALK)
    pair = bvh.parse_bvh(strip_bytes(bvh.parse_bvh(bvh.format_bvh(motion.skeleton, motion.values[:2], motion.frame_time))))
    body = infer_body(pair)
    assert body.tpose_frame.value == 0 and "the clip's only step" in body.tpose_frame.how
    result = footfall.ground(pair)
    assert np.allclose(result.grounding.translation[:, [0, 2]], 0.0)
    moving = bvh.parse_bvh(bvh.format_bvh(motion.skeleton, motion.values[100:102], motion.frame_time))
    assert infer_body(moving).tpose_frame.how == "too few frames to tell"


def test_reference_pose_detected_at_30_fps():
    """Every 4th frame of a 120 fps clip: the motion steps 4x further per frame, the jump from
    the whole-degree reference pose to the first frame does not."""
    motion = bvh.load(WALK)
    values = np.concatenate([motion.values[:1], motion.values[4::4]])
    at_30 = bvh.parse_bvh(bvh.format_bvh(motion.skeleton, values, motion.frame_time * 4))
    assert infer_body(at_30).tpose_frame.value == 0
    motion_only = bvh.parse_bvh(bvh.format_bvh(motion.skeleton, values[1:], motion.frame_time * 4))
    assert infer_body(motion_only).tpose_frame.value is None


def test_a_rest_pose_frame_is_a_reference_at_30_fps():
    """Every 4th frame of the DAZ run: its blend-in is gone, frame 0 is its rest pose (angles
    near zero, not whole degrees) and frame 1 already runs: a jump of ~10 typical steps, under
    the 15 of the general rule. Before, the grounding pinned that jump (first 0.5 s: 0.47 m off)."""
    from footfall.evaluate import score, truth_from
    motion = bvh.load(DAZ_RUN)
    at_30 = bvh.parse_bvh(bvh.format_bvh(motion.skeleton, motion.values[::4], motion.frame_time * 4))
    body = infer_body(at_30)
    assert body.tpose_frame.value == 0 and "near-zero" in body.tpose_frame.how
    assert infer_body(bvh.parse_bvh(bvh.format_bvh(motion.skeleton, motion.values[4::4],
                                                   motion.frame_time * 4))).tpose_frame.value is None
    truth = truth_from(at_30, Options())[0]
    stripped_30 = bvh.parse_bvh(strip_bytes(at_30))
    assert score(truth, ground_motion(stripped_30).grounding.translation, 0.0)["drift_pct"] < 10.0


def test_z_up_and_static_root_give_the_same_ground_path():
    plain = ground_motion(bvh.load(WALK))
    wrapped_motion = bvh.parse_bvh(z_up_under_static_root(WALK))
    wrapped = ground_motion(wrapped_motion)
    assert wrapped.body.up.value == "z"
    assert wrapped_motion.skeleton.joints[wrapped.carrier].name == "Hips"
    assert np.abs(wrapped.grounding.translation - plain.grounding.translation).max() < 1e-6
    # the Hips' local channels live under the rotated root: written back they must rebuild the world path
    assert np.abs(wrapped.translation - plain.translation).max() < 1e-6  # Rx(90)^T undoes the Z-up turn


CMU_UNIT = 0.0254 / 0.45  # metres: the cgspeed release's unit


def _every_fourth_after_the_first(motion: bvh.Motion) -> bvh.Motion:
    return bvh.parse_bvh(bvh.format_bvh(motion.skeleton, motion.values[::4][1:], motion.frame_time * 4))


def test_another_studios_skeleton_is_read_like_the_original():
    """Bones along each joint's X (the standing pose lives in the angles, the zero-angle pose is a
    straight line), a joint_Root on the floor carrying the translation, six channels on every joint,
    cm: the units, the up axis, the hips and the feet are those of the original. Before, the
    zero-angle pose set them: CMU units, "the feet are above the hips along z", toe pads 6 cm deep."""
    original = bvh.load(WALK)
    other = bones_along_x(original, CMU_UNIT)
    body = infer_body(other)
    assert body.unit_name == "cm" and body.up.value == "y"
    assert other.skeleton.joints[body.carrier.value].name == "joint_Root"
    hips = leg_root(other.skeleton, body.carrier.value, body.feet)
    assert other.skeleton.joints[hips].name == "Hips"
    plain = infer_body(original)
    assert [p.name for p in body.contact_points] == [p.name for p in plain.contact_points]
    assert all(p.radius == 0 for p in body.contact_points)  # the straight line shows no pads
    up = np.array([0.0, 1.0, 0.0])
    assert rest_stands(_rest_positions(original, 0), 0, plain.feet, up)
    assert not rest_stands(_rest_positions(other, 0), hips, body.feet, up)
    # the link from the floor root to the hips weighs nothing: the same masses as from the hips
    masses = {(other.skeleton.joints[a].name, other.skeleton.joints[b].name): m for a, b, m in segment_masses(other.skeleton, 0)}
    from_hips = {(other.skeleton.joints[a].name, other.skeleton.joints[b].name): m for a, b, m in segment_masses(other.skeleton, hips)}
    assert masses.keys() == from_hips.keys() and all(abs(masses[k] - from_hips[k]) < 1e-12 for k in masses)


@pytest.mark.parametrize("path", [WALK, JUMP], ids=lambda p: p.stem)
def test_another_studios_skeleton_grounds_like_the_original(path):
    """The same capture through both skeletons, stripped and grounded at 30 fps: the same path
    (the stripped joint_Root is static, so the hips below it carry the result in both)."""
    original = _every_fourth_after_the_first(bvh.load(path))
    other = bones_along_x(bvh.load(path), CMU_UNIT)
    plain = ground_motion(bvh.parse_bvh(strip_bytes(original))).grounding
    turned = ground_motion(bvh.parse_bvh(strip_bytes(other))).grounding
    assert plain.flights == turned.flights
    assert np.abs(turned.translation - plain.translation).max() < 1e-3  # metres; angles re-derived to 6 decimals


def test_another_studios_toeless_foot_finds_its_toes_in_the_motion(tmp_path):
    """The DAZ run's feet end at the ball. Its toes' tip lies ahead along the flat foot, which a
    straight-line rest pose does not show: the motion does (the bone's direction along the floor
    while that foot is the lowest). Scored against its own joint_Root by ``footfall eval`` (which
    grounds through the joint the truth came from)."""
    other = bones_along_x(bvh.load(DAZ_RUN), 0.01)
    body = infer_body(other)
    tips = [p for p in body.contact_points if p.name.endswith("(toes)")]
    assert len(tips) == 2 and all(abs(np.linalg.norm(p.local_offset) - 6.35) < 0.2 for p in tips)  # cm, as the rest pose gives
    path = tmp_path / "daz_run_turned.bvh"
    path.write_bytes(bvh.format_bvh(other.skeleton, other.values, other.frame_time))
    row = evaluate_file(path, ["footfall"], Options())
    assert row["methods"]["footfall"]["drift_pct"] < 5.0  # 3.1 (1.1 in its own skeleton)
    assert row["methods"]["footfall"]["v_rmse_m"] < 0.05


def _null_toe_ends(path, freeze_toes: bool = False) -> bvh.Motion:
    """The clip with its toes' End Sites at the toe joints (OFFSET 0 0 0, as Ubisoft LaFAN1's
    skeleton has them), and with ``freeze_toes`` the toe joints held at their median angles
    (LaFAN1's toes keep one angle through the motion)."""
    text = path.read_text()
    for side in ("Left", "Right"):
        at = text.index("End Site", text.index(f"JOINT {side}ToeBase"))
        start = text.index("OFFSET", at)
        end = text.index("\n", start)
        text = text[:start] + "OFFSET 0.00000 0.00000 0.00000" + text[end:]
    motion = bvh.parse_bvh(text.encode())
    if freeze_toes:
        values = motion.values.copy()
        for side in ("Left", "Right"):
            spec = motion.skeleton.joints[motion.skeleton.index(f"{side}ToeBase")]
            columns = [spec.first_channel + k for k in range(len(spec.channels))]
            values[:, columns] = np.median(values[:, columns], axis=0)
        motion = bvh.parse_bvh(bvh.format_bvh(motion.skeleton, values, motion.frame_time))
    return motion


def test_a_toe_end_site_at_the_toe_joint_is_no_toe_tip():
    """A toe End Site of zero length marks no point: the toe joint is the ball, and when it
    bends its tip is added ahead of it, as for a toe-less foot. The run, so cut, grounds like the
    full skeleton (with the End Site as the toes' tip, at the ball, it drifted 33.8 % against
    4.7 %: push-offs pinned the ball rolling forward, as in a toe-less foot); the null End Site
    is neither a point nor a heel pad."""
    from footfall.evaluate import score, truth_from
    truth = truth_from(bvh.load(RUN), Options())[0]
    full = score(truth, ground_motion(bvh.parse_bvh(strip_bytes(bvh.load(RUN)))).grounding.translation, 0.0)
    cut = ground_motion(bvh.parse_bvh(strip_bytes(_null_toe_ends(RUN))))
    assert [(p.name, p.kind) for p in cut.body.contact_points if p.foot == 0] == [
        ("LeftFoot", "ankle"), ("LeftToeBase", "toe"), ("LeftToeBase (toes)", "toe tip")]
    cut_score = score(truth, cut.grounding.translation, 0.0)
    assert cut_score["drift_pct"] < full["drift_pct"] + 1.0
    assert cut_score["h_rmse_m"] < 1.5 * full["h_rmse_m"]


def test_a_toe_that_never_bends_gets_no_tip():
    """LaFAN1's skeleton: toe End Sites at the toe joints, and toes that keep one angle. The
    capture then pivots its rigid foot about the ball (a tip added ahead of it dipped 6 cm below
    the flat foot's level at each push-off of a LaFAN1 walk, and 7 flights appeared in it): the
    feet are ankle and ball, no tip, and the walk so frozen still grounds."""
    from footfall.evaluate import score, truth_from
    frozen = _null_toe_ends(WALK, freeze_toes=True)
    body = infer_body(frozen)
    assert [p.name for p in body.contact_points if p.foot == 0] == ["LeftFoot", "LeftToeBase"]  # the ball ends the foot
    assert not any(p.kind == "heel" for p in body.contact_points)
    truth = truth_from(frozen, Options())[0]
    grounded = ground_motion(bvh.parse_bvh(strip_bytes(frozen)))
    assert grounded.grounding.flights == []
    assert score(truth, grounded.grounding.translation, 0.0)["drift_pct"] < 8.0


def test_a_heel_end_site_is_a_heel_pad_of_its_foot(tmp_path):
    """A heel End Site beside the toes (some studios' skeletons): the foot is still one chain, the
    longest from its ankle, and the heel End Site one more pad of it ("heel"), not a second,
    toe-less foot with virtual toes pointing backwards; the hips, units and up axis are the
    plain walk's, and so, within 1 %, is the path."""
    text = WALK.read_text()
    for side in ("Left", "Right"):
        at = text.index(f"JOINT {side}ToeBase")
        indent = text[text.rindex("\n", 0, at) + 1:at]
        text = text[:at] + f"End Site\n{indent}{{\n{indent}\tOFFSET 0 -0.3 -1.0\n{indent}}}\n{indent}" + text[at:]
    heeled = bvh.parse_bvh(text.encode())
    body = infer_body(heeled)
    plain = infer_body(bvh.load(WALK))
    names = lambda motion, feet: [[motion.skeleton.joints[j].name for j in chain] for chain in feet]  # noqa: E731
    assert names(heeled, body.feet) == names(bvh.load(WALK), plain.feet)
    assert [p.name for p in body.contact_points if p.kind == "heel"] == ["LeftFoot_End", "RightFoot_End"]
    assert not any(p.name.endswith("(toes)") for p in body.contact_points)
    assert heeled.skeleton.joints[leg_root(heeled.skeleton, 0, body.feet)].name == "Hips"
    assert body.unit_name == plain.unit_name and body.up.value == plain.up.value
    travelled = [ground_motion(bvh.parse_bvh(strip_bytes(m))).summary()["distance_m"] for m in (heeled, bvh.load(WALK))]
    assert abs(travelled[0] - travelled[1]) < 0.01 * travelled[1]


@pytest.mark.parametrize("path", BUNDLED, ids=lambda p: p.stem)
def test_the_joint_that_carries_the_translation_changes_nothing(path):
    """The turned clip grounded through its floor root or through the hips below it: the same
    flights, and paths that differ by the hips' height channel alone. Spikes were sought in the
    body-relative points and centre of mass, which rise and fall with the hips under a floor root:
    at 30 fps the 09_06 run's flights came out different (2.5 cm apart)."""
    motion = bvh.load(path)
    turned = bones_along_x(motion, float(infer_body(motion).units.value))
    stripped = bvh.parse_bvh(strip_bytes(turned, joint="joint_Root"))
    hips = turned.skeleton.joints[1].name
    through_root = ground_motion(stripped, Options(joint="joint_Root")).grounding
    through_hips = ground_motion(stripped, Options(joint=hips)).grounding
    assert through_root.flights == through_hips.flights
    apart = through_root.translation - through_hips.translation
    apart[:, 1] += turned.values[:, turned.skeleton.joints[1].channel_column("Yposition")] * 0.01  # cm
    assert np.abs(apart - apart[0]).max() < 1e-6


@pytest.mark.parametrize("unit", ["mm", "cm", "in", "cmu", "m"])
def test_another_studios_skeleton_in_any_units(unit):
    """Its zero-angle pose does not stand, so the units come from the leg's length (hips to toe
    tip, against an adult's ~1.1 m): the bundled walk turned into that form, in each unit."""
    from footfall.body import UNITS_TO_M

    turned = bones_along_x(bvh.load(WALK), CMU_UNIT * 0.01 / UNITS_TO_M[unit])  # file units = `unit`
    body = infer_body(turned)
    assert body.unit_name == unit and body.units.how.startswith("leg length")


@pytest.mark.parametrize("path", BUNDLED, ids=lambda p: p.stem)
def test_a_symmetric_set_pose_is_a_reference_in_any_skeleton(path):
    """CMU's T-pose frame 0 is told by its whole-degree angles; turned into another studio's form
    its angles are no longer whole, and at 30 fps its jump to frame 1 is only ~5-10 typical steps.
    It is still told: left and right feet, knees and hands level (a set pose) and a jump of 3 steps.
    Without it, frame 0 is motion, and stays so. (The DAZ clips blend in over 4 frames at 120 fps,
    which the lead-in rule tells; every 4th frame leaves a T-pose and a jump.)"""
    motion = bvh.load(path)
    scale = float(infer_body(motion).units.value)
    with_pose = infer_body(bones_along_x(motion, scale, step=4, skip=0))
    assert with_pose.tpose_frame.value == 0 and "symmetric" in with_pose.tpose_frame.how
    assert infer_body(bones_along_x(motion, scale, step=4, skip=1)).tpose_frame.value is None


def test_a_clip_cut_in_fast_symmetric_motion_starts_with_motion():
    """The bundled vertical jump at 30 fps, cut to start in its push-off (frame 25): both feet,
    knees and hands are level, as in a set pose, and frame 0 moves 3.5 typical steps to frame 1.
    But the next frames move faster still (2.3 degrees, then 2.7), where a set pose's jump is a
    cut: frame 0 is motion, and the jump grounds within 10 % (24.5 % with frame 0 left out as a
    set pose)."""
    import variants
    from footfall.evaluate import score, truth_from

    clip = variants.cut(variants.decimated(bvh.load(JUMP), 4), 25, 115)
    body = infer_body(clip)
    assert body.tpose_frame.value is None and body.motion_start == 0, body.tpose_frame.how
    truth, _ = truth_from(clip, Options())
    grounding = ground_motion(bvh.parse_bvh(strip_bytes(clip))).grounding
    assert score(truth, grounding.translation, 0.0)["drift_pct"] < 10.0
