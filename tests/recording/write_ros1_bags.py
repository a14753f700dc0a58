#!/usr/bin/python3
"""Writes the ROS 1 bags recording_ros1_tests reads, with the rosbag package Debian ships
(python3-rosbag, an independent writer), and expected.json holding every value written.

usage: /usr/bin/python3 write_ros1_bags.py OUT_DIR

Bags (each topic's values are a deterministic function of the message index):
  clouds_none.bag, clouds_bz2.bag, clouds_lz4.bag  every topic, small chunks so there are many
  unindexed_cut.bag     clouds_bz2.bag cut at its index_pos (a copy that lost its index)
  unindexed_open.bag    copied while still open after bag.flush() (index_pos 0, all chunks closed)
  unindexed_crash.bag   copied while a chunk is still being written (uncompressed; index_pos 0)
  short.bag             an Imu cut to 50 bytes (written raw) and a PointCloud2 whose data holds 10
                        of its 100 points
Topics: /os/points (Ouster x y z intensity t ring, point_step 32 with padding), /points_xyz
(x y z only, 2 rows with row padding), /velodyne_points (x y z intensity ring time), /livox/lidar
(livox_ros_driver/CustomMsg, defined at run time from its .msg text), /imu (sensor_msgs/Imu),
/chatter (std_msgs/String, a type MapStation does not decode).
"""
import json
import math
import os
import shutil
import struct
import sys

import genpy
import genpy.dynamic
import rosbag
from sensor_msgs.msg import Imu, PointCloud2, PointField
from std_msgs.msg import Header, String

LIVOX_MSG = """Header header
uint64 timebase
uint32 point_num
uint8 lidar_id
uint8[3] rsvd
CustomPoint[] points
================================================================================
MSG: std_msgs/Header
uint32 seq
time stamp
string frame_id
================================================================================
MSG: livox_ros_driver/CustomPoint
uint32 offset_time
float32 x
float32 y
float32 z
uint8 reflectivity
uint8 tag
uint8 line
"""
LIVOX = genpy.dynamic.generate_dynamic("livox_ros_driver/CustomMsg", LIVOX_MSG)
CustomMsg, CustomPoint = LIVOX["livox_ros_driver/CustomMsg"], LIVOX["livox_ros_driver/CustomPoint"]

MESSAGES = 6
BASE_SEC = 1700000000


def f32(v):
    """The float32 nearest v, as the Python float the decoder must return."""
    return struct.unpack("<f", struct.pack("<f", v))[0]


def stamp(i, offset_ns=0):
    return genpy.Time(BASE_SEC + i // 10, (i % 10) * 100000000 + offset_ns)


def seconds(t):
    return t.secs + t.nsecs * 1e-9


def header(i, frame, offset_ns=0):
    return Header(seq=i, stamp=stamp(i, offset_ns), frame_id=frame)


def cloud(i, frame, fields, point_step, width, height, row_pad, pack_point):
    """A PointCloud2; pack_point(i, r, c) -> (bytes of one point, expected dict or None for NaN)."""
    data = bytearray()
    expected = []
    dropped = 0
    for r in range(height):
        for c in range(width):
            raw, exp = pack_point(i, r, c)
            assert len(raw) <= point_step
            data += raw + b"\xab" * (point_step - len(raw))
            if exp is None:
                dropped += 1
            else:
                expected.append(exp)
        data += b"\xcd" * row_pad
    msg = PointCloud2(header=header(i, frame, 7000), height=height, width=width,
                      fields=[PointField(name=n, offset=o, datatype=d, count=1) for n, o, d in fields],
                      is_bigendian=False, point_step=point_step, row_step=width * point_step + row_pad,
                      data=bytes(data), is_dense=dropped == 0)
    return msg, {"stamp": seconds(msg.header.stamp), "frame_id": frame, "dropped": dropped, "points": expected}


def ouster_point(i, r, c):
    x, y, z = f32(0.5 * c + i), f32(-0.25 * c), f32(0.01 * (c % 7) - 1.0)
    if c % 11 == 5:
        x = float("nan")
    intensity, t_ns, ring = f32(10.0 + c), 100000 * c + i, c % 16
    raw = struct.pack("<fff4xfIH", x, y, z, intensity, t_ns, ring)
    if math.isnan(x):
        return raw, None
    return raw, {"xyz": [x, y, z], "intensity": intensity, "time": t_ns * 1e-9, "ring": ring}


def xyz_point(i, r, c):
    x, y, z = f32(1.0 + c), f32(2.0 * r), f32(i * 0.5)
    return struct.pack("<fff", x, y, z), {"xyz": [x, y, z]}


def velodyne_point(i, r, c):
    x, y, z = f32(3.0 - 0.1 * c), f32(0.2 * c), f32(0.3)
    if c == 3:
        y = float("inf")
    intensity, ring, t = f32(c * 2.0), c % 32, f32(0.0001 * c)
    raw = struct.pack("<fff4xfHf", x, y, z, intensity, ring, t)
    if math.isinf(y):
        return raw, None
    return raw, {"xyz": [x, y, z], "intensity": intensity, "time": t, "ring": ring}


def livox(i):
    points, expected = [], []
    timebase = (BASE_SEC + i) * 1000000000 + 123456
    for k in range(40):
        p = CustomPoint(offset_time=2500 * k, x=f32(k * 0.1), y=f32(-k * 0.2), z=f32(1.5), reflectivity=(k * 7) % 256,
                        tag=0x10, line=k % 6)
        points.append(p)
        expected.append({"xyz": [p.x, p.y, p.z], "intensity": float(p.reflectivity), "time": p.offset_time * 1e-9,
                         "ring": p.line})
    msg = CustomMsg(header=header(i, "livox_frame"), timebase=timebase, point_num=len(points), lidar_id=1,
                    rsvd=[0, 0, 0], points=points)
    return msg, {"stamp": timebase * 1e-9, "frame_id": "livox_frame", "dropped": 0, "points": expected}


def imu(i):
    m = Imu(header=header(i, "imu_link", 5000000))
    m.orientation.w = 1.0
    m.angular_velocity.x, m.angular_velocity.y, m.angular_velocity.z = 0.01 * i, -0.02, 0.5
    m.linear_acceleration.x, m.linear_acceleration.y, m.linear_acceleration.z = 0.1, 0.2 * i, 9.81
    m.orientation_covariance = [0.0] * 9
    return m, {"t": seconds(m.header.stamp), "gyro": [0.01 * i, -0.02, 0.5], "acc": [0.1, 0.2 * i, 9.81]}


def messages():
    """(topic, message, log time, expected) in the order written."""
    out = []
    for i in range(MESSAGES):
        log = stamp(i, 9000000)
        out.append(("/os/points", *cloud(i, "os_sensor", [("x", 0, 7), ("y", 4, 7), ("z", 8, 7), ("intensity", 16, 7),
                                                          ("t", 20, 6), ("ring", 24, 4)], 32, 24, 1, 0, ouster_point),
                    log))
        out.append(("/points_xyz", *cloud(i, "map", [("x", 0, 7), ("y", 4, 7), ("z", 8, 7)], 12, 5, 2, 8, xyz_point), log))
        out.append(("/velodyne_points", *cloud(i, "velodyne", [("x", 0, 7), ("y", 4, 7), ("z", 8, 7), ("intensity", 16, 7),
                                                                ("ring", 20, 4), ("time", 22, 7)], 32, 10, 1, 0,
                                                velodyne_point), log))
        out.append(("/livox/lidar", *livox(i), log))
        for k in range(3):
            m, e = imu(3 * i + k)
            out.append(("/imu", m, e, stamp(3 * i + k, 6000000)))
        out.append(("/chatter", String(data="hello %d" % i), {}, log))
    return [(t, m, lt, e) for t, m, e, lt in out]


def write(path, compression, stop_after=None, snapshot=None, flush_first=False):
    bag = rosbag.Bag(path, "w", compression=compression, chunk_threshold=4096)
    try:
        for n, (topic, msg, log, _) in enumerate(messages()):
            bag.write(topic, msg, t=log)
            if stop_after is not None and n + 1 == stop_after:
                if flush_first:
                    bag.flush()
                bag._file.flush()  # what is on disk when the recorder dies
                shutil.copyfile(path, snapshot)
                break
    finally:
        bag.close()


def index_pos(path):
    with open(path, "rb") as f:
        head = f.read(4096 + 64)
    at = head.index(b"index_pos=") + len("index_pos=")
    return struct.unpack("<Q", head[at:at + 8])[0]


def write_short(path):
    import io
    bag = rosbag.Bag(path, "w")
    try:
        m, _ = imu(0)
        buf = io.BytesIO()
        m.serialize(buf)
        bag.write("/imu", (m._type, buf.getvalue()[:50], m._md5sum, None, Imu), t=stamp(0), raw=True)
        c, _ = cloud(0, "os_sensor", [("x", 0, 7), ("y", 4, 7), ("z", 8, 7)], 12, 10, 1, 0, xyz_point)
        c.width = 100
        bag.write("/os/points", c, t=stamp(1))
    finally:
        bag.close()


def main():
    out = sys.argv[1]
    os.makedirs(out, exist_ok=True)
    for c in ("none", "bz2", "lz4"):
        write(os.path.join(out, "clouds_%s.bag" % c), c)
    cut = os.path.join(out, "unindexed_cut.bag")
    shutil.copyfile(os.path.join(out, "clouds_bz2.bag"), cut)
    with open(cut, "r+b") as f:
        f.truncate(index_pos(cut))
    write_short(os.path.join(out, "short.bag"))
    all_messages = messages()
    write(os.path.join(out, "scratch_open.bag"), "lz4", stop_after=len(all_messages) - 3,
          snapshot=os.path.join(out, "unindexed_open.bag"), flush_first=True)
    write(os.path.join(out, "scratch_crash.bag"), "none", stop_after=len(all_messages) - 5,
          snapshot=os.path.join(out, "unindexed_crash.bag"))
    expected = {"messages": [{"topic": t, "log_time_ns": lt.to_nsec(), "expected": e} for t, _, lt, e in all_messages],
                "open_messages": len(all_messages) - 3, "crash_messages": len(all_messages) - 5}
    with open(os.path.join(out, "expected.json"), "w") as f:
        json.dump(expected, f)


if __name__ == "__main__":
    main()
