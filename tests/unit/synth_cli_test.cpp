// `oris synth` end to end on the procedural rig, as a farm script calls it: the files, byte-identical
// for the same seed (and any thread count), exit codes and messages.
#include <gtest/gtest.h>

#include "oris/importer/formats/capture_io.h"
#include "oris/importer/formats/point_cache_io.h"
#include "oris/importer/formats/weights_csv_io.h"
#include "procedural_shot.h"
#include "run_oris.h"

using namespace oris::importer;

namespace {

namespace fs = std::filesystem;
using oris::test::run_oris;
using oris::test::slurp;

struct SynthInputs {
  fs::path dir, rig, weights;
};

// The procedural rig and a 6-frame slice of the scripted performance, through `oris` itself.
const SynthInputs& inputs() {
  static const SynthInputs in = [] {
    SynthInputs s;
    s.dir = oris::test::fresh_temp_dir("synth_cli");
    s.rig = oris::test::write_procedural_rig(s.dir);
    s.weights = s.dir / "w.csv";
    const auto script = run_oris({"synth", "script", "--out", (s.dir / "script.csv").string()});
    EXPECT_EQ(script.exit_code, 0) << script.err;
    // Frames 140..145 (the mouth opening wide) renumbered from 1001, plus a column no rig shape has.
    oris::importer::WeightsTable t = oris::importer::read_weights_csv((s.dir / "script.csv").string());
    oris::importer::WeightsTable slice;
    slice.names = t.names;
    slice.names.push_back("notAShape");
    slice.values = Eigen::MatrixXd::Zero(6, static_cast<Eigen::Index>(slice.names.size()));
    for (int i = 0; i < 6; ++i) {
      slice.frames.push_back(1001 + i);
      slice.values.row(i).head(t.values.cols()) = t.values.row(140 + i);
    }
    oris::importer::write_weights_csv(slice, s.weights.string());
    return s;
  }();
  return in;
}

oris::test::OrisRun synth(const fs::path& out, std::vector<std::string> extra = {}) {
  std::vector<std::string> args = {"synth", "--rig", inputs().rig.string(), "--weights", inputs().weights.string(),
                                   "--out", out.string()};
  args.insert(args.end(), extra.begin(), extra.end());
  return run_oris(args);
}

TEST(SynthCli, WritesTheCaptureAndTheTruthByteIdenticalForTheSameSeed) {
  const fs::path a = inputs().dir / "a", b = inputs().dir / "b", c = inputs().dir / "c";
  const auto ra = synth(a, {"--threads", "1", "--seed", "7"});
  ASSERT_EQ(ra.exit_code, 0) << ra.err;
  EXPECT_NE(ra.err.find("notAShape"), std::string::npos) << ra.err;  // unknown columns are reported
  EXPECT_NE(ra.out.find("6 frames"), std::string::npos) << ra.out;
  const auto rb = synth(b, {"--threads", "3", "--seed", "7", "--quiet"});
  ASSERT_EQ(rb.exit_code, 0) << rb.err;
  ASSERT_EQ(synth(c, {"--seed", "8", "--quiet"}).exit_code, 0);
  for (const char* file : {"capture.json", "truth.pc2", "truth_weights.csv", "cameras.json"}) {
    ASSERT_TRUE(fs::exists(a / file)) << file;
    EXPECT_EQ(slurp(a / file), slurp(b / file)) << file;
  }
  EXPECT_NE(slurp(a / "capture.json"), slurp(c / "capture.json"));
  EXPECT_EQ(slurp(a / "truth.pc2"), slurp(c / "truth.pc2"));  // the truth does not depend on the seed

  const oris::importer::Capture capture = oris::importer::read_capture((a / "capture.json").string());
  EXPECT_EQ(capture.first_frame, 1001);
  EXPECT_EQ(capture.frame_count, 6);
  EXPECT_EQ(capture.fps, 30.0);
  ASSERT_EQ(capture.frames.size(), 6u);
  ASSERT_EQ(capture.cameras.size(), 2u);
  for (const oris::importer::CaptureFrame& f : capture.frames) {
    EXPECT_EQ(f.markers.size(), 2u);
    EXPECT_GT(f.bundles.size(), 30u);
    EXPECT_GE(f.curves.size(), 4u);  // both lips in both cameras at least
  }
  const oris::importer::PointCache pc2 = oris::importer::read_point_cache((a / "truth.pc2").string());
  EXPECT_EQ(pc2.start_frame, 1001.0f);
  EXPECT_EQ(pc2.sample_count, 6);
  const oris::importer::WeightsTable truth = oris::importer::read_weights_csv((a / "truth_weights.csv").string());
  EXPECT_EQ(truth.frames.front(), 1001);
  EXPECT_EQ(truth.names.size(), 60u);  // every rig shape, by its rig name
  EXPECT_EQ(oris::importer::read_cameras((a / "cameras.json").string()).size(), 2u);
}

TEST(SynthCli, CamerasFileReplacesTheHelmetRig) {
  const fs::path a = inputs().dir / "a2", b = inputs().dir / "b2";
  ASSERT_EQ(synth(a, {"--quiet"}).exit_code, 0);
  ASSERT_EQ(synth(b, {"--quiet", "--cameras", (a / "cameras.json").string()}).exit_code, 0);
  EXPECT_EQ(slurp(a / "capture.json"), slurp(b / "capture.json"));
}

TEST(SynthCli, BadInputExits1NamingFileAndFieldBadUsageExits2) {
  const fs::path out = inputs().dir / "bad";
  const auto missing = run_oris({"synth", "--rig", inputs().rig.string(), "--weights", (inputs().dir / "nope.csv").string(),
                                 "--out", out.string()});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("nope.csv"), std::string::npos) << missing.err;
  const fs::path gap = inputs().dir / "gap.csv";
  {
    std::ofstream f(gap);
    f << "frame,jawOpen\n1,0.1\n3,0.2\n";
  }
  const auto gapped = run_oris({"synth", "--rig", inputs().rig.string(), "--weights", gap.string(), "--out", out.string()});
  EXPECT_EQ(gapped.exit_code, 1);
  EXPECT_NE(gapped.err.find("gap.csv"), std::string::npos) << gapped.err;
  EXPECT_NE(gapped.err.find("frame"), std::string::npos) << gapped.err;
  EXPECT_EQ(synth(out, {"--dropout", "2"}).exit_code, 2);
  EXPECT_EQ(synth(out, {"--noise-px", "-1"}).exit_code, 2);
  EXPECT_EQ(synth(out, {"--bogus"}).exit_code, 2);
  EXPECT_EQ(run_oris({"synth", "--weights", gap.string(), "--out", out.string()}).exit_code, 2);  // no --rig
  EXPECT_FALSE(fs::exists(out / "capture.json"));
  EXPECT_EQ(run_oris({"synth", "--help"}).exit_code, 0);
}

}  // namespace
