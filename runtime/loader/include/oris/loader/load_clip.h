// oris_runtime_gltf: a performance clip .glb (runtime/gltf/include/oris/gltf/clip.h) loaded into the
// runtime's immutable playback data (sdk/include/oris/runtime/clip.h): every node the animation
// "performance" drives becomes a runtime node (neutral, triangles, the rig's shapes as sparse morph
// targets, its weight track, its exact correctives); the portable corrective targets are left out. The
// weights sampler must be LINEAR or STEP with one key per sample (a LINEAR track results; on whole frames
// they agree); CUBICSPLINE is refused, naming its "interpolation". Units: metres, seconds. Threads: safe
// to call concurrently. Errors: bad or hostile bytes never crash: every error is a std::runtime_error
// (oris::gltf::GltfError) whose message names the file and the glTF field.
#pragma once

#include <memory>
#include <string>

#include "oris/runtime/clip.h"

namespace oris::loader {

std::shared_ptr<const oris::runtime::Clip> load_clip(const std::string& path);
std::shared_ptr<const oris::runtime::Clip> load_clip_from_memory(const std::string& bytes,
                                                                 const std::string& path_for_errors);

}  // namespace oris::loader
