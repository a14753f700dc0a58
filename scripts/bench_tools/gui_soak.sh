#!/usr/bin/env bash
# gui_soak.sh FIRST_SEED SEEDS ACTIONS OUT_DIR: the GUI soak (tests/gui/gui_soak_test.cpp, the
# randomized interaction of issue #18) run by hand at length under ASan+UBSan, one process per seed,
# then the issue's replay once, and the table of what each run did on stdout (Markdown; the
# "[gui soak]" line each run prints, its exit status and wall time). The sanitizer build and options
# are those of `scripts/test --sanitize` (its own folder, BUILD_DIR_SANITIZE, default build-asan;
# every report fatal). Sourced by nothing: scripts/bench gui_soak runs it.
set -euo pipefail
FIRST="$1" SEEDS="$2" ACTIONS="$3" OUT="$4"
source "$(dirname "${BASH_SOURCE[0]}")/../common.sh"
BUILD_DIR="${BUILD_DIR_SANITIZE:-$REPO_ROOT/build-asan}"
CMAKE_EXTRA_ARGS=(-DMAPSTATION_SANITIZE=address\;undefined -DMAPSTATION_BUILD_BENCHMARKS=OFF
  "-DCMAKE_CXX_FLAGS_RELEASE=-O1 -g1 -DNDEBUG" "-DCMAKE_C_FLAGS_RELEASE=-O1 -g1 -DNDEBUG")
configure_and_build gui_soak_tests >&2
SUPP="$REPO_ROOT/tests/reliability/sanitizers"
export ASAN_OPTIONS="halt_on_error=1:abort_on_error=0:detect_leaks=1:max_allocation_size_mb=4096:allocator_may_return_null=0:detect_stack_use_after_return=0:strict_string_checks=0"
# intercept_tls_get_addr=0: GCC 12's runtime misreads Mesa's dynamic TLS and crashes the leak check (see lsan.supp).
ASAN_OPTIONS+=":intercept_tls_get_addr=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:suppressions=$SUPP/ubsan.supp"
export LSAN_OPTIONS="suppressions=$SUPP/lsan.supp:print_suppressions=0"
EXE="$BUILD_DIR/tests/gui/gui_soak_tests"
mkdir -p "$OUT"
# The runs' session folders (test::freshTempDir) in a temp folder of their own: a cleanup of /tmp by
# anything else on the machine during the half hour cannot delete a session under a running seed.
export TMPDIR="$OUT/tmp"
rm -rf "$TMPDIR"
mkdir -p "$TMPDIR"

run() {  # run NAME FILTER [ENV...]: one process, its log in OUT/NAME.log; prints "status seconds"
  local name="$1" filter="$2"
  shift 2
  local start=$SECONDS rc=0
  env "$@" "$EXE" --gtest_filter="$filter" >"$OUT/$name.log" 2>&1 || rc=$?
  echo "$rc $((SECONDS - start))"
}

echo "| run | actions | result | wall s | what it did |"
echo "|---|---:|---|---:|---|"
clean_actions=0 clean_runs=0 failed_runs=0
for ((seed = FIRST; seed < FIRST + SEEDS; ++seed)); do
  read -r rc seconds < <(run "seed_$seed" "GuiSoak.RandomizedInteractionHoldsTogether" \
    MAPSTATION_SOAK_SEED="$seed" MAPSTATION_SOAK_ACTIONS="$ACTIONS")
  what="$(grep -m1 '^\[gui soak\] seed' "$OUT/seed_$seed.log" | sed 's/^\[gui soak\] seed [0-9]*: [0-9]* actions: //' || true)"
  if [ "$rc" -eq 0 ]; then
    result=clean
    clean_actions=$((clean_actions + ACTIONS))
    clean_runs=$((clean_runs + 1))
  else
    # The first sanitizer or test report names what went wrong.
    result="FAILED ($(grep -m1 -E 'ERROR: (Address|Leak)Sanitizer|runtime error|Failure|failed at action' "$OUT/seed_$seed.log" |
      sed 's/|/\\|/g' | cut -c1-160 || echo "exit $rc"))"
    failed_runs=$((failed_runs + 1))
  fi
  echo "| seed $seed | $ACTIONS | $result | $seconds | ${what:--} |"
done
read -r rc seconds < <(run replay "GuiSoakReplay.*")
what="$(grep -m1 '^\[gui soak replay\]' "$OUT/replay.log" | sed 's/^\[gui soak replay\] [0-9]* actions: //' || true)"
echo "| issue #18 replay | - | $([ "$rc" -eq 0 ] && echo clean || echo "FAILED (exit $rc)") | $seconds | ${what:--} |"
echo
echo "| soak under ASan+UBSan | value |"
echo "|---|---:|"
echo "| random actions run clean | $clean_actions |"
echo "| seeds run clean | $clean_runs |"
echo "| seeds that failed | $failed_runs |"
echo "| actions per seed | $ACTIONS |"
