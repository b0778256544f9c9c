// oris_runtime_gltf: a performance clip .glb (runtime/gltf/include/oris/gltf/clip.h) loaded into the
// runtime's immutable playback data (sdk/include/oris/runtime/clip.h). Every node of the clip that the
// animation "performance" drives ("actor", and "creature" when `oris retarget` wrote one) becomes a
// runtime node: its neutral, triangles, the rig's shapes as sparse morph targets, its weight track and
// its exact correctives (codec "pca_residual" or "raw"); the portable corrective targets are left out
// (the exact stream replaces them). The clip's weights sampler must be LINEAR or STEP with one key per
// sample (what `oris solve` writes); the track is LINEAR with those keys (on whole frames STEP and
// LINEAR agree). A CUBICSPLINE sampler is refused (the error names its "interpolation"), although
// SampleWeightsJob plays CUBICSPLINE tracks that an engine builds itself.
//
// Units as in runtime/clip.h (metres, seconds). Loading allocates; any number of threads may load at
// once (no shared state). Bad or hostile bytes never crash: every error is a std::runtime_error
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
