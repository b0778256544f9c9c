// The procedural face, its annotation and the default helmet cameras, built once per test program.
#pragma once

#include <vector>

#include "oris/importer/procedural_face.h"
#include "oris/synth/helmet_cameras.h"

namespace oris::test {

struct ProceduralSetup {
  BlendshapeRig rig = make_procedural_face();
  RigDescription desc = annotate_procedural(rig);
  std::vector<Camera> cameras = default_helmet_cameras(rig, desc);
};

inline const ProceduralSetup& procedural_setup() {
  static const ProceduralSetup s;
  return s;
}

}  // namespace oris::test
