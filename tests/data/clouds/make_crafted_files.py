#!/usr/bin/env python3
"""Writes the small crafted cloud files used by tests/io/point_cloud_*_test.cpp.

Each file is broken in exactly one way (see README.md). Run from anywhere:
    python3 tests/data/clouds/make_crafted_files.py
"""
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))


def write(name, data):
    mode = "w" if isinstance(data, str) else "wb"
    with open(os.path.join(HERE, name), mode) as f:
        f.write(data)


def pcd_header(points, data, fields="x y z", size="4 4 4", type_="F F F", count="1 1 1"):
    return (
        "# .PCD v0.7 - Point Cloud Data file format\n"
        "VERSION 0.7\n"
        f"FIELDS {fields}\nSIZE {size}\nTYPE {type_}\nCOUNT {count}\n"
        f"WIDTH {points}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {points}\nDATA {data}\n"
    ).encode()


def xyz_points(n):
    return b"".join(struct.pack("<3f", i, 2.0 * i, -1.0) for i in range(n))


def las_file(version_minor, point_format, records, count_override=None, signature=b"LASF"):
    """A minimal LAS file: header, no VLRs, the given raw records (bytes each)."""
    header_size = {2: 227, 3: 235, 4: 375}[version_minor]
    record_length = {0: 20, 1: 28, 2: 26, 3: 34, 6: 30, 7: 36, 8: 38}[point_format]
    count = len(records) if count_override is None else count_override
    h = bytearray(header_size)
    h[0:4] = signature
    h[24] = 1
    h[25] = version_minor
    h[26:26 + 7] = b"crafted"
    h[58:58 + 7] = b"crafted"
    struct.pack_into("<HHHIIBH", h, 90, 1, 2024, header_size, header_size, 0, point_format, record_length)
    legacy = count if (count < 2**32 and point_format < 6) else 0
    struct.pack_into("<I", h, 107, legacy)
    struct.pack_into("<3d", h, 131, 0.01, 0.01, 0.01)
    struct.pack_into("<3d", h, 155, 100.0, 200.0, 0.0)
    struct.pack_into("<6d", h, 179, 101.0, 100.0, 201.0, 200.0, 1.0, 0.0)
    if version_minor == 4:
        struct.pack_into("<Q", h, 247, count)
    return bytes(h) + b"".join(records)


def las_record_format1(ix, iy, iz, intensity, gps_time):
    return struct.pack("<3iHBBbBHd", ix, iy, iz, intensity, 0x09, 2, 0, 0, 1, gps_time)


def main():
    # PCD: binary data cut in the middle of point 5 of 10 (12-byte points, 50 bytes present).
    write("truncated_binary.pcd", pcd_header(10, "binary") + xyz_points(10)[:50])
    # PCD: POINTS claims a billion points, two are present.
    write("points_larger_than_file.pcd", pcd_header(1000000000, "binary") + xyz_points(2))
    # PCD: DATA keyword that PCD does not define.
    write("wrong_data_keyword.pcd", pcd_header(2, "binary_lzma") + xyz_points(2))
    # PCD ascii: the second point has two values instead of three.
    write("wrong_column_count.pcd", pcd_header(3, "ascii") + b"1 2 3\n4 5\n7 8 9\n")
    # PCD ascii with NaN/Inf coordinates: 2 of 6 points must be dropped.
    write("nan_points.pcd", pcd_header(6, "ascii", "x y z intensity", "4 4 4 4", "F F F F", "1 1 1 1") +
          b"1 2 3 10\nnan 0 0 11\n4 5 6 12\n7 nan 9 13\n10 11 12 14\n0.5 0.25 0.125 15\n")
    # PLY: element vertex count far beyond the 3 vertices (36 bytes) present.
    write("vertex_count_too_large.ply",
          b"ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\n"
          b"property float x\nproperty float y\nproperty float z\nend_header\n" + xyz_points(3))
    # PLY big-endian, x y z as double, intensity as ushort, time as float: 3 known vertices.
    vertices = [(1.5, -2.25, 3.0, 100, 0.0), (-4.0, 5.5, 0.125, 200, 0.05), (1e3, 2e3, -3e3, 65535, 0.1)]
    write("big_endian.ply",
          b"ply\nformat binary_big_endian 1.0\ncomment crafted for MapStation tests\nelement vertex 3\n"
          b"property double x\nproperty double y\nproperty double z\nproperty ushort intensity\n"
          b"property float time\nend_header\n" +
          b"".join(struct.pack(">3dHf", *v) for v in vertices))
    # LAS 1.2 format 1, three good records, then variants broken one way each.
    records = [las_record_format1(0, 0, 0, 10, 1.0), las_record_format1(50, 60, 70, 20, 2.0),
               las_record_format1(100, 100, 100, 30, 3.0)]
    write("three_points_1_2_format1.las", las_file(2, 1, records))
    write("bad_signature.las", las_file(2, 1, records, signature=b"LASX"))
    write("truncated_mid_record.las", las_file(2, 1, records)[:-10])
    # LAS 1.4 format 1 claiming 10^12 points (64-bit count; legacy count 0).
    write("huge_count.las", las_file(4, 1, records, count_override=10**12))
    # LAS records with 6 extra bytes each (record length 34 for format 1).
    extra = [r + b"\xAA" * 6 for r in records]
    data = bytearray(las_file(2, 1, extra))
    struct.pack_into("<H", data, 105, 34)
    write("extra_bytes_format1.las", bytes(data))
    # KITTI .bin: 3 whole 16-byte records and 7 stray bytes.
    write("not_multiple_of_16.bin", b"".join(struct.pack("<4f", i, i, i, i) for i in range(3)) + b"\x00" * 7)
    # A .laz name over uncompressed LAS records (refused: no compression bit in the format byte).
    write("compressed.laz", las_file(2, 1, records))


if __name__ == "__main__":
    main()
