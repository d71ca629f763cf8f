"""A one-page picture of a grounding: the path from above, the hips' height with contact
and flight phases, and a timeline per contact point. Metres and seconds, +Y up.

Needs matplotlib (pip install 'footfall[plot]').
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from . import bvh
from .evaluate import truth_from
from .grounding import mask_runs
from .pipeline import Options, ground_motion


OWN_TRAVEL_M = 0.1  # a file whose carrier travels this far has a translation of its own to show


def _path_panel(top, world: np.ndarray, truth: np.ndarray | None, grounding, first: int, label: str) -> None:
    """The path from above: flights, grips and seats marked, terrain footholds as squares where they stand."""
    top.plot(world[first:, 0], world[first:, 2], color="#1565c0", lw=2, label=label)
    if truth is not None:
        top.plot(truth[first:, 0], truth[first:, 2], color="#2e7d32", lw=1.5, ls="--", label="truth")
    for a, b in grounding.flights:
        top.plot(world[a:b, 0], world[a:b, 2], color="#c62828", lw=3, solid_capstyle="round")
    top.plot([], [], color="#c62828", lw=3, label="flight")
    for a, b in grounding.grips:
        top.plot(world[a:b, 0], world[a:b, 2], color="#6a1b9a", lw=3, solid_capstyle="round")
    if grounding.grips:
        top.plot([], [], color="#6a1b9a", lw=3, label="hanging from the hands")
    for a, b in grounding.seats:
        top.plot(world[a:b, 0], world[a:b, 2], color="#00838f", lw=3, solid_capstyle="round")
    if grounding.seats:
        top.plot([], [], color="#00838f", lw=3, label="seated")
    raised = [h for h in grounding.footholds if h.height > 0]
    if raised:
        top.scatter([h.position[0] for h in raised], [h.position[1] for h in raised], marker="s", s=60,
                    c=[h.height for h in raised], cmap="copper_r", edgecolors="#5d4037", zorder=3,
                    label="raised foothold (darker: higher)")
    top.plot(world[first, 0], world[first, 2], "o", color="#263238", label="start")
    top.set_aspect("equal", adjustable="datalim")
    top.set_xlabel("x (m)")
    top.set_ylabel("z (m)")
    top.set_title("path seen from above")
    top.legend(loc="best", fontsize=9)
    top.grid(alpha=0.3)


def plot_files(path: str, truth_path: str | None, png: str | Path, options: Options = Options(),
               recompute: bool = False) -> str:
    """Draw ``path``'s grounding: its path and height are the file's own translation where it
    has one (a file footfall wrote), else footfall's, or footfall's with ``recompute``; the
    contacts and flights are footfall's on it. Beside the truth of ``truth_path`` (a capture with
    real translation) when given. Returns which path was drawn."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    motion = bvh.load(path)
    result = ground_motion(motion, options)
    grounding, body = result.grounding, result.body
    first = body.motion_start
    seconds = np.arange(motion.n_frames) * result.frame_time
    own = truth_from(motion, options)[0]  # body-relative carrier and hips, canonical metres
    mine = not recompute and result.input_travel_m > OWN_TRAVEL_M
    drawn = own.translation if mine else grounding.translation
    label = "the file's translation" if mine else "footfall"
    world = drawn + own.carrier
    # the height drawn is the hips' (where the legs meet): a ROOT on the floor above them carries
    # the translation but not the body's rise and fall, which the hips' own channels hold
    hips_height = drawn[:, 1] + own.hips[:, 1]
    truth = None
    if truth_path:
        reference = bvh.load(truth_path)
        if reference.n_frames != motion.n_frames:
            raise ValueError(f"{truth_path} has {reference.n_frames} frames, {path} has {motion.n_frames}")
        t, _ = truth_from(reference, options)
        truth = t.translation + t.carrier
        truth_hips_height = t.translation[:, 1] + t.hips[:, 1]
        truth[:, [0, 2]] += world[first, [0, 2]] - truth[first, [0, 2]]  # align the first motion frame

    figure = plt.figure(figsize=(12, 8.5), constrained_layout=True)
    grid = figure.add_gridspec(3, 2, height_ratios=[2.2, 1.3, 1.2])
    _path_panel(figure.add_subplot(grid[0, 0]), world, truth, grounding, first, label)

    _info_panel(figure.add_subplot(grid[0, 1]), result, world, truth, first)
    height = figure.add_subplot(grid[1, :])
    height.plot(seconds, hips_height, color="#1565c0", lw=1.5, label=f"{label}: {own.hips_name} height")
    if truth is not None:
        height.plot(seconds, truth_hips_height, color="#2e7d32", lw=1, ls="--", label="truth")
    _phases(height, grounding, seconds)
    _contact_panel(figure.add_subplot(grid[2, :], sharex=height), grounding, body, seconds)
    figure.suptitle(f"footfall: {Path(path).name}" + (f" vs {Path(truth_path).name}" if truth_path else "")
                    + (" (the file's own translation; contacts and flights footfall's)" if mine else ""))
    out = Path(png)
    out.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(out, dpi=90)
    plt.close(figure)
    return "the file's own translation" if mine else "footfall's grounding"


def _info_panel(info, result, world: np.ndarray, truth: np.ndarray | None, first: int) -> None:
    """The summary's lines (frames, units, up, carrier, flights, distance) and, beside a truth,
    the final horizontal error against its path."""
    info.axis("off")
    summary = result.summary()
    lines = [f"frames: {summary['frames']} at {summary['fps']:g} fps ({summary['duration_s']:.2f} s)",
             f"units: {summary['units']}", f"up: +{summary['up'].upper()}", f"carrier: {summary['carrier']}",
             f"flights: {len(summary['flights'])}"
             + (f"; hanging from the hands: {len(summary['grips'])} phases" if summary["grips"] else "")
             + (f"; seated: {len(summary['seats'])} phases" if summary["seats"] else ""),
             f"travelled: {summary['distance_m']:.2f} m ({summary['net_displacement_m']:.2f} m net)"]
    if truth is not None:
        error = np.linalg.norm(world[-1, [0, 2]] - truth[-1, [0, 2]])
        path_m = np.linalg.norm(np.diff(truth[first:, [0, 2]], axis=0), axis=1).sum()
        lines.append(f"final horizontal error: {error:.2f} m ({100 * error / max(path_m, 1e-9):.1f} % of "
                     f"the true {path_m:.2f} m path)")
    info.text(0.0, 1.0, "\n".join(lines), va="top", fontsize=11, family="monospace")


def _phases(height, grounding, seconds: np.ndarray) -> None:
    """Under the height curve: a foot planted, flights, grips and seats as bands, footholds as levels."""
    planted = grounding.contact.max(axis=1) > 0.5
    for a, b in mask_runs(planted & ~grounding.airborne):
        height.axvspan(seconds[a], seconds[min(b, len(seconds) - 1)], color="#ffe0b2", alpha=0.6, lw=0)
    for a, b in grounding.flights:
        height.axvspan(seconds[a], seconds[min(b, len(seconds) - 1)], color="#ef9a9a", alpha=0.7, lw=0)
    for a, b in grounding.grips:
        height.axvspan(seconds[a], seconds[min(b, len(seconds) - 1)], ymin=0.9, ymax=1.0, color="#6a1b9a",
                       alpha=0.8, lw=0)
    for a, b in grounding.seats:
        height.axvspan(seconds[a], seconds[min(b, len(seconds) - 1)], ymin=0.9, ymax=1.0, color="#00838f",
                       alpha=0.8, lw=0)
    for hold in grounding.footholds:  # terrain: each foothold's level under the height curve
        height.hlines(hold.height, seconds[hold.start], seconds[min(hold.stop, len(seconds) - 1)], color="#795548", lw=3)
    if grounding.footholds:
        height.plot([], [], color="#795548", lw=3, label="foothold level")
    height.axvspan(0, 0, color="#ffe0b2", label="a foot planted")
    height.axvspan(0, 0, color="#ef9a9a", label="flight")
    if grounding.grips:
        height.axvspan(0, 0, color="#6a1b9a", label="hanging from the hands")
    if grounding.seats:
        height.axvspan(0, 0, color="#00838f", label="seated")
    height.set_xlim(seconds[0], seconds[-1])
    height.set_ylabel("height (m)")
    height.legend(loc="upper right", fontsize=9, ncol=4)
    height.grid(alpha=0.3)


def _contact_panel(timeline, grounding, body, seconds: np.ndarray) -> None:
    """Each contact point's weight over time."""
    names = [p.name for p in body.contact_points]
    timeline.imshow(grounding.contact.T, aspect="auto", interpolation="nearest", cmap="Oranges", vmin=0, vmax=1,
                    extent=(seconds[0], seconds[-1], len(names) - 0.5, -0.5))
    timeline.set_yticks(range(len(names)), names, fontsize=8)
    timeline.set_xlabel("time (s)")
    timeline.set_title("contact weight per point (dark: planted)", fontsize=10)
