"""The source method as written (METHOD.md): ``paper-pin`` (sections 2-3: the lowest end part is
the pivot, eq. 2 moves the body opposite to its body-relative motion) and ``paper-inertia``
(section 4: take-off velocities kept, gravity per eq. 4, landing when the body would enter the
floor). References for footfall's own method, not tuned. Canonical frame (metres, +Y up); frames
0-based; the velocities of eqs. 4-6 are per frame.
"""

from __future__ import annotations

import numpy as np

from .model import GroundingInput, GroundingResult
from .signal import mask_runs

PIVOT_TOLERANCE = 0.01  # m: two end parts this near the lowest are both "down" (section 2's two feet on the ground)


def pivots(heights: np.ndarray, tolerance: float = PIVOT_TOLERANCE) -> np.ndarray:
    """(F,) the pivot of each frame: the lowest point; with two down (within ``tolerance``), the
    one still lowest in the next frame."""
    chosen = np.argmin(heights, axis=1)
    lowest = heights.min(axis=1, keepdims=True)
    down = heights <= lowest + tolerance
    for i in np.flatnonzero(down.sum(axis=1) > 1):
        if i + 1 < len(heights):
            candidates = np.flatnonzero(down[i])
            chosen[i] = candidates[np.argmin(heights[i + 1, candidates])]
    return chosen


def paper_pin(data: GroundingInput) -> GroundingResult:
    """Sections 2-3: y(i) = ground - e_pivot(i).y; Q(i) = Q(i-1) - (P(i) - P(i-1)) (eq. 2, the
    pivot of frame i at both frames)."""
    points, first = data.points, data.first
    n_frames = points.shape[0]
    heights = points[..., 1]
    pivot = pivots(heights)
    frames = np.arange(n_frames)
    translation = np.zeros((n_frames, 3))
    translation[:, 1] = data.ground - heights[frames, pivot]
    step = np.zeros((n_frames, 2))
    i = frames[first + 1:]
    step[i] = -(points[i, pivot[i]][:, [0, 2]] - points[i - 1, pivot[i]][:, [0, 2]])  # eq. 2
    translation[:, [0, 2]] = np.cumsum(step, axis=0)
    contact = np.zeros(heights.shape)
    contact[frames, pivot] = 1.0
    return GroundingResult(translation, contact, np.zeros(n_frames, bool), [], "paper-pin")


def paper_inertia(data: GroundingInput) -> GroundingResult:
    """Section 4: take-off velocities kept, gravity per eq. 4, land when the body would enter the
    floor. A per-frame state machine: the contact test needs the prediction of the frame before."""
    points, first, dt = data.points, data.first, data.frame_time
    n_frames = points.shape[0]
    heights = points[..., 1]
    pivot = pivots(heights)
    g_step = data.gravity * dt * dt  # velocity change per frame, metres per frame
    translation = np.zeros((n_frames, 3))
    airborne = np.zeros(n_frames, bool)
    contact = np.zeros(heights.shape)
    y = data.ground - heights[first, pivot[first]]
    x = np.zeros(2)
    v = 0.0
    h = np.zeros(2)
    c = 0
    v_k, h_k = 0.0, np.zeros(2)
    translation[first] = (x[0], y, x[1])
    contact[first, pivot[first]] = 1
    for i in range(first, n_frames - 1):
        if c == 0:
            v_k, h_k = v, h
        y_predicted = y + v_k - g_step * (c + 1)  # eq. 4
        if y_predicted + heights[i + 1].min() < data.ground:  # part of the body would enter the floor
            p = pivot[i + 1]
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
