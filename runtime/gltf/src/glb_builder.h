// Internal to oris_gltf: pieces shared by the .glb writers (encode_rig_glb, encode_clip_glb): the BIN
// chunk builder, a rig mesh's accessors, and the GLB container.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "oris/gltf/gltf_mesh.h"

namespace oris::gltf::internal {

using json = nlohmann::json;

// The BIN chunk and its bufferViews, each 4-byte aligned.
class BinaryBuilder {
 public:
  void reserve(size_t bytes) { bin_.reserve(bytes); }
  size_t add_view(const void* data, size_t size, int target) {
    while (bin_.size() % 4) bin_.push_back('\0');
    json view = {{"buffer", 0}, {"byteOffset", bin_.size()}, {"byteLength", size}};
    if (target) view["target"] = target;
    bin_.append(static_cast<const char*>(data), size);
    views_.push_back(std::move(view));
    return views_.size() - 1;
  }
  std::string& bin() { return bin_; }
  json& views() { return views_; }

 private:
  std::string bin_;
  json views_ = json::array();
};

// min and max of #n x 3 values, as glTF wants for POSITION accessors.
inline std::pair<json, json> bounds(const std::vector<float>& xyz) {
  float lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  for (size_t i = 0; i < xyz.size(); ++i) {
    const int k = static_cast<int>(i % 3);
    if (i < 3 || xyz[i] < lo[k]) lo[k] = xyz[i];
    if (i < 3 || xyz[i] > hi[k]) hi[k] = xyz[i];
  }
  return {json::array({lo[0], lo[1], lo[2]}), json::array({hi[0], hi[1], hi[2]})};
}

// A morph target written after the mesh's own (the clip's portable correctives): its name and #V x 3
// POSITION deltas, both owned by the caller.
struct ExtraTarget {
  const std::string* name;
  const std::vector<float>* deltas;
};

// Checks `mesh` (GltfError, file "glb", field "positions", "target_deltas[3]", ...; an extra target:
// "extra_targets[k]"), then appends its bufferViews and accessors (POSITION, NORMAL, indices, morph
// targets: the mesh's, then `extra_targets`, each dense or sparse whichever is smaller) and returns the
// glTF mesh object, whose accessor indices refer to `accessors`.
json append_rig_mesh(const GltfMesh& mesh, const GlbWriteOptions& options, BinaryBuilder& builder, json& accessors,
                     const std::vector<ExtraTarget>& extra_targets = {});

// `document` (with buffers[0] set to the padded BIN length here) and `bin` as GLB bytes. `error_file`
// names the output in the 4 GiB limit's error.
std::string assemble_glb(json document, BinaryBuilder& builder, const std::string& error_file);

}  // namespace oris::gltf::internal
