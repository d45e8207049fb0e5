#!/usr/bin/env bash
# Builds the libFuzzer harness (test/fuzz/fuzz_tracker.cpp) with clang, ASan and UBSan into
# ${FUZZ_BUILD_DIR:-build-fuzz}, then fuzzes for ${FUZZ_SECONDS:-600} s starting from
# test/fuzz/corpus. New inputs go to a scratch folder ($FUZZ_WORK, default
# build-fuzz/work/corpus); the committed corpus is never written. At the end, the finds that add
# coverage are merged (-merge=1) into $FUZZ_WORK/merged, ready to review and copy (see
# docs/RELIABILITY.md, "Fuzzing"). Crashes land in $FUZZ_WORK/artifacts/.
#   FUZZ_SECONDS=60 scripts/fuzz.sh            # short run
#   FUZZ_JOBS=2 scripts/fuzz.sh                # two fuzzing processes (-jobs/-workers)
#   scripts/fuzz.sh -runs=0 some_input         # extra arguments go to the fuzzer
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${FUZZ_BUILD_DIR:-$here/build-fuzz}"
work="${FUZZ_WORK:-$build_dir/work}"
seconds="${FUZZ_SECONDS:-600}"
jobs="${FUZZ_JOBS:-1}"
corpus="$here/test/fuzz/corpus"

command -v clang++ >/dev/null || { echo "fuzz: clang++ not found (apt-get install clang)"; exit 1; }
mkdir -p "$build_dir" "$work/corpus" "$work/artifacts" "$work/merged"
CC=clang CXX=clang++ cmake -S "$here" -B "$build_dir" -DSHT_FUZZ=ON -DSHT_BUILD_ROS=OFF \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPYTHON_EXECUTABLE=/usr/bin/python3 \
  -DPython3_EXECUTABLE=/usr/bin/python3 >"$build_dir/cmake.log" 2>&1 \
  || { tail -30 "$build_dir/cmake.log"; exit 1; }
cmake --build "$build_dir" -j2 --target fuzz_tracker >"$build_dir/build.log" 2>&1 \
  || { grep -E "error" "$build_dir/build.log" | head -30; exit 1; }
fuzzer="$build_dir/fuzz/fuzz_tracker"

export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:print_stacktrace=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
# 4 KiB inputs are far more than the harness reads (it stops at a few hundred bytes); -timeout
# flags a single input that takes over 60 s (a hang) as a failure.
opts=(-max_total_time="$seconds" -rss_limit_mb=4096 -max_len=1024 -timeout=60
      -artifact_prefix="$work/artifacts/" -print_final_stats=1)
if [ "$jobs" -gt 1 ]; then opts+=(-jobs="$jobs" -workers="$jobs"); fi
echo "fuzz: running $fuzzer for $seconds s (log $work/fuzz.log)"
set +e
(cd "$work" && "$fuzzer" "${opts[@]}" "$@" "$work/corpus" "$corpus") 2>&1 | tee "$work/fuzz.log" \
  | grep -E "^#[0-9]+ +(INITED|DONE|pulse)|stat::|ERROR|SUMMARY|invariant failed" || true
status=${PIPESTATUS[0]}
set -e
echo "fuzz: fuzzer exit status $status; artifacts: $(ls "$work/artifacts" | wc -l)"

# Keep only what adds coverage to the committed corpus.
rm -rf "$work/merged" && mkdir -p "$work/merged"
"$fuzzer" -merge=1 -rss_limit_mb=4096 -max_len=1024 -timeout=60 "$work/merged" "$corpus" \
  "$work/corpus" >"$work/merge.log" 2>&1 || true
echo "fuzz: merged corpus: $(ls "$work/merged" | wc -l) files in $work/merged" \
     "(committed corpus: $(ls "$corpus" | wc -l) files)"
grep -E "MERGE-OUTER: [0-9]+ new files" "$work/merge.log" || true
exit "$status"
