#!/usr/bin/python3
"""write_bench_bags.py OUT_DIR [--scans 100] [--points 24000] [--imu-rate 200] [--seed 1]: the bags
tests/recording/bag_read_bench times, written by the test writers, independently of MapStation:
ROS 1 bags by Debian's rosbag package (uncompressed, lz4, bz2 chunks), MCAP and SQLite3 (Jazzy)
ROS 2 bags by write_ros2_bags.py's serializers (pointcloud2_cdr, write_mcap, write_db3).

A drive of `scans` PointCloud2 scans at 10 Hz, each `points` points of x y z intensity time
(float32) and ring (uint16), 24 bytes a point as write_ros2_bags.py lays them out, from a seeded
32-ring sensor in a room (ranges smooth with 1 cm noise, so chunks compress about as real scans
do), and sensor_msgs/Imu at `imu-rate` Hz. Prints one line per bag: file scans imu points.
numpy only generates the points; every byte layout is the writers'.
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import write_ros2_bags as r2  # noqa: E402

import genpy  # noqa: E402
import rosbag  # noqa: E402
from sensor_msgs.msg import Imu, PointCloud2, PointField  # noqa: E402
from std_msgs.msg import Header  # noqa: E402

FIELDS = [("x", 0, 7), ("y", 4, 7), ("z", 8, 7), ("intensity", 12, 7), ("time", 16, 7), ("ring", 20, 4)]
POINT = np.dtype([("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("intensity", "<f4"), ("time", "<f4"),
                  ("ring", "<u2"), ("pad", "<u2")])
RINGS = 32


def scan_bytes(rng, index, points):
    """One scan's packed points: a 32-ring sensor turning once per 0.1 s in a 20 x 12 x 3 m room."""
    p = np.zeros(points, dtype=POINT)
    k = np.arange(points)
    ring = k % RINGS
    azimuth = 2 * np.pi * (k // RINGS) / max(1, points // RINGS) + 0.01 * index
    elevation = np.radians(-15 + 30 * ring / (RINGS - 1))
    # Distance to the room's walls and floor / ceiling along the ray, 1 cm range noise.
    dx, dy, dz = np.cos(elevation) * np.cos(azimuth), np.cos(elevation) * np.sin(azimuth), np.sin(elevation)
    with np.errstate(divide="ignore"):
        tx = np.where(dx != 0, (10.0 - np.sign(dx) * 0.05 * index) / np.abs(dx), np.inf)
        ty = np.where(dy != 0, 6.0 / np.abs(dy), np.inf)
        tz = np.where(dz > 0, 2.0 / np.maximum(dz, 1e-9), np.where(dz < 0, 1.0 / np.maximum(-dz, 1e-9), np.inf))
    r = np.minimum(np.minimum(tx, ty), tz) + rng.normal(0.0, 0.01, points)
    p["x"], p["y"], p["z"] = r * dx, r * dy, r * dz
    p["intensity"] = rng.integers(0, 256, points)
    p["time"] = 0.1 * k / points
    p["ring"] = ring
    return p.tobytes()


def drive(args):
    """(kind, stamp_ns, index, data) in log-time order; data = packed points for a scan."""
    rng = np.random.default_rng(args.seed)
    out = []
    for i in range(args.scans):
        out.append(("scan", r2.BASE_NS + i * 100_000_000, i, scan_bytes(rng, i, args.points)))
    imu_count = int(args.scans * 0.1 * args.imu_rate)
    for i in range(imu_count):
        out.append(("imu", r2.BASE_NS + i * 1_000_000_000 // args.imu_rate, i, None))
    out.sort(key=lambda m: (m[1], m[0]))
    return out, imu_count


def write_ros2(out_dir, msgs):
    ros2 = []
    for kind, stamp, i, data in msgs:
        if kind == "scan":
            ros2.append({"topic": r2.LIDAR, "log_time": stamp + 3_000_000,
                         "data": r2.pointcloud2_cdr(stamp, "lidar", FIELDS, POINT.itemsize, data)})
        else:
            ros2.append({"topic": r2.IMU, "log_time": stamp + 500_000, "data": r2.imu(stamp, i)[0]})
    names = []
    # About 1 MB chunks, as rosbag2's MCAP writer makes them (its default chunk size is 768 KiB).
    per_chunk = 40
    for name, compression in [("drive_plain.mcap", ""), ("drive_zstd.mcap", "zstd"), ("drive_lz4.mcap", "lz4")]:
        r2.write_mcap(os.path.join(out_dir, name), ros2, compression, per_chunk=per_chunk)
        names.append(name)
    r2.write_db3(os.path.join(out_dir, "drive_jazzy.db3"), ros2, jazzy=True)
    names.append("drive_jazzy.db3")
    return names


def ros1_time(stamp_ns):
    return genpy.Time(stamp_ns // 1_000_000_000, stamp_ns % 1_000_000_000)


def write_ros1(out_dir, msgs):
    names = []
    for name, compression in [("drive_none.bag", "none"), ("drive_lz4.bag", "lz4"), ("drive_bz2.bag", "bz2")]:
        bag = rosbag.Bag(os.path.join(out_dir, name), "w", compression=compression)
        try:
            for kind, stamp, i, data in msgs:
                header = Header(seq=i, stamp=ros1_time(stamp), frame_id="lidar" if kind == "scan" else "imu_link")
                if kind == "scan":
                    n = len(data) // POINT.itemsize
                    msg = PointCloud2(header=header, height=1, width=n,
                                      fields=[PointField(name=f, offset=o, datatype=d, count=1) for f, o, d in FIELDS],
                                      is_bigendian=False, point_step=POINT.itemsize, row_step=len(data), data=data,
                                      is_dense=True)
                    bag.write("/points", msg, t=ros1_time(stamp + 3_000_000))
                else:
                    m = Imu(header=header)
                    m.orientation.w = 1.0
                    m.angular_velocity.x, m.angular_velocity.z = 0.01 * (i % 100), 0.3
                    m.linear_acceleration.z = 9.81
                    bag.write("/imu", m, t=ros1_time(stamp + 500_000))
        finally:
            bag.close()
        names.append(name)
    return names


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("out_dir")
    parser.add_argument("--scans", type=int, default=100)
    parser.add_argument("--points", type=int, default=24000)
    parser.add_argument("--imu-rate", type=int, default=200)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    if args.scans < 1 or args.points < RINGS or args.imu_rate < 1:
        sys.exit("write_bench_bags.py: need --scans >= 1, --points >= %d, --imu-rate >= 1" % RINGS)
    os.makedirs(args.out_dir, exist_ok=True)
    msgs, imu_count = drive(args)
    for name in write_ros1(args.out_dir, msgs) + write_ros2(args.out_dir, msgs):
        print("%s %d %d %d" % (name, args.scans, imu_count, args.scans * args.points))


if __name__ == "__main__":
    main()
