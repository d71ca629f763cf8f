"""Floor work: a body on its hands, knees or seat is carried by them, not pushed through the floor.

The bundled crawl (CMU 111_03, every 4th frame of 2.7 s: squatting down onto hands and feet, then
crawling forward on them) keeps its true translation, so every check here is against the capture.
"""

import numpy as np
import pytest

from conftest import DATA, stripped
from footfall import bvh
from footfall.cli import app
from footfall.evaluate import evaluate_motion
from footfall.pipeline import Options, ground_motion, strip_bytes

CRAWL = DATA / "cmu_111_03_crawl_excerpt_30fps.bvh"
WALK = DATA / "cmu_02_01_walk.bvh"


def _scores(path, contacts):
    row = evaluate_motion(bvh.load(path), ["footfall"], Options(contacts=contacts), None, path.name)
    return row["methods"]["footfall"]


def test_a_crawl_is_carried_on_its_hands_by_default():
    """On its feet alone the crawling body's hands and fingers go 2-4 cm through the floor in 13
    frames, and the body, pinned on the squatting feet only, drifts 62 % of its 0.47 m path. By
    default footfall sees the body under the floor and lets the hands carry it: no joint more than
    2 cm under the floor, and the drift falls by more than half (19 %: the squat's heel-to-toe roll
    still moves the body 8 cm while the hands come down)."""
    feet, auto = _scores(CRAWL, "feet"), _scores(CRAWL, None)
    assert feet["below_floor_frames"] >= 10, feet
    assert auto["below_floor_frames"] == 0, auto
    assert auto["drift_pct"] < min(25.0, feet["drift_pct"] / 2), (auto["drift_pct"], feet["drift_pct"])
    result = ground_motion(stripped(CRAWL))
    how = result.contacts_how
    assert how.startswith("feet, and") and "hands 3" in how, how  # the hands come down at about frame 38
    assert result.summary()["contacts_how"] == how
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


def test_the_report_says_what_carried_the_body(tmp_path):
    from typer.testing import CliRunner
    source = tmp_path / "crawl.bvh"
    source.write_bytes(strip_bytes(bvh.load(CRAWL)))
    out = CliRunner().invoke(app, ["ground", str(source), "-o", str(tmp_path / "out.bvh")])
    assert out.exit_code == 0, out.output
    line = next(l for l in out.output.splitlines() if l.strip().startswith("floor work"))
    assert "hands" in line and "under the floor (frames" in line, line
    refused = CliRunner().invoke(app, ["ground", str(source), "-o", str(tmp_path / "x.bvh"), "--contacts", "knees"])
    assert refused.exit_code == 2 and "auto, feet, ends or all" in refused.output


@pytest.mark.parametrize("contacts", ["feet", "all"])
def test_a_given_contacts_is_used_as_given(contacts):
    result = ground_motion(stripped(CRAWL), Options(contacts=contacts))
    assert result.contacts_how == contacts
    assert np.all(np.isfinite(result.translation))


def test_the_floor_work_line_gives_the_hands_planted_runs():
    """The report's ranges are the hands' planted runs, [start, stop) as everywhere."""
    from footfall.pipeline import _runs

    result = ground_motion(stripped(CRAWL))
    hands = [k for k, p in enumerate(result.body.contact_points) if p.kind == "hand"]
    down = (result.grounding.contact[:, hands].max(axis=1) > 0.5) & ~result.grounding.airborne
    expected = ", ".join(f"{a}-{b}" for a, b in _runs(down)[:4])
    assert f"hands {expected}" in result.contacts_how, (expected, result.contacts_how)


def test_an_arm_standing_as_a_leg_has_no_knee():
    """The crawl's left arm is down a quarter of the time: it stands as a leg (its hand a foot),
    but its wrist is no kneecap."""
    points = ground_motion(stripped(CRAWL), Options(contacts="all")).body.contact_points
    from footfall.body import _HAND_NAME
    assert not [p.name for p in points if p.kind == "knee" and _HAND_NAME.search(p.name)]
    assert sum(p.kind == "knee" for p in points) == 2
