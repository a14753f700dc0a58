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

# Extra cmake arguments for the first configure of $BUILD_DIR come from CMAKE_EXTRA_ARGS (an array
# set by the caller), e.g. the sanitizer build of scripts/test --sanitize.
# configure_and_build [TARGET...]: everything, or only the targets named.
configure_and_build() {
  if [ ! -f "$BUILD_DIR/build.ninja" ]; then
    # shellcheck disable=SC2046  # the launcher arguments are words on purpose
    cmake -S "$REPO_ROOT" -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release $(compiler_launcher_args) \
      ${CMAKE_EXTRA_ARGS[@]+"${CMAKE_EXTRA_ARGS[@]}"}
  fi
  if [ $# -gt 0 ]; then
    cmake --build "$BUILD_DIR" -j "$JOBS" --target "$@"
  else
    cmake --build "$BUILD_DIR" -j "$JOBS"
  fi
}
