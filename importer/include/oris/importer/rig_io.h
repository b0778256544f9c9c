// Loading and saving blendshape rigs: glTF 2.0 (morph targets) and OBJ per shape, in rig units
// (BlendshapeRig::unit_m metres each). Errors: InputError naming the file and field; saving is atomic.
// Pure functions (safe to call concurrently).
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "oris/importer/blendshape_rig.h"

namespace oris {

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

// A polygon mesh read from a Wavefront OBJ: positions and faces triangulated as fans (quads -> 2).
struct ObjMesh {
  Vertices positions;   // #V x 3
  Triangles triangles;  // #F x 3
};
ObjMesh load_obj(const std::string& path);

// An OBJ-per-shape rig: `neutral_obj` is the neutral, each of `shape_objs` a shape whose delta is
// shape - neutral; every OBJ must have the neutral's vertex count (else InputError naming the file).
// Shape names are the file names without .obj. `on_file_read(done, total)`, when given, is called after
// each OBJ is read (total = 1 + shape count), for a progress bar.
BlendshapeRig load_obj_rig(const std::string& neutral_obj, const std::vector<std::string>& shape_objs,
                           double unit_m,
                           const std::function<void(size_t done, size_t total)>& on_file_read = {});

}  // namespace oris
