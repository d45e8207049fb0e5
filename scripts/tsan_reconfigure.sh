#!/usr/bin/env bash
# One-off ThreadSanitizer run of the dynamic_reconfigure stress rostest (docs/RELIABILITY.md,
# "Node faults"): not part of CI.
#   1. configures ${TSAN_BUILD_DIR:-build-tsan} with -fsanitize=thread -g -O1 (CMAKE_BUILD_TYPE
#      None, so no -O3 on top; SHT_NATIVE at its default) and builds the nodelet and what the
#      rostest needs;
#   2. runs test/ros/reconfigure_stress.test there with the nodelet manager started under
#      LD_PRELOAD=libtsan.so.2 (the manager binary is the system's, uninstrumented; the runtime
#      must be in the process before our instrumented plugin is dlopen'ed), reports written to
#      $TSAN_LOG.<pid>, suppressions from test/ros/tsan.supp;
#      (${TSAN_LAUNCH_ARGS} are added to its arguments, e.g. threads:=1; the test's default is 2);
#   3. names our plugin's frames with addr2line ($TSAN_LOG.symbolized) and prints a summary: the
#      number of reports left, and how many have a frame in our code.
# Exit status 0 when the rostest passed and TSan reported nothing outside the suppressions.
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${TSAN_BUILD_DIR:-$here/build-tsan}"
log="${TSAN_LOG:-$build_dir/tsan/report}"
jobs="${TSAN_JOBS:-2}"
mkdir -p "$build_dir" "$(dirname "$log")"
rm -f "$log".*

# shellcheck source=scripts/tsan_env.sh
source "$here/scripts/tsan_env.sh"
sht_tsan_configure "$here" "$build_dir" || { echo "tsan: configure failed"; exit 1; }
echo "tsan: building sht_tracker_nodelet and the Python messages in $build_dir (-j$jobs)"
if ! cmake --build "$build_dir" -j"$jobs" --target sht_tracker_nodelet sht_tracker_node \
    sht_tracker_generate_messages_py sht_tracker_gencfg \
    >"$build_dir/build.log" 2>&1; then
  grep -E "error" "$build_dir/build.log" | head -20; echo "tsan: build failed"; exit 1
fi

tsan_lib="$(gcc -print-file-name=libtsan.so.2)"
# second_deadlock_stack: both stacks of a lock-order report; history_size: longer stacks of the
# earlier access; halt_on_error=0: collect every report of the run.
opts="log_path=$log:external_symbolizer_path=$(command -v llvm-symbolizer || command -v addr2line):suppressions=$here/test/ros/tsan.supp:second_deadlock_stack=1:history_size=4:halt_on_error=0:report_signal_unsafe=0:print_suppressions=1"
export ROS_HOME="$build_dir/ros_home" ROS_LOG_DIR="$build_dir/ros_home/log"
# catkin's setup scripts read unset variables
set +u
# shellcheck disable=SC1091
source "$build_dir/devel/setup.bash"
set -u
start=$(date +%s)
echo "tsan: rostest reconfigure_stress.test (manager under ThreadSanitizer)"
rostest --text sht_tracker reconfigure_stress.test \
  manager_prefix:="env LD_PRELOAD=$tsan_lib TSAN_OPTIONS=$opts" time_scale:=10 \
  ${TSAN_LAUNCH_ARGS:-} >"$build_dir/tsan/rostest.log" 2>&1
rc=$?
# rostest's exit status alone does not tell a test that never ran: require its summary line.
grep -q "reconfigure stress:" "$build_dir/tsan/rostest.log" && \
  grep -q "RESULT: SUCCESS" "$build_dir/tsan/rostest.log" || rc=1
echo "tsan: rostest exit $rc after $(( $(date +%s) - start )) s (log $build_dir/tsan/rostest.log)"
grep -E "reconfigure stress:|OK|FAIL|Error" "$build_dir/tsan/rostest.log" | head -10

# TSan's own symbolizer leaves the frames of our dlopen'ed plugin unnamed ("<null> <null>
# (libsht_tracker_nodelet.so+0x...)"): name them with addr2line into $log.symbolized.
cat "$log".* 2>/dev/null | /usr/bin/python3 -c '
import re, subprocess, sys
libdir = sys.argv[1]
pat = re.compile(r"\((?:/[^()]*/)?(lib[\w.]*sht_tracker[\w.]*\.so)\+(0x[0-9a-f]+)\)")
cache = {}
for line in sys.stdin:
    m = pat.search(line)
    if m and "<null> <null>" in line:
        key = m.groups()
        if key not in cache:
            out = subprocess.run(["addr2line", "-f", "-C", "-e", libdir + "/" + key[0], key[1]],
                                 capture_output=True, text=True).stdout.split("\n") + ["?", "?"]
            cache[key] = "%s %s (%s+%s)" % (out[0], out[1], key[0], key[1])
        line = line[:line.index("<null> <null>")] + cache[key] + "\n"
    sys.stdout.write(line)
' "$build_dir/devel/lib" >"$log.symbolized"
reports=$(grep -c "^WARNING: ThreadSanitizer" "$log.symbolized" || true)
# A report is ours when one of its frames is in our code (namespace sht / sht_tracker, our
# sources or our libraries).
ours=$(awk '/^WARNING: ThreadSanitizer/{inrep=1; hit=0}
  inrep && !hit && /sht::|sht_tracker|\/work\/main\// {hit=1; n++}
  /^SUMMARY: ThreadSanitizer/{inrep=0} END{print n+0}' "$log.symbolized")
echo "tsan: $reports reports not suppressed by test/ros/tsan.supp ($ours with a frame in our code): $log.symbolized"
grep "^SUMMARY: ThreadSanitizer" "$log.symbolized" | sed 's/ (pid=[0-9]*)//' | sort | uniq -c | sort -rn | head -20
[ "$rc" -eq 0 ] && [ "$reports" -eq 0 ]
