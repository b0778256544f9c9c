// libFuzzer targets for the importer's readers (ORIS_BUILD_FUZZERS=ON, clang; docs/fuzzing.md): built
// once per reader with ORIS_FUZZ_READER = 0 rig description, 1 capture, 2 PC2, 3 overrides, 4 footage
// images, 5 calibration board, 6 registration. The body is
// fuzz_importer_readers.h, which the unit tests also replay.
#include <cstdio>
#include <cstdlib>

#include "fuzz_importer_readers.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  constexpr auto reader = static_cast<oris::fuzz::ImporterReader>(ORIS_FUZZ_READER);
  const std::string problem = oris::fuzz::check_importer_reader(reader, data, size);
  if (!problem.empty()) {
    std::fprintf(stderr, "%s fuzz: %s\n", oris::fuzz::importer_reader_name(reader), problem.c_str());
    std::abort();
  }
  return 0;
}
