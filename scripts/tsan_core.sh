#!/usr/bin/env bash
# One-off ThreadSanitizer run of the core's threads (docs/RELIABILITY.md): not part of CI.
# Builds the core library in ${TSAN_BUILD_DIR:-build-tsan} with -fsanitize=thread (the
# configuration of scripts/tsan_env.sh, as scripts/tsan_reconfigure.sh), compiles test/reliability/tsan_multi_tracker.cpp
# against it, and runs it: three targets side by side on two threads, update() and answer() +
# learn(). Suppressions: test/reliability/tsan_core.supp. Exit 0 when it ran and TSan reported
# nothing outside them.
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${TSAN_BUILD_DIR:-$here/build-tsan}"
mkdir -p "$build_dir/tsan"
# shellcheck source=scripts/tsan_env.sh
source "$here/scripts/tsan_env.sh"
sht_tsan_configure "$here" "$build_dir" || { echo "tsan_core: configure failed"; exit 1; }
if ! cmake --build "$build_dir" -j"${TSAN_JOBS:-2}" --target sht_tracker_core \
    >"$build_dir/build_core.log" 2>&1; then
  grep -E "error" "$build_dir/build_core.log" | head -20; echo "tsan_core: build failed"; exit 1
fi
lib="$(dirname "$(find "$build_dir" -name 'libsht_tracker_core.so' | head -1)")"
driver="$build_dir/tsan/tsan_multi_tracker"
# shellcheck disable=SC2046
if ! g++ -std=c++17 $tsan_flags -I"$here/include" $(pkg-config --cflags opencv4) \
    "$here/test/reliability/tsan_multi_tracker.cpp" -o "$driver" -L"$lib" -lsht_tracker_core \
    $(pkg-config --libs opencv4) -Wl,-rpath,"$lib"; then
  echo "tsan_core: driver build failed"; exit 1
fi
log="$build_dir/tsan/core_report"
rm -f "$log".*
TSAN_OPTIONS="log_path=$log:suppressions=$here/test/reliability/tsan_core.supp:halt_on_error=0:second_deadlock_stack=1" \
  "$driver" "$here/test/data/sequences/Jogging_occlusion/img"
rc=$?
reports=$(cat "$log".* 2>/dev/null | grep -c "^WARNING: ThreadSanitizer" || true)
echo "tsan_core: driver exit $rc, $reports reports not suppressed (${log}.*)"
cat "$log".* 2>/dev/null | grep "^SUMMARY: ThreadSanitizer" | sort | uniq -c | sort -rn | head
[ "$rc" -eq 0 ] && [ "$reports" -eq 0 ]
