"""The optional C extension and its numpy twins give the same results, to the last bit:
the frame parser and token scanner on real clips, the flight and landing searches on real and
random supported-COM curves. Skipped when the extension was not built (no compiler)."""

from __future__ import annotations

import os

import numpy as np
import pytest

from footfall import bvh, textscan
from footfall.grounding import _native, flights, pinning
from footfall.pipeline import Options, ground_motion

from conftest import BUNDLED, SHARED_CLIPS, stripped

speedups = pytest.importorskip("footfall._speedups")


@pytest.mark.parametrize("path", BUNDLED, ids=lambda p: p.name)
def test_parser_and_scanner_match_their_numpy_twins(path):
    text = bvh.load(path).text
    motion = bvh.load(path)
    n_lines, n_channels = motion.n_frames, motion.skeleton.n_channels
    from_c, from_numpy = np.empty((n_lines, n_channels)), np.empty((n_lines, n_channels))
    args = (text.data, text.frames_start, text.frames_end, text.line_break, n_lines, n_channels)
    assert speedups.parse_frames(*args, from_c)[0] == 0
    assert textscan.parse_block(*args, from_numpy)[0] == 0
    assert from_c.tobytes() == from_numpy.tobytes()
    wanted = np.array([0, 1, 2, n_channels - 1], dtype=np.int64)
    spans_c, spans_numpy = (np.empty((n_lines, 4, 2), dtype=np.int64) for _ in range(2))
    speedups.column_spans(*args[:5], wanted, spans_c)
    textscan.column_spans(*args[:5], wanted, spans_numpy)
    assert np.array_equal(spans_c, spans_numpy)


def _both_ways(monkeypatch, *args, **kwargs):
    monkeypatch.setattr(_native, "speedups", speedups)
    with_c = flights.refine_flight(*args, **kwargs)
    monkeypatch.setattr(_native, "speedups", None)
    without = flights.refine_flight(*args, **kwargs)
    return with_c, without


def test_the_c_search_is_used_unless_disabled():
    disabled = bool(os.environ.get("FOOTFALL_NO_SPEEDUPS"))
    assert (_native.speedups is None) == disabled


def test_flight_search_matches_numpy_on_random_curves(monkeypatch):
    """Jittered hops (a parabola every ~0.4 s) at 120 and 30 fps, searched around every frame:
    the same (take-off, landing, mismatch), including 'none found'."""
    rng = np.random.default_rng(7)
    for dt in (1 / 120, 1 / 30):
        t = np.arange(int(6 / dt)) * dt
        phase = (t % 0.4) / 0.4
        curve = 0.95 + np.where(phase < 0.6, 1.5 * (phase * 0.4) - 0.5 * 9.81 * (phase * 0.4) ** 2, 0.0)
        curve += rng.normal(0, 0.003, len(t))
        found = 0
        for k in range(3, len(t) - 20, 7):
            n = k + int(rng.integers(4, 40))
            earliest, latest = max(0, k - int(rng.integers(0, 8))), min(len(t) - 1, n + int(rng.integers(0, 60)))
            min_landing = 0 if k % 3 else n + int(rng.integers(0, 10))  # a false touch-down's search
            with_c, without = _both_ways(monkeypatch, curve, k, n, dt, 9.81, 1, earliest, latest,
                                         min_landing=min_landing)
            assert with_c == without, (dt, k, n, earliest, latest)
            found += np.isfinite(with_c[2])
        assert found > 20  # the comparison covers real solutions, not only 'none found'


def test_landing_search_matches_numpy(monkeypatch):
    """_first_landing in C and in numpy: the same landing frame and lift, to the bit, on jittered
    hops, for take-off velocities that land soon, late and never."""
    rng = np.random.default_rng(11)
    t = np.arange(1200) / 120
    curve = 0.95 + 0.2 * np.abs(np.sin(2.5 * t)) + rng.normal(0, 0.003, len(t))
    for k in range(0, len(t) - 1, 37):
        for v in (-1.0, 0.0, 0.8, 2.5, 30.0):
            monkeypatch.setattr(_native, "speedups", speedups)
            with_c = flights._first_landing(curve, k, v, 1 / 120, 9.81)
            monkeypatch.setattr(_native, "speedups", None)
            assert flights._first_landing(curve, k, v, 1 / 120, 9.81) == with_c, (k, v)


@pytest.mark.parametrize("path", BUNDLED + SHARED_CLIPS[:4], ids=lambda p: p.name)
def test_grounding_identical_without_the_c_search(monkeypatch, path):
    clip = stripped(path)
    monkeypatch.setattr(_native, "speedups", speedups)
    with_c = ground_motion(clip).to_bytes()
    monkeypatch.setattr(_native, "speedups", None)
    assert ground_motion(clip).to_bytes() == with_c


def test_grounding_identical_without_c_on_more_contact_points(monkeypatch):
    """Feet, knees and hands (10 points): past 8 points numpy's own sums change their order,
    which the C twins do not follow, so the numpy twin adds the points one by one too."""
    clip = stripped(next(p for p in BUNDLED if "02_01_walk" in p.name))
    monkeypatch.setattr(_native, "speedups", speedups)
    with_c = ground_motion(clip, Options(contacts="all"))
    assert with_c.grounding.contact.shape[1] >= 8
    monkeypatch.setattr(_native, "speedups", None)
    without = ground_motion(clip, Options(contacts="all"))
    assert without.to_bytes() == with_c.to_bytes()
    assert without.grounding.contact.tobytes() == with_c.grounding.contact.tobytes()


def test_sequential_pinning_steps_match_the_python_twin(monkeypatch):
    """RobustPinning.sweep in C and in Python, forwards and backwards: the same steps, to the
    bit, on a real walk's contact motion and on random motion with zero weights in it."""
    walk = next(p for p in BUNDLED if "02_01_walk" in p.name)
    captured = {}
    original = pinning.pinning_steps

    def spy(delta3, heights_world, dt, *args, **kwargs):
        captured.update(delta=delta3[..., [0, 2]].copy(), heights=heights_world, dt=dt)
        return original(delta3, heights_world, dt, *args, **kwargs)

    monkeypatch.setattr(pinning, "pinning_steps", spy)
    ground_motion(bvh.load(walk))
    low = np.maximum(captured["heights"][1:], captured["heights"][:-1])
    cases = [(captured["delta"], np.exp(-0.5 * (np.maximum(low, 0.0) / 0.02) ** 2) + 1e-12, captured["dt"])]
    rng = np.random.default_rng(3)
    weight = rng.random((500, 5))
    weight[rng.random((500, 5)) < 0.3] = 1e-12
    cases.append((rng.normal(0, 0.01, (500, 5, 2)), weight, 1 / 30))
    for delta, weight, dt in cases:
        for reverse in (False, True):
            start = np.array([0.003, -0.001])
            monkeypatch.setattr(_native, "speedups", speedups)
            with_c = pinning.RobustPinning(delta, weight, dt, 0.15, 3).sweep(start, reverse=reverse)
            monkeypatch.setattr(_native, "speedups", None)
            without = pinning.RobustPinning(delta, weight, dt, 0.15, 3).sweep(start, reverse=reverse)
            assert with_c.tobytes() == without.tobytes()


def test_robust_pinning_steps_match_the_numpy_twin(monkeypatch):
    """pinning_steps with its robust reweighting in C and in numpy: the same steps and weights,
    to the bit, on a real walk (with and without the COM prior) and on random motion of 5, 10 and
    17 points with zero weights in it (both add the points one by one from the first)."""
    walk = next(p for p in BUNDLED if "02_01_walk" in p.name)
    captured = {}
    original = pinning.pinning_steps

    def spy(delta3, above_floor, dt, *args, **kwargs):
        captured.update(delta3=delta3.copy(), above_floor=above_floor.copy(), dt=dt, kwargs=kwargs)
        return original(delta3, above_floor, dt, *args, **kwargs)

    monkeypatch.setattr(pinning, "pinning_steps", spy)
    ground_motion(bvh.load(walk))
    monkeypatch.setattr(pinning, "pinning_steps", original)
    rng = np.random.default_rng(5)
    cases = [(captured["delta3"], captured["above_floor"], captured["dt"], captured["kwargs"]),
             (captured["delta3"], captured["above_floor"], captured["dt"], {})]
    for n_points in (5, 10, 17):  # numpy's own sum changes its order at 8 points
        heights = np.abs(rng.normal(0, 0.03, (400, n_points)))
        heights[rng.random((400, n_points)) < 0.3] = 5.0  # far above the floor: weight ~1e-12
        cases.append((rng.normal(0, 0.01, (399, n_points, 3)), heights, 1 / 30, {}))
    for delta3, above_floor, dt, kwargs in cases:
        monkeypatch.setattr(_native, "speedups", speedups)
        steps_c, robust_c = pinning.pinning_steps(delta3, above_floor, dt, **kwargs)
        monkeypatch.setattr(_native, "speedups", None)
        steps, robust = pinning.pinning_steps(delta3, above_floor, dt, **kwargs)
        assert steps_c.tobytes() == steps.tobytes() and robust_c.tobytes() == robust.tobytes()
