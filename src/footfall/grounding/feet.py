"""Contact pads: how far below each contact joint the floor meets the foot, and how the pads
roll.

Each contact joint (ankle, toe, toe tip) is the centre of a pad of some radius, under which
PLANTAR_TISSUE of soft tissue meets the floor. The toe pads come from the rest pose; the heel's
is calibrated per clip from the supported body's falls (calibrate_feet). Canonical frame
(metres, +Y up); points are (frames, points, 3), body-relative; frames 0-based.
"""

from __future__ import annotations

import numpy as np

from .signal import smoothed

ANKLE_RADII = np.arange(0.0, 0.0801, 0.005)
PLANTAR_TISSUE = 0.015  # m of soft tissue under the foot's joints: they roll on it, and it is what meets the floor
_CALIBRATION_FRAMES = 24000  # the middle of a longer take is enough to calibrate on (200 s at 120 fps)
ROLLING_KINDS = ("ankle", "toe", "toe tip", "heel")  # the pads that roll on the plantar tissue

HEEL_FROM_FALLS = "from the supported body's falls"
HEEL_FLAT_SOLE = "the sole laid flat in stance (no heel pad changed the supported body's falls)"
HEEL_REST_POSE = "the rest pose's (no heel pad changed the supported body's falls, and the heel never settles)"


def pad_bottoms(points: np.ndarray, radii: np.ndarray) -> np.ndarray:
    """(frames, points) height of each pad's bottom, where the floor meets it: joint centres sit
    inside the foot, and the floor meets the tissue below them (CMU's captures hold their lowest
    joint centre 2-5 cm over their floor)."""
    return points[..., 1] - radii - PLANTAR_TISSUE


def rolling_radii(radii: np.ndarray, kinds) -> np.ndarray:
    """(points,) the radius each pad rolls on: its own plus the plantar tissue under the heel,
    the metatarsal heads and the toes (which sets how far its contact moves as the heel strikes
    and the toes turn at push-off); knees and hands roll on their pad alone."""
    return radii + np.array([PLANTAR_TISSUE if kind in ROLLING_KINDS else 0.0
                             for kind in (kinds or ("",) * len(radii))])


def _impossible_falls(lowest_ankle_pad: np.ndarray, lowest_other: np.ndarray, com: np.ndarray,
                      counted: np.ndarray, limit: float, dt: float) -> float:
    """The supported COM's summed downward acceleration beyond gravity (per frame squared, below
    ``limit`` = -g dt^2) over the ``counted`` frames, with the pads' lowest bottoms given."""
    glued = com - np.minimum(lowest_ankle_pad, lowest_other)
    second = np.diff(smoothed(glued, dt, 0), n=2)
    return float(np.maximum(limit - second, 0.0)[counted].sum())


def calibrate_feet(points: np.ndarray, com_y: np.ndarray, kinds, dt: float, gravity: float, first: int,
                   start: np.ndarray, stance: np.ndarray | None = None, how: list | None = None,
                   feet=None) -> np.ndarray:
    """The foot's contact geometry: the radius of the pad below each contact joint.

    Joint centres sit above the floor by different amounts (heel pad under the ankle, ball
    under the toe joint); a skeleton's rest pose does not say how much when loaded. With the
    wrong geometry the supported body bobs as contact rolls from heel to ball to toe, faster
    than gravity allows. The heel pad chosen leaves the least physically impossible motion:
    the smallest total of (smoothed) downward acceleration of the supported centre of mass
    beyond g, counted over the ``stance`` frames (flights break the rule whatever the feet).
    A grid search, shared by both feet, from ``start`` (the rest-pose radii); the toe joints
    keep their rest-pose radii (freeing them too overfits: docs/decisions.md).
    ``how``, when given, gets one of HEEL_FROM_FALLS, HEEL_FLAT_SOLE, HEEL_REST_POSE appended;
    ``feet``: per point, its foot (the flat-sole heel needs it)."""
    radii = np.asarray(start, float).copy()
    ankles = [k for k, x in enumerate(kinds or ()) if x == "ankle"]
    if not ankles:
        return radii
    frames = slice(first, None)
    heights, com = points[frames, :, 1], com_y[frames]
    counted = np.ones(len(heights), bool) if stance is None else stance[frames].copy()
    if len(heights) > _CALIBRATION_FRAMES:  # the middle of a long take is enough
        middle = slice((len(heights) - _CALIBRATION_FRAMES) // 2, (len(heights) + _CALIBRATION_FRAMES) // 2)
        heights, com, counted = heights[middle], com[middle], counted[middle]
    counted = counted[1:-1]
    limit = -gravity * dt * dt
    others = [k for k in range(len(radii)) if k not in ankles]
    lowest_other = (heights[:, others] - radii[others]).min(axis=1) if others else np.full(len(heights), np.inf)
    lowest_ankle = heights[:, ankles].min(axis=1)  # the ankles share one radius
    falls = (lowest_other, com, counted, limit, dt)

    best_radius = None  # None: keep the rest-pose radii (which may differ between the feet)
    best_cost = _impossible_falls((heights[:, ankles] - radii[ankles]).min(axis=1), *falls)
    evidence = False
    for radius in ANKLE_RADII:
        cost = _impossible_falls(lowest_ankle - radius, *falls)
        evidence |= abs(cost - best_cost) > 1e-12
        if cost < best_cost - 1e-12:
            best_radius, best_cost = radius, cost
    if not evidence and feet is not None:
        # no radius changes the falls: the toes alone can carry the body within gravity, whatever the heel
        # (an ankle joint 9.5-10.5 cm over the floor, as in Bandai Namco's captures). The sole is
        # then taken as flat in flat-foot stance, where the heel meets the floor with the toes,
        # unless that adds falls beyond gravity
        flat = _flat_sole_radius(points[frames], radii, kinds, feet)
        if flat is not None and _impossible_falls(lowest_ankle - flat, *falls) <= best_cost + 1e-12:
            best_radius = flat
    radii = radii.copy()
    if best_radius is not None:
        radii[ankles] = best_radius
    if how is not None:
        how.append(HEEL_FROM_FALLS if evidence else HEEL_FLAT_SOLE if best_radius is not None else HEEL_REST_POSE)
    return radii


FLAT_SOLE_SPREAD = 0.015  # m: a foot in flat-foot stance holds its heel this near its flattest height


def _flat_sole_radius(points: np.ndarray, radii: np.ndarray, kinds, feet) -> float | None:
    """The heel pad that makes each foot's sole flat where its toes carry the body: over the
    frames whose lowest pad is a toe's, the 5th percentile of its ankle's height above that pad's
    bottom (the flattest frames; heel-off only raises it). None without a flat-foot plateau: when
    the median lies more than FLAT_SOLE_SPREAD above it, the heel never settles (a forefoot
    runner's: in the jittered CMU runs the flat-sole heel went 8.9 -> 13.6 % at 60 fps)."""
    ankle_of_foot = {feet[k]: k for k, x in enumerate(kinds) if x == "ankle" and feet[k] >= 0}
    ankle_of = {k: ankle_of_foot[feet[k]] for k, x in enumerate(kinds)
                if x in ("toe", "toe tip") and feet[k] in ankle_of_foot}
    toes = list(ankle_of)
    if not toes:
        return None
    pads = points[..., 1] - radii
    lowest = pads.argmin(axis=1)
    rows = np.flatnonzero(np.isin(lowest, toes))
    if len(rows) < 10:
        return None
    carrying = lowest[rows]
    heel_above = points[rows, [ankle_of[int(k)] for k in carrying], 1] - pads[rows, carrying]
    flattest, typical = np.percentile(heel_above, [5, 50])
    if typical - flattest > FLAT_SOLE_SPREAD:
        return None
    return max(0.0, float(flattest))


def contact_displacements(points: np.ndarray, rotations: list | None, radii: np.ndarray) -> np.ndarray:
    """(frames-1, points, 3) body-relative motion of the material point at the bottom of each
    sphere: a sphere that rolls without slipping moves its centre by r * rotation, which a pinned
    joint centre misses (the heel-to-toe roll of a foot). ``rotations``: per point, its joint's
    (frames, 3, 3) world rotation."""
    delta = np.diff(points, axis=0)
    if rotations is None or not np.any(radii):
        return delta
    # the pad's bottom, -r * up at frame i, carried rigidly to frame i+1: R(i+1) R(i)^T (-r up).
    # Only the up column of R(i+1) R(i)^T is needed: sum_j R(i+1)[:, j] R(i)[1, j].
    for k, rotation in enumerate(rotations):
        after, before = rotation[1:], rotation[:-1]
        carried = after[:, :, 0] * before[:, 1, 0][:, None]
        carried += after[:, :, 1] * before[:, 1, 1][:, None]
        carried += after[:, :, 2] * before[:, 1, 2][:, None]
        carried *= -radii[k]
        delta[:, k] += carried
        delta[:, k, 1] += radii[k]
    return delta
