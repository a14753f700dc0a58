#!/usr/bin/env bash
# Under ASan (scripts/test --sanitize), with the suppressions of the sanitizer stage: three OSMesa
# contexts made and destroyed leave no leak report, and one never destroyed is reported (the
# former `leak:libOSMesa.so` suppression hid it). Skips (77) in a build without ASan.
# usage: osmesa_leak_test.sh PROBE --sanitizers=LIST   (LIST: the build's sanitizers, comma-separated)
set -u
PROBE="$1"; SANITIZERS="${2:-}"
case "$SANITIZERS" in
  *address*) ;;
  *) echo "SKIP: leak checks need the ASan build (scripts/test --sanitize)"; exit 77 ;;
esac
SUPP="$(cd "$(dirname "$0")" && pwd)/sanitizers"
export LSAN_OPTIONS="suppressions=$SUPP/lsan.supp:print_suppressions=0"
export ASAN_OPTIONS="${ASAN_OPTIONS:-halt_on_error=1}:detect_leaks=1"
out="$(mktemp "${TMPDIR:-/tmp}/mapstation_osmesa_leak_XXXXXX")"
trap 'rm -f "$out"' EXIT
failures=0
if ! "$PROBE" clean > "$out" 2>&1; then
  echo "FAIL: contexts made and destroyed were reported:"; cat "$out"; failures=$((failures + 1))
fi
if "$PROBE" forget > "$out" 2>&1; then
  echo "FAIL: a context never destroyed was not reported (exit 0)"; cat "$out"; failures=$((failures + 1))
elif ! grep -q "LeakSanitizer: detected memory leaks" "$out"; then
  echo "FAIL: the forgotten context failed the probe without a leak report:"; cat "$out"; failures=$((failures + 1))
else
  echo "ok: a forgotten context is reported: $(grep SUMMARY "$out")"
fi
[ $failures -eq 0 ] || exit 1
echo "osmesa_leak_test: destroyed contexts clean, a forgotten one reported"
