"""The generalisation suite: the shared clips as users bring them, scored against their truth.

Families (each at 120, 30 and 20 fps unless said; 20 is text-to-motion's rate): ``whole`` takes;
``cut-start`` (starting in the middle of a flight, or of a stance where there is none) and
``cut-end`` (ending in the middle of a flight), 3 s long, also resampled to 60 and 24 fps; ``loop``, one pose-matched cycle of a walk or run; ``toeless`` (the toes folded
into the foot, the End Site at the ball) and ``ankle`` (the foot ends at the ankle); the wild
forms of issue 25 at 120 fps (``y-down`` mirrored and turned, ``z-up``, ``child``, ``older-child``
and ``giant`` scales, ``five-toes``, ``quadruped``); ``jitter``, 1 degree of frame-to-frame noise on every joint
angle (a video solve's), and ``jitter-30`` at 120 fps, the same noise drawn every 4th frame and
interpolated (a 30 fps solve resampled); ``terrain``, the takes whose feet stand above the floor.
Frames 0-based; a cut keeps [start, stop); a loop [first, last], its last pose its first's.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

import variants
from footfall import bvh, evaluate
from footfall.body import UNITS_TO_M
from footfall.kinematics import forward_kinematics
from footfall.pipeline import Options

CUT_SECONDS = 3.0
RATE_STEPS = (1, 4, 6)  # every n-th frame of the 120 fps captures: 120, 30 and 20 fps
RESAMPLED_CUT_RATES = (60.0, 24.0)  # the cuts also at rates no 120 fps capture divides to (resampled)
LOOP_SECONDS = (0.5, 1.6)  # a cycle's length
LOOP_MIN_TRAVEL = 0.6  # m the truth moves over the cycle
JITTER_DEGREES = 1.0  # frame-to-frame noise on every joint angle: a pose-estimation solve's (1-3 degrees)
WILD = ("y-down-mirror", "y-down-turned", "z-up", "child", "older-child", "giant", "five-toes", "quadruped")
CMU_UNIT = UNITS_TO_M["cmu"]


@dataclass
class Case:
    family: str
    clip: str  # the source clip's stem
    cls: str  # walk, run, jump, dance, other, terrain
    rate: int  # fps
    motion: bvh.Motion
    flights: list | None = field(default_factory=list)  # true flight frames, [a, b) in this clip's frames;
    # None where the manifest does not know them (the truth's are detected)
    truth: Options = field(default_factory=Options)  # how the truth is read (its known units and up axis)
    loop: bool = False
    expect_units: float | None = None  # metres per unit a correct inference gives
    expect_up: str | None = None

    @property
    def name(self) -> str:
        return f"{self.clip}@{self.rate}/{self.family}"


def _info(folder: Path) -> dict:
    return evaluate.read_manifest(folder / "manifest.csv") if (folder / "manifest.csv").exists() else {}


def _shift(flights, start: int, stop: int, step: int = 1) -> list | None:
    """Flight frames [a, b) of the source, in a cut [start, stop) taken every ``step``-th frame
    (None, unknown, stays None)."""
    if flights is None:
        return None
    out = []
    for a, b in flights:
        a2, b2 = max(a, start), min(b, stop)
        if b2 > a2:
            out.append(((a2 - start + step - 1) // step, (b2 - start) // step))
    return [f for f in out if f[1] > f[0]]


def _fps(motion: bvh.Motion) -> int:
    return int(round(1.0 / motion.frame_time))


def _stance_frame(motion: bvh.Motion, around: int) -> int:
    """A frame near ``around`` where the truth's lowest foot point stands still (mid-stance)."""
    truth, _ = evaluate.truth_from(motion, Options(), flights=[])
    world = truth.points + truth.translation[:, None, :]
    lowest = np.argmin(world[..., 1], axis=1)
    rows = np.arange(len(world) - 1)
    speed = np.linalg.norm(world[rows + 1, lowest[:-1]][:, [0, 2]] - world[rows, lowest[:-1]][:, [0, 2]], axis=1)
    window = slice(around, min(len(speed), around + int(1.0 / motion.frame_time)))
    return around + int(np.argmin(speed[window])) if window.stop > window.start else around


def cuts(motion: bvh.Motion, clip: str, cls: str, flights: list | None) -> list[Case]:
    """cut-start and cut-end of one clip, at its own rate."""
    fps, n = _fps(motion), motion.n_frames
    length = int(CUT_SECONDS * fps)
    out = []
    usable = [(a, b) for a, b in flights or [] if b - a >= 3]
    starts = [(a + b) // 2 for a, b in usable if n - (a + b) // 2 >= fps]
    start = starts[0] if starts else _stance_frame(motion, max(1, n // 3))
    stop = min(n, start + length)
    if stop - start >= fps:
        out.append(Case("cut-start", clip, cls, fps, variants.cut(motion, start, stop), _shift(flights, start, stop)))
    ends = [(a + b) // 2 for a, b in usable if (a + b) // 2 >= fps]
    if ends:
        stop = ends[-1]
        start = max(1, stop - length)
        out.append(Case("cut-end", clip, cls, fps, variants.cut(motion, start, stop), _shift(flights, start, stop)))
    return out


def _body_poses(motion: bvh.Motion) -> tuple[np.ndarray, np.ndarray]:
    """(frames, joints, 3) joint positions relative to the carrier, and the (frames, 3) true
    translation, canonical metres."""
    truth, body = evaluate.truth_from(motion, Options(), flights=[])
    positions = forward_kinematics(motion, body.carrier.value).positions @ body.canonical.T
    return positions - positions[:, :1], truth.translation


def loop_cycle(motion: bvh.Motion) -> tuple[int, int] | None:
    """[first, last] of the cycle whose end pose is most like its first, LOOP_SECONDS long, the
    truth travelling LOOP_MIN_TRAVEL or more; None when no such pair."""
    positions, translation = _body_poses(motion)
    fps = 1.0 / motion.frame_time
    low, high = int(LOOP_SECONDS[0] * fps), int(LOOP_SECONDS[1] * fps)
    first_motion = 1
    best, best_cost = None, np.inf
    flat = positions.reshape(len(positions), -1)
    for lag in range(low, min(high, len(positions) - first_motion - 1) + 1):
        a = np.arange(first_motion, len(positions) - lag)
        cost = np.sqrt(np.mean((flat[a + lag] - flat[a]) ** 2, axis=1))
        travel = np.linalg.norm(translation[a + lag][:, [0, 2]] - translation[a][:, [0, 2]], axis=1)
        cost[travel < LOOP_MIN_TRAVEL] = np.inf
        k = int(np.argmin(cost))
        if cost[k] < best_cost:
            best, best_cost = (int(a[k]), int(a[k] + lag)), float(cost[k])
    return best


def wild(motion: bvh.Motion, clip: str, cls: str, flights: list | None, units: float) -> list[Case]:
    """Issue 25's forms of one clip (CMU units in, its up +Y)."""
    fps = _fps(motion)
    out = []
    for family, matrix, up in (("y-down-mirror", variants.Y_DOWN_MIRROR, "-y"),
                               ("y-down-turned", variants.Y_DOWN_TURNED, "-y"), ("z-up", variants.Z_UP, "z")):
        out.append(Case(family, clip, cls, fps, variants.turned_axes(motion, matrix), flights,
                        Options(units=units, up=up), expect_units=units, expect_up=up))
    inches = variants.in_units(motion, units, UNITS_TO_M["in"])
    # a child: 0.55 the size, sqrt(0.55) the time (hips 0.50 m in inches, 1.11 m in CMU's unit: both a human's);
    # an older one, 0.65 (0.59 m in inches, 1.31 m in CMU's unit: no human's, though nearer an adult's in log,
    # as a CMU rig scaled 1.4x reads: the motion chooses)
    for family, size in (("child", 0.55), ("older-child", 0.65)):
        child = variants.scaled(inches, size, math.sqrt(size))
        out.append(Case(family, clip, cls, _fps(child), child, flights, Options(units="in", up="y"),
                        expect_units=UNITS_TO_M["in"], expect_up="y"))
    giant = variants.scaled(variants.in_units(motion, units, UNITS_TO_M["cm"]), 2.0)  # a 2x character in cm
    out.append(Case("giant", clip, cls, fps, giant, flights, Options(units=0.005, up="y"), expect_units=0.005,
                    expect_up="y"))
    for family, build in (("five-toes", variants.five_toes), ("quadruped", variants.quadruped)):
        try:
            out.append(Case(family, clip, cls, fps, build(motion), flights))
        except ValueError:
            pass
    return out


def cases(data: Path, terrain: Path | None = None, families: set[str] | None = None) -> list[Case]:
    """Every case of the suite from the clips in ``data`` (and ``terrain``), or those of ``families``."""
    want = (lambda family: True) if families is None else (lambda family: family in families)
    info = _info(data)
    out: list[Case] = []
    for path in sorted(data.glob("*.bvh")):
        motion = bvh.load(path)
        row = info.get(path.name, {})
        cls, flights, clip = row.get("class") or evaluate.classify(path.name), row.get("flights"), path.stem
        cmu = "daz_release" not in path.name
        for step in RATE_STEPS:
            at_rate = motion if step == 1 else variants.decimated(motion, step)
            rate_flights = _shift(flights, 0, motion.n_frames, step)
            fps = _fps(at_rate)
            if want("whole"):
                out.append(Case("whole", clip, cls, fps, at_rate, rate_flights))
            if want("cut-start") or want("cut-end"):
                out += [c for c in cuts(at_rate, clip, cls, rate_flights) if want(c.family)]
            if want("loop") and cls in ("walk", "run"):
                cycle = loop_cycle(at_rate)
                if cycle:
                    a, b = cycle
                    out.append(Case("loop", clip, cls, fps, variants.cut(at_rate, a, b + 1),
                                    _shift(rate_flights, a, b + 1), loop=True))
            if cmu and want("toeless"):
                out.append(Case("toeless", clip, cls, fps, variants.toeless(at_rate), rate_flights))
            if cmu and want("ankle"):
                out.append(Case("ankle", clip, cls, fps, variants.ankle_only(at_rate), rate_flights))
            if cmu and want("jitter"):
                out.append(Case("jitter", clip, cls, fps, variants.jittered(at_rate, JITTER_DEGREES), rate_flights))
            if cmu and step == 1 and want("jitter-30"):  # a 30 fps solve resampled to 120 fps
                out.append(Case("jitter-30", clip, cls, fps, variants.jittered(at_rate, JITTER_DEGREES, every=4),
                                rate_flights))
        if want("cut-start") or want("cut-end"):  # a game capture's and a film's rates, resampled
            for fps in RESAMPLED_CUT_RATES:
                resampled = variants.resampled(motion, fps)
                moved = None if flights is None else variants.resampled_flights(flights, motion.frame_time, fps)
                out += [c for c in cuts(resampled, clip, cls, moved) if want(c.family)]
        if cmu:
            out += [c for c in wild(motion, clip, cls, flights, CMU_UNIT) if want(c.family)]
    if terrain is not None and terrain.is_dir() and want("terrain"):
        terrain_info = _info(terrain)
        sources = [(p, info) for p in sorted(data.glob("*.bvh"))
                   if any(k in p.name for k in ("03_01", "01_08", "01_14"))]
        sources += [(p, terrain_info) for p in sorted(terrain.glob("*.bvh"))]
        for path, rows in sources:
            motion = bvh.load(path)
            flights = rows.get(path.name, {}).get("flights")
            for step in RATE_STEPS:
                at_rate = motion if step == 1 else variants.decimated(motion, step)
                out.append(Case("terrain", path.stem, "terrain", _fps(at_rate), at_rate,
                                _shift(flights, 0, motion.n_frames, step)))
    return out


def score_case(case: Case, methods: list[str], options: Options = Options()) -> dict:
    """evaluate_motion's row for one case, with the suite's own measures: the loop's stride error,
    the frames with a joint over 2 cm under footfall's floor, whether units and up were found."""
    info = {"class": case.cls, "flights": case.flights}
    row = evaluate.evaluate_motion(case.motion, methods, options, info, name=case.name, truth_options=case.truth)
    row.update(family=case.family, clip=case.clip, rate=case.rate)
    for method in methods:
        scores = row["methods"][method]
        inferred = row.get("inferred", {}).get(method)
        if inferred and case.expect_units is not None:
            scores["units_right"] = abs(math.log(inferred["metres_per_unit"] / case.expect_units)) < 0.05
            scores["up_right"] = inferred["up"] == case.expect_up
    return row


def run(data: Path, terrain: Path | None, methods: list[str], families: set[str] | None = None,
        options: Options = Options(), progress=None) -> list[dict]:
    rows = []
    for case in cases(data, terrain, families):
        try:
            rows.append(score_case(case, methods, options))
        except Exception as error:  # noqa: BLE001 - a case that fails is a row that says so
            rows.append({"family": case.family, "clip": case.clip, "rate": case.rate, "class": case.cls,
                         "file": case.name, "error": f"{type(error).__name__}: {error}", "methods": {}})
        if progress:
            progress(rows[-1])
    return rows


def medians(rows: list[dict], method: str, key: str, **where) -> tuple[float | None, int]:
    """The median of ``key`` over the rows matching ``where`` (family, rate, class), and how many."""
    values = []
    for row in rows:
        if any(row.get(k) != v for k, v in where.items()):
            continue
        value = row["methods"].get(method, {}).get(key)
        if value is not None and np.isfinite(value):
            values.append(float(value))
    return (float(np.median(values)) if values else None), len(values)




FAMILY_ORDER = ("whole", "cut-start", "cut-end", "loop", "toeless", "ankle", "floor") + WILD + ("jitter", "jitter-30",
                                                                                             "terrain")
CLASSES = ("walk", "run", "jump", "dance", "other", "terrain")
TARGETS = {"walk": 3.5, "run": 5.0, "jump": 6.0, "dance": 5.0, "other": 5.0}  # issue 24's, per class


def floor_cases(data: Path) -> list[Case]:
    """The floor-work family: the repository's bundled clips of a body on its hands, knees or seat."""
    return [Case("floor", p.stem, "other", _fps(m), m) for p in sorted(data.glob("*crawl*.bvh"))
            for m in [bvh.load(p)]]


REACH_FAMILIES = ("whole", "cut-start", "cut-end", "loop", "toeless", "ankle")


def pooled_reaches(rows: list[dict], method: str, **where) -> list[float]:
    """Every flight's reach (evaluate's flight_reaches) of ``method`` over the rows matching
    ``where`` (family, rate, class), the rows that failed left out."""
    return [x for r in rows if "error" not in r and all(r.get(k) == v for k, v in where.items())
            for x in r["methods"].get(method, {}).get("flight_reaches") or []]


def _reach_line(rows: list[dict], lead: str) -> str:
    """How far footfall carries the body through the true flights against the truth (evaluate's
    flight_reaches: 1 is right), pooled over the flights of each class, per family and rate: the
    horizontal speed through the air, where issue 24 finds most of the error (another studio's
    standing long jumps came out 15-18 % short)."""
    parts = []
    for family in REACH_FAMILIES:
        for rate in sorted({r["rate"] for r in rows if r["family"] == family}, reverse=True):
            cells = []
            for cls in ("jump", "run", "dance"):
                reaches = pooled_reaches(rows, lead, family=family, rate=rate, **{"class": cls})
                if reaches:
                    low, high = np.percentile(reaches, [25, 75])
                    cells.append(f"{cls} {np.median(reaches):.2f} ({low:.2f}-{high:.2f}, {len(reaches)})")
            if cells:
                parts.append(f"{family} at {rate} fps: " + ", ".join(cells))
    if not parts:
        return ""
    return ("Flights' reach (the distance footfall carries the body over each true flight of 5 cm or more, over "
            "the truth's: median, quartiles and count): " + "; ".join(parts) + ".\n\n")


SAME_RATE = ("toeless", "ankle", "jitter")  # made at each rate from that rate's take; the others from the 120 fps one
AGAINST_ORIGINALS = {"toeless": 1.3, "ankle": 1.3, **{family: 1.2 for family in WILD}}  # issue 24's, issue 25's


def _against_originals(rows: list[dict], lead: str) -> str:
    """Each skeleton and file variant against the same clips grounded whole (at its own rate for
    the toe-less, ankle-only and jittered forms; the others were made from the 120 fps takes): the
    median drift of the variant over the median of those clips' own, per class. The issues' targets
    are such ratios (issue 24: toe-less and ankle-only within 1.3x per class; issue 25: the wild
    forms within 1.2x), which a median over other clips would miss (the 23 whole takes' 2.5 %
    includes the DAZ clips, which the variants have no form of)."""
    whole = {(r["clip"], r["rate"]): r["methods"][lead]["drift_pct"] for r in rows
             if r["family"] == "whole" and "error" not in r and lead in r["methods"]}
    classes = [c for c in CLASSES if c != "terrain"]  # the variants are made from the flat takes
    lines = ["| family | fps | " + " | ".join(classes) + " | all | target |", "|---|---|" + "---|" * (len(classes) + 2)]
    for family in [f for f in FAMILY_ORDER if f in AGAINST_ORIGINALS or f.startswith("jitter")]:
        for rate in sorted({r["rate"] for r in rows if r["family"] == family}, reverse=True):
            source = rate if family in SAME_RATE else 120
            cells = []
            for cls in classes + [None]:
                pairs = [(r["methods"][lead]["drift_pct"], whole[(r["clip"], source)]) for r in rows
                         if r["family"] == family and r["rate"] == rate and "error" not in r
                         and (cls is None or r["class"] == cls) and (r["clip"], source) in whole]
                if not pairs:
                    cells.append("")
                    continue
                variant, original = (float(np.median([p[k] for p in pairs])) for k in (0, 1))
                cells.append(f"{variant / original:.2f}x ({variant:.1f} / {original:.1f})" if original > 0 else "")
            target = AGAINST_ORIGINALS.get(family)
            lines.append(f"| {family} | {rate} | " + " | ".join(cells) + f" | {f'{target}x' if target else ''} |")
    if len(lines) == 2:
        return ""
    return ("Each variant against the same clips grounded whole (median drift of the variant / of those clips, "
            "%: at the variant's own rate for the toe-less, ankle-only and jittered forms, from the 120 fps takes "
            "for the others):\n\n" + "\n".join(lines) + "\n\n")


def _terrain_table(rows: list[dict], lead: str) -> str:
    """Per terrain take and rate: drift %, vertical RMSE raw and floor-aligned (cm), and the floor
    offset, the lowest surface stood on against the capture's floor (CMU 03_01's and 03_02's lowest
    support stands ~11 cm over it: no grounding can know that, and it is most of their raw RMSE)."""
    terrain = sorted((r for r in rows if r["family"] == "terrain" and "error" not in r),
                     key=lambda r: (r["clip"], -r["rate"]))
    if not terrain:
        return ""
    lines = ["Terrain takes, per clip (vertical RMSE raw and with the floor offset taken out, cm):", "",
             "| clip | fps | drift % | vertical RMSE | floor-aligned | floor offset |", "|---|---|---|---|---|---|"]
    for r in terrain:
        s = r["methods"][lead]
        lines.append(f"| {r['clip']} | {r['rate']} | {s['drift_pct']:.1f} | {100 * s['v_rmse_m']:.1f} | "
                     f"{100 * s['v_rmse_aligned_m']:.1f} | {100 * s['floor_offset_m']:+.1f} |")
    parts = []
    for rates, said in (((120, 30), "at 120 and 30 fps"), ((20,), "at 20 fps")):
        at = [r["methods"][lead] for r in terrain if r["rate"] in rates]
        if at:
            parts.append(f"{said} {np.median([s['v_rmse_aligned_m'] * 100 for s in at]):.1f} cm over {len(at)} "
                         f"(raw {np.median([s['v_rmse_m'] * 100 for s in at]):.1f})")
    lines += ["", "Floor-aligned vertical RMSE median " + "; ".join(parts) + " (target 3, none over 6)."]
    return "\n".join(lines) + "\n\n"


def markdown(rows: list[dict], methods: list[str]) -> str:
    """The suite's tables: per family and rate, each class's median drift % (a loop's stride
    error %) / vertical RMSE cm, and the frames with a joint over 2 cm under footfall's floor."""
    lead = methods[0]
    lines = ["| family | fps | " + " | ".join(CLASSES) + " | all | under the floor (frames) |",
             "|---|---|" + "---|" * (len(CLASSES) + 2)]
    families = sorted({r["family"] for r in rows}, key=lambda f: FAMILY_ORDER.index(f) if f in FAMILY_ORDER else 99)
    for family in families:
        for rate in sorted({r["rate"] for r in rows if r["family"] == family}, reverse=True):
            key = "net_err_pct" if family == "loop" else "drift_pct"
            cells = []
            for cls in CLASSES + (None,):
                where = dict(family=family, rate=rate) | ({"class": cls} if cls else {})
                drift, n = medians(rows, lead, key, **where)
                vertical, _ = medians(rows, lead, "v_rmse_m", **where)
                others = [medians(rows, m, key, **where)[0] for m in methods[1:]]
                if not n:
                    cells.append("")
                    continue
                cell = f"{drift:.1f} / {100 * vertical:.1f} ({n})"
                if others and others[0] is not None:
                    cell += f" vs {others[0]:.1f}"
                cells.append(cell)
            under = sum(r["methods"].get(lead, {}).get("below_floor_frames") or 0 for r in rows
                        if r["family"] == family and r["rate"] == rate)
            lines.append(f"| {family} | {rate} | " + " | ".join(cells) + f" | {under} |")
    errors = [r for r in rows if "error" in r]
    wild_rows = [r for r in rows if "units_right" in r["methods"].get(lead, {})]
    notes = []
    for family in sorted({r["family"] for r in wild_rows}, key=FAMILY_ORDER.index):
        found = [r["methods"][lead] for r in wild_rows if r["family"] == family]
        notes.append(f"{family}: units right {sum(s['units_right'] for s in found)}/{len(found)}, "
                     f"up right {sum(s['up_right'] for s in found)}/{len(found)}")
    shaken = []
    for family, rate in sorted({(r["family"], r["rate"]) for r in rows if r["family"].startswith("jitter")},
                               key=lambda fr: (fr[0], -fr[1])):
        jittered = [r for r in rows if r["family"] == family and r["rate"] == rate and "error" not in r]
        walks = [r for r in jittered if r["class"] == "walk"]
        smoothed = sum(bool(r.get("inferred", {}).get(lead, {}).get("smoothed")) for r in jittered)
        shaken.append(f"{family} at {rate} fps: smoothed {smoothed}/{len(jittered)}, flights found in the {len(walks)} walks "
                      f"{sum(r['methods'][lead]['flights_found'] for r in walks)}")
    loops = [r for r in rows if r["family"] == "loop" and "error" not in r]
    runs_over = [r["file"] for r in loops if r["class"] == "run" and r["methods"][lead]["net_err_pct"] > 4.0]
    text = "\n".join(lines) + "\n\n"
    if notes:
        text += "Units and up axis inferred right: " + "; ".join(notes) + ".\n\n"
    if shaken:
        text += f"Jittered clips ({JITTER_DEGREES:g} degree on every joint angle): " + "; ".join(shaken) + ".\n\n"
    if loops:
        both = np.median([r["methods"][lead]["net_err_pct"] for r in loops if r["rate"] in (120, 30)])
        slow = [r["methods"][lead]["net_err_pct"] for r in loops if r["rate"] == 20]
        text += (f"Loop cycles: stride error median {both:.1f} % at 120 and 30 fps (target 2 %)"
                 + (f", {np.median(slow):.1f} % at 20" if slow else "") + f"; runs over 4 %: {', '.join(runs_over) or 'none'}.\n\n")
    text += _reach_line(rows, lead)
    text += _against_originals(rows, lead)
    airborne_starts = []
    for rate in sorted({r["rate"] for r in rows if r["family"] == "cut-start"}, reverse=True):
        started = [r["methods"][lead] for r in rows if r["family"] == "cut-start" and r["rate"] == rate
                   and "error" not in r and any(a == 0 for a, _ in r.get("flights_true", []))]
        if started:
            plain = np.median([s["v_rmse_m"] for s in started]) * 100
            aligned = np.median([s["v_rmse_aligned_m"] for s in started]) * 100
            airborne_starts.append(f"at {rate} fps {plain:.1f} cm ({aligned:.1f} floor-aligned) over {len(started)}")
    if airborne_starts:
        text += ("Cut clips that start in the air (a true flight at their first frame): vertical RMSE median "
                 + "; ".join(airborne_starts) + " (target 3 cm; the floor-aligned figure leaves out the "
                 "capture's own floor, which no grounding can know).\n\n")
    text += _terrain_table(rows, lead)
    if errors:
        text += "Cases that failed: " + "; ".join(f"{r['file']}: {r['error'][:80]}" for r in errors) + ".\n"
    return text
