# The command-line tools and their helpers (src/tools: ROS-free, private headers beside them).
# sht_tools_library(SUFFIX CORE): one copy of the helpers per core build, so that a target never
# mixes a native and a portable core (their headers' Eigen layouts differ):
#   sht_tools_common<SUFFIX>  sequence loading, scoring, YAML parameters
# The debug drawings are a library of their own (cmake/draw.cmake: sht_draw<SUFFIX>).
include(cmake/draw.cmake)
function(sht_tools_library suffix core)
  add_library(sht_tools_common${suffix} STATIC
    src/tools/sequence.cpp
    src/tools/metrics.cpp
    src/tools/params_io.cpp)
  target_include_directories(sht_tools_common${suffix} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src/tools
                             ${SHT_CORE_PRIVATE_INCLUDE})
  target_link_libraries(sht_tools_common${suffix} PUBLIC ${core} yaml-cpp)
  set_target_properties(sht_tools_common${suffix} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()
# The tools, the benchmark and the core tests: the native core when SHT_NATIVE is on.
sht_tools_library("" sht_tracker_core_native)
sht_draw_library("" sht_tracker_core_native)

add_executable(sht_track src/tools/sht_track.cpp)
target_link_libraries(sht_track sht_tools_common sht_draw)
set_target_properties(sht_track PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${SHT_BIN_DIR})

# Scores a recorded track like sht_track does (scripts/demo.sh scores the nodelet's track).
add_executable(sht_score src/tools/sht_score.cpp)
target_link_libraries(sht_score sht_tools_common)
set_target_properties(sht_score PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${SHT_BIN_DIR})

# Prints the parameter table for scripts/gen_tracker_cfg.py (cfg/Tracker.cfg, default.yaml).
add_executable(sht_param_table src/tools/sht_param_table.cpp)
target_link_libraries(sht_param_table sht_tracker_core)
set_target_properties(sht_param_table PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${SHT_BIN_DIR})

# The soak tool: a real sequence looped for tens of thousands of frames, RSS sampled
# (docs/RELIABILITY.md).
add_executable(sht_soak src/tools/sht_soak.cpp)
target_link_libraries(sht_soak sht_tools_common)
set_target_properties(sht_soak PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${SHT_BIN_DIR})
