# Shared by scripts/demo and scripts/test: install what is missing, configure, build.
# Sourced, not run. Honours BUILD_DIR (default: build) and JOBS (default: nproc).
set -euo pipefail

REPO_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${BUILD_DIR:-$REPO_ROOT/build}"
JOBS="${JOBS:-$(nproc)}"

# Every Debian 12 package the build, the tests and the demo need, in one place.
MAPSTATION_PACKAGES=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libpcl-dev libopencv-dev libtbb-dev libnanoflann-dev nlohmann-json3-dev
  libsuitesparse-dev libgtest-dev
  liblz4-dev libzstd-dev libbz2-dev libsqlite3-dev sqlite3
  python3-rosbag python3-sensor-msgs python3-genpy python3-roslz4
  python3-numpy python3-scipy python3-pil
  libglfw3-dev libimgui-dev libstb-dev libosmesa6-dev
  libceres-dev xvfb xdotool clang-14 libclang-rt-14-dev ccache time
)

# ccache, with paths taken relative to the repository, so a fresh clone anywhere (CI) reuses what
# an earlier build of the same sources compiled. It only ever saves time: a cold cache builds as
# fast as no cache (the figures in the README are cold builds).
# MAPSTATION_NO_CCACHE=1 turns it off (for measuring cold builds).
export CCACHE_BASEDIR="$REPO_ROOT" CCACHE_NOHASHDIR=1
compiler_launcher_args() {
  if command -v ccache >/dev/null 2>&1 && [ "${MAPSTATION_NO_CCACHE:-0}" != 1 ]; then
    echo "-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache"
  fi
}

install_missing_packages() {
  local missing=()
  for p in "${MAPSTATION_PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -eq 0 ]; then
    return 0
  fi
  echo "== installing ${missing[*]}"
  local sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y --no-install-recommends "${missing[@]}"
}

# laz-perf (npm laz-perf@0.0.7, LASzip-compatible, WebAssembly), the independent reader that
# io_laz_oracle_tests and io_laz_layered_tests decode our LAZ files with. Installed with the
# machine's node and npm into a cache folder outside the repository (MAPSTATION_LAZPERF_DIR, else
# ${XDG_CACHE_HOME:-$HOME/.cache}/mapstation/laz-perf), the folder the tests look in. Node and npm
# are not in MAPSTATION_PACKAGES: this machine's nodejs comes from NodeSource, bundles npm and
# conflicts with Debian's npm package (apt-get install npm would fail or replace it). A failure
# here is only a warning: the tests then skip, or fail when MAPSTATION_REQUIRE_SHARED=1 (CI).
LAZPERF_VERSION=0.0.7
lazperf_dir() {
  if [ -n "${MAPSTATION_LAZPERF_DIR:-}" ]; then
    echo "$MAPSTATION_LAZPERF_DIR"
  else
    echo "${XDG_CACHE_HOME:-${HOME:-/root}/.cache}/mapstation/laz-perf"
  fi
}
install_lazperf() {
  local dir
  dir="$(lazperf_dir)"
  if [ -f "$dir/node_modules/laz-perf/package.json" ] &&
    grep -q "\"version\": *\"$LAZPERF_VERSION\"" "$dir/node_modules/laz-perf/package.json"; then
    return 0
  fi
  if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
    echo "warning: node or npm missing: laz-perf not installed, the LAZ oracle tests will skip (fail in CI)" >&2
    return 0
  fi
  echo "== installing laz-perf@$LAZPERF_VERSION into $dir"
  mkdir -p "$dir"
  local try
  for try in 1 2; do
    if npm install --no-audit --no-fund --prefix "$dir" "laz-perf@$LAZPERF_VERSION"; then
      return 0
    fi
    echo "warning: npm install laz-perf@$LAZPERF_VERSION failed (try $try of 2)" >&2
    sleep 3
  done
  echo "warning: laz-perf not installed: the LAZ oracle tests will skip (fail in CI)" >&2
  return 0
}

# The cache options configure_and_build asks for: Release, ccache (or explicitly none), whether the
# GUI is required (MAPSTATION_REQUIRE_GUI=1, as .ci/run sets), no sanitizer, benchmarks built, then
# CMAKE_EXTRA_ARGS (an array set by the caller, e.g. the sanitizer build of scripts/test --sanitize),
# whose -D entries come last and so override the defaults before them. One argument a line.
requested_cache_args() {
  local launcher=""
  if command -v ccache >/dev/null 2>&1 && [ "${MAPSTATION_NO_CCACHE:-0}" != 1 ]; then launcher=ccache; fi
  printf '%s\n' -DCMAKE_BUILD_TYPE=Release "-DCMAKE_C_COMPILER_LAUNCHER=$launcher" \
    "-DCMAKE_CXX_COMPILER_LAUNCHER=$launcher" \
    "-DMAPSTATION_REQUIRE_GUI=$([ "${MAPSTATION_REQUIRE_GUI:-0}" = 1 ] && echo ON || echo OFF)" \
    -DMAPSTATION_SANITIZE= -DMAPSTATION_BUILD_BENCHMARKS=ON \
    ${CMAKE_EXTRA_ARGS[@]+"${CMAKE_EXTRA_ARGS[@]}"}
}

# The file in a build folder that records the arguments of its last configure by
# configure_and_build (an option given once and not asked again is only visible there).
CACHE_ARGS_RECORD=mapstation_configure_args.txt

# cache_mismatch BUILD_DIR ARG...: prints why the build folder's cache is not what ARG... ask for
# and returns 0, or returns 1 when it is. Compared: every -DNAME[:TYPE]=VALUE asked against NAME in
# CMakeCache.txt (the last one of a name wins, as in cmake), and the arguments against those of the
# folder's last configure (a sanitizer flag set then and not asked now would otherwise stay).
cache_mismatch() {
  local dir="$1"
  shift
  local cache="$dir/CMakeCache.txt" record="$dir/$CACHE_ARGS_RECORD"
  if [ ! -f "$record" ]; then
    echo "$dir was configured without a record of its options ($CACHE_ARGS_RECORD)"
    return 0
  fi
  local -A asked=()
  local arg name value
  for arg in "$@"; do
    case "$arg" in
      -D*=*)
        name="${arg#-D}"
        name="${name%%=*}"
        asked["${name%%:*}"]="${arg#*=}"
        ;;
    esac
  done
  local differences=()
  while IFS= read -r name; do
    [ -n "$name" ] || continue
    value="$(grep -m1 "^$name:[^=]*=" "$cache" | cut -d= -f2- || true)"
    [ "$value" = "${asked[$name]}" ] || differences+=("$name is '$value' in $cache, '${asked[$name]}' asked")
  done < <(printf '%s\n' "${!asked[@]}" | sort)
  if [ ${#differences[@]} -gt 0 ]; then
    local IFS=";"
    echo "${differences[*]}"
    return 0
  fi
  local previous
  previous="$(cat "$record")"
  if [ "$previous" != "$(printf '%s\n' "$@")" ]; then
    echo "the configure arguments differ from the last configure of $dir:" \
      "$(diff <(echo "$previous") <(printf '%s\n' "$@") | grep '^[<>]' | tr '\n' ' ')"
    return 0
  fi
  return 1
}

# configure_and_build [TARGET...]: everything, or only the targets named. Configures the build
# folder when it has no build.ninja, and afresh (cmake --fresh: a new cache) when its cache holds
# other options than those asked (cache_mismatch), e.g. a folder last built for the sanitizer or
# Debug: a stale cache must not carry over.
configure_and_build() {
  local args=()
  mapfile -t args < <(requested_cache_args)
  local fresh=() reason
  if [ -f "$BUILD_DIR/CMakeCache.txt" ] && reason="$(cache_mismatch "$BUILD_DIR" "${args[@]}")"; then
    echo "== reconfiguring $BUILD_DIR afresh: $reason"
    fresh=(--fresh)
  fi
  if [ ${#fresh[@]} -gt 0 ] || [ ! -f "$BUILD_DIR/build.ninja" ]; then
    rm -f "$BUILD_DIR/$CACHE_ARGS_RECORD"
    cmake "${fresh[@]+"${fresh[@]}"}" -S "$REPO_ROOT" -B "$BUILD_DIR" -G Ninja "${args[@]}"
    printf '%s\n' "${args[@]}" > "$BUILD_DIR/$CACHE_ARGS_RECORD"
  fi
  if [ $# -gt 0 ]; then
    cmake --build "$BUILD_DIR" -j "$JOBS" --target "$@"
  else
    cmake --build "$BUILD_DIR" -j "$JOBS"
  fi
}
