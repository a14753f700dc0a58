#!/usr/bin/env python3
"""The table of `scripts/bench odometry`: the LiDAR-only odometry step on hku_mb_keyframes (from the
--batch JSON report, the eval JSON and /usr/bin/time's user+system seconds) and the naive
scan-to-scan ICP row printed by odometry_keyframes_bench. Standard library only."""
import json
import os
import sys


def main(out):
    report = json.load(open(os.path.join(out, "hku_report.json")))
    step = report["steps"][0]
    figures = step["figures"]
    ev = json.load(open(os.path.join(out, "hku_eval.json")))
    user, system = (float(x) for x in open(os.path.join(out, "hku_cpu.txt")).read().split()[:2])
    scans = figures["scans"]
    fitness = figures.get("scan_fitness", [])
    low = sum(1 for f in fitness[1:] if f < 0.5)
    print("hku_mb_keyframes (457 real Livox keyframes, no IMU used), reference `optimized_poses.txt`, SE(3)-aligned;")
    print("ours: `mapstation new --scans --timestamps` then `--batch --steps odometry` with default options (1 thread);")
    print("the CPU column is the whole command (reading the scans included) per keyframe.")
    print()
    print("| run | ms/keyframe (step, wall) | CPU ms/keyframe | ATE RMSE | ATE max | rotation RMSE | failed | degenerate | fitness < 0.5 | voxels scan/map |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---|")
    ate = ev["ate"]
    print("| ours, LiDAR-only odometry step | %.1f | %.1f | %.3f m | %.3f m | %.2f° | %d | %d | %d | %.2f / %.2f m |" % (
        figures["mean_ms_per_scan"], 1000.0 * (user + system) / scans, ate["translation"]["rmse_m"],
        ate["translation"]["max_m"], ate["rotation"]["rmse_deg"], figures["failures"],
        figures.get("degenerate_scans", 0), low, figures.get("source_voxel_size", 0.0), figures.get("map_voxel_size", 0.0)))
    for line in open(os.path.join(out, "naive.txt")):
        if line.startswith("| naive"):
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            # method, wall ms, CPU ms, ATE m, max m, rot deg, bad, fail, degn
            print("| %s | %s | %s | %s m | %s m | %s° | %s | – | – | – |" % (
                cells[0], cells[1], cells[2], cells[3], cells[4], cells[5], cells[7]))
    print()
    print("Target (issue 16): ATE ≤ 0.15 m, ≤ 60 ms per keyframe on 1 thread.")


if __name__ == "__main__":
    main(sys.argv[1])
