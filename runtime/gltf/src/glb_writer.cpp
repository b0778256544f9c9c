// encode_rig_glb: a rig mesh as a binary glTF 2.0 with float POSITION morph targets, each target dense
// or sparse (only its moved vertices) whichever is smaller.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>

#include "glb_builder.h"
#include "oris/gltf/gltf_mesh.h"

namespace oris::gltf {

namespace {

using namespace internal;

constexpr int kUnsignedShort = 5123, kUnsignedInt = 5125, kFloat = 5126;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;

[[noreturn]] void fail(const std::string& field, const std::string& expected) {
  throw GltfError("glb", field, expected);
}

void validate(const GltfMesh& mesh) {
  const size_t v = mesh.vertex_count();
  if (v == 0 || mesh.positions.size() % 3 != 0) fail("positions", "#V * 3 values with #V >= 1");
  if (v >= std::numeric_limits<uint32_t>::max()) fail("positions", "fewer than 2^32 - 1 vertices");
  if (mesh.indices.size() % 3 != 0) fail("indices", "#F * 3 triangle indices");
  for (uint32_t i : mesh.indices)
    if (i >= v) fail("indices", "indices below the vertex count " + std::to_string(v) + ", found " + std::to_string(i));
  if (!mesh.normals.empty() && mesh.normals.size() != mesh.positions.size()) fail("normals", "empty or #V * 3 values");
  if (mesh.target_names.size() != mesh.target_deltas.size())
    fail("target_names", std::to_string(mesh.target_deltas.size()) + " names, one per target");
  for (float x : mesh.positions)
    if (!std::isfinite(x)) fail("positions", "finite values");
  for (size_t t = 0; t < mesh.target_count(); ++t) {
    if (mesh.target_deltas[t].size() != mesh.positions.size())
      fail("target_deltas[" + std::to_string(t) + "]", std::to_string(mesh.positions.size()) + " values (#V * 3)");
    for (float d : mesh.target_deltas[t])
      if (!std::isfinite(d)) fail("target_deltas[" + std::to_string(t) + "]", "finite values");
  }
  if (mesh.unit_m && !(std::isfinite(*mesh.unit_m) && *mesh.unit_m > 0)) fail("unit_m", "a positive number");
}

json vec3_accessor(size_t count) { return {{"componentType", kFloat}, {"count", count}, {"type", "VEC3"}}; }

}  // namespace

json internal::append_rig_mesh(const GltfMesh& mesh, const GlbWriteOptions& options, BinaryBuilder& builder,
                               json& accessors, const std::vector<ExtraTarget>& extra_targets) {
  validate(mesh);
  for (size_t k = 0; k < extra_targets.size(); ++k) {
    const std::vector<float>& deltas = *extra_targets[k].deltas;
    if (deltas.size() != mesh.positions.size())
      fail("extra_targets[" + std::to_string(k) + "]", std::to_string(mesh.positions.size()) + " values (#V * 3)");
    for (float d : deltas)
      if (!std::isfinite(d)) fail("extra_targets[" + std::to_string(k) + "]", "finite values");
  }
  const size_t vertex_count = mesh.vertex_count();
  const size_t first_accessor = accessors.size();

  // Base attributes.
  json position = vec3_accessor(vertex_count);
  position["bufferView"] = builder.add_view(mesh.positions.data(), mesh.positions.size() * 4, kArrayBuffer);
  std::tie(position["min"], position["max"]) = bounds(mesh.positions);
  accessors.push_back(position);
  const std::vector<float> normals =
      mesh.normals.empty() ? compute_vertex_normals(mesh.positions, mesh.indices) : mesh.normals;
  json normal = vec3_accessor(vertex_count);
  normal["bufferView"] = builder.add_view(normals.data(), normals.size() * 4, kArrayBuffer);
  accessors.push_back(normal);
  json primitive = {{"attributes", {{"POSITION", first_accessor}, {"NORMAL", first_accessor + 1}}}, {"mode", 4}};
  if (!mesh.indices.empty()) {
    const bool small = vertex_count < 65535;  // 65535 is the primitive-restart value: not an index
    json indices = {
        {"componentType", small ? kUnsignedShort : kUnsignedInt}, {"count", mesh.indices.size()}, {"type", "SCALAR"}};
    if (small) {
      std::vector<uint16_t> narrow(mesh.indices.begin(), mesh.indices.end());
      indices["bufferView"] = builder.add_view(narrow.data(), narrow.size() * 2, kElementArrayBuffer);
    } else {
      indices["bufferView"] = builder.add_view(mesh.indices.data(), mesh.indices.size() * 4, kElementArrayBuffer);
    }
    primitive["indices"] = accessors.size();
    accessors.push_back(indices);
  }

  // Morph targets: dense, or sparse on zeros (no bufferView) when that is smaller.
  json targets = json::array();
  const bool short_sparse_indices = vertex_count <= 65536;
  const size_t target_count = mesh.target_count() + extra_targets.size();
  std::vector<std::string> target_names = mesh.target_names;
  for (const ExtraTarget& extra : extra_targets) target_names.push_back(*extra.name);
  for (size_t t = 0; t < target_count; ++t) {
    const std::vector<float>& deltas =
        t < mesh.target_count() ? mesh.target_deltas[t] : *extra_targets[t - mesh.target_count()].deltas;
    std::vector<uint32_t> moved;  // vertices with a non-zero delta
    for (size_t v = 0; v < vertex_count; ++v)
      if (deltas[v * 3] != 0.0f || deltas[v * 3 + 1] != 0.0f || deltas[v * 3 + 2] != 0.0f)
        moved.push_back(static_cast<uint32_t>(v));
    json accessor = vec3_accessor(vertex_count);
    std::tie(accessor["min"], accessor["max"]) = bounds(deltas);
    if (moved.size() < vertex_count) {  // sparse bounds include the zeros of the unmoved vertices
      for (int k = 0; k < 3; ++k) {
        accessor["min"][k] = std::min(accessor["min"][k].get<float>(), 0.0f);
        accessor["max"][k] = std::max(accessor["max"][k].get<float>(), 0.0f);
      }
    }
    const size_t dense_bytes = vertex_count * 12;
    const size_t sparse_bytes = moved.size() * ((short_sparse_indices ? 2 : 4) + 12) + 4;
    if (moved.empty()) {
      // All zeros: an accessor without bufferView is zeros by definition.
    } else if (options.allow_sparse && sparse_bytes < dense_bytes) {
      std::vector<float> values;
      values.reserve(moved.size() * 3);
      for (uint32_t v : moved) values.insert(values.end(), deltas.begin() + v * 3, deltas.begin() + v * 3 + 3);
      size_t index_view;
      if (short_sparse_indices) {
        std::vector<uint16_t> narrow(moved.begin(), moved.end());
        index_view = builder.add_view(narrow.data(), narrow.size() * 2, 0);
      } else {
        index_view = builder.add_view(moved.data(), moved.size() * 4, 0);
      }
      const size_t value_view = builder.add_view(values.data(), values.size() * 4, 0);
      accessor["sparse"] = {
          {"count", moved.size()},
          {"indices",
           {{"bufferView", index_view}, {"componentType", short_sparse_indices ? kUnsignedShort : kUnsignedInt}}},
          {"values", {{"bufferView", value_view}}}};
    } else {
      accessor["bufferView"] = builder.add_view(deltas.data(), deltas.size() * 4, kArrayBuffer);
    }
    targets.push_back({{"POSITION", accessors.size()}});
    accessors.push_back(std::move(accessor));
  }
  json extras = {{"targetNames", target_names}};
  if (mesh.unit_m) extras["oris_unit_m"] = *mesh.unit_m;
  json gltf_mesh = {{"primitives", json::array()}, {"extras", extras}};
  if (!mesh.name.empty()) gltf_mesh["name"] = mesh.name;
  if (!targets.empty()) {
    primitive["targets"] = targets;
    gltf_mesh["weights"] = std::vector<float>(target_count, 0.0f);
  }
  gltf_mesh["primitives"].push_back(primitive);
  return gltf_mesh;
}

std::string internal::assemble_glb(json document, BinaryBuilder& builder, const std::string& error_file) {
  while (builder.bin().size() % 4) builder.bin().push_back('\0');
  document["bufferViews"] = std::move(builder.views());
  document["buffers"] = json::array({{{"byteLength", builder.bin().size()}}});
  std::string text = document.dump();
  while (text.size() % 4) text.push_back(' ');

  const std::string& bin = builder.bin();
  const uint64_t total = 12 + 8 + text.size() + 8 + bin.size();
  if (total > std::numeric_limits<uint32_t>::max()) throw GltfError(error_file, "", "a file under 4 GiB (GLB's limit)");
  std::string out;
  out.reserve(static_cast<size_t>(total));
  auto put_u32 = [&](uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };  // little-endian host
  out.append("glTF", 4);
  put_u32(2);
  put_u32(static_cast<uint32_t>(total));
  put_u32(static_cast<uint32_t>(text.size()));
  put_u32(0x4E4F534Au);  // "JSON"
  out += text;
  put_u32(static_cast<uint32_t>(bin.size()));
  put_u32(0x004E4942u);  // "BIN\0"
  out += bin;
  return out;
}

std::string encode_rig_glb(const GltfMesh& mesh, const GlbWriteOptions& options) {
  BinaryBuilder builder;
  json accessors = json::array();
  json gltf_mesh = append_rig_mesh(mesh, options, builder, accessors);
  const std::string node_name = !options.node_name.empty() ? options.node_name : mesh.name;
  json node = {{"mesh", 0}};
  if (!node_name.empty()) node["name"] = node_name;
  json document = {
      {"asset", {{"version", "2.0"}, {"generator", "oris"}}},
      {"scene", 0},
      {"scenes", json::array({{{"nodes", {0}}}})},
      {"nodes", json::array({node})},
      {"meshes", json::array({std::move(gltf_mesh)})},
      {"accessors", std::move(accessors)},
  };
  return assemble_glb(std::move(document), builder, "glb");
}

}  // namespace oris::gltf
