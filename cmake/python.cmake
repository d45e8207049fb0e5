# The Python module: `import sht_tracker` (python/sht_tracker, pure Python) with its compiled part
# sht_tracker._tracker (src/python/module.cpp, pybind11). It links the exported, portable core
# sht_tracker_core, as the nodelet and sht_track_portable do, so that its boxes are theirs.
#
# With ROS, python/sht_tracker is the package's catkin Python package (catkin_python_setup() in
# CMakeLists.txt, setup.py): catkin relays it into the devel space and installs it, beside the
# generated sht_tracker.msg and sht_tracker.cfg; _tracker is built into the devel space's copy
# of the package and installed into the install space's. Without ROS, build/python/sht_tracker
# holds the package and the module (PYTHONPATH=build/python).
# Not in the sanitizer build (scripts/test_sanitized.sh runs every ctest test there as a gtest):
# an ASan extension module cannot load into Debian's uninstrumented python3.
if(SHT_SANITIZE)
  return()
endif()

# FindPython3 (the interpreter setup.sh names: /usr/bin/python3) for pybind11's new mode, which it
# picks when Python3 was already looked for.
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG)
if(NOT pybind11_FOUND OR NOT Python3_Development.Module_FOUND)
  message(WARNING "pybind11 or the Python headers not found (Debian: pybind11-dev, python3-dev; "
                  "scripts/deps.txt): no Python module")
  return()
endif()

set(SHT_PYTHON_SOURCES python/sht_tracker/__init__.py python/sht_tracker/opencv_shim.py)
if(SHT_BUILD_ROS)
  set(SHT_PYTHON_PACKAGE_DIR ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_PYTHON_DESTINATION})
  set(SHT_PYTHON_PATH ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_PYTHON_DESTINATION})
else()
  set(SHT_PYTHON_PATH ${CMAKE_BINARY_DIR}/python)
  set(SHT_PYTHON_PACKAGE_DIR ${SHT_PYTHON_PATH}/sht_tracker)
  foreach(source ${SHT_PYTHON_SOURCES})
    get_filename_component(name ${source} NAME)
    configure_file(${source} ${SHT_PYTHON_PACKAGE_DIR}/${name} COPYONLY)
  endforeach()
endif()

pybind11_add_module(sht_tracker_python MODULE src/python/module.cpp)
target_link_libraries(sht_tracker_python PRIVATE sht_tracker_core)
target_compile_definitions(sht_tracker_python PRIVATE SHT_PY_CORE_BUILD="portable")
set_target_properties(sht_tracker_python PROPERTIES
  OUTPUT_NAME _tracker
  LIBRARY_OUTPUT_DIRECTORY ${SHT_PYTHON_PACKAGE_DIR}
  # Installed in lib/python3/dist-packages/sht_tracker: libsht_tracker_core.so is in lib.
  INSTALL_RPATH "$ORIGIN/../../..")
if(SHT_BUILD_ROS)
  # catkin_lint does not count pybind11_add_module's targets as defined.
  #catkin_lint: ignore_once undefined_target
  install(TARGETS sht_tracker_python LIBRARY DESTINATION ${CATKIN_PACKAGE_PYTHON_DESTINATION})
  catkin_install_python(PROGRAMS scripts/track_video.py
    DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()

# ---- tests: pytest (Debian's python3-pytest), JUnit XML beside the other tests' results -------
# The runner that links the same core: sht_track_portable (ROS builds), or sht_track itself when
# nothing is native. Without either the sequence comparison is skipped, said in its reason.
if(TARGET sht_track_portable)
  set(SHT_PY_RUNNER $<TARGET_FILE:sht_track_portable>)
elseif(NOT SHT_NATIVE)
  set(SHT_PY_RUNNER $<TARGET_FILE:sht_track>)
else()
  set(SHT_PY_RUNNER "")
endif()
if(SHT_BUILD_ROS)
  # The devel space's environment (PYTHONPATH with the messages, the module and the core).
  set(SHT_PY_ENV ${CATKIN_DEVEL_PREFIX}/env.sh)
else()
  set(SHT_PY_ENV env PYTHONPATH=${SHT_PYTHON_PATH})
endif()
foreach(name test_python_api test_python_sequence)
  add_test(NAME ${name}
           COMMAND ${SHT_PY_ENV} /usr/bin/python3 -m pytest -p no:cacheprovider -q
                   ${CMAKE_CURRENT_SOURCE_DIR}/test/python/${name}.py
                   --junitxml=${CMAKE_BINARY_DIR}/test_results/python/${name}.xml)
  set_tests_properties(${name} PROPERTIES
    # No __pycache__ in the source tree.
    ENVIRONMENT "SHT_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR};SHT_TRACK_RUNNER=${SHT_PY_RUNNER};SHT_ROS=${SHT_BUILD_ROS};PYTHONDONTWRITEBYTECODE=1"
    TIMEOUT 900)
endforeach()
