#!/usr/bin/env bash
# Installs what is missing, builds, runs every test (core gtests, sequence tests, rostests) and
# ends with the line "N passed, N failed". Exit status 0 only when nothing failed.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${BUILD_DIR:-$here/build}"
"$here/scripts/setup.sh"

rm -rf "$build_dir/test_results"
mkdir -p "$build_dir/test_results"
# catkin registers the rostests and launch-file checks with ctest too, so one ctest run covers
# core gtests, sequence tests, ROS gtests, launch checks and rostests (each writes JUnit XML into
# $build_dir/test_results). Rostests start their own master on a free port.
echo "test: core, sequence, ROS gtests, launch checks and rostests (ctest)"
export ROS_HOME="$build_dir/ros_home" ROS_LOG_DIR="$build_dir/ros_home/log"
(cd "$build_dir" && ctest --output-on-failure -j1 >"$build_dir/ctest.log" 2>&1) || true
grep -E "tests passed|Failed|\*\*\*" "$build_dir/ctest.log" || true
# A test that crashed before writing its XML still counts: one failure file per failed ctest.
mkdir -p "$build_dir/test_results/ctest"
{ sed -n '/The following tests FAILED:/,$p' "$build_dir/ctest.log" | grep -oE -- '- [^ ]+' || true; } |
  cut -c3- | while read -r name; do
    printf '<testsuite name="ctest"><testcase classname="ctest" name="%s"><failure message="ctest reported a failure"/></testcase></testsuite>\n' \
      "$name" >"$build_dir/test_results/ctest/$name.xml"
  done

# Sanitizer (ASan + UBSan) build of the core and its tests (the fuzz corpus replay included) and
# whole sequences under it (docs/RELIABILITY.md): results land in $build_dir/test_results/sanitize
# and count in the summary below. On by default; SHT_SANITIZE_TESTS=0 skips it (a second build:
# about 10 min on an idle 2-core machine).
if [ "${SHT_SANITIZE_TESTS:-1}" != "0" ]; then
  echo "test: sanitizer build (ASan + UBSan), core gtests, fuzz corpus, sequences"
  mkdir -p "$build_dir/test_results/sanitize"
  step_start=$(date +%s)
  if ! RESULTS_DIR="$build_dir/test_results/sanitize" "$here/scripts/test_sanitized.sh" \
      >"$build_dir/sanitize.log" 2>&1; then
    echo "test: sanitizer step failed (see $build_dir/sanitize.log)"
    # Counted as a failure even when the step died before writing any result file.
    printf '<testsuite name="sanitize"><testcase classname="sanitize" name="step"><failure message="test_sanitized.sh failed"/></testcase></testsuite>\n' \
      >"$build_dir/test_results/sanitize/step.xml"
  fi
  grep -E "^sanitize: (done|.*FAILED)" "$build_dir/sanitize.log" || true
  echo "test: sanitizer step took $(( $(date +%s) - step_start )) s"
fi

/usr/bin/python3 "$here/scripts/summarize_tests.py" "$build_dir/test_results"
