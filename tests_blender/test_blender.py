"""The Blender extension, headless in bpy 4.5: installed from dist/footfall_blender.zip as a user
would, run on BVH, FBX (Mixamo-named, Z-up) and glTF imports of real captures, checked against
their true translation and against the command line's answer on the same file.

Run by `make test-blender` (its own Python 3.11 venv with bpy); skipped where bpy is missing.
"""

from __future__ import annotations

import os
import sys
import tempfile
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT / "data"
ZIP = ROOT / "dist" / "footfall_blender.zip"
os.environ.setdefault("BLENDER_USER_RESOURCES", tempfile.mkdtemp(prefix="footfall-blender-"))
bpy = pytest.importorskip("bpy", reason="bpy (Blender as a Python module) is not installed: make test-blender")
sys.path.insert(0, str(ROOT / "src"))
import footfall  # noqa: E402  (the command line's core, to compare with)
from footfall.pipeline import strip_bytes  # noqa: E402


@pytest.fixture(scope="module", autouse=True)
def extension():
    assert ZIP.exists(), "build it first: make blender-addon"
    bpy.ops.wm.read_factory_settings(use_empty=True)
    done = bpy.ops.extensions.package_install_files(filepath=str(ZIP), repo="user_default", enable_on_install=True)
    assert done == {"FINISHED"} and hasattr(bpy.ops.footfall, "ground")
    yield


def _fresh():
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj, do_unlink=True)
    for action in list(bpy.data.actions):
        bpy.data.actions.remove(action)
    bpy.context.scene.timeline_markers.clear()


def _import_bvh(path: Path):
    _fresh()
    bpy.ops.import_anim.bvh(filepath=str(path), update_scene_fps=True, update_scene_duration=True)
    armature = next(o for o in bpy.data.objects if o.type == "ARMATURE")
    bpy.context.view_layer.objects.active = armature
    return armature


def _root_path(armature, root: str) -> np.ndarray:
    """(frames, 3) the root bone's head in world space over the action's frames."""
    scene = bpy.context.scene
    start, end = (int(round(v)) for v in armature.animation_data.action.frame_range)
    out = []
    for frame in range(start, end + 1):
        scene.frame_set(frame)
        out.append(np.array(armature.matrix_world @ armature.pose.bones[root].head))
    return np.array(out)


def _location_curves(armature, bone: str):
    from bpy_extras import anim_utils
    bag = anim_utils.action_get_channelbag_for_slot(armature.animation_data.action, armature.animation_data.action_slot)
    return [c for c in bag.fcurves if c.data_path == f'pose.bones["{bone}"].location']


def _strip_root(armature, root: str) -> None:
    """The root's location keys held at their first value: the motion in place."""
    for curve in _location_curves(armature, root):
        first = curve.keyframe_points[0].co[1]
        values = np.full(len(curve.keyframe_points), first)
        co = np.empty(2 * len(values))
        curve.keyframe_points.foreach_get("co", co)
        co[1::2] = values
        curve.keyframe_points.foreach_set("co", co)
        curve.update()


def _drift(truth: np.ndarray, path: np.ndarray, up: int = 2) -> float:
    """The final horizontal error over the true path, % (both from their second frame: the
    first is the capture's reference pose)."""
    horizontal = [a for a in range(3) if a != up]
    truth, path = truth[1:, horizontal], path[1:, horizontal]
    path = path - path[0] + truth[0]
    return 100 * float(np.linalg.norm(path[-1] - truth[-1]) / np.linalg.norm(np.diff(truth, axis=0), axis=1).sum())


def _cli_drift(path: Path) -> float:
    motion = footfall.load(path)
    truth = motion.values[:, :3]
    result = footfall.ground(footfall.parse_bvh(strip_bytes(motion)))
    return _drift(truth, result.translation, up=1)


# the command line's drift on main, % (tests/test_contracts.py's MEASURED): the bound is 1.5x it, at
# least 1 point above, as there (the vertical jump went 7.2 -> 8.0 with the take-off push, 45d3e66)
MEASURED_DRIFT = {"cmu_02_01_walk.bvh": 3.80, "cmu_09_06_run.bvh": 2.73, "cmu_02_04_jump_vertical_balance.bvh": 8.01}


@pytest.mark.parametrize("clip", list(MEASURED_DRIFT))
def test_a_bvh_import_grounds_as_the_command_line_grounds_the_file(clip):
    """Imported with Blender's BVH importer (Y-up turned to Z-up), its root held in place: the
    operator's path ends where the command line's does on the same file, within 0.3 points of
    drift, and near the truth (a walk, a run with flights, a vertical jump)."""
    armature = _import_bvh(DATA / clip)
    truth = _root_path(armature, "Hips")
    _strip_root(armature, "Hips")
    assert bpy.ops.footfall.ground() == {"FINISHED"}
    drift = _drift(truth, _root_path(armature, "Hips"))
    assert abs(drift - _cli_drift(DATA / clip)) < 0.3, (drift, _cli_drift(DATA / clip))
    assert drift < max(1.5 * MEASURED_DRIFT[clip], MEASURED_DRIFT[clip] + 1.0), drift
    report = bpy.context.scene.footfall.last_report
    assert report.startswith("units cmu") and "\nup z:" in report


def test_only_the_root_location_keys_change():
    armature = _import_bvh(DATA / "cmu_02_01_walk.bvh")
    from bpy_extras import anim_utils
    bag = anim_utils.action_get_channelbag_for_slot(armature.animation_data.action, armature.animation_data.action_slot)

    def keys():
        out = {}
        for curve in bag.fcurves:
            co = np.empty(2 * len(curve.keyframe_points))
            curve.keyframe_points.foreach_get("co", co)
            out[(curve.data_path, curve.array_index)] = co
        return out

    before = keys()
    assert bpy.ops.footfall.ground() == {"FINISHED"}
    after = keys()
    assert set(before) == set(after)
    changed = {k for k in before if not np.array_equal(before[k], after[k])}
    assert changed and all(k[0] == 'pose.bones["Hips"].location' for k in changed), changed
    module = next(m for name, m in sys.modules.items() if name.endswith(".footfall_blender"))
    assert "UNDO" in module.FOOTFALL_OT_ground.bl_options  # Ctrl-Z takes it back


def test_markers_and_footprints_show_what_was_planted():
    """The vertical jump: a take-off and a landing marker for its one flight, a touch-down marker
    and a footprint per contact phase, the footprints on the floor where the feet stood."""
    armature = _import_bvh(DATA / "cmu_02_04_jump_vertical_balance.bvh")
    settings = bpy.context.scene.footfall
    settings.markers = settings.footprints = True
    try:
        assert bpy.ops.footfall.ground() == {"FINISHED"}
    finally:
        settings.markers = settings.footprints = False
    names = [m.name for m in bpy.context.scene.timeline_markers]
    assert sum(n.startswith("footfall take-off") for n in names) == 1
    assert sum(n.startswith("footfall landing") for n in names) == 1
    prints = bpy.data.collections["footfall footprints"].objects
    downs = [n for n in names if n.endswith(" down")]
    assert len(prints) == len(downs) >= 2
    heights = [(armature.matrix_world @ p.matrix_world.translation).z for p in prints]
    assert max(heights) - min(heights) < 0.05 / 0.0564  # on one floor, armature units (CMU)


def _export_import(armature, kind: str, mixamo: bool = False, up: str = "Z"):
    """The armature through FBX or glTF and back (Blender's exporters and importers)."""
    if mixamo:
        for bone in armature.data.bones:
            bone.name = "mixamorig:" + bone.name
    folder = Path(tempfile.mkdtemp())
    bpy.ops.object.select_all(action="DESELECT")
    armature.select_set(True)
    if kind == "fbx":
        target = folder / "take.fbx"
        bpy.ops.export_scene.fbx(filepath=str(target), use_selection=True, bake_anim=True, add_leaf_bones=True,
                                 axis_up=up, axis_forward="-Y" if up == "Z" else "-Z")
        _fresh()
        bpy.ops.import_scene.fbx(filepath=str(target))
    else:
        target = folder / "take.glb"
        bpy.ops.export_scene.gltf(filepath=str(target), use_selection=True, export_animations=True)
        _fresh()
        bpy.ops.import_scene.gltf(filepath=str(target))
    imported = next(o for o in bpy.data.objects if o.type == "ARMATURE")
    bpy.context.view_layer.objects.active = imported
    return imported


@pytest.mark.parametrize("kind, mixamo, up", [("fbx", True, "Z"), ("fbx", True, "Y"), ("gltf", False, "Y")])
def test_fbx_and_gltf_rigs_ground_like_the_bvh(kind, mixamo, up):
    """The run exported to FBX with Mixamo's bone names (Z-up and Y-up, with the exporter's leaf
    '_end' bones, as Mixamo's own LeftToe_End) and to glTF (Y-up on disk; its importer ends each chain
    with a bone as long as its parent), imported back and held in place: the operator finds the
    feet by name, grounds it, and lands within 2 points of drift of the command line's answer on
    the BVH (the FBX comes back with the T-pose of frame 1 as its rest, legs straight where the
    BVH's zero pose spreads them: other foot pads, as another studio's skeleton would have;
    measured 6.4 % against 4.7)."""
    armature = _import_bvh(DATA / "cmu_09_06_run.bvh")
    truth = _root_path(armature, "Hips")
    imported = _export_import(armature, kind, mixamo, up)
    root = ("mixamorig:" if mixamo else "") + "Hips"
    _strip_root(imported, root)
    assert bpy.ops.footfall.ground() == {"FINISHED"}, bpy.context.scene.footfall.last_report
    drift = _drift(truth, _root_path(imported, root))  # world space: the importers keep the scale
    assert drift < _cli_drift(DATA / "cmu_09_06_run.bvh") + 2.0, drift


def test_an_armature_it_cannot_ground_gets_a_sentence():
    armature = _import_bvh(DATA / "cmu_02_01_walk.bvh")
    action = armature.animation_data.action
    action.frame_range = (1, 2)
    action.use_frame_range = True
    with pytest.raises(RuntimeError, match="footfall needs a motion"):
        bpy.ops.footfall.ground()
