# The nodelet, the standalone node, launch checks and rostests (after the core and catkin_package).

include_directories(SYSTEM ${catkin_INCLUDE_DIRS})

# The ROS layer is built on the exported (portable) core: the debug drawings (sht_draw) built on
# it too serve the nodelet, the tool helpers its tests, and a sequence runner built on it lets the
# nodelet-vs-runner checks (tracking.test, demo.sh) compare like with like (SHT_NATIVE changes
# the boxes: README, "Install space").
if(SHT_NATIVE)
  sht_tools_library(_portable sht_tracker_core)
  sht_draw_library(_portable sht_tracker_core)
else()
  add_library(sht_tools_common_portable ALIAS sht_tools_common)
  add_library(sht_draw_portable ALIAS sht_draw)
endif()
add_executable(sht_track_portable src/tools/sht_track.cpp)
target_link_libraries(sht_track_portable sht_tools_common_portable sht_draw_portable)
set_target_properties(sht_track_portable PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${SHT_BIN_DIR})

# The nodelet's parts without node handles (private headers beside them), so the ROS-layer unit
# tests link them without a master: message/config conversions, the node's own parameters, the
# frame buffer and the request queue, the tracking session and its background task, the answer
# messages, the debug images' plan and the diagnostics.
add_library(sht_tracker_ros STATIC
  src/ros/config_conversion.cpp
  src/ros/conversions.cpp
  src/ros/node_params.cpp
  src/ros/frame_buffer.cpp
  src/ros/request_queue.cpp
  src/ros/background_task.cpp
  src/ros/tracking_session.cpp
  src/ros/messages.cpp
  src/ros/debug_images.cpp
  src/ros/diagnostics.cpp)
target_include_directories(sht_tracker_ros PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src/ros)
target_link_libraries(sht_tracker_ros PUBLIC sht_tracker_core sht_draw_portable ${catkin_LIBRARIES})
set_target_properties(sht_tracker_ros PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_dependencies(sht_tracker_ros ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_gencfg)

# The nodelet plugin (nodelet_plugins.xml names lib/libsht_tracker_nodelet): the wiring, and its
# parts that hold publishers (the answer and debug topics, /diagnostics).
add_library(sht_tracker_nodelet SHARED
  src/ros/tracker_nodelet.cpp
  src/ros/answer_publisher.cpp
  src/ros/debug_publisher.cpp
  src/ros/diagnostics_reporter.cpp)
target_link_libraries(sht_tracker_nodelet PRIVATE sht_tracker_ros)
set_target_properties(sht_tracker_nodelet PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_LIB_DESTINATION})

# The standalone node: loads the nodelet into a process of its own.
add_executable(sht_tracker_node src/ros/tracker_node.cpp)
target_link_libraries(sht_tracker_node ${catkin_LIBRARIES})
set_target_properties(sht_tracker_node PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${SHT_BIN_DIR})
add_dependencies(sht_tracker_node sht_tracker_nodelet)

# The core is a shared library the nodelet and the exported package need at run time.
install(TARGETS sht_tracker_core
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# include/sht_tracker holds the core's API only (the stages', the tools' and the ROS layer's
# headers are private, beside their sources).
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(TARGETS sht_tracker_nodelet
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
# Executables are not exported: the tools and the benchmark keep SHT_NATIVE's -march=native.
install(TARGETS sht_tracker_node sht_param_table sht_score sht_track sht_bench
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY launch config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY test/data/bags DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/test/data)
catkin_install_python(PROGRAMS scripts/make_bag.py scripts/bag_player.py scripts/select_target.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# ---- tests ----------------------------------------------------------------------------------
if(CATKIN_ENABLE_TESTING)
  # ROS-layer unit tests: plain gtests run by ctest, like the core's (no master needed).
  if(NOT TARGET GTest::gtest)
    find_package(GTest REQUIRED)
  endif()
  function(sht_ros_test name)
    add_executable(${name} ${ARGN})
    target_link_libraries(${name} sht_tracker_ros sht_tools_common_portable GTest::gtest GTest::gtest_main)
    target_compile_definitions(${name} PRIVATE SHT_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
    add_test(NAME ${name} COMMAND ${name}
             --gtest_output=xml:${CMAKE_BINARY_DIR}/test_results/ros/${name}.xml)
  endfunction()
  sht_ros_test(test_ros_config test/ros/test_ros_config.cpp)
  sht_ros_test(test_ros_conversions test/ros/test_ros_conversions.cpp)
  sht_ros_test(test_ros_outputs test/ros/test_ros_outputs.cpp)
  sht_ros_test(test_ros_nodelet_parts test/ros/test_ros_nodelet_parts.cpp)

  # The main job, scripts/demo.sh, on this build (it starts and stops a master of its own).
  add_test(NAME test_demo
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/ros/test_demo.py
                   ${CMAKE_BINARY_DIR} --gtest_output=xml:${CMAKE_BINARY_DIR}/test_results/ros/test_demo.xml)
  set_tests_properties(test_demo PROPERTIES TIMEOUT 1500)
  # The install space: cmake --install into a temporary folder, then the bag through the
  # nodelet from there alone.
  add_test(NAME test_install
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/ros/test_install.py
                   ${CMAKE_BINARY_DIR} --gtest_output=xml:${CMAKE_BINARY_DIR}/test_results/ros/test_install.xml)
  set_tests_properties(test_install PROPERTIES TIMEOUT 900)
  # The bag recorder, on a few frames of the bundled sequence and on a small video it writes.
  add_test(NAME test_make_bag
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/ros/test_make_bag.py
                   --gtest_output=xml:${CMAKE_BINARY_DIR}/test_results/ros/test_make_bag.xml)
endif()

# ---- launch file checks and rostests (run by `make run_tests_sht_tracker_rostest`) ----------
if(CATKIN_ENABLE_TESTING)
  find_package(roslaunch REQUIRED)
  find_package(rostest REQUIRED)
  # roslaunch-check starts with "#!/usr/bin/env python3", which may find a Python without the ROS
  # modules first on PATH (a pyenv one on some machine images): run it with the configured
  # interpreter, as add_rostest runs rostest.
  set(roslaunch_check_script "${PYTHON_EXECUTABLE} ${roslaunch_DIR}/../scripts/roslaunch-check")
  roslaunch_add_file_check(launch/tracker.launch)
  roslaunch_add_file_check(launch/tracker_nodelet.launch manager:=camera_manager)
  roslaunch_add_file_check(launch/demo.launch)
  roslaunch_add_file_check(launch/play_bag.launch)

  set(SHT_ROSTEST_DEPENDS sht_tracker_nodelet sht_tracker_node sht_track sht_track_portable)
  # test/ros/NAME.test, in this order: tracking (one thread, and two with the runner's boxes
  # exactly), debug topics (one thread, and two: drawn on their own thread), reconfigure and
  # re-init, bad
  # input; ~track_box, /diagnostics, ~init_box, the counters after a stamped init, the buffer's
  # bytes; node faults (docs/RELIABILITY.md): playback at 5x/10x, unload/reload in a running
  # manager, dynamic_reconfigure on every frame; the selection window under Xvfb, driven by
  # xdotool; rosbag play --clock at 1x; several targets in one node (~add_target,
  # ~remove_target, ~tracks; a bag made at test time).
  foreach(name tracking tracking_threads debug_topics debug_topics_threads reconfigure_reinit bad_input
               track_box diagnostics counters
               fast_playback nodelet_reload reconfigure_stress
               select_target rosbag_play rosbag_play_init_box multi_target)
    add_rostest(test/ros/${name}.test DEPENDENCIES ${SHT_ROSTEST_DEPENDS})
  endforeach()
  # scripts/test.sh runs the rostest target only: let it run the launch checks first.
  add_dependencies(run_tests_sht_tracker_rostest run_tests_sht_tracker_roslaunch-check)
endif()
