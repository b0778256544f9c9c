// `oris solve --rig R.rig.json --capture C.json --out OUT.glb [--pc2 OUT.pc2] [--weights-csv W.csv]
// [--frames A-B] [--no-contours] [--fixed-contours] [--no-correctives] [--exclude-shapes A,B,...]
// [--report REPORT.json] [--threads N] [--corrective-codec pca_residual|raw] [--corrective-tolerance-mm T]
// [--portable-tolerance-mm T] [--no-portable] [--corrective-rank N]` and more (--help): the two-step solve
// of a shot (shot_solver.h), written as the performance clip with its correctives compressed
// (clip_corrective_encoding.h), and optionally every frame's uncompressed mesh, the weights and a report.
#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <utility>
#include <cstdio>
#include <regex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include "arg_parser.h"
#include "interrupt.h"
#include "oris/importer/codec/clip_corrective_encoding.h"
#include "clip_file.h"
#include "command_files.h"
#include "corrective_flags.h"
#include "commands.h"
#include "oris/gltf/clip.h"
#include "oris/corrective_stream.h"
#include "oris/importer/core/atomic_file.h"
#include "oris/importer/formats/capture_io.h"
#include "oris/importer/formats/capture_reader.h"
#include "oris/importer/codec/corrective_frames.h"
#include "oris/importer/core/input_error.h"
#include "oris/importer/formats/point_cache_io.h"
#include "oris/importer/core/progress.h"
#include "oris/importer/formats/load_rig.h"
#include "oris/importer/formats/rig_description_io.h"
#include "oris/importer/formats/rig_gltf_io.h"
#include "oris/importer/solve/shot_solver.h"
#include "oris/importer/formats/weights_csv_io.h"
#include "solve_report.h"

using namespace oris::importer;

namespace oris::cli {

namespace {

std::vector<std::string> split_names(const std::string& text) {
  std::vector<std::string> names;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t comma = text.find(',', start);
    const std::string name = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (!name.empty()) names.push_back(name);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return names;
}

// --holdout-markers: a count K (K markers spread evenly over the rig's list) or a list of names.
std::vector<std::string> holdout_names(const std::string& value, const RigDescription& desc) {
  if (!std::regex_match(value, std::regex("[0-9]+"))) return split_names(value);
  const long k = std::stol(value);
  const long n = static_cast<long>(desc.markers.size());
  if (k < 1 || k >= n)
    throw UsageError("oris solve: --holdout-markers K must be in 1.." + std::to_string(n - 1) + " (the rig has " +
                     std::to_string(n) + " markers)");
  std::vector<std::string> names;
  for (long i = 0; i < k; ++i) names.push_back(desc.markers[static_cast<size_t>(i * n / k + n / (2 * k))].name);
  return names;
}

// The solve keeps every frame's weights (float in the clip, double in the CSV table) until it writes
// the clip; the correctives go to a temporary file frame by frame (CorrectiveSpillFile) and are encoded
// from it, except with --corrective-codec raw, where the clip holds them (#C x 3 floats a frame). A frame
// range that cannot fit in this machine's memory (a hostile frame_count such as 10^9) is refused before
// anything is allocated, naming the field.
void require_shot_fits_in_memory(const std::string& capture_path, bool chunked, int frame_count, size_t shapes,
                                 size_t corrective_vertices) {
  const double bytes = static_cast<double>(frame_count) *
                       (static_cast<double>(shapes) * 12.0 + static_cast<double>(corrective_vertices) * 12.0);
  const long pages = ::sysconf(_SC_PHYS_PAGES), page_size = ::sysconf(_SC_PAGESIZE);
  const double memory = pages > 0 && page_size > 0 ? static_cast<double>(pages) * static_cast<double>(page_size) : 0.0;
  if (memory <= 0.0 || bytes <= 0.5 * memory) return;
  char text[256];
  std::snprintf(text, sizeof text,
                "expected a frame range whose weights and correctives fit in memory: %d frames need %.1f GB, "
                "this machine has %.1f GB; solve it in chunks with --frames A-B and join them with oris merge",
                frame_count, bytes / 1e9, memory / 1e9);
  throw InputError(chunked ? "options" : capture_path, chunked ? "--frames" : "frame_count", text);
}

// --frames A-B: inclusive capture frame numbers with A <= B, else bad usage.
std::pair<long, long> parse_frame_range(const std::string& text) {
  std::smatch m;
  if (!std::regex_match(text, m, std::regex("(-?[0-9]{1,9})-(-?[0-9]{1,9})")))
    throw UsageError("oris solve: --frames expects A-B (inclusive frame numbers), got \"" + text + "\"");
  const long a = std::stol(m[1].str()), b = std::stol(m[2].str());
  if (a > b) throw UsageError("oris solve: --frames A-B needs A <= B, got " + text);
  return {a, b};
}

// The options and flags of `oris solve`.
void add_solve_options(ArgParser& args) {
  args.option("rig", "R.rig.json", "the rig description (its glb beside it)", true);
  args.option("capture", "C.json", "the capture (oris.capture)", true);
  args.option("out", "OUT.glb", "the performance clip to write", true);
  args.option("pc2", "OUT.pc2", "also write every solved frame's mesh (metres, the uncompressed solve)");
  args.option("weights-csv", "W.csv", "also write the solved weights");
  args.option("report", "REPORT.json", "also write per-frame residuals, contour choices, iterations and ms per stage");
  args.option("frames", "A-B", "solve only capture frames A..B (inclusive): a chunk for `oris merge`");
  args.option("pre-roll", "N", "with --frames: frames before A solved first (not written) for the warm start and "
                               "the contour choice, so chunks merge into the whole-shot result",
              false, "10");
  args.flag("no-contours", "markers and bundles only (no lip or lid curves)");
  args.flag("fixed-contours", "keep the first solved frame's contour candidates (the paper's figure 6 comparison)");
  args.flag("no-correctives", "step 1 only: blendshape weights, no out-of-subspace corrective");
  add_corrective_flags(args, CorrectiveFlags{});
  args.option("exclude-shapes", "A,B,...", "solve with the rig minus these shapes");
  args.option("holdout-markers", "K|A,B,...", "withhold K markers (spread over the rig) or these markers from the "
                                              "solve and report how they reproject");
  args.option("contour-iterations", "N", "correspondence + fit rounds per frame", false, "1");
  args.option("smooth", "L", "temporal smoothing of step 1: L times the squared weight change from the previous frame",
              false, "0");
  args.option("weight-ridge", "R", "step 1: R times the mean squared column of the fit on |w|^2, so shapes the "
                                  "constraints barely see stay near 0 instead of fighting each other",
              false, "1e-3");
  args.option("laplacian-weight", "W", "step 2: weight of the cotangent Laplacian", false, "1");
  args.option("marker-weight", "W", "step 2: weight of the 2D markers", false, "1");
  args.option("bundle-weight", "W", "step 2: weight of the 3D bundles", false, "1");
  args.option("curve-weight", "W", "step 2: weight of the 2D lip curves", false, "0.5");
  args.option("lid-weight", "W", "step 2: weight of the 3D lid curves on the cornea", false, "0.5");
  args.option("fit-curve-weight", "W", "step 1: weight of the 2D lip and lid curves", false, "1");
  args.option("fit-bundle-weight", "W", "step 1: weight of the 3D bundles (the paper uses none)", false, "0");
  args.option("threads", "N", "step-2 threads (the result does not depend on it)", false,
              std::to_string(std::max(1u, std::min(8u, std::thread::hardware_concurrency()))));
  args.flag("quiet", "no progress bar and no summary");
}

// The solve's options from the command line, each checked in turn (bad usage names the flag), and
// --pre-roll.
struct SolveSettings {
  SolveOptions options;
  long pre_roll = 0;
};

SolveSettings parse_solve_settings(const ArgParser& args) {
  SolveSettings settings;
  SolveOptions& options = settings.options;
  options.contours = !args.has("no-contours");
  options.fixed_contours = args.has("fixed-contours");
  options.correctives = !args.has("no-correctives");
  const long iterations = args.get_int("contour-iterations");
  if (iterations < 1 || iterations > 100) throw UsageError("oris solve: --contour-iterations must be in 1..100");
  options.contour_iterations = static_cast<int>(iterations);
  const long threads = args.get_int("threads");
  if (threads < 1 || threads > 256) throw UsageError("oris solve: --threads must be in 1..256");
  options.threads = static_cast<int>(threads);
  settings.pre_roll = args.get_int("pre-roll");
  if (settings.pre_roll < 0) throw UsageError("oris solve: --pre-roll must be >= 0");
  auto weight = [&](const char* name) {
    const double w = args.get_double(name);
    if (w < 0.0) throw UsageError(std::string("oris solve: --") + name + " must be >= 0");
    return w;
  };
  options.smooth = weight("smooth");
  options.ridge = weight("weight-ridge");
  options.corrective.laplacian = weight("laplacian-weight");
  options.corrective.markers = weight("marker-weight");
  options.corrective.bundles = weight("bundle-weight");
  options.corrective.curves = weight("curve-weight");
  options.corrective.lids = weight("lid-weight");
  options.fit.curves = weight("fit-curve-weight");
  options.fit.bundles = weight("fit-bundle-weight");
  if (options.correctives && options.corrective.laplacian <= 0.0)
    throw UsageError("oris solve: --laplacian-weight must be > 0 (it makes the corrective unique)");
  if (args.has("exclude-shapes")) options.exclude_shapes = split_names(args.get("exclude-shapes"));
  return settings;
}

// Checks every frame of the capture (against the rig too) before anything is solved, then rewinds it.
void check_capture_frames(CaptureReader& frames, const RigDescription& desc, const std::string& capture_path) {
  CaptureFrame frame;
  while (frames.next(frame)) {
    validate_capture_frame_against_rig(frame, frames.frames_read() - 1, desc, capture_path);
    if (frames.frames_read() % 256 == 0) throw_if_interrupted("oris solve", "while reading the capture");
  }
  frames.rewind();
}

// The frames written (first..last, the whole capture or --frames A-B) and the first frame solved
// (pre-roll frames before `first` are solved, not written).
struct SolveSpan {
  int first = 0, last = 0;
  int solve_from = 0;
  int frame_count = 0;
};

SolveSpan solve_span(const Capture& capture, const std::optional<std::pair<long, long>>& frame_range, long pre_roll,
                     const ArgParser& args, const std::string& capture_path) {
  int first = capture.first_frame, last = capture.first_frame + capture.frame_count - 1;
  if (frame_range) {
    const auto [a, b] = *frame_range;
    if (a < first || b > last)
      throw UsageError("oris solve: --frames " + args.get("frames") + " is outside the capture's frames " +
                       std::to_string(first) + ".." + std::to_string(last) + " (" + capture_path + ")");
    first = static_cast<int>(a);
    last = static_cast<int>(b);
  }
  SolveSpan span;
  span.first = first;
  span.last = last;
  span.solve_from = static_cast<int>(std::max<long>(capture.first_frame, first - pre_roll));
  span.frame_count = last - first + 1;
  return span;
}

// The performance clip before its frames: the rig's mesh in metres, the timing, room for the weights.
gltf::Clip clip_header(const BlendshapeRig& rig, const RigDescription& desc, const std::string& rig_path,
                       const Capture& capture, const SolveSpan& span, size_t shapes) {
  gltf::Clip clip;
  clip.mesh = rig_gltf_mesh(rig, desc.unit_m, "actor", rig_path);  // metres
  clip.mesh.unit_m = 1.0;
  clip.fps = capture.fps;
  clip.time_origin_frame = capture.first_frame;
  clip.start_frame = span.first;
  clip.frame_count = span.frame_count;
  clip.weights.reserve(static_cast<size_t>(span.frame_count) * shapes);
  return clip;
}

// Where every emitted frame goes: its weights into the table and the clip, its corrective into the spill
// file, its mesh into the PC2, its line into the report.
struct FrameSink {
  WeightsTable& table;
  gltf::Clip& clip;
  CorrectiveSpillFile* spill;  // every emitted frame's corrective, #C x 3 floats, metres
  std::vector<float>& spill_frame;
  Pc2Writer* pc2;
  SolveReport& report;
  const RigDescription& desc;
  size_t shapes;

  void add(FrameSolve& f) {
    const auto row = static_cast<Eigen::Index>(table.frames.size());
    table.frames.push_back(f.frame);
    table.values.row(row) = f.weights.transpose();
    for (size_t s = 0; s < shapes; ++s) clip.weights.push_back(static_cast<float>(f.weights[static_cast<Eigen::Index>(s)]));
    if (spill) {
      for (Eigen::Index i = 0; i < f.corrective.rows(); ++i)
        for (int c = 0; c < 3; ++c)
          spill_frame[static_cast<size_t>(i) * 3 + static_cast<size_t>(c)] =
              static_cast<float>(f.corrective(i, c) * desc.unit_m);
      spill->append(spill_frame.data());
    }
    if (pc2) pc2->add_sample(f.mesh, desc.unit_m);
    report.add(f);
  }
};

// For the interrupted message: the last frame solved.
std::string solved_text(int last_done) {
  return last_done < 0 ? std::string("no frame was solved") : "the last frame solved was " + std::to_string(last_done);
}

// Solves span.solve_from..span.last, reading the capture frame by frame, and hands each emitted frame
// to the sink; `last_done` follows the last frame solved.
void solve_frames(ShotSolver& solver, CaptureReader& frames, const SolveSpan& span, bool quiet, FrameSink& sink,
                  int& last_done) {
  Progress progress("solve", span.last - span.solve_from + 1, quiet);
  ShotState state;
  CaptureFrame pending;  // the next listed frame not yet handed to the solver
  bool have_pending = frames.next(pending);
  const auto listed_frame = [&](int number) -> const CaptureFrame* {
    while (have_pending && pending.frame < number) have_pending = frames.next(pending);
    return have_pending && pending.frame == number ? &pending : nullptr;
  };
  solver.solve(
      span.solve_from, span.last, state,
      [&](FrameSolve& f) {
        sink.add(f);
        progress.advance(1);
        last_done = f.frame;
        throw_if_interrupted("oris solve", solved_text(last_done));
      },
      span.first, listed_frame);
  progress.advance(span.first - span.solve_from);
}

// Encodes the spilled correctives into the clip and records the result and the options in the report.
void encode_correctives(gltf::Clip& clip, CorrectiveSpillFile& spill, const ClipCorrectiveOptions& codec,
                        SolveReport& report) {
  try {
    spill.flush();
    report.set_correctives(encode_clip_correctives(clip, spill, codec));
  } catch (const std::invalid_argument& e) {  // options the encoder refuses for this shot
    throw UsageError(std::string("oris solve: ") + e.what());
  }
  report.set_corrective_options(corrective_options_json(codec));
}

// The solver names a bad option by its SolveOptions field (kSolveOptionsSource); `oris solve` names the
// flag that set it. Other errors pass through as they are.
[[noreturn]] void rethrow_naming_flags(const InputError& e) {
  static const std::map<std::string, std::string> kFlags = {
      {"contour_iterations", "--contour-iterations"}, {"threads", "--threads"},
      {"smooth", "--smooth"},                         {"ridge", "--weight-ridge"},
      {"corrective.laplacian", "--laplacian-weight"}, {"holdout_markers", "--holdout-markers"},
      {"exclude_shapes", "--exclude-shapes"}};
  if (e.file() != kSolveOptionsSource) throw e;
  const auto flag = kFlags.find(e.path());
  throw InputError("options", flag != kFlags.end() ? flag->second : e.path(), e.expected());
}

}  // namespace

int run_solve(int argc, char** argv) {
  ArgParser args("oris solve",
                 "The two-step solve of a capture on a rig (Bhat et al. 2013, section 4): a bounded blendshape fit to "
                 "markers and sliding occluding contours, then a per-frame Laplacian-regularized corrective. Writes "
                 "the performance clip.");
  add_solve_options(args);
  if (!args.parse(argc, argv)) return 0;

  const auto start = std::chrono::steady_clock::now();
  InterruptWatch interrupt_watch;  // Ctrl-C or SIGTERM: stop between frames, write nothing, exit 130
  const std::string rig_path = args.get("rig"), capture_path = args.get("capture"), out_path = args.get("out");
  const bool quiet = args.has("quiet");
  CommandFiles files("oris solve");
  files.input("--rig", rig_path);
  files.input("--capture", capture_path);
  files.output("--out", out_path);
  for (const char* flag : {"pc2", "weights-csv", "report"})
    if (args.has(flag)) files.output(std::string("--") + flag, args.get(flag));
  files.check();
  std::optional<std::pair<long, long>> frame_range;
  if (args.has("frames")) frame_range = parse_frame_range(args.get("frames"));
  SolveSettings settings = parse_solve_settings(args);
  SolveOptions& options = settings.options;
  ClipCorrectiveOptions codec = parse_corrective_flags(args, CorrectiveFlags{}, "oris solve", {});
  codec.encode.threads = options.threads;

  const LoadedRig loaded = load_rig(rig_path);
  files.input("the rig's mesh", loaded.mesh_path);
  files.check();
  const BlendshapeRig& rig = loaded.rig;
  const RigDescription& desc = loaded.description;
  if (args.has("holdout-markers")) options.holdout_markers = holdout_names(args.get("holdout-markers"), desc);
  // The capture is read frame by frame, twice: once to check every frame (against the rig too) before
  // anything is solved, once for the solve, so a long shot is never in memory (capture_reader.h).
  CaptureReader frames(capture_path);
  const Capture capture = frames.header();  // frames empty
  if (capture.frame_count < 1) throw InputError(capture_path, "frame_count", "expected at least one frame");
  check_capture_frames(frames, desc, capture_path);
  const SolveSpan span = solve_span(capture, frame_range, settings.pre_roll, args, capture_path);

  std::unique_ptr<ShotSolver> solver_owner;
  try {
    solver_owner = std::make_unique<ShotSolver>(rig, desc, capture, options, capture_path);
  } catch (const InputError& e) {
    rethrow_naming_flags(e);
  }
  ShotSolver& solver = *solver_owner;
  const double setup_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  throw_if_interrupted("oris solve", "during setup, before the first frame");

  const auto shapes = static_cast<size_t>(rig.shape_count());
  const size_t corrective_count = solver.corrective_vertices().size();
  require_shot_fits_in_memory(capture_path, args.has("frames"), span.frame_count, shapes,
                              options.correctives && codec.codec == gltf::CorrectiveCodec::kRaw ? corrective_count : 0);
  gltf::Clip clip = clip_header(rig, desc, rig_path, capture, span, shapes);
  std::unique_ptr<CorrectiveSpillFile> spill;  // every emitted frame's corrective, #C x 3 floats, metres
  std::vector<float> spill_frame(corrective_count * 3);
  if (options.correctives) {
    clip.correctives.emplace();
    for (int v : solver.corrective_vertices()) clip.correctives->vertices.push_back(static_cast<uint32_t>(v));
    spill = std::make_unique<CorrectiveSpillFile>(out_path + ".correctives", corrective_count * 3);
  }
  WeightsTable table;
  table.names = rig.shape_names;
  table.values.resize(span.frame_count, static_cast<Eigen::Index>(shapes));
  std::unique_ptr<Pc2Writer> pc2;
  if (args.has("pc2"))
    pc2 = std::make_unique<Pc2Writer>(args.get("pc2"), rig.vertex_count(), span.frame_count,
                                      static_cast<float>(span.first));
  SolveReport report(capture, solver, rig_path, capture_path, args.has("report"));

  int last_done = -1;  // the last frame solved, for the interrupted message
  FrameSink sink{table, clip, spill.get(), spill_frame, pc2.get(), report, desc, shapes};
  solve_frames(solver, frames, span, quiet, sink, last_done);

  if (clip.correctives) encode_correctives(clip, *spill, codec, report);
  throw_if_interrupted("oris solve", solved_text(last_done));
  nlohmann::ordered_json provenance = report.provenance();
  provenance["pre_roll"] = span.first - span.solve_from;
  clip.provenance_json = provenance.dump();
  write_clip_file(clip, out_path);
  if (pc2) pc2->commit();
  if (args.has("weights-csv")) write_weights_csv(table, args.get("weights-csv"));
  const double total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (args.has("report")) write_file_atomically(args.get("report"), report.json(setup_ms, total_s).dump(1) + "\n");
  files.commit();  // every output appears now, or none does
  if (!quiet) report.print_summary(out_path, setup_ms, total_s);
  return 0;
}

}  // namespace oris::cli
