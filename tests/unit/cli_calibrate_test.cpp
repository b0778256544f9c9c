// `oris synth calibration` and `oris calibrate` end to end on reduced helmets (two cameras with
// oris's default HMC lenses, 14 cm apart): at 960x540 with the default ChArUco board the calibration goals
// against the truth (docs/calibration.md), every pixel's undistortion included; at 480x270 with a chessboard
// the bad inputs (a board file that does not match, images of another size,
// too few images), each exit 1 naming the file with nothing written.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "oris/importer/calibrate/calibration_error.h"
#include "oris/importer/core/atomic_file.h"
#include "oris/importer/core/camera_projection.h"
#include "oris/importer/core/input_error.h"
#include "oris/importer/footage/footage_image.h"
#include "oris/importer/formats/capture_io.h"
#include "oris/importer/formats/registration_io.h"
#include "oris/render/camera.h"
#include "oris/synth/helmet_cameras.h"
#include "run_oris.h"

using namespace oris::importer;

namespace {

namespace fs = std::filesystem;

// A helmet in millimetres: cameras at (+-70, -20, 0) aimed at (0, 10, 165), width x height, default lenses.
CamerasFile reduced_helmet(int width = 960, int height = 540) {
  CamerasFile file;
  file.unit_m = 0.001;
  file.space = "helmet";
  int index = 0;
  for (const auto& [name, side] : {std::pair<const char*, double>{"hmc_left", 1.0}, {"hmc_right", -1.0}}) {
    Camera c;
    c.name = name;
    c.width = width;
    c.height = height;
    const Eigen::Vector3d eye(70.0 * side, -20.0, 0.0);
    const Eigen::Matrix3d R = oris::render::look_at_rotation(eye, Eigen::Vector3d(0, 10, 165), Eigen::Vector3d::UnitY());
    Pose pose;
    pose.leftCols<3>() = R;
    pose.col(3) = -R * eye;
    c.pose = pose;
    c.projection = compose_projection(oris::synth::default_hmc_lens(index, c.width, c.height).intrinsics, pose);
    c = oris::synth::with_lens(c, oris::synth::default_hmc_lens(index++, c.width, c.height));
    file.cameras.push_back(c);
  }
  return file;
}

struct Sequence {
  fs::path dir, board, left, right, truth;
};

// `oris synth calibration` of reduced_helmet(width, height) with `poses` poses of `board` (charuco or
// chessboard), in a fresh folder.
Sequence render_sequence(const std::string& name, int width, int height, int poses, const std::string& board = "charuco") {
  Sequence q;
  q.dir = oris::test::fresh_temp_dir(name);
  write_cameras_file(reduced_helmet(width, height), (q.dir / "helmet.cameras.json").string());
  const auto run = oris::test::run_oris({"synth", "calibration", "--cameras", (q.dir / "helmet.cameras.json").string(), "--out",
                                         (q.dir / "seq").string(), "--calibration-poses", std::to_string(poses),
                                         "--calibration-board", board, "--threads", "2", "--quiet"});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  q.board = q.dir / "seq/calibration/board.board.json";
  q.left = q.dir / "seq/calibration/hmc_left/calib.%04d.png";
  q.right = q.dir / "seq/calibration/hmc_right/calib.%04d.png";
  q.truth = q.dir / "seq/truth.cameras.json";
  return q;
}

oris::test::OrisRun calibrate(const fs::path& board, const fs::path& left, const fs::path& right, const fs::path& out,
                              const std::vector<std::string>& more = {}) {
  std::vector<std::string> args = {"calibrate", "--board", board.string(), "--camera", "hmc_left=" + left.string(),
                                   "--camera", "hmc_right=" + right.string(), "--out", out.string(), "--threads", "2", "--quiet"};
  args.insert(args.end(), more.begin(), more.end());
  return oris::test::run_oris(args);
}

TEST(CliCalibrate, MeetsTheCalibrationGoalsOnTheSyntheticSequence) {
  const Sequence s = render_sequence("cli_calibrate", 960, 540, 60);
  const fs::path out = s.dir / "calibrated.cameras.json", report = s.dir / "report.json";
  const auto run = calibrate(s.board, s.left, s.right, out, {"--report", report.string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const CamerasFile calibrated = read_cameras_file(out.string());
  EXPECT_EQ(calibrated.space, "helmet");
  EXPECT_DOUBLE_EQ(calibrated.unit_m, 0.001);
  const nlohmann::json j = nlohmann::json::parse(read_file(report.string()));
  EXPECT_EQ(j["board"]["type"], "charuco");
  ASSERT_EQ(j["cameras"].size(), 2u);
  for (const auto& camera : j["cameras"]) {
    int partial = 0;  // views of part of the board: the ones that reach the image's corners
    for (const auto& image : camera["per_image"]) partial += image["use"] == "used" && image["corners"].get<int>() < 88;
    EXPECT_GE(partial, 5) << camera["name"];
    EXPECT_GE(camera["images_used"].get<int>(), 20) << camera["name"];
    EXPECT_LE(camera["rms_px"].get<double>(), 0.1) << camera["name"];
    RecordProperty("rms_px_" + camera["name"].get<std::string>(), message_number(camera["rms_px"].get<double>()));
  }
  const CamerasFile truth = read_cameras_file(s.truth.string());
  // The truth's registration takes each true camera centre to the calibrated one (helmet mm).
  const Registration registration = read_registration((s.dir / "seq/truth.registration.json").string());
  EXPECT_DOUBLE_EQ(registration.scale, 1.0);  // the test helmet is in mm already
  for (size_t c = 0; c < 2; ++c) {
    const Eigen::Vector3d calibrated_centre = camera_centre(calibrated.cameras[c].projection);
    const Eigen::Vector3d true_centre = registration.to_helmet(camera_centre(truth.cameras[c].projection));
    EXPECT_LT((calibrated_centre - true_centre).norm(), 0.2) << "camera " << c << ", mm";
  }
  const auto errors = measure_calibration_error(calibrated, out.string(), truth, s.truth.string());
  ASSERT_EQ(errors.size(), 2u);
  for (const CameraCalibrationError& e : errors) {
    EXPECT_LE(e.focal_x_rel, 0.002) << e.camera;
    EXPECT_LE(e.focal_y_rel, 0.002) << e.camera;
    EXPECT_LE(e.rotation_deg, 0.05) << e.camera;
    EXPECT_LE(std::abs(e.baseline_mm), 0.2) << e.camera;
    EXPECT_LE(e.undistortion_max_px, 0.2) << e.camera << ", worst at pixel " << e.worst_pixel_x << ", " << e.worst_pixel_y;
    RecordProperty("undistortion_max_px_" + e.camera, message_number(e.undistortion_max_px));
    RecordProperty("undistortion_p99_px_" + e.camera, message_number(e.undistortion_p99_px));
    RecordProperty("rotation_deg_" + e.camera, message_number(e.rotation_deg));
    RecordProperty("baseline_mm_" + e.camera, message_number(e.baseline_mm));
  }
  // The same images with a board file of another dictionary: no marker is read, so no board is found.
  const fs::path other = s.dir / "other.board.json";
  write_file_atomically(other.string(), R"({"format": "oris.board", "version": 1, "type": "charuco", "squares": [12, 9],
                                            "square_m": 0.014, "marker_m": 0.01, "dictionary": "DICT_5X5_100"})");
  const fs::path not_written = s.dir / "other.cameras.json";
  const auto mismatch = calibrate(other, s.left, s.right, not_written);
  EXPECT_EQ(mismatch.exit_code, 1) << mismatch.err;
  EXPECT_NE(mismatch.err.find("other.board.json (ChArUco, 11 x 8 inner corners)"), std::string::npos) << mismatch.err;
  EXPECT_NE(mismatch.err.find("found in 0 of 60"), std::string::npos) << mismatch.err;
  EXPECT_FALSE(fs::exists(not_written));
}

TEST(CliCalibrate, SameImagesForAnyThreadCount) {
  const fs::path dir = oris::test::fresh_temp_dir("cli_synth_calibration_threads");
  write_cameras_file(reduced_helmet(480, 270), (dir / "helmet.cameras.json").string());
  for (const char* threads : {"1", "2"}) {
    const auto run = oris::test::run_oris({"synth", "calibration", "--cameras", (dir / "helmet.cameras.json").string(), "--out",
                                           (dir / threads).string(), "--calibration-poses", "3", "--threads", threads, "--quiet"});
    ASSERT_EQ(run.exit_code, 0) << run.err;
  }
  for (const char* file : {"hmc_left/calib.0001.png", "hmc_right/calib.0003.png"})
    EXPECT_EQ(read_file((dir / "1/calibration" / file).string()), read_file((dir / "2/calibration" / file).string())) << file;
}

// calib.0001.png .. calib.<count>.png of `from` copied into `to` (made).
fs::path copy_images(const fs::path& from, const fs::path& to, int count) {
  fs::create_directories(to);
  for (int n = 1; n <= count; ++n) {
    char name[32];
    std::snprintf(name, sizeof name, "calib.%04d.png", n);
    fs::copy_file(from / name, to / name, fs::copy_options::overwrite_existing);
  }
  return to;
}

// None of these needs the board found, so a small, short sequence does. (A chessboard sequence that
// calibrates: SynthFootageCli.WritesFootage...)
TEST(CliCalibrate, BadInputsNameTheFileAndWriteNothing) {
  const Sequence s = render_sequence("cli_calibrate_bad", 480, 270, 12, "chessboard");
  const fs::path out = s.dir / "bad.cameras.json";
  {  // a board file with other counts: the board is found nowhere
    const fs::path board = s.dir / "other.board.json";
    write_file_atomically(board.string(),
                          R"({"format": "oris.board", "version": 1, "type": "chessboard", "inner_corners": [8, 5], "square_m": 0.01})");
    const auto run = calibrate(board, s.left, s.right, out);
    EXPECT_EQ(run.exit_code, 1) << run.err;
    EXPECT_NE(run.err.find("other.board.json"), std::string::npos) << run.err;
    EXPECT_NE(run.err.find("found in 0 of"), std::string::npos) << run.err;
  }
  {  // one image of another size
    const fs::path folder = copy_images(s.dir / "seq/calibration/hmc_right", s.dir / "resized", 12);
    write_file_atomically((folder / "calib.0007.png").string(), encode_footage_png(cv::Mat(135, 240, CV_8UC1, cv::Scalar(90))));
    const auto run = calibrate(s.board, folder / "calib.%04d.png", s.right, out);  // stops before any search
    EXPECT_EQ(run.exit_code, 1) << run.err;
    EXPECT_NE(run.err.find("calib.0007.png"), std::string::npos) << run.err;
    EXPECT_NE(run.err.find("480x270"), std::string::npos) << run.err;
  }
  {  // too few images
    const fs::path folder = copy_images(s.dir / "seq/calibration/hmc_left", s.dir / "few", 4);
    const auto run = calibrate(s.board, folder / "calib.%04d.png", s.right, out);
    EXPECT_EQ(run.exit_code, 1) << run.err;
    EXPECT_NE(run.err.find("few/calib.%04d.png"), std::string::npos) << run.err;
    EXPECT_NE(run.err.find("at least 10"), std::string::npos) << run.err;
  }
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
