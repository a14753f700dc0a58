#!/usr/bin/env python3
"""The table of scripts/bench_tools/odometry_step_bench.sh: one row per run of the `odometry` step
(from the --batch JSON report, the `mapstation eval --json` file and /usr/bin/time's wall, user and
system seconds of the whole --batch command). Standard library only.
    odometry_step_table.py WORK SEED DURATION"""
import json
import os
import sys

ROWS = [
    ("garage_lio", "garage Avia + IMU, LIO step (as users run it)"),
    ("garage_lidar_only", "garage Avia, LiDAR-only step"),
    ("garage_lio_true_start", "garage Avia + IMU, LIO step started at the true first pose"),
    ("garage_lio_true_start_5cm", "garage Avia + IMU, LIO step started 5 cm (x, y, z) off the true first pose"),
    ("fast_lio", "fast turns Avia + IMU, LIO step"),
    ("fast_lidar_only", "fast turns Avia, LiDAR-only step"),
]


def main(work, seed, duration):
    print("The `odometry` step through the CLI (`--batch S --steps odometry`, the session's indoor-walking")
    print("preset, 1 thread), scored by `mapstation eval --align se3` against ground_truth/scan_poses.tum.")
    print("Sessions: `mapstation simulate --sensor avia --duration %s --seed %s`, the garage scenario and" % (duration, seed))
    print("the garage at 2 m/s with 1 m corners (fast turns, up to 137 deg/s). Step ms/scan is the")
    print("registration alone; wall and CPU s are the whole --batch command (reading the scans included).")
    print()
    print("| run | scans | step ms/scan | wall s | CPU s | ATE RMSE | ATE max | rotation RMSE | RPE 10 m | failed |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for key, label in ROWS:
        report_file = os.path.join(work, "report_%s.json" % key)
        if not os.path.exists(report_file):
            print("| %s | not run | | | | | | | | |" % label)
            continue
        step = json.load(open(report_file))["steps"][0]
        figures = step["figures"]
        ev = json.load(open(os.path.join(work, "eval_%s.json" % key)))
        wall, user, system = (float(x) for x in open(os.path.join(work, "time_%s.txt" % key)).read().split()[:3])
        ate = ev["ate"]
        rpe = ev.get("rpe", {})
        rpe_cell = "%.2f mm" % (1000.0 * rpe["translation"]["rmse_m"]) if rpe and "translation" in rpe else "–"
        print("| %s | %d | %.1f | %.1f | %.1f | %.2f cm | %.2f cm | %.3f° | %s | %d |" % (
            label, figures["scans"], figures["mean_ms_per_scan"], wall, user + system,
            100.0 * ate["translation"]["rmse_m"], 100.0 * ate["translation"]["max_m"], ate["rotation"]["rmse_deg"],
            rpe_cell, figures["failures"]))
    print()
    print("The simulated garage's walls, floor and pillars lie on the world axes at round coordinates. Started at")
    print("the true first pose, the step's voxel grids (0.3 m map voxels, 0.15 m map thinning, 0.3 m scan")
    print("subsampling) fall in phase with them; started anywhere else (its own frame, or 5 cm off) they do not, as")
    print("in any real building. The harness of tests/odometry/simulated_session_run.cpp starts at the true pose.")


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit("usage: odometry_step_table.py WORK SEED DURATION")
    main(*sys.argv[1:])
