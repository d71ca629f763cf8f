"""The metric code on cases with known answers, on a real capture's truth."""

from __future__ import annotations

import numpy as np
import pytest

from footfall import bvh
from footfall.evaluate import (CONTACT_HEIGHT, classify, evaluate_motion, fit_floor, oracle_translation, read_manifest, score,
                               truth_from)
from footfall.pipeline import Options

from conftest import BUNDLED, DATA, ODD, flights_of, manifest

JUMP = next(p for p in BUNDLED if "02_04_jump" in p.name)
WALK = next(p for p in BUNDLED if "02_01_walk" in p.name)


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
    assert 0 < s["h_rmse_m"] < 0.2  # its heights are the truth's; its path is pinned, so off
    lifted = score(truth, oracle_translation(truth) + [0.0, 0.03, 0.0], 0)
    assert lifted["v_rmse_m"] == pytest.approx(0.03) and lifted["h_rmse_m"] == pytest.approx(s["h_rmse_m"])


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


def _lowest_points(truth):
    world = (truth.points + truth.translation[:, None, :])[truth.first:]
    return world, world[np.arange(len(world)), world[..., 1].argmin(axis=1)]


def test_a_tilted_capture_floor_holds_the_contacts_along_the_whole_walk():
    """CMU 02_01's feet stand ~5 cm higher at the end of its 2.6 m walk than at its start (the
    studio's floor, or its vertical, tilted ~1 degree). A level floor through the lowest points
    saw the toes on the floor in 157 frames of the walk's first half and in 1 of its second: the
    contact metrics (skating, the floor offset) then counted half the walk. The fitted floor
    rises 1.8 % along the walk, and the toes are on it in both halves."""
    truth, body = truth_from(bvh.load(WALK), Options())
    assert 0.01 < truth.floor_slope[1] < 0.025 and abs(truth.floor_slope[0]) < 0.005
    world, _ = _lowest_points(truth)
    toes = [k for k, point in enumerate(body.contact_points) if point.kind in ("toe", "toe tip")]
    on_floor = (world[:, toes, 1] - truth.floor_under(world[:, toes]) < CONTACT_HEIGHT).any(axis=1)
    level = np.percentile(world[..., 1].min(axis=1), 5)
    on_level = (world[:, toes, 1] < level + CONTACT_HEIGHT).any(axis=1)
    second = world[:, 0, 2] > np.median(world[:, 0, 2])  # the walk runs along +z
    assert on_level[~second].sum() > 100 and on_level[second].sum() < 10  # what a level floor saw
    assert on_floor[second].sum() > 0.8 * on_floor[~second].sum() > 100


def test_a_known_floor_tilt_is_recovered_and_a_steep_one_refused():
    """The walk's lowest points, levelled by its own fitted floor, then tilted by a known slope
    along the walk: 2.5 % comes back within 0.2 %. A 6 % slope is no floor a capture reads (a
    ramp, a climb's bars, a platform) and leaves the floor level."""
    truth, _ = truth_from(bvh.load(WALK), Options())
    _, lowest = _lowest_points(truth)
    levelled = lowest.copy()
    levelled[:, 1] -= lowest[:, 0] * truth.floor_slope[0] + lowest[:, 2] * truth.floor_slope[1]
    for slope, expected in ((0.025, 0.025), (-0.025, -0.025), (0.06, 0.0)):
        tilted = levelled.copy()
        tilted[:, 1] += slope * tilted[:, 2]
        level, (along_x, along_z) = fit_floor(tilted, truth.frame_time)
        assert along_z == pytest.approx(expected, abs=0.002), slope
    assert fit_floor(levelled, truth.frame_time)[1][1] == pytest.approx(0.0, abs=0.002)


def test_a_body_hanging_from_bars_leaves_the_floor_level():
    """The monkey-bar excerpt's lowest points are its swinging feet, up to 0.6 m over the floor:
    no plane through them is a floor, and the floor stays level under its standing frames."""
    truth, _ = truth_from(bvh.load(next(p for p in ODD if "monkey_bars" in p.name)), Options())
    assert truth.floor_slope == (0.0, 0.0)


def test_a_truth_no_body_could_move_is_left_out(tmp_path):
    """A root that jumps to +-1,460 m in frames 2-6 scored '0.0 %' over a 12,390 m 'true path';
    such a file is skipped with the reason, and the folder's other clips still score."""
    from footfall.cli import app
    from typer.testing import CliRunner

    motion = bvh.load(WALK)
    values = motion.values.copy()
    values[2:7, 0] += np.array([1, -1, 1, -1, 1]) * 1460.0 / 0.0564444
    (tmp_path / "corrupt.bvh").write_bytes(bvh.format_bvh(motion.skeleton, values, motion.frame_time))
    (tmp_path / "walk.bvh").write_bytes(WALK.read_bytes())
    result = CliRunner().invoke(app, ["eval", str(tmp_path), "-m", "footfall"])
    assert result.exit_code == 0, result.stderr
    assert "skipped" in result.stderr and "corrupt.bvh" in result.stderr and "no body's motion" in result.stderr
    assert "walk" in result.stdout and "corrupt" not in result.stdout


def test_a_flight_carried_short_scores_its_reach():
    """A flight's reach: the distance a reconstruction travels over a true flight along the
    truth's direction, over the truth's. The bundled run's three flights, each carried 80 % of
    its way (the path after it shifted back alike), score 0.8 each; the truth scores 1."""
    run = next(p for p in BUNDLED if "09_06_run" in p.name)
    truth = truth_from(bvh.load(run), Options(), flights=flights_of(manifest()[run.name]))[0]
    assert len(truth.flights) == 3
    assert score(truth, truth.translation, 0)["flight_reaches"] == pytest.approx([1.0] * 3)
    short = truth.translation.copy()
    for a, b in truth.flights:
        lost = 0.2 * (truth.translation[b, [0, 2]] - truth.translation[a, [0, 2]])
        share = np.clip((np.arange(len(short)) - a) / (b - a), 0.0, 1.0)
        short[:, [0, 2]] -= share[:, None] * lost
    assert score(truth, short, 0)["flight_reaches"] == pytest.approx([0.8] * 3)


def _row(family, clip, rate, cls, drift):
    return {"family": family, "clip": clip, "rate": rate, "class": cls, "methods": {"footfall": {"drift_pct": drift}}}


def test_variants_are_judged_against_the_same_clips_grounded_whole():
    """The issues' "within 1.2x / 1.3x of the originals" compares each variant with the clips it was
    made from: the toe-less form at its own rate, a child form (its own frame rate) with the 120 fps
    take; a clip the variants have no form of (a DAZ take) is left out of the originals' median."""
    import suite

    rows = [_row("whole", "a", 120, "walk", 2.0), _row("whole", "b", 120, "walk", 4.0),
            _row("whole", "daz", 120, "walk", 40.0), _row("whole", "a", 30, "walk", 1.0),
            _row("whole", "b", 30, "walk", 1.0),
            _row("toeless", "a", 30, "walk", 3.0), _row("toeless", "b", 30, "walk", 3.0),
            _row("child", "a", 162, "walk", 3.0), _row("child", "b", 162, "walk", 6.0)]
    table = suite._against_originals(rows, "footfall")
    toeless = next(line for line in table.splitlines() if line.startswith("| toeless | 30 |"))
    child = next(line for line in table.splitlines() if line.startswith("| child | 162 |"))
    assert "3.00x (3.0 / 1.0)" in toeless and toeless.endswith("| 1.3x |")  # the 30 fps takes, not the 120 fps
    assert "1.50x (4.5 / 3.0)" in child and child.endswith("| 1.2x |")  # a and b at 120 fps, not the DAZ take


def test_a_manifest_that_says_a_take_never_leaves_the_floor_is_taken_at_its_word(tmp_path):
    """CMU 03_01 walks over blocks 5-42 cm high. Its manifest row says "airborne: no", with no
    flight frames; read as "unknown", the truth's flights were detected from its lowest foot over
    one flat floor, and the frames it stood on the blocks became "flights" (a 3 s cut of it was
    counted among the clips that start in the air, at 21 cm vertical RMSE). A row that lists no
    flights and says nothing of its airborne phases leaves them to be detected."""
    walk = DATA / "cmu_03_01_walk_uneven_terrain.bvh"
    rows = read_manifest(DATA / "manifest.csv")
    assert rows[walk.name]["flights"] == []
    assert evaluate_motion(bvh.load(walk), ["footfall"], Options(), rows[walk.name])["flights_true"] == []
    detected = evaluate_motion(bvh.load(walk), ["footfall"], Options(), {"class": "walk", "flights": None})
    assert detected["flights_true"]  # what the flat floor's detection makes of the blocks
    (tmp_path / "manifest.csv").write_text("file,motion_type,flight_frames\nx.bvh,walk,\ny.bvh,jump,10-20;30-40\n")
    unknown = read_manifest(tmp_path / "manifest.csv")
    assert unknown["x.bvh"]["flights"] is None and unknown["y.bvh"]["flights"] == [(10, 20), (30, 40)]
