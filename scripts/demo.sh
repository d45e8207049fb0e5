#!/usr/bin/env bash
# The main job: installs what is missing, builds, starts a ROS master on a free port (stopped
# at exit), plays the bundled bag test/data/bags/bird2.bag (OTB Bird2 as CompressedImage) frame
# by frame through the tracker nodelet (launch/demo.launch), scores the recorded track against
# the ground truth with sht_score and prints one key=value line, then writes into
# ${OUT_DIR:-out/demo}:
#   tracks.bag  the nodelet's ~track and ~polygon topics (rosbag record)
#   track.txt   one x,y,w,h line a frame (1-based, like the ground truth), from tracks.bag
#   track.avi   the nodelet's ~debug/overlay (image_view's video_recorder)
#   scores.txt  the printed line; runner.txt the sequence runner's line on the same frames
# SKIP_SETUP=1 skips the install and build step (for a test run inside a built tree).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${BUILD_DIR:-$here/build}"
out_dir="${OUT_DIR:-$here/out/demo}"
[ "${SKIP_SETUP:-0}" = 1 ] || "$here/scripts/setup.sh"
mkdir -p "$out_dir"
out_dir="$(cd "$out_dir" && pwd)"
rm -f "$out_dir/track.txt" "$out_dir/track.csv" "$out_dir/timing.txt" "$out_dir/tracks.bag"

# shellcheck source=scripts/ros_env.sh
source "$here/scripts/ros_env.sh"
sht_ros_env "$here" "$build_dir"

sht_own_master
roscore -p "$SHT_MASTER_PORT" >"$out_dir/roscore.log" 2>&1 &
roscore_pid=$!
trap 'sht_stop "$roscore_pid" TERM' EXIT  # TERM: a background job of a script ignores SIGINT
sht_wait_for_master

bag="$here/test/data/bags/bird2.bag"
truth="$here/test/data/bags/bird2_groundtruth.txt"
echo "demo: playing $(basename "$bag") through the tracker nodelet (log: $out_dir/roslaunch.log)"
if ! roslaunch sht_tracker demo.launch bag:="$bag" out_dir:="$out_dir" >"$out_dir/roslaunch.log" 2>&1 \
    || [ ! -s "$out_dir/timing.txt" ]; then
  tail -30 "$out_dir/roslaunch.log"
  echo "demo: the ROS run failed (log: $out_dir/roslaunch.log)"
  exit 1
fi

# The recorded ~track as CSV, scored by the same code as sht_track (which also writes it as
# track.txt), then the player's timing and the nodelet's counters.
rostopic echo -b "$out_dir/tracks.bag" -p --nostr --noarr /sht_tracker/track >"$out_dir/track.csv"
scores="$("$build_dir/devel/lib/sht_tracker/sht_score" --track-csv "$out_dir/track.csv" \
  --groundtruth "$truth" --write-track "$out_dir/track.txt")"
timing="$(sed 's/^frames=[0-9]* //' "$out_dir/timing.txt")"
# The runner built on the core the nodelet links (SHT_NATIVE's native tools give other boxes).
"$build_dir/devel/lib/sht_tracker/sht_track_portable" --sequence "$here/test/data/sequences/Bird2" \
  --output "$out_dir/runner_track.txt" --quiet >"$out_dir/runner.txt"
echo "demo: sequence runner on the same frames: $(cut -d' ' -f1-5 "$out_dir/runner.txt")"
echo "demo: boxes in $out_dir/track.txt, annotated video in $out_dir/track.avi, topics in $out_dir/tracks.bag"
echo "$scores $timing" | tee "$out_dir/scores.txt"
