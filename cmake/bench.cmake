# The benchmark tool sht_bench (issue 6): SHT beside OpenCV's trackers on OTB sequences. Its
# trackers, results and plots in sht_bench_common; running, the CSV and the Markdown writers in
# the program.
add_library(sht_bench_common STATIC
  src/tools/bench_trackers.cpp
  src/tools/bench_plot.cpp
  src/tools/bench_results.cpp)
target_link_libraries(sht_bench_common PUBLIC sht_tools_common ${OpenCV_LIBS})

add_executable(sht_bench src/tools/sht_bench.cpp src/tools/bench_run.cpp src/tools/bench_csv.cpp
  src/tools/bench_multi.cpp
  src/tools/bench_report.cpp)
target_link_libraries(sht_bench sht_bench_common)
if(SHT_NATIVE)
  set(SHT_BENCH_NATIVE 1)
else()
  set(SHT_BENCH_NATIVE 0)
endif()
# The report states how the code was built.
target_compile_definitions(sht_bench PRIVATE SHT_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
                           SHT_NATIVE_BUILD=${SHT_BENCH_NATIVE})
set_target_properties(sht_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${SHT_BIN_DIR})

# The binary run on the first 10 frames of the bundled Bird2 must produce every output file.
find_package(GTest REQUIRED)
add_executable(test_bench_outputs test/bench/test_bench_outputs.cpp)
target_link_libraries(test_bench_outputs sht_tools_common GTest::gtest GTest::gtest_main)
target_compile_definitions(test_bench_outputs PRIVATE
  SHT_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/test/data"
  SHT_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config"
  SHT_BENCH_BIN="$<TARGET_FILE:sht_bench>"
  SHT_TRACK_BIN="$<TARGET_FILE:sht_track>")
add_dependencies(test_bench_outputs sht_bench sht_track)
set_target_properties(test_bench_outputs PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
add_test(NAME test_bench_outputs COMMAND test_bench_outputs
         --gtest_output=xml:${CMAKE_BINARY_DIR}/test_results/core/test_bench_outputs.xml)

# Microbenchmark of the stages' WorkPool splits (docs/PERFORMANCE.md); not built by default.
add_executable(bench_stage_split EXCLUDE_FROM_ALL test/bench/bench_stage_split.cpp)
target_link_libraries(bench_stage_split sht_tracker_core_native)
target_include_directories(bench_stage_split PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src
                           ${SHT_CORE_PRIVATE_INCLUDE})
set_target_properties(bench_stage_split PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
