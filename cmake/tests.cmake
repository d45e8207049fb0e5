# Core unit tests (gtest) and sequence tests; rostests are added in ros.cmake.
find_package(GTest REQUIRED)
set(SHT_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/test/data)

# A gtest executable NAME from the sources after LIB, linked to LIB (a core or the tool helpers).
function(sht_gtest name lib)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} ${lib} GTest::gtest GTest::gtest_main)
  # src/ and the stages' headers: the core's private headers (core/work_pool.hpp, l2rls.hpp ...)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${SHT_CORE_PRIVATE_INCLUDE})
  target_compile_definitions(${name} PRIVATE SHT_TEST_DATA="${SHT_TEST_DATA}"
                                            SHT_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  add_test(NAME ${name} COMMAND ${name} --gtest_output=xml:${CMAKE_BINARY_DIR}/test_results/core/${name}.xml)
endfunction()

function(sht_core_test name)
  sht_gtest(${name} sht_tools_common ${ARGN})
endfunction()

sht_core_test(test_core test/core/test_warp.cpp test/core/test_params.cpp test/core/test_l2rls.cpp
              test/core/test_work_pool.cpp)
# The warp and L2-RLS tests again on the exported core, built for any x86-64 CPU, whose AVX-512
# loops are chosen at run time (src/core/avx512.hpp): there too the sampler equals cv::remap and
# the 16-lane residual sums the scalar loop, bit for bit.
if(SHT_NATIVE)
  sht_gtest(test_core_portable sht_tracker_core test/core/test_warp.cpp test/core/test_l2rls.cpp)
endif()
sht_core_test(test_saliency test/core/test_saliency.cpp)
sht_core_test(test_superpixel test/core/test_superpixel.cpp)
sht_core_test(test_refinement test/core/test_refinement.cpp)
sht_core_test(test_scale_filter test/core/test_scale_filter.cpp)
sht_core_test(test_translation_filter test/core/test_translation_filter.cpp)
sht_core_test(test_status test/core/test_status.cpp)
sht_core_test(test_metrics test/core/test_metrics.cpp)
sht_core_test(test_integration test/core/test_integration.cpp)
sht_core_test(test_tracker_api test/core/test_tracker_api.cpp)
sht_core_test(test_sequence_tracking test/core/test_sequence_tracking.cpp)
sht_core_test(test_multi_tracker test/core/test_multi_tracker.cpp)
# Fault behaviour on real frames: full occlusion and the target leaving the frame.
sht_core_test(test_occlusion test/reliability/test_occlusion.cpp)

# The code's layout limits (scripts/check_layout.py: functions, file sizes, the ROS layer's
# includes), on this build's compile commands; with ROS only, whose sources it reads too (the
# sanitizer build, ROS off, builds one target per test and has none for this one).
if(SHT_BUILD_ROS)
  add_test(NAME test_code_layout
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/check_layout.py
                   ${CMAKE_BINARY_DIR} --xml ${CMAKE_BINARY_DIR}/test_results/layout/test_code_layout.xml)
endif()
