// The runtime's frame: sampling + overrides + blendshapes + correctives + positions and
// normals, one thread, through oris::runtime::Player into caller buffers.
//   BM_Runtime_EvaluateFrame/procedural: the procedural face (importer), synthetic weights (every
//     target non-zero in every frame: the worst case), 3 override layers, a synthetic exact corrective
//     stream (build_corrective_stream, rank 48, all int8 columns: what importer/codec/src/corrective_encoder.cpp
//     picks on the real ICT clips is rank 32 (ict-facecap) to 48 (ict-facecap-long) with no int16
//     column, so rank 48 is the real worst case; ~2% of the corrective vertices with a residual entry
//     per frame; ORIS_BENCH_INT16_COLUMNS=16 gives the older 16 int16 + 32 int8 stream) on the rig's
//     corrective vertices; whole frames, so
//     each iteration decodes one corrective frame (the next sample: the two-frame cache never hits).
//   .../procedural_between: the same at half frames stepping one frame: each iteration blends two
//     frames, one of them cached (steady playback); BM_Runtime_DecodeCorrectiveFrame is one decode,
//     the extra cost of a random-access fractional time.
//   .../ict: ICT-FaceKit (ORIS_ICT_RIG=<build>/data/ict/ict.rig.json, its glb read with
//     oris::gltf::read_gltf_mesh; made by `ctest -R data.ict`), skipped with a message without it.
//   BM_Runtime_NaiveDense/...: the same frame with a naive dense loop over every target and vertex
//     (no sparsity, no skipped targets) and normals recomputed from every triangle.
//   BM_Runtime_MemcpyBandwidth/...: memcpy of the bytes one frame must touch (half read, half written).
// Counters of EvaluateFrame: MB_touched (the bytes a frame must read or write once: neutral, the
// non-zero targets' deltas (NodeLayout's int16, int8 and float runs), the stream's mean and
// basis and one frame's coefficients and residual, the corrective vertex list, positions out, the
// moving triangles, neutral and static normal sums, normals out), copy_GBps (memcpy rate on buffers of that size, measured in the same run),
// bound_us = MB_touched / copy rate, x_bound = time / bound_us; times are this thread's CPU time (the
// "CPU" column), so a shared machine inflates them less than wall time.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <time.h>  // clock_gettime (POSIX)

#include "oris/gltf/gltf_mesh.h"
#include "oris/importer/rig/procedural_face.h"
#include "oris/importer/formats/rig_description_io.h"
#include "oris/importer/formats/rig_gltf_io.h"
#include "oris/runtime/apply_overrides_job.h"
#include "oris/runtime/player.h"
#include "oris/runtime/sample_weights_job.h"

// runtime/src (oris_runtime_internal): the synthetic stream's writer, the layout's sizes for the counters
#include "corrective_stream_writer.h"
#include "node_layout.h"

using namespace oris::importer;

namespace {

using namespace oris::runtime;

constexpr int kFrames = 120;
constexpr double kFps = 30;
constexpr uint32_t kRank = 48;

// int16 columns of the synthetic stream: 0 (the encoder's choice on real clips) unless
// ORIS_BENCH_INT16_COLUMNS says otherwise (at most kRank).
uint32_t int16_columns() {
  const char* text = std::getenv("ORIS_BENCH_INT16_COLUMNS");
  if (!text) return 0;
  const long columns = std::strtol(text, nullptr, 10);
  return columns < 0 ? 0 : uint32_t(std::min<long>(columns, long(kRank)));
}

struct Case {
  std::shared_ptr<const Clip> clip;
  std::vector<std::vector<float>> dense;  // #T of #V x 3 (the naive loop's input)
  oris::Overrides overrides;
  size_t touched_bytes = 0;
  double copy_bytes_per_s = 0;
};

// Smooth weights in [0.05, 0.95], every target non-zero in every frame.
WeightTrack synthetic_weights(size_t targets) {
  WeightTrack track;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> phase(0, 6.283), rate(0.05, 0.4);
  std::vector<double> p(targets), r(targets);
  for (size_t k = 0; k < targets; ++k) p[k] = phase(rng), r[k] = rate(rng);
  for (int i = 0; i < kFrames; ++i) {
    track.times.push_back(float(i / kFps));
    for (size_t k = 0; k < targets; ++k) track.values.push_back(float(0.5 + 0.45 * std::sin(p[k] + r[k] * i)));
  }
  return track;
}

// A parsed stream of kFrames frames on `vertices` vertices (deltas of about a millimetre).
oris::CorrectiveStream synthetic_stream(uint32_t vertices) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> i16(-32767, 32767), i8(-127, 127), q(-2, 2), pick(0, int(vertices) - 1);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  const uint32_t int16_count = int16_columns();
  const size_t floats = 3 * size_t(vertices);
  std::vector<float> mean(floats), scale(kRank), coefficients(size_t(kFrames) * kRank);
  for (float& m : mean) m = 0.0005f * unit(rng);
  for (uint32_t k = 0; k < kRank; ++k) scale[k] = (k < int16_count ? 0.001f / 32767 : 0.0002f / 127) / float(k + 1);
  std::vector<int16_t> basis16(int16_count * floats);
  std::vector<int8_t> basis8((kRank - int16_count) * floats);
  for (int16_t& b : basis16) b = int16_t(i16(rng));
  for (int8_t& b : basis8) b = int8_t(i8(rng));
  for (float& c : coefficients) c = unit(rng);
  std::vector<uint32_t> offsets{0};
  std::vector<uint8_t> residual;
  for (int f = 0; f < kFrames; ++f) {
    std::vector<int32_t> rounded(floats, 0);
    for (uint32_t e = 0; e < vertices / 50; ++e) rounded[size_t(pick(rng)) * 3 + e % 3] = q(rng);
    oris::append_frame_residual(rounded, residual);
    offsets.push_back(uint32_t(residual.size()));
  }
  const std::string bytes = oris::build_corrective_stream(kFrames, vertices, int16_count, 2e-5f, mean, scale, basis16,
                                                          basis8, coefficients, offsets, residual);
  oris::CorrectiveStream stream;
  std::string error;
  if (!stream.parse(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), &error))
    throw std::runtime_error("synthetic stream: " + error);
  return stream;
}

oris::Overrides synthetic_overrides(const std::vector<std::string>& targets) {
  oris::Overrides o;
  o.corrective_amount = 0.9;
  oris::OverrideLayer blink{"blink", "actor", {}}, scale{"scale", "", {}}, mute{"mute", "", {}};
  for (size_t k = 0; k < targets.size(); k += 9) {
    oris::WeightOverride w;
    w.target = targets[k];
    w.value = 1.0;
    w.frames = std::array<int, 2>{20, 80};
    w.fade = {5, 5};
    blink.overrides.push_back(w);
  }
  for (size_t k = 1; k < targets.size(); k += 7)
    scale.overrides.push_back({targets[k], oris::OverrideMode::kMultiply, 0.8, 0.5, std::nullopt, {0, 0}});
  mute.overrides.push_back({targets.back(), oris::OverrideMode::kMute, 0.0, 0.25, std::nullopt, {0, 0}});
  o.layers = {blink, scale, mute};
  return o;
}

size_t touched_bytes(const Clip& clip) {
  const ClipNode& n = clip.node(0);
  const NodeLayout& l = node_layout(n);
  const oris::CorrectiveStream& s = n.correctives().stream;
  const size_t v = n.vertex_count(), c = n.corrective_vertex_count();
  size_t bytes = 12 * v + l.run_codes.size() * sizeof(int16_t) + l.run_codes8.size() +
                 l.float_run_deltas.size() * sizeof(float) +
                 (l.runs.size() + l.runs8.size() + l.float_runs.size()) * sizeof(NodeLayout::Run);  // every target active
  bytes += 12 * c + size_t(s.int16_columns()) * 6 * c + size_t(s.rank() - s.int16_columns()) * 3 * c + 4 * size_t(s.rank());
  bytes += s.residual_bytes() / size_t(s.frame_count()) + 4 * c;  // one frame's residual, the vertex list
  bytes += 12 * v;                                                  // positions out
  bytes += 4 * (l.moving_quads.size() + l.moving_triangles.size()) + 12 * v + 12 * l.normal_vertices.size() + 12 * v;  // normals
  return bytes;
}

// This thread's CPU time, seconds (the bench machine may be shared: CPU time, like the "CPU" column).
double thread_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// memcpy rate (bytes read + written per CPU second) on buffers that together hold `bytes`.
double copy_rate(size_t bytes) {
  const size_t half = bytes / 2;
  std::vector<char> a(half, 1), b(half, 2);
  int repeats = 0;
  const double start = thread_seconds();
  double seconds = 0;
  while (seconds < 0.2) {
    std::memcpy(repeats % 2 ? a.data() : b.data(), repeats % 2 ? b.data() : a.data(), half);
    benchmark::ClobberMemory();
    ++repeats;
    seconds = thread_seconds() - start;
  }
  return double(repeats) * 2 * double(half) / seconds;
}

Case make_case(const std::vector<float>& positions_m, const std::vector<uint32_t>& triangles,
               const std::vector<std::string>& names, std::vector<std::vector<float>> dense_m,
               std::vector<uint32_t> corrective_vertices) {
  ClipData data;
  data.fps = kFps;
  data.frame_count = kFrames;
  NodeData node;
  node.name = "actor";
  node.positions = positions_m;
  node.triangles = triangles;
  node.targets = sparse_morph_targets(names, dense_m);
  node.weights = synthetic_weights(names.size());
  node.correctives.stream = synthetic_stream(uint32_t(corrective_vertices.size()));
  node.correctives.vertices = std::move(corrective_vertices);
  data.nodes.push_back(std::move(node));
  std::string error;
  Case c;
  c.clip = Clip::create(std::move(data), &error);
  if (!c.clip) throw std::runtime_error("runtime bench clip: " + error);
  c.dense = std::move(dense_m);
  c.overrides = synthetic_overrides(names);
  c.touched_bytes = touched_bytes(*c.clip);
  c.copy_bytes_per_s = copy_rate(c.touched_bytes);
  return c;
}

std::vector<uint32_t> to_u32(const std::vector<int>& v) { return std::vector<uint32_t>(v.begin(), v.end()); }

const Case& procedural_case() {
  static const Case c = [] {
    const oris::importer::BlendshapeRig rig = oris::importer::make_procedural_face();
    const oris::importer::RigDescription desc = oris::importer::annotate_procedural(rig);
    const oris::gltf::GltfMesh mesh = oris::importer::rig_gltf_mesh(rig, rig.unit_m, "actor", "procedural");
    std::vector<uint32_t> cv;
    if (desc.corrective_vertices)
      cv = to_u32(*desc.corrective_vertices);
    else
      for (uint32_t v = 0; v < mesh.vertex_count(); ++v) cv.push_back(v);
    return make_case(mesh.positions, mesh.indices, mesh.target_names, mesh.target_deltas, std::move(cv));
  }();
  return c;
}

// nullptr without ORIS_ICT_RIG.
const Case* ict_case() {
  static const std::unique_ptr<Case> c = []() -> std::unique_ptr<Case> {
    const char* rig_path = std::getenv("ORIS_ICT_RIG");
    if (!rig_path || !std::filesystem::exists(rig_path)) return nullptr;
    const oris::importer::RigDescription desc = oris::importer::read_rig_description(rig_path);
    const std::filesystem::path glb = std::filesystem::path(rig_path).parent_path() / desc.mesh;
    oris::gltf::GltfMesh mesh = oris::gltf::read_gltf_mesh(glb.string(), desc.mesh_name);
    const float scale = float(mesh.unit_m.value_or(desc.unit_m));
    for (float& p : mesh.positions) p *= scale;
    for (auto& d : mesh.target_deltas)
      for (float& x : d) x *= scale;
    std::vector<uint32_t> cv;
    if (desc.corrective_vertices)
      cv = to_u32(*desc.corrective_vertices);
    else
      for (uint32_t v = 0; v < mesh.vertex_count(); ++v) cv.push_back(v);
    return std::make_unique<Case>(make_case(mesh.positions, mesh.indices, mesh.target_names,
                                            std::move(mesh.target_deltas), std::move(cv)));
  }();
  return c.get();
}

const char* const kIctMissing =
    "set ORIS_ICT_RIG to an ict.rig.json (ctest -R data.ict makes build/<dir>/data/ict/; the glb beside it)";

const Case* pick(int which) { return which == 0 ? &procedural_case() : ict_case(); }

void set_case_counters(benchmark::State& state, const Case& c) {
  const ClipNode& n = c.clip->node(0);
  state.counters["vertices"] = double(n.vertex_count());
  state.counters["targets"] = double(n.target_count());
  state.counters["corrective_vertices"] = double(n.corrective_vertex_count());
  state.counters["moving_triangles"] = double(node_layout(n).moving_triangle_count());
  state.counters["moving_quads"] = double(node_layout(n).moving_quads.size() / 4);
  state.counters["codes16"] = double(node_layout(n).run_codes.size());
  state.counters["codes8"] = double(node_layout(n).run_codes8.size());
  state.counters["codes32"] = double(node_layout(n).float_run_deltas.size());
  state.counters["runs"] = double(node_layout(n).runs.size() + node_layout(n).runs8.size() + node_layout(n).float_runs.size());
  state.counters["normal_vertices"] = double(node_layout(n).normal_vertices.size());
}

// `half`: evaluate at half frames (two corrective frames blended, one cached).
void run_evaluate_frame(benchmark::State& state, int which, bool half) {
  const Case* c = pick(which);
  if (!c) {
    state.SkipWithError(kIctMissing);
    return;
  }
  Player player(c->clip, 0);
  std::string error;
  if (!player.set_overrides(c->overrides, &error)) {
    state.SkipWithError(error.c_str());
    return;
  }
  const size_t v = player.vertex_count();
  std::vector<float> positions(3 * v), normals(3 * v);
  int frame = 0;
  const double start = thread_seconds();
  for (auto _ : state) {
    const double time = (frame + (half ? 0.5 : 0.0)) / kFps;
    frame = (frame + 1) % (kFrames - 1);
    if (!player.evaluate(time, StridedSpan<float>::packed(Span<float>(positions)),
                         StridedSpan<float>::packed(Span<float>(normals)))) {
      state.SkipWithError("evaluate failed");
      return;
    }
    benchmark::DoNotOptimize(positions.data());
    benchmark::DoNotOptimize(normals.data());
    benchmark::ClobberMemory();
  }
  const double seconds = thread_seconds() - start;
  const double frame_us = 1e6 * seconds / double(state.iterations());
  const double bound_us = 1e6 * double(c->touched_bytes) / c->copy_bytes_per_s;
  set_case_counters(state, *c);
  state.counters["MB_touched"] = double(c->touched_bytes) / 1e6;
  state.counters["copy_GBps"] = c->copy_bytes_per_s / 1e9;
  state.counters["bound_us"] = bound_us;
  state.counters["x_bound"] = frame_us / bound_us;
  state.counters["decodes_per_frame"] = double(player.corrective_decodes()) / double(state.iterations());
}

template <int Which>
void BM_Runtime_EvaluateFrame(benchmark::State& state) { run_evaluate_frame(state, Which, false); }
BENCHMARK(BM_Runtime_EvaluateFrame<0>)->Name("BM_Runtime_EvaluateFrame/procedural")->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Runtime_EvaluateFrame<1>)->Name("BM_Runtime_EvaluateFrame/ict")->Unit(benchmark::kMicrosecond);

template <int Which>
void BM_Runtime_EvaluateFrameBetween(benchmark::State& state) { run_evaluate_frame(state, Which, true); }
BENCHMARK(BM_Runtime_EvaluateFrameBetween<0>)->Name("BM_Runtime_EvaluateFrame/procedural_between")->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Runtime_EvaluateFrameBetween<1>)->Name("BM_Runtime_EvaluateFrame/ict_between")->Unit(benchmark::kMicrosecond);

template <int Which>
void BM_Runtime_DecodeCorrectiveFrame(benchmark::State& state) {
  const Case* c = pick(Which);
  if (!c) {
    state.SkipWithError(kIctMissing);
    return;
  }
  const oris::CorrectiveStream& stream = c->clip->node(0).correctives().stream;
  std::vector<float> out(3 * size_t(stream.vertex_count()));
  int frame = 0;
  for (auto _ : state) {
    stream.decode_frame(frame, out.data());
    frame = (frame + 1) % stream.frame_count();
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  set_case_counters(state, *c);
}
BENCHMARK(BM_Runtime_DecodeCorrectiveFrame<0>)->Name("BM_Runtime_DecodeCorrectiveFrame/procedural")->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Runtime_DecodeCorrectiveFrame<1>)->Name("BM_Runtime_DecodeCorrectiveFrame/ict")->Unit(benchmark::kMicrosecond);

// The naive frame: the same sampling, overrides and corrective decode, then every target over every
// vertex, and normals from every triangle.
template <int Which>
void BM_Runtime_NaiveDense(benchmark::State& state) {
  const Case* c = pick(Which);
  if (!c) {
    state.SkipWithError(kIctMissing);
    return;
  }
  const ClipNode& node = c->clip->node(0);
  CompiledOverrides compiled;
  std::string error;
  compile_overrides(c->overrides, *c->clip, 0, &compiled, &error);
  const size_t v = node.vertex_count(), t = node.target_count(), cv = node.corrective_vertex_count();
  std::vector<float> weights(t), corrective(3 * cv), positions(3 * v), normals(3 * v);
  const std::vector<float>& neutral = node.positions();
  const std::vector<uint32_t>& tris = node.triangles();
  const uint32_t* cvi = node.correctives().vertices.data();
  int frame = 0;
  for (auto _ : state) {
    const double time = frame / kFps;
    frame = (frame + 1) % (kFrames - 1);
    SampleWeightsJob{&node.weights(), time, t, Span<float>(weights)}.Run();
    ApplyOverridesJob{&compiled, c->clip->frame_at(time), Span<float>(weights)}.Run();
    node.correctives().stream.decode_frame(int(std::lround(c->clip->sample_at(time))), corrective.data());
    std::copy(neutral.begin(), neutral.end(), positions.begin());
    for (size_t k = 0; k < t; ++k) {
      const float w = weights[k];
      const float* d = c->dense[k].data();
      for (size_t j = 0; j < 3 * v; ++j) positions[j] += w * d[j];
    }
    const float amount = float(compiled.corrective_amount);
    for (size_t i = 0; i < cv; ++i)
      for (int j = 0; j < 3; ++j) positions[3 * cvi[i] + j] += amount * corrective[3 * i + j];
    std::fill(normals.begin(), normals.end(), 0.0f);
    for (size_t f = 0; f < tris.size(); f += 3) {
      const float* p0 = &positions[3 * tris[f]];
      const float* p1 = &positions[3 * tris[f + 1]];
      const float* p2 = &positions[3 * tris[f + 2]];
      const float e1[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
      const float e2[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
      const float n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
      for (int corner = 0; corner < 3; ++corner)
        for (int j = 0; j < 3; ++j) normals[3 * tris[f + corner] + j] += n[j];
    }
    for (size_t i = 0; i < v; ++i) {
      float* n = &normals[3 * i];
      const float l = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      for (int j = 0; j < 3; ++j) n[j] = l > 0 ? n[j] / l : (j == 2 ? 1.0f : 0.0f);
    }
    benchmark::DoNotOptimize(positions.data());
    benchmark::DoNotOptimize(normals.data());
    benchmark::ClobberMemory();
  }
  set_case_counters(state, *c);
}
BENCHMARK(BM_Runtime_NaiveDense<0>)->Name("BM_Runtime_NaiveDense/procedural")->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Runtime_NaiveDense<1>)->Name("BM_Runtime_NaiveDense/ict")->Unit(benchmark::kMicrosecond);

// memcpy of the bytes one frame touches: half of them read, half written.
template <int Which>
void BM_Runtime_MemcpyBandwidth(benchmark::State& state) {
  const Case* c = pick(Which);
  if (!c) {
    state.SkipWithError(kIctMissing);
    return;
  }
  const size_t half = c->touched_bytes / 2;
  std::vector<char> a(half, 1), b(half, 2);
  for (auto _ : state) {
    std::memcpy(b.data(), a.data(), half);
    benchmark::DoNotOptimize(b.data());
    benchmark::ClobberMemory();
  }
  state.counters["MB_touched"] = double(2 * half) / 1e6;
  state.SetBytesProcessed(int64_t(state.iterations()) * int64_t(2 * half));
}
BENCHMARK(BM_Runtime_MemcpyBandwidth<0>)->Name("BM_Runtime_MemcpyBandwidth/procedural")->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Runtime_MemcpyBandwidth<1>)->Name("BM_Runtime_MemcpyBandwidth/ict")->Unit(benchmark::kMicrosecond);

}  // namespace
