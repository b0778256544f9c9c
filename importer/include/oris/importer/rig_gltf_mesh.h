// A blendshape rig as oris_gltf's plain mesh (float arrays), for writing it into a .glb: the rig file
// (save_rig_glb) and the performance clip (`oris solve`, in metres) both start from this.
#pragma once

#include <string>

#include "oris/gltf/gltf_mesh.h"
#include "oris/importer/blendshape_rig.h"

namespace oris {

// Positions and target deltas times `scale` (1: rig units; rig.unit_m: metres), indices, target names.
// mesh.unit_m is left unset. Throws InputError naming `path_for_errors` when the rig is inconsistent: no
// vertex, a name count unlike the delta count, a delta of another vertex count, a triangle index
// outside the mesh.
gltf::GltfMesh rig_gltf_mesh(const BlendshapeRig& rig, double scale, const std::string& mesh_name,
                             const std::string& path_for_errors);

}  // namespace oris
