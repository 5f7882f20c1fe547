#!/usr/bin/env python3
"""Writes the seeds of the bag fuzzers (fuzz/corpus/fuzz_{mcap,ros1}_records, fuzz_cdr_image):
tiny MCAP and ROS 1 bags and serialized Image/CompressedImage messages, after the formats'
specifications (../shared/rosbags/FORMATS.md). Small on purpose: libFuzzer mutates them."""
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
IMAGE_MSG = ("std_msgs/Header header\nuint32 height\nuint32 width\nstring encoding\n"
             "uint8 is_bigendian\nuint32 step\nuint8[] data\n")


def cdr_string(payload, text):
    while len(payload) % 4:
        payload += b"\0"
    raw = text.encode() + b"\0"
    return payload + struct.pack("<I", len(raw)) + raw


def cdr_image(width=2, height=2, encoding="mono8"):
    p = struct.pack("<iI", 1700000000, 5)
    p = cdr_string(p, "cam")
    while len(p) % 4:
        p += b"\0"
    p += struct.pack("<II", height, width)
    p = cdr_string(p, encoding)
    p += b"\0"  # is_bigendian
    while len(p) % 4:
        p += b"\0"
    step = width * (3 if encoding == "rgb8" else 1)
    data = bytes((i * 37) & 255 for i in range(step * height))
    p += struct.pack("<II", step, len(data)) + data
    return b"\x00\x01\x00\x00" + p


def cdr_compressed():
    p = struct.pack("<iI", 1700000000, 5)
    p = cdr_string(p, "cam")
    p = cdr_string(p, "png")
    while len(p) % 4:
        p += b"\0"
    data = b"\x89PNG\r\n\x1a\n" + b"\0" * 8
    return b"\x00\x01\x00\x00" + p + struct.pack("<I", len(data)) + data


def ros1_string(text):
    raw = text.encode()
    return struct.pack("<I", len(raw)) + raw


def ros1_image():
    data = bytes(range(4))
    return (struct.pack("<III", 7, 1700000000, 5) + ros1_string("cam") + struct.pack("<II", 2, 2)
            + ros1_string("mono8") + b"\0" + struct.pack("<II", 2, len(data)) + data)


def mcap_record(opcode, content):
    return struct.pack("<BQ", opcode, len(content)) + content


def mcap_string(text):
    raw = text.encode()
    return struct.pack("<I", len(raw)) + raw


def mcap_bag(chunked):
    magic = b"\x89MCAP0\r\n"
    header = mcap_record(0x01, mcap_string("ros2") + mcap_string("seed"))
    schema = mcap_record(0x03, struct.pack("<H", 1) + mcap_string("sensor_msgs/msg/Image")
                         + mcap_string("ros2msg") + struct.pack("<I", len(IMAGE_MSG)) + IMAGE_MSG.encode())
    channel = mcap_record(0x04, struct.pack("<HH", 1, 1) + mcap_string("/camera/image_raw")
                          + mcap_string("cdr") + struct.pack("<I", 0))
    message = mcap_record(0x05, struct.pack("<HIQQ", 1, 0, 1700000000000000005, 1700000000000000005)
                          + cdr_image())
    records = schema + channel + message
    if chunked:
        chunk = (struct.pack("<QQQI", 0, 0, len(records), zlib.crc32(records)) + mcap_string("")
                 + struct.pack("<Q", len(records)) + records)
        records = mcap_record(0x06, chunk)
    data_end = mcap_record(0x0F, struct.pack("<I", 0))
    footer = mcap_record(0x02, struct.pack("<QQI", 0, 0, 0))
    return magic + header + records + data_end + footer + magic


def ros1_field(name, value):
    raw = name.encode() + b"=" + value
    return struct.pack("<I", len(raw)) + raw


def ros1_record(fields, data):
    header = b"".join(ros1_field(k, v) for k, v in fields)
    return struct.pack("<I", len(header)) + header + struct.pack("<I", len(data)) + data


def ros1_bag():
    conn = ros1_record([("op", b"\x07"), ("conn", struct.pack("<I", 0)), ("topic", b"/camera/image_raw")],
                       ros1_field("topic", b"/camera/image_raw") + ros1_field("type", b"sensor_msgs/Image")
                       + ros1_field("md5sum", b"060021388200f6f0f447d0fcd9c64743")
                       + ros1_field("message_definition", ("Header header\n" + IMAGE_MSG[23:]).encode()))
    msg = ros1_record([("op", b"\x02"), ("conn", struct.pack("<I", 0)),
                       ("time", struct.pack("<II", 1700000000, 5))], ros1_image())
    inner = conn + msg
    chunk = ros1_record([("op", b"\x05"), ("compression", b"none"), ("size", struct.pack("<I", len(inner)))],
                        inner)
    bag_header = ros1_record([("op", b"\x03"), ("index_pos", struct.pack("<Q", 0)),
                              ("conn_count", struct.pack("<I", 1)), ("chunk_count", struct.pack("<I", 1))],
                             b" " * 64)
    return b"#ROSBAG V2.0\n" + bag_header + chunk + conn


def write(target, name, data):
    with open(os.path.join(HERE, "corpus", target, name), "wb") as f:
        f.write(data)


write("fuzz_mcap_records", "unchunked.mcap", mcap_bag(False))
write("fuzz_mcap_records", "chunked.mcap", mcap_bag(True))
write("fuzz_ros1_records", "chunk_none.bag", ros1_bag())
write("fuzz_cdr_image", "image_mono8.cdr", cdr_image())
write("fuzz_cdr_image", "image_rgb8.cdr", cdr_image(3, 2, "rgb8"))
write("fuzz_cdr_image", "compressed_png.cdr", cdr_compressed())
write("fuzz_cdr_image", "image_mono8.ros1", ros1_image())
