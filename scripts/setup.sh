#!/usr/bin/env bash
# Installs the missing Debian packages (idempotent; sudo when not root), then configures and
# builds the package into ${BUILD_DIR:-build}. Extra arguments go to cmake (e.g. -DSHT_SANITIZE=ON).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${BUILD_DIR:-$here/build}"

mapfile -t wanted < <(grep -v '^\s*#' "$here/scripts/deps.txt" | sed '/^\s*$/d')
missing=()
for pkg in "${wanted[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$pkg")
  fi
done
if [ "${#missing[@]}" -gt 0 ]; then
  echo "setup: installing ${#missing[@]} missing packages: ${missing[*]}"
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# The machine image may put a pyenv Python first on PATH without the ROS modules: CMake must
# use Debian's.
mkdir -p "$build_dir"
cmake -S "$here" -B "$build_dir" -DCMAKE_BUILD_TYPE=Release \
  -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3 "$@" >"$build_dir/cmake.log" 2>&1 \
  || { cat "$build_dir/cmake.log"; exit 1; }
if ! cmake --build "$build_dir" -j"$(nproc)" >"$build_dir/build.log" 2>&1; then
  grep -E "error|Error" "$build_dir/build.log" | head -40
  tail -20 "$build_dir/build.log"
  echo "setup: build failed (full log: $build_dir/build.log)"
  exit 1
fi
echo "setup: built into $build_dir"
