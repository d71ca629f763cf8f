"""Stage 3 of footfall, the grounding: the carrier's world translation from body-relative contact
candidates. Pure array maths, no files.

Canonical frame (metres, seconds, +Y up, X/Z horizontal); frames are 0-based rows; flights are
reported as half-open ranges [first airborne frame, first frame back on the floor). Methods:
``footfall`` (the default, footfall.py: one module per stage), and the source method as written,
``paper-pin`` and ``paper-inertia`` (paper.py).
"""

from __future__ import annotations

from .feet import PLANTAR_TISSUE
from .footfall import ground_footfall
from .model import GRAVITY, GroundingInput, GroundingResult
from .paper import paper_inertia, paper_pin
from .signal import mask_runs

METHODS = ("footfall", "paper-pin", "paper-inertia")
_SOLVERS = {"footfall": ground_footfall, "paper-pin": paper_pin, "paper-inertia": paper_inertia}

__all__ = ["GRAVITY", "METHODS", "PLANTAR_TISSUE", "GroundingInput", "GroundingResult", "ground", "mask_runs"]


def ground(data: GroundingInput, method: str = "footfall") -> GroundingResult:
    """The grounding of ``data`` by ``method`` (one of METHODS). Frames before ``data.first`` (a
    reference pose) stand on the floor where the motion starts, on the ground."""
    if method not in _SOLVERS:
        raise ValueError(f"unknown method {method!r}; use one of: {', '.join(METHODS)}")
    result = _SOLVERS[method](data)
    if data.first > 0:  # a reference pose: stands on the floor where the motion starts
        lift = PLANTAR_TISSUE if method == "footfall" else 0.0  # the paper's End Sites touch the floor
        result.translation[: data.first] = result.translation[data.first]
        result.translation[: data.first, 1] = data.ground + lift - data.points[: data.first, :, 1].min(axis=1)
        result.airborne[: data.first] = False
    return result
