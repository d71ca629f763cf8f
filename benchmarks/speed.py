"""make bench: footfall against BVH peers, side by side in one run, on deterministic inputs.

Usage: python benchmarks/speed.py [--runs N] [--out docs/performance.md] [--skip-bvhio]

Every measurement is a fresh process (imports included), timed with a monotonic clock;
its peak memory comes from the kernel (wait4's ru_maxrss). A child's ru_maxrss starts from its
parent's resident set at the fork, so this process stays small: the inputs are made in a
process of their own (in-process they took it to 850 MB, and every row read 852). Medians over --runs runs; runs of
the tools interleave, so a noisy neighbour hits all of them alike. Peers are measured doing
only a bare load and save of the same file (no kinematics, no grounding).
"""

from __future__ import annotations

import argparse
import datetime
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

PYTHON = sys.executable
FOOTFALL = str(Path(sys.executable).with_name("footfall"))
IN_PROCESS = ("import sys, time, footfall; t = time.perf_counter(); "
              "footfall.save(footfall.ground(footfall.load(sys.argv[1])), sys.argv[2]); "
              "print(time.perf_counter() - t)")
PEERS = {
    "pybvh": "import pybvh, sys; b = pybvh.read_bvh_file(sys.argv[1]); pybvh.write_bvh_file(b, sys.argv[2])",
    "bvhio": "import bvhio, sys; b = bvhio.readAsBvh(sys.argv[1]); bvhio.writeBvh(sys.argv[2], b)",
}


def measure(command: list[str]) -> tuple[float, float]:
    """(seconds, peak RSS in MB) of one process."""
    started = time.perf_counter()
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(process.pid, 0)
    seconds = time.perf_counter() - started
    if status != 0:
        raise RuntimeError(f"{command[:3]} failed: {process.stderr.read().decode()[-500:]}")
    return seconds, usage.ru_maxrss / 1024


def footfall_command(source: Path, target: Path) -> list[str]:
    return [FOOTFALL, "ground", str(source), "-o", str(target), "--force", "-q"]


def peer_command(name: str, source: Path, target: Path) -> list[str]:
    return [PYTHON, "-c", PEERS[name], str(source), str(target)]


def available(name: str) -> bool:
    return subprocess.run([PYTHON, "-c", f"import {name}"], capture_output=True).returncode == 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--out", default=str(ROOT / "docs" / "performance.md"))
    parser.add_argument("--inputs", default=str(ROOT / "out" / "bench"))
    parser.add_argument("--skip-bvhio", action="store_true", help="bvhio takes about a minute per 72k run")
    args = parser.parse_args()
    folder = Path(args.inputs)
    subprocess.run([PYTHON, str(ROOT / "benchmarks" / "make_inputs.py"), str(folder)], check=True)
    files = {name: folder / f"{name}.bvh" for name in ("smooth_72000", "smooth_6000", "tiled_72000")}
    peers = [p for p in PEERS if available(p) and not (p == "bvhio" and args.skip_bvhio)]
    results: dict[tuple[str, str], list[tuple[float, float]]] = {}
    with tempfile.TemporaryDirectory() as scratch:
        target = Path(scratch) / "out.bvh"
        for run in range(args.runs):
            for label, path in files.items():
                results.setdefault(("footfall", label), []).append(measure(footfall_command(path, target)))
                for peer in peers:
                    slow = peer == "bvhio" and label != "smooth_6000"
                    if slow and run >= 1:  # about a minute a run: once is enough to know the ratio
                        continue
                    results.setdefault((peer, label), []).append(measure(peer_command(peer, path, target)))
            for label in ("smooth_72000", "smooth_6000"):  # library time alone: load, ground, save
                done = subprocess.run([PYTHON, "-c", IN_PROCESS, str(files[label]), str(target)],
                                      capture_output=True, text=True, check=True)
                results.setdefault(("footfall (in process)", label), []).append((float(done.stdout), 0.0))
            print(f"run {run + 1}/{args.runs} done", file=sys.stderr)

    def median(tool: str, label: str, index: int = 0) -> float | None:
        rows = results.get((tool, label))
        return statistics.median(r[index] for r in rows) if rows else None

    lines = ["| tool | file | runs | median s | MB/s | peak RSS MB | RSS / file size |", "|---|---|---|---|---|---|---|"]
    for (tool, label), rows in sorted(results.items(), key=lambda kv: (kv[0][1], kv[0][0])):
        size = files[label].stat().st_size / 1e6
        seconds, rss = median(tool, label), median(tool, label, 1)
        memory = f"{rss:.0f} | {rss / size:.1f}" if rss else "- | -"
        lines.append(f"| {tool} | {label} ({size:.1f} MB) | {len(rows)} | {seconds:.2f} | {size / seconds:.0f} | "
                     f"{memory} |")
    checks = []
    ff72, ff6 = median("footfall", "smooth_72000"), median("footfall", "smooth_6000")
    checks.append(f"- footfall, whole process on smooth_72000: {ff72:.2f} s (target <= 1.5 s); "
                  f"on tiled_72000 (a real walk repeated): {median('footfall', 'tiled_72000'):.2f} s")
    for peer, target_ratio in (("pybvh", 2.5), ("bvhio", 35)):
        theirs = median(peer, "smooth_72000")
        if theirs:
            checks.append(f"- {peer} bare load+save / footfall whole run, smooth_72000: {theirs / ff72:.1f}x "
                          f"(target >= {target_ratio}x)")
    lib72, lib6 = median("footfall (in process)", "smooth_72000"), median("footfall (in process)", "smooth_6000")
    checks.append(f"- linearity, 72,000 / 6,000 frames: {lib72 / lib6:.1f} for load+ground+save in process "
                  f"(target 12 +- 20 %); {ff72 / ff6:.1f} for whole processes, where start-up is a fixed cost")
    size72 = files["smooth_72000"].stat().st_size / 1e6
    checks.append(f"- peak memory / file size, smooth_72000: {median('footfall', 'smooth_72000', 1) / size72:.1f} "
                  "(target <= 4)")
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True, cwd=ROOT).stdout.strip()
    text = (f"# Performance\n\nGenerated by `make bench` on {datetime.date.today().isoformat()} at commit "
            f"{commit or 'unknown'}; {platform.machine()}, {os.cpu_count()} cores, Python "
            f"{platform.python_version()}. Each row is a fresh process (imports included); peers do only a "
            "bare load and save of the same file.\n\n" + "\n".join(lines) + "\n\n" + "\n".join(checks) + "\n")
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(text)
    from accuracy import replace_region

    replace_region(ROOT / "README.md", "performance", "\n".join(lines) + "\n\n" + "\n".join(checks)
                   + f"\n\n(make bench, {datetime.date.today().isoformat()}, commit {commit or 'unknown'})")
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
