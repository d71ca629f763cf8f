"""Vectorised scanning of BVH frame lines: token spans and numbers, straight from the bytes.

Works on a uint8 view of the file in line-aligned chunks (bounded memory). Numbers are
parsed exactly: the digits make an int64 mantissa M and the value is M / 10^d (or
M * 10^e) in one IEEE operation, which is correctly rounded, the same double as
``float(token)``. Tokens outside that form (more than 15 digits, exponents beyond 22,
nan, inf, text) go through ``float()`` one by one.
"""

from __future__ import annotations

import numpy as np

WHITESPACE = np.zeros(256, bool)
WHITESPACE[[32, 9, 10, 13, 11, 12]] = True
_POW10 = 10.0 ** np.arange(23)
_CHUNK = 1 << 22  # bytes per chunk (4 MiB)
_MAX_TOKEN = 40  # longer tokens take the slow path


def chunks(raw: np.ndarray, breaks: np.ndarray):
    """(start, end, first line, line count) windows of about _CHUNK bytes, ending after a line break."""
    n_lines = len(breaks) if (breaks.size and breaks[-1] >= len(raw) - 1) else len(breaks) + 1
    ends = np.append(breaks + 1, len(raw))[:n_lines]
    start, line = 0, 0
    while line < n_lines:
        last = int(np.searchsorted(ends, start + _CHUNK, side="right"))
        last = max(last, line + 1)
        last = min(last, n_lines)
        end = int(ends[last - 1])
        yield start, end, line, last - line
        start, line = end, last


def token_spans(window: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Start and end offsets of the whitespace-separated tokens in a byte window."""
    space = WHITESPACE[window]
    edges = np.flatnonzero(np.diff(space.view(np.int8), prepend=np.int8(1), append=np.int8(1)))
    return edges[0::2], edges[1::2]


def parse_numbers(window: np.ndarray, starts: np.ndarray, ends: np.ndarray) -> np.ndarray:
    """The float value of each token (NaN-free tokens only are exact; see the module doc)."""
    n = len(starts)
    out = np.empty(n)
    if n == 0:
        return out
    lengths = ends - starts
    width = int(min(lengths.max(), _MAX_TOKEN))
    columns = np.arange(width)
    inside = columns[None, :] < lengths[:, None]
    index = np.minimum(starts[:, None] + columns[None, :], len(window) - 1)
    chars = np.where(inside, window[index], 0)
    negative = chars[:, 0] == 45
    signed = negative | (chars[:, 0] == 43)
    body = inside.copy()
    body[:, 0] &= ~signed
    digits = chars - 48
    is_digit = body & (chars >= 48) & (chars <= 57)
    is_dot = body & (chars == 46)
    is_exp = body & ((chars == 101) | (chars == 69))
    seen_exp = np.cumsum(is_exp, axis=1) > 0
    mantissa_part = ~seen_exp
    exp_sign_at = np.roll(is_exp, 1, axis=1)
    exp_sign_at[:, 0] = False
    exp_sign = exp_sign_at & body & ((chars == 45) | (chars == 43))
    mantissa_digit = is_digit & mantissa_part
    exponent_digit = is_digit & seen_exp
    valid = (body == (is_digit | is_dot | is_exp | exp_sign)).all(axis=1)
    valid &= is_dot.sum(axis=1) <= 1
    valid &= is_exp.sum(axis=1) <= 1
    valid &= ~(is_dot & seen_exp).any(axis=1)
    n_mantissa = mantissa_digit.sum(axis=1)
    has_exp = is_exp.any(axis=1)
    valid &= (n_mantissa >= 1) & (n_mantissa <= 15) & (lengths <= width)
    valid &= ~has_exp | (exponent_digit.sum(axis=1).clip(0, 3) >= 1)
    mantissa = np.zeros(n, np.int64)
    exponent = np.zeros(n, np.int64)
    for j in range(width):  # Horner over the columns, all tokens at once
        m = mantissa_digit[:, j]
        mantissa = np.where(m, mantissa * 10 + digits[:, j], mantissa)
        e = exponent_digit[:, j]
        exponent = np.where(e, np.minimum(exponent * 10 + digits[:, j], 10000), exponent)
    exponent = np.where(exp_sign_at & body & (chars == 45), -1, 1).prod(axis=1) * exponent
    after_dot = (np.cumsum(is_dot, axis=1) > 0) & mantissa_digit
    scale = exponent - after_dot.sum(axis=1)  # value = M * 10^scale
    valid &= np.abs(scale) <= 22
    safe = np.clip(scale, -22, 22)
    value = np.where(safe >= 0, mantissa * _POW10[np.abs(safe)], mantissa / _POW10[np.abs(safe)])
    value = np.where(negative, -value, value)
    out[:] = value
    for k in np.flatnonzero(~valid):  # anything else: Python's own parser (or a ValueError)
        token = window[starts[k]:ends[k]].tobytes()
        try:
            out[k] = float(token)
        except ValueError:
            out[k] = np.nan
    return out


def _frame_windows(data: bytes, start: int, end: int, line_break: int, n_lines: int):
    raw = np.frombuffer(data, np.uint8)[start:end]
    breaks = np.flatnonzero(raw == line_break)
    for a, b, first, count in chunks(raw, breaks):
        window = raw[a:b]
        token_starts, token_ends = token_spans(window)
        local = breaks[(breaks >= a) & (breaks < b)] - a
        line_of_token = np.searchsorted(local, token_starts)
        counts = np.bincount(line_of_token, minlength=count)[:count]
        yield a, window, token_starts, token_ends, first, counts


def parse_block(data: bytes, start: int, end: int, line_break: int, n_lines: int, n_channels: int,
                out: np.ndarray) -> tuple[int, int, int, int]:
    """numpy twin of _speedups.parse_frames (same statuses)."""
    flat = out.reshape(-1)
    seen = 0
    for _, window, token_starts, token_ends, first, counts in _frame_windows(data, start, end, line_break, n_lines):
        wrong = np.flatnonzero(counts != n_channels)
        if wrong.size:
            return 1, first + int(wrong[0]), 0, int(counts[wrong[0]])
        numbers = parse_numbers(window, token_starts, token_ends)
        bad = np.flatnonzero(np.isnan(numbers))
        if bad.size:
            return 2, first + int(bad[0]) // n_channels, int(bad[0]) % n_channels, 0
        flat[first * n_channels:(first + len(counts)) * n_channels] = numbers
        seen = first + len(counts)
    if seen != n_lines:
        return 3, seen, 0, seen
    return 0, n_lines, 0, 0


def column_spans(data: bytes, start: int, end: int, line_break: int, n_lines: int, wanted: np.ndarray,
                 out: np.ndarray) -> int:
    """numpy twin of _speedups.column_spans: absolute [start, end) of the wanted columns per line."""
    for a, _, token_starts, token_ends, first, counts in _frame_windows(data, start, end, line_break, n_lines):
        if counts.size and counts.min() <= wanted.max(initial=-1):
            return -1
        line_first = np.concatenate(([0], np.cumsum(counts)[:-1]))
        index = line_first[:, None] + wanted[None, :]
        rows = slice(first, first + len(counts))
        out[rows, :, 0] = token_starts[index] + a + start
        out[rows, :, 1] = token_ends[index] + a + start
    return 0
