"""Terrain: the floor is where the feet stand. Each foot stands on footholds, each at a height
(its level); a flat take's footholds all stand at one level, the floor.

Input: each pad's bottom, body-relative (F, K), the pads' feet, and a first grounding on one flat
floor (its contact weights and flights, and where the pads stand in it); output: the footholds
and, per frame and pad, the level under it (F, K), metres above the floor, or None when every
foothold stands on one level.
A foothold is [first, last) frames of one foot planted; frames 0-based; metres, seconds, +Y up.
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass

import numpy as np

from .flights import MIN_STANCE_SECONDS
from .signal import mask_runs

BIAS_SAMPLES = 3  # links of one pairing of pad kinds, at least, to measure its disagreement on
DISAGREEMENT_MAX = 0.05  # m: the pads' own disagreement taken off the steps, at most (CMU's walks: 1-5 cm, 03_01's
# 4-5: at 3 cm its drift went 3.4 -> 17 %); a pairing's median beyond it holds real steps, all one way (a climb)
LEVEL_TOLERANCE = 0.1  # m: a step between two planted feet under this is no support above the other: a
# capture's feet disagree on one floor by up to 10 cm (CMU's dances and jumps: a foot on pointe, or landing on its
# heel, beside a flat one), and its floor drifts ~5 cm in 3 m; stairs rise 15-18 cm, a curb 10-15
STILL_SPEED = 0.8  # m/s: two feet whose pads move this slowly against each other both stand (a swing: 1-5 m/s)
SURFACE_MATCH = 0.05  # m: a level read this near one its chain has stood on is that surface, revisited (a step's
# reading scatters ~2 cm; terrain's distinct surfaces lie 5 cm apart and more: CMU's blocks 5-42 cm, stairs 15-18)
FOOTHOLD_SECONDS = 0.05  # a foot planted this long is a foothold (a heel strike's impact: ~40 ms)
HANDOVER_SECONDS = 0.35  # the double support between two feet's planted runs lies this near them (pass-1
# contact starts late on a foot landing on a step above the other, ends early on one left above)
FLOOR_SECONDS = 0.3  # the floor is the lowest level stood on this long, in all
AIRBORNE_TOGETHER_SECONDS = 0.3  # two feet still against each other through a flight this long flew together (a
# jump off both feet, a drop from a platform: a 0.44 m fall takes 0.3 s), which links no footholds across it; the
# flat reading's shorter "flights" are often steps onto or off a support, on which the feet stand (CMU 01_13's
# drop from 1.24 m, linked across its 0.4 s flight, kept the body 1.2 m up for the 7 s after it)


@dataclass(frozen=True)
class Foothold:
    foot: int  # index of the foot (BodyModel.feet)
    start: int  # first frame planted
    stop: int  # first frame after it
    height: float  # m above the floor: its level
    position: tuple[float, float]  # (x, z) world, metres: where the foot stands (its lowest pad's median)


def _relative_speed(motion: np.ndarray, feet: np.ndarray, a: int, b: int, dt: float) -> np.ndarray:
    """(F,) the slowest speed at which a pad of foot ``a`` moves against a pad of foot ``b`` (over
    ~40 ms): two planted pads stand still against each other whatever the body does. ``motion``:
    (F-1, K, 3) each pad's contact point's body-relative motion, rolling included (a heel strike
    and a toe-off turn the foot about the point that stays put)."""
    pa, pb = motion[:, feet == a], motion[:, feet == b]
    speed = np.zeros((len(motion) + 1, pa.shape[1], pb.shape[1]))
    speed[1:] = np.linalg.norm(pa[:, :, None, :] - pb[:, None, :, :], axis=3) / dt
    width = max(1, int(round(0.04 / dt)))
    kernel = np.ones(width) / width
    flat = speed.reshape(len(speed), -1)
    smooth = np.column_stack([np.convolve(flat[:, k], kernel, "same") for k in range(flat.shape[1])])
    return smooth.min(axis=1)


def _planted_runs(contact: np.ndarray, airborne: np.ndarray, feet: np.ndarray, dt: float,
                  first: int) -> list[tuple[int, int, int]]:
    """(start, stop, foot) of each run in which a foot's largest contact weight is over a half,
    outside the flights, at least FOOTHOLD_SECONDS long; in time order."""
    out = []
    for f in sorted(set(feet[feet >= 0].tolist())):
        planted = (contact[:, feet == f].max(axis=1) > 0.5) & ~airborne
        planted[:first] = False
        out += [(a, b, f) for a, b in mask_runs(planted) if (b - a) * dt >= FOOTHOLD_SECONDS]
    return sorted(out)


def _long_flights(airborne: np.ndarray, dt: float) -> np.ndarray:
    """(F,) the first grounding's airborne frames in flights of AIRBORNE_TOGETHER_SECONDS or more."""
    together = np.zeros(len(airborne), bool)
    for a, b in mask_runs(airborne):
        together[a:b] = (b - a) * dt >= AIRBORNE_TOGETHER_SECONDS
    return together


def _still_windows(speed: np.ndarray, together: np.ndarray, dt: float) -> list[tuple[int, int]]:
    """[start, stop) of each window FOOTHOLD_SECONDS or longer in which two feet stand still
    against each other (their slowest pads' relative speed under STILL_SPEED), outside the long
    flights (``together``, _long_flights): feet still against each other through those were in
    the air together."""
    return [(a, b) for a, b in mask_runs((speed < STILL_SPEED) & ~together) if (b - a) * dt >= FOOTHOLD_SECONDS]


def _handovers(runs: list, still: dict, airborne: np.ndarray, dt: float) -> tuple[list, list]:
    """The footholds (start, stop, foot) and the links between consecutive ones. From one foot's
    planted run to the next run, of another foot, the weight passes across a double support: the
    window in which the two feet stand stillest against each other (_still_windows; each frame
    counts 1 - speed / STILL_SPEED) within HANDOVER_SECONDS of the first one's end and the next
    one's start. A foot stepping down is the lowest, so planted on one floor, 0.3-0.5 s before it
    lands, while still coming down under STILL_SPEED (CMU 01_04: 0.6 m/s, its step read as 0).
    A window that starts after the earlier foot's run and runs on into its next foothold is that
    foothold's double support (the earlier foot has moved there), as one that starts in the later
    foot's previous foothold and ends before its run is that one's. Both feet stand there,
    whatever the body does: both runs are stretched over it (a foot that lands on a step above
    the other is planted before it is the lowest, where the first grounding's contact starts; one
    left on the step above stays planted after it stops being the lowest), and the link's frames
    are those of the window outside the first grounding's flights (which a step down may fake).
    A later run that starts where a first-grounding flight lands is searched from that flight's
    start: a foot planted on a support above the other is no pad near the flat floor, so when the
    lower foot lifts the flat reading falls (CMU 01_13 stepping onto a 0.37 m platform: a "flight"
    of 0.29 s, the double support 0.2 s before it; the platform read as the floor, 30 cm low).
    Consecutive runs of one foot within HANDOVER_SECONDS are one foothold; a foot's foothold after
    one of its own too brief to be a step's (a stance's last frames at a clip's start), another
    foot standing between them, hands over from that other foot's (_standing_other). Links
    (earlier, later, frames or None for a gap with no double support)."""
    reach = int(round(HANDOVER_SECONDS / dt))
    took_off = {landing: start for start, landing in mask_runs(airborne)}  # each flight's start, by its landing
    together = _long_flights(airborne, dt)
    windows = {pair: _still_windows(speed, together, dt) for pair, speed in still.items()}
    ends = {pair: [e for _, e in found] for pair, found in windows.items()}
    holds: list[list[int]] = []
    for run in sorted(runs):
        if holds and holds[-1][2] == run[2] and run[0] - holds[-1][1] <= reach:
            holds[-1][1] = max(holds[-1][1], run[1])
        else:
            holds.append(list(run))
    links = []
    next_start = _next_starts(holds)  # each foot's next foothold's start, from each index
    last_stop: dict[int, int] = {}  # each foot's latest stop among the footholds settled so far
    for i in range(1, len(holds)):
        if i >= 2:  # foothold i - 2 is settled: only i - 1 and i change below
            last_stop[holds[i - 2][2]] = max(last_stop.get(holds[i - 2][2], 0), holds[i - 2][1])
        earlier = i - 1
        b_start, b_stop, b_foot = holds[i]
        after = last_stop.get(b_foot, 0)
        if holds[earlier][2] == b_foot:
            # the same foot twice, the first too brief to be a step's (under the shortest human ground
            # contact): a stance's last frames at a clip's start, a touch, while another foot stood.
            # The handover is from that other foot's foothold if it still stands (CMU 03_01 resampled
            # to 72 fps: the right foot's last 4 frames at the start broke the chain there, and the
            # first block stood on the floor: drift 31.7 %)
            after = max(after, holds[earlier][1])
            brief = (holds[earlier][1] - holds[earlier][0]) * dt < MIN_STANCE_SECONDS
            earlier = _standing_other(holds, i, reach) if brief else None
            if earlier is None:
                links.append((i - 1, i, None))
                continue
        a_start, a_stop, a_foot = holds[earlier]
        # the window is this handover's only: after the later foot's previous foothold (where it stood
        # before, beside the same other foot), before the earlier foot's next one
        before = next_start[i + 1].get(a_foot, len(airborne))
        pair = tuple(sorted((a_foot, b_foot)))
        window = _double_support(windows[pair], ends[pair], still[pair], holds[earlier], holds[i], after, before, reach,
                                 took_off.get(b_start, b_start))
        frames = None
        if window is not None:
            s, e = window
            holds[i][0], holds[earlier][1] = min(b_start, s), max(a_stop, e)
            grounded = np.arange(s, e)[~airborne[s:e]]
            frames = grounded if len(grounded) else np.arange(s, e)
        links.append((earlier, i, frames))
    return [tuple(h) for h in holds], links


def _standing_other(holds: list, i: int, reach: int) -> int | None:
    """The latest foothold before ``holds[i]`` of another foot, when it still stands within
    ``reach`` frames of that one's start (its stop at or after the start less ``reach``); else None."""
    start, _, foot = holds[i]
    for j in range(i - 2, -1, -1):
        if holds[j][2] != foot:
            return j if holds[j][1] >= start - reach else None
    return None


def _next_starts(holds: list) -> list[dict[int, int]]:
    """Per index j (0..len), each foot's first start among holds[j:] (holds in order of start)."""
    out: list[dict[int, int]] = [{} for _ in range(len(holds) + 1)]
    for j in range(len(holds) - 1, -1, -1):
        out[j] = {**out[j + 1], holds[j][2]: holds[j][0]}
    return out


def _double_support(windows: list, ends: list, speed: np.ndarray, earlier: list, later: list, after: int,
                    before: int, reach: int, searched_from: int) -> tuple[int, int] | None:
    """The handover's window (_handovers) among ``windows`` of the two feet still against each
    other (in order and apart, as mask_runs gives them; ``ends``: their stops): near the earlier
    run's end and the later's start, or ``searched_from`` before it (``reach`` frames), within
    [``after``, ``before``), the stillest there (``speed``: their relative speed); None without one."""
    (a_start, a_stop, _), (b_start, b_stop, _) = earlier, later
    lo, hi = max(a_start, min(b_start, searched_from) - reach), min(b_stop, a_stop + reach)
    near, k = [], bisect.bisect_right(ends, lo)  # from the first that ends after lo
    while k < len(windows) and windows[k][0] < hi:
        if max(windows[k][0], after) < min(windows[k][1], before):
            near.append(windows[k])
        k += 1
    # one that starts after the earlier run and runs on into its next foothold is that one's (and the
    # converse): taken only when there is no other, since a link with none breaks the chain
    own = [(s, e) for s, e in near if not (e > before and s >= a_stop) and not (s < after and e <= b_start)]
    candidates = [(max(s, after), min(e, before)) for s, e in own or near]
    if not candidates:
        return None
    return max(candidates, key=lambda w: float(np.sum(1.0 - speed[max(w[0], lo):min(w[1], hi)] / STILL_SPEED)))


def _steps(holds: list, links: list, bottoms: np.ndarray, feet: np.ndarray) -> list:
    """Per link across a double support, the step from the earlier foothold's support to the
    later's: the difference of the two feet's lowest bottoms while both stand, less the pads' own
    disagreement. A landing heel beside a pushing-off toe reads a step wherever their pads'
    radii are off (by 1-5 cm in CMU's walks, the same way at every step: over a 16 s walk that adds
    up to 0.6 m), so the median step of each pairing of pad kinds is taken off its steps: real
    steps go up and down. Where they all go one way (a ladder, a staircase), the median holds the
    climb: the disagreement taken off is at most DISAGREEMENT_MAX (01_06's ladder read each of its
    steps 0.4-10 cm short, and a staircase of 17 cm steps would read flat). Pairings are per pair
    of limbs: a crawl's hand against a foot is no foot against a foot. None for a link without a
    double support."""
    by_foot = {f: bottoms[:, feet == f] for f in set(feet[feet >= 0].tolist())}
    raw, pairs = [], []
    for j, i, frames in links:
        if frames is None:
            raw.append(None)
            pairs.append(None)
            continue
        lower = {k: by_foot[holds[k][2]][frames] for k in (i, j)}
        raw.append(float(np.median(lower[i].min(axis=1) - lower[j].min(axis=1))))
        limbs = tuple(sorted((holds[i][2], holds[j][2])))
        pairs.append((limbs,) + tuple(int(np.bincount(lower[k].argmin(axis=1)).argmax()) for k in (i, j)))
    by_pair: dict[tuple, list[float]] = {}
    by_limbs: dict[tuple, list[float]] = {}  # a hand's pads are no foot's: pooled per pairing of limbs
    for r, p in zip(raw, pairs):
        if p is not None:
            by_pair.setdefault(p, []).append(r)
            by_limbs.setdefault(p[0], []).append(r)
    bias = {p: float(np.clip(np.median(same if len(same) >= BIAS_SAMPLES else by_limbs[p[0]]),
                             -DISAGREEMENT_MAX, DISAGREEMENT_MAX)) for p, same in by_pair.items()}
    return [None if r is None else r - bias[p] for r, p in zip(raw, pairs)]


def _levels_of(holds: list, links: list, steps: list) -> tuple[list[float], list[int]]:
    """Each foothold's height relative to the first of its chain, and its chain: footholds linked
    by double supports form one chain, each its link's step (_steps) above the last when the step
    is over LEVEL_TOLERANCE and the upper one bears the body alone at some time (_carries_alone);
    else on the same level (the feet's own noise on one floor, which would add up over a walk, or
    a foot held up). A level so reached within SURFACE_MATCH of one the chain has already stood on
    is that one: the same surface revisited (a walk back and forth over blocks, whose steps' errors
    added up to 20-30 cm over CMU 03_03's 38 s at 30 fps). A handover with no double support (a
    flight, a gap) starts another chain, since nothing measured links the heights across it (a
    flight's take-off and landing velocities are biased by the push-off and the impact by as much
    as its fall)."""
    levels, chains = [0.0] * len(holds), list(range(len(holds)))
    surfaces: dict[int, list[float]] = {}  # per chain (its first foothold's index), the distinct levels it stood on
    for (j, i, frames), step in zip(links, steps):
        if step is None:
            continue
        chains[i] = chains[j]
        if not _is_step(holds, j, i, step):
            levels[i] = levels[j]
            continue
        reached = levels[j] + step
        stood = surfaces.setdefault(chains[i], [0.0])  # a chain starts at 0
        nearest = min(stood, key=lambda level: abs(level - reached))
        levels[i] = nearest if abs(nearest - reached) <= SURFACE_MATCH else reached
        if levels[i] != nearest:
            stood.append(levels[i])
    return levels, chains


def _is_step(holds: list, earlier: int, later: int, step: float) -> bool:
    """Whether a link's ``step`` takes the later foothold to another level: over LEVEL_TOLERANCE,
    and the upper foothold bears the body alone at some time (_carries_alone)."""
    return abs(step) > LEVEL_TOLERANCE and _carries_alone(holds, later if step > 0 else earlier)


def _carries_alone(holds: list, k: int, frames: int = 2) -> bool:
    """Whether foothold ``k`` bears the body alone for a while (``frames`` or more with no other
    foot's foothold): a foot on a support above the other takes the weight when the other lifts;
    one held up against the standing leg (a dancer's retire, a foot on the knee) never does."""
    start, stop, foot = holds[k]
    covered = np.zeros(stop - start, bool)
    for a, b, f in holds:
        if f != foot and b > start and a < stop:
            covered[max(a, start) - start:min(b, stop) - start] = True
    return int(np.sum(~covered)) >= frames


def _anchored(levels: list[float], chains: list[int], durations: list[float]) -> np.ndarray:
    """Each chain's levels over its floor: the lowest level its footholds stand on FLOOR_SECONDS
    or more in all (within LEVEL_TOLERANCE); a take on the floor steps off it and comes back."""
    levels, chains, durations = np.asarray(levels), np.asarray(chains), np.asarray(durations)
    out = np.empty(len(levels))
    for chain in np.unique(chains):
        members = np.flatnonzero(chains == chain)
        order = members[np.argsort(levels[members])]
        floor = levels[order[0]]
        for k in order:  # the lowest level stood on long enough (a glitch's one foothold is not the floor)
            near = members[np.abs(levels[members] - levels[k]) <= LEVEL_TOLERANCE]
            if durations[near].sum() >= FLOOR_SECONDS:
                floor = float(np.median(levels[near]))
                break
        relative = levels[members] - floor
        # nothing stands under the floor: a level found below it is the floor, read through the feet's
        # own disagreement or stood too briefly to be a floor of its own (random angles read 14 cm
        # under it for 0.2 s, and the body's joints went under with it)
        out[members] = np.maximum(relative, 0.0)
    return out


def _places(holds: list, points: np.ndarray, translation: np.ndarray, heights: np.ndarray, feet: np.ndarray) -> np.ndarray:
    """(holds, 2) where each foothold (start, stop, foot, ...) stands: its foot's lowest pad by
    ``heights`` (F, K), its median world x, z over the foothold (``points`` (F, K, 3) body-relative,
    ``translation`` (F, 3) the carrier's)."""
    out = np.zeros((len(holds), 2))
    for k, (a, b, foot) in enumerate(hold[:3] for hold in holds):
        mine = np.flatnonzero(feet == foot)
        lowest = mine[np.argmin(heights[a:b][:, mine], axis=1)]
        out[k] = np.median(points[np.arange(a, b), lowest][:, [0, 2]] + translation[a:b, [0, 2]], axis=0)
    return out


FOOT_SAMPLES = 2000  # frames a foot's length is measured on, at most (evenly spread)
NETWORK_ROUNDS = 5  # the revisits read from the network's levels again (CMU 03_03 at 30 fps settles in two: a
# revisit the chain's reading put 10 cm apart comes within it; vertical 7.2 -> 6.5 cm)


def _foot_length(points: np.ndarray, feet: np.ndarray) -> float:
    """m: a foot's length, heel to toe tip: the median over the feet of each one's widest
    horizontal spread of pads (``points``, (F, K, 3)), its median over the frames (CMU's: 0.15 m
    between the ankle and the toe tip)."""
    frames = np.linspace(0, len(points) - 1, min(len(points), FOOT_SAMPLES)).astype(int)
    lengths = []
    for foot in sorted(set(feet[feet >= 0].tolist())):
        pads = points[frames][:, feet == foot][..., [0, 2]]
        if pads.shape[1] >= 2:
            spread = np.linalg.norm(pads[:, :, None, :] - pads[:, None, :, :], axis=3).max(axis=(1, 2))
            lengths.append(float(np.median(spread)))
    return float(np.median(lengths)) if lengths else 0.0


def _revisits(chain: np.ndarray, places: np.ndarray, levels: np.ndarray, reach: float, linked: set,
              block: int = 512) -> list[tuple[int, int]]:
    """Pairs (i, j), i > j, of footholds of one ``chain`` (their indices) that stand on one surface
    again: within ``reach`` of each other, read within LEVEL_TOLERANCE (a ladder's rung stands
    over the floor's spot, a box's top beside it), and not ``linked`` by a double support, which
    measures their step itself (feet side by side on a block's edge and the floor)."""
    out = []
    for start in range(0, len(chain), block):
        rows = chain[start:start + block]
        near = np.linalg.norm(places[rows][:, None, :] - places[chain][None, :, :], axis=2) < reach
        near &= np.abs(levels[rows][:, None] - levels[chain][None, :]) <= LEVEL_TOLERANCE
        near &= rows[:, None] > chain[None, :]
        out += [(int(rows[r]), int(chain[c])) for r, c in zip(*np.nonzero(near))
                if (int(chain[c]), int(rows[r])) not in linked]
    return out


def _least_squares(n: int, first: np.ndarray, second: np.ndarray, values: np.ndarray, start: np.ndarray) -> np.ndarray:
    """(n,) x minimising the sum over relations of (x[first] - x[second] - values)^2, by conjugate
    gradients on the relations' graph Laplacian from ``start`` (its solution is defined up to a
    constant per connected part: the chains are anchored after)."""
    def laplacian(x):
        r = x[first] - x[second]
        return np.bincount(first, r, n) - np.bincount(second, r, n)
    x = np.array(start, float)
    residual = np.bincount(first, values, n) - np.bincount(second, values, n) - laplacian(x)
    direction, size = residual.copy(), float(residual @ residual)
    for _ in range(2 * n):
        if size < 1e-24:
            break
        image = laplacian(direction)
        alpha = size / float(direction @ image)
        x += alpha * direction
        residual -= alpha * image
        new_size = float(residual @ residual)
        direction = residual + (new_size / size) * direction
        size = new_size
    return x


def _networked(holds: list, links: list, steps: list, read: list[float], chains: list[int], anchored: np.ndarray,
               places: np.ndarray, reach: float) -> list[float]:
    """Each chain's levels (_levels_of's ``read``) from everything measured between its footholds,
    by least squares, where the chain comes back to a surface it stood on (_revisits, within a
    foot's length ``reach``): each double support's step (none where _levels_of takes none) and
    each revisit's same height count alike. Read one after another, the steps' errors add up, and
    a real step under LEVEL_TOLERANCE reads as none: over CMU 03_03's 38 s back and forth over
    blocks 5-42 cm high the footholds' levels strayed 8.5 cm RMS from the truth at 120 fps and 11.4
    at 30 (revisits within SURFACE_MATCH of a level stood on did not catch it); 6.8 and 6.7 so. A
    chain that comes back to no surface keeps its reading. ``anchored``: the levels over each
    chain's floor, which the revisits are read from."""
    chains_arr = np.asarray(chains)
    linked = {(j, i) for (j, i, _), step in zip(links, steps) if step is not None}
    measured = [(i, j, step if _is_step(holds, j, i, step) else 0.0)
                for (j, i, _), step in zip(links, steps) if step is not None]
    first, second, values = [i for i, _, _ in measured], [j for _, j, _ in measured], [v for _, _, v in measured]
    out = np.array(read, float)
    revisiting = []
    for chain in np.unique(chains_arr):
        pairs = _revisits(np.flatnonzero(chains_arr == chain), places, np.asarray(anchored), reach, linked)
        if pairs:
            revisiting.append(chain)
            first += [i for i, _ in pairs]
            second += [j for _, j in pairs]
            values += [0.0] * len(pairs)
    if not revisiting:
        return list(out)
    solved = _least_squares(len(holds), np.array(first, int), np.array(second, int), np.array(values, float), out)
    keep = np.isin(chains_arr, revisiting)
    out[keep] = solved[keep]
    return list(out)


def footholds(motion: np.ndarray, bottoms: np.ndarray, feet, com_y: np.ndarray, contact: np.ndarray,
              airborne: np.ndarray, dt: float, gravity: float, first: int,
              placed: tuple[np.ndarray, np.ndarray] | None = None) -> list[tuple[int, int, int, float]] | None:
    """(start, stop, foot, level) of every foothold, or None when all stand on one level.
    ``motion``: (F-1, K, 3) the pads' contact points' body-relative motion (feet.contact_displacements);
    ``bottoms``: (F, K) their bottoms' heights; ``contact``, ``airborne``: a flat grounding's;
    ``com_y``: (F,) the body-relative centre of mass height; ``placed``: the pads body-relative
    (F, K, 3) and that grounding's translation (F, 3), where the footholds stand (_networked: a
    surface stood on again is one height)."""
    feet = np.asarray(feet if feet is not None else [-1] * bottoms.shape[1])
    if len(set(feet[feet >= 0].tolist())) < 2:
        return None
    runs = _planted_runs(contact, airborne, feet, dt, first)
    if len(runs) < 2:
        return None
    ids = sorted(set(feet[feet >= 0].tolist()))
    still = {(a, b): _relative_speed(motion, feet, a, b, dt) for i, a in enumerate(ids) for b in ids[i + 1:]}
    holds, links = _handovers(runs, still, airborne, dt)
    durations = [(b - a) * dt for a, b, _ in holds]
    steps = _steps(holds, links, bottoms, feet)
    read, chains = _levels_of(holds, links, steps)
    levels = _anchored(read, chains, durations)
    if np.all(np.abs(levels) <= LEVEL_TOLERANCE):
        return None
    if placed is not None:
        places, reach = _places(holds, *placed, bottoms, feet), _foot_length(placed[0], feet)
        for _ in range(NETWORK_ROUNDS):  # the revisits read again from the network's own levels, until they settle
            networked = _anchored(_networked(holds, links, steps, read, chains, levels, places, reach), chains,
                                  durations)
            if np.array_equal(networked, levels):
                break
            levels = networked
    return [(a, b, f, float(level)) for (a, b, f), level in zip(holds, levels)]


def placed(holds: list, points: np.ndarray, translation: np.ndarray, feet) -> list[Foothold]:
    """The footholds with where each stands: its foot's lowest pad's median world position over it."""
    feet = np.asarray(feet)
    places = _places(holds, points, translation, points[..., 1], feet)
    return [Foothold(int(foot), int(start), int(stop), round(float(level), 4), (round(float(x), 4), round(float(z), 4)))
            for (start, stop, foot, level), (x, z) in zip(holds, places)]


def level_field(holds: list, feet, n_frames: int, left: bool = False) -> np.ndarray:
    """(F, K) the level under each pad: its foot's foothold's while planted, the lower of the last
    and the next between them (a swinging foot is above both: stepping up, it is below the next
    until it lands), the nearest before the first and after the last; a pad of no foot (a knee,
    a hand) the lowest of the feet's. ``left``: each foot as if it had left its foothold at once
    (the level between it and the next, over the foothold's frames too): where a foot goes under
    its level while the hands hold the body, it has stepped off it (hanging.held_heights)."""
    feet = np.asarray(feet)
    per_foot = {}
    for f in sorted(set(feet[feet >= 0].tolist())):
        mine = sorted((a, b, level) for a, b, g, level in holds if g == f)
        field = np.full(n_frames, np.nan)
        if not mine:
            per_foot[f] = field
            continue
        field[:mine[0][0]] = mine[0][2]
        for (a, b, level), after in zip(mine, mine[1:] + [None]):
            field[a:b] = min(level, after[2]) if left and after is not None else level
            if after is not None:
                field[b:after[0]] = min(level, after[2])
            else:
                field[b:] = level
        per_foot[f] = field
    lowest = np.nanmin(np.column_stack(list(per_foot.values())), axis=1)
    lowest = np.where(np.isnan(lowest), 0.0, lowest)
    out = np.empty((n_frames, len(feet)))
    for k, f in enumerate(feet.tolist()):
        column = per_foot.get(f)
        out[:, k] = lowest if column is None else np.where(np.isnan(column), lowest, column)
    return out
