"""footfall: put the missing ground translation back into BVH motion.

    motion = footfall.load("walk_in_place.bvh")
    result = footfall.ground(motion)          # translation, contacts, flights, diagnostics
    footfall.save(result, "walk.bvh")
"""

from __future__ import annotations

import os

from .bvh import BvhError, Motion, load, parse_bvh
from .interop import from_bvhio, to_bvhio
from .pipeline import Options, Result, ground_motion

__all__ = ["BvhError", "Motion", "Options", "Result", "from_bvhio", "ground", "load", "parse_bvh", "save", "to_bvhio"]
__version__ = "0.1.0"


def ground(motion: Motion, **options) -> Result:
    """Ground a loaded motion. Options: see ``footfall.Options`` (method, joint, up, units,
    fps, ground, contacts, tpose, sole, smooth, hang, hold_toes)."""
    return ground_motion(motion, Options(**options))


def save(what: Result | Motion, path: str | os.PathLike) -> None:
    """Write a grounded ``Result`` (or any loaded ``Motion``, such as ``result.motion``) to
    ``path``, atomically: a temporary file beside it, renamed into place."""
    from .bvh import write_atomic

    if isinstance(what, Result):
        write_atomic(what.parts(), path)
    else:
        text = what.text
        write_atomic([text.bom, b"".join(text.header_lines), text.frames_block, text.trailer], path)
