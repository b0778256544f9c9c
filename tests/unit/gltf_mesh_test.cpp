// oris_gltf: glTF files built here byte by byte (JSON + buffers), decoded, and checked against the
// values put in; malformed files give their own errors; a written rig reads back.
#include "oris/gltf/gltf_mesh.h"

#include <gtest/gtest.h>
#include <tiny_gltf.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "byte_corruption.h"
#include <vector>

namespace {

using nlohmann::json;
using oris::gltf::GltfError;
using oris::gltf::GltfMesh;
using oris::gltf::read_gltf_mesh_from_memory;

constexpr int kByte = 5120, kUnsignedByte = 5121, kShort = 5122, kUnsignedShort = 5123, kUnsignedInt = 5125,
              kFloat = 5126;

// A glTF document and its one binary buffer, assembled by hand.
struct GltfBuilder {
  std::string bin;
  json doc = {{"asset", {{"version", "2.0"}}},
              {"bufferViews", json::array()},
              {"accessors", json::array()},
              {"meshes", json::array()}};

  template <class T>
  size_t view(const std::vector<T>& values, size_t stride = 0) {
    return view_bytes(std::string(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T)), stride);
  }
  size_t view_bytes(const std::string& bytes, size_t stride = 0) {
    while (bin.size() % 4) bin.push_back('\0');
    json v = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes.size()}};
    if (stride) v["byteStride"] = stride;
    bin += bytes;
    doc["bufferViews"].push_back(v);
    return doc["bufferViews"].size() - 1;
  }
  size_t accessor(json a) {
    doc["accessors"].push_back(std::move(a));
    return doc["accessors"].size() - 1;
  }
  size_t vec3_floats(const std::vector<float>& xyz) {
    return accessor(
        {{"bufferView", view(xyz)}, {"componentType", kFloat}, {"count", xyz.size() / 3}, {"type", "VEC3"}});
  }
  template <class T>
  size_t scalars(const std::vector<T>& values, int component_type) {
    return accessor({{"bufferView", view(values)},
                     {"componentType", component_type},
                     {"count", values.size()},
                     {"type", "SCALAR"}});
  }
  json& mesh(const std::string& name) {
    doc["meshes"].push_back({{"name", name}, {"primitives", json::array()}});
    return doc["meshes"].back();
  }

  json finished_doc() const {
    json d = doc;
    std::string padded = bin;
    while (padded.size() % 4) padded.push_back('\0');
    d["buffers"] = json::array({{{"byteLength", padded.size()}}});
    return d;
  }
  std::string glb() const {
    std::string padded = bin;
    while (padded.size() % 4) padded.push_back('\0');
    std::string text = finished_doc().dump();
    while (text.size() % 4) text.push_back(' ');
    std::string out = "glTF";
    auto u32 = [&](uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
    u32(2);
    u32(static_cast<uint32_t>(12 + 8 + text.size() + 8 + padded.size()));
    u32(static_cast<uint32_t>(text.size()));
    u32(0x4E4F534A);
    out += text;
    u32(static_cast<uint32_t>(padded.size()));
    u32(0x004E4942);
    out += padded;
    return out;
  }
  // A .gltf with the buffer in a base64 data URI.
  std::string gltf_with_data_uri() const {
    static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string b64;
    for (size_t i = 0; i < bin.size(); i += 3) {
      uint32_t n = uint32_t(uint8_t(bin[i])) << 16;
      if (i + 1 < bin.size()) n |= uint32_t(uint8_t(bin[i + 1])) << 8;
      if (i + 2 < bin.size()) n |= uint8_t(bin[i + 2]);
      b64 += digits[(n >> 18) & 63];
      b64 += digits[(n >> 12) & 63];
      b64 += i + 1 < bin.size() ? digits[(n >> 6) & 63] : '=';
      b64 += i + 2 < bin.size() ? digits[n & 63] : '=';
    }
    json d = doc;
    d["buffers"] = json::array({{{"byteLength", bin.size()}, {"uri", "data:application/octet-stream;base64," + b64}}});
    return d.dump();
  }
};

GltfMesh read(const std::string& bytes, const std::string& mesh_name = "") {
  return read_gltf_mesh_from_memory(bytes, "test.glb", ".", mesh_name);
}

// The error a file gives (fails the test when it gives none).
GltfError error_of(const std::string& bytes, const std::string& mesh_name = "") {
  try {
    read(bytes, mesh_name);
  } catch (const GltfError& e) {
    return e;
  }
  ADD_FAILURE() << "expected a GltfError";
  return GltfError("", "", "");
}

// A unit quad: 4 vertices, 2 triangles.
const std::vector<float> kQuad = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
const std::vector<uint16_t> kQuadIndices = {0, 1, 2, 0, 2, 3};

// The quad with two float targets, named, with oris_unit_m.
GltfBuilder quad_with_targets() {
  GltfBuilder b;
  const size_t position = b.vec3_floats(kQuad);
  const size_t indices = b.scalars(kQuadIndices, kUnsignedShort);
  const size_t t0 = b.vec3_floats({0, 0, 1, 0, 0, 2, 0, 0, 3, 0, 0, 4});
  const size_t t1 = b.vec3_floats({0.5f, 0, 0, 0, 0, 0, 0, 0, 0, 0, -0.25f, 0});
  json& m = b.mesh("face");
  m["primitives"].push_back({{"attributes", {{"POSITION", position}}},
                             {"indices", indices},
                             {"targets", json::array({{{"POSITION", t0}}, {{"POSITION", t1}}})}});
  m["extras"] = {{"targetNames", {"lift", "pinch"}}, {"oris_unit_m", 0.01}};
  return b;
}

TEST(GltfMesh, DecodesDenseFloatTargetsNamesAndUnit) {
  const GltfMesh mesh = read(quad_with_targets().glb());
  EXPECT_EQ(mesh.name, "face");
  EXPECT_EQ(mesh.positions, kQuad);
  EXPECT_EQ(mesh.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
  ASSERT_EQ(mesh.target_count(), 2u);
  EXPECT_EQ(mesh.target_names, (std::vector<std::string>{"lift", "pinch"}));
  EXPECT_TRUE(mesh.target_names_from_file);
  EXPECT_EQ(mesh.target_deltas[0], (std::vector<float>{0, 0, 1, 0, 0, 2, 0, 0, 3, 0, 0, 4}));
  EXPECT_EQ(mesh.target_deltas[1], (std::vector<float>{0.5f, 0, 0, 0, 0, 0, 0, 0, 0, 0, -0.25f, 0}));
  ASSERT_TRUE(mesh.unit_m.has_value());
  EXPECT_DOUBLE_EQ(*mesh.unit_m, 0.01);
}

TEST(GltfMesh, ReadsGltfWithDataUriAndWithExternalBin) {
  const GltfBuilder b = quad_with_targets();
  EXPECT_EQ(read(b.gltf_with_data_uri()).target_deltas[0][11], 4.0f);

  const auto dir = std::filesystem::temp_directory_path() / ("oris_gltf_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  json d = b.doc;
  d["buffers"] = json::array({{{"byteLength", b.bin.size()}, {"uri", "quad%20data.bin"}}});
  std::ofstream(dir / "quad data.bin", std::ios::binary) << b.bin;
  std::ofstream(dir / "quad.gltf") << d.dump();
  const GltfMesh mesh = oris::gltf::read_gltf_mesh((dir / "quad.gltf").string());
  EXPECT_EQ(mesh.positions, kQuad);
  EXPECT_EQ(mesh.target_deltas[1][0], 0.5f);
  std::filesystem::remove_all(dir);
}

TEST(GltfMesh, HonoursByteStrideOfInterleavedAttributes) {
  // One bufferView interleaving POSITION and its target per vertex: 24 bytes per vertex.
  GltfBuilder b;
  std::vector<float> interleaved;
  for (int v = 0; v < 4; ++v) {
    interleaved.insert(interleaved.end(), kQuad.begin() + v * 3, kQuad.begin() + v * 3 + 3);
    interleaved.insert(interleaved.end(), {float(v), float(10 * v), -1.0f});
  }
  const size_t view = b.view(interleaved, 24);
  const size_t position = b.accessor({{"bufferView", view}, {"componentType", kFloat}, {"count", 4}, {"type", "VEC3"}});
  const size_t target =
      b.accessor({{"bufferView", view}, {"byteOffset", 12}, {"componentType", kFloat}, {"count", 4}, {"type", "VEC3"}});
  b.mesh("m")["primitives"].push_back({{"attributes", {{"POSITION", position}}},
                                       {"indices", b.scalars(kQuadIndices, kUnsignedShort)},
                                       {"targets", json::array({{{"POSITION", target}}})}});
  const GltfMesh mesh = read(b.glb());
  EXPECT_EQ(mesh.positions, kQuad);
  EXPECT_EQ(mesh.target_deltas[0], (std::vector<float>{0, 0, -1, 1, 10, -1, 2, 20, -1, 3, 30, -1}));
  EXPECT_EQ(mesh.target_names, (std::vector<std::string>{"target_0"}));  // no targetNames: default names
  EXPECT_FALSE(mesh.target_names_from_file);
  EXPECT_FALSE(mesh.unit_m.has_value());
}

TEST(GltfMesh, DecodesSparseTargetsOnABufferViewAndOnZeros) {
  GltfBuilder b;
  const size_t position = b.vec3_floats(kQuad);
  const size_t indices = b.scalars(kQuadIndices, kUnsignedShort);
  // Sparse over a dense base: vertices 1 and 3 replaced.
  const size_t base_view = b.view(std::vector<float>{1, 1, 1, 2, 2, 2, 3, 3, 3, 4, 4, 4});
  const size_t over_indices = b.view(std::vector<uint32_t>{1, 3});
  const size_t over_values = b.view(std::vector<float>{-1, -2, -3, 7, 8, 9});
  const size_t on_view = b.accessor({{"bufferView", base_view},
                                     {"componentType", kFloat},
                                     {"count", 4},
                                     {"type", "VEC3"},
                                     {"sparse",
                                      {{"count", 2},
                                       {"indices", {{"bufferView", over_indices}, {"componentType", kUnsignedInt}}},
                                       {"values", {{"bufferView", over_values}}}}}});
  // Sparse on zeros (no bufferView), uint8 indices with a byteOffset, values with a byteOffset.
  const size_t zero_indices = b.view(std::vector<uint8_t>{0xEE, 2});
  const size_t zero_values = b.view(std::vector<float>{99, 99, 99, 0.5f, 0.25f, 0.125f});
  const size_t on_zeros =
      b.accessor({{"componentType", kFloat},
                  {"count", 4},
                  {"type", "VEC3"},
                  {"sparse",
                   {{"count", 1},
                    {"indices", {{"bufferView", zero_indices}, {"byteOffset", 1}, {"componentType", kUnsignedByte}}},
                    {"values", {{"bufferView", zero_values}, {"byteOffset", 12}}}}}});
  // No bufferView, no sparse: all zeros.
  const size_t zeros = b.accessor({{"componentType", kFloat}, {"count", 4}, {"type", "VEC3"}});
  b.mesh("m")["primitives"].push_back(
      {{"attributes", {{"POSITION", position}}},
       {"indices", indices},
       {"targets", json::array({{{"POSITION", on_view}}, {{"POSITION", on_zeros}}, {{"POSITION", zeros}}})}});
  const GltfMesh mesh = read(b.glb());
  ASSERT_EQ(mesh.target_count(), 3u);
  EXPECT_EQ(mesh.target_deltas[0], (std::vector<float>{1, 1, 1, -1, -2, -3, 3, 3, 3, 7, 8, 9}));
  EXPECT_EQ(mesh.target_deltas[1], (std::vector<float>{0, 0, 0, 0, 0, 0, 0.5f, 0.25f, 0.125f, 0, 0, 0}));
  EXPECT_EQ(mesh.target_deltas[2], std::vector<float>(12, 0.0f));
}

TEST(GltfMesh, DecodesQuantizedTargetsNormalizedAndNot) {
  // KHR_mesh_quantization: VEC3 of bytes padded to 4-byte strides, of shorts to 8-byte strides.
  GltfBuilder b;
  b.doc["extensionsUsed"] = {"KHR_mesh_quantization"};
  b.doc["extensionsRequired"] = {"KHR_mesh_quantization"};
  // Base POSITION as unnormalized UNSIGNED_SHORT (the quad, scaled by 1000).
  const std::vector<uint16_t> position_u16 = {0, 0, 0, 0, 1000, 0, 0, 0, 1000, 1000, 0, 0, 0, 1000, 0, 0};
  const size_t position = b.accessor(
      {{"bufferView", b.view(position_u16, 8)}, {"componentType", kUnsignedShort}, {"count", 4}, {"type", "VEC3"}});
  const std::vector<int8_t> bytes = {-128, -127, 0, 0, 127, 64, -64, 0, 1, 2, 3, 0, -1, -2, -3, 0};
  const std::vector<int16_t> shorts = {-32768, -32767, 0, 0, 32767, 16384, -16384, 0, 1, 2, 3, 0, -1, -2, -3, 0};
  const size_t bytes_view = b.view(bytes, 4), shorts_view = b.view(shorts, 8);
  auto quantized = [&](size_t view, int type, bool normalized) {
    return b.accessor(
        {{"bufferView", view}, {"componentType", type}, {"normalized", normalized}, {"count", 4}, {"type", "VEC3"}});
  };
  const size_t t_byte_norm = quantized(bytes_view, kByte, true), t_byte = quantized(bytes_view, kByte, false);
  const size_t t_short_norm = quantized(shorts_view, kShort, true), t_short = quantized(shorts_view, kShort, false);
  b.mesh("m")["primitives"].push_back({{"attributes", {{"POSITION", position}}},
                                       {"indices", b.scalars(std::vector<uint8_t>{0, 1, 2, 0, 2, 3}, kUnsignedByte)},
                                       {"targets", json::array({{{"POSITION", t_byte_norm}},
                                                                {{"POSITION", t_byte}},
                                                                {{"POSITION", t_short_norm}},
                                                                {{"POSITION", t_short}}})}});
  const GltfMesh mesh = read(b.glb());
  EXPECT_EQ(mesh.positions, (std::vector<float>{0, 0, 0, 1000, 0, 0, 1000, 1000, 0, 0, 1000, 0}));
  EXPECT_EQ(mesh.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
  // Normalized signed: max(c / 127, -1), so -128 and -127 both give -1.
  const std::vector<float>& bn = mesh.target_deltas[0];
  EXPECT_EQ(bn[0], -1.0f);
  EXPECT_EQ(bn[1], -1.0f);
  EXPECT_EQ(bn[2], 0.0f);
  EXPECT_EQ(bn[3], 1.0f);
  EXPECT_FLOAT_EQ(bn[4], 64.0f / 127.0f);
  EXPECT_FLOAT_EQ(bn[5], -64.0f / 127.0f);
  EXPECT_FLOAT_EQ(bn[6], 1.0f / 127.0f);
  EXPECT_EQ(mesh.target_deltas[1], (std::vector<float>{-128, -127, 0, 127, 64, -64, 1, 2, 3, -1, -2, -3}));
  const std::vector<float>& sn = mesh.target_deltas[2];
  EXPECT_EQ(sn[0], -1.0f);
  EXPECT_EQ(sn[1], -1.0f);
  EXPECT_EQ(sn[3], 1.0f);
  EXPECT_FLOAT_EQ(sn[4], 16384.0f / 32767.0f);
  EXPECT_FLOAT_EQ(sn[11], -3.0f / 32767.0f);
  EXPECT_EQ(mesh.target_deltas[3], (std::vector<float>{-32768, -32767, 0, 32767, 16384, -16384, 1, 2, 3, -1, -2, -3}));
}

TEST(GltfMesh, ReadsNormalizedUnsignedPositions) {
  GltfBuilder b;
  const size_t position =
      b.accessor({{"bufferView", b.view(std::vector<uint8_t>{0, 255, 51, 0, 255, 0, 0, 0, 0, 0, 255, 0}, 4)},
                  {"componentType", kUnsignedByte},
                  {"normalized", true},
                  {"count", 3},
                  {"type", "VEC3"}});
  b.mesh("m")["primitives"].push_back({{"attributes", {{"POSITION", position}}}});  // non-indexed
  const GltfMesh mesh = read(b.glb());
  EXPECT_EQ(mesh.positions, (std::vector<float>{0, 1, 0.2f, 1, 0, 0, 0, 0, 1}));
  EXPECT_EQ(mesh.indices, (std::vector<uint32_t>{0, 1, 2}));
  EXPECT_EQ(mesh.target_count(), 0u);
}

TEST(GltfMesh, ConcatenatesPrimitivesOffsettingIndices) {
  GltfBuilder b;
  json& m = b.mesh("two");
  // First: the quad with uint8 indices. Second: one triangle, non-indexed, uint32-free.
  m["primitives"].push_back({{"attributes", {{"POSITION", b.vec3_floats(kQuad)}}},
                             {"indices", b.scalars(std::vector<uint8_t>{0, 1, 2, 0, 2, 3}, kUnsignedByte)},
                             {"targets", json::array({{{"POSITION", b.vec3_floats(std::vector<float>(12, 1.0f))}}})}});
  m["primitives"].push_back({{"attributes", {{"POSITION", b.vec3_floats({5, 5, 5, 6, 5, 5, 5, 6, 5})}}},
                             {"indices", b.scalars(std::vector<uint32_t>{2, 1, 0}, kUnsignedInt)},
                             {"targets", json::array({{{"POSITION", b.vec3_floats({0, 0, 7, 0, 0, 8, 0, 0, 9})}}})}});
  m["extras"] = {{"targetNames", {"up"}}};
  const GltfMesh mesh = read(b.glb());
  EXPECT_EQ(mesh.vertex_count(), 7u);
  EXPECT_EQ(mesh.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 6, 5, 4}));
  EXPECT_EQ(mesh.positions[12], 5.0f);
  ASSERT_EQ(mesh.target_count(), 1u);
  EXPECT_EQ(mesh.target_deltas[0], (std::vector<float>{1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 0, 0, 7, 0, 0, 8, 0, 0, 9}));
}

TEST(GltfMesh, PicksTheMeshByNameOrTheFirstWithTargets) {
  GltfBuilder b = quad_with_targets();
  // Put a target-less mesh first.
  json eyes = {{"name", "eyes"}, {"primitives", json::array({{{"attributes", {{"POSITION", 0}}}, {"indices", 1}}})}};
  b.doc["meshes"].insert(b.doc["meshes"].begin(), eyes);
  EXPECT_EQ(read(b.glb()).name, "face");
  EXPECT_EQ(read(b.glb(), "eyes").name, "eyes");
  EXPECT_EQ(read(b.glb(), "eyes").target_count(), 0u);
  const GltfError e = error_of(b.glb(), "nose");
  EXPECT_EQ(e.field(), "meshes");
  EXPECT_NE(std::string(e.what()).find("'nose'"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("'eyes', 'face'"), std::string::npos) << e.what();

  b.doc["meshes"][1] = eyes;  // now no mesh has targets
  EXPECT_NE(std::string(error_of(b.glb()).what()).find("none has morph targets"), std::string::npos);
}

// --- malformed files: each its own error, naming the field ---

TEST(GltfMeshErrors, AccessorOutOfRange) {
  GltfBuilder b = quad_with_targets();
  b.doc["meshes"][0]["primitives"][0]["targets"][1]["POSITION"] = 17;
  const GltfError e = error_of(b.glb());
  EXPECT_EQ(e.file(), "test.glb");
  EXPECT_EQ(e.field(), "meshes[0].primitives[0].targets[1].POSITION");
  EXPECT_NE(e.expected().find("accessors 17 does not exist (the file has 4)"), std::string::npos) << e.what();
}

TEST(GltfMeshErrors, BufferViewOutOfRangeAndBufferTooShort) {
  {
    GltfBuilder b = quad_with_targets();
    b.doc["accessors"][2]["bufferView"] = 9;
    EXPECT_EQ(error_of(b.glb()).field(), "accessors[2].bufferView");
  }
  {
    GltfBuilder b = quad_with_targets();
    b.doc["bufferViews"][1]["buffer"] = 1;  // the file has one buffer
    const GltfError e = error_of(b.glb());
    EXPECT_EQ(e.field(), "bufferViews[1].buffer");
    EXPECT_EQ(e.expected(), "buffers 1 does not exist (the file has 1)");
  }
  {
    GltfBuilder b = quad_with_targets();
    json d = b.doc;
    d["buffers"] = json::array({{{"byteLength", b.bin.size()}, {"uri", "no_such_file.bin"}}});
    EXPECT_EQ(error_of(d.dump()).field(), "buffers[0].uri");
  }
  {
    GltfBuilder b = quad_with_targets();
    b.doc["bufferViews"][3]["byteLength"] = 4096;  // past the end of the buffer
    const GltfError e = error_of(b.glb());
    EXPECT_EQ(e.field(), "bufferViews[3]");
    EXPECT_NE(e.expected().find("inside buffer 0, which has"), std::string::npos) << e.what();
  }
  {
    GltfBuilder b = quad_with_targets();
    b.doc["bufferViews"][2]["byteLength"] = 40;  // 4 VEC3 floats need 48
    const GltfError e = error_of(b.glb());
    EXPECT_EQ(e.field(), "meshes[0].primitives[0].targets[0].POSITION");
    EXPECT_NE(e.expected().find("accessor 2 needs 4 elements of 12 bytes"), std::string::npos) << e.what();
  }
  {
    // The GLB's BIN chunk is shorter than buffers[0].byteLength says.
    GltfBuilder b = quad_with_targets();
    json d = b.finished_doc();
    std::string glb = b.glb();
    const std::string needle = "\"byteLength\":" + std::to_string(d["buffers"][0]["byteLength"].get<size_t>()) + "}]";
    ASSERT_NE(glb.find(needle), std::string::npos);
    glb.replace(glb.find(needle), needle.size(),
                "\"byteLength\":" + std::to_string(d["buffers"][0]["byteLength"].get<size_t>() + 4) + "}]");
    const GltfError e = error_of(glb);
    EXPECT_EQ(e.field(), "buffers[0].byteLength");
  }
}

TEST(GltfMeshErrors, IndexAtOrAboveTheVertexCount) {
  GltfBuilder b;
  b.mesh("m")["primitives"].push_back(
      {{"attributes", {{"POSITION", b.vec3_floats(kQuad)}}},
       {"indices", b.scalars(std::vector<uint16_t>{0, 1, 2, 0, 2, 4}, kUnsignedShort)}});
  const GltfError e = error_of(b.glb());
  EXPECT_EQ(e.field(), "meshes[0].primitives[0].indices");
  EXPECT_NE(e.expected().find("element 5 is 4 but the primitive has 4 vertices"), std::string::npos) << e.what();
}

TEST(GltfMeshErrors, MissingPositionAndWrongComponentType) {
  {
    GltfBuilder b = quad_with_targets();
    b.doc["meshes"][0]["primitives"][0]["attributes"] = {{"NORMAL", 0}};
    EXPECT_EQ(error_of(b.glb()).field(), "meshes[0].primitives[0].attributes.POSITION");
  }
  {
    GltfBuilder b = quad_with_targets();
    b.doc["accessors"][3]["componentType"] = kUnsignedInt;
    const GltfError e = error_of(b.glb());
    EXPECT_EQ(e.field(), "meshes[0].primitives[0].targets[1].POSITION");
    EXPECT_NE(e.expected().find("accessor 3 has componentType 5125 (UNSIGNED_INT) but"), std::string::npos) << e.what();
  }
  {
    GltfBuilder b = quad_with_targets();
    b.doc["accessors"][2]["count"] = 3;
    EXPECT_NE(error_of(b.glb()).expected().find("accessor 2 has count 3 but the primitive has 4 vertices"),
              std::string::npos);
  }
}

TEST(GltfMeshErrors, SparseIndexOutOfRangeAndBadTargetNames) {
  {
    GltfBuilder b = quad_with_targets();
    const size_t idx = b.view(std::vector<uint16_t>{4, 0});
    const size_t val = b.view(std::vector<float>{1, 2, 3});
    b.doc["accessors"][2]["sparse"] = {{"count", 1},
                                       {"indices", {{"bufferView", idx}, {"componentType", kUnsignedShort}}},
                                       {"values", {{"bufferView", val}}}};
    const GltfError e = error_of(b.glb());
    EXPECT_EQ(e.field(), "accessors[2].sparse.indices");
    EXPECT_NE(e.expected().find("is 4 but the accessor has count 4"), std::string::npos) << e.what();
  }
  {
    GltfBuilder b = quad_with_targets();
    b.doc["meshes"][0]["extras"]["targetNames"] = {"only_one"};
    EXPECT_EQ(error_of(b.glb()).field(), "meshes[0].extras.targetNames");
  }
  {
    GltfBuilder b = quad_with_targets();
    b.doc["meshes"][0]["extras"]["oris_unit_m"] = -1;
    EXPECT_EQ(error_of(b.glb()).field(), "meshes[0].extras.oris_unit_m");
  }
}

TEST(GltfMeshErrors, UnsupportedRequiredExtensionAndNotGltf) {
  GltfBuilder b = quad_with_targets();
  b.doc["extensionsRequired"] = {"KHR_mesh_quantization", "EXT_meshopt_compression"};
  const GltfError e = error_of(b.glb());
  EXPECT_EQ(e.field(), "extensionsRequired");
  EXPECT_NE(e.expected().find("unsupported required extension"), std::string::npos);
  EXPECT_NE(e.expected().find("EXT_meshopt_compression"), std::string::npos);
  EXPECT_EQ(e.expected().find("KHR_mesh_quantization,"), std::string::npos);

  EXPECT_NE(error_of("not json at all").expected().find("does not parse"), std::string::npos);
  EXPECT_EQ(error_of(R"({"asset": {"version": "1.0"}})").field(), "asset.version");
  EXPECT_EQ(error_of(R"({"asset": {"version": "2.0"}})").field(), "meshes");
  EXPECT_EQ(error_of("glTF\2\0\0\0").field(), "GLB header");
  std::string lying = quad_with_targets().glb();
  std::memset(&lying[8], 0, 4);  // header.length 0: shorter than the header itself
  EXPECT_EQ(error_of(lying).field(), "GLB header.length");
  lying = quad_with_targets().glb();
  lying[15] = '\x10';  // the JSON chunk runs past the file
  EXPECT_EQ(error_of(lying).field(), "GLB chunk 0.chunkLength");
}

// Truncations and byte flips of a valid GLB: every one decodes or throws GltfError, never crashes or
// reads out of bounds (run under ORIS_SANITIZE=ON to have AddressSanitizer check the second part).
TEST(GltfMeshErrors, SurvivesTruncatedAndCorruptedFiles) {
  const std::string glb = quad_with_targets().glb();
  for (size_t n = 0; n < glb.size(); ++n) {
    try {
      read(glb.substr(0, n));
    } catch (const GltfError&) {
    }
  }
  for (size_t at = 0; at < 32; ++at) {  // the GLB header and chunk headers, each byte set to extremes
    for (char value : {'\x00', '\x01', '\x10', '\x7F', '\xFF'}) {
      std::string bad = glb;
      bad[at] = value;
      try {
        read(bad);
      } catch (const GltfError&) {
      }
    }
  }
  EXPECT_GT(oris::test::count_rejected_random_edits<GltfError>(glb, 3000, 7, [&](const std::string& b) { read(b); }), 0);
}

// --- writing ---

GltfMesh grid_rig() {
  // A 3 x 3 grid of vertices, 8 triangles, and 3 targets: one that moves 1 vertex (sparse is smaller),
  // one that moves all (dense), one that moves none.
  GltfMesh m;
  m.name = "face";
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 3; ++x) m.positions.insert(m.positions.end(), {float(x), float(y), 0.25f * float(x * y)});
  for (uint32_t y = 0; y < 2; ++y)
    for (uint32_t x = 0; x < 2; ++x) {
      const uint32_t a = y * 3 + x;
      m.indices.insert(m.indices.end(), {a, a + 1, a + 4, a, a + 4, a + 3});
    }
  m.target_names = {"poke", "lift", "still"};
  m.target_deltas.assign(3, std::vector<float>(27, 0.0f));
  m.target_deltas[0][4 * 3 + 2] = 0.5f;
  for (size_t i = 0; i < 27; ++i) m.target_deltas[1][i] = (i % 3 == 1) ? 1.5f : -0.125f * float(i);
  m.unit_m = 0.01;
  return m;
}

json glb_json(const std::string& glb) {
  uint32_t length;
  std::memcpy(&length, glb.data() + 12, 4);
  return json::parse(glb.substr(20, length));
}

TEST(GlbWriter, RoundTripsWithSparseDenseAndEmptyTargets) {
  const GltfMesh in = grid_rig();
  const std::string glb = oris::gltf::encode_rig_glb(in);
  const GltfMesh out = read(glb);
  EXPECT_EQ(out.name, "face");
  EXPECT_EQ(out.positions, in.positions);
  EXPECT_EQ(out.indices, in.indices);
  EXPECT_EQ(out.target_names, in.target_names);
  EXPECT_EQ(out.target_deltas, in.target_deltas);
  EXPECT_DOUBLE_EQ(out.unit_m.value_or(0), 0.01);

  const json d = glb_json(glb);
  const json& prim = d["meshes"][0]["primitives"][0];
  EXPECT_TRUE(prim["attributes"].contains("NORMAL"));
  const json& accessors = d["accessors"];
  EXPECT_TRUE(accessors[prim["targets"][0]["POSITION"].get<size_t>()].contains("sparse"));
  EXPECT_FALSE(accessors[prim["targets"][0]["POSITION"].get<size_t>()].contains("bufferView"));
  EXPECT_TRUE(accessors[prim["targets"][1]["POSITION"].get<size_t>()].contains("bufferView"));
  EXPECT_FALSE(accessors[prim["targets"][2]["POSITION"].get<size_t>()].contains("bufferView"));
  EXPECT_EQ(d["meshes"][0]["extras"]["targetNames"], json({"poke", "lift", "still"}));
  EXPECT_EQ(d["meshes"][0]["weights"].size(), 3u);
  // Every POSITION accessor has min and max (glTF requires them); the sparse target's include 0.
  const json& poke = accessors[prim["targets"][0]["POSITION"].get<size_t>()];
  EXPECT_EQ(poke["min"], json({0.0, 0.0, 0.0}));
  EXPECT_EQ(poke["max"], json({0.0, 0.0, 0.5}));
  EXPECT_EQ(accessors[0]["max"], json({2.0, 2.0, 1.0}));

  oris::gltf::GlbWriteOptions dense;
  dense.allow_sparse = false;
  EXPECT_EQ(read(oris::gltf::encode_rig_glb(in, dense)).target_deltas, in.target_deltas);
}

TEST(GlbWriter, WritesNormalsOfTheNeutral) {
  const GltfMesh in = grid_rig();
  const std::vector<float> normals =
      oris::gltf::compute_vertex_normals({0, 0, 0, 1, 0, 0, 0, 1, 0, 5, 5, 5}, {0, 1, 2});
  EXPECT_EQ(normals, (std::vector<float>{0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1}));  // CCW in the xy plane: +z
  const std::vector<float> grid = oris::gltf::compute_vertex_normals(in.positions, in.indices);
  for (size_t v = 0; v < 9; ++v) {
    const float* n = &grid[v * 3];
    EXPECT_NEAR(n[0] * n[0] + n[1] * n[1] + n[2] * n[2], 1.0f, 1e-5f);
    EXPECT_GT(n[2], 0.0f);  // the grid faces +z
  }
}

TEST(GlbWriter, OutputParsesWithTinygltf) {
  const std::string glb = oris::gltf::encode_rig_glb(grid_rig());
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string err, warn;
  ASSERT_TRUE(loader.LoadBinaryFromMemory(&model, &err, &warn, reinterpret_cast<const unsigned char*>(glb.data()),
                                          static_cast<unsigned int>(glb.size())))
      << err;
  ASSERT_EQ(model.meshes.size(), 1u);
  EXPECT_EQ(model.meshes[0].primitives[0].targets.size(), 3u);
  EXPECT_EQ(model.accessors[0].count, 9u);
  EXPECT_EQ(model.nodes[0].mesh, 0);
}

TEST(GlbWriter, RejectsInconsistentMeshes) {
  GltfMesh m = grid_rig();
  m.indices.back() = 9;
  EXPECT_THROW(oris::gltf::encode_rig_glb(m), GltfError);
  m = grid_rig();
  m.target_deltas[2].pop_back();
  EXPECT_THROW(oris::gltf::encode_rig_glb(m), GltfError);
  m = grid_rig();
  m.target_names.pop_back();
  EXPECT_THROW(oris::gltf::encode_rig_glb(m), GltfError);
}

}  // namespace
