# Shared by the command-line tools (and the node): sequence loading, scoring, YAML parameters.
add_library(sht_tools_common STATIC
  src/tools/sequence.cpp
  src/tools/metrics.cpp
  src/tools/params_io.cpp)
target_link_libraries(sht_tools_common PUBLIC sht_tracker_core yaml-cpp)
set_target_properties(sht_tools_common PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_executable(sht_track src/tools/sht_track.cpp)
target_link_libraries(sht_track sht_tools_common)
set_target_properties(sht_track PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${SHT_BIN_DIR})
