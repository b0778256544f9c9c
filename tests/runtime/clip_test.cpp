// Clip::create: valid data gives a shared immutable clip; bad data gives null and a message naming the
// node and field. The derived layout (runs, changing normals) and time mapping.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

#include "node_layout.h"  // runtime/src (oris_runtime_internal): the derived layout
#include "oris/runtime/clip.h"
#include "runtime_test_clips.h"

namespace oris::runtime {
namespace {

// The message Clip::create gives for the two-node clip after `edit`, "" when it succeeds.
std::string problem(const std::function<void(ClipData&)>& edit) {
  ClipData data = testing::two_node_clip_data();
  edit(data);
  std::string error;
  const auto clip = Clip::create(std::move(data), &error);
  EXPECT_EQ(clip == nullptr, !error.empty());
  return error;
}

TEST(RuntimeClip, ValidDataMakesAClip) {
  EXPECT_EQ(problem([](ClipData&) {}), "");
  std::string error;
  const auto clip = Clip::create(testing::two_node_clip_data(), &error);
  ASSERT_TRUE(clip);
  EXPECT_EQ(clip->node_count(), 2u);
  EXPECT_EQ(clip->find_node("creature"), 1);
  EXPECT_EQ(clip->find_node("dragon"), -1);
  EXPECT_EQ(clip->node(0).find_target("eyeBlink_R"), 2);
  EXPECT_EQ(clip->last_frame(), 129);
  // Sample i at (start + i - origin) / fps: sample 0 at 10 / 30 s.
  EXPECT_DOUBLE_EQ(clip->sample_at(10.0 / 30), 0.0);
  EXPECT_NEAR(clip->sample_at(15.5 / 30), 5.5, 1e-12);
  EXPECT_DOUBLE_EQ(clip->sample_at(-4.0), 0.0);
  EXPECT_DOUBLE_EQ(clip->sample_at(400.0), 29.0);
  EXPECT_NEAR(clip->frame_at(15.5 / 30), 105.5, 1e-12);
}

TEST(RuntimeClip, ErrorsNameTheNodeAndField) {
  const auto has = [](const std::string& message, const std::string& part) {
    return message.find(part) != std::string::npos;
  };
  EXPECT_TRUE(has(problem([](ClipData& d) { d.fps = 0; }), "fps"));
  EXPECT_TRUE(has(problem([](ClipData& d) { d.frame_count = 0; }), "frame_count"));
  EXPECT_TRUE(has(problem([](ClipData& d) { d.start_frame = 80; }), "start_frame"));
  EXPECT_TRUE(has(problem([](ClipData& d) { d.nodes[1].name = "actor"; }), "nodes[1] (actor): name"));
  EXPECT_TRUE(has(problem([](ClipData& d) { d.nodes[0].positions.pop_back(); }), "nodes[0] (actor): positions"));
  EXPECT_TRUE(has(problem([](ClipData& d) { d.nodes[0].positions[7] = std::nanf(""); }), "positions[7]"));
  EXPECT_TRUE(has(problem([](ClipData& d) { d.nodes[1].triangles[4] = 81; }), "nodes[1] (creature): triangles[4]: 81 >= vertex count 81"));
  EXPECT_TRUE(has(problem([](ClipData& d) { d.nodes[0].targets.names[2] = "jawOpen"; }), "\"jawOpen\" appears twice"));
  EXPECT_TRUE(has(problem([](ClipData& d) { d.nodes[0].targets.vertices[1] = d.nodes[0].targets.vertices[0]; }),
                  "targets.vertices[1]"));
  EXPECT_TRUE(has(problem([](ClipData& d) { d.nodes[0].targets.deltas.pop_back(); }), "targets.deltas"));
  EXPECT_TRUE(has(problem([](ClipData& d) { d.nodes[0].targets.offsets[3] = 0; }), "targets.offsets[3]"));
  EXPECT_TRUE(has(problem([](ClipData& d) { d.nodes[1].weights.values.pop_back(); }), "nodes[1] (creature): weights.values"));
  EXPECT_TRUE(has(problem([](ClipData& d) { d.nodes[1].weights.times[3] = d.nodes[1].weights.times[2]; }), "weights.times[3]"));
  EXPECT_TRUE(has(problem([](ClipData& d) { d.nodes[1].weights.interpolation = Interpolation::kCubicSpline; }),
                  "CUBICSPLINE"));
  EXPECT_TRUE(has(problem([](ClipData& d) { d.nodes[1].correctives.raw.pop_back(); }), "correctives.raw"));
  EXPECT_TRUE(has(problem([](ClipData& d) { d.nodes[1].correctives.vertices[5] = 2; }), "correctives.vertices[5]"));
  EXPECT_TRUE(has(problem([](ClipData& d) { d.frame_count = 29; d.nodes[1].correctives.raw.resize(29 * 60); }),
                  "correctives.stream: 30 frames, expected frame_count 29"));
  EXPECT_TRUE(has(problem([](ClipData& d) { d.nodes[0].correctives.vertices.pop_back(); }), "correctives.stream"));
}

// The runs reproduce every entry of every target within min(its largest |component|, 8 mm) / 65534
// (the bound NodeLayout states, computed here from the input), except entries left out at a vertex
// whose sizes add up to at most NodeLayout::kLeftOutBudgetM (1 um); the gap vertices a run fills are
// exactly zero.
TEST(RuntimeClip, LayoutReproducesEveryTargetEntryWithinTheQuantizationBound) {
  std::string error;
  const auto clip = Clip::create(testing::two_node_clip_data(), &error);
  ASSERT_TRUE(clip);
  const ClipNode& node = clip->node(1);
  const NodeLayout& layout = node_layout(node);
  const MorphTargets& t = node.targets();
  ASSERT_EQ(layout.target_max_error_m.size(), t.count());
  EXPECT_FALSE(layout.runs.empty());
  std::vector<double> left_out_m(node.vertex_count(), 0.0);  // per vertex: sizes of the entries left out
  size_t kept = 0;
  for (size_t k = 0; k < t.count(); ++k) {
    float largest = 0;
    for (size_t j = 3 * size_t(t.offsets[k]); j < 3 * size_t(t.offsets[k + 1]); ++j)
      largest = std::max(largest, std::fabs(t.deltas[j]));
    const double bound = std::min(double(largest), 8e-3) / 65534.0 * (1 + 1e-6);  // (float rounding of the scale)
    EXPECT_LE(layout.target_max_error_m[k], bound) << k;
    std::vector<float> dense(3 * node.vertex_count(), 0.0f);  // the target as the runs have it
    for (int bits : {16, 8, 32}) {
      const std::vector<NodeLayout::Run>& runs = bits == 16 ? layout.runs : bits == 8 ? layout.runs8 : layout.float_runs;
      for (const NodeLayout::Run& run : runs) {
        if (run.target != k) continue;
        ASSERT_GT(run.scale, 0.0f);
        ASSERT_LE(run.first_float + run.float_count, dense.size());
        for (uint32_t f = 0; f < run.float_count; ++f) {
          const float code = bits == 16  ? float(layout.run_codes.at(run.code_offset + f))
                             : bits == 8 ? float(layout.run_codes8.at(run.code_offset + f))
                                         : layout.float_run_deltas.at(run.code_offset + f);
          dense[run.first_float + f] += code * run.scale;  // runs of one target never overlap but in zeros
        }
      }
    }
    std::vector<char> in_target(node.vertex_count(), 0);
    for (uint32_t e = t.offsets[k]; e < t.offsets[k + 1]; ++e) {
      const uint32_t v = t.vertices[e];
      in_target[v] = 1;
      const float* d = &t.deltas[3 * size_t(e)];
      const bool is_left_out = dense[3 * v] == 0 && dense[3 * v + 1] == 0 && dense[3 * v + 2] == 0;
      if (is_left_out) {
        left_out_m[v] += std::max({std::fabs(d[0]), std::fabs(d[1]), std::fabs(d[2])});
        continue;
      }
      ++kept;
      for (int j = 0; j < 3; ++j)
        EXPECT_NEAR(dense[3 * v + j], d[j], bound + 6e-8 * std::fabs(d[j]))
            << "target " << k << " entry " << e;  // + half a float ulp of the delta (code x scale rounds)
    }
    for (size_t v = 0; v < node.vertex_count(); ++v) {
      if (in_target[v]) continue;
      for (int j = 0; j < 3; ++j) EXPECT_EQ(dense[3 * v + j], 0.0f) << "target " << k << " vertex " << v;
    }
  }
  EXPECT_GT(kept, t.vertices.size() / 2);
  for (size_t v = 0; v < node.vertex_count(); ++v) EXPECT_LE(left_out_m[v], 1e-6 * (1 + 1e-6)) << v;
  EXPECT_EQ(layout.neutral_normals.size(), 3 * node.vertex_count());
  EXPECT_NEAR(layout.neutral_normals[2], 1.0f, 1e-6);  // a flat grid in z = 0
}

// With a target's largest component over 8 mm, its coarsest step is 8 mm / 32767 (bound 1.22e-7 m): a
// small run (at most 127 steps) takes int8 codes with its own finer scale, a middle one int16 codes,
// one over 8 mm keeps its floats.
TEST(RuntimeClip, LayoutPicksInt8Int16OrFloatRunsWithinTheBound) {
  ClipData data;
  data.frame_count = 1;
  NodeData node = testing::grid_node("actor", 6);  // 49 vertices
  node.targets.names = {"t"};
  node.targets.offsets = {0, 4};
  node.targets.vertices = {0, 12, 24, 36};
  node.targets.deltas = {0.02f, 0, -0.01f,      // float run
                         1e-3f, -5e-4f, 0,      // int16 run
                         2e-5f, -1e-5f, 1e-6f,  // int8 run (<= 127 x 2.44e-7 = 3.1e-5 m)
                         3e-6f, -3e-6f, 1.5e-6f}; // int8 run, scale 3e-6 / 127 (over the 1 um left-out budget)
  node.weights.times = {0};
  node.weights.values = {1};
  data.nodes.push_back(node);
  std::string error;
  const auto clip = Clip::create(std::move(data), &error);
  ASSERT_TRUE(clip) << error;
  const NodeLayout& layout = node_layout(clip->node(0));
  const double bound = 8e-3 / 65534 * (1 + 1e-6);
  EXPECT_NEAR(layout.target_max_error_m[0], 8e-3 / 65534, 1e-12);
  struct Kind {
    const std::vector<NodeLayout::Run>& runs;
    uint32_t vertex;
  };
  ASSERT_EQ(layout.float_runs.size(), 1u);
  ASSERT_EQ(layout.runs.size(), 1u);
  ASSERT_EQ(layout.runs8.size(), 2u);
  for (const Kind& kind : {Kind{layout.float_runs, 0}, Kind{layout.runs, 12}, Kind{layout.runs8, 24}, Kind{layout.runs8, 36}}) {
    const NodeLayout::Run& run = kind.runs[kind.vertex == 36 ? 1 : 0];
    ASSERT_LE(run.first_float, 3 * kind.vertex);
    ASSERT_GE(run.first_float + run.float_count, 3 * kind.vertex + 3);
    EXPECT_LT(run.first_float + run.float_count, 3 * kind.vertex + 36);  // not the next entry's vertex
    for (uint32_t j = 0; j < 3; ++j) {
      const size_t at = run.code_offset + 3 * kind.vertex + j - run.first_float;
      const double value = &kind.runs == &layout.float_runs ? double(layout.float_run_deltas[at])
                           : &kind.runs == &layout.runs     ? layout.run_codes[at] * double(run.scale)
                                                            : layout.run_codes8[at] * double(run.scale);
      const float d = node.targets.deltas[size_t(kind.vertex / 12 * 3 + j)];
      EXPECT_NEAR(value, d, bound + 6e-8 * std::fabs(d)) << kind.vertex << " " << j;
      if (kind.vertex == 36) {
        EXPECT_NEAR(value, d, 3e-6 / 254 * (1 + 1e-5)) << j;  // its own run's step
      }
    }
  }
}

}  // namespace
}  // namespace oris::runtime
