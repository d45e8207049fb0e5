#!/usr/bin/env bash
# Latency of the nodelet against the sequence runner's time a frame, on the same frames, in one
# run (the host's speed drifts; only ratios measured together hold). For the bundled bag and for
# every OTB folder given (recorded as a bag by make_bag.py): the runner sht_track_portable (the
# nodelet's core) with threads 1, then launch/tracker.launch (CompressedImage, debug images off)
# with threads 1 and with ${THREADS:-2}, each fed frame by frame by scripts/bag_player.py (the
# demo's lock-step player), then the runner again. Prints and writes a table:
# ${OUT:-out/latency}/latency.md. With DEBUG_SUBSCRIBE=1 the nodelet advertises its debug images
# and every one of them (~debug/overlay, ~debug/saliency, ~debug/superpixels) has a subscriber
# (rostopic hz, which does not deserialize) before the first frame, so the table shows what
# drawing and sending them adds to the answer's latency.
#   scripts/latency.sh ../datasets/Boy          # the bundled bag and a 640x480 sequence
#   DEBUG_SUBSCRIBE=1 scripts/latency.sh        # the bundled bag, every debug topic subscribed
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="$(realpath -m "${BUILD_DIR:-$here/build}")"
out_dir="$(realpath -m "${OUT:-$here/out/latency}")"
threads="${THREADS:-2}"
debug_subscribe="${DEBUG_SUBSCRIBE:-0}"
debug_topics=(/sht_tracker/debug/overlay /sht_tracker/debug/saliency /sht_tracker/debug/superpixels)
# shellcheck source=scripts/ros_env.sh
source "$here/scripts/ros_env.sh"
sht_nodelet_setup "$here" "$build_dir" "$out_dir"
runner="$build_dir/devel/lib/sht_tracker/sht_track_portable"
[ -x "$runner" ] || { echo "latency: $runner not found"; exit 1; }

# name|sequence folder|bag
cases=("bird2|$here/test/data/sequences/Bird2|$here/test/data/bags/bird2.bag")
for seq in "$@"; do
  seq="$(realpath "$seq")"
  name="$(basename "$seq")"
  bag="$out_dir/$name.bag"
  [ -f "$bag" ] || /usr/bin/python3 "$here/scripts/make_bag.py" --sequence "$seq" --output "$bag" \
    --rate 30 >"$out_dir/$name.make_bag.log"
  cases+=("$name|$seq|$bag")
done

sht_own_master
roscore -p "$SHT_MASTER_PORT" >"$out_dir/roscore.log" 2>&1 &
core_pid=$!
launch_pid=""
hz_pids=()
stop_debug_subscribers() {
  for pid in "${hz_pids[@]}"; do sht_stop "$pid" INT; done
  hz_pids=()
}
cleanup() {
  stop_debug_subscribers
  [ -n "$launch_pid" ] && sht_stop "$launch_pid" INT
  sht_stop "$core_pid" TERM  # a background job of a script ignores SIGINT
}
trap cleanup EXIT
sht_wait_for_master

# The runner's wall-clock ms a frame with threads 1 (frames after the first).
run_runner() {
  "$runner" --sequence "$1" --output "$out_dir/runner_track.txt" --quiet --set threads=1 |
    grep -oE ' ms_per_frame=[0-9.]+' | cut -d= -f2
}
# DEBUG_SUBSCRIBE=1: one rostopic hz per debug topic; returns once the master lists a
# subscriber on each of them (log prefix $1).
start_debug_subscribers() {
  for topic in "${debug_topics[@]}"; do
    rostopic hz "$topic" >"$1.hz_$(basename "$topic").log" 2>&1 &
    hz_pids+=($!)
  done
  for _ in $(seq 1 150); do
    /usr/bin/python3 - "${debug_topics[@]}" <<'PY' && return 0
import sys, rosgraph
_, subs, _ = rosgraph.Master("/latency").getSystemState()
have = set(t for t, nodes in subs if nodes)
sys.exit(0 if all(t in have for t in sys.argv[1:]) else 1)
PY
    sleep 0.2
  done
  echo "latency: the debug topics got no subscriber"
  exit 1
}
# The nodelet with `threads` $2 on bag $1 (case $3): prints the player's summary line.
run_nodelet() {
  local bag=$1 n=$2 log="$out_dir/$3_threads$2" params="$out_dir/params_threads$2.yaml"
  local debug=false
  [ "$debug_subscribe" = 1 ] && debug=true
  { cat "$here/config/default.yaml"; echo "threads: $n"; } >"$params"
  roslaunch sht_tracker tracker.launch compressed:=true debug:="$debug" params_file:="$params" \
    >"$log.roslaunch.log" 2>&1 &
  launch_pid=$!
  for _ in $(seq 1 150); do
    rosservice list 2>/dev/null | grep -q "^/sht_tracker/stop$" && break
    sleep 0.2
  done
  [ "$debug_subscribe" = 1 ] && start_debug_subscribers "$log"
  rosrun sht_tracker bag_player.py _bag:="$bag" _output_summary:="$log.summary.txt" \
    >"$log.player.log" 2>&1 || { echo "latency: player failed (see $log.player.log)"; exit 1; }
  stop_debug_subscribers
  sht_stop "$launch_pid" INT
  launch_pid=""
  tail -n 1 "$log.summary.txt"
}
field() { tr ' ' '\n' <<<"$1" | grep "^$2=" | cut -d= -f2; }

report="$out_dir/latency.md"
{
  [ "$debug_subscribe" = 1 ] && echo "Every debug topic subscribed (DEBUG_SUBSCRIBE=1)." && echo
  echo "| frames | runner, 1 thread (ms/frame) | nodelet, 1 thread: median / p95 latency (ms) | nodelet, $threads threads: median / p95 (ms) | $threads-thread median / runner |"
  echo "|---|---|---|---|---|"
} >"$report"
for c in "${cases[@]}"; do
  IFS='|' read -r name seq bag <<<"$c"
  r1="$(run_runner "$seq")"
  one="$(run_nodelet "$bag" 1 "$name")"
  many="$(run_nodelet "$bag" "$threads" "$name")"
  r2="$(run_runner "$seq")"
  runner_ms="$(/usr/bin/python3 -c "print('%.2f' % ((float('$r1') + float('$r2')) / 2))")"
  ratio="$(/usr/bin/python3 -c "print('%.2f' % (float('$(field "$many" latency_median_ms)') / float('$runner_ms')))")"
  printf '| %s (%s) | %s (%s, %s) | %s / %s | %s / %s | %s |\n' "$name" "$(field "$many" frames)" \
    "$runner_ms" "$r1" "$r2" "$(field "$one" latency_median_ms)" "$(field "$one" latency_p95_ms)" \
    "$(field "$many" latency_median_ms)" "$(field "$many" latency_p95_ms)" "$ratio" >>"$report"
done
cat "$report"
