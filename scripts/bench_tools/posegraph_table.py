#!/usr/bin/env python3
"""The table of `scripts/bench posegraph`: posegraph_bench's rows (one per file, start and method,
every run a child process of its own) as one Markdown row per file, start and our method beside
Ceres: chi2 of both (our g2o-convention evaluator), the best known chi2, our SE-Sync objective f
against f*, the CPU and wall seconds (medians) and their ratio, peak memory and iterations.
Standard library only.

  posegraph_table.py posegraph_bench_output.txt
"""
import sys

FIELDS = ["file", "poses", "edges", "init", "method", "chi2", "ceres_chi2", "best", "chi2_best", "f", "fstar",
          "wall", "ceres_wall", "wall_ratio", "cpu", "ceres_cpu", "cpu_ratio", "peak_mb"]


def parse(path):
    settings, rows, failures = [], [], []
    in_rows = False
    for line in open(path):
        line = line.rstrip("\n")
        if not line.strip():
            continue
        if line.startswith("file ") and "method" in line:
            in_rows = True
            continue
        if not in_rows:
            settings.append(line)
            continue
        tokens = line.split()
        if len(tokens) > len(FIELDS) and tokens[1].isdigit():
            row = dict(zip(FIELDS, tokens[:len(FIELDS)]))
            row["termination"] = " ".join(tokens[len(FIELDS):])
            rows.append(row)
        else:
            failures.append(line.strip())
    return settings, rows, failures


def iterations(termination):
    # "... (15 it)" at the end of every termination text
    if termination.endswith(" it)"):
        return termination[termination.rfind("(") + 1:-4]
    return "?"


def main():
    settings, rows, failures = parse(sys.argv[1])
    print("Settings printed by the program:")
    print()
    for s in settings:
        print("    " + s)
    print()
    ceres = {(r["file"], r["init"]): r for r in rows if r["method"] == "ceres"}
    print("| file | poses | start | method | our χ² | Ceres χ² | best known | our SE-Sync f / f* | ours CPU s | Ceres CPU s | "
          "ratio (CPU) | ours wall s | Ceres wall s | ratio (wall) | peak MB ours / Ceres | iterations ours / Ceres |")
    print("|---|---:|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for r in rows:
        if r["method"] == "ceres":
            continue
        c = ceres.get((r["file"], r["init"]))
        print("| %s | %s | %s | %s | %s | %s | %s | %s / %s | %s | %s | %s | %s | %s | %s | %s / %s | %s / %s |" % (
            r["file"], r["poses"], r["init"], r["method"], r["chi2"], r["ceres_chi2"] if c else "–", r["best"],
            r["f"], r["fstar"], r["cpu"], r["ceres_cpu"] if c else "–", r["cpu_ratio"] if c else "–", r["wall"],
            r["ceres_wall"] if c else "–", r["wall_ratio"] if c else "–", r["peak_mb"], c["peak_mb"] if c else "–",
            iterations(r["termination"]), iterations(c["termination"]) if c else "–"))
    print()
    print("Ratio = ours / Ceres (medians of the repeats). Peak MB = each run's own child process (fork), "
          "the largest over the repeats. Terminations:")
    print()
    for r in rows:
        print("- %s, %s, %s: %s" % (r["file"], r["init"], r["method"], r["termination"]))
    for f in failures:
        print("- failed: " + f)


if __name__ == "__main__":
    main()
