"""footfall plot: the picture of a grounding, on the bundled vertical jump."""

from __future__ import annotations

import numpy as np
import pytest
from typer.testing import CliRunner

from footfall import bvh
from footfall.cli import app
from footfall.pipeline import Options, strip_bytes

from conftest import DATA, bones_along_x, flights_of, manifest

pytest.importorskip("matplotlib")

JUMP = DATA / "cmu_02_04_jump_vertical_balance.bvh"
CMU_UNIT = 0.0254 / 0.45


def _drawn_lines(monkeypatch, motion_path, truth_path, png) -> dict[str, np.ndarray]:
    """Every labelled line footfall plot draws, by label: (x, y) as given to matplotlib."""
    import matplotlib.axes

    drawn = {}
    original = matplotlib.axes.Axes.plot

    def recording(self, *args, **kwargs):
        if kwargs.get("label") and len(args) >= 2:
            drawn[kwargs["label"]] = (np.asarray(args[0]), np.asarray(args[1]))
        return original(self, *args, **kwargs)

    monkeypatch.setattr(matplotlib.axes.Axes, "plot", recording)
    from footfall.plot import plot_files

    plot_files(str(motion_path), str(truth_path), png, Options())
    return drawn


def test_plot_writes_a_picture_of_the_jump_beside_its_truth(tmp_path):
    stripped = tmp_path / "jump_in_place.bvh"
    stripped.write_bytes(strip_bytes(bvh.load(JUMP)))
    png = tmp_path / "jump.png"
    result = CliRunner().invoke(app, ["plot", str(stripped), str(JUMP), "-o", str(png)])
    assert result.exit_code == 0, result.output
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    from matplotlib.image import imread
    image = imread(png)[..., :3]
    ink = image.mean(axis=2) < 0.9  # not white
    rows = np.array_split(ink, 3, axis=0)  # the path and height panels, then the contact timeline
    assert all(part.mean() > 0.02 for part in rows), [round(float(part.mean()), 3) for part in rows]


def test_the_height_drawn_is_the_hips_even_below_a_root_on_the_floor(tmp_path, monkeypatch):
    """Another studio's export: a joint_Root on the floor carries the horizontal translation and
    the hips' own channels the height. The root's height is 0 throughout, flight included; the
    picture shows the hips, which rise in the jump's flight as the truth's do."""
    turned = bones_along_x(bvh.load(JUMP), CMU_UNIT, step=4, skip=1)
    truth_path = tmp_path / "jump_turned.bvh"
    truth_path.write_bytes(bvh.format_bvh(turned.skeleton, turned.values, turned.frame_time))
    stripped = tmp_path / "jump_turned_in_place.bvh"
    stripped.write_bytes(strip_bytes(bvh.load(truth_path)))
    lines = _drawn_lines(monkeypatch, stripped, truth_path, tmp_path / "jump.png")
    footfall_label = next(label for label in lines if label.startswith("footfall:"))
    assert footfall_label == "footfall: Hips height"
    _, footfall_height = lines[footfall_label]
    _, truth_height = lines["truth"]
    (take_off, landing), = flights_of(manifest()[JUMP.name])
    flight = slice(take_off // 4 - 1, landing // 4 - 1)  # frame 4 (i + 1) is row i of the turned clip
    standing = np.median(truth_height)
    assert truth_height[flight].max() > standing + 0.15  # the truth's hips rise ~0.3 m in the jump
    assert abs(footfall_height[flight].max() - truth_height[flight].max()) < 0.05


def test_the_plot_draws_footholds_in_the_path_and_under_the_height(tmp_path, monkeypatch):
    """Terrain (#26): the raised footholds as squares where they stand, and each foothold's level
    as a line under the height curve, at the heights the grounding found."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.axes

    walk = DATA / "cmu_03_01_walk_uneven_terrain.bvh"
    flat = tmp_path / "in_place.bvh"
    flat.write_bytes(strip_bytes(bvh.load(walk)))
    levels, squares = [], []
    hlines, scatter = matplotlib.axes.Axes.hlines, matplotlib.axes.Axes.scatter
    monkeypatch.setattr(matplotlib.axes.Axes, "hlines", lambda self, y, *a, **k: levels.append(float(y)) or hlines(self, y, *a, **k))
    monkeypatch.setattr(matplotlib.axes.Axes, "scatter", lambda self, x, y, *a, **k: squares.append(len(x)) or scatter(self, x, y, *a, **k))
    from footfall.plot import plot_files
    from footfall.pipeline import ground_motion
    plot_files(str(flat), None, tmp_path / "t.png", Options())
    holds = ground_motion(bvh.load(flat)).grounding.footholds
    assert sorted(levels) == sorted(h.height for h in holds) and max(levels) > 0.15
    assert squares == [sum(h.height > 0 for h in holds)]
