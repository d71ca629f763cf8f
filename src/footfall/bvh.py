"""BVH text <-> arrays, losslessly.

Stage 1 (parser) and stage 4 (writer) of footfall. Values stay in the file's own
units and axes; frames are 0-based rows of ``Motion.values`` (frames x channels).
The raw bytes are kept so that every value footfall does not change is written
back byte for byte: the writer splices new tokens into the original lines.
"""

from __future__ import annotations

import mmap
import os
import re
import tempfile
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from . import textscan

try:  # the C loops; without a compiler at install time footfall uses textscan (same results)
    from . import _speedups
except ImportError:  # pragma: no cover - exercised by FOOTFALL_NO_SPEEDUPS
    _speedups = None
if os.environ.get("FOOTFALL_NO_SPEEDUPS"):
    _speedups = None

POSITION_CHANNELS = ("Xposition", "Yposition", "Zposition")
ROTATION_CHANNELS = ("Xrotation", "Yrotation", "Zrotation")
_CANONICAL_CHANNEL = {name.lower(): name for name in POSITION_CHANNELS + ROTATION_CHANNELS}
_MAX_ABS_VALUE = 1e9  # larger numbers are corrupt data, not motion


class BvhError(ValueError):
    """A file that is not valid BVH. ``str()`` is one line naming the problem."""

    def __init__(self, message: str, line: int | None = None, path: str | None = None):
        self.message, self.line, self.path = message, line, path
        super().__init__(self.describe())

    def describe(self) -> str:
        where = f"line {self.line}: " if self.line is not None else ""
        prefix = f"{self.path}: " if self.path else ""
        return f"{prefix}{where}{self.message}"


@dataclass(frozen=True)
class Joint:
    name: str
    parent: int  # index into Skeleton.joints; -1 for the ROOT
    offset: np.ndarray  # (3,) in file units
    channels: tuple[str, ...]  # canonical names, in file order
    first_channel: int  # column of channels[0] in Motion.values (or where they would be)
    is_end_site: bool
    line: int  # 1-based line of the ROOT/JOINT/End Site keyword
    channels_line: int | None = None  # 0-based index into BvhText.header_lines
    offset_line: int | None = None  # 0-based index into BvhText.header_lines

    def channel_column(self, name: str) -> int | None:
        return self.first_channel + self.channels.index(name) if name in self.channels else None

    @property
    def position_channels(self) -> tuple[str, ...]:
        """Its position channels in the file's order (Zposition Xposition Yposition in some exports)."""
        return tuple(name for name in self.channels if name in POSITION_CHANNELS)


@dataclass(frozen=True)
class Skeleton:
    joints: tuple[Joint, ...]
    n_channels: int

    def index(self, name: str) -> int:
        for i, joint in enumerate(self.joints):
            if joint.name == name:
                return i
        names = ", ".join(j.name for j in self.joints if not j.is_end_site)
        raise KeyError(f"no joint named {name!r}; joints are: {names}")

    @property
    def parents(self) -> np.ndarray:
        return np.array([j.parent for j in self.joints])

    def children(self, index: int) -> list[int]:
        return [i for i, j in enumerate(self.joints) if j.parent == index]

    def ancestors(self, index: int) -> list[int]:
        chain = []
        while index >= 0:
            chain.append(index)
            index = self.joints[index].parent
        return chain  # the joint itself first, the ROOT last

    def is_descendant(self, index: int, ancestor: int) -> bool:
        return ancestor in self.ancestors(index)

    @property
    def rotation_columns(self) -> list[int]:
        """The columns of Motion.values that hold rotation channels (degrees), in file order."""
        return [j.first_channel + k for j in self.joints for k, c in enumerate(j.channels) if c.endswith("rotation")]


@dataclass(frozen=True)
class BvhText:
    """The bytes of a BVH file and where the writer needs to cut them (no copies)."""

    data: bytes  # the whole file
    header_lines: tuple[bytes, ...]  # HIERARCHY .. 'Frame Time' line, with line endings
    frames_start: int  # byte offset of frame 0
    frames_end: int  # byte offset just past the last frame line's line ending
    bom: bytes
    newline: bytes  # the file's line ending (b"\n", b"\r\n" or b"\r")
    first_frame_line: int  # 1-based line number of frame 0
    source: object = None  # a mapped file (bvh.load of a large file) whose bytes ``data`` are

    def check_unchanged(self) -> None:
        if self.source is not None:
            self.source.check_unchanged()

    @property
    def line_break(self) -> int:
        """The byte that ends a line: \n, or \r in old Mac files."""
        return self.newline[-1]

    @property
    def frames_block(self) -> bytes:
        return self.data[self.frames_start:self.frames_end]

    @property
    def trailer(self) -> bytes:
        return self.data[self.frames_end:]


@dataclass(frozen=True)
class Motion:
    skeleton: Skeleton
    values: np.ndarray  # (frames, channels), float64, file units / degrees
    frame_time: float  # seconds, as the header says
    text: BvhText
    path: str | None = None

    @property
    def n_frames(self) -> int:
        return int(self.values.shape[0])

    @property
    def fps(self) -> float:
        """Frames per second, as the header's Frame Time says."""
        return 1.0 / self.frame_time

    def with_values(self, values: np.ndarray) -> "Motion":
        return replace(self, values=values)

    def joint_positions(self, joints: list[str] | None = None) -> np.ndarray:
        """(frames, joints, 3) world positions of every joint (End Sites included, in skeleton
        order) or of the named ``joints``: the file's axes and units, its own translation applied."""
        from .kinematics import world_positions

        indices = None if joints is None else [self.skeleton.index(name) for name in joints]
        return world_positions(self, indices)

    def __repr__(self) -> str:
        return (f"Motion({self.path or '<bytes>'!s}: {self.n_frames} frames at {self.fps:g} fps, "
                f"{len(self.skeleton.joints)} joints, {self.values.shape[1]} channels)")


# ----------------------------------------------------------------------------- parsing


def _lines_from(data: bytes, start: int, line_break: bytes):
    """(line with its ending, offset after it) from ``start``, one at a time."""
    position, size = start, len(data)
    while position < size:
        found = data.find(line_break, position)
        end = size if found < 0 else found + 1
        yield data[position:end], end
        position = end


def _number(token: str, line: int, what: str) -> float:
    try:
        value = float(token)
    except ValueError:
        raise BvhError(f"{what}: {token!r} is not a number", line) from None
    if not np.isfinite(value) or abs(value) > _MAX_ABS_VALUE:
        raise BvhError(f"{what}: {token!r} is not a usable number", line)
    return value


_COMMENT = re.compile(r"(?:^|(?<=\s))#.*")  # a '#' that starts a token comments out the rest of its line


class _HierarchyParser:
    def __init__(self, lines: list[str]):
        self.tokens: list[tuple[str, int]] = []
        for number, text in enumerate(lines, start=1):
            text = _COMMENT.sub("", text)  # `End Site #name: Head` (motion-synthesis tools write them)
            for token in text.replace("{", " { ").replace("}", " } ").split():
                self.tokens.append((token, number))
        self.pos = 0
        self.joints: list[dict] = []
        self.column = 0
        self.names: dict[str, int] = {}

    def peek(self) -> tuple[str, int]:
        if self.pos >= len(self.tokens):
            last = self.tokens[-1][1] if self.tokens else 1
            raise BvhError("the hierarchy ends early (missing '}' or MOTION)", last)
        return self.tokens[self.pos]

    def take(self) -> tuple[str, int]:
        token = self.peek()
        self.pos += 1
        return token

    def expect(self, word: str) -> int:
        token, line = self.take()
        if token != word:
            raise BvhError(f"expected '{word}', found {token!r}", line)
        return line

    def name_until_brace(self, keyword_line: int, keyword: str) -> str:
        parts = []
        while self.pos < len(self.tokens):
            token, line = self.tokens[self.pos]
            if token == "{" or line != keyword_line:
                break
            parts.append(token)
            self.pos += 1
        if not parts:
            raise BvhError(f"{keyword} has no name", keyword_line)
        return " ".join(parts)

    def parse_joint(self, parent: int, keyword: str, line: int) -> None:
        is_end = keyword.upper() == "END"
        if is_end:
            token, _ = self.peek()
            if token.lower() == "site":
                self.take()
            name = f"{self.joints[parent]['name']}_End" if parent >= 0 else "End"
        else:
            name = self.name_until_brace(line, keyword)
            if name in self.names:
                raise BvhError(f"duplicate joint name {name!r} (first at line {self.names[name]})", line)
            self.names[name] = line
        self.expect("{")
        index = len(self.joints)
        joint = dict(name=name, parent=parent, offset=None, channels=(), first_channel=self.column,
                     is_end_site=is_end, line=line, channels_line=None, offset_line=None)
        self.joints.append(joint)
        while True:
            token, tline = self.take()
            upper = token.upper()
            if token == "}":
                break
            if upper == "OFFSET":
                joint["offset"], joint["offset_line"] = self.parse_offset(tline), tline - 1
            elif upper == "CHANNELS":
                if is_end:
                    raise BvhError("an End Site cannot have CHANNELS", tline)
                joint["channels"], joint["channels_line"] = self.parse_channels(tline), tline - 1
                joint["first_channel"] = self.column
                self.column += len(joint["channels"])
            elif upper in ("JOINT", "END"):
                if is_end:
                    raise BvhError("an End Site cannot have children", tline)
                self.parse_joint(index, token, tline)
            elif upper == "ROOT":
                raise BvhError("ROOT inside another joint (missing '}')", tline)
            elif upper == "MOTION":
                raise BvhError(f"MOTION before the hierarchy is closed: '{name}' has no closing '}}'", tline)
            else:
                raise BvhError(f"unexpected {token!r} in joint '{name}'", tline)
        if joint["offset"] is None:
            raise BvhError(f"joint '{name}' has no OFFSET", line)

    def parse_offset(self, line: int) -> np.ndarray:
        numbers = []
        while len(numbers) < 3 and self.pos < len(self.tokens) and self.tokens[self.pos][1] == line:
            token, _ = self.take()
            numbers.append(_number(token, line, "OFFSET"))
        if len(numbers) != 3:
            raise BvhError(f"OFFSET needs 3 numbers, found {len(numbers)}", line)
        if self.pos < len(self.tokens) and self.tokens[self.pos][1] == line and self.tokens[self.pos][0] not in "{}":
            raise BvhError(f"OFFSET needs 3 numbers, found more ({self.tokens[self.pos][0]!r})", line)
        return np.array(numbers)

    def parse_channels(self, line: int) -> tuple[str, ...]:
        count_token, _ = self.take()
        try:
            count = int(count_token)
        except ValueError:
            raise BvhError(f"CHANNELS count {count_token!r} is not a whole number", line) from None
        names = []
        while self.pos < len(self.tokens) and self.tokens[self.pos][1] == line:
            token, _ = self.take()
            canonical = _CANONICAL_CHANNEL.get(token.lower())
            if canonical is None:
                allowed = " ".join(POSITION_CHANNELS + ROTATION_CHANNELS)
                raise BvhError(f"unknown channel {token!r} (allowed: {allowed})", line)
            names.append(canonical)
        if len(names) != count:
            raise BvhError(f"CHANNELS says {count} but names {len(names)}", line)
        if len(set(names)) != len(names):
            raise BvhError("CHANNELS names a channel twice", line)
        return tuple(names)

    def parse(self) -> Skeleton:
        token, line = self.take()
        if token.upper() != "HIERARCHY":
            raise BvhError(f"expected HIERARCHY, found {token[:40]!r}", line)
        roots = 0
        while True:
            token, line = self.take()
            upper = token.upper()
            if upper == "ROOT":
                if roots:
                    raise BvhError("a second ROOT: footfall reads one skeleton per file", line)
                roots += 1
                self.parse_joint(-1, token, line)
            elif upper == "MOTION":
                break
            else:
                raise BvhError(f"expected ROOT or MOTION, found {token[:40]!r}", line)
        if not roots:
            raise BvhError("the hierarchy has no ROOT", line)
        joints = tuple(Joint(**j) for j in self.joints)
        return Skeleton(joints=joints, n_channels=self.column)


_FRAMES_RE = re.compile(rb"^\s*Frames\s*:\s*(\S+)\s*(?:#.*)?$", re.IGNORECASE)
_FRAME_TIME_RE = re.compile(rb"^\s*Frame\s+Time\s*:\s*(\S+)\s*(?:#.*)?$", re.IGNORECASE)


def parse_bvh(data: bytes | str, path: str | None = None) -> Motion:
    """Parse a BVH file's bytes (or its text, as a str). Raises BvhError with a line number."""
    if isinstance(data, str):
        data = data.encode("utf-8")
    elif not isinstance(data, (bytes, bytearray, memoryview, mmap.mmap)):
        raise TypeError(f"parse_bvh takes a BVH file's bytes or text, not {type(data).__name__} "
                        "(footfall.load reads a file by its path)")
    try:
        return _parse(data, path)
    except BvhError as error:
        error.path = path
        error.args = (error.describe(),)
        raise


_NON_SPACE = re.compile(rb"\S")
_SPACE_BYTES = frozenset(b" \t\r\n\x0b\x0c")


def _parse(data: bytes, path: str | None) -> Motion:
    bom = b"\xef\xbb\xbf" if data.startswith(b"\xef\xbb\xbf") else b""
    base = len(bom)
    if not _NON_SPACE.search(data, base):
        raise BvhError("the file is empty")
    if b"\x00" in data[base:base + 4096]:
        raise BvhError("this is a binary file, not BVH text")
    line_break = b"\n" if data.find(b"\n", base) >= 0 else b"\r"
    newline = b"\r\n" if line_break == b"\n" and data.find(b"\r\n", base, base + 4096) >= 0 else line_break
    lines: list[bytes] = []
    reader = _lines_from(data, base, line_break)
    position = base
    for raw, position in reader:
        lines.append(raw)
        if raw.split(b"#", 1)[0].strip().upper() == b"MOTION":
            break
    else:
        if not any(raw.strip().upper().startswith(b"HIERARCHY") for raw in lines[:50]):
            raise BvhError("not a BVH file: no HIERARCHY and no MOTION section")
        raise BvhError("no MOTION section")
    text_lines = [raw.decode("utf-8", "replace") for raw in lines]
    skeleton = _HierarchyParser(text_lines).parse()

    def next_line() -> bytes | None:
        nonlocal position
        for raw, position in reader:
            lines.append(raw)
            return raw
        return None

    raw = next_line()
    while raw is not None and not raw.strip():
        raw = next_line()
    frames_match = _FRAMES_RE.match(raw) if raw is not None else None
    if not frames_match:
        raise BvhError("expected 'Frames: N' after MOTION", len(lines) + (raw is None))
    try:
        declared = int(frames_match.group(1))
    except ValueError:
        raise BvhError(f"Frames: {frames_match.group(1).decode(errors='replace')!r} is not a whole number",
                       len(lines)) from None
    if declared < 0:
        raise BvhError(f"Frames: {declared} is negative", len(lines))
    raw = next_line()
    time_match = _FRAME_TIME_RE.match(raw) if raw is not None else None
    if not time_match:
        raise BvhError("expected 'Frame Time: seconds' after Frames", len(lines) + (raw is None))
    frame_time = _number(time_match.group(1).decode(errors="replace"), len(lines), "Frame Time")
    if frame_time <= 0:
        raise BvhError(f"Frame Time must be positive, found {frame_time:g}", len(lines))
    frames_start = position
    first_frame_line = len(lines) + 1

    content_end = len(data)
    while content_end > frames_start and data[content_end - 1] in _SPACE_BYTES:
        content_end -= 1
    if content_end == frames_start:
        raise BvhError("the file has no frames", first_frame_line)
    found = data.find(line_break, content_end)
    frames_end = len(data) if found < 0 else found + 1
    n_lines = data.count(line_break, frames_start, frames_end) + (data[frames_end - 1] != line_break[0])
    if declared == 0:
        raise BvhError(f"Frames: 0 but {n_lines} frame lines follow", first_frame_line)
    text = BvhText(data=data, header_lines=tuple(lines), frames_start=frames_start, frames_end=frames_end,
                   bom=bom, newline=newline, first_frame_line=first_frame_line)
    try:
        values = _parse_frames(text, n_lines, skeleton.n_channels)
    except BvhError as error:  # a line past the declared frames that is no frame: say it is past them
        if n_lines > declared and error.line is not None and error.line >= first_frame_line + declared:
            index, extra = _first_text(data, frames_start, line_break, declared)
            raise BvhError(f"the header says Frames: {declared}, and after them comes {extra!r}, no frame",
                           first_frame_line + index) from None
        raise
    if n_lines != declared:
        where = first_frame_line + min(declared, n_lines) - 1
        raise BvhError(f"the header says Frames: {declared} but {n_lines} frame lines follow", where)
    return Motion(skeleton=skeleton, values=values, frame_time=frame_time, text=text, path=path)


def _first_text(data: bytes, start: int, line_break: bytes, index: int, most: int = 40) -> tuple[int, str]:
    """(its index, its text cut to ``most`` characters) of the first line that is not blank from
    the ``index``-th (0-based) after byte ``start``."""
    at = start
    for _ in range(index):
        at = data.index(line_break, at) + len(line_break)
    while True:
        end = data.find(line_break, at)
        text = data[at:len(data) if end < 0 else end].decode("utf-8", "replace").strip()
        if text or end < 0:
            return index, text[:most]
        at, index = end + len(line_break), index + 1


def _parse_frames(text: BvhText, n_lines: int, n_channels: int) -> np.ndarray:
    values = np.empty((n_lines, n_channels))
    if _speedups is not None:
        status, line, column, found = _parse_in_halves(text, n_lines, n_channels, values)
    else:
        status, line, column, found = textscan.parse_block(text.data, text.frames_start, text.frames_end,
                                                           text.line_break, n_lines, n_channels, values)
    if status == 1:
        raise BvhError(f"frame {line} has {found} values, the hierarchy declares {n_channels} channels",
                       text.first_frame_line + line)
    if status == 3:  # pragma: no cover - n_lines is counted from the same bytes
        raise BvhError(f"expected {n_lines} frame lines, found {found}", text.first_frame_line)
    if status == 2 or (_speedups is None and not (np.all(np.isfinite(values))
                                                  and np.abs(values).max(initial=0) <= _MAX_ABS_VALUE)):
        _raise_first_bad_value(text.frames_block, text.first_frame_line)
    return values


_PARALLEL_BYTES = 8 << 20  # frame blocks larger than this are parsed in two halves on two threads


def _split_point(text: BvhText) -> tuple[int, int] | None:
    """(byte offset, line count) of a line start near the middle of the frame block."""
    middle = (text.frames_start + text.frames_end) // 2
    cut = text.data.find(text.line_break, middle, text.frames_end)
    if cut < 0 or cut + 1 >= text.frames_end:
        return None
    return cut + 1, text.data.count(text.line_break, text.frames_start, cut + 1)


def _parse_in_halves(text: BvhText, n_lines: int, n_channels: int, values: np.ndarray):
    """_speedups.parse_frames, on two threads for a large block (the C loop releases the GIL)."""
    split = _split_point(text) if text.frames_end - text.frames_start > _PARALLEL_BYTES else None
    if split is None or not 0 < split[1] < n_lines:
        return _speedups.parse_frames(text.data, text.frames_start, text.frames_end, text.line_break,
                                      n_lines, n_channels, values)
    from concurrent.futures import ThreadPoolExecutor

    cut, lines = split
    jobs = [(text.frames_start, cut, lines, values[:lines]), (cut, text.frames_end, n_lines - lines, values[lines:])]
    with ThreadPoolExecutor(max_workers=2) as pool:
        results = list(pool.map(lambda job: _speedups.parse_frames(text.data, job[0], job[1], text.line_break,
                                                                    job[2], n_channels, job[3]), jobs))
    (status, line, column, found), (status2, line2, column2, found2) = results
    if status:
        return status, line, column, found
    if status2:
        return status2, lines + line2, column2, lines + found2 if status2 == 3 else found2
    return 0, n_lines, 0, 0


def _raise_first_bad_value(block: bytes, first_line: int) -> None:
    for frame, raw in enumerate(block.splitlines()):
        for column, token in enumerate(raw.split()):
            try:
                value = float(token)
            except ValueError:
                value = None
            if value is None or not np.isfinite(value) or abs(value) > _MAX_ABS_VALUE:
                shown = token.decode("utf-8", "replace")[:30]
                what = "is not a number" if value is None else "is not a usable number"
                raise BvhError(f"frame {frame}, value {column + 1}: {shown!r} {what}", first_line + frame)
    raise BvhError("a frame value could not be read", first_line)  # pragma: no cover


_MAP_ABOVE = 16 << 20  # bytes: larger inputs are re-read from the file when written


def load(path: str | os.PathLike) -> Motion:
    """Read a BVH file from disk.

    A large file's bytes are freed once parsed and the file is mapped read-only instead: the
    writer needs them again only at the end, so they need not stay in memory meanwhile."""
    path = os.fspath(path)
    with open(path, "rb") as handle:
        data = handle.read()
        motion = parse_bvh(data, path=path)
        if len(data) > _MAP_ABOVE:
            stat = os.fstat(handle.fileno())
            try:
                mapped = mmap.mmap(handle.fileno(), 0, access=mmap.ACCESS_READ)
            except (OSError, ValueError):  # not mappable (a pipe, an odd file system): keep the bytes
                return motion
            if len(mapped) == len(data) and mapped[:4096] == data[:4096]:
                source = _MappedSource(mapped, path, stat.st_size, stat.st_mtime_ns)
                motion = replace(motion, text=replace(motion.text, data=source.mapped, source=source))
    return motion


@dataclass(frozen=True)
class _MappedSource:
    mapped: mmap.mmap
    path: str
    size: int
    mtime_ns: int

    def check_unchanged(self) -> None:
        try:
            stat = os.stat(self.path)
        except OSError:
            stat = None
        if stat is None or stat.st_size != self.size or stat.st_mtime_ns != self.mtime_ns:
            raise BvhError("the input file changed while footfall was working on it; run again", path=self.path)


# ----------------------------------------------------------------------------- writing


def format_values(values: np.ndarray, decimals: int = 6) -> list[bytes]:
    """Fixed-decimal text for each value, '-0.000000' written as '0.000000'."""
    rounded = np.round(values, decimals) + 0.0  # + 0.0 turns -0.0 into 0.0
    fmt = b"%%.%df" % decimals
    return [fmt % v for v in rounded.ravel().tolist()]


def column_spans(motion: Motion, columns: list[int]) -> tuple[np.ndarray, np.ndarray]:
    """(frames, len(columns)) start and end byte offsets, in ``motion.text.data``, of the
    tokens at the given (sorted) columns of every frame line."""
    text = motion.text
    wanted = np.asarray(columns, dtype=np.int64)
    spans = np.empty((motion.n_frames, len(wanted), 2), dtype=np.int64)
    if _speedups is not None:
        failed = _speedups.column_spans(text.data, text.frames_start, text.frames_end, text.line_break,
                                        motion.n_frames, wanted, spans)
    else:
        failed = textscan.column_spans(text.data, text.frames_start, text.frames_end, text.line_break,
                                       motion.n_frames, wanted, spans)
    if failed:  # pragma: no cover - the parser checked every line's token count
        raise BvhError("a frame line lost tokens since it was read")
    return spans[..., 0], spans[..., 1]


_TEXTS_PER_PIECE = 1 << 14  # new tokens per piece of streamed output (~20 MB of frame lines)


def _apply_cuts(text: BvhText, cuts: list):
    """The frame lines, in pieces, with data[start:end] replaced by new text, per frame, for
    each cut (start, end, texts); a None text keeps the original. Offsets index ``text.data``."""
    if not cuts:
        yield text.frames_block
        return
    cuts = sorted(cuts, key=lambda cut: int(cut[0][0]))
    starts = np.stack([c[0] for c in cuts], axis=1).ravel()  # frame-major, columns in order
    ends = np.stack([c[1] for c in cuts], axis=1).ravel()
    texts = [t for row in zip(*[list(c[2]) for c in cuts]) for t in row]
    kept = [k for k, t in enumerate(texts) if t is not None]  # unchanged values keep their text
    if len(kept) < len(texts):
        starts, ends, texts = starts[kept], ends[kept], [texts[k] for k in kept]
    if not texts:
        yield text.frames_block
        return
    keep_from = np.concatenate(([text.frames_start], ends)).astype(np.int64)
    keep_to = np.concatenate((starts, [text.frames_end])).astype(np.int64)
    for a in range(0, len(texts), _TEXTS_PER_PIECE):
        b = min(len(texts), a + _TEXTS_PER_PIECE)
        last = b == len(texts)
        piece_texts = texts[a:b]
        piece_from, piece_to = keep_from[a:b + last], keep_to[a:b + last]
        if _speedups is not None:
            text_ends = np.cumsum(np.fromiter(map(len, piece_texts), dtype=np.int64, count=len(piece_texts)))
            yield _speedups.splice(text.data, piece_from, piece_to, b"".join(piece_texts), text_ends)
            continue
        view = memoryview(text.data)
        out: list = [None] * (len(piece_texts) + len(piece_from))
        out[0::2] = [view[x:y] for x, y in zip(piece_from.tolist(), piece_to.tolist())]
        out[1::2] = piece_texts
        yield b"".join(out)


def render(motion: Motion, joint: int, translation: np.ndarray, decimals: int = 6) -> bytes:
    """The BVH bytes of ``motion`` with ``joint``'s position channels set to ``translation``
    (see ``render_parts``)."""
    return b"".join(render_parts(motion, joint, translation, decimals))


def render_parts(motion: Motion, joint: int, translation: np.ndarray, decimals: int = 6,
                 current: np.ndarray | None = None):
    """``render``'s output as an iterator of byte strings, for writing without a full copy.
    ``current``: the joint's position channel values as read, when ``motion.values`` no
    longer holds them (see ``Result.release``).

    ``translation`` is (frames, 3) in the joint's parent space and file units (x, y, z).
    A joint without position channels gains ``Xposition Yposition Zposition`` in front of
    its rotation channels. Every other byte of the input is kept.
    """
    skeleton, text = motion.skeleton, motion.text
    text.check_unchanged()
    target = skeleton.joints[joint]
    n_frames = motion.n_frames
    translation = np.asarray(translation, dtype=np.float64).reshape(n_frames, 3)
    header = list(text.header_lines)
    present = list(target.position_channels)  # in the file's order, as the columns are
    replace_columns = [target.channel_column(name) for name in present]
    new_values = translation[:, [POSITION_CHANNELS.index(n) for n in present]]
    unchanged = new_values == (motion.values[:, replace_columns] if current is None else current)
    tokens = format_values(new_values, decimals)
    for k in np.flatnonzero(unchanged.ravel()).tolist():  # a value footfall does not change keeps its text
        tokens[k] = None
    replace_tokens = [tokens[k::len(present)] for k in range(len(present))] if present else []
    if unchanged.all():
        replace_columns, replace_tokens = [], []
    insert_column = insert_tokens = None
    if not present:
        insert_column = target.first_channel
        insert_tokens = np.array(format_values(translation, decimals), dtype=object).reshape(n_frames, 3)
        if target.channels_line is not None:
            header[target.channels_line] = _with_position_channels(header[target.channels_line], target)
        else:  # a joint with no CHANNELS line at all: one goes in after its OFFSET line
            line = header[target.offset_line] if target.offset_line is not None else b""
            words = line.split()
            if len(words) != 4 or words[0].upper() != b"OFFSET":
                raise BvhError(f"joint '{target.name}' has no CHANNELS line to add position channels to, "
                               "and its OFFSET shares a line with other statements")
            body = line.rstrip(b"\r\n")
            indent = body[: len(body) - len(body.lstrip())]
            ending = line[len(body):] or b"\n"
            header.insert(target.offset_line + 1, indent + b"CHANNELS 3 Xposition Yposition Zposition" + ending)
    elif len(present) < 3:
        missing = [n for n in POSITION_CHANNELS if n not in present]
        raise BvhError(f"joint '{target.name}' has only some position channels (lacks {' '.join(missing)})")
    cuts = []
    if replace_columns:
        starts, ends = column_spans(motion, replace_columns)
        cuts = [(starts[:, k], ends[:, k], replace_tokens[k]) for k in range(len(replace_columns))]
    if insert_column is not None:
        joined = [b" ".join(row) for row in insert_tokens.tolist()]
        if insert_column < skeleton.n_channels:
            at = column_spans(motion, [insert_column])[0][:, 0]
            cuts.append((at, at, [t + b" " for t in joined]))
        else:
            at = column_spans(motion, [skeleton.n_channels - 1])[1][:, 0]
            cuts.append((at, at, [b" " + t for t in joined]))
    yield text.bom + b"".join(header)
    yield from _apply_cuts(text, cuts)
    yield text.trailer


def render_without_positions(motion: Motion, joint: int) -> bytes:
    """The BVH bytes with ``joint``'s position channels (and their values) removed."""
    spec = motion.skeleton.joints[joint]
    motion.text.check_unchanged()
    columns = sorted(c for c in (spec.channel_column(n) for n in POSITION_CHANNELS) if c is not None)
    if not columns:
        return motion.text.bom + b"".join(motion.text.header_lines) + motion.text.frames_block + motion.text.trailer
    n_channels = motion.skeleton.n_channels
    needed = sorted({c for c in columns} | {c + 1 for c in columns if c + 1 < n_channels}
                    | {c - 1 for c in columns if c + 1 >= n_channels and c > 0})
    starts, ends = column_spans(motion, needed)
    at = {c: k for k, c in enumerate(needed)}
    cuts = []
    for c in columns:  # a value and the white space after it (before it, for the last column)
        if c + 1 < n_channels:
            cuts.append((starts[:, at[c]], starts[:, at[c + 1]], [b""] * motion.n_frames))
        elif c > 0:
            cuts.append((ends[:, at[c - 1]], ends[:, at[c]], [b""] * motion.n_frames))
        else:
            cuts.append((starts[:, at[c]], ends[:, at[c]], [b""] * motion.n_frames))
    header = list(motion.text.header_lines)
    line = header[spec.channels_line]
    body = line.rstrip(b"\r\n")
    indent = body[: len(body) - len(body.lstrip())]
    kept = [c for c in spec.channels if c not in POSITION_CHANNELS]
    header[spec.channels_line] = indent + f"CHANNELS {len(kept)} {' '.join(kept)}".rstrip().encode() + line[len(body):]
    return motion.text.bom + b"".join(header) + b"".join(_apply_cuts(motion.text, cuts)) + motion.text.trailer


def _with_position_channels(line: bytes, joint: Joint) -> bytes:
    body = line.rstrip(b"\r\n")
    ending = line[len(body):]
    indent = body[: len(body) - len(body.lstrip())]
    names = " ".join(POSITION_CHANNELS + joint.channels)
    return indent + f"CHANNELS {len(joint.channels) + 3} {names}".encode() + ending


def write_atomic(data, path: str | os.PathLike) -> None:
    """Write ``data`` (bytes, or an iterable of byte strings) to a temporary file beside
    ``path`` and rename it into place; on any failure nothing is left behind. A missing folder
    is made (as ``-o out/new/walk.bvh`` is; a report or eval's JSON there failed with a traceback)."""
    path = Path(path)
    folder = path.parent if str(path.parent) else Path(".")
    folder.mkdir(parents=True, exist_ok=True)
    handle, temporary = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=folder)
    try:
        try:  # mkstemp makes it private: give it the mode a new file (or the replaced one) would have
            mode = os.stat(path).st_mode & 0o7777
        except FileNotFoundError:
            umask = os.umask(0)
            os.umask(umask)
            mode = 0o666 & ~umask
        os.fchmod(handle, mode)
        with os.fdopen(handle, "wb") as out:
            for part in ([data] if isinstance(data, (bytes, bytearray, memoryview)) else data):
                out.write(part)
            out.flush()
            os.fsync(out.fileno())
        os.replace(temporary, path)
    except BaseException:
        try:
            os.unlink(temporary)
        except FileNotFoundError:
            pass
        raise


def format_bvh(skeleton: Skeleton, values: np.ndarray, frame_time: float, decimals: int = 6) -> bytes:
    """A new BVH file (tab-indented, LF) for a skeleton and motion table: for files made
    from scratch. Loading and saving an existing file goes through ``render`` instead."""
    lines: list[str] = ["HIERARCHY"]

    def emit(index: int, depth: int) -> None:
        spec = skeleton.joints[index]
        pad = "\t" * depth
        keyword = "End Site" if spec.is_end_site else ("ROOT " if spec.parent < 0 else "JOINT ") + spec.name
        lines.append(pad + keyword)
        lines.append(pad + "{")
        lines.append(pad + "\tOFFSET " + " ".join(repr(float(v)) for v in spec.offset))
        if not spec.is_end_site:
            lines.append(pad + f"\tCHANNELS {len(spec.channels)} " + " ".join(spec.channels))
        for child in skeleton.children(index):
            emit(child, depth + 1)
        lines.append(pad + "}")

    emit(0, 0)
    lines += ["MOTION", f"Frames: {len(values)}", f"Frame Time: {frame_time!r}"]
    header = ("\n".join(lines) + "\n").encode()
    tokens = np.array(format_values(np.asarray(values, dtype=np.float64), decimals), dtype=object)
    rows = tokens.reshape(len(values), skeleton.n_channels)
    return header + b"".join(b" ".join(row) + b"\n" for row in rows.tolist())
