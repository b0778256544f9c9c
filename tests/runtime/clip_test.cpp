// Clip::create: valid data gives a shared immutable clip; bad data gives null and a message naming the
// node and field. The derived layout (runs, changing normals) and time mapping.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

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

TEST(RuntimeClip, LayoutCoversEveryTargetEntry) {
  std::string error;
  const auto clip = Clip::create(testing::two_node_clip_data(), &error);
  ASSERT_TRUE(clip);
  const ClipNode& node = clip->node(1);
  const NodeLayout& layout = node.layout();
  const MorphTargets& t = node.targets();
  for (size_t k = 0; k < t.count(); ++k)
    for (uint32_t e = t.offsets[k]; e < t.offsets[k + 1]; ++e) {
      bool found = false;
      for (uint32_t r = layout.run_offsets[k]; r < layout.run_offsets[k + 1]; ++r) {
        const NodeLayout::Run& run = layout.runs[r];
        const uint32_t f = 3 * t.vertices[e];
        if (f >= run.first_float && f < run.first_float + run.float_count) {
          found = true;
          for (int j = 0; j < 3; ++j) EXPECT_EQ(layout.run_deltas[run.delta_offset + f - run.first_float + j], t.deltas[3 * e + j]);
        }
      }
      EXPECT_TRUE(found) << k << " " << e;
    }
  EXPECT_EQ(layout.neutral_normals.size(), 3 * node.vertex_count());
  EXPECT_NEAR(layout.neutral_normals[2], 1.0f, 1e-6);  // a flat grid in z = 0
}

}  // namespace
}  // namespace oris::runtime
