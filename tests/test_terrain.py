"""Terrain: where the feet stand at distinct heights, each foothold is the floor under its foot;
a take on one floor comes out as it did."""

from __future__ import annotations

import numpy as np
import pytest

from footfall import bvh
from footfall.evaluate import score, truth_from
from footfall.pipeline import Options, ground_motion, strip_bytes

from conftest import BUNDLED, DATA, SHARED, needs_shared, stripped

TERRAIN = DATA / "cmu_03_01_walk_uneven_terrain.bvh"  # supports 17-41 cm above the take's lowest floor


def test_a_walk_over_steps_climbs_onto_them():
    """CMU 03_01 steps down 25 cm and onto lower blocks: on one floor its body sank at each step
    down and the pinning followed the foot coming down (0.25 m vertical RMSE, 30 % drift); on its
    footholds the vertical error halves and the drift falls by a third."""
    motion = bvh.load(TERRAIN)
    truth, _ = truth_from(motion, Options(), flights=[])
    flat = ground_motion(stripped(TERRAIN), Options(floor="flat"))
    stepped = ground_motion(stripped(TERRAIN))
    assert not flat.grounding.footholds
    heights = [h.height for h in stepped.grounding.footholds]
    assert min(heights) == 0.0 and 0.15 < max(heights) < 0.45  # the truth's supports: 0-0.24 m over its lowest
    flat_score = score(truth, flat.grounding.translation, 0.0)
    stepped_score = score(truth, stepped.grounding.translation, 0.0)
    assert stepped_score["v_rmse_m"] < 0.6 * flat_score["v_rmse_m"]
    assert stepped_score["drift_pct"] < 0.7 * flat_score["drift_pct"]
    summary = stepped.summary()
    assert [f["frames"] for f in summary["footholds"]] == [[h.start, h.stop] for h in stepped.grounding.footholds]


@pytest.mark.parametrize("fps", [72, 40])
def test_a_walk_over_steps_at_other_rates_starts_on_its_block(fps):
    """CMU 03_01 resampled to 72 and 40 fps: its right foot's last frames of stance at the start
    (4 frames, inside the left foot's first foothold) made a foothold of their own, and the same
    foot's next one, after its swing, was linked to it: no double support, so the chain broke
    there and the first 0.6 s stood on the floor, not on its 20 cm block (drift 31.7 and 36.5 %, the
    terrain then rejected for its false flights). Linked through the left foot's foothold instead,
    the take starts on its block, as at 120 and 60 fps, and drifts under the 8 % issue 26 asks."""
    import variants
    from footfall.evaluate import evaluate_motion

    motion = variants.resampled(bvh.load(TERRAIN), fps)
    result = ground_motion(bvh.parse_bvh(strip_bytes(motion)))
    first = min(result.grounding.footholds, key=lambda h: h.start)
    assert first.height > 0.15  # the truth's first support: ~0.2 m over the take's lowest floor
    scores = evaluate_motion(motion, ["footfall"], Options(), name="terrain")["methods"]["footfall"]
    assert scores["drift_pct"] < 8.0


def test_a_toe_less_walk_over_steps_at_30_fps_keeps_its_chain():
    """CMU 03_01 at 30 fps in a toe-less skeleton: the left foot stands 2 frames (67 ms) inside the
    right foot's foothold, between two of its own, and that brief foothold broke the steps' chain (drift 16.2 %, vertical RMSE 24.6 cm; the CMU skeleton: 2.5 %). A foothold too brief
    for a step hands over through the foot still standing: under the 8 % issue 26 asks."""
    import variants
    from footfall.evaluate import evaluate_motion

    motion = variants.toeless(variants.decimated(bvh.load(TERRAIN), 4))
    scores = evaluate_motion(motion, ["footfall"], Options(), name="toe-less")["methods"]["footfall"]
    assert scores["drift_pct"] < 8.0 and scores["v_rmse_m"] < 0.2


def test_a_take_on_one_floor_finds_no_terrain():
    """The bundled flat takes (a walk, a run, a jump, the DAZ run): no footholds, and the same
    bytes as with --floor flat."""
    for path in BUNDLED:
        clip = stripped(path)
        auto = ground_motion(clip)
        assert not auto.grounding.footholds, path.name
        assert auto.to_bytes() == ground_motion(clip, Options(floor="flat")).to_bytes()


SHARED_TERRAIN = DATA.parent.parent / "shared" / "terrain"


@pytest.mark.skipif(not (SHARED_TERRAIN / "cmu_01_06_playground.bvh").exists(), reason="../shared/terrain is not here")
def test_nothing_stands_under_the_floor():
    """The playground take 01_06 stands 1.8 s on a level its chain read 6.4 cm under its floor:
    that is the floor, read through the feet's disagreement. No foothold under 0, and no joint 2 cm
    under the floor (its toes went 5 cm through when the level was kept)."""
    from footfall.evaluate import evaluate_motion

    path = SHARED_TERRAIN / "cmu_01_06_playground.bvh"
    result = ground_motion(stripped(path))
    assert result.grounding.footholds and min(h.height for h in result.grounding.footholds) >= 0.0
    row = evaluate_motion(bvh.load(path), ["footfall"], Options(), None, path.name)
    assert row["methods"]["footfall"]["below_floor_frames"] == 0


@pytest.mark.skipif(not (SHARED_TERRAIN / "cmu_01_13_playground.bvh").exists(), reason="../shared/terrain is not here")
def test_a_drop_off_both_feet_comes_down_to_the_floor():
    """The playground take 01_13 jumps down off both feet from a platform 1.24 m up (its 0.4 s
    flight ends near frame 2580) and walks on the floor to its end. The feet, still against each
    other through the flight, read as a double support: the footholds after it kept the
    platform's height and the body stood 1.2 m up for 7 s (vertical RMSE 64 cm). Feet still
    together through a flight that long flew together; the chain starts again on the floor."""
    path = SHARED_TERRAIN / "cmu_01_13_playground.bvh"
    motion = bvh.load(path)
    truth, _ = truth_from(motion, Options())
    result = ground_motion(stripped(path))
    after = [h for h in result.grounding.footholds if h.start >= 2700]
    assert after and max(h.height for h in after) < 0.1
    error = result.grounding.translation[2700:, 1] - truth.translation[2700:, 1]
    assert abs(float(error.mean())) < 0.1  # was 1.2 m
    assert score(truth, result.grounding.translation, 0.0)["v_rmse_m"] < 0.35  # was 0.64


@pytest.mark.skipif(not (SHARED_TERRAIN / "cmu_01_13_playground.bvh").exists(), reason="../shared/terrain is not here")
def test_a_step_up_the_flat_floor_calls_a_flight_climbs_onto_its_support():
    """CMU 01_13 at 8 s puts its left foot on a platform 0.37 m up (frame ~960, the truth's pads
    still there from then on) and pushes off the floor with the right (its toes leave at ~1000).
    On one flat floor no pad is near it once the right foot lifts, so the first grounding flies
    1000-1035; the left foot's run starts at that "landing", 0.5 s after the double support, so
    the search near it found none and the platform began a chain of its own, read as the floor:
    the body stood 29 cm low for 2.8 s (76 % of the take's squared vertical error). The double
    support is searched from the flight's start: the step is read across it."""
    path = SHARED_TERRAIN / "cmu_01_13_playground.bvh"
    truth, _ = truth_from(bvh.load(path), Options())
    result = ground_motion(stripped(path))
    on_platform = next(h for h in result.grounding.footholds if h.foot == 0 and h.start <= 1040 < h.stop)
    assert on_platform.start < 1000 and on_platform.height > 0.2  # the truth's: 0.31-0.33 over the floor's pads
    assert not any(a < 1030 and b > 1005 for a, b in result.grounding.flights)
    error = result.grounding.translation[1040:1120, 1] - truth.translation[1040:1120, 1]
    assert abs(float(error.mean())) < 0.08  # was -0.29


@pytest.mark.skipif(not (SHARED_TERRAIN / "cmu_01_13_playground.bvh").exists(), reason="../shared/terrain is not here")
def test_feet_lowered_off_a_platform_from_a_bar_leave_it(monkeypatch):
    """CMU 01_13 at 21.1 s stands on a platform 1.25 m up, hands on a bar over it, and lowers
    itself off its edge: the hands stay at 2.0-2.2 m while the feet sink 0.8 m, then it lets go
    and lands on the floor near frame 2580. The feet, still against each other, kept the
    platform's level to frame 2561: held up on it, the body rose 0.45 m under the held hands and
    flew up to 2.25 m, landing at 2640 (0.91 m RMSE over 2540-2640; 0.58 since a foot planted
    inside a flight ends it, flights.stance_inside). Feet that the held hands take more than
    LEVEL_TOLERANCE under their level have left it: the body hangs, falls and lands."""
    from footfall.grounding import hanging

    path = SHARED_TERRAIN / "cmu_01_13_playground.bvh"
    truth, _ = truth_from(bvh.load(path), Options(), flights=[])
    window = slice(2540, 2640)

    def error(result):
        return float(np.sqrt(np.mean((result.grounding.translation[window, 1] - truth.translation[window, 1]) ** 2)))

    left = ground_motion(stripped(path))
    monkeypatch.setattr(hanging, "LEVEL_TOLERANCE", np.inf)  # the feet held on their level, as before
    kept = ground_motion(stripped(path))
    assert error(left) < 0.2 < 0.5 < error(kept), (error(left), error(kept))
    landing = next(b for a, b in left.grounding.flights if a <= 2560 < b)
    assert 2575 <= landing <= 2600  # the truth's feet meet the floor at 2578-2584, not at 2640 as before
    assert score(truth, left.grounding.translation, 0.0)["v_rmse_m"] < 0.13  # was 0.19


MONKEY_BARS = DATA.parent.parent / "shared" / "data" / "cmu_01_14_playground_climb_jump_down.bvh"


@pytest.mark.skipif(not MONKEY_BARS.exists(), reason="../shared/data is not here")
def test_a_take_that_starts_hanging_hangs_as_high_as_its_fall_says(monkeypatch):
    """CMU 01_14 starts hanging from monkey bars, its feet 1.4 m up, its hands under its chin for
    16 frames (its grip begins at frame 17), lets go at 1.1-1.3 s and lands 0.6 m lower. A grip
    the take starts in hung as low as its feet allow: they touched the floor, 1.27 m RMSE over
    frames 20-130. Its height is the one from which the release falls to the landing."""
    from footfall.grounding import hanging

    truth, _ = truth_from(bvh.load(MONKEY_BARS), Options())
    window = slice(20, 130)

    def error(result):
        return float(np.sqrt(np.mean((result.grounding.translation[window, 1] - truth.translation[window, 1]) ** 2)))

    fallen = ground_motion(stripped(MONKEY_BARS))
    monkeypatch.setattr(hanging, "starts_the_take", lambda a, first, dt: a <= first)  # as before
    floored = ground_motion(stripped(MONKEY_BARS))
    assert fallen.grounding.grips[0][0] == 17 and floored.grounding.grips[0][0] == 17
    assert error(fallen) < 0.3 < 1.0 < error(floored), (error(fallen), error(floored))
    assert score(truth, fallen.grounding.translation, 0.0)["v_rmse_m"] < 0.2  # was 0.34
    assert 1.2 < fallen.summary()["starts_hanging_m"] < 1.7  # the report says so: the truth's feet 1.4 m up
    assert floored.summary()["starts_hanging_m"] is None


def test_a_handover_is_measured_in_its_own_double_support():
    """A foot that stood beside the other foot on a step, then came down to the floor past it, has
    a planted run from its landing whose double support with the other foot, found within 0.35 s,
    began while it still stood on the step: the step was read from there, upward. The window of a
    handover lies after the later foot's previous foothold. CMU 03_01 (bundled) drifted 16.7 %
    (the issue's bound for it: 8 %)."""
    truth, _ = truth_from(bvh.load(TERRAIN), Options(), flights=[])
    result = ground_motion(stripped(TERRAIN))
    assert score(truth, result.grounding.translation, 0.0)["drift_pct"] < 8.0


@pytest.mark.skipif(not (SHARED_TERRAIN / "cmu_01_02_playground.bvh").exists(), reason="../shared/terrain is not here")
def test_a_climb_down_in_two_steps_ends_on_the_floor():
    """The playground take 01_02 ends climbing down from a platform over a lower step to the floor
    and standing there 2 s; its second foot's step down was read from the double support it had
    on the platform, upward, and the take ended 0.77 m up (vertical RMSE 22 cm at 30 fps)."""
    import variants

    motion = variants.decimated(bvh.load(SHARED_TERRAIN / "cmu_01_02_playground.bvh"), 4)
    truth, _ = truth_from(motion, Options(), flights=[])
    result = ground_motion(bvh.parse_bvh(strip_bytes(motion)))
    assert result.grounding.footholds[-1].height < 0.2  # was 0.77
    assert score(truth, result.grounding.translation, 0.0)["v_rmse_m"] < 0.08


@pytest.mark.skipif(not (SHARED_TERRAIN / "cmu_01_04_playground.bvh").exists(), reason="../shared/terrain is not here")
@pytest.mark.parametrize("step", [1, 4])
def test_a_step_down_is_read_where_the_lowered_foot_has_landed(step):
    """01_04 steps down from a 0.6 m platform onto a 0.3 m block, then to the floor, and walks
    there for 8 s. The lowered foot is the lowest from the moment it passes under the platform, so
    its planted run starts 0.4 s before it lands; the two feet were still against each other
    (under 0.8 m/s) for 10 frames while it came down at 0.6 m/s, which was read as the double
    support: the first step down measured 0 m, and the 8 s on the floor stood 0.3 m up (vertical
    RMSE 22 cm). The handover is now the window in which the feet are stillest against each
    other, and a window that starts after the earlier foot's planted run and runs on into its next
    foothold is that foothold's."""
    import variants

    motion = bvh.load(SHARED_TERRAIN / "cmu_01_04_playground.bvh")
    motion = variants.decimated(motion, step) if step > 1 else motion
    truth, _ = truth_from(motion, Options(), flights=[])
    result = ground_motion(bvh.parse_bvh(strip_bytes(motion)))
    on_floor = [h.height for h in result.grounding.footholds if 1800 // step <= h.start < 2600 // step]
    assert on_floor and max(on_floor) < 0.1  # was 0.30
    assert score(truth, result.grounding.translation, 0.0)["v_rmse_m"] < 0.06  # was 0.22 / 0.23


def test_a_surface_stood_on_again_is_read_at_its_height():
    """A chain that steps up 0.3 m onto a block, down to the floor and up onto the same block
    again reads the second step 0.34 m: the block is the one it stood on, not a new one 4 cm
    higher. A level within 5 cm of one stood on before is that surface; a step to a level 8 cm
    from every other is a new one."""
    from footfall.grounding.terrain import _levels_of

    holds = [(0, 10, 0), (5, 20, 1), (15, 30, 0), (25, 40, 1), (35, 50, 0)]
    links = [(k, k + 1, np.arange(holds[k + 1][0], holds[k][1])) for k in range(4)]
    levels, chains = _levels_of(holds, links, [0.3, 0.0, -0.3, 0.34])
    assert levels == pytest.approx([0.0, 0.3, 0.3, 0.0, 0.3]) and chains == [0] * 5
    levels, _ = _levels_of(holds, links, [0.3, 0.0, -0.3, 0.38])
    assert levels[-1] == pytest.approx(0.38)


@pytest.mark.skipif(not (SHARED_TERRAIN / "cmu_03_03_terrain_walk.bvh").exists(), reason="../shared/terrain is not here")
def test_a_walk_back_and_forth_over_blocks_keeps_its_height():
    """CMU 03_03 walks 38 s back and forth over blocks 5-42 cm high. At 30 fps each step's reading
    scatters by a few cm and the chain of steps rose 20-30 cm above the truth by the take's middle
    (vertical RMSE 18 cm); read as the same surfaces when the chain comes back to them, 11 cm."""
    import variants

    motion = variants.decimated(bvh.load(SHARED_TERRAIN / "cmu_03_03_terrain_walk.bvh"), 4)
    truth, _ = truth_from(motion, Options(), flights=[])
    result = ground_motion(bvh.parse_bvh(strip_bytes(motion)))
    # 0.182 with each step read after the last; 0.136 with a level stood on again within 5 cm that
    # level; 0.065 with a foothold within a foot's length of one stood on too (_networked)
    assert score(truth, result.grounding.translation, 0.0)["v_rmse_m"] < 0.10


def test_a_place_stood_on_again_is_read_at_its_height():
    """A chain goes from the floor up 0.30 onto a block, 8 cm down onto the next (read as no step:
    under LEVEL_TOLERANCE), 0.22 down to the floor where it started. Read one step after another,
    it comes back 8 cm over the floor it left, a level of its own; where the last foothold stands
    within a foot's length of the first, least squares over the four relations spreads the 8 cm
    over them (2 cm each) and it comes back to the floor. Two footholds a foot's length apart that
    read 0.3 m apart (a ladder's rung over the floor's spot) stay apart."""
    from footfall.grounding.terrain import _anchored, _levels_of, _networked

    holds = [(0, 10, 0), (5, 20, 1), (15, 30, 0), (25, 40, 1)]
    links = [(k, k + 1, np.arange(holds[k + 1][0], holds[k][1])) for k in range(3)]
    steps = [0.30, -0.08, -0.22]
    read, chains = _levels_of(holds, links, steps)
    assert read == pytest.approx([0.0, 0.30, 0.30, 0.08])
    durations = [0.2] * 4
    anchored = _anchored(read, chains, durations)
    places = np.array([[0.0, 0.0], [0.5, 0.0], [1.0, 0.0], [0.05, 0.0]])
    levels = _networked(holds, links, steps, read, chains, anchored, places, reach=0.15)
    assert levels[3] - levels[0] == pytest.approx(0.02)
    assert levels[1] - levels[0] == pytest.approx(0.28)
    far = _networked(holds, links, steps, read, chains, anchored, places, reach=0.01)
    assert far == pytest.approx(read)  # no revisit: the chain's reading
    rung = places.copy()
    rung[2] = [0.02, 0.0]  # the lower block's foothold over the first one's spot, 0.30 above it
    assert _networked(holds, links, [0.30, 0.0, -0.30], [0.0, 0.30, 0.30, 0.0], chains,
                      np.array([0.0, 0.30, 0.30, 0.0]), rung, reach=0.15) == pytest.approx([0.0, 0.30, 0.30, 0.0])


def test_least_squares_levels_are_numpys():
    """_least_squares, conjugate gradients over the relations' graph, gives numpy's least-squares
    solution (up to the constant each connected part is free by)."""
    from footfall.grounding.terrain import _least_squares

    rng = np.random.default_rng(7)
    n = 30
    first = np.concatenate([np.arange(1, n), rng.integers(0, n, 25)])
    second = np.concatenate([np.arange(n - 1), rng.integers(0, n, 25)])
    keep = first != second
    first, second = first[keep], second[keep]
    values = rng.normal(0.0, 0.2, len(first))
    solved = _least_squares(n, first, second, values, np.zeros(n))
    matrix = np.zeros((len(first), n))
    matrix[np.arange(len(first)), first], matrix[np.arange(len(first)), second] = 1.0, -1.0
    expected = np.linalg.lstsq(matrix, values, rcond=None)[0]
    assert solved - solved[0] == pytest.approx(expected - expected[0], abs=1e-9)


def test_a_staircase_climbed_one_way_keeps_its_rise():
    """Eight stairs of 17 cm, each climbed landing on the heel beside the other foot's pushing toe.
    Every step pairs the same pads, and their median, which _steps takes off as the pads' own
    disagreement, is the rise itself: the stairs read flat. The disagreement taken off is at most
    5 cm (a pairing's on one floor: 1-5 cm in CMU's walks), so each stair reads 12 cm at least
    (the median still takes 5 cm of each: a climb's pads cannot be told from its steps)."""
    from footfall.grounding.terrain import _steps

    rise, n = 0.17, 8
    feet = np.array([0, 0, 1, 1])  # each foot's heel and toe tip
    holds = [(10 * k, 10 * k + 15, k % 2) for k in range(n)]
    bottoms = np.ones((10 * n + 20, 4))
    links = []
    for k in range(1, n):
        frames = np.arange(10 * k, 10 * k + 5)
        later, earlier = 2 * holds[k][2], 2 * holds[k - 1][2]
        bottoms[frames, later], bottoms[frames, later + 1] = rise * k, rise * k + 0.05  # the landing heel
        bottoms[frames, earlier + 1], bottoms[frames, earlier] = rise * (k - 1), rise * (k - 1) + 0.05  # the toe
        links.append((k - 1, k, frames))
    steps = _steps(holds, links, bottoms, feet)
    assert min(steps) > 0.11  # was 0.0 each


def test_nothing_stands_under_a_chains_floor():
    """A chain's floor is the lowest level it stands on 0.3 s or more; a level read below it for
    less (a random-angle take's 0.2 s, 14 cm under) is that floor too, as one just under it is:
    read there, the body's joints went under the floor and the floor-work pass ran again."""
    from footfall.grounding.terrain import _anchored

    levels = _anchored([0.0, -0.137, 0.0, 0.25], [0, 0, 0, 0], [0.5, 0.2, 0.4, 0.6])
    assert levels.tolist() == pytest.approx([0.0, 0.0, 0.0, 0.25])


def test_a_body_hanging_from_bars_is_held_at_its_hands_height():
    """The monkey-bar excerpt hangs from its first frame, the truth's feet 20-140 cm above the
    floor through its first grip. Held up by its feet (--no-hang), the body lies on the floor
    there (vertical RMSE 0.66 m); held by its hands, at the lowest height its feet allow, it hangs,
    and none of its frames is a flight (its feet's swing read as falls: 115-180, 222-236, 245-257),
    and the error falls to under a half (0.25 m: the wrists ride up the bar as it pulls)."""
    path = DATA / "cmu_01_14_monkey_bars_excerpt.bvh"
    truth, _ = truth_from(bvh.load(path), Options(), flights=[])
    held = ground_motion(stripped(path))
    feet = ground_motion(stripped(path), Options(hang=False))
    a, b = held.grounding.grips[0]
    assert a == 0 and b - a > 200
    truth_lowest = (truth.points + truth.translation[:, None, :])[a:b, :, 1].min(axis=1) - truth.floor
    assert truth_lowest.min() > 0.15  # the truth hangs throughout
    held_error = score(truth, held.grounding.translation, 0.0)["v_rmse_m"]
    assert held_error < 0.5 * score(truth, feet.grounding.translation, 0.0)["v_rmse_m"]
    assert not any(a <= f < b for f, _ in held.grounding.flights)  # held, not in the air


@pytest.mark.skipif(not (SHARED_TERRAIN / "cmu_01_10_playground.bvh").exists(), reason="../shared/terrain is not here")
@pytest.mark.parametrize("step", [1, 4], ids=["120fps", "30fps"])
def test_a_body_let_down_from_a_bar_is_held_by_its_hands(step):
    """CMU 01_10 at 12.9-14.5 s hangs from a bar overhead, its feet leaving the platform with no
    push (the body was not rising): no jump, though its hands are up, so it is let down from them.
    Held up by its feet (--no-hang), it fell 1.3 m to the floor there (a flight of 0.5 s, frames
    1541-1602); held by its hands, no flight lasts in that grip and the vertical error falls by a
    quarter. At 30 fps the flight the feet read there is 0.13 s and takes off at 0.07 m/s, a
    tenth of what a jump that long needs: let down too (it was read as a jump: 38.6 cm RMSE, as
    --no-hang's; now 31.7; 9.8 since the seat before it holds its height: the next test)."""
    whole = bvh.load(SHARED_TERRAIN / "cmu_01_10_playground.bvh")
    motion = bvh.parse_bvh(bvh.format_bvh(whole.skeleton, whole.values[::step], whole.frame_time * step))
    truth, _ = truth_from(motion, Options(), flights=[])
    held = ground_motion(bvh.parse_bvh(strip_bytes(motion)))
    feet = ground_motion(bvh.parse_bvh(strip_bytes(motion)), Options(hang=False))
    grip = next(g for g in held.grounding.grips if g[0] <= 1560 // step and g[1] >= 1700 // step)
    assert not any(grip[0] <= a and (b - a) * step > 12 and b <= grip[1] for a, b in held.grounding.flights)
    assert any(a <= 1560 // step < b for a, b in feet.grounding.flights)
    held_error = score(truth, held.grounding.translation, 0.0)["v_rmse_m"]
    assert held_error < (0.8 if step == 1 else 0.9) * score(truth, feet.grounding.translation, 0.0)["v_rmse_m"]


@pytest.mark.skipif(not (SHARED_TERRAIN / "cmu_01_10_playground.bvh").exists(), reason="../shared/terrain is not here")
@pytest.mark.parametrize("step", [1, 4], ids=["120fps", "30fps"])
def test_legs_hanging_off_a_seat_do_not_lift_it(step):
    """CMU 01_10 sits on a platform's edge at 10-12 s and lets its legs down over it (its lowest
    foot from 1.5 to 0.9 m over the floor, the truth's carrier 1.8 -> 1.6 m), then hangs from a bar
    until it drops at 16.3 s. The seat kept the feet on the platform's level, so the legs going
    down lifted the body 0.4 m, and the grips after it started from there: 45-47 cm RMSE over
    10-16.3 s. A seat holds its height, and feet more than LEVEL_TOLERANCE under their level have
    left it over the edge (their floor the lowest level, through the catches that follow until
    they stand again); the seat and the grips are held in time order, each starting at the height
    the one before left (12-15 cm there; the whole take 23 -> 9 cm at 120 fps, 24 -> 10 at 30)."""
    whole = bvh.load(SHARED_TERRAIN / "cmu_01_10_playground.bvh")
    motion = bvh.parse_bvh(bvh.format_bvh(whole.skeleton, whole.values[::step], whole.frame_time * step))
    truth, _ = truth_from(motion, Options(), flights=[])
    result = ground_motion(bvh.parse_bvh(strip_bytes(motion)))
    assert any(a <= 1300 // step and b >= 1390 // step for a, b in result.grounding.seats)
    window = slice(1200 // step, 1950 // step)
    error = result.grounding.translation[window, 1] - truth.translation[window, 1]
    assert float(np.sqrt(np.mean(error ** 2))) < 0.2  # was 0.45 and 0.47
    assert score(truth, result.grounding.translation, 0.0)["v_rmse_m"] < 0.12  # was 0.23 and 0.24


SIT = DATA.parent.parent / "shared" / "data" / "cmu_01_08_playground_climb_sit_lower_to_ground.bvh"


@pytest.mark.skipif(not SIT.exists(), reason="../shared/data is not here")
def test_a_body_sitting_on_an_edge_keeps_its_height(monkeypatch):
    """CMU 01_08 sits on a platform's edge from 10.5 to 15.4 s, its legs dangling and kicking (the
    truth's carrier within a few cm; its lowest foot 70-135 cm above the floor), its hands on a
    bar at its chin for a while (a grip). Read on the lowest foot, the body rose and fell with
    every kick (its error's spread through each seat 8 cm, on average); there the COM lies
    0.3-0.8 m outside what the feet stand on, which would throw the body over at 0.4-2.5 g: a
    seat carries it, and holds its height (the spread 2 cm: each seat keeps a bias of its own,
    from the height it began at)."""
    from footfall.grounding import footfall as stages

    truth, _ = truth_from(bvh.load(SIT), Options(), flights=[])
    seated = ground_motion(stripped(SIT))
    assert ground_motion(stripped(SIT), Options(hang=False)).grounding.seats == []  # the feet alone
    monkeypatch.setattr(stages.seating, "seats", lambda *args, **kwargs: [])
    unseated = ground_motion(stripped(SIT))
    seats = [(a, b) for a, b in seated.grounding.seats if a >= 1200 and b <= 1900]  # at 120 fps
    assert sum(b - a for a, b in seats) > 300, seated.grounding.seats

    def spread(result):  # the error's spread through each seat, weighted by its frames
        errors = [result.grounding.translation[a:b, 1] - truth.translation[a:b, 1] for a, b in seats]
        return sum(len(e) * float(e.std()) for e in errors) / sum(len(e) for e in errors)

    assert spread(seated) < spread(unseated) / 3, (spread(seated), spread(unseated))
    assert not unseated.grounding.seats and seated.summary()["seats"] == [list(s) for s in seated.grounding.seats]
    assert score(truth, seated.grounding.translation, 0.0)["v_rmse_m"] < score(truth, unseated.grounding.translation, 0.0)["v_rmse_m"]


@pytest.mark.skipif(not (SHARED_TERRAIN / "cmu_01_13_playground.bvh").exists(), reason="../shared/terrain is not here")
def test_a_bar_held_at_the_chin_holds_the_body(monkeypatch):
    """CMU 01_13 at 10.4-11.1 s holds a bar at its chin, its legs lifted off the platform 1.1 m up
    (the truth's carrier drops 15 cm). Its hands are 5-12 cm under its head's top, so a grip that
    wanted them over it found none there: read on the feet, the body fell 1.2 m in a 0.5 s flight
    (frames 1247-1306; 91 cm RMSE over 1250-1330). Held by hands at the chin or above, no flight
    there, and the error there falls under a half."""
    from footfall.grounding import hanging

    path = SHARED_TERRAIN / "cmu_01_13_playground.bvh"
    truth, _ = truth_from(bvh.load(path), Options(), flights=[])
    held = ground_motion(stripped(path))
    monkeypatch.setattr(hanging, "CHIN_SHARE", 0.0)  # the hands over the head's top, as before
    overhead = ground_motion(stripped(path))
    window = slice(1250, 1330)
    error = [float(np.sqrt(np.mean((r.grounding.translation[window, 1] - truth.translation[window, 1]) ** 2)))
             for r in (held, overhead)]
    assert any(a <= 1247 < b for a, b in overhead.grounding.flights)
    assert not any(a < 1330 and b > 1250 for a, b in held.grounding.flights)
    assert error[0] < error[1] / 2, error


def test_a_let_down_takes_off_from_a_stance():
    """A flight with no push in a grip candidate is a body let down from a bar, unless it takes
    off as the feet land (the jump shot's landing squat with its arms still up, in its five-toed
    form: read as a let-down, the body was held up over its landing, 1.2 -> 5.1 cm RMSE)."""
    from footfall.grounding.hanging import _let_down

    dt, supported = 1 / 120, np.zeros(600)  # the supported body not rising: no push
    assert _let_down((361, 380), [(300, 330), (369, 387)], supported, dt, 0, 9.81)  # 0.33 s of stance before
    assert not _let_down((361, 380), [(330, 368), (369, 387)], supported, dt, 0, 9.81)  # one frame after a landing
    rising = np.arange(600) * dt * 2.0  # rising at 2 m/s: a push (a 0.15 s flight needs 0.74)
    assert not _let_down((361, 380), [(300, 330), (369, 387)], rising, dt, 0, 9.81)


@needs_shared
def test_a_grip_at_30_fps_is_read_as_at_120():
    """CMU 01_08 hangs 2.2 s from bars (frames 1851-2115 at 120 fps, 463-529 at 30). At 120 fps the
    feet's path through it needs 110 (m/s^2)^2, beyond friction's 24, and the hands hold the body;
    at 30 fps its acceleration was taken over 4 frames (133 ms), read 11, and the body sat on a
    seat, drifting 8.7 % against paper-pin's 6.5. Over the physics window's 2 frames it reads 82:
    held, as at 120 fps, and no worse than paper-pin."""
    import variants
    from footfall.evaluate import evaluate_motion

    motion = variants.decimated(bvh.load(SHARED / "cmu_01_08_playground_climb_sit_lower_to_ground.bvh"), 4)
    result = ground_motion(bvh.parse_bvh(strip_bytes(motion)))
    assert any(a <= 470 and b >= 525 for a, b in result.grounding.grips)
    row = evaluate_motion(motion, ["footfall", "paper-pin"], Options(), None, "01_08@30")["methods"]
    assert row["footfall"]["drift_pct"] < row["paper-pin"]["drift_pct"]


@needs_shared
def test_a_take_that_starts_on_the_bars_hangs_at_20_fps():
    """01_14 starts hanging from monkey bars, its hips 1.55-1.77 m up for 1.3 s. At 20 fps (a
    text-to-motion rate) that grip read as a seat 0.9 m up (vertical RMSE 23 cm, drift 10.8 %);
    now it hangs as at 30 and 120 fps."""
    import variants

    motion = variants.decimated(bvh.load(SHARED / "cmu_01_14_playground_climb_jump_down.bvh"), 6)
    truth, _ = truth_from(motion, Options(), flights=[])
    result = ground_motion(bvh.parse_bvh(strip_bytes(motion)))
    assert result.grounding.starts_hanging_m is not None and not any(a <= 5 for a, _ in result.grounding.seats)
    assert score(truth, result.grounding.translation, 0.0)["v_rmse_m"] < 0.18  # was 0.229


@pytest.mark.skipif(not (SHARED_TERRAIN / "cmu_03_02_terrain_walk.bvh").exists(), reason="../shared/terrain is not here")
def test_a_dropouts_frames_are_kept_above_the_floor_as_written():
    """03_02 at 20 fps (every 6th frame) has a capture's dropout at frames 3-4 (they repeat frame
    2 exactly). footfall grounds the pose bridged across it, but writes the file's own values
    there: the lift that keeps every joint above the floor judged the bridged pose, and frame 4
    as written held a joint 2.9 cm under it. Judged on the pose written too, no frame has a
    joint over 2 cm under the floor."""
    import variants

    motion = variants.decimated(bvh.load(SHARED_TERRAIN / "cmu_03_02_terrain_walk.bvh"), 6)
    truth, _ = truth_from(motion, Options(), flights=[])
    result = ground_motion(bvh.parse_bvh(strip_bytes(motion)))
    assert any("dropout" in w for w in result.warnings)
    assert score(truth, result.grounding.translation, 0.0)["below_floor_frames"] == 0
