"""A before/after viewer: one self-contained HTML file (no network at view time).

World positions in the canonical frame (metres, +Y up), every joint and End Site, for the
input as it is and for footfall's output; contact points are marked where planted and
flights are highlighted. Frames are 0-based; long clips are decimated to MAX_FRAMES.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from .body import leg_root
from .bvh import Motion
from .kinematics import forward_kinematics
from .pipeline import Options, Result, body_relative_points, ground_motion

MAX_FRAMES = 6000


def _world(motion: Motion, body, frames: np.ndarray, contacts: bool = False):
    """(frames, joints, 3) world positions in metres on the given frames; with ``contacts``, also
    (frames, points, 3) the contact points' (a point off its joint, a toe-less foot's toes, where it is)."""
    sampled = motion.with_values(motion.values[frames])
    pose = forward_kinematics(sampled, carrier=-1)
    world = pose.positions @ body.canonical.T
    return (world, body_relative_points(sampled, body, pose)[0]) if contacts else world


def viewer_data(before: Motion, after: Motion, result: Result) -> dict:
    stride = max(1, int(np.ceil(before.n_frames / MAX_FRAMES)))
    frames = np.arange(0, before.n_frames, stride)
    body = result.body
    skeleton = before.skeleton
    world_before = _world(before, body, frames)
    world_after, contacts = _world(after, body, frames, contacts=True)
    contact_joints = [p.joint for p in body.contact_points]
    planted = (result.grounding.contact[frames] > 0.5) & ~result.grounding.airborne[frames, None]
    above_hips = set(skeleton.ancestors(leg_root(skeleton, result.carrier, body.feet)))
    return {
        "title": Path(before.path).name if before.path else "input",
        "fps": round(1.0 / (result.frame_time * stride), 3),
        "stride": stride,
        "frames": frames.tolist(),
        # no stick from the hips up to a ROOT above them (a floor root, a static reference node)
        "parents": [-1 if i in above_hips else j.parent for i, j in enumerate(skeleton.joints)],
        "names": [j.name for j in skeleton.joints],
        "before": np.round(world_before, 3).tolist(),
        "after": np.round(world_after, 3).tolist(),
        "contact_joints": contact_joints,
        "contacts": np.round(contacts, 3).tolist(),
        "virtual": [k for k, p in enumerate(body.contact_points) if np.any(p.local_offset)],  # drawn joined to their joint
        "planted": planted.astype(int).tolist(),
        "airborne": result.grounding.airborne[frames].astype(int).tolist(),
        "flights": [[int(a), int(b)] for a, b in result.grounding.flights],
        "hanging": _in_phases(frames, result.grounding.grips),
        "carrier": int(result.carrier),
    }


def _in_phases(frames: np.ndarray, phases) -> list[int]:
    """1 for each shown frame inside one of the [start, stop) phases, else 0."""
    inside = np.zeros(len(frames), bool)
    for a, b in phases:
        inside |= (frames >= a) & (frames < b)
    return inside.astype(int).tolist()


def render_html(data: dict) -> str:
    payload = json.dumps(data, separators=(",", ":")).replace("</", "<\\/")
    title = str(data["title"]).replace("&", "&amp;").replace("<", "&lt;")
    return _TEMPLATE.replace("__TITLE__", title).replace("__DATA__", payload)


def build_viewer(before: Motion, after: Motion | None = None, options: Options = Options()) -> str:
    """The viewer page for ``before`` and its grounded version (computed when not given)."""
    result = ground_motion(before, options)
    if after is None:
        after = result.motion
    return render_html(viewer_data(before, after, result))


_TEMPLATE = r"""<!doctype html>
<html lang="en"><head><meta charset="utf-8">
<title>footfall: __TITLE__</title>
<style>
 body{margin:0;font:14px system-ui,sans-serif;background:#f4f4f2;color:#222}
 header{padding:8px 12px;background:#263238;color:#eceff1}
 header b{font-weight:600}
 #views{display:flex;gap:6px;padding:6px}
 .view{flex:1;position:relative;background:#fff;border:1px solid #ccc}
 .view canvas{display:block;width:100%;height:100%}
 .label{position:absolute;left:8px;top:6px;font-weight:600}
 .air{position:absolute;right:8px;top:6px;color:#c62828;font-weight:700;display:none}
 #controls{display:flex;flex-wrap:wrap;align-items:center;gap:10px;padding:6px 12px}
 #slider{flex:1;min-width:200px}
 #timeline{display:block;width:100%;height:14px}
 button,select{font:inherit}
 .legend span{display:inline-block;width:10px;height:10px;margin:0 4px 0 10px;vertical-align:middle}
</style></head>
<body>
<header><b>footfall</b> &mdash; __TITLE__ <span class="legend"><span style="background:#607d8b"></span>input
<span style="background:#1565c0"></span>grounded <span style="background:#ef6c00"></span>planted contact
<span style="background:#ffcdd2"></span>flight <span style="background:#ce93d8"></span>hanging from the hands</span></header>
<div id="views">
 <div class="view" id="viewA"><canvas id="canvasA"></canvas><div class="label">input</div><div class="air" id="airA">airborne</div></div>
 <div class="view" id="viewB"><canvas id="canvasB"></canvas><div class="label" id="labelB">grounded</div><div class="air" id="airB">airborne</div></div>
</div>
<div id="controls">
 <button id="play">Play</button>
 <input type="range" id="slider" min="0" value="0">
 <span id="counter"></span>
 <label>speed <select id="speed"><option>0.25</option><option>0.5</option><option selected>1</option><option>2</option></select></label>
 <label>layout <select id="layout"><option value="side">side by side</option><option value="overlay">overlay</option></select></label>
 <label><input type="checkbox" id="follow" checked> camera follows</label>
</div>
<div style="padding:0 12px 8px"><canvas id="timeline"></canvas></div>
<script>
"use strict";
const D = __DATA__;
const N = D.frames.length;
const state = {frame: 0, playing: false, speed: 1, follow: true, layout: "side", yaw: 0.6, pitch: 0.35, last: null, acc: 0};
const $ = id => document.getElementById(id);
const slider = $("slider");
slider.max = N - 1;
const children = D.parents.map(() => []);
D.parents.forEach((p, i) => { if (p >= 0) children[p].push(i); });

function bounds(frames) {
  let lo = [1e9, 1e9, 1e9], hi = [-1e9, -1e9, -1e9];
  for (const f of frames) for (const p of f) for (let k = 0; k < 3; k++) { lo[k] = Math.min(lo[k], p[k]); hi[k] = Math.max(hi[k], p[k]); }
  return [lo, hi];
}
const sceneBox = bounds(D.after.concat(D.before));
const sceneCentre = [0, 1, 2].map(k => (sceneBox[0][k] + sceneBox[1][k]) / 2);

function project(p, target, w, h, scale) {
  const x = p[0] - target[0], y = p[1] - target[1], z = p[2] - target[2];
  const cy = Math.cos(state.yaw), sy = Math.sin(state.yaw), cp = Math.cos(state.pitch), sp = Math.sin(state.pitch);
  const xr = cy * x - sy * z, zr = sy * x + cy * z;
  const yr = cp * y - sp * zr, depth = sp * y + cp * zr;
  const persp = 4.5 / (4.5 + depth);
  return [w / 2 + xr * scale * persp, h * 0.5 - yr * scale * persp, depth];
}

function drawFigure(ctx, pts, colour, target, w, h, scale, f, marks) {
  ctx.strokeStyle = colour; ctx.lineWidth = 2.5; ctx.lineCap = "round";
  ctx.beginPath();
  D.parents.forEach((p, i) => {
    if (p < 0) return;
    const a = project(pts[p], target, w, h, scale), b = project(pts[i], target, w, h, scale);
    ctx.moveTo(a[0], a[1]); ctx.lineTo(b[0], b[1]);
  });
  ctx.stroke();
  const c = project(pts[D.carrier], target, w, h, scale);
  ctx.fillStyle = colour; ctx.beginPath(); ctx.arc(c[0], c[1], 4, 0, 7); ctx.fill();
  if (!marks) return;
  ctx.lineWidth = 1.5; ctx.setLineDash([3, 3]); ctx.beginPath();
  D.virtual.forEach(k => {  // a toe-less foot's toes: from its ball to their tip
    const a = project(pts[D.contact_joints[k]], target, w, h, scale), b = project(D.contacts[f][k], target, w, h, scale);
    ctx.moveTo(a[0], a[1]); ctx.lineTo(b[0], b[1]);
  });
  ctx.stroke(); ctx.setLineDash([]);
  D.contact_joints.forEach((j, k) => {
    if (!D.planted[f][k]) return;
    const q = project(D.contacts[f][k], target, w, h, scale);
    ctx.fillStyle = "#ef6c00"; ctx.beginPath(); ctx.arc(q[0], q[1], 5, 0, 7); ctx.fill();
  });
}

function drawFloor(ctx, target, w, h, scale) {
  ctx.strokeStyle = "#d0d7de"; ctx.lineWidth = 1;
  const step = 0.5, reach = 6;
  const gx = Math.round(target[0] / step) * step, gz = Math.round(target[2] / step) * step;
  ctx.beginPath();
  for (let i = -reach; i <= reach; i += step) {
    for (const [a, b] of [[[gx + i, 0, gz - reach], [gx + i, 0, gz + reach]], [[gx - reach, 0, gz + i], [gx + reach, 0, gz + i]]]) {
      const p = project(a, target, w, h, scale), q = project(b, target, w, h, scale);
      ctx.moveTo(p[0], p[1]); ctx.lineTo(q[0], q[1]);
    }
  }
  ctx.stroke();
}

function drawView(canvas, which, f) {
  const ctx = canvas.getContext("2d");
  const rect = canvas.getBoundingClientRect();
  const w = canvas.width = Math.max(50, Math.round(rect.width)), h = canvas.height = Math.max(50, Math.round(rect.height));
  const airborne = D.airborne[f];
  ctx.fillStyle = airborne ? "#fff0f0" : "#ffffff"; ctx.fillRect(0, 0, w, h);
  const scale = h / 2.6;
  const main = which === "before" ? D.before : D.after;
  const anchor = main[f][D.carrier];
  let low = 1e9, high = -1e9;
  for (const p of main[f]) { low = Math.min(low, p[1]); high = Math.max(high, p[1]); }
  const middle = (low + high) / 2;  // the figure's own middle: an input without translation hangs at the origin
  const target = state.follow ? [anchor[0], middle, anchor[2]] : [sceneCentre[0], middle, sceneCentre[2]];
  drawFloor(ctx, target, w, h, scale);
  if (which === "overlay") {
    drawFigure(ctx, D.before[f], "#90a4ae", target, w, h, scale, f, false);
    drawFigure(ctx, D.after[f], "#1565c0", target, w, h, scale, f, true);
  } else {
    drawFigure(ctx, main[f], which === "before" ? "#607d8b" : "#1565c0", target, w, h, scale, f, which === "after");
  }
}

function drawTimeline() {
  const c = $("timeline"), ctx = c.getContext("2d");
  const w = c.width = Math.round(c.getBoundingClientRect().width), h = c.height = 14;
  ctx.fillStyle = "#e0e0e0"; ctx.fillRect(0, 0, w, h);
  ctx.fillStyle = "#ef9a9a";
  for (let i = 0; i < N; i++) if (D.airborne[i]) ctx.fillRect(i / N * w, 0, Math.max(1, w / N), h);
  ctx.fillStyle = "#ce93d8";
  for (let i = 0; i < N; i++) if (D.hanging[i]) ctx.fillRect(i / N * w, 0, Math.max(1, w / N), h / 2);
  ctx.fillStyle = "#263238"; ctx.fillRect(state.frame / Math.max(1, N - 1) * (w - 2), 0, 2, h);
}

function draw() {
  const f = state.frame;
  const side = state.layout === "side";
  $("viewA").style.display = side ? "" : "none";
  $("labelB").textContent = side ? "grounded" : "overlay: input (grey), grounded (blue)";
  if (side) drawView($("canvasA"), "before", f);
  drawView($("canvasB"), side ? "after" : "overlay", f);
  $("airA").style.display = $("airB").style.display = D.airborne[f] ? "block" : "none";
  const t = D.frames[f] / (D.fps * D.stride);
  $("counter").textContent = `frame ${D.frames[f]} / ${D.frames[N - 1]}  ·  ${t.toFixed(2)} s`;
  slider.value = f;
  drawTimeline();
  window.footfallViewer = {frame: D.frames[f], index: f, frames: N, playing: state.playing};
}

function tick(now) {
  if (!state.playing) return;
  if (state.last !== null) {
    state.acc += (now - state.last) / 1000 * D.fps * state.speed;
    const steps = Math.floor(state.acc);
    if (steps > 0) { state.acc -= steps; state.frame = (state.frame + steps) % N; draw(); }
  }
  state.last = now;
  requestAnimationFrame(tick);
}

function setPlaying(on) {
  state.playing = on; state.last = null; state.acc = 0;
  $("play").textContent = on ? "Pause" : "Play";
  if (on) requestAnimationFrame(tick);
}
$("play").onclick = () => setPlaying(!state.playing);
slider.oninput = () => { state.frame = +slider.value; draw(); };
$("speed").onchange = e => { state.speed = +e.target.value; };
$("layout").onchange = e => { state.layout = e.target.value; draw(); };
$("follow").onchange = e => { state.follow = e.target.checked; draw(); };
document.addEventListener("keydown", e => {
  if (e.key === " ") { e.preventDefault(); setPlaying(!state.playing); }
  if (e.key === "ArrowRight") { state.frame = Math.min(N - 1, state.frame + 1); draw(); }
  if (e.key === "ArrowLeft") { state.frame = Math.max(0, state.frame - 1); draw(); }
});
let drag = null;
for (const id of ["canvasA", "canvasB"]) {
  $(id).addEventListener("pointerdown", e => { drag = [e.clientX, e.clientY, state.yaw, state.pitch]; });
}
window.addEventListener("pointermove", e => {
  if (!drag) return;
  state.yaw = drag[2] + (e.clientX - drag[0]) * 0.01;
  state.pitch = Math.max(-0.2, Math.min(1.4, drag[3] + (e.clientY - drag[1]) * 0.01));
  draw();
});
window.addEventListener("pointerup", () => { drag = null; });
window.addEventListener("resize", draw);
document.getElementById("views").style.height = Math.round(window.innerHeight * 0.7) + "px";
const start = new URLSearchParams(location.hash.slice(1)).get("frame");
if (start) state.frame = Math.max(0, Math.min(N - 1, +start));
draw();
</script>
</body></html>
"""
