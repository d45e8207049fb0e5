# The fuzzing targets (docs/RELIABILITY.md): the libFuzzer harness of the core (clang only), its
# corpus replayed as an ordinary test by every compiler, and the rejection messages it checks.

# ---- corpus regression: the harness without libFuzzer, one test case per corpus file ----------
sht_core_test(test_fuzz_corpus test/fuzz/fuzz_tracker.cpp test/fuzz/test_fuzz_corpus.cpp)
target_compile_definitions(test_fuzz_corpus PRIVATE
  SHT_FUZZ_CORPUS="${CMAKE_CURRENT_SOURCE_DIR}/test/fuzz/corpus")

# ---- libFuzzer harness ------------------------------------------------------------------------
option(SHT_FUZZ "Build the libFuzzer harness fuzz_tracker (clang only; see scripts/fuzz.sh)" OFF)
if(SHT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(WARNING "SHT_FUZZ needs clang (CXX=clang++); ${CMAKE_CXX_COMPILER_ID} has no libFuzzer")
  else()
    # The core again, with coverage feedback for libFuzzer and the sanitizers; OpenCV and Eigen's
    # compiled parts stay uninstrumented (system libraries).
    get_target_property(SHT_CORE_SOURCES sht_tracker_core SOURCES)
    set(SHT_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all
        -fno-omit-frame-pointer -g)
    add_library(sht_tracker_core_fuzz STATIC ${SHT_CORE_SOURCES})
    target_include_directories(sht_tracker_core_fuzz PUBLIC
      ${CMAKE_CURRENT_SOURCE_DIR}/include ${SHT_CORE_PRIVATE_INCLUDE} ${OpenCV_INCLUDE_DIRS})
    target_link_libraries(sht_tracker_core_fuzz PUBLIC ${OpenCV_LIBS} Eigen3::Eigen)
    target_compile_options(sht_tracker_core_fuzz PRIVATE -fsanitize=fuzzer-no-link ${SHT_FUZZ_FLAGS})

    add_executable(fuzz_tracker test/fuzz/fuzz_tracker.cpp)
    target_link_libraries(fuzz_tracker sht_tracker_core_fuzz)
    target_compile_options(fuzz_tracker PRIVATE -fsanitize=fuzzer ${SHT_FUZZ_FLAGS})
    target_link_options(fuzz_tracker PRIVATE -fsanitize=fuzzer,address,undefined)
    set_target_properties(fuzz_tracker PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  endif()
endif()

# ---- every rejection names the value and the limit ----------------------------------------------
sht_core_test(test_rejections test/fuzz/test_rejections.cpp)

