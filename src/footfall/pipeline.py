"""footfall end to end on one Motion: kinematics -> body model -> grounding -> BVH bytes.

Data flows one way. File units and axes at both ends; the grounding in between works in
the canonical frame (metres, +Y up). Frames are 0-based.
"""

from __future__ import annotations

import math
import numbers
import time
from dataclasses import dataclass, field, replace

import numpy as np

from . import bvh
from .body import (TYPICAL_HIP_HEIGHT_M, find_lead_in, find_reference_frame, TYPICAL_LEG_LENGTH_M, UNIT_NAMES, UNITS_TO_M, BodyModel, Inferred, choose_carrier, feet_by_name, grip_joints, hand_end_sites, human_sized_units, infer_body,
                   knee_of, leg_root, positions_needed, rolling_joint, segment_masses)
from .bvh import POSITION_CHANNELS, Motion
from .grounding import GRAVITY, gait, PLANTAR_TISSUE, GroundingInput, GroundingResult, ground as solve
from .grounding.checks import is_rate_warning
from .grounding.rate import at_input_frames, fine_joins, read_at, upsample_factor
from .grounding.signal import bridged, dropouts
from .kinematics import forward_kinematics, interpolated, spin_in


CONTACT_SETS = (None, "auto", "feet", "ends", "all")  # Options.contacts (None: auto, or ends for the paper's methods)
FLOOR_READINGS = ("auto", "flat", "terrain")
SOLE_MOST = 0.2  # m: --sole is a shoe's sole under the feet, less than this


@dataclass(frozen=True)
class Options:
    method: str = "footfall"
    joint: str | None = None  # carrier joint name; default inferred
    up: str | None = None  # "y" | "z"; default inferred
    units: str | float | None = None  # "cm" | "m" | "in" | "cmu" | "mm" | metres per unit | None/"auto"
    fps: float | None = None  # overrides the header's Frame Time
    ground: float = 0.0  # floor height in metres
    contacts: str | None = None  # "feet" | "ends" | "all"; default: feet, or ends for the paper's methods
    tpose: bool | None = None  # frame 0 is a reference pose; default inferred
    sole: float = 0.0  # metres of sole below the rest pose's lowest foot point
    smooth: bool | None = None  # smooth at 6 Hz first; default: when the input jitters (pose estimation)
    hang: bool = True  # the hands may hold a body hanging from them, a seat one sitting (footfall's method only)
    hold_toes: bool = False  # hold planted toes still, the heel's roll giving way (footfall's method only)
    floor: str = "auto"  # "auto": terrain where the feet stand at distinct heights; "flat": one floor; "terrain"
    loop: bool | None = None  # ground as one cycle of a loop; default: when the last pose meets the first

    def __post_init__(self) -> None:
        """A value no option takes fails here, naming the option as the command line does (the
        Python API took ``contacts="knees"`` and grounded the feet, ``ground="a"`` failed in numpy)."""
        if self.contacts not in CONTACT_SETS:
            raise ValueError(f"unknown --contacts {self.contacts!r}; use auto, feet, ends or all")
        if self.floor not in FLOOR_READINGS:
            raise ValueError(f"unknown --floor {self.floor!r}; use auto, flat or terrain")
        for name in ("ground", "sole"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(value):
                raise ValueError(f"--{name} is metres, a number, not {value!r}")
        if not 0.0 <= self.sole < SOLE_MOST:
            raise ValueError(f"--sole is metres of sole under the feet, 0 to {SOLE_MOST:g}, not {self.sole}")
        for name, inferred in (("tpose", True), ("smooth", True), ("loop", True), ("hang", False), ("hold_toes", False)):
            value = getattr(self, name)  # a switch: True or False, or None where footfall infers it
            if not (isinstance(value, (bool, np.bool_)) or (inferred and value is None)):
                raise ValueError(f"{name} is True or False{' (or None: inferred)' if inferred else ''}, not {value!r}")


def counted(n: int, noun: str) -> str:
    """"1 flight", "3 flights": a count and its noun, plural unless one (the report's, the repr's)."""
    return f"{n} {noun}" if n == 1 else f"{n} {noun}s"


@dataclass
class Result:
    """One grounded motion. Units: ``translation`` and ``joint_positions()`` in the file's units
    and axes (``metres_per_unit`` converts); ``grounding`` (its translation, radii, clearance,
    footholds) in metres on canonical axes (+Y up); frames 0-based, every range [start, stop)."""
    source: Motion
    body: BodyModel
    grounding: GroundingResult
    translation: np.ndarray  # (frames, 3) the carrier's new local position channels, file units
    frame_time: float  # seconds, as used (after --fps)
    fps_how: str
    seconds: float = 0.0
    warnings: list[str] = field(default_factory=list)
    carrier_values: np.ndarray | None = field(default=None, repr=False)  # kept by release()
    input_travel_m: float = 0.0  # horizontal path of the carrier's own translation in the input
    floor_how: str = ""  # what meets the floor, and where it is
    contacts_how: str = ""  # which parts were contact points, and for floor work where they carried
    sinking: np.ndarray | None = field(default=None, repr=False)  # (frames,) some joint BELOW_FLOOR under the floor

    @property
    def carrier(self) -> int:
        return int(self.body.carrier.value)

    @property
    def fps(self) -> float:
        return 1.0 / self.frame_time

    @property
    def metres_per_unit(self) -> float:
        return float(self.body.units.value)

    @property
    def contact_weights(self) -> dict[str, np.ndarray]:
        """Per contact point (by name, e.g. 'LeftToeBase'), its (frames,) weight in [0, 1]: how
        much it bears the body."""
        return {p.name: self.grounding.contact[:, k] for k, p in enumerate(self.body.contact_points)}

    @property
    def planted(self) -> dict[str, np.ndarray]:
        """Per foot (by its ankle's name) and per other contact point (knee, hand, seat), a
        (frames,) bool: planted (weight over 0.5, not in the air), as ``phases`` counts it."""
        out = {}
        for k, point in enumerate(self.body.contact_points):
            name = (self.source.skeleton.joints[self.body.feet[point.foot][0]].name if point.foot >= 0
                    else point.name)
            down = (self.grounding.contact[:, k] > 0.5) & ~self.grounding.airborne
            out[name] = out[name] | down if name in out else down
        return out

    @property
    def phases(self) -> dict[str, list[list[int]]]:
        """Per foot, its planted [start, stop) frame ranges (the report's and JSON's contact phases)."""
        return _contact_phases(self.grounding, self.body, self.frame_time)

    def joint_positions(self, *, grounded: bool = True, metres: bool = False) -> np.ndarray:
        """(frames, joints, 3) world positions of every joint, End Sites included, in skeleton
        order (``source.skeleton.joints``): of the grounded motion, or with ``grounded=False`` of
        the input; the file's axes, in its units or, with ``metres``, in metres."""
        motion = self.motion if grounded else self.source
        if not grounded and self.carrier_values is not None:
            raise ValueError("the input's values were released (Result.release); load the file again")
        positions = motion.joint_positions()
        return positions * self.metres_per_unit if metres else positions

    def __repr__(self) -> str:
        g = self.grounding
        return (f"Result({self.source.path or '<bytes>'!s}: {self.source.n_frames} frames at {self.fps:g} fps, "
                f"{g.method}, units {self.body.unit_name}, up {self.body.up.value}, "
                f"{counted(len(g.flights), 'flight')}, {counted(len(self.body.contact_points), 'contact point')})")

    def to_bytes(self) -> bytes:
        return bvh.render(self.source, self.carrier, self.translation)

    def parts(self):
        """The output BVH as an iterator of byte strings (to stream it to a file or pipe)."""
        return bvh.render_parts(self.source, self.carrier, self.translation, current=self.carrier_values)

    def release(self) -> None:
        """Drop the input's value table (the writer needs only the carrier's columns and the
        text): for writing a large take in less memory. ``summary``, ``parts`` still work."""
        if self.carrier_values is None:
            self.carrier_values, self.source = _released(self.source, self.carrier)

    @property
    def motion(self) -> Motion:
        """The grounded motion, as footfall.load would read the written file."""
        return bvh.parse_bvh(self.to_bytes(), path=None)

    def summary(self) -> dict:
        scale = float(self.body.units.value)
        world = self.grounding.translation
        first = self.body.motion_start
        steps = np.linalg.norm(np.diff(world[int(first):, [0, 2]], axis=0), axis=1)
        contacts = _contact_phases(self.grounding, self.body, self.frame_time)
        pads = (None if self.grounding.radii is None else
                {p.name: round(float(r), 4) for p, r in zip(self.body.contact_points, self.grounding.radii)})
        return {
            "file": self.source.path,
            "frames": self.source.n_frames,
            "fps": round(1.0 / self.frame_time, 3),
            "fps_how": self.fps_how,
            "fps_likely": self.grounding.likely_fps,
            "interpolated_to_fps": (None if self.grounding.upsampled_by == 1
                                    else round(self.grounding.upsampled_by / self.frame_time, 3)),
            "duration_s": round(self.source.n_frames * self.frame_time, 3),
            "units": self.body.unit_name,
            "metres_per_unit": scale,
            "units_how": self.body.units.how,
            "up": self.body.up.value,
            "up_how": self.body.up.how,
            "carrier": self.source.skeleton.joints[self.carrier].name,
            "carrier_how": self.body.carrier.how,
            "reference_frame": self.body.tpose_frame.value,
            "reference_how": self.body.tpose_frame.how,
            "motion_start": self.body.motion_start,
            "rest_pose_stands": self.body.rest_pose.value,
            "rest_pose_how": self.body.rest_pose.how,
            "method": self.grounding.method,
            "contact_points": [f"{p.name} ({p.kind})" for p in self.body.contact_points],
            "toes_added": [self.source.skeleton.joints[p.joint].name for p in self.body.contact_points
                           if np.any(p.local_offset)],
            "input_jitter_mm": (None if self.grounding.input_jitter is None
                                else round(1000.0 * self.grounding.input_jitter, 2)),
            "smoothed_how": self.grounding.smoothed_how,
            "contact_phases": contacts,
            "flights": [[int(a), int(b)] for a, b in self.grounding.flights],
            "starts_in_air": self.grounding.starts_in_air,
            "loop": self.grounding.loop,
            "ends_in_air": self.grounding.ends_in_air,
            "grips": [[int(a), int(b)] for a, b in self.grounding.grips],
            "starts_hanging_m": (None if self.grounding.starts_hanging_m is None
                                 else round(float(self.grounding.starts_hanging_m), 3)),
            "seats": [[int(a), int(b)] for a, b in self.grounding.seats],
            "within_friction": [[int(a), int(b)] for a, b in self.grounding.within_friction],
            "toes_held_frames": self.grounding.toes_held,
            "footholds": [{"frames": [h.start, h.stop], "foot": self.body.contact_points[
                               next(k for k, p in enumerate(self.body.contact_points) if p.foot == h.foot)].name,
                           "height_m": h.height, "position_m": list(h.position)} for h in self.grounding.footholds],
            "distance_m": round(float(steps.sum()), 4),
            "input_travel_m": round(self.input_travel_m, 4),
            "net_displacement_m": round(float(np.linalg.norm(world[-1, [0, 2]] - world[int(first), [0, 2]])), 4),
            "floor_how": self.floor_how,
            "contacts_how": self.contacts_how,
            "pad_radii_m": pads,
            "heel_pad_m": max((pads[p.name] for p in self.body.contact_points if p.kind == "ankle"), default=None)
                          if pads else None,
            "heel_pad_how": self.grounding.heel_how,
            "warnings": list(self.warnings),
            "seconds": round(self.seconds, 4),
        }


def _input_travel_m(motion: Motion, body: BodyModel, pose) -> float:
    """Metres the carrier's own translation travels horizontally in the input (0 when it has no
    position channels): what grounding replaces, for the report."""
    spec = motion.skeleton.joints[body.carrier.value]
    columns = [spec.channel_column(n) for n in POSITION_CHANNELS]
    if any(c is None for c in columns) or motion.values.shape[1] == 0:
        return 0.0
    local = motion.values[body.motion_start:, columns]
    world = np.einsum("fij,fj->fi", pose.carrier_parent_rotation[body.motion_start:], local) @ body.canonical.T
    return float(np.linalg.norm(np.diff(world[:, [0, 2]], axis=0), axis=1).sum())


def _released(motion: Motion, carrier: int) -> tuple[np.ndarray, Motion]:
    """(the carrier's position channel values, the motion without its value table): all the
    writer needs besides the text."""
    spec = motion.skeleton.joints[carrier]
    columns = [spec.channel_column(n) for n in spec.position_channels]  # as render_parts' ``current``
    return motion.values[:, columns].copy(), motion.with_values(np.empty((motion.n_frames, 0)))


PHASE_GAP_SECONDS = 0.02  # a foot's weight dipping under 0.5 this briefly (its roll from heel to toe) stays planted


def _contact_phases(grounding: GroundingResult, body: BodyModel, frame_time: float = 1 / 120) -> dict[str, list[list[int]]]:
    """Per foot, the [start, stop) frame ranges in which it is planted."""
    gap = max(1, int(round(PHASE_GAP_SECONDS / frame_time)))
    out = {}
    for f, chain in enumerate(body.feet):
        columns = [k for k, p in enumerate(body.contact_points) if p.foot == f]
        if not columns:
            continue
        planted = grounding.contact[:, columns].max(axis=1) > 0.5
        planted &= ~grounding.airborne
        runs = _runs(planted)
        merged = []  # a weight flickering across 0.5 for a frame or so (heel to toe) is one phase
        for a, b in runs:
            if merged and a - merged[-1][1] <= gap and not grounding.airborne[merged[-1][1]:a].any():
                merged[-1][1] = b
            else:
                merged.append([a, b])
        name = body.contact_points[columns[0]].name
        out[name] = [[int(a), int(b)] for a, b in merged if b - a >= 2]
    return out


def _signed_permutation(axes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(order, signs) with axes @ v == signs * v[order] for a signed permutation matrix."""
    order = np.argmax(np.abs(axes), axis=1)
    signs = axes[np.arange(3), order]
    if not np.array_equal(np.abs(axes).sum(axis=1), np.ones(3)):
        raise ValueError("the canonical axes must be a signed permutation")
    return order, signs


def _canonical_axes(body: BodyModel) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(order, signs, scaled) with position @ body.canonical.T == position[..., order] * scaled,
    exactly: the canonical frame is a signed permutation (order, signs) of the file's axes, times
    its unit (scaled = signs * metres per unit)."""
    order, signs = _signed_permutation(body.canonical / float(body.units.value))
    return order, signs, signs * float(body.units.value)


def body_relative_points(motion: Motion, body: BodyModel, pose,
                         rotations: dict[int, np.ndarray] | None = None):
    """Contact points in the canonical frame (metres, +Y up), carrier translation left out:
    (frames, points, 3) centres and, when ``rotations`` has their joints, (frames, points, 3, 3)
    world rotations of the bones their pads lie under (body.rolling_joint: the rolling contact),
    as a list per point."""
    offset_joints = sorted({p.joint for p in body.contact_points if np.any(p.local_offset)}
                           - set(rotations or ()))
    if offset_joints:  # a point off its joint (a foot's missing toes) rides on the joint's rotation
        rotations = dict(rotations or {})
        rotations.update(forward_kinematics(motion, body.carrier.value, joints=offset_joints,
                                            keep_rotations=tuple(offset_joints)).rotations)
    order, signs, scaled = _canonical_axes(body)
    centres = np.empty((motion.n_frames, len(body.contact_points), 3))
    frames = None
    rolling = [rolling_joint(motion.skeleton, p) for p in body.contact_points]
    if rotations is not None and all(j in rotations for j in rolling):
        frames = [None] * len(body.contact_points)
    for k, point in enumerate(body.contact_points):
        position = pose.at(point.joint)
        if np.any(point.local_offset):
            position = position + rotations[point.joint] @ point.local_offset
        centres[:, k] = position[:, order] * scaled  # = position @ body.canonical.T, exactly
        if frames is not None:  # = axes @ R @ axes.T for the signed permutation `axes`, exactly
            rotation = rotations[rolling[k]]
            if np.array_equal(order, np.arange(3)) and np.all(signs == 1):
                frames[k] = rotation
            else:
                frames[k] = rotation[:, order][:, :, order] * (signs[:, None] * signs[None, :])
    return centres, frames


def ground_motion(motion: Motion, options: Options = Options(), *, release: bool = False,
                  joins: tuple[int, ...] = ()) -> Result:
    """Ground one motion. ``release``: drop the value table once the kinematics are done, as
    ``Result.release`` (for a caller that holds no other reference: less peak memory). ``joins``:
    the frames at which one copy of a loop's cycle follows another (_ground_loop)."""
    if options.loop is not False and motion.n_frames <= LOOP_MAX_FRAMES:
        period = loop_period(motion, options)
        if period is not None or options.loop:
            return _ground_loop(motion, options, period or motion.n_frames)
    contacts = options.contacts or ("ends" if options.method.startswith("paper") else "auto")
    if contacts != "auto":
        return _ground(motion, options, contacts, release=release, joins=joins)
    started = time.perf_counter()
    result = _ground(motion, options, "feet", joins=joins)
    if result.sinking.sum() * result.frame_time >= BELOW_FLOOR_SECONDS:  # floor work: the knees, hands,
        # elbows and seat may carry the body too
        floor = _ground(motion, options, "all", joins=joins)
        if floor.sinking.sum() < result.sinking.sum():
            floor.contacts_how = _floor_work(floor, result.sinking)
            result = floor
    result.seconds = time.perf_counter() - started
    if release:
        result.release()
    return result


def _floor_work(result: Result, sinking: np.ndarray) -> str:
    """The report's word on contacts chosen for floor work: which parts carried the body, when."""
    carried = []
    for kind in ("knee", "hand", "elbow", "seat"):
        columns = [k for k, p in enumerate(result.body.contact_points) if p.kind == kind]
        if columns:
            down = (result.grounding.contact[:, columns].max(axis=1) > 0.5) & ~result.grounding.airborne
            if down.any():
                runs = _runs(down)
                carried.append(f"{kind}s {ranges_text(runs)}")
    where = ranges_text(_runs(sinking))
    return ("feet, and where the feet alone left the body under the floor (frames " + where + "): "
            + ("; ".join(carried) if carried else "no other part"))


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    edges = np.diff(np.concatenate(([0], mask.astype(np.int8), [0])))
    return list(zip(np.flatnonzero(edges == 1).tolist(), np.flatnonzero(edges == -1).tolist()))


def ranges_text(runs: list[tuple[int, int]], most: int = 4) -> str:
    """[start, stop) runs as the report writes every frame range: a-b, from frame a up to b."""
    text = ", ".join(f"{a}-{b}" for a, b in runs[:most])
    return text + (f" and {len(runs) - most} more" if len(runs) > most else "")


def _bridged(motion: Motion) -> tuple[Motion, list[tuple[int, int]]]:
    """The motion with its dropouts (signal.dropouts: frames that repeat the one before them
    exactly, the frame after jumping by what they held) bridged straight from the frame before
    each to the frame after it, and the runs bridged; the motion itself when there are none."""
    runs = dropouts(motion.values)
    if not runs:
        return motion, []
    rotations = np.zeros(motion.values.shape[1], bool)
    rotations[motion.skeleton.rotation_columns] = True
    return motion.with_values(bridged(motion.values, runs, rotations)), runs


def _dropout_warning(runs: list[tuple[int, int]]) -> str:
    held = sum(b - a for a, b in runs)
    return (f"{counted(held, 'frame')} ({ranges_text(runs)}) repeat the frame before them exactly and the frame after "
            f"jumps by what they held (a capture's dropout): the body carries on through them, grounded on the "
            f"pose between the frames around them; the file's angles there are written back as they are")


def _frame_time(motion: Motion, options: Options) -> tuple[float, str]:
    """The frame time the grounding runs at, and how it was found: --fps, or the header's."""
    if options.fps is None:
        return motion.frame_time, "from the header's Frame Time"
    if not options.fps > 0:
        raise ValueError(f"--fps must be positive, not {options.fps}")
    return 1.0 / options.fps, "given (--fps)"


def _contact_motion(motion: Motion, body: BodyModel, pose, carrier: int, method: str):
    """The contact points body-relative (body_relative_points) and, for footfall's rolling pads,
    each contact joint's rotation: the joints the first kinematics pass did not keep (feet found by
    geometry, not by name) evaluated now."""
    rotations = None
    if method == "footfall":  # the rolling contact needs each contact joint's rotation
        rotations = pose.rotations
        missing = sorted({rolling_joint(motion.skeleton, p) for p in body.contact_points} - set(rotations))
        if missing:
            rotations.update(forward_kinematics(motion, carrier, joints=missing,
                                                keep_rotations=tuple(missing)).rotations)
    unkept = sorted({p.joint for p in body.contact_points} - set(pose.kept))
    if unkept:  # feet found by geometry, not by name: their joints were not kept by the first pass
        pose.kept.update(forward_kinematics(motion, carrier, joints=unkept, keep_positions=unkept).kept)
    return body_relative_points(motion, body, pose, rotations)


def _kept_above_floor(grounding: GroundingResult, lowest: np.ndarray, options: Options,
                      first: int) -> tuple[np.ndarray, list[str]]:
    """(F,) the frames where a joint (``lowest``: any joint's body-relative height) would go more
    than SINK_DEPTH under the floor, before any lift (floor work's cue), and the warning of the
    lift that keeps footfall's body above it (the carrier's height raised in place)."""
    sinking = lowest + grounding.translation[:, 1] - options.ground < -SINK_DEPTH
    sinking[:first] = False
    if options.method != "footfall":
        return sinking, []
    lift = _floor_lift(lowest, grounding.translation[:, 1], options.ground, sinking)
    if not lift.any():
        return sinking, []
    grounding.translation[:, 1] += lift  # nothing goes through the floor: a glitch's frame, what floor work left under it
    lifted = int(np.count_nonzero(lift))
    return sinking, [f"lifted the body by up to {100 * lift.max():.1f} cm in {counted(lifted, 'frame')} "
                     f"({ranges_text(_runs(lift > 0))}) where a joint would go more than "
                     f"{100 * SINK_DEPTH:.0f} cm under the floor"]


def _ground(motion: Motion, options: Options, contacts: str, *, release: bool = False,
            joins: tuple[int, ...] = ()) -> Result:
    """ground_motion with the contact points of ``contacts`` (feet, ends or all)."""
    started = time.perf_counter()
    source, held = motion, []  # the file's values are written back; footfall grounds its dropouts bridged
    if options.method == "footfall":
        motion, held = _bridged(motion)
    carrier = choose_carrier(motion.skeleton, motion.values, options.joint)
    named_feet = feet_by_name(motion.skeleton, carrier.value)  # their rotations come with the one FK pass
    masses = segment_masses(motion.skeleton, carrier.value)
    pose = _pose(motion, carrier.value, named_feet, masses, spin=options.method == "footfall")
    body = infer_body(motion, joint=options.joint, up=options.up, units=options.units,
                      contacts=contacts, tpose=options.tpose, pose=pose)
    frame_time, fps_how = _frame_time(motion, options)
    points, point_rotations = _contact_motion(motion, body, pose, carrier.value, options.method)
    grip = grip_joints(motion.skeleton, body.carrier.value)  # the hands and the head's top, by name
    others = _other_parts_heights(motion, body, pose, grip, limbs=contacts != "all")
    hands, head_height = (_grip_parts(motion, body, pose, grip) if options.method == "footfall" and options.hang
                          else (None, None))
    com = pose.com @ body.canonical.T
    joints = sorted(set(pose.kept) - {carrier.value})
    lowest = (pose.at_many(joints) @ body.canonical[1]).min(axis=1)  # any joint's
    # height but the carrier's (a floor root, which sits at the floor: no body part)
    if held:  # a dropout's frames are written as the file holds them, not bridged: the lift judges those
        written = forward_kinematics(source, carrier.value, keep_positions=joints)
        lowest = np.minimum(lowest, (written.at_many(joints) @ body.canonical[1]).min(axis=1))
    pose.kept.clear()  # every position needed is in `points` now
    input_travel = _input_travel_m(motion, body, pose)
    carrier_values = None
    if release:
        carrier_values, source = _released(source, carrier.value)
    first = body.motion_start
    data = GroundingInput(points=points, com=com, frame_time=frame_time, first=first, ground=options.ground,
                          gravity=GRAVITY,
                          point_rotations=point_rotations, point_kinds=tuple(p.kind for p in body.contact_points),
                          point_feet=tuple(p.foot for p in body.contact_points),
                          radii=np.array([p.radius * float(body.units.value) + options.sole
                                          for p in body.contact_points]),
                          smooth=options.smooth, hands=hands, head_height=head_height,
                          hold_toes=options.hold_toes, terrain=options.floor, seats=options.hang, joins=joins,
                          spin=None if pose.spin is None else spin_in(pose.spin, body.canonical, frame_time))
    k = (upsample_factor(frame_time, len(points), first, options.smooth, com, GRAVITY, joins)
         if options.method == "footfall" else 1)
    solved_on = data if k == 1 else _interpolated_input(data, motion, body, carrier.value, named_feet, masses, grip, k)
    grounding = _solve_at_size(solved_on, options.method, body_size(body))
    if k > 1 and grounding.likely_fps is not None:  # it looks played too fast: the report names rates of the file's
        solved_on, k = data, 1
        grounding = _solve_at_size(data, options.method, body_size(body))
    units_warning: list[str] = []
    if options.units is None and len(body.unit_candidates) > 1 and options.method == "footfall":
        metres_read = float(body.units.value)
        body, grounding = _scale_from_flights(body, solved_on, grounding, options)
        rescale = float(body.units.value) / metres_read  # the motion chose another unit: every metre read so far
        if rescale != 1.0:
            others = None if others is None else {part: h * rescale for part, h in others.items()}
            lowest, input_travel = lowest * rescale, input_travel * rescale
    elif options.units is not None and options.method == "footfall":
        units_warning = _given_units_against_flights(body, solved_on, grounding, options)
    if k > 1:
        grounding = at_input_frames(grounding, len(points), first, k)
    warnings = (list(body.warnings) + units_warning + ([_dropout_warning(held)] if held else []) + list(grounding.warnings)
                + _clip_warnings(grounding, frame_time, first))
    if options.units is None:
        warnings = [_or_smaller(w, body, grounding.falls_share) for w in warnings]
    if others is not None:
        warnings += _parts_below_floor(others, grounding.translation[:, 1] - options.ground, frame_time, first)
    sinking, lifted = _kept_above_floor(grounding, lowest, options, first)
    warnings += lifted
    world_file = grounding.translation @ np.linalg.inv(body.canonical).T  # canonical metres -> file axes, units
    local = np.einsum("fji,fj->fi", pose.carrier_parent_rotation, world_file)  # R^T @ T
    result = Result(source=source, body=body, grounding=grounding, translation=local, frame_time=frame_time,
                    fps_how=fps_how, warnings=warnings, carrier_values=carrier_values,
                    input_travel_m=input_travel, floor_how=_floor_how(options), contacts_how=contacts,
                    sinking=sinking)
    result.seconds = time.perf_counter() - started
    return result


def _pose(motion: Motion, carrier: int, named_feet, masses, spin: bool = False):
    """The one kinematics pass the grounding reads: the centre of mass (``masses``), with ``spin``
    the angular momentum about it, the named feet's rotations and the positions the body model needs."""
    return forward_kinematics(motion, carrier, keep_rotations=tuple(j for chain in named_feet for j in chain),
                              keep_positions=positions_needed(motion.skeleton, carrier), segments=masses, spin=spin)


def _interpolated_input(data: GroundingInput, motion: Motion, body: BodyModel, carrier: int, named_feet,
                        masses, grip, k: int) -> GroundingInput:
    """``data`` from the motion interpolated k-fold from its first frame of motion on
    (kinematics.interpolated; grounding.rate: below 22 fps, a loop's cycle below 31): the contact points, their rotations,
    the centre of mass, the hands and the head evaluated on it, a loop's joins where they fall."""
    fine = interpolated(motion, k, data.first)
    pose = _pose(fine, carrier, named_feet, masses, spin=data.spin is not None)
    points, rotations = _contact_motion(fine, body, pose, carrier, "footfall")
    hands, head_height = (None, None) if data.hands is None else _grip_parts(fine, body, pose, grip)
    spin = None if pose.spin is None else spin_in(pose.spin, body.canonical, data.frame_time / k)
    return replace(data, points=points, com=pose.com @ body.canonical.T, frame_time=data.frame_time / k, spin=spin,
                   point_rotations=rotations, hands=hands, head_height=head_height,
                   joins=fine_joins(data.joins, data.first, k))


SIZE_LIMITS = (0.3, 3.0)  # the body sizes, against an adult's, footfall scales to (a toddler's to a giant's)
ADULT_SIZES = (0.8, 1.25)  # an adult's size, against 0.92 m hips: grounded as it is (CMU's: 0.90-1.04). The
# constants are measured on adults, and a 2 % change of scale can flip a brief touch-down's reading (05_16)


def body_size(body: BodyModel, metres_per_unit: float | None = None) -> float:
    """The body's size against an adult's: its hip height over 0.92 m (or leg length over 1.1 m);
    1 for an adult's (ADULT_SIZES)."""
    if not body.measure[1] > 0:
        return 1.0
    size = float(np.clip(_against_adult(body, metres_per_unit), *SIZE_LIMITS))
    return 1.0 if ADULT_SIZES[0] <= size <= ADULT_SIZES[1] else size


def _against_adult(body: BodyModel, metres_per_unit: float | None = None) -> float:
    """The body's measure (hip height or leg length) over an adult's, unclipped, in ``metres_per_unit``
    (default: its units)."""
    what, length = body.measure
    typical = TYPICAL_HIP_HEIGHT_M if what == "hip height" else TYPICAL_LEG_LENGTH_M
    return length * (float(body.units.value) if metres_per_unit is None else metres_per_unit) / typical


def _solve_at_size(data: GroundingInput, method: str, size: float) -> GroundingResult:
    """The grounding of a body ``size`` times an adult's as that of an adult moving alike: every
    length over ``size``, every time over sqrt(size), which keeps the accelerations, gravity's
    among them (the same Froude number: a child's jump of half the height lasts 0.7 the time).
    Every length footfall knows (1.5 cm of plantar tissue, a 2 cm contact band, a 1 cm lift) is an
    adult's; a child's or a giant's are the same share of their body. The answer is scaled back."""
    if size == 1.0:
        return solve(data, method)
    k = 1.0 / size
    adult = replace(data, points=data.points * k, com=data.com * k, frame_time=data.frame_time / np.sqrt(size),
                    ground=data.ground * k, radii=None if data.radii is None else data.radii * k,
                    hands=None if data.hands is None else data.hands * k,
                    head_height=None if data.head_height is None else data.head_height * k,
                    spin=None if data.spin is None else data.spin * size ** -1.5)  # length^2 / time
    result = solve(adult, method)
    result.translation = result.translation * size
    if result.radii is not None:
        result.radii = result.radii * size
    if result.clearance is not None:
        result.clearance = result.clearance * size
    if result.input_jitter is not None:
        result.input_jitter *= size
    if result.likely_fps:
        result.likely_fps = result.likely_fps / np.sqrt(size)
    if result.starts_hanging_m is not None:
        result.starts_hanging_m *= size
    result.footholds = [replace(h, height=h.height * size, position=(h.position[0] * size, h.position[1] * size))
                        for h in result.footholds]
    return result


SCALE_FIT = 0.3  # |log| of the flights' gravity over the one assumed, at most, for a scale they confirm (CMU's: 0.06)


def _solved_in(unit: str, body: BodyModel, data: GroundingInput, options: Options) -> GroundingResult:
    """The grounding with the file read in ``unit`` instead of the units ``data`` was read in."""
    k = UNITS_TO_M[unit] / float(body.units.value)
    return _solve_at_size(replace(
        data, points=data.points * k, com=data.com * k,
        hands=None if data.hands is None else data.hands * k,
        head_height=None if data.head_height is None else data.head_height * k,
        spin=None if data.spin is None else data.spin * k * k,
        radii=np.array([p.radius * UNITS_TO_M[unit] + options.sole for p in body.contact_points])),
        "footfall", body_size(body, UNITS_TO_M[unit]))


def _given_units_against_flights(body: BodyModel, data: GroundingInput, grounding: GroundingResult,
                                 options: Options) -> list[str]:
    """A warning where the units given (--units) contradict the motion: its long flights fall at
    more than SCALE_FIT (in log) off gravity in them and at gravity in another common unit of a
    human's size (a child's capture in inches given as CMU's unit: 0.49 g, and 1.01 in inches).
    Flights off gravity alone say nothing: a hang from a bar or a cartwheel reads as one (CMU's
    playground takes at their true scale: 0.06-0.54 g). None where no flight is long enough to
    tell (walks, runs)."""
    ratio = grounding.gravity_ratio
    if ratio is None or abs(np.log(max(ratio, 1e-6))) <= SCALE_FIT:
        return []
    what, length = body.measure
    fits = {}
    for unit in human_sized_units(what, length):
        if not np.isclose(UNITS_TO_M[unit], float(body.units.value)):
            tried = _solved_in(unit, body, data, options).gravity_ratio
            if tried is not None and abs(np.log(max(tried, 1e-6))) <= SCALE_FIT:
                fits[unit] = tried
    if not fits:
        return []
    hint = "; ".join(f"in {UNIT_NAMES.get(u, u)} ({what} {length * UNITS_TO_M[u]:.2f} m) they fall at {r:.2f} g"
                     for u, r in fits.items())
    return [f"the units given ({body.unit_name}) contradict the motion: its long flights fall at {ratio:.2f} g "
            f"in them, not 1 g; {hint}: check --units"]


def _scale_from_flights(body: BodyModel, data: GroundingInput, grounding: GroundingResult,
                        options: Options) -> tuple[BodyModel, GroundingResult]:
    """Where more than one common unit gives a human's size (hips 19.7 units: 1.11 m in CMU's unit,
    0.50 m in inches, a child's), the scale at which the long flights fall under gravity: a body
    read 2.2x too big falls at 0.3-0.5 g in the flight search (its parabolas stretched), one read
    right at 0.86-1.06 g. Without long flights at every candidate (walks, runs), a steady walk's
    stride tells (_scale_from_walk)."""
    scale = float(body.units.value)
    tries = {body.unit_name: grounding}
    for name in body.unit_candidates:
        if name != body.unit_name:
            tries[name] = _solved_in(name, body, data, options)
    ratios = {name: result.gravity_ratio for name, result in tries.items()}
    others = ", ".join(f"{body.measure[1] * UNITS_TO_M[n]:.2f} m in {n}" for n in body.unit_candidates
                       if n != body.unit_name)
    if any(r is None for r in ratios.values()):
        return _scale_from_walk(body, data, grounding, tries, others)
    best = min(ratios, key=lambda n: abs(np.log(max(ratios[n], 1e-6))))
    fits = ", ".join(f"{ratios[n]:.2f} g in {n}" for n in ratios)
    fits_best = abs(np.log(max(ratios[best], 1e-6))) <= SCALE_FIT
    if best == body.unit_name or not fits_best:
        kept = replace(body, units=Inferred(scale, f"{body.units.how}; the long flights fall at {fits}"))
        return (kept if fits_best else _unconfirmed(kept, others, f"the long flights fall at {fits}")), grounding
    how = (f"{body.measure[0]} {body.measure[1]:.4g} file units: {body.measure[1] * scale:.2f} m in {body.unit_name} "
           f"and {others}; the long flights fall at {fits}: {UNIT_NAMES.get(best, best)}")
    return replace(body, units=Inferred(UNITS_TO_M[best], how), unit_name=best), tries[best]


WALK_FIT = 0.4  # |log| of the hip height a gait's stride gives over a candidate's, at most, to choose it
# (CMU's five steady walks at their true scale: 0.28 at most, its four runs 0.42; the common units lie 0.79 or
# more apart)


def _scale_from_walk(body: BodyModel, data: GroundingInput, grounding: GroundingResult,
                     tries: dict[str, GroundingResult], others: str) -> tuple[BodyModel, GroundingResult]:
    """Where no long flight tells the scale, a steady walk's or run's stride does: a child's gait,
    read as a tall adult's, strides as often as a child's (gait.similar_leg_length; a run, over
    gait.WALK_AIRBORNE of its frames in the air, by the run's law). Each unit is judged on its own
    grounding (``tries``): read 2.2x too big, a run's flights and pads are a giant's and its path
    comes out short. Otherwise the size nearest an adult's stays, and the report says which others
    were possible."""
    scale = float(body.units.value)
    gaits, source = _gaits(data, grounding, tries)
    if not gaits:
        how = f"{body.units.how}; also a human's {body.measure[0]}: {others} (no long flight or steady gait to tell by)"
        return _unconfirmed(replace(body, units=Inferred(scale, how)), others,
                            "no flight of 0.3 s or more and no steady walk or run tells them apart"), grounding
    similar, told = {}, {}
    for name, (read, running) in gaits.items():
        leg = body.measure[1] * UNITS_TO_M[name]
        similar[name] = gait.similar_leg_length(read, leg, GRAVITY, gait.RUN_STRIDE_LAW if running else gait.STRIDE_LAW)
        told[name] = (f"{read.length / leg:.2f} hip heights every {read.period_s:.2f} s in {name} "
                      f"({'a run' if running else 'a walk'}), a {similar[name]:.2f} m hip height's")
    misfit = {name: abs(np.log(similar[name] / (body.measure[1] * UNITS_TO_M[name]))) for name in gaits}
    best = min(misfit, key=misfit.get)
    fits_best = misfit[best] <= WALK_FIT
    strides = f"the stride{source} by dynamic similarity: " + "; ".join(told.values())
    if best == body.unit_name or not fits_best:
        kept = replace(body, units=Inferred(scale, f"{body.units.how}; also a human's {body.measure[0]}: "
                                                   f"{others}; {strides}"))
        return (kept if fits_best else _unconfirmed(kept, others, strides)), grounding
    leg = body.measure[1] * scale
    how = (f"{body.measure[0]} {body.measure[1]:.4g} file units: {leg:.2f} m in {body.unit_name} "
           f"and {others}; {strides}: {UNIT_NAMES.get(best, best)}")
    return replace(body, units=Inferred(UNITS_TO_M[best], how), unit_name=best), tries[best]


def _gaits(data: GroundingInput, grounding: GroundingResult,
           tries: dict[str, GroundingResult]) -> tuple[dict[str, tuple[gait.Stride, bool]], str]:
    """Per candidate unit, the stride its own grounding gives and whether it is a run's (over
    gait.WALK_AIRBORNE of the frames in the air). The period is the feet's split's where it repeats
    steadily (gait.stride), the same for every unit; else, for a run too short to repeat, each
    unit's flights' cadence (gait.cadence_stride): read 2.2x too big, a child's 1 s run has no
    steady one. Empty where nothing steady tells; the second part names the cadence's use for the report."""
    feet = sorted({f for f in data.point_feet if f >= 0})
    walk = gait.stride([data.points[data.first:, [i for i, f in enumerate(data.point_feet) if f == foot]]
                        for foot in feet], grounding.translation[data.first:], data.frame_time)
    running = {name: float(np.mean(tried.airborne[data.first:])) > gait.WALK_AIRBORNE for name, tried in tries.items()}
    if walk is not None and walk.steadiness >= gait.STEADY:
        lag = int(round(walk.period_s / data.frame_time))  # the feet's split sets the period; each unit its length
        return {name: (replace(walk, length=gait.travel(tried.translation[data.first:], lag)), running[name])
                for name, tried in tries.items()}, ""
    cadences = {name: gait.cadence_stride(tried.flights, tried.translation, data.frame_time, data.first)
                for name, tried in tries.items() if running[name]}
    return {name: (read, True) for name, read in cadences.items() if read is not None}, " (from each unit's flights' cadence)"


def _or_smaller(warning: str, body: BodyModel, falls_share: float | None) -> str:
    """A frame-rate warning (the supported body falls faster than gravity) with the other reading
    that explains it, where one does: a body smaller than its units read (its lengths, and so its
    accelerations, a common unit's share of them, ``falls_share`` or less). A toddler's capture in
    inches (hips 0.41 m) has an adult's numbers in CMU's unit, and only its timing tells."""
    what, length = body.measure
    if not is_rate_warning(warning) or not falls_share or not length > 0:
        return warning
    read = float(body.units.value)
    smaller = [u for u, m in sorted(UNITS_TO_M.items(), key=lambda item: -item[1])
               if m / read <= falls_share and _against_adult(body, m) >= SIZE_LIMITS[0]]
    if not smaller:
        return warning
    unit = smaller[0]
    return (f"{warning}; or the body is smaller than its units read: in {UNIT_NAMES.get(unit, unit)} its {what} is "
            f"{length * UNITS_TO_M[unit]:.2f} m, and its falls stay within gravity (pass --units {unit})")


def _unconfirmed(body: BodyModel, others: str, why: str) -> BodyModel:
    """The body with a warning that its units are the nearest an adult's size and nothing in the
    motion confirmed them against another common unit's human size (a child's capture in inches
    reads as a tall adult's in CMU's unit: check)."""
    size = f"{body.measure[1] * float(body.units.value):.2f} m"
    return replace(body, warnings=tuple(body.warnings) + (
        f"units unconfirmed: the {body.measure[0]} is {size} in {body.unit_name} (kept: the nearer an "
        f"adult's) and {others}; {why}. If the body is not that size, pass --units",))


LOOP_COPIES = 5  # cycles laid end to end; the middle one is the loop's grounding
LOOP_MAX_FRAMES = 2400  # a loop cycle is short (a game's run: 0.5-1.6 s); longer takes are no cycle
LOOP_MATCH = 0.05  # of the leg's length: how near a loop's last pose lies to its first (the chain ends' RMS gap;
# a game's cycle: ~0; cycles cut from CMU's walks and runs at their most alike poses: 1-5 cm)


def _pose_track(motion: Motion, carrier: int) -> np.ndarray:
    """(frames, ends, 3) the chain ends' positions relative to the carrier (translation left out)."""
    ends = [i for i, j in enumerate(motion.skeleton.joints)
            if i != carrier and not motion.skeleton.children(i) and motion.skeleton.is_descendant(i, carrier)]
    pose = forward_kinematics(motion, carrier, joints=ends, keep_positions=ends)
    return pose.at_many(ends) if ends else np.zeros((motion.n_frames, 0, 3))


def loop_period(motion: Motion, options: Options = Options()) -> int | None:
    """The frames of one cycle when the clip is a loop, None when it is not. A loop's last pose
    meets its first: the chain ends lie within LOOP_MATCH of the leg's length of where they were
    (the cycle is its frames but the last), or nearer the first pose than the frame before the
    last does by a typical frame's change (the last frame is the one before the first: the cycle
    is all its frames); the body moves through the join as elsewhere (a take that stands still
    at both ends is no loop). A reference pose before the motion makes it a take, not a loop."""
    if motion.n_frames < 8:
        return None
    carrier = choose_carrier(motion.skeleton, motion.values, options.joint).value
    if options.tpose is not False and (find_reference_frame(motion.skeleton, motion.values).value == 0
                                       or find_lead_in(motion.skeleton, motion.values, motion.frame_time).value):
        return None
    track = _pose_track(motion, carrier)
    if not track.shape[1]:
        return None
    steps = np.sqrt(np.mean(np.sum(np.diff(track, axis=0) ** 2, axis=2), axis=1))
    typical = float(np.median(steps))
    leg = float(np.max(np.linalg.norm(track, axis=2).mean(axis=0)))  # the farthest chain end: about a leg
    if not typical > 0 or min(steps[0], steps[-1]) < 0.5 * typical:
        return None

    def gap(a: int) -> float:
        return float(np.sqrt(np.mean(np.sum((track[a] - track[0]) ** 2, axis=1))))

    if gap(-1) > LOOP_MATCH * leg + typical:
        return None
    # the last frame is the first's pose again, or the one just before it
    return motion.n_frames - 1 if gap(-1) < 0.5 * typical or gap(-2) < gap(-1) else motion.n_frames


def _ground_loop(motion: Motion, options: Options, period: int) -> Result:
    """One cycle of a loop grounded as the middle of LOOP_COPIES, laid end to end: every phase then
    has the motion on both sides of it, the one across the join as any other, one flight or one
    stance and the same speed on both sides of it; two copies either side let the flights found
    from the clip's first frames settle into the cycle's own phase, so where the cycle was cut does
    not change its reading (measured in docs/decisions.md, "Known limits"). The cycle's stride and
    velocity go in the report."""
    started = time.perf_counter()
    cycle = motion.values[:period]
    tiled = np.vstack([cycle] * LOOP_COPIES + [motion.values[period:]])
    copies = bvh.parse_bvh(bvh.format_bvh(motion.skeleton, tiled, motion.frame_time), path=motion.path)
    middle = ground_motion(copies, replace(options, loop=False),
                           joins=tuple(range(period, LOOP_COPIES * period, period)))
    start = (LOOP_COPIES // 2) * period
    frames = slice(start, start + motion.n_frames)
    grounding = _sliced(middle.grounding, frames)
    body = middle.body
    world = grounding.translation
    stride = middle.grounding.translation[start + period, [0, 2]] - middle.grounding.translation[start, [0, 2]]
    frame_time = middle.frame_time
    grounding.loop = {"period_frames": period, "stride_m": round(float(np.linalg.norm(stride)), 4),
                      "velocity_mps": [round(float(v), 4) for v in stride / (period * frame_time)],
                      "speed_mps": round(float(np.linalg.norm(stride) / (period * frame_time)), 4)}
    carrier = int(body.carrier.value)
    parent = forward_kinematics(motion, carrier, joints=[carrier], keep_positions=[]).carrier_parent_rotation
    world_file = world @ np.linalg.inv(body.canonical).T
    local = np.einsum("fji,fj->fi", parent, world_file)
    result = Result(source=motion, body=body, grounding=grounding, translation=local, frame_time=frame_time,
                    fps_how=middle.fps_how, warnings=[w for w in middle.warnings if "short clip" not in w],
                    input_travel_m=_input_travel_m(motion, body, forward_kinematics(
                        motion, carrier, joints=[carrier], keep_positions=[])), floor_how=middle.floor_how)
    result.seconds = time.perf_counter() - started
    return result


def _sliced(grounding: GroundingResult, frames: slice) -> GroundingResult:
    """The grounding of ``frames`` of a longer one (grounding.rate.read_at): its arrays cut, its
    ranges shifted and clipped, its horizontal path starting at the origin."""
    start = frames.start
    out = read_at(grounding, np.arange(start, frames.stop))  # its arrays copies (indexed by an array)
    out.translation[:, [0, 2]] -= out.translation[0, [0, 2]]
    out.warnings = list(grounding.warnings)
    out.starts_in_air = bool(out.airborne[0]) if len(out.airborne) else False
    out.ends_in_air = bool(out.airborne[-1]) if len(out.airborne) else False
    out.starts_hanging_m = grounding.starts_hanging_m if start == 0 else None
    return out


SHORT_CLIP_SECONDS = 1.0  # a clip this short holds a step or two: little stance to read a flight's speed from
IN_THE_AIR_SECONDS = 0.1  # a clip in the air but for less support than this (a heel strike's ~40 ms, twice) has none
# to read a speed or a floor from


def _clip_warnings(grounding: GroundingResult, frame_time: float, first: int) -> list[str]:
    """What a user should know of a clip too short, or too much in the air, to be read as a take:
    never a silent floor-standing answer."""
    frames = len(grounding.airborne) - first
    out = []
    supported = int(np.sum(~grounding.airborne[first:]))
    if supported < frames and supported * frame_time < IN_THE_AIR_SECONDS:
        out.append(f"no frame stands on the floor ({supported} of {frames} supported): the clip is in the air "
                   "throughout, so its height and speed follow its flight alone")
    elif frames * frame_time < SHORT_CLIP_SECONDS:
        out.append(f"a short clip ({frames * frame_time:.2f} s): its flights keep the speed of the little stance in "
                   "it, and its floor is where its feet stand in those frames")
    return out


def _floor_how(options: Options) -> str:
    where = f"at {options.ground:g} m"
    if options.method != "footfall":
        return f"{where}, met by the lowest contact point itself (the paper's)"
    if options.sole:
        return (f"{where}, met by {100 * PLANTAR_TISSUE:g} cm of plantar tissue and {100 * options.sole:g} cm"
                " of sole (--sole) under the lowest foot joint")
    return (f"{where}, met by {100 * PLANTAR_TISSUE:g} cm of plantar tissue under the lowest foot joint"
            f" (--ground {options.ground - PLANTAR_TISSUE:g} puts the joint itself on it)")


def _grip_parts(motion: Motion, body: BodyModel, pose, grip) -> tuple[np.ndarray | None, np.ndarray | None]:
    """(frames, 2, 3) the left and right hands' End Sites' mean and (frames,) the head's top
    height, canonical, carrier translation left out: what tells a body hanging from its hands.
    ``grip``: grip_joints' answer; (None, None) when it is None (no two hands or no head named)."""
    if grip is None:
        return None, None
    left, right, top = grip
    missing = sorted({top, *left, *right} - set(pose.kept))
    if missing:
        pose.kept.update(forward_kinematics(motion, body.carrier.value, joints=missing, keep_positions=missing).kept)
    order, _, scaled = _canonical_axes(body)
    hands = np.empty((motion.n_frames, 2, 3))
    for side, ends in enumerate((left, right)):
        total = pose.at(ends[0]).copy()
        for end in ends[1:]:
            total += pose.at(end)
        hands[:, side] = total[:, order] * (scaled / len(ends))
    return hands, pose.at(top)[:, order[1]] * scaled[1]


BELOW_FLOOR = 0.03  # m: a knee or hand joint centre this far under the floor is in it, pad or not
SINK_DEPTH = 0.02  # m: any joint centre this far under the floor, for BELOW_FLOOR_SECONDS in all, asks for
# floor work's contacts (the evaluation's penetration depth: a pad is 1-2 cm of tissue under a joint)
BELOW_FLOOR_SECONDS = 0.1  # ... for this long (a glitch is shorter)
LIFTED_TO = SINK_DEPTH - 1e-4  # m under the floor: where a joint deeper than SINK_DEPTH is lifted to, at the last
# (a one-frame glitch of the capture, what floor work's contacts leave under it)


def _floor_lift(lowest: np.ndarray, height: np.ndarray, ground: float, sinking: np.ndarray) -> np.ndarray:
    """(F,) metres to lift the carrier by on the ``sinking`` frames: its ``lowest`` joint (carrier
    height left out) to LIFTED_TO under the floor at ``ground``; 0 elsewhere."""
    return np.where(sinking, ground - LIFTED_TO - lowest - height, 0.0)


def _other_parts_heights(motion: Motion, body: BodyModel, pose, grip, limbs: bool = True) -> dict[str, np.ndarray] | None:
    """Canonical heights (frames,), metres, carrier translation left out, of the parts no foot
    contact holds above the floor: with ``limbs``, the lowest knee and the lowest hand End Site
    (the parts that kneel or crawl, when they are not contact points); always the hips (where
    the legs meet) and the head's top (a body lying, or hanging with its feet above its hips),
    the head from ``grip`` (grip_joints' answer)."""
    skeleton = motion.skeleton
    used = {p.joint for p in body.contact_points}
    parts = []
    if limbs:
        parts += [("knees", [knee_of(skeleton, chain) for chain in body.feet]), ("hands", hand_end_sites(skeleton))]
    parts += [("hips", [leg_root(skeleton, body.carrier.value, body.feet)]), ("head", [grip[2]] if grip else [])]
    up = body.canonical[1]  # the canonical height of a file-axes position
    out = {}
    for name, joints in parts:
        joints = [j for j in joints if j >= 0 and j in pose.kept and j not in used]
        if joints:
            out[name] = (pose.at_many(joints) @ up).min(axis=1)
    return out or None


def _parts_below_floor(heights: dict[str, np.ndarray], carrier_height: np.ndarray, frame_time: float,
                       first: int) -> list[str]:
    """A warning per part (knees, hands, hips, head) that goes BELOW_FLOOR under the floor for at
    least BELOW_FLOOR_SECONDS: kneeling, sitting, crawling or lying, which feet-only contacts
    cannot carry."""
    out = []
    for name, height in heights.items():
        world = height[first:] + carrier_height[first:]
        below = np.flatnonzero(world < -BELOW_FLOOR)
        if len(below) * frame_time >= BELOW_FLOOR_SECONDS:
            where = (f"the {name} go {100 * -world.min():.0f} cm below the floor in {len(below)} frames "
                     f"({first + below[0]}-{first + below[-1] + 1})")
            if name in ("knees", "hands"):
                out.append(f"{where}: kneeling or crawling? --contacts all lets knees and hands carry the body")
            else:
                out.append(f"{where}: the body is not on its feet there (lying, or hanging with its feet above "
                           "its hips?), which the floor under the feet cannot carry")
    return out


def strip_bytes(motion: Motion, *, keep_height: bool = False, drop_channels: bool = False,
                joint: str | None = None, up: str | None = None) -> bytes:
    """The file with the carrier's translation removed (zeroed, vertical kept, or channels dropped)."""
    return b"".join(strip_parts(motion, keep_height=keep_height, drop_channels=drop_channels, joint=joint, up=up))


def strip_parts(motion: Motion, *, keep_height: bool = False, drop_channels: bool = False,
                joint: str | None = None, up: str | None = None):
    """strip_bytes as an iterator of byte strings (to stream a large take to a file)."""
    carrier = choose_carrier(motion.skeleton, motion.values, joint).value
    spec = motion.skeleton.joints[carrier]
    columns = [spec.channel_column(n) for n in POSITION_CHANNELS]
    if any(c is None for c in columns):
        raise bvh.BvhError(f"joint '{spec.name}' has no position channels to strip")
    translation = np.zeros((motion.n_frames, 3))
    if keep_height:
        body = infer_body(motion, joint=joint, up=up)
        axis = "xyz".index(body.up.value[-1])
        translation[:, axis] = motion.values[:, columns[axis]]
    if drop_channels:
        if carrier != 0:
            raise bvh.BvhError("--drop-channels removes a ROOT's position channels; the carrier is not the ROOT")
        return iter([bvh.render_without_positions(motion, carrier)])
    return bvh.render_parts(motion, carrier, translation)
