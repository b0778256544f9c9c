// libFuzzer target for the exact corrective stream's parser and decoder (ORIS_BUILD_FUZZERS=ON, clang):
// see docs/fuzzing.md. The body is fuzz_corrective_stream.h, which the unit tests also replay.
#include <cstdio>
#include <cstdlib>

#include "fuzz_corrective_stream.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string problem = oris::fuzz::check_corrective_stream(data, size);
  if (!problem.empty()) {
    std::fprintf(stderr, "corrective stream fuzz: %s\n", problem.c_str());
    std::abort();
  }
  return 0;
}
