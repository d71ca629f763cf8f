"""Contracts: each promise the code makes, checked where a plausible bug would break it (issue 29's
planted mutants: paper-pin's sign, flights against the airborne mask, x-up files, --up and numeric
--units honoured, the output's mode, a median of one sample; and the flags no test exercised)."""

from __future__ import annotations

import json
import os
import subprocess

import numpy as np
import pytest

from conftest import BUNDLED, DATA, stripped
from footfall import bvh
from footfall.evaluate import score, truth_from
from footfall.grounding import GRAVITY, GroundingInput
from footfall.grounding.momentum import window_medians
from footfall.grounding.paper import paper_inertia, paper_pin
from footfall.grounding.signal import mask_runs
from footfall.pipeline import Options, ground_motion, strip_bytes
from test_cli import FOOTFALL, SAMPLE, run

WALK = DATA / "cmu_02_01_walk.bvh"
RUN = DATA / "cmu_09_06_run.bvh"
JUMP = DATA / "cmu_02_04_jump_vertical_balance.bvh"


def _input(points: np.ndarray, dt: float = 0.01, first: int = 0) -> GroundingInput:
    return GroundingInput(points=points, com=points.mean(axis=1), frame_time=dt, first=first, ground=0.0,
                          gravity=GRAVITY)


def test_paper_pin_is_equation_2_by_hand():
    """Two end parts; the lowest is the pivot. Eq. 2: the body moves opposite to the pivot's
    body-relative motion, y = ground - pivot height. Frame 0 -> 1: the pivot (part 0) slides back
    by 0.1 in x, so the body goes +0.1; 1 -> 2: part 1 is lowest and moves -0.2 in z: body +0.2."""
    points = np.array([
        [[0.0, 0.05, 0.0], [0.3, 0.20, 0.0]],
        [[-0.1, 0.04, 0.0], [0.3, 0.10, 0.0]],
        [[-0.1, 0.30, 0.0], [0.3, 0.02, -0.2]],
    ])
    points[2, 1] = [0.3, 0.02, -0.2]
    points[1, 1] = [0.3, 0.10, 0.0]
    result = paper_pin(_input(points))
    np.testing.assert_allclose(result.translation[:, 1], [-0.05, -0.04, -0.02])
    np.testing.assert_allclose(result.translation[:, [0, 2]], [[0, 0], [0.1, 0], [0.1, 0.2]], atol=1e-12)
    assert result.contact.argmax(axis=1).tolist() == [0, 0, 1]


def test_paper_inertia_keeps_the_take_off_velocity_under_gravity_by_hand():
    """One point, pinned while it touches the floor (y 0), then lifted by the body (its body-
    relative height rises out of reach of gravity's fall): eqs. 4-6 keep the last supported
    per-frame velocity (v = +0.01 m/frame up, h = the pivot's last step reversed) and subtract
    g dt^2 per frame accumulated: y(k + c) = y(k) + v c - g dt^2 c (c + 1) / 2 per eq. 4."""
    dt = 0.01
    n = 8
    points = np.zeros((n, 1, 3))
    points[:, 0, 0] = -0.02 * np.arange(n)  # the foot slides back 2 cm a frame: the body moves +2 cm
    points[:3, 0, 1] = [0.0, -0.01, -0.02]  # supported: the body rises 1 cm a frame
    points[3:, 0, 1] = 0.5  # then the foot tucks up under the body: out of the floor's reach from frame 3
    result = paper_inertia(_input(points, dt))
    g = GRAVITY * dt * dt
    y2 = 0.02
    expected = [y2 + 0.01 * c - g * c * (c + 1) / 2 for c in range(1, n - 2)]
    np.testing.assert_allclose(result.translation[3:, 1], expected, atol=1e-12)
    np.testing.assert_allclose(np.diff(result.translation[2:, 0]), 0.02, atol=1e-12)  # h kept
    assert result.flights == [(3, n)] and result.airborne[3:].all() and not result.airborne[:3].any()


@pytest.mark.parametrize("path", [RUN, JUMP], ids=lambda p: p.name)
@pytest.mark.parametrize("method", ["footfall", "paper-inertia"])
def test_flights_are_the_runs_of_airborne_half_open(path, method):
    grounding = ground_motion(stripped(path), Options(method=method)).grounding
    assert grounding.flights, "a run and a jump have flights"
    assert [tuple(f) for f in grounding.flights] == mask_runs(grounding.airborne)
    for a, b in grounding.flights:
        assert grounding.airborne[a:b].all() and not grounding.airborne[a - 1] and (b == len(grounding.airborne)
                                                                                       or not grounding.airborne[b])


def test_a_median_needs_two_samples():
    velocity = np.arange(20, dtype=float).reshape(10, 2)
    usable = np.zeros(9, bool)
    usable[4] = True
    medians, counts = window_medians(velocity, usable, np.array([0]), np.array([9]), 0)
    assert counts.tolist() == [1] and np.isnan(medians).all()
    usable[5] = True
    medians, counts = window_medians(velocity, usable, np.array([0]), np.array([9]), 0)
    assert counts.tolist() == [2] and medians[0].tolist() == [9.0, 10.0]


def _turned(motion: bvh.Motion, matrix: np.ndarray) -> bvh.Motion:
    import sys
    sys.path.insert(0, str(DATA.parent / "benchmarks"))
    import variants
    return variants.turned_axes(motion, matrix)


@pytest.mark.parametrize("up, matrix", [
    ("x", np.array([[0.0, 1, 0], [-1, 0, 0], [0, 0, 1]])),    # +Y -> +X, a proper rotation (no mirror)
    ("-x", np.array([[0.0, -1, 0], [1, 0, 0], [0, 0, 1]])),   # +Y -> -X
])
def test_x_up_files_ground_as_the_y_up_original_unmirrored(up, matrix):
    """The walk turned so its up is +X or -X (a rotation, not a reflection): inferred right, and the
    grounded path is the Y-up one turned the same way (a mirror would flip one horizontal axis)."""
    motion = stripped(WALK)
    turned = _turned(motion, matrix)
    base, result = ground_motion(motion), ground_motion(turned)
    assert result.body.up.value == up
    np.testing.assert_allclose(result.translation, base.translation @ matrix.T, atol=0.05)  # file units


def test_a_given_up_axis_is_used_and_said_to_be_given(tmp_path):
    motion = stripped(WALK)
    z_up = _turned(motion, np.array([[1.0, 0, 0], [0, 0, -1], [0, 1, 0]]))
    given = ground_motion(z_up, Options(up="z"))
    assert given.body.up.value == "z" and given.body.up.how.startswith("given")
    path = tmp_path / "z_up.bvh"
    path.write_bytes(bvh.format_bvh(z_up.skeleton, z_up.values, z_up.frame_time))
    done = run("ground", path, "-o", tmp_path / "out.bvh", "--up", "-z")  # flipped, given: the head ends under the feet
    assert done.returncode != 0 and b"--up" in done.stderr and not (tmp_path / "out.bvh").exists()


def test_numeric_units_are_metres_per_file_unit():
    """--units 0.056444 is the CMU unit (metres per unit, not units per metre): the same answer as
    --units cmu; its inverse, 17.7, is a body 300 m tall, and warned."""
    clip = stripped(WALK)
    named = ground_motion(clip, Options(units="cmu"))
    numeric = ground_motion(clip, Options(units=0.0254 / 0.45))
    np.testing.assert_allclose(numeric.translation, named.translation, atol=1e-9)
    inverse = ground_motion(clip, Options(units=0.45 / 0.0254))
    assert any("no human" in w for w in inverse.warnings)


def test_a_new_output_takes_the_umask(tmp_path):
    out = tmp_path / "walk.bvh"
    done = subprocess.run(f"umask 027 && {FOOTFALL} ground {SAMPLE} -o {out}", shell=True, capture_output=True)
    assert done.returncode == 0, done.stderr
    assert os.stat(out).st_mode & 0o777 == 0o640
    kept = tmp_path / "kept.bvh"
    kept.write_bytes(b"x")
    os.chmod(kept, 0o604)
    subprocess.run(f"umask 077 && {FOOTFALL} ground {SAMPLE} -o {kept} --force", shell=True, check=True,
                   capture_output=True)
    assert os.stat(kept).st_mode & 0o777 == 0o604  # a replaced file keeps its own mode


def test_tpose_flags_choose_the_first_frame(tmp_path):
    """The sample's frame 0 is a T-pose: detected and left out; --no-tpose grounds it too (the
    report's reference line goes), --tpose on a clip without one leaves frame 0 out anyway."""
    auto = ground_motion(stripped(WALK))
    kept = ground_motion(stripped(WALK), Options(tpose=False))
    assert auto.body.motion_start == 1 and kept.body.motion_start == 0
    done = run("ground", SAMPLE, "-o", tmp_path / "a.bvh", "--no-tpose")
    assert done.returncode == 0 and b"reference pose" not in done.stderr
    cut = bvh.parse_bvh(bvh.format_bvh(stripped(WALK).skeleton, stripped(WALK).values[1:], 1 / 120))
    assert ground_motion(cut).body.motion_start == 0
    assert ground_motion(cut, Options(tpose=True)).body.motion_start == 1


def test_the_joint_flag_chooses_the_carrier(tmp_path):
    done = run("ground", SAMPLE, "-o", tmp_path / "a.bvh", "--joint", "Hips", "--report", tmp_path / "r.jsonl")
    assert done.returncode == 0 and json.loads((tmp_path / "r.jsonl").read_text())["carrier"] == "Hips"
    done = run("ground", SAMPLE, "-o", tmp_path / "b.bvh", "--joint", "Nope")
    assert done.returncode == 1 and b"no joint named 'Nope'" in done.stderr


def test_eval_writes_markdown_and_takes_classes(tmp_path):
    classes = tmp_path / "classes.csv"
    classes.write_text("cmu_02_01_walk.bvh,dance\n")  # a class given wins over the name's
    md = tmp_path / "t.md"
    done = run("eval", WALK, "-m", "footfall", "--markdown", md, "--classes", classes, "--json", tmp_path / "s.json")
    assert done.returncode == 0, done.stderr
    assert "| dance (1) |" in md.read_text()
    assert json.loads((tmp_path / "s.json").read_text())["clips"][0]["class"] == "dance"


# measured on main (drift %, vertical RMSE m) per bundled clip and method; each bound is 1.5x that,
# and at least 1 point / 1 cm above it: room for a harmless change, none for a broken stage
MEASURED = {
    "cmu_02_01_walk.bvh": {"footfall": (3.80, 0.022), "paper-pin": (7.63, 0.044), "paper-inertia": (10.89, 0.043)},
    "cmu_02_04_jump_vertical_balance.bvh": {"footfall": (8.01, 0.018), "paper-pin": (17.78, 0.130),
                                            "paper-inertia": (121.8, 0.074)},
    "cmu_09_01_run__daz_release.bvh": {"footfall": (1.64, 0.019), "paper-pin": (44.80, 0.083),
                                       "paper-inertia": (34.31, 0.069)},
    "cmu_09_06_run.bvh": {"footfall": (2.73, 0.027), "paper-pin": (35.99, 0.066), "paper-inertia": (44.80, 0.192)},
}


@pytest.mark.parametrize("method", ["footfall", "paper-pin", "paper-inertia"])
@pytest.mark.parametrize("path", BUNDLED, ids=lambda p: p.name)
def test_every_bundled_clip_has_an_accuracy_bound_per_method(path, method):
    """Each method's drift and vertical RMSE on each bundled clip within its bound (MEASURED): a
    paper method broken (eq. 2's sign, eq. 4's gravity) fails here, not only footfall."""
    drift, vertical = MEASURED[path.name][method]
    motion = bvh.load(path)
    truth, _ = truth_from(motion, Options())
    result = ground_motion(stripped(path), Options(method=method))
    assert np.all(np.isfinite(result.translation))
    scores = score(truth, result.grounding.translation, 0.0)
    assert scores["drift_pct"] < max(1.5 * drift, drift + 1.0), scores["drift_pct"]
    assert scores["v_rmse_m"] < max(1.5 * vertical, vertical + 0.01), scores["v_rmse_m"]


def test_the_large_take_paths_give_the_small_take_answers(monkeypatch, tmp_path):
    """Parallel kinematics, parallel parsing, the memory-mapped load with its 'input changed' check
    and the calibration's trimming are for takes of 20,000 frames and 8-16 MB; with their thresholds
    lowered to the bundled walk they must give the same bytes as the plain paths (a cheap test of
    code no shared clip reaches)."""
    from footfall import kinematics
    from footfall.grounding import feet

    whole = ground_motion(stripped(WALK))
    plain, radii = whole.to_bytes(), whole.grounding.radii
    monkeypatch.setattr(kinematics, "PARALLEL_ABOVE", 50)
    monkeypatch.setattr(bvh, "_PARALLEL_BYTES", 1 << 10)
    assert ground_motion(stripped(WALK)).to_bytes() == plain
    monkeypatch.setattr(bvh, "_MAP_ABOVE", 1 << 10)
    copy = tmp_path / "walk.bvh"
    copy.write_bytes(strip_bytes(bvh.load(WALK)))
    mapped = bvh.load(copy)
    assert ground_motion(mapped).to_bytes() == plain
    result = ground_motion(bvh.load(copy))
    copy.write_bytes(copy.read_bytes().replace(b"Frame Time", b"Frame Time", 1) + b" ")  # changed underneath
    with pytest.raises(bvh.BvhError, match="changed while footfall was working"):
        result.to_bytes()
    monkeypatch.setattr(feet, "_CALIBRATION_FRAMES", 200)  # the middle 200 frames calibrate the pads
    trimmed = ground_motion(stripped(WALK)).grounding.radii
    assert np.abs(trimmed - radii).max() < 0.01  # the walk's pads, read from its middle 1.7 s


def test_an_x_up_ankle_only_foot_keeps_its_toes_ahead():
    """Which way is forward comes from the hips' left-to-right turned about up: in a mirrored
    frame it turns the other way, and an ankle-only foot's virtual ball and toes land behind the
    heel. The x-up walk in an ankle-only skeleton grounds as the y-up one does."""
    import sys
    sys.path.insert(0, str(DATA.parent / "benchmarks"))
    import variants

    ankle = variants.ankle_only(stripped(WALK))
    matrix = np.array([[0.0, 1, 0], [-1, 0, 0], [0, 0, 1]])
    base, turned = ground_motion(ankle), ground_motion(variants.turned_axes(ankle, matrix))
    assert turned.body.up.value == "x"
    np.testing.assert_allclose(turned.translation, base.translation @ matrix.T, atol=0.05)


def test_every_up_axis_turns_the_file_into_the_canonical_frame_without_a_mirror():
    """The canonical frame (metres, +Y up) is a turn of the file's axes for every up axis, never a
    reflection: a mirrored frame swaps left and right in everything reported in it (the
    grounding's translation, the footholds, the viewer), though the file written would not show it."""
    from footfall.body import UP_AXES, _axes_to_canonical, up_vector

    for up in UP_AXES:
        turn = _axes_to_canonical(up)
        assert np.linalg.det(turn) == pytest.approx(1.0), up
        np.testing.assert_allclose(turn @ up_vector(up), [0.0, 1.0, 0.0])  # the file's up is canonical +Y


def test_the_paper_pivot_is_each_frames_lowest_and_the_one_staying_down():
    """Section 2: the pivot is the frame's lowest end part; with two down (within 1 cm of that
    frame's lowest, wherever the body is), the one still lowest in the next frame."""
    from footfall.grounding.paper import pivots

    heights = np.array([[0.000, 0.005], [0.020, 0.000], [0.500, 0.505], [0.600, 0.500], [0.3, 0.1]])
    assert pivots(heights).tolist() == [1, 1, 1, 1, 1]
    heights[1] = [0.0, 0.02]
    assert pivots(heights).tolist()[:2] == [0, 0]
    assert pivots(np.array([[0.0, 0.3], [0.0, 0.3]])).tolist() == [0, 0]  # one down: it


def test_the_paper_methods_contact_is_one_pivot_a_frame():
    """paper-pin marks its pivot in every frame, paper-inertia at every supported frame: a weight
    of exactly 1 there and 0 elsewhere."""
    motion = stripped(WALK)
    for method in ("paper-pin", "paper-inertia"):
        grounding = ground_motion(motion, Options(method=method)).grounding
        assert set(np.unique(grounding.contact).tolist()) <= {0.0, 1.0}, method
        supported = grounding.contact.sum(axis=1)[1:]
        assert supported.tolist() == (~grounding.airborne[1:]).astype(float).tolist(), method


def test_paper_inertia_lands_where_the_body_would_enter_the_floor():
    """After its flight the point's body-relative height drops back: the body lands the frame its
    prediction would put the point under the floor, pinned there (contact 1) with the new pivot's
    height, and its horizontal step is the pivot's reversed again."""
    dt = 0.01
    points = np.zeros((12, 1, 3))
    points[:, 0, 0] = -0.02 * np.arange(12)
    points[:3, 0, 1] = [0.0, -0.01, -0.02]
    points[3:8, 0, 1] = 0.5
    points[8:, 0, 1] = -0.2  # the leg reaches down: the floor is met at once
    result = paper_inertia(_input(points, dt))
    assert result.flights[0] == (3, 8)  # (its landing's rise then carries it up again: eq. 4's v)
    assert result.contact[8, 0] == 1 and result.contact[3:8].sum() == 0
    assert result.translation[8, 1] == pytest.approx(0.2)  # ground - the pivot's height
    assert result.translation[8, 0] - result.translation[7, 0] == pytest.approx(0.02)


def test_window_medians_count_each_window_and_a_window_needs_frames():
    velocity = np.arange(18, dtype=float).reshape(9, 2)  # transitions of a 10-frame clip
    usable = np.ones(9, bool)
    medians, counts = window_medians(velocity, usable, np.array([-3, 2, 7]), np.array([2, 5, 12]), 1)
    assert counts.tolist() == [1, 3, 2] and counts.dtype.kind == "i"  # clipped to [first, len)
    assert np.isnan(medians[0]).all() and medians[1].tolist() == [6.0, 7.0] and medians[2].tolist() == [15.0, 16.0]
    empty, none = window_medians(velocity, usable, np.zeros(0, int), np.zeros(0, int), 0)
    assert empty.shape == (0, 2) and none.shape == (0,) and none.dtype.kind == "i"


def test_a_foot_planted_inside_a_flight_is_found_and_the_take_off_foot_is_not():
    """flights.stance_inside, by hand: a body leaving at 3 m/s along x (its pad sliding back at -3
    under the COM for the 10 frames before take-off, frame 10, at 100 fps). In the coarse flight
    (10, 40) the take-off foot (0) keeps moving back at the body's speed for frames 13-19, the
    first frames past an impact (3), and does not count; foot 1 is the lowest from frame 20, still
    in the world from 25 (its pad at -3 against the COM): the stance starts at 25, and none is
    found when it holds for fewer frames than the shortest stance asked, or is foot 0's."""
    from footfall.grounding.flights import stance_inside

    frames, dt = 60, 0.01
    pad = np.zeros((frames - 1, 2))
    pad[:10, 0] = -3.0  # the stance before take-off: the body at 3 m/s
    pad[10:20, 0] = -3.0  # the take-off foot still sweeping back
    pad[20:25, 0] = 1.0  # foot 1 reaching forward
    pad[25:40, 0] = -3.0  # ... then planted
    lowest = np.zeros(frames, int)
    lowest[20:] = 1
    assert stance_inside(pad, lowest, 10, 40, 12, dt, 0) == 25
    assert stance_inside(pad, lowest, 10, 40, 16, dt, 0) is None  # 15 planted frames (25-39), 16 asked
    assert stance_inside(pad, np.zeros(frames, int), 10, 40, 12, dt, 0) is None  # the take-off's own foot
    assert stance_inside(pad, None, 10, 40, 12, dt, 0) is None  # no feet known
    # a body leaving at 1 m/s that lands at 25 and brakes there: its planted foot, read at the
    # take-off velocity, moves at the speed the body has lost, past half the body's after 11 frames
    slow = pad / 3.0
    slow[25:40, 0] = -1.0 + 0.5 * 9.81 * dt * np.arange(15)  # braking at 0.5 g: a shoe's grip
    assert stance_inside(slow, lowest, 10, 40, 12, dt, 0) == 25
    slow[25:40, 0] = -1.0 + 2.0 * 9.81 * dt * np.arange(15)  # at 2 g: more than friction gives, no stance
    assert stance_inside(slow, lowest, 10, 40, 12, dt, 0) is None


def test_a_flight_carries_its_velocity_and_shifts_what_follows_by_hand():
    """carry_through_flights on a standing path with one flight (frames 10-20) at 1 m/s in x: the
    COM moves on a straight line from its take-off, the frames after keep their steps, shifted by
    what the flight changed (1 m/s x 0.1 s, less the stance's own motion there: none)."""
    from footfall.grounding.momentum import carry_through_flights

    dt, n = 0.01, 40
    horizontal = np.zeros((n, 2))
    horizontal[25:, 1] = np.linspace(0.0, 0.15, n - 25)  # a later stance moving in z
    com_h = np.zeros((n, 2))
    vertical_velocity = np.zeros(n)
    out = carry_through_flights(horizontal.copy(), com_h, [(10, 20)], np.array([[1.0, 0.0]]), vertical_velocity,
                                allowance=10.0, dt=dt)
    np.testing.assert_allclose(out[:11], 0.0, atol=1e-12)
    np.testing.assert_allclose(out[10:21, 0], np.arange(11) * dt * 1.0, atol=1e-12)
    assert out[-1, 0] == pytest.approx(out[23, 0]) and out[-1, 0] == pytest.approx(0.1, abs=1e-9)
    np.testing.assert_allclose(np.diff(out[25:, 1]), np.diff(horizontal[25:, 1]), atol=1e-12)


def test_a_landings_impact_stops_at_the_next_take_off_and_every_other_step_is_kept():
    """carry_through_flights with four flights at 1 m/s on a path that slides at 3 m/s (a foot
    touching down still sliding): each flight moves on its line; through each landing's impact
    (impact_frames, 5 at 120 fps) the velocity follows the pinned one only within the friction
    cone (FRICTION x the 1 m/s of vertical velocity the landing stops: 1.5 m/s here), never past
    the frame before the next take-off; every other step is the pinned one, the frame between an
    impact and the next take-off and the clip's last frame included."""
    from footfall.grounding.flights import impact_frames
    from footfall.grounding.model import FRICTION
    from footfall.grounding.momentum import carry_through_flights

    dt = 1 / 120
    margin = impact_frames(dt)
    assert margin == 5
    # brief touch-downs after the first and the third, one frame of stance after the second's impact
    flights = [(10, 20), (23, 33), (33 + margin + 2, 50), (53, 63)]
    n_frames = 63 + margin + 2  # the last impact ends a frame before the clip's last
    horizontal = np.zeros((n_frames, 2))
    horizontal[:, 0] = np.arange(n_frames) * 3.0 * dt
    vertical_velocity = np.zeros(n_frames)
    for k, n in flights:
        vertical_velocity[k + 1:n + 1] = -1.0
    out = carry_through_flights(horizontal.copy(), np.zeros((n_frames, 2)), flights,
                                np.tile([1.0, 0.0], (len(flights), 1)), vertical_velocity, allowance=0.0, dt=dt)
    velocity = np.diff(out, axis=0) / dt
    impact = 1.0 + FRICTION * 1.0
    expected = np.full(n_frames - 1, 3.0)  # the pinned velocity
    for k, n in flights:
        expected[k:n] = 1.0
    expected[20:22] = impact  # cut short by the take-off at 23
    expected[33:33 + margin] = impact
    expected[50:52] = impact  # cut short by the take-off at 53
    expected[63:63 + margin] = impact
    np.testing.assert_allclose(velocity[:, 0], expected, atol=1e-9)
    np.testing.assert_allclose(velocity[:, 1], 0.0, atol=1e-12)


def test_the_flight_allowance_is_three_sigmas_of_the_velocity_noise():
    """White noise of sigma on a pinned path is sigma * sqrt(2) / dt of velocity noise: the bound
    on its changes allows three of those."""
    from footfall.grounding.momentum import flight_allowance

    rng = np.random.default_rng(1)
    sigma, dt = 0.002, 1 / 120
    path = np.cumsum(np.full((4000, 2), 0.01), axis=0) + rng.normal(0, sigma, (4000, 2))
    step = np.diff(path, axis=0)
    allowance = flight_allowance(step, np.zeros((4000, 2)), dt)
    assert allowance == pytest.approx(3 * np.sqrt(2) * sigma / dt, rel=0.1)


def test_friction_demand_is_the_sideways_share_of_the_grounds_push():
    """The ground pushes from the support towards the centre of mass: a COM 0.9 m over its pad
    and 0.45 m to one side needs half the push sideways, one straight above needs none, and a
    squat's COM nearer the pad than PENDULUM_MIN_HEIGHT is divided by that height, not by ~0."""
    from footfall.grounding.momentum import PENDULUM_MIN_HEIGHT, friction_demand

    lever = np.array([[0.45, 0.0], [0.0, 0.0], [0.3, 0.4], [0.15, 0.0]])
    height = np.array([0.9, 0.9, 1.0, 0.01])
    demand = friction_demand(lever, height)
    assert demand == pytest.approx([0.5, 0.0, 0.5, 0.15 / PENDULUM_MIN_HEIGHT])


def _reversal(n: int = 240, dt: float = 1 / 120, turn: int = 150, speed: float = 0.8, ramp: int = 12):
    """(path, COM body-relative, COM height): a body walking at ``speed`` along x, turning back to
    -``speed`` over ``ramp`` frames from ``turn`` (13 m/s^2: past friction), at constant height."""
    velocity = np.full(n, speed)
    velocity[turn:turn + ramp] = np.linspace(speed, -speed, ramp)
    velocity[turn + ramp:] = -speed
    x = np.concatenate([[0.0], np.cumsum(velocity[:-1]) * dt])
    path = np.column_stack([x, np.zeros(n)])
    return path, np.zeros((n, 2)), np.full(n, 1.0)


def test_a_path_pushed_past_friction_keeps_the_velocity_either_side_by_hand():
    """A turn-back at 13 m/s^2 (1.4 g) with no vertical push beyond gravity needs more than
    friction: over it, grown by half the 0.2 s window (12 frames) each side, the COM's velocity
    runs linearly from the frame before the stretch to the frame after it. Frames before the
    stretch are untouched, those after it keep their steps, shifted."""
    from footfall.grounding.momentum import within_friction

    dt = 1 / 120
    com, _, com_y = _reversal(dt=dt)
    com_h = 0.05 * np.column_stack([np.sin(np.arange(240) * dt * 7.0), np.cos(np.arange(240) * dt * 5.0)])
    path = com - com_h  # the carrier's path: the COM less its body-relative offset (a swaying body)
    free = np.ones(len(path), bool)
    out, kept = within_friction(path.copy(), com_h, com_y, free, dt, GRAVITY, 0)
    assert len(kept) == 1
    a, b = kept[0]
    assert 120 < a <= 150 and 162 <= b < 200  # the turn and up to half a window either side
    np.testing.assert_array_equal(out[:a], path[:a])
    np.testing.assert_allclose(np.diff(out[b - 1:], axis=0), np.diff(path[b - 1:], axis=0), atol=1e-12)
    velocity = np.diff(out[:, 0] + com_h[:, 0]) / dt  # the COM's, transition i -> i + 1
    # linear between the quadratic fits' velocities at frames a - 1 and b: about 0.8 and -0.8
    assert abs(velocity[a - 1] - 0.8) < 0.05 and abs(velocity[b - 2] + 0.8) < 0.1, (velocity[a - 1], velocity[b - 2])
    np.testing.assert_allclose(np.diff(velocity[a - 1:b - 1], 2), 0.0, atol=1e-9)
    assert np.all(np.abs(np.diff(velocity[a - 1:b - 1])) / dt < GRAVITY)  # the turn now within friction


def test_a_stretch_at_the_clips_end_keeps_the_velocity_before_it():
    """A turn-back in the clip's last frames has no frame after it: the body keeps the velocity
    it had before (CMU 03_01's cut ending in a step down)."""
    from footfall.grounding.momentum import within_friction

    dt = 1 / 120
    path, com_h, com_y = _reversal(n=180, turn=160)
    out, kept = within_friction(path.copy(), com_h, com_y, np.ones(len(path), bool), dt, GRAVITY, 0)
    a, b = kept[-1]
    assert b == len(path)
    np.testing.assert_allclose(np.diff(out[a - 1:, 0]) / dt, 0.8, atol=1e-9)


def test_within_friction_judges_only_free_frames_and_allows_for_noise():
    """The same turn-back where the frames are not free (a grip, a flight's edge) is left as it
    is; a body accelerating from rest at 0.97 g for 0.6 s, under friction, with 3 mm of white
    noise on every frame is left too: the fits' noise, three sigmas of it, is allowed (without
    it, 13 of its frames read beyond 1 g)."""
    from footfall.grounding.momentum import within_friction

    dt = 1 / 120
    path, com_h, com_y = _reversal(dt=dt)
    held = np.ones(len(path), bool)
    held[120:200] = False
    out, kept = within_friction(path.copy(), com_h, com_y, held, dt, GRAVITY, 0)
    assert kept == [] and np.array_equal(out, path)
    t = np.clip(np.arange(240) * dt - 0.5, 0.0, 0.6)  # at rest, 0.6 s at 0.97 g, then on at its speed
    smooth = np.column_stack([0.5 * 0.97 * GRAVITY * t ** 2 + 0.97 * GRAVITY * 0.6 * np.maximum(
        np.arange(240) * dt - 1.1, 0.0), np.zeros(240)])
    noisy = smooth + np.random.default_rng(5).normal(0, 0.003, smooth.shape)
    out, kept = within_friction(noisy.copy(), np.zeros((240, 2)), np.ones(240), np.ones(240, bool), dt, GRAVITY, 0)
    assert kept == [] and np.array_equal(out, noisy)


def test_a_stretch_at_the_first_frame_of_motion_keeps_the_velocity_after_it():
    """A turn-back in the first frames of motion has no frame before it: the body keeps the
    velocity it has after (a take cut in the middle of a wrong support)."""
    from footfall.grounding.momentum import within_friction

    dt = 1 / 120
    path, com_h, com_y = _reversal(n=240, turn=30)
    out, kept = within_friction(path.copy(), com_h, com_y, np.ones(240, bool), dt, GRAVITY, 20)
    a, b = kept[0]
    assert a == 20 and b < 80
    np.testing.assert_allclose(np.diff(out[a:b + 1, 0]) / dt, -0.8, atol=1e-9)
    np.testing.assert_array_equal(out[:a], path[:a])


def test_within_friction_leaves_a_clip_under_three_windows_and_the_reference_frames():
    """Under three 0.2 s windows of motion there is nothing to judge; a turn-back before ``first``
    (a reference pose's frames) is not the motion's."""
    from footfall.grounding.momentum import within_friction

    dt = 1 / 120
    path, com_h, com_y = _reversal(n=74, turn=30)
    out, kept = within_friction(path.copy(), com_h, com_y, np.ones(74, bool), dt, GRAVITY, 0)
    assert kept == [] and np.array_equal(out, path)
    path, com_h, com_y = _reversal(n=75, turn=30)  # three windows of 25 frames: judged
    assert within_friction(path.copy(), com_h, com_y, np.ones(75, bool), dt, GRAVITY, 0)[1]
    path, com_h, com_y = _reversal(n=240, turn=20)
    out, kept = within_friction(path.copy(), com_h, com_y, np.ones(240, bool), dt, GRAVITY, 60)
    assert kept == [] and np.array_equal(out, path)
