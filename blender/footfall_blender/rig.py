"""Blender armature <-> footfall: an action read as a BVH, the grounded translation written back.

Reads the pose as the CLI reads a file: each bone is a joint whose OFFSET is its rest head
relative to its parent's, in armature space, with zero angles meaning the rest pose; its three
rotation channels (Zrotation Yrotation Xrotation: Rz @ Ry @ Rx, intrinsic) are its armature-space
rotation away from rest, relative to its parent's. Armature units and axes; frames are the
scene's, counted from the action's first; every range [start, stop).
"""

from __future__ import annotations

import math
import re

import numpy as np

from . import footfall  # the vendored core (parser, kinematics, body model, grounding)


def _euler_zyx(rotations: np.ndarray) -> np.ndarray:
    """(n, 3) degrees (z, y, x) with R = Rz @ Ry @ Rx for (n, 3, 3) rotations."""
    sy = np.clip(-rotations[:, 2, 0], -1.0, 1.0)
    y = np.arcsin(sy)
    x = np.arctan2(rotations[:, 2, 1], rotations[:, 2, 2])
    z = np.arctan2(rotations[:, 1, 0], rotations[:, 0, 0])
    locked = np.abs(sy) > 1.0 - 1e-9  # gimbal lock: x and z turn about one axis; put it all in z
    if locked.any():
        x[locked] = 0.0
        z[locked] = np.arctan2(-rotations[locked, 0, 1], rotations[locked, 1, 1])
    return np.degrees(np.stack([z, y, x], axis=1))


def bone_order(armature) -> list:
    """The armature's bones parents first (file order), roots in their listed order."""
    order = []

    def visit(bone):
        order.append(bone)
        for child in bone.children:
            visit(child)

    for bone in armature.data.bones:
        if bone.parent is None:
            visit(bone)
    return order


def sample_pose(obj, frames: list[int]) -> tuple[list, np.ndarray, np.ndarray]:
    """(bones, heads (F, B, 3), rotations (F, B, 3, 3)): each pose bone's head and its rotation
    away from rest, in armature space, at each scene frame (the evaluated pose: constraints and
    drivers included)."""
    import bpy

    scene = bpy.context.scene
    bones = bone_order(obj)
    names = [b.name for b in bones]
    rest = np.array([np.array(b.matrix_local.to_3x3()) for b in bones])
    heads = np.empty((len(frames), len(bones), 3))
    rotations = np.empty((len(frames), len(bones), 3, 3))
    keep = scene.frame_current
    try:
        for i, frame in enumerate(frames):  # sequential: the scene is evaluated frame by frame
            scene.frame_set(frame)
            for k, name in enumerate(names):
                matrix = obj.pose.bones[name].matrix
                heads[i, k] = matrix.translation
                rotations[i, k] = np.array(matrix.to_3x3())
    finally:
        scene.frame_set(keep)
    rotations = rotations @ np.transpose(rest, (0, 2, 1))[None]  # away from rest: M_pose @ M_rest^-1
    norms = np.linalg.norm(rotations, axis=3, keepdims=True)  # bone scale is not motion
    return bones, heads, rotations / np.where(norms > 0, norms, 1.0)


def bvh_text(bones, heads: np.ndarray, rotations: np.ndarray, frame_time: float) -> bytes:
    """The sampled pose (sample_pose's arrays, in its bones' order) as a BVH file: the root's head
    as position channels, every bone three rotation channels, End Sites where _end_site says."""
    index = {b.name: k for k, b in enumerate(bones)}  # into the sampled arrays
    lines = ["HIERARCHY"]
    columns = []  # per value column: (kind, bone, axis)

    def emit(bone, depth: int):
        pad = "\t" * depth
        parent = bone.parent
        offset = np.array(bone.head_local) - (np.array(parent.head_local) if parent else 0.0)
        if parent is None:
            lines.append(f"{pad}ROOT {bone.name}" if depth == 0 else f"{pad}JOINT {bone.name}")
        else:
            lines.append(f"{pad}JOINT {bone.name}")
        lines.append(pad + "{")
        lines.append(f"{pad}\tOFFSET {offset[0]:.6f} {offset[1]:.6f} {offset[2]:.6f}")
        if parent is None:
            lines.append(f"{pad}\tCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation")
            columns.extend([("p", index[bone.name], a) for a in range(3)])
        else:
            lines.append(f"{pad}\tCHANNELS 3 Zrotation Yrotation Xrotation")
        columns.extend([("r", index[bone.name], a) for a in range(3)])
        ends = [c for c in bone.children if _is_end_bone(c)]
        for child in bone.children:
            if child not in ends:
                emit(child, depth + 1)
        end = _end_site(bone, ends)
        if end is not None:
            lines.extend([f"{pad}\tEnd Site", pad + "\t{",
                          f"{pad}\t\tOFFSET {end[0]:.6f} {end[1]:.6f} {end[2]:.6f}", pad + "\t}"])
        lines.append(pad + "}")

    roots = [b for b in bones if b.parent is None and not _is_end_bone(b)]
    if len(roots) != 1:
        raise ValueError(f"the armature has {len(roots)} root bones; footfall grounds one skeleton with one root")
    emit(roots[0], 0)
    n_frames = heads.shape[0]
    parents = [index[b.parent.name] if b.parent else -1 for b in bones]
    local = rotations.copy()
    for k, parent in enumerate(parents):
        if parent >= 0:
            local[:, k] = np.transpose(rotations[:, parent], (0, 2, 1)) @ rotations[:, k]
    eulers = np.stack([_euler_zyx(local[:, k]) for k in range(len(bones))], axis=1)  # (F, B, 3)
    values = np.empty((n_frames, len(columns)))
    for c, (kind, bone, axis) in enumerate(columns):
        values[:, c] = heads[:, bone, axis] if kind == "p" else eulers[:, bone, axis]
    lines += ["MOTION", f"Frames: {n_frames}", f"Frame Time: {frame_time:.9f}"]
    body = "\n".join(" ".join(f"{v:.6f}" for v in row) for row in values)
    return ("\n".join(lines) + "\n" + body + "\n").encode()


_END_NAME = re.compile(r"(_end|\.end|end_site|_nub|nub)$", re.IGNORECASE)


def _is_end_bone(bone) -> bool:
    """A leaf bone that marks where its chain ends (FBX's added leaf bones, 3ds Max's nubs):
    its head is its parent's End Site, itself no joint."""
    return not bone.children and bone.parent is not None and bool(_END_NAME.search(bone.name))


def _end_site(bone, ends) -> np.ndarray | None:
    """A joint's End Site offset: an end bone's head; a BVH import's leaf tail (the file's End
    Site); none where the tail is only the parent's bone length again, which is how Blender's
    glTF and FBX importers end a chain (footfall then treats the foot as ending at that joint)."""
    if ends:
        return np.array(ends[0].head_local) - np.array(bone.head_local)
    if bone.children:
        return None
    tail = np.array(bone.tail_local) - np.array(bone.head_local)
    if bone.parent is not None and abs(np.linalg.norm(tail) - bone.parent.length) <= 1e-4 * max(bone.parent.length, 1e-9):
        return None
    return tail


def action_frames(obj) -> list[int]:
    """The scene frames of the armature's active action, first to last key."""
    action = obj.animation_data.action if obj.animation_data else None
    if action is None:
        raise ValueError(f"'{obj.name}' has no active action to ground")
    start, end = (int(math.floor(v + 1e-6)) for v in action.frame_range)
    return list(range(start, end + 1))


def ground_armature(obj, options: "footfall.Options", frame_time: float):
    """The armature's active action grounded: (footfall Result, frames, the motion read)."""
    frames = action_frames(obj)
    if len(frames) < 3:
        raise ValueError(f"the action has {len(frames)} frames; footfall needs a motion")
    bones, heads, rotations = sample_pose(obj, frames)
    motion = footfall.parse_bvh(bvh_text(bones, heads, rotations, frame_time), path=obj.name)
    return footfall.ground(motion, options), frames, bones


def _fcurves(obj):
    """The collection holding the active action's F-curves for ``obj`` (Blender 4.4's layered
    actions keep them in the slot's channel bag; older ones on the action)."""
    action = obj.animation_data.action
    try:
        from bpy_extras import anim_utils
        bag = anim_utils.action_get_channelbag_for_slot(action, obj.animation_data.action_slot)
        if bag is not None:
            return bag.fcurves
    except (ImportError, AttributeError):
        pass
    return action.fcurves


def write_root_location(obj, bone_name: str, frames: list[int], positions: np.ndarray) -> int:
    """Location keys on ``bone_name`` (a root bone) so that its head follows ``positions`` (F, 3,
    armature space), replacing that bone's location keys only. Returns the keys written."""
    bone = obj.data.bones[bone_name]
    rest = np.array(bone.matrix_local.to_3x3())
    locations = (positions - np.array(bone.head_local)) @ rest  # R_rest^T (p - head), row vectors
    curves = _fcurves(obj)
    path = f'pose.bones["{bone_name}"].location'
    for curve in [c for c in curves if c.data_path == path]:
        curves.remove(curve)
    for axis in range(3):
        try:  # a legacy action's curves take the bone's group; a channel bag's do not
            curve = curves.new(path, index=axis, action_group=bone_name)
        except TypeError:
            curve = curves.new(path, index=axis)
        curve.keyframe_points.add(len(frames))
        flat = np.empty(2 * len(frames))
        flat[0::2], flat[1::2] = frames, locations[:, axis]
        curve.keyframe_points.foreach_set("co", flat)
        curve.keyframe_points.foreach_set("interpolation", [1] * len(frames))  # LINEAR: every frame keyed
        curve.update()
    return 3 * len(frames)


def add_markers(scene, result, frames: list[int]) -> int:
    """Timeline markers at each flight's take-off and landing and each foot's touch-downs."""
    first = frames[0]
    count = 0
    for a, b in result.grounding.flights:
        scene.timeline_markers.new(f"footfall take-off {first + a}", frame=first + a)
        scene.timeline_markers.new(f"footfall landing {first + b}", frame=min(first + b, frames[-1]))
        count += 2
    for foot, phases in result.phases.items():
        for a, _ in phases:
            scene.timeline_markers.new(f"footfall {foot} down", frame=first + a)
            count += 1
    return count


def add_footprints(obj, result, collection_name: str = "footfall footprints") -> int:
    """An empty where each planted foot stood (its lowest pad's median over the phase), in a
    collection of its own, parented to the armature so they move with it."""
    import bpy

    collection = bpy.data.collections.get(collection_name) or bpy.data.collections.new(collection_name)
    if collection.name not in bpy.context.scene.collection.children:
        bpy.context.scene.collection.children.link(collection)
    for old in list(collection.objects):
        bpy.data.objects.remove(old, do_unlink=True)
    positions = result.joint_positions()  # armature space, grounded
    skeleton = result.source.skeleton
    up = result.body.canonical[1] / result.metres_per_unit  # armature space -> height, armature units
    count = 0
    for foot, phases in result.phases.items():
        chain = next(c for c in result.body.feet if skeleton.joints[c[0]].name == foot)
        for a, b in phases:
            points = positions[a:b, list(chain)].reshape(-1, 3)
            where = np.median(points, axis=0)
            where += up * (float((points @ up).min()) - float(where @ up))  # on the sole's level
            empty = bpy.data.objects.new(f"{foot} {a}-{b}", None)
            empty.empty_display_type = "CIRCLE"
            empty.empty_display_size = 0.06 / max(result.metres_per_unit, 1e-9)  # 6 cm
            empty.location = where
            empty.parent = obj
            collection.objects.link(empty)
            count += 1
    return count
