// `oris synth --footage` end to end on the procedural rig at 960x540 and 480x270 (CI's short footage +
// calibration run):
// the footage as PNG sequences and FFV1 videos that FootageReader reads back identically, the truth a perfect
// tracker returns, the true lenses and registration, a calibration sequence that `oris calibrate` calibrates
// to the truth's focal lengths; byte-identical for any thread count; the flags' errors.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <tuple>

#include "oris/importer/core/input_error.h"
#include "oris/importer/footage/footage_image.h"
#include "oris/importer/footage/footage_reader.h"
#include "oris/importer/formats/calibration_board_io.h"
#include "oris/importer/formats/capture_io.h"
#include "oris/importer/formats/registration_io.h"
#include "oris/importer/formats/weights_csv_io.h"
#include "procedural_setup.h"
#include "procedural_shot.h"
#include "run_oris.h"

using namespace oris::importer;

namespace {

namespace fs = std::filesystem;
using oris::test::run_oris;
using oris::test::slurp;

constexpr int kFrames = 3, kFirst = 1001, kPoses = 30;

struct FootageInputs {
  fs::path dir, rig, weights, cameras, small_cameras;
};

// The procedural rig, frames 140..142 of the scripted performance (the mouth opening), and its default helmet
// at 960x540 (cameras) and 480x270 (small_cameras). Each test renders what it needs (ctest runs every test in
// a process of its own, so a shared render would be made once per test anyway).
const FootageInputs& inputs() {
  static const FootageInputs in = [] {
    FootageInputs s;
    s.dir = oris::test::fresh_temp_dir("synth_footage_cli");
    s.rig = oris::test::write_procedural_rig(s.dir);
    s.weights = s.dir / "w.csv";
    s.cameras = s.dir / "helmet.cameras.json";
    s.small_cameras = s.dir / "small.cameras.json";
    EXPECT_EQ(run_oris({"synth", "script", "--out", (s.dir / "script.csv").string()}).exit_code, 0);
    const WeightsTable t = read_weights_csv((s.dir / "script.csv").string());
    WeightsTable slice;
    slice.names = t.names;
    slice.values = t.values.middleRows(140, kFrames);
    for (int i = 0; i < kFrames; ++i) slice.frames.push_back(kFirst + i);
    write_weights_csv(slice, s.weights.string());
    for (const auto& [path, width, height] : {std::tuple{s.cameras, 960, 540}, std::tuple{s.small_cameras, 480, 270}}) {
      std::vector<Camera> cameras = oris::test::procedural_setup().cameras;
      for (Camera& c : cameras) {
        c.width = width;
        c.height = height;
      }
      write_cameras(cameras, path.string());
    }
    return s;
  }();
  return in;
}

oris::test::OrisRun synth(const fs::path& out, const fs::path& cameras, int poses, const std::string& threads,
                          std::vector<std::string> more = {}) {
  std::vector<std::string> args = {"synth", "--rig", inputs().rig.string(), "--weights", inputs().weights.string(), "--cameras",
                                   cameras.string(), "--out", out.string(), "--footage", "--calibration-poses",
                                   std::to_string(poses), "--threads", threads, "--quiet"};
  args.insert(args.end(), more.begin(), more.end());
  return run_oris(args);
}

std::string frame_file(const fs::path& out, const std::string& camera, int frame) {
  char name[32];
  std::snprintf(name, sizeof name, "frame.%05d.png", frame);
  return (out / "footage" / camera / name).string();
}

TEST(SynthFootageCli, WritesFootageVideosTruthAndACalibrationSequenceThatCalibrates) {
  struct {
    fs::path dir, out;
  } s{inputs().dir, inputs().dir / "shot"};
  // The spec's chessboard (the default ChArUco board is calibrated by CliCalibrate's goal test).
  const auto run = synth(s.out, inputs().cameras, kPoses, "2", {"--video", "--calibration-board", "chessboard"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const CamerasFile truth = read_cameras_file((s.out / "truth.cameras.json").string());
  ASSERT_EQ(truth.cameras.size(), 2u);
  EXPECT_EQ(truth.space, "rig");
  for (const Camera& c : truth.cameras) {
    ASSERT_TRUE(c.intrinsics && c.distortion && c.pose) << c.name;
    EXPECT_LT(c.distortion->k[0], -0.1) << c.name << ": the default wide HMC lens";
    for (int f = kFirst; f < kFirst + kFrames; ++f) {
      const cv::Mat image = read_footage_image(frame_file(s.out, c.name, f));
      EXPECT_EQ(image.cols, 960);
      EXPECT_EQ(image.rows, 540);
      EXPECT_EQ(image.type(), CV_8UC1);
      EXPECT_GT(cv::mean(image)[0], 10.0) << "the lit face fills part of the frame";
    }
    // The video holds the same frames, losslessly, capture frame k at first_frame + k.
    FootageReader video((s.out / "footage" / (c.name + ".mkv")).string(), {kFirst, false, 0, 0});
    ASSERT_TRUE(video.is_video());
    for (int f = kFirst; f < kFirst + kFrames; ++f) {
      const std::optional<cv::Mat> decoded = video.read(f);
      ASSERT_TRUE(decoded) << c.name << " frame " << f;
      EXPECT_EQ(cv::norm(footage_grey8(*decoded), read_footage_image(frame_file(s.out, c.name, f)), cv::NORM_INF), 0.0)
          << c.name << " frame " << f;
    }
    for (int p = 1; p <= kPoses; ++p) {
      char name[32];
      std::snprintf(name, sizeof name, "calib.%04d.png", p);
      EXPECT_TRUE(fs::exists(s.out / "calibration" / c.name / name)) << name;
    }
  }
  // The truth tracks: every visible marker, noise-free; the capture is the same dots with noise and dropouts.
  const Capture tracks = read_capture((s.out / "truth_tracks.json").string());
  const Capture capture = read_capture((s.out / "capture.json").string());
  ASSERT_EQ(tracks.frames.size(), size_t(kFrames));
  size_t seen = 0, noisy = 0;
  for (size_t f = 0; f < tracks.frames.size(); ++f)
    for (const auto& [camera, markers] : capture.frames[f].markers)
      for (const auto& [name, px] : markers) {
        ++noisy;
        const auto& perfect = tracks.frames[f].markers.at(camera);
        ASSERT_TRUE(perfect.count(name)) << "a marker the capture saw is in the truth tracks: " << name;
        EXPECT_LT((perfect.at(name) - px).norm(), 5 * 0.3 * std::sqrt(2.0)) << name;
        ++seen;
      }
  size_t perfect_count = 0;
  for (const CaptureFrame& f : tracks.frames)
    for (const auto& [camera, markers] : f.markers) perfect_count += markers.size();
  EXPECT_GE(perfect_count, noisy) << "no dropouts in the truth";
  EXPECT_GT(seen, 100u);
  // The capture's cameras are the truth's ideal pinholes.
  for (size_t c = 0; c < 2; ++c)
    EXPECT_LT((capture.cameras[c].projection - truth.cameras[c].projection).norm(), 1e-6 * truth.cameras[c].projection.norm());
  const Registration registration = read_registration((s.out / "truth.registration.json").string());
  EXPECT_NEAR(registration.scale, oris::test::procedural_setup().desc.unit_m / 0.001, 1e-9);

  // `oris calibrate` of its own calibration sequence (a chessboard) recovers the true lenses.
  EXPECT_EQ(read_calibration_board((s.out / "calibration/board.board.json").string()).type, BoardType::chessboard);
  const fs::path helmet = s.dir / "helmet.cameras.json";
  const auto calibrate = run_oris({"calibrate", "--board", (s.out / "calibration/board.board.json").string(), "--camera",
                             "hmc_left=" + (s.out / "calibration/hmc_left/calib.%04d.png").string(), "--camera",
                             "hmc_right=" + (s.out / "calibration/hmc_right/calib.%04d.png").string(), "--out",
                             helmet.string(), "--threads", "2", "--quiet"});
  ASSERT_EQ(calibrate.exit_code, 0) << calibrate.err;
  const CamerasFile calibrated = read_cameras_file(helmet.string());
  for (size_t c = 0; c < 2; ++c) {
    EXPECT_NEAR(calibrated.cameras[c].intrinsics->fx / truth.cameras[c].intrinsics->fx, 1.0, 0.005) << truth.cameras[c].name;
    EXPECT_NEAR(calibrated.cameras[c].distortion->k[0], truth.cameras[c].distortion->k[0], 0.03) << truth.cameras[c].name;
  }
}

TEST(SynthFootageCli, ByteIdenticalFootageForAnyThreadCount) {
  const fs::path one = inputs().dir / "one-thread", two = inputs().dir / "two-threads";
  const auto run_one = synth(one, inputs().small_cameras, 3, "1");
  ASSERT_EQ(run_one.exit_code, 0) << run_one.err;
  const auto run_two = synth(two, inputs().small_cameras, 3, "2");
  ASSERT_EQ(run_two.exit_code, 0) << run_two.err;
  for (const char* camera : {"hmc_left", "hmc_right"})
    for (int f = kFirst; f < kFirst + kFrames; ++f)
      EXPECT_EQ(slurp(frame_file(one, camera, f)), slurp(frame_file(two, camera, f))) << camera << " frame " << f;
  for (const char* file : {"truth_tracks.json", "capture.json", "truth.cameras.json", "calibration/hmc_right/calib.0003.png"})
    EXPECT_EQ(slurp(one / file), slurp(two / file)) << file;
}

TEST(SynthFootageCli, ColourOnRequestAndFlagErrors) {
  const FootageInputs& s = inputs();
  const fs::path rgb = s.dir / "rgb";
  const auto run = synth(rgb, s.small_cameras, 1, "2", {"--rgb"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(read_footage_image(frame_file(rgb, "hmc_left", kFirst)).type(), CV_8UC3);

  const fs::path bad = s.dir / "bad";
  const auto no_footage = run_oris({"synth", "--rig", s.rig.string(), "--weights", s.weights.string(), "--out", bad.string(), "--video"});
  EXPECT_EQ(no_footage.exit_code, 2);
  EXPECT_NE(no_footage.err.find("--video needs --footage"), std::string::npos) << no_footage.err;
  const auto blur = run_oris({"synth", "--rig", s.rig.string(), "--weights", s.weights.string(), "--out", bad.string(), "--footage",
                              "--motion-blur", "0"});
  EXPECT_EQ(blur.exit_code, 2);
  const auto lens = run_oris({"synth", "--rig", s.rig.string(), "--weights", s.weights.string(), "--out", bad.string(), "--footage",
                              "--lens", (s.dir / "missing.cameras.json").string()});
  EXPECT_EQ(lens.exit_code, 1);
  EXPECT_NE(lens.err.find("missing.cameras.json"), std::string::npos) << lens.err;
  EXPECT_FALSE(fs::exists(bad / "capture.json")) << "nothing written";
}

}  // namespace
