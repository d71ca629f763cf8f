"""Real captures made into what users bring: other rates, cuts, loops, other skeletons (toe-less,
ankle-only, five toes, a quadruped, no legs, joint axes along the bones), other axes (Y down, Z up),
other scales (a child's, a 2x character), comments in the hierarchy, video-solve jitter.

Each function takes a ``footfall.bvh.Motion`` and returns a new one, with the true translation
transformed alike, so ``footfall eval`` can still score it. File units and axes as the result's
file says; frames 0-based; a cut keeps frames [start, stop).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

import numpy as np

from footfall import bvh

POSITIONS = ("Xposition", "Yposition", "Zposition")


@dataclass
class Node:
    """One joint of a skeleton being rebuilt: its name, parent (index into the node list), offset,
    channels and their (frames,) value columns; an End Site has no channels."""

    name: str
    parent: int
    offset: np.ndarray
    channels: tuple = ()
    columns: list = field(default_factory=list)
    end_site: bool = False


def nodes_of(motion: bvh.Motion) -> list[Node]:
    out = []
    for joint in motion.skeleton.joints:
        columns = [motion.values[:, joint.channel_column(c)].copy() for c in joint.channels]
        out.append(Node(joint.name, joint.parent, joint.offset.copy(), tuple(joint.channels), columns, joint.is_end_site))
    return out


def build(nodes: list[Node], frame_time: float, n_frames: int) -> bvh.Motion:
    """The motion of ``nodes`` (parents before children, as a BVH lists them)."""
    joints, width = [], 0
    for node in nodes:
        joints.append(bvh.Joint(node.name, node.parent, np.asarray(node.offset, float), tuple(node.channels), width,
                                node.end_site, 0))
        width += len(node.channels)
    columns = [c for node in nodes for c in node.columns]
    values = np.column_stack(columns) if columns else np.zeros((n_frames, 0))
    return bvh.parse_bvh(bvh.format_bvh(bvh.Skeleton(tuple(joints), width), values, frame_time))


def without(nodes: list[Node], drop: set[int]) -> list[Node]:
    """The nodes less ``drop`` and everything below them, the parents renumbered."""
    dropped = set(drop)
    for index, node in enumerate(nodes):
        if node.parent in dropped:
            dropped.add(index)
    kept = [i for i in range(len(nodes)) if i not in dropped]
    new_index = {old: new for new, old in enumerate(kept)}
    out = []
    for old in kept:
        node = nodes[old]
        out.append(Node(node.name, new_index.get(node.parent, -1), node.offset, node.channels, node.columns,
                        node.end_site))
    return out


def with_end_site(nodes: list[Node], parent: int, offset) -> list[Node]:
    """``nodes`` with an End Site added under ``parent`` (right after it and its subtree)."""
    position = parent + 1
    while position < len(nodes) and _below(nodes, position, parent):
        position += 1
    node = Node(nodes[parent].name + "_End", parent, np.asarray(offset, float), end_site=True)
    out = nodes[:position] + [node] + nodes[position:]
    for later in out[position + 1:]:
        if later.parent >= position:
            later.parent += 1
    return out


def _below(nodes: list[Node], index: int, ancestor: int) -> bool:
    while index >= 0:
        if nodes[index].parent == ancestor:
            return True
        index = nodes[index].parent
    return False


def _named(nodes: list[Node], pattern: str) -> list[int]:
    return [i for i, n in enumerate(nodes) if not n.end_site and re.search(pattern, n.name, re.I)]


# ----------------------------------------------------------------------------- time


def decimated(motion: bvh.Motion, step: int) -> bvh.Motion:
    """Every ``step``-th frame (120 -> 30 fps for 4)."""
    return cut(motion, 0, motion.n_frames, step)


def cut(motion: bvh.Motion, start: int, stop: int, step: int = 1) -> bvh.Motion:
    """Frames [start, stop) (every ``step``-th), every value kept."""
    values = motion.values[start:stop:step]
    return bvh.parse_bvh(bvh.format_bvh(motion.skeleton, values, motion.frame_time * step))


def resampled(motion: bvh.Motion, fps: float) -> bvh.Motion:
    """The motion at ``fps``, however it relates to the source's rate (120 -> 100, 50 or 25 fps:
    a Vicon's, a PAL camera's): frame 0 kept as it is (it may be the reference pose), the motion
    from frame 1 on sampled every 1 / ``fps`` s, each joint's rotation by spherical
    interpolation between the source's frames (scipy's Slerp; its Euler angles re-derived in the
    joint's own channel order, on the branch nearest the source's), position channels linearly."""
    from scipy.spatial.transform import Rotation, Slerp

    source = np.arange(1, motion.n_frames) * motion.frame_time
    times = source[0] + np.arange(int(np.floor((source[-1] - source[0]) * fps + 1e-3)) + 1) / fps
    times = np.minimum(times, source[-1])  # the last one may overshoot by rounding
    nodes = nodes_of(motion)
    for node in nodes:
        rotations = [k for k, name in enumerate(node.channels) if name.endswith("rotation")]
        columns = [np.concatenate([[c[0]], np.interp(times, source, c[1:])]) for c in node.columns]
        if rotations:
            order = "".join(node.channels[k][0] for k in rotations)
            angles = np.column_stack([node.columns[k][1:] for k in rotations])
            turned = Slerp(source, Rotation.from_euler(order, angles, degrees=True))(times).as_euler(order, degrees=True)
            near = np.column_stack([columns[k][1:] for k in rotations])  # the source's branch, interpolated
            turned += 360.0 * np.round((near - turned) / 360.0)
            for j, k in enumerate(rotations):
                columns[k] = np.concatenate([[node.columns[k][0]], turned[:, j]])
        node.columns = columns
    return build(nodes, 1.0 / fps, len(times) + 1)


def resampled_flights(flights, frame_time: float, fps: float) -> list[tuple[int, int]]:
    """Flight frames [a, b) of a source at ``frame_time``, in its resampled copy at ``fps``
    (resampled): source frame f >= 1 lies at 1 + (f - 1) * fps * frame_time; a flight keeps the
    frames inside it."""
    ratio = fps * frame_time
    return [(int(np.ceil(1 + (a - 1) * ratio - 1e-9)), int(np.floor(1 + (b - 1) * ratio + 1e-9))) for a, b in flights]


def jittered(motion: bvh.Motion, degrees: float, seed: int = 0, every: int = 1) -> bvh.Motion:
    """White noise of ``degrees`` standard deviation on every joint angle of every frame but the
    first (a pose-estimation solve's frame-to-frame jitter); with ``every`` > 1, drawn on every
    ``every``-th frame and linearly interpolated between (a solve at a lower rate resampled to
    the file's)."""
    values = motion.values.copy()
    columns = [j.first_channel + k for j in motion.skeleton.joints for k, c in enumerate(j.channels)
               if c.endswith("rotation")]
    rng = np.random.default_rng(seed)
    if every == 1:
        values[1:, columns] += rng.normal(0.0, degrees, (len(values) - 1, len(columns)))
    else:
        frames, knots = np.arange(1, len(values)), np.arange(1, len(values) + every, every)
        drawn = rng.normal(0.0, degrees, (len(knots), len(columns)))
        values[1:, columns] += np.column_stack([np.interp(frames, knots, drawn[:, c]) for c in range(len(columns))])
    return bvh.parse_bvh(bvh.format_bvh(motion.skeleton, values, motion.frame_time))


# ----------------------------------------------------------------------------- axes and scale


def turned_axes(motion: bvh.Motion, matrix) -> bvh.Motion:
    """The motion in other axes: ``matrix`` a signed permutation (new = matrix @ old), a turn
    (det +1) or a mirror (det -1). Offsets and positions move with it; each rotation channel is
    relabelled to its new axis, its angle's sign flipped where the axis is (and again in a
    mirror): M R_a(t) M^T = R_b(s det(M) t) for M e_a = s e_b."""
    m = np.asarray(matrix, float)
    det = round(float(np.linalg.det(m)))
    target = np.argmax(np.abs(m), axis=0)  # old axis a -> new axis target[a]
    sign = m[target, np.arange(3)]
    nodes = nodes_of(motion)
    for node in nodes:
        node.offset = m @ node.offset
        channels, columns = [], []
        for name, column in zip(node.channels, node.columns):
            axis = "XYZ".index(name[0])
            new = "XYZ"[target[axis]] + name[1:]
            factor = sign[axis] * (det if name.endswith("rotation") else 1)
            channels.append(new)
            columns.append(column * factor)
        node.channels, node.columns = tuple(channels), columns
    return build(nodes, motion.frame_time, motion.n_frames)


Y_DOWN_MIRROR = np.diag([1.0, -1.0, 1.0])  # every offset and position negated on Y (Azure Kinect's look)
Y_DOWN_TURNED = np.diag([1.0, -1.0, -1.0])  # turned 180 degrees about X: Y down, Z back (MediaPipe's)
Z_UP = np.array([[1.0, 0, 0], [0, 0, -1], [0, 1, 0]])  # Y up -> Z up, Z forward -> -Y
X_UP = np.array([[0.0, 1, 0], [-1, 0, 0], [0, 0, 1]])  # Y up -> X up


def scaled(motion: bvh.Motion, length: float, time: float = 1.0) -> bvh.Motion:
    """Every length times ``length`` (offsets, position channels) and the frame time times
    ``time``. A body ``length`` times the size moving alike under gravity takes sqrt(length) the
    time (the same Froude number: a child's jump); ``time`` 1 is a character scaled in its rig
    with the motion unchanged (a 2x character, whose flights then fall at 2 g in its units)."""
    nodes = nodes_of(motion)
    for node in nodes:
        node.offset = node.offset * length
        node.columns = [c * length if n in POSITIONS else c for n, c in zip(node.channels, node.columns)]
    return build(nodes, motion.frame_time * time, motion.n_frames)


def in_units(motion: bvh.Motion, metres_per_unit: float, new_metres_per_unit: float) -> bvh.Motion:
    """The same motion with its lengths in other units."""
    return scaled(motion, metres_per_unit / new_metres_per_unit)


# ----------------------------------------------------------------------------- skeletons


def _feet(nodes: list[Node]) -> list[tuple[int, int]]:
    """(foot joint, toe joint) per foot of a CMU-style leg: ...Foot -> ...ToeBase -> End Site."""
    out = []
    for foot in _named(nodes, r"foot$"):
        toes = [i for i, n in enumerate(nodes) if n.parent == foot and not n.end_site]
        if toes:
            out.append((foot, toes[0]))
    return out


def toeless(motion: bvh.Motion) -> bvh.Motion:
    """The toe joints folded into the foot: the foot's End Site at the ball (where the toe joint
    was), the toes' angles gone (the DAZ release's, and many retargeted rigs')."""
    nodes = nodes_of(motion)
    feet = _feet(nodes)
    balls = {foot: nodes[toe].offset.copy() for foot, toe in feet}
    names = {foot: nodes[foot].name for foot, _ in feet}
    nodes = without(nodes, {toe for _, toe in feet})
    for foot_name, ball in ((names[f], balls[f]) for f in balls):
        foot = next(i for i, n in enumerate(nodes) if n.name == foot_name)
        nodes = with_end_site(nodes, foot, ball)
    return build(nodes, motion.frame_time, motion.n_frames)


def ankle_only(motion: bvh.Motion) -> bvh.Motion:
    """The toes and the ball removed: the leg ends at the ankle, its foot joint with a null End
    Site (Kinect-style rigs, and exports that drop the feet's bones)."""
    nodes = nodes_of(motion)
    feet = _feet(nodes)
    names = [nodes[foot].name for foot, _ in feet]
    nodes = without(nodes, {toe for _, toe in feet})
    for name in names:
        foot = next(i for i, n in enumerate(nodes) if n.name == name)
        nodes = with_end_site(nodes, foot, np.zeros(3))
    return build(nodes, motion.frame_time, motion.n_frames)


TOE_CHAIN = 1.0 + 0.6 + 0.5  # a toe's two bones and End Site, in lengths of its first bone


def five_toes(motion: bvh.Motion, spread: float = 0.4) -> bvh.Motion:
    """Each foot's toes as five chains (a video-to-BVH solve's): the toe joint's End Site replaced
    by five toes of two bones each, fanned across the forefoot (``spread`` of the toe's length to
    either side), their angles still. The big toe reaches as far as the toe's End Site did, the
    others 0.9-0.7 of it: where the capture stood on its toes, the five-toed foot stands on them
    too (chains half as long left its lowest point 1.2-2.6 cm above the capture's on the toes of
    the runs, jumps and dance, and the body stood that much lower than its truth)."""
    nodes = nodes_of(motion)
    for toe_name in [nodes[toe].name for _, toe in _feet(nodes)]:
        toe = next(i for i, n in enumerate(nodes) if n.name == toe_name)
        ends = [i for i, n in enumerate(nodes) if n.parent == toe and n.end_site]
        if not ends:
            continue
        tip = nodes[ends[0]].offset.copy()
        side = np.cross(tip, [0.0, 1.0, 0.0])
        side = side / (np.linalg.norm(side) or 1.0) * np.linalg.norm(tip) * spread
        nodes = without(nodes, {ends[0]})
        toe = next(i for i, n in enumerate(nodes) if n.name == toe_name)
        for k, (across, length) in enumerate(zip(np.linspace(-1, 1, 5), (1.0, 0.9, 0.85, 0.8, 0.7))):
            reach = (tip * length + side * across) / TOE_CHAIN
            parent = toe
            for bone in range(2):
                frames = len(nodes[0].columns[0])
                nodes.append(Node(f"{toe_name}{k + 1}_{bone + 1}", parent, reach if bone == 0 else reach * 0.6,
                                  ("Zrotation", "Yrotation", "Xrotation"), [np.zeros(frames) for _ in range(3)]))
                parent = len(nodes) - 1
            nodes.append(Node(nodes[parent].name + "_End", parent, reach * 0.5, end_site=True))
    return build(_depth_first(nodes), motion.frame_time, motion.n_frames)


def _depth_first(nodes: list[Node]) -> list[Node]:
    """The nodes reordered so each subtree follows its joint (a BVH's order)."""
    order = []

    def visit(index: int) -> None:
        order.append(index)
        for child, node in enumerate(nodes):
            if node.parent == index:
                visit(child)

    visit(0)
    new_index = {old: new for new, old in enumerate(order)}
    return [Node(nodes[o].name, new_index.get(nodes[o].parent, -1), nodes[o].offset, nodes[o].channels,
                 nodes[o].columns, nodes[o].end_site) for o in order]


def legless(motion: bvh.Motion) -> bvh.Motion:
    """No legs: both thighs and everything below them removed."""
    nodes = nodes_of(motion)
    return build(without(nodes, set(_named(nodes, r"upleg|thigh|hipjoint"))), motion.frame_time, motion.n_frames)


def head_and_hands(motion: bvh.Motion) -> bvh.Motion:
    """A VR rig's body: the spine, head and arms, no legs (``legless``) and the fingers gone."""
    nodes = nodes_of(legless(motion))
    return build(without(nodes, set(_named(nodes, r"finger|thumb"))), motion.frame_time, motion.n_frames)


def _rotations(node: Node):
    """A node's local rotations, (frames,) scipy Rotations from its rotation channels (intrinsic,
    in the listed order); the identity when it has none."""
    from scipy.spatial.transform import Rotation

    named = [(c[0], col) for c, col in zip(node.channels, node.columns) if c.endswith("rotation")]
    frames = len(node.columns[0]) if node.columns else 1
    if not named:
        return Rotation.identity(frames)
    return Rotation.from_euler("".join(a for a, _ in named), np.column_stack([col for _, col in named]), degrees=True)


def _as_channels(rotations, order: str = "ZYX") -> tuple[tuple, list]:
    """Rotation channels (``order``, intrinsic) and their columns for (frames,) Rotations."""
    angles = rotations.as_euler(order, degrees=True)
    return tuple(a + "rotation" for a in order), [angles[:, k].copy() for k in range(3)]


def _path_from(nodes: list[Node], ancestor: int, index: int) -> list[int]:
    """The joints strictly between ``ancestor`` and ``index``, nearest ``index`` first."""
    path = []
    while nodes[index].parent != ancestor:
        index = nodes[index].parent
        path.append(index)
    return path


def quadruped(motion: bvh.Motion, reach: float = 0.55) -> bvh.Motion:
    """Four legs: a copy of each leg, ``reach`` of the leg's length ahead of the hips (along the
    feet), named like arms (LeftFrontArm, ...FrontForeArm, ...FrontHand, ...FrontFinger) and moving
    as the hind leg on its side (a pace, as camels and ambling elephants move). Each hangs from a
    FrontShoulder under the hips at its hind thigh's base (position channels: the joints between
    follow) turned to a fixed heading (the hips' median, about +Y up), so each front leg is its
    hind leg moved a constant step ahead, and its foot stands still whenever that one does
    (exactly: with one chest at the hips, the hips' turns swung the hip offset, and the front feet
    slid 2.5-4.8 cm against the hind ones in 05_16). Y-up files (the suite's)."""
    from scipy.spatial.transform import Rotation

    nodes = nodes_of(motion)
    hips = 0
    thighs = [i for i in _named(nodes, r"upleg|thigh") if _below(nodes, i, hips)][:2]
    feet = _feet(nodes)
    if len(thighs) != 2 or not feet:
        raise ValueError("quadruped needs two legs with feet")
    leg_length = sum(np.linalg.norm(n.offset) for i, n in enumerate(nodes) if _below(nodes, i, thighs[0]))
    toe = nodes[feet[0][1]].offset.copy()
    toe[1] = 0.0  # the feet point forward in the rest pose
    forward = toe / (np.linalg.norm(toe) or 1.0) * reach * leg_length
    hips_rotation = _rotations(nodes[hips])
    facing = hips_rotation.apply(forward / (np.linalg.norm(forward) or 1.0))
    yaw = np.arctan2(np.median(facing[:, 0]), np.median(facing[:, 2])) - np.arctan2(forward[0], forward[2])
    heading = Rotation.from_euler("Y", np.full((motion.n_frames, 1), yaw))
    names = ("FrontArm", "FrontForeArm", "FrontHand", "FrontFinger")
    turn_channels, turn_columns = _as_channels(hips_rotation.inv() * heading)  # the hips' turn undone
    for thigh in thighs:
        # the hind thigh's base in the hips' frame, frame by frame, and its parent's world rotation
        base, within = np.zeros((motion.n_frames, 3)), Rotation.identity(motion.n_frames)
        for joint in reversed(_path_from(nodes, hips, thigh)):
            base += within.apply(nodes[joint].offset)
            within = within * _rotations(nodes[joint])
        base += within.apply(nodes[thigh].offset)
        above = hips_rotation * within
        side = "Left" if "left" in nodes[thigh].name.lower() else "Right"
        # a shoulder at the hind thigh's base, turned to the fixed heading: the front leg is the hind
        # one moved ``forward`` along it, so its foot stands still whenever the hind one does
        nodes.append(Node(side + "FrontShoulder", hips, np.zeros(3),
                          ("Xposition", "Yposition", "Zposition") + turn_channels,
                          [base[:, k].copy() for k in range(3)] + [c.copy() for c in turn_columns]))
        parent = len(nodes) - 1
        chain = [thigh]
        while True:
            kids = [i for i, n in enumerate(nodes) if n.parent == chain[-1]]
            if not kids:
                break
            chain.append(kids[0])
        for depth, index in enumerate(chain):
            source = nodes[index]
            if source.end_site:
                nodes.append(Node(nodes[parent].name + "_End", parent, source.offset, end_site=True))
                break
            if depth == 0:  # the hind thigh's world rotation, under the fixed heading
                channels, columns = _as_channels(heading.inv() * above * _rotations(source))
                offset = forward
            else:
                channels, columns, offset = source.channels, [c.copy() for c in source.columns], source.offset
            nodes.append(Node(side + names[min(depth, 3)] + ("" if depth < 4 else str(depth)), parent, offset,
                              channels, columns))
            parent = len(nodes) - 1
    return build(_depth_first(nodes), motion.frame_time, motion.n_frames)


def commented(motion: bvh.Motion) -> bytes:
    """The file with a ``#name: ...`` comment after every End Site keyword and a trailing comment
    on the HIERARCHY line (some motion-synthesis tools write them)."""
    data = bvh.format_bvh(motion.skeleton, motion.values, motion.frame_time)
    lines = data.split(b"\n")
    out, parents = [], []
    for line in lines:
        stripped = line.strip()
        if stripped.startswith((b"ROOT", b"JOINT")):
            parents.append(stripped.split()[1])
        if stripped == b"End Site":
            line = line + b" #name: " + parents[-1] + b"_end"
        if stripped == b"HIERARCHY":
            line = line + b"  # written by a synthesis tool"
        out.append(line)
    return b"\n".join(out)
