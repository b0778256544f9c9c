// load_rig: a rig description (`oris.rig`) with the mesh it names, read and checked against each other.
// Errors: InputError naming the file and field. Pure function (safe to call concurrently).
#pragma once

#include <string>

#include "oris/importer/formats/blendshape_rig.h"
#include "oris/importer/formats/rig_description.h"

namespace oris::importer {

// A rig description with its mesh loaded (path resolved relative to the description) and validated.
struct LoadedRig {
  RigDescription description;
  BlendshapeRig rig;
  std::string mesh_path;  // the glb the description names, as opened
};
LoadedRig load_rig(const std::string& rig_json_path);

}  // namespace oris::importer
