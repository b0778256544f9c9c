// The procedural face, its annotation and the default helmet cameras, built once per test program.
#pragma once

#include <vector>

#include "oris/importer/rig/procedural_face.h"
#include "oris/synth/helmet_cameras.h"

namespace oris::test {

using namespace oris::importer;  // test helpers speak the importer's types

struct ProceduralSetup {
  importer::BlendshapeRig rig = make_procedural_face();
  importer::RigDescription desc = annotate_procedural(rig);
  std::vector<importer::Camera> cameras = synth::default_helmet_cameras(rig, desc);
};

inline const ProceduralSetup& procedural_setup() {
  static const ProceduralSetup s;
  return s;
}

}  // namespace oris::test
