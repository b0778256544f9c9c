// Blendshape rigs as Wavefront OBJ, one file per shape, in rig units (BlendshapeRig::unit_m metres
// each). Errors: InputError naming the file and line. Pure functions (safe to call concurrently).
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "oris/importer/core/mesh_types.h"
#include "oris/importer/formats/blendshape_rig.h"

namespace oris::importer {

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

}  // namespace oris::importer
