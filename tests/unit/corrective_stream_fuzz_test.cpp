// Replays the corrective stream fuzz body (tests/fuzz/fuzz_corrective_stream.h) without libFuzzer: the
// committed corpus (seeds and any past crasher), the built-in seeds, and a fixed set of mutations of them.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "../fuzz/fuzz_corrective_stream.h"

namespace oris {
namespace {

std::string check(const std::string& bytes) {
  return fuzz::check_corrective_stream(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
}

TEST(CorrectiveStreamFuzz, SeedsParseAndPassTheFuzzBody) {
  const std::vector<std::string> seeds = fuzz::seed_corrective_streams();
  ASSERT_GE(seeds.size(), 5u);
  for (size_t i = 0; i < seeds.size(); ++i) {
    CorrectiveStream stream;
    std::string error;
    EXPECT_TRUE(stream.parse(reinterpret_cast<const uint8_t*>(seeds[i].data()), seeds[i].size(), &error))
        << "seed " << i << ": " << error;
    EXPECT_EQ(check(seeds[i]), "") << "seed " << i;
  }
}

TEST(CorrectiveStreamFuzz, CommittedCorpusPassesTheFuzzBody) {
  const std::filesystem::path corpus = std::filesystem::path(ORIS_SOURCE_DIR) / "tests/fuzz/corpus/corrective_stream";
  ASSERT_TRUE(std::filesystem::is_directory(corpus)) << corpus;
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(corpus)) {
    if (!entry.is_regular_file()) continue;
    std::ifstream in(entry.path(), std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(check(bytes), "") << entry.path();
    ++files;
  }
  EXPECT_GT(files, 0);
}

// 20,000 deterministic mutations of the seeds, libFuzzer-style: overwrite, insert, erase bytes, truncate,
// splice two seeds, and set header words to edge values.
TEST(CorrectiveStreamFuzz, DeterministicMutationsPassTheFuzzBody) {
  const std::vector<std::string> seeds = fuzz::seed_corrective_streams();
  std::mt19937 rng(5);
  const uint32_t edge_words[] = {0, 1, 2, 3, 0x7F, 0x80, 0xFF, 1024, 1025, 1u << 24, (1u << 24) + 1, 0x7FFFFFFF,
                                 0xFFFFFFFF, 0x7F800000 /* inf */, 0x7FC00000 /* nan */, 0xFF800000 /* -inf */};
  int failures = 0;
  for (int trial = 0; trial < 20000 && failures < 5; ++trial) {
    std::string bytes = seeds[rng() % seeds.size()];
    const int edits = 1 + int(rng() % 4);
    for (int e = 0; e < edits; ++e) {
      const size_t at = bytes.empty() ? 0 : rng() % bytes.size();
      switch (rng() % 6) {
        case 0:
          if (!bytes.empty()) bytes[at] = char(rng() & 0xFF);
          break;
        case 1: bytes.insert(bytes.begin() + std::ptrdiff_t(at), char(rng() & 0xFF)); break;
        case 2:
          if (!bytes.empty()) bytes.erase(at, 1 + rng() % 8);
          break;
        case 3: bytes.resize(at); break;
        case 4: {
          const std::string& other = seeds[rng() % seeds.size()];
          bytes = bytes.substr(0, at) + other.substr(std::min(other.size(), at));
          break;
        }
        default: {
          const uint32_t word = edge_words[rng() % std::size(edge_words)];
          const size_t field = 4 * (rng() % 8);  // one of the header's eight words
          if (bytes.size() >= field + 4)
            for (int b = 0; b < 4; ++b) bytes[field + b] = char(uint8_t(word >> (8 * b)));
          break;
        }
      }
    }
    const std::string problem = check(bytes);
    if (!problem.empty()) {
      ++failures;
      ADD_FAILURE() << "mutation " << trial << ": " << problem;
    }
  }
}

}  // namespace
}  // namespace oris
