#!/usr/bin/env python3
"""write_ros2_bags.py OUT_DIR: small ROS 2 bags for recording_ros2_tests, written independently of
MapStation's C++ readers and decoders (standard library only; zstd and lz4 through ctypes).

The same 3 sensor_msgs/msg/PointCloud2 scans and 25 sensor_msgs/msg/Imu samples, CDR-serialized
here, go into:
  humble.db3       rosbag2's SQLite3 schema as Humble writes it (no message definitions)
  jazzy.db3        Jazzy's schema: schema / metadata / message_definitions tables, type hashes
  zstd.mcap        MCAP, ros2msg schemas, cdr channels, zstd chunks, message indexes and summary
  lz4.mcap         the same with lz4 (LZ4 frame) chunks
  plain.mcap       uncompressed chunks, no summary (readers must scan)
  unchunked.mcap   messages outside chunks, no summary
  unchunked_summary.mcap  messages outside chunks, a summary without chunk indexes
  expected.json    every message (topic, log time, payload hex) and what it holds (scan points,
                   IMU values), the topics with counts and times.
"""
import ctypes
import ctypes.util
import json
import os
import sqlite3
import struct
import sys
import zlib

BASE_NS = 1_700_000_000_000_000_000
LIDAR, IMU = "/livox/points", "/imu/data"
PC2, IMU_TYPE = "sensor_msgs/msg/PointCloud2", "sensor_msgs/msg/Imu"

HEADER_DEF = "builtin_interfaces/Time stamp\nstring frame_id\n"
TIME_DEF = "int32 sec\nuint32 nanosec\n"
SEP = "=" * 80 + "\n"
POINTFIELD_DEF = ("uint8 INT8    = 1\nuint8 UINT8   = 2\nuint8 INT16   = 3\nuint8 UINT16  = 4\n"
                  "uint8 INT32   = 5\nuint8 UINT32  = 6\nuint8 FLOAT32 = 7\nuint8 FLOAT64 = 8\n"
                  "string name\nuint32 offset\nuint8 datatype\nuint32 count\n")
PC2_DEF = ("std_msgs/Header header\nuint32 height\nuint32 width\nPointField[] fields\nbool is_bigendian\n"
           "uint32 point_step\nuint32 row_step\nuint8[] data\nbool is_dense\n"
           + SEP + "MSG: std_msgs/Header\n" + HEADER_DEF
           + SEP + "MSG: builtin_interfaces/Time\n" + TIME_DEF
           + SEP + "MSG: sensor_msgs/PointField\n" + POINTFIELD_DEF)
IMU_DEF = ("std_msgs/Header header\ngeometry_msgs/Quaternion orientation\nfloat64[9] orientation_covariance\n"
           "geometry_msgs/Vector3 angular_velocity\nfloat64[9] angular_velocity_covariance\n"
           "geometry_msgs/Vector3 linear_acceleration\nfloat64[9] linear_acceleration_covariance\n"
           + SEP + "MSG: std_msgs/Header\n" + HEADER_DEF
           + SEP + "MSG: builtin_interfaces/Time\n" + TIME_DEF
           + SEP + "MSG: geometry_msgs/Quaternion\nfloat64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n"
           + SEP + "MSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z\n")


class Cdr:
    """CDR (XCDR1) little endian: encapsulation header 00 01 00 00, alignment from after it."""

    def __init__(self):
        self.b = bytearray()

    def align(self, n):
        while len(self.b) % n:
            self.b.append(0)

    def put(self, fmt, *v):
        self.align(struct.calcsize(fmt[-1]))
        self.b += struct.pack("<" + fmt, *v)

    def string(self, s):
        raw = s.encode() + b"\0"
        self.put("I", len(raw))
        self.b += raw

    def header(self, stamp_ns, frame):
        self.put("i", stamp_ns // 1_000_000_000)
        self.put("I", stamp_ns % 1_000_000_000)
        self.string(frame)

    def bytes(self):
        return b"\x00\x01\x00\x00" + bytes(self.b)


def pointcloud2_cdr(stamp_ns, frame, fields, point_step, data):
    """A dense 1-row sensor_msgs/msg/PointCloud2 in CDR: `fields` as (name, offset, datatype),
    `data` the packed points of `point_step` bytes each."""
    c = Cdr()
    c.header(stamp_ns, frame)
    c.put("I", 1)
    c.put("I", len(data) // point_step)
    c.put("I", len(fields))
    for name, offset, datatype in fields:
        c.string(name)
        c.put("I", offset)
        c.put("B", datatype)
        c.put("I", 1)
    c.put("B", 0)
    c.put("I", point_step)
    c.put("I", len(data))
    c.put("I", len(data))
    c.b += data
    c.put("B", 1)
    return c.bytes()


def pointcloud2(stamp_ns, index):
    fields = [("x", 0, 7), ("y", 4, 7), ("z", 8, 7), ("intensity", 12, 7), ("time", 16, 7), ("ring", 20, 4)]
    points = []
    for i in range(5 + index):
        points.append((1.0 + i + 0.25 * index, -2.0 + 0.5 * i, 0.1 * i, float(10 * i + index), 0.01 * i, i % 4))
    data = bytearray()
    for p in points:
        data += struct.pack("<fffffH2x", *p)
    message = pointcloud2_cdr(stamp_ns, "livox_frame", fields, 24, data)
    # What a decoder must find: float32 values as stored.
    stored = [[struct.unpack("<f", struct.pack("<f", v))[0] for v in p[:5]] + [p[5]] for p in points]
    return message, {"stamp_ns": stamp_ns, "frame_id": "livox_frame", "points": stored}


def imu(stamp_ns, index):
    gyro = (0.01 * index, -0.02, 0.03 + 0.001 * index)
    acc = (0.1, 0.2 * index, 9.81)
    c = Cdr()
    c.header(stamp_ns, "imu_link")
    c.put("dddd", 0.0, 0.0, 0.0, 1.0)
    c.put("9d", *([0.0] * 9))
    c.put("ddd", *gyro)
    c.put("9d", *([0.0] * 9))
    c.put("ddd", *acc)
    c.put("9d", *([0.0] * 9))
    return c.bytes(), {"stamp_ns": stamp_ns, "gyro": list(gyro), "acc": list(acc)}


def messages():
    out = []
    for i in range(3):
        stamp = BASE_NS + i * 100_000_000
        data, content = pointcloud2(stamp, i)
        out.append({"topic": LIDAR, "log_time": stamp + 3_000_000, "data": data, "content": content})
    for i in range(25):
        stamp = BASE_NS + i * 10_000_000
        data, content = imu(stamp, i)
        out.append({"topic": IMU, "log_time": stamp + 500_000, "data": data, "content": content})
    out.sort(key=lambda m: m["log_time"])
    return out


# ---- SQLite3 (rosbag2 sqlite3 storage plugin) --------------------------------------------------
def write_db3(path, msgs, jazzy):
    if os.path.exists(path):
        os.remove(path)
    db = sqlite3.connect(path)
    if jazzy:
        db.execute("CREATE TABLE schema(schema_version INTEGER PRIMARY KEY,ros_distro TEXT NOT NULL);")
        db.execute("INSERT INTO schema VALUES (4, 'jazzy')")
        db.execute("CREATE TABLE metadata(id INTEGER PRIMARY KEY,metadata_version INTEGER NOT NULL,metadata TEXT NOT NULL);")
        db.execute("CREATE TABLE topics(id INTEGER PRIMARY KEY,name TEXT NOT NULL,type TEXT NOT NULL,"
                   "serialization_format TEXT NOT NULL,offered_qos_profiles TEXT NOT NULL,type_description_hash TEXT NOT NULL);")
        db.execute("CREATE TABLE message_definitions(id INTEGER PRIMARY KEY,topic_type TEXT NOT NULL,encoding TEXT NOT NULL,"
                   "encoded_message_definition TEXT NOT NULL,type_description_hash TEXT NOT NULL);")
        db.execute("INSERT INTO message_definitions VALUES (1, ?, 'ros2msg', ?, 'RIHS01_aa')", (PC2, PC2_DEF))
        db.execute("INSERT INTO message_definitions VALUES (2, ?, 'ros2msg', ?, 'RIHS01_bb')", (IMU_TYPE, IMU_DEF))
        db.execute("INSERT INTO topics VALUES (1, ?, ?, 'cdr', '', 'RIHS01_aa')", (LIDAR, PC2))
        db.execute("INSERT INTO topics VALUES (2, ?, ?, 'cdr', '', 'RIHS01_bb')", (IMU, IMU_TYPE))
    else:
        db.execute("CREATE TABLE topics(id INTEGER PRIMARY KEY,name TEXT NOT NULL,type TEXT NOT NULL,"
                   "serialization_format TEXT NOT NULL,offered_qos_profiles TEXT NOT NULL);")
        db.execute("INSERT INTO topics VALUES (1, ?, ?, 'cdr', '')", (LIDAR, PC2))
        db.execute("INSERT INTO topics VALUES (2, ?, ?, 'cdr', '')", (IMU, IMU_TYPE))
    db.execute("CREATE TABLE messages(id INTEGER PRIMARY KEY,topic_id INTEGER NOT NULL,timestamp INTEGER NOT NULL,"
               "data BLOB NOT NULL);")
    db.execute("CREATE INDEX timestamp_idx ON messages (timestamp ASC);")
    # Rows inserted in an order other than time order: readers must sort by timestamp.
    order = sorted(range(len(msgs)), key=lambda i: (msgs[i]["topic"], i))
    for row, i in enumerate(order, start=1):
        m = msgs[i]
        db.execute("INSERT INTO messages VALUES (?, ?, ?, ?)",
                   (row, 1 if m["topic"] == LIDAR else 2, m["log_time"], m["data"]))
    db.commit()
    db.close()


# ---- MCAP (from the specification) --------------------------------------------------------------
def _lib(name, fallback):
    return ctypes.CDLL(ctypes.util.find_library(name) or fallback)


def zstd_compress(data):
    z = _lib("zstd", "libzstd.so.1")
    z.ZSTD_compressBound.restype = ctypes.c_size_t
    z.ZSTD_compressBound.argtypes = [ctypes.c_size_t]
    z.ZSTD_compress.restype = ctypes.c_size_t
    z.ZSTD_compress.argtypes = [ctypes.c_void_p, ctypes.c_size_t, ctypes.c_void_p, ctypes.c_size_t, ctypes.c_int]
    z.ZSTD_isError.argtypes = [ctypes.c_size_t]
    cap = z.ZSTD_compressBound(len(data))
    dst = ctypes.create_string_buffer(cap)
    n = z.ZSTD_compress(dst, cap, data, len(data), 3)
    assert not z.ZSTD_isError(n)
    return dst.raw[:n]


def lz4_compress(data):
    z = _lib("lz4", "liblz4.so.1")
    z.LZ4F_compressFrameBound.restype = ctypes.c_size_t
    z.LZ4F_compressFrameBound.argtypes = [ctypes.c_size_t, ctypes.c_void_p]
    z.LZ4F_compressFrame.restype = ctypes.c_size_t
    z.LZ4F_compressFrame.argtypes = [ctypes.c_void_p, ctypes.c_size_t, ctypes.c_void_p, ctypes.c_size_t, ctypes.c_void_p]
    z.LZ4F_isError.argtypes = [ctypes.c_size_t]
    cap = z.LZ4F_compressFrameBound(len(data), None)
    dst = ctypes.create_string_buffer(cap)
    n = z.LZ4F_compressFrame(dst, cap, data, len(data), None)
    assert not z.LZ4F_isError(n)
    return dst.raw[:n]


def s_(text):
    raw = text.encode() if isinstance(text, str) else text
    return struct.pack("<I", len(raw)) + raw


def rec(op, content):
    return struct.pack("<BQ", op, len(content)) + content


def schema_rec(sid, name, definition):
    return rec(0x03, struct.pack("<H", sid) + s_(name) + s_("ros2msg") + s_(definition))


def channel_rec(cid, sid, topic):
    meta = s_("offered_qos_profiles") + s_("")
    return rec(0x04, struct.pack("<HH", cid, sid) + s_(topic) + s_("cdr") + struct.pack("<I", len(meta)) + meta)


def message_rec(cid, seq, log_time, data):
    return rec(0x05, struct.pack("<HIQQ", cid, seq, log_time, log_time - 1000) + data)


def attachment_rec(log_time, name, media_type, data):
    body = struct.pack("<QQ", log_time, log_time - 5) + s_(name) + s_(media_type) + struct.pack("<Q", len(data)) + data
    return rec(0x09, body + struct.pack("<I", zlib.crc32(body)))


def metadata_rec(name, pairs):
    entries = b"".join(s_(k) + s_(v) for k, v in sorted(pairs.items()))
    return rec(0x0C, s_(name) + struct.pack("<I", len(entries)) + entries)


def write_mcap(path, msgs, compression, chunked=True, summary=True, per_chunk=8, extras=False):
    topics = {LIDAR: (1, PC2, PC2_DEF), IMU: (2, IMU_TYPE, IMU_DEF)}
    out = bytearray(b"\x89MCAP0\r\n")
    out += rec(0x01, s_("ros2") + s_("mapstation test writer"))
    chunk_indexes, seen, counts = [], set(), {}
    seq = {}
    groups = [msgs[i:i + per_chunk] for i in range(0, len(msgs), per_chunk)] if chunked else [msgs]
    for group in groups:
        body, index = bytearray(), {}
        for m in group:
            cid, typ, definition = topics[m["topic"]]
            if cid not in seen:
                seen.add(cid)
                body += schema_rec(cid, typ, definition)
                body += channel_rec(cid, cid, m["topic"])
            seq[cid] = seq.get(cid, 0) + 1
            counts[cid] = counts.get(cid, 0) + 1
            index.setdefault(cid, []).append((m["log_time"], len(body)))
            body += message_rec(cid, seq[cid], m["log_time"], m["data"])
        if not chunked:
            out += body
            continue
        packed = {"zstd": zstd_compress, "lz4": lz4_compress, "": bytes}[compression](bytes(body))
        start, end = min(m["log_time"] for m in group), max(m["log_time"] for m in group)
        chunk_start = len(out)
        out += rec(0x06, struct.pack("<QQQI", start, end, len(body), zlib.crc32(body)) + s_(compression)
                   + struct.pack("<Q", len(packed)) + packed)
        chunk_length = len(out) - chunk_start
        offsets, mi_start = {}, len(out)
        for cid in sorted(index):
            offsets[cid] = len(out)
            entries = b"".join(struct.pack("<QQ", t, o) for t, o in index[cid])
            out += rec(0x07, struct.pack("<H", cid) + struct.pack("<I", len(entries)) + entries)
        omap = b"".join(struct.pack("<HQ", c, o) for c, o in sorted(offsets.items()))
        chunk_indexes.append(rec(0x08, struct.pack("<QQQQ", start, end, chunk_start, chunk_length)
                                 + struct.pack("<I", len(omap)) + omap
                                 + struct.pack("<Q", len(out) - mi_start) + s_(compression)
                                 + struct.pack("<QQ", len(packed), len(body))))
    attachment_index = metadata_index = b""
    if extras:  # an attachment and a metadata record, with their indexes in the summary
        at = len(out)
        out += attachment_rec(BASE_NS, "calibration.yaml", "application/yaml", b"lidar_to_imu: [0, 0, 0.1]\n")
        attachment_index = rec(0x0A, struct.pack("<QQQQQ", at, len(out) - at, BASE_NS, BASE_NS - 5, 26)
                             + s_("calibration.yaml") + s_("application/yaml"))
        at = len(out)
        out += metadata_rec("rosbag2", {"ros_distro": "jazzy", "storage": "mcap"})
        metadata_index = rec(0x0D, struct.pack("<QQ", at, len(out) - at) + s_("rosbag2"))
    out += rec(0x0F, struct.pack("<I", zlib.crc32(out)))
    summary_start = summary_offset_start = 0
    if summary:
        summary_start = len(out)
        groups_out = []
        schema_bytes = b"".join(schema_rec(c, t, d) for c, t, d in sorted(topics.values()))
        channel_bytes = b"".join(channel_rec(c, c, name) for name, (c, t, d) in sorted(topics.items(), key=lambda x: x[1][0]))
        cmap = b"".join(struct.pack("<HQ", c, n) for c, n in sorted(counts.items()))
        stats = rec(0x0B, struct.pack("<QHIIIIQQ", len(msgs), 2, 2, int(extras), int(extras), len(chunk_indexes),
                                      min(m["log_time"] for m in msgs), max(m["log_time"] for m in msgs))
                    + struct.pack("<I", len(cmap)) + cmap)
        group_list = [(0x03, schema_bytes), (0x04, channel_bytes), (0x0B, stats), (0x08, b"".join(chunk_indexes))]
        if extras:
            group_list += [(0x0A, attachment_index), (0x0D, metadata_index)]
        for op, blob in group_list:
            groups_out.append((op, len(out), len(blob)))
            out += blob
        summary_offset_start = len(out)
        for op, start, length in groups_out:
            out += rec(0x0E, struct.pack("<BQQ", op, start, length))
    footer_start = len(out)
    out += struct.pack("<BQ", 0x02, 20) + struct.pack("<QQ", summary_start, summary_offset_start)
    crc = zlib.crc32(out[summary_start if summary_start else footer_start:])
    out += struct.pack("<I", crc) + b"\x89MCAP0\r\n"
    with open(path, "wb") as f:
        f.write(out)


def main():
    out_dir = sys.argv[1]
    os.makedirs(out_dir, exist_ok=True)
    msgs = messages()
    write_db3(os.path.join(out_dir, "humble.db3"), msgs, jazzy=False)
    write_db3(os.path.join(out_dir, "jazzy.db3"), msgs, jazzy=True)
    write_mcap(os.path.join(out_dir, "zstd.mcap"), msgs, "zstd", extras=True)
    write_mcap(os.path.join(out_dir, "lz4.mcap"), msgs, "lz4")
    write_mcap(os.path.join(out_dir, "plain.mcap"), msgs, "", summary=False)
    write_mcap(os.path.join(out_dir, "unchunked.mcap"), msgs, "", chunked=False, summary=False)
    write_mcap(os.path.join(out_dir, "unchunked_summary.mcap"), msgs, "", chunked=False, summary=True)
    topics = []
    for name, typ in [(LIDAR, PC2), (IMU, IMU_TYPE)]:
        times = [m["log_time"] for m in msgs if m["topic"] == name]
        topics.append({"name": name, "type": typ, "count": len(times), "first": min(times), "last": max(times)})
    expected = {"topics": topics,
                "definitions": {PC2: PC2_DEF, IMU_TYPE: IMU_DEF},
                "messages": [{"topic": m["topic"], "log_time": m["log_time"], "data": m["data"].hex(),
                              "content": m["content"]} for m in msgs]}
    with open(os.path.join(out_dir, "expected.json"), "w") as f:
        json.dump(expected, f, indent=1)


if __name__ == "__main__":
    main()
