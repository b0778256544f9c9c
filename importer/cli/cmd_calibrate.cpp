// `oris calibrate --board B.board.json --camera NAME=FOOTAGE ... --out HELMET.cameras.json
// [--report R.json] [--qa DIR]`: each camera's intrinsics and lens distortion, and the cameras' poses
// relative to the first, from images of a chessboard or a ChArUco board (OpenCV; helmet_calibration.h). FOOTAGE is a frame
// pattern (calib.%04d.png) or a video; the same frame number is the same instant on every camera.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <thread>

#include "arg_parser.h"
#include "calibration_report.h"
#include "command_files.h"
#include "commands.h"
#include "oris/importer/calibrate/board_corners.h"
#include "oris/importer/calibrate/helmet_calibration.h"
#include "oris/importer/core/atomic_file.h"
#include "oris/importer/core/input_error.h"
#include "oris/importer/core/json_fields.h"
#include "oris/importer/core/parallel_for.h"
#include "oris/importer/core/progress.h"
#include "oris/importer/footage/footage_image.h"
#include "oris/importer/footage/footage_reader.h"
#include "oris/importer/footage/image_header.h"
#include "oris/importer/formats/calibration_board_io.h"
#include "oris/importer/formats/capture_io.h"

using namespace oris::importer;

namespace oris::cli {

namespace fs = std::filesystem;

namespace {

// Every image of a camera the size of its first.
void check_sizes(const CameraBoardImages& images, const std::vector<cv::Size>& sizes) {
  for (size_t i = 1; i < sizes.size(); ++i)
    if (sizes[i] != sizes[0])
      throw InputError(images.images[i].file, "image size",
                       "expected " + std::to_string(sizes[0].width) + "x" + std::to_string(sizes[0].height) +
                           " pixels like the camera's other images (" + images.images[0].file + "), got " +
                           std::to_string(sizes[i].width) + "x" + std::to_string(sizes[i].height));
}

// Finds the board in every image of one camera's footage (a sequence in parallel, a video in order).
CameraBoardImages find_boards(const FootageSource& source, const CalibrationBoard& board, int first_frame, int threads) {
  CameraBoardImages out;
  out.camera = source.camera;
  out.footage = source.path;
  FootageReader::Options options;
  options.first_frame = first_frame;
  const std::optional<FramePattern> pattern = FramePattern::parse(source.path);
  std::vector<cv::Size> sizes;
  if (pattern) {
    const std::vector<int> frames = pattern->frames_on_disk();
    if (frames.empty())
      throw InputError(source.path, "camera " + source.camera, "expected board images; no file matches this pattern");
    // Every header first, so that a damaged file or one of another size stops the run before the search.
    for (int frame : frames) {
      const std::string file = pattern->file(frame);
      const ImageHeader header = read_image_header(read_file(file), file);
      sizes.emplace_back(header.width, header.height);
      out.images.push_back({frame, file, std::nullopt});
    }
    check_sizes(out, sizes);
    parallel_for(static_cast<int>(frames.size()), threads, [&](int i) {
      const std::string file = pattern->file(frames[size_t(i)]);
      const cv::Mat image = read_footage_image(file);
      if (image.size() != sizes[size_t(i)])
        throw InputError(file, "image size", "expected the size its header gave a moment ago (the file changed while read)");
      out.images[size_t(i)].corners = find_board_corners(footage_grey8(image), board);
    });
  } else {
    FootageReader reader(source.path, options);
    FootageFrame frame;
    while (reader.next(frame)) {
      out.images.push_back({frame.number, reader.frame_source(frame.number), find_board_corners(footage_grey8(frame.image), board)});
      sizes.push_back(frame.image.size());
    }
    if (out.images.empty()) throw InputError(source.path, "camera " + source.camera, "expected board images; the video has no frame");
  }
  check_sizes(out, sizes);
  out.width = sizes[0].width;
  out.height = sizes[0].height;
  return out;
}

// The QA picture of one image: found corners (OpenCV's colours for a whole chessboard, green crosses for
// a ChArUco board's) and the calibrated lens's reprojection of them (red circles), with the image's use and RMS.
cv::Mat qa_picture(const cv::Mat& image, const BoardImage& found, const CalibratedImage& result, const CalibrationBoard& board) {
  cv::Mat picture;
  cv::cvtColor(footage_grey8(image), picture, cv::COLOR_GRAY2BGR);
  std::string label = found.file + ": ";
  if (found.corners) {
    std::vector<cv::Point2f> corners;
    for (const Eigen::Vector2d& p : found.corners->pixels) corners.emplace_back(float(p.x() - 0.5), float(p.y() - 0.5));
    if (board.type == BoardType::chessboard) {
      cv::drawChessboardCorners(picture, cv::Size(board.columns, board.rows), corners, true);
    } else {
      for (const cv::Point2f& p : corners) cv::drawMarker(picture, p, cv::Scalar(0, 255, 0), cv::MARKER_CROSS, 9, 1, cv::LINE_AA);
    }
    for (const Eigen::Vector2d& p : result.reprojected)
      cv::circle(picture, cv::Point2f(float(p.x() - 0.5), float(p.y() - 0.5)), 6, cv::Scalar(0, 0, 255), 1, cv::LINE_AA);
    char text[96];
    std::snprintf(text, sizeof text, "%s, %zu corners, RMS %.3f px", result.use == BoardImageUse::kUsed ? "used" : "rejected",
                  corners.size(), result.rms_px);
    label += text;
  } else {
    label += "board not found";
  }
  cv::putText(picture, label, cv::Point(16, 36), cv::FONT_HERSHEY_SIMPLEX, 0.8, cv::Scalar(0, 255, 255), 2, cv::LINE_AA);
  return picture;
}

}  // namespace

int run_calibrate(int argc, char** argv) {
  ArgParser args("oris calibrate",
                 "Each camera's intrinsics and lens distortion, and the cameras' poses relative to the first, from images "
                 "of a chessboard or a ChArUco board (OpenCV). Writes a helmet cameras file (space \"helmet\", millimetres).");
  args.option("board", "B.board.json", "the calibration board (spec/formats.md)", true);
  args.repeated_option("camera", "NAME=FOOTAGE",
                       "a camera's board images: a frame pattern (calib.%04d.png) or a video; the first is the helmet's origin",
                       1);
  args.option("out", "HELMET.cameras.json", "the calibrated helmet to write", true);
  args.option("report", "R.json", "per camera and image: use, reprojection RMS; the lens; the stereo fit");
  args.option("qa", "DIR", "pictures of the found corners and the calibrated reprojection, DIR/<camera>/");
  args.option("first-frame", "F", "a video's first frame number", false, "1");
  args.option("threads", "N", "images searched in parallel", false,
              std::to_string(std::max(1u, std::min(8u, std::thread::hardware_concurrency()))));
  args.flag("quiet", "no progress and no summary");
  if (!args.parse(argc, argv)) return 0;
  const long threads = args.get_int("threads");
  if (threads < 1 || threads > 256) throw UsageError("oris calibrate: --threads must be in 1..256");
  const int first_frame = static_cast<int>(args.get_int("first-frame"));
  const bool quiet = args.has("quiet");
  const auto start = std::chrono::steady_clock::now();

  std::vector<FootageSource> sources;
  for (const std::string& arg : args.list("camera")) {
    sources.push_back(parse_footage_source(arg, "--camera"));
    for (size_t i = 0; i + 1 < sources.size(); ++i)
      if (sources[i].camera == sources.back().camera)
        throw UsageError("oris calibrate: camera \"" + sources.back().camera + "\" is named twice by --camera");
  }
  const std::string board_path = args.get("board"), out = args.get("out");
  CommandFiles files("oris calibrate");
  files.input("--board", board_path);
  for (const FootageSource& s : sources)
    if (!FramePattern::parse(s.path)) files.input("--camera " + s.camera, s.path);
  files.output("--out", out);
  if (args.has("report")) files.output("--report", args.get("report"));
  files.check();
  const CalibrationBoard board = read_calibration_board(board_path);

  std::vector<CameraBoardImages> found;
  {
    Progress progress("calibrate: finding the board", static_cast<int>(sources.size()), quiet);
    for (const FootageSource& s : sources) {
      found.push_back(find_boards(s, board, first_frame, static_cast<int>(threads)));
      progress.advance(1);
    }
  }
  const HelmetCalibration calibration = calibrate_helmet(found, board, board_path);

  if (args.has("qa")) {
    const fs::path qa = args.get("qa");
    for (size_t c = 0; c < found.size(); ++c) {
      files.output_folder("--qa", (qa / found[c].camera).string());
      for (const BoardImage& image : found[c].images)
        files.output("--qa", (qa / found[c].camera / ("calib." + std::to_string(image.frame) + ".png")).string());
    }
    files.check();
    for (size_t c = 0; c < found.size(); ++c) {
      FootageReader reader(sources[c].path, FootageReader::Options{first_frame, false, 0, 0});
      for (size_t i = 0; i < found[c].images.size(); ++i) {
        const BoardImage& image = found[c].images[i];
        const cv::Mat picture = qa_picture(*reader.read(image.frame), image, calibration.cameras[c].images[i], board);
        write_file_atomically((qa / found[c].camera / ("calib." + std::to_string(image.frame) + ".png")).string(),
                              encode_footage_png(picture));
      }
    }
  }
  write_cameras_file(calibration.cameras_file(), out);
  if (args.has("report"))
    write_file_atomically(args.get("report"), json::format_json(calibration_report_json(calibration, found, board, board_path)));
  files.commit();
  if (!quiet) {
    print_calibration_summary(calibration, out);
    std::printf("  %.2f s\n", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  return 0;
}

}  // namespace oris::cli
