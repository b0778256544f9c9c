// The procedural face rig: oris's embedded default (the demo, most unit tests), at the paper's scale
// (about 7,800 vertices, 60 blendshapes, ARKit names for 52 of them). Deterministic.
#pragma once

#include "oris/importer/formats/blendshape_rig.h"
#include "oris/importer/formats/rig_description.h"

namespace oris::importer {

// Builds the rig. unit_m = 0.01 (centimetres), like ICT-FaceKit.
BlendshapeRig make_procedural_face();

// Its rig description (markers, lip and lid candidates, corneas, fixed border, regions, bounds).
// Throws InputError when `rig` is not the procedural face (vertex count or positions differ).
RigDescription annotate_procedural(const BlendshapeRig& rig);

}  // namespace oris::importer
