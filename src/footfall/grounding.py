"""The root trajectory: pin what touches the floor, fly ballistically when nothing does,
and hold still the hands a body hangs from.

Stage 3 of footfall. Pure array maths, no files: canonical frame (metres, seconds,
+Y up, X/Z horizontal); frames are 0-based rows. Inputs are body-relative positions
(the carrier's translation left out); the output is the carrier's world translation.

Methods: ``paper-pin`` (METHOD.md sections 2-3 as written), ``paper-inertia``
(section 4 as written) and ``footfall`` (the default; see README "How it works").
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field

import numpy as np

try:  # the flight and landing searches and the pinning steps (robust and sequential) in C; without them the
    # numpy/Python code below gives the same results, bit for bit
    from . import _speedups
    if not hasattr(_speedups, "pinning_steps") or os.environ.get("FOOTFALL_NO_SPEEDUPS"):
        _speedups = None
except ImportError:  # pragma: no cover - exercised by FOOTFALL_NO_SPEEDUPS
    _speedups = None

GRAVITY = 9.81  # m/s^2
JITTER = 0.0015  # m: the capture's jitter, below which the supported COM's fall is not evidence
METHODS = ("footfall", "paper-pin", "paper-inertia")

# Pose-estimation output jitters frame to frame (each frame solved on its own); optical mocap does
# not. Jitter beyond what the body's motion explains is filtered before grounding (README "Noise").
JITTER_FLOOR = 0.0005  # m of frame-to-frame noise in the body-relative centre of mass, beyond ...
JITTER_MOTION = 0.1  # ... this share of g dt^2, which fast motion alone reaches at 24-30 fps
SMOOTH_SECONDS = 0.022  # Gaussian sigma: -3 dB at 6 Hz, the usual cut-off for gait markers (Winter)
WEIGHT_SMOOTH_FRAMES = 1.4  # Gaussian sigma, frames, of the motion jittery input's contact weights come from


def frame_noise(series: np.ndarray) -> float:
    """Robust frame-to-frame noise (m) of (frames, ...) positions: the spread (MAD) of their 4th
    differences, which white noise of sigma gives as sqrt(70) sigma and smooth motion barely
    moves; the mean over the columns."""
    if len(series) < 20:
        return 0.0
    fourth = np.diff(series, n=4, axis=0)
    spread = 1.4826 * np.median(np.abs(fourth - np.median(fourth, axis=0)), axis=0)
    return float(np.mean(spread) / np.sqrt(70.0))


def jitters(com: np.ndarray, dt: float, gravity: float, first: int) -> float | None:
    """The body-relative COM's horizontal frame-to-frame noise (m) when it is beyond what motion
    explains (JITTER_FLOOR + JITTER_MOTION g dt^2), else None. The 23 shared captures: 0.05-0.29 mm
    at 120 fps and up to 1.2 mm at 30; with 0.5 degrees of jitter on every joint angle 1.3 mm and more."""
    noise = frame_noise(com[first:, [0, 2]])
    return noise if noise > JITTER_FLOOR + JITTER_MOTION * gravity * dt * dt else None


def low_pass(series: np.ndarray, dt: float, first: int, sigma: float | None = None) -> np.ndarray:
    """Zero-phase Gaussian smoothing along frames (sigma SMOOTH_SECONDS, or ``sigma`` frames),
    the ends reflected; frames before ``first`` (a reference pose) are kept as they are."""
    sigma = SMOOTH_SECONDS / dt if sigma is None else sigma
    half = int(math.ceil(3 * sigma))
    if half < 1 or len(series) - first <= 2 * half:
        return series
    kernel = np.exp(-0.5 * (np.arange(-half, half + 1) / sigma) ** 2)
    kernel /= kernel.sum()
    part = series[first:]
    padded = np.concatenate([part[half:0:-1], part, part[-2:-half - 2:-1]], axis=0)
    flat = padded.reshape(len(padded), -1)
    smooth = np.empty((len(part), flat.shape[1]))
    for column in range(flat.shape[1]):
        smooth[:, column] = np.convolve(flat[:, column], kernel, "valid")
    out = series.copy()
    out[first:] = smooth.reshape(part.shape)
    return out


@dataclass(frozen=True)
class GroundingInput:
    points: np.ndarray  # (frames, points, 3) contact candidates, body-relative
    com: np.ndarray  # (frames, 3) centre of mass, body-relative
    frame_time: float  # seconds
    first: int = 0  # frames before it (a reference pose) copy this frame's translation
    ground: float = 0.0  # floor height, metres
    gravity: float = GRAVITY
    point_rotations: list | None = None  # per point, (frames, 3, 3) world rotation of its joint
    point_kinds: tuple[str, ...] | None = None  # "ankle", "toe", "toe tip", ...
    point_feet: tuple[int, ...] | None = None  # per point, its foot (-1: none, a knee or a hand)
    radii: np.ndarray | None = None  # (points,) metres: the pad below each joint centre that touches the floor
    smooth: bool | None = None  # low-pass the input first: None when it jitters (see jitters), or always / never
    hands: np.ndarray | None = None  # (frames, 2, 3) left and right hand (their End Sites' mean), body-relative
    head_height: np.ndarray | None = None  # (frames,) the head's top, body-relative height
    hold_toes: bool = False  # hold planted toes still, the heel's roll giving way (hold_planted_toes)


@dataclass
class GroundingResult:
    translation: np.ndarray  # (frames, 3) world translation of the carrier
    contact: np.ndarray  # (frames, points) contact weight in [0, 1]
    airborne: np.ndarray  # (frames,) bool
    flights: list[tuple[int, int]]  # [take-off frame, landing frame): airborne frames
    method: str
    warnings: list[str] = field(default_factory=list)
    radii: np.ndarray | None = None  # (points,) contact pad radii used, metres
    heel_how: str | None = None  # how the heel pads under the ankles were set (HEEL_FROM_FALLS, ...)
    clearance: np.ndarray | None = None  # (frames,) height of the lowest contact pad above the floor, metres
    input_jitter: float | None = None  # m: the input's frame-to-frame noise, when it was filtered out
    smoothed_how: str | None = None  # "jitter" or "given" when the input was smoothed
    likely_fps: float | None = None  # when the motion looks played too fast: the likely frame rate (0: < 24)
    grips: list[tuple[int, int]] = field(default_factory=list)  # [first, last] frames hanging from the hands
    toes_held: int = 0  # frame transitions whose planted toes were held still (hold_toes)


def ground(data: GroundingInput, method: str = "footfall") -> GroundingResult:
    if method == "footfall":
        result = _footfall(data)
    elif method == "paper-pin":
        result = _paper_pin(data)
    elif method == "paper-inertia":
        result = _paper_inertia(data)
    else:
        raise ValueError(f"unknown method {method!r}; use one of: {', '.join(METHODS)}")
    if data.first > 0:  # a reference pose: stands on the floor where the motion starts
        lift = PLANTAR_TISSUE if method == "footfall" else 0.0  # the paper's End Sites touch the floor
        result.translation[: data.first] = result.translation[data.first]
        result.translation[: data.first, 1] = data.ground + lift - data.points[: data.first, :, 1].min(axis=1)
        result.airborne[: data.first] = False
    return result


def mask_runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """[start, stop) of each run of True in a (frames,) mask."""
    edges = np.diff(np.concatenate(([0], mask.astype(np.int8), [0])))
    return list(zip(np.flatnonzero(edges == 1).tolist(), np.flatnonzero(edges == -1).tolist()))


# ----------------------------------------------------------------------------- paper


def _paper_pivots(heights: np.ndarray, first: int, tolerance: float = 0.01) -> np.ndarray:
    """Lowest point; with two down (within ``tolerance``), the one still lowest next frame."""
    pivots = np.argmin(heights, axis=1)
    lowest = heights.min(axis=1, keepdims=True)
    down = heights <= lowest + tolerance
    for i in np.flatnonzero(down.sum(axis=1) > 1):
        if i + 1 < len(heights):
            candidates = np.flatnonzero(down[i])
            pivots[i] = candidates[np.argmin(heights[i + 1, candidates])]
    return pivots


def _paper_pin(data: GroundingInput) -> GroundingResult:
    points, first = data.points, data.first
    n_frames = points.shape[0]
    heights = points[..., 1]
    pivots = _paper_pivots(heights, first)
    frames = np.arange(n_frames)
    translation = np.zeros((n_frames, 3))
    translation[:, 1] = data.ground - heights[frames, pivots]
    step = np.zeros((n_frames, 2))
    i = frames[first + 1:]
    step[i] = -(points[i, pivots[i]][:, [0, 2]] - points[i - 1, pivots[i]][:, [0, 2]])  # eq. 2
    translation[:, [0, 2]] = np.cumsum(step, axis=0)
    contact = np.zeros(heights.shape)
    contact[frames, pivots] = 1.0
    return GroundingResult(translation, contact, np.zeros(n_frames, bool), [], "paper-pin")


def _paper_inertia(data: GroundingInput) -> GroundingResult:
    """Section 4: take-off velocities kept, gravity per eq. 4, land when the body would enter the floor."""
    points, first, dt = data.points, data.first, data.frame_time
    n_frames = points.shape[0]
    heights = points[..., 1]
    pivots = _paper_pivots(heights, first)
    g_step = data.gravity * dt * dt  # velocity change per frame, metres per frame
    translation = np.zeros((n_frames, 3))
    airborne = np.zeros(n_frames, bool)
    contact = np.zeros(heights.shape)
    y = data.ground - heights[first, pivots[first]]
    x = np.zeros(2)
    v = 0.0
    h = np.zeros(2)
    c = 0
    v_k, h_k = 0.0, np.zeros(2)
    translation[first] = (x[0], y, x[1])
    contact[first, pivots[first]] = 1
    for i in range(first, n_frames - 1):
        if c == 0:
            v_k, h_k = v, h
        y_predicted = y + v_k - g_step * (c + 1)  # eq. 4
        if y_predicted + heights[i + 1].min() < data.ground:  # part of the body would enter the floor
            p = pivots[i + 1]
            y_next = data.ground - heights[i + 1, p]
            h = -(points[i + 1, p, [0, 2]] - points[i, p, [0, 2]])
            v = y_next - y
            y, x, c = y_next, x + h, 0
            contact[i + 1, p] = 1
        else:
            y, x, c = y_predicted, x + h_k, c + 1  # eqs. 4-6
            airborne[i + 1] = True
        translation[i + 1] = (x[0], y, x[1])
    return GroundingResult(translation, contact, airborne, mask_runs(airborne), "paper-inertia")


# ----------------------------------------------------------------------------- footfall


def despike(series: np.ndarray, threshold: float) -> np.ndarray:
    """Replace single-frame spikes (farther than ``threshold`` from the 3-frame median)."""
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


def _floor_span(dt: float) -> int:
    return max(2, int(round(0.05 / dt)))


def _takeoff_velocity(series: np.ndarray, k: int, dt: float, first: int) -> float:
    """Velocity at frame k from the frames up to k only (a straight line over ~50 ms): at
    take-off the velocity is continuous, and later frames already belong to the flight."""
    start = max(first, k - _floor_span(dt))
    if k - start < 2:
        return float((series[k] - series[max(first, k - 1)]) / dt) if k > first else 0.0
    t = (np.arange(start, k + 1) - k) * dt
    return float(_slope(t, series[start:k + 1]))


def _slope(t: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Least-squares slope of y (n, ...) against t (n,)."""
    centred = t - t.mean()
    return np.dot(centred, y) / np.dot(centred, centred)


def _floor_velocities(series: np.ndarray, dt: float) -> np.ndarray:
    """_takeoff_velocity for every frame with a full window (NaN before): one convolution
    with the least-squares slope weights."""
    span = _floor_span(dt)
    t = (np.arange(span + 1) - span) * dt
    centred = t - t.mean()
    weights = centred / np.dot(centred, centred)
    out = np.full(len(series), np.nan)
    if len(series) > span:
        out[span:] = np.convolve(series, weights[::-1], "valid")
    return out


LANDING_WEIGHT = 0.25
CUT_JUMP_HEIGHT = 0.05  # m: the smallest jump (take-off velocity^2 / 2g) told in a take cut in the air
LANDING_SEARCH_SECONDS = 0.1  # a flight's landing is searched from this long before the first guess
MIN_STANCE_SECONDS = 0.12  # human ground contacts between flights last longer (sprinters': ~0.09 s)


def _landing_velocities(series: np.ndarray, dt: float) -> np.ndarray:
    """Velocity at each frame from that frame and the next ~25 ms (the motion after a landing);
    the last frames, with no full window, take the last full one."""
    span = max(2, int(round(0.025 / dt)))
    t = np.arange(span + 1) * dt
    centred = t - t.mean()
    weights = centred / np.dot(centred, centred)
    out = np.empty(len(series))
    if len(series) <= span:
        out[:] = 0.0
        return out
    out[: len(series) - span] = np.convolve(series, weights[::-1], "valid")
    out[len(series) - span:] = out[len(series) - span - 1]
    return out


def _impact_frames(dt: float) -> int:
    """Frames of a touch-down's impact (~40 ms, at least 3): no stance is shorter, and the
    supported motion kinks over them."""
    return max(3, int(round(0.04 / dt)))


def _near_flights(n_frames: int, flights: list[tuple[int, int]], margin: int) -> np.ndarray:
    """(F,) True on the frames of each flight [k, n] and ``margin`` frames either side."""
    near = np.zeros(n_frames, bool)
    for k, n in flights:
        near[max(0, k - margin):n + margin + 1] = True
    return near


def _first_landing(com_glued: np.ndarray, k: int, v: float, dt: float, gravity: float):
    """First frame after k where the parabola from (k, v) meets the supported height, and the
    largest lift before it; (None, lift) when it never does."""
    if _speedups is not None and com_glued.dtype == np.float64 and com_glued.flags.c_contiguous:
        landed, lift = _speedups.first_landing(com_glued, int(k), float(v), float(dt), float(gravity))
        return (None if landed < 0 else landed), lift
    n_frames = len(com_glued)
    horizon = max(8, int(round(2.0 / dt)))
    lift, start = 0.0, k + 1
    while start < n_frames:
        stop = min(n_frames, start + horizon)
        t = (np.arange(start, stop) - k) * dt
        gap = com_glued[k] + v * t - 0.5 * gravity * t * t - com_glued[start:stop]
        landed = np.flatnonzero(gap <= 0)
        if landed.size:
            if landed[0]:
                lift = max(lift, float(gap[:landed[0]].max()))
            return start + int(landed[0]), lift
        lift = max(lift, float(gap.max()))
        start = stop
    return None, lift


def ballistic_flights(com_glued: np.ndarray, dt: float, gravity: float, first: int = 0,
                      tolerance: float = JITTER, min_lift: float = 0.01,
                      start: int | None = None, unlanded: list | None = None) -> list[tuple[int, int]]:
    """Flights as [k, n): k the last frame on the floor, n the first frame back on it.

    The supported centre of mass ``com_glued`` (the height with the lowest contact on the
    floor) is physical while it does not fall faster than gravity. Take-off is the first
    frame after which it would (its next height is below the ballistic continuation by more
    than ``tolerance``, the capture's jitter); the body then keeps its take-off velocity
    (continuous: there is no impulse at take-off) under gravity until that parabola meets
    the supported height again, the landing (where an impact may change the velocity).
    Lifts below ``min_lift`` are jitter, not flights. The search begins at ``start`` (default
    ``first + 2``), the stance from ``first``. A take-off whose parabola stays above the
    supported height to the clip's end (a take cut in the air) is not a flight here; with
    ``unlanded`` (a list) its (take-off frame, velocity) is appended there."""
    n_frames = len(com_glued)
    flights = []
    span = _floor_span(dt)
    g_step = 0.5 * gravity * dt * dt
    full = _floor_velocities(com_glued, dt)
    breaks = np.zeros(n_frames, bool)  # where the glued path falls off its own continuation
    breaks[:-1] = com_glued[1:] < com_glued[:-1] + full[:-1] * dt - g_step - tolerance
    candidates = np.flatnonzero(breaks)
    k = first + 2 if start is None else start
    on_floor_since = first  # velocities come from frames on the floor only
    while k < n_frames - 2:
        if k - span >= on_floor_since:  # a full window on the floor: jump to the next break
            at = int(np.searchsorted(candidates, k))
            if at == len(candidates) or candidates[at] >= n_frames - 2:
                break
            k = int(candidates[at])
            v = float(full[k])
        else:
            v = _takeoff_velocity(com_glued, k, dt, on_floor_since)
            if com_glued[k + 1] >= com_glued[k] + v * dt - g_step - tolerance:
                k += 1
                continue
        landing, lift = _first_landing(com_glued, k, v, dt, gravity)
        if landing is None:  # airborne to the end of the clip
            if unlanded is not None and lift >= min_lift and n_frames - 1 - k >= 2:
                unlanded.append((k, v))
            break
        if lift >= min_lift and landing - k >= 2:
            flights.append((k, landing))
            on_floor_since = landing
            k = landing + _impact_frames(dt)
        else:
            k += 1
    return flights


def refine_flight(com_glued: np.ndarray, k: int, n: int, dt: float, gravity: float, first: int,
                  earliest: int, latest: int, tolerance: float = JITTER,
                  floor_velocity: np.ndarray | None = None,
                  landing_velocity: np.ndarray | None = None, min_landing: int = 0,
                  fall_loss: np.ndarray | None = None) -> tuple[int, int, float]:
    """Take-off and landing frames near (k, n) for which the parabola through both contact
    ends keeps the feet above the floor in between and joins the supported motion without a
    jump in velocity at either end: legs are compliant, so the centre of mass neither leaves
    nor meets the floor with an impulse. Returns (k, n, summed velocity mismatch, m/s)."""
    span = _impact_frames(dt)
    if floor_velocity is None:
        floor_velocity = _floor_velocities(com_glued, dt)
    if landing_velocity is None:
        landing_velocity = _landing_velocities(com_glued, dt)
    takeoffs = np.arange(max(earliest, k - span), min(k + 2 * span, n - 2) + 1)
    reach = min(latest, n + max(3 * span, (n - k) // 2))
    # the first guess lands where the parabola from the take-off velocity meets the supported
    # height; a push-off biases that velocity up (the toe's joint centre sinks ~1.5 cm in the
    # last frames as the foot turns over the ball: ~0.3 m/s), and the landing with it by up to
    # ~60 ms, so landings from LANDING_SEARCH_SECONDS before the guess are searched too
    early = max(span, int(round(LANDING_SEARCH_SECONDS / dt)))
    lowest = np.maximum(np.maximum(takeoffs + 3, n - early), min_landing)
    if takeoffs.size == 0 or reach < lowest.min():
        return (k, n, np.inf)
    v_takeoff = floor_velocity[takeoffs]
    # a take-off later than a frame where the supported COM fell faster than gravity would leave
    # that fall as stance, which the floor cannot do (it pushes, never pulls): each such frame
    # costs the velocity it lost beyond free fall (m/s, the unit of the mismatch), summed
    if fall_loss is None:
        fall_loss = _fall_losses(com_glued, floor_velocity, dt, gravity, tolerance)
    late = _late_costs(fall_loss, int(takeoffs[0]), int(takeoffs[-1]))
    if takeoffs[0] - _floor_span(dt) < first:  # no full window on the floor before the clip's start
        for index in np.flatnonzero(takeoffs - _floor_span(dt) < first):
            v_takeoff[index] = _takeoff_velocity(com_glued, int(takeoffs[index]), dt, first)
    if _speedups is not None and com_glued.dtype == np.float64 and landing_velocity.dtype == np.float64:
        k2, n2, error = _speedups.refine_search(np.ascontiguousarray(com_glued), int(takeoffs[0]),
                                                int(takeoffs[-1]), lowest.astype(np.int64), int(reach),
                                                np.ascontiguousarray(v_takeoff),
                                                np.ascontiguousarray(landing_velocity), late, float(dt),
                                                float(gravity), float(tolerance), float(LANDING_WEIGHT))
        return (k2, n2, error) if k2 >= 0 else (k, n, np.inf)
    grid = np.arange(lowest.min(), reach + 1)
    rows, columns = np.nonzero(grid[None, :] >= lowest[:, None])
    k2s, n2s = takeoffs[rows], grid[columns]  # every (take-off, landing) pair, take-off-major
    v_floor = v_takeoff[rows]
    durations = (n2s - k2s) * dt
    v0 = (com_glued[n2s] - com_glued[k2s]) / durations + 0.5 * gravity * durations
    v_landing = v0 - gravity * durations
    # the landing side counts a quarter: the ~25 ms after a touch-down already decelerate, which
    # biases that velocity (weights 1, 0.5, 0.25 measured on the shared clips: README "Accuracy")
    errors = np.abs(v0 - v_floor) + LANDING_WEIGHT * np.abs(v_landing - landing_velocity[n2s]) + late[rows]
    best = (k, n, np.inf)
    for index in np.lexsort((n2s, k2s, errors)):  # least error first; ties: earlier take-off, landing
        k2, n2 = int(k2s[index]), int(n2s[index])
        t = np.arange(n2 - k2 + 1) * dt
        path = com_glued[k2] + v0[index] * t - 0.5 * gravity * t * t
        if np.min(path - com_glued[k2:n2 + 1]) >= -tolerance:
            best = (k2, n2, float(errors[index]))
            break
    return best


def _fall_losses(com_glued: np.ndarray, floor_velocity: np.ndarray, dt: float, gravity: float,
                 tolerance: float) -> np.ndarray:
    """(F,) per frame i, the velocity (m/s) the supported COM loses from i to i+1 beyond free
    fall, within ``tolerance`` (0 where it does not, for the last frame, and where there is no
    floor velocity yet)."""
    # the floor velocity is a trailing slope: under free fall it is the velocity half its window
    # back, higher by g * span * dt / 2; without that, free fall itself would cost
    velocity = floor_velocity[:-1] - 0.5 * gravity * _floor_span(dt) * dt
    fall = com_glued[:-1] + velocity * dt - 0.5 * gravity * dt * dt - tolerance - com_glued[1:]
    out = np.zeros(len(com_glued))
    out[:-1] = np.where(fall > 0.0, fall / dt, 0.0)
    return out


def _late_costs(fall_loss: np.ndarray, start: int, stop: int) -> np.ndarray:
    """Per take-off candidate start..stop, the summed fall losses from ``start`` up to it: what
    a take-off that late would leave in the stance."""
    out = np.zeros(stop - start + 1)
    out[1:] = np.cumsum(fall_loss[start:stop])
    return out


def _support_lever(points: np.ndarray, heights: np.ndarray, com: np.ndarray) -> np.ndarray:
    """(F, 2) horizontal offset of the centre of mass from each frame's lowest pad (the support)."""
    lowest = np.argmin(heights, axis=1)
    return com[:, [0, 2]] - points[np.arange(len(points)), lowest][:, [0, 2]]


def _planted_touch_down(pad_velocity: np.ndarray, k: int, n: int, k_next: int, dt: float, first: int) -> bool:
    """Whether the touch-down [n, k_next] after the flight [k, n] shows a planted foot: its lowest
    pad stands still in the world while the body moves. The body's velocity is the one it took
    off with (the lowest pad's motion against the centre of mass over ~0.1 s before take-off,
    reversed); the pad is planted when its world speed through the touch-down is under half of
    that. A body moving too slowly to tell (a jump in place) gives no evidence: False.
    ``pad_velocity``: (F-1, 2) the lowest pad's velocity relative to the COM, per transition."""
    start = max(first, k - max(2, int(round(0.1 / dt))))
    if k - start < 1 or k_next - n < 1:
        return False
    window = np.sort(pad_velocity[start:k], axis=0)  # the median, as np.median, without its overhead
    middle = len(window) // 2
    body = -(window[middle] if len(window) % 2 else 0.5 * (window[middle - 1] + window[middle]))
    world = body + pad_velocity[n:k_next].mean(axis=0)
    return math.hypot(world[0], world[1]) < 0.5 * math.hypot(body[0], body[1])


def _refine_across(refine, flights: list, index: int, earliest: int, latest: int, beyond: int,
                   n_frames: int, may_be_false: bool = True, fall_after=None) -> tuple[int, int, float]:
    """refine_flight (as ``refine(k, n, earliest, latest)``) for flight ``index`` when the
    touch-down after it is brief: the landing is searched near that touch-down and near the next
    take-off, and the explanation with the least total velocity mismatch wins, counting the next
    flight's own mismatch (its landing searched up to ``beyond``) while it remains;
    ``fall_after(k2, n2, stop)``, when given, prices a landing inside the next flight, whose
    remainder becomes stance."""
    k, n = flights[index]
    k_next, n_next = flights[index + 1]
    best, best_total = (k, n, np.inf), np.inf
    options = ((n, 0), (k_next, k_next)) if may_be_false else ((n, 0),)
    for centre, min_landing in options:  # touch-down real, or false: land past it
        k2, n2, mismatch = refine(k, centre, earliest, latest, min_landing)
        if not mismatch < best_total - 1e-12:
            continue  # (infinite, or cannot win whatever the next flight costs)
        total = mismatch
        if n2 < k_next:  # the next flight remains
            after = refine(k_next, n_next, n2 + 1, beyond)[2]
            total += after if np.isfinite(after) else 0.0
        elif fall_after is not None and n2 + 1 < n_next:  # the rest of the next flight is now stance
            total += fall_after(k2, n2, n_next)
        if total < best_total - 1e-12:
            best, best_total = (k2, n2, mismatch), total
    return best


def _fall_after_landing(com_glued: np.ndarray, k: int, n: int, stop: int, dt: float, gravity: float,
                        tolerance: float = JITTER) -> float:
    """The velocity (m/s) the supported COM would lose beyond free fall over n..stop after the
    flight (k, n) lands: supported, it can fall no faster than the landing's own parabola
    continued. A depth d below it after t seconds is 2 d / t of velocity lost (at a steady
    excess acceleration); the largest over the span, 0 if it never goes below."""
    duration = (n - k) * dt
    v_landing = (com_glued[n] - com_glued[k]) / duration - 0.5 * gravity * duration
    t = np.arange(1, stop - n + 1) * dt
    below = com_glued[n] + v_landing * t - 0.5 * gravity * t * t - tolerance - com_glued[n + 1:stop + 1]
    return float(max(0.0, np.max(2.0 * below / t))) if len(t) else 0.0


def _flight_heights(com_glued: np.ndarray, k: int, n: int, dt: float, gravity: float) -> np.ndarray:
    """The COM height over k..n: the parabola under gravity through both contact ends."""
    duration = (n - k) * dt
    v0 = (com_glued[n] - com_glued[k]) / duration + 0.5 * gravity * duration
    t = np.arange(n - k + 1) * dt
    return com_glued[k] + v0 * t - 0.5 * gravity * t * t


ANKLE_RADII = np.arange(0.0, 0.0801, 0.005)
PLANTAR_TISSUE = 0.015  # m of soft tissue under the foot's joints: they roll on it, and it is what meets the floor
_CALIBRATION_FRAMES = 24000


HEEL_FROM_FALLS = "from the supported body's falls"
HEEL_FLAT_SOLE = "the sole laid flat in stance (no heel pad changed the supported body's falls)"
HEEL_REST_POSE = "the rest pose's (no heel pad changed the supported body's falls, and the heel never settles)"


def calibrate_feet(points: np.ndarray, com_y: np.ndarray, kinds, dt: float, gravity: float, first: int,
                   start: np.ndarray, stance: np.ndarray | None = None, how: list | None = None,
                   feet=None) -> np.ndarray:
    """The foot's contact geometry: the radius of the pad below each contact joint.

    Joint centres sit above the floor by different amounts (heel pad under the ankle, ball
    under the toe joint); a skeleton's rest pose does not say how much when loaded. With the
    wrong geometry the supported body bobs as contact rolls from heel to ball to toe, faster
    than gravity allows. The heel pad chosen leaves the least physically impossible motion:
    the smallest total of (smoothed) downward acceleration of the supported centre of mass
    beyond g, counted over the ``stance`` frames (flights break the rule whatever the feet).
    A grid search, shared by both feet, from ``start`` (the rest-pose radii); the toe joints
    keep their rest-pose radii (freeing them too overfits: measured in README "Accuracy").
    ``how``, when given, gets one of HEEL_FROM_FALLS, HEEL_FLAT_SOLE, HEEL_REST_POSE appended;
    ``feet``: per point, its foot (the flat-sole heel needs it)."""
    radii = np.asarray(start, float).copy()
    ankles = [k for k, x in enumerate(kinds or ()) if x == "ankle"]
    if not ankles:
        return radii
    frames = slice(first, None)
    heights, com = points[frames, :, 1], com_y[frames]
    counted = np.ones(len(heights), bool) if stance is None else stance[frames].copy()
    if len(heights) > _CALIBRATION_FRAMES:  # the middle of a long take is enough
        middle = slice((len(heights) - _CALIBRATION_FRAMES) // 2, (len(heights) + _CALIBRATION_FRAMES) // 2)
        heights, com, counted = heights[middle], com[middle], counted[middle]
    counted = counted[1:-1]
    limit = -gravity * dt * dt
    others = [k for k in range(len(radii)) if k not in ankles]
    lowest_other = (heights[:, others] - radii[others]).min(axis=1) if others else np.full(len(heights), np.inf)
    lowest_ankle = heights[:, ankles].min(axis=1)  # the ankles share one radius

    def impossible(lowest_ankle_pad: np.ndarray) -> float:
        glued = com - np.minimum(lowest_ankle_pad, lowest_other)
        second = np.diff(_smoothed(glued, dt, 0), n=2)
        return float(np.maximum(limit - second, 0.0)[counted].sum())

    best_radius = None  # None: keep the rest-pose radii (which may differ between the feet)
    best_cost = impossible((heights[:, ankles] - radii[ankles]).min(axis=1))
    evidence = False
    for radius in ANKLE_RADII:
        cost = impossible(lowest_ankle - radius)
        evidence |= abs(cost - best_cost) > 1e-12
        if cost < best_cost - 1e-12:
            best_radius, best_cost = radius, cost
    if not evidence and feet is not None:
        # no radius changes the falls: the toes alone can carry the body within gravity, whatever the heel
        # (an ankle joint 9.5-10.5 cm over the floor, as in Bandai Namco's captures). The sole is
        # then taken as flat in flat-foot stance, where the heel meets the floor with the toes,
        # unless that adds falls beyond gravity
        flat = _flat_sole_radius(points[frames], radii, kinds, feet)
        if flat is not None and impossible(lowest_ankle - flat) <= best_cost + 1e-12:
            best_radius = flat
    radii = radii.copy()
    if best_radius is not None:
        radii[ankles] = best_radius
    if how is not None:
        how.append(HEEL_FROM_FALLS if evidence else HEEL_FLAT_SOLE if best_radius is not None else HEEL_REST_POSE)
    return radii


FLAT_SOLE_SPREAD = 0.015  # m: a foot in flat-foot stance holds its heel this near its flattest height


def _flat_sole_radius(points: np.ndarray, radii: np.ndarray, kinds, feet) -> float | None:
    """The heel pad that makes each foot's sole flat where its toes carry the body: over the
    frames whose lowest pad is a toe's, the 5th percentile of its ankle's height above that pad's
    bottom (the flattest frames; heel-off only raises it). None without a flat-foot plateau: when
    the median lies more than FLAT_SOLE_SPREAD above it, the heel never settles (a forefoot
    runner's: in the jittered CMU runs the flat-sole heel went 8.9 -> 13.6 % at 60 fps)."""
    ankle_of_foot = {feet[k]: k for k, x in enumerate(kinds) if x == "ankle" and feet[k] >= 0}
    ankle_of = {k: ankle_of_foot[feet[k]] for k, x in enumerate(kinds)
                if x in ("toe", "toe tip") and feet[k] in ankle_of_foot}
    toes = list(ankle_of)
    if not toes:
        return None
    pads = points[..., 1] - radii
    lowest = pads.argmin(axis=1)
    rows = np.flatnonzero(np.isin(lowest, toes))
    if len(rows) < 10:
        return None
    carrying = lowest[rows]
    heel_above = points[rows, [ankle_of[int(k)] for k in carrying], 1] - pads[rows, carrying]
    flattest, typical = np.percentile(heel_above, [5, 50])
    if typical - flattest > FLAT_SOLE_SPREAD:
        return None
    return max(0.0, float(flattest))


def contact_displacements(points: np.ndarray, rotations: list | None, radii: np.ndarray) -> np.ndarray:
    """(frames-1, points, 3) body-relative motion of the material point at the bottom of each
    sphere: a sphere that rolls without slipping moves its centre by r * rotation, which a pinned
    joint centre misses (the heel-to-toe roll of a foot). ``rotations``: per point, its joint's
    (frames, 3, 3) world rotation."""
    delta = np.diff(points, axis=0)
    if rotations is None or not np.any(radii):
        return delta
    # the pad's bottom, -r * up at frame i, carried rigidly to frame i+1: R(i+1) R(i)^T (-r up).
    # Only the up column of R(i+1) R(i)^T is needed: sum_j R(i+1)[:, j] R(i)[1, j].
    for k, rotation in enumerate(rotations):
        after, before = rotation[1:], rotation[:-1]
        carried = after[:, :, 0] * before[:, 1, 0][:, None]
        carried += after[:, :, 1] * before[:, 1, 1][:, None]
        carried += after[:, :, 2] * before[:, 1, 2][:, None]
        carried *= -radii[k]
        delta[:, k] += carried
        delta[:, k, 1] += radii[k]
    return delta


COM_PRIOR_SECONDS = 0.2  # the centre of mass keeps its horizontal velocity over ~0.2 s (a quarter stride)


def _pinning_steps(delta3: np.ndarray, above_floor: np.ndarray, dt: float, com_steps: np.ndarray | None = None,
                   height_scale: float = 0.02, speed_scale: float = 0.15, iterations: int = 3,
                   gravity: float = GRAVITY):
    """Per frame transition (i-1 -> i), the horizontal body step that keeps planted points still.

    Soft weights: a point counts by how near the floor it is (both frames) and, robustly,
    by how well it agrees with the consensus step (points sliding against it count less).
    With ``com_steps`` (F-1, 2), the body-relative motion of the centre of mass, a second pass
    starts the robust weights from the running median of the first pass's world COM velocity
    (over COM_PRIOR_SECONDS) instead of from the frame's own consensus: the body cannot change
    speed within a few frames, so a foot that touches down while still moving fast (a skimming
    heel strike) does not take the support from the foot that is planted; the median counts
    supported transitions only, and a step that would leave it by more than friction allows
    keeps it. Between the two, a forward and a backward sweep start each frame from its
    neighbour's step (_sequential_steps)."""
    delta = delta3[..., [0, 2]]  # (F-1, K, 2) body-relative motion of the contact points
    low = np.maximum(above_floor[1:], above_floor[:-1])
    weight = np.exp(-0.5 * (np.maximum(low, 0.0) / height_scale) ** 2) + 1e-12
    step = -(weight[..., None] * delta).sum(axis=1) / weight.sum(axis=1, keepdims=True)

    along, across = delta[..., 0], delta[..., 1]
    planar = (np.ascontiguousarray(along), np.ascontiguousarray(across), np.ascontiguousarray(weight))  # for the C twins

    def refine(step):
        if _speedups is not None:  # the same doubles, without numpy's passes over (frames, points) arrays
            out, robust = np.empty((len(step), 2)), np.empty(weight.shape)
            _speedups.pinning_steps(*planar, weight.shape[1], np.ascontiguousarray(step, dtype=np.float64), 0.0, 0.0, 0,
                                    float(dt), float(speed_scale), int(iterations), out, robust)
            return out, robust
        for _ in range(iterations):  # world speed of each point, squared, in units of speed_scale
            x = along + step[:, 0:1]
            z = across + step[:, 1:2]
            x *= x
            z *= z
            x += z
            slide = np.sqrt(x, out=x)
            slide /= dt
            slide /= speed_scale
            slide *= slide
            slide += 1.0
            robust = weight / slide
            step = -_sum_over_points(robust[..., None] * delta) / _sum_over_points(robust)[:, None]
        return step, robust

    step, robust = refine(step)
    # the body's velocity is continuous: each frame's robust weights may start from the step of
    # the frame before (forwards) or after (backwards) instead of from its own height-weighted
    # mean, which a foot with three low points outvotes a foot with one (a fast foot landing
    # beside the planted heel). Where both directions agree, that step holds.
    if len(step) > 1:
        forward = _sequential_steps(*planar, step[0], dt, speed_scale, iterations, reverse=False)
        backward = _sequential_steps(*planar, step[-1], dt, speed_scale, iterations, reverse=True)
        agree = np.hypot(*(forward - backward).T) < 0.5 * speed_scale * dt
        step, robust = refine(np.where(agree[:, None], forward, step))
        del forward, backward
    window = int(round(COM_PRIOR_SECONDS / dt)) | 1
    if com_steps is not None and window >= 3 and len(step) > window:
        world_com = step + com_steps
        stride = max(1, window // 6)  # the median every few frames, linear between: it varies slowly
        # the running median of the world COM velocity over supported transitions (a pad within
        # height_scale of the floor in both frames): in flight the pinning follows nothing. Where
        # under half of the window is supported (a brief touch-down between two flights, whose
        # pads may all slide), the nearest `window` supported transitions, before and after
        supported = low.min(axis=1) < height_scale
        windows = np.lib.stride_tricks.sliding_window_view(world_com, window, axis=0)[::stride]
        in_window = np.lib.stride_tricks.sliding_window_view(supported, window)[::stride]
        counts = in_window.sum(axis=-1)
        middle = np.median(windows, axis=-1)
        centres = window // 2 + stride * np.arange(len(middle))
        partial = (2 * counts >= window) & (counts < window)
        if partial.any():  # the median of the supported values alone: the others sort last
            part = np.sort(np.where(in_window[partial][:, None, :], windows[partial], np.inf), axis=-1)
            n = counts[partial][:, None, None]
            middle[partial] = 0.5 * (np.take_along_axis(part, (n - 1) // 2, axis=-1)
                                     + np.take_along_axis(part, n // 2, axis=-1))[..., 0]
        sparse = 2 * counts < window
        indices = np.flatnonzero(supported)
        if sparse.any() and len(indices) >= window:
            # the median of each run of `window` consecutive supported transitions sits at its
            # middle one; the sparse centres interpolate between the two runs around them, so
            # only those runs are taken
            at = indices[window // 2:len(indices) - window + window // 2 + 1]
            after = np.searchsorted(at, centres[sparse])
            runs = np.unique(np.clip(np.concatenate([after - 1, after]), 0, len(at) - 1))
            nearest = np.median(world_com[indices[runs[:, None] + np.arange(window)]], axis=1)
            for axis in range(2):
                middle[sparse, axis] = np.interp(centres[sparse], at[runs], nearest[:, axis])
        frames = np.arange(len(world_com))
        smooth = np.column_stack([np.interp(frames, centres, middle[:, axis]) for axis in range(2)])
        prior = smooth - com_steps
        step, robust = refine(prior)
        # friction bounds the ground's horizontal push to about the body's weight: within half the
        # window the COM cannot leave that median by more than g * window / 2 (~1 m/s), plus
        # three sigmas of the solution's own frame-to-frame noise (jittery input deviates by noise
        # alone). A step beyond it follows a point that slides (a toe rolling off, or skimming
        # the floor as it leaves), not the support: there the body keeps the median velocity
        noise = frame_noise(np.cumsum(step + com_steps, axis=0))
        wild = np.hypot(*(step - prior).T) > gravity * COM_PRIOR_SECONDS / 2 * dt + 3.0 * np.sqrt(2.0) * noise
        if wild.any():
            step[wild] = prior[wild]
            x = along[wild] + prior[wild, 0:1]
            z = across[wild] + prior[wild, 1:2]
            robust[wild] = weight[wild] / (1.0 + (np.hypot(x, z) / dt / speed_scale) ** 2)
    return step, robust


TOE_HOLD_HEIGHT = 0.05  # m: a toe pad this near the floor may be planted (in flat-foot stance the calibrated
# heel pad carries the body, and the toe pads stand up to ~4 cm over the floor in that geometry) ...
TOE_HOLD_SPEED = 0.5  # m/s: ... when the pinned solution moves it this slowly (a swinging toe moves 2-5 m/s)


def hold_planted_toes(step: np.ndarray, delta: np.ndarray, above_floor: np.ndarray, toes: np.ndarray, dt: float,
                      iterations: int = 40) -> tuple[np.ndarray, np.ndarray]:
    """(F-1, 2) pinning steps with the planted toes held still, and the (F-1,) mask of the
    transitions changed. ``delta``: (F-1, K, 2) body-relative horizontal motion of the joint
    centres; ``above_floor``: (F, K) their pads' height over the floor; ``toes``: (K,) which
    points are toe joints or toe tips. A toe is planted in a transition when its pad is within
    TOE_HOLD_HEIGHT of the floor in both frames and ``step`` moves it under TOE_HOLD_SPEED; the
    step is then the one that slides the planted toes least in sum, their geometric median
    (Weiszfeld's iteration from ``step``): one toe is held exactly, two on one line anywhere
    between. The joint centres are held, not their pads' bottoms: what the eye sees slide."""
    low = np.maximum(above_floor[1:], above_floor[:-1]) < TOE_HOLD_HEIGHT
    speed = np.hypot(delta[..., 0] + step[:, None, 0], delta[..., 1] + step[:, None, 1]) / dt
    planted = low & (speed < TOE_HOLD_SPEED) & toes[None, :]
    held = planted.any(axis=1)
    if not held.any():
        return step, held
    targets, weight = -delta[held], planted[held].astype(float)  # the step that holds each toe still
    current = step[held].copy()
    for _ in range(iterations):
        distance = np.hypot(*(targets - current[:, None, :]).transpose(2, 0, 1))
        inverse = weight / np.maximum(distance, 1e-9)
        current = (targets * inverse[..., None]).sum(axis=1) / inverse.sum(axis=1)[:, None]
    out = step.copy()
    out[held] = current
    return out, held


def _sum_over_points(values: np.ndarray) -> np.ndarray:
    """The sum over axis 1 (the points), from 0 and in order: the C twins' order (numpy's own
    reduction order changes at 8 points and between versions)."""
    total = np.zeros(values.shape[:1] + values.shape[2:])
    for k in range(values.shape[1]):
        total += values[:, k]
    return total


_NONE = np.empty(0)  # an empty buffer: the C pinning_steps' "not given"


def _sequential_steps(along: np.ndarray, across: np.ndarray, weight: np.ndarray, start: np.ndarray, dt: float,
                      speed_scale: float, iterations: int, reverse: bool) -> np.ndarray:
    """(F-1, 2) the robust pinning step of each transition (along, across: (F-1, K) C-contiguous
    body-relative motion of the points in x and z; weight: their height weights), frame by
    frame, each started from the previous frame's (the next one's with ``reverse``); ``start``
    for the first."""
    out = np.empty((len(along), 2))
    if _speedups is not None:
        _speedups.pinning_steps(along, across, weight, along.shape[1], _NONE, float(start[0]), float(start[1]),
                                int(reverse), float(dt), float(speed_scale), int(iterations), out, _NONE)
        return out
    cur_x, cur_z = float(start[0]), float(start[1])
    frames = range(len(along) - 1, -1, -1) if reverse else range(len(along))
    for i in frames:  # the same operations in the same order as the C loop
        a, c, w = along[i].tolist(), across[i].tolist(), weight[i].tolist()
        for _ in range(iterations):
            sum_x = sum_z = total = 0.0
            for x0, z0, w0 in zip(a, c, w):
                x, z = x0 + cur_x, z0 + cur_z
                slide = math.sqrt(x * x + z * z) / dt / speed_scale
                robust = w0 / (1.0 + slide * slide)
                sum_x += robust * x0
                sum_z += robust * z0
                total += robust
            cur_x, cur_z = -sum_x / total, -sum_z / total
        out[i] = (cur_x, cur_z)
    return out


def _footfall(data: GroundingInput) -> GroundingResult:
    dt, g, first = data.frame_time, data.gravity, data.first
    # single-frame spikes are found in the points' offsets from the centre of mass: those do not
    # depend on which joint carries the translation (a floor root's body-relative COM rises and
    # falls with the hips, and a 3-frame median read a 30 fps leap's turn as a spike)
    com = data.com
    points = despike(data.points - com[:, None, :], 0.03) + com[:, None, :]
    if data.smooth is None:  # inferred: the input jitters beyond what motion explains, or not
        noise = jitters(com, dt, g, first)
        smoothed = "jitter" if noise is not None else None
    else:
        noise, smoothed = None, ("given" if data.smooth else None)
    if smoothed:  # jitter beyond what motion explains (pose estimation), or asked: filter it first
        points, com = low_pass(points, dt, first), low_pass(com, dt, first)
    n_frames = points.shape[0]
    radii = np.zeros(points.shape[1]) if data.radii is None else np.asarray(data.radii, float)
    rest_radii = radii
    stance = None
    margin = _impact_frames(dt)
    heel_how: list = []
    for _ in range(2):  # calibrate the feet on stance frames, find the flights, again
        radii = calibrate_feet(points, com[:, 1], data.point_kinds, dt, g, first, rest_radii, stance, heel_how,
                               data.point_feet)
        # the bottom of each contact pad: joint centres sit inside the foot, so the floor meets the
        # tissue below them (CMU's captures hold their lowest joint centre 2-5 cm over their floor)
        heights = points[..., 1] - radii - PLANTAR_TISSUE
        glued_y = data.ground - heights.min(axis=1)
        com_glued = com[:, 1] + glued_y
        unlanded: list = []
        flights = ballistic_flights(com_glued, dt, g, first, unlanded=unlanded)
        stance = ~_near_flights(n_frames, flights, margin)
    refined = []
    shortest_stance = max(margin, int(round(MIN_STANCE_SECONDS / dt)))
    floor_velocity = _floor_velocities(com_glued, dt)
    landing_velocity = _landing_velocities(com_glued, dt)
    fall_loss = _fall_losses(com_glued, floor_velocity, dt, g, JITTER)
    solved = {}
    lever = _support_lever(points, heights, com)
    pad_velocity = -np.diff(lever, axis=0) / dt  # the support's velocity relative to the COM

    def refine(k: int, n: int, earliest: int, latest: int, min_landing: int = 0) -> tuple[int, int, float]:
        key = (k, n, earliest, latest, min_landing)  # a brief touch-down asks for the next flight twice
        if key not in solved:
            solved[key] = refine_flight(com_glued, k, n, dt, g, first, earliest, latest,
                                        floor_velocity=floor_velocity, landing_velocity=landing_velocity,
                                        fall_loss=fall_loss,
                                        min_landing=min_landing)
        return solved[key]

    def fall_after(k: int, n: int, stop: int) -> float:
        return _fall_after_landing(com_glued, k, n, stop, dt, g)

    def flight_bounds(i: int) -> tuple[bool, int]:
        """Whether flight i's touch-down is brief, and the latest landing searched for it."""
        if i + 1 >= len(flights):
            return False, n_frames - 1
        brief = (flights[i + 1][0] - flights[i][1] - 1) * dt < MIN_STANCE_SECONDS
        return brief, (flights[i + 1][1] if brief else flights[i + 1][0]) - 1

    index = 0
    while index < len(flights):
        k, n = flights[index]
        earliest = refined[-1][1] + 1 if refined else first
        # a touch-down too brief to be a support phase may be a false one, with the feet reaching
        # down mid-flight: the landing may then move past it. Brief: under MIN_STANCE_SECONDS, less
        # a frame (at 24 fps a landing found a frame early left 3 frames of stance, 0.125 s, and
        # the squat after it read as a second flight)
        brief, latest = flight_bounds(index)
        if brief:  # land near this touch-down, or near the next take-off (the touch-down was false)
            planted = _planted_touch_down(pad_velocity, k, n, flights[index + 1][0], dt, first)
            k2, n2, mismatch = _refine_across(refine, flights, index, earliest, latest, flight_bounds(index + 1)[1],
                                              n_frames, may_be_false=not planted, fall_after=fall_after)
        else:
            k2, n2, mismatch = refine(k, n, earliest, latest)
        refined.append((k2, n2) if np.isfinite(mismatch) else (k, n))
        index += 1
        landing = refined[-1][1]
        while index < len(flights) and flights[index][0] <= landing:
            if flights[index][1] > landing + shortest_stance:
                # a take-off found inside the refined flight, landing well after it: that search
                # ran on a "stance" that was in the air. Search again from the refined landing,
                # after the shortest stance (the impact's first frames would read as falls)
                stop = flights[index + 1][0] if index + 1 < len(flights) else n_frames
                again = ballistic_flights(com_glued[landing:stop], dt, g, first=0, start=shortest_stance)
                flights[index:index + 1] = [(landing + a, landing + b) for a, b in again]
                continue
            index += 1  # swallowed by the flight just refined
    flights = refined
    # the integrated horizontal deceleration while supported: the ground's force runs from the
    # support to the COM, so a_h = (g + a_v) (COM - support)_h / COM height
    braking = np.cumsum(_pendulum_acceleration(lever, com_glued - data.ground, dt, g, first), axis=0) * dt
    del lever, pad_velocity
    y = glued_y.copy()
    airborne = np.zeros(n_frames, bool)
    for k, n in flights:  # the parabola through both contact ends: no pop at landing
        com_y = _flight_heights(com_glued, k, n, dt, g)
        y[k:n + 1] = np.maximum(com_y - com[k:n + 1, 1], glued_y[k:n + 1])
        airborne[k + 1:n] = True
    # a take cut in the air: after its last landing the body takes off and does not come down
    # before the clip ends, still above its take-off height (a parabola back below it with no
    # landing found is a supported body read wrong), on a jump at least CUT_JUMP_HEIGHT high
    # (with no landing to tell, a smaller hop is a foot point dipping and rising: CMU 01_08's
    # last 75 ms). It keeps its take-off velocity under gravity to the end, the feet kept above
    # the floor
    cut_in_air = False
    if unlanded and unlanded[0][0] > (flights[-1][1] + margin if flights else first):
        k, v_up = unlanded[0]
        t = np.arange(n_frames - k) * dt
        com_y = com_glued[k] + v_up * t - 0.5 * g * t * t
        cut_in_air = bool(com_y[-1] > com_glued[k]) and v_up * v_up / (2.0 * g) >= CUT_JUMP_HEIGHT
    if cut_in_air:
        y[k:] = np.maximum(com_y - com[k:, 1], glued_y[k:])
        airborne[k + 1:] = True
        flights = flights + [(k, n_frames - 1)]
    above_floor = heights + y[:, None] - data.ground  # pad bottoms above the floor
    # a foot rolls on the plantar tissue under its joints (~1.5 cm under the heel, the metatarsal
    # heads and the toes): that sets how far its contact moves as the heel strikes and the toes
    # turn at push-off; the same tissue is what meets the floor (heights, above)
    rolling = radii + np.array([PLANTAR_TISSUE if kind in ("ankle", "toe", "toe tip", "heel") else 0.0
                                for kind in (data.point_kinds or ("",) * len(radii))])
    displacements = contact_displacements(points, data.point_rotations, rolling)
    extra = math.sqrt(max(0.0, WEIGHT_SMOOTH_FRAMES ** 2 - (SMOOTH_SECONDS / dt) ** 2))  # frames
    if smoothed and extra > 0.1:
        # after the 6 Hz filter at 30 fps each frame keeps much of its own noise (the kernel spans
        # 1.3 frames), and weights found from it favour whichever point the noise moved along
        # with the consensus: with 1 degree of jitter the paths came out 12 % short (2 % clean).
        # The contact state changes no faster than ~40 ms: the weights come from the motion
        # smoothed over WEIGHT_SMOOTH_FRAMES, the step from those weights and each frame's own
        # motion; where that steadier solution departs from its weighted mean (it kept its
        # median velocity: a point slid), the step departs alike
        steadier = contact_displacements(low_pass(points, dt, first, extra), data.point_rotations, rolling)
        steadier_com = low_pass(com, dt, first, extra)
        steady_step, weights = _pinning_steps(steadier, above_floor, dt, gravity=g,
                                              com_steps=np.diff(steadier_com[:, [0, 2]], axis=0))
        own_motion = displacements[..., [0, 2]] - steadier[..., [0, 2]]
        step = steady_step - np.einsum("fk,fkc->fc", weights, own_motion) / weights.sum(axis=1)[:, None]
    else:
        step, weights = _pinning_steps(displacements, above_floor, dt, com_steps=np.diff(com[:, [0, 2]], axis=0),
                                       gravity=g)
    stance_step = step  # the flights keep the stance velocity of the pinning (held toes change where, not how fast)
    held = np.zeros(len(step), bool)
    if data.hold_toes and data.point_kinds:
        toes = np.array([kind in ("toe", "toe tip") for kind in data.point_kinds])
        step, held = hold_planted_toes(step, np.diff(points[..., [0, 2]], axis=0), above_floor, toes, dt)
        held[:first] = False
    contact = np.zeros(heights.shape)
    contact[1:] = weights / np.maximum(weights.max(axis=1, keepdims=True), 1e-12)
    step[:first] = 0.0
    horizontal = np.zeros((n_frames, 2))
    horizontal[1:] = np.cumsum(step, axis=0)
    com_h = com[:, [0, 2]]
    # the flight keeps the world COM velocity of the stance on either side: the median over
    # COM_PRIOR_SECONDS of it (the pinned motion right at take-off and landing is the least
    # reliable: the toe slides as it bends; measured against 30-100 ms slopes in README "Accuracy")
    com_velocity = (stance_step + np.diff(com_h, axis=0)) / dt  # transition i -> i+1, index i
    prior = max(2, int(round(COM_PRIOR_SECONDS / dt)))
    takeoffs = np.array([k for k, _ in flights], dtype=np.intp)
    landings = np.array([n for _, n in flights], dtype=np.intp)
    stance_steps = ~airborne[:-1] & ~airborne[1:]
    v_before, n_before = _window_medians(com_velocity, stance_steps, takeoffs - prior, takeoffs, first)
    # after a landing the ground brakes the body at once (0.4-0.8 m/s within 0.2 s after a jump):
    # each post-landing velocity is carried back to the landing with the deceleration the
    # inverted-pendulum relation (braking, above) gives, before the median. On the take-off side
    # the same correction made flights worse (README "Accuracy"), so it is not applied there.
    v_after, n_after = _window_medians(com_velocity - braking[:-1], stance_steps, landings, landings + prior, first)
    v_after += braking[landings]
    # through a landing's impact the ground's horizontal impulse is at most FRICTION times its
    # vertical one: each frame's change in the pinned COM velocity is bounded by FRICTION times
    # the change in the COM's vertical velocity (the support's, flight parabola included), plus
    # three sigmas of the solution's frame-to-frame noise. A touching-down foot that still slides
    # (the capture's feet often do for a few frames) then cannot jolt the body
    vertical_velocity = np.zeros(n_frames)
    vertical_velocity[1:] = np.diff(com[:, 1] + y) / dt
    allowance = 3.0 * np.sqrt(2.0) * frame_noise(np.cumsum(step + np.diff(com_h, axis=0), axis=0)) / dt
    carry = np.zeros(2)  # the shift every frame after the last processed flight still owes
    settled = -1  # frames up to here hold their final values
    segments = []  # (start, end, carry) to apply once the flights are done
    for index, (k, n) in enumerate(flights):  # COM moves in a straight line at the stance velocity
        if settled + 1 < k:
            segments.append((settled + 1, k, carry.copy()))

        def world_com(frames: slice) -> np.ndarray:
            idx = np.arange(frames.start, frames.stop)
            owed = np.where((idx > settled)[:, None], carry, 0.0)
            return horizontal[frames] + owed + com_h[frames]

        # each side's median counts by its number of stance samples (a median's variance goes as
        # 1/n): the few frames of a brief touch-down, or at the clip's edge, count little
        sides = [(v, float(count)) for v, count in ((v_before[index], n_before[index]), (v_after[index], n_after[index]))
                 if not np.isnan(v[0])]
        v = sum(count * side for side, count in sides) / sum(count for _, count in sides) if sides else np.zeros(2)
        t = np.arange(n - k + 1)[:, None] * dt
        flight_com = world_com(slice(k, k + 1))[0] + v * t
        stop = min(n + margin, (flights[index + 1][0] if index + 1 < len(flights) else n_frames) - 1)
        if stop > n:  # the impact: the pinned velocity, within the friction cone from the flight's
            pinned = (np.diff(horizontal[n:stop + 1], axis=0) + np.diff(com_h[n:stop + 1], axis=0)) / dt
            landing = _friction_limited(pinned, v, np.diff(vertical_velocity[n:stop + 1]), allowance)
            flight_com = np.concatenate([flight_com, flight_com[-1] + np.cumsum(landing, axis=0) * dt])
        new = flight_com - com_h[k:k + len(flight_com)]
        n = k + len(flight_com) - 1
        carry = carry + (new[-1] - (horizontal[n] + carry))
        horizontal[k:n + 1] = new
        settled = n
    contact[airborne] = 0.0  # nothing is planted in the air
    if settled + 1 < n_frames:
        segments.append((settled + 1, n_frames, carry.copy()))
    for start, end, owed in segments:
        horizontal[start:end] += owed
    grips: list = []
    if data.hands is not None and data.head_height is not None:
        hands, head = data.hands, data.head_height
        if smoothed:
            hands, head = low_pass(hands, dt, first), low_pass(head, dt, first)
        grips = hang_from_grips(horizontal, com_h, hands, head, dt, first, g)
    translation = np.column_stack([horizontal[:, 0], y, horizontal[:, 1]])
    ranges = [(k + 1, n) for k, n in flights]
    if cut_in_air:  # airborne through the last frame
        ranges[-1] = (flights[-1][0] + 1, n_frames)
    result = GroundingResult(translation, contact, airborne, ranges, "footfall")
    result.radii = radii
    result.heel_how = heel_how[-1] if heel_how else None
    result.clearance = above_floor.min(axis=1)
    result.input_jitter = noise
    result.smoothed_how = smoothed
    result.grips = grips
    result.toes_held = int(held[first:].sum())
    result.likely_fps, warning = frame_rate_check(supported_falls(com[:, 1] + y, flights, dt, g, first), dt)
    if warning:
        result.warnings.append(warning)
    return result


GRIP_RIGIDITY = 0.5  # m/s: two hands holding one bar keep their distance (a walk swings them apart at 1-2 m/s)
GRIP_SECONDS = 0.1  # over this long (the hands' relative speed), and a grip lasts at least this long


def grip_candidates(hands: np.ndarray, head_height: np.ndarray, dt: float, first: int) -> list[tuple[int, int]]:
    """[a, b] frame ranges in which the body may hang from its hands: both hands above the head's
    top, keeping their distance (GRIP_RIGIDITY over GRIP_SECONDS), for at least GRIP_SECONDS."""
    left, right = hands[:, 0], hands[:, 1]
    overhead = np.minimum(left[:, 1], right[:, 1]) > head_height
    window = max(1, int(round(GRIP_SECONDS / dt)))
    # the change of their distance over the window (per-frame speeds would add up the jitter)
    span = left - right
    relative = np.zeros(len(span) - 1)  # transition i -> i+1: over the window centred on it
    if len(span) > window:
        change = np.linalg.norm(span[window:] - span[:-window], axis=1) / (window * dt)
        start = (window - 1) // 2
        relative[start:start + len(change)] = change
        relative[:start], relative[start + len(change):] = change[0], change[-1]
    held = overhead[1:] & overhead[:-1] & (relative < GRIP_RIGIDITY)
    held[:first] = False
    return [(a, b) for a, b in mask_runs(held) if b - a >= window]


def hang_from_grips(horizontal: np.ndarray, com_h: np.ndarray, hands: np.ndarray, head_height: np.ndarray,
                    dt: float, first: int, gravity: float = GRAVITY) -> list[tuple[int, int]]:
    """Where the body hangs from its hands (a bar, monkey bars), the hands hold still, not the
    feet. In each grip candidate (grip_candidates) the horizontal path that keeps the hands' mean
    still replaces the feet's when the feet's would push the centre of mass harder than friction
    allows (RMS horizontal acceleration over FRICTION * g: it follows a swinging leg as if it
    stood) and the grip's accelerates it less. ``horizontal`` (frames, 2) is changed in place,
    later frames shifted to stay continuous. Returns the grips taken, as [first, last] frames."""
    taken = []
    middle = hands[:, :, [0, 2]].mean(axis=1)
    for a, b in grip_candidates(hands, head_height, dt, first):  # transitions a..b-1: frames a..b
        if b - a < 5:  # too short for an acceleration
            continue
        held = horizontal[a] - (middle[a:b + 1] - middle[a])
        feet_effort = _mean_square_acceleration(horizontal[a:b + 1] + com_h[a:b + 1], dt)
        grip_effort = _mean_square_acceleration(held + com_h[a:b + 1], dt)
        if feet_effort > (FRICTION * gravity) ** 2 and grip_effort < feet_effort:
            shift = held[-1] - horizontal[b]
            horizontal[a:b + 1] = held
            horizontal[b + 1:] += shift
            taken.append((a, b))
    return taken


def _mean_square_acceleration(path: np.ndarray, dt: float) -> float:
    """Mean over frames of a (frames, 2) horizontal path's squared acceleration (after _smoothed)."""
    return float(sum(np.mean(_smoothed_acceleration(path[:, axis], dt, 0) ** 2) for axis in range(path.shape[1])))


# A floor only pushes: while supported the centre of mass cannot fall faster than gravity. Motion
# played too fast (a 30 fps take declared at 120 fps looks 16x harder in its accelerations) does;
# motion played too slow breaks no such law, so only a rate too high is told (README "Limits").
RATE_CHECK_EXCESS = 0.5  # g: the support's mean fall beyond free fall that says so (true rates: <= 0.21)
RATE_CHECK_FRAMES = 12  # supported frames, at least, to judge
RATE_WITHIN_GRAVITY = 0.02  # g: the mean excess at which a lower rate is said to explain the falls
COMMON_RATES = (24, 25, 30, 48, 50, 60, 90, 100, 120, 144, 150, 180, 200, 240, 250, 300, 360, 480, 500, 960)


def supported_falls(com_y: np.ndarray, flights: list[tuple[int, int]], dt: float, gravity: float,
                    first: int) -> np.ndarray:
    """The world COM's downward acceleration, in g, on each supported frame: outside the flights
    [k, n] (the last frame on the floor, the first back on it) and the impact frames beside
    them, where joins kink, and the clip's ends; smoothed like the flight test."""
    margin = _impact_frames(dt)
    supported = ~_near_flights(len(com_y), flights, margin)
    supported[:first + margin] = False
    supported[len(com_y) - margin:] = False
    if len(com_y) < 3 or not supported.any():
        return np.zeros(0)
    return -_smoothed_acceleration(com_y, dt, first)[supported] / gravity


def frame_rate_check(falls: np.ndarray, dt: float) -> tuple[float | None, str | None]:
    """(likely frame rate, warning) when the supported body falls faster than gravity allows
    (``falls``: from supported_falls): the rate is the highest common one at which it would not
    (0 when even 24 fps is too fast). (None, None) when it does not, or on too few frames."""
    if len(falls) < RATE_CHECK_FRAMES:
        return None, None
    excess = float(np.mean(np.maximum(falls - 1.0, 0.0)))
    if excess <= RATE_CHECK_EXCESS:
        return None, None
    rate = 1.0 / dt
    # at rate c the same frames take (rate / c) times longer: accelerations scale by (c / rate)^2
    lower = [c for c in COMMON_RATES if c < rate * 0.99
             and np.mean(np.maximum(falls * (c / rate) ** 2 - 1.0, 0.0)) < RATE_WITHIN_GRAVITY]
    likely = float(max(lower)) if lower else 0.0
    named = (f"likely about {likely:g} fps, the highest common rate at which those falls stay within "
             f"gravity" if lower else "likely below 24 fps: even there those falls exceed gravity")
    return likely, (f"while supported the body falls faster than gravity allows (by {excess:.1f} g on average "
                    f"over {len(falls)} supported frames, up to {np.percentile(falls, 99):.0f} g): the frame "
                    f"rate used, {rate:.4g} fps, looks too high; {named}. Check the file's Frame Time, or "
                    f"pass --fps")


SMOOTHING_SECONDS = 0.075  # capture jitter swamps per-frame accelerations; physics holds over ~75 ms


def _savgol_kernel(window: int) -> np.ndarray:
    """Quadratic Savitzky-Golay smoothing weights (least squares over the window)."""
    x = np.arange(window, dtype=float) - window // 2
    design = np.vander(x, 3, increasing=True)
    return np.linalg.pinv(design)[0]


def _smoothed(series: np.ndarray, dt: float, first: int) -> np.ndarray:
    """Savitzky-Golay (quadratic) over ~75 ms: keeps parabolas exact, removes jitter. The
    ends use the quadratic fitted to the first and last window (as scipy's mode="interp")."""
    window = int(round(SMOOTHING_SECONDS / dt)) | 1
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


def _smoothed_acceleration(series: np.ndarray, dt: float, first: int) -> np.ndarray:
    """(F,) second derivative of ``series`` after _smoothed (zeros for under three frames)."""
    if len(series) <= 2:
        return np.zeros(len(series))
    return np.gradient(np.gradient(_smoothed(series, dt, first), dt), dt)


def _pendulum_acceleration(lever: np.ndarray, height: np.ndarray, dt: float, gravity: float,
                           first: int) -> np.ndarray:
    """(F, 2) horizontal COM acceleration while supported, from the inverted-pendulum relation:
    the ground's force points from the support (the lowest pad) to the centre of mass, and its
    vertical part is m (g + a_v), so a_h = (g + a_v) (COM - support)_h / (COM height). ``lever``:
    _support_lever; ``height``: the supported COM's height above the floor, a_v from it, smoothed
    like the flight test."""
    vertical = _smoothed_acceleration(height, dt, first)
    return (gravity + vertical)[:, None] * lever / np.maximum(height, 0.3)[:, None]


FRICTION = 0.5  # shoe on floor: the lower end of the available friction (0.5-1.0)


def _friction_limited(pinned: np.ndarray, start: np.ndarray, vertical_change: np.ndarray,
                      allowance: float) -> np.ndarray:
    """(n, 2) horizontal velocities that follow ``pinned`` (n, 2) from ``start`` (2,), each change
    at most FRICTION * |vertical_change| (n,) + ``allowance`` (m/s): a friction cone per frame."""
    out = []
    vx, vz = float(start[0]), float(start[1])
    for (px, pz), dv in zip(pinned.tolist(), np.abs(vertical_change).tolist()):  # sequential: from the last frame's
        cx, cz = px - vx, pz - vz
        bound = FRICTION * dv + allowance
        size = math.hypot(cx, cz)
        if size > bound:
            cx, cz = cx * bound / size, cz * bound / size
        vx, vz = vx + cx, vz + cz
        out.append((vx, vz))
    return np.array(out).reshape(len(pinned), 2)


def _window_medians(velocity: np.ndarray, usable: np.ndarray, starts: np.ndarray, stops: np.ndarray,
                    first: int) -> tuple[np.ndarray, np.ndarray]:
    """Per window [start, stop) of transitions (clipped to [first, len)), the median of ``velocity``
    (F-1, 2) over its ``usable`` transitions (NaN where fewer than two are), and their number."""
    out = np.full((len(starts), 2), np.nan)
    if not len(starts):
        return out, np.zeros(0, int)
    width = int((stops - starts).max())
    index = starts[:, None] + np.arange(width)[None, :]
    valid = (index >= first) & (index < stops[:, None]) & (index < len(velocity))
    index = np.clip(index, 0, len(velocity) - 1)
    valid &= usable[index]
    values = np.where(valid[..., None], velocity[index], np.nan)
    counts = valid.sum(axis=1)
    enough = counts >= 2
    if enough.any():
        out[enough] = np.nanmedian(values[enough], axis=1)
    return out, counts
