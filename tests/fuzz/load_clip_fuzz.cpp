// libFuzzer target for the clip loader (oris_runtime_gltf's load_clip_from_memory, ORIS_BUILD_FUZZERS=ON,
// clang): see docs/fuzzing.md. The body is fuzz_load_clip.h, which the unit tests also replay.
#include <cstdio>
#include <cstdlib>

#include "fuzz_load_clip.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string problem = oris::fuzz::check_load_clip(data, size);
  if (!problem.empty()) {
    std::fprintf(stderr, "load_clip fuzz: %s\n", problem.c_str());
    std::abort();
  }
  return 0;
}
