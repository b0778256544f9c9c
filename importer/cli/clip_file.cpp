#include "clip_file.h"

#include "oris/importer/core/atomic_file.h"
#include "oris/importer/core/input_error.h"

using namespace oris::importer;

namespace oris::cli {

gltf::Clip read_clip_file(const std::string& path) {
  try {
    return gltf::read_clip(path);
  } catch (const gltf::GltfError& e) {
    throw InputError(e.file(), e.field(), e.expected());
  }
}

void write_clip_file(const gltf::Clip& clip, const std::string& path) {
  std::string bytes;
  try {
    bytes = gltf::encode_clip_glb(clip);
  } catch (const gltf::GltfError& e) {
    throw InputError(path, e.field(), e.expected());
  }
  write_file_atomically(path, bytes);
}

}  // namespace oris::cli
