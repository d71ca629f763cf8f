"""Low frame rates: below UPSAMPLE_BELOW_FPS footfall grounds the pose interpolated to
UPSAMPLE_TO_FPS (kinematics.interpolated), and reads its result back at the input's own frames.

Frames 0-based; frames before ``first`` (a reference pose) are kept as they are, and input frame
f >= first is frame first + (f - first) * k of the interpolated motion. Ranges stay half-open
[start, stop): each becomes the input's frames inside it.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from .model import GroundingResult
from .signal import jitters

# At 20 fps a run's flight spans one or two frames and a touch-down's impact (~40 ms) less than one,
# while the contact and flight stages place every event on a frame. Measured on the shared clips
# decimated (docs/decisions.md, "Low frame rates"): interpolated to 120 fps, the generalisation
# suite at 20 fps gains in every family (whole takes 4.8 -> 3.4 % median drift, none over 10 %
# where 4 were; loops 6.0 -> 3.4), but at 24 fps it is mixed (41 cases better, 39 worse; the dances'
# landings, smoothed by the spline, land their leaps late) and at 30 fps worse (40 better, 55 worse).
# So it applies to 20 fps text-to-motion output and slower, not to film's 23.976 and 24 fps.
UPSAMPLE_BELOW_FPS = 22.0  # fps
# A loop's cycle (a game's walk or run: copies of it laid end to end, its joins given) has no leaps to
# lose: interpolated, the suite's 12 cycles at 30 fps miss their stride by 3.99 -> 3.02 % (median; the
# fast run 09_06 8.2 -> 2.5, none over 4 %), at 24 fps 4.02 -> 3.12 (3 runs over 4 % -> 0), at 40 fps
# 3.32 -> 3.12, but at 60 fps 2.68 -> 3.36.
CYCLE_BELOW_FPS = 31.0  # fps: 30 fps and slower (29.97 video, 25, 24)
UPSAMPLE_TO_FPS = 120.0  # fps: the rate the stages were built and measured at (CMU's)
MIN_FRAMES = 4  # frames of motion, at least, for a spline through them


def upsample_factor(frame_time: float, n_frames: int, first: int, smooth: bool | None, com: np.ndarray,
                    gravity: float, joins: tuple[int, ...] = ()) -> int:
    """Frames of the interpolated motion per input frame: 1 (none) at UPSAMPLE_BELOW_FPS and over
    (CYCLE_BELOW_FPS for a loop's copies, ``joins`` given), on fewer than MIN_FRAMES frames of
    motion, on input asked to be smoothed, and on input that jitters (``com`` (F, 3), the
    body-relative centre of mass: signal.jitters): a pose estimate's noise, interpolated, reads as
    motion, and its filter is judged at the input's own rate."""
    rate = 1.0 / frame_time
    if rate >= (CYCLE_BELOW_FPS if joins else UPSAMPLE_BELOW_FPS) or n_frames - first < MIN_FRAMES or smooth:
        return 1
    if smooth is None and jitters(com, frame_time, gravity, first, joins) is not None:
        return 1
    return max(1, math.ceil(UPSAMPLE_TO_FPS / rate - 1e-9))


def fine_frames(n_frames: int, first: int, k: int) -> np.ndarray:
    """(n_frames,) the interpolated motion's frame at each input frame."""
    return np.concatenate([np.arange(first), first + k * np.arange(n_frames - first)])


def fine_joins(joins: tuple[int, ...], first: int, k: int) -> tuple[int, ...]:
    """A loop's joins (the first frame of each copy after the first) in the interpolated motion."""
    return tuple(int(first + (j - first) * k) for j in joins)


def read_at(result: GroundingResult, at: np.ndarray) -> GroundingResult:
    """``result`` at its frames ``at`` (increasing), renumbered 0 .. len(at) - 1: each per-frame array
    there, each range [a, b) the frames of ``at`` inside it (one with none dropped; two that then
    meet, parted by frames ``at`` leaves out, one), the footholds alike."""
    def inside(ranges: list[tuple[int, int]]) -> list[tuple[int, int]]:
        out: list[tuple[int, int]] = []
        for a, b in ((int(np.searchsorted(at, a)), int(np.searchsorted(at, b))) for a, b in ranges):
            if b > a and out and a <= out[-1][1]:
                out[-1] = (out[-1][0], max(b, out[-1][1]))
            elif b > a:
                out.append((a, b))
        return out

    holds = [replace(h, start=int(np.searchsorted(at, h.start)), stop=int(np.searchsorted(at, h.stop)))
             for h in result.footholds]
    return replace(result, translation=result.translation[at], contact=result.contact[at],
                   airborne=result.airborne[at], flights=inside(result.flights),
                   clearance=None if result.clearance is None else result.clearance[at],
                   grips=inside(result.grips), seats=inside(result.seats),
                   within_friction=inside(result.within_friction),
                   footholds=[h for h in holds if h.stop > h.start])


def at_input_frames(result: GroundingResult, n_frames: int, first: int, k: int) -> GroundingResult:
    """``result``, found on the motion interpolated k-fold, at the input's ``n_frames`` frames
    (read_at: a flight between two input frames leaves none of them in the air, and is dropped;
    two parted by a touch-down between two input frames are one), the toes held counted in the
    input's transitions."""
    return replace(read_at(result, fine_frames(n_frames, first, k)), toes_held=int(round(result.toes_held / k)),
                   upsampled_by=k)
