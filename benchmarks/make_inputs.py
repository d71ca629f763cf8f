"""Deterministic benchmark inputs (no randomness between runs): python benchmarks/make_inputs.py OUTDIR

- smooth_72000.bvh / smooth_6000.bvh: the CMU skeleton of data/cmu_02_01_walk.bvh (31 joints,
  6-channel ROOT, 3-channel joints), smooth random angles (sums of sinusoids, seed 0), the
  root walking forward at 1.3 m/s, 6 decimals, 120 fps;
- tiled_72000.bvh: the real walk's frames repeated to 72,000 (translation zeroed).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from footfall import bvh  # noqa: E402

SOURCE = ROOT / "data" / "cmu_02_01_walk.bvh"


def smooth_values(motion: bvh.Motion, n_frames: int, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    t = np.arange(n_frames) / 120.0
    channels = motion.skeleton.n_channels
    base = np.median(motion.values[1:], axis=0)
    values = np.tile(base, (n_frames, 1))
    for _ in range(3):  # three sinusoids per channel, 0.3-3 Hz, up to 15 degrees
        frequency = rng.uniform(0.3, 3.0, channels)
        phase = rng.uniform(0, 2 * np.pi, channels)
        amplitude = rng.uniform(0, 15.0, channels)
        values += amplitude * np.sin(2 * np.pi * frequency * t[:, None] + phase)
    values[:, 0] = 1.3 / 0.05644 * t  # forward, in CMU units
    values[:, 1] = base[1]
    values[:, 2] = 0.0
    return values


def write(motion: bvh.Motion, values: np.ndarray, path: Path) -> None:
    path.write_bytes(bvh.format_bvh(motion.skeleton, values, 1 / 120))


def main() -> None:
    out = Path(sys.argv[1] if len(sys.argv) > 1 else "out/bench")
    out.mkdir(parents=True, exist_ok=True)
    motion = bvh.load(SOURCE)
    for n in (72000, 6000):
        target = out / f"smooth_{n}.bvh"
        if not target.exists():
            write(motion, smooth_values(motion, n), target)
    tiled = out / "tiled_72000.bvh"
    if not tiled.exists():
        frames = motion.values[1:]
        values = np.tile(frames, (72000 // len(frames) + 1, 1))[:72000].copy()
        values[:, :3] = 0.0
        write(motion, values, tiled)
    for p in sorted(out.glob("*.bvh")):
        print(f"{p}: {p.stat().st_size / 1e6:.1f} MB")


if __name__ == "__main__":
    main()
