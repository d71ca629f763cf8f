"""The Python API as a new user meets it: ground() on a path or a Motion, Options positional,
world joint positions, named contacts and phases, units and rates named, short reprs."""

import re

import numpy as np
import pytest

import footfall
from conftest import DATA, stripped
from footfall.pipeline import strip_bytes

WALK = DATA / "cmu_02_01_walk.bvh"
SAMPLE = DATA / "sample_walk_in_place.bvh"


def test_ground_takes_a_path_or_a_motion_and_options():
    by_path = footfall.ground(str(SAMPLE))
    by_motion = footfall.ground(footfall.load(SAMPLE))
    assert by_path.to_bytes() == by_motion.to_bytes()
    given = footfall.ground(SAMPLE, footfall.Options(units="cmu"), method="paper-pin")
    assert given.grounding.method == "paper-pin" and given.body.units.how.startswith("given")
    with pytest.raises(TypeError, match="Motion .* or a BVH file's path"):
        footfall.ground(123)
    with pytest.raises(TypeError, match="footfall.Options"):
        footfall.ground(SAMPLE, {"units": "cm"})


def test_parse_bvh_takes_text_or_bytes():
    data = SAMPLE.read_bytes()
    assert footfall.parse_bvh(data.decode()).n_frames == footfall.parse_bvh(data).n_frames == 344
    with pytest.raises(TypeError, match="footfall.load reads a file"):
        footfall.parse_bvh(SAMPLE)


def test_joint_positions_are_the_worlds_in_file_units_and_in_metres():
    """The capture's own joint positions: its toes stand on the floor (y within 5 cm of 0 in
    metres at their lowest), its hips 0.9-1.0 m up; the grounded sample's are the same body moved:
    its root is the written translation, and every joint keeps its offset from the root."""
    motion = footfall.load(WALK)
    positions = motion.joint_positions()
    assert positions.shape == (motion.n_frames, len(motion.skeleton.joints), 3)
    toe = motion.skeleton.index("LeftToeBase")
    result = footfall.ground(stripped(WALK))
    metres = result.metres_per_unit
    assert abs(positions[1:, toe, 1].min() * metres) < 0.05
    assert 0.85 < np.median(positions[1:, 0, 1]) * metres < 1.05
    grounded = result.joint_positions()
    np.testing.assert_allclose(grounded[:, 0], result.translation, atol=1e-6)  # the ROOT carries it (6 decimals written)
    relative = grounded - grounded[:, :1]
    np.testing.assert_allclose(relative, result.joint_positions(grounded=False) -
                               result.joint_positions(grounded=False)[:, :1], atol=1e-6)
    np.testing.assert_allclose(result.joint_positions(metres=True), grounded * metres)
    assert motion.joint_positions(["LeftToeBase"]).shape == (motion.n_frames, 1, 3)


def test_planted_contacts_are_named_and_stand_still():
    """A planted foot does not slide: over the frames ``planted`` names, the grounded ankle moves
    under 2 cm/frame at 120 fps (it swings 1-6 cm/frame); ``phases`` are planted's runs."""
    result = footfall.ground(stripped(WALK))
    assert set(result.planted) == {"LeftFoot", "RightFoot"}
    positions = result.joint_positions(metres=True)
    for foot, planted in result.planted.items():
        ankle = result.source.skeleton.index(foot)
        speed = np.linalg.norm(np.diff(positions[:, ankle, [0, 2]], axis=0), axis=1)
        still = planted[:-1] & planted[1:]
        assert np.median(speed[still]) < 0.005 < np.median(speed[~planted[:-1] & ~planted[1:]]), foot
        for start, stop in result.phases[foot]:
            assert planted[start:stop].mean() > 0.75  # a phase is planted through, its flickers aside
    assert set(result.contact_weights) == {p.name for p in result.body.contact_points}
    assert result.summary()["contact_phases"] == result.phases


def test_units_and_rates_are_named():
    result = footfall.ground(stripped(WALK))
    assert result.fps == pytest.approx(120.0, rel=1e-3) and result.source.fps == pytest.approx(120.0, rel=1e-3)
    assert result.metres_per_unit == pytest.approx(0.0254 / 0.45)
    assert "metres" in footfall.Result.__doc__ and "[start, stop)" in footfall.Result.__doc__


def test_reprs_are_short():
    result = footfall.ground(footfall.parse_bvh(strip_bytes(footfall.load(WALK))))
    for thing in (result, result.source, result.grounding):
        assert len(repr(thing)) < 300, repr(thing)
    assert "344 frames at 120 fps" in repr(result)


def test_a_stance_is_one_phase():
    """A foot's weight flickers across 0.5 as it rolls heel to toe; a phase is the stance, so
    between two phases of one foot lies a swing (0.3 s or more in a walk), never a flicker."""
    result = footfall.ground(stripped(WALK))
    for foot, phases in result.phases.items():
        gaps = [b2 - a1 for (_, a1), (b2, _) in zip(phases, phases[1:])]
        assert gaps and min(gaps) * result.frame_time > 0.3, (foot, phases)


@pytest.mark.parametrize("field, value, says", [
    ("contacts", "knees", "unknown --contacts 'knees'; use auto, feet, ends or all"),
    ("floor", "bumpy", "unknown --floor 'bumpy'"),
    ("ground", "a", "--ground is metres, a number, not 'a'"),
    ("ground", float("nan"), "--ground is metres"),
    ("sole", -0.01, "--sole is metres of sole under the feet, 0 to 0.2"),
    ("smooth", "yes", "smooth is True or False"),
    ("hang", None, "hang is True or False, not None"),
])
def test_options_refuse_a_value_no_option_takes(field, value, says):
    """Options checks its values as the command line does: the API took contacts="knees" (and
    grounded the feet alone), floor="bumpy", smooth="yes" without a word, and ground="a" failed
    inside numpy. Through Options(...) and through ground()'s keyword overrides alike."""
    with pytest.raises(ValueError, match=re.escape(says)):
        footfall.Options(**{field: value})
    with pytest.raises(ValueError, match=re.escape(says)):
        footfall.ground(SAMPLE, **{field: value})


def test_options_take_every_value_the_command_line_gives():
    for contacts in (None, "auto", "feet", "ends", "all"):
        assert footfall.Options(contacts=contacts).contacts == contacts
    for floor in ("auto", "flat", "terrain"):
        footfall.Options(floor=floor)
    footfall.Options(ground=-0.015, sole=0.01, tpose=np.bool_(True), smooth=False, loop=None, hang=False, hold_toes=True)


def test_ground_names_a_files_contents_and_save_makes_its_folder(tmp_path):
    """A BVH file's text or bytes passed as the path (read it and pass it on) is told to go
    through parse_bvh, not read as a file name ("File name too long"); save() writes into a
    folder it makes, as ``ground -o`` does (it failed on a hidden temporary file's name)."""
    for contents in (SAMPLE.read_bytes(), SAMPLE.read_text()):
        with pytest.raises(TypeError, match=re.escape("footfall.ground(footfall.parse_bvh(data))")):
            footfall.ground(contents)
    result = footfall.ground(footfall.parse_bvh(SAMPLE.read_bytes()))
    target = tmp_path / "new" / "deeper" / "walk.bvh"
    footfall.save(result, target)
    assert target.read_bytes() == result.to_bytes()
    assert [p.name for p in target.parent.iterdir()] == ["walk.bvh"]  # no temporary file left
