// Deriving the ICT-FaceKit rig description from the mesh itself (`oris rig annotate --preset ict`).
#pragma once

#include "oris/importer/formats/blendshape_rig.h"
#include "oris/importer/formats/rig_description.h"

namespace oris::importer {

// Lip and lid candidate edge-contours from the mesh's openings, cornea spheres fitted to the eyeballs,
// the fixed border of the deformable face, regions face/mouth/eyes, about 100 skin markers, weight
// bounds [0, 1]. Throws InputError when `rig` does not have ICT-FaceKit's topology.
RigDescription annotate_ict(const BlendshapeRig& rig);

}  // namespace oris::importer
