"""footfall: put the missing ground translation back into BVH motion.

    result = footfall.ground("walk_in_place.bvh")    # or a footfall.load()ed Motion
    result.translation, result.planted, result.phases, result.grounding.flights
    footfall.save(result, "walk.bvh")
"""

from __future__ import annotations

import os
from dataclasses import replace

from .bvh import BvhError, Motion, load, parse_bvh
from .interop import from_bvhio, to_bvhio
from .pipeline import Options, Result, ground_motion

__all__ = ["BvhError", "Motion", "Options", "Result", "from_bvhio", "ground", "load", "parse_bvh", "save", "to_bvhio"]
__version__ = "0.1.0"


def ground(motion: Motion | str | os.PathLike, options: Options | None = None, **overrides) -> Result:
    """Ground a motion: a loaded ``Motion`` or a BVH file's path. ``options``: a
    ``footfall.Options``; keyword ``overrides`` set its fields (method, joint, up, units, fps,
    ground, contacts, tpose, sole, smooth, hang, hold_toes, floor, loop)."""
    contents = isinstance(motion, (bytes, bytearray)) or (isinstance(motion, str) and "\n" in motion)
    if contents:  # a file's bytes or text, not its name (as "File name too long" would have it)
        raise TypeError("ground takes a Motion (footfall.load) or a BVH file's path, not the file's contents: "
                        "footfall.ground(footfall.parse_bvh(data)) grounds those")
    if isinstance(motion, (str, os.PathLike)):
        motion = load(motion)
    elif not isinstance(motion, Motion):
        raise TypeError(f"ground takes a Motion (footfall.load) or a BVH file's path, not {type(motion).__name__}")
    if options is not None and not isinstance(options, Options):
        raise TypeError(f"options must be a footfall.Options, not {type(options).__name__}")
    return ground_motion(motion, replace(options or Options(), **overrides))


def save(what: Result | Motion, path: str | os.PathLike) -> None:
    """Write a grounded ``Result`` (or any loaded ``Motion``, such as ``result.motion``) to
    ``path``, atomically: a temporary file beside it, renamed into place; its folder is made
    where missing, as ``footfall ground -o`` does."""
    from .bvh import write_atomic

    if isinstance(what, Result):
        write_atomic(what.parts(), path)
    else:
        text = what.text
        write_atomic([text.bom, b"".join(text.header_lines), text.frames_block, text.trailer], path)
