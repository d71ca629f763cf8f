"""Hanging from the hands: where a body hangs from a bar (monkey bars, a climbing frame), the
hands hold still, not the feet.

Input: the pinned horizontal path (F, 2), the body-relative COM, the two hands (F, 2, 3) and the
head's top height (F,); output: the path with the grips' frames replaced and the grips taken,
each [start, stop) of frames held. Metres, seconds, +Y up; frames 0-based.
"""

from __future__ import annotations

import numpy as np

from .model import FRICTION, GRAVITY
from .signal import low_pass, mask_runs, smoothed_acceleration

GRIP_RIGIDITY = 0.5  # m/s: two hands holding one bar keep their distance (a walk swings them apart at 1-2 m/s)
GRIP_SECONDS = 0.1  # over this long (the hands' relative speed), and a grip lasts at least this long
GRIP_MIN_FRAMES = 5  # a grip shorter than this is too short to measure an acceleration over


def grip_candidates(hands: np.ndarray, head_height: np.ndarray, dt: float, first: int) -> list[tuple[int, int]]:
    """Transition ranges [a, b) (frames a..b held) in which the body may hang from its hands: both hands above the head's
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
    later frames shifted to stay continuous. Returns the grips taken, as [start, stop) frames."""
    taken = []
    middle = hands[:, :, [0, 2]].mean(axis=1)
    for a, b in grip_candidates(hands, head_height, dt, first):  # transitions a..b-1: frames a..b
        if b - a < GRIP_MIN_FRAMES:
            continue
        held = horizontal[a] - (middle[a:b + 1] - middle[a])
        feet_effort = _mean_square_acceleration(horizontal[a:b + 1] + com_h[a:b + 1], dt)
        grip_effort = _mean_square_acceleration(held + com_h[a:b + 1], dt)
        if feet_effort > (FRICTION * gravity) ** 2 and grip_effort < feet_effort:
            shift = held[-1] - horizontal[b]
            horizontal[a:b + 1] = held
            horizontal[b + 1:] += shift
            taken.append((a, b + 1))  # frames a..b held
    return taken


def _mean_square_acceleration(path: np.ndarray, dt: float) -> float:
    """Mean over frames of a (frames, 2) horizontal path's squared acceleration (smoothed)."""
    return float(sum(np.mean(smoothed_acceleration(path[:, axis], dt, 0) ** 2) for axis in range(path.shape[1])))


def hang(horizontal: np.ndarray, com_h: np.ndarray, hands: np.ndarray | None, head_height: np.ndarray | None,
         dt: float, first: int, gravity: float, smoothed: str | None) -> list[tuple[int, int]]:
    """hang_from_grips on the hands and head (low-passed like the rest when the input was); no grip
    without them (no hands or head named, or --no-hang)."""
    if hands is None or head_height is None:
        return []
    if smoothed:
        hands, head_height = low_pass(hands, dt, first), low_pass(head_height, dt, first)
    return hang_from_grips(horizontal, com_h, hands, head_height, dt, first, gravity)
