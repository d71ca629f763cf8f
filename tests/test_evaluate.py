"""The metric code on cases with known answers, on a real capture's truth."""

from __future__ import annotations

import numpy as np
import pytest

from footfall import bvh
from footfall.evaluate import classify, oracle_translation, score, truth_from
from footfall.pipeline import Options

from conftest import BUNDLED, flights_of, manifest

JUMP = next(p for p in BUNDLED if "02_04_jump" in p.name)


@pytest.fixture(scope="module")
def truth():
    return truth_from(bvh.load(JUMP), Options(), flights=flights_of(manifest()[JUMP.name]))[0]


def test_the_truth_scores_zero(truth):
    s = score(truth, truth.translation, 0.0)
    for key in ("h_rmse_m", "final_h_err_m", "drift_pct", "v_rmse_m", "flight_v_rmse_m", "apex_err_m",
                "floor_offset_m", "v_rmse_aligned_m", "flight_v_rmse_aligned_m", "apex_err_aligned_m"):
        assert s[key] == pytest.approx(0.0, abs=1e-12), key
    assert s["skate_mps"] == pytest.approx(s["skate_truth_mps"])
    assert s["skate_planted_mps"] == pytest.approx(s["skate_planted_truth_mps"])
    assert s["rec_path_m"] == pytest.approx(s["path_m"])


def test_a_horizontal_offset_is_aligned_away_and_a_vertical_one_is_not(truth):
    moved = truth.translation + [3.0, 0.0, -2.0]
    assert score(truth, moved, 0)["h_rmse_m"] == pytest.approx(0.0, abs=1e-12)
    lifted = truth.translation + [0.0, 0.05, 0.0]
    s = score(truth, lifted, 0)
    assert s["v_rmse_m"] == pytest.approx(0.05) and s["apex_err_m"] == pytest.approx(0.05)
    # ... but it is the floor offset, which the floor-aligned metrics take out
    assert s["floor_offset_m"] == pytest.approx(0.05)
    for key in ("v_rmse_aligned_m", "flight_v_rmse_aligned_m", "apex_err_aligned_m"):
        assert s[key] == pytest.approx(0.0, abs=1e-12), key


def test_floor_aligned_metrics_keep_errors_in_the_air(truth):
    """A flight 10 cm too low on a correct stance: the offset stays 0, the flight error stays."""
    (a, b), = truth.flights
    low = truth.translation.copy()
    low[a:b, 1] -= 0.10
    s = score(truth, low, 0)
    assert s["floor_offset_m"] == pytest.approx(0.0, abs=1e-9)
    assert s["flight_v_rmse_aligned_m"] == pytest.approx(0.10) and s["apex_err_aligned_m"] == pytest.approx(0.10, abs=0.01)


def test_planted_skating_sees_sliding_not_jitter(truth):
    """1 mm of random jitter on a correct path moves the per-frame metric by ~0.1 m/s at 120 fps
    and the planted one (a speed over 0.1 s) by a tenth of that; a steady 0.2 m/s slide adds its
    speed in full."""
    base = score(truth, truth.translation, 0)
    jitter = truth.translation + np.random.default_rng(1).normal(0.0, 0.001, truth.translation.shape)
    shaken = score(truth, jitter, 0)
    assert shaken["skate_mps"] > base["skate_mps"] + 0.08  # the per-frame metric counts jitter
    assert shaken["skate_planted_mps"] < base["skate_planted_mps"] + 0.02
    slide = truth.translation.copy()
    slide[:, 2] += 0.2 * truth.frame_time * np.arange(len(slide))
    slid = score(truth, slide, 0)
    assert slid["skate_planted_mps"] == pytest.approx(0.2, abs=base["skate_planted_mps"] + 1e-9)


def test_a_known_drift_gives_the_known_numbers(truth):
    n = len(truth.translation)
    ramp = np.clip((np.arange(n) - truth.first) / (n - 1 - truth.first), 0, 1)
    drifted = truth.translation.copy()
    drifted[:, 0] += 0.2 * ramp
    s = score(truth, drifted, 0)
    assert s["final_h_err_m"] == pytest.approx(0.2)
    assert s["drift_pct"] == pytest.approx(100 * 0.2 / s["path_m"])
    assert s["h_rmse_m"] == pytest.approx(0.2 * np.sqrt(np.mean(ramp[truth.first:] ** 2)))


def test_penetration_counts_frames_below_the_floor(truth):
    sunk = truth.translation - [0.0, 1.0, 0.0]
    assert score(truth, sunk, 0)["penetration_frac"] == 1.0


def test_oracle_is_close_but_not_the_truth(truth):
    s = score(truth, oracle_translation(truth), 0)
    assert s["v_rmse_m"] == 0.0 and 0 < s["h_rmse_m"] < 0.2


def test_empty_and_out_of_range_flights_are_ignored(truth):
    """A one-frame flight decimated to 24 fps becomes an empty range (462-462): it crashed the
    apex error. Empty ranges and ranges past the clip's end do not count; the rest score alike."""
    from dataclasses import replace
    lifted = truth.translation.copy()
    lifted[:, 1] += 0.05
    plain = score(truth, lifted, 0.0)
    odd = score(replace(truth, flights=truth.flights + [(50, 50), (10**6, 10**6 + 5)]), lifted, 0.0)
    assert odd["apex_err_m"] == pytest.approx(plain["apex_err_m"]) == pytest.approx(0.05)
    assert odd["flight_v_rmse_m"] == pytest.approx(plain["flight_v_rmse_m"])


def test_classes_from_names():
    assert [classify(n) for n in ("x_walk.bvh", "run_jog", "jump_shot", "dance", "bend_over")] == \
        ["walk", "run", "jump", "dance", "other"]
