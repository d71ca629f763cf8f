"""Filters over frames, for every stage of the grounding: the noise measure, the despiking, a
capture's dropouts bridged, the zero-phase Gaussian low-pass, the Savitzky-Golay smoothing that
physics is judged on, the least-squares slopes, and the runs of a mask.

Arrays are (frames, ...), frame 0 first; ``first`` is the first frame of motion (frames before
it, a reference pose, are left as they are); seconds and metres.
"""

from __future__ import annotations

import math

import numpy as np

# Pose-estimation output jitters frame to frame (each frame solved on its own); optical mocap does
# not. Jitter beyond what the body's motion explains is filtered before grounding (README "Noise").
JITTER_FLOOR = 0.0005  # m of frame-to-frame noise in the body-relative centre of mass, beyond ...
JITTER_MOTION = 0.1  # ... this share of g dt^2, which fast motion alone reaches at 24-30 fps
SOLVE_MIN_FPS = 30.0  # the slowest a pose-estimation solve runs (video); its jitter is white at its own rate
RESAMPLED_MAX = 4  # a solve is resampled to 60-120 fps; a file declared faster is more often motion played too
# fast (at 480 fps a 120 fps take's every 16th frame falls 16 times harder: no jitter, a wrong rate, checks.py)
JITTER_SIGMA_SECONDS = 0.022  # the Gaussian's sigma (short takes): -3 dB at 6 Hz, as the Butterworth's
JITTER_CUTOFF_HZ = 6.0  # the jitter filter's -3 dB point (Winter's for gait markers) ...
WINTER_DUAL_PASS = 0.802  # ... a 2nd-order Butterworth run twice (forwards, backwards) falls 3 dB at this share
# of its design cut-off (Winter, Biomechanics and Motor Control of Human Movement)
BUTTERWORTH_MIN_FRAMES = 30  # frames of motion, at least, for the Butterworth's padded edges
WEIGHT_SMOOTH_FRAMES = 1.4  # Gaussian sigma, frames, of the motion jittery input's contact weights come from
SPIKE = 0.03  # m: a contact point this far from its 3-frame median (relative to the COM) is a spike: no
# foot travels 3 cm against its two neighbour frames' path and back (a 120 fps frame is 8 ms)


def frame_noise(series: np.ndarray, dropped: np.ndarray | None = None) -> float:
    """Robust frame-to-frame noise (m) of (frames, ...) positions: the spread (MAD) of their 4th
    differences, which white noise of sigma gives as sqrt(70) sigma and smooth motion barely
    moves; the mean over the columns. ``dropped``: (frames - 4,) differences to leave out."""
    if len(series) < 20:
        return 0.0
    fourth = np.diff(series, n=4, axis=0)
    if dropped is not None:
        fourth = fourth[~dropped]
    spread = 1.4826 * np.median(np.abs(fourth - np.median(fourth, axis=0)), axis=0)
    return float(np.mean(spread) / np.sqrt(70.0))


def jitters(com: np.ndarray, dt: float, gravity: float, first: int, joins: tuple[int, ...] = ()) -> float | None:
    """The body-relative COM's horizontal frame-to-frame noise (m) when it is beyond what motion
    explains (JITTER_FLOOR + JITTER_MOTION g dt^2), else None. The 23 shared captures: 0.05-0.29 mm
    at 120 fps and up to 1.2 mm at 30; with 0.5 degrees of jitter on every joint angle 1.3 mm and more.
    Measured at the file's rate and, for a file at 60-120 fps, at SOLVE_MIN_FPS, every n-th frame
    from each phase: a video solve resampled to 120 fps jitters over 2-4 frames, smooth from one
    frame to the next (the shared clips at 120 fps, every 4th frame: at most 0.78 of the bound,
    their 3 s cuts 0.90; 1 degree of jitter drawn every 2nd or 4th frame and interpolated: 1.1-2.3).
    The differences across ``joins`` (a loop's copies laid end to end: the cycle's mismatch in one
    frame) are left out: 09_01's DAZ cycle at 30 fps read 1.61 mm with them, 1.17 without."""
    resampled = int(round(1.0 / (dt * SOLVE_MIN_FPS)))  # file frames per solve frame
    for stride in (1, resampled) if 2 <= resampled <= RESAMPLED_MAX else (1,):
        noise = max(frame_noise(com[first + offset::stride, [0, 2]],
                                _across(len(com), first + offset, stride, joins)) for offset in range(stride))
        if noise > JITTER_FLOOR + JITTER_MOTION * gravity * (stride * dt) ** 2:
            return noise
    return None


def _across(n_frames: int, start: int, stride: int, joins: tuple[int, ...]) -> np.ndarray | None:
    """Which 4th differences of frames start, start + stride, ... reach across a join (frame j
    following j - 1 from another copy); None without joins."""
    if not joins:
        return None
    frames = np.arange(start, n_frames, stride)
    lo, hi = frames[:-4], frames[4:]
    return np.any([(lo < j) & (hi >= j) for j in joins], axis=0) if len(lo) else np.zeros(0, bool)


def low_pass(series: np.ndarray, dt: float, first: int, sigma: float | None = None) -> np.ndarray:
    """Zero-phase low-pass along frames; frames before ``first`` (a reference pose) are kept as they
    are. Without ``sigma``: Winter's filter for gait markers, a 2nd-order Butterworth run forwards
    and backwards (4th order, no lag) whose two passes together fall 3 dB at JITTER_CUTOFF_HZ
    (designed at that over WINTER_DUAL_PASS): butterworth_both_ways. It keeps what moves under
    ~5 Hz nearly whole and falls steeply above, where a Gaussian of the same 3 dB point takes the
    stance's edges with the noise: the 23 shared clips smoothed though clean drift 4.3 % with it,
    4.9 with that Gaussian, 3.4 unsmoothed. With ``sigma`` (frames), or where the take is too short for
    the filter's edges: a Gaussian (sigma JITTER_SIGMA_SECONDS), 3 sigmas wide, the ends
    mirrored; scipy's gaussian_filter1d, or where scipy is missing (Blender's Python) the same
    kernel by numpy, which agrees to 1e-15 (tests/test_signal.py)."""
    if sigma is None and len(series) - first > BUTTERWORTH_MIN_FRAMES:
        out = series.copy()
        out[first:] = butterworth_both_ways(series[first:], JITTER_CUTOFF_HZ / WINTER_DUAL_PASS, dt)
        return out
    sigma = JITTER_SIGMA_SECONDS / dt if sigma is None else sigma
    half = int(math.ceil(3 * sigma))
    if half < 1 or len(series) - first <= 2 * half:
        return series
    out = series.copy()
    try:
        from scipy.ndimage import gaussian_filter1d
    except ImportError:
        out[first:] = _gaussian_numpy(series[first:], sigma, half)
    else:
        out[first:] = gaussian_filter1d(series[first:], sigma, axis=0, mode="mirror", radius=half)
    return out


def _butterworth(cutoff_hz: float, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """(b, a) of the 2nd-order Butterworth low-pass at ``cutoff_hz``, by the bilinear transform
    with the cut-off prewarped: scipy.signal.butter(2, cutoff_hz * 2 dt)'s, to 1e-15 (tested)."""
    k = math.tan(math.pi * min(cutoff_hz * dt, 0.495))
    norm = 1.0 / (1.0 + math.sqrt(2.0) * k + k * k)
    b0 = k * k * norm
    return np.array([b0, 2.0 * b0, b0]), np.array([1.0, 2.0 * (k * k - 1.0) * norm, (1.0 - math.sqrt(2.0) * k + k * k) * norm])


BIQUAD_BLOCK = 128  # frames the filter runs over at once: its state carried from block to block


def _biquad(x: np.ndarray, b: np.ndarray, a: np.ndarray) -> np.ndarray:
    """One pass of the filter (b, a) along axis 0 of (frames, columns) ``x``, from the steady
    state of x[0] (a step's): scipy.signal.sosfilt with sosfilt_zi(...) * x[0]. The recursion's
    state (transposed direct form II) is carried block to block, each block of BIQUAD_BLOCK
    frames one product with its impulse response: a frame-by-frame loop took 4.4 s for 100,000."""
    step = np.array([[-a[1], 1.0], [-a[2], 0.0]])  # state' = step @ state + gain * x; y = state[0] + b0 x
    gain = np.array([b[1] - a[1] * b[0], b[2] - a[2] * b[0]])
    size = min(BIQUAD_BLOCK, len(x))
    powers = [np.eye(2)]
    for _ in range(size):
        powers.append(step @ powers[-1])
    from_state = np.array([p[0] for p in powers[:size]])  # (size, 2): y[k] from the block's start state
    response = np.concatenate([[b[0]], [(p @ gain)[0] for p in powers[:size - 1]]])  # impulse response
    lags = np.arange(size)[:, None] - np.arange(size)[None, :]
    from_input = np.where(lags >= 0, response[np.clip(lags, 0, None)], 0.0)  # (size, size)
    carry = np.array([powers[size - 1 - j] @ gain for j in range(size)]).T  # (2, size): the input's share of the end state
    state = np.outer([b[1] + b[2] - a[1] - a[2], b[2] - a[2]], x[0])  # (2, columns)
    out = np.empty_like(x)
    for start in range(0, len(x), size):
        block = x[start:start + size]
        n = len(block)
        out[start:start + n] = from_state[:n] @ state + from_input[:n, :n] @ block
        if n == size:  # a last, shorter block leaves no state to carry
            state = powers[size] @ state + carry @ block
    return out


def butterworth_both_ways(series: np.ndarray, cutoff_hz: float, dt: float) -> np.ndarray:
    """The 2nd-order Butterworth at ``cutoff_hz`` run forwards, then backwards (no lag), along
    axis 0, the ends extended by odd reflection over 9 frames: scipy.signal.sosfiltfilt's
    defaults, to 1e-12 (tested), without importing scipy.signal (~1.3 s a run)."""
    b, a = _butterworth(cutoff_hz, dt)
    pad = min(9, len(series) - 1)
    flat = series.reshape(len(series), -1)
    ext = np.concatenate([2 * flat[0] - flat[pad:0:-1], flat, 2 * flat[-1] - flat[-2:-pad - 2:-1]], axis=0)
    forward = _biquad(ext, b, a)
    both = _biquad(forward[::-1], b, a)[::-1]
    return both[pad:len(both) - pad].reshape(series.shape)


def _gaussian_numpy(part: np.ndarray, sigma: float, half: int) -> np.ndarray:
    """low_pass's Gaussian without scipy: the kernel over 2 half + 1 frames, the ends mirrored."""
    kernel = np.exp(-0.5 * (np.arange(-half, half + 1) / sigma) ** 2)
    kernel /= kernel.sum()
    padded = np.concatenate([part[half:0:-1], part, part[-2:-half - 2:-1]], axis=0)
    flat = padded.reshape(len(padded), -1)
    smooth = np.empty((len(part), flat.shape[1]))
    for column in range(flat.shape[1]):
        smooth[:, column] = np.convolve(flat[:, column], kernel, "valid")
    return smooth.reshape(part.shape)


def despike(series: np.ndarray, threshold: float) -> np.ndarray:
    """Replace single-frame spikes (farther than ``threshold`` from the 3-frame median, the ends'
    median that of (x0, x0, x1): scipy's median_filter with mode="nearest", which takes 3.4x as
    long on a 72,000-frame take and costs every run scipy's import, so numpy's min and max here)."""
    if len(series) < 3:
        return series.copy()
    before, here, after = series[:-2], series[1:-1], series[2:]
    smooth = series.copy()  # the ends: the median of (x0, x0, x1) is x0
    low = np.minimum(before, here)
    high = np.maximum(before, here)
    np.minimum(high, after, out=high)
    np.maximum(low, high, out=smooth[1:-1])  # median of three
    del low, high
    spike = np.abs(series - smooth) > threshold
    np.copyto(smooth, series, where=~spike)
    return smooth


def dropouts(values: np.ndarray) -> list[tuple[int, int]]:
    """[start, stop) of each run of two or more frames that repeat the frame before them exactly,
    every channel, where the frame after them jumps by more than twice the step into them and by
    more than the take's median frame-to-frame change: a capture's dropout (the solver held the
    last pose while the body went on, and the next frame carries what was held: CMU 03_02 holds
    frames 12-24, and its frame 25 moves 35 degrees against a median of 2.3). A pose held and
    left as it was entered (a keyframed hold) is none, and neither is a reference pose's frame
    before the motion, whose step into the run is the largest. ``values``: (F, channels)."""
    same = np.all(values[1:] == values[:-1], axis=1) if len(values) > 1 else np.zeros(0, bool)
    if np.count_nonzero(same[1:] & same[:-1]) == 0:  # no frame repeated twice running: the usual take, quickly
        return []
    change = np.abs(np.diff(values, axis=0)).max(axis=1)
    typical = float(np.median(change))
    out = []
    for a, b in mask_runs(same):  # transitions a..b-1: frames a..b the same, frame b + 1 the next
        if b - a >= 2 and a > 0 and b < len(change) and change[b] > max(2.0 * change[a - 1], typical):
            out.append((a + 1, b + 1))
    return out


def bridged(values: np.ndarray, runs: list[tuple[int, int]], rotations: np.ndarray) -> np.ndarray:
    """``values`` with each run [start, stop) (dropouts) replaced by the straight line from the
    frame before it to the frame after it, rotation channels (``rotations``, a (channels,) mask)
    the short way round."""
    out = values.copy()
    for start, stop in runs:
        before, after = values[start - 1], values[stop]
        gap = after - before
        gap[rotations] = (gap[rotations] + 180.0) % 360.0 - 180.0
        share = (np.arange(start, stop) - (start - 1))[:, None] / (stop - (start - 1))
        out[start:stop] = before + share * gap
    return out


def clean_input(points: np.ndarray, com: np.ndarray, dt: float, gravity: float, first: int,
                smooth: bool | None, joins: tuple[int, ...] = ()) -> tuple[np.ndarray, np.ndarray, float | None, str | None]:
    """The contact points despiked and, when the input jitters beyond what motion explains (or
    ``smooth`` is True), both they and the centre of mass low-passed at 6 Hz. Returns (points,
    com, the jitter measured (m) or None, how it was smoothed: "jitter", "given" or None).
    Spikes are found in the points' offsets from the centre of mass: those do not depend on which
    joint carries the translation (a floor root's body-relative COM rises and falls with the hips,
    and a 3-frame median read a 30 fps leap's turn as a spike)."""
    points = despike(points - com[:, None, :], SPIKE) + com[:, None, :]
    if smooth is None:  # inferred: the input jitters beyond what motion explains, or not
        noise = jitters(com, dt, gravity, first, joins)
        smoothed = "jitter" if noise is not None else None
    else:
        noise, smoothed = None, ("given" if smooth else None)
    if smoothed:  # jitter beyond what motion explains (pose estimation), or asked: filter it first
        points, com = low_pass(points, dt, first), low_pass(com, dt, first)
    return points, com, noise, smoothed


PHYSICS_WINDOW_SECONDS = 0.075  # capture jitter swamps per-frame accelerations; physics holds over ~75 ms
# (the Savitzky-Golay window the falls, braking and grips are judged on)


def _savgol_fit(window: int) -> np.ndarray:
    """(3, window): the rows that give a quadratic's coefficients c0, c1, c2 (about the window's
    middle frame, in frames) fitted by least squares to ``window`` values."""
    x = np.arange(window, dtype=float) - window // 2
    return np.linalg.pinv(np.vander(x, 3, increasing=True))


def _savgol_kernel(window: int) -> np.ndarray:
    """Quadratic Savitzky-Golay smoothing weights (least squares over the window)."""
    return _savgol_fit(window)[0]


def physics_window(dt: float) -> int:
    """The frames, odd, that PHYSICS_WINDOW_SECONDS spans (3 at 30 fps and below: too few to smooth)."""
    return int(round(PHYSICS_WINDOW_SECONDS / dt)) | 1


def smoothed(series: np.ndarray, dt: float, first: int) -> np.ndarray:
    """Savitzky-Golay (quadratic) over ~75 ms: keeps parabolas exact, removes jitter. The
    ends use the quadratic fitted to the first and last window: scipy.signal.savgol_filter with
    mode="interp" to 1e-15 (tested), here in numpy because every grounding runs it and importing
    scipy.signal costs a run 1.1 s, twice the bundled walk's whole grounding."""
    window = physics_window(dt)
    out = series.copy()
    if window >= 5 and len(series) - first > window:
        part = series[first:]
        smooth = np.convolve(part, _savgol_kernel(window)[::-1], "same")
        half = window // 2
        t = np.arange(window)
        for edge, target in ((part[:window], slice(0, half)), (part[-window:], slice(len(part) - half, None))):
            fit = np.polyval(np.polyfit(t, edge, 2), t)
            smooth[target] = fit[:half] if target.start == 0 else fit[-half:]
        out[first:] = smooth
    return out


def smoothed_acceleration(series: np.ndarray, dt: float, first: int) -> np.ndarray:
    """(F,) second derivative of ``series`` after ``smoothed`` (zeros for under three frames)."""
    if len(series) <= 2:
        return np.zeros(len(series))
    return np.gradient(np.gradient(smoothed(series, dt, first), dt), dt)


def push_acceleration(series: np.ndarray, dt: float, first: int) -> np.ndarray:
    """(F,) the second derivative of ``series`` over the physics window, as a push or a brake is
    integrated: smoothed_acceleration where the window spans 5 frames or more; at coarser rates
    (under 47 fps: 3 frames) the 3-point second difference, over 2 frames (67 ms at 30 fps), where two
    central differences span 4 (133 ms) and spread a take-off's 0.1 s push into the flight, which
    halved it (CMU 01_01's forward jumps at 30 fps: the push 0.09-0.20 m/s against 0.27-0.49 at
    120). Frames before ``first`` are 0; the ends repeat their neighbours'."""
    if physics_window(dt) >= 5 or len(series) - first < 3:
        return smoothed_acceleration(series, dt, first)
    out = np.zeros(len(series))
    part = out[first:]
    part[1:-1] = np.diff(series[first:], n=2) / (dt * dt)
    part[0], part[-1] = part[1], part[-2]
    return out


def savgol_derivatives(series: np.ndarray, window: int, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """(velocity, acceleration) of ``series`` (F, ...), F at least ``window``, from the quadratic
    least-squares fit over ``window`` frames (odd) about each frame, the ends from the fit to the first and last window:
    scipy.signal.savgol_filter(..., deriv=1 and 2, mode="interp"), to 1e-12 (tested), without
    importing scipy.signal on every run (smoothed)."""
    half = window // 2
    x = np.arange(window, dtype=float) - half
    rows = _savgol_fit(window)
    flat = series.reshape(len(series), -1)
    out = []
    for order, scale in ((1, 1.0 / dt), (2, 2.0 / dt ** 2)):
        derivative = np.column_stack([np.convolve(column, rows[order][::-1], "same") for column in flat.T]) * scale
        for edge, target in ((slice(0, window), slice(0, half)), (slice(len(series) - window, None),
                                                                    slice(len(series) - half, None))):
            fit = np.polynomial.polynomial.polyfit(x, flat[edge], 2)  # (3, columns)
            at = x[:half] if target.start == 0 else x[-half:]
            if order == 1:
                derivative[target] = (fit[1][None] + 2.0 * fit[2][None] * at[:, None]) * scale
            else:
                derivative[target] = np.repeat(fit[2][None], half, axis=0) * scale
        out.append(derivative.reshape(series.shape))
    return out[0], out[1]


def slope_weights(t: np.ndarray) -> np.ndarray:
    """The weights w with w @ y the least-squares slope of y against t (n,): for a convolution."""
    centred = t - t.mean()
    return centred / np.dot(centred, centred)


def mask_runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """[start, stop) of each run of True in a (frames,) mask."""
    edges = np.diff(np.concatenate(([0], mask.astype(np.int8), [0])))
    return list(zip(np.flatnonzero(edges == 1).tolist(), np.flatnonzero(edges == -1).tolist()))
