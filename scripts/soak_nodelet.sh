#!/usr/bin/env bash
# Nodelet soak (docs/RELIABILITY.md; not part of CI: 20,000 frames take 10-20 min): starts a ROS
# master of its own on a free port and launch/tracker.launch (CompressedImage), then
# scripts/soak_nodelet.py plays the bundled bag in a loop through the nodelet, frame by frame,
# samples the manager's resident memory and every frame's latency, and passes when the RSS at the
# end is within 2 % of the RSS after warm-up and the latency of the last third is the first's.
#   scripts/soak_nodelet.sh                         # 20,000 frames
#   SOAK_FRAMES=3000 SOAK_WARMUP=500 scripts/soak_nodelet.sh
# Uses the build in ${BUILD_DIR:-build} (built by scripts/setup.sh when missing).
# Report and samples: ${SOAK_OUT:-out/soak_nodelet}/report.txt, samples.csv.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${BUILD_DIR:-$here/build}"
out_dir="${SOAK_OUT:-$here/out/soak_nodelet}"
# shellcheck source=scripts/ros_env.sh
source "$here/scripts/ros_env.sh"
sht_nodelet_setup "$here" "$build_dir" "$out_dir"

sht_own_master
# roslaunch starts the master on that port and stops it with the tracker.
roslaunch -p "$SHT_MASTER_PORT" sht_tracker tracker.launch compressed:=true \
  >"$out_dir/roslaunch.log" 2>&1 &
launch_pid=$!
trap 'sht_stop "$launch_pid" INT' EXIT
sht_wait_for_master

/usr/bin/python3 "$here/scripts/soak_nodelet.py" --bag "$here/test/data/bags/bird2.bag" \
  --frames "${SOAK_FRAMES:-20000}" --warmup "${SOAK_WARMUP:-2000}" --out "$out_dir" "$@"
