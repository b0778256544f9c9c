#include "oris/importer/core/error_summary.h"
#include "oris/importer/solve/vertex_error.h"

#include <gtest/gtest.h>

#include "oris/importer/core/input_error.h"

using namespace oris::importer;

namespace {

// Two frames of four points; solved = truth + a known offset per point, in metres.
oris::importer::PointCache make_cache(const std::vector<float>& offsets_m) {
  oris::importer::PointCache c;
  c.point_count = 4;
  c.sample_count = 2;
  c.start_frame = 1001.0f;
  c.positions.assign(2 * 4 * 3, 0.0f);
  for (int s = 0; s < 2; ++s)
    for (int p = 0; p < 4; ++p) c.sample(s)[p * 3 + 1] = offsets_m[static_cast<size_t>(s * 4 + p)];
  return c;
}

TEST(VertexError, MeanP99MaxAndWorstPlace) {
  const oris::importer::PointCache truth = make_cache({0, 0, 0, 0, 0, 0, 0, 0});
  // errors in mm: frame 1001: 1, 2, 3, 4; frame 1002: 0, 0, 0, 10 (vertex 3)
  const oris::importer::PointCache solved = make_cache({0.001f, 0.002f, 0.003f, 0.004f, 0, 0, 0, 0.010f});
  const auto report = oris::importer::measure_vertex_error(truth, solved, {{"all", {0, 1, 2, 3}}, {"left", {0, 1}}});
  ASSERT_EQ(report.frames, (std::vector<int>{1001, 1002}));
  ASSERT_EQ(report.regions.size(), 2u);
  const oris::importer::RegionError& all = report.regions[0];  // std::map order: "all" < "left"
  EXPECT_EQ(all.region, "all");
  EXPECT_NEAR(all.overall.mean_mm, 20.0 / 8.0, 1e-4);
  EXPECT_NEAR(all.overall.max_mm, 10.0, 1e-4);
  EXPECT_NEAR(all.overall.p99_mm, 10.0, 1e-4);  // nearest rank of 8 values at 0.99 is the largest
  EXPECT_EQ(all.worst_vertex, 3);
  EXPECT_EQ(all.worst_frame, 1002);
  EXPECT_NEAR(all.frames[0].mean_mm, 2.5, 1e-4);
  EXPECT_NEAR(all.frames[1].max_mm, 10.0, 1e-4);
  const oris::importer::RegionError& left = report.regions[1];
  EXPECT_NEAR(left.overall.max_mm, 2.0, 1e-4);
  EXPECT_EQ(left.worst_vertex, 1);
  EXPECT_EQ(left.worst_frame, 1001);
}

TEST(VertexError, PercentileIsNearestRank) {
  std::vector<double> v;
  for (int i = 1; i <= 200; ++i) v.push_back(201 - i);  // 200 .. 1, unsorted order
  EXPECT_DOUBLE_EQ(oris::importer::percentile_in_place(v, 0.99), 198.0);
  EXPECT_DOUBLE_EQ(oris::importer::percentile_in_place(v, 0.5), 100.0);
}

TEST(VertexError, MismatchedCachesNameTheFile) {
  oris::importer::PointCache a = make_cache({0, 0, 0, 0, 0, 0, 0, 0});
  oris::importer::PointCache b = a;
  b.sample_count = 1;
  b.positions.resize(12);
  try {
    oris::importer::measure_vertex_error(a, b, {{"all", {0}}}, "t.pc2", "s.pc2");
    FAIL();
  } catch (const oris::importer::InputError& e) {
    EXPECT_EQ(e.file(), "s.pc2");
    EXPECT_EQ(e.path(), "header.sample_count");
  }
  EXPECT_THROW(oris::importer::measure_vertex_error(a, a, {{"bad", {7}}}), oris::importer::InputError);
}

}  // namespace
