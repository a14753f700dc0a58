#!/usr/bin/env python3
"""The markdown table of `scripts/bench loops`, from the files it left in WORK.

usage: loops_table.py WORK

Reads WORK/sim_report.json, sim_eval_{odometry,optimized}.json, sim_loops.json (the simulated
drive) and, when present, WORK/hku_report.json, hku_eval_{odometry,optimized,refined}.json,
hku_loops.json (hku_mb_keyframes). Standard library only.
"""
import json
import os
import sys


def load(work, name):
    path = os.path.join(work, name)
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return json.load(f)


def step(report, name):
    return next(s for s in report["steps"] if s["name"] == name)


def phases(s):
    parts = ", ".join(f"{t['phase']} {t['seconds']:.1f}" for t in s.get("timings", []) if t["seconds"] >= 0.05)
    return f"{s['seconds']:.1f} s" + (f" ({parts})" if parts else "")


def loop_figures(loops):
    accepted = loops["loops"].get("accepted", {"count": 0, "within": 0, "max_m": 0.0, "max_deg": 0.0})
    total = sum(v["count"] for v in loops["loops"].values())
    return accepted, total


def verdict(ok):
    return "met" if ok else "**missed**"


def simulated(work):
    report = load(work, "sim_report.json")
    if report is None:
        return
    loops_step, graph = step(report, "loops"), step(report, "posegraph")
    f = loops_step["figures"]
    before = load(work, "sim_eval_odometry.json")["ate_rmse_m"]
    after = load(work, "sim_eval_optimized.json")["ate_rmse_m"]
    accepted, total = loop_figures(load(work, "sim_loops.json"))
    print("## Simulated garage drive (180 s, seed 1, Avia, drifted odometry)")
    print()
    print("`simulate --duration 180 --seed 1 --drifted-odometry --drift-scale 1.5`, `new --odometry drifted_odometry.tum`, "
          "`--batch --steps loops,posegraph`; truth = `ground_truth/scan_poses.tum`.")
    print()
    print("| figure | value | target | |")
    print("|---|---|---|---|")
    print(f"| scans | {f['scans_with_pose']} | | |")
    print(f"| loops proposed by the step / accepted | {f['proposed']} / {f['accepted']} | | |")
    print(f"| place recognition: matches / loops / accepted | {f.get('place_recognition_matches', 0)} / "
          f"{f.get('place_recognition_loops', 0)} / {f.get('place_recognition_accepted', 0)} | | |")
    ok_precision = accepted["within"] == accepted["count"] and accepted["count"] > 0
    print(f"| accepted loops within 0.2 m / 1 deg of the truth | {accepted['within']} / {accepted['count']} "
          f"(worst {accepted['max_m']:.3f} m, {accepted['max_deg']:.2f} deg) | all | {verdict(ok_precision)} |")
    print(f"| loop closures in the session | {total} | <= 200 | {verdict(total <= 200)} |")
    print(f"| ATE odometry -> optimized (SE(3), RMSE) | {before:.3f} m -> {after:.3f} m ({after / before:.3f} x) "
          f"| <= 0.1 x | {verdict(after <= 0.1 * before)} |")
    print(f"| time: loops | {phases(loops_step)} | | |")
    print(f"| time: posegraph | {phases(graph)} | | |")
    print()


def hku(work):
    report = load(work, "hku_report.json")
    if report is None:
        print("hku_mb_keyframes: not measured (shared data not found).")
        return
    loops_step, graph, refine = step(report, "loops"), step(report, "posegraph"), step(report, "refine")
    f, r = loops_step["figures"], refine["figures"]
    ate = {s: load(work, f"hku_eval_{s}.json")["ate_rmse_m"] for s in ("odometry", "optimized", "refined")}
    accepted, total = loop_figures(load(work, "hku_loops.json"))
    print("## hku_mb_keyframes (457 real Livox keyframes, FAST-LIO2 odometry)")
    print()
    print("`new --odometry odom_poses.txt --timestamps times.txt`, `--batch --steps loops,posegraph,refine`; "
          "reference = `optimized_poses.txt` (SC-PGO, not ground truth).")
    print()
    print("| figure | value |")
    print("|---|---|")
    print(f"| loops proposed / accepted (in the session: {total}) | {f['proposed']} / {f['accepted']} |")
    print(f"| place recognition: matches / loops / accepted | {f.get('place_recognition_matches', 0)} / "
          f"{f.get('place_recognition_loops', 0)} / {f.get('place_recognition_accepted', 0)} |")
    print(f"| accepted loops within 0.2 m / 1 deg of optimized_poses | {accepted['within']} / {accepted['count']} "
          f"(worst {accepted['max_m']:.3f} m, {accepted['max_deg']:.2f} deg) |")
    print(f"| ATE vs optimized_poses: odometry / optimized / refined | {ate['odometry']:.3f} / "
          f"{ate['optimized']:.3f} / {ate['refined']:.3f} m |")
    print(f"| plane thickness before -> after refine (sigma; variance) | {1000 * r['plane_sigma_before_m']:.2f} -> "
          f"{1000 * r['plane_sigma_after_m']:.2f} mm; {r['plane_thickness_before_m2']:.3g} -> "
          f"{r['plane_thickness_after_m2']:.3g} m^2 |")
    print(f"| MME before -> after refine | {r['mme_before']:.3f} -> {r['mme_after']:.3f} |")
    print(f"| time: loops | {phases(loops_step)} |")
    print(f"| time: posegraph | {phases(graph)} |")
    print(f"| time: refine | {phases(refine)} |")
    print()


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__.strip().splitlines()[2])
    simulated(sys.argv[1])
    hku(sys.argv[1])


if __name__ == "__main__":
    main()
