#!/usr/bin/python3
"""Writes a MapStation session (as `mapstation simulate` makes it) as a ROS 1 bag, the way a robot
records a drive: one sensor_msgs/PointCloud2 per scan on /points (x y z intensity float32 and a
per-point time field, header.stamp = the scan's t_begin + --epoch) and one sensor_msgs/Imu per
sample of imu.csv on /imu (rad/s, m/s^2), plus a std_msgs/String on /status.

Needs python3-rosbag (Debian), so run it with /usr/bin/python3 (a pyenv python3 has no rosbag).

usage: write_drive_bag.py SESSION_DIR OUT.bag [--epoch S] [--time-field time|t|none]
                          [--no-imu] [--second-lidar] [--swap-pairs] [--compression none|bz2|lz4]

  --time-field time   float32 seconds from header.stamp (Velodyne style, default)
               t      uint32 nanoseconds from header.stamp (Ouster style)
               none   no per-point time
  --second-lidar      also a /points_rear PointCloud2 topic (3 messages): two LiDAR candidates
  --swap-pairs        stores scans 2k and 2k+1 in swapped receive order (stamps unchanged)
  --bad-message N     scan N's PointCloud2 claims 10 more points than its data holds
"""
import argparse
import csv
import json
import os
import struct
import sys

try:  # write_drive_ros2_bag.py borrows the PCD and CSV readers below without needing rosbag
    import rosbag
    import rospy
    from sensor_msgs.msg import Imu, PointCloud2, PointField
    from std_msgs.msg import String
except ImportError:
    rosbag = None

GRAVITY = 9.80665  # HDMapping CSV stores acceleration in g

PCD_TYPES = {('F', 4): 'f', ('F', 8): 'd', ('U', 1): 'B', ('U', 2): 'H', ('U', 4): 'I', ('I', 1): 'b',
             ('I', 2): 'h', ('I', 4): 'i', ('U', 8): 'Q', ('I', 8): 'q'}


def read_pcd(path):
    """x y z intensity time of a binary PCD (as MapStation writes them), as a list of tuples."""
    with open(path, 'rb') as f:
        data = f.read()
    header = {}
    offset = 0
    while True:
        end = data.index(b'\n', offset)
        line = data[offset:end].decode('ascii').strip()
        offset = end + 1
        if not line or line.startswith('#'):
            continue
        key, *values = line.split()
        header[key] = values
        if key == 'DATA':
            break
    if header['DATA'][0] != 'binary':
        raise SystemExit(path + ': only binary PCD is read here')
    fields = header['FIELDS']
    fmt = '<' + ''.join(PCD_TYPES[(t, int(s))] for t, s in zip(header['TYPE'], header['SIZE']))
    size = struct.calcsize(fmt)
    count = int(header['POINTS'][0])
    rows = [struct.unpack_from(fmt, data, offset + i * size) for i in range(count)]
    index = {name: i for i, name in enumerate(fields)}
    out = []
    for r in rows:
        out.append((r[index['x']], r[index['y']], r[index['z']],
                    r[index['intensity']] if 'intensity' in index else 0.0,
                    r[index['time']] if 'time' in index else 0.0))
    return out


def to_time(seconds):
    return rospy.Time(secs=int(seconds), nsecs=int(round((seconds - int(seconds)) * 1e9)) % 1000000000)


def cloud_message(points, stamp, frame, time_field):
    msg = PointCloud2()
    msg.header.stamp = to_time(stamp)
    msg.header.frame_id = frame
    msg.height = 1
    msg.width = len(points)
    msg.fields = [PointField('x', 0, PointField.FLOAT32, 1), PointField('y', 4, PointField.FLOAT32, 1),
                  PointField('z', 8, PointField.FLOAT32, 1), PointField('intensity', 12, PointField.FLOAT32, 1)]
    fmt = '<ffff'
    if time_field == 'time':
        msg.fields.append(PointField('time', 16, PointField.FLOAT32, 1))
        fmt += 'f'
    elif time_field == 't':
        msg.fields.append(PointField('t', 16, PointField.UINT32, 1))
        fmt += 'I'
    msg.is_bigendian = False
    msg.point_step = struct.calcsize(fmt)
    msg.row_step = msg.point_step * msg.width
    msg.is_dense = True
    packed = bytearray()
    for x, y, z, i, t in points:
        if time_field == 'time':
            packed += struct.pack(fmt, x, y, z, i, t)
        elif time_field == 't':
            packed += struct.pack(fmt, x, y, z, i, int(round(t * 1e9)))
        else:
            packed += struct.pack(fmt, x, y, z, i)
    msg.data = bytes(packed)
    return msg


def read_imu_csv(path):
    samples = []
    with open(path, newline='') as f:
        for row in csv.DictReader(f):
            t = float(row['timestamp']) * 1e-9
            gyro = [float(row['gyroX']), float(row['gyroY']), float(row['gyroZ'])]
            acc = [float(row['accX']) * GRAVITY, float(row['accY']) * GRAVITY, float(row['accZ']) * GRAVITY]
            samples.append((t, gyro, acc))
    return samples


def main():
    p = argparse.ArgumentParser()
    p.add_argument('session')
    p.add_argument('bag')
    p.add_argument('--epoch', type=float, default=1700000000.0)
    p.add_argument('--time-field', choices=['time', 't', 'none'], default='time')
    p.add_argument('--no-imu', action='store_true')
    p.add_argument('--second-lidar', action='store_true')
    p.add_argument('--swap-pairs', action='store_true')
    p.add_argument('--compression', choices=['none', 'bz2', 'lz4'], default='none')
    p.add_argument('--bad-message', type=int, default=-1)
    p.add_argument('--repeat-stamp', type=int, default=-1, help='scan N gets the stamp of scan N-1')
    p.add_argument('--nan-imu', type=int, default=-1, help='IMU sample N gets a NaN acceleration')
    a = p.parse_args()
    if rosbag is None:
        raise SystemExit('write_drive_bag.py needs python3-rosbag: run it with /usr/bin/python3')

    with open(os.path.join(a.session, 'session.json')) as f:
        session = json.load(f)
    scans = session['scans']
    with rosbag.Bag(a.bag, 'w', compression=a.compression) as bag:
        bag.write('/status', String(data='recording started'), to_time(a.epoch + scans[0]['t_begin']))
        order = list(range(len(scans)))
        if a.swap_pairs:
            for k in range(0, len(order) - 1, 2):
                order[k], order[k + 1] = order[k + 1], order[k]
        for position, index in enumerate(order):
            scan = scans[index]
            stamp = a.epoch + scan['t_begin']
            if index == a.repeat_stamp:
                stamp = a.epoch + scans[index - 1]['t_begin']
            points = read_pcd(os.path.join(a.session, scan['file']))
            msg = cloud_message(points, stamp, scan.get('sensor_id') or 'lidar', a.time_field)
            if index == a.bad_message:
                msg.width += 10
                msg.row_step = msg.point_step * msg.width
            # Received when the sweep ends; swapped scans keep their stamps but not their place.
            receive = a.epoch + scans[position]['t_end']
            bag.write('/points', msg, to_time(receive))
            if a.second_lidar and index < 3:
                bag.write('/points_rear', msg, to_time(receive))
        if not a.no_imu and session.get('imu_file'):
            for k, (t, gyro, acc) in enumerate(read_imu_csv(os.path.join(a.session, session['imu_file']))):
                if k == a.nan_imu:
                    acc = [float('nan'), acc[1], acc[2]]
                msg = Imu()
                msg.header.stamp = to_time(a.epoch + t)
                msg.header.frame_id = 'imu'
                msg.orientation.w = 1.0
                msg.orientation_covariance[0] = -1.0  # no orientation estimate
                msg.angular_velocity.x, msg.angular_velocity.y, msg.angular_velocity.z = gyro
                msg.linear_acceleration.x, msg.linear_acceleration.y, msg.linear_acceleration.z = acc
                bag.write('/imu', msg, to_time(a.epoch + t))
    return 0


if __name__ == '__main__':
    sys.exit(main())
