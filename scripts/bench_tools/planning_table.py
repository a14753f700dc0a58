#!/usr/bin/env python3
"""Coverage-planning table judged by the independent checker (issue 21).

For every map of GRIDMAPS (the extra layers _furnitures/_nogo/_keepout/_gt_segmentation skipped, as
tests/planning/planning_bench.cpp does) this runs
  * `mapstation plan` with each planner asked for (default: full, one-direction, global-greedy),
  * the naive reference `baseline_plan.py --dir best --fill`,
  * `coverage_lb.py` (the lower bound: reachable area / swath width / v_max),
and scores every path with `check_plan.py` (never with MapStation's own numbers). It writes one row per
map: coverage, collisions and time of every planner by the checker, the naive time, ratio ours/naive, the
lower bound, our runtime per 1000 m2 of reachable area (the checker's area), and why our search stopped.
Means are taken only over the maps on which every planner produced a path.

usage: planning_table.py --mapstation BUILD/app/mapstation [--gridmaps DIR] [--tools DIR] [--out TABLE.md]
                         [--only SUBSTR] [--planners full,one-direction,global-greedy] [--cache DIR]
                         [-- extra flags for mapstation plan]
Needs Python 3 with numpy, scipy and PIL (Debian: python3-numpy python3-scipy python3-pil) for the checker;
the checker runs under the interpreter given by --python (default: this one).
"""
import argparse
import json
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time

RADIUS, COVER, VMAX, AMAX = 0.25, 0.25, 1.0, 0.3
EXTRA_LAYERS = ("_furnitures", "_nogo", "_keepout", "_gt_segmentation")


def maps(root, only):
    out = []
    for d in sorted(os.listdir(root)):
        folder = os.path.join(root, d)
        if not os.path.isdir(folder) or (only and only not in d):
            continue
        for f in sorted(os.listdir(folder)):
            stem, ext = os.path.splitext(f)
            if ext == ".yaml" and not any(stem.endswith(s) for s in EXTRA_LAYERS):
                out.append((d, os.path.join(folder, f)))
    return out


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError("%s failed (%d): %s" % (" ".join(cmd[:3]), p.returncode, (p.stderr or p.stdout)[-400:]))
    return p.stdout


def check(py, tools, yaml, csv):
    out = run([py, os.path.join(tools, "check_plan.py"), yaml, csv, str(RADIUS), str(COVER), str(VMAX), str(AMAX)])
    coll, frac, length, turns, t = out.split()[-5:]
    return {"collisions": int(coll), "covered": float(frac), "length": float(length), "turns": int(turns),
            "time": float(t)}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--mapstation", required=True)
    here = os.path.dirname(os.path.abspath(__file__))
    shared = os.path.normpath(os.path.join(here, "..", "..", "..", "shared"))
    ap.add_argument("--gridmaps", default=os.path.join(shared, "data", "gridmaps"))
    ap.add_argument("--tools", default=os.path.join(shared, "tools", "coverage"))
    ap.add_argument("--out", default="")
    ap.add_argument("--only", default="")
    ap.add_argument("--planners", default="full,one-direction,global-greedy")
    ap.add_argument("--cache", default="", help="folder keeping the naive plans and lower bounds between runs "
                                                "(they depend on the map and the checker's tools only)")
    ap.add_argument("--python", default=sys.executable)
    ap.add_argument("plan_flags", nargs="*")
    a = ap.parse_args()
    for p in (a.gridmaps, a.tools):
        if not os.path.isdir(p):
            sys.exit("planning_table.py: no such folder: %s" % p)
    planners = [p for p in a.planners.split(",") if p]
    work = tempfile.mkdtemp(prefix="planning_table_")
    cache = a.cache or work
    os.makedirs(cache, exist_ok=True)
    rows, lines = [], []

    def emit(s):
        print(s, flush=True)
        lines.append(s)

    emit("# Coverage planning judged by check_plan.py (radius %.2f m, cover %.2f m, v_max %.1f m/s, a_max %.1f m/s2)"
         % (RADIUS, COVER, VMAX, AMAX))
    emit("")
    emit("plan flags: %s; planners: %s; 1 thread per run; wall = the planner's own wall clock (runtime_s); "
         "cpu = CPU seconds of the whole `mapstation plan` process (start-up, map reading, writing too), "
         "plan cpu = CPU seconds of the planning thread (the plan call alone, cpu_s of the report); per 1000 m2 of the "
         "checker's reachable area" % (" ".join(a.plan_flags) or "(none)",
                                                                                   ", ".join(planners)))
    emit("")
    head = ["map", "reach m2", "LB s", "naive s", "naive cov%"]
    for p in planners:
        head += ["%s s" % p, "%s cov%%" % p, "%s coll" % p]
    head += ["full/naive", "wall s", "cpu s", "cpu s/1000m2", "plan cpu s", "plan cpu s/1000m2", "stopped by"]
    emit("| " + " | ".join(head) + " |")
    emit("|" + "---|" * len(head))
    for name, yaml in maps(a.gridmaps, a.only):
        row = {"map": name}
        try:
            lb_file = os.path.join(cache, name + ".lb")
            if not os.path.exists(lb_file):
                with open(lb_file, "w") as f:
                    f.write(run([a.python, os.path.join(a.tools, "coverage_lb.py"), yaml, str(RADIUS), str(COVER),
                                 str(VMAX)]))
            area, _, lb = map(float, open(lb_file).read().split()[-3:])
            row["area"], row["lb"] = area, lb
            base_csv = os.path.join(cache, name + ".naive.csv")
            if not os.path.exists(base_csv):
                run([a.python, os.path.join(a.tools, "baseline_plan.py"), yaml, base_csv + ".tmp", "--dir", "best",
                     "--fill", "--radius", str(RADIUS), "--cover", str(COVER)])
                os.replace(base_csv + ".tmp", base_csv)
            row["naive"] = check(a.python, a.tools, yaml, base_csv)
            for p in planners:
                csv, js = os.path.join(work, "%s.%s.csv" % (name, p)), os.path.join(work, "%s.%s.json" % (name, p))
                before = resource.getrusage(resource.RUSAGE_CHILDREN)
                run([a.mapstation, "plan", yaml, "-o", csv, "--json", js, "--planner", p, "--radius", str(RADIUS),
                     "--v-max", str(VMAX), "--a-max", str(AMAX)] + a.plan_flags)
                after = resource.getrusage(resource.RUSAGE_CHILDREN)
                rep = json.load(open(js))
                row[p] = check(a.python, a.tools, yaml, csv)
                row[p]["runtime"] = rep["runtime_s"]
                # CPU seconds of the whole `mapstation plan` process (map reading and writing too):
                # on a loaded machine the wall clock says more about the neighbours than the planner.
                row[p]["cpu"] = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
                row[p]["plan_cpu"] = rep.get("cpu_s", float("nan"))
                row[p]["stop"] = rep.get("termination", rep.get("tour", {}).get("termination", "?"))
        except (RuntimeError, ValueError, OSError) as e:
            emit("| %s | failed: %s |" % (name, str(e).replace("\n", " ")[:300]))
            continue
        rows.append(row)
        cells = [name, "%.1f" % row["area"], "%.0f" % row["lb"], "%.0f" % row["naive"]["time"],
                 "%.2f" % (100 * row["naive"]["covered"])]
        for p in planners:
            cells += ["%.0f" % row[p]["time"], "%.2f" % (100 * row[p]["covered"]), "%d" % row[p]["collisions"]]
        main_p = "full" if "full" in planners else planners[0]
        m = row[main_p]
        cells += ["%.3f" % (m["time"] / row["naive"]["time"]), "%.2f" % m["runtime"], "%.2f" % m["cpu"],
                  "%.2f" % (m["cpu"] / (row["area"] / 1000.0)), "%.2f" % m["plan_cpu"],
                  "%.2f" % (m["plan_cpu"] / (row["area"] / 1000.0)), m["stop"]]
        emit("| " + " | ".join(cells) + " |")
    if not rows:
        shutil.rmtree(work, ignore_errors=True)
        sys.exit("planning_table.py: no map produced a row")
    n = len(rows)
    main_p = "full" if "full" in planners else planners[0]
    emit("")
    emit("means over the %d maps on which every planner produced a path:" % n)
    emit("- naive %.0f s; %s" % (sum(r["naive"]["time"] for r in rows) / n,
                                 ", ".join("%s %.0f s" % (p, sum(r[p]["time"] for r in rows) / n) for p in planners)))
    ratios = [r[main_p]["time"] / r["naive"]["time"] for r in rows]
    emit("- %s/naive: mean %.3f, worst %.3f (%s); maps <= 0.85: %d of %d (goal: all)"
         % (main_p, sum(ratios) / n, max(ratios), rows[ratios.index(max(ratios))]["map"],
            sum(1 for x in ratios if x <= 0.85), n))
    for p in planners:
        if p != main_p:
            rr = [r[main_p]["time"] / r[p]["time"] for r in rows]
            emit("- %s vs %s: %.1f %% less time on average, %s faster on %d of %d maps"
                 % (main_p, p, 100 * (1 - sum(rr) / n), main_p, sum(1 for x in rr if x < 1), n))
    covs = [r[main_p]["covered"] for r in rows]
    emit("- %s coverage: lowest %.2f %% (%s), maps >= 99 %%: %d of %d; collisions: %d"
         % (main_p, 100 * min(covs), rows[covs.index(min(covs))]["map"], sum(1 for c in covs if c >= 0.99), n,
            sum(r[main_p]["collisions"] for r in rows)))
    rates = [r[main_p]["cpu"] / (r["area"] / 1000.0) for r in rows]
    emit("- %s runtime (CPU of the whole process): mean %.2f s per 1000 m2, worst %.2f (%s); maps <= 1 s: %d of %d"
         % (main_p, sum(rates) / n, max(rates), rows[rates.index(max(rates))]["map"],
            sum(1 for x in rates if x <= 1.0), n))
    prates = [r[main_p]["plan_cpu"] / (r["area"] / 1000.0) for r in rows]
    emit("- %s runtime (CPU of the plan call alone): mean %.2f s per 1000 m2, worst %.2f (%s); maps <= 1 s: %d of %d"
         % (main_p, sum(prates) / n, max(prates), rows[prates.index(max(prates))]["map"],
            sum(1 for x in prates if x <= 1.0), n))
    stops = {}
    for r in rows:
        stops[r[main_p]["stop"]] = stops.get(r[main_p]["stop"], 0) + 1
    emit("- %s search stopped by: %s" % (main_p, ", ".join("%s %d" % kv for kv in sorted(stops.items()))))
    shutil.rmtree(work, ignore_errors=True)  # our plans (the cache, when given, is kept)
    if a.out:
        tmp = a.out + ".tmp"
        with open(tmp, "w") as f:
            f.write("\n".join(lines) + "\n")
        os.replace(tmp, a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
