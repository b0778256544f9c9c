// The runtime (oris_runtime) on the real ICT-FaceKit rig: its glb read with oris_gltf, played by a
// Player with overrides and raw correctives, against a brute-force dense sum in double.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "oris/gltf/gltf_mesh.h"
#include "oris/runtime/player.h"
#include "test_data.h"

namespace {

using namespace oris::runtime;

TEST(RuntimeIct, PlayerMatchesADenseSumOnTheIctRig) {
  const std::string glb = oris::test::build_data_dir() + "/ict/ict.glb";
  ORIS_REQUIRE_PATH(glb);
  oris::gltf::GltfMesh mesh = oris::gltf::read_gltf_mesh(glb);
  const float unit_m = float(mesh.unit_m.value_or(0.01));
  for (float& p : mesh.positions) p *= unit_m;
  for (auto& d : mesh.target_deltas)
    for (float& x : d) x *= unit_m;
  const size_t v = mesh.vertex_count(), t = mesh.target_count();
  ASSERT_EQ(v, 26719u);

  ClipData data;
  data.fps = 30;
  data.frame_count = 3;
  NodeData node;
  node.name = "actor";
  node.positions = mesh.positions;
  node.triangles = mesh.indices;
  node.targets = sparse_morph_targets(mesh.target_names, mesh.target_deltas);
  node.weights.times = {0.0f, 1.0f / 30, 2.0f / 30};
  for (int key = 0; key < 3; ++key)
    for (size_t k = 0; k < t; ++k) node.weights.values.push_back(float((k * 7 + size_t(key) * 3) % 11) / 10.0f);
  for (uint32_t i = 0; i < v; i += 3) node.correctives.vertices.push_back(i);
  const size_t c = node.correctives.vertices.size();
  for (size_t f = 0; f < 3; ++f)
    for (size_t i = 0; i < 3 * c; ++i) node.correctives.raw.push_back(1e-4f * float((i + 5 * f) % 13) - 6e-4f);
  const NodeData copy = node;
  data.nodes.push_back(std::move(node));
  std::string error;
  const auto clip = Clip::create(std::move(data), &error);
  ASSERT_TRUE(clip) << error;

  Player player(clip, 0);
  oris::Overrides overrides;
  overrides.corrective_amount = 0.5;
  oris::WeightOverride o;
  o.target = mesh.target_names[0];
  o.value = 1.0;
  overrides.layers.push_back({"first", "", {o}});
  ASSERT_TRUE(player.set_overrides(overrides, &error)) << error;
  std::vector<float> positions(3 * v), normals(3 * v);
  const double time = 1.5 / 30;  // halfway between samples 1 and 2
  ASSERT_TRUE(player.evaluate(time, StridedSpan<float>::packed(Span<float>(positions)),
                              StridedSpan<float>::packed(Span<float>(normals))));

  std::vector<double> w(t);
  for (size_t k = 0; k < t; ++k) w[k] = 0.5 * (copy.weights.values[t + k] + copy.weights.values[2 * t + k]);
  w[0] = 1.0;  // replaced
  std::vector<double> expected(copy.positions.begin(), copy.positions.end());
  for (size_t k = 0; k < t; ++k)
    for (size_t j = 0; j < 3 * v; ++j) expected[j] += w[k] * mesh.target_deltas[k][j];
  for (size_t i = 0; i < c; ++i)
    for (int j = 0; j < 3; ++j)
      expected[3 * copy.correctives.vertices[i] + j] +=
          0.5 * 0.5 * (copy.correctives.raw[3 * (c + i) + j] + copy.correctives.raw[3 * (2 * c + i) + j]);
  double max_error = 0;
  for (size_t j = 0; j < 3 * v; ++j) max_error = std::max(max_error, std::fabs(positions[j] - expected[j]));
  // metres: the layout's 1 um left-out budget (NodeLayout::kLeftOutBudgetM, weights at most 1) plus
  // quantization and float accumulation on a head about 0.3 m across
  EXPECT_LT(max_error, 2e-6);
  for (size_t i = 0; i < v; ++i) {
    const double length = std::sqrt(normals[3 * i] * normals[3 * i] + normals[3 * i + 1] * normals[3 * i + 1] +
                                    normals[3 * i + 2] * normals[3 * i + 2]);
    ASSERT_NEAR(length, 1.0, 1e-5) << i;
  }
}

}  // namespace
