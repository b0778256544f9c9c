# libFuzzer targets (clang only): oris_fuzz_corrective_stream, oris_fuzz_load_clip. The sources under test are compiled into the
# target with the fuzzer's coverage instrumentation (not linked from oris_runtime, which is uninstrumented).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "ORIS_BUILD_FUZZERS needs clang (CC=clang CXX=clang++), not ${CMAKE_CXX_COMPILER_ID}")
endif()
set(ORIS_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
add_executable(oris_fuzz_corrective_stream corrective_stream_fuzz.cpp ${PROJECT_SOURCE_DIR}/runtime/src/corrective_stream.cpp)
target_include_directories(oris_fuzz_corrective_stream PRIVATE ${PROJECT_SOURCE_DIR}/sdk/include)
target_compile_options(oris_fuzz_corrective_stream PRIVATE ${ORIS_FUZZ_FLAGS})
target_link_options(oris_fuzz_corrective_stream PRIVATE ${ORIS_FUZZ_FLAGS})

# oris_fuzz_load_clip: the clip loader (runtime/loader) with the glTF reader and the runtime core compiled in,
# instrumented (tinygltf itself is Debian's shared library, uninstrumented).
file(GLOB ORIS_FUZZ_LOAD_CLIP_SOURCES ${PROJECT_SOURCE_DIR}/runtime/src/*.cpp ${PROJECT_SOURCE_DIR}/runtime/gltf/src/*.cpp
     ${PROJECT_SOURCE_DIR}/runtime/loader/src/*.cpp)
add_executable(oris_fuzz_load_clip load_clip_fuzz.cpp ${ORIS_FUZZ_LOAD_CLIP_SOURCES})
target_include_directories(oris_fuzz_load_clip PRIVATE ${PROJECT_SOURCE_DIR}/sdk/include
                           ${PROJECT_SOURCE_DIR}/runtime/gltf/include ${PROJECT_SOURCE_DIR}/runtime/loader/include)
target_compile_definitions(oris_fuzz_load_clip PRIVATE ORIS_VERSION_STRING="${PROJECT_VERSION}")
target_link_libraries(oris_fuzz_load_clip PRIVATE TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json)
target_compile_options(oris_fuzz_load_clip PRIVATE ${ORIS_FUZZ_FLAGS})
target_link_options(oris_fuzz_load_clip PRIVATE ${ORIS_FUZZ_FLAGS})
