// sht_tracker_node: the TrackerNodelet in a process of its own (same topics, parameters and
// services as the nodelet; the node's name is the nodelet's name).
#include <nodelet/loader.h>
#include <ros/ros.h>

int main(int argc, char** argv) {
  ros::init(argc, argv, "sht_tracker");
  nodelet::Loader loader;
  const nodelet::M_string remappings(ros::names::getRemappings());
  const nodelet::V_string nodelet_argv;
  if (!loader.load(ros::this_node::getName(), "sht_tracker/TrackerNodelet", remappings,
                   nodelet_argv)) {
    ROS_FATAL(
        "could not load the nodelet sht_tracker/TrackerNodelet (is the package built and "
        "its devel/setup.bash sourced?)");
    return 1;
  }
  ros::spin();
  return 0;
}
