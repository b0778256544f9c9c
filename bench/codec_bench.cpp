// The corrective codec of the performance clip: encode_correctives (corrective_encoder.h) with
// its defaults (0.1 mm exact stream, rank picked among 0, 8, ... 48; portable targets to 0.5 mm) on the
// per-frame correctives of a solved shot, and the runtime's CorrectiveStream::decode_frame.
//   BM_Codec_DecodeFrame/<clip>: one frame's exact correctives (C x 3 floats) decoded, cycling over the
//     frames; the clip is encoded once, outside the timing.
//   BM_Codec_Encode/<clip>/threads:N: the whole clip encoded (Gram matrix, eigen-decomposition, the
//     ranks tried, the residuals, the portable targets, every frame decoded to measure): encode_ms_per_frame
//     (wall) and encode_cpu_ms_per_frame (process CPU time, every thread).
// Clips (each skipped, saying why, when its data is missing):
//   procedural  a procedural shot solved in this process: 60 frames, every 4th of the scripted
//               performance (blinks, smiles, speech, wide open, pressed lips, lip rolls)
//   ict         the correctives of a solved ICT clip: ORIS_CODEC_CLIP, else
//               $ORIS_BENCH_CASES/ict-facecap/solve.glb (scripts/make-bench-cases.sh writes it)
//   ict_long    ORIS_CODEC_CLIP forward, backward, forward in memory when ORIS_CODEC_CLIP is set; else
//               $ORIS_BENCH_CASES/ict-facecap-long/solve.glb when present; else ict-facecap's solve
//               forward, backward, forward (the label says which)
// Counters: bytes_per_frame (exact stream bytes / frames; the vertex index list is left out), ratio_to_raw
// (stream bytes / (frames x C x 12)), portable_bytes_per_frame (the portable targets as sparse glTF
// morph targets: K x 14 bytes a target when #V <= 65536, else K x 16, over the frames, plus 4 bytes a
// weight a frame), max_err_mm and p99_err_mm (exact stream, per-vertex Euclidean error over every frame
// and vertex), portable_max_err_mm, rank, int16_columns, portable_rank (P, targets after the offset),
// portable_vertices (K), frames, vertices (C).
#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "oris/corrective_stream.h"
#include "oris/gltf/clip.h"
#include "oris/importer/codec/corrective_encoder.h"
#include "oris/importer/rig/procedural_face.h"
#include "oris/importer/solve/shot_solver.h"
#include "oris/importer/formats/weight_columns.h"
#include "oris/synth/synth_script.h"
#include "oris/synth/synthesize.h"

using namespace oris::importer;

namespace {

// A shot's per-frame corrective deltas.
struct Correctives {
  std::string label;               // where they come from
  int frames = 0;
  int mesh_vertices = 0;           // #V of the clip's mesh
  std::vector<uint32_t> vertices;  // C mesh indices
  std::vector<float> deltas;       // frames x C x 3, metres
};

// Reads a clip's correctives; a "pca_residual" clip is decoded (then already within its tolerance).
Correctives read_clip_correctives(const std::string& path) {
  const oris::gltf::Clip clip = oris::gltf::read_clip(path);
  if (!clip.correctives) throw std::runtime_error(path + ": the clip has no ORIS_corrective_deltas");
  Correctives c;
  c.label = path;
  c.frames = clip.frame_count;
  c.mesh_vertices = int(clip.mesh.positions.size() / 3);
  c.vertices = clip.correctives->vertices;
  if (clip.correctives->codec == oris::gltf::CorrectiveCodec::kRaw) {
    c.deltas = clip.correctives->deltas;
    return c;
  }
  oris::CorrectiveStream stream;
  std::string error;
  const std::string& bytes = clip.correctives->stream;
  if (!stream.parse(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), &error))
    throw std::runtime_error(path + ": " + error);
  const size_t floats = c.vertices.size() * 3;
  c.deltas.resize(size_t(c.frames) * floats);
  for (int f = 0; f < c.frames; ++f) stream.decode_frame(f, c.deltas.data() + size_t(f) * floats);
  c.label += std::string(" (decoded ") + oris::gltf::corrective_codec_name(clip.correctives->codec) + ")";
  return c;
}

Correctives forward_backward_forward(const Correctives& in) {
  Correctives out = in;
  out.label = in.label + " forward, backward, forward";
  out.frames = 3 * in.frames;
  const size_t floats = in.vertices.size() * 3;
  out.deltas.clear();
  out.deltas.reserve(in.deltas.size() * 3);
  const auto frame = [&](int f) { return in.deltas.begin() + std::ptrdiff_t(size_t(f) * floats); };
  for (int f = 0; f < in.frames; ++f) out.deltas.insert(out.deltas.end(), frame(f), frame(f + 1));
  for (int f = in.frames - 1; f >= 0; --f) out.deltas.insert(out.deltas.end(), frame(f), frame(f + 1));
  for (int f = 0; f < in.frames; ++f) out.deltas.insert(out.deltas.end(), frame(f), frame(f + 1));
  return out;
}

Correctives solve_procedural_shot() {
  using namespace oris;
  const BlendshapeRig rig = make_procedural_face();
  const RigDescription desc = annotate_procedural(rig);
  const WeightsTable script = synth::scripted_performance();
  const Eigen::MatrixXd all = rig_weights_from_table(script, map_weight_columns(script.names, rig), rig.shape_count());
  constexpr int kFrames = 60, kStride = 4;
  Eigen::MatrixXd weights(kFrames, all.cols());
  std::vector<int> numbers;
  for (int i = 0; i < kFrames; ++i) {
    weights.row(i) = all.row((i * kStride) % all.rows());
    numbers.push_back(i + 1);
  }
  const synth::SynthScene scene = synth::make_synth_scene(rig, desc, {}, "procedural");
  synth::SynthOptions synth_options;
  synth_options.threads = 2;
  const Capture capture = synth::synthesize_capture(scene, weights, numbers, 30.0, synth_options);
  SolveOptions options;
  options.threads = 2;
  ShotSolver solver(rig, desc, capture, options);
  Correctives c;
  c.label = "procedural: 60 frames (every 4th of the scripted performance) solved in process";
  c.frames = kFrames;
  c.mesh_vertices = rig.vertex_count();
  for (int v : solver.corrective_vertices()) c.vertices.push_back(uint32_t(v));
  ShotState state;
  solver.solve(1, kFrames, state, [&](FrameSolve& r) {
    for (Eigen::Index i = 0; i < r.corrective.rows(); ++i)
      for (int k = 0; k < 3; ++k) c.deltas.push_back(float(r.corrective(i, k) * desc.unit_m));
  });
  return c;
}

std::string bench_case(const std::string& name) {
  const char* cases = std::getenv("ORIS_BENCH_CASES");
  return cases && *cases ? (std::filesystem::path(cases) / name / "solve.glb").string() : std::string();
}

// The correctives of `clip` (procedural, ict, ict_long), loaded once; throws saying what is missing.
const Correctives& correctives(const std::string& clip) {
  static std::map<std::string, Correctives> cache;
  if (auto it = cache.find(clip); it != cache.end()) return it->second;
  Correctives c;
  const char* env = std::getenv("ORIS_CODEC_CLIP");
  const std::string chosen = env && *env ? env : bench_case("ict-facecap");
  if (clip == "procedural") {
    c = solve_procedural_shot();
  } else if (clip == "ict_long" && !(env && *env) && std::filesystem::exists(bench_case("ict-facecap-long"))) {
    c = read_clip_correctives(bench_case("ict-facecap-long"));
  } else {
    if (chosen.empty() || !std::filesystem::exists(chosen))
      throw std::runtime_error("set ORIS_CODEC_CLIP to a solved clip .glb with correctives, or ORIS_BENCH_CASES to "
                               "the folder of scripts/make-bench-cases.sh (ict-facecap/solve.glb)" +
                               (chosen.empty() ? std::string() : "; not found: " + chosen));
    c = read_clip_correctives(chosen);
    if (clip == "ict_long") c = forward_backward_forward(c);
  }
  return cache.emplace(clip, std::move(c)).first->second;
}

struct Encoded {
  oris::importer::EncodedCorrectives result;
  oris::CorrectiveStream stream;
};

// The clip encoded with the defaults (once per clip, for the decode benchmark).
const Encoded& encoded(const std::string& clip) {
  static std::map<std::string, std::unique_ptr<Encoded>> cache;
  if (auto it = cache.find(clip); it != cache.end()) return *it->second;
  const Correctives& c = correctives(clip);
  auto e = std::make_unique<Encoded>();
  e->result = oris::importer::encode_correctives(c.vertices, c.frames, c.deltas);
  std::string error;
  const std::string& bytes = e->result.stream;
  if (!e->stream.parse(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), &error))
    throw std::runtime_error("the encoded stream does not parse: " + error);
  return *cache.emplace(clip, std::move(e)).first->second;
}

void report(benchmark::State& state, const Correctives& c, const oris::importer::EncodedCorrectives& e) {
  const double frames = c.frames;
  const double count = double(c.vertices.size());
  const double targets = double(e.portable.deltas.size());
  const double k = double(e.portable.vertices.size());
  const double bytes_per_entry = c.mesh_vertices <= 65536 ? 14.0 : 16.0;  // index + 3 floats
  state.counters["bytes_per_frame"] = double(e.stream.size()) / frames;
  state.counters["ratio_to_raw"] = double(e.stream.size()) / (frames * count * 12.0);
  state.counters["portable_bytes_per_frame"] = targets * k * bytes_per_entry / frames + 4.0 * targets;
  state.counters["max_err_mm"] = e.max_error_mm;
  state.counters["p99_err_mm"] = e.p99_error_mm;
  state.counters["portable_max_err_mm"] = e.portable.max_error_mm;
  state.counters["rank"] = e.rank;
  state.counters["int16_columns"] = e.int16_columns;
  state.counters["portable_rank"] = targets > 0 ? targets - 1 : 0;
  state.counters["portable_vertices"] = k;
  state.counters["frames"] = frames;
  state.counters["vertices"] = count;
  state.SetLabel(c.label);
}

void BM_Codec_DecodeFrame(benchmark::State& state, const std::string& clip) {
  const Correctives* c = nullptr;
  const Encoded* e = nullptr;
  try {
    c = &correctives(clip);
    e = &encoded(clip);
  } catch (const std::exception& error) {
    state.SkipWithError(error.what());
    return;
  }
  std::vector<float> out(c->vertices.size() * 3);
  int frame = 0;
  for (auto _ : state) {
    e->stream.decode_frame(frame, out.data());
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
    if (++frame == c->frames) frame = 0;
  }
  report(state, *c, e->result);
}

void BM_Codec_Encode(benchmark::State& state, const std::string& clip) {
  const Correctives* c = nullptr;
  try {
    c = &correctives(clip);
  } catch (const std::exception& error) {
    state.SkipWithError(error.what());
    return;
  }
  oris::importer::CorrectiveEncodeOptions options;
  options.threads = int(state.range(0));
  oris::importer::EncodedCorrectives e;
  double seconds = 0, cpu_seconds = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    const std::clock_t cpu_start = std::clock();
    e = oris::importer::encode_correctives(c->vertices, c->frames, c->deltas, options);
    cpu_seconds += double(std::clock() - cpu_start) / CLOCKS_PER_SEC;
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    benchmark::DoNotOptimize(e.stream.data());
  }
  report(state, *c, e);
  const double frames = double(state.iterations()) * c->frames;
  state.counters["encode_ms_per_frame"] = seconds * 1e3 / frames;
  state.counters["encode_cpu_ms_per_frame"] = cpu_seconds * 1e3 / frames;  // all threads
}

const bool kRegistered = [] {
  for (const std::string clip : {"procedural", "ict", "ict_long"}) {
    benchmark::RegisterBenchmark(("BM_Codec_DecodeFrame/" + clip).c_str(),
                                 [clip](benchmark::State& s) { BM_Codec_DecodeFrame(s, clip); })
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("BM_Codec_Encode/" + clip).c_str(),
                                 [clip](benchmark::State& s) { BM_Codec_Encode(s, clip); })
        ->ArgName("threads")
        ->Arg(1)
        ->Arg(2)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  }
  return true;
}();

}  // namespace
