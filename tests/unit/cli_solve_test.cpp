// `oris solve` (and `oris merge` of its chunks, and `oris demo`) end to end, as a farm script calls
// them: the clip, PC2, weights CSV and report agree with each other and with the capture; thread counts
// give byte-identical files; merged chunks give the whole-shot result; each option does what it says;
// bad input exits 1 (bad usage 2) naming the file or flag, and leaves no output behind.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "oris/gltf/clip.h"
#include "oris/importer/formats/capture_io.h"
#include "oris/importer/formats/point_cache_io.h"
#include "oris/importer/formats/rig_description_io.h"
#include "oris/importer/formats/weights_csv_io.h"
#include "run_oris.h"

using namespace oris::importer;

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;
using oris::test::run_oris;
using oris::test::slurp;

constexpr int kFirstFrame = 101, kFrames = 12;
constexpr int kLastFrame = kFirstFrame + kFrames - 1;
constexpr double kFps = 24.0;  // not the default 30, so the clip's fps must come from the capture
constexpr double kToleranceMm = 0.1, kPortableToleranceMm = 0.5;  // the codec defaults

// Every frame's exact corrective deltas of a clip (frames x #C x 3, metres), whatever its codec.
std::vector<float> decoded_correctives(const oris::gltf::Clip& clip) {
  const oris::gltf::ClipCorrectiveDecoder decoder(clip);
  std::vector<float> all;
  for (int f = 0; f < decoder.frame_count(); ++f) {
    const std::vector<float> one = decoder.decode(f);
    all.insert(all.end(), one.begin(), one.end());
  }
  return all;
}

// The largest per-vertex Euclidean distance between two sets of xyz triples, metres.
double max_distance(const std::vector<float>& a, const std::vector<float>& b) {
  EXPECT_EQ(a.size(), b.size());
  double worst = 0.0;
  for (size_t i = 0; i + 2 < std::min(a.size(), b.size()); i += 3) {
    double d2 = 0.0;
    for (size_t c = 0; c < 3; ++c) d2 += (double{a[i + c]} - b[i + c]) * (double{a[i + c]} - b[i + c]);
    worst = std::max(worst, std::sqrt(d2));
  }
  return worst;
}

// The output files of one solve, all in `dir`.
struct SolveFiles {
  fs::path dir, clip, pc2, csv, report;
};

SolveFiles files_in(const fs::path& dir) {
  fs::create_directories(dir);
  return {dir, dir / "performance.glb", dir / "solved.pc2", dir / "weights.csv", dir / "report.json"};
}

struct Shot {
  fs::path dir, rig, capture;
};

// `oris solve` of `capture` into `out`, writing every output, plus `extra` flags.
oris::test::OrisRun solve(const fs::path& rig, const fs::path& capture, const SolveFiles& out,
                          const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args = {"solve",          "--rig",         rig.string(),    "--capture",
                                   capture.string(), "--out",         out.clip.string(), "--pc2",
                                   out.pc2.string(), "--weights-csv", out.csv.string(), "--report",
                                   out.report.string(), "--quiet"};
  args.insert(args.end(), extra.begin(), extra.end());
  return run_oris(args);
}

// Removes the test program's scratch folder at exit unless a test failed (then it is kept to look at).
struct RemoveIfAllPassed {
  fs::path dir;
  ~RemoveIfAllPassed() {
    std::error_code ec;
    if (!::testing::UnitTest::GetInstance()->Failed()) fs::remove_all(dir, ec);
  }
};

// The procedural rig and a 12-frame capture of the scripted performance (frames 101..112 at 24 fps),
// through `oris` itself; built once per test program.
const Shot& shot() {
  static const Shot s = [] {
    Shot k;
    k.dir = oris::test::fresh_temp_dir("cli_solve");
    k.rig = k.dir / "procedural.rig.json";
    const fs::path glb = k.dir / "procedural.glb", script = k.dir / "script.csv", cap = k.dir / "capture";
    EXPECT_EQ(run_oris({"rig", "procedural", "--out", glb.string()}).exit_code, 0);
    EXPECT_EQ(run_oris({"rig", "annotate", glb.string(), "--preset", "procedural", "--out", k.rig.string()}).exit_code,
              0);
    const auto scripted = run_oris({"synth", "script", "--frames", std::to_string(kFrames), "--first-frame",
                                    std::to_string(kFirstFrame), "--out", script.string()});
    EXPECT_EQ(scripted.exit_code, 0) << scripted.err;
    const auto synth = run_oris({"synth", "--rig", k.rig.string(), "--weights", script.string(), "--out",
                                 cap.string(), "--threads", "2", "--fps", "24", "--quiet"});
    EXPECT_EQ(synth.exit_code, 0) << synth.err;
    k.capture = cap / "capture.json";
    return k;
  }();
  static const RemoveIfAllPassed cleanup{s.dir};
  return s;
}

// The default solve of the whole capture (only the thread count is the machine's), once per program.
const SolveFiles& whole() {
  static const SolveFiles w = [] {
    SolveFiles f = files_in(shot().dir / "whole");
    const auto run = solve(shot().rig, shot().capture, f);
    EXPECT_EQ(run.exit_code, 0) << run.err;
    return f;
  }();
  return w;
}

Json read_json(const fs::path& file) { return Json::parse(slurp(file)); }

void write_json(const fs::path& file, const Json& j) { std::ofstream(file, std::ios::binary) << j.dump(); }

const std::array<std::string, 6> kKinds = {"markers_px", "lip_curves_px", "lid_curves_px",
                                           "lids_3d_mm", "bundles_mm",    "holdout_px"};

// Column `name` of a weights table.
Eigen::VectorXd column(const oris::importer::WeightsTable& t, const std::string& name) {
  const auto it = std::find(t.names.begin(), t.names.end(), name);
  EXPECT_NE(it, t.names.end()) << name;
  if (it == t.names.end()) return {};
  return t.values.col(it - t.names.begin());
}

TEST(CliSolve, DefaultSolveWritesClipPc2WeightsAndReportThatAgree) {
  const Shot& s = shot();
  const oris::importer::Capture capture = oris::importer::read_capture(s.capture.string());
  const oris::importer::RigDescription desc = oris::importer::read_rig_description(s.rig.string());

  // The clip: frames and fps from the capture.
  const oris::gltf::Clip clip = oris::gltf::read_clip(whole().clip.string());
  EXPECT_EQ(clip.frame_count, kFrames);
  EXPECT_EQ(clip.start_frame, kFirstFrame);
  EXPECT_EQ(clip.time_origin_frame, kFirstFrame);
  EXPECT_EQ(clip.fps, kFps);
  const size_t targets = clip.mesh.target_count(), vertices = clip.mesh.vertex_count();
  ASSERT_EQ(targets, 60u);  // every procedural shape
  ASSERT_EQ(clip.weights.size(), kFrames * targets);

  // Its weights are the CSV's, to float precision.
  const oris::importer::WeightsTable csv = oris::importer::read_weights_csv(whole().csv.string());
  EXPECT_EQ(csv.names, clip.mesh.target_names);
  ASSERT_EQ(csv.frames.size(), static_cast<size_t>(kFrames));
  for (int f = 0; f < kFrames; ++f) {
    EXPECT_EQ(csv.frames[static_cast<size_t>(f)], kFirstFrame + f);
    for (size_t t = 0; t < targets; ++t)
      ASSERT_EQ(clip.weights[f * targets + t], static_cast<float>(csv.values(f, static_cast<Eigen::Index>(t))))
          << "frame " << kFirstFrame + f << " " << csv.names[t];
  }
  EXPECT_GT(csv.values.cwiseAbs().maxCoeff(), 0.05);  // the scripted smile was solved as something

  // Correctives on the rig description's corrective vertices minus its fixed ones.
  ASSERT_TRUE(clip.correctives.has_value());
  std::set<int> expected_set;
  if (desc.corrective_vertices)
    expected_set.insert(desc.corrective_vertices->begin(), desc.corrective_vertices->end());
  else
    for (int v = 0; v < static_cast<int>(vertices); ++v) expected_set.insert(v);
  ASSERT_FALSE(desc.fixed_vertices.empty());
  for (int v : desc.fixed_vertices) expected_set.erase(v);
  const std::vector<uint32_t> expected(expected_set.begin(), expected_set.end());
  EXPECT_EQ(clip.correctives->vertices, expected);
  EXPECT_EQ(clip.correctives->codec, oris::gltf::CorrectiveCodec::kPcaResidual);  // compressed by default
  const size_t corrective_count = clip.correctives->vertices.size();
  const std::vector<float> deltas = decoded_correctives(clip);
  ASSERT_EQ(deltas.size(), kFrames * corrective_count * 3);
  float largest_delta = 0.0f;
  for (float d : deltas) largest_delta = std::max(largest_delta, std::abs(d));
  EXPECT_GT(largest_delta, 0.0f);   // step 2 moved something
  EXPECT_LT(largest_delta, 0.01f);  // ... by less than a centimetre

  // The PC2: one sample per frame from the first frame, each the clip's mesh at that frame (neutral +
  // weighted targets + corrective), in metres: the uncompressed solve, so within the codec's tolerance
  // of the clip's decoded corrective on every vertex.
  const oris::importer::PointCache pc2 = oris::importer::read_point_cache(whole().pc2.string());
  EXPECT_EQ(pc2.start_frame, static_cast<float>(kFirstFrame));
  ASSERT_EQ(pc2.sample_count, kFrames);
  ASSERT_EQ(pc2.point_count, static_cast<int>(vertices));
  double worst_m = 0.0;
  for (int f = 0; f < kFrames; ++f) {
    std::vector<double> mesh(clip.mesh.positions.begin(), clip.mesh.positions.end());
    for (size_t t = 0; t < targets; ++t) {
      const double w = clip.weights[f * targets + t];
      for (size_t i = 0; i < mesh.size(); ++i) mesh[i] += w * clip.mesh.target_deltas[t][i];
    }
    for (size_t c = 0; c < corrective_count; ++c)
      for (size_t k = 0; k < 3; ++k)
        mesh[clip.correctives->vertices[c] * 3 + k] += deltas[(f * corrective_count + c) * 3 + k];
    for (size_t v = 0; v < vertices; ++v) {
      double d2 = 0.0;
      for (size_t k = 0; k < 3; ++k) d2 += std::pow(mesh[v * 3 + k] - pc2.sample(f)[v * 3 + k], 2);
      worst_m = std::max(worst_m, std::sqrt(d2));
    }
  }
  EXPECT_LE(worst_m, kToleranceMm * 1e-3 + 1e-6);

  // The report.
  const Json report = read_json(whole().report);
  EXPECT_EQ(report["format"], "oris.solve_report");
  EXPECT_EQ(report["frame_count"], kFrames);
  EXPECT_TRUE(report["carried_frames"].empty());
  std::set<std::string> cameras;
  for (const oris::importer::Camera& c : capture.cameras) cameras.insert(c.name);
  ASSERT_EQ(report["frames"].size(), static_cast<size_t>(kFrames));
  for (int f = 0; f < kFrames; ++f) {
    const Json& frame = report["frames"][static_cast<size_t>(f)];
    EXPECT_EQ(frame["frame"], kFirstFrame + f);
    EXPECT_FALSE(frame["carried"].get<bool>());
    for (const char* step : {"fit", "final"})
      for (const std::string& kind : kKinds) {
        const Json& r = frame["residuals"][step][kind];
        ASSERT_TRUE(r.contains("rms") && r.contains("count") && r.contains("max")) << step << " " << kind;
        EXPECT_GE(r["max"].get<double>(), r["rms"].get<double>()) << step << " " << kind;
      }
    EXPECT_GT(frame["residuals"]["fit"]["markers_px"]["count"].get<int>(), 0);
    ASSERT_FALSE(frame["contours"].empty()) << "frame " << kFirstFrame + f;
    for (const Json& c : frame["contours"]) {
      EXPECT_TRUE(cameras.count(c["camera"].get<std::string>())) << c.dump();
      EXPECT_TRUE(desc.contours.count(c["contour"].get<std::string>())) << c.dump();
      EXPECT_GE(c["candidate"].get<int>(), 0) << c.dump();
    }
    for (const char* stage : {"constraints", "fit", "corrective", "measure", "total"})
      EXPECT_GE(frame["ms"][stage].get<double>(), 0.0) << stage;
    EXPECT_GT(frame["ms"]["total"].get<double>(), 0.0);
  }
  const Json& fit = report["residuals"]["fit"];
  const Json& final_ = report["residuals"]["final"];
  EXPECT_EQ(fit["markers_px"]["count"], final_["markers_px"]["count"]);
  EXPECT_LT(final_["markers_px"]["rms"].get<double>(), fit["markers_px"]["rms"].get<double>());
  EXPECT_GT(final_["markers_px"]["rms"].get<double>(), 0.0);
  EXPECT_EQ(report["provenance"]["tool"], "oris solve");
}

TEST(CliSolve, ThreadCountsGiveByteIdenticalFiles) {
  const Shot& s = shot();
  const SolveFiles one = files_in(s.dir / "threads1"), three = files_in(s.dir / "threads3");
  const auto r1 = solve(s.rig, s.capture, one, {"--threads", "1"});
  ASSERT_EQ(r1.exit_code, 0) << r1.err;
  const auto r3 = solve(s.rig, s.capture, three, {"--threads", "3"});
  ASSERT_EQ(r3.exit_code, 0) << r3.err;
  EXPECT_EQ(read_json(one.report)["threads"], 1);
  EXPECT_EQ(read_json(three.report)["threads"], 3);
  for (auto file : {&SolveFiles::clip, &SolveFiles::pc2, &SolveFiles::csv}) {
    const std::string bytes = slurp(one.*file);
    EXPECT_FALSE(bytes.empty()) << (one.*file);
    EXPECT_TRUE(bytes == slurp(three.*file)) << (one.*file) << " differs from " << (three.*file);
    EXPECT_TRUE(bytes == slurp(whole().*file)) << (one.*file) << " differs from the default thread count";
  }
}

TEST(CliSolve, ChunksMergedOutOfOrderEqualTheWholeRun) {
  const Shot& s = shot();
  const std::vector<std::string> ranges = {"101-104", "105-108", "109-112"};
  std::vector<std::string> chunk_files;
  for (size_t i = 0; i < ranges.size(); ++i) {
    const SolveFiles out = files_in(s.dir / ("chunk" + std::to_string(i)));
    // Chunks keep raw correctives (the farm's way): the merge compresses the whole shot once.
    const auto run = solve(s.rig, s.capture, out, {"--frames", ranges[i], "--corrective-codec", "raw"});
    ASSERT_EQ(run.exit_code, 0) << ranges[i] << ": " << run.err;
    const oris::gltf::Clip chunk = oris::gltf::read_clip(out.clip.string());
    EXPECT_EQ(chunk.start_frame, kFirstFrame + 4 * static_cast<int>(i));
    EXPECT_EQ(chunk.frame_count, 4);
    EXPECT_EQ(oris::importer::read_point_cache(out.pc2.string()).sample_count, 4);
    EXPECT_EQ(oris::importer::read_point_cache(out.pc2.string()).start_frame, static_cast<float>(chunk.start_frame));
    EXPECT_EQ(read_json(out.report)["frames"].size(), 4u);
    // The default pre-roll (10) reaches back to the capture's first frame at most.
    EXPECT_EQ(Json::parse(chunk.provenance_json)["pre_roll"], 4 * static_cast<int>(i)) << ranges[i];
    chunk_files.push_back(out.clip.string());
  }
  const fs::path merged_file = s.dir / "merged.glb";
  const auto merge = run_oris({"merge", chunk_files[2], chunk_files[0], chunk_files[1], "--out", merged_file.string()});
  ASSERT_EQ(merge.exit_code, 0) << merge.err;

  const oris::gltf::Clip whole_clip = oris::gltf::read_clip(whole().clip.string());
  const oris::gltf::Clip merged = oris::gltf::read_clip(merged_file.string());
  EXPECT_EQ(merged.start_frame, whole_clip.start_frame);
  EXPECT_EQ(merged.frame_count, whole_clip.frame_count);
  EXPECT_EQ(merged.fps, whole_clip.fps);
  EXPECT_EQ(merged.time_origin_frame, whole_clip.time_origin_frame);
  EXPECT_EQ(merged.mesh.target_names, whole_clip.mesh.target_names);
  ASSERT_EQ(merged.weights.size(), whole_clip.weights.size());
  for (size_t i = 0; i < whole_clip.weights.size(); ++i)
    ASSERT_NEAR(merged.weights[i], whole_clip.weights[i], 1e-6) << "weight " << i;
  ASSERT_TRUE(merged.correctives && whole_clip.correctives);
  EXPECT_EQ(merged.correctives->vertices, whole_clip.correctives->vertices);
  // The chunks' correctives are the whole run's: the merged clip (compressed once from the raw chunks) and
  // the whole run's are each within the codec's tolerance of the solve.
  EXPECT_LE(max_distance(decoded_correctives(merged), decoded_correctives(whole_clip)), 2 * kToleranceMm * 1e-3 + 1e-6);

  // No pre-roll for a middle chunk still solves it (its warm start differs; no equality asserted).
  const SolveFiles cold = files_in(s.dir / "chunk_cold");
  const auto run = solve(s.rig, s.capture, cold, {"--frames", "105-108", "--pre-roll", "0"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const oris::gltf::Clip cold_clip = oris::gltf::read_clip(cold.clip.string());
  EXPECT_EQ(cold_clip.start_frame, 105);
  EXPECT_EQ(cold_clip.frame_count, 4);
  EXPECT_EQ(Json::parse(cold_clip.provenance_json)["pre_roll"], 0);
  EXPECT_EQ(read_json(cold.report)["frames"].size(), 4u);
}

TEST(CliSolve, NoCorrectivesWritesStepOneOnly) {
  const Shot& s = shot();
  const SolveFiles out = files_in(s.dir / "no_correctives");
  const auto run = solve(s.rig, s.capture, out, {"--no-correctives"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_FALSE(oris::gltf::read_clip(out.clip.string()).correctives.has_value());
  const Json report = read_json(out.report);
  ASSERT_EQ(report["frames"].size(), static_cast<size_t>(kFrames));
  for (const Json& frame : report["frames"])
    for (const std::string& kind : kKinds)
      EXPECT_EQ(frame["residuals"]["final"][kind], frame["residuals"]["fit"][kind]) << frame["frame"] << " " << kind;
  // Step 1 is the same with or without step 2.
  EXPECT_EQ(slurp(out.csv), slurp(whole().csv));
  EXPECT_TRUE(report["correctives"].is_null());
  EXPECT_FALSE(oris::gltf::read_clip(out.clip.string()).portable.has_value());
}

TEST(CliSolve, ReportSaysHowTheClipStoresTheCorrectives) {
  const oris::gltf::Clip clip = oris::gltf::read_clip(whole().clip.string());
  ASSERT_TRUE(clip.correctives && clip.portable);
  const Json c = read_json(whole().report)["correctives"];
  ASSERT_TRUE(c.is_object()) << c.dump();
  EXPECT_EQ(c["codec"], "pca_residual");
  EXPECT_EQ(c["frames"], kFrames);
  EXPECT_EQ(c["vertices"], clip.correctives->vertices.size());
  EXPECT_EQ(c["stream_bytes"], clip.correctives->stream.size());
  EXPECT_EQ(c["raw_bytes"], kFrames * clip.correctives->vertices.size() * 12);
  EXPECT_LT(c["stream_bytes"].get<double>(), c["raw_bytes"].get<double>());
  EXPECT_NEAR(c["ratio"].get<double>(), c["stream_bytes"].get<double>() / c["raw_bytes"].get<double>(), 1e-12);
  EXPECT_GE(c["rank"].get<int>(), 0);
  EXPECT_EQ(c["tolerance_mm"], kToleranceMm);
  EXPECT_LE(c["max_error_mm"].get<double>(), kToleranceMm);
  EXPECT_LE(c["p99_error_mm"].get<double>(), c["max_error_mm"].get<double>());
  EXPECT_EQ(c["max_error_mm"].get<double>(), clip.correctives->max_error_mm);
  const Json& p = c["portable"];
  EXPECT_EQ(p["targets"], clip.portable->target_deltas.size());
  EXPECT_EQ(p["tolerance_mm"], kPortableToleranceMm);
  EXPECT_LE(p["max_error_mm"].get<double>(), kPortableToleranceMm);
  EXPECT_GE(c["encode_ms"].get<double>(), 0.0);
  const Json options = read_json(whole().report)["provenance"]["options"]["corrective_codec"];
  EXPECT_EQ(options["codec"], "pca_residual");
  EXPECT_EQ(Json::parse(clip.provenance_json)["options"]["corrective_codec"], options);  // the clip says so too
}

TEST(CliSolve, CorrectiveCodecFlagsDoWhatTheySay) {
  const Shot& s = shot();
  // Raw, no portable targets: the deltas as solved, the PC2 unchanged.
  const SolveFiles raw = files_in(s.dir / "codec_raw");
  auto run = solve(s.rig, s.capture, raw, {"--corrective-codec", "raw", "--no-portable"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const oris::gltf::Clip raw_clip = oris::gltf::read_clip(raw.clip.string());
  ASSERT_TRUE(raw_clip.correctives.has_value());
  EXPECT_EQ(raw_clip.correctives->codec, oris::gltf::CorrectiveCodec::kRaw);
  EXPECT_FALSE(raw_clip.portable.has_value());
  EXPECT_EQ(slurp(raw.pc2), slurp(whole().pc2));
  Json c = read_json(raw.report)["correctives"];
  EXPECT_EQ(c["codec"], "raw");
  EXPECT_EQ(c["stream_bytes"], c["raw_bytes"]);
  EXPECT_TRUE(c["portable"].is_null());
  // The default clip decodes to within the tolerance of these raw deltas.
  const double error_m = max_distance(decoded_correctives(oris::gltf::read_clip(whole().clip.string())),
                                      raw_clip.correctives->deltas);
  EXPECT_LE(error_m, kToleranceMm * 1e-3 + 1e-7);
  EXPECT_GT(error_m, 0.0);  // and it is compressed, not a copy

  // A forced rank and a looser tolerance.
  const SolveFiles ranked = files_in(s.dir / "codec_rank");
  run = solve(s.rig, s.capture, ranked, {"--corrective-rank", "2", "--corrective-tolerance-mm", "0.3",
                                         "--portable-tolerance-mm", "1"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  c = read_json(ranked.report)["correctives"];
  EXPECT_EQ(c["rank"], 2);
  EXPECT_EQ(c["tolerance_mm"], 0.3);
  EXPECT_LE(c["max_error_mm"].get<double>(), 0.3);
  EXPECT_LE(c["portable"]["max_error_mm"].get<double>(), 1.0);
  const oris::gltf::Clip ranked_clip = oris::gltf::read_clip(ranked.clip.string());
  EXPECT_LE(max_distance(decoded_correctives(ranked_clip), raw_clip.correctives->deltas), 0.3e-3 + 1e-7);
}

TEST(CliSolve, NoContoursReportsNoContourChoices) {
  const Shot& s = shot();
  const SolveFiles out = files_in(s.dir / "no_contours");
  const auto run = solve(s.rig, s.capture, out, {"--no-contours", "--no-correctives"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const Json report = read_json(out.report);
  ASSERT_EQ(report["frames"].size(), static_cast<size_t>(kFrames));
  for (const Json& frame : report["frames"]) EXPECT_TRUE(frame["contours"].empty()) << frame["frame"];
  EXPECT_EQ(report["residuals"]["fit"]["lip_curves_px"]["count"], 0);
  EXPECT_FALSE(report["provenance"]["options"]["contours"].get<bool>());
}

TEST(CliSolve, ExcludedShapesStayZero) {
  const Shot& s = shot();
  // The two shapes the scripted frames use most (mouthSmile_L/_R), read from the synthetic truth.
  const oris::importer::WeightsTable truth = oris::importer::read_weights_csv((s.capture.parent_path() / "truth_weights.csv").string());
  EXPECT_GT(column(truth, "mouthSmile_L").maxCoeff(), 0.3);
  EXPECT_GT(column(truth, "mouthSmile_R").maxCoeff(), 0.3);
  const oris::importer::WeightsTable whole_csv = oris::importer::read_weights_csv(whole().csv.string());
  EXPECT_GT(column(whole_csv, "mouthSmile_L").cwiseAbs().maxCoeff(), 0.1);  // solved without the flag
  EXPECT_GT(column(whole_csv, "mouthSmile_R").cwiseAbs().maxCoeff(), 0.1);

  const SolveFiles out = files_in(s.dir / "exclude");
  const auto run = solve(s.rig, s.capture, out, {"--exclude-shapes", "mouthSmile_L,mouthSmile_R", "--no-correctives"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const oris::importer::WeightsTable t = oris::importer::read_weights_csv(out.csv.string());
  EXPECT_EQ(t.names, whole_csv.names);  // the columns stay
  for (const char* name : {"mouthSmile_L", "mouthSmile_R"}) {
    const Eigen::VectorXd c = column(t, name);
    ASSERT_EQ(c.size(), kFrames);
    for (Eigen::Index f = 0; f < c.size(); ++f) EXPECT_EQ(c[f], 0.0) << name << " frame " << t.frames[f];
  }
  const Json excluded = read_json(out.report)["provenance"]["options"]["exclude_shapes"];
  EXPECT_EQ(excluded, Json::array({"mouthSmile_L", "mouthSmile_R"}));
}

TEST(CliSolve, HoldoutMarkersAreMeasuredNotUsed) {
  const Shot& s = shot();
  const SolveFiles out = files_in(s.dir / "holdout");
  const auto run = solve(s.rig, s.capture, out, {"--holdout-markers", "5", "--no-correctives"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const Json report = read_json(out.report);
  EXPECT_GT(report["residuals"]["fit"]["holdout_px"]["count"].get<int>(), 0);
  EXPECT_GT(report["residuals"]["final"]["holdout_px"]["count"].get<int>(), 0);
  const Json names = report["provenance"]["options"]["holdout_markers"];
  ASSERT_EQ(names.size(), 5u);
  const oris::importer::RigDescription desc = oris::importer::read_rig_description(s.rig.string());
  std::set<std::string> rig_markers, held;
  for (const oris::importer::MarkerPoint& m : desc.markers) rig_markers.insert(m.name);
  for (const Json& n : names) {
    EXPECT_TRUE(rig_markers.count(n.get<std::string>())) << n;
    held.insert(n.get<std::string>());
  }
  EXPECT_EQ(held.size(), 5u);
  // The held-out dots left the solve.
  const Json whole_report = read_json(whole().report);
  EXPECT_LT(report["residuals"]["fit"]["markers_px"]["count"].get<int>(),
            whole_report["residuals"]["fit"]["markers_px"]["count"].get<int>());
}

TEST(CliSolve, FixedContoursKeepTheFirstFramesChoices) {
  const Shot& s = shot();
  const SolveFiles out = files_in(s.dir / "fixed_contours");
  const auto run = solve(s.rig, s.capture, out, {"--fixed-contours", "--no-correctives"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const Json report = read_json(out.report);
  ASSERT_EQ(report["frames"].size(), static_cast<size_t>(kFrames));
  std::map<std::pair<std::string, std::string>, int> first;
  for (const Json& c : report["frames"][0]["contours"]) {
    EXPECT_FALSE(c["fixed"].get<bool>()) << c.dump();
    first[{c["contour"].get<std::string>(), c["camera"].get<std::string>()}] = c["candidate"].get<int>();
  }
  ASSERT_FALSE(first.empty());
  for (size_t f = 1; f < report["frames"].size(); ++f) {
    const Json& frame = report["frames"][f];
    ASSERT_FALSE(frame["contours"].empty()) << frame["frame"];
    for (const Json& c : frame["contours"]) {
      EXPECT_TRUE(c["fixed"].get<bool>()) << frame["frame"] << " " << c.dump();
      const auto it = first.find({c["contour"].get<std::string>(), c["camera"].get<std::string>()});
      if (it != first.end()) {
        EXPECT_EQ(c["candidate"].get<int>(), it->second) << frame["frame"] << " " << c.dump();
      }
    }
  }
  EXPECT_TRUE(report["provenance"]["options"]["fixed_contours"].get<bool>());
}

TEST(CliSolve, FrameWithNothingTrackedCarriesThePreviousResult) {
  const Shot& s = shot();
  constexpr int kEmptied = 106;
  Json capture = read_json(s.capture);
  bool found = false;
  for (Json& frame : capture["frames"])
    if (frame["frame"] == kEmptied) {
      for (auto& [camera, dots] : frame["markers"].items()) dots = Json::object();
      frame["bundles"] = Json::object();
      frame["curves"] = Json::array();
      found = true;
    }
  ASSERT_TRUE(found);
  const fs::path emptied = s.dir / "emptied.capture.json";
  write_json(emptied, capture);

  const SolveFiles out = files_in(s.dir / "carried");
  const auto run = solve(s.rig, emptied, out);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const Json report = read_json(out.report);
  EXPECT_EQ(report["carried_frames"], Json::array({kEmptied}));
  const oris::importer::WeightsTable t = oris::importer::read_weights_csv(out.csv.string());
  ASSERT_EQ(t.frames.size(), static_cast<size_t>(kFrames));
  const Eigen::Index row = kEmptied - kFirstFrame;
  ASSERT_EQ(t.frames[static_cast<size_t>(row)], kEmptied);
  EXPECT_EQ(t.values.row(row), t.values.row(row - 1));
  EXPECT_NE(t.values.row(row + 1), t.values.row(row));  // the next frame is solved again
  // The clip's corrective is carried too.
  const oris::gltf::Clip clip = oris::gltf::read_clip(out.clip.string());
  ASSERT_TRUE(clip.correctives.has_value());
  const oris::gltf::ClipCorrectiveDecoder decoder(clip);
  EXPECT_LE(max_distance(decoder.decode(static_cast<int>(row)), decoder.decode(static_cast<int>(row - 1))), 1e-9);
}

// Exit code `code`, stderr containing every one of `needles`, and nothing at all in the output folder.
void expect_refused(const std::string& name, int code, const std::vector<std::string>& extra,
                    const std::vector<std::string>& needles, const fs::path* capture = nullptr) {
  const Shot& s = shot();
  const SolveFiles out = files_in(s.dir / ("bad_" + name));
  const auto run = solve(s.rig, capture ? *capture : s.capture, out, extra);
  EXPECT_EQ(run.exit_code, code) << name << ": " << run.err;
  for (const std::string& n : needles) EXPECT_NE(run.err.find(n), std::string::npos) << name << ": " << run.err;
  EXPECT_TRUE(fs::is_empty(out.dir)) << name << ": something was written to " << out.dir;
}

TEST(CliSolve, BadInputExits1NamingTheFileOrFlagAndWritesNothing) {
  const Shot& s = shot();
  const fs::path missing = s.dir / "no_such.capture.json";
  expect_refused("missing_capture", 1, {}, {missing.string()}, &missing);

  Json capture = read_json(s.capture);
  ASSERT_FALSE(capture["frames"][0]["curves"].empty());
  capture["frames"][0]["curves"][0]["camera"] = "hmc_nowhere";
  const fs::path unknown_camera = s.dir / "unknown_camera.capture.json";
  write_json(unknown_camera, capture);
  expect_refused("curve_camera", 1, {}, {unknown_camera.string(), "hmc_nowhere"}, &unknown_camera);

  expect_refused("exclude_unknown", 1, {"--exclude-shapes", "mouthSmile_L,notAShape"}, {"--exclude-shapes", "notAShape"});
}

TEST(CliSolve, BadUsageExits2AndWritesNothing) {
  expect_refused("frames_single", 2, {"--frames", "5"}, {"--frames"});
  // A range the capture does not hold is the flag's fault, not the file's: exit 2, as `oris render --frame`.
  expect_refused("frames_before", 2, {"--frames", "95-104"}, {"--frames", shot().capture.string(), "101..112"});
  expect_refused("frames_after", 2, {"--frames", "110-113"}, {"--frames", "101..112"});
  expect_refused("frames_reversed", 2, {"--frames", "108-105"}, {"--frames", "A <= B"});
  expect_refused("frames_words", 2, {"--frames", "a-b"}, {"--frames"});
  expect_refused("threads_zero", 2, {"--threads", "0"}, {"--threads"});
  expect_refused("unknown_flag", 2, {"--bogus"}, {"--bogus"});
  expect_refused("codec_unknown", 2, {"--corrective-codec", "draco"}, {"--corrective-codec", "draco"});
  expect_refused("tolerance_zero", 2, {"--corrective-tolerance-mm", "0"}, {"--corrective-tolerance-mm"});
  expect_refused("portable_tolerance_negative", 2, {"--portable-tolerance-mm", "-1"}, {"--portable-tolerance-mm"});
  expect_refused("rank_negative", 2, {"--corrective-rank", "-3"}, {"--corrective-rank"});
  expect_refused("rank_word", 2, {"--corrective-rank", "many"}, {"--corrective-rank"});
  EXPECT_EQ(run_oris({"solve", "--help"}).exit_code, 0);
}

TEST(CliSolve, DemoWritesTheSolveAndItsMetrics) {
  const fs::path dir = oris::test::fresh_temp_dir("cli_solve_demo");
  const auto run = run_oris({"demo", "--out", dir.string()});
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  for (const char* file :
       {"performance.glb", "solved.pc2", "solve-report.json", "metrics.json", "error-per-frame.png"}) {
    ASSERT_TRUE(fs::exists(dir / file)) << file;
    EXPECT_GT(fs::file_size(dir / file), 0u) << file;
  }
  const oris::gltf::Clip clip = oris::gltf::read_clip((dir / "performance.glb").string());
  EXPECT_EQ(clip.frame_count, 90);
  EXPECT_EQ(oris::importer::read_point_cache((dir / "solved.pc2").string()).sample_count, 90);
  EXPECT_EQ(read_json(dir / "solve-report.json")["format"], "oris.solve_report");
  const Json metrics = read_json(dir / "metrics.json");
  ASSERT_TRUE(metrics["regions"].contains("face")) << metrics.dump();
  const double face_mean_mm = metrics["regions"]["face"]["mean_mm"].get<double>();
  EXPECT_GT(face_mean_mm, 0.0);  // noisy markers: not a copy of the truth
  EXPECT_LT(face_mean_mm, 1.0);  // the procedural rig solved in its own subspace
  EXPECT_EQ(slurp(dir / "error-per-frame.png").substr(1, 3), "PNG");

  // Retargeted: one clip with both nodes, the creature's own mesh and the actor's weights.
  const oris::gltf::Clip both = oris::gltf::read_clip((dir / "performance-creature.glb").string());
  ASSERT_EQ(both.node_count(), 2u);
  EXPECT_EQ(both.node(0).node_name, "actor");
  EXPECT_EQ(both.node(1).node_name, "creature");
  EXPECT_EQ(both.node(1).weights, clip.weights);
  EXPECT_NE(both.node(1).mesh.positions, clip.mesh.positions);
  EXPECT_EQ(oris::importer::read_point_cache((dir / "creature-baked.pc2").string()).sample_count, 90);
  // The renders: actor and creature differ, the speech frame differs from the smile, and the
  // override changes the picture.
  for (const char* node : {"actor", "creature"})
    for (const char* frame : {"36", "66"})
      for (const char* view : {"front", "mouth"})
        EXPECT_EQ(slurp(dir / (std::string(node) + "-" + frame + "-" + view + ".png")).substr(1, 3), "PNG")
            << node << " " << frame << " " << view;
  EXPECT_NE(slurp(dir / "actor-66-front.png"), slurp(dir / "creature-66-front.png"));
  EXPECT_NE(slurp(dir / "actor-36-front.png"), slurp(dir / "actor-66-front.png"));
  EXPECT_NE(slurp(dir / "actor-66-front.png"), slurp(dir / "actor-66-overrides.png"));
  fs::remove_all(dir);
}

}  // namespace
