// BlendshapeRig: a neutral mesh plus linear blendshape deltas, the actor model the solver fits.
//
// V(w) = neutral + sum_i w_i * deltas[i]   (paper eq. 3: V(w) = V0 + B w)
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "oris/importer/core/mesh_types.h"

namespace oris::importer {

struct BlendshapeRig {
  Vertices neutral;                      // #V x 3 neutral positions, rig units
  Triangles triangles;                   // #F x 3, counter-clockwise seen from outside
  std::vector<std::string> shape_names;  // #S names (ARKit names with _L/_R where they apply)
  std::vector<Vertices> deltas;          // #S of #V x 3 position deltas, rig units
  double unit_m = 1.0;                   // metres per rig unit (ICT-FaceKit: 0.01)

  int vertex_count() const { return static_cast<int>(neutral.rows()); }
  int shape_count() const { return static_cast<int>(shape_names.size()); }
  // Index of the shape called `name`, or -1.
  int find_shape(const std::string& name) const {
    for (size_t i = 0; i < shape_names.size(); ++i)
      if (shape_names[i] == name) return static_cast<int>(i);
    return -1;
  }
  // neutral + sum_i weights[i] * deltas[i]; weights has #S entries.
  Vertices evaluate(const Eigen::VectorXd& weights) const {
    Vertices v = neutral;
    for (int i = 0; i < shape_count(); ++i)
      if (weights[i] != 0.0) v += weights[i] * deltas[static_cast<size_t>(i)];
    return v;
  }
};

}  // namespace oris::importer
