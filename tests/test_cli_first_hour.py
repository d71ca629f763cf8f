"""The command line as a new user met it (issue 27): plot and view draw what ground wrote, with
its options and footfall.toml; output names that would surprise are refused; strip and info take
several files; the configuration is credited and checked by name; one Ctrl-C stops a batch."""

from __future__ import annotations

import json
import re
import shutil
import signal
import subprocess
import time
from pathlib import Path

import pytest

from conftest import DATA
from test_cli import FOOTFALL, SAMPLE, run

WALK = DATA / "cmu_02_01_walk.bvh"


def _viewer_data(html_path) -> dict:
    text = html_path.read_text()
    return json.loads(re.search(r"const D = (\{.*?\});\n", text, re.S).group(1))


def test_view_and_plot_take_grounds_options_and_configuration(tmp_path):
    """--contacts all on view gives the page the knees', hands', elbows' and seat's points; the
    same from footfall.toml in the working folder, as ground would use it."""
    feet = tmp_path / "feet.html"
    assert run("view", SAMPLE, "-o", feet).returncode == 0
    every = tmp_path / "all.html"
    assert run("view", SAMPLE, "-o", every, "--contacts", "all").returncode == 0
    assert len(_viewer_data(every)["contact_joints"]) > len(_viewer_data(feet)["contact_joints"]) == 6
    (tmp_path / "footfall.toml").write_text('contacts = "all"\n')
    configured = tmp_path / "configured.html"
    done = run("view", SAMPLE, "-o", configured, cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert _viewer_data(configured)["contact_joints"] == _viewer_data(every)["contact_joints"]
    done = run("plot", SAMPLE, "-o", tmp_path / "p.png", "--contacts", "feet", "--hold-toes", "--floor", "flat")
    assert done.returncode == 0, done.stderr


def test_plot_and_view_show_a_grounded_files_own_translation(tmp_path):
    grounded = tmp_path / "walk.bvh"
    assert run("ground", SAMPLE, "-o", grounded).returncode == 0
    done = run("plot", grounded, "-o", tmp_path / "own.png")
    assert done.returncode == 0 and "the path: the file's own translation" in done.stderr.decode()
    done = run("plot", grounded, "-o", tmp_path / "again.png", "--recompute")
    assert "the path: footfall's grounding" in done.stderr.decode()
    done = run("plot", SAMPLE, "-o", tmp_path / "in_place.png")  # nothing of its own: grounded now
    assert "the path: footfall's grounding" in done.stderr.decode()
    done = run("view", grounded, "-o", tmp_path / "own.html")
    assert done.returncode == 0 and "right pane: the file's own translation" in done.stderr.decode()
    data = _viewer_data(tmp_path / "own.html")
    assert data["labels"] == ["in place", "the file's own translation"]
    travelled = abs(data["after"][-1][data["carrier"]][2] - data["after"][1][data["carrier"]][2])
    assert travelled > 2.0  # the file's 3.2 m walk, not its in-place input


def test_output_names_that_would_surprise_are_refused(tmp_path):
    two = [SAMPLE, WALK]
    done = run("ground", *two, "-o", tmp_path / "two.bvh")
    assert done.returncode == 2 and "names a .bvh file" in done.stderr.decode()
    assert not (tmp_path / "two.bvh").exists()
    done = run("ground", SAMPLE, "-o", "-q", cwd=tmp_path)
    assert done.returncode == 2 and "starts with '-'" in done.stderr.decode() and not (tmp_path / "-q").exists()
    existing = tmp_path / "existing.png"
    existing.write_bytes(b"mine")
    done = run("plot", SAMPLE, "-o", existing)
    assert done.returncode == 1 and "add --force" in done.stderr.decode() and existing.read_bytes() == b"mine"
    report = tmp_path / "report.jsonl"
    report.write_text("mine\n")
    done = run("ground", SAMPLE, "-o", tmp_path / "w.bvh", "--report", report)
    assert done.returncode == 1 and report.read_text() == "mine\n"
    done = run("ground", *two, "-o", tmp_path / "out", "--plot", tmp_path / "x.png")
    assert done.returncode == 2 and "--plot draws one input file" in done.stderr.decode()
    done = run("ground", "-", "-o", "-", "--plot", tmp_path / "x.png", stdin=SAMPLE.read_bytes())
    assert done.returncode == 2 and not (tmp_path / "x.png").exists()


def test_strip_and_info_take_several_files(tmp_path):
    done = run("strip", WALK, DATA / "cmu_09_06_run.bvh", "-o", tmp_path / "stripped")
    assert done.returncode == 0, done.stderr
    lines = done.stderr.decode().splitlines()
    assert len(lines) == 2 and all("translation of Hips: translation zeroed" in l for l in lines), lines
    assert sorted(p.name for p in (tmp_path / "stripped").iterdir()) == ["cmu_02_01_walk.bvh", "cmu_09_06_run.bvh"]
    done = run("strip", WALK, SAMPLE, "-o", tmp_path / "one.bvh")
    assert done.returncode == 2
    done = run("info", WALK, DATA / "cmu_09_06_run.bvh", "--json")
    rows = json.loads(done.stdout)
    assert [r["frames"] for r in rows] == [344, 142]
    text = run("info", WALK, SAMPLE).stdout.decode()
    assert text.count("\nframes ") == 2


def test_the_configuration_is_credited_and_checked_by_name(tmp_path):
    (tmp_path / "footfall.toml").write_text('units = "cm"\n')
    text = run("info", SAMPLE, cwd=tmp_path).stdout.decode()
    assert "given (units in footfall.toml)" in text and "given (--units)" not in text
    done = run("eval", WALK, "-m", "footfall", cwd=tmp_path)
    assert "options from footfall.toml: units = 'cm'" in done.stderr.decode()
    (tmp_path / "footfall.toml").write_text('units = "nonsense"\n')
    done = run("ground", SAMPLE, "-o", tmp_path / "w.bvh", cwd=tmp_path)
    assert done.returncode == 2 and "footfall.toml: units = 'nonsense'" in done.stderr.decode()
    # the values Options refuses are refused naming the file and the key as written (a sole of
    # 0.5 m was told as a flag's, "--sole is ...", with no word of the file)
    for line, said in (('sole = 0.5', "footfall.toml: sole = 0.5 (ground): --sole is metres of sole"),
                       ('ground = "low"', "footfall.toml: ground = 'low' (ground): --ground is metres"),
                       ('[ground]\ncontacts = "knees"', "footfall.toml: contacts = 'knees' (ground): unknown --contacts")):
        (tmp_path / "footfall.toml").write_text(line + "\n")
        done = run("ground", SAMPLE, "-o", tmp_path / "w.bvh", cwd=tmp_path)
        assert done.returncode == 2 and said in done.stderr.decode(), done.stderr
    assert not (tmp_path / "w.bvh").exists()


def test_units_are_read_in_any_case_and_checked_against_the_body(tmp_path):
    done = run("ground", SAMPLE, "-o", tmp_path / "cm.bvh", "--units", "CMU")
    assert done.returncode == 0 and "CMU-ASF units" in done.stderr.decode()
    done = run("ground", SAMPLE, "-o", tmp_path / "m.bvh", "--units", "m")
    assert "hip height is 16.3 m, no human's" in done.stderr.decode()


@pytest.mark.skipif(not hasattr(signal, "SIGINT"), reason="no SIGINT here")
def test_one_ctrl_c_stops_a_batch_and_reports_what_finished(tmp_path):
    """150 takes on the default pool: one SIGINT once a few are written stops it within 2 s, exit 130,
    one line saying so, the report holding exactly the files written, no temporary file left,
    no traceback from the workers. The batch is started as from a terminal, Ctrl-C not ignored: a
    job started in the background (``cmd &``) inherits SIGINT ignored, and the batch, rightly,
    ran on to its end with exit 0 there."""
    folder = tmp_path / "takes"
    folder.mkdir()
    source = DATA / "cmu_03_01_walk_uneven_terrain.bvh"
    for k in range(150):
        shutil.copy(source, folder / f"t{k:03d}.bvh")
    out, report = tmp_path / "out", tmp_path / "report.jsonl"
    process = subprocess.Popen([FOOTFALL, "ground", str(folder), "-o", str(out), "--report", str(report)],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and not (out.is_dir() and len(list(out.glob("*.bvh"))) >= 4):
        time.sleep(0.05)  # under way: some files written, most not
    process.send_signal(signal.SIGINT)
    sent = time.monotonic()
    _, err = process.communicate(timeout=30)
    stopped = time.monotonic() - sent
    text = err.decode()
    assert process.returncode == 130 and stopped < 2.0, (process.returncode, stopped)
    assert "footfall: interrupted:" in text and "Traceback" not in text
    written = sorted(p.name for p in out.rglob("*.bvh"))
    rows = [json.loads(line) for line in report.read_text().splitlines()]
    assert 0 < len(written) < 150 and len(rows) == len(written)
    assert sorted(row["output"].rsplit("/", 1)[-1] for row in rows) == written
    assert not list(out.rglob(".*.tmp"))


def test_a_mistyped_input_is_named_not_read_as_a_batch(tmp_path):
    """One input that names nothing (a typo) is told as a missing file, exit 1, by ground (with -o
    FILE, -o FOLDER, --plot or --in-place) and strip; it was read as a batch of several inputs
    wanting an output folder (exit 2), which sent the user after the wrong option."""
    typo = str(tmp_path / "wlak.bvh")
    calls = [("ground", typo, "-o", tmp_path / "out.bvh"), ("ground", typo, "--in-place"),
             ("ground", typo, "-o", tmp_path, "--plot", tmp_path / "p.png"),
             ("strip", typo, "-o", tmp_path / "out.bvh")]
    for call in calls:
        done = run(*call)
        assert done.returncode == 1, (call, done.stderr)
        assert f"{typo}: no such file or folder" in done.stderr.decode(), done.stderr.decode()
        assert "several inputs" not in done.stderr.decode()
    assert not list(tmp_path.iterdir())  # nothing written
    done = run("ground", SAMPLE, typo, "-o", tmp_path / "out")  # one good file beside it: the same line
    assert done.returncode == 1 and f"{typo}: no such file or folder" in done.stderr.decode()


def test_a_batch_never_writes_two_inputs_to_one_output(tmp_path):
    """a/walk.bvh and b/walk.bvh given as files would both be written as out/walk.bvh: the second
    silently replaced the first (both reported "ok"). Now the batch refuses before writing
    anything (exit 2), naming both; their folder keeps them apart under its subfolders, and a
    file named twice (by a glob and its folder) is grounded once."""
    for name, clip in (("a", SAMPLE), ("b", DATA / "cmu_09_06_run.bvh")):
        (tmp_path / name).mkdir()
        shutil.copy(clip, tmp_path / name / "walk.bvh")
    first, second = tmp_path / "a" / "walk.bvh", tmp_path / "b" / "walk.bvh"
    for command in ("ground", "strip"):
        done = run(command, first, second, "-o", tmp_path / f"out_{command}")
        assert done.returncode == 2, done.stderr
        assert f"{first} and {second} would both be written as walk.bvh" in done.stderr.decode()
        assert not (tmp_path / f"out_{command}").exists()
    done = run("ground", tmp_path / "a", tmp_path / "b", "-o", tmp_path / "out")  # two folders: the same clash
    assert done.returncode == 2
    done = run("ground", tmp_path, str(tmp_path / "*" / "walk.bvh"), "-o", tmp_path / "kept")
    assert done.returncode == 0, done.stderr
    written = sorted(p.relative_to(tmp_path / "kept") for p in (tmp_path / "kept").rglob("*.bvh"))
    assert [str(p) for p in written] == ["a/walk.bvh", "b/walk.bvh"]
    assert (tmp_path / "kept" / "a" / "walk.bvh").read_bytes() != (tmp_path / "kept" / "b" / "walk.bvh").read_bytes()


def test_plot_and_view_write_where_they_say(tmp_path):
    """-o FOLDER/ writes the input's name inside it (plot wrote FOLDER.png and reported FOLDER);
    a name that is not an image (plot) or a page (view) is refused before any work, exit 2 (view
    wrote its HTML to x.png); --plot follows the same rules."""
    folder = tmp_path / "pictures"
    done = run("plot", SAMPLE, "-o", f"{folder}/")
    assert done.returncode == 0, done.stderr
    target = folder / "sample_walk_in_place.png"
    assert f"plot written to {target}" in done.stderr.decode()
    assert target.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and not (tmp_path / "pictures.png").exists()
    done = run("view", SAMPLE, "-o", folder)  # an existing folder, no slash
    assert done.returncode == 0, done.stderr
    assert (folder / "sample_walk_in_place.html").read_text().lstrip().lower().startswith("<!doctype html")
    for call, said in ((("plot", SAMPLE, "-o", tmp_path / "noext"), "the plot"),
                       (("plot", SAMPLE, "-o", tmp_path / "p.bvh"), "the plot"),
                       (("view", SAMPLE, "-o", tmp_path / "v.png"), "the viewer"),
                       (("ground", SAMPLE, "-o", tmp_path / "g.bvh", "--plot", tmp_path / "g.html"), "--plot")):
        done = run(*call)
        assert done.returncode == 2, (call, done.stderr)
        assert said in done.stderr.decode() and "or give a folder" in done.stderr.decode()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["pictures"]
    done = run("ground", SAMPLE, "-o", tmp_path / "g.bvh", "--plot", f"{tmp_path / 'plots'}/")
    assert done.returncode == 0 and (tmp_path / "plots" / "sample_walk_in_place.png").exists()
    for command, output in (("plot", "s.png"), ("view", "s.html")):  # stdin: told, not looked for as a file "-"
        done = run(command, "-", "-o", tmp_path / output, stdin=SAMPLE.read_bytes())
        assert done.returncode == 2 and "not stdin ('-')" in done.stderr.decode()


def test_a_batch_grounds_in_place_and_reports_into_a_new_folder(tmp_path):
    """--in-place takes several files (it asked for an output folder): each is written over
    itself, the same bytes ground -o writes; --report makes its folder (it failed with a
    traceback); stdin among several inputs, and a negative --jobs, are refused (exit 2)."""
    takes = tmp_path / "takes"
    takes.mkdir()
    shutil.copy(SAMPLE, takes / "a.bvh")
    assert run("strip", DATA / "cmu_09_06_run.bvh", "-o", takes / "b.bvh").returncode == 0
    expected = {}
    for name in ("a.bvh", "b.bvh"):
        assert run("ground", takes / name, "-o", tmp_path / f"expected_{name}").returncode == 0
        expected[name] = (tmp_path / f"expected_{name}").read_bytes()
    report = tmp_path / "new" / "report.jsonl"
    done = run("ground", takes, "--in-place", "--report", report)
    assert done.returncode == 0, done.stderr
    assert {name: (takes / name).read_bytes() for name in expected} == expected
    assert sorted(p.name for p in takes.iterdir()) == ["a.bvh", "b.bvh"]  # no temporary file left
    rows = [json.loads(line) for line in report.read_text().splitlines()]
    assert sorted(Path(r["output"]).name for r in rows) == ["a.bvh", "b.bvh"]
    done = run("ground", takes, "--in-place")  # grounded files ground again (in place, as asked)
    assert done.returncode == 0, done.stderr
    before = {name: (takes / name).read_bytes() for name in expected}
    done = run("ground", takes, "-o", takes)  # the inputs' own folder as -o: never written over without --in-place
    assert done.returncode == 1 and "the output is the input" in done.stderr.decode()
    assert {name: (takes / name).read_bytes() for name in expected} == before
    for call in (("ground", "-", SAMPLE, "-o", tmp_path / "out"), ("ground", takes, "-o", tmp_path / "o", "--jobs", "-2")):
        done = run(*call, stdin=SAMPLE.read_bytes())
        assert done.returncode == 2, (call, done.stderr)
    assert not (tmp_path / "out").exists() and not (tmp_path / "o").exists()


def test_every_output_makes_its_folder_and_a_missing_classes_file_is_told(tmp_path):
    """eval's --json and --markdown, ground's --report and strip's -o write into folders they
    make (eval's and the report failed with a traceback after all the work); a missing --classes
    file is one line before any scoring, exit 1."""
    run_clip = DATA / "cmu_09_06_run.bvh"
    done = run("eval", run_clip, "-m", "footfall", "--json", tmp_path / "a" / "e.json",
               "--markdown", tmp_path / "b" / "e.md")
    assert done.returncode == 0, done.stderr
    assert json.loads((tmp_path / "a" / "e.json").read_text())["clips"][0]["file"].endswith("cmu_09_06_run.bvh")
    assert "| cmu_09_06_run | run |" in (tmp_path / "b" / "e.md").read_text()
    done = run("strip", run_clip, "-o", tmp_path / "c" / "d" / "run.bvh")
    assert done.returncode == 0 and (tmp_path / "c" / "d" / "run.bvh").exists()
    done = run("ground", SAMPLE, "-o", tmp_path / "g.bvh", "--report", tmp_path / "e" / "r.jsonl")
    assert done.returncode == 0 and json.loads((tmp_path / "e" / "r.jsonl").read_text())["frames"] == 344
    done = run("eval", run_clip, "--classes", tmp_path / "none.csv")
    assert done.returncode == 1 and "none.csv: no such file" in done.stderr.decode()
    assert "Traceback" not in done.stderr.decode() and "FileNotFoundError" not in done.stderr.decode()
