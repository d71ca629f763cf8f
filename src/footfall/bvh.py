"""BVH text <-> arrays, losslessly.

Stage 1 (parser) and stage 4 (writer) of footfall. Values stay in the file's own
units and axes; frames are 0-based rows of ``Motion.values`` (frames x channels).
The raw bytes are kept so that every value footfall does not change is written
back byte for byte: the writer splices new tokens into the original lines.
"""

from __future__ import annotations

import os
import re
import tempfile
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

POSITION_CHANNELS = ("Xposition", "Yposition", "Zposition")
ROTATION_CHANNELS = ("Xrotation", "Yrotation", "Zrotation")
_CANONICAL_CHANNEL = {name.lower(): name for name in POSITION_CHANNELS + ROTATION_CHANNELS}
_MAX_ABS_VALUE = 1e9  # larger numbers are corrupt data, not motion
_WHITESPACE = b" \t\r\n\x0b\x0c"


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

    def channel_column(self, name: str) -> int | None:
        return self.first_channel + self.channels.index(name) if name in self.channels else None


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


@dataclass(frozen=True)
class BvhText:
    """The bytes of a BVH file, split where the writer needs to cut."""

    header_lines: tuple[bytes, ...]  # HIERARCHY .. 'Frame Time' line, with line endings
    frames_block: bytes  # every frame line, with line endings
    trailer: bytes  # whatever follows the last frame line (blank lines)
    bom: bytes
    newline: bytes  # the file's line ending (b"\n", b"\r\n" or b"\r")
    first_frame_line: int  # 1-based line number of frame 0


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

    def with_values(self, values: np.ndarray) -> "Motion":
        return replace(self, values=values)


# ----------------------------------------------------------------------------- parsing


def _split_lines(data: bytes) -> tuple[list[bytes], bytes]:
    """Lines with their endings kept; the file's dominant line ending."""
    if b"\n" in data:
        newline = b"\r\n" if data.count(b"\r\n") * 2 > data.count(b"\n") else b"\n"
        lines = data.splitlines(keepends=True) if b"\r" in data else _split_keep(data, b"\n")
    elif b"\r" in data:
        newline, lines = b"\r", _split_keep(data, b"\r")
    else:
        newline, lines = b"\n", [data] if data else []
    return lines, newline


def _split_keep(data: bytes, sep: bytes) -> list[bytes]:
    parts = data.split(sep)
    lines = [p + sep for p in parts[:-1]]
    if parts[-1]:
        lines.append(parts[-1])
    return lines


def _number(token: str, line: int, what: str) -> float:
    try:
        value = float(token)
    except ValueError:
        raise BvhError(f"{what}: {token!r} is not a number", line) from None
    if not np.isfinite(value) or abs(value) > _MAX_ABS_VALUE:
        raise BvhError(f"{what}: {token!r} is not a usable number", line)
    return value


class _HierarchyParser:
    def __init__(self, lines: list[str]):
        self.tokens: list[tuple[str, int]] = []
        for number, text in enumerate(lines, start=1):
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
                     is_end_site=is_end, line=line, channels_line=None)
        self.joints.append(joint)
        while True:
            token, tline = self.take()
            upper = token.upper()
            if token == "}":
                break
            if upper == "OFFSET":
                joint["offset"] = self.parse_offset(tline)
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


_FRAMES_RE = re.compile(rb"^\s*Frames\s*:\s*(\S+)\s*$", re.IGNORECASE)
_FRAME_TIME_RE = re.compile(rb"^\s*Frame\s+Time\s*:\s*(\S+)\s*$", re.IGNORECASE)


def parse_bvh(data: bytes, path: str | None = None) -> Motion:
    """Parse the bytes of a BVH file. Raises BvhError with a line number."""
    try:
        return _parse(data, path)
    except BvhError as error:
        error.path = path
        error.args = (error.describe(),)
        raise


def _parse(data: bytes, path: str | None) -> Motion:
    bom = b"\xef\xbb\xbf" if data.startswith(b"\xef\xbb\xbf") else b""
    body = data[len(bom):]
    if not body.strip():
        raise BvhError("the file is empty")
    if b"\x00" in body[:4096]:
        raise BvhError("this is a binary file, not BVH text")
    lines, newline = _split_lines(body)
    motion_at = next((i for i, raw in enumerate(lines) if raw.strip().upper() == b"MOTION"), None)
    if motion_at is None:
        if not any(raw.strip().upper().startswith(b"HIERARCHY") for raw in lines[:50]):
            raise BvhError("not a BVH file: no HIERARCHY and no MOTION section")
        raise BvhError("no MOTION section")
    text_lines = [raw.decode("utf-8", "replace") for raw in lines[: motion_at + 1]]
    skeleton = _HierarchyParser(text_lines).parse()

    index = motion_at + 1
    while index < len(lines) and not lines[index].strip():
        index += 1
    frames_match = _FRAMES_RE.match(lines[index]) if index < len(lines) else None
    if not frames_match:
        raise BvhError("expected 'Frames: N' after MOTION", index + 1)
    try:
        declared = int(frames_match.group(1))
    except ValueError:
        raise BvhError(f"Frames: {frames_match.group(1).decode(errors='replace')!r} is not a whole number", index + 1) from None
    if declared < 0:
        raise BvhError(f"Frames: {declared} is negative", index + 1)
    index += 1
    time_match = _FRAME_TIME_RE.match(lines[index]) if index < len(lines) else None
    if not time_match:
        raise BvhError("expected 'Frame Time: seconds' after Frames", index + 1)
    frame_time = _number(time_match.group(1).decode(errors="replace"), index + 1, "Frame Time")
    if frame_time <= 0:
        raise BvhError(f"Frame Time must be positive, found {frame_time:g}", index + 1)
    header_end = index + 1

    end = len(lines)
    while end > header_end and not lines[end - 1].strip():
        end -= 1
    frame_lines = lines[header_end:end]
    first_frame_line = header_end + 1
    if declared == 0 or not frame_lines:
        raise BvhError("the file has no frames" if not frame_lines else
                       f"Frames: 0 but {len(frame_lines)} frame lines follow", header_end + 1)
    block = b"".join(frame_lines)
    values = _parse_frames(block, len(frame_lines), skeleton.n_channels, first_frame_line)
    if len(frame_lines) != declared:
        where = first_frame_line + min(declared, len(frame_lines)) - 1
        raise BvhError(f"the header says Frames: {declared} but {len(frame_lines)} frame lines follow", where)
    text = BvhText(header_lines=tuple(lines[:header_end]), frames_block=block,
                   trailer=b"".join(lines[end:]), bom=bom, newline=newline,
                   first_frame_line=first_frame_line)
    return Motion(skeleton=skeleton, values=values, frame_time=frame_time, text=text, path=path)


def _token_spans(block: bytes) -> tuple[np.ndarray, np.ndarray]:
    """Start and end byte offsets of every whitespace-separated token."""
    raw = np.frombuffer(block, np.uint8)
    space = np.zeros(256, bool)
    space[list(_WHITESPACE)] = True
    is_space = space[raw]
    edges = np.flatnonzero(np.diff(is_space.view(np.int8), prepend=1, append=1))
    # edges alternate: token start (space->text), token end (text->space)
    return edges[0::2], edges[1::2]


def _line_breaks(block: bytes) -> np.ndarray:
    raw = np.frombuffer(block, np.uint8)
    breaks = np.flatnonzero(raw == 10)
    if breaks.size == 0 and b"\r" in block:
        breaks = np.flatnonzero(raw == 13)
    return breaks


def _parse_frames(block: bytes, n_lines: int, n_channels: int, first_line: int) -> np.ndarray:
    starts, _ = _token_spans(block)
    breaks = _line_breaks(block)
    line_of_token = np.searchsorted(breaks, starts)
    counts = np.bincount(line_of_token, minlength=n_lines)[:n_lines]
    bad = np.flatnonzero(counts != n_channels)
    if bad.size:
        frame = int(bad[0])
        raise BvhError(f"frame {frame} has {counts[frame]} values, the hierarchy declares {n_channels} channels",
                       first_line + frame)
    try:
        values = np.array(block.split(), dtype=np.float64)
    except ValueError:
        values = None
    if values is None or not np.all(np.isfinite(values)) or np.abs(values).max(initial=0) > _MAX_ABS_VALUE:
        _raise_first_bad_value(block, first_line)
    return values.reshape(n_lines, n_channels)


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


def load(path: str | os.PathLike) -> Motion:
    """Read a BVH file from disk."""
    path = os.fspath(path)
    with open(path, "rb") as handle:
        data = handle.read()
    return parse_bvh(data, path=path)


# ----------------------------------------------------------------------------- writing


def format_values(values: np.ndarray, decimals: int = 6) -> list[bytes]:
    """Fixed-decimal text for each value, '-0.000000' written as '0.000000'."""
    rounded = np.round(values, decimals) + 0.0  # + 0.0 turns -0.0 into 0.0
    fmt = f"%.{decimals}f"
    return [(fmt % v).encode() for v in rounded.ravel()]


def _apply_cuts(block: bytes, cuts: list) -> bytes:
    """Replace block[start:end] by text, per frame, for each cut (a None text keeps the original)."""
    if not cuts:
        return block
    cuts = sorted(cuts, key=lambda cut: int(cut[0][0]))
    piece_starts = np.stack([c[0] for c in cuts], axis=1).tolist()
    piece_ends = np.stack([c[1] for c in cuts], axis=1).tolist()
    texts = np.stack([np.asarray(c[2], dtype=object) for c in cuts], axis=1).tolist()
    out = []
    previous = 0
    for row_starts, row_ends, row_texts in zip(piece_starts, piece_ends, texts):
        for start, end, new in zip(row_starts, row_ends, row_texts):
            if new is None:  # unchanged value: its original text stays
                continue
            out.append(block[previous:start])
            out.append(new)
            previous = end
    out.append(block[previous:])
    return b"".join(out)


def _frame_token_spans(motion: Motion) -> tuple[np.ndarray, np.ndarray]:
    starts, ends = _token_spans(motion.text.frames_block)
    shape = (motion.n_frames, motion.skeleton.n_channels)
    return starts.reshape(shape), ends.reshape(shape)


def render(motion: Motion, joint: int, translation: np.ndarray, decimals: int = 6) -> bytes:
    """The BVH bytes of ``motion`` with ``joint``'s position channels set to ``translation``.

    ``translation`` is (frames, 3) in the joint's parent space and file units (x, y, z).
    A joint without position channels gains ``Xposition Yposition Zposition`` in front of
    its rotation channels. Every other byte of the input is kept.
    """
    skeleton, text = motion.skeleton, motion.text
    target = skeleton.joints[joint]
    n_frames = motion.n_frames
    translation = np.asarray(translation, dtype=np.float64).reshape(n_frames, 3)
    header = list(text.header_lines)
    present = [name for name in POSITION_CHANNELS if name in target.channels]
    replace_columns = [target.channel_column(name) for name in present]
    new_values = translation[:, [POSITION_CHANNELS.index(n) for n in present]]
    unchanged = new_values == motion.values[:, replace_columns]
    replace_tokens = np.array(format_values(new_values, decimals), dtype=object).reshape(n_frames, len(present))
    replace_tokens[unchanged] = None  # a value footfall does not change keeps its text
    if unchanged.all():
        replace_columns, replace_tokens = [], replace_tokens[:, :0]
    insert_column = insert_tokens = None
    if not present:
        if target.channels_line is None:
            raise BvhError(f"joint '{target.name}' has no CHANNELS line to add position channels to")
        insert_column = target.first_channel
        insert_tokens = np.array(format_values(translation, decimals), dtype=object).reshape(n_frames, 3)
        header[target.channels_line] = _with_position_channels(header[target.channels_line], target)
    elif len(present) < 3:
        missing = [n for n in POSITION_CHANNELS if n not in present]
        raise BvhError(f"joint '{target.name}' has only some position channels (lacks {' '.join(missing)})")
    cuts = []
    if replace_columns or insert_column is not None:
        starts, ends = _frame_token_spans(motion)
        cuts = [(starts[:, c], ends[:, c], replace_tokens[:, k]) for k, c in enumerate(replace_columns)]
        if insert_column is not None:
            joined = [b" ".join(row) for row in insert_tokens.tolist()]
            if insert_column < skeleton.n_channels:
                at = starts[:, insert_column]
                cuts.append((at, at, [t + b" " for t in joined]))
            else:
                at = ends[:, skeleton.n_channels - 1]
                cuts.append((at, at, [b" " + t for t in joined]))
    block = _apply_cuts(text.frames_block, cuts)
    return text.bom + b"".join(header) + block + text.trailer


def render_without_positions(motion: Motion, joint: int) -> bytes:
    """The BVH bytes with ``joint``'s position channels (and their values) removed."""
    spec = motion.skeleton.joints[joint]
    columns = sorted(c for c in (spec.channel_column(n) for n in POSITION_CHANNELS) if c is not None)
    if not columns:
        return motion.text.bom + b"".join(motion.text.header_lines) + motion.text.frames_block + motion.text.trailer
    n_channels = motion.skeleton.n_channels
    starts, ends = _frame_token_spans(motion)
    cuts = []
    for c in columns:  # a value and the white space after it (before it, for the last column)
        if c + 1 < n_channels:
            cuts.append((starts[:, c], starts[:, c + 1], [b""] * motion.n_frames))
        else:
            cuts.append((ends[:, c - 1], ends[:, c], [b""] * motion.n_frames))
    header = list(motion.text.header_lines)
    line = header[spec.channels_line]
    body = line.rstrip(b"\r\n")
    indent = body[: len(body) - len(body.lstrip())]
    kept = [c for c in spec.channels if c not in POSITION_CHANNELS]
    header[spec.channels_line] = indent + f"CHANNELS {len(kept)} {' '.join(kept)}".rstrip().encode() + line[len(body):]
    return motion.text.bom + b"".join(header) + _apply_cuts(motion.text.frames_block, cuts) + motion.text.trailer


def _with_position_channels(line: bytes, joint: Joint) -> bytes:
    body = line.rstrip(b"\r\n")
    ending = line[len(body):]
    indent = body[: len(body) - len(body.lstrip())]
    names = " ".join(POSITION_CHANNELS + joint.channels)
    return indent + f"CHANNELS {len(joint.channels) + 3} {names}".encode() + ending


def write_atomic(data: bytes, path: str | os.PathLike) -> None:
    """Write to a temporary file beside ``path`` and rename it into place."""
    path = Path(path)
    folder = path.parent if str(path.parent) else Path(".")
    handle, temporary = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=folder)
    try:
        with os.fdopen(handle, "wb") as out:
            out.write(data)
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
