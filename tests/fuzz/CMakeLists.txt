# libFuzzer targets (clang only): oris_fuzz_corrective_stream, oris_fuzz_load_clip and the importer readers. The sources under test are compiled into the
# target with the fuzzer's coverage instrumentation (not linked from oris_runtime, which is uninstrumented).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "ORIS_BUILD_FUZZERS needs clang (CC=clang CXX=clang++), not ${CMAKE_CXX_COMPILER_ID}")
endif()
set(ORIS_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
add_executable(oris_fuzz_corrective_stream corrective_stream_fuzz.cpp ${PROJECT_SOURCE_DIR}/runtime/src/corrective_stream.cpp)
target_include_directories(oris_fuzz_corrective_stream PRIVATE ${PROJECT_SOURCE_DIR}/sdk/include ${PROJECT_SOURCE_DIR}/runtime/src)
target_compile_options(oris_fuzz_corrective_stream PRIVATE ${ORIS_FUZZ_FLAGS})
target_link_options(oris_fuzz_corrective_stream PRIVATE ${ORIS_FUZZ_FLAGS})

# oris_fuzz_load_clip: the clip loader (runtime/loader) with the glTF reader and the runtime core compiled in,
# instrumented (tinygltf itself is Debian's shared library, uninstrumented).
file(GLOB ORIS_FUZZ_LOAD_CLIP_SOURCES ${PROJECT_SOURCE_DIR}/runtime/src/*.cpp ${PROJECT_SOURCE_DIR}/runtime/gltf/src/*.cpp
     ${PROJECT_SOURCE_DIR}/runtime/loader/src/*.cpp)
add_executable(oris_fuzz_load_clip load_clip_fuzz.cpp ${ORIS_FUZZ_LOAD_CLIP_SOURCES})
target_include_directories(oris_fuzz_load_clip PRIVATE ${PROJECT_SOURCE_DIR}/sdk/include ${PROJECT_SOURCE_DIR}/runtime/src
                           ${PROJECT_SOURCE_DIR}/runtime/gltf/include ${PROJECT_SOURCE_DIR}/runtime/loader/include)
target_compile_definitions(oris_fuzz_load_clip PRIVATE ORIS_VERSION_STRING="${PROJECT_VERSION}")
target_link_libraries(oris_fuzz_load_clip PRIVATE TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json)
target_compile_options(oris_fuzz_load_clip PRIVATE ${ORIS_FUZZ_FLAGS})
target_link_options(oris_fuzz_load_clip PRIVATE ${ORIS_FUZZ_FLAGS})

# oris_fuzz_{rig_description,capture,point_cache,overrides,footage_image,board,registration}: the importer's file readers, compiled in with
# the instrumentation (oris_fuzz_importer_readers_lib: the readers and what they need, no solver).
set(ORIS_FUZZ_READER_SOURCES formats/src/capture_io.cpp formats/src/point_cache_io.cpp formats/src/rig_description_io.cpp
    formats/src/overrides_io.cpp core/src/json_fields.cpp core/src/atomic_file.cpp core/src/commit_group.cpp
    core/src/temp_file_registry.cpp core/src/camera_projection.cpp core/src/lens.cpp footage/src/image_header.cpp
    footage/src/footage_image.cpp formats/src/calibration_board_io.cpp formats/src/registration_io.cpp)
list(TRANSFORM ORIS_FUZZ_READER_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/importer/)
list(APPEND ORIS_FUZZ_READER_SOURCES ${PROJECT_SOURCE_DIR}/runtime/src/overrides.cpp)  # override_mode_name
add_library(oris_fuzz_importer_readers_lib STATIC ${ORIS_FUZZ_READER_SOURCES})
target_include_directories(oris_fuzz_importer_readers_lib PUBLIC ${PROJECT_SOURCE_DIR}/importer/core/include
                           ${PROJECT_SOURCE_DIR}/importer/formats/include ${PROJECT_SOURCE_DIR}/importer/footage/include
                           ${PROJECT_SOURCE_DIR}/sdk/include
                           ${PROJECT_SOURCE_DIR}/runtime/gltf/include PRIVATE ${PROJECT_SOURCE_DIR}/importer/formats/src)
# OpenCV's codecs (libpng, libjpeg) are Debian's shared libraries, uninstrumented.
target_link_libraries(oris_fuzz_importer_readers_lib PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json opencv_core
                      opencv_imgcodecs)
target_compile_options(oris_fuzz_importer_readers_lib PRIVATE -fsanitize=fuzzer-no-link,address,undefined
                       -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
set(ORIS_FUZZ_READER_NAMES rig_description capture point_cache overrides footage_image board registration)
foreach(index RANGE 6)
  list(GET ORIS_FUZZ_READER_NAMES ${index} name)
  add_executable(oris_fuzz_${name} importer_readers_fuzz.cpp)
  target_compile_definitions(oris_fuzz_${name} PRIVATE ORIS_FUZZ_READER=${index})
  target_link_libraries(oris_fuzz_${name} PRIVATE oris_fuzz_importer_readers_lib)
  target_compile_options(oris_fuzz_${name} PRIVATE ${ORIS_FUZZ_FLAGS})
  target_link_options(oris_fuzz_${name} PRIVATE ${ORIS_FUZZ_FLAGS})
endforeach()
