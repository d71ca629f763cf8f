"""The console script as a user runs it: real files in, real files out."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from footfall import bvh
from footfall.kinematics import forward_kinematics
from footfall.pipeline import Options, body_relative_points, ground_motion, strip_bytes

from conftest import BUNDLED, DATA, bones_along_x

FOOTFALL = str(Path(sys.executable).with_name("footfall"))
WALK = next(p for p in BUNDLED if "02_01_walk" in p.name)
SAMPLE = DATA / "sample_walk_in_place.bvh"


def run(*args, stdin: bytes | None = None, cwd=None):
    return subprocess.run([FOOTFALL, *map(str, args)], input=stdin, capture_output=True, cwd=cwd, timeout=120)


def test_ground_writes_a_travelling_clip_and_reports(tmp_path):
    out = tmp_path / "walk.bvh"
    done = run("ground", SAMPLE, "-o", out)
    assert done.returncode == 0, done.stderr
    report = done.stderr.decode()
    for word in ("frames", "units", "cmu", "up axis", "flights", "travelled", "time"):
        assert word in report
    grounded = bvh.load(out)
    assert np.linalg.norm(grounded.values[-1, [0, 2]] - grounded.values[1, [0, 2]]) * 0.0564 > 2.5  # metres


def test_the_report_counts_in_words(tmp_path):
    """The bundled vertical jump has one flight: the report says "1 flight", not "1 flights"
    (as the Python result's repr does)."""
    jump = next(p for p in BUNDLED if "02_04_jump" in p.name)
    clip = tmp_path / "jump.bvh"
    clip.write_bytes(strip_bytes(bvh.load(jump)))
    done = run("ground", clip, "-o", tmp_path / "out.bvh")
    assert done.returncode == 0, done.stderr
    line = next(x for x in done.stderr.decode().splitlines() if x.lstrip().startswith("contacts"))
    assert "; 1 flight (frames" in line and "phases;" in line, line
    assert ", 1 flight," in repr(ground_motion(bvh.parse_bvh(clip.read_bytes())))


def test_ground_says_when_it_replaces_a_translation(tmp_path):
    """A capture that already travels (the unstripped walk: 3.37 m in the manifest) is grounded
    from its pose alone; the report says what was replaced, and the JSON has its length. A file
    without translation (the sample walk in place) gets no such line."""
    done = run("ground", WALK, "-o", tmp_path / "walk.bvh", "--report", tmp_path / "r.jsonl")
    assert done.returncode == 0, done.stderr
    assert "replaced    the input's own translation, which travelled 3.37 m" in done.stderr.decode()
    summary = json.loads((tmp_path / "r.jsonl").read_text().splitlines()[0])
    assert abs(summary["input_travel_m"] - 3.37) < 0.01
    plain = run("ground", SAMPLE, "-o", tmp_path / "sample.bvh")
    assert b"replaced" not in plain.stderr


def test_ground_says_when_it_adds_toes(tmp_path):
    """The DAZ run's feet end at the balls: the report names the toes footfall adds, and the JSON
    summary lists them; the CMU walk, with toe joints, gets none."""
    daz = next(p for p in BUNDLED if "09_01_run__daz" in p.name)
    done = run("ground", daz, "-o", tmp_path / "daz.bvh", "--report", tmp_path / "r.jsonl")
    assert done.returncode == 0, done.stderr
    assert "toes        added ahead of the ball on rFoot_End, lFoot_End" in done.stderr.decode()
    summary = json.loads((tmp_path / "r.jsonl").read_text().splitlines()[0])
    assert summary["toes_added"] == ["rFoot_End", "lFoot_End"]
    assert "lFoot_End (toes) (toe tip)" in summary["contact_points"]
    plain = run("ground", SAMPLE, "-o", tmp_path / "walk.bvh")
    assert b"toes " not in plain.stderr


def test_ground_warns_when_the_frame_rate_looks_too_high(tmp_path):
    """The bundled jump with a Frame Time 4x too short: the report warns and names 120 fps, the
    JSON summary carries it; --fps 120 (the true rate) silences it."""
    jump = next(p for p in BUNDLED if "02_04_jump" in p.name)
    motion = bvh.load(jump)
    fast = tmp_path / "fast.bvh"
    fast.write_bytes(bvh.format_bvh(motion.skeleton, motion.values, motion.frame_time / 4))
    done = run("ground", fast, "-o", tmp_path / "a.bvh", "--report", tmp_path / "r.jsonl")
    assert done.returncode == 0, done.stderr
    assert "looks too high; likely about 120 fps" in done.stderr.decode()
    summary = json.loads((tmp_path / "r.jsonl").read_text().splitlines()[0])
    assert summary["fps_likely"] == 120
    given = run("ground", fast, "-o", tmp_path / "b.bvh", "--fps", "120")
    assert given.returncode == 0 and b"too high" not in given.stderr


def test_sole_lifts_the_body_by_its_thickness(tmp_path):
    plain, shod = tmp_path / "plain.bvh", tmp_path / "shod.bvh"
    assert run("ground", SAMPLE, "-o", plain, "-q").returncode == 0
    assert run("ground", SAMPLE, "-o", shod, "-q", "--sole", "0.02").returncode == 0
    lift = (bvh.load(shod).values[1:, 1] - bvh.load(plain).values[1:, 1]) * 0.0254 / 0.45  # CMU unit -> m
    assert np.median(lift) == pytest.approx(0.02, abs=0.002)
    bad = run("ground", SAMPLE, "-o", tmp_path / "x.bvh", "--sole", "-0.5")
    assert bad.returncode == 2 and b"--sole" in bad.stderr


def test_sample_is_the_stripped_walk():
    sample, walk = bvh.load(SAMPLE), bvh.load(WALK)
    assert np.array_equal(sample.values[:, 3:], walk.values[:, 3:])
    assert np.all(sample.values[:, :3] == 0)


def test_existing_output_needs_force_and_input_is_never_overwritten(tmp_path):
    clip = tmp_path / "in.bvh"
    shutil.copy(SAMPLE, clip)
    before = clip.read_bytes()
    same = run("ground", clip, "-o", clip)
    assert same.returncode == 1 and b"input" in same.stderr and clip.read_bytes() == before
    out = tmp_path / "out.bvh"
    out.write_bytes(b"keep me")
    refused = run("ground", clip, "-o", out)
    assert refused.returncode == 1 and b"--force" in refused.stderr and out.read_bytes() == b"keep me"
    assert run("ground", clip, "-o", out, "--force").returncode == 0
    assert bvh.load(out).n_frames == bvh.load(clip).n_frames
    assert run("ground", clip, "--in-place").returncode == 0 and clip.read_bytes() != before


def test_output_folder_for_one_file(tmp_path):
    done = run("ground", SAMPLE, "-o", tmp_path)
    assert done.returncode == 0, done.stderr
    assert bvh.load(tmp_path / SAMPLE.name).n_frames == 344


def test_pipe_through_stdin_and_stdout():
    done = run("ground", "-", "-o", "-", stdin=SAMPLE.read_bytes())
    assert done.returncode == 0, done.stderr
    grounded = bvh.parse_bvh(done.stdout)
    assert grounded.n_frames == 344 and np.ptp(grounded.values[:, 2]) > 10


def test_usage_errors_exit_2():
    assert run("ground", SAMPLE, "-o", "x.bvh", "--method", "magic").returncode == 2
    assert run("ground", SAMPLE, "-o", "x.bvh", "--units", "furlong").returncode == 2
    assert run("ground", SAMPLE).returncode == 2


def test_info_tells_units_axis_carrier_and_reference():
    done = run("info", WALK, "--json")
    assert done.returncode == 0
    data = json.loads(done.stdout)
    assert data["units"] == "cmu" and data["up"] == "y" and data["carrier"] == "Hips"
    assert data["reference_frame"] == 0 and data["frames"] == 344 and data["rotation_orders"] == ["ZYX"]
    assert data["rest_pose_stands"] is True


def test_ground_tells_when_the_rest_pose_does_not_stand(tmp_path):
    """Another studio's skeleton (joint axes along the bones, a joint_Root on the floor): the
    report says the pads did not come from its zero-angle pose, and which units it measured."""
    turned = bones_along_x(bvh.load(WALK), 0.0254 / 0.45)
    source = tmp_path / "turned.bvh"
    source.write_bytes(bvh.format_bvh(turned.skeleton, turned.values, turned.frame_time))
    info = json.loads(run("info", source, "--json").stdout)
    assert info["units"] == "cm" and info["up"] == "y" and info["rest_pose_stands"] is False
    assert info["units_how"].startswith("leg length")
    stripped = tmp_path / "stripped.bvh"
    assert run("strip", source, "-o", stripped).returncode == 0
    done = run("ground", stripped, "-o", tmp_path / "out.bvh")
    assert done.returncode == 0
    assert "rest pose   the zero-angle pose does not stand" in done.stderr.decode()


def test_strip_variants(tmp_path):
    zeroed, height, dropped = tmp_path / "a.bvh", tmp_path / "b.bvh", tmp_path / "c.bvh"
    assert run("strip", WALK, "-o", zeroed).returncode == 0
    assert run("strip", WALK, "-o", height, "--keep-height").returncode == 0
    assert run("strip", WALK, "-o", dropped, "--drop-channels").returncode == 0
    walk = bvh.load(WALK)
    assert np.all(bvh.load(zeroed).values[:, :3] == 0)
    kept = bvh.load(height).values
    assert np.all(kept[:, [0, 2]] == 0) and np.allclose(kept[:, 1], walk.values[:, 1])
    three = bvh.load(dropped)
    assert three.skeleton.joints[0].channels == ("Zrotation", "Yrotation", "Xrotation")
    grounded = tmp_path / "d.bvh"
    assert run("ground", dropped, "-o", grounded).returncode == 0  # a 3-channel ROOT gains positions
    assert bvh.load(grounded).skeleton.joints[0].channels[:3] == ("Xposition", "Yposition", "Zposition")


def test_eval_scores_a_bundled_clip(tmp_path):
    scores = tmp_path / "scores.json"
    done = run("eval", WALK, "--json", scores, "-m", "footfall", "-m", "paper-pin")
    assert done.returncode == 0, done.stderr
    assert b"drift %" in done.stdout
    data = json.loads(scores.read_text())
    clip = data["clips"][0]
    assert clip["class"] == "walk" and set(clip["methods"]) == {"footfall", "paper-pin"}
    footfall, pin = clip["methods"]["footfall"]["drift_pct"], clip["methods"]["paper-pin"]["drift_pct"]
    assert 2.0 < footfall < 5.7 and 5.0 < pin < 11.5, (footfall, pin)  # main: 3.80 and 7.63 (test_contracts)


def test_eval_takes_methods_comma_separated(tmp_path):
    scores = tmp_path / "scores.json"
    done = run("eval", WALK, "--json", scores, "-m", "footfall,oracle", "-m", "oracle")
    assert done.returncode == 0, done.stderr
    assert list(json.loads(scores.read_text())["clips"][0]["methods"]) == ["footfall", "oracle"]
    bad = run("eval", WALK, "-m", "footfall,magic")
    assert bad.returncode == 2 and b"'magic'" in bad.stderr


def test_eval_skips_an_in_place_clip_and_scores_the_rest(tmp_path):
    # data/ itself mixes one: the bundled sample walks in place (no true path to score against)
    folder = tmp_path / "mixed"
    folder.mkdir()
    shutil.copy(SAMPLE, folder / "in_place.bvh")
    shutil.copy(WALK, folder / "walk.bvh")
    scores = tmp_path / "scores.json"
    done = run("eval", folder, "--json", scores, "-m", "footfall")
    assert done.returncode == 0, done.stderr
    assert b"skipped" in done.stderr and b"in_place.bvh" in done.stderr and b"travels 0.0 cm" in done.stderr
    data = json.loads(scores.read_text())
    assert [clip["file"] for clip in data["clips"]] == ["walk.bvh"]
    assert 0 < data["summary"]["all"]["footfall"]["drift_pct"] < 10  # a number, not NaN
    alone = run("eval", folder / "in_place.bvh")
    assert alone.returncode == 1 and b"nothing to score" in alone.stderr


def test_batch_with_one_broken_file(tmp_path):
    inputs = tmp_path / "in"
    (inputs / "nested").mkdir(parents=True)
    shutil.copy(SAMPLE, inputs / "a.bvh")
    shutil.copy(next(p for p in BUNDLED if "09_06" in p.name), inputs / "nested" / "b.bvh")
    (inputs / "broken.bvh").write_bytes(SAMPLE.read_bytes()[:-4000])
    report = tmp_path / "report.jsonl"
    done = run("ground", inputs, "-o", tmp_path / "out", "--jobs", "2", "--report", report)
    assert done.returncode == 1
    errors = [l for l in done.stderr.decode().splitlines() if l.startswith("footfall:")]
    assert len(errors) == 1 and "broken.bvh" in errors[0] and "Traceback" not in done.stderr.decode()
    assert (tmp_path / "out" / "a.bvh").exists() and (tmp_path / "out" / "nested" / "b.bvh").exists()
    assert not (tmp_path / "out" / "broken.bvh").exists()
    lines = [json.loads(l) for l in report.read_text().splitlines()]
    assert len(lines) == 3 and sum("error" in l for l in lines) == 1


def test_config_file_sets_defaults_and_flags_win(tmp_path):
    (tmp_path / "footfall.toml").write_text('units = "cm"\n')
    done = run("ground", SAMPLE, "-o", tmp_path / "o.bvh", cwd=tmp_path)
    assert done.returncode == 0 and b"given (units in footfall.toml)" in done.stderr  # not a flag typed
    flag = run("ground", SAMPLE, "-o", tmp_path / "p.bvh", "--units", "auto", cwd=tmp_path)
    assert flag.returncode == 0 and b"cmu" in flag.stderr
    typed = run("ground", SAMPLE, "-o", tmp_path / "q.bvh", "--units", "cm", cwd=tmp_path)
    assert typed.returncode == 0 and b"given (--units)" in typed.stderr


def test_config_file_takes_the_flags_names_and_refuses_a_typo(tmp_path):
    config = tmp_path / "footfall.toml"
    config.write_text("[ground]\nground = 0.05\nhold-toes = true\n")  # --ground's parameter is ground_height
    done = run("ground", SAMPLE, "-o", tmp_path / "o.bvh", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert b"floor       at 0.05 m" in done.stderr and b"toes held" in done.stderr
    config.write_text("smoth = true\n")  # a typo that used to pass unseen
    typo = run("ground", SAMPLE, "-o", tmp_path / "p.bvh", cwd=tmp_path)
    assert typo.returncode == 2 and not (tmp_path / "p.bvh").exists()
    assert b"unknown option 'smoth'" in typo.stderr and b"did you mean 'smooth'" in typo.stderr
    config.write_text("[bench]\nunits = 'cm'\n")  # a table for no command (plot and view take ground's)
    table = run("ground", SAMPLE, "-o", tmp_path / "p.bvh", cwd=tmp_path)
    assert table.returncode == 2 and b"no table [bench]" in table.stderr


def test_the_report_says_what_meets_the_floor(tmp_path):
    """The floor meets 1.5 cm of plantar tissue under the lowest foot joint, and the report says
    how to put the joint itself there; following that advice does (the lowest joint centre over
    the walk's motion frames stands 1.5 cm up by default, at 0 with --ground -0.015)."""
    done = run("ground", WALK, "-o", tmp_path / "walk.bvh", "--report", tmp_path / "r.jsonl")
    assert done.returncode == 0, done.stderr
    assert ("floor       at 0 m, met by 1.5 cm of plantar tissue under the lowest foot joint "
            "(--ground -0.015 puts the joint itself on it)") in done.stderr.decode()
    assert "plantar tissue" in json.loads((tmp_path / "r.jsonl").read_text().splitlines()[0])["floor_how"]
    clip = bvh.parse_bvh(strip_bytes(bvh.load(WALK)))
    for ground, lowest in ((0.0, 0.015), (-0.015, 0.0)):
        result = ground_motion(clip, Options(ground=ground))
        points, _ = body_relative_points(clip, result.body, forward_kinematics(clip, result.carrier))
        heights = points[..., 1] + result.grounding.translation[:, None, 1]
        assert abs(heights[result.body.motion_start:].min() - lowest) < 1e-6


def test_the_report_says_how_the_heel_pads_were_set(tmp_path):
    """The heel pad under each ankle is calibrated per clip: the report gives its radius and how
    it was found, and the JSON has every pad's radius. On the sample walk the supported body's
    falls set it, at 5.5 cm."""
    done = run("ground", SAMPLE, "-o", tmp_path / "walk.bvh", "--report", tmp_path / "r.jsonl")
    assert done.returncode == 0, done.stderr
    assert "heel pads   5.5 cm under the ankles: from the supported body's falls" in done.stderr.decode()
    summary = json.loads((tmp_path / "r.jsonl").read_text().splitlines()[0])
    assert summary["heel_pad_how"] == "from the supported body's falls"
    assert summary["pad_radii_m"]["LeftFoot"] == summary["pad_radii_m"]["RightFoot"] == 0.055
    assert summary["pad_radii_m"]["LeftToeBase"] == summary["pad_radii_m"]["LeftToeBase_End"] == 0.0


def test_hold_toes_is_asked_for_and_reported(tmp_path):
    """--hold-toes: the report's toes line and the JSON count the frames whose toes were held;
    without it there is no such line, the count is 0 and the output differs (horizontally)."""
    done = run("ground", SAMPLE, "-o", tmp_path / "held.bvh", "--hold-toes", "--report", tmp_path / "h.jsonl")
    assert done.returncode == 0, done.stderr
    held = json.loads((tmp_path / "h.jsonl").read_text().splitlines()[0])["toes_held_frames"]
    line = next(l for l in done.stderr.decode().splitlines() if l.lstrip().startswith("toes held"))
    assert held > 0 and f"still in {held} frames" in line
    done = run("ground", SAMPLE, "-o", tmp_path / "plain.bvh", "--report", tmp_path / "p.jsonl")
    assert "toes held" not in done.stderr.decode()
    assert json.loads((tmp_path / "p.jsonl").read_text().splitlines()[0])["toes_held_frames"] == 0
    assert (tmp_path / "held.bvh").read_bytes() != (tmp_path / "plain.bvh").read_bytes()
    done = run("ground", SAMPLE, "-o", tmp_path / "pp.bvh", "--hold-toes", "--method", "paper-pin")
    assert done.returncode == 2 and "--hold-toes is footfall's own" in done.stderr.decode()
    assert not (tmp_path / "pp.bvh").exists()


def test_eval_scores_held_toes_when_asked(tmp_path):
    """footfall eval --hold-toes grounds footfall's row with the toes held: on the bundled walk its
    planted skating is lower than without (the trade is measured in README "Skating against drift")."""
    walk = DATA / "cmu_02_01_walk.bvh"
    scores = []
    for extra in ([], ["--hold-toes"]):
        done = run("eval", walk, "-m", "footfall", "--json", tmp_path / "s.json", *extra)
        assert done.returncode == 0, done.stderr
        saved = json.loads((tmp_path / "s.json").read_text())
        clip, = saved["clips"]
        scores.append(clip["methods"]["footfall"]["skate_planted_mps"])
        assert saved["hold_toes"] == bool(extra) and ("with --hold-toes" in done.stdout.decode()) == bool(extra)
    assert scores[1] < 0.7 * scores[0]


def test_the_report_says_where_the_body_hangs_from_its_hands(tmp_path):
    """The monkey-bar excerpt: the report names the phases in which the hands held the body, and
    the JSON lists them; --no-hang keeps the feet's path; the sample walk has none."""
    bars = DATA / "cmu_01_14_monkey_bars_excerpt.bvh"
    done = run("ground", bars, "-o", tmp_path / "bars.bvh", "--report", tmp_path / "r.jsonl")
    assert done.returncode == 0, done.stderr
    line = next(l for l in done.stderr.decode().splitlines() if l.lstrip().startswith("hanging"))
    summary = json.loads((tmp_path / "r.jsonl").read_text().splitlines()[0])
    assert summary["grips"] and f"{summary['grips'][0][0]}-{summary['grips'][0][1]}" in line
    assert summary["starts_hanging_m"] > 0.1 and f"its feet {summary['starts_hanging_m']:.2f} m over the floor" in line
    done = run("ground", bars, "-o", tmp_path / "feet.bvh", "--no-hang", "--report", tmp_path / "n.jsonl")
    assert done.returncode == 0 and "  hanging " not in done.stderr.decode()
    assert json.loads((tmp_path / "n.jsonl").read_text().splitlines()[0])["grips"] == []
    assert (tmp_path / "feet.bvh").read_bytes() != (tmp_path / "bars.bvh").read_bytes()
    done = run("ground", SAMPLE, "-o", tmp_path / "walk.bvh", "--report", tmp_path / "w.jsonl")
    assert "hanging" not in done.stderr.decode()
    assert json.loads((tmp_path / "w.jsonl").read_text().splitlines()[0])["grips"] == []


def test_the_readme_shows_the_report_make_demo_prints(tmp_path):
    """The README's example report is the sample walk's, line for line but the timing: a change
    that moves the grounding shows up there (it had gone stale: 11 contact phases, 3.24 m)."""
    readme = (DATA.parent / "README.md").read_text()
    block = readme.split("data/sample_walk_in_place.bvh -> out/sample_walk_grounded.bvh\n", 1)[1].split("```", 1)[0]
    done = run("ground", SAMPLE, "-o", tmp_path / "walk.bvh")
    assert done.returncode == 0, done.stderr
    printed = done.stderr.decode().splitlines()[1:]
    keep = lambda lines: [l for l in lines if l.strip() and not l.lstrip().startswith("time ")]
    assert keep(printed) == keep(block.splitlines())


@pytest.mark.parametrize("command", ["ground", "info", "plot", "view", "strip", "eval"])
def test_every_command_help_teaches_with_an_example_and_renders_clean(command):
    done = run(command, "--help")
    assert done.returncode == 0, done.stderr
    text = done.stdout.decode()
    assert "Example" in text and f"footfall {command} " in text  # a command line to copy
    assert "%%" not in text  # click prints help text as written: no printf escapes
