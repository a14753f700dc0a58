#!/usr/bin/env python3
"""How close a session's loop closures are to a reference trajectory (scripts/bench, tests/app).

usage: loop_accuracy.py SESSION.json REFERENCE [--format tum|kitti] [--max-m 0.2] [--max-deg 1]

REFERENCE holds one pose per scan, in the session's scan order (a simulation's
ground_truth/scan_poses.tum, or a KITTI pose list such as hku_mb_keyframes/optimized_poses.txt).
For every loop, the error between its measurement T_from_to and the reference's relative pose
T_from^-1 T_to: translation (m) and rotation angle (deg). Prints one JSON object: per status the
count, how many lie within both bounds, and the worst errors. Standard library only.
"""
import argparse
import json
import math
import sys


def matmul(a, b):
    return [[sum(a[r][k] * b[k][c] for k in range(4)) for c in range(4)] for r in range(4)]


def inverse(t):
    r = [[t[c][r] for c in range(3)] for r in range(3)]  # R^T
    p = [-sum(r[i][k] * t[k][3] for k in range(3)) for i in range(3)]
    return [r[0] + [p[0]], r[1] + [p[1]], r[2] + [p[2]], [0.0, 0.0, 0.0, 1.0]]


def from_quaternion(x, y, z, qx, qy, qz, qw):
    n = math.sqrt(qx * qx + qy * qy + qz * qz + qw * qw)
    qx, qy, qz, qw = qx / n, qy / n, qz / n, qw / n
    return [
        [1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw), x],
        [2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw), y],
        [2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy), z],
        [0.0, 0.0, 0.0, 1.0],
    ]


def read_poses(path, fmt):
    poses = []
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            v = [float(x) for x in line.split()]
            if fmt == "tum":
                poses.append(from_quaternion(*v[1:8]))
            else:
                poses.append([v[0:4], v[4:8], v[8:12], [0.0, 0.0, 0.0, 1.0]])
    return poses


def errors(estimate, truth):
    e = matmul(inverse(truth), estimate)
    t = math.sqrt(sum(e[i][3] ** 2 for i in range(3)))
    c = max(-1.0, min(1.0, (e[0][0] + e[1][1] + e[2][2] - 1.0) / 2.0))
    return t, math.degrees(math.acos(c))


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("session")
    p.add_argument("reference")
    p.add_argument("--format", choices=["tum", "kitti"], default="tum")
    p.add_argument("--max-m", type=float, default=0.2)
    p.add_argument("--max-deg", type=float, default=1.0)
    a = p.parse_args()
    with open(a.session) as f:
        session = json.load(f)
    reference = read_poses(a.reference, a.format)
    scans = session.get("scans", [])
    if len(scans) != len(reference):
        sys.exit(f"{a.reference}: {len(reference)} poses for {len(scans)} scans")
    index = {s["id"]: k for k, s in enumerate(scans)}
    out = {}
    for loop in session.get("loop_closures", []):
        m = loop["measurement"]
        measured = [m[0:4], m[4:8], m[8:12], m[12:16]]
        i, j = index[loop["from"]], index[loop["to"]]
        t, r = errors(measured, matmul(inverse(reference[i]), reference[j]))
        s = out.setdefault(loop["status"], {"count": 0, "within": 0, "max_m": 0.0, "max_deg": 0.0, "outliers": []})
        s["count"] += 1
        if t <= a.max_m and r <= a.max_deg:
            s["within"] += 1
        else:
            s["outliers"].append({"from": loop["from"], "to": loop["to"], "m": round(t, 3), "deg": round(r, 2),
                                  "method": loop.get("method", "")})
        s["max_m"] = max(s["max_m"], t)
        s["max_deg"] = max(s["max_deg"], r)
    print(json.dumps({"bounds": {"m": a.max_m, "deg": a.max_deg}, "loops": out}))


if __name__ == "__main__":
    main()
