"""Every shared clip bounded by a reason, not by today's output: footfall against the source
paper's own method (paper-pin, section 3) on the same stripped clip at 120 fps, in path and in
height. A clip footfall grounds worse than the paper's method is a regression of footfall's."""

from __future__ import annotations

import pytest

from conftest import SHARED_CLIPS, needs_shared, stripped
from footfall import bvh
from footfall.evaluate import score, truth_from
from footfall.pipeline import Options, ground_motion


@needs_shared
@pytest.mark.parametrize("path", SHARED_CLIPS, ids=lambda p: p.name)
def test_no_shared_clip_is_grounded_worse_than_the_paper_grounds_it(path):
    truth, _ = truth_from(bvh.load(path), Options())
    clip = stripped(path)
    ours = score(truth, ground_motion(clip).grounding.translation, 0.0)
    paper = score(truth, ground_motion(clip, Options(method="paper-pin")).grounding.translation, 0.0)
    assert ours["drift_pct"] < paper["drift_pct"], (ours["drift_pct"], paper["drift_pct"])
    assert ours["v_rmse_m"] < paper["v_rmse_m"], (ours["v_rmse_m"], paper["v_rmse_m"])
