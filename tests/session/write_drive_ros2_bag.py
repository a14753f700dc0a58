#!/usr/bin/python3
"""Writes a MapStation session (as `mapstation simulate` makes it) as a ROS 2 bag: one
sensor_msgs/msg/PointCloud2 per scan on /livox/points (x y z intensity time float32, time in
seconds from header.stamp = t_begin + 1.7e9 s) and one sensor_msgs/msg/Imu per imu.csv sample on
/imu/data, CDR-serialized and stored by tests/recording/write_ros2_bags.py's independent writers.

usage: write_drive_ros2_bag.py SESSION_DIR OUT (OUT.mcap: MCAP with zstd chunks;
       OUT.db3: SQLite3 as Jazzy writes it; OUT a folder: NAME_0.db3 + metadata.yaml)
Standard library only.
"""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "recording"))
sys.path.insert(0, HERE)

import write_ros2_bags as ros2  # noqa: E402
from write_drive_bag import GRAVITY, read_imu_csv, read_pcd  # noqa: E402

EPOCH_NS = 1_700_000_000 * 1_000_000_000


def pointcloud2(points, stamp_ns, frame):
    fields = [("x", 0, 7), ("y", 4, 7), ("z", 8, 7), ("intensity", 12, 7), ("time", 16, 7)]
    data = bytearray()
    for x, y, z, i, t in points:
        data += ros2.struct.pack("<fffff", x, y, z, i, t)
    return ros2.pointcloud2_cdr(stamp_ns, frame, fields, 20, data)


def imu(stamp_ns, gyro, acc):
    c = ros2.Cdr()
    c.header(stamp_ns, "imu_link")
    c.put("dddd", 0.0, 0.0, 0.0, 1.0)
    c.put("9d", *([0.0] * 9))
    c.put("ddd", *gyro)
    c.put("9d", *([0.0] * 9))
    c.put("ddd", *acc)
    c.put("9d", *([0.0] * 9))
    return c.bytes()


def main():
    import json
    session, out = sys.argv[1], sys.argv[2]
    with open(os.path.join(session, "session.json")) as f:
        s = json.load(f)
    msgs = []
    for scan in s["scans"]:
        stamp = EPOCH_NS + round(scan["t_begin"] * 1e9)
        points = read_pcd(os.path.join(session, scan["file"]))
        msgs.append({"topic": ros2.LIDAR, "log_time": EPOCH_NS + round(scan["t_end"] * 1e9),
                     "data": pointcloud2(points, stamp, scan.get("sensor_id") or "lidar")})
    if s.get("imu_file"):
        for t, gyro, acc in read_imu_csv(os.path.join(session, s["imu_file"])):
            stamp = EPOCH_NS + round(t * 1e9)
            msgs.append({"topic": ros2.IMU, "log_time": stamp, "data": imu(stamp, gyro, acc)})
    msgs.sort(key=lambda m: m["log_time"])
    if out.endswith(".mcap"):
        ros2.write_mcap(out, msgs, "zstd")
    elif out.endswith(".db3"):
        ros2.write_db3(out, msgs, jazzy=True)
    else:
        os.makedirs(out, exist_ok=True)
        name = os.path.basename(os.path.normpath(out))
        ros2.write_db3(os.path.join(out, name + "_0.db3"), msgs, jazzy=False)
        with open(os.path.join(out, "metadata.yaml"), "w") as f:
            f.write("rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: sqlite3\n"
                    "  relative_file_paths:\n    - " + name + "_0.db3\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
