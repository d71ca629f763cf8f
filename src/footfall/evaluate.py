"""Score reconstructed trajectories against real captures that have true translation.

Canonical frame (metres, seconds, +Y up). Each ground-truth file is stripped of its
carrier's translation, grounded by each method, and compared with the original.
The first motion frame (after a reference pose) is aligned horizontally, not vertically.
"""

from __future__ import annotations

import csv
import time
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from . import bvh
from .body import choose_carrier, feet_by_name, infer_body, leg_root
from .bvh import POSITION_CHANNELS
from .grounding import mask_runs
from .kinematics import forward_kinematics
from .pipeline import Options, body_relative_points, ground_motion, strip_bytes

CLASSES = ("walk", "run", "jump", "dance", "other")
CONTACT_HEIGHT = 0.03  # m above the capture's floor: a point this low ...
CONTACT_SPEED = 0.5  # m/s ... and this slow is in true contact
PENETRATION_DEPTH = 0.02  # m below the floor
PLANTED_SPEED = 0.1  # m/s over PLANTED_SECONDS: a point this still in the truth is planted
PLANTED_SECONDS = 0.1  # speeds over ~0.1 s: capture jitter (~1 mm a frame) is not sliding
FLOOR_TILT_MAX = 0.03  # rise per metre: a capture's floor can read this tilted (CMU's walks: ~2 %, 5 cm over 3 m)
FLOOR_WINDOW_SECONDS = 0.25  # the floor is fitted to the lowest point of each such window (half a step)
FLOOR_SLOPE_PRIOR = 0.1  # m: the slope pulled towards level, as if each window also stood this far to either side
TRAVEL_MIN = 0.01  # m: a truth whose carrier travels less than this has no path to score against
REACH_MIN = 0.05  # m: a true flight travelling this far horizontally has a reach to score (a vertical jump's drifts less)
TRUTH_SPEED_MAX = 15.0  # m/s: a truth whose carrier moves faster (a sprinter's top speed is ~12.4 m/s) is corrupt


class Unscorable(ValueError):
    """A file eval cannot score: its translation does not travel (an in-place clip) or is no
    body's motion (a corrupt root)."""


@dataclass(frozen=True)
class Truth:
    translation: np.ndarray  # (frames, 3) world translation, canonical
    points: np.ndarray  # (frames, points, 3) body-relative foot points, canonical
    carrier: np.ndarray  # (frames, 3) body-relative carrier position, canonical
    first: int
    frame_time: float
    floor: float  # the capture's floor level under the lowest points, metres (at the horizontal origin)
    flights: list[tuple[int, int]]
    hips: np.ndarray  # (frames, 3) body-relative position of the joint where the legs meet, canonical
    hips_name: str
    floor_slope: tuple[float, float] = (0.0, 0.0)  # the floor's rise per metre of x and of z (FLOOR_TILT_MAX)
    carrier_parent_rotation: np.ndarray | None = None  # (frames, 3, 3): the carrier's parent's world rotation
    canonical: np.ndarray | None = None  # (3, 3) file axes -> the truth's canonical frame, metres
    joints: np.ndarray | None = None  # (frames, joints, 3) every joint (and End Site), body-relative, canonical

    def canonical_translation(self, local: np.ndarray) -> np.ndarray:
        """(frames, 3) the truth's canonical world translation of the carrier's position channels
        ``local`` (file units): how a grounded file's values read in the truth's frame."""
        return np.einsum("fij,fj->fi", self.carrier_parent_rotation, local) @ self.canonical.T

    def floor_under(self, world: np.ndarray) -> np.ndarray:
        """The capture's floor height under world positions (..., 3)."""
        return self.floor + _rise(world, self.floor_slope)


def classify(name: str) -> str:
    lowered = name.lower()
    for word, label in (("jump", "jump"), ("run", "run"), ("jog", "run"), ("dance", "dance"),
                        ("walk", "walk")):
        if word in lowered:
            return label
    return "other"


def read_manifest(path: Path) -> dict[str, dict]:
    """manifest.csv rows by file name (class, flight frame ranges), when a folder has one. A row's
    flights are known where it lists them, or says the take is not airborne (``airborne``: no),
    none then; else None, and the truth's are detected (truth_from)."""
    rows = {}
    with open(path, newline="") as handle:
        for row in csv.DictReader(handle):
            flights = []
            for part in filter(None, (row.get("flight_frames") or "").split(";")):
                a, b = part.split("-")
                flights.append((int(a), int(b)))
            if not flights and (row.get("airborne") or "").strip().lower() not in ("no", "false", "0"):
                flights = None
            kind = (row.get("motion_type") or "").lower()
            label = "other" if kind.startswith("odd") else classify(kind or row["file"])
            rows[row["file"]] = {"class": label, "flights": flights}
    return rows


def truth_from(motion: bvh.Motion, options: Options, flights=None) -> tuple[Truth, object]:
    carrier = int(choose_carrier(motion.skeleton, motion.values, options.joint).value)
    pose = forward_kinematics(motion, carrier)
    body = infer_body(motion, joint=options.joint, up=options.up, units=options.units, pose=pose)
    spec = motion.skeleton.joints[carrier]
    local = np.zeros((motion.n_frames, 3))
    for axis, name in enumerate(POSITION_CHANNELS):
        column = spec.channel_column(name)
        local[:, axis] = motion.values[:, column] if column is not None else spec.offset[axis]
    world_file = np.einsum("fij,fj->fi", pose.carrier_parent_rotation, local)
    canonical = body.canonical
    translation = world_file @ canonical.T
    points = body_relative_points(motion, body, pose)[0]
    first = body.motion_start
    frame_time = 1.0 / options.fps if options.fps else motion.frame_time
    world = (points + translation[:, None, :])[first:]
    lowest_point = world[np.arange(len(world)), world[..., 1].argmin(axis=1)]
    floor, slope = fit_floor(lowest_point, frame_time)
    lowest = lowest_point[:, 1] - _rise(lowest_point, slope)
    if flights is None:  # detect: the lowest foot point well above the floor for >= 3 frames
        up = np.zeros(motion.n_frames, bool)
        up[first:] = lowest > floor + CONTACT_HEIGHT
        flights = [(a, b) for a, b in mask_runs(up) if b - a >= 3]
    carrier_position = pose.at(carrier) @ canonical.T
    hips = leg_root(motion.skeleton, carrier, feet_by_name(motion.skeleton, carrier))
    return Truth(translation, points, carrier_position, first, frame_time, floor, list(flights),
                 pose.at(hips) @ canonical.T, motion.skeleton.joints[hips].name, slope,
                 pose.carrier_parent_rotation, canonical, pose.positions @ canonical.T), body


def fit_floor(lowest_point: np.ndarray, frame_time: float) -> tuple[float, tuple[float, float]]:
    """The capture's floor under (frames, 3) world positions of the lowest point: a plane through
    the lowest point of each FLOOR_WINDOW_SECONDS (robust least squares, the slope pulled towards
    level as by a FLOOR_SLOPE_PRIOR spread), kept when it rises less than FLOOR_TILT_MAX (a climb's
    or a platform's minima tilt it more), else level; level too for takes under six windows. The
    level is the 5th percentile of the lowest point's height above the plane.
    Returns (level at x = z = 0, slopes)."""
    slope = (0.0, 0.0)
    window = max(1, int(round(FLOOR_WINDOW_SECONDS / frame_time)))
    starts = np.arange(0, len(lowest_point) - window + 1, window)
    if len(starts) >= 6:
        minima = lowest_point[[s + int(np.argmin(lowest_point[s:s + window, 1])) for s in starts]]
        centre = minima[:, [0, 2]].mean(axis=0)
        design = np.column_stack([minima[:, 0] - centre[0], minima[:, 2] - centre[1], np.ones(len(minima))])
        prior = np.sqrt(2.0 * len(minima)) * FLOOR_SLOPE_PRIOR
        keep = np.ones(len(minima), bool)
        for _ in range(4):  # refit without the minima far off the plane (a climb's, a step's)
            rows = np.vstack([design[keep], [[prior, 0, 0], [0, prior, 0]]])
            coef = np.linalg.lstsq(rows, np.concatenate([minima[keep, 1], [0.0, 0.0]]), rcond=None)[0]
            residual = minima[:, 1] - design @ coef
            spread = 1.4826 * np.median(np.abs(residual[keep] - np.median(residual[keep])))
            keep = np.abs(residual - np.median(residual[keep])) <= 3.0 * spread + 0.005
        if np.hypot(coef[0], coef[1]) <= FLOOR_TILT_MAX:
            slope = (float(coef[0]), float(coef[1]))
    return float(np.percentile(lowest_point[:, 1] - _rise(lowest_point, slope), 5)), slope


def _rise(world: np.ndarray, slope: tuple[float, float]) -> np.ndarray:
    """How far a floor of ``slope`` (rise per metre of x and of z) stands above its level at the
    horizontal origin, under world positions (..., 3)."""
    return world[..., 0] * slope[0] + world[..., 2] * slope[1]


def oracle_translation(truth: Truth) -> np.ndarray:
    """Pinning with perfect contact knowledge: each frame pins the foot point that truly moves
    least (toe tip, toe, foot joint); the height is the true height. Needs the ground truth."""
    world = truth.points + truth.translation[:, None, :]
    world_step = np.linalg.norm(np.diff(world[..., [0, 2]], axis=0), axis=2)  # (F-1, K)
    pinned = np.argmin(world_step, axis=1)
    rows = np.arange(len(pinned))
    delta = truth.points[1:, :, [0, 2]][rows, pinned] - truth.points[:-1, :, [0, 2]][rows, pinned]
    step = -delta
    step[: truth.first] = 0
    out = truth.translation.copy()
    out[:, [0, 2]] = 0
    out[1:, [0, 2]] = np.cumsum(step, axis=0)
    return out


def score(truth: Truth, translation: np.ndarray, seconds: float) -> dict:
    """Every metric for one reconstruction (see README "Accuracy" for the definitions)."""
    f = truth.first
    gt, rec = truth.translation[f:], translation[f:].copy()
    rec[:, [0, 2]] += gt[0, [0, 2]] - rec[0, [0, 2]]
    horizontal_error = np.linalg.norm(rec[:, [0, 2]] - gt[:, [0, 2]], axis=1)
    path = _path_length(gt)
    net = float(np.linalg.norm(gt[-1, [0, 2]] - gt[0, [0, 2]]))
    vertical_error = rec[:, 1] - gt[:, 1]
    out = {
        "frames": int(len(gt)),
        "path_m": path,
        "rec_path_m": _path_length(rec),
        "h_rmse_m": float(np.sqrt(np.mean(horizontal_error ** 2))),
        "final_h_err_m": float(horizontal_error[-1]),
        "drift_pct": float(100.0 * horizontal_error[-1] / path) if path > 0 else float("nan"),
        # the final error over the net displacement: a loop cycle's stride error
        "net_err_pct": float(100.0 * horizontal_error[-1] / net) if net > 0 else float("nan"),
        "v_rmse_m": float(np.sqrt(np.mean(vertical_error ** 2))),
        "seconds": float(seconds),
    }
    # the capture's own floor: its lowest foot point stands some cm above its zero (shoes, the
    # joint centres inside the foot, calibration), which no grounding can know; the floor offset
    # is the median height difference over the truth's contact frames, and the "aligned" metrics
    # remove it, leaving what the grounding itself gets wrong
    world_truth = truth.points[f:] + gt[:, None, :]
    standing = (world_truth[..., 1] - truth.floor_under(world_truth)).min(axis=1) < CONTACT_HEIGHT
    offset = float(np.median(vertical_error[standing])) if standing.any() else 0.0
    out["floor_offset_m"] = offset
    out["v_rmse_aligned_m"] = float(np.sqrt(np.mean((vertical_error - offset) ** 2)))
    flight_frames = np.zeros(len(truth.translation), bool)
    apex_errors, apex_aligned = [], []
    height_gt = truth.translation[:, 1] + truth.carrier[:, 1]
    height_rec = translation[:, 1] + truth.carrier[:, 1]
    for a, b in truth.flights:
        a, b = max(a, 0), min(b, len(truth.translation))
        if b <= a:  # an empty range (a one-frame flight decimated away, or past the clip's end)
            continue
        flight_frames[a:b] = True
        apex_errors.append(abs(height_rec[a:b].max() - height_gt[a:b].max()))
        apex_aligned.append(abs(height_rec[a:b].max() - offset - height_gt[a:b].max()))
    out["flight_reaches"] = _flight_reaches(truth, translation)
    if flight_frames.any():
        error = height_rec[flight_frames] - height_gt[flight_frames]
        out["flight_v_rmse_m"] = float(np.sqrt(np.mean(error ** 2)))
        out["flight_v_rmse_aligned_m"] = float(np.sqrt(np.mean((error - offset) ** 2)))
        out["apex_err_m"] = float(np.mean(apex_errors))
        out["apex_err_aligned_m"] = float(np.mean(apex_aligned))
    else:
        out["flight_v_rmse_m"] = out["apex_err_m"] = None
        out["flight_v_rmse_aligned_m"] = out["apex_err_aligned_m"] = None
    world_gt = truth.points[f:] + gt[:, None, :]
    world_rec = truth.points[f:] + rec[:, None, :]
    # skating: the per-frame speeds are mostly jitter at 120 fps (they fall with the frame rate)
    # and count a rolling foot; "planted" takes speeds over ~0.1 s where the truth's point is still
    planted_lag = max(1, int(round(PLANTED_SECONDS / truth.frame_time)))
    for key, lag, still in (("skate", 1, CONTACT_SPEED), ("skate_planted", planted_lag, PLANTED_SPEED)):
        speed_gt = _horizontal_speeds(world_gt, lag, truth.frame_time)
        speed_rec = _horizontal_speeds(world_rec, lag, truth.frame_time)
        above = world_gt[..., 1] - truth.floor_under(world_gt)
        low = np.maximum(above[lag:], above[:-lag]) < CONTACT_HEIGHT
        chosen = low & (speed_gt < still)
        out[f"{key}_mps"] = float(speed_rec[chosen].mean()) if chosen.any() else None
        out[f"{key}_truth_mps"] = float(speed_gt[chosen].mean()) if chosen.any() else None
    out["penetration_frac"] = float(np.mean((world_rec[..., 1] < -PENETRATION_DEPTH).any(axis=1)))
    if truth.joints is not None:  # any joint of the body (knees, hands, hips, head) under footfall's floor
        lowest = (truth.joints[f:, :, 1] + rec[:, None, 1]).min(axis=1)
        out["below_floor_frames"] = int(np.sum(lowest < -PENETRATION_DEPTH))
    return out


def _flight_reaches(truth: Truth, translation: np.ndarray) -> list[float]:
    """Per true flight [a, b) of 3 frames or more that travels REACH_MIN or more: the horizontal
    distance the reconstruction travels over it along the truth's direction, over the truth's
    (1: right; 0.85: the flight 15 % short). The body-relative pose is the same in both, so the
    carrier's displacement is the centre of mass's."""
    out = []
    for a, b in truth.flights:
        a, b = max(a, truth.first), min(b, len(translation) - 1)
        if b - a < 3:
            continue
        true_step = truth.translation[b, [0, 2]] - truth.translation[a, [0, 2]]
        distance = float(np.linalg.norm(true_step))
        if distance >= REACH_MIN:
            out.append(float((translation[b, [0, 2]] - translation[a, [0, 2]]) @ true_step) / distance ** 2)
    return out


def _path_length(translation: np.ndarray) -> float:
    """Metres travelled horizontally by a (frames, 3) canonical translation."""
    return float(np.linalg.norm(np.diff(translation[:, [0, 2]], axis=0), axis=1).sum())


def _horizontal_speeds(world: np.ndarray, lag: int, frame_time: float) -> np.ndarray:
    """(frames - lag, points) horizontal speed of each point over ``lag`` frames, m/s."""
    return np.linalg.norm(world[lag:, :, [0, 2]] - world[:-lag, :, [0, 2]], axis=2) / (lag * frame_time)


def _check_plausible(truth: Truth, carrier: str) -> None:
    """A truth no body can move (its carrier faster than TRUTH_SPEED_MAX between two frames: a
    corrupt root, jumping 1,460 m in a frame and back) is not scored: its path would make any
    reconstruction's drift look small."""
    steps = np.linalg.norm(np.diff(truth.translation[truth.first:], axis=0), axis=1)
    speeds = steps / truth.frame_time
    if len(speeds) and speeds.max() > TRUTH_SPEED_MAX:
        wild = np.flatnonzero(speeds > TRUTH_SPEED_MAX) + truth.first
        raise Unscorable(f"its true translation is no body's motion: the carrier {carrier} moves {steps.max():.3g} m "
                         f"in a frame ({speeds.max():.3g} m/s) in {len(wild)} frames from frame {wild[0]}; left out of "
                         "the scores")


def evaluate_file(path: Path, methods: list[str], options: Options, info: dict | None = None) -> dict:
    return evaluate_motion(bvh.load(path), methods, options, info, name=Path(path).name)


def evaluate_motion(motion: bvh.Motion, methods: list[str], options: Options, info: dict | None = None,
                    name: str = "", truth_options: Options | None = None) -> dict:
    """Every method's scores on one capture with its true translation. ``truth_options`` read the
    truth (its units, up axis) when they are known and the grounding is to infer them (a file
    turned or scaled on purpose); the grounded file is then scored in the truth's frame, so a
    wrong guess of units or axes costs what it costs the user."""
    truth, body = truth_from(motion, truth_options or options, flights=(info or {}).get("flights"))
    carrier = motion.skeleton.joints[body.carrier.value].name
    _check_plausible(truth, carrier)
    travel = _path_length(truth.translation[truth.first:])
    if travel < TRAVEL_MIN:
        raise Unscorable(f"the carrier {carrier} travels {100 * travel:.1f} cm: an in-place clip has no true "
                         "path to score against (eval wants captures with their real translation; "
                         "ground this one with footfall ground)")
    # the stripped file is grounded through the joint the truth came from: once a moving ROOT
    # above the hips is zeroed, inference would pick the hips below it (a static ROOT's child)
    options = replace(options, joint=carrier)
    stripped = bvh.parse_bvh(strip_bytes(motion, joint=options.joint), path=motion.path)
    row = {"file": name or Path(motion.path or "clip").name, "class": (info or {}).get("class") or classify(name),
           "frames": motion.n_frames, "flights_true": [list(f) for f in truth.flights],
           "units": body.unit_name, "up": body.up.value, "methods": {}}
    for method in methods:
        started = time.perf_counter()
        if method == "oracle":
            translation = oracle_translation(truth)
            found: list = []
        else:
            result = ground_motion(stripped, replace(options, method=method))
            translation = truth.canonical_translation(result.translation)
            found = [list(f) for f in result.grounding.flights]
            row.setdefault("inferred", {})[method] = {"units": result.body.unit_name, "up": result.body.up.value,
                                                      "metres_per_unit": float(result.body.units.value),
                                                      "smoothed": result.grounding.smoothed_how}
        seconds = time.perf_counter() - started
        scores = score(truth, translation, seconds)
        scores["flights_found"] = len(found)
        row["methods"][method] = scores
    return row


def collect(paths: list[str]) -> list[Path]:
    files = []
    for item in paths:
        p = Path(item)
        if p.is_dir():
            files.extend(sorted(q for q in p.rglob("*") if q.suffix.lower() == ".bvh"))
        elif p.exists():
            files.append(p)
        else:
            raise FileNotFoundError(f"{item}: no such file or folder")
    return files


def manifest_for(files: list[Path], classes_csv: str | None = None) -> dict[str, dict]:
    info: dict[str, dict] = {}
    for folder in sorted({f.parent for f in files}):
        if (folder / "manifest.csv").exists():
            info.update(read_manifest(folder / "manifest.csv"))
    if classes_csv:
        with open(classes_csv, newline="") as handle:
            for row in csv.reader(handle):
                if len(row) >= 2 and row[1] in CLASSES:
                    info.setdefault(row[0], {})["class"] = row[1]
    return info


SUMMARY_METRICS = [("drift_pct", "drift %", 1), ("h_rmse_m", "h RMSE m", 3), ("final_h_err_m", "final err m", 3),
                   ("v_rmse_m", "v RMSE m", 3), ("flight_v_rmse_m", "flight v RMSE m", 3),
                   ("apex_err_m", "apex err m", 3), ("floor_offset_m", "floor offset m", 3),
                   ("flight_v_rmse_aligned_m", "flight v RMSE, floor-aligned m", 3),
                   ("apex_err_aligned_m", "apex err, floor-aligned m", 3), ("skate_mps", "skate m/s", 3),
                   ("skate_truth_mps", "skate, truth m/s", 3), ("skate_planted_mps", "skate, planted m/s", 3),
                   ("skate_planted_truth_mps", "skate, planted, truth m/s", 3), ("penetration_frac", "penetration", 3),
                   ("seconds", "s per clip", 3)]


def summarise(rows: list[dict], methods: list[str]) -> dict:
    """Median of each metric per motion class and method."""
    out: dict = {}
    for label in CLASSES + ("all",):
        members = [r for r in rows if label == "all" or r["class"] == label]
        if not members:
            continue
        out[label] = {"clips": len(members)}
        for method in methods:
            metrics = {}
            for key, _, _ in SUMMARY_METRICS:
                values = [r["methods"][method][key] for r in members
                          if r["methods"][method].get(key) is not None and np.isfinite(r["methods"][method][key])]
                metrics[key] = float(np.median(values)) if values else None
            out[label][method] = metrics
    return out


def _fmt(value, digits: int) -> str:
    return "-" if value is None else f"{value:.{digits}f}"


def markdown_tables(rows: list[dict], summary: dict, methods: list[str]) -> str:
    lines = ["| class (clips) | method | " + " | ".join(title for _, title, _ in SUMMARY_METRICS) + " |",
             "|---|---|" + "---|" * len(SUMMARY_METRICS)]
    for label, block in summary.items():
        for method in methods:
            m = block[method]
            cells = [_fmt(m[key], d) for key, _, d in SUMMARY_METRICS]
            lines.append(f"| {label} ({block['clips']}) | {method} | " + " | ".join(cells) + " |")
    lines += ["", "Per clip (drift % / vertical RMSE m; path length m true -> reconstructed by footfall; "
                  "footfall's runtime):", "",
              "| clip | class | path m | " + " | ".join(methods) + " | s |",
              "|---|---|---|" + "---|" * len(methods) + "---|"]
    for r in rows:
        main = r["methods"].get("footfall") or r["methods"][methods[0]]
        cells = [f"{r['methods'][m]['drift_pct']:.1f} / {r['methods'][m]['v_rmse_m']:.3f}" for m in methods]
        lines.append(f"| {r['file'].removesuffix('.bvh')} | {r['class']} | {main['path_m']:.2f} -> "
                     f"{main['rec_path_m']:.2f} | " + " | ".join(cells) + f" | {main['seconds']:.3f} |")
    return "\n".join(lines)
