"""The horizontal motion through the air: in flight the centre of mass keeps the velocity of the
stance on either side of it, and through a landing's impact the ground can change it only within
a friction cone.

Input: the pinned horizontal path (F, 2) and the flights (k, n) (flights.py); output: the path
with each flight's frames replaced, later frames shifted to stay continuous. Metres, seconds,
x and z horizontal; velocities per transition i -> i+1 at index i.
"""

from __future__ import annotations

import math

import numpy as np

from .flights import impact_frames
from .model import COM_PRIOR_SECONDS, FRICTION, FRICTION_MOST
from .signal import frame_noise, mask_runs, push_acceleration, savgol_derivatives, smoothed

PENDULUM_MIN_HEIGHT = 0.3  # m: the COM height the pendulum's lever is divided by, at least (a squat's is ~0.5 m)


def support_lever(points: np.ndarray, heights: np.ndarray, com: np.ndarray) -> np.ndarray:
    """(F, 2) horizontal offset of the centre of mass from each frame's lowest pad (the support)."""
    lowest = np.argmin(heights, axis=1)
    return com[:, [0, 2]] - points[np.arange(len(points)), lowest][:, [0, 2]]


def friction_demand(lever: np.ndarray, height: np.ndarray) -> np.ndarray:
    """(F,) the share of the ground's force a stance on the lowest pad would need sideways: the
    ground pushes from the support towards the centre of mass, so its horizontal part over its
    vertical one is the COM's horizontal offset over its height (support_lever; ``height``: the
    COM over the pad). A shoe holds 0.5-1.0 (FRICTION)."""
    return np.linalg.norm(lever, axis=1) / np.maximum(height, PENDULUM_MIN_HEIGHT)


def weighted_support_lever(weights: np.ndarray, points: np.ndarray, com: np.ndarray,
                           fallback: np.ndarray) -> np.ndarray:
    """(F, 2) horizontal offset of the centre of mass from the planted pads' mean, each pad by its
    pinning weight (F-1, K): a rolling foot turns about the pad that stays put, which pinning
    weighs most, and the centre of pressure lies there. ``fallback`` (support_lever) where no pad
    is planted."""
    per_frame = np.vstack([weights, weights[-1:]])
    total = per_frame.sum(axis=1)
    centre = np.einsum("fk,fkj->fj", per_frame, points[:, :, [0, 2]]) / np.maximum(total, 1e-12)[:, None]
    return np.where((total > 0)[:, None], com[:, [0, 2]] - centre, fallback)


def feet_support_lever(weights: np.ndarray, points: np.ndarray, heights: np.ndarray, com: np.ndarray,
                       feet, dt: float, fallback: np.ndarray) -> np.ndarray:
    """(F, 2) horizontal offset of the centre of mass from the support of the feet that stand: each
    foot's lowest pad, the feet by how firmly each is planted (its largest pinning weight, (F-1, K)
    ``weights``), that share smoothed over the physics window (the load passes from foot to foot
    over a double support, not frame by frame). On one foot, the lowest pad (support_lever); on
    two, the ground's force is shared between them and its line runs from between the feet (a
    two-footed landing read on its lowest pad alone brakes sideways: CMU 01_01's forward jumps
    flew 0.17 m/s off the truth, 0.13 so). ``fallback`` where no foot is planted, and for a body
    without two feet (``feet`` None: no foot told)."""
    if feet is None:
        return fallback
    feet = np.asarray(feet)
    ids = sorted(set(feet[feet >= 0].tolist()))
    if not len(weights) or len(ids) < 2:
        return fallback
    per_frame = np.vstack([weights, weights[-1:]])
    rows = np.arange(len(points))
    share = np.column_stack([per_frame[:, feet == foot].max(axis=1) for foot in ids])
    total = share.sum(axis=1)
    share = share / np.maximum(total, 1e-12)[:, None]
    share = np.clip(np.column_stack([smoothed(column, dt, 0) for column in share.T]), 0.0, None)
    share /= np.maximum(share.sum(axis=1), 1e-12)[:, None]
    centre = np.zeros((len(points), 2))
    for column, foot in enumerate(ids):
        mine = np.flatnonzero(feet == foot)
        lowest = mine[np.argmin(heights[:, mine], axis=1)]
        centre += share[:, column:column + 1] * points[rows, lowest][:, [0, 2]]
    return np.where((total > 0)[:, None], com[:, [0, 2]] - centre, fallback)


def pendulum_acceleration(lever: np.ndarray, height: np.ndarray, dt: float, gravity: float,
                          first: int, pushes_only: bool = False, spin: np.ndarray | None = None) -> np.ndarray:
    """(F, 2) horizontal COM acceleration while supported, from the moments about the centre of
    mass: the ground's force F acts at the support p (the lowest pad), its vertical part is
    m (g + a_v), and its moment (p - COM) x F is the rate of the body's angular momentum L about
    the COM. So a_h = (g + a_v) (COM - p)_h / h + (dL_z/dt, -dL_x/dt) / (m h), h the COM's height:
    the inverted pendulum, with the force passing the COM where the body turns (arms swung
    forward at a take-off; the forward jumps' push, on the pendulum alone, fell 0.06-0.16 m/s
    short of the truth's). ``lever``: support_lever; ``height``: the supported COM's height
    above the floor, a_v from it over the physics window (push_acceleration); ``spin``: (F, 3) L per unit mass
    (GroundingInput.spin), smoothed alike before its rate is taken; None leaves the term out.
    ``pushes_only``: the ground cannot pull, g + a_v at least 0 (a frame falling faster than
    gravity, at a take-off, would turn the lever around)."""
    vertical = push_acceleration(height, dt, first)
    push = np.maximum(gravity + vertical, 0.0) if pushes_only else gravity + vertical
    over_height = 1.0 / np.maximum(height, PENDULUM_MIN_HEIGHT)[:, None]
    acceleration = push[:, None] * lever * over_height
    if spin is not None and len(spin) > 1:
        rate = np.column_stack([np.gradient(smoothed(spin[:, axis], dt, first), dt) for axis in (2, 0)])
        acceleration += rate * np.array([1.0, -1.0]) * over_height
    return acceleration


def pendulum_velocity_change(lever: np.ndarray, height: np.ndarray, dt: float, gravity: float, first: int,
                             pushes_only: bool = False, spin: np.ndarray | None = None) -> np.ndarray:
    """(F, 2) the integrated horizontal acceleration while supported (pendulum_acceleration): a
    landing's braking, a take-off's push."""
    return np.cumsum(pendulum_acceleration(lever, height, dt, gravity, first, pushes_only, spin), axis=0) * dt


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


def window_medians(velocity: np.ndarray, usable: np.ndarray, starts: np.ndarray, stops: np.ndarray,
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


def flight_velocities(com_velocity: np.ndarray, airborne: np.ndarray, flights: list[tuple[int, int]],
                      braking: np.ndarray, dt: float, first: int, pushing: np.ndarray | None = None,
                      feet_alone: np.ndarray | None = None) -> np.ndarray:
    """(flights, 2) the horizontal COM velocity each flight keeps: the median world COM velocity
    over COM_PRIOR_SECONDS of stance before take-off and after landing (the pinned motion right at
    take-off and landing is the least reliable: the toe slides as it bends; measured against
    30-100 ms slopes in docs/decisions.md), each side counted by its number of stance samples (a
    median's variance goes as 1/n: the few frames of a brief touch-down, or at the clip's edge,
    count little). The stance's median lies in its dip, between the braking after a landing and
    the push before a take-off, so each side is carried to the flight with the inverted
    pendulum's acceleration: after a landing by ``braking`` (pendulum_velocity_change about the
    planted feet, feet_support_lever), before a take-off by ``pushing`` (on the pads pinning holds,
    the ground only pushing), to the last stance frame. ``feet_alone`` (flights,): where the
    take-off is the feet's alone (no hand on a bar, two feet); elsewhere, and without ``pushing``,
    the take-off side keeps its median."""
    prior = max(2, int(round(COM_PRIOR_SECONDS / dt)))
    takeoffs = np.array([k for k, _ in flights], dtype=np.intp)
    landings = np.array([n for _, n in flights], dtype=np.intp)
    stance = ~airborne[:-1] & ~airborne[1:]
    v_before, n_before = window_medians(com_velocity, stance, takeoffs - prior, takeoffs, first)
    if pushing is not None and len(flights):
        pushed, _ = window_medians(com_velocity - pushing[:-1], stance, takeoffs - prior, takeoffs, first)
        pushed += pushing[np.maximum(takeoffs - 1, 0)]
        use = np.isfinite(pushed[:, 0]) & (True if feet_alone is None else np.asarray(feet_alone, bool))
        v_before[use] = pushed[use]
    v_after, n_after = window_medians(com_velocity - braking[:-1], stance, landings, landings + prior, first)
    v_after += braking[landings]
    out = np.zeros((len(flights), 2))
    for index in range(len(flights)):
        sides = [(v, float(count)) for v, count in ((v_before[index], n_before[index]), (v_after[index], n_after[index]))
                 if not np.isnan(v[0])]
        if sides:
            out[index] = sum(count * side for side, count in sides) / sum(count for _, count in sides)
    return out


def carry_through_flights(horizontal: np.ndarray, com_h: np.ndarray, flights: list[tuple[int, int]],
                          velocities: np.ndarray, vertical_velocity: np.ndarray, allowance: float,
                          dt: float) -> np.ndarray:
    """``horizontal`` (F, 2), the pinned path, with each flight (k, n) moving the COM in a straight
    line at its velocity (flight_velocities) from its take-off, and through the landing's impact
    (impact_frames) the pinned velocity kept within the friction cone from the flight's: the
    ground's horizontal impulse is at most FRICTION times its vertical one (``vertical_velocity``,
    the COM's, flight parabola included), plus ``allowance`` (m/s: the solution's own noise), so
    a foot that touches down still sliding cannot jolt the body. Frames after a flight keep their
    steps, shifted by what the flight changed. Changed in place, and returned."""
    n_frames = len(horizontal)
    margin = impact_frames(dt)
    carry = np.zeros(2)  # the shift every frame after the last processed flight still owes
    settled = -1  # frames up to here hold their final values
    segments = []  # (start, end, carry) to apply once the flights are done
    for index, (k, n) in enumerate(flights):  # sequential: each flight starts where the last one left the path
        if settled + 1 < k:
            segments.append((settled + 1, k, carry.copy()))
        v = velocities[index]
        t = np.arange(n - k + 1)[:, None] * dt
        flight_com = horizontal[k] + (carry if k > settled else 0.0) + com_h[k] + v * t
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
    if settled + 1 < n_frames:
        segments.append((settled + 1, n_frames, carry.copy()))
    for start, end, owed in segments:
        horizontal[start:end] += owed
    return horizontal


def flight_allowance(step: np.ndarray, com_h: np.ndarray, dt: float) -> float:
    """m/s: three sigmas of the pinned solution's frame-to-frame noise in velocity, which any
    bound on its changes must allow (jittery input deviates by noise alone)."""
    return 3.0 * np.sqrt(2.0) * frame_noise(np.cumsum(step + np.diff(com_h, axis=0), axis=0)) / dt


def within_friction(horizontal: np.ndarray, com_h: np.ndarray, com_y: np.ndarray, free: np.ndarray,
                    dt: float, gravity: float, first: int) -> tuple[np.ndarray, list[tuple[int, int]]]:
    """``horizontal`` (F, 2), the carrier's path, with the centre of mass (``com_h`` (F, 2)
    body-relative, ``com_y`` (F,) its world height) kept within friction: where it would
    accelerate sideways harder than FRICTION_MOST times the vertical push, g + a_v, plus three
    sigmas of the estimate's noise, the pinning followed a pad that is not the support (a foot
    still coming down onto a step below, crossing feet), and no stance can do that. There the
    COM's velocity is interpolated between the frames either side. Accelerations are read over
    COM_PRIOR_SECONDS (quadratic fits), the stretches grow by half that window, only ``free``
    (F,) frames are judged (on the feet, away from flights, held by neither hands nor a seat),
    and a stretch that reaches the clip's end, or starts at ``first``, keeps its one side's
    velocity. Returns a new path and the [start, stop) frames of the stretches changed."""
    n_frames = len(horizontal)
    window = max(5, int(round(COM_PRIOR_SECONDS / dt)) | 1)
    if n_frames - first < 3 * window:
        return horizontal, []
    com = horizontal + com_h
    velocity, acceleration = savgol_derivatives(com, window, dt)
    vertical = savgol_derivatives(com_y, window, dt)[1]
    half = window // 2
    noise = 3.0 * frame_noise(com) * math.sqrt(720.0 / (window * (window ** 2 - 1) * (window ** 2 - 4))) / dt ** 2
    beyond = np.linalg.norm(acceleration, axis=1) > FRICTION_MOST * np.maximum(gravity + vertical, 0.0) + noise
    beyond &= free
    beyond[:first] = False
    if not beyond.any():
        return horizontal, []
    grown = np.zeros(n_frames, bool)
    for a, b in mask_runs(beyond):
        grown[max(first, a - half):min(n_frames, b + half)] = True
    step = np.diff(com, axis=0) / dt  # transition i -> i + 1
    kept_within = []
    for a, b in mask_runs(grown):
        before, after = a - 1, b  # the frames either side, which keep their velocity
        if before < first and after >= n_frames:
            continue
        kept_within.append((int(a), int(b)))
        share = (np.arange(a, b) - before) / (after - before)
        if before < first:
            share[:] = 1.0
        elif after >= n_frames:
            share[:] = 0.0
        ends = velocity[[max(before, first), min(after, n_frames - 1)]]
        kept = (1.0 - share)[:, None] * ends[0] + share[:, None] * ends[1]
        lo = max(a - 1, 0)
        step[lo:b - 1] = kept[:b - 1 - lo]
    if not kept_within:
        return horizontal, []
    start = max(kept_within[0][0] - 1, 0)  # the frames before the first stretch stay as they are
    out = horizontal.copy()
    out[start + 1:] = com[start] + np.cumsum(step[start:], axis=0) * dt - com_h[start + 1:]
    return out, kept_within
