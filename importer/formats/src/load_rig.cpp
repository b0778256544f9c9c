// load_rig: a rig description with its mesh (kept apart from rig_description_io.cpp so that code
// which only reads descriptions does not pull in the glTF loader).
#include <filesystem>

#include "oris/importer/core/input_error.h"
#include "oris/importer/formats/load_rig.h"
#include "oris/importer/formats/rig_description_io.h"
#include "oris/importer/formats/rig_gltf_io.h"

namespace oris::importer {

LoadedRig load_rig(const std::string& rig_json_path) {
  namespace fs = std::filesystem;
  LoadedRig loaded;
  loaded.description = read_rig_description(rig_json_path);
  // `mesh` is relative to the description's folder (an absolute path stays as it is).
  const fs::path mesh_path = fs::path(rig_json_path).parent_path() / loaded.description.mesh;
  std::error_code ec;
  if (!fs::is_regular_file(mesh_path, ec))
    throw InputError(rig_json_path, "mesh",
                     "expected a glTF file relative to this file, \"" + mesh_path.string() + "\" does not exist");
  loaded.mesh_path = mesh_path.string();
  loaded.rig = load_rig_gltf(loaded.mesh_path, loaded.description.mesh_name);
  loaded.rig.unit_m = loaded.description.unit_m;  // the description is the authority on units
  validate_rig_description(loaded.description, loaded.rig, rig_json_path);
  return loaded;
}

}  // namespace oris::importer
