"""Parser and writer: every real clip loads and round-trips byte for byte; the writer
changes only the carrier's translation tokens."""

from __future__ import annotations

import numpy as np
import pytest

from footfall import bvh
from footfall.pipeline import ground_motion

from conftest import BUNDLED, ODD, ROOT, SHARED_CLIPS, frame_tokens, needs_shared

WALK = next(p for p in BUNDLED if "02_01_walk" in p.name)
DAZ = next(p for p in BUNDLED if "daz" in p.name)


def _roundtrip(path):
    data = path.read_bytes()
    motion = bvh.parse_bvh(data)
    carrier_values = motion.values[:, :3]
    assert bvh.render(motion, 0, carrier_values) == data  # unchanged values keep their text
    return motion


@pytest.mark.parametrize("path", BUNDLED + ODD, ids=lambda p: p.name)
def test_bundled_clip_round_trips_byte_identical(path):
    motion = _roundtrip(path)
    assert motion.n_frames >= 80 and motion.values.shape[1] == motion.skeleton.n_channels


@needs_shared
@pytest.mark.parametrize("path", SHARED_CLIPS, ids=lambda p: p.name)
def test_every_shared_clip_parses_and_round_trips(path):
    motion = _roundtrip(path)
    frames_line = next(l for l in motion.text.header_lines if l.lstrip().startswith(b"Frames"))
    assert int(frames_line.split()[-1]) == motion.n_frames


def test_values_match_the_text():
    motion = bvh.load(WALK)
    first = motion.text.frames_block.splitlines()[1].split()
    assert np.array_equal(motion.values[1], np.array([float(t) for t in first]))
    hips = motion.skeleton.joints[0]
    assert hips.name == "Hips" and hips.channels[:3] == ("Xposition", "Yposition", "Zposition")
    assert motion.frame_time == pytest.approx(0.0083333)


def test_daz_release_orders_and_tab_header():
    motion = bvh.load(DAZ)
    orders = {"".join(c[0] for c in j.channels if c.endswith("rotation")) for j in motion.skeleton.joints[1:]
              if j.channels}
    assert orders == {"ZXY"}
    assert motion.skeleton.joints[0].channels[3:] == ("Zrotation", "Yrotation", "Xrotation")


def test_grounded_output_changes_only_the_carrier_translation():
    source = WALK.read_bytes()
    motion = bvh.parse_bvh(source)
    result = ground_motion(motion)
    out = result.to_bytes()
    original, written = bvh.parse_bvh(source), bvh.parse_bvh(out)
    assert written.text.header_lines == original.text.header_lines
    before, after = frame_tokens(source), frame_tokens(out)
    assert len(before) == len(after)
    for a, b in zip(before, after):
        assert a[3:] == b[3:]  # every rotation token byte-identical
    assert np.abs(written.values[:, :3] - result.translation).max() < 1e-6


def _synthetic(newline=b"\n", root_channels=b"CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation"):
    lines = [b"HIERARCHY", b"ROOT Hips", b"{", b"\tOFFSET 0 0 0", b"\t" + root_channels,
             b"\tJOINT Leg", b"\t{", b"\t\tOFFSET 0 -10 0",
             b"\t\tCHANNELS 6 Xposition Yposition Zposition Yrotation Xrotation Zrotation",
             b"\t\tEnd Site", b"\t\t{", b"\t\t\tOFFSET 0 -5 1.5e0", b"\t\t}", b"\t}", b"}", b"MOTION",
             b"Frames:\t2", b"Frame Time: .0333333"]
    six = root_channels.split()[1] == b"6"
    root = b"1 2 3 " if six else b""
    frames = [root + b"10 20 30 0.5 -10 0 1.5e1 0 0", root + b"10 20 30 0.25 -10 0 2E-1 90 0"]
    return newline.join(lines + frames) + newline


@pytest.mark.parametrize("newline", [b"\n", b"\r\n", b"\r"], ids=["LF", "CRLF", "CR"])
def test_line_endings_scientific_notation_and_six_channel_child(newline):
    data = _synthetic(newline)
    motion = bvh.parse_bvh(data)
    assert motion.skeleton.n_channels == 12
    assert motion.values[0, 9] == 15.0 and motion.values[1, 9] == 0.2
    assert motion.skeleton.joints[1].channels[:3] == ("Xposition", "Yposition", "Zposition")
    assert motion.skeleton.joints[2].is_end_site and motion.skeleton.joints[2].offset[2] == 1.5
    assert bvh.render(motion, 0, motion.values[:, :3]) == data
    changed = bvh.render(motion, 0, motion.values[:, :3] + 1)
    assert changed.count(newline) == data.count(newline)
    assert bvh.parse_bvh(changed).values[:, 3:].tolist() == motion.values[:, 3:].tolist()


def test_three_channel_root_gains_position_channels():
    data = _synthetic(root_channels=b"CHANNELS 3 Zrotation Xrotation Yrotation")
    motion = bvh.parse_bvh(data)
    assert motion.skeleton.n_channels == 9
    out = bvh.render(motion, 0, np.array([[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]))
    grown = bvh.parse_bvh(out)
    assert grown.skeleton.joints[0].channels == ("Xposition", "Yposition", "Zposition", "Zrotation", "Xrotation", "Yrotation")
    assert grown.values[:, :3].tolist() == [[1, 2, 3], [4, 5, 6]]
    assert grown.values[:, 3:].tolist() == motion.values.tolist()
    assert b"\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n" in out


@pytest.mark.parametrize("newline", [b"\n", b"\r\n"], ids=["LF", "CRLF"])
def test_a_root_without_a_channels_line_gains_one(newline):
    """A ROOT with no CHANNELS line at all (only its child has channels; `make fuzz` found
    it): a line 'CHANNELS 3 Xposition Yposition Zposition' goes in after its OFFSET, with its
    indentation and line ending, and the values in front of each frame; all else is kept."""
    data = _synthetic(newline).replace(b"\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation"
                                       + newline, b"")
    data = data.replace(b"1 2 3 10 20 30 ", b"")  # the ROOT's six values
    motion = bvh.parse_bvh(data)
    assert motion.skeleton.joints[0].channels == () and motion.skeleton.n_channels == 6
    out = bvh.render(motion, 0, np.array([[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]))
    assert b"\tOFFSET 0 0 0" + newline + b"\tCHANNELS 3 Xposition Yposition Zposition" + newline in out
    grown = bvh.parse_bvh(out)
    assert grown.skeleton.joints[0].channels == ("Xposition", "Yposition", "Zposition")
    assert grown.values[:, :3].tolist() == [[1, 2, 3], [4, 5, 6]]
    assert grown.values[:, 3:].tolist() == motion.values.tolist()
    assert out.replace(b"\tCHANNELS 3 Xposition Yposition Zposition" + newline, b"").replace(
        b"1.000000 2.000000 3.000000 ", b"").replace(b"4.000000 5.000000 6.000000 ", b"") == data


def test_utf8_bom_is_kept():
    data = b"\xef\xbb\xbf" + _synthetic()
    motion = bvh.parse_bvh(data)
    assert bvh.render(motion, 0, motion.values[:, :3]) == data


def test_drop_channels_gives_a_three_channel_root():
    motion = bvh.load(WALK)
    out = bvh.render_without_positions(motion, 0)
    dropped = bvh.parse_bvh(out)
    assert dropped.skeleton.joints[0].channels == ("Zrotation", "Yrotation", "Xrotation")
    assert dropped.values.tolist() == motion.values[:, 3:].tolist()
    assert frame_tokens(out)[5] == frame_tokens(WALK.read_bytes())[5][3:]


def test_write_atomic_leaves_no_temporary(tmp_path):
    target = tmp_path / "out.bvh"
    bvh.write_atomic(b"abc", target)
    assert target.read_bytes() == b"abc" and [p.name for p in tmp_path.iterdir()] == ["out.bvh"]


def test_position_channels_in_another_order_are_written_in_their_own_columns():
    """A Z-up export lists its root's positions as Xposition Zposition Yposition: the grounded
    values go to the columns those names head (they went by x, y, z order: an error, or values
    in the wrong columns), and the turned walk grounds as the original does."""
    import variants
    from footfall.pipeline import strip_bytes

    walk = bvh.load(ROOT / "data" / "cmu_02_01_walk.bvh")
    turned = variants.turned_axes(walk, variants.Z_UP)
    assert turned.skeleton.joints[0].channels[:3] == ("Xposition", "Zposition", "Yposition")
    result = ground_motion(bvh.parse_bvh(strip_bytes(turned)))
    written = bvh.parse_bvh(result.to_bytes())
    columns = [written.skeleton.joints[0].channel_column(n) for n in ("Xposition", "Yposition", "Zposition")]
    assert np.abs(written.values[:, columns] - result.translation).max() < 1e-6  # each axis in its own column
    plain = ground_motion(bvh.parse_bvh(strip_bytes(walk))).grounding.translation
    assert np.abs(result.grounding.translation - plain).max() < 1e-6  # Z up inferred: the same path
