cmake_minimum_required(VERSION 3.16)
project(sht_tracker CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# compile_commands.json: scripts/check_layout.py runs clang-tidy on it.
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# The core's hot loops (batched coding, remap) gain ~2x from AVX2/FMA. SHT_NATIVE compiles what
# is not exported (the tools, the benchmark, the core tests: they link a second, static copy of
# the core, sht_tracker_core_native) with -march=native; the installed, exported core library and
# everything built against it (the nodelet) never are, since its headers' fixed-size Eigen
# members change layout with -march.
option(SHT_NATIVE "Compile the tools, benchmark and core tests (not the exported core) with -march=native" ON)
option(SHT_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(SHT_BUILD_ROS "Build the ROS nodelet, node, messages and rostests" ON)

add_compile_options(-Wall -Wextra -Wno-maybe-uninitialized)
if(SHT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio ximgproc tracking video objdetect)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)  # the core's WorkPool

set(SHT_ROS_COMPONENTS roscpp nodelet cv_bridge image_transport dynamic_reconfigure sensor_msgs
    geometry_msgs std_msgs std_srvs diagnostic_msgs diagnostic_updater opencv_apps message_generation)
if(SHT_BUILD_ROS)
  find_package(catkin REQUIRED COMPONENTS ${SHT_ROS_COMPONENTS})
  # python/sht_tracker (setup.py) beside the generated sht_tracker.msg: before generate_messages
  # (cmake/python.cmake builds its compiled part).
  catkin_python_setup()
  include(cmake/ros_interfaces.cmake)   # messages, services, dynamic_reconfigure
  catkin_package(
    INCLUDE_DIRS include
    LIBRARIES sht_tracker_core
    CATKIN_DEPENDS roscpp nodelet cv_bridge image_transport dynamic_reconfigure sensor_msgs
                   geometry_msgs std_msgs std_srvs diagnostic_msgs diagnostic_updater opencv_apps
                   message_runtime
    DEPENDS OpenCV EIGEN3)
  set(SHT_BIN_DIR ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
else()
  set(SHT_BIN_DIR ${CMAKE_BINARY_DIR}/bin)
  enable_testing()
endif()

# ---- ROS-free core: OpenCV + Eigen only --------------------------------------------------
set(SHT_CORE_SOURCES
  src/core/params.cpp
  src/core/warp.cpp
  src/core/particle_filter.cpp
  src/core/incremental_pca.cpp
  src/core/l2rls.cpp
  src/core/steerable_pyramid.cpp
  src/core/saliency.cpp
  src/core/superpixel_matching.cpp
  src/core/refinement.cpp
  src/core/scale_filter.cpp
  src/core/translation_filter.cpp
  src/core/global_search.cpp
  src/core/local_search.cpp
  src/core/models.cpp
  src/core/tracker.cpp
  src/core/multi_tracker.cpp
  src/core/work_pool.cpp)
# include/sht_tracker: the API, installed. src/core/include/sht_tracker: the stages' headers,
# private to the core, its tools and its tests (SHT_CORE_PRIVATE_INCLUDE).
set(SHT_CORE_PRIVATE_INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/src/core/include)
# The exported core (installed, linked by the nodelet): compiled for any CPU of the architecture.
add_library(sht_tracker_core ${SHT_CORE_SOURCES})
target_include_directories(sht_tracker_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> ${OpenCV_INCLUDE_DIRS})
target_include_directories(sht_tracker_core PRIVATE ${SHT_CORE_PRIVATE_INCLUDE})
target_link_libraries(sht_tracker_core PUBLIC ${OpenCV_LIBS} Eigen3::Eigen Threads::Threads)
set_target_properties(sht_tracker_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The copy the tools, benchmark and core tests link (not installed); -march=native is PUBLIC so
# that every target built against it shares the headers' layout.
if(SHT_NATIVE)
  add_library(sht_tracker_core_native STATIC ${SHT_CORE_SOURCES})
  target_include_directories(sht_tracker_core_native PUBLIC
    ${CMAKE_CURRENT_SOURCE_DIR}/include ${SHT_CORE_PRIVATE_INCLUDE} ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(sht_tracker_core_native PUBLIC ${OpenCV_LIBS} Eigen3::Eigen Threads::Threads)
  target_compile_options(sht_tracker_core_native PUBLIC -march=native)
  set_target_properties(sht_tracker_core_native PROPERTIES POSITION_INDEPENDENT_CODE ON)
else()
  add_library(sht_tracker_core_native ALIAS sht_tracker_core)
endif()

# ---- command-line tools --------------------------------------------------------------------
include(cmake/tools.cmake)
include(cmake/bench.cmake)

# ---- ROS layer ------------------------------------------------------------------------------
if(SHT_BUILD_ROS)
  include(cmake/ros.cmake)
endif()

# ---- tests ----------------------------------------------------------------------------------
include(cmake/tests.cmake)
include(cmake/fuzz.cmake)     # libFuzzer harness (clang only) and its corpus regression test

# ---- Python module --------------------------------------------------------------------------
include(cmake/python.cmake)   # sht_tracker._tracker (pybind11) on the exported core, its pytests
