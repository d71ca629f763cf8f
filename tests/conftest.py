"""Shared test helpers. Real clips: data/ (always here) and ../shared/data (skipped when absent)."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest

import footfall
from footfall import bvh
from footfall.pipeline import strip_bytes

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "data"
SHARED = ROOT.parent / "shared" / "data"
BUNDLED = sorted(p for p in DATA.glob("cmu_*.bvh"))
SHARED_CLIPS = sorted(SHARED.glob("*.bvh")) if SHARED.is_dir() else []

needs_shared = pytest.mark.skipif(not SHARED_CLIPS, reason="../shared/data is not beside this checkout")


def manifest(folder: Path = DATA) -> dict[str, dict]:
    with open(folder / "manifest.csv", newline="") as handle:
        return {row["file"]: row for row in csv.DictReader(handle)}


def flights_of(row: dict) -> list[tuple[int, int]]:
    return [tuple(map(int, part.split("-"))) for part in filter(None, row["flight_frames"].split(";"))]


def stripped(path: Path) -> bvh.Motion:
    """The clip with its carrier's translation zeroed, parsed back."""
    return bvh.parse_bvh(strip_bytes(bvh.load(path)), path=str(path))


def true_translation(motion: bvh.Motion) -> np.ndarray:
    return motion.values[:, :3].copy()


def frame_tokens(data: bytes) -> list[list[bytes]]:
    motion = bvh.parse_bvh(data)
    return [line.split() for line in motion.text.frames_block.splitlines()]
