"""Pinning: the horizontal body step, frame to frame, that keeps what stands on the floor still.

Input: each contact pad's body-relative motion per frame transition, (F-1, points, 3), and its
bottom's height above the floor, (F, points); output: the carrier's horizontal step per
transition i-1 -> i, (F-1, 2) in x and z, and each point's robust weight. Metres, seconds, +Y
up; transition i is index i of the (F-1,) arrays, between frames i and i+1.
"""

from __future__ import annotations

import math

import numpy as np

from . import _native
from .feet import contact_displacements
from .model import COM_PRIOR_SECONDS, GRAVITY
from .signal import JITTER_SIGMA_SECONDS, WEIGHT_SMOOTH_FRAMES, frame_noise, low_pass

HEIGHT_SCALE = 0.02  # m: a pad's weight falls as a Gaussian of this sigma with its height above the floor
SPEED_SCALE = 0.15  # m/s: a pad sliding this fast against the consensus step counts half
ROBUST_ITERATIONS = 3  # reweightings of the robust step (the weights settle within three)
PRIOR_MIN_STEPS = 9  # transitions, at least, in the running median of the COM velocity: it outvotes four
# wrong steps, a run's flight (0.1-0.15 s) misread as stance at 20-30 fps, where 0.2 s holds 5-7 and two or
# three wrong steps carried the median (CMU 09_06 at 20 fps: 24 % drift; 5.4 % with nine)
TOE_HOLD_HEIGHT = 0.05  # m: a toe pad this near the floor may be planted (in flat-foot stance the calibrated
# heel pad carries the body, and the toe pads stand up to ~4 cm over the floor in that geometry) ...
TOE_HOLD_SPEED = 0.5  # m/s: ... when the pinned solution moves it this slowly (a swinging toe moves 2-5 m/s)
_NONE = np.empty(0)  # an empty buffer: the C pinning_steps' "not given"


def _sum_over_points(values: np.ndarray) -> np.ndarray:
    """The sum over axis 1 (the points), from 0 and in order: the C twins' order (numpy's own
    reduction order changes at 8 points and between versions)."""
    total = np.zeros(values.shape[:1] + values.shape[2:])
    for k in range(values.shape[1]):
        total += values[:, k]
    return total


class RobustPinning:
    """The robust pinning step of each transition: the points' motion weighted by how near the
    floor each is (``weight``) and, robustly, by how slowly it moves in the world under the step
    (a point sliding at SPEED_SCALE against it counts half), reweighted ROBUST_ITERATIONS times."""

    def __init__(self, delta: np.ndarray, weight: np.ndarray, dt: float, speed_scale: float = SPEED_SCALE,
                 iterations: int = ROBUST_ITERATIONS):
        self.delta, self.weight, self.dt = delta, weight, dt  # (F-1, K, 2), (F-1, K)
        self.speed_scale, self.iterations = speed_scale, iterations
        self.along, self.across = np.ascontiguousarray(delta[..., 0]), np.ascontiguousarray(delta[..., 1])
        self.weight_c = np.ascontiguousarray(weight)  # for the C twins

    def refine(self, step: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(steps, robust weights) reweighted from ``step`` (F-1, 2), every transition at once."""
        speedups = _native.speedups
        if speedups is not None:  # the same doubles, without numpy's passes over (frames, points) arrays
            out, robust = np.empty((len(step), 2)), np.empty(self.weight.shape)
            speedups.pinning_steps(self.along, self.across, self.weight_c, self.weight.shape[1],
                                   np.ascontiguousarray(step, dtype=np.float64), 0.0, 0.0, 0, float(self.dt),
                                   float(self.speed_scale), int(self.iterations), out, robust)
            return out, robust
        for _ in range(self.iterations):
            robust = self.robust_weights(slice(None), step)
            step = -_sum_over_points(robust[..., None] * self.delta) / _sum_over_points(robust)[:, None]
        return step, robust

    def robust_weights(self, rows, step: np.ndarray) -> np.ndarray:
        """(rows, K) each point's weight over 1 + (its world speed under ``step`` / speed_scale)^2,
        in place over one buffer (the operations of the C twins, in their order)."""
        x = self.along[rows] + step[:, 0:1]
        z = self.across[rows] + step[:, 1:2]
        x *= x
        z *= z
        x += z
        slide = np.sqrt(x, out=x)
        slide /= self.dt
        slide /= self.speed_scale
        slide *= slide
        slide += 1.0
        return self.weight[rows] / slide

    def sweep(self, start: np.ndarray, reverse: bool) -> np.ndarray:
        """(F-1, 2) the robust step of each transition, frame by frame, each started from the
        previous frame's (the next one's with ``reverse``); ``start`` for the first."""
        out = np.empty((len(self.along), 2))
        speedups = _native.speedups
        if speedups is not None:
            speedups.pinning_steps(self.along, self.across, self.weight_c, self.along.shape[1], _NONE,
                                   float(start[0]), float(start[1]), int(reverse), float(self.dt),
                                   float(self.speed_scale), int(self.iterations), out, _NONE)
            return out
        cur_x, cur_z = float(start[0]), float(start[1])
        frames = range(len(self.along) - 1, -1, -1) if reverse else range(len(self.along))
        dt, speed_scale = self.dt, self.speed_scale
        for i in frames:  # the same operations in the same order as the C loop
            a, c, w = self.along[i].tolist(), self.across[i].tolist(), self.weight_c[i].tolist()
            for _ in range(self.iterations):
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


def _supported_median(world_com: np.ndarray, supported: np.ndarray, window: int) -> np.ndarray:
    """(F-1, 2) the running median of the world COM step over ``window`` transitions, counting
    the ``supported`` ones only (a pad near the floor in both frames: in flight the pinning
    follows nothing). Where under half of a window is supported (a brief touch-down between two
    flights, whose pads may all slide), the nearest ``window`` supported transitions, before and
    after. Taken every few frames, linear between: it varies slowly."""
    stride = max(1, window // 6)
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
    return np.column_stack([np.interp(frames, centres, middle[:, axis]) for axis in range(2)])


def _within_friction(pinning: RobustPinning, step: np.ndarray, robust: np.ndarray, prior: np.ndarray,
                     com_steps: np.ndarray, dt: float, gravity: float) -> tuple[np.ndarray, np.ndarray]:
    """Friction bounds the ground's horizontal push to about the body's weight: within half the
    prior's window the COM cannot leave that median by more than g * window / 2 (~1 m/s), plus
    three sigmas of the solution's own frame-to-frame noise (jittery input deviates by noise
    alone). A step beyond it follows a point that slides (a toe rolling off, or skimming the floor
    as it leaves), not the support: there the body keeps the median velocity, ``prior``."""
    noise = frame_noise(np.cumsum(step + com_steps, axis=0))
    wild = np.hypot(*(step - prior).T) > gravity * COM_PRIOR_SECONDS / 2 * dt + 3.0 * np.sqrt(2.0) * noise
    if wild.any():
        step[wild] = prior[wild]
        robust[wild] = pinning.robust_weights(wild, prior[wild])
    return step, robust


def _agreed_median(prior: np.ndarray, world: np.ndarray, supported: np.ndarray, agree: np.ndarray,
                   window: int, com_steps: np.ndarray) -> np.ndarray:
    """``prior`` (F-1, 2) with each transition where the pinning's two sweeps disagree (``agree``
    False) given the running median of the world COM step (``world``) over the ``supported``
    transitions where they agree, when at least half of its ``window`` agrees: a local reading
    of the body's velocity, not one carried across a long disagreement from far away."""
    replace = ~agree & (np.convolve(agree.astype(float), np.ones(window) / window, "same") >= 0.5)
    if not replace.any():
        return prior
    out = prior.copy()
    out[replace] = (_supported_median(world, supported & agree, window) - com_steps)[replace]
    return out


def pinning_steps(delta3: np.ndarray, above_floor: np.ndarray, dt: float, com_steps: np.ndarray | None = None,
                  height_scale: float = HEIGHT_SCALE, speed_scale: float = SPEED_SCALE,
                  iterations: int = ROBUST_ITERATIONS, gravity: float = GRAVITY,
                  shares: np.ndarray | None = None, agreed_prior: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """Per frame transition (i-1 -> i), the horizontal body step that keeps planted points still,
    and the points' robust weights.

    Soft weights: a point counts by how near the floor it is (both frames) and, robustly,
    by how well it agrees with the consensus step (points sliding against it count less).
    The body's velocity is continuous: each frame's robust weights may start from the step of the
    frame before (a forward sweep) or after (a backward one) instead of from its own height-weighted
    mean, which a foot with three low points outvotes a foot with one (a fast foot landing beside
    the planted heel); where both directions agree, that step holds. With ``com_steps`` (F-1, 2),
    the body-relative motion of the centre of mass, a last pass starts the robust weights from the
    running median of the world COM velocity over COM_PRIOR_SECONDS (_supported_median): the body
    cannot change speed within a few frames, so a foot that touches down while still moving fast
    (a skimming heel strike) does not take the support from the foot that is planted, and a step
    that would leave that median by more than friction allows keeps it (_within_friction).
    Where the two sweeps disagree, that median is taken over the frames around them where they
    agree (``agreed_prior``; _agreed_median): the solution there is a guess, and a swinging heel
    read under a planted foot carries the median with it (CMU 06_15's jump shot drifted 3.8 %
    so, 2.0 now; 05_06 15.8, 10.5). ``shares`` (K,): each
    point's share of its kind on its foot (a five-toed foot's toe tips a fifth each), so that no
    foot outvotes another by the number of its points."""
    delta = delta3[..., [0, 2]]  # (F-1, K, 2) body-relative motion of the contact points
    low = np.maximum(above_floor[1:], above_floor[:-1])
    weight = np.exp(-0.5 * (np.maximum(low, 0.0) / height_scale) ** 2) + 1e-12
    if shares is not None:  # the five toe tips of one foot count as its toes, once
        weight *= shares
    step = -(weight[..., None] * delta).sum(axis=1) / weight.sum(axis=1, keepdims=True)
    pinning = RobustPinning(delta, weight, dt, speed_scale, iterations)
    step, robust = pinning.refine(step)
    agree = np.ones(len(step), bool)
    if len(step) > 1:
        forward = pinning.sweep(step[0], reverse=False)
        backward = pinning.sweep(step[-1], reverse=True)
        agree = np.hypot(*(forward - backward).T) < 0.5 * speed_scale * dt
        step, robust = pinning.refine(np.where(agree[:, None], forward, step))
        del forward, backward
    window = max(int(round(COM_PRIOR_SECONDS / dt)), PRIOR_MIN_STEPS) | 1
    if com_steps is not None and window >= 3 and len(step) > window:
        supported = low.min(axis=1) < height_scale
        world = step + com_steps
        prior = _supported_median(world, supported, window) - com_steps
        if agreed_prior:
            prior = _agreed_median(prior, world, supported, agree, window, com_steps)
        step, robust = pinning.refine(prior)
        step, robust = _within_friction(pinning, step, robust, prior, com_steps, dt, gravity)
    return step, robust


def pin_contacts(points: np.ndarray, com: np.ndarray, rotations: list | None, rolling: np.ndarray,
                 above_floor: np.ndarray, dt: float, gravity: float, first: int,
                 smoothed: str | None, shares: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(F-1, 2) pinning steps and (F-1, K) robust weights for body-relative ``points`` (F, K, 3),
    their pads rolling on ``rolling`` (contact_displacements) with their joints' ``rotations``,
    ``above_floor`` their bottoms' heights.

    Smoothed input at 30 fps and below keeps much of each frame's own noise after the 6 Hz
    filter (the kernel spans 1.3 frames), and weights found from it favour whichever point the
    noise moved along with the consensus (with 1 degree of jitter the paths came out 12 % short,
    2 % clean). The contact state changes no faster than ~40 ms: there the weights come from the
    motion smoothed over WEIGHT_SMOOTH_FRAMES, the step from those weights and each frame's own
    motion; where that steadier solution departs from its weighted mean (it kept its median
    velocity: a point slid), the step departs alike. Smoothed input keeps its running median
    whole (no agreed_prior): the filter's residual moves both sweeps alike, so they agree where
    both are wrong (jittered CMU 03_01 resampled to 50 fps lost 14 points of drift with it)."""
    displacements = contact_displacements(points, rotations, rolling)
    extra = math.sqrt(max(0.0, WEIGHT_SMOOTH_FRAMES ** 2 - (JITTER_SIGMA_SECONDS / dt) ** 2))  # frames
    if not (smoothed and extra > 0.1):
        return pinning_steps(displacements, above_floor, dt, com_steps=np.diff(com[:, [0, 2]], axis=0), gravity=gravity,
                             shares=shares, agreed_prior=not smoothed)
    steadier = contact_displacements(low_pass(points, dt, first, extra), rotations, rolling)
    steadier_com = low_pass(com, dt, first, extra)
    steady_step, weights = pinning_steps(steadier, above_floor, dt, gravity=gravity, shares=shares,
                                         com_steps=np.diff(steadier_com[:, [0, 2]], axis=0), agreed_prior=False)
    own_motion = displacements[..., [0, 2]] - steadier[..., [0, 2]]
    return steady_step - np.einsum("fk,fkc->fc", weights, own_motion) / weights.sum(axis=1)[:, None], weights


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
