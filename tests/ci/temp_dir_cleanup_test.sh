#!/usr/bin/env bash
# The folders of test::freshTempDir are removed when a test program passes, and kept (and listed on
# stderr) when a test fails or MAPSTATION_KEEP_TEST_DIRS=1 (tests/support/temp_dir_cleanup.cpp).
# usage: temp_dir_cleanup_test.sh PROBE_EXECUTABLE
set -u
PROBE="$1"
WORK="$(mktemp -d "${TMPDIR:-/tmp}/mapstation_cleanup_test_XXXXXX")"
trap 'rm -rf "$WORK"' EXIT
failures=0
fail() { echo "FAIL: $*"; sed 's/^/    /' "$WORK/out"; failures=$((failures + 1)); }

# run_probe [VAR=VALUE...]: runs the probe; sets RC and DIR (the folder it wrote into).
run_probe() {
  rm -f "$WORK/dir"
  RC=0
  env PROBE_REPORT="$WORK/dir" "$@" "$PROBE" > "$WORK/out" 2>&1 || RC=$?
  DIR="$(cat "$WORK/dir" 2>/dev/null)"
  [ -n "$DIR" ] || fail "the probe reported no folder"
}

run_probe
[ $RC -eq 0 ] || fail "a passing run exited with $RC"
[ ! -e "$DIR" ] || fail "a passing run left $DIR"

run_probe PROBE_FAIL=1
[ $RC -ne 0 ] || fail "a failing run exited with 0"
[ -f "$DIR/output.txt" ] || fail "a failing run removed $DIR"
grep -qF "kept 1 test folder(s) (a test failed)" "$WORK/out" || fail "a failing run did not say it kept the folder"
grep -qF "  $DIR" "$WORK/out" || fail "a failing run did not name $DIR"
rm -rf "$DIR"

run_probe MAPSTATION_KEEP_TEST_DIRS=1
[ $RC -eq 0 ] || fail "a passing run with MAPSTATION_KEEP_TEST_DIRS=1 exited with $RC"
[ -f "$DIR/output.txt" ] || fail "MAPSTATION_KEEP_TEST_DIRS=1 did not keep $DIR"
grep -qF "(MAPSTATION_KEEP_TEST_DIRS=1)" "$WORK/out" || fail "MAPSTATION_KEEP_TEST_DIRS=1 did not say where the folder is"
rm -rf "$DIR"

if [ $failures -gt 0 ]; then echo "temp_dir_cleanup_test: $failures failure(s)"; exit 1; fi
echo "temp_dir_cleanup_test: removed after a pass, kept after a failure and with MAPSTATION_KEEP_TEST_DIRS=1"
