// `oris rig annotate RIG.glb --preset ict|procedural --out NAME.rig.json`: derives the rig description
// (markers, candidate contours, corneas, fixed border, regions, bounds) from the mesh itself.
#include <cstdio>
#include <filesystem>

#include "arg_parser.h"
#include "command_files.h"
#include "commands.h"
#include "oris/importer/rig/ict_annotation.h"
#include "oris/importer/core/input_error.h"
#include "oris/importer/rig/procedural_face.h"
#include "oris/importer/formats/rig_description_io.h"
#include "oris/importer/formats/rig_gltf_io.h"

using namespace oris::importer;

namespace oris::cli {

namespace fs = std::filesystem;

int run_rig_annotate(int argc, char** argv) {
  ArgParser args("oris rig annotate", "Writes the rig description of a glTF rig, derived from its mesh by a preset.");
  args.positional("RIG.glb", "the glTF rig (neutral + morph targets)");
  args.option("preset", "ict|procedural", "which rig's conventions to derive the description with", true);
  args.option("out", "NAME.rig.json", "the rig description to write", true);
  args.option("mesh-name", "NAME", "the mesh to use when the file has several");
  if (!args.parse(argc, argv)) return 0;

  const std::string rig_path = args.get("RIG.glb"), preset = args.get("preset"), out = args.get("out");
  if (preset != "ict" && preset != "procedural")
    throw UsageError("oris rig annotate: --preset expects ict or procedural, got '" + preset + "'");

  CommandFiles files("oris rig annotate");
  files.input("RIG.glb", rig_path);
  files.output("--out", out);
  files.check();
  const BlendshapeRig rig = load_rig_gltf(rig_path, args.get("mesh-name"));
  RigDescription desc;
  try {
    desc = preset == "ict" ? annotate_ict(rig) : annotate_procedural(rig);
  } catch (const InputError& e) {  // the presets know the rig, not its file: name it here
    throw InputError(rig_path, e.path(), e.expected());
  }

  // The mesh path is stored relative to the description's folder (formats.md).
  const fs::path out_dir = fs::absolute(out).parent_path();
  desc.mesh = fs::relative(fs::absolute(rig_path), out_dir).generic_string();
  desc.mesh_name = args.get("mesh-name");
  desc.unit_m = rig.unit_m;
  validate_rig_description(desc, rig, out);
  write_rig_description(desc, out);
  files.commit();

  size_t candidates = 0;
  for (const auto& [name, contour] : desc.contours) candidates += contour.candidates.size();
  std::printf("%s: %d vertices, %d shapes, %zu markers, %zu contours (%zu candidates), %zu eyes, %zu fixed vertices\n",
              out.c_str(), rig.vertex_count(), rig.shape_count(), desc.markers.size(), desc.contours.size(), candidates,
              desc.eyes.size(), desc.fixed_vertices.size());
  return 0;
}

}  // namespace oris::cli
