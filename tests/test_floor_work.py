"""Floor work: a body on its hands, knees or seat is carried by them, not pushed through the floor.

The bundled crawl (CMU 111_03, every 4th frame of 2.7 s: squatting down onto hands and feet, then
crawling forward on them) keeps its true translation, so every check here is against the capture.
"""

import numpy as np
import pytest

from conftest import DATA, needs_shared, stripped
from footfall import bvh
from footfall.cli import app
from footfall.evaluate import evaluate_motion
from footfall.pipeline import Options, ground_motion, strip_bytes

CRAWL = DATA / "cmu_111_03_crawl_excerpt_30fps.bvh"
BARS = DATA / "cmu_01_14_monkey_bars_excerpt.bvh"  # with --no-hang its hips go under the floor: floor work
WALK = DATA / "cmu_02_01_walk.bvh"


def _scores(path, contacts):
    row = evaluate_motion(bvh.load(path), ["footfall"], Options(contacts=contacts), None, path.name)
    return row["methods"]["footfall"]


def test_a_crawl_stands_on_both_hands():
    """The crawl's hands are down with its feet for most of the take: both stand as legs, as a
    quadruped's front legs do, though one spine carries them (the legs were told apart by the joint
    below the hips, the spine for both, so one hand stood and the other sank 2-4 cm through the
    floor until floor work carried it: 18.6 % drift, 4.7 cm vertical RMSE, paper-pin 17.0 %). On
    four limbs: no joint more than 2 cm under the floor, and better than paper-pin."""
    result = ground_motion(stripped(CRAWL))
    names = {result.body.contact_points[k].name for k in range(len(result.body.contact_points))}
    assert len(result.body.feet) == 4 and {"LeftHandIndex1_End", "RightHandIndex1_End"} <= names, names
    assert result.contacts_how == "feet"
    assert not result.grounding.footholds  # a hand's pads against a foot's are no step (13.5 cm, pooled)
    ours = _scores(CRAWL, None)
    pin = evaluate_motion(bvh.load(CRAWL), ["paper-pin"], Options(), None, CRAWL.name)["methods"]["paper-pin"]
    assert ours["below_floor_frames"] == 0, ours
    assert ours["drift_pct"] < min(15.0, pin["drift_pct"]) and ours["v_rmse_m"] < 0.04, (ours, pin)
    assert not [w for w in result.warnings if "below the floor" in w]


def test_a_body_on_its_feet_keeps_the_feet_alone():
    """Where the feet carry the body, auto is feet: the same file, byte for byte."""
    clip = stripped(WALK)
    auto, feet = ground_motion(clip), ground_motion(clip, Options(contacts="feet"))
    assert auto.contacts_how == "feet"
    assert auto.to_bytes() == feet.to_bytes()


def test_all_adds_knees_hands_elbows_and_the_seat():
    kinds = {p.kind for p in ground_motion(stripped(CRAWL), Options(contacts="all")).body.contact_points}
    assert {"knee", "hand", "elbow", "seat"} <= kinds, kinds
    feet_kinds = {p.kind for p in ground_motion(stripped(WALK), Options(contacts="feet")).body.contact_points}
    assert feet_kinds <= {"ankle", "toe", "toe tip", "heel"}, feet_kinds


def test_an_unknown_contacts_is_refused(tmp_path):
    from typer.testing import CliRunner
    source = tmp_path / "crawl.bvh"
    source.write_bytes(strip_bytes(bvh.load(CRAWL)))
    refused = CliRunner().invoke(app, ["ground", str(source), "-o", str(tmp_path / "x.bvh"), "--contacts", "knees"])
    assert refused.exit_code == 2 and "auto, feet, ends or all" in refused.output


def test_the_report_says_what_carried_the_body(tmp_path):
    """The monkey-bar excerpt with --no-hang (the hands may not hold it) leaves its hips under the
    floor on its feet alone while it hangs; by default floor work lets the seat carry it there,
    and the report's floor-work line says where the feet alone failed and what carried the body."""
    from typer.testing import CliRunner
    source = tmp_path / "bars.bvh"
    source.write_bytes(strip_bytes(bvh.load(BARS)))
    out = CliRunner().invoke(app, ["ground", str(source), "-o", str(tmp_path / "out.bvh"), "--no-hang"])
    assert out.exit_code == 0, out.output
    line = next(l for l in out.output.splitlines() if l.strip().startswith("floor work"))
    assert "under the floor (frames 0-" in line and "seats" in line, line
    feet = ground_motion(stripped(BARS), Options(hang=False, contacts="feet"))
    assert feet.sinking.sum() * feet.frame_time >= 0.1 and feet.contacts_how == "feet"


def test_the_floor_work_line_gives_the_parts_planted_runs():
    """The report's ranges are the carrying part's planted runs, [start, stop) as everywhere."""
    from footfall.pipeline import _runs

    result = ground_motion(stripped(BARS), Options(hang=False))
    seats = [k for k, p in enumerate(result.body.contact_points) if p.kind == "seat"]
    down = (result.grounding.contact[:, seats].max(axis=1) > 0.5) & ~result.grounding.airborne
    expected = ", ".join(f"{a}-{b}" for a, b in _runs(down)[:4])
    assert expected and f"seats {expected}" in result.contacts_how, (expected, result.contacts_how)


@pytest.mark.parametrize("contacts", ["feet", "all"])
def test_a_given_contacts_is_used_as_given(contacts):
    result = ground_motion(stripped(CRAWL), Options(contacts=contacts))
    assert result.contacts_how == contacts
    assert np.all(np.isfinite(result.translation))


def test_an_arm_standing_as_a_leg_has_no_knee():
    """The crawl's arms are down most of the time: they stand as legs (their hands feet), but
    their wrists are no kneecaps."""
    points = ground_motion(stripped(CRAWL), Options(contacts="all")).body.contact_points
    from footfall.body import _HAND_NAME
    assert not [p.name for p in points if p.kind == "knee" and _HAND_NAME.search(p.name)]
    assert sum(p.kind == "knee" for p in points) == 2


@needs_shared
def test_a_glitch_frame_is_lifted_out_of_the_floor(monkeypatch):
    """CMU 01_14 at 30 fps: frame 514 is a capture glitch (the true root drops 8 cm for that frame
    and the left leg stretches 5.7 cm, its toe tip 7 cm under the true floor). The grounding
    smooths the spike over, so the toe tip went 4.2 cm under footfall's floor there. Nothing goes
    through the floor: that frame is lifted until no joint is more than 2 cm under it, the report
    says so, and no other frame moves."""
    import variants

    from conftest import SHARED
    from footfall.evaluate import truth_from

    motion = variants.decimated(bvh.load(SHARED / "cmu_01_14_playground_climb_jump_down.bvh"), 4)
    result = ground_motion(bvh.parse_bvh(strip_bytes(motion)))
    truth, _ = truth_from(motion, Options(), flights=[])
    lowest = (truth.joints[:, :, 1] + result.grounding.translation[:, None, 1]).min(axis=1)
    assert lowest[truth.first:].min() >= -0.02
    lifted = [w for w in result.warnings if w.startswith("lifted the body")]
    assert len(lifted) == 1 and "(514-515)" in lifted[0], result.warnings
    from footfall import pipeline

    monkeypatch.setattr(pipeline, "_floor_lift", lambda lowest, *_: np.zeros(len(lowest)))
    unlifted = ground_motion(bvh.parse_bvh(strip_bytes(motion))).grounding.translation
    moved = np.flatnonzero(result.grounding.translation[:, 1] != unlifted[:, 1])
    assert moved.tolist() == [514] and 0.0 < result.grounding.translation[514, 1] - unlifted[514, 1] < 0.03
    assert np.array_equal(result.grounding.translation[:, [0, 2]], unlifted[:, [0, 2]])
