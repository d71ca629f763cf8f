"""Files from the wild (issue 25), made from the bundled walk: other axes, comments in the
hierarchy, no legs, five toes, four legs. Each grounds as the walk does, or is refused in a line."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

import variants
from footfall import bvh
from footfall.evaluate import evaluate_motion
from footfall.pipeline import Options, ground_motion, strip_bytes

from conftest import DATA, SHARED, needs_shared

WALK = bvh.load(DATA / "cmu_02_01_walk.bvh")
PLAIN = ground_motion(bvh.parse_bvh(strip_bytes(WALK)))


def _ground(motion: bvh.Motion, **options):
    return ground_motion(bvh.parse_bvh(strip_bytes(motion)), Options(**options))


@pytest.mark.parametrize("matrix, up", [(variants.Y_DOWN_MIRROR, "-y"), (variants.Y_DOWN_TURNED, "-y"),
                                        (variants.Z_UP, "z"), (variants.X_UP, "x"),
                                        (np.array([[1.0, 0, 0], [0, 0, -1], [0, -1, 0]]), "-z")],
                         ids=["y-down-mirrored", "y-down-turned", "z-up", "x-up", "z-down"])
def test_any_signed_up_axis_is_found_and_grounds_as_the_original(matrix, up):
    """A Y-down export (Azure Kinect's, MediaPipe's) was grounded upside down with exit 0, its
    hips 68 cm under the floor; each signed axis is now inferred, and the walk's path and
    heights come out as in its own axes."""
    turned = variants.turned_axes(WALK, matrix)
    result = _ground(turned)
    assert result.body.up.value == up
    ours, theirs = result.grounding.translation, PLAIN.grounding.translation  # canonical frames a turn (or a mirror) apart
    assert np.abs(ours[:, 1] - theirs[:, 1]).max() < 1e-6
    steps = [np.linalg.norm(np.diff(t[:, [0, 2]], axis=0), axis=1) for t in (ours, theirs)]
    assert np.abs(steps[0] - steps[1]).max() < 1e-6
    scores = evaluate_motion(turned, ["footfall"], Options(), name="turned",
                             truth_options=Options(units="cmu", up=up))["methods"]["footfall"]
    assert scores["drift_pct"] < 5.0 and scores["v_rmse_m"] < 0.04


def test_a_given_up_axis_that_stands_the_body_on_its_head_is_refused(tmp_path):
    down = tmp_path / "y_down.bvh"
    down.write_bytes(strip_bytes(variants.turned_axes(WALK, variants.Y_DOWN_TURNED)))
    run = [sys.executable, "-m", "footfall.cli", "ground", str(down), "-o", str(tmp_path / "out.bvh")]
    refused = subprocess.run(run + ["--up", "y"], capture_output=True, text=True)
    assert refused.returncode == 1 and "head is under the feet" in refused.stderr and "--up -y" in refused.stderr
    assert not (tmp_path / "out.bvh").exists()
    accepted = subprocess.run(run + ["--up", "-Y"], capture_output=True, text=True)
    assert accepted.returncode == 0, accepted.stderr
    assert "up axis     -Y: given (--up)" in accepted.stderr


@pytest.mark.parametrize("build", [variants.legless, variants.head_and_hands], ids=["legless", "head-and-hands"])
def test_a_body_without_legs_is_refused_in_one_line(build, tmp_path):
    """A VR rig's head and hands were taken as feet ('leg length 2.57 m') and grounded, exit 0."""
    path = tmp_path / "rig.bvh"
    path.write_bytes(strip_bytes(build(WALK)))
    out = subprocess.run([sys.executable, "-m", "footfall.cli", "ground", str(path), "-o", str(tmp_path / "o.bvh")],
                         capture_output=True, text=True)
    assert out.returncode == 1
    assert out.stderr.count("\n") == 1 and "no legs" in out.stderr, out.stderr


def test_comments_after_end_site_are_read_and_kept():
    """`End Site #name: Head` stopped the parser ("expected '{', found '#name:'")."""
    data = variants.commented(WALK)
    motion = bvh.parse_bvh(data)
    assert [j.name for j in motion.skeleton.joints] == [j.name for j in WALK.skeleton.joints]
    result = _ground(motion)
    assert np.array_equal(result.grounding.translation, PLAIN.grounding.translation)
    written = result.to_bytes()
    assert written.count(b"#name: ") == data.count(b"#name: ") > 0 and b"# written by a synthesis tool" in written


def test_a_five_toed_foot_has_toe_tips_not_heels_before_the_ankle():
    """A video solve's five toe chains: the other toes' tips were taken as heel pads, 13 cm in
    front of the ankle."""
    result = _ground(variants.five_toes(WALK))
    kinds = [p.kind for p in result.body.contact_points]
    assert kinds.count("toe tip") == 10 and "heel" not in kinds
    assert abs(result.summary()["distance_m"] - PLAIN.summary()["distance_m"]) < 0.1


def test_every_leg_that_reaches_the_floor_is_a_foot():
    """Four legs, the front ones named like arms (Truebones' elephant names them Hand): all
    four stand, and the body is grounded as on its hind legs alone."""
    result = _ground(variants.quadruped(WALK))
    assert len(result.body.feet) == 4
    assert any("FrontHand" in result.body.contact_points[k].name for k in range(len(result.body.contact_points)))
    assert abs(result.summary()["distance_m"] - PLAIN.summary()["distance_m"]) < 0.1


def test_four_legs_push_off_into_a_jump_as_two_do():
    """The bundled vertical jump on four legs (each front foot its hind foot moved a constant
    step): the push-off's pendulum was a biped's only, so on four legs the flight kept the
    stance's velocity and the path came out 14.5 % off against the biped's 8.0 (CMU 01_01's
    forward jumps: 8.0 against 2.3). The feet push alike however many: within 1.2x of the biped."""
    jump = bvh.load(DATA / "cmu_02_04_jump_vertical_balance.bvh")
    biped = evaluate_motion(jump, ["footfall"], Options(), None, "jump")["methods"]["footfall"]
    quadruped = evaluate_motion(variants.quadruped(jump), ["footfall"], Options(), None, "quad")["methods"]["footfall"]
    assert quadruped["flights_found"] == biped["flights_found"] == 1
    assert quadruped["drift_pct"] < 1.2 * biped["drift_pct"], (quadruped["drift_pct"], biped["drift_pct"])


def _child(motion: bvh.Motion) -> bvh.Motion:
    """The capture as a child's: 0.55 the size in inches (hips 0.50 m), sqrt(0.55) the time (the
    same motion under the same gravity)."""
    import math

    return variants.scaled(variants.in_units(motion, 0.0254 / 0.45, 0.0254), 0.55, math.sqrt(0.55))


def _read_in_inches_as_a_childs(run: bvh.Motion, told: str) -> None:
    """The run as a child's is read in inches (the units line saying ``told``), unwarned, and
    grounds as the original does; the same run as a tall adult's (1.25x) stays in CMU's unit."""
    import math

    child = _child(run)
    result = _ground(child)
    assert result.body.unit_name == "in" and told in result.body.units.how, result.body.units.how
    assert not [w for w in result.warnings if w.startswith("units unconfirmed")]
    scores = evaluate_motion(child, ["footfall"], Options(), name="child",
                             truth_options=Options(units="in"))["methods"]["footfall"]
    original = evaluate_motion(run, ["footfall"], Options(), name="run")["methods"]["footfall"]
    assert scores["drift_pct"] < 1.2 * original["drift_pct"] + 0.3, (scores["drift_pct"], original["drift_pct"])
    tall = _ground(variants.scaled(run, 1.25, math.sqrt(1.25)))
    assert tall.body.unit_candidates == ("cmu", "in") and tall.body.unit_name == "cmu", tall.body.units.how


def test_a_childs_jump_is_read_in_inches_from_its_flight():
    """Hips 19.7 units: 1.11 m in CMU's unit, 0.50 m in inches. Read as CMU's (the nearer an adult),
    the child's vertical jump had 37 cm of vertical error; its flight falls under gravity only in
    inches, and grounded there as an adult moving alike it scores as the original does."""
    jump = bvh.load(next(p for p in (DATA).glob("cmu_02_04*.bvh")))
    child = _child(jump)
    result = _ground(child)
    assert result.body.unit_name == "in" and "long flights fall" in result.body.units.how
    scores = evaluate_motion(child, ["footfall"], Options(), name="child",
                             truth_options=Options(units="in"))["methods"]["footfall"]
    original = evaluate_motion(jump, ["footfall"], Options(), name="jump")["methods"]["footfall"]
    assert scores["v_rmse_m"] < 0.03
    assert scores["drift_pct"] < 1.2 * original["drift_pct"]


def test_a_childs_run_that_nothing_scales_says_its_units_are_unconfirmed():
    """A child's 0.8 s run (the bundled run's first 100 frames at 0.55 the size, in inches): its
    flights are too short to weigh gravity by, two take-offs give no cadence and it is no walk, so
    the nearer an adult's size stays (CMU's unit, hips 1.15 m). That was said only inside the units
    line; a warning now says the units are unconfirmed and names the other size. A child's jump,
    which its flight scales, and the CMU walk, which only one unit makes human, say nothing."""
    run = variants.cut(bvh.load(next(p for p in DATA.glob("cmu_09_06_run*.bvh"))), 0, 100)
    warned = [w for w in _ground(_child(run)).warnings if w.startswith("units unconfirmed")]
    assert len(warned) == 1 and "0.52 m in in" in warned[0] and "--units" in warned[0], warned
    jump = bvh.load(next(p for p in DATA.glob("cmu_02_04*.bvh")))
    for confirmed in (_child(jump), WALK, _child(WALK)):
        assert not [w for w in _ground(confirmed).warnings if w.startswith("units unconfirmed")]


def test_a_childs_short_run_is_read_in_inches_from_its_flights_cadence():
    """The bundled 1.2 s run as a child's (hips 1.15 m in CMU's unit, 0.52 m in inches): too short
    for the feet's split to repeat steadily (0.01 against 0.9), it stayed in CMU's unit with the
    warning and its path came out 21 % off. Its take-offs come every 0.27 s, within 1 % of each
    other, only in inches (read 2.2x too big, the grounding's take-offs come up to 33 % off their
    median interval): two steps are a stride, and by the run's law it is a 0.70 m hip height's. The
    same run as a tall adult's (1.25x: hips 1.18 m in CMU's unit, 0.53 m in inches, both a human's)
    stays in CMU's, where its cadence gives a 1.59 m hip height's (0.32 off in log, within 0.4)."""
    _read_in_inches_as_a_childs(bvh.load(next(p for p in DATA.glob("cmu_09_06_run*.bvh"))), "flights' cadence")


def test_a_child_no_adult_could_be_is_read_in_inches():
    """The bundled walk as an older child's (0.65 the size in inches: hips 0.60 m; in CMU's unit
    1.33 m, no human's). CMU's unit lies nearer an adult's 0.92 m in log (0.37 against 0.43), and
    was taken with inches the only candidate, so the motion was never asked: the walk came out in a
    giant's physics. The nearer an adult's now stands against the human one, and the walk's stride
    (by dynamic similarity, a 0.55 m hip height's) reads it in inches. A CMU rig scaled 1.4x has the
    same numbers, and stays in CMU's unit where its motion does not say otherwise."""
    import math

    child = variants.scaled(variants.in_units(WALK, 0.0254 / 0.45, 0.0254), 0.65, math.sqrt(0.65))
    result = _ground(child)
    assert result.body.unit_candidates == ("cmu", "in"), result.body.units.how
    assert result.body.unit_name == "in" and "dynamic similarity" in result.body.units.how, result.body.units.how
    scores = evaluate_motion(child, ["footfall"], Options(), name="child",
                             truth_options=Options(units="in"))["methods"]["footfall"]
    original = evaluate_motion(WALK, ["footfall"], Options(), name="walk")["methods"]["footfall"]
    assert scores["drift_pct"] < 1.2 * original["drift_pct"] + 0.3, (scores["drift_pct"], original["drift_pct"])
    assert scores["v_rmse_m"] < 0.03


def test_a_toddlers_run_read_as_an_adults_is_told_it_may_be_smaller():
    """The bundled run as a toddler's (0.45 the size in inches: hips 0.42 m, under a human's
    0.45 m, and 0.94 m in CMU's unit, an adult's numbers): only CMU's unit gives a human, so the
    file reads as an adult's, and only its timing objects: the supported body falls 0.9 g beyond
    gravity. The warning named a lower frame rate alone; the same falls stay within gravity with
    the lengths in inches, and it now says so. A jump played 4x too fast falls 16x too hard, which
    no common unit explains (in centimetres its hips would be 0.16 m): its warning names the rate."""
    import math

    run = bvh.load(next(p for p in DATA.glob("cmu_09_06_run*.bvh")))
    toddler = variants.scaled(variants.in_units(run, 0.0254 / 0.45, 0.0254), 0.45, math.sqrt(0.45))
    result = _ground(toddler)
    warned = [w for w in result.warnings if "faster than gravity allows" in w]
    assert result.body.unit_name == "cmu" and len(warned) == 1, result.warnings
    assert "in inches its hip height is 0.42 m" in warned[0] and "--units in" in warned[0], warned
    jump = bvh.load(next(p for p in DATA.glob("cmu_02_04*.bvh")))
    fast = bvh.parse_bvh(bvh.format_bvh(jump.skeleton, jump.values, jump.frame_time / 4))
    warned = [w for w in _ground(fast).warnings if "faster than gravity allows" in w]
    assert len(warned) == 1 and "likely about 120 fps" in warned[0] and "--units" not in warned[0], warned


@needs_shared
def test_a_childs_leap_reaching_down_twice_in_the_air_is_one_flight():
    """CMU 05_16's grand jete (its flight 192-239) as a child's: the leg reaching down in the air
    splits it into three coarse flights (197-220, 226-231, 236-301), the adult's into two. Past the
    brief touch-down the landing was searched up to the next coarse flight's end only, so it landed
    at 227 and the next flight swallowed a stance: drift 55.7 %, vertical RMSE 16 cm (the original:
    1.4 %). A touch-down shorter than an impact (40 ms) is no support: the landing is searched past
    it too, and the child's leap comes out 2.6 % and 1.7 cm (still over 1.2x the original's drift)."""
    leap = bvh.load(SHARED / "cmu_05_16_dance_jete_en_tournant.bvh")
    child = _child(leap)
    flights = _ground(child).grounding.flights
    assert any(k <= 196 and 236 <= n <= 245 for k, n in flights), flights
    scores = evaluate_motion(child, ["footfall"], Options(), name="child",
                             truth_options=Options(units="in"))["methods"]["footfall"]
    assert scores["drift_pct"] < 4.0 and scores["v_rmse_m"] < 0.03, scores


def test_a_childs_walk_is_read_in_inches_from_its_stride():
    """A walk has no flight to weigh the scale by. Read in CMU's unit (hips 1.13 m, the nearer an
    adult's) the child's walk strides every 0.82 s, a 0.47 m hip height's stride by dynamic
    similarity: inches (0.51 m) fit it, and the walk then grounds as the original does."""
    child = _child(WALK)
    result = _ground(child)
    assert result.body.unit_name == "in" and "dynamic similarity" in result.body.units.how
    # the knees were measured in the first unit read: 2.2x too long, "13 cm below the floor"
    assert not any("below the floor" in w for w in result.warnings) and not result.sinking.any()
    scores = evaluate_motion(child, ["footfall"], Options(), name="child",
                             truth_options=Options(units="in"))["methods"]["footfall"]
    original = evaluate_motion(WALK, ["footfall"], Options(), name="walk")["methods"]["footfall"]
    assert scores["drift_pct"] < 1.2 * original["drift_pct"] + 0.3


@needs_shared
def test_a_childs_run_is_read_in_inches_from_its_stride():
    """CMU 02_03's jog as a child's (hips 1.13 m in CMU's unit, 0.51 m in inches): its flights are
    too short to weigh gravity by and it is no walk, so it was read in CMU's unit, its path 12 % off
    (the original: 2.7 %). Each unit judged on its own grounding, a run's stride by the run's law
    (Alexander's lambda = 2.3 Fr^0.3), inches fit it: 2.04 hip heights every 0.53 s, a 0.45 m hip
    height's; read in CMU's unit the giant's grounding strides 1.67, a 0.34 m one's."""
    # the same run as a tall adult's (1.25x: hips 1.15 m in CMU's unit, 0.52 m in inches) stays in CMU's
    _read_in_inches_as_a_childs(bvh.load(SHARED / "cmu_02_03_run_jog.bvh"), "in in (a run)")


def test_a_tall_adults_walk_stays_in_cmus_unit():
    """The same walk as a tall adult's (1.25x: hips 1.15 m in CMU's unit, 0.52 m in inches, both a
    human's): its stride, every 1.23 s, is a 1.06 m hip height's, so CMU's unit stays."""
    import math

    tall = _ground(variants.scaled(WALK, 1.25, math.sqrt(1.25)))
    assert tall.body.unit_candidates == ("cmu", "in")
    assert tall.body.unit_name == "cmu" and "dynamic similarity" in tall.body.units.how


def test_a_character_scaled_twice_in_its_rig_is_read_at_an_adults_size():
    """A 2x character in cm has hips 1.99 m up, no human's: read as cm its flights and pads were a
    giant's (drift 4.9 % against 1.4 %); no common unit gives a human's size, so the scale that
    gives an adult's is taken (0.005 m per unit), and the report says so."""
    giant = variants.scaled(variants.in_units(WALK, 0.0254 / 0.45, 0.01), 2.0)
    result = _ground(giant)
    assert abs(float(result.body.units.value) / 0.005 - 1.0) < 0.05
    assert "no common unit gives a human's" in result.body.units.how
    scores = evaluate_motion(giant, ["footfall"], Options(), name="giant",
                             truth_options=Options(units=0.005))["methods"]["footfall"]
    assert scores["v_rmse_m"] < 0.03 and scores["drift_pct"] < 5.0


def test_given_units_that_make_no_human_are_warned_of():
    """--units m on the CMU walk: hips 16 m high, 54.7 m travelled and 8 flights, without a word."""
    result = _ground(WALK, units="m")
    assert any("no human's" in w and "cmu" in w for w in result.warnings)
    assert not any("no human's" in w for w in _ground(WALK, units="cmu").warnings)


def test_a_leg_that_ends_at_the_ankle_gets_a_foot():
    """Toes and ball removed (Kinect-style rigs): the ankle was the only point, and the bundled
    fast run drifted 42 %; a rigid foot is added where the body's forward puts the ball and the
    toes' tip (CMU's proportions of the shank), and the run grounds as its own skeleton does."""
    run = bvh.load(next(p for p in DATA.glob("cmu_09_06*.bvh")))
    ankle = variants.ankle_only(run)
    result = _ground(ankle)
    assert [p.kind for p in result.body.contact_points] == ["ankle", "toe", "toe tip"] * 2
    ball = result.body.contact_points[1]
    assert ball.local_offset[2] > 0  # ahead of the ankle: CMU's toes point along +Z
    scores = evaluate_motion(ankle, ["footfall"], Options(), name="ankle")["methods"]["footfall"]
    own = evaluate_motion(run, ["footfall"], Options(), name="run")["methods"]["footfall"]
    assert scores["drift_pct"] < 1.3 * own["drift_pct"]


def test_units_given_that_the_flights_contradict_are_questioned():
    """Issue 25: a given --units is checked against the motion too. The bundled vertical jump as a
    child's capture in inches (0.55 the size, sqrt(0.55) the time): given as CMU's unit, its long
    flight falls at 0.34 g in it and at 0.94 g in inches, and the report says so, naming inches;
    given in inches, nothing. The adult take given in inches falls at 0.52 g (and at g in CMU's
    unit); given in CMU's unit, nothing. A flight off gravity alone is no contradiction (a hang, a
    cartwheel): another human-sized unit must explain it."""
    import math

    adult = bvh.load(DATA / "cmu_02_04_jump_vertical_balance.bvh")
    child = variants.scaled(variants.in_units(adult, 0.05644, 0.0254), 0.55, math.sqrt(0.55))

    def questioned(motion, units) -> list[str]:
        result = ground_motion(bvh.parse_bvh(strip_bytes(motion)), Options(units=units))
        return [w for w in result.warnings if "contradict the motion" in w]

    told = questioned(child, "cmu")
    assert len(told) == 1 and "in inches" in told[0] and "check --units" in told[0], told
    assert not questioned(child, "in")
    told = questioned(adult, "in")
    assert len(told) == 1 and "in CMU" in told[0], told
    assert not questioned(adult, "cmu")
