// Small clips for the runtime tests, built from plain values (no importer, no files).
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "corrective_stream_writer.h"  // runtime/src (oris_runtime_internal)
#include "oris/corrective_stream.h"
#include "oris/runtime/clip.h"

namespace oris::runtime::testing {

// A grid of (n + 1) x (n + 1) vertices in z = 0 (spacing 1 cm), two CCW triangles per cell.
inline NodeData grid_node(const std::string& name, int n) {
  NodeData node;
  node.name = name;
  for (int y = 0; y <= n; ++y)
    for (int x = 0; x <= n; ++x) node.positions.insert(node.positions.end(), {0.01f * x, 0.01f * y, 0.0f});
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const uint32_t a = uint32_t(y * (n + 1) + x), b = a + 1, c = a + uint32_t(n + 1), d = c + 1;
      node.triangles.insert(node.triangles.end(), {a, b, d, a, d, c});
    }
  return node;
}

// Dense random targets on `node` (#T of #V x 3): target k moves about half the vertices (the rest
// exactly zero), up to 5 mm.
inline std::vector<std::vector<float>> random_dense_targets(size_t vertex_count, size_t targets, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> delta(-0.005f, 0.005f);
  std::bernoulli_distribution moves(0.5);
  std::vector<std::vector<float>> dense(targets, std::vector<float>(3 * vertex_count, 0.0f));
  for (auto& d : dense)
    for (size_t v = 0; v < vertex_count; ++v)
      if (moves(rng))
        for (int i = 0; i < 3; ++i) d[3 * v + i] = delta(rng);
  return dense;
}

// A LINEAR track with one key per sample at (start_frame + i - origin) / fps, random weights in [0, 1]
// with some exact zeros.
inline WeightTrack random_linear_track(const ClipData& clip, size_t targets, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> weight(0.0f, 1.0f);
  WeightTrack track;
  for (int i = 0; i < clip.frame_count; ++i) {
    track.times.push_back(float((clip.start_frame + i - clip.time_origin_frame) / clip.fps));
    for (size_t k = 0; k < targets; ++k) {
      const float w = weight(rng);
      track.values.push_back(w < 0.2f ? 0.0f : w);
    }
  }
  return track;
}

// A valid corrective stream of `frames` frames on `vertices` vertices, rank `rank` (half int16, half
// int8 columns), a few residual entries per frame; deltas up to a few mm.
inline CorrectiveStream random_stream(uint32_t frames, uint32_t vertices, uint32_t rank, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> i16(-32767, 32767), i8(-127, 127), q(-2, 2), pick(0, int(vertices) - 1);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  const uint32_t floats = 3 * vertices, r16 = rank / 2;
  std::vector<float> mean(floats), scale(rank), coefficients(size_t(frames) * rank);
  for (float& m : mean) m = 0.001f * unit(rng);
  for (float& s : scale) s = 0.002f / 32767.0f;
  std::vector<int16_t> basis16(size_t(r16) * floats);
  std::vector<int8_t> basis8(size_t(rank - r16) * floats);
  for (int16_t& b : basis16) b = int16_t(i16(rng));
  for (int8_t& b : basis8) b = int8_t(i8(rng));
  for (float& c : coefficients) c = unit(rng);
  std::vector<uint32_t> offsets{0};
  std::vector<uint8_t> residual;
  for (uint32_t f = 0; f < frames; ++f) {
    std::vector<int32_t> rounded(floats, 0);
    for (int e = 0; e < 5; ++e) rounded[size_t(pick(rng)) * 3 + size_t(e % 3)] = q(rng);
    append_frame_residual(rounded, residual);
    offsets.push_back(uint32_t(residual.size()));
  }
  const std::string bytes = build_corrective_stream(frames, vertices, r16, 1e-5f, mean, scale, basis16, basis8,
                                                    coefficients, offsets, residual);
  CorrectiveStream stream;
  std::string error;
  if (!stream.parse(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), &error)) stream = CorrectiveStream();
  return stream;
}

// A clip with an "actor" (grid 12 x 12, 6 targets, stream correctives on every other vertex) and a
// "creature" (grid 8 x 8, 4 targets, raw correctives on its first 20 vertices), frames 100 .. 129 at
// 30 fps with time origin 90.
inline ClipData two_node_clip_data() {
  ClipData clip;
  clip.fps = 30;
  clip.time_origin_frame = 90;
  clip.start_frame = 100;
  clip.frame_count = 30;
  NodeData actor = grid_node("actor", 12);
  const size_t av = actor.positions.size() / 3;
  actor.targets = sparse_morph_targets({"jawOpen", "eyeBlink_L", "eyeBlink_R", "mouthSmile_L", "mouthSmile_R", "browInnerUp"},
                                       random_dense_targets(av, 6, 1));
  actor.weights = random_linear_track(clip, 6, 2);
  for (uint32_t v = 0; v < av; v += 2) actor.correctives.vertices.push_back(v);
  actor.correctives.stream = random_stream(uint32_t(clip.frame_count), uint32_t(actor.correctives.vertices.size()), 6, 3);
  NodeData creature = grid_node("creature", 8);
  const size_t cv = creature.positions.size() / 3;
  creature.targets = sparse_morph_targets({"jawOpen", "eyeBlink_L", "eyeBlink_R", "snarl"}, random_dense_targets(cv, 4, 4));
  creature.weights = random_linear_track(clip, 4, 5);
  for (uint32_t v = 0; v < 20; ++v) creature.correctives.vertices.push_back(v);
  std::mt19937 rng(6);
  std::uniform_real_distribution<float> delta(-0.002f, 0.002f);
  creature.correctives.raw.resize(size_t(clip.frame_count) * 20 * 3);
  for (float& d : creature.correctives.raw) d = delta(rng);
  clip.nodes.push_back(std::move(actor));
  clip.nodes.push_back(std::move(creature));
  return clip;
}

}  // namespace oris::runtime::testing
