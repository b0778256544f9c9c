// Blendshape rigs as glTF 2.0 (morph targets): loading a .glb/.gltf, saving a .glb, and the rig as
// oris_gltf's plain mesh (what the rig file and the performance clip are written from). Rig units
// (BlendshapeRig::unit_m metres each) unless a scale is given. Errors: InputError naming the file and
// field; saving is atomic. Pure functions (safe to call concurrently).
#pragma once

#include <string>

#include "oris/gltf/gltf_mesh.h"
#include "oris/importer/formats/blendshape_rig.h"

namespace oris::importer {

// Loads the mesh `mesh_name` (a mesh's name, else a node's whose subtree holds the mesh; empty: the only
// mesh, or the first one with morph targets) of a .glb or .gltf: its base POSITION is the neutral, its
// morph targets' POSITION deltas the shapes, named by mesh.extras.targetNames ("target_<i>" without). Dense and sparse accessors, float and KHR_mesh_quantization integer
// (normalized or not) targets. Node transforms are not applied: rig space is the mesh's own space.
// unit_m comes from mesh.extras.oris_unit_m when present, else 1 (glTF's metres).
// Throws InputError naming the file and field.
BlendshapeRig load_rig_gltf(const std::string& path, const std::string& mesh_name = "");

// Writes `rig` as a binary glTF 2.0 (.glb) with one mesh `mesh_name`, float POSITION morph targets,
// mesh.extras.targetNames and mesh.extras.oris_unit_m. Atomic.
void save_rig_glb(const BlendshapeRig& rig, const std::string& path, const std::string& mesh_name = "face");


// Positions and target deltas times `scale` (1: rig units; rig.unit_m: metres), indices, target names.
// mesh.unit_m is left unset. Throws InputError naming `path_for_errors` when the rig is inconsistent: no
// vertex, a name count unlike the delta count, a delta of another vertex count, a triangle index
// outside the mesh.
gltf::GltfMesh rig_gltf_mesh(const BlendshapeRig& rig, double scale, const std::string& mesh_name,
                             const std::string& path_for_errors);

}  // namespace oris::importer
