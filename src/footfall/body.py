"""What footfall infers about the body: carrier joint, T-pose frame, feet, contact
points, up axis, units, and the centre of mass.

Input of the grounding stage. Positions come from kinematics (file axes and units,
carrier translation left out); ``BodyModel.canonical`` turns them into the frame the
grounding works in: metres, +Y up, X and Z horizontal. Frames are 0-based. The hips are
where the feet's chains meet (``leg_root``), which may lie below the carrier (a floor root);
the rest pose is the zero-angle pose, with position channels at their medians, and it may not
stand (``rest_stands``: joint axes along the bones), in which case nothing is read from its shape.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from .bvh import POSITION_CHANNELS, ROTATION_CHANNELS, BvhError, Motion, Skeleton
from .kinematics import forward_kinematics

UNITS_TO_M = {"mm": 0.001, "cm": 0.01, "in": 0.0254, "cmu": 0.0254 / 0.45, "m": 1.0}
UNIT_NAMES = {"mm": "millimetres", "cm": "centimetres", "in": "inches",
              "cmu": "CMU-ASF units (1/0.45 in = 5.644 cm)", "m": "metres"}
TYPICAL_HIP_HEIGHT_M = 0.92  # standing adult, hip joint above the sole
TYPICAL_LEG_LENGTH_M = 1.1  # adult, hip joint to toe tip along the bones (thigh, shank, foot)
UP_AXES = ("y", "-y", "z", "-z", "x", "-x")  # the file's up axis and its sign: "-y" for a Y-down export

_FOOT_NAME = re.compile(r"foot|toe|ankle|heel|ball", re.IGNORECASE)
_HAND_NAME = re.compile(r"hand|finger|thumb|index|middle|ring|pinky|wrist|palm", re.IGNORECASE)
_NOT_LEG_NAME = re.compile(r"hand|finger|thumb|wrist|palm|arm|elbow|shoulder|clavicle|collar|head|neck|eye|jaw|"
                           r"nose|ear|spine|chest|tail", re.IGNORECASE)

# de Leva (1996) segment mass fractions (male), matched to joint names
# First match wins, so CMU's and Mixamo's "LeftUpLeg" weighs as a shank, not a thigh (4.3 % of the
# body, not 14.2 %). The anatomical order was measured (README "Accuracy"): the take-off-side
# stance velocity then varies more with the swinging legs and the flights' speed came out worse
# (median error 0.20 -> 0.22 m/s, jumps 0.23 -> 0.35), drift about the same (dance better, jumps
# and runs worse), and the truth's own COM no more ballistic in flight. A choice, measured.
_SEGMENT_CLASSES = [
    ("foot", re.compile(r"foot|ankle|toe", re.I), 0.0137),
    ("hand", re.compile(r"hand|wrist|finger|thumb|index|middle|ring|pinky", re.I), 0.0061),
    ("forearm", re.compile(r"forearm|elbow|lowerarm", re.I), 0.0162),
    ("upper arm", re.compile(r"arm|shldr|shoulder", re.I), 0.0271),
    ("shank", re.compile(r"leg|shin|calf|knee", re.I), 0.0433),
    ("thigh", re.compile(r"thigh|upleg|femur", re.I), 0.1416),
    ("head", re.compile(r"head|neck|eye|jaw", re.I), 0.0694),
]
_INHERITED = ("hand", "foot")  # what hangs below a hand (fingers) or a foot (toes) is part of it
_TRUNK_FRACTION = 0.4346


def _names_a_segment(name: str) -> bool:
    return any(pattern.search(name) for _, pattern, _ in _SEGMENT_CLASSES)


@dataclass(frozen=True)
class ContactPoint:
    name: str
    joint: int  # the joint (or End Site) it is attached to
    local_offset: np.ndarray  # (3,) in that joint's frame, file units (zero: the joint itself)
    foot: int  # which foot (index into BodyModel.feet); -1 for none
    kind: str  # "toe tip", "toe", "ankle", "end site", ...
    radius: float = 0.0  # file units: the sole/pad below the joint centre that touches the floor


@dataclass(frozen=True)
class Inferred:
    value: object
    how: str  # one line: how it was found (or "given")


def _motion_start(reference: Inferred, lead_in: Inferred) -> int:
    return max(int(lead_in.value or 0), 1 if reference.value == 0 else 0)


@dataclass(frozen=True)
class BodyModel:
    carrier: Inferred  # joint index
    tpose_frame: Inferred  # 0 when frame 0 is a reference pose, else None
    up: Inferred  # "y", "z" or "x"
    units: Inferred  # metres per file unit (float)
    unit_name: str
    feet: tuple[tuple[int, ...], ...]  # per foot: joints from the ankle to the end site
    contact_points: tuple[ContactPoint, ...]
    segment_masses: tuple[tuple[int, int, float], ...]  # (joint, child, mass fraction)
    warnings: tuple[str, ...] = ()
    lead_in: Inferred = Inferred(0, "")  # frames before the motion proper (a reference pose, a blend-in)
    rest_pose: Inferred = Inferred(True, "")  # whether the zero-angle pose stands (the pads start from it)
    unit_candidates: tuple[str, ...] = ()  # the common units that give a human's size, when inferred
    measure: tuple[str, float] = ("", 0.0)  # ("hip height" or "leg length", file units) the units were read from

    @property
    def motion_start(self) -> int:
        """The first frame of motion: frames before it are left out of the grounding."""
        return _motion_start(self.tpose_frame, self.lead_in)

    @property
    def canonical(self) -> np.ndarray:
        """3x3 matrix: file axes -> canonical (+Y up), already scaled to metres."""
        return _axes_to_canonical(self.up.value) * float(self.units.value)


def up_axis_name(text) -> str:
    """The up axis as footfall writes it ("y", "-y", "z", ...) from what a user types ("+Y", "y", "-z")."""
    key = str(text).strip().lower().replace(" ", "").lstrip("+")
    if key not in UP_AXES:
        raise ValueError(f"unknown up axis {text!r}; use one of: {', '.join(UP_AXES)} (a minus sign for a file "
                         "whose up points along the axis's negative side, as Y-down exports do)")
    return key


def up_vector(up: str) -> np.ndarray:
    """The file-axes unit vector of an up axis ("-y": (0, -1, 0))."""
    out = np.zeros(3)
    out["xyz".index(up[-1])] = -1.0 if up.startswith("-") else 1.0
    return out


_CANONICAL = {  # file axes -> canonical (+Y up), each a turn (det +1): Y up, Z up with Y forward, ...
    "y": ((1, 0, 0), (0, 1, 0), (0, 0, 1)),
    "-y": ((1, 0, 0), (0, -1, 0), (0, 0, -1)),  # turned 180 degrees about X
    "z": ((1, 0, 0), (0, 0, 1), (0, -1, 0)),  # canonical (x, y, z) = (x, z, -y)
    "-z": ((1, 0, 0), (0, 0, -1), (0, 1, 0)),
    "x": ((0, 1, 0), (1, 0, 0), (0, 0, -1)),
    "-x": ((0, 1, 0), (-1, 0, 0), (0, 0, 1)),
}


def _axes_to_canonical(up: str) -> np.ndarray:
    if up not in _CANONICAL:
        raise ValueError(f"unknown up axis {up!r}; use one of: {', '.join(UP_AXES)}")
    return np.array(_CANONICAL[up], dtype=float)


# ----------------------------------------------------------------------------- carrier


def choose_carrier(skeleton: Skeleton, values: np.ndarray, name: str | None = None) -> Inferred:
    """The joint whose position channels carry the body's translation."""
    if name:
        return Inferred(skeleton.index(name), "given (--joint)")
    root = skeleton.joints[0]
    root_columns = [root.channel_column(n) for n in POSITION_CHANNELS if n in root.channels]
    if root_columns and np.ptp(values[:, root_columns], axis=0).max() > 0:
        return Inferred(0, f"the ROOT '{root.name}' has moving position channels")
    index = 0
    while True:  # a static ROOT with a single child chain: e.g. joint_Root above Hips
        kids = [c for c in skeleton.children(index) if not skeleton.joints[c].is_end_site]
        if len(kids) != 1:
            break
        index = kids[0]
        if any(n in skeleton.joints[index].channels for n in POSITION_CHANNELS):
            return Inferred(index, f"the ROOT '{root.name}' is static; '{skeleton.joints[index].name}' "
                                   "below it has position channels")
    how = "the ROOT" + (" (no position channels: they will be added)" if not root_columns else "")
    return Inferred(0, how)


# ----------------------------------------------------------------------------- T-pose


STEP_SAMPLE_FRAMES = 600  # frames the typical step is the median over: 5 s at 120 fps, many strides
# (a median steadies within a few hundred); a reference pose is frame 0, so a long take needs no more


def _rotation_steps(skeleton: Skeleton, values: np.ndarray):
    """(rotation columns of the first STEP_SAMPLE_FRAMES frames, mean absolute step per frame in
    degrees), or (None, None) without rotation channels."""
    columns = skeleton.rotation_columns
    if not columns:
        return None, None
    rotations = values[:STEP_SAMPLE_FRAMES][:, columns]
    return rotations, np.abs((np.diff(rotations, axis=0) + 180.0) % 360.0 - 180.0).mean(axis=1)


REST_POSE_SHARE = 0.2  # a frame 0 whose mean angle is under this share of frame 1's is the rest pose


def find_reference_frame(skeleton: Skeleton, values: np.ndarray) -> Inferred:
    """Frame 0 is a reference pose (e.g. cgspeed's T-pose) when it jumps far from frame 1:
    more than 15 typical frame steps, or 3 when frame 0 is a set pose and frame 1 is not: its
    angles whole degrees, or all near zero (the skeleton's rest pose: mean angle under a fifth
    of frame 1's). At 30 fps a typical step is 4x a 120 fps one, so the jump from a set pose
    is only ~10 typical steps there."""
    if values.shape[0] < 2:
        return Inferred(None, "too few frames to tell")
    rotations, step = _rotation_steps(skeleton, values)
    if rotations is None:
        return Inferred(None, "no rotation channels")
    whole = np.abs(rotations[:2] - np.round(rotations[:2])) < 1e-9
    integers = bool(np.all(whole[0]) and not np.all(whole[1]))
    size = np.abs((rotations[:2] + 180.0) % 360.0 - 180.0).mean(axis=1)
    at_rest = bool(size[0] < REST_POSE_SHARE * size[1])
    if values.shape[0] == 2 and not (integers or at_rest):  # no typical step to compare with
        return Inferred(None, "too few frames to tell")
    first, typical = step[0], (np.median(step[1:]) if len(step) > 1 else 0.0)  # two frames: the set pose alone tells
    if first > max((3.0 if integers or at_rest else 15.0) * typical, 1.0):
        why = "integer angles, " if integers else ("near-zero angles, " if at_rest else "")
        typical_said = f"typical step {typical:.2f} deg" if len(step) > 1 else "the clip's only step"
        return Inferred(0, f"frame 0 is a reference pose ({why}{first:.1f} deg mean jump to frame 1, "
                           f"{typical_said}): it is left out of the grounding")
    return Inferred(None, "frame 0 is motion")


SYMMETRIC_POSE = 0.03  # m: a set pose holds its left and right feet, knees and hands level within this
SET_POSE_FOLLOWING = 3  # frame steps after the first, each of which a set pose's jump is 3 times too: the jump
# is a cut, and the motion after it moves at its own pace (a jump shot cut in its flight, hands together on
# the ball, is as symmetric as a set pose and as fast in its next frames)


def find_symmetric_reference(skeleton: Skeleton, values: np.ndarray, pose, feet, up_vector: np.ndarray,
                             metres_per_unit: float) -> Inferred | None:
    """Frame 0 is a reference pose when it jumps more than 3 typical steps to frame 1, and more
    than 3 of each of the SET_POSE_FOLLOWING steps after it (the bundled clips' T-poses in that
    form: 4.9-10.3), and is left-right symmetric: both feet, both knees and both hands level
    within SYMMETRIC_POSE (a T-, A- or N-pose; a CMU T-pose: 0.6-2.4 cm, its first motion frames
    3-58 cm). For skeletons whose set pose has neither whole-degree nor zero angles (joint axes
    along the bones), where at 30 fps the jump from it is only ~5-10 typical steps. None when it
    does not tell."""
    if len(feet) != 2 or values.shape[0] < 3:
        return None
    _, step = _rotation_steps(skeleton, values)
    if step is None:
        return None
    first, typical = step[0], float(np.median(step[1:]))
    following = float(step[1:1 + SET_POSE_FOLLOWING].max())  # motion fast where the clip starts stays fast
    if not first > max(3.0 * max(typical, following), 1.0):
        return None
    sides = {side: [h for h in hand_end_sites(skeleton) if _side(skeleton.joints[skeleton.joints[h].parent].name) == side]
             for side in ("l", "r")}
    pairs = [([feet[0][-1]], [feet[1][-1]]), ([knee_of(skeleton, feet[0])], [knee_of(skeleton, feet[1])])]
    if sides["l"] and sides["r"]:
        pairs.append((sides["l"], sides["r"]))
    level = []
    for left, right in pairs:
        if not all(j in pose.kept for j in left + right):
            return None
        heights = [float(np.mean([pose.at(j)[0] @ up_vector for j in side])) for side in (left, right)]
        level.append(abs(heights[0] - heights[1]) * metres_per_unit)
    if max(level) >= SYMMETRIC_POSE:
        return None
    return Inferred(0, f"frame 0 is a reference pose (left-right symmetric within {100 * max(level):.1f} cm, "
                       f"{first:.1f} deg mean jump to frame 1, typical step {typical:.2f} deg): it is left out "
                       "of the grounding")


LEAD_IN_STEPS = 5.0  # a blend-in moves every joint this many typical steps per frame, or more
LEAD_IN_SECONDS = 0.25  # ... for at most this long


def find_lead_in(skeleton: Skeleton, values: np.ndarray, frame_time: float) -> Inferred:
    """Frames at the start that blend from a rest pose into the capture (some conversions,
    e.g. DAZ/Poser-friendly releases, interpolate over the first few frames): every joint
    moving over LEAD_IN_STEPS typical frame steps per frame, for at most LEAD_IN_SECONDS.
    The value is the first frame of motion (0: none)."""
    if values.shape[0] < 8:
        return Inferred(0, "")
    _, step = _rotation_steps(skeleton, values)
    if step is None:
        return Inferred(0, "")
    typical = float(np.median(step))
    fast = step > max(LEAD_IN_STEPS * typical, 1e-9)
    limit = max(1, int(round(LEAD_IN_SECONDS / frame_time))) if frame_time > 0 else 1
    count = int(np.argmin(fast)) if not fast.all() else len(fast)
    if count < 2 or count > limit:  # one fast step is the reference-pose rule's; a long one is motion
        return Inferred(0, "")
    return Inferred(count, f"frames 0-{count - 1} blend into the motion ({step[:count].mean():.2f} deg mean "
                           f"step against a typical {typical:.2f} deg): left out of the grounding")


# ----------------------------------------------------------------------------- feet


def _end_sites_below(skeleton: Skeleton, carrier: int) -> list[int]:
    """The chain ends below the carrier: End Sites, and joints with no child (files that omit
    End Sites end their chains at the last joint)."""
    parents = {j.parent for j in skeleton.joints}
    return [i for i, j in enumerate(skeleton.joints)
            if i not in parents and i != carrier and skeleton.is_descendant(i, carrier)]


def feet_by_name(skeleton: Skeleton, carrier: int) -> tuple[tuple[int, ...], ...]:
    """Per foot, the joints from the ankle down to the end site, for chains named foot/toe/ankle.
    A foot whose ankle branches (a heel End Site beside the toes) is the longest chain from it;
    the other ends are its ``heel_ends``."""
    feet: dict[int, tuple[int, ...]] = {}
    for end in _end_sites_below(skeleton, carrier):
        chain = skeleton.ancestors(end)
        chain = chain[: chain.index(carrier)]  # end site .. just below carrier
        names = " ".join(skeleton.joints[j].name for j in chain[:4])
        if _FOOT_NAME.search(names) and not _HAND_NAME.search(names):
            foot_joints = [j for j in chain if _FOOT_NAME.search(skeleton.joints[j].name)]
            ankle = foot_joints[-1] if foot_joints else chain[min(2, len(chain) - 1)]
            foot = tuple(reversed(chain[: chain.index(ankle) + 1]))
            if ankle not in feet or _reach(skeleton, foot) > _reach(skeleton, feet[ankle]):
                feet[ankle] = foot
    return tuple(_without_null_tip(skeleton, chain) for chain in feet.values())


TOE_BENDS_DEG = 1.0  # a toe joint whose angles span less than this never bends in the motion


def _bends(motion: Motion, joint: int) -> bool:
    """Whether a joint's rotation channels move by TOE_BENDS_DEG or more over the motion."""
    spec = motion.skeleton.joints[joint]
    columns = [c for c in (spec.channel_column(name) for name in ROTATION_CHANNELS) if c is not None]
    if not columns or not motion.n_frames:
        return False
    values = motion.values[:, columns]
    return bool((values.max(axis=0) - values.min(axis=0) >= TOE_BENDS_DEG).any())


def _null_end(skeleton: Skeleton, joint: int) -> bool:
    """An End Site at its parent joint (OFFSET 0 0 0): it marks no point of its own."""
    spec = skeleton.joints[joint]
    return spec.is_end_site and not np.any(spec.offset)


def _without_null_tip(skeleton: Skeleton, chain: tuple[int, ...]) -> tuple[int, ...]:
    """A foot chain without a final End Site of zero length. Ubisoft LaFAN1's skeleton ends its
    feet so: LeftFoot -> LeftToe (the ball, 17 cm on) -> End Site at LeftToe itself. Its toes'
    tip is then missing, not at the ball (see _missing_toes)."""
    if len(chain) > 2 and _null_end(skeleton, chain[-1]):
        return chain[:-1]
    return chain


def _reach(skeleton: Skeleton, chain) -> float:
    """Length along a chain's bones (file units): its OFFSETs from the ankle to the end."""
    return float(sum(np.linalg.norm(skeleton.joints[j].offset) for j in chain[1:]))


def heel_ends(skeleton: Skeleton, chain) -> list[int]:
    """The chain ends below a foot's ankle that are not on the foot's own chain (a heel End Site)."""
    ankle = chain[0]
    return [end for end in _end_sites_below(skeleton, ankle) if end not in chain and not _null_end(skeleton, end)]


def _not_a_leg(skeleton: Skeleton, end: int, carrier: int) -> bool:
    """Whether a chain end's way up to the carrier passes a joint named like an arm, a hand, the
    head or the spine: no leg of a body (a VR rig's hands and head, a legless skeleton's)."""
    chain = skeleton.ancestors(end)
    chain = chain[: chain.index(carrier)] if carrier in chain else chain
    return any(_NOT_LEG_NAME.search(skeleton.joints[j].name) for j in chain if not skeleton.joints[j].is_end_site)


def _branch(skeleton: Skeleton, end: int, split: int) -> int:
    """The joint just below ``split`` on the way from it to ``end`` (which leg an end is on)."""
    chain = skeleton.ancestors(end)
    return chain[chain.index(split) - 1] if split in chain and chain.index(split) > 0 else end


def _foot_chain(skeleton: Skeleton, end: int, carrier: int, rest: np.ndarray | None) -> tuple[int, ...]:
    """A foot found by geometry: the end and its ancestors (up to two) within a foot's length of
    it in the rest pose, a third of the carrier-to-end distance; ankle first."""
    chain = skeleton.ancestors(end)
    chain = chain[: chain.index(carrier)]
    foot = chain[: min(3, len(chain))]
    if rest is not None:
        limit = np.linalg.norm(rest[end] - rest[carrier]) / 3.0
        foot = [j for j in foot if np.linalg.norm(rest[j] - rest[end]) <= limit] or [end]
    return _without_null_tip(skeleton, tuple(reversed(foot)))


def find_feet(skeleton: Skeleton, carrier: int, pose, rest: np.ndarray | None = None) -> tuple[tuple[int, ...], ...]:
    """Per foot, the joints from the ankle down to the end site: by name, else by geometry: the
    two chain ends lying farthest down on different legs (below the joint where the candidates'
    ways part), each with the ancestors that stay within a foot's length of it; an end whose way
    up passes an arm, a hand, the head or the spine is no foot (a VR rig's hands and head)."""
    feet = feet_by_name(skeleton, carrier)
    if feet:
        return feet
    ends = [e for e in _end_sites_below(skeleton, carrier) if not _not_a_leg(skeleton, e, carrier)]
    if not ends:
        return ()
    median = np.nanmedian(pose.at_many(ends), axis=0)
    spread = np.abs(median).max(axis=0)
    up = int(np.argmax(spread))
    # down is the side where two end sites lie far from the carrier (the feet), not one (the head)
    reach = {sign: np.sort(sign * median[:, up])[::-1] for sign in (1.0, -1.0)}
    down = max(reach, key=lambda sign: reach[sign][min(1, len(ends) - 1)])
    order = [ends[k] for k in np.argsort(down * median[:, up])[::-1]]
    common = set(skeleton.ancestors(order[0]))
    for end in order[1:]:
        common &= set(skeleton.ancestors(end))
    split = max(common, key=lambda j: len(skeleton.ancestors(j))) if common else carrier
    chosen, legs = [], set()
    for end in order:
        leg = _branch(skeleton, end, split)
        if leg not in legs:
            chosen.append(end)
            legs.add(leg)
        if len(chosen) == 2:
            break
    return tuple(_foot_chain(skeleton, end, carrier, rest) for end in chosen)


FLOOR_REACH = 0.1  # of the leg's length: a limb whose end comes this near the feet's lowest ...
FLOOR_SHARE = 0.25  # ... in this share of the frames stands too (a quadruped's leg; a cartwheel's hand is down for 5 %)


def limbs_on_the_floor(skeleton: Skeleton, carrier: int, pose, feet, up: np.ndarray, rest: np.ndarray) -> tuple:
    """The other legs that stand: chain ends (not on a foot, not the head's) whose height comes
    within FLOOR_REACH of the leg's length of the feet's lowest point in FLOOR_SHARE of the frames
    or more, on legs of their own (a quadruped's front legs, named like arms: Truebones' elephant
    names them Hand). A human's hands stay a leg's length over the floor but when crawling."""
    on_feet = {j for chain in feet for j in chain} | {e for chain in feet for e in heel_ends(skeleton, chain)}
    hips = leg_root(skeleton, carrier, feet)
    leg = float(np.median([np.linalg.norm(rest[chain[-1]] - rest[hips]) for chain in feet]))
    lowest = np.min([pose.at(chain[-1]) @ up for chain in feet], axis=0)
    out: list[tuple[int, ...]] = []
    for end in _end_sites_below(skeleton, carrier):
        if end in on_feet or end not in pose.kept or _HEAD_NAME.search(skeleton.joints[skeleton.joints[end].parent].name):
            continue
        if np.percentile(pose.at(end) @ up - lowest, 100 * FLOOR_SHARE) > FLOOR_REACH * leg:
            continue
        if not any(_same_leg(skeleton, rest, end, chain[-1], leg) for chain in (*feet, *out)):
            out.append(_foot_chain(skeleton, end, carrier, rest))
    return tuple(out)


def _same_leg(skeleton: Skeleton, rest: np.ndarray, end: int, other: int, leg: float) -> bool:
    """Whether two chain ends are on one leg: their ways up meet within half a leg of ``end`` in
    the rest pose (a foot's two toes meet at the foot; two front legs meet at the chest, a leg's
    length up, even where one spine carries both, as an animal's does)."""
    theirs = set(skeleton.ancestors(other))
    meet = next((j for j in skeleton.ancestors(end) if j in theirs), None)
    return meet is not None and float(np.linalg.norm(rest[meet] - rest[end])) < 0.5 * leg


def rest_up(rest_positions: np.ndarray, carrier: int, feet) -> np.ndarray:
    """Unit axis pointing from the feet to the hips in the rest pose (zero angles), where every
    joint's frame is the file's frame. It may differ from the motion's up (a rotated static ROOT)."""
    if not feet:
        return np.array([0.0, 1.0, 0.0])
    legs = rest_positions[carrier] - rest_positions[[chain[-1] for chain in feet]].mean(axis=0)
    axis = int(np.argmax(np.abs(legs)))
    out = np.zeros(3)
    out[axis] = 1.0 if legs[axis] >= 0 else -1.0
    return out


BALL_REACH = 0.38  # ankle-to-end over knee-to-ankle: below it a toe-less foot ends at the ball (CMU: 0.32; its toe tip: 0.45)
KNEE_PAD = 0.12  # the kneecap's front over the shank length (~5 cm before the joint centre of a 0.43 m shank)
ELBOW_PAD = 0.1  # the elbow's point over the forearm length (~2.5 cm behind the joint centre of a 0.26 m forearm)
SEAT_PAD = 0.25  # the sitting bones under the hip joints, tissue included, over the thigh length (~11 cm of 0.43 m)
TOE_LENGTH = 0.5  # the toes (ball to tip) over the ankle-to-ball length (CMU's skeleton: 0.48)


def _flat_foot_forward(motion: Motion, carrier: int, pose, feet, index: int, up_vector: np.ndarray) -> np.ndarray | None:
    """For a rest pose that does not stand: the direction, in the frame of foot ``index``'s end,
    in which its ankle-to-end bone points along the floor while that foot is the body's lowest
    (its median over those frames): the flat foot's forward, which a standing rest pose shows."""
    chain = feet[index]
    ankle, end = chain[0], chain[-1]
    rotation = forward_kinematics(motion, carrier, joints=[end], keep_rotations=(end,)).rotations[end]
    heights = {f: pose.at_many(c) @ up_vector for f, c in enumerate(feet)}
    lowest = np.min([h.min(axis=1) for h in heights.values()], axis=0)
    mine = heights[index].min(axis=1)
    reach = float(np.linalg.norm(pose.at(end) - pose.at(ankle), axis=1).mean())
    supporting = mine <= lowest + 0.1 * reach  # within a tenth of the foot of the lowest point
    bone = pose.at(end)[supporting] - pose.at(ankle)[supporting]
    along = bone - (bone @ up_vector)[:, None] * up_vector
    local = np.einsum("fji,fj->fi", rotation[supporting], along)  # R^T v: into the end's frame
    local /= np.maximum(np.linalg.norm(local, axis=1, keepdims=True), 1e-12)
    direction = np.median(local, axis=0) if len(local) else np.zeros(3)
    size = float(np.linalg.norm(direction))
    return direction / size if size > 1e-6 else None  # None: no frame shows the foot along the floor


def _missing_toes(skeleton: Skeleton, chain, rest_positions: np.ndarray, up_vector: np.ndarray,
                  forward_in_foot: np.ndarray | None = None, toe_bends: bool | None = None):
    """For a foot without a toe joint whose end is the ball of the foot (nearer the ankle than
    a toe tip would be), the offset of the toes' tip from the ball in the foot's frame (file
    units): the ball-to-tip direction of the rest pose, flat on the floor, TOE_LENGTH of the
    ankle-to-ball length. None for a foot with toes, or whose end reaches the toe tip. A rigid
    foot's ball rises and slides forward as the heel lifts, while the real support, the toes,
    stays put: push-off pivots about their tip.
    ``toe_bends`` is None unless the end is a toe joint whose End Site is null (LaFAN1's
    skeleton): then the end is the ball, and its toes' tip is added when the joint bends in the
    motion (True: the tip turns with it), not when its angles never move (False: the capture
    pivots the foot about the ball; LaFAN1's toes keep one angle, and a tip added there dips
    6 cm below the flat foot's level at each push-off)."""
    if len(chain) != 2:
        return None
    ankle, end = chain
    knee = skeleton.joints[ankle].parent
    if knee < 0:
        return None
    reach = rest_positions[end] - rest_positions[ankle]
    shank = float(np.linalg.norm(rest_positions[ankle] - rest_positions[knee]))
    length = float(np.linalg.norm(reach))
    if toe_bends is False:  # a toe joint that never bends: the capture's foot pivots about its ball
        return None
    # a toe joint that bends, ending in a null End Site, is the ball however far it reaches; the
    # reach tells only a toe-less foot's end
    if not shank > 0 or not length > 0 or (length >= BALL_REACH * shank and toe_bends is None):
        return None
    if forward_in_foot is not None:  # from the motion (a rest pose that does not stand)
        return TOE_LENGTH * length * forward_in_foot
    forward = reach - (reach @ up_vector) * up_vector
    if np.linalg.norm(forward) < 0.5 * length:  # not a foot lying flat in the rest pose
        return None
    return TOE_LENGTH * length * forward / np.linalg.norm(forward)


BALL_SHARE = 0.32  # the ball of the foot lies this share of the shank's length ahead of the ankle (CMU's skeleton) ...
TIP_SHARE = 0.45  # ... the toes' tip this share ...
ANKLE_HEIGHT_SHARE = 0.1  # ... and the ankle joint this share above the sole (CMU's ankle: 3-8 cm over a 43 cm shank)


def _missing_foot(skeleton: Skeleton, chain, feet, rest: np.ndarray, up: np.ndarray):
    """For a leg that ends at the ankle (no bone below it: its End Site at the joint, or none),
    (ball, toes' tip) offsets in the ankle joint's frame, file units: ahead of the ankle along the
    body's forward in the rest pose (the hips' left-to-right turned about up, as the toes point),
    BALL_SHARE and TIP_SHARE of the shank ahead and ANKLE_HEIGHT_SHARE below it, flat; a rigid foot
    turning with the ankle joint. None for a leg with a foot, or where left and right are not told."""
    ankle = chain[0]
    knee = skeleton.joints[ankle].parent
    if knee < 0 or len(feet) < 2:
        return None
    shank = float(np.linalg.norm(rest[ankle] - rest[knee]))
    reach = float(np.linalg.norm(rest[chain[-1]] - rest[ankle])) if len(chain) > 1 else 0.0
    if not shank > 0 or reach > 0.05 * shank:
        return None
    sides = {_side(skeleton.joints[c[0]].name): c[0] for c in feet}
    if "l" not in sides or "r" not in sides:
        return None
    lateral = rest[sides["r"]] - rest[sides["l"]]
    forward = np.cross(up, lateral)
    if not np.linalg.norm(forward) > 0:
        return None
    forward = forward / np.linalg.norm(forward)
    down = -ANKLE_HEIGHT_SHARE * shank * up
    return BALL_SHARE * shank * forward + down, TIP_SHARE * shank * forward + down


LEG_HANGS = np.cos(np.deg2rad(30.0))  # a standing rest pose's leg (hips to ankle) within 30 degrees of up ...
FOOT_REACHES = np.cos(np.deg2rad(45.0))  # ... and its foot (ankle to end) at least 45 degrees from it


def rest_stands(rest_positions: np.ndarray, hips: int, feet, up_vector: np.ndarray) -> bool:
    """Whether the zero-angle pose stands on flat feet: each leg hangs along the up axis and each
    foot reaches away from it. Skeletons whose joint axes run along their bones (a Maya or
    MotionBuilder export: every bone along its joint's X) hold the standing pose in the angles
    instead, and their zero-angle pose, a straight line, says nothing of how the feet rest."""
    for chain in feet:
        leg = rest_positions[hips] - rest_positions[chain[0]]
        foot = rest_positions[chain[-1]] - rest_positions[chain[0]]
        if not np.linalg.norm(leg) > 0 or leg @ up_vector < LEG_HANGS * np.linalg.norm(leg):
            return False
        if np.linalg.norm(foot) > 0 and abs(foot @ up_vector) > FOOT_REACHES * np.linalg.norm(foot):
            return False
    return True


def contact_points(skeleton: Skeleton, feet, rest_positions: np.ndarray, up_vector: np.ndarray,
                   mode: str = "feet", rest_is_standing: bool = True,
                   toe_forward: dict | None = None, toe_bends: dict | None = None) -> tuple[ContactPoint, ...]:
    """Candidate contact points. ``mode``: 'feet' (toe tip, toes, ankle),
    'ends' (every End Site, as the paper), or 'all' (feet plus knees, hands, elbows and the seat).

    Each point is the centre of a sphere whose radius (the sole, heel pad or toe pad below
    the joint) the grounding calibrates per kind; see grounding.calibrate_feet. The rest pose,
    standing flat, sets the starting radii (each joint's height above the foot's lowest point);
    when it does not stand (``rest_is_standing`` False), every radius starts at 0."""
    points: list[ContactPoint] = []
    if mode == "ends":
        for i, j in enumerate(skeleton.joints):
            if j.is_end_site:
                points.append(ContactPoint(j.name, i, np.zeros(3), -1, "end site"))
        if not points:  # no End Sites: the leaf joints are the end parts
            parents = {j.parent for j in skeleton.joints}
            for i, j in enumerate(skeleton.joints):
                if i not in parents and j.parent >= 0:
                    points.append(ContactPoint(j.name, i, np.zeros(3), -1, "leaf joint"))
        return tuple(points)
    for f, chain in enumerate(feet):
        ankle, end = chain[0], chain[-1]
        heels = heel_ends(skeleton, chain)
        rest_heights = rest_positions[list(chain)] @ up_vector
        heel_heights = rest_positions[heels] @ up_vector if heels else np.zeros(0)
        lowest = min(rest_heights.min(), heel_heights.min()) if heels else rest_heights.min()
        if not rest_is_standing:
            rest_heights, heel_heights, lowest = np.zeros(len(chain)), np.zeros(len(heels)), 0.0
        toes = None
        if rest_is_standing or (toe_forward or {}).get(f) is not None:
            toes = _missing_toes(skeleton, chain, rest_positions, up_vector, (toe_forward or {}).get(f),
                                 (toe_bends or {}).get(f))
        foot = _missing_foot(skeleton, chain, feet, rest_positions, up_vector) if rest_is_standing else None
        if foot is not None:  # a leg that ends at the ankle: the ball and the toes' tip where a foot would put them
            ball, tip = foot
            chain = chain[:1]
            points.append(ContactPoint(skeleton.joints[ankle].name, ankle, np.zeros(3), f, "ankle",
                                       float(-(ball @ up_vector))))
            points.append(ContactPoint(skeleton.joints[ankle].name + " (ball)", ankle, ball, f, "toe", 0.0))
            points.append(ContactPoint(skeleton.joints[ankle].name + " (toes)", ankle, tip, f, "toe tip", 0.0))
            continue
        for j, height in zip(chain, rest_heights):
            kind = "toe tip" if j == end and toes is None else ("ankle" if j == ankle else "toe")
            radius = float(height - lowest)  # the rest pose stands flat on its lowest foot point
            points.append(ContactPoint(skeleton.joints[j].name, j, np.zeros(3), f, kind, radius))
        for j, height in zip(heels, heel_heights):
            kind = _end_kind(skeleton, j, chain, rest_positions, up_vector, rest_is_standing)
            points.append(ContactPoint(skeleton.joints[j].name, j, np.zeros(3), f, kind, float(height - lowest)))
        if toes is not None:  # the toes' tip, ahead of the ball along the flat foot; it rests as low as the ball
            points.append(ContactPoint(skeleton.joints[end].name + " (toes)", end, toes, f, "toe tip",
                                       float(rest_heights[-1] - lowest)))
    if mode == "all":
        for f, chain in enumerate(feet):
            knee = knee_of(skeleton, chain)
            if knee >= 0 and not _HAND_NAME.search(skeleton.joints[knee].name):  # (an arm standing as a leg
                # has a wrist there) kneeling rests on the kneecap, KNEE_PAD of the shank before the joint centre
                shank = float(np.linalg.norm(rest_positions[chain[0]] - rest_positions[knee]))
                points.append(ContactPoint(skeleton.joints[knee].name, knee, np.zeros(3), -1, "knee",
                                           KNEE_PAD * shank))
        hands = [i for i in hand_end_sites(skeleton) if all(p.joint != i for p in points)]
        for i in hands:
            points.append(ContactPoint(skeleton.joints[i].name, i, np.zeros(3), -1, "hand"))
        for hand in hands:
            elbow, wrist = elbow_of(skeleton, hand)
            if elbow >= 0 and all(p.joint != elbow for p in points):
                forearm = float(np.linalg.norm(rest_positions[wrist] - rest_positions[elbow]))
                points.append(ContactPoint(skeleton.joints[elbow].name, elbow, np.zeros(3), -1, "elbow",
                                           ELBOW_PAD * forearm))
        seat = _seat(skeleton, feet[:2], rest_positions)
        if seat is not None:
            points.append(seat)
    return tuple(points)


def elbow_of(skeleton: Skeleton, hand_end: int) -> tuple[int, int]:
    """(the elbow, the wrist) above a hand's End Site: its first ancestor not named like a hand
    part (CMU's and Mixamo's ForeArm joint, where the forearm starts) and that one's child on the
    way to the hand; (-1, -1) for none."""
    wrist, joint = hand_end, skeleton.joints[hand_end].parent
    while joint >= 0 and _HAND_NAME.search(skeleton.joints[joint].name):
        wrist, joint = joint, skeleton.joints[joint].parent
    return (joint, wrist) if joint >= 0 and wrist != hand_end else (-1, -1)


def _seat(skeleton: Skeleton, legs, rest: np.ndarray) -> ContactPoint | None:
    """The sitting bones: a pad SEAT_PAD of the thigh under the joint where the legs meet (the
    hips), for a body sitting or lying on the floor; None without two legs with knees."""
    knees = [knee_of(skeleton, chain) for chain in legs]
    if len(legs) < 2 or min(knees) < 0 or min(skeleton.joints[k].parent for k in knees) < 0:
        return None
    root = leg_root(skeleton, 0, legs)
    thigh = float(np.mean([np.linalg.norm(rest[k] - rest[skeleton.joints[k].parent]) for k in knees]))
    return ContactPoint(skeleton.joints[root].name + " (seat)", root, np.zeros(3), -1, "seat", SEAT_PAD * thigh)


def _end_kind(skeleton: Skeleton, end: int, chain, rest: np.ndarray, up: np.ndarray, standing: bool) -> str:
    """A foot's other chain end, by where it lies on the foot: behind the ankle, a heel; ahead of it
    (the other toes of a five-toed foot, 13 cm before the ankle), a toe tip. Where the rest pose
    does not stand, the name says (a heel End Site is named so)."""
    if "heel" in skeleton.joints[skeleton.joints[end].parent].name.lower() or "heel" in skeleton.joints[end].name.lower():
        return "heel"
    if not standing:
        return "heel"
    forward = rest[chain[-1]] - rest[chain[0]]
    forward = forward - (forward @ up) * up
    offset = rest[end] - rest[chain[0]]
    return "toe tip" if (offset - (offset @ up) * up) @ forward > 0 else "heel"


def rolling_joint(skeleton: Skeleton, point: ContactPoint) -> int:
    """The joint whose world rotation turns the pad under a contact point as it rolls. A joint's
    rotation turns the bone below it, and a pad belongs to the bone it lies under: the heel pad
    under the ankle to the foot (the ankle's own rotation), the toes' tip to the toes. The ball of
    the foot under a toe joint is the metatarsals' head, the foot's end: it rolls with the toe
    joint's parent as the heel rises, while the toes lie flat (the ball's roll carries the toe
    joint forward at push-off; on the joint's own rotation the shared runs drifted 5.1-6.3 %
    against 4.2-5.4)."""
    if point.kind == "toe" and not np.any(point.local_offset):
        parent = skeleton.joints[point.joint].parent
        if parent >= 0:
            return parent
    return point.joint


def knee_of(skeleton: Skeleton, chain) -> int:
    """The knee of a foot chain (its ankle's parent; -1 for none)."""
    return skeleton.joints[chain[0]].parent


def hand_end_sites(skeleton: Skeleton) -> list[int]:
    """The End Sites below joints named like a hand (hand, finger, thumb, wrist...); in a file
    whose exporter dropped the End Sites, the leaf joints named like one or below one."""
    parents = {j.parent for j in skeleton.joints}
    return [i for i, j in enumerate(skeleton.joints)
            if j.parent >= 0 and i not in parents and _HAND_NAME.search(skeleton.joints[j.parent].name)
            or (not j.is_end_site and i not in parents and _HAND_NAME.search(j.name))]


_HEAD_NAME = re.compile(r"head", re.IGNORECASE)


def grip_joints(skeleton: Skeleton, carrier: int) -> tuple[list[int], list[int], int] | None:
    """(left hand End Sites, right hand End Sites, the head's top) below the carrier, for
    telling a body that hangs from its hands; None when a side or the head is not found by name.
    The head's top is the End Site (or leaf joint) of a joint named like a head, or that joint."""
    hands = [i for i in hand_end_sites(skeleton) if skeleton.is_descendant(i, carrier)]
    left = [i for i in hands if _side(skeleton.joints[skeleton.joints[i].parent].name) == "l"]
    right = [i for i in hands if _side(skeleton.joints[skeleton.joints[i].parent].name) == "r"]
    parents = {j.parent for j in skeleton.joints}
    heads = [i for i, j in enumerate(skeleton.joints) if _HEAD_NAME.search(j.name) and skeleton.is_descendant(i, carrier)]
    tops = [i for i in heads if i not in parents] + [i for i, j in enumerate(skeleton.joints)
                                                      if i not in parents and j.parent in heads]
    if not left or not right or not heads:
        return None
    return left, right, (tops or heads)[0]


# ----------------------------------------------------------------------------- axes and units


def infer_up(pose, carrier: int, feet, frames: slice, head: int | None = None) -> Inferred:
    """The file's up axis, signed: the direction from the feet to the hips over the clip (its
    median), checked against the head's above the hips where a head is named."""
    if not feet:
        return Inferred("y", "assumed: no feet found to tell")
    ends = [chain[-1] for chain in feet]
    legs = pose.at(carrier)[frames][:, None, :] - pose.at_many(ends)[frames]
    direction = np.nanmedian(legs.reshape(-1, 3), axis=0)
    axis = int(np.argmax(np.abs(direction)))
    share = np.abs(direction[axis]) / (np.linalg.norm(direction) + 1e-12)
    name = ("-" if direction[axis] < 0 else "") + "xyz"[axis]
    how = f"hips above feet along {_signed(name)} ({share:.0%} of the leg direction)"
    if head is not None and head in pose.kept:
        above = float(np.nanmedian((pose.at(head)[frames] - pose.at(carrier)[frames]) @ up_vector(name)))
        how += "; the head above the hips too" if above > 0 else "; but the head is not above the hips: check it"
    return Inferred(name, how)


def _signed(up: str) -> str:
    """"+Y", "-Y": an up axis as the report shows it."""
    return ("-" if up.startswith("-") else "+") + up[-1].upper()


HUMAN_HEIGHTS = {"hip height": (0.45, 1.25), "leg length": (0.5, 1.45)}  # m: a child's to a tall adult's


def human_sized_units(what: str, length: float) -> list[str]:
    """The common units (UNITS_TO_M's order) in which a body measured ``length`` file units
    (``what``: "hip height" or "leg length") is a human's size (HUMAN_HEIGHTS); none for no measure."""
    if what not in HUMAN_HEIGHTS or not length > 0:
        return []
    low, high = HUMAN_HEIGHTS[what]
    return [u for u, metres in UNITS_TO_M.items() if low <= length * metres <= high]


def _body_measure(rest_positions: np.ndarray, carrier: int, feet, up_vector: np.ndarray,
                  standing: bool) -> tuple[str, float, tuple[str, float]]:
    """(what was measured, its length in file units, (what it is typically, metres)): the rest
    pose's hip height (``carrier``: the hips), or the leg's length, hips to toe tip, when that pose
    does not stand."""
    heights = rest_positions @ up_vector
    drops = [heights[carrier] - heights[list(chain)].min() for chain in feet]
    lengths = [np.linalg.norm(np.diff(rest_positions[[carrier, *chain]], axis=0), axis=1).sum() for chain in feet]
    height = float(np.median(drops))
    if not standing or not height > 0:
        return "leg length", float(np.median(lengths)), ("an adult's", TYPICAL_LEG_LENGTH_M)
    return "hip height", height, ("a standing adult's hip height", TYPICAL_HIP_HEIGHT_M)


def _given_units_check(measure: tuple, scale: float, name: str) -> list[str]:
    """A warning when given units make the body no human's size (--units m on a CMU file: hips 16 m up)."""
    what, length, _ = measure
    low, high = HUMAN_HEIGHTS[what]
    if low <= length * scale <= high:
        return []
    fits = human_sized_units(what, length)
    hint = f"; in {fits[0]} it is {length * UNITS_TO_M[fits[0]]:.2f} m" if fits else ""
    return [f"in the units given ({name}) the {what} is {length * scale:.3g} m, no human's ({low}-{high} m){hint}: "
            "check --units"]


def infer_units(rest_positions: np.ndarray, carrier: int, feet, up_vector: np.ndarray,
                standing: bool = True) -> tuple[Inferred, str, tuple[str, ...]]:
    """Units from the hip height of the rest pose (``carrier``: the hips), or from the leg's
    length, hips to toe tip, when that pose does not stand: the common unit that gives the
    nearest to an adult's, and as candidates every common unit that gives a human's (a child's to a
    tall adult's: HUMAN_HEIGHTS) with that nearest one first, which the motion's physics chooses
    between (pipeline). Where no common unit
    gives a human's (a character scaled 2x in its rig: 1.99 m hips in cm), the scale that gives an
    adult's. Returns (metres per unit, its name, the candidates' names)."""
    if not feet:
        return Inferred(UNITS_TO_M["cm"], "assumed cm: no feet found to measure"), "cm", ()
    measured, length, typical = _body_measure(rest_positions, carrier, feet, up_vector, standing)
    if not length > 0:
        return Inferred(UNITS_TO_M["cm"], "assumed cm: the skeleton has no leg length"), "cm", ()
    scores = {u: abs(np.log(length * s / typical[1])) for u, s in UNITS_TO_M.items()}
    fitting = human_sized_units(measured, length)
    human = tuple(u for u in sorted(scores, key=scores.get) if u in fitting)
    best = min(scores, key=scores.get)
    if human and best not in human:
        # the nearest an adult's is no human's, another unit's is: the motion chooses between them (a
        # child's 0.59 m hips in inches read 1.31 m in CMU's unit, and so does a CMU rig scaled 1.4x)
        human = (best,) + human
    label = f"rest-pose {measured}" if measured == "hip height" else f"{measured}, hips to toe tip,"
    if not human:
        scale = typical[1] / length
        shown = ", ".join(f"{length * UNITS_TO_M[u]:.3g} m in {u}" for u in ("cm", "in", "m", "mm"))
        return Inferred(scale, f"{label} {length:.4g} file units: no common unit gives a human's ({shown}); read "
                               f"as {scale:.4g} m per unit, {typical[0]} of ~{typical[1]} m (a character scaled in "
                               "its rig?)"), f"{scale:.4g} m", ()
    how = (f"{label} {length:.4g} file units = {length * UNITS_TO_M[best]:.2f} m in {best}"
           f" ({typical[0]} is ~{typical[1]} m)")
    return Inferred(UNITS_TO_M[best], how), best, human


# ----------------------------------------------------------------------------- mass


_SIDE_LETTER = r"(?:^|[\s_:.|-]){}(?=[A-Z0-9_\s.:|-]|$)"  # LHipJoint, L_Hip, Bip01 L Thigh, lFoot, mixamorig:L...


def _side(name: str) -> str:
    """'l', 'r' or '' for a joint name: Left/Right anywhere, or a lone L/R before a capital or separator."""
    for side, word in (("l", "left"), ("r", "right")):
        if word in name.lower() or re.search(_SIDE_LETTER.format("[" + side + side.upper() + "]"), name):
            return side
    return ""


def segment_masses(skeleton: Skeleton, carrier: int) -> tuple[tuple[int, int, float], ...]:
    """(joint, child, mass fraction) per segment, from de Leva (1996) by joint name.

    A segment runs from a joint to its child and is named by the joint; a class found on several
    segments shares its fraction; the trunk fraction goes to segments that match no class.
    Segments below a hand or foot belong to it (DAZ's "rMid1", a finger, matched no class
    and took two trunk shares: 6 % of the body in each hand)."""

    def named(index: int) -> str:
        name = skeleton.joints[index].name
        return next((label for label, pattern, _ in _SEGMENT_CLASSES if pattern.search(name)), "trunk")

    def inherited(index: int) -> str | None:
        for ancestor in skeleton.ancestors(index):
            if ancestor == carrier:
                return None
            label = named(ancestor)
            if label in _INHERITED:
                return label
        return None

    # a carrier above the hips (a joint_Root on the floor) is no body part: the links down to the
    # hips carry no mass
    above_hips = set(skeleton.ancestors(leg_root(skeleton, carrier, feet_by_name(skeleton, carrier))))
    segments = []
    for child, spec in enumerate(skeleton.joints):
        parent = spec.parent
        if parent < 0 or child in above_hips or not skeleton.is_descendant(child, carrier):
            continue
        if np.linalg.norm(spec.offset) == 0 and not spec.channels:
            continue
        name = skeleton.joints[parent].name
        label = inherited(parent) or named(parent)
        side = "" if label in ("trunk", "head") else _side(name)  # the trunk and head are one piece
        segments.append((parent, child, label, side))
    fractions = {label: f for label, _, f in _SEGMENT_CLASSES}
    fractions["trunk"] = _TRUNK_FRACTION
    groups: dict[tuple[str, str], int] = {}
    for _, _, label, side in segments:
        groups[(label, side)] = groups.get((label, side), 0) + 1
    sides = {label: len({s for (l, s) in groups if l == label}) for label, _ in groups}
    out = []
    for parent, child, label, side in segments:
        per_side = fractions[label] * (1 if label in ("trunk", "head") else 2) / max(sides[label], 1)
        out.append((parent, child, per_side / groups[(label, side)]))
    total = sum(m for _, _, m in out) or 1.0
    return tuple((p, c, m / total) for p, c, m in out)


def positions_needed(skeleton: Skeleton, carrier: int) -> list[int]:
    """The joints whose positions body inference and grounding read: the carrier, every End
    Site (or leaf joint) below it, the named foot chains, their knees and hips."""
    needed = {carrier}
    parents = {j.parent for j in skeleton.joints}
    needed.update(i for i, j in enumerate(skeleton.joints) if i not in parents and skeleton.is_descendant(i, carrier))
    chains = feet_by_name(skeleton, carrier)
    for chain in chains:
        needed.update(chain)
        knee = knee_of(skeleton, chain)
        needed.update((knee, skeleton.joints[knee].parent if knee >= 0 else -1))  # the thigh's joint: the hip a
        # body sits or lies on
    needed.add(leg_root(skeleton, carrier, chains))
    needed.update(elbow_of(skeleton, hand)[0] for hand in hand_end_sites(skeleton))  # floor work's contacts
    return sorted(j for j in needed if j >= 0)


def _rest_positions(motion: Motion, carrier: int) -> np.ndarray:
    """Joint positions at zero angles. Position channels below the carrier replace their joints'
    OFFSETs (files that give every joint six channels), so they keep their median values: zeroed,
    the skeleton would fold onto its joints' parents."""
    values = np.zeros((1, motion.skeleton.n_channels))
    for index, joint in enumerate(motion.skeleton.joints):
        if index != carrier and motion.skeleton.is_descendant(index, carrier):
            for name in POSITION_CHANNELS:
                column = joint.channel_column(name)
                if column is not None:
                    values[0, column] = np.median(motion.values[:, column])
    rest = motion.with_values(values)
    return forward_kinematics(rest, carrier).positions[0]


def _keep(pose, motion: Motion, carrier: int, joints) -> None:
    """Evaluate the positions of ``joints`` the pose does not hold yet (feet found by geometry,
    the hips where they meet)."""
    missing = sorted({j for j in joints if j is not None and j >= 0} - set(pose.kept))
    if missing:
        pose.kept.update(forward_kinematics(motion, carrier, joints=missing, keep_positions=missing).kept)


def _head_top(skeleton: Skeleton, carrier: int) -> int | None:
    """The head's top below the carrier: the End Site (or leaf) of a joint named like a head, or
    that joint; None when no joint is named so."""
    parents = {j.parent for j in skeleton.joints}
    heads = [i for i, j in enumerate(skeleton.joints) if _HEAD_NAME.search(j.name) and not j.is_end_site
             and skeleton.is_descendant(i, carrier)]
    if not heads:
        return None
    tops = [i for i, j in enumerate(skeleton.joints) if i not in parents and j.parent in heads]
    return (tops or heads)[0]


def _check_upright(pose, hips: int, feet, head: int | None, up: str, frames: slice) -> None:
    """A given up axis that stands the body on its head (its head under its feet over most of the
    clip) is refused: grounded so, a Y-down export hangs under its floor."""
    vector = up_vector(up)
    ends = np.min([pose.at(chain[-1])[frames] @ vector for chain in feet], axis=0)
    top = pose.at(head)[frames] @ vector if head is not None else pose.at(hips)[frames] @ vector
    if np.nanmedian(top - ends) < 0:
        part = "head" if head is not None else "hips"
        flipped = up[1:] if up.startswith("-") else "-" + up
        raise BvhError(f"with {_signed(up)} up the {part} is under the feet: the file's up axis looks like "
                       f"{_signed(flipped)} (--up {flipped}); leave --up out to infer it")


def leg_root(skeleton: Skeleton, carrier: int, feet) -> int:
    """The joint where the legs meet (the hips): the nearest common ancestor of the feet, at or
    below the carrier; the carrier itself for fewer than two feet. A ROOT on the floor above the
    hips (joint_Root, a reference node) carries the translation but says nothing of the legs."""
    if len(feet) < 2:
        return carrier
    common = set(skeleton.ancestors(feet[0][0]))
    for chain in feet[1:]:  # every foot's: a foot may end in two chains (toes and a heel End Site)
        common &= set(skeleton.ancestors(chain[0]))
    for joint in skeleton.ancestors(feet[0][0]):
        if joint in common:
            return joint if skeleton.is_descendant(joint, carrier) else carrier
    return carrier


def _reference_pose(skeleton: Skeleton, values: np.ndarray, frame_time: float,
                    tpose: bool | None) -> tuple[Inferred, Inferred]:
    """(reference frame, lead-in): frame 0 as a reference pose, or a blend-in over several frames,
    or what ``tpose`` gives."""
    if tpose is not None:
        return (Inferred(0 if tpose else None, "given (--tpose)" if tpose else "given (--no-tpose)"),
                Inferred(0, ""))
    reference = find_reference_frame(skeleton, values)
    lead_in = find_lead_in(skeleton, values, frame_time)
    if lead_in.value:  # several frames, not one reference pose
        reference = Inferred(None, lead_in.how)
    return reference, lead_in


def _legs(skeleton: Skeleton, carrier: int, pose, rest: np.ndarray) -> tuple[tuple[int, ...], ...]:
    """The feet (find_feet), or a BvhError that says why there are none: nothing under the carrier,
    or no chain under it a leg."""
    feet = find_feet(skeleton, carrier, pose, rest)
    if feet:
        return feet
    below = _end_sites_below(skeleton, carrier)
    name = skeleton.joints[carrier].name
    if not below:
        raise BvhError(f"nothing below '{name}' can touch the floor: the skeleton has no End Site or joint "
                       "under the joint that carries the translation")
    ends = ", ".join(skeleton.joints[e].name for e in below[:6]) + (", ..." if len(below) > 6 else "")
    raise BvhError(f"no legs: none of the chains below '{name}' ({ends}) is a leg (each passes an arm, a hand, "
                   "the head or the spine), so nothing stands on the floor; footfall grounds bodies that stand "
                   "on their legs")


def _given_units(units: str | float) -> tuple[Inferred, str]:
    """(metres per file unit, its name) of a given --units: a name of UNITS_TO_M or a positive number."""
    if isinstance(units, str) and units in UNITS_TO_M:
        return Inferred(UNITS_TO_M[units], "given (--units)"), units
    try:
        value = float(units)
    except (TypeError, ValueError):
        raise ValueError(f"unknown units {units!r}; use one of: {', '.join(UNITS_TO_M)}, auto, "
                         "or metres per file unit as a number") from None
    if not value > 0:
        raise ValueError(f"units must be a positive number of metres per file unit, not {units!r}")
    return Inferred(value, "given (--units)"), f"{value:g} m"


def _rest_pose_note(standing: bool, points) -> Inferred:
    """Whether the zero-angle pose stands on flat feet, and what the pads start from."""
    if standing:
        return Inferred(True, "the zero-angle pose stands on flat feet: the foot pads start from it")
    return Inferred(False, "the zero-angle pose does not stand (its joints' axes run along the bones): the pads "
                           "start at 0 and the heel's is calibrated from the motion"
                           + ("; a toe-less foot's toes point where the motion lays it on the floor"
                              if any(p.name.endswith("(toes)") for p in points) else ""))


def infer_body(motion: Motion, *, joint: str | None = None, up: str | None = None,
               units: str | float | None = None, contacts: str = "feet",
               tpose: bool | None = None, pose=None) -> BodyModel:
    """Infer everything the grounding needs; each given option overrides its inference."""
    skeleton, values = motion.skeleton, motion.values
    warnings = []
    carrier = choose_carrier(skeleton, values, joint)
    reference, lead_in = _reference_pose(skeleton, values, motion.frame_time, tpose)
    if pose is None:
        pose = forward_kinematics(motion, carrier.value, keep_positions=positions_needed(skeleton, carrier.value))
    rest = _rest_positions(motion, carrier.value)
    feet = _legs(skeleton, carrier.value, pose, rest)
    hips = leg_root(skeleton, carrier.value, feet)
    _keep(pose, motion, carrier.value, [hips, *(j for chain in feet for j in chain)])
    if not feet_by_name(skeleton, carrier.value):
        names = ", ".join(" > ".join(skeleton.joints[j].name for j in chain) for chain in feet)
        warnings.append(f"no joint is named foot/toe/ankle: the feet are the two End Sites lying "
                        f"farthest down ({names}); check them, or rename the joints")
    masses = segment_masses(skeleton, carrier.value)
    if masses and not any(_names_a_segment(skeleton.joints[p].name) for p, _, _ in masses):
        warnings.append("no joint name matches a body segment (thigh, leg, foot, arm, hand, head...): "
                        "the centre of mass weighs every segment alike, so flights are less exact")
    first = _motion_start(reference, lead_in)
    head = _head_top(skeleton, carrier.value)
    if head is not None:
        _keep(pose, motion, carrier.value, [head])
    if up:
        up_axis = Inferred(up_axis_name(up), "given (--up)")
        _check_upright(pose, hips, feet, head, up_axis.value, slice(first, None))
    else:
        up_axis = infer_up(pose, hips, feet, slice(first, None), head)
    up_in_rest = rest_up(rest, hips, feet)
    standing = rest_stands(rest, hips, feet, up_in_rest)
    if units is None or units == "auto":
        scale, unit_name, candidates = infer_units(rest, hips, feet, up_in_rest, standing)
    else:
        (scale, unit_name), candidates = _given_units(units), ()
    up_file = up_vector(up_axis.value)  # the up axis in the file's axes, for positions from the motion
    more = limbs_on_the_floor(skeleton, carrier.value, pose, feet, up_file, rest)
    if more:  # a quadruped's front legs
        feet = feet + more
        warnings.append("more legs stand on the floor than two: "
                        + ", ".join(" > ".join(skeleton.joints[j].name for j in chain) for chain in more)
                        + " reach the floor as the feet do, and carry the body with them")
    if tpose is None and reference.value is None and not lead_in.value:
        reference = find_symmetric_reference(skeleton, values, pose, feet, up_file, float(scale.value)) or reference
    toe_forward = None
    if not standing:  # the flat foot's forward, for a toe-less foot's toes, from the motion
        toe_forward = {f: _flat_foot_forward(motion, carrier.value, pose, feet, f, up_file)
                       for f, chain in enumerate(feet) if len(chain) == 2}
    toe_bends = {f: _bends(motion, chain[-1]) for f, chain in enumerate(feet)
                 if any(_null_end(skeleton, j) for j in skeleton.children(chain[-1]))}
    points = contact_points(skeleton, feet, rest, up_in_rest, "ends" if not feet else contacts, standing, toe_forward,
                            toe_bends)
    points = tuple(p for p in points if skeleton.is_descendant(p.joint, carrier.value)
                   and (p.joint != carrier.value or p.kind == "seat"))  # the hips carry a seated body
    if not points:
        raise BvhError(f"nothing below '{skeleton.joints[carrier.value].name}' can touch the floor: "
                       "the skeleton has no End Site or joint under the joint that carries the translation")
    rest_pose = _rest_pose_note(standing, points)
    measure = _body_measure(rest, hips, feet, up_in_rest, standing)
    if scale.how.startswith("given"):
        warnings += _given_units_check(measure, float(scale.value), unit_name)
    return BodyModel(carrier=carrier, tpose_frame=reference, lead_in=lead_in, up=up_axis, units=scale, unit_name=unit_name,
                     feet=feet, contact_points=points, segment_masses=masses,
                     warnings=tuple(warnings), rest_pose=rest_pose, unit_candidates=candidates,
                     measure=(measure[0], measure[1]))
