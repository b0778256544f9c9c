// `oris rig procedural --out RIG.glb`: writes the built-in procedural face rig (about 7,800 vertices,
// 60 blendshapes with ARKit names, centimetres) as a glTF rig; `oris rig annotate --preset procedural`
// describes it.
#include <cstdio>

#include "arg_parser.h"
#include "command_files.h"
#include "commands.h"
#include "oris/importer/rig/procedural_face.h"
#include "oris/importer/formats/rig_gltf_io.h"

using namespace oris::importer;

namespace oris::cli {

int run_rig_procedural(int argc, char** argv) {
  ArgParser args("oris rig procedural", "Writes the built-in procedural face rig as a glTF rig with morph targets.");
  args.option("out", "RIG.glb", "the rig to write", true);
  args.option("mesh-name", "NAME", "the mesh's name in the file", false, "face");
  if (!args.parse(argc, argv)) return 0;

  const std::string out = args.get("out");
  CommandFiles files("oris rig procedural");
  files.output("--out", out);
  files.check();
  const BlendshapeRig rig = make_procedural_face();
  save_rig_glb(rig, out, args.get("mesh-name"));
  files.commit();
  std::printf("%s: %d vertices, %d triangles, %d shapes, unit_m %g\n", out.c_str(), rig.vertex_count(),
              static_cast<int>(rig.triangles.rows()), rig.shape_count(), rig.unit_m);
  return 0;
}

}  // namespace oris::cli
