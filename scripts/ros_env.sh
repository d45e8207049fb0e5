# Sourced by the scripts that run the nodelet (demo.sh, latency.sh, soak_nodelet.sh).
#   sht_ros_env HERE BUILD_DIR   the built package's ROS environment (devel/setup.bash, the
#                                package path, ROS_HOME and ROS_LOG_DIR under the build)
#   sht_free_port                prints a free TCP port, for a master of the script's own
#   sht_wait_for_master          waits up to 20 s for the master of ROS_MASTER_URI
sht_ros_env() {
  local here=$1 build_dir=$2
  set +u
  # shellcheck disable=SC1091
  source "$build_dir/devel/setup.bash"
  set -u
  export ROS_PACKAGE_PATH="$here:${ROS_PACKAGE_PATH:-}"
  export ROS_HOME="${ROS_HOME:-$build_dir/ros_home}" ROS_LOG_DIR="${ROS_LOG_DIR:-$build_dir/ros_home/log}"
}

sht_free_port() {
  /usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

sht_wait_for_master() {
  for _ in $(seq 1 100); do
    /usr/bin/python3 -c "import rosgraph, sys; sys.exit(0 if rosgraph.is_master_online() else 1)" \
      2>/dev/null && return 0
    sleep 0.2
  done
  return 1
}
