# Messages, services and dynamic_reconfigure options (before catkin_package).
add_message_files(DIRECTORY msg FILES
  AffineState.msg
  BoundingBox.msg
  TrackedObject.msg)
generate_messages(DEPENDENCIES std_msgs geometry_msgs sensor_msgs)

# cfg/Tracker.cfg is generated from sht::paramTable() by scripts/gen_tracker_cfg.py.
generate_dynamic_reconfigure_options(cfg/Tracker.cfg)
