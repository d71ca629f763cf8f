"""Every example in the README runs as written: the command lines (from a copy of the
repository's data, in a scratch folder), the Python block (test_api), the Blender call's zip
name and the make targets named."""

from __future__ import annotations

import re
import shlex
import shutil
import subprocess

from conftest import ROOT
from test_cli import FOOTFALL

README = (ROOT / "README.md").read_text()


def _shell_examples() -> list[str]:
    blocks = re.findall(r"```sh\n(.*?)```", README, re.S)
    lines = [line.split("  #")[0].strip() for block in blocks for line in block.splitlines()]
    return [line for line in lines if line.startswith("footfall ")]


def test_the_readme_is_short_and_has_contents():
    assert len(README.splitlines()) < 300
    assert "**Contents:**" in README[:2500]
    for page in ("docs/method.md", "docs/decisions.md", "docs/accuracy.md", "docs/performance.md"):
        assert (ROOT / page).is_file() and page in README, page


def test_every_command_line_example_runs(tmp_path):
    shutil.copytree(ROOT / "data", tmp_path / "data")
    examples = _shell_examples()
    assert len(examples) >= 7, examples
    for line in examples:
        args = shlex.split(line)
        if args[1:2] == ["--version"]:
            continue
        done = subprocess.run([FOOTFALL, *args[1:]], cwd=tmp_path, capture_output=True, timeout=300)
        assert done.returncode == 0, (line, done.stderr.decode()[-800:])
    assert (tmp_path / "out" / "walk.png").stat().st_size > 0 and (tmp_path / "out" / "view.html").is_file()


def test_the_make_targets_and_files_it_names_exist():
    makefile = (ROOT / "Makefile").read_text()
    for target in re.findall(r"`make ([a-z-]+)`", README):
        assert re.search(rf"^{target}:", makefile, re.M), target
    assert "dist/footfall_blender.zip" in (ROOT / "Makefile").read_text()


def test_every_key_of_the_json_report_is_in_docs_report():
    """docs/report.md's table names every key Result.summary() gives (the --report line), on a
    bundled take and on one at 20 fps (interpolated): within_friction had gone unlisted."""
    import sys

    sys.path.insert(0, str(ROOT / "benchmarks"))
    import variants
    from footfall import bvh
    from footfall.pipeline import ground_motion, strip_bytes

    table = (ROOT / "docs" / "report.md").read_text()
    run = bvh.load(ROOT / "data" / "cmu_09_06_run.bvh")
    for motion in (run, variants.decimated(run, 6)):
        summary = ground_motion(bvh.parse_bvh(strip_bytes(motion))).summary()
        missing = [key for key in summary if not re.search(rf"\b{re.escape(key)}\b", table)]
        assert not missing, missing
