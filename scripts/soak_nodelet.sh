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
[ -f "$build_dir/devel/setup.bash" ] || BUILD_DIR="$build_dir" "$here/scripts/setup.sh"
mkdir -p "$out_dir"
set +u
# shellcheck disable=SC1091
source "$build_dir/devel/setup.bash"
set -u
export ROS_PACKAGE_PATH="$here:${ROS_PACKAGE_PATH:-}"
export ROS_HOME="${ROS_HOME:-$build_dir/ros_home}" ROS_LOG_DIR="${ROS_LOG_DIR:-$build_dir/ros_home/log}"

port="$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')"
export ROS_MASTER_URI="http://localhost:$port"
# roslaunch starts the master on that port and stops it with the tracker.
roslaunch -p "$port" sht_tracker tracker.launch compressed:=true >"$out_dir/roslaunch.log" 2>&1 &
launch_pid=$!
stop_launch() {
  kill -INT "$launch_pid" 2>/dev/null || true
  wait "$launch_pid" 2>/dev/null || true
}
trap stop_launch EXIT
for _ in $(seq 1 100); do
  /usr/bin/python3 -c "import rosgraph, sys; sys.exit(0 if rosgraph.is_master_online() else 1)" \
    2>/dev/null && break
  sleep 0.2
done

/usr/bin/python3 "$here/scripts/soak_nodelet.py" --bag "$here/test/data/bags/bird2.bag" \
  --frames "${SOAK_FRAMES:-20000}" --warmup "${SOAK_WARMUP:-2000}" --out "$out_dir" "$@"
