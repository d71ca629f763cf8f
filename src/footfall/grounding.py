"""The root trajectory: pin what touches the floor, fly ballistically when nothing does.

Stage 3 of footfall. Pure array maths, no files: canonical frame (metres, seconds,
+Y up, X/Z horizontal); frames are 0-based rows. Inputs are body-relative positions
(the carrier's translation left out); the output is the carrier's world translation.

Methods: ``paper-pin`` (METHOD.md sections 2-3 as written), ``paper-inertia``
(section 4 as written) and ``footfall`` (the default; see README "How it works").
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.ndimage import median_filter

GRAVITY = 9.81  # m/s^2
METHODS = ("footfall", "paper-pin", "paper-inertia")


@dataclass(frozen=True)
class GroundingInput:
    points: np.ndarray  # (frames, points, 3) contact candidates, body-relative
    com: np.ndarray  # (frames, 3) centre of mass, body-relative
    frame_time: float  # seconds
    first: int = 0  # frames before it (a reference pose) copy this frame's translation
    ground: float = 0.0  # floor height, metres
    gravity: float = GRAVITY
    point_feet: np.ndarray | None = None  # (points,) foot index per point, -1 for none


@dataclass
class GroundingResult:
    translation: np.ndarray  # (frames, 3) world translation of the carrier
    contact: np.ndarray  # (frames, points) contact weight in [0, 1]
    airborne: np.ndarray  # (frames,) bool
    flights: list[tuple[int, int]]  # [take-off frame, landing frame): airborne frames
    method: str
    warnings: list[str] = field(default_factory=list)
    implied_gravity: float | None = None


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
        result.translation[: data.first] = result.translation[data.first]
        result.translation[: data.first, 1] = data.ground - data.points[: data.first, :, 1].min(axis=1)
        result.airborne[: data.first] = False
    return result


def _flights_from_mask(airborne: np.ndarray) -> list[tuple[int, int]]:
    edges = np.diff(np.concatenate(([0], airborne.astype(np.int8), [0])))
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
    return GroundingResult(translation, contact, airborne, _flights_from_mask(airborne), "paper-inertia")


# ----------------------------------------------------------------------------- footfall


def despike(series: np.ndarray, threshold: float) -> np.ndarray:
    """Replace single-frame spikes (farther than ``threshold`` from the 3-frame median)."""
    smooth = median_filter(series, size=(3,) + (1,) * (series.ndim - 1), mode="nearest")
    return np.where(np.abs(series - smooth) > threshold, smooth, series)


def _ballistic_flights(com_glued: np.ndarray, dt: float, gravity: float, first: int,
                       min_gap: float, min_duration: float) -> list[tuple[int, int]]:
    """Take-off when a ballistic continuation would keep the body above the floor;
    landing when the ballistic path meets the floor again. Returns [k, n): frames
    k+1..n-1 airborne, k the last contact frame, n the first contact frame after."""
    n_frames = len(com_glued)
    flights = []
    i = first + 2
    while i < n_frames - 1:
        v = (com_glued[i] - com_glued[i - 2]) / (2 * dt)
        predicted = com_glued[i] + v * dt - 0.5 * gravity * dt * dt
        if predicted <= com_glued[i + 1]:
            i += 1
            continue
        k, max_gap, n = i, 0.0, None
        for m in range(i + 1, n_frames):
            t = (m - k) * dt
            ballistic = com_glued[k] + v * t - 0.5 * gravity * t * t
            gap = ballistic - com_glued[m]
            if gap <= 0:
                n = m
                break
            max_gap = max(max_gap, gap)
        if n is None:
            break  # still airborne at the end of the clip: leave it glued
        if max_gap >= min_gap and (n - k) * dt >= min_duration:
            flights.append((k, n))
        i = n if n > i + 1 else i + 1
    return flights


def _refine_flight(com_glued: np.ndarray, k: int, n: int, dt: float, gravity: float) -> np.ndarray:
    """The COM height over k..n: the parabola under gravity through both contact ends."""
    duration = (n - k) * dt
    v0 = (com_glued[n] - com_glued[k]) / duration + 0.5 * gravity * duration
    t = np.arange(n - k + 1) * dt
    return com_glued[k] + v0 * t - 0.5 * gravity * t * t


def _pinning_steps(points: np.ndarray, heights_world: np.ndarray, dt: float,
                   height_scale: float = 0.02, speed_scale: float = 0.15, iterations: int = 3):
    """Per frame transition (i-1 -> i), the horizontal body step that keeps planted points still.

    Soft weights: a point counts by how near the floor it is (both frames) and, robustly,
    by how well it agrees with the consensus step (points sliding against it count less)."""
    delta = points[1:][..., [0, 2]] - points[:-1][..., [0, 2]]  # (F-1, K, 2) body-relative motion
    low = np.maximum(heights_world[1:], heights_world[:-1])
    weight = np.exp(-0.5 * (np.maximum(low, 0.0) / height_scale) ** 2) + 1e-12
    step = -(weight[..., None] * delta).sum(axis=1) / weight.sum(axis=1, keepdims=True)
    for _ in range(iterations):
        slide = np.linalg.norm(delta + step[:, None, :], axis=2) / dt  # world speed of each point
        robust = weight / (1.0 + (slide / speed_scale) ** 2)
        step = -(robust[..., None] * delta).sum(axis=1) / robust.sum(axis=1, keepdims=True)
    return step, robust


def _footfall(data: GroundingInput) -> GroundingResult:
    dt, g, first = data.frame_time, data.gravity, data.first
    points = despike(data.points, 0.03)
    com = despike(data.com, 0.03)
    n_frames = points.shape[0]
    heights = points[..., 1]
    glued_y = data.ground - heights.min(axis=1)
    com_glued = com[:, 1] + glued_y
    flights = _ballistic_flights(com_glued, dt, g, first, min_gap=0.01, min_duration=0.03)
    y = glued_y.copy()
    airborne = np.zeros(n_frames, bool)
    for k, n in flights:
        com_y = _refine_flight(com_glued, k, n, dt, g)
        y[k:n + 1] = np.maximum(com_y - com[k:n + 1, 1], glued_y[k:n + 1])
        airborne[k + 1:n] = True
    heights_world = heights + y[:, None]
    step, weights = _pinning_steps(points, heights_world, dt)
    contact = np.zeros(heights.shape)
    contact[1:] = weights / np.maximum(weights.max(axis=1, keepdims=True), 1e-12)
    step[:first] = 0.0
    horizontal = np.zeros((n_frames, 2))
    horizontal[1:] = np.cumsum(step, axis=0)
    com_h = com[:, [0, 2]]
    window = max(2, int(round(0.03 / dt)))
    for k, n in flights:  # COM moves in a straight line at the take-off/landing velocity
        before = slice(max(first, k - window), k + 1)
        after = slice(n, min(n_frames, n + window + 1))
        world_com = horizontal + com_h
        v_pre = _velocity(world_com[before], dt)
        v_post = _velocity(world_com[after], dt)
        velocities = [v for v in (v_pre, v_post) if v is not None]
        v = np.mean(velocities, axis=0) if velocities else np.zeros(2)
        t = np.arange(n - k + 1)[:, None] * dt
        flight_com = world_com[k] + v * t
        new = flight_com - com_h[k:n + 1]
        shift = new[-1] - horizontal[n]
        horizontal[k:n + 1] = new
        horizontal[n + 1:] += shift
        contact[k + 1:n] = 0.0
    translation = np.column_stack([horizontal[:, 0], y, horizontal[:, 1]])
    result = GroundingResult(translation, contact, airborne, [(k + 1, n) for k, n in flights], "footfall")
    result.implied_gravity = _implied_gravity(com_glued, flights, dt)
    return result


def _velocity(track: np.ndarray, dt: float) -> np.ndarray | None:
    if len(track) < 2:
        return None
    t = np.arange(len(track)) * dt
    return np.polyfit(t, track, 1)[0]


def _implied_gravity(com_glued: np.ndarray, flights, dt: float) -> float | None:
    """Gravity that the take-off and landing velocities and the flight times imply.

    (v_takeoff - v_landing) / duration; it scales with the square of the frame rate, so a
    wrong Frame Time shows up as a gravity far from 9.81 m/s^2."""
    estimates, weights = [], []
    for k, n in flights:
        if k < 3 or n + 3 >= len(com_glued):
            continue
        v_up = (com_glued[k] - com_glued[k - 2]) / (2 * dt)
        v_down = (com_glued[n + 2] - com_glued[n]) / (2 * dt)
        duration = (n - k) * dt
        estimates.append((v_up - v_down) / duration)
        weights.append(duration)
    if not estimates or sum(weights) < 0.15:
        return None
    return float(np.average(estimates, weights=weights))
