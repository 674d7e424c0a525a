# SPDX-License-Identifier: GPL-3.0-or-later
# Shared set-up of the README's two commands (sourced by .ci/demo and .ci/test):
# installs the Debian packages that are missing, extracts CGAL's sample meshes
# into _data/, configures and builds into build/ (only MESHMRF_BUILD_TARGETS
# when the sourcing script sets it). Idempotent: a second run
# installs nothing, extracts nothing and rebuilds only what changed.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${MESHMRF_BUILD_DIR:-$ROOT/build}"
JOBS="${MESHMRF_JOBS:-$(nproc)}"

packages=(cmake g++ ninja-build libboost-graph-dev libeigen3-dev libcgal-dev libgtest-dev
          libcli11-dev nlohmann-json3-dev libpng-dev libembree-dev python3 python3-numpy python3-meshio
          pybind11-dev python3-dev python3-pytest python3-dask python3-distributed)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
apt_updated=0
if [ ${#missing[@]} -gt 0 ]; then
  echo "meshmrf setup: installing ${missing[*]}"
  $SUDO apt-get update -q && apt_updated=1
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# Sample meshes: data/meshes of Debian's libcgal-demo. Only its data archive is
# needed, so the package is downloaded and unpacked locally rather than
# installed (installing it pulls in Qt).
if [ ! -f "$ROOT/_data/meshes/dino.off" ]; then
  archive=/usr/share/doc/libcgal-dev/data.tar.gz
  tmp="$(mktemp -d)"
  trap 'rm -rf "$tmp"' EXIT
  if [ ! -f "$archive" ]; then
    echo "meshmrf setup: fetching libcgal-demo's sample meshes"
    [ "$apt_updated" -eq 1 ] || $SUDO apt-get update -q
    (cd "$tmp" && apt-get download libcgal-demo >/dev/null)
    dpkg-deb -x "$tmp"/libcgal-demo_*.deb "$tmp/pkg"
    archive="$tmp/pkg/usr/share/doc/libcgal-dev/data.tar.gz"
  fi
  mkdir -p "$ROOT/_data"
  tar -xzf "$archive" -C "$tmp" data/meshes
  rm -rf "$ROOT/_data/meshes"
  mv "$tmp/data/meshes" "$ROOT/_data/meshes"
fi

# A compiler cache, where one is installed, makes rebuilds of other checkouts
# and of the sanitized build (.ci/sanitize) cheap; nothing depends on it.
# CMake reads the variable when it first configures a build folder; with the
# tree as ccache's base folder, the compile commands name relative paths, so
# that another clone of the tree finds the same cache entries.
if command -v ccache >/dev/null 2>&1 && [ -z "${CMAKE_CXX_COMPILER_LAUNCHER:-}" ]; then
  export CMAKE_CXX_COMPILER_LAUNCHER=ccache
  export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$ROOT}"
fi
# The Python module is built for the interpreter the Debian packages serve
# (another python3 first on PATH, pyenv's or a virtual environment's, lacks them).
python=()
[ -x /usr/bin/python3 ] && python=(-DPython3_EXECUTABLE=/usr/bin/python3)
cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release "${python[@]}" >/dev/null
# MESHMRF_BUILD_TARGETS: what the sourcing script needs (default: everything).
# shellcheck disable=SC2086
cmake --build "$BUILD" -j "$JOBS" ${MESHMRF_BUILD_TARGETS:+--target $MESHMRF_BUILD_TARGETS}
