"""Regenerate the bad-file corpus: python tests/data/bad/make_bad_files.py

Each case is tests/data/valid_small.bvh with one defect; expected.tsv pairs each file with
a piece of the one-line error it must give (exit code 1, nothing written).
"""

from __future__ import annotations

import random
from pathlib import Path

HERE = Path(__file__).parent
GOOD = (HERE.parent / "valid_small.bvh").read_bytes()
TEXT = GOOD.decode()
LINES = TEXT.splitlines(keepends=True)
FRAME = LINES[-1]


def sub(old: str, new: str, count: int = 1) -> bytes:
    assert old in TEXT, old
    return TEXT.replace(old, new, count).encode()


def frames(header_frames: str, rows: list[str], time: str = "0.0333333") -> bytes:
    head = TEXT[: TEXT.index("Frames:")]
    return (head + f"Frames: {header_frames}\nFrame Time: {time}\n" + "".join(rows)).encode()


rng = random.Random(7)
ROW = FRAME
CASES: dict[str, tuple[bytes, str]] = {
    "empty": (b"", "the file is empty"),
    "only_whitespace": (b"  \n\t\n\n", "the file is empty"),
    "binary_garbage": (bytes(rng.randrange(256) for _ in range(4000)), "binary file"),
    "utf16": (GOOD.decode().encode("utf-16"), "binary file"),
    "plain_text": (b"hello, this is not motion\n", "not a BVH file"),
    "json": (b'{"frames": [1, 2, 3]}\n', "not a BVH file"),
    "no_hierarchy_keyword": (sub("HIERARCHY\n", ""), "expected HIERARCHY"),
    "no_motion": (TEXT[: TEXT.index("MOTION")].encode(), "no MOTION section"),
    "motion_first": (("MOTION\n" + TEXT).encode(), "expected HIERARCHY"),
    "missing_closing_brace": (sub("\t}\n\tJOINT Head", "\tJOINT Head"), "MOTION before the hierarchy is closed"),
    "extra_closing_brace": (sub("}\nMOTION", "}\n}\nMOTION"), "expected ROOT or MOTION, found '}'"),
    "missing_opening_brace": (sub("JOINT Head\n\t{", "JOINT Head"), "expected '{'"),
    "joint_without_name": (sub("JOINT Head", "JOINT"), "JOINT has no name"),
    "root_without_name": (sub("ROOT Hips", "ROOT"), "ROOT has no name"),
    "duplicate_joint_name": (sub("JOINT RightUpLeg", "JOINT LeftUpLeg"), "duplicate joint name 'LeftUpLeg'"),
    "offset_two_numbers": (sub("OFFSET 10 -5 0", "OFFSET 10 -5"), "OFFSET needs 3 numbers, found 2"),
    "offset_four_numbers": (sub("OFFSET 10 -5 0", "OFFSET 10 -5 0 1"), "OFFSET needs 3 numbers, found more"),
    "offset_no_numbers": (sub("OFFSET 10 -5 0", "OFFSET"), "OFFSET needs 3 numbers, found 0"),
    "offset_not_a_number": (sub("OFFSET 10 -5 0", "OFFSET 10 abc 0"), "OFFSET: 'abc' is not a number"),
    "offset_nan": (sub("OFFSET 10 -5 0", "OFFSET 10 nan 0"), "OFFSET: 'nan' is not a usable number"),
    "offset_inf": (sub("OFFSET 10 -5 0", "OFFSET inf -5 0"), "OFFSET: 'inf' is not a usable number"),
    "offset_huge": (sub("OFFSET 10 -5 0", "OFFSET 1e300 -5 0"), "OFFSET: '1e300' is not a usable number"),
    "joint_without_offset": (sub("\t\tOFFSET 10 -5 0\n", ""), "joint 'LeftUpLeg' has no OFFSET"),
    "channels_count_too_big": (sub("CHANNELS 3 Zrotation Yrotation Xrotation", "CHANNELS 4 Zrotation Yrotation Xrotation"),
                               "CHANNELS says 4 but names 3"),
    "channels_count_too_small": (sub("CHANNELS 3 Zrotation Yrotation Xrotation", "CHANNELS 2 Zrotation Yrotation Xrotation"),
                                 "CHANNELS says 2 but names 3"),
    "channels_count_not_a_number": (sub("CHANNELS 3 Zrotation", "CHANNELS three Zrotation"), "CHANNELS count 'three'"),
    "unknown_channel": (sub("CHANNELS 3 Zrotation Yrotation Xrotation", "CHANNELS 3 Zrotation Wrotation Xrotation"),
                        "unknown channel 'Wrotation'"),
    "channel_twice": (sub("CHANNELS 3 Zrotation Yrotation Xrotation", "CHANNELS 3 Zrotation Zrotation Xrotation"),
                      "names a channel twice"),
    "end_site_with_channels": (sub("\t\t\t\tOFFSET 0 -8 12", "\t\t\t\tOFFSET 0 -8 12\n\t\t\t\tCHANNELS 1 Xrotation"),
                               "an End Site cannot have CHANNELS"),
    "end_site_with_child": (sub("\t\t\t\tOFFSET 0 -8 12", "\t\t\t\tOFFSET 0 -8 12\n\t\t\t\tJOINT Toe\n\t\t\t\t{\n\t\t\t\tOFFSET 0 0 1\n\t\t\t\t}"),
                            "an End Site cannot have children"),
    "unexpected_keyword": (sub("\t\tOFFSET 10 -5 0", "\t\tOFFSET 10 -5 0\n\t\tSCALE 2"), "unexpected 'SCALE'"),
    "root_inside_joint": (sub("JOINT Head", "ROOT Head"), "ROOT inside another joint"),
    "second_root": (sub("MOTION", "ROOT Other\n{\n\tOFFSET 0 0 0\n\tCHANNELS 3 Zrotation Yrotation Xrotation\n}\nMOTION"),
                    "a second ROOT"),
    "no_root": (b"HIERARCHY\nMOTION\nFrames: 1\nFrame Time: 0.01\n0\n", "the hierarchy has no ROOT"),
    "hierarchy_garbage": (sub("ROOT Hips", "BONE Hips"), "expected ROOT or MOTION, found 'BONE'"),
    "missing_frames_line": (sub("Frames: 3\n", ""), "expected 'Frames: N' after MOTION"),
    "frames_not_a_number": (sub("Frames: 3", "Frames: three"), "Frames: 'three' is not a whole number"),
    "frames_fraction": (sub("Frames: 3", "Frames: 2.5"), "Frames: '2.5' is not a whole number"),
    "frames_negative": (sub("Frames: 3", "Frames: -3"), "Frames: -3 is negative"),
    "missing_frame_time": (sub("Frame Time: 0.0333333\n", ""), "expected 'Frame Time: seconds'"),
    "frame_time_zero": (sub("Frame Time: 0.0333333", "Frame Time: 0"), "Frame Time must be positive"),
    "frame_time_negative": (sub("Frame Time: 0.0333333", "Frame Time: -0.01"), "Frame Time must be positive"),
    "frame_time_text": (sub("Frame Time: 0.0333333", "Frame Time: fast"), "Frame Time: 'fast' is not a number"),
    "frame_time_nan": (sub("Frame Time: 0.0333333", "Frame Time: nan"), "Frame Time: 'nan' is not a usable number"),
    "frames_header_larger": (frames("10", [ROW] * 9), "the header says Frames: 10 but 9 frame lines follow"),
    "frames_header_smaller": (frames("2", [ROW] * 3), "the header says Frames: 2 but 3 frame lines follow"),
    "zero_frames": (frames("0", []), "the file has no frames"),
    "zero_frames_with_lines": (frames("0", [ROW]), "Frames: 0 but 1 frame lines follow"),
    "header_only": (TEXT[: TEXT.index("Frames:")].encode(), "expected 'Frames: N' after MOTION"),
    "truncated_last_line": (GOOD[:-20], "frame 2 has"),
    "truncated_mid_file": (GOOD[: len(GOOD) - len(FRAME) - 30], "frame 1 has"),
    "short_frame": (frames("3", [ROW, " ".join(ROW.split()[:-1]) + "\n", ROW]), "frame 1 has 20 values, the hierarchy declares 21 channels"),
    "long_frame": (frames("3", [ROW, ROW.rstrip("\n") + " 5\n", ROW]), "frame 1 has 22 values, the hierarchy declares 21 channels"),
    "value_not_a_number": (frames("3", [ROW, ROW.replace(" 14 ", " x14 ", 1), ROW]), "frame 1, value 9: 'x14' is not a number"),
    "value_nan": (frames("3", [ROW, ROW.replace(" 93 ", " nan ", 1), ROW]), "frame 1, value 2: 'nan' is not a usable number"),
    "value_inf": (frames("3", [ROW, ROW, ROW.replace(" 93 ", " -inf ", 1)]), "frame 2, value 2: '-inf' is not a usable number"),
    "value_huge": (frames("3", [ROW.replace(" 93 ", " 1e300 ", 1), ROW, ROW]), "frame 0, value 2: '1e300' is not a usable number"),
    "values_with_commas": (frames("1", [",".join(ROW.split()) + "\n"]), "frame 0 has 1 values"),
    "no_channels_on_root": (sub("\tCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n", ""),
                            "frame 0 has 21 values, the hierarchy declares 15 channels"),
    "root_partial_position": (frames("3", [" ".join(ROW.split()[1:]) + "\n"] * 3).replace(
        b"CHANNELS 6 Xposition Yposition Zposition", b"CHANNELS 5 Yposition Zposition"), "lacks Xposition"),
    "nothing_below_root": (b"HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition "
                           b"Zrotation Yrotation Xrotation\n}\nMOTION\nFrames: 2\nFrame Time: 0.01\n0 1 0 0 0 0\n0 1 0 0 0 0\n",
                           "nothing below 'Hips' can touch the floor"),
}


def main() -> None:
    for old in HERE.glob("*.bvh"):
        old.unlink()
    rows = []
    for name, (data, message) in CASES.items():
        (HERE / f"{name}.bvh").write_bytes(data)
        rows.append(f"{name}.bvh\t{message}\n")
    (HERE / "expected.tsv").write_text("file\tmessage\n" + "".join(rows))
    print(f"{len(rows)} bad files")


if __name__ == "__main__":
    main()
