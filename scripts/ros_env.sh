# shellcheck shell=bash
# Sourced by the scripts that run the nodelet (demo.sh, latency.sh, soak_nodelet.sh).
#   sht_ros_env HERE BUILD_DIR   the built package's ROS environment (devel/setup.bash, the
#                                package path, ROS_HOME and ROS_LOG_DIR under the build)
#   sht_nodelet_setup HERE BUILD_DIR OUT_DIR
#                                builds into BUILD_DIR when it holds no build, makes OUT_DIR,
#                                then sht_ros_env
#   sht_free_port                prints a free TCP port, for a master of the script's own
#   sht_own_master               a free port into SHT_MASTER_PORT, ROS_MASTER_URI pointing at it
#                                (other ROS users of the machine are not touched)
#   sht_wait_for_master          waits up to 20 s for the master of ROS_MASTER_URI; exits the
#                                script when none came up
#   sht_stop PID SIGNAL          sends SIGNAL (INT, TERM) to PID and waits for it to end
sht_ros_env() {
  local here=$1 build_dir=$2
  set +u
  # shellcheck disable=SC1091
  source "$build_dir/devel/setup.bash"
  set -u
  export ROS_PACKAGE_PATH="$here:${ROS_PACKAGE_PATH:-}"
  export ROS_HOME="${ROS_HOME:-$build_dir/ros_home}" ROS_LOG_DIR="${ROS_LOG_DIR:-$build_dir/ros_home/log}"
}

sht_nodelet_setup() {
  local here=$1 build_dir=$2 out_dir=$3
  [ -f "$build_dir/devel/setup.bash" ] || BUILD_DIR="$build_dir" "$here/scripts/setup.sh"
  mkdir -p "$out_dir"
  sht_ros_env "$here" "$build_dir"
}

sht_free_port() {
  /usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

sht_own_master() {
  SHT_MASTER_PORT="$(sht_free_port)"
  export ROS_MASTER_URI="http://localhost:$SHT_MASTER_PORT"
}

sht_wait_for_master() {
  for _ in $(seq 1 100); do
    /usr/bin/python3 -c "import rosgraph, sys; sys.exit(0 if rosgraph.is_master_online() else 1)" \
      2>/dev/null && return 0
    sleep 0.2
  done
  echo "$(basename "$0"): no ROS master at $ROS_MASTER_URI"
  exit 1
}

sht_stop() {
  kill "-$2" "$1" 2>/dev/null || true
  wait "$1" 2>/dev/null || true
}
