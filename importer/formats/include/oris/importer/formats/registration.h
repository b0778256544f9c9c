// Registration: where the rig sits in a helmet's space (spec/formats.md, "Registration"): x_helmet =
// s R x_rig + t, with [R | t] a rigid pose (helmet units) and s the rig units to helmet units, fixed by
// the two files' unit_m (rig unit_m / helmet unit_m). A synthetic helmet's truth.registration.json; `oris
// track` will estimate one. Plain data.
#pragma once

#include <Eigen/Core>

#include "oris/importer/core/camera.h"

namespace oris::importer {

struct Registration {
  Pose rig_to_helmet = Pose::Identity();  // [R | t], t in helmet units
  double scale = 1.0;                      // s: helmet units per rig unit, > 0

  Eigen::Vector3d to_helmet(const Eigen::Vector3d& x_rig) const {
    return scale * (rig_to_helmet.leftCols<3>() * x_rig) + rig_to_helmet.col(3);
  }
};

}  // namespace oris::importer
