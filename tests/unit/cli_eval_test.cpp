// `oris eval` end to end, as QA scripts call it: metrics JSON, the plot, exit codes and messages.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "oris/importer/formats/point_cache_io.h"
#include "oris/importer/formats/rig_description_io.h"
#include "oris/render/png.h"
#include "run_oris.h"

using namespace oris::importer;

namespace {

namespace fs = std::filesystem;

// Three points; truth at the origin; solved moves point 2 by `offset_m` metres along x on frame 1.
oris::importer::PointCache cache(double offset_m) {
  oris::importer::PointCache c;
  c.point_count = 3;
  c.sample_count = 2;
  c.start_frame = 1001;
  c.positions.assign(18, 0.0f);
  c.sample(1)[2 * 3] = static_cast<float>(offset_m);
  return c;
}

struct EvalFiles {
  fs::path dir, rig, truth, solved;
};

EvalFiles write_inputs(const std::string& name, int solved_points = 3) {
  EvalFiles f;
  f.dir = oris::test::fresh_temp_dir(name);
  f.rig = f.dir / "r.rig.json";
  f.truth = f.dir / "truth.pc2";
  f.solved = f.dir / "solved.pc2";
  oris::importer::RigDescription desc;
  desc.mesh = "r.glb";
  desc.regions = {{"face", {0, 1, 2}}, {"mouth", {2}}, {"eyes", {0}}};
  oris::importer::write_rig_description(desc, f.rig.string());
  oris::importer::write_point_cache(cache(0.0), f.truth.string());
  oris::importer::PointCache solved = cache(0.004);  // 4 mm
  if (solved_points != 3) {
    solved.point_count = solved_points;
    solved.positions.assign(static_cast<size_t>(solved_points) * 3 * 2, 0.0f);
  }
  oris::importer::write_point_cache(solved, f.solved.string());
  return f;
}

TEST(CliEval, WritesMetricsByRegionAndAPlot) {
  const EvalFiles f = write_inputs("eval_ok");
  const auto metrics = f.dir / "m.json", plot = f.dir / "err.png";
  const auto run = oris::test::run_oris({"eval", "--rig", f.rig.string(), "--truth", f.truth.string(), "--solved",
                                         f.solved.string(), "--out", metrics.string(), "--plot", plot.string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(oris::test::slurp(metrics));
  EXPECT_EQ(j["format"], "oris.metrics");
  EXPECT_NEAR(j["regions"]["mouth"]["max_mm"].get<double>(), 4.0, 1e-3);
  EXPECT_NEAR(j["regions"]["mouth"]["mean_mm"].get<double>(), 2.0, 1e-3);  // 0 mm then 4 mm
  EXPECT_EQ(j["regions"]["mouth"]["worst_frame"], 1002);
  EXPECT_EQ(j["regions"]["face"]["worst_vertex"], 2);
  EXPECT_NEAR(j["regions"]["eyes"]["max_mm"].get<double>(), 0.0, 1e-9);
  ASSERT_EQ(j["frames"].size(), 2u);
  EXPECT_NEAR(j["frames"][1]["face"]["mean_mm"].get<double>(), 4.0 / 3.0, 1e-3);
  const oris::render::RgbaImage image = oris::render::read_png(plot.string());
  EXPECT_EQ(image.width, 1400);
  EXPECT_EQ(image.height, 560);
  EXPECT_NE(run.out.find("mouth"), std::string::npos);
  fs::remove_all(f.dir);
}

TEST(CliEval, MismatchedCachesExitOneNamingTheFileAndWriteNothing) {
  const EvalFiles f = write_inputs("eval_bad", 2);
  const auto metrics = f.dir / "m.json";
  const auto run = oris::test::run_oris({"eval", "--rig", f.rig.string(), "--truth", f.truth.string(), "--solved",
                                         f.solved.string(), "--out", metrics.string()});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find(f.solved.string()), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("point_count"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(metrics));
  fs::remove_all(f.dir);
}

TEST(CliEval, BadUsageExitsTwo) {
  EXPECT_EQ(oris::test::run_oris({"eval", "--rig", "x.json"}).exit_code, 2);
  EXPECT_EQ(oris::test::run_oris({"eval", "--bogus"}).exit_code, 2);
  const auto help = oris::test::run_oris({"eval", "--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--plot ERR.png"), std::string::npos);
}

}  // namespace
