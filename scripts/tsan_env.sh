# Sourced by scripts/tsan_reconfigure.sh and scripts/tsan_core.sh: the ThreadSanitizer build.
# shellcheck shell=bash
tsan_flags="-fsanitize=thread -g -O1"
# Configures build dir $2 of source tree $1 with -fsanitize=thread (CMAKE_BUILD_TYPE None, so no
# -O3 on top; SHT_NATIVE at its default); false, with the log's tail shown, when cmake fails.
sht_tsan_configure() {
  local src=$1 dir=$2
  mkdir -p "$dir"
  cmake -S "$src" -B "$dir" -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS="$tsan_flags" \
    -DCMAKE_C_FLAGS="$tsan_flags" -DCMAKE_EXE_LINKER_FLAGS=-fsanitize=thread \
    -DCMAKE_SHARED_LINKER_FLAGS=-fsanitize=thread -DPYTHON_EXECUTABLE=/usr/bin/python3 \
    -DPython3_EXECUTABLE=/usr/bin/python3 >"$dir/cmake.log" 2>&1 || { tail -30 "$dir/cmake.log"; return 1; }
}
