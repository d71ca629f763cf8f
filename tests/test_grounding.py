"""Grounding on real captures, stripped of their translation and scored against it."""

from __future__ import annotations

import re

import numpy as np
import pytest

from footfall import bvh
from footfall.evaluate import score, truth_from
from footfall.grounding import PLANTAR_TISSUE, GRAVITY, feet, hanging, momentum, pinning
from footfall.grounding import footfall as footfall_stage
from footfall.grounding.feet import HEEL_FLAT_SOLE, HEEL_REST_POSE, calibrate_feet
from footfall.grounding.flights import JITTER, _fall_after_landing
from footfall.grounding.hanging import hang_from_grips
from footfall.pipeline import Options, ground_motion, strip_bytes

from conftest import BUNDLED, DATA, ODD, SHARED, SHARED_CLIPS, flights_of, manifest, needs_shared, stripped

WALK = next(p for p in BUNDLED if "02_01_walk" in p.name)
JUMP = next(p for p in BUNDLED if "02_04_jump" in p.name)
RUN = next(p for p in BUNDLED if "09_06_run" in p.name)
DAZ_RUN = next(p for p in BUNDLED if "09_01_run__daz" in p.name)
MONKEY_BARS = next(p for p in ODD if "monkey_bars" in p.name)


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


def _every_fourth_frame(motion: bvh.Motion) -> bvh.Motion:
    """The capture at 30 fps: frame 0 (the reference pose) and every 4th frame after it."""
    values = np.concatenate([motion.values[:1], motion.values[4::4]])
    return bvh.parse_bvh(bvh.format_bvh(motion.skeleton, values, motion.frame_time * 4))


@pytest.mark.parametrize("step", [4, 5], ids=["30fps", "24fps"])
def test_a_low_rate_jump_is_one_flight_at_its_true_height(step):
    """At 30 fps the feet reaching down before landing look like a touch-down 0.1 s early, and
    the landing squat like a second flight. At 24 fps the landing was found a frame early (the
    feet 13 cm over the floor), and the squat after it, falling faster than the early landing's
    stance allowed, read as a second 0.25 s flight with the feet 10 cm over the floor (drift
    21 %): a touch-down under 0.12 s less a frame is now weighed as real or false. The jump must
    be one flight over the true airborne frames, its apex within 3 cm of the truth (floor offset
    taken out), the feet on the floor through the squat."""
    (a, b), = flights_of(manifest()[JUMP.name])
    a_low, b_low = (a + step - 1) // step, b // step
    truth_motion = _every(JUMP, step)
    clip = bvh.parse_bvh(strip_bytes(truth_motion))
    result = ground_motion(clip)
    half_second = int(round(0.5 / clip.frame_time))  # a squat read as a flight starts within it
    overlapping = [f for f in result.grounding.flights if f[0] < b_low + half_second and f[1] > a_low]
    assert len(overlapping) == 1
    start, end = overlapping[0]
    assert abs(start - a_low) <= 1 and abs(end - b_low) <= 1
    truth = truth_from(truth_motion, Options(), flights=[(a_low, b_low)])[0]
    assert score(truth, result.grounding.translation, 0.0)["apex_err_aligned_m"] < 0.03
    squat = slice(b_low + 2, b_low + int(round(0.3 / clip.frame_time)))
    assert np.all(result.grounding.clearance[squat] < 0.02)


def test_a_60_fps_run_keeps_its_stances():
    """A running stance at 60 fps is as brief as a false touch-down, but its foot stands still
    while the body moves: each of the run's flights stays its own."""
    true_flights = [((a + 1) // 2, b // 2) for a, b in flights_of(manifest()[RUN.name])]
    motion = stripped(RUN)
    values = np.concatenate([motion.values[:1], motion.values[2::2]])
    at_60 = bvh.parse_bvh(bvh.format_bvh(motion.skeleton, values, motion.frame_time * 2))
    found = ground_motion(at_60).grounding.flights
    assert len(found) == len(true_flights) == 3
    for (a, b), (start, end) in zip(true_flights, found):
        assert start < b and end > a  # each found flight overlaps its true one


def _stance_kept_on_floor(fps: float) -> list[float]:
    """The bundled run resampled to ``fps`` (variants.resampled), grounded: per stance between
    its true flights, the share of its frames footfall keeps on the floor."""
    import variants

    motion = bvh.load(RUN)
    true_flights = variants.resampled_flights(flights_of(manifest()[RUN.name]), motion.frame_time, fps)
    airborne = ground_motion(bvh.parse_bvh(strip_bytes(variants.resampled(motion, fps)))).grounding.airborne
    stances = [(b, a) for (_, b), (a, _) in zip(true_flights, true_flights[1:])]
    return [float(np.mean(~airborne[b:a])) for b, a in stances]


def test_resampling_keeps_every_value_at_the_source_rate():
    """The suite's other-rate variant (benchmarks/variants.py) interpolates each joint's rotation by
    Slerp; at the source's own rate it must give back the source's values, Euler branch included."""
    import variants

    motion = bvh.load(RUN)
    same = variants.resampled(motion, 1.0 / motion.frame_time)
    assert same.n_frames == motion.n_frames
    assert np.abs(same.values - motion.values).max() < 1e-9


@pytest.mark.parametrize("fps", [1 / 0.0083333, 100, 90, 60, 50], ids=["120", "100", "90", "60", "50"])
def test_a_run_at_any_rate_keeps_half_of_each_stance_on_the_floor(fps):
    """The bundled run (true flights ~0.11 s, stances ~0.23 s), resampled (a Vicon's 100 fps, a PAL
    camera's 50): its take-offs read fast (the toe's joint centre sinks as the foot turns over), and
    the first flight's parabola flew over the stance after it, which kept 39 % of its frames on the
    floor at 120 fps, 0 at 90 (drift 22.9 %) and 8 at 50. The landing foot stands still in the
    world while the body moves on, which no foot in the air does (flights.stance_inside): each
    stance now keeps half its frames or more on the floor at every rate."""
    assert min(_stance_kept_on_floor(fps)) >= 0.5


@needs_shared
def test_a_landed_body_that_brakes_still_stands_on_its_foot():
    """CMU 06_08's sideways walk, one cycle (frames 258-342, the suite's loop): a skip's coarse
    flight ran on over the stance after it (48-84, 0.3 s in a walk; vertical RMSE 5.0 cm). Its
    landed foot, read at the take-off's body velocity, moves ever faster as the body brakes, and
    passed under half the body's speed for only ~10 frames of the 14 a stance needs. The friction
    cone's braking since the stance's first frame is allowed it."""
    import suite
    import variants

    walk = bvh.load(next(p for p in SHARED_CLIPS if "06_08" in p.name))
    first, last = suite.loop_cycle(walk)
    cycle = variants.cut(walk, first, last + 1)
    truth, _ = truth_from(cycle, Options(), flights=[])
    g = ground_motion(bvh.parse_bvh(strip_bytes(cycle))).grounding
    assert max(b - a for a, b in g.flights) * cycle.frame_time < 0.2
    assert score(truth, g.translation, 0.0)["v_rmse_m"] < 0.03  # was 0.050


@needs_shared
def test_an_ankle_only_leap_lands_where_its_foot_stands():
    """CMU 05_16's leaps with the foot ending at the ankle: a coarse flight ran over the stance
    after a leap, the landing foot planted in it for 0.3 s (drift 28.4 %, vertical RMSE 14.2 cm;
    its own skeleton: 1.4 %, 3.1 cm). That foot's stillness in the world ends the flight."""
    import variants
    from footfall.evaluate import evaluate_motion

    leap = bvh.load(next(p for p in SHARED_CLIPS if "05_16" in p.name))
    scores = evaluate_motion(variants.ankle_only(leap), ["footfall"], Options(), name="ankle")["methods"]["footfall"]
    assert scores["drift_pct"] < 5.0 and scores["v_rmse_m"] < 0.05


@needs_shared
def test_a_leap_cut_mid_flight_at_60_fps_finds_its_next_leap():
    """CMU 05_16 resampled to 60 fps and cut to start in the middle of a leap (the suite's
    cut-start): after the leading fall, the coarse flights were searched again only up to the next
    coarse take-off, so the leap at 51-72 had no landing there, was read as stance (pinned at
    3.3 m/s against the truth's 1.3) and the next "flight" ran over the stance after it: drift
    68.5 %. Searched up to that flight's landing, the leap lands by frame 80."""
    import suite
    import variants

    path = next(p for p in SHARED_CLIPS if "05_16" in p.name)
    source = bvh.load(path)
    motion = variants.resampled(source, 60)
    true_flights = variants.resampled_flights(flights_of(manifest(SHARED)[path.name]), source.frame_time, 60)
    cut = next(c for c in suite.cuts(motion, "05_16", "dance", true_flights) if c.family == "cut-start")
    assert cut.flights[0][0] == 0 and (51, 72) in cut.flights  # starts in the air; the leap after
    found = ground_motion(bvh.parse_bvh(strip_bytes(cut.motion))).grounding.flights
    leap = [f for f in found if f[0] < 72 and f[1] > 51]
    assert leap and all(end <= 80 for _, end in leap), found
    truth = truth_from(cut.motion, Options())[0]
    result = ground_motion(bvh.parse_bvh(strip_bytes(cut.motion)))
    assert score(truth, result.grounding.translation, 0.0)["drift_pct"] < 20.0


@pytest.mark.parametrize("offset", [-1, 0, 1])
def test_a_jump_cut_at_its_apex_starts_in_the_air_whatever_its_first_frame(offset):
    """The bundled vertical jump cut at the middle of its flight (the suite's cut-start), a frame
    either way: the landing velocity read backwards (1.2 m/s, slowed by the impact) brings the
    parabola back under the landing 0.24 s before it, and the clip starts 0.27 s before. The take
    was read as starting in the air only when that parabola ended above the landing: a frame more
    at the start pinned the feet through the fall (63.1 % drift against 7.5). Each cut now falls
    from its first frame to the landing, and drifts under 15 %."""
    import suite
    import variants

    motion = bvh.load(JUMP)
    cut = next(c for c in suite.cuts(motion, "02_04", "jump", flights_of(manifest()[JUMP.name])) if c.family == "cut-start")
    start = next(f for f in range(motion.n_frames) if np.array_equal(motion.values[f], cut.motion.values[0]))
    clip = variants.cut(motion, start + offset, start + cut.motion.n_frames)
    result = ground_motion(bvh.parse_bvh(strip_bytes(clip)))
    assert result.grounding.starts_in_air
    truth = truth_from(clip, Options())[0]
    assert score(truth, result.grounding.translation, 0.0)["drift_pct"] < 15.0


def test_the_foot_rolls_on_its_tissue(monkeypatch):
    """At push-off the toes turn under the forefoot's plantar tissue: rolling on it, the bundled
    run ends nearer its true end than rolling on the bare pad radii does."""
    motion = bvh.load(RUN)
    truth = truth_from(motion, Options())[0]
    clip = stripped(RUN)

    def final_error() -> float:
        result = ground_motion(clip)
        s = score(truth, result.grounding.translation, 0.0)
        return s["final_h_err_m"]

    with_tissue = final_error()
    monkeypatch.setattr(feet, "PLANTAR_TISSUE", 0.0)
    without = final_error()
    assert with_tissue < 0.8 * without


def test_landing_braking_is_carried_back_to_the_flight(monkeypatch):
    """The ground brakes the body right after a landing; carrying the post-landing velocities
    back to the landing with the pendulum's deceleration keeps that out of the flight's speed:
    the bundled jump ends nearer its true end than with the braked velocities taken as they are."""
    truth = truth_from(bvh.load(JUMP), Options())[0]
    clip = stripped(JUMP)

    def final_error() -> float:
        return score(truth, ground_motion(clip).grounding.translation, 0.0)["final_h_err_m"]

    carried = final_error()
    monkeypatch.setattr(momentum, "pendulum_acceleration", lambda lever, *args: np.zeros((len(lever), 2)))
    as_they_are = final_error()
    assert carried < 0.8 * as_they_are


def test_a_run_takes_off_at_the_speed_its_push_gives(monkeypatch):
    """A running stance's COM velocity dips between the landing's braking and the push-off, so its
    median is slower than the flight (0.22 m/s on CMU's runs); carried to the last stance frame
    with the pendulum's push, the bundled run ends at 0.16 m of its true end against 0.23 when
    each take-off keeps its stance median (docs/decisions.md; 0.12 against 0.20 while its first
    flight flew over the stance after it at the stance's speed, before flights.stance_inside)."""
    truth = truth_from(bvh.load(RUN), Options())[0]
    clip = stripped(RUN)

    def final_error() -> float:
        return score(truth, ground_motion(clip).grounding.translation, 0.0)["final_h_err_m"]

    pushed = final_error()
    monkeypatch.setattr(footfall_stage, "_feet_alone", lambda flights, *args: np.zeros(len(flights), bool))
    median_kept = final_error()
    assert pushed < 0.75 * median_kept, (pushed, median_kept)


def test_the_body_turning_moves_the_grounds_force_off_the_lever(monkeypatch):
    """The ground's force passes the centre of mass by the moment that changes the body's angular
    momentum about it: through a take-off and a landing the body swings its arms and turns, and
    the inverted pendulum alone, the force along the line from the support to the COM, had the
    forward jumps' push 0.06-0.16 m/s short of the truth's (docs/decisions.md). With the
    angular momentum's rate (kinematics.forward_kinematics' spin), the bundled vertical jump drifts
    4.0 % against 6.7 and ends 2.9 cm from its true end against 4.9; the bundled walk, no flight,
    is the same to the micrometre."""
    from footfall import pipeline

    def scores(path) -> dict:
        truth = truth_from(bvh.load(path), Options())[0]
        return score(truth, ground_motion(stripped(path)).grounding.translation, 0.0)

    turning = {path: scores(path) for path in (JUMP, WALK)}
    monkeypatch.setattr(pipeline, "spin_in", lambda spin, *args: np.zeros_like(spin))
    along_the_lever = {path: scores(path) for path in (JUMP, WALK)}
    assert turning[JUMP]["drift_pct"] < 0.7 * along_the_lever[JUMP]["drift_pct"], (turning, along_the_lever)
    assert turning[JUMP]["final_h_err_m"] < 0.7 * along_the_lever[JUMP]["final_h_err_m"]
    assert abs(turning[WALK]["final_h_err_m"] - along_the_lever[WALK]["final_h_err_m"]) < 1e-6


def test_two_planted_feet_brake_from_between_them():
    """Two feet planted alike share the ground's force: its line runs from between them, so a
    body centred over both has no lever sideways (read from the lowest pad alone it had half the
    stance width, 15 cm: a sideways braking of ~1.6 m/s^2). With one foot lifted (weight 0) the
    support is that foot's lowest pad, as support_lever has it."""
    frames, dt = 30, 1 / 120
    points = np.zeros((frames, 4, 3))
    points[:, 0:2, 0], points[:, 2:4, 0] = -0.15, 0.15  # left foot's two pads, right foot's, 30 cm apart
    points[:, [1, 3], 2] = 0.15  # the balls ahead of the heels
    heights = np.tile([0.0, 0.01, 0.002, 0.01], (frames, 1))  # the left heel lowest
    com = np.zeros((frames, 3))
    feet = (0, 0, 1, 1)
    lowest = momentum.support_lever(points, heights, com)
    both = momentum.feet_support_lever(np.ones((frames - 1, 4)), points, heights, com, feet, dt, lowest)
    assert np.allclose(lowest[:, 0], 0.15) and np.allclose(both, 0.0, atol=1e-12)
    left_only = np.tile([1.0, 1.0, 0.0, 0.0], (frames - 1, 1))
    assert np.allclose(momentum.feet_support_lever(left_only, points, heights, com, feet, dt, lowest), lowest)


@needs_shared
def test_standing_long_jumps_land_on_two_feet(monkeypatch):
    """CMU 01_01's ten standing long jumps land on both feet. The landing's braking, carried back
    to each flight, was read about the lowest pad alone, one foot, 15 cm beside the centre of
    mass: the flights flew 0.17 m/s off the truth's velocity on average; about the planted feet
    together (momentum.feet_support_lever), 0.13. With the body's turning in the ground's force
    (the angular momentum's rate, momentum.pendulum_acceleration): 0.15 about one foot, 0.09
    about both."""
    path = SHARED / "cmu_01_01_forward_jumps_turn_around.bvh"
    motion = bvh.load(path)
    truth, _ = truth_from(motion, Options())
    clip = stripped(path)

    def flight_velocity_error() -> float:
        grounding = ground_motion(clip).grounding
        errors = []
        for k, n in grounding.flights:
            a, b = k + 1, n - 1
            true = truth.translation[b, [0, 2]] - truth.translation[a, [0, 2]]
            read = grounding.translation[b, [0, 2]] - grounding.translation[a, [0, 2]]
            errors.append(np.linalg.norm(read - true) / ((b - a) * motion.frame_time))
        assert len(errors) == 11
        return float(np.mean(errors))

    between = flight_velocity_error()
    monkeypatch.setattr(footfall_stage, "feet_support_lever", lambda *args: args[-1])  # the lowest pad's lever
    lowest_pad = flight_velocity_error()
    assert between < 0.11 and lowest_pad > 0.14, (between, lowest_pad)


@needs_shared
@pytest.mark.parametrize("name, most", [("cmu_06_15_dribble_jump_shot", 2.5),
                                        ("cmu_05_06_dance_cartwheel_start_pirouettes_jete", 12.0)])
def test_where_the_pinnings_sweeps_disagree_the_body_keeps_the_velocity_around_them(monkeypatch, name, most):
    """Where the forward and the backward sweep of the pinning part ways, the step there is a
    guess, and the running median of the body's velocity, the prior every step is last pulled
    towards, was taken over those guesses too. Taken over the frames around them where the sweeps
    agree: 06_15's jump shot (its take-off and landing stances) 3.8 -> 2.0 % drift, 05_06 after
    its cartwheel 15.8 -> 10.5. Measured without the friction bound on the path
    (momentum.within_friction), which mends part of 05_06's wrong guesses after them (4.7 % with
    both, 10.1 with it alone)."""
    path = SHARED / f"{name}.bvh"
    truth, _ = truth_from(bvh.load(path), Options())
    clip = stripped(path)
    monkeypatch.setattr(footfall_stage, "within_friction", lambda horizontal, *args: (horizontal, []))

    def drift() -> float:
        return score(truth, ground_motion(clip).grounding.translation, 0.0)["drift_pct"]

    agreed = drift()
    monkeypatch.setattr(pinning, "_agreed_median", lambda prior, *args: prior)
    over_all = drift()
    assert agreed < most < over_all, (agreed, over_all)


def test_the_ground_only_pushes():
    """The pendulum's horizontal acceleration is the ground's force along the lever: where the
    supported COM falls faster than gravity (a take-off frame read on the floor) the ground would
    have to pull, so with pushes_only there is none, never one against the lever."""
    dt, frames = 1 / 120, 40
    t = np.arange(frames) * dt
    height = 1.0 - 0.5 * 1.5 * GRAVITY * t ** 2  # falling at 1.5 g
    lever = np.tile([0.3, 0.0], (frames, 1))  # the COM 30 cm ahead of its support
    free = momentum.pendulum_acceleration(lever, height, dt, GRAVITY, 0)
    pushed = momentum.pendulum_acceleration(lever, height, dt, GRAVITY, 0, pushes_only=True)
    assert np.all(free[5:-5, 0] < -1.0)  # g + a_v = -0.5 g: the lever turned around
    assert np.all(pushed[:, 0] >= 0.0) and np.allclose(pushed[5:-5], 0.0)


@pytest.mark.parametrize("frames", [2, 40])
def test_the_body_turning_adds_its_rate_over_the_height(frames):
    """(p - c) x F = dL/dt: with the centre of mass right over its support (no lever), a body
    whose angular momentum per unit mass grows steadily by (0.3, 0, -0.6) m^2/s per second at a
    COM height of 0.9 m is pushed at dL_z/dt / h = -0.67 m/s^2 along x and -dL_x/dt / h = -0.33
    along z (a body pitching forward faster is pushed back), from two frames on."""
    dt = 1 / 120
    t = np.arange(frames) * dt
    spin = np.column_stack([0.3 * t, np.zeros(frames), -0.6 * t])
    height = np.full(frames, 0.9)
    lever = np.zeros((frames, 2))
    pushed = momentum.pendulum_acceleration(lever, height, dt, GRAVITY, 0, spin=spin)
    assert np.allclose(pushed, [[-0.6 / 0.9, -0.3 / 0.9]] * frames), pushed
    assert np.allclose(momentum.pendulum_acceleration(lever, height, dt, GRAVITY, 0), 0.0)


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


def test_a_toeless_skeleton_runs_as_far_as_the_capture():
    """The DAZ conversion of CMU 09_01 has no toe joints: its feet end at the balls. Pinned
    there, its push-offs slid back and the run came out 8 % short (drift 17.3 %; the CMU
    skeleton of the same capture: 4.9 %); the toes' tip as the pivot gives 4.0 %."""
    motion = bvh.load(DAZ_RUN)
    truth, _ = truth_from(motion, Options(), flights=flights_of(manifest()[DAZ_RUN.name]))
    result = ground_motion(stripped(DAZ_RUN))
    assert sum(p.name.endswith("(toes)") for p in result.body.contact_points) == 2
    scores = score(truth, result.grounding.translation, 0)
    assert scores["drift_pct"] < 8.0
    assert abs(scores["rec_path_m"] / scores["path_m"] - 1) < 0.04


def test_a_late_take_off_pays_for_the_impossible_fall_it_leaves():
    """The supported COM of a stance that rises at 1 m/s, then drops 3 cm in a frame (a foot
    rising off the floor at 30 fps): free fall costs nothing, the drop costs the velocity it
    lost beyond free fall, and every later take-off pays it. Without the cost, the 30 fps DAZ
    run's flight search chose a take-off 4 frames after that drop and pinned a foot already
    6-12 cm up (first 0.5 s: 0.47 m off)."""
    from footfall.grounding.flights import _late_costs, fall_losses as _fall_losses, floor_velocities as _floor_velocities
    dt = 1 / 30
    t = np.arange(12) * dt
    com = 0.9 + 1.0 * t - 0.5 * GRAVITY * t ** 2  # ballistic from frame 0: never impossible
    velocity = _floor_velocities(com, dt)
    assert np.allclose(_late_costs(_fall_losses(com, velocity, dt, GRAVITY, 0.0015), 3, 10), 0.0, atol=1e-9)
    com[7:] -= 0.03
    cost = _late_costs(_fall_losses(com, velocity, dt, GRAVITY, 0.0015), 3, 10)  # take-offs 3..10
    assert np.all(cost[:4] < 1e-9)  # up to frame 6: no impossible fall before it
    assert np.isclose(cost[4], (0.03 - 0.0015) / dt)  # a take-off at 7 leaves the 6 -> 7 drop in the stance
    assert np.all(np.diff(cost[4:]) >= -1e-12)


def test_a_fast_foot_touching_down_does_not_outvote_the_planted_one():
    """One planted point (the body moves at 1 m/s over it) and a foot of three points that
    touches down beside it for 6 frames at 30 fps while still moving at 3.6 m/s: each frame's
    consensus started from its own height-weighted mean, where three points outvote one, and
    pinned the fast foot (-2.6 m/s); started from the neighbouring frames' step, the planted
    point keeps the support."""
    from footfall.grounding.pinning import pinning_steps as _pinning_steps
    dt, n_frames = 1 / 30, 61
    delta = np.zeros((n_frames - 1, 4, 3))
    heights = np.zeros((n_frames, 4))
    delta[:, 0, 0] = -1.0 * dt
    heights[:, 1:] = 0.2
    heights[28:34, 1:] = 0.0
    delta[:, 1:, 0] = (3.6 - 1.0) * dt
    step, _ = _pinning_steps(delta, heights, dt, com_steps=np.zeros((n_frames - 1, 2)))
    assert np.allclose(step[:, 0] / dt, 1.0, atol=0.05)
    assert np.abs(step[:, 1]).max() < 1e-12


def test_window_medians_count_their_stance_samples():
    from footfall.grounding.momentum import window_medians as _window_medians
    velocity = np.arange(40, dtype=float).reshape(20, 2)  # transition i: (2i, 2i + 1)
    usable = np.ones(20, bool)
    usable[5:8] = False
    medians, counts = _window_medians(velocity, usable, np.array([0, 4, 18]), np.array([4, 10, 24]), 1)
    assert counts.tolist() == [3, 3, 2]  # [1, 4) from first=1; 4, 8, 9; 18, 19
    assert medians[1].tolist() == [16.0, 17.0]  # transitions 4, 8, 9: velocities 8/9, 16/17, 18/19


@needs_shared
def test_a_flight_beside_a_brief_touch_down_keeps_a_human_speed():
    """CMU 05_16 (turning leaps): a 3-frame false flight just before the big leap took half its
    speed from the 3 frames of stance between them (3.78 m/s; the capture's centre of mass never
    passes 1.7 m/s). Each side's median now counts by its number of stance samples."""
    path = next(p for p in SHARED_CLIPS if "05_16" in p.name)
    result = ground_motion(stripped(path))
    body = result.grounding.translation
    dt = bvh.load(path).frame_time
    for a, b in result.grounding.flights:
        speed = np.linalg.norm(body[b, [0, 2]] - body[a - 1, [0, 2]]) / ((b - a + 1) * dt)
        assert speed < 2.5, (a, b, speed)


@needs_shared
def test_small_jetes_at_30_fps_keep_the_planted_heel():
    """CMU 05_13 at 30 fps (every 4th frame): a landing foot came down beside the planted heel
    and took the support for 4 frames at 3.6 m/s (drift 18.6 %; at 120 fps 2.4 %)."""
    path = next(p for p in SHARED_CLIPS if "05_13" in p.name)
    motion = bvh.load(path)
    at_30 = bvh.parse_bvh(bvh.format_bvh(motion.skeleton, np.concatenate([motion.values[:1], motion.values[4::4]]),
                                         motion.frame_time * 4))
    truth, _ = truth_from(at_30, Options(), flights=[])
    from footfall.pipeline import strip_bytes
    result = ground_motion(bvh.parse_bvh(strip_bytes(at_30)))
    assert score(truth, result.grounding.translation, 0)["drift_pct"] < 10.0


@needs_shared
def test_the_fall_after_a_landing_is_priced_beyond_free_fall():
    """After a flight lands, a supported COM can fall no faster than the landing parabola goes
    on: following it costs nothing, 3 m/s^2 more for 0.2 s costs ~0.6 m/s."""
    dt, g = 1 / 120, GRAVITY
    t = np.arange(0, 121) * dt
    v0 = 2.0
    parabola = 1.0 + v0 * t - 0.5 * g * t * t  # take-off at frame 0, landing at frame 48 (0.4 s)
    k, n, stop = 0, 48, 72
    assert _fall_after_landing(parabola, k, n, stop, dt, g) == 0.0
    faster = parabola.copy()
    after = t[n:] - t[n]
    faster[n:] -= 0.5 * 3.0 * after * after + JITTER * (after > 0)
    assert _fall_after_landing(faster, k, n, stop, dt, g) == pytest.approx(3.0 * (stop - n) * dt, rel=0.02)


@needs_shared
def test_a_flight_searched_again_after_the_long_one_before_it():
    """CMU 05_16 (turning leaps): the first search's take-off for the hop at 280-288 fell inside
    the leap before it (its "stance" was in the air), and the refined leap swallowed it; the big
    leap after (316-360) then merged with the hop, landing inside the leap. Now the hop is searched
    again from the refined landing, and a landing inside the next flight pays for the fall its
    remainder would be as stance. Each true flight overlaps a found one."""
    path = next(p for p in SHARED_CLIPS if "05_16" in p.name)
    found = ground_motion(stripped(path)).grounding.flights
    for a, b in flights_of(manifest(SHARED)[path.name]):
        assert any(k < b and a < n for k, n in found), ((a, b), found)


def test_a_flight_searched_again_that_lands_early_is_searched_on():
    """A flight searched again from a landing (no coarse flight of its own) whose solved flight
    lands a stance or more before its search's end has the rest of that searched on from there,
    like a coarse one: `make bench`'s smooth random motion (benchmarks/make_inputs.py), in its
    frames 49000-52000, stopped with a KeyError there (the landing looked up among the coarse
    flights only). Its flights come out in order, apart, and the path finite."""
    from make_inputs import SOURCE, smooth_values

    motion = bvh.load(SOURCE)
    result = ground_motion(motion.with_values(smooth_values(motion, 52000)[49000:].copy()))
    flights = result.grounding.flights
    assert len(flights) > 10 and np.isfinite(result.translation).all()
    assert all(n <= k2 for (_, n), (k2, _) in zip(flights, flights[1:])), flights


def _jittered(path, degrees: float, step: int = 1, seed: int = 0) -> bvh.Motion:
    """The clip (every ``step``-th frame) with white noise on every joint angle, as pose estimation
    gives (each frame solved on its own; ``seed`` draws it), its carrier's translation stripped."""
    motion = bvh.load(path)
    values = np.concatenate([motion.values[:1], motion.values[step::step]])
    columns = [j.first_channel + k for j in motion.skeleton.joints for k, c in enumerate(j.channels)
               if c.endswith("rotation")]
    values[1:, columns] += np.random.default_rng(seed).normal(0.0, degrees, (len(values) - 1, len(columns)))
    noisy = bvh.parse_bvh(bvh.format_bvh(motion.skeleton, values, motion.frame_time * step))
    return bvh.parse_bvh(strip_bytes(noisy))


@pytest.mark.parametrize("path", BUNDLED, ids=lambda p: p.name)
def test_a_clean_capture_is_not_filtered(path):
    """Optical mocap is not smoothed: the bundled clips at 120 and 30 fps are under the jitter
    gate (their outputs are the same as without it)."""
    for step in (1, 4):
        result = ground_motion(_jittered(path, 0.0, step))
        assert result.grounding.input_jitter is None, step


def test_jitter_makes_no_micro_flights():
    """1 degree of frame-to-frame noise on every joint angle (pose estimation) on the bundled walk
    at 120 fps: unfiltered it made 14 flights and drifted 25 % (paper-pin 7 %); filtered at 6 Hz
    it has none and drifts under 10 %, and the report says so."""
    truth, _ = truth_from(bvh.load(WALK), Options())
    result = ground_motion(_jittered(WALK, 1.0))
    assert result.grounding.input_jitter is not None and result.summary()["input_jitter_mm"] > 1.0
    assert result.grounding.flights == []
    assert score(truth, result.grounding.translation, 0.0)["drift_pct"] < 10.0


def test_jitter_of_a_solve_resampled_to_120_fps_is_found():
    """A video solve at 30 fps resampled to 120: 1 degree of noise on every joint angle drawn every
    4th frame and interpolated between, smooth from one frame to the next, so the 120 fps noise
    measure passed it (0.3 of its bound), and the bundled walk made 5 flights and drifted 25 %.
    Every 4th frame it is white (1.6 of the 30 fps bound): filtered, no flight, under 10 %."""
    motion = bvh.load(WALK)
    truth, _ = truth_from(motion, Options())
    values = motion.values.copy()
    columns = [j.first_channel + k for j in motion.skeleton.joints for k, c in enumerate(j.channels)
               if c.endswith("rotation")]
    frames, knots = np.arange(1, len(values)), np.arange(1, len(values) + 4, 4)
    drawn = np.random.default_rng(0).normal(0.0, 1.0, (len(knots), len(columns)))
    values[1:, columns] += np.column_stack([np.interp(frames, knots, drawn[:, c]) for c in range(len(columns))])
    clip = bvh.parse_bvh(strip_bytes(bvh.parse_bvh(bvh.format_bvh(motion.skeleton, values, motion.frame_time))))
    result = ground_motion(clip)
    assert result.grounding.smoothed_how == "jitter" and result.grounding.flights == []
    assert score(truth, result.grounding.translation, 0.0)["drift_pct"] < 10.0
    assert len(ground_motion(clip, Options(smooth=False)).grounding.flights) >= 3


def test_smoothing_can_be_forced_or_refused():
    """--smooth / --no-smooth override the gate: forced on a clean walk (it costs accuracy on clean
    captures: all clips 4.0 -> 5.3 % at 120 fps), refused on the jittered one (its false flights
    come back)."""
    forced = ground_motion(stripped(WALK), Options(smooth=True))
    assert forced.grounding.smoothed_how == "given" and forced.summary()["smoothed_how"] == "given"
    assert not np.allclose(forced.translation, ground_motion(stripped(WALK)).translation)
    refused = ground_motion(_jittered(WALK, 1.0), Options(smooth=False))
    assert refused.grounding.smoothed_how is None and len(refused.grounding.flights) >= 5


def test_a_jittered_jump_keeps_its_one_flight():
    truth, _ = truth_from(bvh.load(JUMP), Options(), flights=flights_of(manifest()[JUMP.name]))
    result = ground_motion(_jittered(JUMP, 1.0))
    (a, b), = truth.flights
    assert len(result.grounding.flights) == 1
    k, n = result.grounding.flights[0]
    assert abs(k - a) <= 6 and abs(n - b) <= 6, (result.grounding.flights, truth.flights)


@pytest.mark.parametrize("path", SHARED_CLIPS, ids=lambda p: p.name)
def test_every_shared_clip_grounds(path):
    result = ground_motion(stripped(path))
    assert np.all(np.isfinite(result.translation))
    assert result.body.unit_name in ("cmu", "cm")
    told = [w for w in result.warnings if "below the floor" in w]
    assert not told, told  # none of them kneels or crawls
    assert result.contacts_how == "feet", result.contacts_how
    if "playground" not in path.name:  # a seat carries a body only where its COM is far off its feet
        assert not result.grounding.seats, result.grounding.seats
    if "01_14" in path.name:  # held up by its feet alone, its hips go under the floor where it hangs from bars
        unheld = ground_motion(stripped(path), Options(hang=False)).contacts_how
        assert unheld.startswith("feet, and") and "seats" in unheld, unheld


def test_hands_through_the_floor_are_told():
    """The walk with forearms five times as long drags its hands along the floor a third of the
    time: both stand as legs (one stood, and the other went 10 cm through the floor until floor
    work carried it), so nothing goes under it, with the feet's contacts or all of them. The
    bundled clips, which neither kneel nor crawl, are told nothing."""
    from dataclasses import replace

    clip = stripped(WALK)
    joints = tuple(replace(j, offset=j.offset * 5.0) if j.name in ("LeftHand", "RightHand") else j
                   for j in clip.skeleton.joints)
    long_armed = bvh.parse_bvh(bvh.format_bvh(replace(clip.skeleton, joints=joints), clip.values, clip.frame_time))
    for contacts in ("feet", "all"):
        result = ground_motion(long_armed, Options(contacts=contacts))
        legs = [w for w in result.warnings if w.startswith("more legs stand")]
        assert len(result.body.feet) == 4 and "LeftHandIndex1_End" in legs[0] and "RightHandIndex1_End" in legs[0]
        assert not [w for w in result.warnings if "below the floor" in w]
        assert result.grounding.clearance[result.body.motion_start:].min() > -0.02
    for path in BUNDLED:
        assert not [w for w in ground_motion(stripped(path)).warnings if "below the floor" in w], path.name


def _rate_checks(clip: bvh.Motion, fps: float):
    grounding = ground_motion(clip, Options(fps=fps)).grounding
    return grounding.likely_fps, [w for w in grounding.warnings if "frame rate" in w]


@pytest.mark.parametrize("decimate", [False, True], ids=["120fps", "30fps"])
def test_a_jump_played_four_times_too_fast_names_its_true_rate(decimate):
    """A floor only pushes: while supported the COM cannot fall faster than gravity. Declared 4x
    its true rate (a 30 fps take with a 120 fps Frame Time), the jump's landing and squat fall at
    16x their true accelerations; the check must say so and name the true rate; at the true
    rate it must stay silent."""
    clip = stripped(JUMP)
    true_fps = 1.0 / clip.frame_time
    if decimate:
        clip, true_fps = _every_fourth_frame(clip), true_fps / 4
    assert _rate_checks(clip, true_fps) == (None, [])
    likely, warnings = _rate_checks(clip, 4 * true_fps)
    assert likely == pytest.approx(true_fps, rel=0.01)
    assert len(warnings) == 1 and f"likely about {likely:g} fps" in warnings[0]


def test_no_frame_rate_warning_on_clips_at_their_true_rate():
    """No false alarm: the bundled clips at 120 and 30 fps (the shared 23 are checked below)."""
    for path in BUNDLED + [DATA / "sample_walk_in_place.bvh"]:
        clip = stripped(path)
        for motion in (clip, _every_fourth_frame(clip)):
            assert _rate_checks(motion, 1.0 / motion.frame_time) == (None, []), path.name


@needs_shared
@pytest.mark.parametrize("path", SHARED_CLIPS, ids=lambda p: p.name)
def test_no_frame_rate_warning_on_the_shared_clips(path):
    clip = stripped(path)
    for motion in (clip, _every_fourth_frame(clip)):
        assert _rate_checks(motion, 1.0 / motion.frame_time) == (None, [])


@pytest.mark.parametrize("path", BUNDLED, ids=lambda p: p.name)
def test_the_supported_body_keeps_its_speed_when_a_point_slides(path):
    """Friction pushes a body by about its weight at most, so within 0.1 s its speed stays within
    ~1 m/s of its running median. A toe rolling off at push-off is the lowest point but slides:
    pinning it moved the body at up to 8 m/s for a few frames in the bundled runs (3.4 and 4.3
    m/s off the capture's velocity). There the body keeps the median (now 1.8 and 1.1 m/s off
    at most; the walk and the jump 0.5 and 0.9, as before)."""
    motion = bvh.load(path)
    truth, _ = truth_from(motion, Options())
    grounding = ground_motion(stripped(path)).grounding
    dt = motion.frame_time
    off = np.hypot(*(np.diff(grounding.translation[:, [0, 2]], axis=0)
                     - np.diff(truth.translation[:, [0, 2]], axis=0)).T) / dt
    supported = ~grounding.airborne[:-1] & ~grounding.airborne[1:]
    supported[:truth.first + 1] = False
    assert off[supported].max() < 2.0


@needs_shared
def test_a_toe_skimming_the_floor_into_a_turning_leap_is_not_pinned():
    """CMU 05_16 (jetes en tournant): leaving a hop for a turning leap, the push-off toe skims the
    floor for 3 frames at 5-7 m/s (the capture has it 2-4 cm up) while the other foot is 40 cm
    up; pinned, it threw the body 14 cm at 6.6 m/s (drift 8.7 %). With the friction bound: 2.4 %."""
    path = SHARED / "cmu_05_16_dance_jete_en_tournant.bvh"
    truth, _ = truth_from(bvh.load(path), Options(), flights=flights_of(manifest(SHARED)[path.name]))
    result = ground_motion(stripped(path))
    assert score(truth, result.grounding.translation, 0.0)["drift_pct"] < 5.0


@needs_shared
def test_the_daz_vertical_jump_drifts_less_than_paper_pin():
    """The DAZ release of the vertical jump drifted 10.0 % against paper-pin's 9.2 (its pinned
    push-off toe rolled at 1-2 m/s): the issue asks for no clip worse than paper-pin."""
    path = SHARED / "cmu_02_04_jump_vertical_balance__daz_release.bvh"
    truth, _ = truth_from(bvh.load(path), Options())
    drift = {m: score(truth, ground_motion(stripped(path), Options(method=m)).grounding.translation, 0.0)["drift_pct"]
             for m in ("footfall", "paper-pin")}
    assert drift["footfall"] < drift["paper-pin"]


SMPL_NAMES = {"Hips": "Pelvis", "LHipJoint": "L_Pelvis", "LeftUpLeg": "L_Hip", "LeftLeg": "L_Knee",
              "LeftFoot": "L_Ankle", "LeftToeBase": "L_Foot", "RHipJoint": "R_Pelvis", "RightUpLeg": "R_Hip",
              "RightLeg": "R_Knee", "RightFoot": "R_Ankle", "RightToeBase": "R_Foot", "LowerBack": "Spine1",
              "Spine": "Spine2", "Spine1": "Spine3",
              "LeftShoulder": "L_Collar", "LeftArm": "L_Shoulder", "LeftForeArm": "L_Elbow", "LeftHand": "L_Wrist",
              "RightShoulder": "R_Collar", "RightArm": "R_Shoulder", "RightForeArm": "R_Elbow", "RightHand": "R_Wrist"}


@needs_shared
def test_a_brief_touch_down_between_leaps_borrows_the_stances_around_it():
    """05_16 with SMPL-style joint names (the centre of mass shifts: thigh and clavicle masses
    change class) reads a 6-frame touch-down inside a leap, all of whose pads slide at 3-7 m/s.
    A velocity median over those frames alone is no reference: it threw the leap 0.9 m (drift
    41.7 %; 18.3 before the friction bound). Under half the window supported, the median takes
    the nearest supported frames, before and after."""
    path = SHARED / "cmu_05_16_dance_jete_en_tournant.bvh"
    text = re.sub(r"\b(ROOT|JOINT) (\w+)", lambda m: f"{m[1]} {SMPL_NAMES.get(m[2], m[2])}", path.read_text())
    motion = bvh.parse_bvh(text.encode())
    truth, _ = truth_from(motion, Options(), flights=flights_of(manifest(SHARED)[path.name]))
    result = ground_motion(bvh.parse_bvh(strip_bytes(motion)))
    assert score(truth, result.grounding.translation, 0.0)["drift_pct"] < 12.0


@needs_shared
def test_forward_jumps_land_when_the_feet_touch_down():
    """CMU 01_01 (ten standing long jumps): the first guess of each landing, from the take-off
    velocity, was 6-11 frames after the capture's lowest point reached its floor (the push-off
    biases that velocity up), and the landing search reached back only 5 frames: the feet hung
    ~4 cm over the floor for up to 75 ms and the parabola rose ~3 cm too high. Searched from
    0.1 s before the guess: 0-8 frames after, median 1.5."""
    path = SHARED / "cmu_01_01_forward_jumps_turn_around.bvh"
    truth, _ = truth_from(bvh.load(path), Options(), flights=flights_of(manifest(SHARED)[path.name]))
    grounding = ground_motion(stripped(path)).grounding
    world = truth.points + truth.translation[:, None, :]
    lowest = (world[..., 1] - truth.floor_under(world)).min(axis=1)
    late = []
    for a, b in truth.flights:
        touch_down = b + int(np.argmax(lowest[b:] < 0.01))
        landing = [n for k, n in grounding.flights if k <= b <= n + 10]
        assert landing, f"no flight found over the capture's {a}-{b}"
        late.append(landing[0] - touch_down)
    assert len(late) == 10 and np.median(late) <= 3 and max(late) <= 8, late


def test_a_landing_does_not_jolt_the_body_sideways():
    """The bundled vertical jump lands with its toe still sliding: pinned, the body's horizontal
    velocity left the capture's by 1.0 m/s within the impact's 5 frames. The ground's horizontal
    impulse is at most friction times its vertical one, which caps it: now 0.3."""
    motion = bvh.load(JUMP)
    truth, _ = truth_from(motion, Options())
    grounding = ground_motion(stripped(JUMP)).grounding
    (_, n), = grounding.flights
    error = np.diff(grounding.translation[:, [0, 2]] - truth.translation[:, [0, 2]], axis=0) / motion.frame_time
    assert np.hypot(*(error[n:n + 5] - error[n - 2]).T).max() < 0.5


@pytest.mark.parametrize("path", [WALK, RUN], ids=lambda p: p.name)
def test_a_raised_floor_only_raises_the_body(path):
    """`--ground` is the floor's height: the same motion on a floor 0.5 m up is the same path
    0.5 m up. The contact weights measured each pad's height from 0 instead of from the floor,
    so on a raised floor every pad read as lifted and the pinning changed (the shared clips'
    median drift 4.0 -> 4.6 % with the floor at 1 cm)."""
    clip = stripped(path)
    level = ground_motion(clip).grounding
    raised = ground_motion(clip, Options(ground=0.5)).grounding
    assert raised.flights == level.flights
    np.testing.assert_allclose(raised.translation, level.translation + [0.0, 0.5, 0.0], atol=1e-9)
    np.testing.assert_allclose(raised.clearance, level.clearance, atol=1e-9)


@pytest.mark.parametrize("path", BUNDLED, ids=lambda p: p.name)
def test_the_floor_meets_the_tissue_under_the_joints(path):
    """Joint centres sit inside the foot: the capture's lowest one stands 2-5 cm over its floor
    while the foot is down. With the lowest pad's joint centre on the floor the bundled clips sat
    1-3 cm low (vertical RMSE 0.028-0.034 m); with the 1.5 cm of plantar tissue the feet already
    roll on below it, 0.018-0.027."""
    truth, _ = truth_from(bvh.load(path), Options())
    result = ground_motion(stripped(path))
    scores = score(truth, result.grounding.translation, 0.0)
    on_joints = score(truth, ground_motion(stripped(path), Options(ground=-PLANTAR_TISSUE)).grounding.translation, 0.0)
    assert scores["v_rmse_m"] < on_joints["v_rmse_m"] - 0.003, (scores["v_rmse_m"], on_joints["v_rmse_m"])
    assert abs(scores["floor_offset_m"]) < 0.016
    assert result.grounding.clearance[truth.first:].min() > -1e-9


@pytest.mark.parametrize("end", [130, 150])
def test_a_take_cut_in_the_air_ends_in_the_air(end):
    """The bundled vertical jump cut before its landing (take-off at frame 110, apex at 143): the
    parabola from the take-off never meets the supported height again, and footfall left the
    body supported, its feet glued to the floor at the apex (0.32 m and 0.40 m low). The body now
    keeps its take-off velocity under gravity to the last frame. That velocity, the slope of the
    last 50 ms of stance, lagged the accelerating push-off by 0.4 m/s (the apex 0.10-0.15 m low);
    the slope at the end of a parabola through the last 100 ms leaves it 0.07-0.11 m low (no
    landing corrects it)."""
    motion = bvh.load(JUMP)
    clip = bvh.parse_bvh(bvh.format_bvh(motion.skeleton, motion.values[1:end], motion.frame_time))
    truth, _ = truth_from(clip, Options())
    grounding = ground_motion(bvh.parse_bvh(strip_bytes(clip))).grounding
    assert grounding.flights[-1][1] == clip.n_frames and grounding.airborne[-1]
    assert not grounding.contact[grounding.flights[-1][0]:].any()  # nothing planted in the air
    assert grounding.translation[:, 1].max() > truth.translation[:, 1].max() - 0.12
    assert grounding.clearance.min() > -1e-9


@needs_shared
def test_a_supported_end_is_not_a_flight_cut_in_the_air():
    """CMU 06_08 (sideways walk) ends with its lowest foot point 3-5 cm over the floor and the
    supported centre of mass falling faster than gravity for a while, so the parabola from the
    last 'take-off' (1.3 m/s up) meets no supported height before the end; but it would be back
    below its take-off height by then: that is a supported body read wrong, not a take cut in
    the air (read so, the body rose 13 cm over the last 0.3 s)."""
    path = SHARED / "cmu_06_08_walk_sideways_dribble.bvh"
    grounding = ground_motion(stripped(path)).grounding
    assert not grounding.airborne[-20:].any()


@needs_shared
def test_a_foot_point_rising_at_the_end_is_no_cut_jump():
    """CMU 01_08 ends standing while its lowest foot point rises 5 cm in 75 ms (from 3.5 cm under
    the capture's floor): the supported centre of mass falls faster than gravity and the
    parabola from there (0.7 m/s up) meets no supported height before the end. A hop under 5 cm
    cannot be told from that without its landing: the take stays supported (read as cut in
    the air, the body rose 2.5 cm and the clip drifted past paper-pin at 30 fps)."""
    path = SHARED / "cmu_01_08_playground_climb_sit_lower_to_ground.bvh"
    grounding = ground_motion(stripped(path)).grounding
    assert not grounding.airborne[-12:].any()


def _every(path, step: int) -> bvh.Motion:
    motion = bvh.load(path)
    values = np.concatenate([motion.values[:1], motion.values[step::step]])
    return bvh.parse_bvh(bvh.format_bvh(motion.skeleton, values, motion.frame_time * step))


@pytest.mark.parametrize("path, most", [(RUN, 4.0), (DAZ_RUN, 4.0), (JUMP, 15.0)], ids=lambda p: getattr(p, "name", p))
def test_jitter_at_30_fps_does_not_shorten_the_path(path, most):
    """At 30 fps the 6 Hz filter leaves much of each frame's noise, and contact weights found from
    that motion favour whichever point the noise moved along with the consensus: with 1 degree of
    noise on every angle the shared clips' paths came out 12 % short (2 % clean). The weights now
    come from the motion smoothed over 1.4 frames (the contact state changes no faster than
    ~40 ms), the step from those weights and each frame's own motion. One noise draw's drift
    varies 2-34 % on the same clip, so the median of five is held: the runs 3.3 and 2.8 %, the
    jump (a 0.35 m path) 10.2 %; with the weights from the filtered motion alone 4.6, 4.6 and
    22.7."""
    truth, _ = truth_from(_every(path, 4), Options())
    drifts = []
    for seed in range(5):
        result = ground_motion(_jittered(path, 1.0, step=4, seed=seed))
        assert result.grounding.smoothed_how == "jitter"
        drifts.append(score(truth, result.grounding.translation, 0.0)["drift_pct"])
    assert np.median(drifts) < most, drifts


@pytest.mark.parametrize("path, most", [(WALK, 1.0), (JUMP, 1.0), (RUN, 2.0)], ids=lambda p: getattr(p, "name", p))
def test_the_jitter_filter_keeps_a_clean_captures_path(path, most):
    """Smoothed though clean (``--smooth``), a capture keeps its path: the filter, Winter's 6 Hz
    Butterworth run both ways, passes what moves under ~5 Hz nearly whole. The bundled walk
    drifts within 0.1 points of its unsmoothed reading, the fast run 0.5, and the jump less
    smoothed than not (2.6 % against 4.0: its landing's two feet share the braking by weights the
    filter steadies; 6.7 against 5.9 before the body's turning was in the pendulum). The Gaussian
    of the same 3 dB point took the stance's edges with the noise: 1.8, 2.9 and 3.1 points more.
    What is asserted is the cost: smoothing adds at most ``most`` points."""
    motion = bvh.load(path)
    truth, _ = truth_from(motion, Options())
    clip = bvh.parse_bvh(strip_bytes(motion))
    drift = [score(truth, ground_motion(clip, Options(smooth=smooth)).grounding.translation, 0.0)["drift_pct"]
             for smooth in (False, True)]
    assert drift[1] - drift[0] < most, drift


def _two_feet_walking(heel_above_toes: np.ndarray, frames: int = 240, dt: float = 1 / 120):
    """Body-relative points of two feet (ankle, toe, toe tip each) that take turns carrying a
    still body: the carrying foot's toe tip at 0 and its ankle ``heel_above_toes[i]`` over it
    in frame i of its stance; the other foot 10 cm higher. Points (frames, 6, 3), COM height."""
    points = np.zeros((frames, 6, 3))
    half = frames // 2
    for foot, stance in ((0, slice(0, half)), (1, slice(half, frames))):
        lift = np.full(frames, 0.10)
        lift[stance] = 0.0
        ankle, toe, tip = 3 * foot, 3 * foot + 1, 3 * foot + 2
        points[:, ankle, 1] = lift + heel_above_toes
        points[:, toe, 1] = lift + 0.02
        points[:, tip, 1] = lift
        points[:, [ankle, toe, tip], 0] = 0.2 * foot - 0.1  # the feet side by side
        points[:, toe, 2], points[:, tip, 2] = 0.12, 0.17
    return points, np.full(frames, 0.9), dt


def test_a_heel_that_the_falls_cannot_tell_makes_the_sole_flat_in_stance():
    """Ankles 9.5 cm over the toe pads in flat-foot stance (Bandai Namco's captures): no heel
    pad up to the calibration's largest changes the supported body's falls, so the falls give no
    evidence. The heel then meets the floor where the toes carry a flat foot: its pad is the
    ankle's height over them. A heel that never settles (a forefoot runner's) keeps its rest pad."""
    kinds = ("ankle", "toe", "toe tip") * 2
    flat, com, dt = _two_feet_walking(np.full(240, 0.095))
    how: list = []
    feet = (0, 0, 0, 1, 1, 1)
    radii = calibrate_feet(flat, com, kinds, dt, GRAVITY, 0, np.zeros(6), how=how, feet=feet)
    assert radii[[0, 3]] == pytest.approx([0.095, 0.095], abs=1e-9)
    assert not radii[[1, 2, 4, 5]].any()  # the toe pads keep their rest radii
    assert how == [HEEL_FLAT_SOLE]
    rocking, com, dt = _two_feet_walking(0.09 + 0.06 * (np.arange(240) % 120) / 120)  # 9 -> 15 cm
    how = []
    assert not calibrate_feet(rocking, com, kinds, dt, GRAVITY, 0, np.zeros(6), how=how, feet=feet).any()
    assert how == [HEEL_REST_POSE]


def test_a_body_hanging_from_monkey_bars_holds_its_hands_still(monkeypatch):
    """CMU 01_14, frames 520-899: standing on a platform 1.4 m up, holding a bar overhead, then
    hand over hand along monkey bars with the legs swinging (the excerpt's frames 81-285). Pinned
    on the feet, the body follows a swinging leg as if it stood: 1.4 m off over the bars. Held by
    its hands, it travels with the truth there, within 10 cm, and ends far nearer it."""
    motion = bvh.load(MONKEY_BARS)
    truth, _ = truth_from(motion, Options())
    result = ground_motion(stripped(MONKEY_BARS))
    grips = result.grounding.grips
    assert any(a <= 90 and b >= 280 for a, b in grips), grips  # the bars, found
    # its first 0.8 s it hangs with its feet on the platform, above its hips: held up by its feet
    # (--no-hang) the hips go through the floor (the report says so, and by default the seat
    # carries them); held by its hands, at the lowest height its feet allow, they stay above it
    unheld = ground_motion(stripped(MONKEY_BARS), Options(contacts="feet", hang=False)).warnings
    told = [w for w in unheld if "below the floor" in w]
    assert len(told) == 1 and told[0].startswith("the hips go") and "(0-" in told[0], told
    assert "seat" in ground_motion(stripped(MONKEY_BARS), Options(hang=False)).contacts_how
    for contacts in ("feet", "auto"):
        warnings = ground_motion(stripped(MONKEY_BARS), Options(contacts=contacts)).warnings
        assert not [w for w in warnings if "below the floor" in w], warnings
    assert result.contacts_how == "feet"
    assert result.summary()["grips"] == [list(g) for g in grips]

    def travel(translation, a=81, b=285):
        return translation[b, [0, 2]] - translation[a, [0, 2]]

    true_travel = travel(truth.translation)
    held = travel(result.grounding.translation)
    monkeypatch.setattr(hanging, "hang_from_grips", lambda *args: [])
    feet_only = ground_motion(stripped(MONKEY_BARS)).grounding.translation
    assert np.linalg.norm(held - true_travel) < 0.1
    assert np.linalg.norm(travel(feet_only) - true_travel) > 1.0
    drift = {name: score(truth, t, 0.0)["drift_pct"] for name, t in (("held", result.grounding.translation),
                                                                      ("feet", feet_only))}
    assert drift["held"] < 20 < 40 < drift["feet"], drift  # 14 % against 45 %


def _raised_arms(motion: bvh.Motion) -> bvh.Motion:
    """The motion with both arms raised straight overhead and held there (CMU skeleton: the arms
    lie along +-X at zero angles; Z turns them up)."""
    values = motion.values.copy()
    for name, angle in (("LeftArm", 90.0), ("RightArm", -90.0)):
        joint = motion.skeleton.joints[motion.skeleton.index(name)]
        values[:, [joint.channel_column(c) for c in ("Zrotation", "Yrotation", "Xrotation")]] = (angle, 0.0, 0.0)
    for name in ("LeftForeArm", "RightForeArm", "LeftHand", "RightHand", "LeftShoulder", "RightShoulder"):
        joint = motion.skeleton.joints[motion.skeleton.index(name)]
        values[:, [joint.channel_column(c) for c in joint.channels if c.endswith("rotation")]] = 0.0
    return motion.with_values(values)


def test_hands_held_overhead_on_planted_feet_hold_nothing():
    """Walking with both hands held overhead: the hands are over the head and keep their distance,
    as on a bar, but the feet carry the body within friction, so the feet's path stays."""
    walk = _raised_arms(stripped(WALK))
    body_result = ground_motion(walk)
    from footfall.grounding.hanging import grip_candidates
    from footfall.pipeline import _grip_parts
    from footfall.body import grip_joints, infer_body
    from footfall.kinematics import forward_kinematics
    body = infer_body(walk)
    pose = forward_kinematics(walk, body.carrier.value, keep_positions=list(range(len(walk.skeleton.joints))))
    hands, head = _grip_parts(walk, body, pose, grip_joints(walk.skeleton, body.carrier.value))
    assert grip_candidates(hands, head, walk.frame_time, body.motion_start)  # it looks like a grip
    assert body_result.grounding.grips == []
    truth, _ = truth_from(bvh.load(WALK), Options())
    assert score(truth, body_result.grounding.translation, 0.0)["drift_pct"] < 10


def test_a_grip_replaces_a_path_only_beyond_friction():
    """Synthetic: hands still in the world over the head; the feet's path swings +-0.4 m at 1 Hz
    (2 * pi^2 * 0.4 m/s^2 RMS = 7.9, beyond 0.5 g): the grip's still hands take over, and the
    frames after it keep their steps, shifted. At +-0.1 m (2.0 m/s^2) the feet's path stays."""
    dt, frames = 1 / 120, 360
    t = np.arange(frames) * dt
    com_h = np.zeros((frames, 2))
    body_world = np.column_stack([0.5 * t, np.zeros(frames)])  # what the hands say: 0.5 m/s
    hands = np.zeros((frames, 2, 3))
    hands[:, 0, [0, 2]] = np.array([0.3, 0.0]) - body_world  # still in the world
    hands[:, 1, [0, 2]] = np.array([-0.3, 0.0]) - body_world
    hands[:, :, 1] = 0.7
    head = np.full(frames, 0.6)
    hands[300:, :, 1] = 0.3  # the hands come down: the grip ends at frame 300
    for amplitude, taken in ((0.4, True), (0.1, False)):
        swing = body_world + np.column_stack([amplitude * np.sin(2 * np.pi * t), np.zeros(frames)])
        horizontal = swing.copy()
        grips = hang_from_grips(horizontal, com_h, hands, head, dt, 0)
        if taken:
            assert grips and grips[0][0] == 0 and grips[0][1] >= 291  # [start, stop)
            a, b = grips[0]
            assert np.allclose(horizontal[a:b], body_world[a:b], atol=1e-9)
            assert np.allclose(np.diff(horizontal[b - 1:], axis=0), np.diff(swing[b - 1:], axis=0))  # shifted, kept
        else:
            assert grips == [] and np.array_equal(horizontal, swing)


def test_hands_without_end_sites_still_hold_a_hanging_body():
    """An exporter that drops the End Sites leaves the fingers as the hands' leaf joints: they
    still tell the grip (before, only End Sites counted as hands, and the bars were not found)."""
    bare = bvh.parse_bvh(re.sub(rb"\s*End Site\s*\{[^{}]*\}", b"", strip_bytes(bvh.load(MONKEY_BARS))))
    assert not any(j.is_end_site for j in bare.skeleton.joints)
    grips = ground_motion(bare).grounding.grips
    assert any(a <= 90 and b >= 280 for a, b in grips), grips


def test_held_toes_hold_the_one_planted_toe_and_leave_the_rest():
    """hold_planted_toes on three transitions of two toes: a toe on the floor and slow is held
    exactly (the step is the one that keeps it still), even when the other toe swings; a toe
    above TOE_HOLD_HEIGHT in either frame, or moving faster than TOE_HOLD_SPEED under the step,
    holds nothing; two planted toes that disagree split the slide (the sum is the least possible)."""
    dt, toes = 1 / 120, np.array([True, True])
    step = np.array([[0.004, 0.0], [0.004, 0.0], [0.004, 0.0]])
    delta = np.array([[[-0.0035, 0.0002], [0.03, 0.0]],  # toe 0 planted, nearly still under the step; toe 1 swings
                      [[-0.0035, 0.0002], [0.03, 0.0]],  # the same motion, toe 0 high in its second frame
                      [[-0.0035, 0.0], [-0.0045, 0.0]]])  # both planted, 1 mm apart
    low, high = 0.01, pinning.TOE_HOLD_HEIGHT + 0.01
    above = np.array([[low, low], [low, low], [high, low], [low, low]])
    held_step, held = pinning.hold_planted_toes(step, delta, above, toes, dt)
    assert held.tolist() == [True, False, True]
    np.testing.assert_allclose(held_step[0], [0.0035, -0.0002], atol=1e-9)  # toe 0 exactly still
    np.testing.assert_array_equal(held_step[1], step[1])
    slides = np.hypot(*(delta[2] + held_step[2]).T)
    assert slides.sum() == pytest.approx(0.001, abs=1e-6)  # the gap between them, nothing more
    swinging = np.full_like(delta, 0.003)  # (7, 3) mm a frame with the step: 0.9 m/s at 120 fps, a foot in swing
    assert not pinning.hold_planted_toes(step, swinging, np.full_like(above, low), toes, dt)[1].any()


def test_held_toes_slide_less_on_the_bundled_walk():
    """--hold-toes on CMU 02_01: the truth-planted points' skating halves (0.014 -> 0.007 m/s,
    0.050 -> 0.035 frame to frame). It costs path accuracy: the capture's own toes slide, and the
    heel's and the ball's roll no longer carry the body (drift 3.8 -> 4.9 %). Heights do not
    change."""
    motion = bvh.load(WALK)
    truth, _ = truth_from(motion, Options())
    plain = ground_motion(stripped(WALK)).grounding
    held = ground_motion(stripped(WALK), Options(hold_toes=True)).grounding
    before, after = score(truth, plain.translation, 0.0), score(truth, held.translation, 0.0)
    assert after["skate_planted_mps"] < 0.6 * before["skate_planted_mps"]
    assert after["skate_mps"] < 0.75 * before["skate_mps"]
    assert before["drift_pct"] < after["drift_pct"] < before["drift_pct"] + 1.5
    np.testing.assert_array_equal(held.translation[:, 1], plain.translation[:, 1])
    assert held.toes_held > 0.9 * (len(held.translation) - 2) and plain.toes_held == 0


def test_the_ball_of_the_foot_rolls_with_the_foot(monkeypatch):
    """A toe joint's pad is the ball of the foot (the metatarsals' head): it rolls with the foot as
    the heel rises at push-off, while the toes lie flat, and carries the toe joint forward. On
    the bundled run (CMU 09_06), rolling it with the toe bone instead left the path 5.0 % short
    (h RMSE 0.128 m, drift 5.2 %); with the foot 4.6 % short (0.116 m, 4.7 %)."""
    from footfall import body as body_module, pipeline

    truth, _ = truth_from(bvh.load(RUN), Options())
    motion = stripped(RUN)
    result = ground_motion(motion)
    toe = next(p for p in result.body.contact_points if p.kind == "toe")
    assert body_module.rolling_joint(motion.skeleton, toe) == motion.skeleton.joints[toe.joint].parent
    monkeypatch.setattr(pipeline, "rolling_joint", lambda skeleton, point: point.joint)
    on_the_toes = ground_motion(motion)
    with_foot, with_toes = (score(truth, r.grounding.translation, 0.0) for r in (result, on_the_toes))
    assert with_foot["h_rmse_m"] < 0.95 * with_toes["h_rmse_m"]
    assert with_foot["drift_pct"] < with_toes["drift_pct"] - 0.3
    assert abs(with_foot["rec_path_m"] - with_foot["path_m"]) < abs(with_toes["rec_path_m"] - with_toes["path_m"])


def test_a_take_cut_in_the_air_at_its_start_falls_to_its_first_landing():
    """The bundled vertical jump from frame 144, in the middle of its flight: it was glued to the
    floor until it landed (0.4 m low, 60 % drift, 10 cm vertical RMSE); read backwards, its first
    landing is a take-off that never comes down, so it falls from its first frame to the
    touch-down, where the supported body falls at the flight's speed."""
    import variants

    cut = variants.cut(bvh.load(JUMP), 144, 484)
    truth, _ = truth_from(cut, Options(), flights=[])
    result = ground_motion(bvh.parse_bvh(strip_bytes(cut)))
    g = result.grounding
    assert g.starts_in_air and g.flights[0][0] == 0 and 28 <= g.flights[0][1] <= 35  # the truth lands at ~32
    assert g.airborne[:g.flights[0][1]].all()
    scores = score(truth, g.translation, 0.0)
    assert scores["v_rmse_m"] < 0.03 and scores["drift_pct"] < 15.0


def _cut_grounded(motion: bvh.Motion, start: int):
    """(truth, grounding, scores) of ``motion`` from ``start`` to its end, the truth's flights
    detected on its own lowest foot."""
    import variants

    cut = variants.cut(motion, start, motion.n_frames)
    truth, _ = truth_from(cut, Options(), flights=None)
    g = ground_motion(bvh.parse_bvh(strip_bytes(cut))).grounding
    return truth, g, score(truth, g.translation, 0.0)


def _starts_in_the_air_with_the_truths_flights(g, truth, frames: int) -> None:
    assert g.starts_in_air and len(g.flights) == len(truth.flights) == 3, (g.flights, truth.flights)
    assert all(abs(a - ta) <= frames and abs(b - tb) <= frames for (a, b), (ta, tb) in zip(g.flights, truth.flights))


def test_a_run_cut_three_frames_before_a_landing_at_30_fps_starts_in_the_air():
    """The bundled run at 30 fps from frame 5: its flight's last 3 frames, a fall of ~3 cm that
    the supported body reads at 0.36 m/s backwards and 0.48 m/s at the touch-down (0.7 cm: under
    the 5 cm a cut jump is told by alone). Read as standing, the fall into the first landing was
    a take-off, and that phantom flight's impact hid the next real take-off: two flights stood in
    the middle of stances (4-7 and 15-17; the truth's at 10-14), drift 6.8 %, vertical RMSE 4.1
    cm. The two readings of the landing agree within 2x, so the clip starts in the air, and the
    take-off the phantom hid is searched again: every flight where the truth's is."""
    import variants

    truth, g, scores = _cut_grounded(variants.decimated(bvh.load(RUN), 4), 5)
    _starts_in_the_air_with_the_truths_flights(g, truth, 1)
    assert scores["drift_pct"] < 5.0 and scores["v_rmse_m"] < 0.03, scores


@pytest.mark.parametrize("fps, start", [(60.0, 12), (50.0, 10)])
def test_a_run_cut_in_a_flight_whose_first_take_off_keeps_its_foot_planted_starts_in_the_air(fps, start):
    """The bundled run resampled to 60 and 50 fps and cut in the middle of its first flight.
    Read forwards and backwards, its start looked like a stance and a flight over the stance after
    it (4-17 at 60 fps; the truth lands at ~5 and takes off at ~17): every later flight came out
    of phase, 23.4 and 27.2 % drift. The foot that "took off" 0.07 s after the clip's start stays
    the lowest and moves against the body at the body's one velocity, 3.3 m/s: planted. It was a
    landing, and the clip starts in the air: 4.2 and 4.5 %, every flight within 2 frames."""
    import variants

    truth, g, scores = _cut_grounded(variants.resampled(bvh.load(RUN), fps), start)
    _starts_in_the_air_with_the_truths_flights(g, truth, 2)
    assert scores["drift_pct"] < 6.0 and scores["v_rmse_m"] < 0.025, scores


def test_a_run_cut_two_frames_before_a_landing_at_25_fps_starts_in_the_air():
    """The bundled run resampled to 25 fps (a PAL camera's rate) from frame 6: two frames of its
    flight's end, the body 4.7 cm above its landing. The rise read backwards is 0.32 m/s and the
    touch-down's fall 0.50: they agree, but a floor of one frame's free fall (g dt, 0.39 m/s at
    25 fps) turned the fall down, the clip was read standing, and its landing became a phantom
    flight (frames 2-5), 9.9 % drift. A 0.5 cm fall is still beyond the capture's jitter."""
    import variants

    truth, g, scores = _cut_grounded(variants.resampled(bvh.load(RUN), 25.0), 6)
    assert g.starts_in_air and g.flights[0][0] == 0 and g.flights[0][1] <= 3, g.flights
    assert not [f for f in g.flights[1:] if f[0] < 6], g.flights  # the truth's next flight: 7-11
    assert scores["drift_pct"] < 8.0, scores


@needs_shared
def test_a_dancers_dip_at_a_cuts_start_is_no_landing():
    """CMU 05_06 cut at frame 332, in a stance: read backwards, the supported body's first frames
    rise 2.2 cm (0.66 m/s), a small fall, but at the "touch-down" it falls at 2.5 m/s, the dancer
    lowering herself. Taken as a landing, the clip fell from 41 cm above the truth (drift 40 %
    against 23). A fall under 5 cm starts a clip in the air only where both readings agree."""
    import variants

    motion = bvh.load(SHARED / "cmu_05_06_dance_cartwheel_start_pirouettes_jete.bvh")
    cut = variants.cut(motion, 332, 332 + 360)
    truth, _ = truth_from(cut, Options(), flights=[])
    g = ground_motion(bvh.parse_bvh(strip_bytes(cut))).grounding
    assert not g.starts_in_air
    assert float(np.abs(g.translation[:24, 1] - truth.translation[:24, 1]).max()) < 0.15  # was 0.41


@needs_shared
def test_a_jump_shot_cut_in_its_fall_falls_at_its_landings_speed():
    """CMU 06_15's jump shot cut in its flight (frame 350 of 546, 0.14 s before it lands). The fall
    before the first landing is read back from the landing's velocity; the fastest fall of the
    supported body within 20 ms of the touch-down (2.98 m/s: the landing pad settling, a frame's
    jitter) put the clip's first frame 23 cm above the truth, whose body falls at 1.55 m/s there
    (13 cm RMSE over the flight). The median fall over the impact is the body's own."""
    import variants

    motion = bvh.load(SHARED / "cmu_06_15_dribble_jump_shot.bvh")
    cut = variants.cut(motion, 350, motion.n_frames)
    truth, _ = truth_from(cut, Options(), flights=[(0, 17)])
    g = ground_motion(bvh.parse_bvh(strip_bytes(cut))).grounding
    assert g.starts_in_air and 16 <= g.flights[0][1] <= 21
    error = g.translation[:18, 1] - truth.translation[:18, 1]
    assert abs(float(error[0])) < 0.08  # was 0.23
    assert float(np.sqrt(np.mean(error ** 2))) < 0.05  # was 0.13


@needs_shared
@pytest.mark.parametrize("step", [1, 4])
def test_a_leap_cut_in_its_split_starts_in_the_air(step):
    """CMU 05_16 (turning leaps) cut in the middle of its first leap (frame 215 at 120 fps, its
    legs in a split): glued to the floor, the body stood on the trailing foot and rose onto it
    fast, which read as a take-off and vetoed the landing found backwards (18 cm vertical RMSE at
    120 fps, 38 cm at 30). That stance would need the ground to push sideways at 0.8-1.0 of its
    push up, beyond a shoe's friction, so the clip starts in the air and lands where the truth
    does (24 frames later at 120 fps, 6 at 30)."""
    import variants

    motion = bvh.load(SHARED / "cmu_05_16_dance_jete_en_tournant.bvh")
    motion = motion if step == 1 else variants.decimated(motion, step)
    start = 215 // step
    cut = variants.cut(motion, start, start + 360 // step)
    truth, _ = truth_from(cut, Options(), flights=[])
    g = ground_motion(bvh.parse_bvh(strip_bytes(cut))).grounding
    true_landing = 24 // step
    assert g.starts_in_air and g.flights[0][0] == 0 and abs(g.flights[0][1] - true_landing) <= max(1, 4 // step)
    scores = score(truth, g.translation, 0.0)
    assert scores["v_rmse_m"] < 0.06 and scores["drift_pct"] < 10.0


@needs_shared
def test_the_squat_after_a_first_landing_is_no_flight():
    """CMU 01_01 at 30 fps, cut in the middle of its first forward jump: after the landing the knees
    bend and the supported body falls fast, which read as a second flight taking off one frame
    after the first landing; the first flight then kept the 0.1 m/s of the squat's few frames
    (the truth: 0.86 m/s). A take-off within the shortest stance after a first landing is the
    impact read as a fall, as after any solved landing."""
    import variants

    motion = variants.decimated(bvh.load(SHARED / "cmu_01_01_forward_jumps_turn_around.bvh"), 4)
    cut = variants.cut(motion, 62, 62 + 90)
    g = ground_motion(bvh.parse_bvh(strip_bytes(cut))).grounding
    assert g.starts_in_air
    landing = g.flights[0][1]
    assert all(a >= landing + 3 for a, _ in g.flights[1:])  # 0.1 s of stance at least
    speed = np.linalg.norm(g.translation[landing, [0, 2]] - g.translation[0, [0, 2]]) / (landing * cut.frame_time)
    assert 0.6 < speed < 1.1  # the truth: 0.86 m/s


@needs_shared
def test_forward_jumps_at_30_fps_fly_as_far_as_at_120():
    """CMU 01_01's forward jumps, every 4th frame: the pendulum's push before each take-off (and
    its braking after each landing) reads the supported COM's vertical acceleration over the
    physics window's 75 ms (signal.push_acceleration), not over two central differences' 133 ms,
    which spread the 0.1 s push into the flight: the flights carried 0.86 of the truth's distance
    (median over 11), against 0.95 at 120 fps; now 0.95."""
    import variants

    path = SHARED / "cmu_01_01_forward_jumps_turn_around.bvh"
    reaches = {}
    for step in (1, 4):
        motion = variants.decimated(bvh.load(path), step)
        truth, _ = truth_from(motion, Options())
        reaches[step] = score(truth, ground_motion(bvh.parse_bvh(strip_bytes(motion))).grounding.translation,
                              0.0)["flight_reaches"]
    assert len(reaches[4]) >= 10
    assert np.median(reaches[4]) > 0.92, reaches
    assert abs(np.median(reaches[4]) - np.median(reaches[1])) < 0.03, reaches


@pytest.mark.parametrize("step", [5, 6], ids=["24fps", "20fps"])
def test_a_run_at_a_text_to_motion_rate_keeps_its_speed_through_a_misread_flight(step):
    """The bundled run at 24 and 20 fps (every 5th and 6th frame): a flight of three frames was
    found late, read as stance on the landing foot, and its steps (0-0.1 m/s against the run's
    3.5) carried the running median of the COM velocity, which then let them through (19 and
    24 % drift). A median of PRIOR_MIN_STEPS outvotes them: the body keeps its speed."""
    import variants

    motion = variants.decimated(bvh.load(RUN), step)
    truth, _ = truth_from(motion, Options(), flights=[])
    g = ground_motion(bvh.parse_bvh(strip_bytes(motion))).grounding
    steps = np.linalg.norm(np.diff(g.translation[truth.first:, [0, 2]], axis=0), axis=1) / motion.frame_time
    assert steps.min() > 1.5  # m/s: no transition stands still (the run: 3.2-3.8 m/s)
    assert score(truth, g.translation, 0.0)["drift_pct"] < 15.0


def _drift_at_20_fps(path, monkeypatch=None) -> tuple[float, object]:
    import variants

    motion = variants.decimated(bvh.load(path), 6)
    truth, _ = truth_from(motion, Options(), flights=[])
    result = ground_motion(bvh.parse_bvh(strip_bytes(motion)))
    return score(truth, result.grounding.translation, 0.0)["drift_pct"], result


def test_a_20_fps_take_is_grounded_on_its_pose_interpolated_to_120_fps(monkeypatch):
    """Text-to-motion output runs at 20 fps, where a run's flight spans a frame or two and the
    contact and flight stages, which place each event on a frame, lose it. The bundled CMU takes
    at 20 fps (every 6th frame), grounded on their pose interpolated to 120 fps (grounding.rate,
    kinematics.interpolated), each come out nearer their capture's path than grounded at 20 fps:
    the run 5.4 -> 4.3 %, the walk 4.4 -> 3.9, the vertical jump 11.5 -> 9.0, the terrain walk
    2.3 -> 2.0. The result is the input's: one row per input frame, its flights in its frames,
    and the report says so. (The DAZ run loses, 1.0 -> 2.2 %: docs/decisions.md.)"""
    from footfall.grounding import rate

    clips = [RUN, WALK, JUMP, DATA / "cmu_03_01_walk_uneven_terrain.bvh"]
    interpolated = {path.name: _drift_at_20_fps(path) for path in clips}
    monkeypatch.setattr(rate, "UPSAMPLE_BELOW_FPS", 0.0)
    as_they_are = {path.name: _drift_at_20_fps(path)[0] for path in clips}
    for name, (drift, result) in interpolated.items():
        assert drift < as_they_are[name] - 0.2, (name, drift, as_they_are[name])
        assert result.grounding.upsampled_by == 6 and len(result.grounding.translation) == result.source.n_frames
        assert all(0 <= a < b <= result.source.n_frames for a, b in result.grounding.flights)
        assert result.summary()["interpolated_to_fps"] == pytest.approx(120.0)
    run = interpolated[RUN.name][1]
    assert len(run.grounding.flights) >= 2 and run.grounding.contact.shape[0] == run.source.n_frames


def test_ranges_found_between_input_frames_become_the_input_frames_inside_them():
    """grounding.rate.at_input_frames, k = 6 after a reference frame (input frame f >= 1 is fine
    frame 1 + 6 (f - 1): 0, 1, 7, 13, 19, 25, 31 ...): a flight over fine frames [8, 19) holds
    input frame 3 (fine 13); one over [2, 6) lies between input frames 1 and 2 and leaves none of
    them in the air (dropped); [21, 26) and [27, 32), parted by a touch-down at fine frame 26 that
    no input frame sees, are one flight over input frames 5 and 6; each per-frame array is read
    at the input's frames."""
    from footfall.grounding import GroundingResult
    from footfall.grounding.rate import at_input_frames

    fine = 1 + 6 * 9  # 10 input frames
    flights = [(2, 6), (8, 19), (21, 26), (27, 32)]
    airborne = np.zeros(fine, bool)
    for a, b in flights:
        airborne[a:b] = True
    translation = np.arange(fine, dtype=float)[:, None] * np.ones(3)
    result = at_input_frames(GroundingResult(translation, np.zeros((fine, 2)), airborne, flights, "footfall"), 10, 1, 6)
    assert result.flights == [(3, 4), (5, 7)]
    assert np.array_equal(result.airborne, [False, False, False, True, False, True, True, False, False, False])
    assert np.array_equal(result.translation[:, 0], [0, 1, 7, 13, 19, 25, 31, 37, 43, 49])
    assert result.upsampled_by == 6 and result.contact.shape == (10, 2)


def test_a_coarse_flight_over_two_flights_finds_the_second():
    """The bundled run at 20 fps, interpolated: the first coarse flight (the parabola from the
    first take-off) flew over the run's first two flights and the stance between them, the solved
    flight landed at the first one's end, and the rest of that coarse flight was never searched:
    the second flight (frames 10-12 in the capture) was read as stance, the vertical RMSE 3.2 cm.
    Searched again from the landing, each of the capture's three flights is found (1.8 cm)."""
    import variants

    motion = variants.decimated(bvh.load(RUN), 6)
    truth, _ = truth_from(motion, Options(), flights=[])
    true = [(-(-a // 6), -(-b // 6)) for a, b in flights_of(manifest()[RUN.name])]  # the capture's, every 6th frame
    grounding = ground_motion(bvh.parse_bvh(strip_bytes(motion))).grounding
    assert len(true) == 3
    for a, b in true:
        assert any(min(b, d) > max(a, c) for c, d in grounding.flights), (a, b, grounding.flights)
    assert score(truth, grounding.translation, 0.0)["v_rmse_m"] < 0.025


def test_a_30_fps_run_cycle_is_grounded_on_its_pose_interpolated(monkeypatch):
    """A game's run cycle at 30 fps: the bundled fast run's pose-matched cycle (the suite's) missed
    its stride by 8 % grounded at its own rate; on its pose interpolated to 120 fps (a loop's
    cycle below CYCLE_BELOW_FPS), by under 4 %. A take at 30 fps is not interpolated."""
    import suite
    import variants
    from footfall.grounding import rate

    run = variants.decimated(bvh.load(RUN), 4)
    a, b = suite.loop_cycle(run)
    cycle = variants.cut(run, a, b + 1)
    truth, _ = truth_from(cycle, Options(), flights=[])

    def stride_error() -> tuple[float, int]:
        grounding = ground_motion(bvh.parse_bvh(strip_bytes(cycle))).grounding
        assert grounding.loop
        return score(truth, grounding.translation, 0.0)["net_err_pct"], grounding.upsampled_by

    interpolated, k = stride_error()
    monkeypatch.setattr(rate, "CYCLE_BELOW_FPS", 0.0)
    as_it_is, k_native = stride_error()
    assert (k, k_native) == (4, 1)
    assert interpolated < 4.0 < as_it_is, (interpolated, as_it_is)
    assert ground_motion(bvh.parse_bvh(strip_bytes(run))).grounding.upsampled_by == 1


def test_a_jittering_20_fps_solve_is_grounded_at_its_own_rate():
    """A pose estimate's frame-to-frame noise, interpolated, would read as motion, and its filter
    is judged at the input's rate: the bundled run at 20 fps with 1 degree of noise on every joint
    angle is smoothed and grounded as it is, not interpolated."""
    import variants

    noisy = variants.jittered(variants.decimated(bvh.load(RUN), 6), 1.0)
    grounding = ground_motion(bvh.parse_bvh(strip_bytes(noisy))).grounding
    assert grounding.smoothed_how == "jitter" and grounding.upsampled_by == 1


def test_the_pose_between_frames_keeps_every_frame_and_turns_at_its_rate():
    """kinematics.interpolated: the input's frames come back exactly (its reference frame 0 too,
    not interpolated), and a joint turning at a steady 25 degrees a frame about its Y axis, past
    +-180 (as files write it, unwrapped: 100, 125 ... 700), turns 25 / 6 degrees a fine frame all
    the way (the angles written may take another branch: only the rotation is grounded on)."""
    import variants
    from scipy.spatial.transform import Rotation

    from footfall.kinematics import interpolated

    motion = variants.decimated(bvh.load(RUN), 6)
    hips = motion.skeleton.joints[0]
    values = motion.values.copy()
    values[1:, hips.channel_column("Yrotation")] = 100.0 + 25.0 * np.arange(motion.n_frames - 1)
    values[1:, hips.channel_column("Xrotation")] = values[1:, hips.channel_column("Zrotation")] = 0.0
    turning = bvh.parse_bvh(bvh.format_bvh(motion.skeleton, values, motion.frame_time))
    fine = interpolated(turning, 6, first=1)
    assert fine.n_frames == 1 + (motion.n_frames - 2) * 6 + 1 and fine.frame_time == pytest.approx(motion.frame_time / 6)
    assert np.array_equal(fine.values[0], turning.values[0]) and np.array_equal(fine.values[1::6], turning.values[1:])
    columns = [hips.channel_column(c) for c in hips.channels if c.endswith("rotation")]
    order = "".join(c[0] for c in hips.channels if c.endswith("rotation"))
    turned = Rotation.from_euler(order, fine.values[1:, columns], degrees=True)
    steady = Rotation.from_euler("Y", (100.0 + 25.0 / 6 * np.arange(fine.n_frames - 1))[:, None], degrees=True)
    assert np.all((steady.inv() * turned).magnitude() < 1e-6)  # the same rotations, whatever the angles


def test_a_run_starting_in_its_stance_is_not_read_as_cut_in_the_air():
    """Backwards, a take-off looks like a landing (the supported body drops as the feet leave): the
    bundled run, from its first stance, takes off upward at ~1 m/s right after, so it stands."""
    import variants

    run = variants.cut(bvh.load(RUN), 1, bvh.load(RUN).n_frames)
    assert not ground_motion(bvh.parse_bvh(strip_bytes(run))).grounding.starts_in_air


def test_a_loop_cycle_is_grounded_as_one_of_several():
    """One 0.74 s cycle of the bundled fast run (frames 31-120, its last pose its first's): as a
    take its stride came out 2.44 m against the true 2.69 m, the flight across the join cut in
    two; as the middle of copies of it laid end to end, the join is one flight, and the stride
    is within 5 % (the take's own drift: 4.7 %). --no-loop grounds it as a take."""
    import variants

    cycle = variants.cut(bvh.load(RUN), 31, 121)
    truth, _ = truth_from(cycle, Options(), flights=[])
    true_stride = np.linalg.norm(truth.translation[-1, [0, 2]] - truth.translation[0, [0, 2]])
    looped = ground_motion(bvh.parse_bvh(strip_bytes(cycle)))
    assert looped.grounding.loop and looped.grounding.loop["period_frames"] == 89
    assert abs(looped.grounding.loop["stride_m"] / true_stride - 1.0) < 0.05
    assert looped.summary()["loop"]["speed_mps"] == pytest.approx(looped.grounding.loop["stride_m"] / (89 / 120), rel=1e-3)
    take = ground_motion(bvh.parse_bvh(strip_bytes(cycle)), Options(loop=False))
    assert take.grounding.loop is None
    stride = np.linalg.norm(take.grounding.translation[-1, [0, 2]] - take.grounding.translation[0, [0, 2]])
    assert abs(stride / true_stride - 1.0) > abs(looped.grounding.loop["stride_m"] / true_stride - 1.0)


def test_a_loops_joins_do_not_set_its_heel():
    """The bundled fast run at 30 fps, one pose-matched cycle of 22 frames: laid end to end, its
    copies meet with the cycle's mismatch (1-5 cm), which at 30 fps reads as a fall of up to 2 g,
    and the heel pad that explained those falls ran to the grid's edge (8 cm): flights read 4
    frames late, the stride 2.04 m against the true 2.66 (23 % short). With the joins left out of
    the heel's calibration it is 2.44 (8 %), the heel 5.5 cm."""
    import suite
    import variants

    run = variants.decimated(bvh.load(RUN), 4)
    first, last = suite.loop_cycle(run)
    cycle = variants.cut(run, first, last + 1)
    truth, _ = truth_from(cycle, Options(), flights=[])
    true_stride = np.linalg.norm(truth.translation[-1, [0, 2]] - truth.translation[0, [0, 2]])
    looped = ground_motion(bvh.parse_bvh(strip_bytes(cycle)))
    assert looped.grounding.loop is not None
    assert abs(looped.grounding.loop["stride_m"] / true_stride - 1.0) < 0.10, (looped.grounding.loop, true_stride)
    assert looped.grounding.radii.max() < feet.ANKLE_RADII.max() - 1e-9


def test_a_loop_reads_the_same_wherever_its_cycle_was_cut():
    """The suite's cycle of the bundled fast run (frames 6-95) and the same cycle begun a quarter,
    a half and three quarters later are one loop: their strides agree to 0.5 % and lie within 5 %
    of the truth. As the middle of three copies, the cycle from frame 6 came out 23 % short: the
    flights found from a clip's first frames (a take-off two frames in) set the phase of the next
    few, and one copy either side did not give them room to settle."""
    import variants

    cycle = variants.cut(bvh.load(RUN), 6, 96)
    truth, _ = truth_from(cycle, Options(), flights=[])
    true_stride = np.linalg.norm(truth.translation[-1, [0, 2]] - truth.translation[0, [0, 2]]) * 90 / 89
    strides = []
    for shift in (0, 22, 45, 67):
        rolled = bvh.format_bvh(cycle.skeleton, np.roll(cycle.values, -shift, axis=0), cycle.frame_time)
        loop = ground_motion(bvh.parse_bvh(strip_bytes(bvh.parse_bvh(rolled)))).grounding.loop
        assert loop and loop["period_frames"] == 90
        strides.append(loop["stride_m"])
    assert max(strides) / min(strides) < 1.005, strides
    assert abs(np.median(strides) / true_stride - 1.0) < 0.05, (strides, true_stride)


def test_a_clean_loop_is_not_read_as_jittery_at_its_joins():
    """The bundled DAZ run at 30 fps: its suite cycle (23 frames) begun at each of 12 phases, laid
    end to end, jumps by the cycle's mismatch at each join of the copies. Those frames had put the
    clean capture's frame noise over the jitter bound (1.61 mm against 1.59), and the filter for a
    video solve's jitter smoothed it: stride errors 3.7-4.0 % at the phases 0, 8 and 9, where the
    other phases of the same cycle scored 1.4-3.2. Left out of the noise measure, the joins leave
    every phase clean. A cycle at 30 fps is now grounded on its pose interpolated
    (grounding.rate.CYCLE_BELOW_FPS): the 12 phases' stride error median 1.0 % (1.2 before the
    body's turning was in the pendulum; 1.6 smoothed, phases 0-4 at 6-8 %), the worst 5.0 (4.3)."""
    import suite
    import variants

    run = variants.decimated(bvh.load(DAZ_RUN), 4)
    a, b = suite.loop_cycle(run)
    errors = []
    for shift in range(12):
        cycle = variants.cut(run, a + shift, b + shift + 1)
        truth, _ = truth_from(cycle, Options(), flights=[])
        looped = ground_motion(bvh.parse_bvh(strip_bytes(cycle)))
        assert looped.grounding.loop and looped.grounding.smoothed_how is None, shift
        errors.append(score(truth, looped.grounding.translation, 0.0)["net_err_pct"])
    assert np.median(errors) < 1.4 and max(errors) < 6.0, errors


def test_a_take_is_no_loop():
    """The bundled takes start with a reference pose, or stand still at both ends: no loop."""
    from footfall.pipeline import loop_period

    for path in BUNDLED:
        assert loop_period(bvh.load(path)) is None, path.name


def test_a_grip_holds_the_height_and_a_release_falls_under_gravity():
    """held_heights on a made-up hang: the hands 0.5 m over the carrier, still, while the feet
    swing up and down (their floor needs the carrier at 0.4-0.6 m). A grip the take starts in
    hangs as low as the feet allow (0.6 m, where they touch once); after it a body let go falls
    under gravity from rest (s = g t^2 / 2) until its feet meet their floor (0.4 m)."""
    dt, frames = 0.01, 200
    standing = np.full(frames, 0.4)
    standing[:100] = 0.5 + 0.1 * np.sin(np.linspace(0, np.pi, 100))  # the feet reach lowest at frame 50
    height = standing.copy()
    hands = np.full(frames, 0.5)
    holds, falls, _ = hanging.held_heights(height, standing, hands, [(0, 100)], dt, 0, GRAVITY)
    assert holds == [(0, 100)]
    assert np.allclose(height[:100], standing.max())  # 0.6 m: the feet touch at frame 50
    t = np.arange(1, falls[0][1] - falls[0][0] + 1) * dt
    top = standing.max()
    assert falls[0][0] == 100 and np.allclose(height[100:falls[0][1]], top - 0.5 * GRAVITY * t * t)
    assert top - 0.5 * GRAVITY * ((len(t) + 1) * dt) ** 2 <= 0.4  # its feet meet the floor at the next frame
    assert np.all(height[falls[0][1]:] == 0.4)


def test_a_falling_body_is_caught_where_its_hands_hold_again():
    """held_heights: let go at frame 100 from 0.6 m, the body would meet its feet's floor (0.4 m)
    0.2 s later; a grip candidate from frame 110 (one hand re-gripping: not taken for the path)
    catches it where it has fallen to (0.6 - g t^2 / 2, t = 0.11 s after the last frame held), holds it
    there, and lets it fall again."""
    dt, frames = 0.01, 300
    standing = np.full(frames, 0.4)
    standing[:100] = 0.6
    height, hands = standing.copy(), np.full(frames, 0.5)
    holds, falls, _ = hanging.held_heights(height, standing, hands, [(0, 100)], dt, 0, GRAVITY, [(110, 150), (250, 280)])
    assert holds == [(0, 100), (110, 150)]  # the one at 250 comes after the landing: no catch
    caught = 0.6 - 0.5 * GRAVITY * (11 * dt) ** 2
    assert falls[0] == (100, 110) and np.allclose(height[110:150], caught)
    assert falls[1][0] == 150 and np.all(height[falls[1][1]:] == 0.4)


@pytest.mark.parametrize("held_from", [150, 300])
def test_a_captures_dropout_is_bridged(held_from):
    """A solver that loses its markers holds the last pose and writes the next frame where the body
    has gone meanwhile (CMU 03_02 holds 13 frames). The bundled walk with 12 frames held so: read as
    they are, the body stands still through them and the planted foot's jump after them is read as
    a slide, and the walk ends 5.6 and 11.3 cm short of the walk grounded whole; bridged from the
    frame before them to the frame after, within 1 cm of it. The report names the frames, and the
    file's angles are written back as they were."""
    motion = bvh.load(WALK)
    whole = ground_motion(stripped(WALK))
    values = motion.values.copy()
    values[held_from + 1:held_from + 13] = values[held_from]
    dropped = bvh.parse_bvh(strip_bytes(bvh.parse_bvh(bvh.format_bvh(motion.skeleton, values, motion.frame_time))))
    held = ground_motion(dropped)
    gap = held.grounding.translation[-1, [0, 2]] - whole.grounding.translation[-1, [0, 2]]
    assert np.linalg.norm(gap) < 0.01
    assert any(f"12 frames ({held_from + 1}-{held_from + 13})" in w and "dropout" in w for w in held.warnings)
    written = bvh.parse_bvh(held.to_bytes())
    carrier = held.body.carrier.value
    kept = [c for j, spec in enumerate(written.skeleton.joints) if j != carrier
            for c in range(spec.first_channel, spec.first_channel + len(spec.channels))]
    assert np.array_equal(written.values[:, kept], dropped.values[:, kept])  # the held angles as the file has them
    assert not any("dropout" in w for w in whole.warnings)


def test_a_step_down_left_unfinished_at_the_clip_end_walks_on():
    """CMU 03_01's last 1.4 s (frames 261-433 at 120 fps) end with the right foot coming down off
    a block, still in the air at the clip's last frame, while the left stands on the block. The
    lowest, the coming-down foot was pinned, and the body turned back at 1.5-1.8 g sideways, more
    than any shoe's friction gives (FRICTION_MOST, 1 g): 37 % drift, the last 0.25 s 13 cm
    backwards while the truth walked 22 cm on. Where the path needs more than friction, the body
    keeps the velocity either side of it (momentum.within_friction): it walks on. (At 30 fps the
    same cut's turn-back spans too few frames to read: 30 % drift, unchanged.)"""
    import variants
    from footfall.evaluate import evaluate_motion

    from footfall.cli import _describe

    cut = variants.cut(bvh.load(DATA / "cmu_03_01_walk_uneven_terrain.bvh"), 261, 433)
    truth, _ = truth_from(cut, Options(), flights=[])
    result = ground_motion(bvh.parse_bvh(strip_bytes(cut)))
    path = result.grounding.translation[:, [0, 2]]
    kept = result.summary()["within_friction"]  # the report says where: the last stretch, over the turn-back
    assert kept and kept[-1][0] < 140 < 165 < kept[-1][1] and kept == [list(r) for r in result.grounding.within_friction]
    assert f"friction    the path kept within friction in {len(kept)} stretch" in _describe(result.summary(), "o.bvh")
    quarter = int(round(0.25 / cut.frame_time))
    walked = truth.translation[-1, [0, 2]] - truth.translation[-1 - quarter, [0, 2]]
    along = float(np.dot(path[-1] - path[-1 - quarter], walked / np.linalg.norm(walked)))
    assert along > 0.5 * np.linalg.norm(walked), (along, walked)
    scores = evaluate_motion(cut, ["footfall"], Options(), name="03_01 cut")["methods"]["footfall"]
    assert scores["drift_pct"] < 10.0


@needs_shared
def test_a_sideways_walk_is_not_pulled_harder_than_friction(monkeypatch):
    """CMU 06_08 walks sideways, dribbling; at 120 fps the pinning followed crossing feet into
    stretches the body could only follow at over 1 g sideways (no truth frame of the 23 clips'
    stances needs that but where the hands carry: a cartwheel, the playground's bars): 10.0 %
    drift. Keeping the body's velocity through them: under 5 %."""
    path = SHARED / "cmu_06_08_walk_sideways_dribble.bvh"
    truth, _ = truth_from(bvh.load(path), Options())
    clip = stripped(path)
    bounded = score(truth, ground_motion(clip).grounding.translation, 0.0)["drift_pct"]
    monkeypatch.setattr(footfall_stage, "within_friction", lambda horizontal, *args: (horizontal, []))
    unbounded = score(truth, ground_motion(clip).grounding.translation, 0.0)["drift_pct"]
    assert bounded < 5.0 and unbounded > 8.0, (bounded, unbounded)


def test_a_clip_in_the_air_or_too_short_to_read_says_so():
    """Issue 24: a clip under a second, or one with no stance to read a speed or a floor from, gets a
    report line, never a silent floor-standing answer. The bundled vertical jump cut to frames
    108-180 (its flight is 112-176) stands for under 0.1 s: "no frame stands on the floor". The
    bundled run cut to 0.1 s inside its flight 57-73 (no landing in it tells the flight, so every
    frame reads supported) and to 0.5 s: each "a short clip", and the 0.1 s clip no longer says no
    frame stands while it reports all 12 supported, as it once did."""
    import variants

    def warned(path, start, stop):
        result = ground_motion(variants.cut(bvh.load(path), start, stop))
        return " ".join(result.warnings)

    air = re.search(r"no frame stands on the floor \((\d+) of 72 supported\)", warned(JUMP, 108, 180))
    assert air and int(air.group(1)) < 12  # 0.1 s at 120 fps
    tenth = warned(RUN, 60, 72)
    assert "a short clip (0.10 s)" in tenth and "no frame stands" not in tenth
    assert "a short clip (0.50 s)" in warned(RUN, 40, 100)
