// glTF rigs (load_rig_gltf, save_rig_glb of rig_gltf_io.h; rig_gltf_mesh of rig_gltf_io.h) on top of
// oris_gltf, whose GltfError becomes InputError here.
#include "oris/importer/formats/rig_gltf_io.h"

#include <cmath>

#include "oris/gltf/gltf_mesh.h"
#include "oris/importer/core/atomic_file.h"
#include "oris/importer/core/input_error.h"

namespace oris::importer {

BlendshapeRig load_rig_gltf(const std::string& path, const std::string& mesh_name) {
  gltf::GltfMesh mesh;
  try {
    mesh = gltf::read_gltf_mesh(path, mesh_name);
  } catch (const gltf::GltfError& e) {
    throw InputError(e.file(), e.field(), e.expected());
  }
  BlendshapeRig rig;
  const auto vertex_count = static_cast<Eigen::Index>(mesh.vertex_count());
  rig.neutral =
      Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>>(mesh.positions.data(), vertex_count, 3)
          .cast<double>();
  rig.triangles.resize(static_cast<Eigen::Index>(mesh.triangle_count()), 3);
  for (size_t i = 0; i < mesh.indices.size(); ++i) rig.triangles.data()[i] = static_cast<int>(mesh.indices[i]);
  rig.shape_names = std::move(mesh.target_names);
  rig.deltas.reserve(mesh.target_count());
  for (const std::vector<float>& d : mesh.target_deltas)
    rig.deltas.push_back(
        Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>>(d.data(), vertex_count, 3)
            .cast<double>());
  rig.unit_m = mesh.unit_m.value_or(1.0);
  return rig;
}

gltf::GltfMesh rig_gltf_mesh(const BlendshapeRig& rig, double scale, const std::string& mesh_name,
                             const std::string& path) {
  const Eigen::Index vertex_count = rig.neutral.rows();
  if (vertex_count == 0) throw InputError(path, "rig.neutral", "at least one vertex");
  if (rig.deltas.size() != rig.shape_names.size())
    throw InputError(
        path, "rig.deltas",
        std::to_string(rig.shape_names.size()) + " shapes, one per name, found " + std::to_string(rig.deltas.size()));
  gltf::GltfMesh mesh;
  mesh.name = mesh_name;
  mesh.positions.resize(static_cast<size_t>(vertex_count) * 3);
  Eigen::Map<Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>>(mesh.positions.data(), vertex_count, 3) =
      (scale * rig.neutral).cast<float>();
  mesh.indices.resize(static_cast<size_t>(rig.triangles.size()));
  for (size_t i = 0; i < mesh.indices.size(); ++i) {
    const int v = rig.triangles.data()[i];
    if (v < 0 || v >= vertex_count)
      throw InputError(path, "rig.triangles[" + std::to_string(i / 3) + "]",
                       "vertex indices in 0.." + std::to_string(vertex_count - 1) + ", found " + std::to_string(v));
    mesh.indices[i] = static_cast<uint32_t>(v);
  }
  mesh.target_names = rig.shape_names;
  mesh.target_deltas.resize(rig.deltas.size());
  for (size_t s = 0; s < rig.deltas.size(); ++s) {
    if (rig.deltas[s].rows() != vertex_count)
      throw InputError(path, "rig.deltas[" + std::to_string(s) + "]",
                       std::to_string(vertex_count) + " rows, found " + std::to_string(rig.deltas[s].rows()));
    mesh.target_deltas[s].resize(static_cast<size_t>(vertex_count) * 3);
    Eigen::Map<Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>>(mesh.target_deltas[s].data(), vertex_count,
                                                                         3) = (scale * rig.deltas[s]).cast<float>();
  }
  return mesh;
}

void save_rig_glb(const BlendshapeRig& rig, const std::string& path, const std::string& mesh_name) {
  if (!(std::isfinite(rig.unit_m) && rig.unit_m > 0)) throw InputError(path, "rig.unit_m", "a positive number");
  gltf::GltfMesh mesh = rig_gltf_mesh(rig, 1.0, mesh_name, path);
  mesh.unit_m = rig.unit_m;
  std::string bytes;
  try {
    bytes = gltf::encode_rig_glb(mesh);
  } catch (const gltf::GltfError& e) {
    throw InputError(path, "rig." + e.field(), e.expected());
  }
  write_file_atomically(path, bytes);
}

}  // namespace oris::importer
