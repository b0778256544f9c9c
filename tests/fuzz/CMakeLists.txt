# libFuzzer targets (clang only): oris_fuzz_corrective_stream. The sources under test are compiled into the
# target with the fuzzer's coverage instrumentation (not linked from oris_runtime, which is uninstrumented).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "ORIS_BUILD_FUZZERS needs clang (CC=clang CXX=clang++), not ${CMAKE_CXX_COMPILER_ID}")
endif()
set(ORIS_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
add_executable(oris_fuzz_corrective_stream corrective_stream_fuzz.cpp ${PROJECT_SOURCE_DIR}/runtime/src/corrective_stream.cpp)
target_include_directories(oris_fuzz_corrective_stream PRIVATE ${PROJECT_SOURCE_DIR}/sdk/include)
target_compile_options(oris_fuzz_corrective_stream PRIVATE ${ORIS_FUZZ_FLAGS})
target_link_options(oris_fuzz_corrective_stream PRIVATE ${ORIS_FUZZ_FLAGS})
