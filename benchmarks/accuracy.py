"""Regenerate docs/accuracy.md: `footfall eval` over a folder of real captures (make eval).

Usage: python benchmarks/accuracy.py [CLIPS_DIR] [OUT.md]
"""

from __future__ import annotations

import datetime
import json
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

from footfall import bvh, evaluate
from footfall.pipeline import Options

sys.path.insert(0, str(Path(__file__).parent))

import variants  # noqa: E402

METHODS = ["footfall", "paper-pin", "paper-inertia", "oracle"]


def replace_region(readme: Path, name: str, body: str) -> None:
    """Rewrite the README between its <!-- NAME:start ... --> and <!-- NAME:end --> markers."""
    text = readme.read_text()
    start = text.index(f"<!-- {name}:start")
    start = text.index("-->", start) + 3
    end = text.index(f"<!-- {name}:end -->")
    readme.write_text(text[:start] + "\n" + body + "\n" + text[end:])


def evaluate_variant(files: list[Path], info: dict, step: int, methods: list[str],
                     jitter_degrees: float = 0.0, fps: float | None = None) -> tuple[list, dict]:
    """The clips with every ``step``-th frame kept (120 -> 30 fps for step 4), evaluated: the
    manifest's flight frames scaled alike. ``jitter_degrees``: white noise of that standard
    deviation added to every joint angle of every frame (pose estimation's frame-to-frame
    jitter; seeded, so the tables repeat). ``fps``: instead, each clip resampled to that rate
    (variants.resampled: 100, 50, 25 fps, which no step of 120 gives)."""
    rows = []
    with tempfile.TemporaryDirectory() as folder:
        for path in files:
            motion = bvh.load(path)
            target = Path(folder) / path.name
            if fps is not None:
                target.write_bytes(_bvh_of(variants.resampled(motion, fps)))
                clip = dict(info.get(path.name) or {})
                if clip.get("flights") is not None:
                    clip["flights"] = variants.resampled_flights(clip["flights"], motion.frame_time, fps)
                rows.append(evaluate.evaluate_file(target, methods, Options(), clip))
                continue
            values = motion.values[::step].copy()
            if jitter_degrees:
                columns = [j.first_channel + k for j in motion.skeleton.joints for k, c in enumerate(j.channels)
                           if c.endswith("rotation")]
                noise = np.random.default_rng(0).normal(0.0, jitter_degrees, (len(values) - 1, len(columns)))
                values[1:, columns] += noise  # frame 0 kept: it may be the reference pose
            target.write_bytes(bvh.format_bvh(motion.skeleton, values, motion.frame_time * step))
            clip = dict(info.get(path.name) or {})
            if clip.get("flights") is not None:
                clip["flights"] = [((a + step - 1) // step, b // step) for a, b in clip["flights"]]
            rows.append(evaluate.evaluate_file(target, methods, Options(), clip))
    return rows, evaluate.summarise(rows, methods)


def _bvh_of(motion: bvh.Motion) -> bytes:
    return bvh.format_bvh(motion.skeleton, motion.values, motion.frame_time)


def generalisation(folder: Path) -> str:
    """The generalisation suite's section (benchmarks/suite.py): the shared clips cut, looped,
    re-skeletoned, turned and scaled as users bring them, the terrain takes, the bundled crawl."""
    import suite
    terrain = folder.parent / "terrain"
    methods = ["footfall", "paper-pin"]
    rows = suite.run(folder, terrain, methods)
    rows += [suite.score_case(case, methods) for case in suite.floor_cases(Path("data"))]
    Path("out").mkdir(exist_ok=True)
    Path("out/suite.json").write_text(json.dumps(rows, indent=1, default=float))
    return ("\n## Generalisation: clips as users bring them\n\n"
            "`benchmarks/suite.py` (every case in out/suite.json): each shared clip at 120, 30 and 20 fps as a whole take, cut to "
            "start mid-flight (or mid-stance) and to end mid-flight (3 s; these also resampled to 60 and 24 fps), one pose-matched loop cycle of each "
            "walk and run, in a toe-less skeleton (the End Site at the ball) and an ankle-only one, Y-down "
            "(mirrored and turned), Z-up, child-sized (0.55 x and 0.65 x, in inches, time x 0.74 and 0.81) and 2x-sized, with five "
            "toes, on four legs, with a video solve's jitter (1 degree on every joint angle; jitter-30: drawn every 4th frame at 120 "
            "fps and interpolated, a 30 fps solve resampled); the terrain takes; "
            "the bundled crawl (floor work). Each cell: footfall's median "
            "drift % (a loop's: stride error %) / vertical RMSE cm (clips), vs paper-pin's median drift. Targets "
            "(issue 24): walk 3.5, run 5, jump 6, dance and other 5 %.\n\n" + suite.markdown(rows, methods))


def _reach_by_rate(rate_rows: dict) -> str:
    """The flights' reach (evaluate's flight_reaches: footfall's distance over each true flight
    over the truth's) pooled over the jumps' and the runs' flights, per rate."""
    import suite

    cells = []
    for rate, rows in rate_rows.items():
        pooled = {cls: suite.pooled_reaches(rows, "footfall", **{"class": cls}) for cls in ("jump", "run")}
        parts = [f"{cls}s {np.median(v):.2f} ({len(v)})" for cls, v in pooled.items() if v]
        if parts:
            cells.append(f"{rate}: " + ", ".join(parts))
    return ("\nFlights' reach (footfall's distance over each true flight of 5 cm or more, over the truth's; "
            "median and count): " + "; ".join(cells) + ".\n") if cells else ""


def main() -> int:
    folder = Path(sys.argv[1] if len(sys.argv) > 1 else "../shared/data")
    out = Path(sys.argv[2] if len(sys.argv) > 2 else "docs/accuracy.md")
    if not folder.is_dir():
        print(f"{folder}: no such folder of ground-truth clips", file=sys.stderr)
        return 1
    files = evaluate.collect([str(folder)])
    info = evaluate.manifest_for(files)
    rows = [evaluate.evaluate_file(f, METHODS, Options(), info.get(f.name)) for f in files]
    summary = evaluate.summarise(rows, METHODS)
    tables = evaluate.markdown_tables(rows, summary, METHODS)
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
    dirty = subprocess.run(["git", "status", "--porcelain", "src"], capture_output=True, text=True).stdout.strip()
    stamp = datetime.date.today().isoformat()
    text = (f"# Accuracy on real captures\n\n"
            f"Generated by `make eval` on {stamp} at commit {commit or 'unknown'}"
            f"{' (with uncommitted changes in src/)' if dirty else ''}, over {len(files)} clips in "
            f"`{folder}`. Medians per motion class; metric definitions in the README.\n\n"
            + tables + "\n")
    low_methods = ["footfall", "paper-pin"]
    low_rows, low_summary = evaluate_variant(files, info, 4, low_methods)
    text += ("\n## The same clips at 30 fps\n\nEvery 4th frame of each clip (frame times x4, the "
             "manifest's flight frames scaled alike): the frame rate many other captures have.\n\n"
             + evaluate.markdown_tables(low_rows, low_summary, low_methods) + "\n")
    text += ("\n## The same clips at other rates\n\nEvery 2nd, 5th and 6th frame, as above (60, 24 and 20 fps; 20: the "
             "rate of many text-to-motion outputs), and resampled to 100, 50 and 25 fps (a Vicon's, a PAL camera's: "
             "each joint's rotation interpolated by Slerp, `benchmarks/variants.py`); median drift % / vertical RMSE "
             "m per class, footfall vs paper-pin.\n\n")
    other_rates, rate_rows = {}, {"120 fps": rows, "30 fps": low_rows}
    for step, rate in ((2, "60 fps"), (5, "24 fps"), (6, "20 fps")):
        rate_rows[rate], other_rates[rate] = evaluate_variant(files, info, step, low_methods)
    for fps in (100, 50, 25):
        rate = f"{fps} fps (resampled)"
        rate_rows[rate], other_rates[rate] = evaluate_variant(files, info, 1, low_methods, fps=fps)
    labels = list(low_summary)
    text += "| rate | " + " | ".join(f"{label} ({low_summary[label]['clips']})" for label in labels) + " |\n"
    text += "|---|" + "---|" * len(labels) + "\n"
    for rate, block in other_rates.items():
        cells = [" vs ".join(f"{block[label][m]['drift_pct']:.1f} / {block[label][m]['v_rmse_m']:.3f}"
                             for m in low_methods) for label in labels]
        text += f"| {rate} | " + " | ".join(cells) + " |\n"
    text += _reach_by_rate(rate_rows)
    text += ("\n## The same clips with pose-estimation jitter\n\nWhite noise added to every joint angle "
             "of every frame (seeded), then stripped and grounded; median drift % per class, footfall / "
             "paper-pin. footfall filters input that jitters beyond what motion explains (README "
             "\"noise\"); the clean clips above are never filtered.\n\n")
    labels = list(summary)
    text += "| rate | jitter | " + " | ".join(f"{label} ({summary[label]['clips']})" for label in labels) + " |\n"
    text += "|---|---|" + "---|" * len(labels) + "\n"
    for step, rate in ((1, "120 fps"), (4, "30 fps")):
        for degrees in (0.5, 1.0, 2.0):
            _, noisy = evaluate_variant(files, info, step, low_methods, jitter_degrees=degrees)
            cells = [f"{noisy[label]['footfall']['drift_pct']:.1f} / {noisy[label]['paper-pin']['drift_pct']:.1f}"
                     for label in labels]
            text += f"| {rate} | {degrees:g} deg | " + " | ".join(cells) + " |\n"
    text += generalisation(folder)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(text)
    compact = ["| class | " + " | ".join(METHODS) + " |", "|---|" + "---|" * len(METHODS)]
    for label, block in summary.items():
        cells = [f"{block[m]['drift_pct']:.1f} / {block[m]['v_rmse_m']:.3f}" for m in METHODS]
        compact.append(f"| {label} ({block['clips']}) | " + " | ".join(cells) + " |")
    low = low_summary["all"]
    cells = [f"{low[m]['drift_pct']:.1f} / {low[m]['v_rmse_m']:.3f}" if m in low else "-" for m in METHODS]
    compact.append(f"| all at 30 fps ({low['clips']}) | " + " | ".join(cells) + " |")
    for rate, block in other_rates.items():
        if "resampled" in rate:  # docs/accuracy.md has them; the README keeps the rates a step of 120 gives
            continue
        cells = [f"{block['all'][m]['drift_pct']:.1f} / {block['all'][m]['v_rmse_m']:.3f}" if m in block["all"] else "-"
                 for m in METHODS]
        compact.append(f"| all at {rate} ({block['all']['clips']}) | " + " | ".join(cells) + " |")
    replace_region(Path("README.md"), "accuracy", "\n".join(compact) + f"\n\n(make eval, {stamp}, commit {commit})")
    Path("out").mkdir(exist_ok=True)
    Path("out/eval.json").write_text(json.dumps({"clips": rows, "summary": summary}, indent=1, default=float))
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
