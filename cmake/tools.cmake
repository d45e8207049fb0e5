# Shared by the command-line tools (and the node): sequence loading, scoring, YAML parameters.
# sht_tools_library(NAME CORE): one copy per core build, so that a target never mixes a native
# and a portable core (their headers' Eigen layouts differ).
function(sht_tools_library name core)
  add_library(${name} STATIC
    src/tools/sequence.cpp
    src/tools/metrics.cpp
    src/tools/params_io.cpp)
  target_link_libraries(${name} PUBLIC ${core} yaml-cpp)
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()
# The tools, the benchmark and the core tests: the native core when SHT_NATIVE is on.
sht_tools_library(sht_tools_common sht_tracker_core_native)

add_executable(sht_track src/tools/sht_track.cpp)
target_link_libraries(sht_track sht_tools_common)
set_target_properties(sht_track PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${SHT_BIN_DIR})
