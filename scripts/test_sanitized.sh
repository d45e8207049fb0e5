#!/usr/bin/env bash
# AddressSanitizer + UndefinedBehaviorSanitizer run of the core (docs/RELIABILITY.md):
#   1. configures and builds a second build folder (${SANITIZE_BUILD_DIR:-build-asan}) with
#      -DSHT_SANITIZE=ON -DSHT_BUILD_ROS=OFF, RelWithDebInfo;
#   2. runs every core gtest registered with ctest there (this includes test_fuzz_corpus, the
#      fuzz corpus replay), each writing $RESULTS_DIR/<name>.xml;
#   3. runs sht_track over whole sequences (the bundled Bird2 and Jogging_occlusion; more with
#      SANITIZE_SEQUENCES="DIR DIR ..."), one JUnit case per sequence in
#      $RESULTS_DIR/sequence_<name>.xml.
# Any sanitizer report (memory error, leak, undefined behaviour) stops the process with a
# non-zero status and fails its test case; a test binary that dies before writing its XML gets a
# failure case written for it; one that runs over SANITIZE_TIMEOUT seconds (900) is killed and
# fails (a hang). Exit status 0 only when everything passed.
# Called by scripts/test.sh; alone: RESULTS_DIR=/tmp/san scripts/test_sanitized.sh
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${SANITIZE_BUILD_DIR:-$here/build-asan}"
results="${RESULTS_DIR:-$build_dir/test_results/sanitize}"
sequences="$here/test/data/sequences/Bird2 $here/test/data/sequences/Jogging_occlusion ${SANITIZE_SEQUENCES:-}"
jobs="${SANITIZE_JOBS:-2}"
limit="${SANITIZE_TIMEOUT:-900}"  # seconds per test binary or sequence: a hang fails, not CI
mkdir -p "$build_dir" "$results"
start=$(date +%s)

# halt_on_error: the first report ends the process (exit code != 0); detect_leaks: LeakSanitizer
# at exit; UBSan reports are already fatal (-fno-sanitize-recover=undefined in CMakeLists.txt).
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:print_stacktrace=1:abort_on_error=0:exitcode=23:strict_init_order=1:check_initialization_order=1:detect_stack_use_after_return=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:exitcode=24"
export LSAN_OPTIONS="exitcode=25${SANITIZE_LSAN_SUPPRESSIONS:+:suppressions=$SANITIZE_LSAN_SUPPRESSIONS}"

echo "sanitize: configuring $build_dir"
if ! cmake -S "$here" -B "$build_dir" -DSHT_SANITIZE=ON -DSHT_BUILD_ROS=OFF \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPYTHON_EXECUTABLE=/usr/bin/python3 \
    -DPython3_EXECUTABLE=/usr/bin/python3 >"$build_dir/cmake.log" 2>&1; then
  tail -30 "$build_dir/cmake.log"
  echo "sanitize: configure failed"
  exit 1
fi

# Test names and commands as ctest knows them (every sht_core_test and test_bench_outputs);
# ctest gives a test's command only once its executable exists, so: names, build, commands.
list_tests() {
  (cd "$build_dir" && ctest --show-only=json-v1 2>/dev/null) | /usr/bin/python3 -c '
import json, sys
for t in json.load(sys.stdin).get("tests", []):
    cmd = [a for a in t.get("command", []) if not a.startswith("--gtest_output")]
    print("\t".join([t["name"]] + cmd))
'
}
mapfile -t tests < <(list_tests)
if [ "${#tests[@]}" -eq 0 ]; then
  echo "sanitize: ctest lists no tests in $build_dir"
  exit 1
fi
targets=(sht_track)
for t in "${tests[@]}"; do targets+=("${t%%$'\t'*}"); done
echo "sanitize: building ${targets[*]}"
if ! cmake --build "$build_dir" -j"$jobs" --target "${targets[@]}" >"$build_dir/build.log" 2>&1; then
  grep -E "error" "$build_dir/build.log" | head -30
  echo "sanitize: build failed (full log: $build_dir/build.log)"
  exit 1
fi
mapfile -t tests < <(list_tests)
echo "sanitize: built in $(( $(date +%s) - start )) s"

# Writes a one-case JUnit file: junit FILE SUITE CASE SECONDS [FAILURE_MESSAGE_FILE]
junit() {
  /usr/bin/python3 - "$@" <<'EOF'
import sys
from xml.sax.saxutils import escape, quoteattr
path, suite, case, seconds = sys.argv[1:5]
failure = ""
if len(sys.argv) > 5:
    text = open(sys.argv[5], errors="replace").read()[-6000:]
    first = next((l for l in text.splitlines() if "ERROR" in l or "runtime error" in l
                  or "invariant failed" in l or "timed out" in l), "failed")
    failure = '<failure message=%s>%s</failure>' % (quoteattr(first[:300]), escape(text))
with open(path, "w") as f:
    f.write('<?xml version="1.0" encoding="UTF-8"?>\n<testsuites><testsuite name=%s tests="1" '
            'failures="%d"><testcase classname=%s name=%s time="%s">%s</testcase></testsuite>'
            '</testsuites>\n' % (quoteattr(suite), 1 if failure else 0, quoteattr(suite),
                                 quoteattr(case), seconds, failure))
EOF
}

failed=0
for t in "${tests[@]}"; do
  IFS=$'\t' read -r -a fields <<<"$t"
  name="${fields[0]}"
  cmd=("${fields[@]:1}")
  xml="$results/$name.xml"
  log="$results/$name.log"
  rm -f "$xml"
  if [ "${#cmd[@]}" -eq 0 ]; then
    failed=$((failed + 1))
    echo "sanitize: $name FAILED (ctest gives no command: not built?)" | tee "$log"
    junit "$results/${name}_crash.xml" "sanitize" "$name" 0 "$log"
    continue
  fi
  t0=$(date +%s)
  (cd "$build_dir" && timeout -k 10 "$limit" "${cmd[@]}" --gtest_output="xml:$xml") >"$log" 2>&1
  rc=$?
  [ "$rc" -ne 124 ] || echo "sanitize: $name timed out after $limit s (a hang?)" >>"$log"
  secs=$(( $(date +%s) - t0 ))
  if [ "$rc" -eq 0 ]; then
    echo "sanitize: $name passed (${secs} s)"
  else
    failed=$((failed + 1))
    echo "sanitize: $name FAILED (exit $rc, ${secs} s, log $log)"
    grep -E "ERROR: |runtime error|invariant failed|SUMMARY" "$log" | head -5
    # A sanitizer abort leaves no XML (or one without a failure): record the crash itself.
    if [ ! -s "$xml" ] || ! grep -q "<failure" "$xml"; then
      junit "$results/${name}_crash.xml" "sanitize" "$name" "$secs" "$log"
    fi
  fi
done

# Whole sequences through the runner, one case each.
for dir in $sequences; do
  seq_name="$(basename "$dir")"
  out="$results/track_$seq_name.txt"
  log="$results/track_$seq_name.log"
  t0=$(date +%s)
  timeout -k 10 "$limit" "$build_dir/bin/sht_track" --sequence "$dir" --output "$out" --quiet \
    >"$log" 2>&1
  rc=$?
  [ "$rc" -ne 124 ] || echo "sanitize: sht_track timed out after $limit s (a hang?)" >>"$log"
  secs=$(( $(date +%s) - t0 ))
  want=$(find "$dir/img" -maxdepth 1 \( -name '*.jpg' -o -name '*.png' \) | wc -l)
  got=$( [ -f "$out" ] && wc -l <"$out" || echo 0)
  part="$results/sequence_$seq_name.xml"
  if [ "$rc" -eq 0 ] && [ "$got" -eq "$want" ]; then
    echo "sanitize: sht_track $seq_name passed ($got frames, ${secs} s): $(tail -1 "$log")"
    junit "$part" "sanitize.sht_track" "$seq_name" "$secs"
  else
    failed=$((failed + 1))
    echo "sanitize: sht_track $seq_name FAILED (exit $rc, $got of $want frames, ${secs} s, log $log)"
    grep -E "ERROR: |runtime error|SUMMARY" "$log" | head -5
    junit "$part" "sanitize.sht_track" "$seq_name" "$secs" "$log"
  fi
done

echo "sanitize: done in $(( $(date +%s) - start )) s, $failed failed"
[ "$failed" -eq 0 ]
