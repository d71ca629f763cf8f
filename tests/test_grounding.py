"""Grounding on real captures, stripped of their translation and scored against it."""

from __future__ import annotations

import numpy as np
import pytest

from footfall import bvh
from footfall.evaluate import score, truth_from
from footfall.grounding import METHODS
from footfall.pipeline import Options, ground_motion

from conftest import BUNDLED, SHARED, SHARED_CLIPS, flights_of, manifest, needs_shared, stripped

WALK = next(p for p in BUNDLED if "02_01_walk" in p.name)
JUMP = next(p for p in BUNDLED if "02_04_jump" in p.name)
RUN = next(p for p in BUNDLED if "09_06_run" in p.name)


def _true_path_m(path) -> float:
    motion = bvh.load(path)
    truth, _ = truth_from(motion, Options())
    return float(np.linalg.norm(np.diff(truth.translation[truth.first:, [0, 2]], axis=0), axis=1).sum())


def _walks():
    clips = [WALK] + [p for p in SHARED_CLIPS if "walk" in p.name and "uneven" not in p.name]
    return sorted(set(clips), key=lambda p: p.name)


@pytest.mark.parametrize("path", _walks(), ids=lambda p: p.name)
def test_walk_path_length_within_ten_percent(path):
    result = ground_motion(stripped(path))
    first = result.body.tpose_frame.value == 0
    path_m = np.linalg.norm(np.diff(result.grounding.translation[int(first):, [0, 2]], axis=0), axis=1).sum()
    true_m = _true_path_m(path)
    assert abs(path_m - true_m) / true_m < 0.10, (path_m, true_m)


def _lowest_foot_height(result) -> np.ndarray:
    """World height of the lowest foot point per frame, metres, as the written file has it."""
    grounded = result.motion
    truth, _ = truth_from(grounded, Options())
    return (truth.points[..., 1] + truth.translation[:, None, 1]).min(axis=1)


def test_jump_leaves_the_floor_in_its_flight_frames():
    (a, b), = flights_of(manifest()[JUMP.name])
    clip = stripped(JUMP)
    result = ground_motion(clip)
    ours = result.grounding.clearance  # the lowest foot pad (heel, ball, toe) above the floor
    glued = _lowest_foot_height(ground_motion(clip, Options(method="paper-pin")))
    middle = slice(a + (b - a) // 4, b - (b - a) // 4)
    assert ours[middle].min() > 0.05  # airborne: feet at least 5 cm up through the middle half
    assert np.abs(glued[middle]).max() < 1e-6  # the paper's pinning keeps a foot on the floor
    assert np.abs(ours[a - 30:a - 10]).max() < 0.005  # on the floor before take-off
    assert result.grounding.airborne[middle].all()


def test_run_flights_are_found_where_the_capture_has_them():
    true_flights = flights_of(manifest()[RUN.name])
    result = ground_motion(stripped(RUN))
    airborne = result.grounding.airborne
    for a, b in true_flights:
        assert airborne[a:b].mean() > 0.5, (a, b, result.grounding.flights)


def test_reference_pose_does_not_throw_the_body():
    result = ground_motion(stripped(WALK))
    t = result.grounding.translation
    assert np.array_equal(t[0, [0, 2]], t[1, [0, 2]])
    assert np.linalg.norm(t[2, [0, 2]] - t[1, [0, 2]]) < 0.02  # 2 cm at most between two motion frames


def test_footfall_keeps_every_contact_pad_out_of_the_floor():
    result = ground_motion(stripped(RUN))
    assert result.grounding.clearance.min() > -1e-9
    assert _lowest_foot_height(result).min() > -0.005  # joint centres too (pads are >= 0)


@pytest.mark.parametrize("method", ["paper-pin", "paper-inertia"])
def test_paper_methods_keep_their_end_site_pivots_out_of_the_floor(method):
    result = ground_motion(stripped(RUN), Options(method=method))
    grounded = result.motion
    from footfall.kinematics import forward_kinematics
    ends = [i for i, j in enumerate(grounded.skeleton.joints) if j.is_end_site]
    world = forward_kinematics(grounded, carrier=-1).positions[:, ends] @ result.body.canonical.T
    # with two End Sites down (within 1 cm), the paper pins the one still down in the next
    # frame, so the other may be up to that tolerance below the floor
    assert world[..., 1].min(axis=1).min() > -0.0101


def test_footfall_beats_the_paper_on_the_run():
    motion = bvh.load(RUN)
    truth, _ = truth_from(motion, Options(), flights=flights_of(manifest()[RUN.name]))
    clip = stripped(RUN)
    drift = {m: score(truth, ground_motion(clip, Options(method=m)).grounding.translation, 0)["drift_pct"]
             for m in ("footfall", "paper-pin")}
    assert drift["footfall"] < drift["paper-pin"]


@needs_shared
@pytest.mark.parametrize("path", SHARED_CLIPS, ids=lambda p: p.name)
def test_every_shared_clip_grounds(path):
    result = ground_motion(stripped(path))
    assert np.all(np.isfinite(result.translation))
    assert result.body.unit_name in ("cmu", "cm")
