// Reading one mesh with morph targets out of a glTF 2.0 file (.glb or .gltf) and writing a rig .glb:
// the base POSITION, the triangle indices and every morph target's POSITION deltas, from dense or sparse
// accessors, any byteStride, FLOAT or KHR_mesh_quantization components, uint8/16/32 or absent indices,
// several primitives concatenated. Units: the mesh's own (mesh.extras.oris_unit_m metres each when set).
// Every index and byte range is checked against the file, so a malformed or hostile file gives a
// GltfError (file, glTF field such as `meshes[0].primitives[0].targets[3].POSITION`, what was expected),
// never a read past a buffer; nothing else escapes (tinygltf's failures too). Pure functions. Standard
// library only in this header.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace oris::gltf {

class GltfError : public std::runtime_error {
 public:
  GltfError(std::string file, std::string field, std::string expected)
      : std::runtime_error(compose(file, field, expected)),
        file_(std::move(file)),
        field_(std::move(field)),
        expected_(std::move(expected)) {}

  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }  // e.g. "accessors[17]", may be empty
  const std::string& expected() const { return expected_; }

 private:
  static std::string compose(const std::string& file, const std::string& field, const std::string& expected) {
    return file + (field.empty() ? "" : ": " + field) + ": " + expected;
  }
  std::string file_, field_, expected_;
};

// One triangle mesh with morph targets, as plain arrays. #V vertices, #F triangles, #T targets.
struct GltfMesh {
  std::string name;                               // the glTF mesh's name, else its nearest named node's
  std::vector<float> positions;                   // #V * 3, x y z per vertex, mesh units
  std::vector<float> normals;                     // #V * 3 or empty; written by write_rig_glb (computed when empty)
  std::vector<uint32_t> indices;                  // #F * 3, counter-clockwise, each < #V
  std::vector<std::string> target_names;          // #T; "target_<i>" where the file names none
  std::vector<std::vector<float>> target_deltas;  // #T of #V * 3 POSITION deltas, mesh units
  bool target_names_from_file = false;            // mesh.extras.targetNames was present (reading)
  std::optional<double> unit_m;                   // mesh.extras.oris_unit_m: metres per unit, > 0

  size_t vertex_count() const { return positions.size() / 3; }
  size_t triangle_count() const { return indices.size() / 3; }
  size_t target_count() const { return target_deltas.size(); }
};

// Reads the mesh called `mesh_name` from a .glb or .gltf file: the mesh of that name, else the first
// mesh in the subtree of the node of that name (gltfpack leaves meshes unnamed and names their nodes).
// With an empty name: the only mesh, else the first mesh that has morph targets. Node transforms are not applied.
// Required extensions other than KHR_mesh_quantization are refused ("unsupported required extension ...").
GltfMesh read_gltf_mesh(const std::string& path, const std::string& mesh_name = "");

// The same from bytes already in memory (a GLB, or glTF JSON text). `path_for_errors` names the
// source in errors; relative buffer URIs of a .gltf are resolved against `base_dir`.
GltfMesh read_gltf_mesh_from_memory(const std::string& bytes, const std::string& path_for_errors,
                                    const std::string& base_dir, const std::string& mesh_name = "");

struct GlbWriteOptions {
  bool allow_sparse = true;  // write a target as a sparse accessor when that is smaller
  std::string node_name;     // the node holding the mesh; empty: the mesh's name
};

// Encodes `mesh` as a binary glTF 2.0: one scene, one node, one mesh with one triangle primitive
// (POSITION, NORMAL, indices), float POSITION morph targets, mesh.extras.targetNames and, when set,
// mesh.extras.oris_unit_m. Returns the file's bytes. Throws GltfError (file "glb") when `mesh` is
// inconsistent (sizes, an index >= #V, a non-finite value).
std::string encode_rig_glb(const GltfMesh& mesh, const GlbWriteOptions& options = {});

// Area-weighted vertex normals of a triangle mesh: #V * 3, unit length; (0, 0, 1) for a vertex that
// no triangle with area uses.
std::vector<float> compute_vertex_normals(const std::vector<float>& positions, const std::vector<uint32_t>& indices);

}  // namespace oris::gltf
