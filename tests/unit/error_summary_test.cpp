// The one definition of count, mean, RMS, p99 (nearest rank) and max.
#include "oris/importer/core/error_summary.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace oris::importer;

namespace {

TEST(ErrorSummary, FiguresOfASmallSet) {
  std::vector<double> e{4.0, 1.0, 3.0, 2.0};
  const oris::importer::ErrorSummary s = oris::importer::summarize_errors(e);
  EXPECT_EQ(s.count, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.rms, std::sqrt(30.0 / 4.0));
  EXPECT_DOUBLE_EQ(s.max, 4.0);
  EXPECT_DOUBLE_EQ(s.p99, 4.0);  // rank ceil(3.96) = 4 of 4
}

TEST(ErrorSummary, P99IsTheNearestRank) {
  EXPECT_EQ(oris::importer::nearest_rank_index(1, 0.99), 0u);
  EXPECT_EQ(oris::importer::nearest_rank_index(100, 0.99), 98u);   // the 99th value
  EXPECT_EQ(oris::importer::nearest_rank_index(1000, 0.99), 989u);  // the 990th
  EXPECT_EQ(oris::importer::nearest_rank_index(150, 0.99), 148u);   // ceil(148.5) = 149th
  std::vector<double> v;
  for (int i = 150; i >= 1; --i) v.push_back(i);
  EXPECT_DOUBLE_EQ(oris::importer::percentile_in_place(v, 0.99), 149.0);
  EXPECT_DOUBLE_EQ(oris::importer::percentile_in_place(v, 0.5), 75.0);
}

TEST(ErrorSummary, EmptySetIsAllZeros) {
  std::vector<double> none;
  const oris::importer::ErrorSummary s = oris::importer::summarize_errors(none);
  EXPECT_EQ(s.count, 0u);
  EXPECT_EQ(s.mean, 0.0);
  EXPECT_EQ(s.rms, 0.0);
  EXPECT_EQ(s.p99, 0.0);
  EXPECT_EQ(s.max, 0.0);
}

}  // namespace
