"""Grounding stage, gait: a steady walk's or run's stride (its period and length) and the leg
length that dynamic similarity gives them, which tells a child's gait from a tall adult's where
the file's units leave both possible. Canonical axes (+Y up, X/Z horizontal), metres at the scale read,
seconds; frames from ``first`` on.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

STRIDE_SECONDS = (0.3, 3.0)  # a stride's period: a toddler's fast run to a slow walk
STEADY = 0.9  # the feet's split correlates this well with itself one stride later in a steady gait
# (CMU's straight walks: 0.94-1.00; turns, side steps, dance: under 0.65)
REPEAT_TIE = 0.02  # a later lag repeating the split no better than this is a multiple of the stride
CADENCE_STEADY = 0.15  # a steady run's take-offs come this near their median interval, at most, as a share of
# it (running step times vary by 2-4 %; CMU's 1 s runs as a child's, read in inches: 0-3 %; read 2.2x too big,
# their flights come 33-61 % off it or too few to tell)
WALK_AIRBORNE = 0.25  # share of the frames airborne, at most, in a walk (runs: 0.43-0.65); above it a run
STRIDE_LAW = (2.5, 0.3)  # Alexander's relative stride length = c Fr^0.3 (c = 2.3 over mammals and
# humans; CMU's five steady walks at 120 and 30 fps: 2.3-2.7): lambda = s / L, Fr = v^2 / (g L)
RUN_STRIDE_LAW = (2.3, 0.3)  # a run's: Alexander's constant as published, not fitted here (a run strides
# shorter for its Froude number than a walk does: ~2.1 m at 3 m/s on 0.9 m legs; CMU's four runs at their
# true scale: 2.0-2.4, where the walk's 2.5 read their hips 0.47-0.68 m)


@dataclass(frozen=True)
class Stride:
    period_s: float  # one stride: a foot's touch-down to its next
    length: float  # the body's travel over it, in the units of ``translation``
    steadiness: float  # the feet's split against itself one stride later (1: the same)


def stride(foot_points: list[np.ndarray], translation: np.ndarray, frame_time: float) -> Stride | None:
    """The stride of a two-footed gait: the lag at which the horizontal split between the feet
    (each foot's points, relative to the carrier: (frames, points, 3)) best repeats after it has
    first reversed, and how far the carrier travels over that lag (its median). None without two
    feet or two strides' frames."""
    if len(foot_points) != 2:
        return None
    split = foot_points[0][:, :, [0, 2]].mean(axis=1) - foot_points[1][:, :, [0, 2]].mean(axis=1)
    split = split - split.mean(axis=0)
    shortest, longest = (int(round(s / frame_time)) for s in STRIDE_SECONDS)
    lags = np.arange(1, min(len(split) // 2, longest) + 1)
    if len(lags) <= shortest:
        return None
    correlation = _correlation(split, lags)
    reversed_at = np.flatnonzero(correlation < 0)
    if not len(reversed_at):
        return None
    after = correlation[reversed_at[0]:]
    peaks = np.flatnonzero((after >= np.roll(after, 1)) & (after >= np.roll(after, -1)))  # the ends count too
    best = reversed_at[0] + int(peaks[np.argmax(after[peaks] >= after.max() - REPEAT_TIE)])  # one stride, not two
    lag = int(lags[best])
    if lag < shortest:
        return None
    return Stride(lag * frame_time, travel(translation, lag), float(correlation[best]))


def cadence_stride(flights: list[tuple[int, int]], translation: np.ndarray, frame_time: float,
                   first: int) -> Stride | None:
    """A run's stride from its flights' cadence, where the feet's split is too short to repeat (a
    1 s run): two steps, from a take-off to the next but one, and the carrier's travel over them.
    Only where three take-offs or more come at a steady interval (CADENCE_STEADY); None otherwise.
    ``flights``: (k, n) per flight, frames of ``translation`` (the whole clip's)."""
    takeoffs = np.array([k for k, _ in flights if k > first])
    if len(takeoffs) < 3:
        return None
    steps = np.diff(takeoffs)
    step = float(np.median(steps))
    spread = float(np.max(np.abs(steps - step))) / step
    lag = int(round(2 * step))
    if spread > CADENCE_STEADY or lag >= len(translation) - first:
        return None
    return Stride(lag * frame_time, travel(translation[first:], lag), 1.0 - spread)


def travel(translation: np.ndarray, lag: int) -> float:
    """How far the carrier travels over ``lag`` frames: the median over the frames that allow it."""
    return float(np.median(np.linalg.norm(translation[lag:, [0, 2]] - translation[:-lag, [0, 2]], axis=1)))


def _correlation(series: np.ndarray, lags: np.ndarray) -> np.ndarray:
    """(lags,) the (frames, 2) ``series``' correlation with itself ``lag`` frames on, over the
    frames both cover: the products' sums from one FFT, the energies from cumulative sums."""
    n = len(series)
    size = 1 << int(np.ceil(np.log2(2 * n)))
    spectrum = np.fft.rfft(series, size, axis=0)
    products = np.fft.irfft(spectrum * np.conj(spectrum), size, axis=0)[:n].sum(axis=1)
    energy = np.concatenate([[0.0], np.cumsum(np.sum(series ** 2, axis=1))])
    early, late = energy[n - lags], energy[n] - energy[lags]  # frames [0, n - lag) and [lag, n)
    return products[lags] / np.maximum(np.sqrt(early * late), 1e-12)


def similar_leg_length(walk: Stride, leg: float, gravity: float, law: tuple[float, float] = STRIDE_LAW) -> float:
    """The hip height, in metres, at which a gait of this stride is a human's by dynamic
    similarity (``leg``: the hip height in the units of the stride's length, at any scale;
    ``law``: STRIDE_LAW for a walk, RUN_STRIDE_LAW for a run): with
    lambda = s / L, which the scale cancels in, and Fr = lambda^2 L / (g T^2), the law lambda =
    c Fr^a gives L = g T^2 lambda^(1/a - 2) / c^(1/a); gravity fixes the metre."""
    c, a = law
    relative = walk.length / leg
    return float(gravity * walk.period_s ** 2 * relative ** (1.0 / a - 2.0) / c ** (1.0 / a))
