// oris_gltf performance clips: a small clip written with encode_clip_glb reads back exactly, its times
// and layout are what clip.h says, inconsistent clips are refused, and corrupt or hostile bytes give a
// GltfError naming the field, never a crash.
#include "oris/gltf/clip.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "byte_corruption.h"

namespace {

using nlohmann::json;
using oris::gltf::Clip;
using oris::gltf::ClipCorrectives;
using oris::gltf::encode_clip_glb;
using oris::gltf::GltfError;
using oris::gltf::read_clip_from_memory;

// A 3 x 3 grid, 8 triangles, 2 targets; 5 samples from capture frame 1003 of a capture starting at 1001,
// 24 fps; correctives (optional) on vertices 1, 4, 7.
Clip small_clip(bool with_correctives) {
  Clip c;
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 3; ++x) c.mesh.positions.insert(c.mesh.positions.end(), {0.01f * x, 0.01f * y, 0.002f * x * y});
  for (uint32_t y = 0; y < 2; ++y)
    for (uint32_t x = 0; x < 2; ++x) {
      const uint32_t a = y * 3 + x;
      c.mesh.indices.insert(c.mesh.indices.end(), {a, a + 1, a + 4, a, a + 4, a + 3});
    }
  c.mesh.target_names = {"jawOpen", "blink"};
  c.mesh.target_deltas.assign(2, std::vector<float>(27, 0.0f));
  c.mesh.target_deltas[0][4 * 3 + 1] = -0.005f;
  for (size_t i = 0; i < 27; ++i) c.mesh.target_deltas[1][i] = 0.001f * float(i % 5);
  c.fps = 24.0;
  c.time_origin_frame = 1001;
  c.start_frame = 1003;
  c.frame_count = 5;
  for (int f = 0; f < 5; ++f) c.weights.insert(c.weights.end(), {0.125f * f, 1.0f - 0.25f * f});
  if (with_correctives) {
    ClipCorrectives k;
    k.vertices = {1, 4, 7};
    for (int i = 0; i < 5 * 3 * 3; ++i) k.deltas.push_back(1e-4f * float(i) - 2e-3f);
    c.correctives = k;
  }
  c.provenance_json = R"({"rig":"face.rig.json","capture":"take3.capture.json"})";
  return c;
}

Clip read(const std::string& glb) { return read_clip_from_memory(glb, "clip.glb"); }

GltfError error_of(const std::string& glb) {
  try {
    read(glb);
  } catch (const GltfError& e) {
    return e;
  }
  ADD_FAILURE() << "no GltfError";
  return GltfError("", "", "");
}

GltfError encode_error(const Clip& clip) {
  try {
    encode_clip_glb(clip);
  } catch (const GltfError& e) {
    return e;
  }
  ADD_FAILURE() << "no GltfError";
  return GltfError("", "", "");
}

// The GLB's JSON chunk and its BIN chunk payload.
struct GlbParts {
  json doc;
  std::string bin;
};

GlbParts split(const std::string& glb) {
  uint32_t json_length, bin_length;
  std::memcpy(&json_length, glb.data() + 12, 4);
  std::memcpy(&bin_length, glb.data() + 20 + json_length, 4);
  return {json::parse(glb.substr(20, json_length)), glb.substr(28 + json_length, bin_length)};
}

std::string join(const GlbParts& parts) {
  std::string text = parts.doc.dump();
  while (text.size() % 4) text.push_back(' ');
  std::string out = "glTF";
  auto u32 = [&](uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
  u32(2);
  u32(static_cast<uint32_t>(28 + text.size() + parts.bin.size()));
  u32(static_cast<uint32_t>(text.size()));
  u32(0x4E4F534Au);
  out += text;
  u32(static_cast<uint32_t>(parts.bin.size()));
  u32(0x004E4942u);
  return out + parts.bin;
}

// The floats of accessor `index` (dense, tightly packed) out of the BIN chunk.
std::vector<float> accessor_floats(const GlbParts& parts, size_t index, size_t components) {
  const json& a = parts.doc["accessors"][index];
  const json& view = parts.doc["bufferViews"][a["bufferView"].get<size_t>()];
  std::vector<float> out(a["count"].get<size_t>() * components);
  std::memcpy(out.data(), parts.bin.data() + view.value("byteOffset", size_t{0}) + a.value("byteOffset", size_t{0}),
              out.size() * 4);
  return out;
}

void expect_same_mesh(const Clip& got, const Clip& want) {
  EXPECT_EQ(got.mesh.positions, want.mesh.positions);
  EXPECT_EQ(got.mesh.indices, want.mesh.indices);
  EXPECT_EQ(got.mesh.target_names, want.mesh.target_names);
  EXPECT_EQ(got.mesh.target_deltas, want.mesh.target_deltas);
}

TEST(ClipFormat, RoundTripsWithoutCorrectives) {
  const Clip clip = small_clip(false);
  const Clip back = read(encode_clip_glb(clip));
  expect_same_mesh(back, clip);
  EXPECT_EQ(back.node_name, "actor");
  EXPECT_EQ(back.mesh.unit_m.value_or(0.0), 1.0);
  EXPECT_EQ(back.fps, 24.0);
  EXPECT_EQ(back.time_origin_frame, 1001);
  EXPECT_EQ(back.start_frame, 1003);
  EXPECT_EQ(back.frame_count, 5);
  EXPECT_EQ(back.weights, clip.weights);
  EXPECT_FALSE(back.correctives.has_value());
  EXPECT_EQ(json::parse(back.provenance_json), json::parse(clip.provenance_json));
}

TEST(ClipFormat, RoundTripsWithCorrectives) {
  const Clip clip = small_clip(true);
  const Clip back = read(encode_clip_glb(clip));
  expect_same_mesh(back, clip);
  EXPECT_EQ(back.weights, clip.weights);
  ASSERT_TRUE(back.correctives.has_value());
  EXPECT_EQ(back.correctives->vertices, (std::vector<uint32_t>{1, 4, 7}));
  EXPECT_EQ(back.correctives->deltas, clip.correctives->deltas);
}

TEST(ClipFormat, SingleFrameClipAtTheTimeOrigin) {
  Clip clip = small_clip(true);
  clip.start_frame = clip.time_origin_frame;
  clip.frame_count = 1;
  clip.weights.resize(2);
  clip.correctives->deltas.resize(9);
  const Clip back = read(encode_clip_glb(clip));
  EXPECT_EQ(back.frame_count, 1);
  EXPECT_EQ(back.weights, clip.weights);
  EXPECT_EQ(back.correctives->deltas, clip.correctives->deltas);
}

TEST(ClipFormat, WritesTheLayoutOfClipH) {
  const GlbParts parts = split(encode_clip_glb(small_clip(true)));
  const json& doc = parts.doc;
  ASSERT_EQ(doc["animations"].size(), 1u);
  const json& animation = doc["animations"][0];
  EXPECT_EQ(animation["name"], "performance");
  EXPECT_EQ(animation["channels"][0]["target"]["path"], "weights");
  EXPECT_EQ(animation["channels"][0]["target"]["node"], 0);
  const json& sampler = animation["samplers"][0];
  EXPECT_EQ(sampler["interpolation"], "LINEAR");
  // Sample i is capture frame 1003 + i, time (1003 + i - 1001) / 24 s.
  const std::vector<float> times = accessor_floats(parts, sampler["input"], 1);
  ASSERT_EQ(times.size(), 5u);
  for (size_t i = 0; i < 5; ++i) EXPECT_FLOAT_EQ(times[i], float(2 + i) / 24.0f);
  EXPECT_FLOAT_EQ(doc["accessors"][sampler["input"].get<size_t>()]["min"][0].get<float>(), 2.0f / 24.0f);
  EXPECT_FLOAT_EQ(doc["accessors"][sampler["input"].get<size_t>()]["max"][0].get<float>(), 6.0f / 24.0f);
  const std::vector<float> weights = accessor_floats(parts, sampler["output"], 1);
  ASSERT_EQ(weights.size(), 10u);
  EXPECT_EQ(weights[2 * 2 + 1], 0.5f);  // frame 2, blink: 1 - 0.25 * 2

  EXPECT_EQ(doc["nodes"][0]["name"], "actor");
  EXPECT_EQ(doc["meshes"][0]["name"], "actor");
  EXPECT_EQ(doc["meshes"][0]["extras"]["oris_unit_m"], 1);
  EXPECT_EQ(doc["extensionsUsed"], json::array({"ORIS_corrective_deltas"}));
  EXPECT_FALSE(doc.contains("extensionsRequired"));
  const json& ext = doc["nodes"][0]["extensions"]["ORIS_corrective_deltas"];
  EXPECT_EQ(ext["version"], 1);
  EXPECT_EQ(ext["codec"], "raw");
  EXPECT_EQ(doc["accessors"][ext["vertices"].get<size_t>()]["componentType"], 5125);
  EXPECT_EQ(doc["accessors"][ext["deltas"].get<size_t>()]["count"], 15);  // 5 frames x 3 vertices
  const json& info = doc["extras"]["oris_clip"];
  EXPECT_EQ(info["start_frame"], 1003);
  EXPECT_EQ(info["time_origin_frame"], 1001);
  EXPECT_EQ(info["frame_count"], 5);
  EXPECT_EQ(info["fps"], 24.0);
  EXPECT_EQ(info["unit_m"], 1);
  EXPECT_EQ(info["provenance"]["capture"], "take3.capture.json");
  for (const json& view : doc["bufferViews"]) EXPECT_EQ(view.value("byteOffset", 0) % 4, 0);
  EXPECT_EQ(doc["buffers"][0]["byteLength"], parts.bin.size());
}

TEST(ClipFormat, PicksTheNodeByName) {
  Clip clip = small_clip(false);
  clip.node_name = "creature";
  const std::string glb = encode_clip_glb(clip);
  EXPECT_EQ(read_clip_from_memory(glb, "c.glb", "creature").node_name, "creature");
  EXPECT_EQ(read_clip_from_memory(glb, "c.glb").node_name, "creature");
  try {
    read_clip_from_memory(glb, "c.glb", "actor");
    FAIL();
  } catch (const GltfError& e) {
    EXPECT_EQ(e.field(), "nodes");
    EXPECT_NE(std::string(e.what()).find("creature"), std::string::npos);
  }
}

TEST(ClipFormat, EncoderRefusesInconsistentClips) {
  auto field_of = [](Clip c) { return encode_error(c).field(); };
  Clip c = small_clip(true);
  c.weights.pop_back();
  EXPECT_EQ(field_of(c), "weights");
  c = small_clip(true);
  c.weights[3] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(field_of(c), "weights");
  c = small_clip(true);
  c.fps = 0;
  EXPECT_EQ(field_of(c), "fps");
  c = small_clip(true);
  c.frame_count = 0;
  EXPECT_EQ(field_of(c), "frame_count");
  c = small_clip(true);
  c.start_frame = 1000;  // before the time origin: a negative time
  EXPECT_EQ(field_of(c), "start_frame");
  c = small_clip(true);
  c.correctives->vertices = {1, 7, 4};
  EXPECT_EQ(field_of(c), "correctives.vertices[2]");
  c = small_clip(true);
  c.correctives->vertices = {1, 4, 9};
  EXPECT_EQ(field_of(c), "correctives.vertices[2]");
  c = small_clip(true);
  c.correctives->deltas.pop_back();
  EXPECT_EQ(field_of(c), "correctives.deltas");
  c = small_clip(true);
  c.correctives->deltas[0] = std::numeric_limits<float>::infinity();
  EXPECT_EQ(field_of(c), "correctives.deltas");
  c = small_clip(true);
  c.provenance_json = "[1, 2]";
  EXPECT_EQ(field_of(c), "provenance_json");
  c = small_clip(true);
  c.mesh.indices[0] = 9;
  EXPECT_EQ(field_of(c), "mesh.indices");
  c = small_clip(true);
  c.mesh.target_deltas.clear();
  c.mesh.target_names.clear();
  EXPECT_EQ(field_of(c), "mesh.target_deltas");
  EXPECT_NO_THROW(encode_clip_glb(small_clip(false)));
}

// A JSON edit of a valid clip, then the field the reader blames.
std::string field_after(const std::function<void(json&)>& edit) {
  GlbParts parts = split(encode_clip_glb(small_clip(true)));
  edit(parts.doc);
  return error_of(join(parts)).field();
}

TEST(ClipFormat, ReaderNamesTheFieldOfHostileJson) {
  EXPECT_EQ(field_after([](json& d) { d["extras"]["oris_clip"]["frame_count"] = 1000000000; }),
            "animations[0].samplers[0].input");
  EXPECT_EQ(field_after([](json& d) { d["extras"]["oris_clip"]["frame_count"] = 2147483647; }),
            "extras.oris_clip.frame_count");  // its last frame would overflow
  EXPECT_EQ(field_after([](json& d) { d["extras"]["oris_clip"]["fps"] = 25.0; }), "animations[0].samplers[0].input");
  EXPECT_EQ(field_after([](json& d) { d["extras"]["oris_clip"]["start_frame"] = 1004; }),
            "animations[0].samplers[0].input");
  EXPECT_EQ(field_after([](json& d) { d["extras"]["oris_clip"]["version"] = 2; }), "extras.oris_clip.version");
  EXPECT_EQ(field_after([](json& d) { d["extras"].erase("oris_clip"); }), "extras.oris_clip");
  EXPECT_EQ(field_after([](json& d) { d["animations"][0]["name"] = "other"; }), "animations");
  const size_t output = 6;  // after POSITION, NORMAL, indices, 2 targets and the input times
  EXPECT_EQ(field_after([&](json& d) { d["accessors"][output]["count"] = 1000000000; }),
            "animations[0].samplers[0].output");
  EXPECT_EQ(field_after([&](json& d) { d["animations"][0]["samplers"][0]["output"] = 99; }),
            "animations[0].samplers[0].output");
  EXPECT_EQ(field_after([&](json& d) { d["accessors"][output].erase("bufferView"); }),
            "animations[0].samplers[0].output");
  EXPECT_EQ(field_after([](json& d) { d["bufferViews"][0]["byteLength"] = 4000000000u; }), "bufferViews[0]");
  EXPECT_EQ(field_after([](json& d) { d["nodes"][0]["extensions"]["ORIS_corrective_deltas"]["codec"] = "zstd"; }),
            "nodes[0].extensions.ORIS_corrective_deltas.codec");
  EXPECT_EQ(field_after([](json& d) {
              json& ext = d["nodes"][0]["extensions"]["ORIS_corrective_deltas"];
              d["accessors"][ext["deltas"].get<size_t>()]["count"] = 16;
            }),
            "nodes[0].extensions.ORIS_corrective_deltas.deltas");
  EXPECT_EQ(field_after([](json& d) {
              json& ext = d["nodes"][0]["extensions"]["ORIS_corrective_deltas"];
              d["accessors"][ext["vertices"].get<size_t>()]["count"] = 10;  // more than the 9 vertices
            }),
            "nodes[0].extensions.ORIS_corrective_deltas.vertices");
}

TEST(ClipFormat, ReaderRefusesCorruptCorrectiveVertices) {
  GlbParts parts = split(encode_clip_glb(small_clip(true)));
  const json& ext = parts.doc["nodes"][0]["extensions"]["ORIS_corrective_deltas"];
  const json& view = parts.doc["bufferViews"][parts.doc["accessors"][ext["vertices"].get<size_t>()]["bufferView"]
                                                  .get<size_t>()];
  const size_t at = view.value("byteOffset", size_t{0});
  const uint32_t vertex_9 = 9, vertex_0 = 0;
  std::string too_big = parts.bin, decreasing = parts.bin;
  std::memcpy(too_big.data() + at + 4, &vertex_9, 4);
  std::memcpy(decreasing.data() + at + 8, &vertex_0, 4);
  for (const std::string& bin : {too_big, decreasing}) {
    GlbParts bad = parts;
    bad.bin = bin;
    EXPECT_EQ(error_of(join(bad)).field(), "nodes[0].extensions.ORIS_corrective_deltas.vertices");
  }
}

// Every truncation and 500 random byte edits of a small clip: each throws GltfError (or, for an edit
// that keeps the file valid, decodes); nothing else escapes and nothing crashes (run under
// ORIS_SANITIZE=ON to have AddressSanitizer check the reads).
TEST(ClipFormat, SurvivesTruncatedAndCorruptedFiles) {
  const std::string glb = encode_clip_glb(small_clip(true));
  for (size_t n = 0; n < glb.size(); ++n) EXPECT_THROW(read(glb.substr(0, n)), GltfError) << n << " bytes";
  EXPECT_GT(oris::test::count_rejected_random_edits<GltfError>(glb, 500, 11, [](const std::string& b) { read(b); }), 0);
  std::mt19937 rng(11);
  uint32_t json_length;
  std::memcpy(&json_length, glb.data() + 12, 4);
  std::uniform_int_distribution<size_t> in_json(20, 20 + json_length - 1);
  for (int trial = 0; trial < 500; ++trial) {  // edits of the JSON only: numbers and names change
    std::string bad = glb;
    bad[in_json(rng)] = "0123456789\"{}[],:-e"[rng() % 19];
    try {
      read(bad);
    } catch (const GltfError&) {
    }
  }
}

}  // namespace
