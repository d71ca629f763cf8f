"""The Python API as the README shows it: the README's example runs as written."""

from __future__ import annotations

import os
import re

import numpy as np
import pytest

import footfall

from conftest import DATA, ROOT


def test_readme_example_runs(tmp_path, monkeypatch):
    readme = (ROOT / "README.md").read_text()
    example = re.search(r"## Python\n.*?```python\n(.*?)```", readme, re.S).group(1)
    monkeypatch.chdir(ROOT)
    example = example.replace('"out/walk.bvh"', repr(str(tmp_path / "walk.bvh")))
    namespace: dict = {}
    exec(compile(example, "README.md", "exec"), namespace)
    written = footfall.load(tmp_path / "walk.bvh")
    assert written.n_frames == 344 and np.ptp(written.values[:, 2]) > 40  # ~3 m in CMU units


def test_ground_returns_arrays_and_save_takes_motion_or_result(tmp_path):
    motion = footfall.load(DATA / "sample_walk_in_place.bvh")
    result = footfall.ground(motion, units="cmu")
    g = result.grounding
    assert g.translation.shape == (344, 3) and g.contact.shape[0] == 344 and g.airborne.dtype == bool
    assert isinstance(g.flights, list) and result.body.unit_name == "cmu"
    footfall.save(result, tmp_path / "a.bvh")
    footfall.save(result.motion, tmp_path / "b.bvh")
    assert (tmp_path / "a.bvh").read_bytes() == (tmp_path / "b.bvh").read_bytes() == result.to_bytes()
    assert oct(os.stat(tmp_path / "a.bvh").st_mode & 0o777) != "0o600"


def test_the_viewer_draws_no_stick_from_the_hips_to_a_root_above_them():
    """A floor root (another studio's joint_Root) sits below the hips: a bone drawn from it is a
    pole from the pelvis to the floor. The viewer links every joint to its parent but that one;
    a skeleton whose ROOT is the hips keeps every link."""
    from footfall import bvh
    from footfall.pipeline import ground_motion, strip_bytes
    from footfall.view import viewer_data

    from conftest import bones_along_x

    walk = bvh.load(DATA / "cmu_02_01_walk.bvh")
    turned = bones_along_x(walk, 0.0254 / 0.45)
    stripped = bvh.parse_bvh(strip_bytes(turned))
    result = ground_motion(stripped)
    parents = viewer_data(stripped, result.motion, result)["parents"]
    hips = stripped.skeleton.index("Hips")
    assert parents[hips] == -1
    assert [p for i, p in enumerate(parents) if i != hips] == [j.parent for i, j in enumerate(stripped.skeleton.joints) if i != hips]
    plain = ground_motion(walk)
    assert viewer_data(walk, plain.motion, plain)["parents"] == [j.parent for j in walk.skeleton.joints]


def _marks_phases(data: dict, key: str, phases) -> bool:
    """Whether the viewer's per-frame mask ``key`` is set on the shown frames in ``phases`` alone, and somewhere."""
    frames = np.array(data["frames"])
    expected = np.zeros(len(frames), bool)
    for a, b in phases:
        expected |= (frames >= a) & (frames < b)
    return bool(expected.any()) and np.array_equal(np.array(data[key], bool), expected)


SITTING = ROOT.parent / "shared" / "data" / "cmu_01_08_playground_climb_sit_lower_to_ground.bvh"


@pytest.mark.parametrize("path, key, phases", [(DATA / "cmu_01_14_monkey_bars_excerpt.bvh", "hanging", "grips"),
                                               (SITTING, "seated", "seats")], ids=["grips", "seats"])
def test_the_viewer_marks_where_the_body_hangs_or_sits(path, key, phases):
    """The monkey-bar excerpt's grips and 01_08's seats (its legs dangling from a platform's edge;
    shared) reach the viewer as per-frame masks (its timeline's purple and teal bands); a walk
    has neither."""
    from footfall import bvh
    from footfall.pipeline import ground_motion
    from footfall.view import viewer_data

    if not path.exists():
        pytest.skip("../shared/data is not here")
    motion = bvh.load(path)
    result = ground_motion(motion)
    assert _marks_phases(viewer_data(motion, result.motion, result), key, getattr(result.grounding, phases))
    walk = bvh.load(DATA / "cmu_02_01_walk.bvh")
    plain = ground_motion(walk)
    assert not any(viewer_data(walk, plain.motion, plain)[key])
