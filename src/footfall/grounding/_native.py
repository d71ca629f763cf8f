"""The optional C twins of the grounding's sequential loops (``footfall._speedups``): the flight
and landing searches and the pinning's robust steps and sweeps. ``speedups`` is None without
them (no compiler at install, or FOOTFALL_NO_SPEEDUPS set); the numpy/Python code beside each
call gives the same doubles, bit for bit (tests/test_speedups.py)."""

from __future__ import annotations

import os

try:
    from .. import _speedups as speedups
    if not hasattr(speedups, "pinning_steps") or os.environ.get("FOOTFALL_NO_SPEEDUPS"):
        speedups = None
except ImportError:  # pragma: no cover - exercised by FOOTFALL_NO_SPEEDUPS
    speedups = None
