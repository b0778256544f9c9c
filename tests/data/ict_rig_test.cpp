// The ICT-FaceKit rig that the data.ict_rig fixture builds with `oris rig from-obj`: its size, names,
// units, and deltas against the OBJs parsed here independently (sscanf).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "oris/importer/formats/rig_gltf_io.h"
#include "test_data.h"

using namespace oris::importer;

namespace {

std::string model_dir() { return oris::test::build_data_dir() + "/ict-facekit/FaceXModel"; }
std::string rig_path() { return oris::test::build_data_dir() + "/ict/ict.glb"; }

// Every `v x y z` of an OBJ, read line by line with sscanf.
std::vector<std::array<double, 3>> obj_vertices(const std::string& path) {
  std::vector<std::array<double, 3>> v;
  std::FILE* f = std::fopen(path.c_str(), "r");
  if (!f) return v;
  char line[512];
  while (std::fgets(line, sizeof line, f)) {
    std::array<double, 3> p;
    if (line[0] == 'v' && line[1] == ' ' && std::sscanf(line + 2, "%lf %lf %lf", &p[0], &p[1], &p[2]) == 3)
      v.push_back(p);
  }
  std::fclose(f);
  return v;
}

// The vertex numbers of the first `f` line of an OBJ (1-based, before any '/').
std::vector<int> first_face(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::vector<int> face;
  while (std::getline(in, line)) {
    if (line.rfind("f ", 0) != 0) continue;
    const char* p = line.c_str() + 2;
    int n = 0, used = 0;
    while (std::sscanf(p, " %d%n", &n, &used) == 1) {
      face.push_back(n);
      p += used;
      while (*p && *p != ' ') ++p;
    }
    break;
  }
  return face;
}

TEST(IctRig, HasIctsSizeNamesAndUnit) {
  ORIS_REQUIRE_PATH(rig_path());
  const oris::importer::BlendshapeRig rig = oris::importer::load_rig_gltf(rig_path());
  EXPECT_EQ(rig.vertex_count(), 26719);
  EXPECT_EQ(rig.triangles.rows(), 25836 * 2 + 548);  // 25,836 quads and 548 triangles (SOURCE.txt)
  EXPECT_DOUBLE_EQ(rig.unit_m, 0.01);

  std::ifstream in(model_dir() + "/vertex_indices.json");
  const nlohmann::json indices = nlohmann::json::parse(in);
  const std::vector<std::string> expressions = indices.at("expressions").get<std::vector<std::string>>();
  ASSERT_EQ(expressions.size(), 53u);
  EXPECT_EQ(rig.shape_names, expressions);
  for (const oris::importer::Vertices& d : rig.deltas) EXPECT_EQ(d.rows(), 26719);
}

TEST(IctRig, KeepsTheObjTriangleOrderAndWinding) {
  ORIS_REQUIRE_PATH(rig_path());
  const oris::importer::BlendshapeRig rig = oris::importer::load_rig_gltf(rig_path());
  const std::vector<int> face = first_face(model_dir() + "/generic_neutral_mesh.obj");
  ASSERT_GE(face.size(), 3u);
  EXPECT_EQ(rig.triangles(0, 0), face[0] - 1);
  EXPECT_EQ(rig.triangles(0, 1), face[1] - 1);
  EXPECT_EQ(rig.triangles(0, 2), face[2] - 1);
  if (face.size() == 4) {  // a quad: the fan's second triangle
    EXPECT_EQ(rig.triangles(1, 0), face[0] - 1);
    EXPECT_EQ(rig.triangles(1, 1), face[2] - 1);
    EXPECT_EQ(rig.triangles(1, 2), face[3] - 1);
  }
}

TEST(IctRig, DeltasAreShapeMinusNeutralOfTheObjs) {
  ORIS_REQUIRE_PATH(rig_path());
  const oris::importer::BlendshapeRig rig = oris::importer::load_rig_gltf(rig_path());
  const auto neutral = obj_vertices(model_dir() + "/generic_neutral_mesh.obj");
  ASSERT_EQ(neutral.size(), 26719u);
  for (int v : {0, 9408, 26718})
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(rig.neutral(v, k), neutral[v][k], 1e-5 * (1 + std::abs(neutral[v][k])));
  for (const std::string name : {"jawOpen", "eyeBlink_L", "mouthSmile_R"}) {
    const auto shape = obj_vertices(model_dir() + "/" + name + ".obj");
    ASSERT_EQ(shape.size(), 26719u) << name;
    const int s = rig.find_shape(name);
    ASSERT_GE(s, 0) << name;
    // The vertex this shape moves most, and one it leaves alone.
    int moved = 0, still = -1;
    double largest = 0;
    for (int v = 0; v < 26719; ++v) {
      double d2 = 0;
      for (int k = 0; k < 3; ++k) d2 += (shape[v][k] - neutral[v][k]) * (shape[v][k] - neutral[v][k]);
      if (d2 > largest) {
        largest = d2;
        moved = v;
      }
      if (d2 == 0 && still < 0) still = v;
    }
    ASSERT_GT(largest, 0) << name;
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(rig.deltas[s](moved, k), shape[moved][k] - neutral[moved][k], 1e-5) << name << " vertex " << moved;
    ASSERT_GE(still, 0) << name;
    EXPECT_EQ(rig.deltas[s].row(still).squaredNorm(), 0.0) << name;
  }
  const int jaw = rig.find_shape("jawOpen");
  EXPECT_NEAR(rig.deltas[jaw].rowwise().norm().maxCoeff(), 4.2, 0.1);  // "jawOpen max 4.2 units" (SOURCE.txt)
}

}  // namespace
