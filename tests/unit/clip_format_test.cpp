// oris_gltf performance clips: a small clip written with encode_clip_glb reads back exactly (raw or
// pca_residual correctives, with or without portable targets), its times and layout are what clip.h
// says, inconsistent clips are refused, and corrupt or hostile bytes give a GltfError naming the field,
// never a crash.
#include "oris/gltf/clip.h"
#include "glb_parts.h"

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
#include "corrective_stream_writer.h"  // runtime/src (oris_runtime_internal)
#include "oris/corrective_stream.h"

namespace {

using nlohmann::json;
using oris::gltf::Clip;
using oris::gltf::ClipCorrectiveDecoder;
using oris::gltf::ClipCorrectives;
using oris::gltf::ClipPortableCorrectives;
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

using oris::test::GlbParts;
using oris::test::join_glb;
using oris::test::split_glb;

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
  const GlbParts parts = split_glb(encode_clip_glb(small_clip(true)));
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
  GlbParts parts = split_glb(encode_clip_glb(small_clip(true)));
  edit(parts.doc);
  return error_of(join_glb(parts)).field();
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
  GlbParts parts = split_glb(encode_clip_glb(small_clip(true)));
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
    EXPECT_EQ(error_of(join_glb(bad)).field(), "nodes[0].extensions.ORIS_corrective_deltas.vertices");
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


// ---------------------------------------------------------------------------------------------------
// pca_residual correctives and portable targets.

// A hand-made stream for small_clip's correctives (3 vertices, `frames` frames), rank 1 (int16): mean
// m[j] = 1e-4 (j + 1), column scale 2e-5 m, basis b[j] = 100 (j + 1) (-1)^j, coefficient f - 2 in
// frame f, grid step 1e-4 m, and one residual entry: frame 2, vertex 1, q = (1, 0, -1).
constexpr float kScale = 2e-5f, kStep = 1e-4f;
float stream_mean(size_t j) { return 1e-4f * float(j + 1); }
int16_t stream_basis(size_t j) { return int16_t(100 * int(j + 1) * (j % 2 ? -1 : 1)); }
std::string hand_stream(uint32_t frames, uint32_t vertices = 3) {
  std::vector<float> mean;
  std::vector<int16_t> basis;
  for (size_t j = 0; j < vertices * 3; ++j) {
    mean.push_back(stream_mean(j));
    basis.push_back(stream_basis(j));
  }
  std::vector<float> coefficients;
  for (uint32_t f = 0; f < frames; ++f) coefficients.push_back(float(f) - 2.0f);
  std::vector<uint8_t> residual;
  std::vector<uint32_t> offsets = {0};
  for (uint32_t f = 0; f < frames; ++f) {
    if (f == 2)
      residual.insert(residual.end(), {1, 1, uint8_t((1 + 2) * 25 + (0 + 2) * 5 + (-1 + 2))});  // n, gap, code
    else
      residual.push_back(0);  // no entry
    offsets.push_back(uint32_t(residual.size()));
  }
  return oris::build_corrective_stream(frames, vertices, 1, kStep, mean, {kScale}, basis, {}, coefficients, offsets,
                                       residual);
}

// What the hand stream decodes to: frame f, component j (vertex j / 3); float32 decoding is within a
// few float ulps of it (1e-8 m at these 3 cm deltas, far below the 1e-4 m residual step).
double hand_delta(int f, size_t j) {
  double d = double(stream_mean(j)) + double(float(f) - 2.0f) * double(kScale) * double(stream_basis(j));
  if (f == 2 && j == 3) d += kStep;
  if (f == 2 && j == 5) d -= kStep;
  return d;
}

// small_clip with pca_residual correctives and 1 + 2 portable targets on vertices 1, 4 and 7 (zero
// elsewhere): the offset at weight 1, basis targets at weights f / 4 and 1 - f / 4.
Clip pca_clip(bool with_portable = true) {
  Clip c = small_clip(false);
  ClipCorrectives k;
  k.vertices = {1, 4, 7};
  k.codec = oris::gltf::CorrectiveCodec::kPcaResidual;
  k.stream = hand_stream(5);
  k.tolerance_mm = 0.1;
  k.max_error_mm = 0.07;
  c.correctives = k;
  if (with_portable) {
    ClipPortableCorrectives p;
    p.target_deltas.assign(3, std::vector<float>(27, 0.0f));
    for (size_t t = 0; t < 3; ++t)
      for (uint32_t v : {1u, 4u, 7u})
        for (size_t a = 0; a < 3; ++a)
          p.target_deltas[t][v * 3 + a] = 1e-4f * float((t + 1) * (a + 1)) - 1e-4f * float(v);
    for (int f = 0; f < 5; ++f) p.weights.insert(p.weights.end(), {1.0f, 0.25f * f, 1.0f - 0.25f * f});
    p.max_error_mm = 0.3;
    c.portable = p;
  }
  return c;
}

TEST(ClipFormat, RoundTripsPcaResidualAndPortableTargets) {
  const Clip clip = pca_clip();
  const Clip back = read(encode_clip_glb(clip));
  expect_same_mesh(back, clip);  // the rig's two shapes only: the portable targets are split off
  EXPECT_EQ(back.weights, clip.weights);
  ASSERT_TRUE(back.correctives.has_value());
  EXPECT_EQ(back.correctives->codec, oris::gltf::CorrectiveCodec::kPcaResidual);
  EXPECT_EQ(back.correctives->vertices, (std::vector<uint32_t>{1, 4, 7}));
  EXPECT_EQ(back.correctives->stream, clip.correctives->stream);
  EXPECT_TRUE(back.correctives->deltas.empty());
  EXPECT_EQ(back.correctives->tolerance_mm, 0.1);
  EXPECT_EQ(back.correctives->max_error_mm, 0.07);
  ASSERT_TRUE(back.portable.has_value());
  EXPECT_EQ(back.portable->target_deltas, clip.portable->target_deltas);
  EXPECT_EQ(back.portable->weights, clip.portable->weights);
  EXPECT_EQ(back.portable->max_error_mm, 0.3);
  // Three targets, each sparse on 3 of 9 vertices: 3 x (2-byte index + 12-byte value) = 42 bytes, in
  // two views of 6 and 36 bytes (4-byte alignment pads between views, not inside them).
  EXPECT_EQ(back.portable->file_bytes, 3u * (6 + 36));

  const ClipCorrectiveDecoder decoder(back);
  EXPECT_EQ(decoder.frame_count(), 5);
  EXPECT_EQ(decoder.vertex_count(), 3u);
  for (int f = 0; f < 5; ++f) {
    const std::vector<float> d = decoder.decode(f);
    ASSERT_EQ(d.size(), 9u);
    for (size_t j = 0; j < 9; ++j) EXPECT_NEAR(d[j], hand_delta(f, j), 1e-8) << "frame " << f << " component " << j;
  }
  for (int f = 0; f < 5; ++f) {
    const std::vector<float> p = oris::gltf::evaluate_portable_correctives(*back.portable, f);
    ASSERT_EQ(p.size(), 27u);
    for (size_t j = 0; j < 27; ++j) {
      const double want = clip.portable->target_deltas[0][j] + 0.25 * f * clip.portable->target_deltas[1][j] +
                          (1.0 - 0.25 * f) * clip.portable->target_deltas[2][j];
      EXPECT_NEAR(p[j], want, 1e-9) << "frame " << f << " component " << j;
    }
  }
  EXPECT_THROW(decoder.decode(5), GltfError);
  EXPECT_THROW(oris::gltf::evaluate_portable_correctives(*back.portable, 5), GltfError);
}

TEST(ClipFormat, RawDecoderCopiesTheDeltasAndPortableWorksWithRaw) {
  Clip clip = small_clip(true);
  clip.portable = pca_clip().portable;
  const Clip back = read(encode_clip_glb(clip));
  EXPECT_EQ(back.correctives->codec, oris::gltf::CorrectiveCodec::kRaw);
  EXPECT_EQ(back.correctives->deltas, clip.correctives->deltas);
  EXPECT_EQ(back.portable->weights, clip.portable->weights);
  const ClipCorrectiveDecoder decoder(back);
  for (int f = 0; f < 5; ++f)
    EXPECT_EQ(decoder.decode(f), std::vector<float>(clip.correctives->deltas.begin() + f * 9,
                                                   clip.correctives->deltas.begin() + (f + 1) * 9));
  EXPECT_THROW(ClipCorrectiveDecoder{small_clip(false)}, GltfError);  // no correctives
}

TEST(ClipFormat, WritesThePortableAndStreamLayoutOfClipH) {
  const GlbParts parts = split_glb(encode_clip_glb(pca_clip()));
  const json& doc = parts.doc;
  const json& mesh = doc["meshes"][0];
  EXPECT_EQ(mesh["extras"]["targetNames"],
            json::array({"jawOpen", "blink", "oris_corrective_offset", "oris_corrective_000", "oris_corrective_001"}));
  const json& targets = mesh["primitives"][0]["targets"];
  ASSERT_EQ(targets.size(), 5u);
  EXPECT_EQ(mesh["weights"].size(), 5u);
  for (size_t t = 2; t < 5; ++t) {  // sparse on zeros: no bufferView, 3 moved vertices
    const json& a = doc["accessors"][targets[t]["POSITION"].get<size_t>()];
    EXPECT_FALSE(a.contains("bufferView")) << t;
    EXPECT_EQ(a["sparse"]["count"], 3) << t;
  }
  const json& sampler = doc["animations"][0]["samplers"][0];
  const std::vector<float> weights = accessor_floats(parts, sampler["output"], 1);
  ASSERT_EQ(weights.size(), 5u * 5u);  // per frame: 2 shapes, then offset and 2 basis weights
  EXPECT_EQ(weights[3 * 5 + 1], 1.0f - 0.25f * 3);  // frame 3, blink
  EXPECT_EQ(weights[3 * 5 + 2], 1.0f);              // the offset
  EXPECT_EQ(weights[3 * 5 + 3], 0.75f);
  EXPECT_EQ(weights[3 * 5 + 4], 0.25f);
  const json& pc = doc["extras"]["oris_clip"]["portable_correctives"];
  EXPECT_EQ(pc["first_target"], 2);
  EXPECT_EQ(pc["targets"], 3);
  EXPECT_EQ(pc["max_error_mm"], 0.3);

  const json& ext = doc["nodes"][0]["extensions"]["ORIS_corrective_deltas"];
  EXPECT_EQ(ext["codec"], "pca_residual");
  EXPECT_FALSE(ext.contains("deltas"));
  EXPECT_EQ(ext["tolerance_mm"], 0.1);
  EXPECT_EQ(ext["max_error_mm"], 0.07);
  const json& view = doc["bufferViews"][ext["stream"].get<size_t>()];
  EXPECT_EQ(view["byteOffset"].get<size_t>() % 4, 0u);
  EXPECT_FALSE(view.contains("byteStride"));
  const std::string stream = hand_stream(5);
  EXPECT_EQ(parts.bin.substr(view["byteOffset"].get<size_t>(), view["byteLength"].get<size_t>()), stream);
  EXPECT_EQ(doc["extensionsUsed"], json::array({"ORIS_corrective_deltas"}));
  EXPECT_FALSE(doc.contains("extensionsRequired"));
}

TEST(ClipFormat, EncoderRefusesInconsistentStreamsAndPortableTargets) {
  auto field_of = [](Clip c) { return encode_error(c).field(); };
  Clip c = pca_clip();
  c.correctives->stream = hand_stream(6);
  EXPECT_EQ(field_of(c), "correctives.stream");
  c = pca_clip();
  c.correctives->stream = hand_stream(5, 2);
  EXPECT_EQ(field_of(c), "correctives.stream");
  c = pca_clip();
  c.correctives->stream[0] = 'X';  // magic
  EXPECT_EQ(field_of(c), "correctives.stream");
  c = pca_clip();
  c.correctives->tolerance_mm = 0;
  EXPECT_EQ(field_of(c), "correctives.tolerance_mm");
  c = pca_clip();
  c.correctives->deltas.assign(45, 0.0f);
  EXPECT_EQ(field_of(c), "correctives.deltas");
  c = pca_clip();
  c.portable->weights[3] = 0.5f;  // frame 1's offset weight
  EXPECT_EQ(field_of(c), "portable.weights[3]");
  c = pca_clip();
  c.portable->weights[4] = 1.5f;
  EXPECT_EQ(field_of(c), "portable.weights[4]");
  c = pca_clip();
  c.portable->weights.pop_back();
  EXPECT_EQ(field_of(c), "portable.weights");
  c = pca_clip();
  c.portable->target_deltas[1].pop_back();
  EXPECT_EQ(field_of(c), "portable.target_deltas[1]");
  c = pca_clip();
  c.portable->target_deltas.clear();
  EXPECT_EQ(field_of(c), "portable.target_deltas");
  EXPECT_NO_THROW(encode_clip_glb(pca_clip(false)));
}

// A JSON or BIN edit of a valid pca_residual clip with portable targets, then the error.
GltfError error_after(const std::function<void(GlbParts&)>& edit) {
  GlbParts parts = split_glb(encode_clip_glb(pca_clip()));
  edit(parts);
  return error_of(join_glb(parts));
}

// Appends `bytes` to the BIN chunk as a new bufferView (4-byte aligned) and returns its index.
size_t add_view(GlbParts& parts, const std::string& bytes) {
  while (parts.bin.size() % 4) parts.bin.push_back('\0');
  parts.doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", parts.bin.size()}, {"byteLength", bytes.size()}});
  parts.bin += bytes;
  while (parts.bin.size() % 4) parts.bin.push_back('\0');
  parts.doc["buffers"][0]["byteLength"] = parts.bin.size();
  return parts.doc["bufferViews"].size() - 1;
}

TEST(ClipFormat, ReaderRefusesAStreamThatDisagreesWithTheClip) {
  const std::string field = "nodes[0].extensions.ORIS_corrective_deltas.stream";
  auto point_stream_at = [](const std::string& stream) {
    return [stream](GlbParts& p) {
      p.doc["nodes"][0]["extensions"]["ORIS_corrective_deltas"]["stream"] = add_view(p, stream);
    };
  };
  GltfError e = error_after(point_stream_at(hand_stream(6)));
  EXPECT_EQ(e.field(), field);
  EXPECT_NE(e.expected().find("frame_count 5"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("clip.glb"), std::string::npos) << e.what();
  e = error_after(point_stream_at(hand_stream(5, 2)));
  EXPECT_EQ(e.field(), field);
  EXPECT_NE(e.expected().find("vertex_count 3"), std::string::npos) << e.what();
  // A stream that does not parse: the stream's own message follows the field.
  std::string bad = hand_stream(5);
  bad[4] = 7;  // version
  oris::CorrectiveStream probe;
  std::string own;
  ASSERT_FALSE(probe.parse(reinterpret_cast<const uint8_t*>(bad.data()), bad.size(), &own));
  e = error_after(point_stream_at(bad));
  EXPECT_EQ(e.field(), field);
  EXPECT_NE(e.expected().find(own), std::string::npos) << e.what();
  EXPECT_EQ(error_after(point_stream_at(hand_stream(5).substr(0, 40))).field(), field);
  EXPECT_EQ(error_after([](GlbParts& p) { p.doc["nodes"][0]["extensions"]["ORIS_corrective_deltas"]["stream"] = 99; })
                .field(),
            "nodes[0].extensions.ORIS_corrective_deltas.stream");
  EXPECT_EQ(error_after([](GlbParts& p) {
              p.doc["nodes"][0]["extensions"]["ORIS_corrective_deltas"].erase("tolerance_mm");
            }).field(),
            "nodes[0].extensions.ORIS_corrective_deltas.tolerance_mm");
}

TEST(ClipFormat, ReaderRefusesPortableExtrasInconsistentWithTheTargets) {
  const std::string pc = "extras.oris_clip.portable_correctives";
  EXPECT_EQ(error_after([](GlbParts& p) { p.doc["extras"]["oris_clip"]["portable_correctives"]["targets"] = 2; })
                .field(),
            pc);
  EXPECT_EQ(error_after([](GlbParts& p) { p.doc["extras"]["oris_clip"]["portable_correctives"]["first_target"] = 0; })
                .field(),
            pc);
  EXPECT_EQ(error_after([](GlbParts& p) {
              json& x = p.doc["extras"]["oris_clip"]["portable_correctives"];
              x["first_target"] = 1;  // 1 + 4 targets: the count agrees but "blink" is no portable target
              x["targets"] = 4;
            }).field(),
            "meshes[0].extras.targetNames[1]");
  EXPECT_EQ(error_after([](GlbParts& p) { p.doc["meshes"][0]["extras"]["targetNames"][4] = "oris_corrective_007"; })
                .field(),
            "meshes[0].extras.targetNames[4]");
  EXPECT_EQ(error_after([](GlbParts& p) { p.doc["extras"]["oris_clip"]["portable_correctives"].erase("max_error_mm"); })
                .field(),
            pc + ".max_error_mm");
  EXPECT_EQ(error_after([](GlbParts& p) { p.doc["extras"]["oris_clip"]["portable_correctives"] = 3; }).field(), pc);
  // Weights in the BIN chunk: frame 1's offset weight 0.5, then frame 2's first basis weight 2.
  for (const auto& [index, value] : std::vector<std::pair<size_t, float>>{{5 + 2, 0.5f}, {10 + 3, 2.0f}}) {
    const GltfError e = error_after([index = index, value = value](GlbParts& p) {
      const json& a = p.doc["accessors"][p.doc["animations"][0]["samplers"][0]["output"].get<size_t>()];
      const size_t at = p.doc["bufferViews"][a["bufferView"].get<size_t>()]["byteOffset"].get<size_t>();
      std::memcpy(p.bin.data() + at + index * 4, &value, 4);
    });
    EXPECT_EQ(e.field(), "animations[0].samplers[0].output") << e.what();
  }
}

// Every truncation and 500 random byte edits of a pca_residual clip with portable targets: GltfError
// only (or a clip that still reads), never another exception or a crash.
TEST(ClipFormat, SurvivesTruncatedAndCorruptedPcaResidualClips) {
  const std::string glb = encode_clip_glb(pca_clip());
  for (size_t n = 0; n < glb.size(); ++n) EXPECT_THROW(read(glb.substr(0, n)), GltfError) << n << " bytes";
  EXPECT_GT(oris::test::count_rejected_random_edits<GltfError>(glb, 500, 12, [](const std::string& b) { read(b); }), 0);
  // Edits confined to the stream's bytes: each is refused, or the clip reads and decodes every frame.
  const GlbParts parts = split_glb(glb);
  const json& view = parts.doc["bufferViews"][parts.doc["nodes"][0]["extensions"]["ORIS_corrective_deltas"]["stream"]
                                                  .get<size_t>()];
  const size_t begin = glb.size() - parts.bin.size() + view["byteOffset"].get<size_t>();
  const size_t length = view["byteLength"].get<size_t>();
  std::mt19937 rng(13);
  for (int trial = 0; trial < 500; ++trial) {
    std::string bad = glb;
    bad[begin + rng() % length] = static_cast<char>(rng() & 0xFF);
    try {
      const Clip c = read(bad);
      const ClipCorrectiveDecoder decoder(c);
      for (int f = 0; f < c.frame_count; ++f) decoder.decode(f);
    } catch (const GltfError&) {
    }
  }
}

}  // namespace
