find_package(GTest REQUIRED)
include(GoogleTest)

# Where the shared data is: $ORIS_DATA_DIR at test time, else this default.
set(ORIS_TEST_ENV "ORIS_DEFAULT_DATA_DIR=${ORIS_DATA_DIR}" "ORIS_BUILD_DATA_DIR=${CMAKE_BINARY_DIR}/data"
    "ORIS_EXE=$<TARGET_FILE:oris>")
if(ORIS_SANITIZE)
  list(APPEND ORIS_TEST_ENV "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
endif()

# gtest_discover_tests (CMake 3.25) keeps only the first entry of a multi-entry PROPERTIES ENVIRONMENT
# (its cmake_parse_arguments drops escaped ';'), so discovered tests get theirs from `cmake -E env`,
# which it runs them (and the discovery) through as the target's CROSSCOMPILING_EMULATOR.
set(ORIS_TEST_LAUNCHER ${CMAKE_COMMAND} -E env ${ORIS_TEST_ENV})

# Unit tests: the embedded procedural rig and small inputs; no shared data needed.
file(GLOB ORIS_UNIT_TEST_SOURCES CONFIGURE_DEPENDS unit/*.cpp)
add_executable(oris_unit_tests ${ORIS_UNIT_TEST_SOURCES})
target_include_directories(oris_unit_tests PRIVATE support)
# oris_runtime_internal: the corrective stream's writer (runtime/src/corrective_stream_writer.h).
target_link_libraries(oris_unit_tests PRIVATE oris_cli_args oris_synth oris_importer oris_render oris_gltf oris_runtime_gltf
                      oris_runtime_internal nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main GTest::gmock
                      opencv_core opencv_calib3d opencv_imgcodecs opencv_imgproc opencv_videoio)
target_compile_definitions(oris_unit_tests PRIVATE ORIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_property(TARGET oris_unit_tests PROPERTY CROSSCOMPILING_EMULATOR ${ORIS_TEST_LAUNCHER})
gtest_discover_tests(oris_unit_tests DISCOVERY_TIMEOUT 60)

# Runtime tests: oris_runtime alone (what a game links, plus its private headers for the layout
# checks: oris_runtime_internal), built as C++17 like it; no data.
file(GLOB ORIS_RUNTIME_TEST_SOURCES CONFIGURE_DEPENDS runtime/*.cpp)
add_executable(oris_runtime_tests ${ORIS_RUNTIME_TEST_SOURCES})
target_link_libraries(oris_runtime_tests PRIVATE oris_runtime_internal GTest::gtest GTest::gtest_main)
set_target_properties(oris_runtime_tests PROPERTIES CXX_STANDARD 17)
gtest_discover_tests(oris_runtime_tests DISCOVERY_TIMEOUT 60)

# Data tests: ICT-FaceKit and facecap from ../shared/data. Skipped (and saying so) without the data,
# failed instead when ORIS_REQUIRE_DATA=1.
file(GLOB ORIS_DATA_TEST_SOURCES CONFIGURE_DEPENDS data/*.cpp)
if(ORIS_DATA_TEST_SOURCES)
  add_executable(oris_data_tests ${ORIS_DATA_TEST_SOURCES})
  target_include_directories(oris_data_tests PRIVATE support)
  target_link_libraries(oris_data_tests PRIVATE oris_synth oris_importer oris_render oris_gltf oris_runtime_gltf nlohmann_json::nlohmann_json
                        GTest::gtest GTest::gtest_main)
  target_compile_definitions(oris_data_tests PRIVATE ORIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_property(TARGET oris_data_tests PROPERTY CROSSCOMPILING_EMULATOR ${ORIS_TEST_LAUNCHER})
  # One fixture only (see above: a list would lose entries); ict_annotated needs ict_rig needs ict_unpacked.
  gtest_discover_tests(oris_data_tests PROPERTIES FIXTURES_REQUIRED ict_annotated
                       DISCOVERY_TIMEOUT 60)
endif()

# Command-line tests, one file per area: <area>.cmake registers, run_<name>.cmake beside it is a runner
# script (cmake -P) that a registration names.
file(GLOB ORIS_CLI_TEST_FILES CONFIGURE_DEPENDS cmake/*.cmake)
list(FILTER ORIS_CLI_TEST_FILES EXCLUDE REGEX "/run_[^/]*\\.cmake$")
foreach(f ${ORIS_CLI_TEST_FILES})
  include(${f})
endforeach()

# The render-farm tests: a real single-node Slurm cluster on loopback (tests/farm/farm.cmake).
include(farm/farm.cmake)

# libFuzzer targets (clang; docs/fuzzing.md). The unit tests replay their corpus without them.
option(ORIS_BUILD_FUZZERS "Build the libFuzzer targets (clang only)" OFF)
if(ORIS_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# Viewer tests (samples/viewer): screenshots against tests/golden/viewer, --bake, the save path, the
# GLFW window under Xvfb. Built when the viewer is.
if(TARGET oris-viewer)
  add_executable(oris_viewer_tests viewer/viewer_test.cpp)
  target_include_directories(oris_viewer_tests PRIVATE support)
  target_link_libraries(oris_viewer_tests PRIVATE oris_synth oris_importer oris_render oris_gltf oris_runtime_gltf GTest::gtest
                        GTest::gtest_main)
  target_compile_definitions(oris_viewer_tests PRIVATE ORIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(oris_viewer_tests oris-viewer oris-viewer-headless oris)
  set_property(TARGET oris_viewer_tests PROPERTY CROSSCOMPILING_EMULATOR ${ORIS_TEST_LAUNCHER}
               "ORIS_VIEWER_EXE=$<TARGET_FILE:oris-viewer>")
  gtest_discover_tests(oris_viewer_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)
endif()
