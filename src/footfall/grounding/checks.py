"""Physical plausibility checks on a grounding: a floor only pushes, so while supported the centre
of mass cannot fall faster than gravity.

Input: the world COM height (F,) and the flights (k, n); output: the likely frame rate and a
warning when the motion looks played too fast. Metres, seconds, g units where said.
"""

from __future__ import annotations

import numpy as np

from .flights import impact_frames, near_flights
from .signal import smoothed_acceleration

# Motion played too fast (a 30 fps take declared at 120 fps looks 16x harder in its accelerations)
# falls faster than gravity while supported; motion played too slow breaks no such law, so only a
# rate too high is told (docs/decisions.md, "frame rate").
RATE_CHECK_EXCESS = 0.5  # g: the support's mean fall beyond free fall that says so (true rates: <= 0.21)
RATE_CHECK_FRAMES = 12  # supported frames, at least, to judge
RATE_WITHIN_GRAVITY = 0.02  # g: the mean excess at which a lower rate is said to explain the falls
COMMON_RATES = (24, 25, 30, 48, 50, 60, 90, 100, 120, 144, 150, 180, 200, 240, 250, 300, 360, 480, 500, 960)


def supported_falls(com_y: np.ndarray, flights: list[tuple[int, int]], dt: float, gravity: float,
                    first: int) -> np.ndarray:
    """The world COM's downward acceleration, in g, on each supported frame: outside the flights
    (k, n) (the last frame on the floor, the first back on it) and the impact frames beside them,
    where joins kink, and the clip's ends; smoothed like the flight test."""
    margin = impact_frames(dt)
    supported = ~near_flights(len(com_y), flights, margin)
    supported[:first + margin] = False
    supported[len(com_y) - margin:] = False
    if len(com_y) < 3 or not supported.any():
        return np.zeros(0)
    return -smoothed_acceleration(com_y, dt, first)[supported] / gravity


RATE_WARNING = "while supported the body falls faster than gravity allows"


def is_rate_warning(warning: str) -> bool:
    """Whether a warning is frame_rate_check's."""
    return warning.startswith(RATE_WARNING)


def frame_rate_check(falls: np.ndarray, dt: float) -> tuple[float | None, str | None, float | None]:
    """(likely frame rate, warning, share) when the supported body falls faster than gravity
    allows (``falls``: from supported_falls): the rate is the highest common one at which it would
    not (0 when even 24 fps is too fast); the share, that of the accelerations at which it would
    not (the motion played slower, or its body smaller than read: lengths and accelerations alike).
    (None, None, None) when it does not, or on too few frames."""
    if len(falls) < RATE_CHECK_FRAMES:
        return None, None, None
    excess = float(np.mean(np.maximum(falls - 1.0, 0.0)))
    if excess <= RATE_CHECK_EXCESS:
        return None, None, None
    shares = np.geomspace(1.0, 1e-3, 301)
    within = np.mean(np.maximum(falls[None, :] * shares[:, None] - 1.0, 0.0), axis=1) <= RATE_CHECK_EXCESS
    share = float(shares[np.argmax(within)]) if within.any() else 0.0
    rate = 1.0 / dt
    # at rate c the same frames take (rate / c) times longer: accelerations scale by (c / rate)^2
    lower = [c for c in COMMON_RATES if c < rate * 0.99
             and np.mean(np.maximum(falls * (c / rate) ** 2 - 1.0, 0.0)) < RATE_WITHIN_GRAVITY]
    likely = float(max(lower)) if lower else 0.0
    named = (f"likely about {likely:g} fps, the highest common rate at which those falls stay within "
             f"gravity" if lower else "likely below 24 fps: even there those falls exceed gravity")
    return likely, (f"{RATE_WARNING} (by {excess:.1f} g on average "
                    f"over {len(falls)} supported frames, up to {np.percentile(falls, 99):.0f} g): the frame "
                    f"rate used, {rate:.4g} fps, looks too high; {named}. Check the file's Frame Time, or "
                    f"pass --fps"), share
