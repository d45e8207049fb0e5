<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>sht_tracker</name>
  <version>0.1.0</version>
  <description>
    Saliency-guided hierarchical visual tracking (SHT; Tu, Ge, Tang, Hang) for ROS 1: a ROS-free
    core library (OpenCV + Eigen), a tracker nodelet and node, and command-line tools that run
    and benchmark the tracker on image sequences and videos.
  </description>
  <maintainer email="sht-tracker-dev@users.noreply.github.com">sht_tracker developers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <!-- setup.py: the Python package sht_tracker (catkin_python_setup) -->
  <buildtool_depend>python3-setuptools</buildtool_depend>

  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>cv_bridge</depend>
  <depend>image_transport</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>opencv_apps</depend>
  <depend>libopencv-dev</depend>
  <!-- ximgproc (SLIC) and tracking (the benchmark's CSRT, KCF, ...) -->
  <depend>libopencv-contrib-dev</depend>
  <depend>eigen</depend>
  <depend>yaml-cpp</depend>

  <build_depend>message_generation</build_depend>
  <!-- the Python module (cmake/python.cmake) -->
  <build_depend>pybind11-dev</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>rospy</exec_depend>
  <!-- the nodelet plugin export; rosgraph for the scripts; image_view for view:=true -->
  <exec_depend>pluginlib</exec_depend>
  <exec_depend>rosgraph</exec_depend>
  <exec_depend>image_view</exec_depend>
  <exec_depend>python3-opencv</exec_depend>
  <exec_depend>python3-numpy</exec_depend>

  <test_depend>rostest</test_depend>
  <test_depend>roslaunch</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>gtest</test_depend>
  <!-- the Python module's tests (test/python) -->
  <test_depend>python3-pytest</test_depend>
  <!-- test_select_target drives the selection window on a virtual X display -->
  <test_depend>xvfb</test_depend>
  <test_depend>xdotool</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
