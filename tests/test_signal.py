"""The grounding's filters against scipy's, which are the field's reference: footfall keeps its
own Savitzky-Golay and 3-frame median on the path every grounding takes (importing scipy.signal
or scipy.ndimage costs a run 0.3-1.1 s), and calls scipy's Gaussian only for jittery input."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from scipy.ndimage import gaussian_filter1d, median_filter
from scipy.signal import savgol_filter

from footfall.grounding import signal

from conftest import BUNDLED


def _curves():
    rng = np.random.default_rng(7)
    t = np.arange(900) / 120
    yield 0.9 + 0.03 * np.sin(7 * t) + rng.normal(0, 0.002, len(t))  # a stance's bob with capture jitter
    yield 1.0 + 2.0 * t - 4.905 * t ** 2  # a parabola: the smoothing keeps it exact
    yield np.cumsum(rng.normal(0, 0.01, 300))


@pytest.mark.parametrize("dt", [1 / 120, 1 / 60, 1 / 30])
def test_savitzky_golay_is_scipys_with_fitted_ends(dt):
    window = int(round(signal.PHYSICS_WINDOW_SECONDS / dt)) | 1
    for curve in _curves():
        if window < 5:  # under 5 frames (30 fps: 75 ms is 3 frames) there is nothing to smooth
            assert np.array_equal(signal.smoothed(curve, dt, 0), curve)
            continue
        ours = signal.smoothed(curve, dt, 0)
        assert np.abs(ours - savgol_filter(curve, window, 2, mode="interp")).max() < 1e-12
    parabola = list(_curves())[1]
    assert np.abs(signal.smoothed(parabola, 1 / 120, 0) - parabola).max() < 1e-12


def test_despiking_median_is_scipys_nearest_median():
    rng = np.random.default_rng(3)
    series = np.cumsum(rng.normal(0, 0.004, (500, 4, 3)), axis=0)
    series[rng.random(series.shape) < 0.02] += 0.1  # single-frame spikes
    median = median_filter(series, size=(3, 1, 1), mode="nearest")
    expected = np.where(np.abs(series - median) > signal.SPIKE, median, series)
    assert np.array_equal(signal.despike(series, signal.SPIKE), expected)


def test_gaussian_without_scipy_is_scipys():
    rng = np.random.default_rng(1)
    series = np.cumsum(rng.normal(0, 0.01, (400, 5, 3)), axis=0)
    for sigma in (1.4, 2.64, 5.0):
        half = int(np.ceil(3 * sigma))
        scipys = gaussian_filter1d(series, sigma, axis=0, mode="mirror", radius=half)
        assert np.abs(signal._gaussian_numpy(series, sigma, half) - scipys).max() < 1e-12
        assert np.array_equal(signal.low_pass(series, 1 / 120, 0, sigma), scipys)


def test_the_butterworth_without_scipy_is_scipys():
    """The jitter filter's Butterworth, designed and run both ways in numpy, is scipy.signal's
    butter and sosfiltfilt (odd extension, steady-state start) at the rates footfall meets."""
    from scipy.signal import butter, sosfiltfilt

    rng = np.random.default_rng(2)
    series = np.cumsum(rng.normal(0, 0.01, (300, 4, 3)), axis=0)
    cutoff = signal.JITTER_CUTOFF_HZ / signal.WINTER_DUAL_PASS
    for dt in (1 / 240, 1 / 120, 1 / 60, 1 / 30, 1 / 24):
        sos = butter(2, cutoff * 2 * dt, output="sos")
        assert np.abs(signal.butterworth_both_ways(series, cutoff, dt) - sosfiltfilt(sos, series, axis=0)).max() < 1e-12


def test_a_clean_clip_is_grounded_without_importing_scipy():
    """Start-up: a clip that does not jitter never imports scipy (0.3 s a run, more than the
    bundled walk's whole grounding)."""
    code = ("import sys, footfall; footfall.ground(footfall.load(sys.argv[1])); "
            "print(sorted(m for m in sys.modules if m.split('.')[0] == 'scipy'))")
    walk = next(p for p in BUNDLED if "sample" in p.name or "02_01" in p.name)
    out = subprocess.run([sys.executable, "-c", code, str(walk)], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_savgol_derivatives_are_scipys():
    """The quadratic fits' velocity and acceleration, ends included, are scipy.signal.savgol_filter's
    (mode "interp"), which the grounding does not import on every run."""
    from scipy.signal import savgol_filter

    from footfall.grounding.signal import savgol_derivatives

    series = np.cumsum(np.random.default_rng(3).normal(size=(240, 2)), axis=0)
    for window in (5, 13, 25):
        velocity, acceleration = savgol_derivatives(series, window, 1 / 120)
        expected_v = savgol_filter(series, window, 2, deriv=1, axis=0) * 120
        expected_a = savgol_filter(series, window, 2, deriv=2, axis=0) * 120 ** 2
        np.testing.assert_allclose(velocity, expected_v, rtol=0, atol=1e-12 * np.abs(expected_v).max())
        np.testing.assert_allclose(acceleration, expected_a, rtol=0, atol=1e-12 * np.abs(expected_a).max())


def test_a_push_at_30_fps_is_read_within_the_frames_it_lasts():
    """A take-off at 30 fps: the COM height accelerates at 5 m/s^2 up to frame 15, then rises at a
    steady speed (the ground lets go). push_acceleration reads the push over the physics window's
    75 ms as at 120 fps: its 3-point second difference, exact on the parabola, puts nothing of the
    push past the frame after it ends, where two central differences (smoothed_acceleration, over
    4 frames: 133 ms) carry 0.6 m/s^2 of it into the flight and take it from the stance (the
    forward jumps' push was half of 120 fps's). At 120 fps the two are one."""
    dt, end = 1 / 30, 15
    t = np.arange(40) * dt
    height = np.where(t <= end * dt, 2.5 * t ** 2, 2.5 * (end * dt) ** 2 + 5.0 * end * dt * (t - end * dt))
    pushed = signal.push_acceleration(height, dt, 0)
    assert np.allclose(pushed[1:end], 5.0) and np.allclose(pushed[end + 1:], 0.0)
    spread = signal.smoothed_acceleration(height, dt, 0)
    assert spread[end + 1] > 0.5 and spread[end - 1] < 4.5  # the old reading, for contrast
    fine = 1.0 + 0.03 * np.sin(7 * np.arange(400) / 120)
    assert np.array_equal(signal.push_acceleration(fine, 1 / 120, 3), signal.smoothed_acceleration(fine, 1 / 120, 3))
