#!/usr/bin/env bash
# Test of scripts/common.sh's configure_and_build: a build folder whose cache holds other options
# than those asked (a sanitizer, Debug, a flag from CMAKE_EXTRA_ARGS given before and not now, a
# hand edit of CMakeCache.txt, a folder configured without the record) is configured afresh
# (cmake --fresh), and one that matches is only built. cmake is replaced by a fake on PATH that
# logs its calls and writes the -D options into CMakeCache.txt as cmake does (a new cache with
# --fresh), so the test runs in a second without configuring the project.
# usage: common_sh_reconfigure_test.sh REPO_ROOT
set -u
# The cases set these themselves: under .ci/run (MAPSTATION_REQUIRE_GUI=1) or with ccache switched off
# the inherited values would make the cases test nothing.
unset MAPSTATION_REQUIRE_GUI MAPSTATION_NO_CCACHE
REPO="$1"
WORK="$(mktemp -d "${TMPDIR:-/tmp}/mapstation_common_sh_test_XXXXXX")"
trap 'rm -rf "$WORK"' EXIT
mkdir -p "$WORK/bin"
cat > "$WORK/bin/cmake" <<'FAKE'
#!/usr/bin/env bash
# Fake cmake: `cmake [--fresh] -S SRC -B DIR -G Ninja -D...` and `cmake --build DIR ...`.
if [ "$1" = "--build" ]; then echo "build" >> "$FAKE_CMAKE_LOG"; exit 0; fi
fresh=0 dir=""
args=("$@")
for ((i = 0; i < ${#args[@]}; i++)); do
  case "${args[i]}" in
    --fresh) fresh=1 ;;
    -B) dir="${args[i + 1]}" ;;
  esac
done
mkdir -p "$dir"
[ $fresh -eq 1 ] && rm -f "$dir/CMakeCache.txt"
touch "$dir/CMakeCache.txt"
for a in "${args[@]}"; do
  case "$a" in
    -D*=*)
      name="${a#-D}"; name="${name%%=*}"; name="${name%%:*}"; value="${a#*=}"
      grep -v "^$name:" "$dir/CMakeCache.txt" > "$dir/cache.tmp"
      echo "$name:STRING=$value" >> "$dir/cache.tmp"
      mv "$dir/cache.tmp" "$dir/CMakeCache.txt"
      ;;
  esac
done
touch "$dir/build.ninja"
[ $fresh -eq 1 ] && echo "configure fresh" >> "$FAKE_CMAKE_LOG" || echo "configure" >> "$FAKE_CMAKE_LOG"
FAKE
chmod +x "$WORK/bin/cmake"

failures=0
BUILD="$WORK/build"
# run_case NAME EXPECTED_LOG [VAR=VALUE...] -- [EXTRA_ARG...]: configure_and_build in a subshell
# with CMAKE_EXTRA_ARGS=(EXTRA_ARG...), then compares the fake cmake's log with EXPECTED_LOG.
run_case() {
  local name="$1" expected="$2"
  shift 2
  local envs=()
  while [ $# -gt 0 ] && [ "$1" != "--" ]; do envs+=("$1"); shift; done
  [ $# -gt 0 ] && shift
  : > "$WORK/log"
  (
    export PATH="$WORK/bin:$PATH" FAKE_CMAKE_LOG="$WORK/log" BUILD_DIR="$BUILD" JOBS=1
    for e in ${envs[@]+"${envs[@]}"}; do export "${e?}"; done
    # shellcheck source=../../scripts/common.sh
    source "$REPO/scripts/common.sh"
    CMAKE_EXTRA_ARGS=("$@")
    configure_and_build
  ) > "$WORK/out" 2>&1
  local log
  log="$(tr '\n' ' ' < "$WORK/log" | sed 's/ $//')"
  if [ "$log" = "$expected" ]; then
    echo "ok: $name ($log)"
  else
    echo "FAIL: $name: cmake calls '$log', expected '$expected'"; sed 's/^/    /' "$WORK/out"
    failures=$((failures + 1))
  fi
}
expect_cache() {  # expect_cache NAME LINE: CMakeCache.txt has LINE exactly (or, with !LINE, lacks it)
  local name="$1" line="$2"
  if [ "${line#!}" != "$line" ]; then
    if grep -qxF -- "${line#!}" "$BUILD/CMakeCache.txt"; then echo "FAIL: $name: cache still has ${line#!}"; failures=$((failures + 1)); fi
  elif ! grep -qxF -- "$line" "$BUILD/CMakeCache.txt"; then
    echo "FAIL: $name: cache lacks $line"; failures=$((failures + 1))
  fi
}
expect_output() {  # expect_output NAME TEXT: the last run printed TEXT
  if ! grep -qF -- "$2" "$WORK/out"; then echo "FAIL: $1: output lacks '$2'"; sed 's/^/    /' "$WORK/out"; failures=$((failures + 1)); fi
}

SAN=(-DMAPSTATION_SANITIZE=address\;undefined -DMAPSTATION_BUILD_BENCHMARKS=OFF "-DCMAKE_CXX_FLAGS_RELEASE=-O1 -g1 -DNDEBUG")
run_case "a new folder is configured" "configure build" --
expect_cache "new folder" "CMAKE_BUILD_TYPE:STRING=Release"
expect_cache "new folder" "MAPSTATION_SANITIZE:STRING="
run_case "the same options again only build" "build" --
run_case "a release folder asked for the sanitizer is configured afresh" "configure fresh build" -- "${SAN[@]}"
expect_output "release to sanitizer" "MAPSTATION_SANITIZE is '' in"
expect_cache "release to sanitizer" "MAPSTATION_SANITIZE:STRING=address;undefined"
expect_cache "release to sanitizer" "CMAKE_CXX_FLAGS_RELEASE:STRING=-O1 -g1 -DNDEBUG"
run_case "the sanitizer options again only build" "build" -- "${SAN[@]}"
run_case "a sanitizer folder asked for release drops the sanitizer and its flags" "configure fresh build" --
expect_cache "sanitizer to release" "MAPSTATION_SANITIZE:STRING="
expect_cache "sanitizer to release" "MAPSTATION_BUILD_BENCHMARKS:STRING=ON"
expect_cache "sanitizer to release" "!CMAKE_CXX_FLAGS_RELEASE:STRING=-O1 -g1 -DNDEBUG"
run_case "a new flag is configured afresh" "configure fresh build" -- "-DCMAKE_CXX_FLAGS=-g"
expect_output "new flag" "CMAKE_CXX_FLAGS is '' in"
run_case "a flag given before and not now is configured afresh" "configure fresh build" --
expect_output "flag dropped" "differ from the last configure"
expect_cache "flag dropped" "!CMAKE_CXX_FLAGS:STRING=-g"
sed -i 's/^CMAKE_BUILD_TYPE:STRING=.*/CMAKE_BUILD_TYPE:STRING=Debug/' "$BUILD/CMakeCache.txt"
run_case "a cache edited to Debug by hand is configured afresh" "configure fresh build" --
expect_output "Debug cache" "CMAKE_BUILD_TYPE is 'Debug' in"
expect_cache "Debug cache" "CMAKE_BUILD_TYPE:STRING=Release"
run_case "CMAKE_EXTRA_ARGS overrides a default (last one wins)" "configure fresh build" -- -DCMAKE_BUILD_TYPE=Debug
expect_cache "Debug asked" "CMAKE_BUILD_TYPE:STRING=Debug"
run_case "(Debug asked again)" "build" -- -DCMAKE_BUILD_TYPE=Debug
run_case "(the same Release folder, built again)" "configure fresh build" --
run_case "(and again: nothing differs)" "build" --
run_case "MAPSTATION_REQUIRE_GUI=1 (CI) reconfigures a folder configured without it" "configure fresh build" MAPSTATION_REQUIRE_GUI=1 --
expect_cache "require GUI" "MAPSTATION_REQUIRE_GUI:STRING=ON"
rm "$BUILD/mapstation_configure_args.txt"
run_case "a folder configured without the record is configured afresh" "configure fresh build" MAPSTATION_REQUIRE_GUI=1 --
expect_output "no record" "without a record of its options"

if [ $failures -gt 0 ]; then echo "common_sh_reconfigure_test: $failures failure(s)"; exit 1; fi
echo "common_sh_reconfigure_test: every case passed"
