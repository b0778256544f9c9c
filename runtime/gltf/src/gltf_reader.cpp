// read_gltf_mesh: a glTF 2.0 mesh with morph targets, decoded with every reference and byte range
// checked. The JSON is parsed with nlohmann-json directly (not tinygltf) so that each error can name
// the exact glTF field, and so that buffers a mesh does not use are never loaded or trusted.
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "gltf_document.h"
#include "oris/gltf/gltf_mesh.h"

namespace oris::gltf {

namespace {

using namespace internal;

const AccessorUse kPositionUse{
    3,
    {kFloat, kByte, kUnsignedByte, kShort, kUnsignedShort},
    "POSITION needs FLOAT, or BYTE/UNSIGNED_BYTE/SHORT/UNSIGNED_SHORT (KHR_mesh_quantization)"};
const AccessorUse kTargetUse{3,
                             {kFloat, kByte, kShort, kUnsignedByte, kUnsignedShort},
                             "a POSITION target needs FLOAT, or BYTE/SHORT (KHR_mesh_quantization)"};
const AccessorUse kIndexUse{
    1, {kUnsignedByte, kUnsignedShort, kUnsignedInt}, "indices need UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT"};

// Appends accessor `index` (VEC3 floats) to `out`, which grows by count * 3.
size_t append_vec3(Document& doc, size_t index, const std::string& field, const AccessorUse& use,
                   std::optional<size_t> expected_count, std::vector<float>& out) {
  const size_t base = out.size();
  return decode_accessor(
      doc, index, field, use, expected_count,
      [&](size_t i, int c, const unsigned char* p, int type, bool normalized) {
        out[base + i * 3 + static_cast<size_t>(c)] = decode_component(p, type, normalized);
      },
      [&](size_t count) { out.resize(base + count * 3, 0.0f); });
}

bool has_targets(const json& mesh) {
  const json* primitives = Document::member(mesh, "primitives");
  if (!primitives || !primitives->is_array()) return false;
  for (const json& p : *primitives) {
    const json* targets = Document::member(p, "targets");
    if (targets && targets->is_array() && !targets->empty()) return true;
  }
  return false;
}

std::optional<std::string> name_of(const json& object) {
  const json* n = Document::member(object, "name");
  if (n && n->is_string()) return n->get<std::string>();
  return std::nullopt;
}

// The scene graph's names: which node holds which mesh, and each node's parent.
struct NodeNames {
  std::vector<std::optional<size_t>> mesh_of;  // per node
  std::vector<std::optional<size_t>> parent;   // per node
  std::vector<std::optional<std::string>> name;

  explicit NodeNames(const Document& doc) {
    const json& nodes = doc.array("nodes");
    const size_t meshes = doc.array("meshes").size();
    mesh_of.resize(nodes.size());
    parent.resize(nodes.size());
    name.resize(nodes.size());
    for (size_t i = 0; i < nodes.size(); ++i) {
      name[i] = name_of(nodes[i]);
      const json* m = Document::member(nodes[i], "mesh");
      if (m && m->is_number_unsigned() && m->get<size_t>() < meshes) mesh_of[i] = m->get<size_t>();
      const json* children = Document::member(nodes[i], "children");
      if (children && children->is_array())
        for (const json& c : *children)
          if (c.is_number_unsigned() && c.get<size_t>() < nodes.size()) parent[c.get<size_t>()] = i;
    }
  }

  // The first mesh at or below node `n` (depth-first, at most one visit per node).
  std::optional<size_t> mesh_below(const Document& doc, size_t n) const {
    std::vector<bool> seen(mesh_of.size(), false);
    std::vector<size_t> stack = {n};
    while (!stack.empty()) {
      const size_t i = stack.back();
      stack.pop_back();
      if (seen[i]) continue;
      seen[i] = true;
      if (mesh_of[i]) return mesh_of[i];
      const json* children = Document::member(doc.array("nodes")[i], "children");
      if (!children || !children->is_array()) continue;
      for (auto it = children->rbegin(); it != children->rend(); ++it)
        if (it->is_number_unsigned() && it->get<size_t>() < mesh_of.size()) stack.push_back(it->get<size_t>());
    }
    return std::nullopt;
  }

  // The name of the nearest named node holding mesh `m` or above it.
  std::optional<std::string> name_for_mesh(size_t m) const {
    for (size_t i = 0; i < mesh_of.size(); ++i) {
      if (mesh_of[i] != m) continue;
      std::optional<size_t> n = i;
      for (size_t steps = 0; n && steps <= mesh_of.size(); ++steps, n = parent[*n])
        if (name[*n]) return name[*n];
    }
    return std::nullopt;
  }
};

// "'head' (node 8), 'teeth' (node 9)": what a mesh name may be.
std::string mesh_list(const Document& doc, const NodeNames& nodes) {
  const json& meshes = doc.array("meshes");
  std::string list;
  for (size_t i = 0; i < meshes.size(); ++i) {
    std::optional<std::string> n = name_of(meshes[i]);
    std::string where;
    if (!n) {
      n = nodes.name_for_mesh(i);
      where = " (node name)";
    }
    list += (i ? ", " : "") + (n ? "'" + *n + "'" + where : "(unnamed)");
  }
  return list;
}

// The mesh called `mesh_name` (a mesh's name, else a node's whose subtree holds a mesh); empty name:
// the only mesh, else the first with morph targets.
size_t select_mesh(const Document& doc, const std::string& mesh_name) {
  const json& meshes = doc.array("meshes");
  if (meshes.empty()) doc.fail("meshes", "at least one mesh (the file has none)");
  const NodeNames nodes(doc);
  if (!mesh_name.empty()) {
    for (size_t i = 0; i < meshes.size(); ++i)
      if (name_of(meshes[i]) == mesh_name) return i;
    for (size_t n = 0; n < nodes.name.size(); ++n)
      if (nodes.name[n] == mesh_name)
        if (const auto m = nodes.mesh_below(doc, n)) return *m;
    doc.fail("meshes", "a mesh named '" + mesh_name + "'; the file has " + mesh_list(doc, nodes));
  }
  if (meshes.size() == 1) return 0;
  for (size_t i = 0; i < meshes.size(); ++i)
    if (has_targets(meshes[i])) return i;
  doc.fail("meshes", "a mesh name: the file has " + std::to_string(meshes.size()) + " meshes (" +
                         mesh_list(doc, nodes) + ") and none has morph targets");
}

// The name to report for mesh `index`: its own, else its node's.
std::string mesh_display_name(const Document& doc, size_t index) {
  if (auto n = name_of(doc.array("meshes")[index])) return *n;
  return NodeNames(doc).name_for_mesh(index).value_or("");
}

void read_primitive(Document& doc, const json& primitive, const std::string& ppath, GltfMesh& mesh,
                    std::optional<size_t>& target_count) {
  if (!primitive.is_object()) doc.fail(ppath, "an object");
  const size_t mode = doc.unsigned_member(primitive, "mode", ppath, 4);
  if (mode != 4) doc.fail(ppath + ".mode", "4 (TRIANGLES), found " + std::to_string(mode));
  const json* attributes = Document::member(primitive, "attributes");
  if (!attributes || !attributes->is_object()) doc.fail(ppath + ".attributes", "an object");
  if (!Document::member(*attributes, "POSITION"))
    doc.fail(ppath + ".attributes.POSITION", "a POSITION attribute (missing)");
  const std::string position_field = ppath + ".attributes.POSITION";
  const size_t base = mesh.vertex_count();
  const size_t count = append_vec3(doc, doc.reference(*attributes, "POSITION", ppath + ".attributes", "accessors"),
                                   position_field, kPositionUse, std::nullopt, mesh.positions);
  if (mesh.vertex_count() > kMaxVertices)
    doc.fail(position_field, "at most " + std::to_string(kMaxVertices) + " vertices in all");

  // Indices (absent: the vertices in order), offset by the vertices of earlier primitives.
  const size_t first_index = mesh.indices.size();
  if (Document::member(primitive, "indices")) {
    const std::string field = ppath + ".indices";
    const size_t accessor = doc.reference(primitive, "indices", ppath, "accessors");
    decode_accessor(
        doc, accessor, field, kIndexUse, std::nullopt,
        [&](size_t i, int, const unsigned char* p, int type, bool) {
          const uint32_t v = decode_unsigned(p, type);
          if (v >= count)
            doc.fail(field, "accessor " + std::to_string(accessor) + " element " + std::to_string(i) + " is " +
                                std::to_string(v) + " but the primitive has " + std::to_string(count) + " vertices");
          mesh.indices[first_index + i] = static_cast<uint32_t>(base + v);
        },
        [&](size_t n) { mesh.indices.resize(first_index + n, 0); });
    const size_t n = mesh.indices.size() - first_index;
    if (n % 3 != 0) doc.fail(field, "a multiple of 3 indices (triangles), found " + std::to_string(n));
  } else {
    if (count % 3 != 0)
      doc.fail(position_field, "a multiple of 3 vertices for a non-indexed primitive, found " + std::to_string(count));
    for (size_t i = 0; i < count; ++i) mesh.indices.push_back(static_cast<uint32_t>(base + i));
  }

  // Morph targets: POSITION deltas (NORMAL and TANGENT deltas are not needed), zero where absent.
  const json* targets = Document::member(primitive, "targets");
  const json empty = json::array();
  if (targets && !targets->is_array()) doc.fail(ppath + ".targets", "an array");
  const json& list = targets ? *targets : empty;
  if (target_count && *target_count != list.size())
    doc.fail(ppath + ".targets",
             std::to_string(*target_count) + " targets like the first primitive, found " + std::to_string(list.size()));
  target_count = list.size();
  if (mesh.target_deltas.size() < list.size()) mesh.target_deltas.resize(list.size());
  if (static_cast<double>(mesh.vertex_count()) * 3.0 * static_cast<double>(list.size() + 1) > double(kMaxDecodedFloats))
    doc.fail(ppath + ".targets", "at most " + std::to_string(kMaxDecodedFloats) + " decoded values in all");
  for (size_t t = 0; t < list.size(); ++t) {
    const std::string tpath = ppath + ".targets[" + std::to_string(t) + "]";
    if (!list[t].is_object()) doc.fail(tpath, "an object");
    std::vector<float>& deltas = mesh.target_deltas[t];
    if (Document::member(list[t], "POSITION")) {
      append_vec3(doc, doc.reference(list[t], "POSITION", tpath, "accessors"), tpath + ".POSITION", kTargetUse, count,
                  deltas);
    } else {
      deltas.resize(deltas.size() + count * 3, 0.0f);
    }
  }
}

void read_extras(const Document& doc, const json& m, const std::string& mpath, GltfMesh& mesh) {
  const json* extras = Document::member(m, "extras");
  if (extras && extras->is_object()) {
    if (const json* names = Document::member(*extras, "targetNames")) {
      const std::string field = mpath + ".extras.targetNames";
      if (!names->is_array() || names->size() != mesh.target_count())
        doc.fail(field, "an array of " + std::to_string(mesh.target_count()) + " names (one per morph target)");
      mesh.target_names.clear();
      for (const json& n : *names) {
        if (!n.is_string()) doc.fail(field, "names that are strings, found " + n.dump());
        mesh.target_names.push_back(n.get<std::string>());
      }
      mesh.target_names_from_file = true;
    }
    if (const json* unit = Document::member(*extras, "oris_unit_m")) {
      if (!unit->is_number() || !std::isfinite(unit->get<double>()) || unit->get<double>() <= 0)
        doc.fail(mpath + ".extras.oris_unit_m", "a positive number of metres per unit, found " + unit->dump());
      mesh.unit_m = unit->get<double>();
    }
  }
  if (!mesh.target_names_from_file) {
    mesh.target_names.clear();
    for (size_t t = 0; t < mesh.target_count(); ++t) mesh.target_names.push_back("target_" + std::to_string(t));
  }
}

}  // namespace

GltfMesh internal::read_mesh_at(Document& doc, size_t index) {
  const std::string mpath = "meshes[" + std::to_string(index) + "]";
  const json& m = doc.array("meshes")[index];
  if (!m.is_object()) doc.fail(mpath, "an object");
  GltfMesh mesh;
  mesh.name = mesh_display_name(doc, index);
  const json* primitives = Document::member(m, "primitives");
  if (!primitives || !primitives->is_array() || primitives->empty())
    doc.fail(mpath + ".primitives", "an array of at least one primitive");
  std::optional<size_t> target_count;
  for (size_t p = 0; p < primitives->size(); ++p)
    read_primitive(doc, (*primitives)[p], mpath + ".primitives[" + std::to_string(p) + "]", mesh, target_count);
  for (size_t i = 0; i < mesh.positions.size(); ++i)
    if (!std::isfinite(mesh.positions[i]))
      doc.fail(mpath + ".primitives", "finite positions (vertex " + std::to_string(i / 3) + " is not)");
  for (size_t t = 0; t < mesh.target_count(); ++t)
    for (float d : mesh.target_deltas[t])
      if (!std::isfinite(d)) doc.fail(mpath + ".primitives[].targets[" + std::to_string(t) + "]", "finite deltas");
  read_extras(doc, m, mpath, mesh);
  return mesh;
}

namespace {

GltfMesh read_document(Document& doc, const std::string& mesh_name) {
  return read_mesh_at(doc, select_mesh(doc, mesh_name));
}

}  // namespace

GltfMesh read_gltf_mesh_from_memory(const std::string& bytes, const std::string& path_for_errors,
                                    const std::string& base_dir, const std::string& mesh_name) {
  Document doc(path_for_errors, base_dir);
  try {
    doc.parse(bytes);
    return read_document(doc, mesh_name);
  } catch (const GltfError&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {  // a JSON type error or similar we did not foresee: still an input error
    throw GltfError(path_for_errors, "", std::string("a valid glTF file (") + e.what() + ")");
  }
}

GltfMesh read_gltf_mesh(const std::string& path, const std::string& mesh_name) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw GltfError(path, "", "a glTF file, found a folder");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw GltfError(path, "", "a readable glTF file (it could not be opened)");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw GltfError(path, "", "a readable glTF file (reading failed)");
  return read_gltf_mesh_from_memory(ss.str(), path, fs::path(path).parent_path().string(), mesh_name);
}

}  // namespace oris::gltf
