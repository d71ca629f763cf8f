"""footfall inside Blender: ground the active action of the selected armature.

The operator footfall.ground (3D View sidebar > footfall, and the Dope Sheet's sidebar) reads the
pose frame by frame, grounds it with footfall's own core (vendored beside this file: numpy only),
and writes location keys on the root bone, replacing that bone's location keys only (undoable).
"""

from __future__ import annotations

import bpy
from bpy.props import BoolProperty, EnumProperty, FloatProperty, StringProperty

from . import rig
from .footfall import Options

bl_info = {  # for Blender's legacy add-on installer; blender_manifest.toml is the extension's
    "name": "footfall: ground root motion",
    "author": "footfall",
    "version": (0, 1, 0),
    "blender": (4, 2, 0),
    "location": "3D View > Sidebar > footfall; Dope Sheet > Sidebar > footfall",
    "description": "Put the missing ground translation back into an armature's action",
    "category": "Animation",
}

METHODS = [("footfall", "footfall", "footfall's own method"), ("paper-pin", "paper-pin", "the paper's eq. 2"),
           ("paper-inertia", "paper-inertia", "the paper's eq. 2-6")]
CONTACTS = [("auto", "auto", "the feet, and knees, hands, elbows and seat where the body would go under the floor"),
            ("feet", "feet", "the feet's pads only"), ("all", "all", "feet, knees, hands, elbows and seat throughout"),
            ("ends", "ends", "every bone end (the paper's)")]
UPS = [("auto", "auto", "inferred from the legs, checked against the head")] + [
    (a, a.upper(), f"armature space {a.upper()} is up") for a in ("z", "y", "-z", "-y", "x", "-x")]
SMOOTH = [("auto", "auto", "when the motion jitters (pose estimation)"), ("on", "on", "always, at 6 Hz"),
          ("off", "off", "never")]


def _options(props) -> Options:
    units = props.units.strip() or "auto"
    return Options(method=props.method, contacts=None if props.contacts == "auto" else props.contacts,
                   up=None if props.up == "auto" else props.up,
                   units=None if units == "auto" else (float(units) if _number(units) else units),
                   hold_toes=props.hold_toes and props.method == "footfall",
                   smooth={"auto": None, "on": True, "off": False}[props.smooth])


def _number(text: str) -> bool:
    try:
        float(text)
        return True
    except ValueError:
        return False


def report_text(result) -> str:
    """The CLI report's essentials in one line each (units, up axis, contacts, flights, distance)."""
    s = result.summary()
    lines = [f"units {s['units']} ({s['metres_per_unit']:.4g} m each): {s['units_how']}",
             f"up {s['up']}: {s['up_how']}",
             f"contacts {s['contacts_how']}; {sum(len(v) for v in s['contact_phases'].values())} foot phases",
             f"{len(s['flights'])} flights" + (f" (frames {', '.join(f'{a}-{b}' for a, b in s['flights'][:4])})"
                                               if s["flights"] else ""),
             f"travelled {s['distance_m']:.2f} m, {s['net_displacement_m']:.2f} m net"]
    return "\n".join(lines + [f"warning: {w}" for w in s["warnings"]])


class FOOTFALL_OT_ground(bpy.types.Operator):
    """Ground root motion: fill in the root bone's translation from the feet"""
    bl_idname = "footfall.ground"
    bl_label = "Ground root motion"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        return obj is not None and obj.type == "ARMATURE" and obj.animation_data and obj.animation_data.action

    def execute(self, context):
        props = context.scene.footfall
        obj = context.active_object
        fps = props.fps if props.fps > 0 else context.scene.render.fps / context.scene.render.fps_base
        try:
            result, frames, bones = rig.ground_armature(obj, _options(props), 1.0 / fps)
        except (ValueError, KeyError, rig.footfall.BvhError) as error:
            self.report({"ERROR"}, f"footfall: {error}")
            return {"CANCELLED"}
        root = result.source.skeleton.joints[result.carrier].name
        rig.write_root_location(obj, root, frames, result.translation)
        made = []
        if props.markers:
            made.append(f"{rig.add_markers(context.scene, result, frames)} markers")
        if props.footprints:
            made.append(f"{rig.add_footprints(obj, result)} footprints")
        props.last_report = report_text(result)
        self.report({"INFO"}, f"footfall: grounded {len(frames)} frames of '{obj.name}' on its bone '{root}'"
                              + (f"; {', '.join(made)}" if made else "") + "; " + props.last_report.splitlines()[-1])
        return {"FINISHED"}


class FootfallSettings(bpy.types.PropertyGroup):
    method: EnumProperty(name="Method", items=METHODS, default="footfall")
    contacts: EnumProperty(name="Contacts", items=CONTACTS, default="auto")
    up: EnumProperty(name="Up axis", items=UPS, default="auto")
    units: StringProperty(name="Units", default="auto",
                          description="auto, mm, cm, in, cmu, m, or metres per armature unit")
    fps: FloatProperty(name="Frame rate", default=0.0, min=0.0,
                       description="Frames per second of the action; 0: the scene's")
    hold_toes: BoolProperty(name="Hold toes", default=False, description="Hold planted toes still")
    smooth: EnumProperty(name="Smoothing", items=SMOOTH, default="auto")
    markers: BoolProperty(name="Timeline markers", default=False, description="Mark flights and touch-downs")
    footprints: BoolProperty(name="Footprints", default=False, description="An empty where each foot was planted")
    last_report: StringProperty(name="Report", default="")


class _Panel:
    bl_region_type = "UI"
    bl_category = "footfall"
    bl_label = "footfall"

    def draw(self, context):
        props = context.scene.footfall
        layout = self.layout
        for name in ("method", "contacts", "up", "units", "fps", "smooth", "hold_toes", "markers", "footprints"):
            layout.prop(props, name)
        layout.operator(FOOTFALL_OT_ground.bl_idname, icon="ARMATURE_DATA")
        for line in props.last_report.splitlines():
            layout.label(text=line)


class FOOTFALL_PT_view3d(_Panel, bpy.types.Panel):
    bl_space_type = "VIEW_3D"
    bl_idname = "FOOTFALL_PT_view3d"


class FOOTFALL_PT_dopesheet(_Panel, bpy.types.Panel):
    bl_space_type = "DOPESHEET_EDITOR"
    bl_idname = "FOOTFALL_PT_dopesheet"


CLASSES = (FootfallSettings, FOOTFALL_OT_ground, FOOTFALL_PT_view3d, FOOTFALL_PT_dopesheet)


def register():
    for cls in CLASSES:
        bpy.utils.register_class(cls)
    bpy.types.Scene.footfall = bpy.props.PointerProperty(type=FootfallSettings)


def unregister():
    del bpy.types.Scene.footfall
    for cls in reversed(CLASSES):
        bpy.utils.unregister_class(cls)
