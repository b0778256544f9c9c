// `oris synth --rig R.rig.json --weights W.csv --out DIR [--noise-px S] [--dropout P] [--seed N]
// [--cameras FILE.json]`: renders a ground-truth performance through helmet cameras into
// DIR/capture.json, DIR/truth.pc2 and DIR/truth_weights.csv (and DIR/cameras.json, the helmet rig used).
// With `--footage [--lens default|none|FILE] [--video] [--rgb] [--motion-blur N] [--calibration-poses N]
// [--calibration-board charuco|chessboard]` also
// what the helmet cameras film (DIR/footage, footage_output.h), the truth a perfect tracker returns
// (DIR/truth_tracks.json), the true lenses and registration, and the helmet's calibration sequence.
//
// `oris synth script --out W.csv [--frames N] [--first-frame F]` writes the scripted demo performance
// (synth_script.h) as a weights CSV.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <thread>

#include "arg_parser.h"
#include "command_files.h"
#include "footage_output.h"
#include "commands.h"
#include "oris/importer/formats/capture_io.h"
#include "oris/importer/core/input_error.h"
#include "oris/importer/formats/point_cache_io.h"
#include "oris/importer/core/progress.h"
#include "oris/importer/formats/load_rig.h"
#include "oris/importer/formats/rig_description_io.h"
#include "oris/importer/formats/weight_columns.h"
#include "oris/importer/formats/weights_csv_io.h"
#include "oris/importer/core/atomic_file.h"
#include "oris/importer/core/camera_projection.h"
#include "oris/importer/core/parallel_for.h"
#include "oris/importer/footage/footage_image.h"
#include "oris/importer/formats/calibration_board_io.h"
#include "oris/importer/formats/registration_io.h"
#include "oris/synth/calibration_sequence.h"
#include "oris/synth/helmet_cameras.h"
#include "oris/synth/helmet_footage.h"
#include "oris/synth/synth_script.h"
#include "oris/synth/synthesize.h"

using namespace oris::importer;

namespace oris::cli {

namespace fs = std::filesystem;

namespace {

struct CalibrationSequenceFiles {
  int poses = 0;
  std::string folder;  // DIR/calibration
};

// The board of --calibration-board: oris's ChArUco board (the default) or its 9 x 6 chessboard of 10 mm squares.
CalibrationBoard calibration_board(const std::string& value, const char* command) {
  if (value == "charuco") return CalibrationBoard::default_charuco();
  if (value == "chessboard") return CalibrationBoard{};
  throw UsageError(std::string(command) + ": --calibration-board must be charuco or chessboard, got \"" + value + "\"");
}

// Renders and writes DIR/calibration (board file, one PNG per pose and camera) for `helmet` (cameras with
// lenses, unit_m set): the images in parallel, written in order, through `files` (committed by the caller).
CalibrationSequenceFiles write_calibration_sequence(CommandFiles& files, const CamerasFile& helmet, const fs::path& out,
                                                    const CalibrationBoard& board, int poses, std::uint64_t seed, int threads,
                                                    bool quiet) {
  const fs::path folder = out / "calibration";
  const double unit_per_m = 1.0 / helmet.unit_m;
  files.output_folder("--out", folder.string());
  files.output("--out", (folder / "board.board.json").string());
  const int ncam = static_cast<int>(helmet.cameras.size());
  auto image_path = [&](int pose, int camera) {
    char name[32];
    std::snprintf(name, sizeof name, "calib.%04d.png", pose + 1);
    return (folder / helmet.cameras[size_t(camera)].name / name).string();
  };
  for (int c = 0; c < ncam; ++c) {
    files.output_folder("--out", (folder / helmet.cameras[size_t(c)].name).string());
    for (int p = 0; p < poses; ++p) files.output("--out", image_path(p, c));
  }
  files.check();
  write_calibration_board(board, (folder / "board.board.json").string());
  const std::vector<synth::BoardPose> board_poses = synth::calibration_board_poses(helmet.cameras, board, unit_per_m, poses, seed);
  std::vector<synth::SensorRays> rays;
  Eigen::Vector3d light = Eigen::Vector3d::Zero();
  for (const Camera& c : helmet.cameras) {
    rays.emplace_back(c);
    light += camera_centre(c.projection) / ncam;
  }
  const synth::SensorModel sensor;
  Progress progress("synth calibration", static_cast<long>(poses) * ncam, quiet);
  constexpr int kBatch = 16;  // images encoded in parallel, then written in order
  const int total = poses * ncam;
  for (int first = 0; first < total; first += kBatch) {
    const int n = std::min(kBatch, total - first);
    std::vector<std::string> png(static_cast<size_t>(n));
    parallel_for(n, threads, [&](int k) {
      const int job = first + k, pose = job / ncam, camera = job % ncam;
      synth::SynthRandom random = synth::SynthRandom::for_stream(seed, pose, camera, synth::RandomStream::sensor_noise);
      png[size_t(k)] = encode_footage_png(
          synth::render_board_image(rays[size_t(camera)], board, unit_per_m, board_poses[size_t(pose)], light, sensor, random));
    });
    for (int k = 0; k < n; ++k) write_file_atomically(image_path((first + k) / ncam, (first + k) % ncam), png[size_t(k)]);
    progress.advance(n);
  }
  return {poses, folder.string()};
}

int run_synth_script(int argc, char** argv) {
  ArgParser args("oris synth script",
                 "Writes the scripted demo performance (blinks, smiles, speech, wide open, pressed lips, lip rolls) as "
                 "a weights CSV with ARKit columns.");
  args.option("out", "W.csv", "the weights CSV to write", true);
  args.option("frames", "N", "how many frames (the 240-frame script repeats)", false, "240");
  args.option("first-frame", "F", "the first frame number", false, "1");
  if (!args.parse(argc, argv)) return 0;
  const long frames = args.get_int("frames");
  if (frames < 1 || frames > 10000000) throw UsageError("oris synth script: --frames must be at least 1");
  const WeightsTable table = synth::scripted_performance(static_cast<int>(frames), static_cast<int>(args.get_int("first-frame")));
  CommandFiles files("oris synth script");
  files.output("--out", args.get("out"));
  files.check();
  write_weights_csv(table, args.get("out"));
  files.commit();
  std::printf("%s: %ld frames, %zu columns\n", args.get("out").c_str(), frames, table.names.size());
  return 0;
}

// --lens: each camera through the default HMC lens (where it has none), a pinhole (`none`), or the lens of
// FILE's camera of the same name.
void apply_lenses(std::vector<Camera>& cameras, const std::string& lens) {
  std::optional<CamerasFile> lens_file;
  if (lens != "default" && lens != "none") lens_file = read_cameras_file(lens);
  for (size_t i = 0; i < cameras.size(); ++i) {
    Camera& c = cameras[i];
    if (lens_file) {
      const auto it = std::find_if(lens_file->cameras.begin(), lens_file->cameras.end(), [&](const Camera& l) { return l.name == c.name; });
      if (it == lens_file->cameras.end() || !it->intrinsics)
        throw InputError(lens, "cameras", "expected a camera \"" + c.name + "\" with intrinsics (its lens)");
      c = synth::with_lens(c, it->lens());
    } else if (lens == "none") {
      Lens pinhole = c.intrinsics ? c.lens() : synth::default_hmc_lens(int(i), c.width, c.height);
      pinhole.distortion = Distortion{};
      c = synth::with_lens(c, pinhole);
    } else if (!c.intrinsics || !c.distortion) {
      c = synth::with_lens(c, synth::default_hmc_lens(int(i), c.width, c.height));
    }
  }
}

// The cameras of `oris synth calibration`: --cameras (with its lenses, else the default lens) or the
// default helmet of --rig, through --lens (default, none, or the lenses of FILE's cameras by name).
CamerasFile calibration_cameras(const ArgParser& args, CommandFiles& files) {
  CamerasFile helmet;
  if (args.has("cameras")) {
    helmet = read_cameras_file(args.get("cameras"));
    if (helmet.unit_m == 0.0)
      throw InputError(args.get("cameras"), "unit_m", "expected the metres per unit of the cameras' space, to size the board");
  } else {
    const LoadedRig loaded = load_rig(args.get("rig"));
    files.input("the rig's mesh", loaded.mesh_path);
    helmet.cameras = synth::default_helmet_cameras(loaded.rig, loaded.description);
    helmet.unit_m = loaded.description.unit_m;
    helmet.space = "rig";
  }
  apply_lenses(helmet.cameras, args.get("lens"));
  return helmet;
}

// Where the cameras' space sits in the helmet space `oris calibrate` recovers: the first camera's frame in
// millimetres, x_helmet = s R0 x + s t0 with s = unit_m / 0.001.
Registration helmet_registration(const CamerasFile& helmet) {
  Registration r;
  r.scale = helmet.unit_m / 0.001;
  r.rig_to_helmet = *helmet.cameras.front().pose;
  r.rig_to_helmet.col(3) *= r.scale;
  return r;
}

// `oris synth calibration`: the calibration sequence of a helmet (synth/calibration_sequence.h).
int run_synth_calibration(int argc, char** argv) {
  ArgParser args("oris synth calibration",
                 "Renders the calibration sequence of a synthetic helmet: a calibration board at many poses filmed by every "
                 "camera through its lens, into DIR/calibration/<camera>/calib.%04d.png with DIR/calibration/board.board.json, "
                 "the true lenses in DIR/truth.cameras.json and the cameras' space in the calibrated helmet's "
                 "(the first camera's frame, mm) in DIR/truth.registration.json.");
  args.option("rig", "R.rig.json", "the default helmet of this rig (when --cameras is not given)");
  args.option("cameras", "FILE.cameras.json", "the helmet: cameras with a pose (or projection) and unit_m");
  args.option("lens", "default|none|FILE", "the lenses: oris's default HMC lens where a camera has none, none "
              "(pinhole), or the lenses of FILE's cameras by name", false, "default");
  args.option("out", "DIR", "the folder to write", true);
  args.option("calibration-poses", "N", "board poses (images per camera)", false, "60");
  args.option("calibration-board", "charuco|chessboard", "the board: a ChArUco board of 12 x 9 squares of 14 mm (seen in "
              "part, out to the image's corners) or a chessboard of 9 x 6 inner corners, 10 mm (seen whole)", false, "charuco");
  args.option("seed", "N", "random seed: the same seed gives byte-identical files", false, "1");
  args.option("threads", "N", "images rendered in parallel (the result does not depend on it)", false,
              std::to_string(std::max(1u, std::min(8u, std::thread::hardware_concurrency()))));
  args.flag("quiet", "no progress and no summary");
  if (!args.parse(argc, argv)) return 0;
  if (args.has("rig") == args.has("cameras")) throw UsageError("oris synth calibration: give --rig or --cameras (one of them)");
  const long poses = args.get_int("calibration-poses"), threads = args.get_int("threads");
  if (poses < 1 || poses > 10000) throw UsageError("oris synth calibration: --calibration-poses must be in 1..10000");
  if (threads < 1 || threads > 256) throw UsageError("oris synth calibration: --threads must be in 1..256");
  const CalibrationBoard board = calibration_board(args.get("calibration-board"), "oris synth calibration");
  const bool quiet = args.has("quiet");
  const auto start = std::chrono::steady_clock::now();
  CommandFiles files("oris synth calibration");
  for (const char* flag : {"rig", "cameras"})
    if (args.has(flag)) files.input(std::string("--") + flag, args.get(flag));
  if (args.get("lens") != "default" && args.get("lens") != "none") files.input("--lens", args.get("lens"));
  const fs::path out = args.get("out");
  files.output_folder("--out", out.string());
  files.output("--out", (out / "truth.cameras.json").string());
  files.output("--out", (out / "truth.registration.json").string());
  files.check();
  const CamerasFile helmet = calibration_cameras(args, files);
  const CalibrationSequenceFiles written = write_calibration_sequence(
      files, helmet, out, board, static_cast<int>(poses), static_cast<std::uint64_t>(args.get_int("seed")), static_cast<int>(threads), quiet);
  write_cameras_file(helmet, (out / "truth.cameras.json").string());
  write_registration(helmet_registration(helmet), (out / "truth.registration.json").string());
  files.commit();
  if (!quiet)
    std::printf("%s: %d board poses x %zu cameras in %s, %.2f s\n", out.string().c_str(), written.poses, helmet.cameras.size(),
                written.folder.c_str(), std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  return 0;
}

}  // namespace

int run_synth(int argc, char** argv) {
  if (argc >= 2 && std::strcmp(argv[1], "script") == 0) return run_synth_script(argc - 1, argv + 1);
  if (argc >= 2 && std::strcmp(argv[1], "calibration") == 0) return run_synth_calibration(argc - 1, argv + 1);
  ArgParser args("oris synth",
                 "Renders a ground-truth performance through helmet cameras: markers, bundles and traced lip and lid "
                 "curves in DIR/capture.json, the truth in DIR/truth.pc2 and DIR/truth_weights.csv. "
                 "(`oris synth script --out W.csv` writes a scripted demo performance.)");
  args.option("rig", "R.rig.json", "the rig description (its glb beside it)", true);
  args.option("weights", "W.csv", "the performance: a weights CSV, columns by shape name (ARKit names map onto _L/_R)",
              true);
  args.option("out", "DIR", "the folder to write", true);
  args.option("noise-px", "S", "marker noise (std. dev. per axis) and curve noise scale, pixels", false, "0.3");
  args.option("dropout", "P", "probability that a visible marker is lost in a camera and frame", false, "0.02");
  args.option("seed", "N", "random seed: the same seed gives byte-identical files", false, "1");
  args.option("cameras", "FILE.json", "the helmet rig (oris.cameras) instead of the default two cameras");
  args.option("fps", "FPS", "frames per second of the capture", false, "30");
  args.option("threads", "N", "frames rendered in parallel (the result does not depend on it)", false,
              std::to_string(std::max(1u, std::min(8u, std::thread::hardware_concurrency()))));
  args.flag("footage", "also render what the helmet cameras film into DIR/footage, a calibration sequence into "
            "DIR/calibration, and the truth a perfect tracker returns (truth_tracks.json, truth.cameras.json, "
            "truth.registration.json)");
  args.option("lens", "default|none|FILE", "with --footage, the lenses: oris's default HMC lens where a camera has none, "
              "none (pinhole), or the lenses of FILE's cameras by name", false, "default");
  args.flag("video", "with --footage, also one lossless video per camera (FFV1): DIR/footage/<camera>.mkv");
  args.flag("rgb", "with --footage, 8-bit colour footage instead of 8-bit grey");
  args.option("motion-blur", "N", "with --footage, render N instants over the open shutter (half a frame) and average "
              "them (1: none)", false, "1");
  args.option("calibration-poses", "N", "with --footage, board poses in the calibration sequence", false, "60");
  args.option("calibration-board", "charuco|chessboard", "with --footage, the calibration sequence's board (as oris synth "
              "calibration)", false, "charuco");
  args.flag("quiet", "no progress bar and no summary");
  if (!args.parse(argc, argv)) return 0;
  const bool footage = args.has("footage");
  for (const char* flag : {"video", "rgb"})
    if (args.has(flag) && !footage) throw UsageError(std::string("oris synth: --") + flag + " needs --footage");
  const long motion_blur = args.get_int("motion-blur"), calibration_poses = args.get_int("calibration-poses");
  if (motion_blur < 1 || motion_blur > 16) throw UsageError("oris synth: --motion-blur must be in 1..16");
  if (calibration_poses < 1 || calibration_poses > 10000) throw UsageError("oris synth: --calibration-poses must be in 1..10000");
  const CalibrationBoard calibration_board_used = calibration_board(args.get("calibration-board"), "oris synth");

  synth::SynthOptions options;
  options.noise_px = args.get_double("noise-px");
  options.dropout = args.get_double("dropout");
  const long seed = args.get_int("seed");
  const double fps = args.get_double("fps");
  const long threads = args.get_int("threads");
  if (options.noise_px < 0.0) throw UsageError("oris synth: --noise-px must be >= 0");
  if (options.dropout < 0.0 || options.dropout > 1.0) throw UsageError("oris synth: --dropout must be in [0, 1]");
  if (!(fps > 0.0)) throw UsageError("oris synth: --fps must be > 0");
  if (threads < 1 || threads > 256) throw UsageError("oris synth: --threads must be in 1..256");
  options.seed = static_cast<std::uint64_t>(seed);
  options.threads = static_cast<int>(threads);
  const bool quiet = args.has("quiet");
  const auto start = std::chrono::steady_clock::now();

  const std::string rig_path = args.get("rig"), weights_path = args.get("weights");
  const fs::path out = args.get("out");
  CommandFiles files("oris synth");
  files.input("--rig", rig_path);
  files.input("--weights", weights_path);
  if (args.has("cameras")) files.input("--cameras", args.get("cameras"));
  if (footage && args.get("lens") != "default" && args.get("lens") != "none") files.input("--lens", args.get("lens"));
  files.output_folder("--out", out.string());
  for (const char* name : {"capture.json", "cameras.json", "truth.pc2", "truth_weights.csv"})
    files.output("--out", (out / name).string());
  if (footage)
    for (const char* name : {"truth_tracks.json", "truth.cameras.json", "truth.registration.json"})
      files.output("--out", (out / name).string());
  files.check();
  const LoadedRig loaded = load_rig(rig_path);
  files.input("the rig's mesh", loaded.mesh_path);
  files.check();
  const BlendshapeRig& rig = loaded.rig;
  const RigDescription& desc = loaded.description;
  const WeightsTable table = read_weights_csv(weights_path);
  for (size_t i = 1; i < table.frames.size(); ++i)
    if (table.frames[i] != table.frames[i - 1] + 1)
      throw InputError(weights_path, "line " + std::to_string(i + 2) + ", column frame",
                       "contiguous frame numbers (" + std::to_string(table.frames[i - 1] + 1) +
                           " next): truth.pc2 holds one mesh per frame");
  const WeightColumnMap map = map_weight_columns(table.names, rig);
  if (map.unknown_columns.size() == table.names.size())
    throw InputError(weights_path, "line 1",
                     "expected at least one column naming a shape of " + rig_path + " (an ARKit name or one of the " +
                         std::to_string(rig.shape_count()) + " shapes); none of its " +
                         std::to_string(table.names.size()) + " columns drives one, so there is nothing to animate");
  if (!map.unknown_columns.empty()) {
    std::string list;
    for (const std::string& c : map.unknown_columns) list += (list.empty() ? "" : ", ") + c;
    std::fprintf(stderr, "warning: %s: %zu columns drive no shape of %s (ignored): %s\n", weights_path.c_str(),
                 map.unknown_columns.size(), rig_path.c_str(), list.c_str());
  }
  if (!quiet && !map.undriven_shapes.empty())
    std::fprintf(stderr, "note: %zu shapes of the rig have no column and stay at 0\n", map.undriven_shapes.size());
  for (Eigen::Index r = 0; r < table.values.rows(); ++r)
    for (Eigen::Index c = 0; c < table.values.cols(); ++c)
      if (!map.shapes_of_column[static_cast<size_t>(c)].empty() && std::abs(table.values(r, c)) > kMaxWeightMagnitude)
        throw InputError(weights_path, "line " + std::to_string(r + 2) + ", column " + table.names[static_cast<size_t>(c)],
                         "expected a weight within +-" + message_number(kMaxWeightMagnitude) + ", got " + message_number(table.values(r, c)));
  const Eigen::MatrixXd weights = rig_weights_from_table(table, map, rig.shape_count());

  std::vector<Camera> cameras;
  if (args.has("cameras")) cameras = read_cameras(args.get("cameras"));
  if (footage) {  // the capture's cameras become the ideal pinholes of their lenses
    if (cameras.empty()) cameras = synth::default_helmet_cameras(rig, desc);
    apply_lenses(cameras, args.get("lens"));
  }
  const synth::SynthScene scene = synth::make_synth_scene(rig, desc, cameras, rig_path);


  const int n = static_cast<int>(table.frames.size());
  Capture capture;
  {
    Progress progress("synth", n, quiet);
    int reported = 0;
    capture = synth::synthesize_capture(scene, weights, table.frames, fps, options, [&](int done) {
      progress.advance(done - reported);
      reported = done;
    });
  }
  std::vector<Camera> used;
  for (const synth::SynthCamera& c : scene.cameras) used.push_back(c.camera);
  write_capture(capture, (out / "capture.json").string());
  write_cameras(used, (out / "cameras.json").string());
  Pc2Writer pc2((out / "truth.pc2").string(), rig.vertex_count(), n, static_cast<float>(table.frames.front()));
  for (int i = 0; i < n; ++i) pc2.add_sample(rig.evaluate(weights.row(i).transpose()), desc.unit_m);
  pc2.commit();
  WeightsTable truth;
  truth.names = rig.shape_names;
  truth.frames = table.frames;
  truth.values = weights;
  write_weights_csv(truth, (out / "truth_weights.csv").string());
  std::optional<FootageOutput> written_footage;
  std::optional<CalibrationSequenceFiles> written_calibration;
  if (footage) {
    synth::SynthOptions perfect = options;  // what a perfect tracker returns: no noise, no dropouts
    perfect.noise_px = 0.0;
    perfect.dropout = 0.0;
    write_capture(synth::synthesize_capture(scene, weights, table.frames, fps, perfect), (out / "truth_tracks.json").string());
    CamerasFile helmet;
    helmet.cameras = used;
    helmet.unit_m = desc.unit_m;
    helmet.space = "rig";
    synth::FootageOptions look;
    look.rgb = args.has("rgb");
    look.shutter_samples = static_cast<int>(motion_blur);
    const synth::FootageScene shot = synth::make_footage_scene(scene, options.seed);
    written_footage = write_footage(files, shot, weights, table.frames, fps, look, options.seed, out.string(), args.has("video"),
                                    options.threads, quiet);
    written_calibration = write_calibration_sequence(files, helmet, out, calibration_board_used, static_cast<int>(calibration_poses), options.seed,
                                                     options.threads, quiet);
    write_cameras_file(helmet, (out / "truth.cameras.json").string());
    write_registration(helmet_registration(helmet), (out / "truth.registration.json").string());
  }
  files.commit();

  if (!quiet) {
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    size_t markers = 0, bundles = 0, curves = 0, expected_curves = 0;
    for (const CaptureFrame& f : capture.frames) {
      for (const auto& [camera, seen] : f.markers) markers += seen.size();
      bundles += f.bundles.size();
      curves += f.curves.size();
    }
    for (const synth::SynthCamera& c : scene.cameras) expected_curves += c.curves.size() * static_cast<size_t>(n);
    std::printf("%s: %d frames (%d..%d), %zu cameras, %zu markers\n", out.string().c_str(), n, table.frames.front(),
                table.frames.back(), scene.cameras.size(), scene.markers.size());
    std::printf("  markers seen per frame (all cameras): %.1f, bundles per frame: %.1f\n",
                static_cast<double>(markers) / n, static_cast<double>(bundles) / n);
    std::printf("  curves traced: %zu of %zu (%.1f per frame)\n", curves, expected_curves, static_cast<double>(curves) / n);
    if (written_footage)
      std::printf("  footage: %s (%.3f s per frame), calibration: %d board poses in %s\n", written_footage->folder.c_str(),
                  written_footage->seconds_per_frame, written_calibration->poses, written_calibration->folder.c_str());
    std::printf("  %.2f s (%d threads)\n", seconds, options.threads);
  }
  return 0;
}

}  // namespace oris::cli
