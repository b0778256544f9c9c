find_package(benchmark REQUIRED)
file(GLOB ORIS_BENCH_SOURCES CONFIGURE_DEPENDS *.cpp)
if(NOT ORIS_BENCH_SOURCES)
  return()
endif()
add_executable(oris_bench ${ORIS_BENCH_SOURCES})
# oris_runtime_internal: the runtime's private headers (the layout counters of runtime_bench.cpp).
target_link_libraries(oris_bench PRIVATE oris_synth oris_render oris_importer oris_gltf oris_runtime_internal
                      benchmark::benchmark_main)
# Draco (Debian libdraco-dev) for the corrective codec study (codec_study_bench.cpp); optional.
find_package(draco CONFIG QUIET)
if(TARGET draco::draco)
  target_link_libraries(oris_bench PRIVATE draco::draco)
  target_compile_definitions(oris_bench PRIVATE ORIS_BENCH_HAVE_DRACO=1)
endif()
