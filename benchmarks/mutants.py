"""Planted mutants (make mutate): each a plausible bug, applied alone to a copy of src/, the
contract suite run against it; a mutant the tests do not notice is a promise no test holds.

Usage: python benchmarks/mutants.py [PYTEST ARGS...]. Prints one line per mutant and the share
killed; exits 1 under KILL_TARGET. The list grows with each promise a test should hold (issue 29's
sixteen, the frame-range convention, floor work, terrain, the API): mutation testing by hand,
cheaper on two cores than a tool that mutates every line (mutmut: hours here).
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
KILL_TARGET = 0.9
TESTS = ["tests/test_contracts.py", "tests/test_grounding.py", "tests/test_api.py", "tests/test_api_first_hour.py",
         "tests/test_floor_work.py", "tests/test_wild.py", "tests/test_terrain.py", "tests/test_cli_first_hour.py",
         "tests/test_bvh.py", "tests/test_viewer.py", "tests/test_evaluate.py"]

MUTANTS = [  # (what it breaks, file under src/footfall, text, its mutation)
    ("paper-pin's eq. 2 sign", "grounding/paper.py",
     "    step[i] = -(points[i, pivot[i]][:, [0, 2]] - points[i - 1, pivot[i]][:, [0, 2]])",
     "    step[i] = (points[i, pivot[i]][:, [0, 2]] - points[i - 1, pivot[i]][:, [0, 2]])"),
    ("paper-inertia's gravity", "grounding/paper.py", "    g_step = data.gravity * dt * dt",
     "    g_step = data.gravity * dt"),
    ("flights reported a frame late", "grounding/flights.py", "    ranges = [(k + 1, n) for k, n in flights]",
     "    ranges = [(k + 2, n + 1) for k, n in flights]"),
    ("the airborne mask a frame longer", "grounding/flights.py", "        airborne[k + 1:n] = True",
     "        airborne[k + 1:n + 1] = True"),
    ("x-up files mirrored", "body.py", '    "x": ((0, 1, 0), (1, 0, 0), (0, 0, -1)),',
     '    "x": ((0, 1, 0), (1, 0, 0), (0, 0, 1)),'),
    ("--up given and ignored", "cli.py", "    return Options(method=method, joint=joint, up=up,",
     "    return Options(method=method, joint=joint, up=None,"),
    ("numeric --units inverted", "body.py", '    return Inferred(value, "given (--units)"), f"{value:g} m"',
     '    return Inferred(1.0 / value, "given (--units)"), f"{value:g} m"'),
    ("the output's mode ignoring the umask", "bvh.py", "            mode = 0o666 & ~umask", "            mode = 0o644"),
    ("a median of one sample", "grounding/momentum.py", "    enough = counts >= 2", "    enough = counts >= 1"),
    ("floor work never asked for", "pipeline.py",
     "    if result.sinking.sum() * result.frame_time >= BELOW_FLOOR_SECONDS:",
     "    if result.sinking.sum() * result.frame_time >= 1e9:"),
    ("footholds under the floor kept", "grounding/terrain.py",
     "        out[members] = np.maximum(relative, 0.0)",
     "        out[members] = relative"),
    ("a surface stood on again never read", "grounding/terrain.py",
     "        near = np.linalg.norm(places[rows][:, None, :] - places[chain][None, :, :], axis=2) < reach",
     "        near = np.linalg.norm(places[rows][:, None, :] - places[chain][None, :, :], axis=2) < 0.0"),
    ("a capture's dropout left as it is", "grounding/signal.py",
     "        if b - a >= 2 and a > 0 and b < len(change) and change[b] > max(2.0 * change[a - 1], typical):",
     "        if False:"),
    ("legs let down over a seat's edge lift it", "grounding/footfall.py",
     "                                                   (seated, _off_the_seat(bottoms, floor, stepped_off)))",
     "                                                   (seated, stepped_off))"),
    ("a stance pushing harder than friction kept", "grounding/momentum.py", "    beyond &= free",
     "    beyond &= False"),
    ("loops never read", "pipeline.py", "LOOP_MATCH = 0.05", "LOOP_MATCH = 0.0"),
    ("a grip reported inclusive", "grounding/hanging.py", "            taken.append((a, b + 1))  # frames a..b held",
     "            taken.append((a, b))  # frames a..b held"),
    ("report ranges inclusive", "pipeline.py", '    text = ", ".join(f"{a}-{b}" for a, b in runs[:most])',
     '    text = ", ".join(f"{a}-{b - 1}" for a, b in runs[:most])'),
    ("ground() ignoring its keyword options", "__init__.py",
     "    return ground_motion(motion, replace(options or Options(), **overrides))",
     "    return ground_motion(motion, options or Options())"),
    ("joint positions not in metres", "pipeline.py",
     "        return positions * self.metres_per_unit if metres else positions", "        return positions"),
    ("parse_bvh refusing text", "bvh.py", '        data = data.encode("utf-8")', "        raise TypeError('text')"),
    ("the viewer's footprints off the sole", "view.py",
     "                soles = pads[:, 1] - np.broadcast_to(radii[columns], down.shape)[down]",
     "                soles = pads[:, 1] + 1.0"),
    ("an arm standing as a leg gets a knee", "body.py",
     "            if knee >= 0 and not _HAND_NAME.search(skeleton.joints[knee].name):",
     "            if knee >= 0:"),
    ("the seat left out of floor work", "body.py", "        if seat is not None:\n            points.append(seat)",
     "        if False:\n            points.append(seat)"),
    ("contact phases not merged across a flicker", "pipeline.py",
     "            if merged and a - merged[-1][1] <= gap and not grounding.airborne[merged[-1][1]:a].any():",
     "            if False:"),
    ("the started-in-air reading off", "grounding/flights.py", "def started_in_air(com_glued: np.ndarray,",
     "def _unused(com_glued: np.ndarray,"),
    ("a 20 fps take grounded at its own rate", "grounding/rate.py",
     "    if rate >= (CYCLE_BELOW_FPS if joins else UPSAMPLE_BELOW_FPS) or n_frames - first < MIN_FRAMES or smooth:",
     "    if rate >= 0 or n_frames - first < MIN_FRAMES or smooth:"),
    ("a 30 fps loop's cycle grounded at its own rate", "grounding/rate.py",
     "    if rate >= (CYCLE_BELOW_FPS if joins else UPSAMPLE_BELOW_FPS) or n_frames - first < MIN_FRAMES or smooth:",
     "    if rate >= UPSAMPLE_BELOW_FPS or n_frames - first < MIN_FRAMES or smooth:"),
    ("the interpolated result read a frame off", "grounding/rate.py",
     "    return np.concatenate([np.arange(first), first + k * np.arange(n_frames - first)])",
     "    return np.concatenate([np.arange(first), first + (k - 1) * np.arange(n_frames - first)])"),
    ("a coarse flight's rest never searched", "grounding/flights.py",
     "        if landing > solved[-1][1] + stance_frames:",
     "        if False:"),
    ("a push at 30 fps read over two central differences", "grounding/signal.py",
     "    if physics_window(dt) >= 5 or len(series) - first < 3:", "    if True:"),
    ("given units never checked against the flights", "pipeline.py",
     "        units_warning = _given_units_against_flights(body, solved_on, grounding, options)",
     "        units_warning = []"),
    ("a step up the flat floor calls a flight never searched across it", "grounding/terrain.py",
     "                                 took_off.get(b_start, b_start))", "                                 b_start)"),
    ("a take cut in the air falling at its landing's fastest frame", "grounding/flights.py",
     "        return n, float(np.median(step[n:n + impact]))", "        return n, float(step[n:n + impact].min())"),
    ("a landed body that never brakes", "grounding/flights.py",
     "    braking = np.minimum(FRICTION * gravity * dt * np.arange(stance), 0.5 * speed)",
     "    braking = np.zeros(stance)"),
    ("a manifest's no-flight row read as unknown", "evaluate.py",
     '    truth, body = truth_from(motion, truth_options or options, flights=(info or {}).get("flights"))',
     '    truth, body = truth_from(motion, truth_options or options, flights=(info or {}).get("flights") or None)'),
    ("a dancer's dip at a cut's start read as a landing", "grounding/flights.py",
     "    if small and abs(v_landing) > FALLS_AGREE * v_up:", "    if False:"),
    ("a small fall into a first landing floored at a frame's free fall", "grounding/flights.py",
     "    if fall < JITTER:  # a fall within", "    if small and v_up < gravity * dt:  # a fall within"),
    ("a swallowed flight's landing hiding the next take-off", "grounding/flights.py",
     "    if swallowed:  # its landing's impact hid", "    if False:  # its landing's impact hid"),
    ("a run's first landing read as its take-off", "grounding/footfall.py",
     "               or first_takeoff_is_a_landing(support.com_glued, flights, lever, feet, dt, first))",
     "               or None)"),
    ("the body's turning with its sign flipped", "grounding/momentum.py",
     "        acceleration += rate * np.array([1.0, -1.0]) * over_height",
     "        acceleration += rate * np.array([-1.0, 1.0]) * over_height"),
]


def run_one(name: str, relative: str, old: str, new: str, pytest_args: list[str]) -> tuple[bool, float]:
    with tempfile.TemporaryDirectory() as folder:
        src = Path(folder) / "src"
        shutil.copytree(ROOT / "src", src, ignore=shutil.ignore_patterns("__pycache__", "*.so"))
        target = src / "footfall" / relative
        text = target.read_text()
        if text.count(old) != 1:
            raise SystemExit(f"mutant {name!r}: its text is in {relative} {text.count(old)} times, not once")
        if name == "the started-in-air reading off":  # a stub in its place: never cut in the air
            new = "def started_in_air(*args, **kwargs):\n    return None\n\n\n" + new
        target.write_text(text.replace(old, new))
        env = dict(os.environ, PYTHONPATH=str(src), FOOTFALL_NO_SPEEDUPS="1")
        started = time.perf_counter()
        done = subprocess.run([sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider", *pytest_args,
                               *TESTS], cwd=ROOT, env=env, capture_output=True)
        return done.returncode != 0, time.perf_counter() - started


def main() -> int:
    killed = 0
    for name, relative, old, new in MUTANTS:
        dead, seconds = run_one(name, relative, old, new, sys.argv[1:])
        killed += dead
        print(f"{'killed  ' if dead else 'SURVIVED'} {name} ({relative}, {seconds:.0f} s)", flush=True)
    share = killed / len(MUTANTS)
    print(f"{killed} of {len(MUTANTS)} mutants killed ({100 * share:.0f} %; target {100 * KILL_TARGET:.0f} %)")
    return 0 if share >= KILL_TARGET else 1


if __name__ == "__main__":
    sys.exit(main())
