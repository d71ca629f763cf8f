"""Sitting: where the feet cannot be what carries the body (sitting on a platform's edge, legs
dangling), the seat does, and holds the carrier's height (hanging.held_heights, anchored at the
carrier).

Input: the pads (F, K, 3) and their bottoms (F, K), body-relative, the COM (F, 3), the path the
feet give (F, 2) and the airborne frames; output: the seats, [start, stop) frames. Metres,
seconds, +Y up, x and z horizontal; frames 0-based.
"""

from __future__ import annotations

import numpy as np

from .momentum import PENDULUM_MIN_HEIGHT
from .signal import mask_runs

SUPPORT_BAND = 0.02  # m: the pads this near the lowest one make the base of support
SEAT_SECONDS = 0.5  # a seat lasts this long at least; the balance is averaged over twice this
UNBALANCE = 0.25  # g: the mean horizontal acceleration a base of support would give, and the body does not show,
# above which the feet are not what carries it (CMU's flat takes: at most 0.17 g, a 1 s mean; sitting on a
# platform's edge, legs dangling: 0.4-2.5 g)


def _outside_support(pads: np.ndarray, bottoms: np.ndarray, com: np.ndarray) -> np.ndarray:
    """(F, 2) the COM's horizontal offset from the nearest point of its base of support (the
    pads within SUPPORT_BAND of the lowest, and the segments between them), 0 inside it (as
    near as the segments tell)."""
    n_frames, n_pads = bottoms.shape
    on = bottoms <= bottoms.min(axis=1, keepdims=True) + SUPPORT_BAND
    nearest = np.full(n_frames, np.inf)
    offset = np.zeros((n_frames, 2))
    for i in range(n_pads):
        for j in range(i, n_pads):
            span = pads[:, j] - pads[:, i]
            t = np.clip(np.sum((com - pads[:, i]) * span, axis=1) / np.maximum(np.sum(span * span, axis=1), 1e-12), 0, 1)
            gap = com - (pads[:, i] + t[:, None] * span)
            distance = np.linalg.norm(gap, axis=1)
            better = on[:, i] & on[:, j] & (distance < nearest)
            nearest = np.where(better, distance, nearest)
            offset[better] = gap[better]
    return offset


def _window_mean(series: np.ndarray, width: int) -> np.ndarray:
    """(F, ...) the mean over ``width`` frames centred on each (fewer at the ends)."""
    padded = np.concatenate([np.zeros((1,) + series.shape[1:]), np.cumsum(series, axis=0)])
    index = np.arange(len(series))
    lo, hi = np.clip(index - width // 2, 0, len(series)), np.clip(index + width // 2 + 1, 0, len(series))
    return (padded[hi] - padded[lo]) / (hi - lo).reshape((-1,) + (1,) * (series.ndim - 1))


def _tipping(pads: np.ndarray, bottoms: np.ndarray, com: np.ndarray, airborne: np.ndarray,
             gravity: float) -> np.ndarray:
    """(F, 2) m/s^2: the horizontal acceleration the ground would give the body if the feet
    carried it (the inverted pendulum: g times the COM's offset from the base of support over its
    height); 0 in the air."""
    offset = _outside_support(pads[..., [0, 2]], bottoms, com[:, [0, 2]])
    height = np.maximum(com[:, 1] - bottoms.min(axis=1), PENDULUM_MIN_HEIGHT)
    demand = gravity * offset / height[:, None]
    demand[airborne] = 0.0
    return demand


def _shown_acceleration(world: np.ndarray, width: int, dt: float) -> np.ndarray:
    """(F, 2) the body's mean horizontal acceleration over ``width`` frames centred on each: the
    change of its velocity (over 0.1 s at each end) across them."""
    velocity = _window_mean(np.gradient(world, dt, axis=0), max(1, int(round(0.1 / dt))))
    index = np.arange(len(world))
    lo, hi = np.clip(index - width // 2, 0, len(world) - 1), np.clip(index + width // 2, 0, len(world) - 1)
    return (velocity[hi] - velocity[lo]) / np.maximum(hi - lo, 1)[:, None] / dt


def _widened(runs: list[tuple[int, int]], off_balance: np.ndarray, first: int) -> list[tuple[int, int]]:
    """The runs, each run on over the frames next to it that are ``off_balance``, overlaps merged."""
    out: list[tuple[int, int]] = []
    for a, b in runs:
        while a > first and off_balance[a - 1]:
            a -= 1
        while b < len(off_balance) and off_balance[b]:
            b += 1
        if out and a < out[-1][1]:
            out[-1] = (out[-1][0], max(b, out[-1][1]))
        else:
            out.append((a, b))
    return out


def seats(pads: np.ndarray, bottoms: np.ndarray, com: np.ndarray, path: np.ndarray, airborne: np.ndarray,
          dt: float, gravity: float, first: int, held: list[tuple[int, int]] = ()) -> list[tuple[int, int]]:
    """[start, stop) of each run of SEAT_SECONDS or more in which the feet cannot carry the body:
    over 2 SEAT_SECONDS the ground would throw the body over at more than UNBALANCE g on average
    if they did (_tipping), and the body (``path``, (F, 2), the carrier's, the feet's reading)
    does not accelerate so. Outside ``held`` (grips: the hands carry it there). Each seat runs on
    over the frames next to it that are off balance themselves (the mean blurs its edges)."""
    if len(com) < 3:
        return []
    demand = _tipping(pads, bottoms, com, airborne, gravity)
    width = max(3, int(round(2 * SEAT_SECONDS / dt)))
    demanded = _window_mean(demand, width)
    shown = _shown_acceleration(path + com[:, [0, 2]], width, dt)
    limit = UNBALANCE * gravity
    unsupported = (np.linalg.norm(demanded, axis=1) > limit) & (np.linalg.norm(demanded - shown, axis=1) > limit)
    off_balance = np.linalg.norm(demand, axis=1) > limit  # frame by frame: where each seat begins and ends
    unsupported[:first] = False
    for a, b in held:
        unsupported[a:b] = off_balance[a:b] = False
    return _widened([(a, b) for a, b in mask_runs(unsupported) if (b - a) * dt >= SEAT_SECONDS], off_balance, first)
