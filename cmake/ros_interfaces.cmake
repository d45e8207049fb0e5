# Messages, services and dynamic_reconfigure options (before catkin_package).
add_message_files(DIRECTORY msg FILES
  AffineState.msg
  BoundingBox.msg
  TargetInit.msg
  TrackedObject.msg
  TrackedObjectArray.msg)
generate_messages(DEPENDENCIES std_msgs geometry_msgs sensor_msgs)

# cfg/Tracker.cfg is generated from sht::paramTable() by scripts/gen_tracker_cfg.py.
generate_dynamic_reconfigure_options(cfg/Tracker.cfg)

# The generated Python modules (messages, config) go to the devel space, which does not exist
# yet when find_package(catkin) snapshots the environment of the tests (env_cached.sh) on the
# first configure of a fresh build folder. Refresh the snapshot now that it does, as
# catkin_python_setup() does, so that rostests find the messages on the first build too.
file(MAKE_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${PYTHON_INSTALL_DIR})
safe_execute_process(COMMAND ${GENERATE_ENVIRONMENT_CACHE_COMMAND})
