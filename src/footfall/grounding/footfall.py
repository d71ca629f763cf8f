"""footfall's own method, stage by stage (README "How it works"): filter the input, fit the foot
pads and find the flights, lay each flight's parabola, pin what stands on the floor, carry the
body through the air at the stance's speed, let the hands hold a hanging body, check the result.

Each stage is a module of this package; this one only calls them in order. Canonical frame
(metres, seconds, +Y up); frames 0-based, flights (k, n) inside, [k + 1, n) reported.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from . import hanging, seating, terrain
from .checks import frame_rate_check, is_rate_warning, supported_falls
from .feet import calibrate_feet, contact_displacements, pad_bottoms, rolling_radii
from .flights import (after_first_landing, airborne_ranges, ballistic_flights, first_takeoff_is_a_landing,
                      impact_frames, measured_gravity, near_flights, solve_flights, started_in_air, vertical_path)
from .model import COM_PRIOR_SECONDS, GroundingInput, GroundingResult
from .momentum import (carry_through_flights, feet_support_lever, flight_allowance, flight_velocities,
                       friction_demand, pendulum_velocity_change, support_lever, weighted_support_lever,
                       within_friction)
from .pinning import hold_planted_toes, pin_contacts
from .signal import clean_input, physics_window


def ground_footfall(data: GroundingInput) -> GroundingResult:
    # filter: single-frame spikes out; input that jitters (pose estimation) low-passed at 6 Hz
    points, com, noise, smoothed = clean_input(data.points, data.com, data.frame_time, data.gravity, data.first,
                                               data.smooth, data.joins)
    hands = hanging.held_hands(data.hands, data.head_height, data.frame_time, data.first, smoothed)  # both readings'
    result, support, feet_reading = _ground(points, com, data, smoothed, hands, data.ground)
    # terrain: where the feet stand at several heights, the floor under each is its foothold's
    holds = (None if data.terrain == "flat" else
             terrain.footholds(contact_displacements(points, data.point_rotations,
                                                     rolling_radii(support.radii, data.point_kinds)),
                               pad_bottoms(points, support.radii), data.point_feet, com[:, 1],
                               feet_reading.contact, feet_reading.airborne, data.frame_time, data.gravity,
                               data.first, (points, result.translation)))
    if holds:
        levels = terrain.level_field(holds, data.point_feet, len(points))
        # the footholds' heights are taken where they leave no more frames in the air than one floor
        # (_more_physical), which the heights alone tell: the rest of the stages runs only then
        vertical = _vertical(points, com, data, data.ground + levels)
        if data.terrain == "terrain" or _more_physical(vertical.airborne, feet_reading.airborne):
            result, _, _ = _ground(points, com, data, smoothed, hands, data.ground + levels,
                                   data.ground + terrain.level_field(holds, data.point_feet, len(points), left=True),
                                   vertical)
            result.footholds = terrain.placed(holds, points, result.translation, data.point_feet)
    if smoothed == "jitter" and result.likely_fps is not None:
        result = _rate_as_captured(result, data)
    result.input_jitter, result.smoothed_how = noise, smoothed
    return result


def _rate_as_captured(result: GroundingResult, data: GroundingInput) -> GroundingResult:
    """The frame rate judged on the motion as captured, where the filtered one falls faster than
    gravity: the jitter was found against the declared rate, and motion played too fast jitters
    as much. The filter, at a rate 4x too high, passes ~1.9 Hz of the motion's own time and takes
    part of the falls with it (the bundled 30 fps jump declared at 120 fps: 50 fps named for 30)."""
    points, com, _, _ = clean_input(data.points, data.com, data.frame_time, data.gravity, data.first, False)
    hands = hanging.held_hands(data.hands, data.head_height, data.frame_time, data.first, None)
    captured = _ground(points, com, data, None, hands, data.ground)[0]
    result.likely_fps, result.falls_share = captured.likely_fps, captured.falls_share
    result.warnings = ([w for w in result.warnings if not is_rate_warning(w)]
                       + [w for w in captured.warnings if is_rate_warning(w)])
    return result


class Vertical(NamedTuple):
    """The heights' stages (_vertical): what the rest of _ground starts from."""
    support: "Support"
    lever: np.ndarray  # (F, 2) the COM's offset from the lowest pad
    flights: list  # (k, n) each flight's take-off and landing
    leading: tuple | None  # started_in_air's (or first_takeoff_is_a_landing's) answer
    y: np.ndarray  # (F,) the carrier's height
    airborne: np.ndarray  # (F,) the flights' frames
    cut_in_air: bool


def _vertical(points: np.ndarray, com: np.ndarray, data: GroundingInput, floor) -> Vertical:
    """The pads, the flights and the carrier's height over a floor at ``floor`` (one height, or
    (F, K) one under each pad: terrain), before any pinning."""
    dt, g, first = data.frame_time, data.gravity, data.first
    # pads and flights: the heel pads that leave the least fall beyond gravity, on stance frames
    support = _calibrated_support(points, com, data, floor)
    lever = support_lever(points, support.heights, com)  # the COM's offset from the lowest pad
    # flights solved offline: the parabola that joins the supported motion at both ends
    feet = None if data.point_feet is None else np.asarray(data.point_feet)[np.argmin(support.heights, axis=1)]
    flights = solve_flights(support.com_glued, support.coarse, lever, dt, g, first, feet)
    # heights: the lowest pad on the floor, or the flight's parabola; a take cut in the air flies on,
    # and one that starts in the air falls to its first landing (its flights solved again from there)
    leading = (started_in_air(support.com_glued, dt, g, first, flights,
                              friction_demand(lever, support.com_glued - support.floor))
               or first_takeoff_is_a_landing(support.com_glued, flights, lever, feet, dt, first))
    if leading is not None:
        after = after_first_landing(support.com_glued, support.coarse, leading[0], dt, g)
        flights = solve_flights(support.com_glued, after, lever, dt, g, leading[0], feet)
    y, airborne, flights, cut_in_air = vertical_path(support.com_glued, com[:, 1], support.glued_y, flights,
                                                     support.unlanded, dt, g, first, leading)
    return Vertical(support, lever, flights, leading, y, airborne, cut_in_air)


def _ground(points: np.ndarray, com: np.ndarray, data: GroundingInput, smoothed: str | None,
            hands: "hanging.Hands | None", floor, left_floor: np.ndarray | None = None,
            vertical: Vertical | None = None) -> tuple[GroundingResult, "Support", "FeetReading"]:
    """The method's stages on cleaned input (``hands``: hanging.held_hands), over a floor at
    ``floor``: one height, or (F, K) one under each pad at each frame (terrain; ``left_floor``,
    (F, K): the level each foot steps off to, terrain.level_field's ``left``), from its heights
    (``vertical``: _vertical's, computed here when not given; its height and airborne mask are
    changed in place). Also what the feet alone say, before the hands hold the body anywhere
    (terrain reads its footholds from it)."""
    dt, g, first = data.frame_time, data.gravity, data.first
    vertical = vertical or _vertical(points, com, data, floor)
    support, y, airborne, flights = vertical.support, vertical.y, vertical.airborne, vertical.flights
    above_floor = support.heights + y[:, None] - support.floor  # pad bottoms above the floor
    # pinning: the horizontal step that keeps what stands on the floor still, the pads rolling
    pinned_step, weights = pin_contacts(points, com, data.point_rotations,
                                        rolling_radii(support.radii, data.point_kinds), above_floor, dt, g,
                                        first, smoothed, _shares(data))
    step, held = _held_toes(pinned_step, points, above_floor, data)
    step[:first] = 0.0
    horizontal = np.zeros((len(points), 2))
    horizontal[1:] = np.cumsum(step, axis=0)
    _carry_through_the_air(horizontal, pinned_step, step, weights, points, com, data, vertical, hands)
    # hanging and sitting: the hands, or a seat, hold a body that the feet cannot carry
    bottoms = pad_bottoms(points, support.radii)  # body-relative
    stepped_off = None if left_floor is None else -(bottoms - left_floor).min(axis=1)
    grips, seated, falls, stood = _held(horizontal, points, bottoms, com, data, vertical, hands, floor, stepped_off)
    kept_within: list[tuple[int, int]] = []
    if smoothed != "jitter":  # no support moves the body sideways harder than friction (not read on jitter)
        free = _unheld_stance(airborne, flights + [(a - 1, b) for a, b in falls], grips + seated, dt)
        horizontal, kept_within = within_friction(horizontal, com[:, [0, 2]], com[:, 1] + y, free, dt, g, first)
    contact = _contact_weights(weights, airborne)
    feet_reading = FeetReading(contact, airborne.copy())
    contact, ranges = _reported_airborne(contact, vertical, grips + seated, stood, falls, len(points))
    # checks: a supported body falling faster than gravity says the frame rate is wrong
    falling = flights + [(a - 1, b) for a, b in falls]  # (k, n), as the flights
    likely_fps, warning, falls_share = frame_rate_check(supported_falls(com[:, 1] + y, falling, dt, g, first), dt)
    gravity_ratio, gravity_flights = measured_gravity(support.com_glued, flights, dt, g)
    result = GroundingResult(np.column_stack([horizontal[:, 0], y, horizontal[:, 1]]),
                             contact, airborne,
                             ranges, "footfall",
                             radii=support.radii, heel_how=support.heel_how, clearance=above_floor.min(axis=1),
                             likely_fps=likely_fps, falls_share=falls_share, grips=grips, seats=seated,
                             within_friction=kept_within,
                             toes_held=int(held[first:].sum()),
                             gravity_ratio=gravity_ratio, gravity_flights=gravity_flights,
                             starts_in_air=bool(vertical.leading is not None and ranges and ranges[0][0] <= first),
                             ends_in_air=bool(vertical.cut_in_air and ranges and ranges[-1][1] == len(points)),
                             starts_hanging_m=_starts_hanging(bottoms, y, floor, grips, dt, first))
    if warning:
        result.warnings.append(warning)
    return result, support, feet_reading


def _carry_through_the_air(horizontal: np.ndarray, pinned_step: np.ndarray, step: np.ndarray, weights: np.ndarray,
                           points: np.ndarray, com: np.ndarray, data: GroundingInput, vertical: Vertical,
                           hands: "hanging.Hands | None") -> None:
    """Momentum through the air, in ``horizontal`` (F, 2) in place: each flight keeps the stance's
    COM velocity either side (``pinned_step`` (F-1, 2), the pinning's), braked after landing and
    pushed before take-off by the inverted pendulum about the planted pads (``weights``)."""
    dt, g, first = data.frame_time, data.gravity, data.first
    support, lever, flights, y = vertical.support, vertical.lever, vertical.flights, vertical.y
    com_h = com[:, [0, 2]]
    height = support.com_glued - support.floor
    braking = pendulum_velocity_change(feet_support_lever(weights, points, support.heights, com, data.point_feet, dt,
                                                          lever), height, dt, g, first, spin=data.spin)
    feet_alone = _feet_alone(flights, data, hands, dt)
    pushing = (pendulum_velocity_change(weighted_support_lever(weights, points, com, lever), height, dt, g, first,
                                        pushes_only=True, spin=data.spin)
               if feet_alone.any() else None)
    velocities = flight_velocities((pinned_step + np.diff(com_h, axis=0)) / dt, vertical.airborne, flights, braking,
                                   dt, first, pushing, feet_alone)
    vertical_velocity = np.zeros(len(points))
    vertical_velocity[1:] = np.diff(com[:, 1] + y) / dt
    carry_through_flights(horizontal, com_h, flights, velocities, vertical_velocity,
                          flight_allowance(step, com_h, dt), dt)


def _held(horizontal: np.ndarray, points: np.ndarray, bottoms: np.ndarray, com: np.ndarray, data: GroundingInput,
          vertical: Vertical, hands: "hanging.Hands | None", floor,
          stepped_off: np.ndarray | None) -> tuple[list, list, list, list]:
    """(grips, seats, falls, stood): where the hands hold a body that hangs from them (the feet would
    need more than friction) and at what height, a body let go above the floor falling to it; and
    where a seat holds it (two feet cannot carry a COM far outside their support). The carrier's
    height ``vertical.y`` and ``horizontal`` change in place."""
    dt, g, first = data.frame_time, data.gravity, data.first
    support, y, flights = vertical.support, vertical.y, vertical.flights
    unheld = y.copy()
    grips, falls, stood = hanging.hang(horizontal, com[:, [0, 2]], hands, dt, first, g,
                                       y, support.glued_y, flights, support.com_glued, stepped_off)
    seated = seating.seats(points, bottoms, com, horizontal, vertical.airborne, dt, g, first,
                           grips) if data.seats and _two_feet(data) else []
    if seated:  # the heights held again in time order: a grip after a seat starts at the seat's height
        y[:] = unheld
        hands_height, catches = hanging.holding(hands, len(y))
        seat_set = set(seated)
        taken, falls, stood = hanging.held_heights(y, support.glued_y, hands_height, sorted(set(grips) | seat_set),
                                                   dt, first, g, catches, stepped_off, flights,
                                                   (seated, _off_the_seat(bottoms, floor, stepped_off)))
        grips = [h for h in taken if h not in seat_set]
    return grips, seated, falls, stood


def _reported_airborne(contact: np.ndarray, vertical: Vertical, held: list, stood: list, falls: list,
                       n_frames: int) -> tuple[np.ndarray, list]:
    """The contact weights and airborne ranges the result reports: where the hands or a seat
    hold the body (``held``), nothing is planted and it is not in the air; a fall after a
    release is."""
    if not held:
        return contact, airborne_ranges(vertical.flights, vertical.cut_in_air, n_frames, vertical.leading is not None)
    ranges = hanging.airborne_outside(vertical.airborne, held + stood, falls)
    contact = contact.copy()
    contact[vertical.airborne] = 0.0
    for a, b in held:
        contact[a:b] = 0.0
    return contact, ranges


def _unheld_stance(airborne: np.ndarray, flights: list[tuple[int, int]], held: list[tuple[int, int]],
                   dt: float) -> np.ndarray:
    """(F,) the frames momentum.within_friction may judge: on the feet, half its window (COM_PRIOR_SECONDS)
    from every flight and fall after a release ((k, n), as flights; the fit would span the impact), and
    held by neither the hands nor a seat."""
    free = ~airborne & ~near_flights(len(airborne), flights, int(round(COM_PRIOR_SECONDS / dt)) // 2)
    for a, b in held:
        free[a:b] = False
    return free


def _off_the_seat(bottoms: np.ndarray, floor, stepped_off: np.ndarray | None) -> np.ndarray | None:
    """(F,) the carrier's height that puts the lowest pad on the lowest level of the take: where a
    seat holds the body, the feet are not what carries it, and feet that go more than
    LEVEL_TOLERANCE under their foothold's level hang off the seat's edge (hanging.held_heights)."""
    if stepped_off is None:
        return None
    return -(bottoms - np.min(floor)).min(axis=1)


def _feet_alone(flights: list[tuple[int, int]], data: GroundingInput, hands: "hanging.Hands | None",
                dt: float) -> np.ndarray:
    """(flights,) whether each take-off is pushed by the feet alone: a body with its hands up at a
    bar (``hands``'s grip candidates) within COM_PRIOR_SECONDS before it is pulled by more than the
    ground under its feet. Two feet or four: the pendulum about the weighted support is any legged
    body's (on four legs without it the quadruped variant's jumps came out 2.6x the biped's drift,
    01_01 8.0 % against 2.3)."""
    if data.point_feet is None or not any(f >= 0 for f in data.point_feet):
        return np.zeros(len(flights), bool)
    candidates = hands.candidates if hands is not None else []
    prior = max(2, int(round(COM_PRIOR_SECONDS / dt)))
    return np.array([not any(a < k and b > k - prior for a, b in candidates) for k, _ in flights], bool)


def _starts_hanging(bottoms: np.ndarray, height: np.ndarray, floor, grips: list[tuple[int, int]],
                    dt: float, first: int) -> float | None:
    """The feet's median height over their floor in the grip the take starts in
    (hanging.starts_the_take), when it holds them above it by more than LEVEL_TOLERANCE (the
    report says so: nothing but the fall after the release told that height); else None."""
    if not grips or not hanging.starts_the_take(grips[0][0], first, dt):
        return None
    a, b = grips[0]
    above = (bottoms + height[:, None] - floor).min(axis=1)
    feet = float(np.median(above[a:b]))
    return feet if feet > terrain.LEVEL_TOLERANCE else None


def _two_feet(data: GroundingInput) -> bool:
    """Whether the body stands on two feet (a biped: the one that sits on an edge, legs dangling)."""
    return data.point_feet is not None and len({f for f in data.point_feet if f >= 0}) == 2


def _more_physical(stepped: np.ndarray, flat: np.ndarray) -> bool:
    """Whether the footholds at their heights explain the motion at least as well as one floor:
    no more frames in the air (``stepped``, ``flat``: (F,) each reading's airborne frames, before any
    grip). A step onto a support below, read on one floor, is a fall faster than gravity, a
    flight; footholds taken at wrong heights make falls of their own."""
    return int(stepped.sum()) <= int(flat.sum())


class FeetReading(NamedTuple):
    contact: np.ndarray  # (F, K) each pad's weight on the floor (_contact_weights), before any grip
    airborne: np.ndarray  # (F,) the flights' frames, before any grip holds the body


class Support(NamedTuple):
    radii: np.ndarray  # (K,) pad radii, metres
    heel_how: str | None  # how the heel pads were set
    heights: np.ndarray  # (F, K) pad bottoms, body-relative, over their floor's level (terrain) or not (one floor)
    floor: float  # the floor's height the heights are still over (one floor), or 0 (terrain: already taken off)
    glued_y: np.ndarray  # (F,) the carrier height that puts the lowest pad on the floor
    com_glued: np.ndarray  # (F,) the supported COM height
    coarse: list  # flights (k, n) found on it
    unlanded: list  # a take-off whose parabola stays up to the clip's end: (k, velocity)


def _away_from_joins(n_frames: int, joins: tuple[int, ...], dt: float) -> np.ndarray:
    """(F,) False within the falls' smoothing (physics_window, and its second difference) of each
    of a loop's joins: the cycle's mismatch there (1-5 cm) is no measured motion, and at 30 fps it
    reads as a fall of up to 2 g."""
    away = np.ones(n_frames, bool)
    reach = physics_window(dt) // 2 + 2
    for join in joins:
        away[max(0, join - reach):join + reach] = False
    return away


def _calibrated_support(points: np.ndarray, com: np.ndarray, data: GroundingInput, floor) -> Support:
    """The pads calibrated on the stance frames away from a loop's joins (calibrate_feet), the
    flights found on the supported COM they give (ballistic_flights), and again on the stance
    those flights leave. ``floor``: one height, or (F, K) the level under each pad (terrain)."""
    dt, g, first = data.frame_time, data.gravity, data.first
    rest_radii = np.zeros(points.shape[1]) if data.radii is None else np.asarray(data.radii, float)
    terrain_levels = np.ndim(floor) == 2
    over = points
    if terrain_levels:  # the pads' heights over the level each stands on
        over = points.copy()
        over[..., 1] -= floor
    offset = 0.0 if terrain_levels else floor
    measured = _away_from_joins(len(points), data.joins, dt)
    stance, heel_how = measured, []
    for _ in range(2):
        radii = calibrate_feet(over, com[:, 1], data.point_kinds, dt, g, first, rest_radii, stance, heel_how,
                               data.point_feet)
        heights = pad_bottoms(over, radii)
        glued_y = offset - heights.min(axis=1)
        com_glued = com[:, 1] + glued_y
        unlanded: list = []
        coarse = ballistic_flights(com_glued, dt, g, first, unlanded=unlanded)
        stance = ~near_flights(len(points), coarse, impact_frames(dt)) & measured
    return Support(radii, heel_how[-1] if heel_how else None, heights, offset, glued_y, com_glued, coarse, unlanded)


def _shares(data: GroundingInput) -> np.ndarray | None:
    """(K,) each point's share of its kind on its foot (a five-toed foot's toe tips: a fifth each);
    None when every foot has one point of each kind (CMU's, most skeletons')."""
    if not data.point_kinds or not data.point_feet:
        return None
    keys = list(zip(data.point_feet, data.point_kinds))
    counts = np.array([keys.count(key) if key[0] >= 0 else 1 for key in keys], float)
    return None if np.all(counts == 1) else 1.0 / counts


def _held_toes(step: np.ndarray, points: np.ndarray, above_floor: np.ndarray,
               data: GroundingInput) -> tuple[np.ndarray, np.ndarray]:
    """With ``hold_toes``, the steps that hold the planted toes still (hold_planted_toes) and the
    transitions changed; else a copy of the steps and no transition. The flights keep the stance
    velocity of the pinning: held toes change where the body stands, not how fast it moves."""
    if not (data.hold_toes and data.point_kinds):
        return step.copy(), np.zeros(len(step), bool)
    toes = np.array([kind in ("toe", "toe tip") for kind in data.point_kinds])
    step, held = hold_planted_toes(step, np.diff(points[..., [0, 2]], axis=0), above_floor, toes, data.frame_time)
    held[:data.first] = False
    return step.copy(), held


def _contact_weights(weights: np.ndarray, airborne: np.ndarray) -> np.ndarray:
    """(F, K) each point's robust weight over the frame's largest, 0 in the air and at frame 0."""
    contact = np.zeros((len(airborne), weights.shape[1]))
    contact[1:] = weights / np.maximum(weights.max(axis=1, keepdims=True), 1e-12)
    contact[airborne] = 0.0  # nothing is planted in the air
    return contact
