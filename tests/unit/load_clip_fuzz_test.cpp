// Replays the clip loader fuzz body (tests/fuzz/fuzz_load_clip.h) without libFuzzer: the committed corpus
// (seeds and any past crasher), the built-in seeds, and a fixed set of mutations of them.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "../fuzz/fuzz_load_clip.h"
#include "byte_mutation.h"

namespace oris {
namespace {

std::string check(const std::string& bytes) {
  return fuzz::check_load_clip(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
}

TEST(LoadClipFuzz, SeedsLoadAndPassTheFuzzBody) {
  const std::vector<std::string> seeds = fuzz::seed_clip_glbs();
  ASSERT_EQ(seeds.size(), 4u);
  for (size_t i = 0; i < seeds.size(); ++i) {
    EXPECT_NO_THROW(loader::load_clip_from_memory(seeds[i], "seed.glb")) << "seed " << i;
    EXPECT_EQ(check(seeds[i]), "") << "seed " << i;
  }
  EXPECT_EQ(loader::load_clip_from_memory(seeds[3], "seed.glb")->node_count(), 2u);  // actor and creature
}

TEST(LoadClipFuzz, CommittedCorpusPassesTheFuzzBody) {
  const std::filesystem::path corpus = std::filesystem::path(ORIS_SOURCE_DIR) / "tests/fuzz/corpus/load_clip";
  ASSERT_TRUE(std::filesystem::is_directory(corpus)) << corpus;
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(corpus)) {
    if (!entry.is_regular_file()) continue;
    std::ifstream in(entry.path(), std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(check(bytes), "") << entry.path();
    ++files;
  }
  EXPECT_GE(files, 3);
}

// 3,000 deterministic mutations of the seeds: overwrite, insert, erase bytes, truncate, splice two seeds.
TEST(LoadClipFuzz, DeterministicMutationsPassTheFuzzBody) {
  const std::vector<std::string> seeds = fuzz::seed_clip_glbs();
  std::mt19937 rng(7);
  int failures = 0;
  for (int trial = 0; trial < 3000 && failures < 5; ++trial) {
    const std::string bytes = test::mutated_seed(seeds, rng);
    const std::string problem = check(bytes);
    if (!problem.empty()) {
      ++failures;
      ADD_FAILURE() << "mutation " << trial << ": " << problem;
    }
  }
}

}  // namespace
}  // namespace oris
