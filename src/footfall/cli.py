"""footfall's command line (typer). Thin: it parses options, calls the library, reports.

Human-readable messages go to stderr, so ``-o -`` can stream BVH on stdout.
Exit codes: 0 done, 1 a file could not be processed, 2 usage error.
"""

from __future__ import annotations

import json
import os
import sys
import time
import tomllib
from pathlib import Path
from typing import List, Optional

import typer

from . import __version__, bvh
from .body import UNIT_NAMES, UNITS_TO_M, _signed, choose_carrier, up_axis_name
from .bvh import BvhError
from .grounding import METHODS
from .grounding.rate import CYCLE_BELOW_FPS, UPSAMPLE_BELOW_FPS
from .pipeline import Options, counted, ground_motion, ranges_text, strip_parts

app = typer.Typer(
    add_completion=False,
    no_args_is_help=True,
    rich_markup_mode="rich",
    context_settings={"help_option_names": ["-h", "--help"]},
    help="Put the missing ground translation back into BVH motion.\n\n"
         "footfall finds what touches the floor, pins it so it does not slide, carries the body "
         "through jumps ballistically, and writes the root translation channels.\n\n"
         "Example: [bold]footfall ground walk_in_place.bvh -o walk.bvh[/bold]",
)

UNITS_HELP = f"File units: {'|'.join(UNITS_TO_M)}|auto (any case), or metres per file unit (e.g. 0.01)."
UP_HELP = ("The file's up axis: y, -y, z, -z, x or -x (a minus sign for a file whose up points along the axis's "
           "negative side, as Y-down exports do). Default: inferred from the legs, checked against the head.")


def _err(message: str) -> None:
    sys.stderr.write(message.rstrip("\n") + "\n")


def _fail(message: str, code: int = 1) -> "typer.Exit":
    _err(f"footfall: {message}")
    return typer.Exit(code)


# the grounding's options, shared by ground, plot and view (so each draws what ground writes)
_METHOD = typer.Option("footfall", "--method", "-m", help=f"Grounding method: {', '.join(METHODS)} (the paper's two are references).")
_JOINT = typer.Option(None, "--joint", help="Joint that carries the translation (default: the ROOT, or the child below a static ROOT).")
_UP = typer.Option(None, "--up", help=UP_HELP)
_UNITS = typer.Option(None, "--units", help=UNITS_HELP + " Default: inferred from the body's size (hip height, or leg length) and, where two units give a human's, from its motion (flights against gravity, a gait's stride); the report's units line says how.")
_FPS = typer.Option(None, "--fps", help="Frame rate, when the header's Frame Time is wrong (ground warns, naming a likely rate, when the motion looks played too fast: the supported body falls faster than gravity).")
_GROUND_HEIGHT = typer.Option(0.0, "--ground", help="Floor height in metres. It meets 1.5 cm of plantar tissue under the lowest foot joint (--ground -0.015 puts the joint itself on the floor at 0).")
_CONTACTS = typer.Option(None, "--contacts", help="Contact points. auto: the feet, and the knees, hands, elbows and seat too where the feet alone leave the body under the floor (kneeling, crawling, sitting); feet: the ankle, ball and toe tip pads only; ends: every End Site (the paper's default); all: feet, knees, hands, elbows and seat throughout. Default: auto; ends for the paper methods.")
_TPOSE = typer.Option(None, "--tpose/--no-tpose", help="Frame 0 is a reference pose to leave out (default: detected, as is a blend-in from the rest pose; --no-tpose keeps every frame).")
_SOLE = typer.Option(0.0, "--sole", help="Metres of sole (a shoe) under the foot joints: lifts the body by it and rolls the feet on it. Default 0: 1.5 cm of plantar tissue under the lowest foot joint touches the floor (--ground -0.015 puts the joint itself there).")
_SMOOTH = typer.Option(None, "--smooth/--no-smooth", help="Smooth the motion at 6 Hz before grounding (default: only when it jitters from frame to frame beyond what motion explains, as pose estimation does; the report says so).")
_HANG = typer.Option(True, "--hang/--no-hang", help="Let the hands hold a body that hangs from them (a bar, monkey bars): where both hands are at the chin or above and keep their distance, and the feet's path would push the body harder than friction allows, the hands hold still instead (the report's hanging line); and a seat a body that sits on an edge, legs dangling (its centre of mass far off its feet: the seated line). --no-hang keeps the feet's path and height.")
_HOLD_TOES = typer.Option(False, "--hold-toes/--no-hold-toes", help="Hold planted toes still: where a toe joint stands at the floor and moves slowly, the body moves so that it does not slide, and the heel's roll gives way (the report's toes line). For animation, where a sliding toe shows: less skating for a little more drift, since a capture's own toes slide and the default follows them (docs/decisions.md, 'Skating against drift', measures both).")
_LOOP = typer.Option(None, "--loop/--no-loop", help="Ground the clip as one cycle of a loop (a game's walk or run cycle): the phase across the join is one flight or one stance, the same speed on both sides, and the report gives the stride. Default: when the last pose meets the first.")
_FLOOR = typer.Option("auto", "--floor", help="auto: where the feet stand at distinct heights (steps, boxes, a platform), each foothold is the floor under that foot (the report's terrain line); flat: one floor at --ground; terrain: footholds even where one floor explains the motion as well.")

CONFIG_COMMANDS = ("ground", "plot", "view", "eval", "info", "strip")  # the commands a configuration file sets options of


def _config_defaults(group) -> tuple[dict, str | None]:
    """Options from footfall.toml or [tool.footfall] in pyproject.toml (working folder); flags win.
    Keys are the flags' long names (``hold-toes`` or ``hold_toes``). Top-level keys go to every
    command that has the option, a [ground] (etc.) table to that command only. ``group`` is the
    click group whose commands' options are checked: a key that no command has is an error (a
    typo must not pass unseen).
    Returns the defaults per command and the file (and table) they came from."""
    for name, section in (("footfall.toml", None), ("pyproject.toml", ("tool", "footfall"))):
        path = Path(name)
        if not path.is_file():
            continue
        try:
            data = tomllib.loads(path.read_text())
        except (tomllib.TOMLDecodeError, OSError, UnicodeDecodeError) as error:
            raise _fail(f"{name}: cannot read the configuration: {error}", 2)
        for key in section or ():
            data = data.get(key, {})
        if not data:
            continue
        where = f"{name}{' [' + '.'.join(section) + ']' if section else ''}"
        table = {k.replace("-", "_"): v for k, v in data.items() if not isinstance(v, dict)}
        tables = {command: {k.replace("-", "_"): v for k, v in sub.items()}
                  for command, sub in data.items() if isinstance(sub, dict)}
        return _checked_config(where, table, tables, group), where
    return {}, None


def _checked_config(where: str, table: dict, tables: dict, group) -> dict:
    """The per-command defaults, keyed by each option's parameter name (``--ground`` is
    ``ground_height``); a key no command has, or a table for no command, fails with a hint."""
    names = {}  # command -> {key as written in the file: parameter name}
    flags = {}  # command -> the keys to suggest: the long flags' names
    for command in CONFIG_COMMANDS:
        if command not in group.commands:
            continue
        names[command], flags[command] = {}, set()
        for param in group.commands[command].params:
            if param.param_type_name == "option":
                names[command][param.name] = param.name
                for flag in param.opts:
                    if flag.startswith("--"):
                        names[command][flag[2:].replace("-", "_")] = param.name
                        flags[command].add(flag[2:].replace("-", "_"))
    for command in tables:
        if command not in names:
            raise _fail(f"{where}: no table [{command}]: the file sets options of {', '.join(names)}", 2)
    every = set().union(*(set(n) for n in names.values()))
    every_flag = set().union(*flags.values())
    for command, keys in [(None, table)] + list(tables.items()):
        known = every if command is None else set(names[command])
        suggested = every_flag if command is None else flags[command]
        for key in keys:
            if key not in known:
                import difflib

                close = difflib.get_close_matches(key, sorted(suggested), n=1)
                hint = f" (did you mean {close[0].replace('_', '-')!r}?)" if close else ""
                scope = f" of {command}" if command else ""
                shown = sorted(k.replace("_", "-") for k in suggested)
                raise _fail(f"{where}: unknown option {key.replace('_', '-')!r}{scope}{hint}; "
                            f"options: {', '.join(shown)}", 2)
    out = {}
    for command, aliases in names.items():
        given = {**{k: v for k, v in table.items() if k in aliases}, **tables.get(command, {})}
        out[command] = {aliases[k]: v for k, v in given.items()}
    return out


@app.callback(invoke_without_command=True)
def main(ctx: typer.Context,
         version: bool = typer.Option(False, "--version", help="Print the version and exit.")) -> None:
    if version:
        typer.echo(f"footfall {__version__}")
        raise typer.Exit(0)
    if ctx.invoked_subcommand is None:
        typer.echo(ctx.get_help())
        raise typer.Exit(0)
    defaults, where = _config_defaults(ctx.command)
    if where:
        _validate_config(defaults, where)
    ctx.default_map = {**defaults, **(ctx.default_map or {})}
    ctx.meta["footfall.config"] = where
    used = defaults.get(ctx.invoked_subcommand) or {}
    if used and ctx.invoked_subcommand == "eval":  # scores under options nobody typed: say so
        _err(f"footfall: options from {where}: " + ", ".join(f"{k.replace('_', '-')} = {v!r}" for k, v in used.items()))


_CHECKED_BY_OPTIONS = {"contacts": "contacts", "floor": "floor", "sole": "sole", "ground_height": "ground"}  # key: field


def _validate_config(defaults: dict, where: str) -> None:
    """A configured value the flag would refuse is refused naming the file (a typo in
    footfall.toml must not read as one on the command line)."""
    for command, values in defaults.items():
        for key, value in values.items():
            problem = None
            if key == "method" and value not in METHODS:
                problem = f"use one of: {', '.join(METHODS)}"
            elif key in _CHECKED_BY_OPTIONS:  # the values Options refuses, as it says
                try:
                    Options(**{_CHECKED_BY_OPTIONS[key]: value})
                except (TypeError, ValueError) as error:
                    problem = str(error)
            elif key == "up":
                try:
                    up_axis_name(str(value))
                except ValueError as error:
                    problem = str(error)
            elif key == "units" and not (isinstance(value, (int, float)) and value > 0) and \
                    str(value).lower() not in tuple(UNITS_TO_M) + ("auto",):
                try:
                    if float(value) <= 0:
                        raise ValueError
                except (TypeError, ValueError):
                    problem = f"use {'|'.join(UNITS_TO_M)}|auto or metres per unit"
            elif key == "fps" and not (isinstance(value, (int, float)) and value > 0):
                problem = "a frame rate is a positive number"
            if problem:
                shown = _CHECKED_BY_OPTIONS.get(key, key).replace("_", "-")  # as the file (and the flag) has it
                raise _fail(f"{where}: {shown} = {value!r} ({command}): {problem}", 2)


def _credit_config(ctx: typer.Context, summary: dict) -> dict:
    """The report's "given (--units)" says "given (units in footfall.toml)" where the value came
    from the configuration file, not a flag: a forgotten file must not pass for a typed flag."""
    where = ctx.meta.get("footfall.config")
    if not where:
        return summary
    changes = {}
    for param in ctx.command.params:
        source = ctx.get_parameter_source(param.name)
        if source is not None and source.name == "DEFAULT_MAP":
            for flag in param.opts + param.secondary_opts:
                if flag.startswith("--"):
                    changes[f"given ({flag})"] = f"given ({flag[2:]} in {where})"
    if not changes:
        return summary
    out = dict(summary)
    for key, value in summary.items():
        if isinstance(value, str):
            for old, new in changes.items():
                value = value.replace(old, new)
            out[key] = value
    return out


def _read(path: str, debug: bool = False) -> bvh.Motion:
    if path == "-":
        return bvh.parse_bvh(sys.stdin.buffer.read(), path="<stdin>")
    return bvh.load(path)


def _options(*, method: str = "footfall", joint: str | None = None, up: str | None = None, units: str | None = None,
             fps: float | None = None, ground_height: float = 0.0, contacts: str | None = None,
             tpose: bool | None = None, sole: float = 0.0, smooth: bool | None = None, hang: bool = True,
             hold_toes: bool = False, floor: str = "auto", loop: bool | None = None) -> Options:
    """The grounding options of one command, each checked: a wrong value exits 2 with what is accepted."""
    if method not in METHODS:
        raise _fail(f"unknown --method {method!r}; use one of: {', '.join(METHODS)}", 2)
    if up is not None:
        try:
            up = up_axis_name(up)
        except ValueError as error:
            raise _fail(str(error).replace("unknown up axis", "unknown --up"), 2)
    if isinstance(units, str) and units.lower() in tuple(UNITS_TO_M) + ("auto",):
        units = units.lower()  # --units CM is cm
    if units is not None and units != "auto" and units not in UNITS_TO_M:
        try:
            if float(units) <= 0:
                raise ValueError
        except ValueError:
            raise _fail(f"unknown --units {units!r}; use {'|'.join(UNITS_TO_M)}|auto or metres per unit", 2)
    if fps is not None and fps <= 0:
        raise _fail("--fps must be positive", 2)
    if hold_toes and method != "footfall":
        raise _fail(f"--hold-toes is footfall's own (the paper's methods pin one point as written), not {method}'s", 2)
    try:  # the values no option takes (Options says which)
        return Options(method=method, joint=joint, up=up, units=None if units == "auto" else units, fps=fps,
                       ground=ground_height, contacts=None if contacts == "auto" else contacts, tpose=tpose, sole=sole,
                       smooth=smooth, hang=hang, hold_toes=hold_toes, floor=floor, loop=loop)
    except ValueError as error:
        raise _fail(str(error), 2)


def _describe(summary: dict, output: str) -> str:
    phases = sum(len(v) for v in summary["contact_phases"].values())
    lines = [
        f"{summary['file']} -> {output}",
        f"  frames      {summary['frames']} at {summary['fps']:g} fps ({summary['duration_s']:.2f} s; {summary['fps_how']});"
        " 0-based, a range a-b from frame a up to b",
        f"  units       {UNIT_NAMES.get(summary['units'], summary['units'])}: {summary['units_how']}",
        f"  up axis     {_signed(summary['up'])}: {summary['up_how']}",
        f"  carrier     {summary['carrier']}: {summary['carrier_how']}",
    ]
    if summary.get("interpolated_to_fps"):
        lines.append(f"  rate        grounded on the pose interpolated to {summary['interpolated_to_fps']:g} fps, read back at "
                     f"the file's frames (below {UPSAMPLE_BELOW_FPS:g} fps, a loop's cycle below {CYCLE_BELOW_FPS:g}: a run's "
                     "flight spans only a few frames there, a touch-down a frame or less)")
    if summary["reference_frame"] is not None or summary.get("motion_start"):
        lines.append(f"  reference   {summary['reference_how']}")
    if summary.get("rest_pose_stands") is False:
        lines.append(f"  rest pose   {summary['rest_pose_how']}")
    if summary.get("toes_added"):
        lines.append(f"  toes        added ahead of the ball on {', '.join(summary['toes_added'])} "
                     "(the feet end at the ball, with no toe tip: push-off pivots about the toes' tip)")
    if summary.get("smoothed_how"):
        how = ("given (--smooth)" if summary.get("smoothed_how") == "given" else
               f"the input jitters {summary['input_jitter_mm']:g} mm frame to frame (pose estimation?)")
        lines.append(f"  smoothing   at 6 Hz before grounding: {how}")
    lines += [
        f"  method      {summary['method']}",
        f"  floor       {summary['floor_how']}",
    ]
    if summary.get("heel_pad_how") and summary.get("heel_pad_m") is not None:
        lines.append(f"  heel pads   {100 * summary['heel_pad_m']:.1f} cm under the ankles: {summary['heel_pad_how']}")
    if summary.get("contacts_how", "").startswith("feet, and"):
        lines.append(f"  floor work  {summary['contacts_how'][len('feet, and '):]}")
    lines += [
        f"  contacts    {counted(phases, 'foot contact phase')}; {counted(len(summary['flights']), 'flight')}"
        + (f" (frames {ranges_text(summary['flights'], 6)})" if summary["flights"] else ""),
    ]
    if summary.get("loop"):
        loop = summary["loop"]
        lines.append(f"  loop        stride {loop['stride_m']:.2f} m, {loop['speed_mps']:.2f} m/s: the last pose meets the "
                     f"first, so the clip was grounded as one cycle of {loop['period_frames']} frames between two "
                     "more (--no-loop grounds it as a take)")
    if summary.get("starts_in_air") or summary.get("ends_in_air"):
        ends = [f"starts in the air, falling to its first landing at frame {summary['flights'][0][1]}"
                if summary.get("starts_in_air") else None,
                f"ends in the air, from frame {summary['flights'][-1][0]} on" if summary.get("ends_in_air") else None]
        lines.append(f"  in the air  the take {' and '.join(e for e in ends if e)} (cut mid-flight?)")
    if summary.get("grips"):
        grips = summary["grips"]
        lines.append(f"  hanging     from the hands in {counted(len(grips), 'phase')} (frames {ranges_text(grips, 6)}): "
                     "both hands at the chin or above holding their distance, where the feet would swing the body "
                     "harder than friction allows or it would fall; they hold its height too, and let go above the "
                     "floor it falls" + (f"; the take starts hanging, its feet {summary['starts_hanging_m']:.2f} m over "
                                         "the floor (no stance before tells how high: as high as its release's fall "
                                         "to the landing after it says, no lower than its feet allow)"
                                         if summary.get("starts_hanging_m") is not None else ""))
    if summary.get("seats"):
        seats = summary["seats"]
        lines.append(f"  seated      in {counted(len(seats), 'phase')} (frames {ranges_text(seats, 6)}): "
                     "the centre of mass far outside what the feet stand on for 0.5 s or more, the body not "
                     "falling as it would: a seat carries it (an edge, legs dangling) and holds its height")
    if summary.get("within_friction"):
        kept = summary["within_friction"]
        stretches = "1 stretch" if len(kept) == 1 else f"{len(kept)} stretches"
        lines.append(f"  friction    the path kept within friction in {stretches} (frames {ranges_text(kept, 6)}): pinned, the body "
                     "would have been pushed sideways harder than any floor's friction (1 g of its weight) by a foot that "
                     "was not carrying it, so it keeps the velocity it had either side")
    if summary.get("footholds"):
        heights = [h["height_m"] for h in summary["footholds"]]
        lines.append(f"  terrain     {counted(len(heights), 'foothold')}, {min(heights):.2f} to {max(heights):.2f} m above the floor: "
                     "the feet stand at distinct heights (steps, boxes); --floor flat keeps one floor")
    if summary.get("toes_held_frames"):
        lines.append(f"  toes held   still in {counted(summary['toes_held_frames'], 'frame')} (--hold-toes): where they stand "
                     "planted at the floor, the body moves so they do not slide")
    lines += [
        f"  travelled   {summary['distance_m']:.2f} m along the path, {summary['net_displacement_m']:.2f} m net",
    ]
    if summary.get("input_travel_m", 0.0) > 0.01:
        lines.append(f"  replaced    the input's own translation, which travelled {summary['input_travel_m']:.2f} m "
                     "(footfall reads only the pose)")
    lines += [
        f"  time        {summary['seconds']:.3f} s",
    ]
    lines += [f"  warning     {w}" for w in summary["warnings"]]
    return "\n".join(lines)


def _ground_one(source: str, target: str, options: Options, force: bool, in_place: bool) -> dict:
    """Ground one file; returns its summary (raises BvhError/OSError/ValueError on failure)."""
    started = time.perf_counter()
    # the value table goes once the kinematics are done: the writer needs only the text and
    # the carrier's columns (no reference to the motion is kept here, so it is freed then)
    result = ground_motion(_read(source), options, release=True)
    if target == "-":
        for part in result.parts():
            sys.stdout.buffer.write(part)
        sys.stdout.buffer.flush()
    else:
        if source != "-" and os.path.exists(target) and os.path.samefile(source, target) and not in_place:
            raise ValueError(f"{target}: the output is the input; footfall never overwrites its input "
                             "unless --in-place is given")
        if os.path.exists(target) and not force and not in_place:
            raise ValueError(f"{target} exists; add --force to replace it")
        bvh.write_atomic(result.parts(), target)  # its folder made where missing
    summary = result.summary()
    summary["file"] = source
    summary["output"] = target
    summary["seconds"] = round(time.perf_counter() - started, 4)
    return summary


def _batch_job(args):
    source, target, options, force, in_place = args
    try:
        return source, _ground_one(source, target, options, force, in_place), None
    except Exception as error:  # noqa: BLE001 - one file's failure must not stop the batch
        return source, None, _one_line(error, source)


EXPECTED_ERRORS = (BvhError, OSError, ValueError, KeyError)


def _one_line(error: BaseException, source: str) -> str:
    if isinstance(error, KeyError) and not (error.args and isinstance(error.args[0], str) and " " in error.args[0]):
        error = RuntimeError(f"KeyError: {error}")  # a bare key is footfall's bug, not the user's words
    if not isinstance(error, EXPECTED_ERRORS):  # a bug in footfall: still one line, and how to see more
        return f"{source}: internal error ({type(error).__name__}: {error}); run with --debug for the traceback"
    if isinstance(error, BvhError):
        return error.describe() if error.path else f"{source}: {error.describe()}"
    if isinstance(error, OSError):
        return f"{error.filename or source}: {error.strerror or error}"
    text = str(error).strip("'\"")
    return text if text.startswith(source) else f"{source}: {text}"


def _file_failure(error: BaseException, source: str, debug: bool) -> str:
    """The one line a failed file gets; with --debug, the traceback instead (the error is raised on)."""
    if debug:
        raise error
    return _one_line(error, source)


def _matches(item: str) -> list[str]:
    """The paths an input names: itself where it exists, else its glob's matches (maybe none)."""
    import glob

    return [item] if os.path.exists(item) else sorted(glob.glob(item, recursive=True))


def _check_inputs(inputs: list[str]) -> None:
    """Fail on the first input (not stdin's "-") that names nothing: a mistyped file name is told
    as such, not as a batch's missing output folder."""
    for item in inputs:
        if item != "-" and not _matches(item):
            raise _fail(f"{item}: no such file or folder", 1)


def _expand(inputs: list[str], written: bool = True) -> list[tuple[str, str]]:
    """(file, path relative to its input root) for files, folders (recursive) and globs; a file
    named twice (by two inputs, or a glob and a folder) once. Where the files are ``written``
    under an output folder, two that would be written to the same path there (a/walk.bvh and
    b/walk.bvh, given as files) fail the batch before anything is: the second would silently
    replace the first."""
    out, seen, writers = [], set(), {}
    for item in inputs:
        matches = _matches(item)
        if not matches:
            raise _fail(f"{item}: no such file or folder", 1)
        for match in matches:
            if os.path.isdir(match):
                found = [(str(path), str(path.relative_to(match))) for path in sorted(Path(match).rglob("*"))
                         if path.suffix.lower() == ".bvh" and path.is_file()]
            else:
                found = [(match, os.path.basename(match))]
            for source, relative in found:
                if os.path.realpath(source) in seen:
                    continue
                seen.add(os.path.realpath(source))
                if written and relative in writers:
                    raise _fail(f"{writers[relative]} and {source} would both be written as {relative}: give "
                                "their folder instead (a folder's files keep their subfolders under -o), or "
                                "run them apart", 2)
                writers[relative] = source
                out.append((source, relative))
    return out


@app.command(epilog="Examples:\n\n  footfall ground walk_in_place.bvh -o walk.bvh\n\n"
                    "  footfall ground captures/ -o grounded/ --jobs 4 --report report.jsonl\n\n"
                    "  footfall ground captures/*.bvh --in-place\n\n"
                    "  cat a.bvh | footfall ground - -o - > b.bvh\n\n"
                    "  footfall ground take.bvh -o out.bvh --units cm --up z --fps 30\n\n"
                    "Frames are 0-based; every range (flights, contact phases, grips, seats, footholds), in the "
                    "report as in the JSON, is [start, stop): 'frames 11-44' is 11 up to 43.")
def ground(
    ctx: typer.Context,
    inputs: List[str] = typer.Argument(..., help="BVH files, folders (searched recursively), globs, or - for stdin."),
    output: Optional[str] = typer.Option(None, "-o", "--output", help="Output file (one input), folder (several), or - for stdout."),
    method: str = _METHOD,
    joint: Optional[str] = _JOINT,
    up: Optional[str] = _UP,
    units: Optional[str] = _UNITS,
    fps: Optional[float] = _FPS,
    ground_height: float = _GROUND_HEIGHT,
    contacts: Optional[str] = _CONTACTS,
    tpose: Optional[bool] = _TPOSE,
    sole: float = _SOLE,
    smooth: Optional[bool] = _SMOOTH,
    hang: bool = _HANG,
    hold_toes: bool = _HOLD_TOES,
    loop: Optional[bool] = _LOOP,
    floor: str = _FLOOR,
    force: bool = typer.Option(False, "--force", "-f", help="Replace an existing output file."),
    in_place: bool = typer.Option(False, "--in-place", help="Write each result over its input file (one file, or several: files, folders, globs)."),
    jobs: int = typer.Option(0, "--jobs", "-j", help="Parallel processes for several files; 0, the default, is one per CPU."),
    report: Optional[Path] = typer.Option(None, "--report", help="Write one JSON object per file to this .jsonl file."),
    plot: Optional[str] = typer.Option(None, "--plot", help="Also draw the result to this image: a .png (or .svg, .pdf, .jpg) file, or a folder (needs matplotlib)."),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="Print nothing but errors."),
    debug: bool = typer.Option(False, "--debug", help="Show the traceback of an error."),
) -> None:
    """Ground BVH files: fill in the carrier joint's translation so the body travels over the floor."""
    options = _options(method=method, joint=joint, up=up, units=units, fps=fps, ground_height=ground_height,
                       contacts=contacts, tpose=tpose, sole=sole, smooth=smooth, hang=hang, hold_toes=hold_toes,
                       floor=floor, loop=loop)
    if output is None and not in_place:
        raise _fail("give an output with -o OUT (or --in-place to overwrite the input)", 2)
    if output is not None and output.startswith("-") and output != "-":
        _check_output(output, force)
    if plot is not None:
        plot = Path(_drawing_output(plot, inputs[0] if len(inputs) == 1 else None, IMAGE_SUFFIXES, "--plot", force))
    if report is not None:
        _check_output(str(report), force, "--report")
    _check_inputs(inputs)
    single = len(inputs) == 1 and (inputs[0] == "-" or os.path.isfile(inputs[0]))
    if plot is not None and not (single and inputs[0] != "-"):
        raise _fail("--plot draws one input file; for stdin or several files, plot an output: "
                    "footfall plot OUT.bvh -o OUT.png", 2)
    if single:
        source = inputs[0]
        target = source if in_place and output is None else output
        if target not in (None, "-") and os.path.isdir(target):  # -o FOLDER: the same name inside it
            target = os.path.join(target, "stdin.bvh" if source == "-" else os.path.basename(source))
        try:
            summary = _credit_config(ctx, _ground_one(source, target, options, force, in_place))
        except Exception as error:  # noqa: BLE001 - one line, never a traceback (unless --debug)
            raise _fail(_file_failure(error, source, debug), 1)
        if plot:
            _plot(source if source != "-" else None, None, plot, options)
        if not quiet:
            _err(_describe(summary, target))
        if report:
            _write_report(report, [summary])
        return
    if "-" in inputs:
        raise _fail("stdin ('-') is one input: ground it alone (footfall ground - -o OUT.bvh)", 2)
    if jobs < 0:
        raise _fail(f"--jobs is the number of processes, 0 for one per CPU, not {jobs}", 2)
    if in_place and output is None:  # each file written over itself
        files = _expand(inputs, written=False)
        if not files:
            raise _fail("no .bvh files found in the inputs", 1)
        _run_batch(files, None, options, True, jobs or os.cpu_count() or 1, report, quiet,
                   credit=lambda summary: _credit_config(ctx, summary))
        return
    if output is None or output == "-":
        raise _fail("several inputs need an output folder: -o OUTDIR (or --in-place)", 2)
    if output.lower().endswith(".bvh") and not os.path.isdir(output):
        raise _fail(f"several inputs need an output folder, and {output!r} names a .bvh file: -o OUTDIR", 2)
    files = _expand(inputs)
    if not files:
        raise _fail("no .bvh files found in the inputs", 1)
    _run_batch(files, Path(output), options, force, jobs or os.cpu_count() or 1, report, quiet,
               credit=lambda summary: _credit_config(ctx, summary))


def _run_batch(files, outdir: Path | None, options: Options, force: bool, jobs: int, report, quiet: bool,
               credit=lambda summary: summary) -> None:
    """Ground ``files`` ((source, relative path) pairs) under ``outdir``, or each over itself
    where ``outdir`` is None (--in-place), ``jobs`` at a time; a table, the report, exit 1 if any failed."""
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn
    from rich.table import Table

    console = Console(stderr=True, quiet=quiet)
    in_place = outdir is None  # only then may a target be its source (_ground_one refuses it otherwise)
    tasks = [(source, source if in_place else str(outdir / relative), options, force, in_place) for source, relative in files]
    existing = {target for _, target, _, _, _ in tasks if Path(target).exists()}
    done, failed, rows = 0, 0, []
    started = time.perf_counter()
    with Progress(TextColumn("grounding"), BarColumn(), MofNCompleteColumn(), TextColumn("{task.fields[failed]} failed"),
                  TimeRemainingColumn(), console=console, transient=True) as progress:
        bar = progress.add_task("ground", total=len(tasks), failed=0)
        results = []

        def finished(result) -> None:
            nonlocal failed
            results.append(result)
            failed += result[2] is not None
            progress.update(bar, advance=1, failed=failed)

        interrupted = False
        try:
            if jobs > 1 and len(tasks) > 1:
                _parallel(tasks, min(jobs, len(tasks)), finished)
            else:
                for task in tasks:
                    finished(_batch_job(task))
        except KeyboardInterrupt:  # one Ctrl-C: stop now, and report what finished
            interrupted = True
    if interrupted:
        if in_place:  # beside each input written over itself: its own temporary file only
            for _, target, _, _, _ in tasks:
                _remove_partial(Path(target).parent, f".{Path(target).name}.*.tmp")
        else:
            _remove_partial(outdir)
        _remove_unreported(tasks, results, existing)  # an input written over itself is never removed: it existed
        _err(f"footfall: interrupted: {len(results)} of {len(tasks)} files done, the others not written "
             "(none half-written)" + (f"; {report} has the finished ones" if report else ""))
    order = {source: k for k, (source, _) in enumerate(files)}
    results.sort(key=lambda r: order[r[0]])
    done = f"{len(results)} of {counted(len(tasks), 'file')} (interrupted)" if interrupted else counted(len(tasks), 'file')
    table = Table(title=f"footfall: {done}, {failed} failed, {time.perf_counter() - started:.1f} s")
    for column in ("file", "frames", "units", "flights", "distance m", "status"):
        table.add_column(column)
    for source, summary, error in results:
        if error:
            _err(f"footfall: {error}")
            rows.append({"file": source, "error": error})
            table.add_row(source, "-", "-", "-", "-", "[red]failed[/red]")
        else:
            rows.append(credit(summary))
            table.add_row(source, str(summary["frames"]), summary["units"], str(len(summary["flights"])),
                          f"{summary['distance_m']:.2f}", "ok")
    console.print(table)
    if report:
        _write_report(report, rows)
    if interrupted:
        raise typer.Exit(130)
    if failed:
        raise typer.Exit(1)


def _ignore_interrupts() -> None:  # in each worker: Ctrl-C is the parent's to handle, once
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _parallel(tasks: list, workers: int, finished) -> None:
    """Run _batch_job over ``tasks`` in a process pool, calling ``finished`` as each completes; on
    Ctrl-C the pending ones are cancelled and the running ones stopped at once."""
    from concurrent.futures import ProcessPoolExecutor, as_completed  # only for --jobs

    pool = ProcessPoolExecutor(max_workers=workers, initializer=_ignore_interrupts)
    try:
        for future in as_completed([pool.submit(_batch_job, task) for task in tasks]):
            finished(future.result())
    except KeyboardInterrupt:
        processes = list(getattr(pool, "_processes", {}).values())
        pool.shutdown(wait=False, cancel_futures=True)
        for process in processes:
            process.terminate()
        for process in processes:
            process.join(timeout=1)
        raise
    pool.shutdown()


def _remove_partial(folder: Path, pattern: str | None = None) -> None:
    """The temporary files of outputs stopped mid-write (bvh.write_atomic's, '.NAME.*.tmp'): all
    of them under an output folder, or those matching ``pattern`` in ``folder`` alone."""
    for path in (folder.glob(pattern) if pattern else folder.rglob(".*.tmp")) if folder.is_dir() else ():
        try:
            path.unlink()
        except OSError:
            pass


def _remove_unreported(tasks: list, results: list, existing: set) -> None:
    """The outputs a worker finished writing as the interrupt came, before its result reached
    the batch: new files the report cannot list are removed, so that it lists every file written
    (one that was there before the batch, replaced with --force, stays)."""
    reported = {source for source, _, _ in results}
    for source, target, *_ in tasks:
        if source not in reported and target not in existing:
            try:
                Path(target).unlink()
            except OSError:
                pass


def _write_report(path: Path, rows: list[dict]) -> None:
    text = "".join(json.dumps(row, default=float) + "\n" for row in rows)
    bvh.write_atomic(text.encode(), path)


def _plot(source: str | None, truth: str | None, png: Path, options: Options = Options(),
          recompute: bool = False) -> str:
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        raise _fail("plots need matplotlib: pip install 'footfall[plot]'", 1)
    from .plot import plot_files

    return plot_files(source, truth, png, options, recompute) if source else ""


def _check_output(output: str, force: bool, what: str = "output") -> None:
    """An output name that reads as a flag (-o -q) is refused; an existing file needs --force."""
    if output.startswith("-") and output != "-":
        raise _fail(f"{what} {output!r} starts with '-', as a flag does; to mean a file of that name write ./{output}", 2)
    if output != "-" and os.path.isfile(output) and not force:
        raise _fail(f"{output} exists; add --force to replace it", 1)


def _no_stdin(command: str, *paths: str | None) -> None:
    """plot and view read files by name: "-" (stdin) is told so, not looked for as a file named "-"."""
    if "-" in paths:
        raise _fail(f"{command} reads BVH files by name, not stdin ('-'): write it to a file first "
                    "(footfall ground - -o take.bvh)", 2)


IMAGE_SUFFIXES = (".png", ".svg", ".pdf", ".jpg", ".jpeg")  # what plot writes (matplotlib, by the name)
PAGE_SUFFIXES = (".html", ".htm")  # what view writes


def _drawing_output(output: str, source: str | None, suffixes: tuple[str, ...], what: str, force: bool) -> str:
    """The file plot (an image) or view (a page) writes for ``-o``, checked as _check_output
    checks every output: in a folder (one that exists, or a name ending in /), the input's name
    with the first of ``suffixes``; else the name given, which must end in one of them. A name
    without one had ".png" added by matplotlib while the report named the file without it (-o
    out/ wrote out.png), and view wrote its page to x.png."""
    _check_output(output, True, what)  # a name read as a flag; whether the file exists, below
    if output.endswith(("/", os.sep)) or os.path.isdir(output):
        stem = "stdin" if source in (None, "-") else Path(source).stem
        output = os.path.join(output, stem + suffixes[0])
    elif Path(output).suffix.lower() not in suffixes:
        raise _fail(f"{what} {output!r}: name it {', '.join(suffixes[:-1])} or {suffixes[-1]}, or give a folder", 2)
    _check_output(output, force, what)
    return output


@app.command(epilog="Examples:\n\n  footfall plot grounded.bvh -o grounded.png\n\n"
                    "  footfall plot in_place.bvh capture_with_translation.bvh -o check.png\n\n"
                    "A file with a translation of its own (one footfall wrote) is drawn with it; its contacts and "
                    "flights are footfall's on it, with the same options and footfall.toml as ground.")
def plot(
    ctx: typer.Context,
    path: str = typer.Argument(..., help="A BVH file: as footfall wrote it, or in place (then grounded now)."),
    truth: Optional[str] = typer.Argument(None, help="Optional: the same take with its true translation."),
    output: str = typer.Option(..., "-o", "--output", help="Image to write: a .png (or .svg, .pdf, .jpg) file, or a folder (the input's name, .png)."),
    method: str = _METHOD,
    joint: Optional[str] = _JOINT,
    up: Optional[str] = _UP,
    units: Optional[str] = _UNITS,
    fps: Optional[float] = _FPS,
    ground_height: float = _GROUND_HEIGHT,
    contacts: Optional[str] = _CONTACTS,
    tpose: Optional[bool] = _TPOSE,
    sole: float = _SOLE,
    smooth: Optional[bool] = _SMOOTH,
    hang: bool = _HANG,
    hold_toes: bool = _HOLD_TOES,
    loop: Optional[bool] = _LOOP,
    floor: str = _FLOOR,
    recompute: bool = typer.Option(False, "--recompute", help="Draw footfall's path even where the file has its own translation."),
    force: bool = typer.Option(False, "--force", "-f", help="Replace an existing output file."),
    debug: bool = typer.Option(False, "--debug", help="Show the traceback of an error."),
) -> None:
    """Draw a grounding: the path from above, the height with contact and flight phases, contacts per point."""
    options = _options(method=method, joint=joint, up=up, units=units, fps=fps, ground_height=ground_height,
                       contacts=contacts, tpose=tpose, sole=sole, smooth=smooth, hang=hang, hold_toes=hold_toes,
                       floor=floor, loop=loop)
    _no_stdin("plot", path, truth)
    output = _drawing_output(output, path, IMAGE_SUFFIXES, "the plot", force)
    try:
        drawn = _plot(path, truth, Path(output), options, recompute)
    except typer.Exit:
        raise
    except Exception as error:  # noqa: BLE001
        raise _fail(_file_failure(error, path, debug), 1)
    _err(f"plot written to {output} (the path: {drawn}"
         + ("; --recompute draws footfall's)" if drawn.startswith("the file") else ")"))


@app.command(epilog="Examples:\n\n  footfall view in_place.bvh grounded.bvh -o view.html\n\n"
                    "  footfall view in_place.bvh -o view.html   (grounds it now, with ground's options)\n\n"
                    "  footfall view grounded.bvh -o view.html   (a file with its own translation is shown with it)")
def view(
    ctx: typer.Context,
    before: str = typer.Argument(..., help="The input BVH (as captured, e.g. without translation), or a grounded file."),
    after: Optional[str] = typer.Argument(None, help="Its grounded version (default: BEFORE itself where it has its own translation, else BEFORE grounded now)."),
    output: str = typer.Option(..., "-o", "--output", help="HTML page to write (self-contained, works offline): a .html file, or a folder (the input's name, .html)."),
    method: str = _METHOD,
    joint: Optional[str] = _JOINT,
    up: Optional[str] = _UP,
    units: Optional[str] = _UNITS,
    fps: Optional[float] = _FPS,
    ground_height: float = _GROUND_HEIGHT,
    contacts: Optional[str] = _CONTACTS,
    tpose: Optional[bool] = _TPOSE,
    sole: float = _SOLE,
    smooth: Optional[bool] = _SMOOTH,
    hang: bool = _HANG,
    hold_toes: bool = _HOLD_TOES,
    loop: Optional[bool] = _LOOP,
    floor: str = _FLOOR,
    force: bool = typer.Option(False, "--force", "-f", help="Replace an existing output file."),
    debug: bool = typer.Option(False, "--debug", help="Show the traceback of an error."),
) -> None:
    """A before/after player in one HTML file: stick figures on a floor, contacts and flights marked."""
    from .view import build_viewer

    options = _options(method=method, joint=joint, up=up, units=units, fps=fps, ground_height=ground_height,
                       contacts=contacts, tpose=tpose, sole=sole, smooth=smooth, hang=hang, hold_toes=hold_toes,
                       floor=floor, loop=loop)
    _no_stdin("view", before, after)
    output = _drawing_output(output, before, PAGE_SUFFIXES, "the viewer", force)
    try:
        first = bvh.load(before)
        second = bvh.load(after) if after else None
        if second is not None and second.n_frames != first.n_frames:
            raise ValueError(f"{after} has {second.n_frames} frames, {before} has {first.n_frames}")
        html, shown = build_viewer(first, second, options, own=after is None)
        bvh.write_atomic(html.encode(), output)
    except Exception as error:  # noqa: BLE001
        raise _fail(_file_failure(error, before, debug), 1)
    _err(f"viewer written to {output} (right pane: {shown}; open it in a browser, it needs no network)")


@app.command(epilog="Examples:\n\n  footfall info take.bvh\n\n  footfall info takes/*.bvh --json")
def info(
    ctx: typer.Context,
    paths: List[str] = typer.Argument(..., help="BVH files, folders, globs, or - for stdin."),
    joint: Optional[str] = typer.Option(None, "--joint", help="Joint that carries the translation."),
    up: Optional[str] = typer.Option(None, "--up", help=UP_HELP),
    units: Optional[str] = typer.Option(None, "--units", help=UNITS_HELP),
    as_json: bool = typer.Option(False, "--json", help="Print JSON instead of text."),
    debug: bool = typer.Option(False, "--debug", help="Show the traceback of an error."),
) -> None:
    """What footfall sees in a file: joints, channels, frames, units, up axis, carrier, contacts."""
    files = [p for p, _ in _expand(paths, written=False)] if not (len(paths) == 1 and paths[0] == "-") else ["-"]
    options = _options(joint=joint, up=up, units=units)
    rows, failed = [], 0
    for path in files:
        try:
            rows.append(_credit_config(ctx, _info_one(path, options)))
        except Exception as error:  # noqa: BLE001
            failed += 1
            _err(f"footfall: {_file_failure(error, path, debug)}")
    if as_json:
        typer.echo(json.dumps(rows[0] if len(files) == 1 and rows else rows, indent=2, default=float))
    else:
        for k, data in enumerate(rows):
            if k:
                typer.echo("")
            width = max(len(key) for key in data)
            for key, value in data.items():
                if isinstance(value, list):
                    value = ", ".join(map(str, value)) or "-"
                typer.echo(f"{key.replace('_', ' '):<{width}}  {value}")
    if failed:
        raise typer.Exit(1)


def _info_one(path: str, options: Options) -> dict:
    from .body import infer_body

    motion = _read(path)
    body = infer_body(motion, joint=options.joint, up=options.up, units=options.units)
    skeleton = motion.skeleton
    joints = [j for j in skeleton.joints if not j.is_end_site]
    orders = sorted({"".join(c[0] for c in j.channels if c.endswith("rotation")) for j in joints} - {""})
    data = {
        "file": path,
        "joints": len(joints),
        "end_sites": len(skeleton.joints) - len(joints),
        "channels": skeleton.n_channels,
        "rotation_orders": orders,
        "position_channels_on": [j.name for j in joints if any(c.endswith("position") for c in j.channels)],
        "frames": motion.n_frames,
        "frame_time": motion.frame_time,
        "fps": round(1 / motion.frame_time, 3),
        "duration_s": round(motion.n_frames * motion.frame_time, 3),
        "units": body.unit_name, "units_how": body.units.how, "metres_per_unit": body.units.value,
        "up": body.up.value, "up_how": body.up.how,
        "carrier": skeleton.joints[body.carrier.value].name, "carrier_how": body.carrier.how,
        "reference_frame": body.tpose_frame.value, "reference_how": body.tpose_frame.how,
        "motion_start": body.motion_start,
        "feet": [" > ".join(skeleton.joints[j].name for j in chain) for chain in body.feet],
        "contact_points": [f"{p.name} ({p.kind})" for p in body.contact_points],
        "rest_pose_stands": body.rest_pose.value, "rest_pose_how": body.rest_pose.how,
        "warnings": list(body.warnings),
    }
    return data


@app.command(epilog="Examples:\n\n  footfall strip capture.bvh -o in_place.bvh\n\n"
                    "  footfall strip truth/*.bvh -o stripped/\n\n"
                    "  footfall strip capture.bvh -o rotations_only.bvh --drop-channels")
def strip(
    inputs: List[str] = typer.Argument(..., help="BVH files with translation, folders, globs, or - for stdin."),
    output: str = typer.Option(..., "-o", "--output", help="Output file (one input), folder (several), or - for stdout."),
    keep_height: bool = typer.Option(False, "--keep-height", help="Keep the vertical channel, zero the horizontal ones."),
    drop_channels: bool = typer.Option(False, "--drop-channels", help="Remove the ROOT's position channels (a 3-channel ROOT)."),
    joint: Optional[str] = typer.Option(None, "--joint", help="Joint that carries the translation."),
    up: Optional[str] = typer.Option(None, "--up", help="For --keep-height: " + UP_HELP),
    force: bool = typer.Option(False, "--force", "-f", help="Replace an existing output file."),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="Print nothing but errors."),
    debug: bool = typer.Option(False, "--debug", help="Show the traceback of an error."),
) -> None:
    """Remove the carrier's translation (everything else byte-identical): test inputs for footfall."""
    _check_output(output, True)
    _check_inputs(inputs)
    single = len(inputs) == 1 and (inputs[0] == "-" or os.path.isfile(inputs[0]))
    if single:
        target = output
        if output != "-" and os.path.isdir(output):
            target = os.path.join(output, "stdin.bvh" if inputs[0] == "-" else os.path.basename(inputs[0]))
        jobs = [(inputs[0], target)]
    else:
        if output == "-" or (output.lower().endswith(".bvh") and not os.path.isdir(output)):
            raise _fail(f"several inputs need an output folder, not {output!r}: -o OUTDIR", 2)
        jobs = [(source, os.path.join(output, relative)) for source, relative in _expand(inputs)]
    failed = 0
    for source, target in jobs:
        try:
            line = _strip_one(source, target, keep_height, drop_channels, joint, up, force)
        except Exception as error:  # noqa: BLE001
            failed += 1
            _err(f"footfall: {_file_failure(error, source, debug)}")
            continue
        if not quiet and target != "-":
            _err(line)
    if failed:
        raise typer.Exit(1)


def _strip_one(path: str, output: str, keep_height: bool, drop_channels: bool, joint, up, force: bool) -> str:
    motion = _read(path)
    parts = strip_parts(motion, keep_height=keep_height, drop_channels=drop_channels, joint=joint, up=up)
    if output == "-":
        for part in parts:
            sys.stdout.buffer.write(part)
        return ""
    if path != "-" and os.path.exists(output) and os.path.samefile(path, output):
        raise ValueError(f"{output}: the output is the input; footfall never overwrites its input")
    if os.path.exists(output) and not force:
        raise ValueError(f"{output} exists; add --force to replace it")
    bvh.write_atomic(parts, output)
    carrier = choose_carrier(motion.skeleton, motion.values, joint).value
    what = ("position channels dropped" if drop_channels else
            "horizontal translation zeroed, height kept" if keep_height else "translation zeroed")
    return f"{path} -> {output}: the translation of {motion.skeleton.joints[carrier].name}: {what} ({motion.n_frames} frames)"


@app.command(name="eval", epilog="Examples:\n\n  footfall eval captures/ --json scores.json\n\n"
                                 "  footfall eval walk.bvh run.bvh --method footfall --method paper-pin")
def eval_command(
    inputs: List[str] = typer.Argument(..., help="Ground-truth BVH files (with real translation) or folders."),
    method: List[str] = typer.Option(["footfall", "paper-pin", "paper-inertia", "oracle"], "--method", "-m",
                                     help="Methods to score (repeat, or comma-separated): footfall, paper-pin, paper-inertia, oracle."),
    json_path: Optional[Path] = typer.Option(None, "--json", help="Write every number to this JSON file."),
    markdown: Optional[Path] = typer.Option(None, "--markdown", help="Write the tables to this Markdown file."),
    classes: Optional[Path] = typer.Option(None, "--classes", help="CSV of file,class (walk/run/jump/dance/other)."),
    fps: Optional[float] = typer.Option(None, "--fps", help="Frame rate, when the headers are wrong."),
    units: Optional[str] = typer.Option(None, "--units", help=UNITS_HELP),
    up: Optional[str] = typer.Option(None, "--up", help=UP_HELP),
    hold_toes: bool = typer.Option(False, "--hold-toes/--no-hold-toes", help="Score footfall with planted toes held still (see footfall ground --help)."),
    debug: bool = typer.Option(False, "--debug", help="Show the traceback of an error."),
) -> None:
    """Strip real captures, ground them with each method, and score against the truth.

    A manifest.csv beside the files gives each take's class (motion_type) and its true flights (flight_frames: a-b;c-d, or airborne: no for none); without one, the class comes from the file name and the flights from the truth's lowest foot over its floor.
    """
    from . import evaluate

    # "-m footfall,oracle" as "-m footfall -m oracle", each once, in the order given
    method = list(dict.fromkeys(name.strip() for given in method for name in given.split(",") if name.strip()))
    for name in method:
        if name not in METHODS + ("oracle",):
            raise _fail(f"unknown --method {name!r}; use: {', '.join(METHODS + ('oracle',))}", 2)
    try:
        files = evaluate.collect(inputs)
    except FileNotFoundError as error:
        raise _fail(str(error), 1)
    if not files:
        raise _fail("no .bvh files found", 1)
    if classes is not None and not classes.is_file():  # told before any scoring, not as a traceback after
        raise _fail(f"{classes}: no such file (--classes is a CSV of file,class)", 1)
    info_rows = evaluate.manifest_for(files, str(classes) if classes else None)
    options = _options(up=up, units=units, fps=fps, hold_toes=hold_toes)
    rows, failures, skipped = [], 0, 0
    for path in files:
        try:
            rows.append(evaluate.evaluate_file(path, list(method), options, info_rows.get(path.name)))
        except evaluate.Unscorable as error:  # told, not a failure: a folder may mix in-place clips in
            skipped += 1
            _err(f"footfall: skipped {path}: {error}")
        except Exception as error:  # noqa: BLE001
            failures += 1
            _err(f"footfall: {_file_failure(error, str(path), debug)}")
    if not rows:
        if skipped and not failures:
            _err("footfall: nothing to score: no file has a translation that travels")
        raise typer.Exit(1)
    summary = evaluate.summarise(rows, list(method))
    tables = evaluate.markdown_tables(rows, summary, list(method))
    if hold_toes and "footfall" in method:
        tables = "footfall's rows: with --hold-toes (planted toes held still).\n\n" + tables
    typer.echo(tables)
    if json_path:
        bvh.write_atomic(json.dumps({"clips": rows, "summary": summary, "hold_toes": hold_toes}, indent=1,
                                    default=float).encode(), json_path)
    if markdown:
        bvh.write_atomic((tables + "\n").encode(), markdown)
    if failures:
        raise typer.Exit(1)


def run() -> None:
    app()


if __name__ == "__main__":
    run()
