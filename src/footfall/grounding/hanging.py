"""Hanging from the hands: where a body hangs from a bar (monkey bars, a climbing frame), the
hands hold still, not the feet: the path and the height.

Input: the pinned horizontal path (F, 2) and the carrier's height (F,), the body-relative COM, the
two hands (F, 2, 3) and the head's top height (F,); output: both with the grips' frames replaced,
the grips taken and the falls after a release, each [start, stop) of frames. Metres, seconds, +Y
up; frames 0-based.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .flights import shortest_stance, takeoff_velocity
from .model import FRICTION, GRAVITY
from .signal import low_pass, mask_runs, physics_window, smoothed_acceleration
from .terrain import LEVEL_TOLERANCE

CHIN_SHARE = 0.3  # of the head top's height over the carrier: the chin lies this far below the top (an adult's
# head top 0.75 m over the hips, the chin 0.22 m under it); a bar is held at the chin or above
GRIP_RIGIDITY = 0.5  # m/s: two hands holding one bar keep their distance (a walk swings them apart at 1-2 m/s)
GRIP_SECONDS = 0.1  # over this long (the hands' relative speed), and a grip lasts at least this long
PUSH_SHARE = 0.5  # of the take-off speed a flight's duration needs (g T / 2, landing level): less is no jump
GRIP_MIN_FRAMES = 5  # a grip shorter than this is too short to measure an acceleration over


def grip_candidates(hands: np.ndarray, head_height: np.ndarray, dt: float, first: int) -> list[tuple[int, int]]:
    """Transition ranges [a, b) (frames a..b held) in which the body may hang from its hands: both hands above the
    chin (CHIN_SHARE of the head's top's height below it: a bar held in a chin-up, or overhead), keeping their
    distance (GRIP_RIGIDITY over GRIP_SECONDS), for at least GRIP_SECONDS."""
    left, right = hands[:, 0], hands[:, 1]
    overhead = np.minimum(left[:, 1], right[:, 1]) > (1.0 - CHIN_SHARE) * head_height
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
                    dt: float, first: int, gravity: float = GRAVITY,
                    candidates: list[tuple[int, int]] | None = None) -> list[tuple[int, int]]:
    """Where the body hangs from its hands (a bar, monkey bars), the hands hold still, not the
    feet. In each grip candidate (grip_candidates) the horizontal path that keeps the hands' mean
    still replaces the feet's when the feet's would push the centre of mass harder than friction
    allows (RMS horizontal acceleration over FRICTION * g: it follows a swinging leg as if it
    stood) and the grip's accelerates it less. ``horizontal`` (frames, 2) is changed in place,
    later frames shifted to stay continuous. ``candidates``: grip_candidates' answer, when known.
    Returns the grips taken, as [start, stop) frames."""
    taken = []
    middle = hands[:, :, [0, 2]].mean(axis=1)
    if candidates is None:
        candidates = grip_candidates(hands, head_height, dt, first)
    for a, b in candidates:  # transitions a..b-1: frames a..b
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
    """Mean over frames of a (frames, 2) horizontal path's squared acceleration over ~75 ms (the
    physics window): smoothed (smoothed_acceleration) where the window spans 5 frames or more;
    where it spans fewer (30 fps and below) the 3-point second difference, over 2 frames (67 ms
    at 30 fps), not two central differences' 4 (133 ms), which read a path half as hard as at
    120 fps: CMU 01_08's grip of 2.2 s needed 11 (m/s^2)^2 at 30 fps against friction's 24 and
    was read as a seat (82 now; 77 at 120 fps), and 01_14 at 20 fps started on a seat 0.9 m up,
    not hanging from the bars."""
    if physics_window(dt) < 5 and len(path) > 2:
        return float(np.mean(np.sum((np.diff(path, n=2, axis=0) / (dt * dt)) ** 2, axis=1)))
    return float(sum(np.mean(smoothed_acceleration(path[:, axis], dt, 0) ** 2) for axis in range(path.shape[1])))


def held_heights(height: np.ndarray, standing: np.ndarray, hands_height: np.ndarray, grips: list[tuple[int, int]],
                 dt: float, first: int, gravity: float, catches: list[tuple[int, int]] = (),
                 stepped_off: np.ndarray | None = None, flights: list[tuple[int, int]] = (),
                 seats: tuple[list, np.ndarray | None] = ((), None)) -> tuple[list, list, list]:
    """The carrier's height where the body hangs from its hands: in each grip [a, b) the hands hold
    their height, and the feet only keep the body from going under their floor (``standing``, (F,):
    the height that puts the lowest pad on it; hands re-gripping higher, a climb, follow it). A
    grip that the take starts in (starts_the_take) hangs as high as the fall after its release
    takes to land (_offset_from_fall), and no lower than its feet allow (they touch their floor
    once); others start at the height the body had. A body let go with its feet above their floor falls
    under gravity until they meet it, unless the hands hold again first: the next grip, or one of
    ``catches`` (grip_candidates not taken for the path: one hand re-gripping). ``hands_height``
    (F,): the hands' mean height over the carrier's. With ``stepped_off`` (F,: ``standing`` with
    each foot on the level after its foothold, terrain), feet that the held hands take more than
    LEVEL_TOLERANCE under their level have stepped off it (a body lowering itself from a bar off a
    platform's edge): their floor is the next level from there, and of ``flights`` (k, n) the one
    that the level they left launched is void from where their fall ends (the feet stand on their
    floor there, unless the hands catch the body again). ``seats``: (those of ``grips`` that are
    seats, their ``stepped_off``): a seat holds its height (no hand moves it), and its feet more
    than LEVEL_TOLERANCE under their level have let themselves down over its edge, to the level
    given. A catch that takes the body straight from a hold whose feet left their level keeps
    that floor: they have not stood since. The holds are taken in time order, each from the
    height the one before left. ``height`` (F,) is changed in place; returns (the holds: the
    grips, seats and the catches that caught a fall, the falls, the frames stood of a flight so
    ended), [start, stop) frames."""
    pending = sorted(grips)
    spare = sorted(c for c in catches if not any(a < c[1] and c[0] < b for a, b in grips))
    holds, falls, stood = [], [], []
    inherited: dict = {}  # a catch's floor: the feet left their level in the hold it caught the body from
    while pending:
        a, b = pending.pop(0)
        holds.append((a, b))
        seat = (a, b) in seats[0]  # a seat holds its height, and feet hanging off its edge leave their level for good
        held, floor = _hold(height, standing, seats[1] if seat else stepped_off,
                            np.zeros(b - a) if seat else -hands_height[a:b], a, first, dt, gravity, flights,
                            inherited.pop((a, b), None))
        if not (b < len(height) and b - a > 2 and held[-1] > floor[b - 1]):
            continue
        fall = _released(held, len(height) - b, dt, gravity)
        landed = np.flatnonzero(fall <= floor[b:])  # the feet meet their floor
        landing = b + int(landed[0]) if landed.size else len(height)
        catch = next((c for c in [*pending[:1], *spare] if b <= c[0] < landing), None)
        stop = catch[0] if catch is not None else landing
        height[b:stop] = np.maximum((height if floor is standing else floor)[b:stop], fall[:stop - b])
        if floor is not standing:  # fallen from a level stepped off: the flight it launched is void
            for k, n in flights:
                if k < stop < n:
                    height[stop:n] = floor[stop:n]
                    stood.append((stop, n))
        if catch is not None and stop == catch[0] and floor is not standing:
            inherited[catch] = floor
        if catch is not None:  # the hands hold again before the feet meet their floor
            height[stop] = max((height if floor is standing else floor)[stop], fall[stop - b])  # where the catch starts
            if catch not in pending:
                pending.insert(0, catch)
        if stop > b:
            falls.append((b, stop))
    return holds, falls, stood


def _hold(height: np.ndarray, standing: np.ndarray, stepped_off: np.ndarray | None, relative: np.ndarray, a: int,
          first: int, dt: float, gravity: float, flights: list[tuple[int, int]],
          floor: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """One grip's heights from frame ``a``, written into ``height``, and the floor under its feet
    (held_heights). ``relative``: the carrier's height under the held hands, up to a constant."""
    starts = starts_the_take(a, first, dt)
    if starts:  # no stance before it told the body's height: its fall does
        offset = max(float(np.max(standing[a:a + len(relative)] - relative)),
                     _offset_from_fall(relative, standing, flights, a + len(relative), dt, gravity))
    else:
        offset = float(height[a] - relative[0])
    if floor is None:
        floor = _floor_under_hands(standing, stepped_off, relative + offset, a) if a > first else standing
    held = np.maximum(relative + offset, floor[a:a + len(relative)])
    if starts and first < a:  # the frames before it hang with it
        height[first:a] += held[0] - height[a]
    height[a:a + len(relative)] = held
    return held, floor


def starts_the_take(a: int, first: int, dt: float) -> bool:
    """Whether a grip from frame ``a`` is one the take starts in: it begins before the feet could
    have stood a stance of their own (shortest_stance) and the hands' rigidity been measured over
    GRIP_SECONDS (CMU 01_14 starts hanging from monkey bars, its hands under its chin for the
    first 16 frames: its grip begins at frame 17)."""
    return a - first < shortest_stance(dt) + max(1, int(round(GRIP_SECONDS / dt)))


def _offset_from_fall(relative: np.ndarray, standing: np.ndarray, flights: list[tuple[int, int]], b: int,
                      dt: float, gravity: float) -> float:
    """The offset of a grip's heights (``relative``: the carrier's under the held hands, up to it)
    at which its release at frame ``b`` falls under gravity to the landing of the flight that
    takes off there (within GRIP_SECONDS; ``standing`` at the landing: the feet on their floor);
    -inf without one. A take that starts hanging tells its height only by that fall (CMU 01_14's
    from monkey bars: its feet 1.4 m up, where the floor's touch put them on the floor)."""
    reach = max(1, int(round(GRIP_SECONDS / dt)))
    after = [(k, n) for k, n in flights if abs(k - b) <= reach and n < len(standing)]
    if not after or len(relative) < 3:
        return -np.inf
    _, n = after[0]
    t = (n - b) * dt
    velocity = (relative[-1] - relative[-3]) / (2.0 * dt)  # as _released has it
    return float(standing[n] - velocity * t + 0.5 * gravity * t * t - relative[-1])


def _floor_under_hands(standing: np.ndarray, stepped_off: np.ndarray | None, held: np.ndarray,
                       a: int) -> np.ndarray:
    """(F,) the floor under the feet of a grip from frame ``a``, the hands holding the carrier at
    ``held``: ``standing``, or ``stepped_off`` from the first frame at which the held hands take the
    feet more than LEVEL_TOLERANCE under their level (they left it: held_heights)."""
    if stepped_off is None:
        return standing
    under = np.flatnonzero(standing[a:a + len(held)] - held > LEVEL_TOLERANCE)
    if not under.size:
        return standing
    floor = standing.copy()
    floor[a + int(under[0]):] = stepped_off[a + int(under[0]):]
    return floor


def _released(held: np.ndarray, frames: int, dt: float, gravity: float) -> np.ndarray:
    """The carrier's heights over the ``frames`` after a release from ``held`` (its heights in the
    grip): under gravity from the grip's last height and velocity."""
    velocity = (held[-1] - held[-3]) / (2.0 * dt)
    t = np.arange(1, frames + 1) * dt
    return held[-1] + velocity * t - 0.5 * gravity * t * t


def airborne_outside(airborne: np.ndarray, grips: list[tuple[int, int]], falls: list[tuple[int, int]]) -> list:
    """The airborne mask (F,) with the grips' frames held (a body hanging from its hands is not in
    the air, whatever its feet do) and the falls after a release in the air, changed in place;
    returns its runs, [start, stop) frames: the flights as reported."""
    for a, b in grips:
        airborne[a:b] = False
    for a, b in falls:
        airborne[a:b] = True
    return [(int(a), int(b)) for a, b in mask_runs(airborne)]


def _let_down(catch: tuple[int, int], flights: list[tuple[int, int]], supported: np.ndarray, dt: float,
              first: int, gravity: float) -> bool:
    """Whether one of ``flights`` (k, n) takes off in grip candidate ``catch`` (or up to GRIP_SECONDS
    before it: the hands settle on the bar as the feet leave) with the supported body rising at
    under PUSH_SHARE of the g T / 2 a jump of its duration T needs: the feet leave their floor
    with no push (01_10 at 30 fps: 0.07 m/s for a flight of 0.13 s, which needs 0.65). From a
    stance (shortest_stance since the last landing): a "flight" that takes off as the feet land
    (a jump shot's landing squat, its arms still up) is the landing's, not a let-down."""
    reach = max(1, int(round(GRIP_SECONDS / dt)))
    stood = shortest_stance(dt)
    landings = [first] + [n for _, n in flights]
    return any(catch[0] - reach <= k < catch[1] and k - max(m for m in landings if m <= k) >= stood
               and takeoff_velocity(supported, k, dt, first) < PUSH_SHARE * gravity * (n - k) * dt / 2
               for k, n in flights if k > first)


class Hands(NamedTuple):
    hands: np.ndarray  # (F, 2, 3) left and right hand, body-relative, low-passed like the rest when the input was
    head_height: np.ndarray  # (F,) the head's top, body-relative
    candidates: list  # grip_candidates on them


def held_hands(hands: np.ndarray | None, head_height: np.ndarray | None, dt: float, first: int,
               smoothed: str | None) -> Hands | None:
    """The hands and head as the grips read them (low-passed like the rest when the input was) and
    their grip candidates, found once per grounding (the flat and the terrain reading share
    them); None without hands and head (none named, or --no-hang)."""
    if hands is None or head_height is None:
        return None
    if smoothed:
        hands, head_height = low_pass(hands, dt, first), low_pass(head_height, dt, first)
    return Hands(hands, head_height, grip_candidates(hands, head_height, dt, first))


def holding(held: Hands | None, n_frames: int = 0) -> tuple[np.ndarray, list[tuple[int, int]]]:
    """What held_heights takes of the hands (held_hands): their mean height over the carrier's, (F,),
    and the grip candidates as catches, [start, stop) frames; without hands, zeros and none."""
    if held is None:
        return np.zeros(n_frames), []
    return held.hands[..., 1].mean(axis=1), [(a, b + 1) for a, b in held.candidates]  # frames a..b


def hang(horizontal: np.ndarray, com_h: np.ndarray, held: Hands | None,
         dt: float, first: int, gravity: float,
         height: np.ndarray | None = None, standing: np.ndarray | None = None,
         flights: list[tuple[int, int]] = (), supported: np.ndarray | None = None,
         stepped_off: np.ndarray | None = None) -> tuple[list, list, list]:
    """hang_from_grips on the hands and head (``held``: held_hands), and with ``height`` and
    ``standing`` the grips' heights too (held_heights, with ``stepped_off`` on terrain), also in a
    grip candidate in which the feet leave their floor with no push (_let_down: one of
    ``flights``, (k, n), whose supported COM height ``supported`` was hardly rising at take-off):
    hands up, the body is let down from them, not jumping. No grip without hands and head.
    Returns (grips, falls after a release, frames stood of a flight that a level stepped off
    launched)."""
    if held is None:
        return [], [], []
    hands, head_height, candidates = held
    grips = hang_from_grips(horizontal, com_h, hands, head_height, dt, first, gravity, candidates)
    falls, stood = [], []
    if height is not None and standing is not None:
        hands_height, catches = holding(held)
        let_down = [c for c in catches if supported is not None and not any(a < c[1] and c[0] < b for a, b in grips)
                    and _let_down(c, flights, supported, dt, first, gravity)]
        if grips or let_down:
            grips, falls, stood = held_heights(height, standing, hands_height, sorted(grips + let_down),
                                               dt, first, gravity, catches, stepped_off, flights)
    return grips, falls, stood
