"""Every line and datagram format: good records, each kind of bad record, and the framer."""

import math
import struct

import pytest
from hypothesis import given, settings, strategies as st

from FacetonWorkbench.devices.errors import ConfigError, FormatError
from FacetonWorkbench.devices.formats import (DATAGRAM_FORMATS, LINE_FORMATS, Decoder,
                                              format_pose_line, make_fastrak_parser,
                                              nmea_checksum, parse_bno055_line,
                                              parse_json_datagram, parse_matrix_datagram,
                                              parse_matrixf_datagram, parse_pose_line,
                                              parse_razor_line)
from FacetonWorkbench.devices.pose import (Pose, quat_from_axis_angle, quat_to_matrix, rotate)
from FacetonWorkbench.devices.serial_source import LineFramer
from device_helpers import approx_tuple, same_rotation

S = math.sqrt(0.5)


# --- pose -------------------------------------------------------------------------------

def test_pose_line_full_and_separators():
    p, q, b = parse_pose_line("POSE 10.5, -2 3e1 1 0 0 0 B5")
    assert p == (10.5, -2.0, 30.0) and q == (1, 0, 0, 0) and b == 5
    p, q, b = parse_pose_line("POSE 1,2,3,0.7071,0.7071,0,0")
    assert same_rotation(q, (S, S, 0, 0)) and b is None


def test_pose_line_quat_only_and_comments():
    assert parse_pose_line("QUAT 0 0 0 1")[0] is None
    assert parse_pose_line("# hello from the ESP32") is None
    assert parse_pose_line("   ") is None


def test_pose_line_checksum():
    body = "POSE 1 2 3 1 0 0 0"
    assert parse_pose_line(f"{body}*{nmea_checksum(body)}")[0] == (1, 2, 3)
    with pytest.raises(FormatError, match=r"checksum \*00"):
        parse_pose_line(f"{body}*00" if nmea_checksum(body) != "00" else f"{body}*01")


def test_format_pose_line_round_trip():
    pose = Pose((1.25, -3.5, 1000.0), quat_from_axis_angle((1, 2, 3), 0.7), buttons=6)
    p, q, b = parse_pose_line(format_pose_line(pose))
    assert approx_tuple(p, pose.position, 1e-3) and same_rotation(q, pose.rotation, 1e-9)
    assert b == 6


@pytest.mark.parametrize("line, what", [
    ("POSE 1 2 3 1 0 0", "needs 7 numbers"),
    ("QUAT 1 0 0 0 0", "needs 4 numbers"),
    ("POSE 1 2 3 2 0 0 0", "norm 2"),
    ("POSE nan 2 3 1 0 0 0", "x is nan"),
    ("POSE 1 2 3 1 0 0 zero", "field .zero. is not a number"),
    ("QUAT 1 0 0 0 B-1", "button mask"),
    ("POS 1 2 3 1 0 0 0", "not a pose line"),
    ("2 3 1 0 0 0", "not a pose line"),
    ("QUAT 0 0 0 0", "norm 0"),
    ("QUAT 1e999 0 0 0", "not a finite"),
])
def test_pose_line_errors_say_what_and_where(line, what):
    with pytest.raises(FormatError, match=what) as e:
        parse_pose_line(line, "line 7")
    assert str(e.value).startswith("line 7: ")


# --- fastrak ----------------------------------------------------------------------------

def test_fastrak_touching_fields():
    parse = make_fastrak_parser(1)
    p, q, b = parse("01  12.34-105.67   8.90 0.7071 0.0000 0.7071 0.0000")
    assert p == (12.34, -105.67, 8.90) and same_rotation(q, (S, 0, S, 0))


def test_fastrak_other_station_and_error_code():
    assert make_fastrak_parser(1)("02   1.00   2.00   3.00 1.0000 0.0000 0.0000 0.0000") is None
    with pytest.raises(FormatError, match="system error 'E'"):
        make_fastrak_parser(2)("02E  1.00   2.00   3.00 1.0000 0.0000 0.0000 0.0000")
    with pytest.raises(FormatError, match="expected 7"):
        make_fastrak_parser(1)("01   1.00   2.00   3.00  10.00  20.00  30.00")
    with pytest.raises(FormatError, match="not a Fastrak record"):
        make_fastrak_parser(1)("  8.90 0.7071 0.0000 0.7071 0.0000")


def test_fastrak_decoder_units_and_frame():
    dec = Decoder(LINE_FORMATS["fastrak"], station=1)
    pose, _ = dec.decode("01   1.00   2.00   3.00 1.0000 0.0000 0.0000 0.0000", 5.0)
    # inches -> mm, then NED (x fwd, y right, z down) -> Z up: (x, -y, -z)
    assert approx_tuple(pose.position, (25.4, -50.8, -76.2))
    assert pose.timestamp == 5.0
    dec_cm = Decoder(LINE_FORMATS["fastrak"], scale=10.0, frame="zup")
    pose, _ = dec_cm.decode("01   1.00   2.00   3.00 1.0000 0.0000 0.0000 0.0000", 0.0)
    assert approx_tuple(pose.position, (10, 20, 30))
    with pytest.raises(ConfigError, match="no option 'colour'"):
        Decoder(LINE_FORMATS["fastrak"], colour=1)
    with pytest.raises(ConfigError, match="frame='enu'"):
        Decoder(LINE_FORMATS["pose"], frame="enu")


# --- BNO055 -----------------------------------------------------------------------------

def test_bno055_lines():
    _, q, _ = parse_bno055_line("Quaternion: 0.7071, 0.0000, 0.0000, 0.7071")
    assert same_rotation(q, (S, 0, 0, S))
    assert parse_bno055_line("Quaternion: 1.0 0.0 0.0 0.0")[1] == (1, 0, 0, 0)
    assert parse_bno055_line("Calibration: Sys=3 Gyro=3 Accel=1 Mag=3") is None
    assert parse_bno055_line("Orientation: 359.94, -1.50, 2.56") is None
    with pytest.raises(FormatError, match="3 fields"):
        parse_bno055_line("Quaternion: 0.7071, 0.0000, 0.7071")
    with pytest.raises(FormatError, match="not a number"):
        parse_bno055_line("Quaternion: 0.7071, x, 0.0000, 0.7071")
    with pytest.raises(FormatError, match="not a BNO055 line"):
        parse_bno055_line("0.7071, 0.0000, 0.0000, 0.7071")


# --- Razor ------------------------------------------------------------------------------

def test_razor_lines():
    dec = Decoder(LINE_FORMATS["razor"])
    pose, _ = dec.decode("#YPR=90.00,0.00,0.00", 0.0)
    # yaw +90 in NED = the nose turns east = FreeCAD -Y
    assert approx_tuple(rotate(pose.rotation, (1, 0, 0)), (0, -1, 0))
    pose, _ = dec.decode("#YPR=0.00,30.00,0.00", 0.0)
    # pitch up 30 deg: the nose rises (+Z in FreeCAD)
    nose = rotate(pose.rotation, (1, 0, 0))
    assert approx_tuple(nose, (math.cos(math.radians(30)), 0, math.sin(math.radians(30))))
    assert parse_razor_line("#SYNCH00") is None
    with pytest.raises(FormatError, match="not a Razor"):
        parse_razor_line("#YPR=1.0,2.0")
    with pytest.raises(FormatError, match="not a Razor"):
        parse_razor_line("YPR 1 2 3")


# --- datagrams --------------------------------------------------------------------------

def test_json_datagram():
    p, q, b = parse_json_datagram(b'{"p": [1, 2, 3], "q": [0, 0, 1, 0], "b": 2, "extra": 1}')
    assert p == (1, 2, 3) and q == (0, 0, 1, 0) and b == 2
    p, q, b = parse_json_datagram(b'{"rotation": [1, 0, 0, 0]}')
    assert p is None and b is None


@pytest.mark.parametrize("data, what", [
    (b"{", "not JSON"),
    (b"[1, 2]", "must be an object"),
    (b'{"p": [1, 2, 3]}', "no 'q'"),
    (b'{"q": [1, 0, 0]}', "list of 4"),
    (b'{"q": [1, 0, 0, "a"]}', r"'q'\[3\]"),
    (b'{"q": [1, 0, 0, 0], "p": [1, 2]}', "'p' must be"),
    (b'{"q": [1, 0, 0, 0], "b": -1}', "button mask"),
    (b'{"q": [1, 0, 0, 0], "b": true}', "button mask"),
    (b'{"q": [3, 0, 0, 0]}', "norm 3"),
    (b'\xff\xfe', "not JSON"),
])
def test_json_datagram_errors(data, what):
    with pytest.raises(FormatError, match=what):
        parse_json_datagram(data, "datagram 1 from 127.0.0.1:9")


def _mat16(q, t):
    r = quat_to_matrix(q)
    return [r[0][0], r[0][1], r[0][2], t[0], r[1][0], r[1][1], r[1][2], t[1],
            r[2][0], r[2][1], r[2][2], t[2], 0, 0, 0, 1]


def test_matrix_datagrams_ascii_and_float32():
    q = quat_from_axis_angle((0.3, -1, 2), 1.2)
    m = _mat16(q, (100, -200, 300))
    p, q2, _ = parse_matrix_datagram(" ".join(f"{v:.9f}" for v in m).encode())
    assert approx_tuple(p, (100, -200, 300)) and same_rotation(q2, q, 1e-9)
    p, q3, _ = parse_matrixf_datagram(struct.pack("<16f", *m))
    assert approx_tuple(p, (100, -200, 300), 1e-3) and same_rotation(q3, q, 1e-6)


@pytest.mark.parametrize("m, what", [
    ([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 1, 1], "last row"),
    ([2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1], "not orthonormal"),
    ([-1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1], "reflection"),
    ([1, 0, 0, float("nan"), 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1], "not a finite"),
])
def test_matrix_datagram_errors(m, what):
    with pytest.raises(FormatError, match=what):
        parse_matrix_datagram(",".join(map(str, m)).encode())
    with pytest.raises(FormatError, match=what):
        parse_matrixf_datagram(struct.pack("<16f", *m))


def test_matrix_datagram_shape_errors():
    with pytest.raises(FormatError, match="15 numbers"):
        parse_matrix_datagram(b"1 " * 15)
    with pytest.raises(FormatError, match="not ASCII"):
        parse_matrix_datagram(struct.pack("<16f", *([-1e30] * 16)))
    with pytest.raises(FormatError, match="63 bytes"):
        parse_matrixf_datagram(bytes(63))


def test_format_tables_name_every_parser():
    assert set(LINE_FORMATS) == {"pose", "fastrak", "bno055", "razor"}
    assert set(DATAGRAM_FORMATS) == {"json", "matrix", "matrixf"}


# --- framer -----------------------------------------------------------------------------

def test_framer_skips_first_partial_line_and_strips_cr():
    f = LineFramer(max_line=64, skip_first=True)
    assert f.feed(b".00 0.7071\r\nPOSE 1") == []
    assert f.feed(b" 2 3 1 0 0 0\r\n") == [(b"POSE 1 2 3 1 0 0 0", False)]


def test_framer_one_byte_at_a_time():
    f = LineFramer(skip_first=False)
    out = []
    for b in b"QUAT 1 0 0 0\nQUAT 0 1 0 0\n":
        out += f.feed(bytes([b]))
    assert out == [(b"QUAT 1 0 0 0", False), (b"QUAT 0 1 0 0", False)]


def test_framer_drops_overlong_runs_once_and_resyncs():
    f = LineFramer(max_line=32, skip_first=False)
    out = f.feed(b"x" * 100)
    out += f.feed(b"y" * 100)
    out += f.feed(b"tail\nQUAT 1 0 0 0\n")
    assert [o for o in out if o[1]] and len([o for o in out if o[1]]) == 1
    assert out[-1] == (b"QUAT 1 0 0 0", False)
    assert len(f._buf) == 0


@settings(max_examples=300, deadline=None)
@given(st.text(alphabet=st.characters(min_codepoint=32, max_codepoint=126), max_size=200))
def test_checksum_is_the_xor_of_the_bytes(text):
    x = 0
    for b in text.encode("ascii"):
        x ^= b
    assert nmea_checksum(text) == f"{x:02X}"


@settings(max_examples=300, deadline=None)
@given(st.text(max_size=120))
def test_line_parsers_never_raise_anything_but_format_error(text):
    for parse in (parse_pose_line, make_fastrak_parser(1), parse_bno055_line, parse_razor_line):
        try:
            parse(text, "fuzz")
        except FormatError:
            pass


@settings(max_examples=300, deadline=None)
@given(st.one_of(st.binary(max_size=200), st.just(b"[" * 8000), st.just(b'{"q":' + b"[" * 5000)))
def test_datagram_parsers_never_raise_anything_but_format_error(data):
    for parse in (parse_json_datagram, parse_matrix_datagram, parse_matrixf_datagram):
        try:
            parse(data, "fuzz")
        except FormatError:
            pass


def test_the_documented_examples_parse():
    # the examples in docs/devices.md, verbatim
    assert parse_pose_line("QUAT 0.7071,0,0,0.7071 B1*4E")[2] == 1
    assert parse_pose_line("POSE 120.5 -30 1500 1 0 0 0")[0] == (120.5, -30, 1500)
    assert make_fastrak_parser(1)("01  12.34-105.67   8.90 0.7071 0.0000 0.7071 0.0000")
