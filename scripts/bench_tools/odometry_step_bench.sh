#!/usr/bin/env bash
# The `odometry` step measured the way users run it: `mapstation simulate` -> `--batch S --steps
# odometry` -> `export --poses odometry` -> `eval --align se3` against the simulator's ground truth.
# Rows (seed 1, Avia, 1 thread, the session's own settings: the garage's indoor-walking preset):
#   - the 60 s garage drive, LIO (auto mode: the session has an IMU) and LiDAR-only;
#   - the same drive with the step started at the true first pose (scans[0].initial set in
#     session.json), the condition of tests/odometry/simulated_session_run.cpp, and at the true pose
#     shifted by 5 cm on each axis: how much the figure depends on where the map's voxel grid falls
#     relative to the simulated world's axis-aligned walls;
#   - a 60 s drive with fast turns (the garage scenario at 2 m/s with 1 m corners), LIO and
#     LiDAR-only (tests/odometry/imu_benefit_test.cpp asserts the margin between them).
# Writes WORK/odometry_step.md (the table, also printed) and keeps the runs' files under WORK.
#   scripts/bench_tools/odometry_step_bench.sh MAPSTATION WORK
set -euo pipefail
MS="${1:?usage: odometry_step_bench.sh MAPSTATION WORK}"
WORK="${2:?usage: odometry_step_bench.sh MAPSTATION WORK}"
TOOLS="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
REPO="$(cd "$TOOLS/../.." && pwd)"
mkdir -p "$WORK"
WORK="$(cd "$WORK" && pwd)"
SEED=1
DURATION=60

simulate() {  # NAME SCENARIO: simulated once, kept between runs
  local dir="$WORK/sim_$1"
  if [ ! -f "$dir/session.json" ]; then
    "$MS" simulate --out "$dir" --scenario "$2" --sensor avia --duration "$DURATION" --seed "$SEED" --force \
      >"$WORK/sim_$1.log"
  fi
  echo "$dir"
}

# A fresh session over the simulated scans (linked, not copied), so every row starts clean.
fresh_session() {  # SIM ROW
  local row="$WORK/run_$2"
  rm -rf "$row"
  mkdir -p "$row"
  cp "$1/session.json" "$1/imu.csv" "$row/"
  ln -s "$1/scans" "$row/scans"
  echo "$row"
}

# Sets scans[0].initial to the first true pose, shifted by SHIFT metres on every axis.
start_at_truth() {  # SESSION SIM SHIFT
  python3 - "$1/session.json" "$2/ground_truth/scan_poses.tum" "$3" <<'EOF'
import json, sys
session_file, truth_file, shift = sys.argv[1], sys.argv[2], float(sys.argv[3])
first = [l.split() for l in open(truth_file) if l.strip() and not l.startswith("#")][0]
t = [float(v) + shift for v in first[1:4]]
x, y, z, w = (float(v) for v in first[4:8])
R = [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]
s = json.load(open(session_file))
s["scans"][0]["initial"] = R[0] + [t[0]] + R[1] + [t[1]] + R[2] + [t[2]] + [0.0, 0.0, 0.0, 1.0]
json.dump(s, open(session_file, "w"), indent=1)
EOF
}

run_row() {  # ROW SIM MODE [SHIFT]: the step, then export and eval
  local row="$1" sim="$2" mode="$3" shift="${4:-}"
  local sess
  sess="$(fresh_session "$sim" "$row")"
  [ -z "$shift" ] || start_at_truth "$sess" "$sim" "$shift"
  echo "{\"odometry\": {\"mode\": \"$mode\", \"threads\": 1}}" >"$WORK/config_$row.json"
  echo "== $row: --batch --steps odometry (mode $mode)" >&2
  /usr/bin/time -f "%e %U %S" -o "$WORK/time_$row.txt" \
    "$MS" --batch "$sess" --steps odometry --config "$WORK/config_$row.json" --json "$WORK/report_$row.json" >/dev/null
  "$MS" export "$sess" --poses odometry --format tum -o "$WORK/poses_$row.tum" >/dev/null
  "$MS" eval --gt "$sim/ground_truth/scan_poses.tum" --est "$WORK/poses_$row.tum" --align se3 \
    --json "$WORK/eval_$row.json" >/dev/null
}

GARAGE="$(simulate garage garage)"
python3 - "$REPO/assets" "$WORK/garage_fast_turns.json" <<'EOF'
import json, os, sys
assets, out = sys.argv[1], sys.argv[2]
s = json.load(open(os.path.join(assets, "scenarios", "garage.json")))
s["name"] = "garage-fast-turns"
s["world"] = os.path.join(assets, "worlds", "garage.json")
s["trajectory"]["speed"] = 2.0
s["trajectory"]["corner_radius"] = 1.0
json.dump(s, open(out, "w"), indent=1)
EOF
FAST="$(simulate fast "$WORK/garage_fast_turns.json")"

run_row garage_lio "$GARAGE" auto
run_row garage_lidar_only "$GARAGE" lidar-only
run_row garage_lio_true_start "$GARAGE" auto 0
run_row garage_lio_true_start_5cm "$GARAGE" auto 0.05
run_row fast_lio "$FAST" auto
run_row fast_lidar_only "$FAST" lidar-only

python3 "$TOOLS/odometry_step_table.py" "$WORK" "$SEED" "$DURATION" | tee "$WORK/odometry_step.md"
