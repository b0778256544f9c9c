// oris_gltf clips with several nodes (the actor and the creature `oris retarget` adds): a
// two-node clip reads back exactly, node by node (each with its own weights, correctives and portable
// targets, the portable info of node 1 in its mesh's extras), read_clip(path, name) picks one node, the
// runtime loader makes one runtime node per clip node, a one-node clip keeps the one-node layout, and
// malformed two-node clips (a repeated name, a shared mesh, node 1's weights or corrective vertices
// wrong) are errors naming the field, on writing and on reading.
#include <gtest/gtest.h>

#include <cstring>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "oris/gltf/clip.h"
#include "glb_parts.h"
#include "oris/loader/load_clip.h"
#include "oris/runtime/clip.h"

namespace {

using json = nlohmann::json;
using oris::gltf::Clip;
using oris::gltf::ClipCorrectiveDecoder;
using oris::gltf::ClipCorrectives;
using oris::gltf::ClipNode;
using oris::gltf::ClipPortableCorrectives;
using oris::gltf::encode_clip_glb;
using oris::gltf::GltfError;
using oris::gltf::read_clip_from_memory;

constexpr int kFrames = 4;

// A 3 x 3 grid, 8 triangles, 2 targets, scaled by `scale`, offset by `dz` in z.
ClipNode grid_node(const std::string& name, float scale, float dz) {
  ClipNode n;
  n.node_name = name;
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 3; ++x)
      n.mesh.positions.insert(n.mesh.positions.end(), {scale * 0.01f * x, scale * 0.01f * y, dz});
  for (uint32_t y = 0; y < 2; ++y)
    for (uint32_t x = 0; x < 2; ++x) {
      const uint32_t a = y * 3 + x;
      n.mesh.indices.insert(n.mesh.indices.end(), {a, a + 1, a + 4, a, a + 4, a + 3});
    }
  n.mesh.target_names = {"jawOpen", "blink"};
  n.mesh.target_deltas.assign(2, std::vector<float>(27, 0.0f));
  n.mesh.target_deltas[0][4 * 3 + 1] = -0.005f * scale;
  for (size_t i = 0; i < 27; ++i) n.mesh.target_deltas[1][i] = 0.001f * scale * float(i % 5);
  for (int f = 0; f < kFrames; ++f) n.weights.insert(n.weights.end(), {0.25f * f, 1.0f - 0.25f * f});
  return n;
}

ClipCorrectives raw_correctives(std::vector<uint32_t> vertices, float scale) {
  ClipCorrectives k;
  k.vertices = std::move(vertices);
  for (size_t i = 0; i < kFrames * k.vertices.size() * 3; ++i) k.deltas.push_back(scale * (1e-4f * float(i) - 1e-3f));
  return k;
}

// 1 + 1 portable targets on the node's 9 vertices.
ClipPortableCorrectives portable_targets(float value) {
  ClipPortableCorrectives p;
  p.target_deltas = {std::vector<float>(27, value), std::vector<float>(27, -value)};
  for (int f = 0; f < kFrames; ++f) p.weights.insert(p.weights.end(), {1.0f, 0.2f * f});
  p.max_error_mm = 0.25;
  return p;
}

// The actor with raw correctives on 1, 4, 7, the creature (wider, in front) with its own on 3, 4, 5 and
// portable targets.
Clip two_node_clip() {
  Clip c;
  static_cast<ClipNode&>(c) = grid_node("actor", 1.0f, 0.0f);
  c.correctives = raw_correctives({1, 4, 7}, 1.0f);
  c.fps = 30.0;
  c.time_origin_frame = 100;
  c.start_frame = 102;
  c.frame_count = kFrames;
  c.provenance_json = R"({"rig":"face.rig.json"})";
  ClipNode creature = grid_node("creature", 1.5f, 0.01f);
  for (float& w : creature.weights) w *= 0.5f;  // its own weights, not the actor's
  creature.correctives = raw_correctives({3, 4, 5}, 2.0f);
  creature.portable = portable_targets(1e-4f);
  c.more_nodes.push_back(std::move(creature));
  return c;
}

using oris::test::GlbParts;
using oris::test::join_glb;
using oris::test::split_glb;

GltfError read_error(const std::string& glb) {
  try {
    read_clip_from_memory(glb, "two.glb");
  } catch (const GltfError& e) {
    return e;
  }
  ADD_FAILURE() << "no GltfError";
  return GltfError("", "", "");
}

void expect_same_node(const ClipNode& got, const ClipNode& want) {
  EXPECT_EQ(got.node_name, want.node_name);
  EXPECT_EQ(got.mesh.positions, want.mesh.positions);
  EXPECT_EQ(got.mesh.indices, want.mesh.indices);
  EXPECT_EQ(got.mesh.target_names, want.mesh.target_names);
  EXPECT_EQ(got.mesh.target_deltas, want.mesh.target_deltas);
  EXPECT_EQ(got.weights, want.weights);
  ASSERT_EQ(got.correctives.has_value(), want.correctives.has_value());
  if (want.correctives) {
    EXPECT_EQ(got.correctives->vertices, want.correctives->vertices);
    EXPECT_EQ(got.correctives->deltas, want.correctives->deltas);
  }
  ASSERT_EQ(got.portable.has_value(), want.portable.has_value());
  if (want.portable) {
    EXPECT_EQ(got.portable->target_deltas, want.portable->target_deltas);
    EXPECT_EQ(got.portable->weights, want.portable->weights);
    EXPECT_EQ(got.portable->max_error_mm, want.portable->max_error_mm);
  }
}

TEST(ClipNodes, TwoNodesRoundTripNodeByNode) {
  const Clip clip = two_node_clip();
  const Clip back = read_clip_from_memory(encode_clip_glb(clip), "two.glb");
  ASSERT_EQ(back.node_count(), 2u);
  expect_same_node(back.node(0), clip.node(0));
  expect_same_node(back.node(1), clip.node(1));
  EXPECT_EQ(back.find_node("creature"), 1);
  EXPECT_EQ(back.frame_count, kFrames);
  EXPECT_EQ(back.start_frame, 102);
  // Each node's correctives decode on their own.
  const ClipCorrectiveDecoder creature(back.node(1), back.frame_count);
  EXPECT_EQ(creature.decode(3), std::vector<float>(clip.more_nodes[0].correctives->deltas.begin() + 27,
                                                   clip.more_nodes[0].correctives->deltas.end()));
}

TEST(ClipNodes, ReadsOneNodeByName) {
  const std::string glb = encode_clip_glb(two_node_clip());
  const Clip creature = read_clip_from_memory(glb, "two.glb", "creature");
  EXPECT_TRUE(creature.more_nodes.empty());
  expect_same_node(creature, two_node_clip().more_nodes[0]);
  const Clip actor = read_clip_from_memory(glb, "two.glb", "actor");
  EXPECT_TRUE(actor.more_nodes.empty());
  EXPECT_FALSE(actor.portable.has_value());  // the creature's portable info is its own
  expect_same_node(actor, two_node_clip());
}

TEST(ClipNodes, LayoutHasAChannelAndAMeshPerNode) {
  const GlbParts parts = split_glb(encode_clip_glb(two_node_clip()));
  const json& doc = parts.doc;
  ASSERT_EQ(doc["nodes"].size(), 2u);
  EXPECT_EQ(doc["nodes"][1]["name"], "creature");
  EXPECT_EQ(doc["nodes"][1]["mesh"], 1);
  EXPECT_EQ(doc["scenes"][0]["nodes"], json::array({0, 1}));
  const json& animation = doc["animations"][0];
  ASSERT_EQ(animation["channels"].size(), 2u);
  EXPECT_EQ(animation["channels"][1]["target"]["node"], 1);
  EXPECT_EQ(animation["samplers"][0]["input"], animation["samplers"][1]["input"]);  // shared times
  EXPECT_EQ(doc["meshes"][1]["extras"]["oris_portable_correctives"]["first_target"], 2);
  EXPECT_FALSE(doc["extras"]["oris_clip"].contains("portable_correctives"));  // the actor has none
  EXPECT_TRUE(doc["nodes"][1]["extensions"].contains("ORIS_corrective_deltas"));
}

TEST(ClipNodes, OneNodeClipKeepsTheOneNodeLayout) {
  Clip clip = two_node_clip();
  clip.more_nodes.clear();
  clip.portable = portable_targets(2e-4f);
  const GlbParts parts = split_glb(encode_clip_glb(clip));
  EXPECT_EQ(parts.doc["nodes"].size(), 1u);
  EXPECT_EQ(parts.doc["extras"]["oris_clip"]["portable_correctives"]["targets"], 2);
  EXPECT_FALSE(parts.doc["meshes"][0]["extras"].contains("oris_portable_correctives"));
  EXPECT_EQ(parts.doc["animations"][0]["samplers"][0]["input"], 7);  // node 0 first: mesh, then times
}

TEST(ClipNodes, TheLoaderMakesARuntimeNodePerClipNode) {
  const Clip clip = two_node_clip();
  const auto runtime_clip = oris::loader::load_clip_from_memory(encode_clip_glb(clip), "two.glb");
  ASSERT_EQ(runtime_clip->node_count(), 2u);
  EXPECT_EQ(runtime_clip->node_names(), (std::vector<std::string>{"actor", "creature"}));
  const oris::runtime::ClipNode& creature = runtime_clip->node(1);
  EXPECT_EQ(creature.positions(), clip.more_nodes[0].mesh.positions);
  EXPECT_EQ(creature.target_count(), 2u);  // the portable targets are not the runtime's
  EXPECT_EQ(creature.correctives().vertices, clip.more_nodes[0].correctives->vertices);
  EXPECT_EQ(creature.correctives().raw, clip.more_nodes[0].correctives->deltas);
  EXPECT_EQ(creature.weights().values, clip.more_nodes[0].weights);
}

TEST(ClipNodes, WritingRefusesARepeatedOrEmptyNameAndBadSizes) {
  Clip clip = two_node_clip();
  clip.more_nodes[0].node_name = "actor";
  try {
    encode_clip_glb(clip);
    FAIL();
  } catch (const GltfError& e) {
    EXPECT_EQ(e.field(), "nodes[1].node_name");
  }
  clip = two_node_clip();
  clip.more_nodes[0].weights.pop_back();
  try {
    encode_clip_glb(clip);
    FAIL();
  } catch (const GltfError& e) {
    EXPECT_EQ(e.field(), "nodes[1].weights");
  }
  clip = two_node_clip();
  clip.more_nodes[0].correctives->vertices = {3, 4, 9};
  try {
    encode_clip_glb(clip);
    FAIL();
  } catch (const GltfError& e) {
    EXPECT_EQ(e.field(), "nodes[1].correctives.vertices[2]");
  }
  clip = two_node_clip();
  clip.more_nodes[0].portable->weights[1] = 2.0f;
  try {
    encode_clip_glb(clip);
    FAIL();
  } catch (const GltfError& e) {
    EXPECT_EQ(e.field(), "nodes[1].portable.weights[1]");
  }
}

TEST(ClipNodes, ReadingRefusesMalformedSecondNodes) {
  const GlbParts good = split_glb(encode_clip_glb(two_node_clip()));
  {  // the same name twice
    GlbParts p = good;
    p.doc["nodes"][1]["name"] = "actor";
    EXPECT_EQ(read_error(join_glb(p)).field(), "nodes[1].name");
  }
  {  // node 1's weights accessor with the wrong count
    GlbParts p = good;
    const size_t output = p.doc["animations"][0]["samplers"][1]["output"].get<size_t>();
    p.doc["accessors"][output]["count"] = p.doc["accessors"][output]["count"].get<size_t>() - 1;
    EXPECT_EQ(read_error(join_glb(p)).field(), "animations[0].samplers[1].output");
  }
  {  // node 1's channel on a node that does not exist: node 1 is then not animated, and is left out
    GlbParts p = good;
    p.doc["animations"][0]["channels"][1]["target"]["node"] = 7;
    EXPECT_EQ(read_clip_from_memory(join_glb(p), "two.glb").node_count(), 1u);
  }
  {  // node 1 on node 0's mesh
    GlbParts p = good;
    p.doc["nodes"][1]["mesh"] = 0;
    EXPECT_EQ(read_error(join_glb(p)).field(), "nodes[1].mesh");
  }
  {  // node 1's portable info disagreeing with its mesh
    GlbParts p = good;
    p.doc["meshes"][1]["extras"]["oris_portable_correctives"]["targets"] = 5;
    EXPECT_EQ(read_error(join_glb(p)).field(), "meshes[1].extras.oris_portable_correctives");
  }
  {  // node 1's corrective vertices pointing to another accessor of the wrong type
    GlbParts p = good;
    p.doc["nodes"][1]["extensions"]["ORIS_corrective_deltas"]["vertices"] = 0;  // the actor's POSITION
    const GltfError e = read_error(join_glb(p));
    EXPECT_EQ(e.field(), "nodes[1].extensions.ORIS_corrective_deltas.vertices");
  }
}

}  // namespace
