// Replays the importer readers' fuzz body (tests/fuzz/fuzz_importer_readers.h) without libFuzzer, for
// each reader: the built-in seeds (which must parse), the committed corpus (tests/fuzz/corpus/<reader>:
// seeds and anything a fuzzing run kept) and 2,000 deterministic mutations of the seeds.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "../fuzz/fuzz_importer_readers.h"
#include "byte_mutation.h"

using namespace oris::importer;

namespace oris {
namespace {

using fuzz::ImporterReader;

std::string check(ImporterReader reader, const std::string& bytes) {
  return fuzz::check_importer_reader(reader, reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
}

class ImporterReadersFuzz : public ::testing::TestWithParam<ImporterReader> {};

TEST_P(ImporterReadersFuzz, SeedsParseAndPassTheFuzzBody) {
  const std::vector<std::string> seeds = fuzz::importer_reader_seeds(GetParam());
  ASSERT_FALSE(seeds.empty());
  for (size_t i = 0; i < seeds.size(); ++i) {
    EXPECT_EQ(fuzz::parse_and_round_trip(GetParam(), seeds[i]), "") << "seed " << i;  // throws if it does not parse
    EXPECT_EQ(check(GetParam(), seeds[i]), "") << "seed " << i;
  }
}

TEST_P(ImporterReadersFuzz, CommittedCorpusPassesTheFuzzBody) {
  const std::filesystem::path corpus =
      std::filesystem::path(ORIS_SOURCE_DIR) / "tests/fuzz/corpus" / fuzz::importer_reader_name(GetParam());
  ASSERT_TRUE(std::filesystem::is_directory(corpus)) << corpus;
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(corpus)) {
    if (!entry.is_regular_file()) continue;
    std::ifstream in(entry.path(), std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(check(GetParam(), bytes), "") << entry.path();
    ++files;
  }
  EXPECT_GE(files, 1);
}

TEST_P(ImporterReadersFuzz, DeterministicMutationsPassTheFuzzBody) {
  const std::vector<std::string> seeds = fuzz::importer_reader_seeds(GetParam());
  std::mt19937 rng(11);
  int failures = 0, rejected = 0;
  for (int trial = 0; trial < 2000 && failures < 5; ++trial) {
    const std::string bytes = test::mutated_seed(seeds, rng);
    const std::string problem = check(GetParam(), bytes);
    if (!problem.empty()) {
      ++failures;
      ADD_FAILURE() << "mutation " << trial << ": " << problem;
    }
    try {
      fuzz::parse_and_round_trip(GetParam(), bytes);
    } catch (const InputError&) {
      ++rejected;
    }
  }
  EXPECT_GT(rejected, 1000) << "most random edits of a small file must be rejected";
}

INSTANTIATE_TEST_SUITE_P(Readers, ImporterReadersFuzz,
                         ::testing::Values(ImporterReader::kRigDescription, ImporterReader::kCapture,
                                           ImporterReader::kPointCache, ImporterReader::kOverrides,
                                           ImporterReader::kFootageImage, ImporterReader::kBoard,
                                           ImporterReader::kRegistration),
                         [](const ::testing::TestParamInfo<ImporterReader>& info) {
                           return std::string(fuzz::importer_reader_name(info.param));
                         });

}  // namespace
}  // namespace oris
