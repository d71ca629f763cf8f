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
        "seated": _in_phases(frames, result.grounding.seats),
        "carrier": int(result.carrier),
        # the input's own floor: its feet's level (an in-place input hangs its hips at the origin)
        "floor_before": round(float(np.percentile(world_before[..., 1].min(axis=1), 2)), 3),
        "footprints": _footprints(result, body, frames, contacts, planted),
        "footholds": [[round(h.position[0], 3), round(h.height, 3), round(h.position[1], 3),
                       int(np.searchsorted(frames, h.start)), int(np.searchsorted(frames, h.stop))]
                      for h in result.grounding.footholds],
    }


def _footprints(result: Result, body, frames: np.ndarray, contacts: np.ndarray, planted: np.ndarray) -> list:
    """[x, y, z, first shown frame, foot] where each foot stood in each contact phase
    (Result.phases): its planted pads' median world position, metres, on the pads' soles (the
    viewer draws each once it is stepped on)."""
    radii = result.grounding.radii if result.grounding.radii is not None else np.zeros(len(body.contact_points))
    names = {p.name: p.foot for p in body.contact_points if p.foot >= 0}
    out = []
    for name, phases in result.phases.items():
        foot = names.get(name, -1)
        columns = [k for k, p in enumerate(body.contact_points) if p.foot == foot]
        for start, stop in phases:
            a, b = np.searchsorted(frames, start), np.searchsorted(frames, stop)
            down = planted[a:b][:, columns]
            pads = contacts[a:b][:, columns][down]
            if len(pads):
                soles = pads[:, 1] - np.broadcast_to(radii[columns], down.shape)[down]
                x, _, z = np.median(pads, axis=0)
                out.append([round(float(x), 3), round(float(np.median(soles)), 3), round(float(z), 3), int(a), foot])
    return out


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


OWN_TRAVEL_M = 0.1  # a file whose carrier travels this far has a translation of its own to show


def build_viewer(before: Motion, after: Motion | None = None, options: Options = Options(), own: bool = False):
    """The viewer page for ``before`` and its grounded version (computed when not given). With
    ``own``, a ``before`` that has a translation of its own (a file footfall wrote) is shown with
    it, beside itself in place, and the page and what its right pane shows are returned."""
    result = ground_motion(before, options)
    labels, shown = ["input", "grounded"], "footfall's grounding"
    if after is None and own and result.input_travel_m > OWN_TRAVEL_M:
        from .pipeline import strip_bytes
        from .bvh import parse_bvh

        after, before = before, parse_bvh(strip_bytes(before), path=before.path)
        labels, shown = ["in place", "the file's own translation"], "the file's own translation"
    elif after is None:
        after = result.motion
    else:
        shown = Path(after.path).name if after.path else "the given file"
    data = viewer_data(before, after, result)
    data["labels"] = labels
    html = render_html(data)
    return (html, shown) if own else html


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
 #help{padding:4px 12px 8px;color:#555;font-size:12px}
 .legend span{display:inline-block;width:10px;height:10px;margin:0 4px 0 10px;vertical-align:middle}
</style></head>
<body>
<header><b>footfall</b> &mdash; __TITLE__ <span class="legend"><span style="background:#607d8b"></span>input
<span style="background:#1565c0"></span>grounded <span style="background:#ef6c00"></span>planted contact
<span style="background:#ffcdd2"></span>flight <span style="background:#ce93d8"></span>hanging from the hands
<span style="background:#80cbc4"></span>seated
<span style="background:rgba(21,101,192,0.5);border-radius:50%"></span>footprint
<span style="background:rgba(141,110,99,0.4);border:1px solid #8d6e63"></span>raised foothold</span></header>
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
 <button id="reset">Reset view</button>
</div>
<div style="padding:0 12px"><canvas id="timeline" title="click or drag to seek"></canvas></div>
<div id="help">Space play/pause &middot; &larr; &rarr; step a frame &middot; drag: orbit &middot; right-drag or
Shift-drag: pan &middot; wheel: zoom &middot; R reset view &middot; F camera follows &middot; O overlay &middot;
click the timeline to seek &middot; footprints: where each planted foot stood</div>
<script>
"use strict";
const D = __DATA__;
const N = D.frames.length;
const VIEW = {yaw: 0.6, pitch: 0.35, zoom: 1, panX: 0, panY: 0};
const state = Object.assign({frame: 0, playing: false, speed: 1, follow: true, layout: "side", last: null, acc: 0}, VIEW);
const $ = id => document.getElementById(id);
const slider = $("slider");
slider.max = N - 1;
const NEAR = -2.0;  // depth (m, towards the camera) past which nothing is drawn: the camera sits at -4.5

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
  const persp = 4.5 / (4.5 + Math.max(depth, NEAR));
  return [w / 2 + state.panX + xr * scale * persp, h * 0.5 + state.panY - yr * scale * persp, depth];
}

function segment(ctx, a, b, target, w, h, scale) {  // a line in the world, the part in front of the camera
  const p = project(a, target, w, h, scale), q = project(b, target, w, h, scale);
  if (p[2] <= NEAR || q[2] <= NEAR) return;
  ctx.moveTo(p[0], p[1]); ctx.lineTo(q[0], q[1]);
}

function drawFigure(ctx, pts, colour, target, w, h, scale, f, marks) {
  ctx.strokeStyle = colour; ctx.lineWidth = 2.5; ctx.lineCap = "round";
  ctx.beginPath();
  D.parents.forEach((p, i) => { if (p >= 0) segment(ctx, pts[p], pts[i], target, w, h, scale); });
  ctx.stroke();
  const c = project(pts[D.carrier], target, w, h, scale);
  ctx.fillStyle = colour; ctx.beginPath(); ctx.arc(c[0], c[1], 4, 0, 7); ctx.fill();
  if (!marks) return;
  ctx.lineWidth = 1.5; ctx.setLineDash([3, 3]); ctx.beginPath();
  D.virtual.forEach(k => segment(ctx, pts[D.contact_joints[k]], D.contacts[f][k], target, w, h, scale));  // toe-less toes
  ctx.stroke(); ctx.setLineDash([]);
  D.contact_joints.forEach((j, k) => {
    if (!D.planted[f][k]) return;
    const q = project(D.contacts[f][k], target, w, h, scale);
    ctx.fillStyle = "#ef6c00"; ctx.beginPath(); ctx.arc(q[0], q[1], 5, 0, 7); ctx.fill();
  });
}

function drawFloor(ctx, target, w, h, scale, level) {
  ctx.strokeStyle = "#d0d7de"; ctx.lineWidth = 1;
  const step = 0.5, reach = 5, pieces = 20;
  const gx = Math.round(target[0] / step) * step, gz = Math.round(target[2] / step) * step;
  ctx.beginPath();
  for (let i = -reach; i <= reach; i += step) {
    for (let s = 0; s < pieces; s++) {  // in pieces, so a line reaching behind the camera stops before it
      const u = -reach + 2 * reach * s / pieces, v = -reach + 2 * reach * (s + 1) / pieces;
      segment(ctx, [gx + i, level, gz + u], [gx + i, level, gz + v], target, w, h, scale);
      segment(ctx, [gx + u, level, gz + i], [gx + v, level, gz + i], target, w, h, scale);
    }
  }
  ctx.stroke();
}

function drawTrail(ctx, frames, level, f, target, w, h, scale, colour) {  // the carrier's path on the floor
  ctx.strokeStyle = colour; ctx.lineWidth = 1.5; ctx.globalAlpha = 0.55; ctx.beginPath();
  for (let i = 1; i <= f; i++) {
    const a = frames[i - 1][D.carrier], b = frames[i][D.carrier];
    segment(ctx, [a[0], level, a[2]], [b[0], level, b[2]], target, w, h, scale);
  }
  ctx.stroke(); ctx.globalAlpha = 1;
}

function drawFootprints(ctx, f, target, w, h, scale) {
  for (const [x, y, z, first, foot] of D.footprints) {
    if (first > f) continue;
    const p = project([x, y, z], target, w, h, scale);
    if (p[2] <= NEAR) continue;
    ctx.fillStyle = foot % 2 ? "rgba(239,108,0,0.55)" : "rgba(21,101,192,0.5)";
    ctx.beginPath(); ctx.ellipse(p[0], p[1], 9, 4, 0, 0, 7); ctx.fill();
  }
  for (const [x, y, z, a] of D.footholds) {  // terrain: a block under the foot, at its height
    if (a > f || y <= 0) continue;
    ctx.strokeStyle = "#8d6e63"; ctx.fillStyle = "rgba(141,110,99,0.25)"; ctx.beginPath();
    const corners = [[-0.15, -0.12], [0.15, -0.12], [0.15, 0.12], [-0.15, 0.12]].map(([u, v]) => project([x + u, y, z + v], target, w, h, scale));
    corners.forEach((c, i) => i ? ctx.lineTo(c[0], c[1]) : ctx.moveTo(c[0], c[1]));
    ctx.closePath(); ctx.fill(); ctx.stroke();
    ctx.beginPath(); segment(ctx, [x, y, z], [x, 0, z], target, w, h, scale); ctx.stroke();
  }
}

function drawView(canvas, which, f) {
  const ctx = canvas.getContext("2d");
  const rect = canvas.getBoundingClientRect();
  const w = canvas.width = Math.max(50, Math.round(rect.width)), h = canvas.height = Math.max(50, Math.round(rect.height));
  ctx.fillStyle = which !== "before" && D.airborne[f] ? "#fff0f0" : "#ffffff"; ctx.fillRect(0, 0, w, h);
  const main = which === "before" ? D.before : D.after;
  const anchor = main[f][D.carrier];
  let low = 1e9, high = -1e9;
  for (const p of main[f]) { low = Math.min(low, p[1]); high = Math.max(high, p[1]); }
  const middle = (low + high) / 2;  // the figure's own middle: an input without translation hangs at the origin
  let scale = h / 2.6;
  if (!state.follow) {  // the whole scene in view
    const extent = Math.max(sceneBox[1][0] - sceneBox[0][0], sceneBox[1][2] - sceneBox[0][2], 1);
    scale = Math.min(scale, 0.8 * w / extent);
  }
  scale *= state.zoom;
  const target = state.follow ? [anchor[0], middle, anchor[2]] : [sceneCentre[0], middle, sceneCentre[2]];
  const level = which === "before" ? D.floor_before : 0;
  drawFloor(ctx, target, w, h, scale, level);
  if (which === "before") {
    drawTrail(ctx, D.before, level, f, target, w, h, scale, "#607d8b");
    drawFigure(ctx, D.before[f], "#607d8b", target, w, h, scale, f, false);
    return;
  }
  drawFootprints(ctx, f, target, w, h, scale);
  drawTrail(ctx, D.after, 0, f, target, w, h, scale, "#1565c0");
  if (which === "overlay") drawFigure(ctx, D.before[f], "#90a4ae", target, w, h, scale, f, false);
  drawFigure(ctx, D.after[f], "#1565c0", target, w, h, scale, f, true);
}

function drawTimeline() {
  const c = $("timeline"), ctx = c.getContext("2d");
  const w = c.width = Math.round(c.getBoundingClientRect().width), h = c.height = 14;
  ctx.fillStyle = "#e0e0e0"; ctx.fillRect(0, 0, w, h);
  ctx.fillStyle = "#ef9a9a";
  for (let i = 0; i < N; i++) if (D.airborne[i]) ctx.fillRect(i / N * w, 0, Math.max(1, w / N), h);
  ctx.fillStyle = "#ce93d8";
  for (let i = 0; i < N; i++) if (D.hanging[i]) ctx.fillRect(i / N * w, 0, Math.max(1, w / N), h / 2);
  ctx.fillStyle = "#80cbc4";
  for (let i = 0; i < N; i++) if (D.seated[i]) ctx.fillRect(i / N * w, 0, Math.max(1, w / N), h / 2);
  ctx.fillStyle = "#263238"; ctx.fillRect(state.frame / Math.max(1, N - 1) * (w - 2), 0, 2, h);
}

function layout() {  // the views fill the window above the controls
  const used = document.querySelector("header").offsetHeight + $("controls").offsetHeight + $("timeline").offsetHeight
             + $("help").offsetHeight + 24;
  $("views").style.height = Math.max(200, window.innerHeight - used) + "px";
}

function draw() {
  const f = state.frame;
  const side = state.layout === "side";
  $("viewA").style.display = side ? "" : "none";
  const labels = D.labels || ["input", "grounded"];
  document.querySelector("#viewA .label").textContent = labels[0];
  $("labelB").textContent = side ? labels[1] : `overlay: ${labels[0]} (grey), ${labels[1]} (blue)`;
  if (side) drawView($("canvasA"), "before", f);
  drawView($("canvasB"), side ? "after" : "overlay", f);
  $("airA").style.display = "none";  // the input has no flights of its own: footfall found them
  $("airB").style.display = D.airborne[f] ? "block" : "none";
  const t = D.frames[f] / (D.fps * D.stride);
  $("counter").textContent = `frame ${D.frames[f]} / ${D.frames[N - 1]}  ·  ${t.toFixed(2)} s`;
  slider.value = f;
  $("follow").checked = state.follow;
  $("layout").value = state.layout;
  drawTimeline();
  window.footfallViewer = {frame: D.frames[f], index: f, frames: N, playing: state.playing, zoom: state.zoom,
                           pan: [state.panX, state.panY], yaw: state.yaw, pitch: state.pitch, follow: state.follow,
                           layout: state.layout, viewHeight: $("views").offsetHeight};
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
function resetView() { Object.assign(state, VIEW); draw(); }
function seek(e) {
  const r = $("timeline").getBoundingClientRect();
  state.frame = Math.max(0, Math.min(N - 1, Math.round((e.clientX - r.left) / r.width * (N - 1)))); draw();
}
$("play").onclick = () => setPlaying(!state.playing);
$("reset").onclick = resetView;
slider.oninput = () => { state.frame = +slider.value; draw(); };
$("speed").onchange = e => { state.speed = +e.target.value; };
$("layout").onchange = e => { state.layout = e.target.value; draw(); };
$("follow").onchange = e => { state.follow = e.target.checked; draw(); };
let seeking = false;
$("timeline").addEventListener("pointerdown", e => { seeking = true; seek(e); });
document.addEventListener("keydown", e => {
  if (e.target.tagName === "SELECT") return;
  if (e.key === " ") { e.preventDefault(); setPlaying(!state.playing); }
  if (e.key === "ArrowRight") { state.frame = Math.min(N - 1, state.frame + 1); draw(); }
  if (e.key === "ArrowLeft") { state.frame = Math.max(0, state.frame - 1); draw(); }
  if (e.key === "r" || e.key === "R") resetView();
  if (e.key === "f" || e.key === "F") { state.follow = !state.follow; draw(); }
  if (e.key === "o" || e.key === "O") { state.layout = state.layout === "side" ? "overlay" : "side"; draw(); }
});
let drag = null;
for (const id of ["canvasA", "canvasB"]) {
  const canvas = $(id);
  canvas.addEventListener("contextmenu", e => e.preventDefault());
  canvas.addEventListener("pointerdown", e => {
    drag = {x: e.clientX, y: e.clientY, pan: e.button === 2 || e.shiftKey, yaw: state.yaw, pitch: state.pitch,
            panX: state.panX, panY: state.panY};
  });
  canvas.addEventListener("wheel", e => {
    e.preventDefault();
    state.zoom = Math.max(0.1, Math.min(20, state.zoom * Math.exp(-e.deltaY * 0.0015))); draw();
  }, {passive: false});
}
window.addEventListener("pointermove", e => {
  if (seeking) { seek(e); return; }
  if (!drag) return;
  if (drag.pan) { state.panX = drag.panX + e.clientX - drag.x; state.panY = drag.panY + e.clientY - drag.y; }
  else {
    state.yaw = drag.yaw + (e.clientX - drag.x) * 0.01;
    state.pitch = Math.max(-0.2, Math.min(1.4, drag.pitch + (e.clientY - drag.y) * 0.01));
  }
  draw();
});
window.addEventListener("pointerup", () => { drag = null; seeking = false; });
window.addEventListener("resize", () => { layout(); draw(); });
layout();
const start = new URLSearchParams(location.hash.slice(1)).get("frame");
if (start) state.frame = Math.max(0, Math.min(N - 1, +start));
draw();
</script>
</body></html>
"""
