"""Bad input gets one clear line and exit code 1; nothing is written, nothing is lost."""

from __future__ import annotations

import csv
import errno
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from footfall import bvh, cli
from footfall.pipeline import ground_motion

BAD = Path(__file__).parent / "data" / "bad"
VALID = Path(__file__).parent / "data" / "valid_small.bvh"
FOOTFALL = str(Path(sys.executable).with_name("footfall"))
with open(BAD / "expected.tsv", newline="") as handle:
    EXPECTED = [(row["file"], row["message"]) for row in csv.DictReader(handle, delimiter="\t")]


def test_the_corpus_is_large_enough():
    assert len(EXPECTED) >= 50
    assert {p.name for p in BAD.glob("*.bvh")} == {name for name, _ in EXPECTED}


@pytest.mark.parametrize("name,message", EXPECTED, ids=[n for n, _ in EXPECTED])
def test_bad_file_gives_one_clear_line(tmp_path, name, message):
    source = tmp_path / name
    shutil.copy(BAD / name, source)
    before = source.read_bytes()
    out = tmp_path / "out.bvh"
    done = subprocess.run([FOOTFALL, "ground", str(source), "-o", str(out)], capture_output=True, timeout=60)
    stderr = done.stderr.decode("utf-8", "replace")
    assert done.returncode == 1, stderr
    assert stderr.count("\n") == 1 and stderr.startswith("footfall: "), stderr
    assert message in stderr and name in stderr, stderr
    assert "Traceback" not in stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == [name]  # no output, no temporary left
    assert source.read_bytes() == before


def test_line_numbers_point_at_the_problem():
    with pytest.raises(bvh.BvhError) as caught:
        bvh.load(BAD / "short_frame.bvh")
    line = caught.value.line
    assert (BAD / "short_frame.bvh").read_bytes().splitlines()[line - 1].count(b" ") == 19
    with pytest.raises(bvh.BvhError) as caught:
        bvh.load(BAD / "offset_two_numbers.bvh")
    assert b"OFFSET 10 -5" in (BAD / "offset_two_numbers.bvh").read_bytes().splitlines()[caught.value.line - 1]


def test_debug_shows_the_traceback(tmp_path):
    done = subprocess.run([FOOTFALL, "ground", str(BAD / "empty.bvh"), "-o", str(tmp_path / "o.bvh"), "--debug"],
                          capture_output=True, timeout=60)
    assert done.returncode == 1 and b"Traceback" in done.stderr


@pytest.mark.parametrize("edit", ["one_frame", "mac_line_endings", "crlf", "bom", "all_airborne", "no_end_site"])
def test_odd_but_valid_files_ground_losslessly(edit):
    text = VALID.read_bytes()
    if edit == "one_frame":
        lines = text.splitlines(keepends=True)
        text = b"".join(lines[:-3]).replace(b"Frames: 3", b"Frames: 1") + lines[-1]
    elif edit == "mac_line_endings":
        text = text.replace(b"\n", b"\r")
    elif edit == "crlf":
        text = text.replace(b"\n", b"\r\n")
    elif edit == "bom":
        text = b"\xef\xbb\xbf" + text
    elif edit == "all_airborne":  # the body rises steadily, nothing ever supports it
        lines = text.splitlines(keepends=True)
        rows = [f"0 {93 + 10 * i} 0 0 0 0 0 0 10 0 0 -10 0 0 -10 0 0 10 0 0 0\n".encode() for i in range(3)]
        text = b"".join(lines[:-3]) + b"".join(rows)
    elif edit == "no_end_site":
        text = text.replace(b"\t\t\tEnd Site\n\t\t\t{\n\t\t\t\tOFFSET 0 -8 12\n\t\t\t}\n", b"")
        text = text.replace(b"\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 20 0\n\t\t}\n", b"")
        assert b"End Site" not in text
    motion = bvh.parse_bvh(text)
    result = ground_motion(motion)
    out = result.to_bytes()
    grounded = bvh.parse_bvh(out)
    assert grounded.values.shape == motion.values.shape
    assert np.array_equal(grounded.values[:, 3:], motion.values[:, 3:])
    assert out.startswith(text[:20])  # BOM and header kept
    assert np.all(np.isfinite(grounded.values))


def test_a_failed_write_leaves_no_partial_file(tmp_path, monkeypatch):
    target = tmp_path / "out.bvh"

    def full_disk(fd):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(os, "fsync", full_disk)
    with pytest.raises(OSError):
        bvh.write_atomic(b"x" * 1000, target)
    assert list(tmp_path.iterdir()) == []


def test_a_failed_write_is_one_line_through_the_cli(tmp_path, monkeypatch, capsys):
    def full_disk(fd):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(os, "fsync", full_disk)
    with pytest.raises(SystemExit) as exited:
        cli.app(["ground", str(VALID), "-o", str(tmp_path / "out.bvh")], standalone_mode=True)
    assert exited.value.code == 1
    err = capsys.readouterr().err
    assert "No space left on device" in err and err.count("\n") == 1
    assert list(tmp_path.iterdir()) == []


def test_an_unwritable_target_folder(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    done = subprocess.run([FOOTFALL, "ground", str(VALID), "-o", str(blocker / "out.bvh")], capture_output=True, timeout=60)
    assert done.returncode == 1 and done.stderr.count(b"\n") == 1 and b"Traceback" not in done.stderr
