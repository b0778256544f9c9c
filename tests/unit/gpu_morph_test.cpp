// The runtime's GPU path (gpu_morph_layout.h, gpu_morph_frame.h, gpu_morph_shaders.h) run through
// OSMesa by GpuMorphRenderer: the transform-feedback positions and normals of the procedural actor and
// its creature, at whole and fractional frames, with correctives, without them and with overrides,
// match the CPU path: positions within 1e-5 of the mesh size of Player::evaluate's, normals within 1e-4
// of EvaluateNormalsJob's on the same positions (and within 5e-3 of the Player's, whose positions may
// differ by the CPU's rounding of the deltas, amplified on the smallest triangles).
// The layout itself: deltas target-major, corrective slots, one-rings, the active list.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "oris/render/gpu_morph_renderer.h"
#include "oris/runtime/evaluate_normals_job.h"
#include "oris/runtime/gpu_morph_frame.h"
#include "oris/runtime/gpu_morph_layout.h"
#include "oris/runtime/player.h"
#include "procedural_runtime_clip.h"

namespace {

using namespace oris;
using runtime::Span;
using runtime::StridedSpan;

// The bounding box diagonal of a node's neutral, metres.
double mesh_size(const runtime::ClipNode& node) {
  float lo[3] = {1e30f, 1e30f, 1e30f}, hi[3] = {-1e30f, -1e30f, -1e30f};
  const std::vector<float>& p = node.positions();
  for (size_t i = 0; i < p.size(); ++i) {
    lo[i % 3] = std::min(lo[i % 3], p[i]);
    hi[i % 3] = std::max(hi[i % 3], p[i]);
  }
  return std::sqrt(double(hi[0] - lo[0]) * (hi[0] - lo[0]) + double(hi[1] - lo[1]) * (hi[1] - lo[1]) +
                   double(hi[2] - lo[2]) * (hi[2] - lo[2]));
}

double max_abs_difference(const std::vector<float>& a, const std::vector<float>& b) {
  double d = a.size() == b.size() ? 0.0 : INFINITY;
  for (size_t i = 0; i < std::min(a.size(), b.size()); ++i) d = std::max(d, std::fabs(double(a[i]) - double(b[i])));
  return d;
}

Overrides test_overrides() {
  Overrides o;
  o.corrective_amount = 0.5;
  OverrideLayer layer;
  layer.name = "animator";
  WeightOverride jaw;
  jaw.target = "jawOpen";
  jaw.mode = OverrideMode::kReplace;
  jaw.value = 1.0;
  jaw.amount = 0.8;
  jaw.frames = std::array<int, 2>{104, 115};
  jaw.fade = {3, 2};
  WeightOverride blink;
  blink.target = "eyeBlink_L";
  blink.mode = OverrideMode::kMute;
  WeightOverride sneer;  // a target the clip leaves at 0: it becomes active
  sneer.target = "noseSneer_R";
  sneer.mode = OverrideMode::kAdd;
  sneer.value = 0.6;
  layer.overrides = {jaw, blink, sneer};
  o.layers.push_back(layer);
  return o;
}

struct Case {
  const char* name;
  bool correctives;
  bool overrides;
};

// GPU against CPU on every listed sample of `node`; returns the largest differences seen.
struct Worst {
  double position = 0, normal = 0, normal_player = 0;
};

void compare_node(const char* node_name, const Case& c, Worst* worst) {
  const std::shared_ptr<const runtime::Clip> clip = test::procedural_runtime_clip();
  const size_t node = size_t(clip->find_node(node_name));
  ASSERT_LT(node, clip->node_count());
  render::OffscreenContext gl(64, 64);
  render::GpuMorphRenderer gpu(gl, clip->node(node));
  runtime::GpuMorphFrame frame(clip, node);
  runtime::Player player(clip, node);
  frame.set_correctives_enabled(c.correctives);
  player.set_correctives_enabled(c.correctives);
  if (c.overrides) {
    std::string error;
    ASSERT_TRUE(frame.set_overrides(test_overrides(), &error)) << error;
    ASSERT_TRUE(player.set_overrides(test_overrides(), &error)) << error;
  }
  const size_t nv = clip->node(node).vertex_count();
  const double size = mesh_size(clip->node(node));
  std::vector<float> cpu_p(nv * 3), cpu_n(nv * 3), gpu_p, gpu_n, job_n(nv * 3);
  double moved = 0.0;
  for (double sample : {0.0, 3.0, 7.5, 12.0, 13.25, 17.0, 23.0}) {
    const double t = sample / clip->fps();
    ASSERT_TRUE(player.evaluate(t, StridedSpan<float>::packed(Span<float>(cpu_p)),
                                StridedSpan<float>::packed(Span<float>(cpu_n))));
    ASSERT_TRUE(frame.evaluate(t));
    EXPECT_EQ(frame.corrective().empty(), !c.correctives) << c.name;
    EXPECT_LT(frame.active_targets().size(), clip->node(node).target_count());  // most shapes are at 0
    gpu.morph(frame);
    gpu.read_back(&gpu_p, &gpu_n);
    // Pass 2 against the CPU's normals job on pass 1's own positions: the same arithmetic, so they
    // agree to float rounding whatever the positions.
    runtime::EvaluateNormalsJob job{&clip->node(node), StridedSpan<const float>::packed(Span<const float>(gpu_p)),
                                    StridedSpan<float>::packed(Span<float>(job_n)), Span<float>()};
    ASSERT_TRUE(job.Run());
    const double dp = max_abs_difference(cpu_p, gpu_p), dn = max_abs_difference(job_n, gpu_n),
                 dn_player = max_abs_difference(cpu_n, gpu_n);
    EXPECT_LE(dp, 1e-5 * size) << node_name << " " << c.name << " sample " << sample;
    EXPECT_LE(dn, 1e-4) << node_name << " " << c.name << " sample " << sample;
    // Against the Player's normals the positions' difference (the CPU may round the deltas:
    // runtime/src/node_layout.h) is amplified on the smallest triangles; still a fraction of a degree.
    EXPECT_LE(dn_player, 5e-3) << node_name << " " << c.name << " sample " << sample;
    worst->position = std::max(worst->position, dp / size);
    worst->normal = std::max(worst->normal, dn);
    worst->normal_player = std::max(worst->normal_player, dn_player);
    moved = std::max(moved, max_abs_difference(gpu_p, clip->node(node).positions()));
  }
  EXPECT_GT(moved, 2e-3) << "the clip should move the mesh by millimetres";
}

TEST(GpuMorph, TransformFeedbackMatchesThePlayerOnActorAndCreature) {
  Worst worst;
  for (const char* node : {"actor", "creature"})
    for (const Case& c : {Case{"correctives", true, false}, Case{"no correctives", false, false},
                          Case{"overrides", true, true}})
      compare_node(node, c, &worst);
  std::printf("GPU vs CPU: positions at most %.3g of the mesh size; normals at most %.3g from EvaluateNormalsJob on "
              "the same positions, %.3g from the Player's\n",
              worst.position, worst.normal, worst.normal_player);
}

TEST(GpuMorph, CorrectiveMovesOnlyTheCorrectiveVertices) {
  const std::shared_ptr<const runtime::Clip> clip = test::procedural_runtime_clip();
  render::OffscreenContext gl(64, 64);
  render::GpuMorphRenderer gpu(gl, clip->node(0));
  runtime::GpuMorphFrame frame(clip, 0);
  ASSERT_TRUE(frame.evaluate(5.0 / clip->fps()));
  std::vector<float> with_p, with_n, without_p, without_n;
  gpu.morph(frame);
  gpu.read_back(&with_p, &with_n);
  gpu.morph(frame.active_targets(), {});
  gpu.read_back(&without_p, &without_n);
  const runtime::GpuMorphLayout& l = gpu.layout();
  double on_slots = 0, elsewhere = 0;
  for (size_t v = 0; v < l.vertex_count; ++v)
    for (size_t c = 0; c < 3; ++c) {
      const double d = std::fabs(double(with_p[v * 3 + c]) - without_p[v * 3 + c]);
      double& worst = l.corrective_slots[v] >= 0 ? on_slots : elsewhere;
      worst = std::max(worst, d);
    }
  EXPECT_GT(on_slots, 5e-4);
  EXPECT_EQ(elsewhere, 0.0);
}

TEST(GpuMorphLayout, DeltasAreTargetMajorAndRingsListEveryCorner) {
  const std::shared_ptr<const runtime::Clip> clip = test::procedural_runtime_clip();
  const runtime::ClipNode& node = clip->node(0);
  const runtime::GpuMorphLayout l = runtime::build_gpu_morph_layout(node);
  const size_t nv = node.vertex_count();
  ASSERT_EQ(l.deltas.size(), node.target_count() * nv * 3);
  const runtime::MorphTargets& t = node.targets();
  for (size_t k = 0; k < node.target_count(); k += 7)
    for (uint32_t e = t.offsets[k]; e < t.offsets[k + 1]; e += 13)
      for (size_t c = 0; c < 3; ++c) EXPECT_EQ(l.deltas[(k * nv + t.vertices[e]) * 3 + c], t.deltas[size_t(e) * 3 + c]);
  size_t corners = 0;
  for (size_t v = 0; v < nv; ++v) {
    const int32_t first = l.ring_ranges[v * 2], count = l.ring_ranges[v * 2 + 1];
    corners += size_t(count);
    for (int32_t i = 0; i < count; ++i) {
      const size_t f = size_t(l.ring_triangles[size_t(first + i)]);
      ASSERT_LT(f, node.triangle_count());
      EXPECT_TRUE(l.triangles[f * 3] == v || l.triangles[f * 3 + 1] == v || l.triangles[f * 3 + 2] == v);
    }
  }
  EXPECT_EQ(corners, 3 * node.triangle_count());
  const std::vector<uint32_t>& cv = node.correctives().vertices;
  ASSERT_FALSE(cv.empty());
  EXPECT_EQ(l.corrective_slots[cv[3]], 3);
  EXPECT_EQ(std::count_if(l.corrective_slots.begin(), l.corrective_slots.end(), [](int32_t s) { return s >= 0; }),
            std::ptrdiff_t(cv.size()));
  EXPECT_EQ(l.gpu_bytes(), 4 * (3 * nv + 3 * nv * node.target_count() + nv + 2 * nv + 6 * node.triangle_count()));
}

TEST(GpuMorphLayout, ActiveTargetsKeepWeightsAboveEpsilonInOrder) {
  const std::vector<float> w = {0.0f, 0.5f, -0.25f, 1e-9f, 0.0f, 1.0f};
  std::vector<runtime::GpuActiveTarget> out(w.size());
  const size_t n = runtime::gpu_active_targets(Span<const float>(w), Span<runtime::GpuActiveTarget>(out));
  ASSERT_EQ(n, 3u);
  EXPECT_EQ(out[0].target, 1u);
  EXPECT_EQ(out[0].weight, 0.5f);
  EXPECT_EQ(out[1].target, 2u);
  EXPECT_EQ(out[1].weight, -0.25f);
  EXPECT_EQ(out[2].target, 5u);
  std::vector<runtime::GpuActiveTarget> small(2);
  EXPECT_EQ(runtime::gpu_active_targets(Span<const float>(w), Span<runtime::GpuActiveTarget>(small)), 0u);
}

}  // namespace
