"""Ballistic flights: where the supported centre of mass would fall faster than gravity, the body
is in the air, on a parabola under gravity from take-off to landing.

Input: the supported COM height ``com_glued`` (F,), metres: the body-relative COM plus the
height that puts the lowest pad on the floor. Internally a flight is (k, n): k the last frame on
the floor, n the first back on it; the airborne frames are k+1 .. n-1, reported as the half-open
range [k+1, n). Seconds, metres, +Y up; frames 0-based; ``first`` is the first frame of motion.
"""

from __future__ import annotations

import math

import numpy as np

from . import _native
from .model import FRICTION, GRAVITY
from .signal import slope_weights

JITTER = 0.0015  # m: the capture's jitter, below which the supported COM's fall is not evidence
LANDING_WEIGHT = 0.25
CUT_JUMP_HEIGHT = 0.05  # m: the smallest jump (take-off velocity^2 / 2g) told in a take cut in the air
# on its own; a smaller fall into a take's first landing (a run cut in its flight: 1-3 cm) is told
# where its two readings agree within FALLS_AGREE (started_in_air)
FALLS_AGREE = 2.0
LANDING_SEARCH_SECONDS = 0.1  # a flight's landing is searched from this long before the first guess
MIN_STANCE_SECONDS = 0.12  # human ground contacts between flights last longer (sprinters': ~0.09 s)


def floor_span(dt: float) -> int:
    """Frames in the ~50 ms window a take-off velocity is measured over."""
    return max(2, int(round(0.05 / dt)))


IMPACT_SECONDS = 0.04  # a touch-down's impact: no support is briefer (the supported motion kinks over it)


def impact_frames(dt: float) -> int:
    """Frames of a touch-down's impact (~40 ms, at least 3): no stance is shorter, and the
    supported motion kinks over them."""
    return max(3, int(round(IMPACT_SECONDS / dt)))


def takeoff_velocity(series: np.ndarray, k: int, dt: float, first: int) -> float:
    """Velocity at frame k from the frames up to k only (a straight line over ~50 ms): at
    take-off the velocity is continuous, and later frames already belong to the flight."""
    start = max(first, k - floor_span(dt))
    if k - start < 2:
        return float((series[k] - series[max(first, k - 1)]) / dt) if k > first else 0.0
    # the least-squares slope over at most ~7 frames, in plain floats: the flight search asks for
    # it frame by frame after every landing, where numpy's per-call overhead dominated (0.7 s of
    # 4.8 on the bench's random-angle take)
    values = series[start:k + 1].tolist()
    n = len(values)
    middle = 0.5 * (n - 1)
    spread = n * (n * n - 1) / 12.0  # the sum of (i - middle)^2
    return sum((i - middle) * v for i, v in enumerate(values)) / (spread * dt)


def floor_velocities(series: np.ndarray, dt: float) -> np.ndarray:
    """takeoff_velocity for every frame with a full window (NaN before): one convolution
    with the least-squares slope weights."""
    span = floor_span(dt)
    weights = slope_weights((np.arange(span + 1) - span) * dt)
    out = np.full(len(series), np.nan)
    if len(series) > span:
        out[span:] = np.convolve(series, weights[::-1], "valid")
    return out


def landing_velocities(series: np.ndarray, dt: float) -> np.ndarray:
    """Velocity at each frame from that frame and the next ~25 ms (the motion after a landing);
    the last frames, with no full window, take the last full one."""
    span = max(2, int(round(0.025 / dt)))
    weights = slope_weights(np.arange(span + 1) * dt)
    out = np.empty(len(series))
    if len(series) <= span:
        out[:] = 0.0
        return out
    out[: len(series) - span] = np.convolve(series, weights[::-1], "valid")
    out[len(series) - span:] = out[len(series) - span - 1]
    return out


def near_flights(n_frames: int, flights: list[tuple[int, int]], margin: int) -> np.ndarray:
    """(F,) True on the frames of each flight (k, n), k..n, and ``margin`` frames either side."""
    near = np.zeros(n_frames, bool)
    for k, n in flights:
        near[max(0, k - margin):n + margin + 1] = True
    return near


def parabola_velocity(com_glued: np.ndarray, k, n, dt: float, gravity: float):
    """The take-off velocity (m/s) of the parabola under gravity through the supported heights at
    k and n (arrays of frames, or single frames)."""
    duration = (n - k) * dt
    return (com_glued[n] - com_glued[k]) / duration + 0.5 * gravity * duration


def flight_heights(com_glued: np.ndarray, k: int, n: int, dt: float, gravity: float) -> np.ndarray:
    """The COM height over k..n: the parabola under gravity through both contact ends."""
    v0 = parabola_velocity(com_glued, k, n, dt, gravity)
    t = np.arange(n - k + 1) * dt
    return com_glued[k] + v0 * t - 0.5 * gravity * t * t


def _first_landing(com_glued: np.ndarray, k: int, v: float, dt: float, gravity: float):
    """First frame after k where the parabola from (k, v) meets the supported height, and the
    largest lift before it; (None, lift) when it never does."""
    speedups = _native.speedups
    if speedups is not None and com_glued.dtype == np.float64 and com_glued.flags.c_contiguous:
        landed, lift = speedups.first_landing(com_glued, int(k), float(v), float(dt), float(gravity))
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
    """Flights as (k, n): k the last frame on the floor, n the first frame back on it.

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
    span = floor_span(dt)
    g_step = 0.5 * gravity * dt * dt
    full = floor_velocities(com_glued, dt)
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
            v = takeoff_velocity(com_glued, k, dt, on_floor_since)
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
            k = landing + impact_frames(dt)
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
    span = impact_frames(dt)
    if floor_velocity is None:
        floor_velocity = floor_velocities(com_glued, dt)
    if landing_velocity is None:
        landing_velocity = landing_velocities(com_glued, dt)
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
        fall_loss = fall_losses(com_glued, floor_velocity, dt, gravity, tolerance)
    late = _late_costs(fall_loss, int(takeoffs[0]), int(takeoffs[-1]))
    if takeoffs[0] - floor_span(dt) < first:  # no full window on the floor before the clip's start
        for index in np.flatnonzero(takeoffs - floor_span(dt) < first):
            v_takeoff[index] = takeoff_velocity(com_glued, int(takeoffs[index]), dt, first)
    speedups = _native.speedups
    if speedups is not None and com_glued.dtype == np.float64 and landing_velocity.dtype == np.float64:
        k2, n2, error = speedups.refine_search(np.ascontiguousarray(com_glued), int(takeoffs[0]),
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
    v0 = parabola_velocity(com_glued, k2s, n2s, dt, gravity)
    v_landing = v0 - gravity * durations
    # the landing side counts a quarter: the ~25 ms after a touch-down already decelerate, which
    # biases that velocity (weights 1, 0.5, 0.25 measured on the shared clips: docs/decisions.md)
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


def fall_losses(com_glued: np.ndarray, floor_velocity: np.ndarray, dt: float, gravity: float,
                tolerance: float) -> np.ndarray:
    """(F,) per frame i, the velocity (m/s) the supported COM loses from i to i+1 beyond free
    fall, within ``tolerance`` (0 where it does not, for the last frame, and where there is no
    floor velocity yet)."""
    # the floor velocity is a trailing slope: under free fall it is the velocity half its window
    # back, higher by g * span * dt / 2; without that, free fall itself would cost
    velocity = floor_velocity[:-1] - 0.5 * gravity * floor_span(dt) * dt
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


def _fall_after_landing(com_glued: np.ndarray, k: int, n: int, stop: int, dt: float, gravity: float,
                        tolerance: float = JITTER) -> float:
    """The velocity (m/s) the supported COM would lose beyond free fall over n..stop after the
    flight (k, n) lands: supported, it can fall no faster than the landing's own parabola
    continued. A depth d below it after t seconds is 2 d / t of velocity lost (at a steady
    excess acceleration); the largest over the span, 0 if it never goes below."""
    duration = (n - k) * dt
    v_landing = parabola_velocity(com_glued, k, n, dt, gravity) - gravity * duration
    t = np.arange(1, stop - n + 1) * dt
    below = com_glued[n] + v_landing * t - 0.5 * gravity * t * t - tolerance - com_glued[n + 1:stop + 1]
    return float(max(0.0, np.max(2.0 * below / t))) if len(t) else 0.0


def _takeoff_body_velocity(pad_velocity: np.ndarray, k: int, dt: float, first: int) -> np.ndarray | None:
    """(2,) the horizontal velocity the body took off with at frame k: the lowest pad's motion
    against the centre of mass over ~0.1 s of stance before it, reversed (a planted pad is still
    in the world); None with no stance frame before k. ``pad_velocity``: (F-1, 2) the lowest
    pad's velocity relative to the COM, per transition."""
    start = max(first, k - max(2, int(round(0.1 / dt))))
    if k - start < 1:
        return None
    window = np.sort(pad_velocity[start:k], axis=0)  # the median, as np.median, without its overhead
    middle = len(window) // 2
    return -(window[middle] if len(window) % 2 else 0.5 * (window[middle - 1] + window[middle]))


def _planted_touch_down(pad_velocity: np.ndarray, k: int, n: int, k_next: int, dt: float, first: int) -> bool:
    """Whether the touch-down [n, k_next] after the flight (k, n) shows a planted foot: its lowest
    pad stands still in the world while the body moves (at its take-off velocity,
    _takeoff_body_velocity): the pad's world speed through the touch-down under half the body's.
    A body moving too slowly to tell (a jump in place) gives no evidence: False."""
    body = _takeoff_body_velocity(pad_velocity, k, dt, first)
    if body is None or k_next - n < 1:
        return False
    world = body + pad_velocity[n:k_next].mean(axis=0)
    return math.hypot(world[0], world[1]) < 0.5 * math.hypot(body[0], body[1])


def stance_inside(pad_velocity: np.ndarray, lowest_foot: np.ndarray | None, k: int, n: int, stance: int,
                  dt: float, first: int, gravity: float = GRAVITY) -> int | None:
    """The first frame, an impact or more after the take-off k, from which another foot than the
    take-off's stands planted through ``stance`` frames inside the coarse flight (k, n): its lowest
    pad moves in the world (at the take-off's body velocity, _takeoff_body_velocity) under half as
    fast as the body at the stance's first transition, and after it by no more than the braking
    the friction cone allows since (FRICTION g t), up to the body's whole speed (a body brought
    to rest): a landed body brakes, and its planted foot's speed, read at the take-off velocity,
    grows with it (CMU 06_08's sideways skip at 0.97 m/s: its landed foot read 0.2-0.7 m/s, over a
    fixed half of the body's after 10 frames, and the last 0.18 s of a cut of it flew on, 27 cm
    up). No foot in the air stays put while the body flies on: the flight landed there. None
    without one (or without the feet: ``lowest_foot``, (F,) the foot of each frame's lowest pad).
    The supported height alone misses such a stance where the take-off reads fast (the toe's
    joint centre sinking as the foot turns over): the parabola then flies over it (CMU 09_06
    resampled to 90 fps: a 0.4 s flight over a true 0.1 s one and the stance after it, drift
    22.9 %)."""
    body = _takeoff_body_velocity(pad_velocity, k, dt, first)
    start = k + impact_frames(dt)
    if body is None or lowest_foot is None or n - start < stance:
        return None
    world = np.hypot(*(body[:, None] + pad_velocity[start:n].T))
    speed = math.hypot(body[0], body[1])
    braking = np.minimum(FRICTION * gravity * dt * np.arange(stance), 0.5 * speed)
    other = (lowest_foot[start:n] != lowest_foot[k]) & (lowest_foot[start + 1:n + 1] != lowest_foot[k])  # both frames
    windows = np.lib.stride_tricks.sliding_window_view
    planted = (windows(world, stance) < 0.5 * speed + braking).all(axis=1) & windows(other, stance).all(axis=1)
    held = np.flatnonzero(planted)
    return int(start + held[0]) if held.size else None


class FlightFitter:
    """refine_flight on one supported-COM curve, its velocities and fall losses computed once and
    its answers kept (a brief touch-down asks for the next flight twice)."""

    def __init__(self, com_glued: np.ndarray, dt: float, gravity: float, first: int):
        self.com_glued, self.dt, self.gravity, self.first = com_glued, dt, gravity, first
        self.floor_velocity = floor_velocities(com_glued, dt)
        self.landing_velocity = landing_velocities(com_glued, dt)
        self.fall_loss = fall_losses(com_glued, self.floor_velocity, dt, gravity, JITTER)
        self._solved: dict = {}

    def refine(self, k: int, n: int, earliest: int, latest: int, min_landing: int = 0) -> tuple[int, int, float]:
        key = (k, n, earliest, latest, min_landing)
        if key not in self._solved:
            self._solved[key] = refine_flight(self.com_glued, k, n, self.dt, self.gravity, self.first, earliest,
                                              latest, floor_velocity=self.floor_velocity,
                                              landing_velocity=self.landing_velocity, fall_loss=self.fall_loss,
                                              min_landing=min_landing)
        return self._solved[key]

    def fall_after(self, k: int, n: int, stop: int) -> float:
        """The velocity lost beyond free fall after the flight (k, n) lands, up to ``stop``."""
        return _fall_after_landing(self.com_glued, k, n, stop, self.dt, self.gravity)


def _refine_across(fitter: FlightFitter, pending: list, earliest: int, latest: int, beyond: int,
                   may_be_false: bool = True) -> tuple[int, int, float]:
    """refine_flight for the flight ``pending[0]`` when the touch-down after it is brief: the
    landing is searched near that touch-down and near the next take-off, and the explanation with
    the least total velocity mismatch wins, counting the next flight's own mismatch (its landing
    searched up to ``beyond``) while it remains, or pricing a landing inside the next flight,
    whose remainder becomes stance (FlightFitter.fall_after)."""
    k, n = pending[0]
    k_next, n_next = pending[1]
    best, best_total = (k, n, np.inf), np.inf
    options = ((n, 0), (k_next, k_next)) if may_be_false else ((n, 0),)
    for centre, min_landing in options:  # touch-down real, or false: land past it
        k2, n2, mismatch = fitter.refine(k, centre, earliest, latest, min_landing)
        if not mismatch < best_total - 1e-12:
            continue  # (infinite, or cannot win whatever the next flight costs)
        total = mismatch
        if n2 < k_next:  # the next flight remains
            after = fitter.refine(k_next, n_next, n2 + 1, beyond)[2]
            total += after if np.isfinite(after) else 0.0
        elif n2 + 1 < n_next:  # the rest of the next flight is now stance
            total += fitter.fall_after(k2, n2, n_next)
        if total < best_total - 1e-12:
            best, best_total = (k2, n2, mismatch), total
    return best


def shortest_stance(dt: float) -> int:
    """Frames of the shortest stance between flights: MIN_STANCE_SECONDS, and an impact at least
    (its first frames read as falls)."""
    return max(impact_frames(dt), int(round(MIN_STANCE_SECONDS / dt)))


def _search_bounds(pending: list, index: int, n_frames: int, dt: float) -> tuple[bool, int]:
    """Whether the touch-down after ``pending[index]`` is brief (under MIN_STANCE_SECONDS, less a
    frame: at 24 fps a landing found a frame early left 3 frames of stance, 0.125 s, and the squat
    after it read as a second flight), and the latest landing searched for that flight: past the
    next coarse flight, and past any after it that a touch-down shorter than an impact
    (IMPACT_SECONDS) parts from it, which is no support (a leg reaching down twice in a leap:
    CMU 05_16's at 0.55 and 0.65 its size read as three coarse flights, and landed 12 frames early)."""
    if index + 1 >= len(pending):
        return False, n_frames - 1
    brief = (pending[index + 1][0] - pending[index][1] - 1) * dt < MIN_STANCE_SECONDS
    if not brief:
        return False, pending[index + 1][0] - 1
    last = index + 1
    while last + 1 < len(pending) and (pending[last + 1][0] - pending[last][1] - 1) * dt < IMPACT_SECONDS:
        last += 1
    return True, pending[last][1] - 1


def solve_flights(com_glued: np.ndarray, coarse: list[tuple[int, int]], lever: np.ndarray, dt: float,
                  gravity: float, first: int, lowest_foot: np.ndarray | None = None) -> list[tuple[int, int]]:
    """Each coarse flight (ballistic_flights) solved offline: the parabola through both contact
    ends that joins the supported motion best (refine_flight), in order. A touch-down too brief to
    be a support phase may be a false one, the feet reaching down mid-flight, unless a foot stood
    planted in it (``lever``: the COM's horizontal offset from the lowest pad, _planted_touch_down).
    A coarse flight in which another foot stands planted through the shortest stance
    (stance_inside; ``lowest_foot``: (F,) the foot of each frame's lowest pad) lands by half a
    stance after that stance starts. A later coarse flight that the solved one swallows is
    dropped; one that took off inside it but lands well after it was searched on a "stance" that
    was in the air, and is searched again from the solved landing, after the shortest stance (the
    impact's first frames would read as falls). So is the rest of a coarse flight the solved one
    lands a stance or more before (a run's two flights and the stance between them read as one at
    20 fps: its second flight was never searched)."""
    n_frames = len(com_glued)
    fitter = FlightFitter(com_glued, dt, gravity, first)
    pad_velocity = -np.diff(lever, axis=0) / dt  # the support's velocity relative to the COM
    stance_frames = shortest_stance(dt)
    landed_by = {}  # take-off -> the latest landing, where a stance inside its coarse flight says
    pending, solved = [], []
    coarse_landing = dict(coarse)
    for k, n in coarse:
        planted = stance_inside(pad_velocity, lowest_foot, k, n, stance_frames, dt, first, gravity)
        if planted is not None:
            n = landed_by[k] = min(n, planted + stance_frames // 2)
        pending.append((k, n))
    while pending:
        k, n = pending[0]
        earliest = solved[-1][1] + 1 if solved else first
        brief, latest = _search_bounds(pending, 0, n_frames, dt)
        latest = min(latest, landed_by.get(k, latest))
        if brief:  # land near this touch-down, or near the next take-off (the touch-down was false)
            planted = _planted_touch_down(pad_velocity, k, n, pending[1][0], dt, first)
            k2, n2, mismatch = _refine_across(fitter, pending, earliest, latest,
                                              _search_bounds(pending, 1, n_frames, dt)[1], may_be_false=not planted)
        else:
            k2, n2, mismatch = fitter.refine(k, n, earliest, latest)
        solved.append((k2, n2) if np.isfinite(mismatch) else (k, n))
        rest = pending[1:]
        landing = coarse_landing.get(k, n)  # a flight searched again (not coarse) lands where its search ended
        if landing > solved[-1][1] + stance_frames:  # landed a stance or more before its coarse flight
            rest = [(k, landing)] + rest  # did: the rest of that is searched again from the landing
        pending = _after_landing(com_glued, rest, solved[-1][1], stance_frames, dt, gravity)
    return solved


def after_first_landing(com_glued: np.ndarray, coarse: list[tuple[int, int]], landing: int, dt: float,
                        gravity: float) -> list[tuple[int, int]]:
    """The coarse flights of a take that starts in the air (started_in_air), from its first
    ``landing`` on, to solve again with nothing before it (solve_flights from ``landing``): what
    took off before it was its legs reaching down, and what takes off within the shortest stance
    after it, its impact read as a fall (a landing squat), as after any solved landing."""
    stance_frames = shortest_stance(dt)
    return _after_landing(com_glued, coarse, landing, stance_frames, dt, gravity, impact=stance_frames - 1)


def _after_landing(com_glued: np.ndarray, pending: list, landing: int, shortest_stance: int, dt: float,
                   gravity: float, impact: int = 0) -> list:
    """The coarse flights still to solve once a flight lands at ``landing``: those taking off
    before it, or ``impact`` frames after it, are swallowed, or, landing well after it, searched
    again from it (solve_flights), up to the next coarse flight's landing: a flight found again
    may take off before that one does and land inside it (CMU 05_16 resampled to 60 fps and cut
    in a leap: searched only up to the next take-off, its next leap had no landing and was read
    as stance, 68.5 % drift)."""
    pending = list(pending)
    swallowed = False
    while pending and pending[0][0] <= landing + impact:
        if pending[0][1] > landing + shortest_stance:
            stop = pending[1][1] if len(pending) > 1 else len(com_glued)
            again = ballistic_flights(com_glued[landing:stop], dt, gravity, first=0, start=shortest_stance)
            pending[:1] = [(landing + a, landing + b) for a, b in again]
            continue
        pending.pop(0)
        swallowed = True
    if swallowed:  # its landing's impact hid the frames after it from the take-off search
        return _hidden_takeoffs(com_glued, pending, landing, shortest_stance, dt, gravity) + pending
    return pending


def _hidden_takeoffs(com_glued: np.ndarray, pending: list, landing: int, shortest_stance: int, dt: float,
                     gravity: float) -> list:
    """Flights taking off between ``landing`` (a stance on) and a stance before the next coarse
    flight's take-off, searched again: a coarse flight swallowed at ``landing`` had hidden them
    behind its own landing's impact (CMU 09_06 cut in a flight at 30 fps: the fall into the first
    landing read as a flight 3-8, whose impact hid the next take-off at 9)."""
    next_takeoff, stop = pending[0] if pending else (len(com_glued), len(com_glued))
    again = ballistic_flights(com_glued[landing:stop], dt, gravity, first=0, start=shortest_stance)
    return [(landing + a, landing + b) for a, b in again if landing + a < next_takeoff - shortest_stance]


TAKEOFF_SPEED = 0.6  # m/s up: a take-off this fast (a run's: 0.8-1.3) is no landing read backwards (0-0.3)
HIGHEST_FALL = 1.5  # m: no one lands from a fall higher than this (an apex over a standing high jump's 0.7 m twice)


def started_in_air(com_glued: np.ndarray, dt: float, gravity: float, first: int,
                   flights: list[tuple[int, int]] = (), friction_demand: np.ndarray | None = None,
                   friction: float = FRICTION) -> tuple[int, float] | None:
    """(landing frame, landing velocity) of a take cut in the air at its start: read backwards,
    its first landing is a take-off whose parabola stays above the supported height to the clip's
    first frame, on a fall at least CUT_JUMP_HEIGHT high, or a smaller one (a run's flight cut
    three frames before its landing at 30 fps: a 0.7 cm fall read) whose landing's two readings
    agree: the rise read backwards and the touch-down's fall (_touchdown), within FALLS_AGREE of
    each other, and beyond the capture's jitter (JITTER). A supported body's own fast descent is
    no landing (CMU 05_06 cut in a stance: a 2.2 cm rise backwards, a 2.5 m/s fall forwards: a
    dancer's dip). The parabola may pass its apex and
    come down below the landing there (a take cut in the rising half of its flight, or the landing
    velocity read slow: CMU 02_04 cut at its jump's apex read 1.2 m/s, its parabola back under
    the landing 0.24 s before it, the clip starting 0.27 s before: one frame more at the start
    grounded the jump as stance, 63.1 % drift against 7.5). A take-off read backwards looks the
    same (the supported body drops as the feet leave, as it does in a landing's squat): where one
    of ``flights`` takes off within MIN_STANCE_SECONDS of that landing at TAKEOFF_SPEED or more
    upward, the take starts supported (CMU's runs, after their first stance), as it does where a
    reference pose leads the motion (``first`` > 0: the capture started standing) or the fall would
    be higher than HIGHEST_FALL (motion played too fast). Unless that stance cannot be one: a body
    in the air reaching a leg down (a leap's split) is read standing on a foot far from under it,
    and where the median frame before the landing would need more than ``friction`` of the
    ground's force sideways (``friction_demand``, (F,): the COM's horizontal offset from the lowest
    pad over its height above it), the take-off is the landing read forwards. None when it starts
    supported."""
    if first > 0:
        return None
    backwards = np.ascontiguousarray(com_glued[first:][::-1])
    unlanded: list = []
    ballistic_flights(backwards, dt, gravity, 0, unlanded=unlanded)
    if not unlanded:
        return None
    k, v_up = unlanded[0]
    fall = v_up * v_up / (2.0 * gravity)
    small = fall < CUT_JUMP_HEIGHT
    if fall < JITTER:  # a fall within the capture's jitter is none
        return None
    landing, v_landing = _touchdown(com_glued, first + len(backwards) - 1 - k, dt)
    if small and abs(v_landing) > FALLS_AGREE * v_up:
        return None
    if v_landing * v_landing / (2.0 * gravity) > HIGHEST_FALL:
        return None
    near = int(round(MIN_STANCE_SECONDS / dt))
    if friction_demand is not None and landing > first and np.median(friction_demand[first:landing]) > friction:
        return landing, v_landing
    if any(abs(k2 - landing) <= near and takeoff_velocity(com_glued, k2, dt, first) >= TAKEOFF_SPEED
           for k2, _ in flights):
        return None
    return landing, v_landing


PLANTED_SPREAD = 0.25  # of the body's speed: a planted pad's motion against the COM varies less (a stance's
# braking and push change a run's speed by ~10 %)
TELLING_SPEED = 1.0  # m/s: a body slower than a walk's pace moves its feet too little for their stillness to tell


def first_takeoff_is_a_landing(com_glued: np.ndarray, flights: list[tuple[int, int]], lever: np.ndarray,
                               lowest_foot: np.ndarray | None, dt: float, first: int) -> tuple[int, float] | None:
    """(landing frame, landing velocity) where the take's first flight (k, n) is a landing read
    as a take-off: it takes off sooner after the clip's start than any stance lasts
    (MIN_STANCE_SECONDS), and the foot it takes off from stays the lowest and planted from an
    impact after k through a stance (or the flight's end): its pad moves against the centre of
    mass at one velocity, the body's (within PLANTED_SPREAD of its speed, itself TELLING_SPEED or
    more). No foot left behind stays put while the body flies on; the clip fell onto it, and its
    first frames were in the air (the foot reaching down reads as a supported body rising). Read
    both ways, such a start looks like a flight over the stance after it: CMU 09_06 at 60 fps cut
    in a flight flew over its stance 4-17 and grounded every later flight out of phase, 23.4 %
    drift (the truth lands at ~5). ``lever``: (F, 2) the COM's offset from the lowest pad;
    ``lowest_foot``: (F,) that pad's foot. None otherwise."""
    if first > 0 or not flights or lowest_foot is None:
        return None
    k, n = flights[0]
    if (k - first) * dt >= MIN_STANCE_SECONDS:
        return None
    start = k + impact_frames(dt)
    stop = min(n, start + shortest_stance(dt))
    if stop - start < impact_frames(dt) or not (lowest_foot[start:stop + 1] == lowest_foot[k]).all():
        return None
    pad_velocity = -np.diff(lever[start:stop + 1], axis=0) / dt  # the pad's velocity against the COM
    body = -np.median(pad_velocity, axis=0)
    speed = math.hypot(body[0], body[1])
    if speed < TELLING_SPEED or not (np.hypot(*(pad_velocity + body).T) < PLANTED_SPREAD * speed).all():
        return None
    landing, v_landing = _touchdown(com_glued, k, dt)
    return (landing, v_landing) if v_landing < 0.0 else None


def _touchdown(com_glued: np.ndarray, guess: int, dt: float) -> tuple[int, float]:
    """(frame, velocity) of the touch-down ending a flight that began before the clip, near
    ``guess``: in the air the supported height follows the legs (the feet come down to meet the
    floor, and it rises), and from the touch-down on it is the body's own, which keeps falling at
    the flight's speed before the legs brake it. The touch-down is the first frame, from a
    frame before the guess to LANDING_SEARCH_SECONDS after it, at which the supported body falls
    at half its fastest there or faster. Its velocity: the median fall over the impact's frames
    (IMPACT_SECONDS) where they are two or more; each frame's fall there also holds the landing
    pad settling and the capture's jitter, and the fastest of them read CMU 06_15's jump shot
    falling at 2.98 m/s where its truth fell at 1.55 (23 cm too high at the clip's first frame).
    Under ~40 fps one frame's fall spans the impact and the braking in it, and the faster of the
    first two is kept."""
    step = np.diff(com_glued) / dt  # transition i -> i+1 at index i
    lo, hi = max(0, guess - 1), min(len(step), guess + max(3, int(round(LANDING_SEARCH_SECONDS / dt))))
    if hi <= lo:
        return guess, float(step[min(guess, len(step) - 1)]) if len(step) else 0.0
    fastest = float(step[lo:hi].min())
    if fastest >= 0.0:
        return guess, fastest
    n = lo + int(np.argmax(step[lo:hi] <= 0.5 * fastest))
    impact = int(round(IMPACT_SECONDS / dt))
    if impact >= 2 and n + impact <= len(step):
        return n, float(np.median(step[n:n + impact]))
    return n, float(step[n:n + 2].min())


def vertical_path(com_glued: np.ndarray, com_y: np.ndarray, glued_y: np.ndarray, flights: list[tuple[int, int]],
                  unlanded: list, dt: float, gravity: float, first: int,
                  leading: tuple[int, float] | None = None) -> tuple[np.ndarray, np.ndarray, list, bool]:
    """The carrier's height (F,): supported (``glued_y``, the lowest pad on the floor), and on each
    flight's parabola in the air, the feet kept above the floor. Returns (height, airborne mask,
    the flights, whether the take is cut in the air). A take cut in the air: after its last
    landing the body takes off (``unlanded``, from ballistic_flights) and does not come down
    before the clip ends, still above its take-off height (a parabola back below it with no
    landing found is a supported body read wrong), on a jump at least CUT_JUMP_HEIGHT high (with
    no landing to tell, a smaller hop is a foot point dipping and rising: CMU 01_08's last 75 ms).
    It keeps its take-off velocity under gravity to the end, and the flights gain (k, F - 1). A
    take cut in the air at its start (``leading``: its landing and landing velocity, from
    started_in_air) falls to that landing from its first frame, and the flights gain (first, n)
    in front: the flights found before its landing (its feet reaching down, its landing squat)
    are no flights."""
    n_frames = len(com_glued)
    y = glued_y.copy()
    airborne = np.zeros(n_frames, bool)
    if leading is not None:
        n, v_landing = leading
        flights = [(k, m) for k, m in flights if k >= n]
        back = np.arange(n - first, -1, -1) * dt  # seconds before the landing, frames first..n
        heights = com_glued[n] - v_landing * back - 0.5 * gravity * back * back
        y[first:n + 1] = np.maximum(heights - com_y[first:n + 1], glued_y[first:n + 1])
        airborne[first:n] = True
    for k, n in flights:  # the parabola through both contact ends: no pop at landing
        heights = flight_heights(com_glued, k, n, dt, gravity)
        y[k:n + 1] = np.maximum(heights - com_y[k:n + 1], glued_y[k:n + 1])
        airborne[k + 1:n] = True
    cut_in_air = False
    last_landing = flights[-1][1] if flights else (leading[0] if leading else None)
    if unlanded and unlanded[0][0] > (last_landing + impact_frames(dt) if last_landing is not None else first):
        k, v_up = unlanded[0]
        t = np.arange(n_frames - k) * dt
        rise_at_end = v_up * t[-1] - 0.5 * gravity * t[-1] * t[-1]  # above its take-off height at the end
        cut_in_air = bool(rise_at_end > 0.0) and v_up * v_up / (2.0 * gravity) >= CUT_JUMP_HEIGHT
    if cut_in_air:  # told by the window's slope, flown at the push's end
        v_up = max(v_up, _pushed_off(com_glued, k, dt, first))
        heights = com_glued[k] + v_up * t - 0.5 * gravity * t * t
        y[k:] = np.maximum(heights - com_y[k:], glued_y[k:])
        airborne[k + 1:] = True
        flights = flights + [(k, n_frames - 1)]
    if leading is not None:
        flights = [(first, leading[0])] + flights
    return y, airborne, flights, cut_in_air


def _pushed_off(com_glued: np.ndarray, k: int, dt: float, first: int) -> float:
    """The velocity at take-off frame ``k`` of a push-off that accelerates to it: the slope at
    ``k`` of a parabola fitted to the supported height over twice the take-off window (a straight
    line there lags the velocity the push-off reaches by its acceleration over half the window)."""
    start = max(first, k - 2 * floor_span(dt))
    if k - start < 3:
        return -np.inf
    t = (np.arange(start, k + 1) - k) * dt
    return float(np.polyfit(t, com_glued[start:k + 1], 2)[1])


def airborne_ranges(flights: list[tuple[int, int]], cut_in_air: bool, n_frames: int,
                    starts_in_air: bool = False) -> list[tuple[int, int]]:
    """The flights (k, n) as reported: [k + 1, n), the airborne frames; a take cut in the air is
    airborne through its last frame, and one that starts in the air from its first."""
    ranges = [(k + 1, n) for k, n in flights]
    if cut_in_air:
        ranges[-1] = (flights[-1][0] + 1, n_frames)
    if starts_in_air:
        ranges[0] = (flights[0][0], flights[0][1])
    return ranges


GRAVITY_FLIGHT_SECONDS = 0.3  # flights this long tell the gravity they fall under (shorter ones: a run's, which
# the search makes twice the capture's, misread it by 30-65 %)


def measured_gravity(com_glued: np.ndarray, flights: list[tuple[int, int]], dt: float, gravity: float) -> tuple[float | None, int]:
    """(the gravity the long flights fall under, over the one assumed; how many flights tell it):
    across each flight (k, n) at least GRAVITY_FLIGHT_SECONDS long, the velocity lost between the
    stance before take-off and after landing over its duration, their median. At the file's true
    scale it is 1 (CMU's jumps: 0.86-1.06); lengths read twice too long make it 2. None when no
    flight is long enough (walks, runs)."""
    before, after = floor_velocities(com_glued, dt), landing_velocities(com_glued, dt)
    ratios = [(before[k] - after[n]) / ((n - k) * dt * gravity) for k, n in flights
              if (n - k) * dt >= GRAVITY_FLIGHT_SECONDS and np.isfinite(before[k])]
    return (float(np.median(ratios)) if ratios else None), len(ratios)
