#!/usr/bin/env bash
# scripts/bench_tools/registration.sh BUILD_DIR SHARED_DATA [RUNS] [BALM_PAIRS]
# Runs the registration comparisons against PCL (tests/registration/registration_bench: speed and
# accuracy; registration_convergence_bench: convergence from perturbed guesses with the PCL NDT
# sweep) and prints one Markdown file: for each run the command, its start date, the machine's
# load (uptime) and the git revision, then the raw output. The benches must be built
# (registration_bench registration_convergence_bench). Used for bench-results/registration.md:
#   scripts/bench_tools/registration.sh "$BUILD_DIR" "$SHARED_DATA" >bench-results/registration.md
set -euo pipefail
build="$1" data="$2" runs="${3:-10}" balm="${4:-29}"
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
revision="$(git -C "$repo" rev-parse --short HEAD 2>/dev/null || echo unknown)"
git -C "$repo" diff --quiet HEAD -- . ':(exclude)bench-results' 2>/dev/null || revision="$revision (with uncommitted changes)"

run() {
  local title="$1"
  shift
  echo "## $title"
  echo
  echo "\`$*\`"
  echo
  echo "Started $(date -u '+%Y-%m-%d %H:%M UTC') at revision $revision; $(nproc) cores; uptime: $(uptime | sed 's/^ *//')."
  echo
  echo '```'
  "$@"
  echo '```'
  echo
  echo "Finished $(date -u '+%H:%M UTC'); uptime: $(uptime | sed 's/^ *//')."
  echo
}

echo "# registration (ours against PCL 1.13)"
echo
run "Speed and accuracy, 1 thread each (ours also on 2)" \
  "$build/tests/registration/registration_bench" --data "$data" --runs "$runs" --balm-pairs "$balm"
run "Convergence from perturbed guesses (0.3 m / 3 deg, 1 m / 10 deg), PCL NDT at the best of its sweep" \
  "$build/tests/registration/registration_convergence_bench" --data "$data" --seeds 3 --pcl-ndt-sweep
