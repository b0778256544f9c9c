// Positions against a brute-force dense sum in double, strided buffers, correctives (blend of the two
// neighbouring frames), normals of a known mesh, and the player chaining the jobs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "node_layout.h"  // runtime/src (oris_runtime_internal): the moving triangles
#include "oris/runtime/apply_overrides_job.h"
#include "oris/runtime/decode_correctives_job.h"
#include "oris/runtime/evaluate_normals_job.h"
#include "oris/runtime/evaluate_positions_job.h"
#include "oris/runtime/player.h"
#include "oris/runtime/sample_weights_job.h"
#include "runtime_test_clips.h"

namespace oris::runtime {
namespace {

using testing::grid_node;
using testing::random_dense_targets;
using testing::two_node_clip_data;

std::shared_ptr<const Clip> make_clip(ClipData data) {
  std::string error;
  auto clip = Clip::create(std::move(data), &error);
  EXPECT_TRUE(clip) << error;
  return clip;
}

TEST(RuntimeEvaluate, PositionsMatchABruteForceDenseSum) {
  ClipData data;
  data.frame_count = 1;
  NodeData node = grid_node("actor", 10);
  const size_t v = node.positions.size() / 3;
  const auto dense = random_dense_targets(v, 7, 11);
  node.targets = sparse_morph_targets({"a", "b", "c", "d", "e", "f", "g"}, dense);
  node.weights.times = {0};
  node.weights.values.assign(7, 0.0f);
  for (uint32_t i = 3; i < v; i += 5) node.correctives.vertices.push_back(i);
  const size_t c = node.correctives.vertices.size();
  for (size_t i = 0; i < 3 * c; ++i) node.correctives.raw.push_back(0.001f * float(i % 7) - 0.003f);
  const std::vector<float> neutral = node.positions, raw = node.correctives.raw;
  const std::vector<uint32_t> cv = node.correctives.vertices;
  data.nodes.push_back(std::move(node));
  const auto clip = make_clip(std::move(data));
  const ClipNode& n = clip->node(0);

  const std::vector<float> weights = {0.5f, 0.0f, 1.0f, -0.25f, 0.125f, 0.0f, 0.75f};
  const float amount = 0.6f;
  std::vector<double> expected(neutral.begin(), neutral.end());
  for (size_t k = 0; k < dense.size(); ++k)
    for (size_t j = 0; j < expected.size(); ++j) expected[j] += double(weights[k]) * dense[k][j];
  for (size_t i = 0; i < c; ++i)
    for (int j = 0; j < 3; ++j) expected[3 * cv[i] + j] += double(amount) * raw[3 * i + j];
  // The stated accuracy (evaluate_positions_job.h): each target within |w| x min(its largest
  // |component|, 8 mm) / 65534 (quantized runs), plus 1e-7 m for float arithmetic on ~10 cm positions.
  double tolerance = 1e-7;
  for (size_t k = 0; k < dense.size(); ++k) {
    float largest = 0;
    for (float d : dense[k]) largest = std::max(largest, std::fabs(d));
    tolerance += std::fabs(double(weights[k])) * std::min(double(largest), 8e-3) / 65534.0;
  }

  std::vector<float> out(3 * v, -1.0f);
  EvaluatePositionsJob job;
  job.node = &n;
  job.weights = Span<const float>(weights);
  job.corrective0 = Span<const float>(raw);
  job.corrective_amount = amount;
  job.positions = StridedSpan<float>::packed(Span<float>(out));
  ASSERT_TRUE(job.Run());
  for (size_t j = 0; j < out.size(); ++j) ASSERT_NEAR(out[j], expected[j], tolerance) << j;

  // The same into an interleaved 32-byte vertex (position at byte 4), through the scratch.
  std::vector<float> interleaved(8 * v, 7.0f), scratch(3 * v);
  job.positions = StridedSpan<float>(interleaved.data() + 1, v, 32);
  EXPECT_FALSE(job.Validate());  // needs the scratch
  job.scratch = Span<float>(scratch);
  ASSERT_TRUE(job.Run());
  for (size_t i = 0; i < v; ++i) {
    for (int j = 0; j < 3; ++j) ASSERT_EQ(interleaved[8 * i + 1 + j], out[3 * i + j]);
    EXPECT_EQ(interleaved[8 * i], 7.0f);  // bytes outside the position untouched
    EXPECT_EQ(interleaved[8 * i + 4], 7.0f);
  }
}

// A target is skipped when |w| x its largest delta (0.5 m) is under its bound (8 mm / 65534 =
// 1.22e-7 m), i.e. for |w| < 2.44e-7; a weight just above moves the vertex by w x delta.
TEST(RuntimeEvaluate, NegligibleWeightsAreSkipped) {
  ClipData data;
  data.frame_count = 1;
  NodeData node = grid_node("actor", 2);
  node.targets.names = {"far"};
  node.targets.offsets = {0, 1};
  node.targets.vertices = {4};
  node.targets.deltas = {0.5f, 0, 0};
  node.weights.times = {0};
  node.weights.values = {0};
  const std::vector<float> neutral = node.positions;
  data.nodes.push_back(std::move(node));
  const auto clip = make_clip(std::move(data));
  const double bound = 8e-3 / 65534;
  for (float w : {2e-7f, -2e-7f, 3e-7f, 2e-6f}) {
    std::vector<float> out(neutral.size());
    const std::vector<float> weights = {w};
    EvaluatePositionsJob job;
    job.node = &clip->node(0);
    job.weights = Span<const float>(weights);
    job.positions = StridedSpan<float>::packed(Span<float>(out));
    ASSERT_TRUE(job.Run());
    const bool skipped = std::fabs(double(w)) * 0.5 < bound;
    EXPECT_EQ(out[12] == neutral[12], skipped) << w;
    EXPECT_NEAR(out[12], neutral[12] + 0.5 * double(w), bound + 2e-9) << w;  // + float rounding at 1 cm
  }
}

TEST(RuntimeEvaluate, NormalsOfAKnownMeshAreAreaWeighted) {
  // Vertex 0 at the origin shares triangle A (0, 1, 2) in z = 0 (area 1/2, normal +z) and triangle B
  // (0, 3, 4) in x = 0 (area 2, normal +x): its normal is (2 x 2, 0, 2 x 1/2) normalized = (4, 0, 1) / sqrt(17).
  // Vertex 5 is in no triangle: (0, 0, 1). One target moves vertex 1 from (1, 0, 0) to (2, 0, 0), which
  // doubles A's area: vertex 0 becomes (4, 0, 2) / sqrt(20); B stays static.
  ClipData data;
  data.frame_count = 1;
  NodeData node;
  node.name = "actor";
  node.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 2, 0, 0, 0, 2, 5, 5, 5};
  node.triangles = {0, 1, 2, 0, 3, 4};
  node.targets.names = {"stretch"};
  node.targets.offsets = {0, 1};
  node.targets.vertices = {1};
  node.targets.deltas = {1, 0, 0};
  node.weights.times = {0};
  node.weights.values = {0};
  data.nodes.push_back(node);
  const auto clip = make_clip(std::move(data));
  const ClipNode& n = clip->node(0);
  EXPECT_EQ(node_layout(n).moving_triangle_count(), 1u);  // only A moves

  for (float w : {0.0f, 1.0f}) {
    std::vector<float> positions(18), normals(18);
    const std::vector<float> weights = {w};
    EvaluatePositionsJob p;
    p.node = &n;
    p.weights = Span<const float>(weights);
    p.positions = StridedSpan<float>::packed(Span<float>(positions));
    ASSERT_TRUE(p.Run());
    EvaluateNormalsJob job{&n, StridedSpan<const float>::packed(Span<const float>(positions)),
                           StridedSpan<float>::packed(Span<float>(normals)), Span<float>()};
    ASSERT_TRUE(job.Run());
    // The scratch is empty or #V x 4 floats (the sums), nothing else: not the 3 floats per moving
    // triangle that earlier versions took.
    std::vector<float> sums(4 * 6), wrong(3);
    job.scratch = Span<float>(wrong);
    EXPECT_FALSE(job.Validate());
    job.scratch = Span<float>(sums);
    std::vector<float> fast(18);
    job.normals = StridedSpan<float>::packed(Span<float>(fast));
    ASSERT_TRUE(job.Run());
    EXPECT_EQ(fast, normals);
    const double az = w == 0 ? 1.0 : 2.0, length = std::sqrt(16.0 + az * az);
    EXPECT_NEAR(normals[0], 4 / length, 1e-6);
    EXPECT_NEAR(normals[1], 0, 1e-6);
    EXPECT_NEAR(normals[2], az / length, 1e-6);
    for (int v : {1, 2}) EXPECT_NEAR(normals[3 * v + 2], 1.0, 1e-6) << v;  // only in A
    for (int v : {3, 4}) EXPECT_NEAR(normals[3 * v], 1.0, 1e-6) << v;      // only in B
    EXPECT_EQ(normals[15], 0.0f);
    EXPECT_EQ(normals[16], 0.0f);
    EXPECT_EQ(normals[17], 1.0f);
  }
}

TEST(RuntimeEvaluate, NormalsMatchAFullRecomputeOnADeformedGrid) {
  const auto clip = make_clip(two_node_clip_data());
  Player player(clip, 0);
  const size_t v = player.vertex_count();
  std::vector<float> positions(3 * v), normals(3 * v);
  ASSERT_TRUE(player.evaluate(0.51, StridedSpan<float>::packed(Span<float>(positions)),
                              StridedSpan<float>::packed(Span<float>(normals))));
  std::vector<double> sum(3 * v, 0.0);
  const auto& tris = player.node().triangles();
  for (size_t f = 0; f < tris.size(); f += 3) {
    const float* p0 = &positions[3 * tris[f]];
    const float* p1 = &positions[3 * tris[f + 1]];
    const float* p2 = &positions[3 * tris[f + 2]];
    const double e1[3] = {double(p1[0]) - p0[0], double(p1[1]) - p0[1], double(p1[2]) - p0[2]};
    const double e2[3] = {double(p2[0]) - p0[0], double(p2[1]) - p0[1], double(p2[2]) - p0[2]};
    const double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
    for (int c = 0; c < 3; ++c)
      for (int j = 0; j < 3; ++j) sum[3 * tris[f + c] + j] += n[j];
  }
  for (size_t i = 0; i < v; ++i) {
    const double l = std::sqrt(sum[3 * i] * sum[3 * i] + sum[3 * i + 1] * sum[3 * i + 1] + sum[3 * i + 2] * sum[3 * i + 2]);
    for (int j = 0; j < 3; ++j) ASSERT_NEAR(normals[3 * i + j], sum[3 * i + j] / l, 2e-5) << i;
  }
}

TEST(RuntimeEvaluate, CorrectivesBlendTheTwoNeighbouringFrames) {
  const auto clip = make_clip(two_node_clip_data());
  const ClipNode& creature = clip->node(1);  // raw correctives, 20 vertices
  const std::vector<float>& raw = creature.correctives().raw;
  std::vector<float> out(60), scratch(60);
  DecodeCorrectivesJob job{&creature, clip->frame_count(), 4.25, Span<float>(out), Span<float>(scratch)};
  ASSERT_TRUE(job.Run());
  for (size_t j = 0; j < 60; ++j) EXPECT_NEAR(out[j], 0.75 * raw[4 * 60 + j] + 0.25 * raw[5 * 60 + j], 1e-9);
  job.sample = 7;  // a whole sample: that frame, no scratch needed
  job.scratch = {};
  ASSERT_TRUE(job.Run());
  for (size_t j = 0; j < 60; ++j) EXPECT_EQ(out[j], raw[7 * 60 + j]);
  job.sample = 7.5;
  EXPECT_FALSE(job.Validate());
  job.sample = 1e9;  // clamped to the last frame
  ASSERT_TRUE(job.Run());
  for (size_t j = 0; j < 60; ++j) EXPECT_EQ(out[j], raw[29 * 60 + j]);

  // The stream node decodes what CorrectiveStream::decode_frame gives.
  const ClipNode& actor = clip->node(0);
  const size_t floats = 3 * actor.corrective_vertex_count();
  std::vector<float> a(floats), b(floats), d0(floats), d1(floats);
  ASSERT_TRUE((DecodeCorrectivesJob{&actor, clip->frame_count(), 10.5, Span<float>(a), Span<float>(b)}.Run()));
  ASSERT_TRUE(actor.correctives().stream.decode_frame(10, d0.data()));
  ASSERT_TRUE(actor.correctives().stream.decode_frame(11, d1.data()));
  for (size_t j = 0; j < floats; ++j) EXPECT_FLOAT_EQ(a[j], 0.5f * d0[j] + 0.5f * d1[j]);
}

// The player equals the jobs run one after the other, at whole and fractional times, with overrides.
TEST(RuntimePlayer, EqualsTheJobsChained) {
  const auto clip = make_clip(two_node_clip_data());
  Overrides overrides;
  overrides.corrective_amount = 0.5;
  WeightOverride o;
  o.target = "jawOpen";
  o.value = 1.0;
  o.frames = std::array<int, 2>{105, 112};
  o.fade = {2, 2};
  overrides.layers.push_back({"jaw", "", {o}});
  for (size_t node_index : {size_t(0), size_t(1)}) {
    Player player(clip, node_index);
    std::string error;
    ASSERT_TRUE(player.set_overrides(overrides, &error)) << error;
    const ClipNode& node = clip->node(node_index);
    const size_t v = node.vertex_count(), c = node.corrective_vertex_count();
    for (double time : {0.0, 10.0 / 30, 16.5 / 30, 17.0 / 30, 17.25 / 30, 99.0}) {
      std::vector<float> positions(3 * v), normals(3 * v);
      ASSERT_TRUE(player.evaluate(time, StridedSpan<float>::packed(Span<float>(positions)),
                                  StridedSpan<float>::packed(Span<float>(normals))));
      std::vector<float> w(node.target_count()), corrective(3 * c), scratch(3 * c), p(3 * v), n(3 * v);
      ASSERT_TRUE((SampleWeightsJob{&node.weights(), time, node.target_count(), Span<float>(w)}.Run()));
      ASSERT_TRUE((ApplyOverridesJob{&player.overrides(), clip->frame_at(time), Span<float>(w)}.Run()));
      ASSERT_TRUE((DecodeCorrectivesJob{&node, clip->frame_count(), clip->sample_at(time), Span<float>(corrective),
                                        Span<float>(scratch)}.Run()));
      EvaluatePositionsJob evaluate;
      evaluate.node = &node;
      evaluate.weights = Span<const float>(w);
      evaluate.corrective0 = Span<const float>(corrective);
      evaluate.corrective_amount = 0.5f;
      evaluate.positions = StridedSpan<float>::packed(Span<float>(p));
      ASSERT_TRUE(evaluate.Run());
      ASSERT_TRUE((EvaluateNormalsJob{&node, StridedSpan<const float>::packed(Span<const float>(p)),
                                      StridedSpan<float>::packed(Span<float>(n)), Span<float>()}.Run()));
      for (size_t k = 0; k < w.size(); ++k) EXPECT_EQ(player.weights()[k], w[k]);
      EXPECT_EQ(positions, p) << node.name() << " t " << time;
      EXPECT_EQ(normals, n) << node.name() << " t " << time;
    }
  }
}

TEST(RuntimePlayer, InterleavedVertexBufferGetsThePackedValues) {
  const auto clip = make_clip(two_node_clip_data());
  Player player(clip, 0);
  const size_t v = player.vertex_count();
  std::vector<float> positions(3 * v), normals(3 * v), vertex(8 * v, -3.0f);  // x y z nx ny nz u v
  ASSERT_TRUE(player.evaluate(0.6, StridedSpan<float>::packed(Span<float>(positions)),
                              StridedSpan<float>::packed(Span<float>(normals))));
  ASSERT_TRUE(player.evaluate(0.6, StridedSpan<float>(vertex.data(), v, 32), StridedSpan<float>(vertex.data() + 3, v, 32)));
  for (size_t i = 0; i < v; ++i) {
    for (int j = 0; j < 3; ++j) {
      ASSERT_EQ(vertex[8 * i + j], positions[3 * i + j]) << i;
      ASSERT_EQ(vertex[8 * i + 3 + j], normals[3 * i + j]) << i;
    }
    EXPECT_EQ(vertex[8 * i + 6], -3.0f);
    EXPECT_EQ(vertex[8 * i + 7], -3.0f);
  }
}

TEST(RuntimePlayer, CachesTheTwoLastDecodedFrames) {
  const auto clip = make_clip(two_node_clip_data());
  Player player(clip, 0);
  std::vector<float> positions(3 * player.vertex_count());
  const auto at = [&](double sample) {
    EXPECT_TRUE(player.evaluate((clip->start_frame() - clip->time_origin_frame() + sample) / clip->fps(),
                                StridedSpan<float>::packed(Span<float>(positions))));
    return player.corrective_decodes();
  };
  EXPECT_EQ(at(3), 1u);
  EXPECT_EQ(at(3.5), 2u);   // 3 cached, 4 decoded
  EXPECT_EQ(at(3.75), 2u);  // both cached
  EXPECT_EQ(at(4.5), 3u);   // 4 cached, 5 decoded
  EXPECT_EQ(at(5), 3u);
  player.set_correctives_enabled(false);
  EXPECT_EQ(at(20.5), 3u);
}

TEST(RuntimePlayer, RefusesBadBuffersWithoutTouchingThem) {
  const auto clip = make_clip(two_node_clip_data());
  Player player(clip, 1);
  std::vector<float> small(3 * player.vertex_count() - 3, 5.0f);
  EXPECT_FALSE(player.evaluate(0.5, StridedSpan<float>::packed(Span<float>(small))));
  EXPECT_EQ(small[0], 5.0f);
  std::vector<float> ok(3 * player.vertex_count());
  EXPECT_FALSE(player.evaluate(std::nan(""), StridedSpan<float>::packed(Span<float>(ok))));
  EXPECT_FALSE(player.evaluate(0.5, StridedSpan<float>(ok.data(), player.vertex_count(), 8)));  // overlapping
  EXPECT_THROW(Player(clip, 2), std::invalid_argument);
  EXPECT_THROW(Player(nullptr, 0), std::invalid_argument);
}

}  // namespace
}  // namespace oris::runtime
