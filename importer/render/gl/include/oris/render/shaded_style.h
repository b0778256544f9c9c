// ShadedStyle: how a shaded picture looks (surface or vertex colours, lights, background, wireframe,
// supersampling), shared by the offscreen renderer and the GL morph pipeline. Colours linear RGB in [0, 1].
#pragma once

#include <Eigen/Core>

#include "oris/render/image.h"
#include "oris/render/mesh_types.h"

namespace oris::render {

struct ShadedStyle {
  Eigen::Vector3f color{0.78f, 0.66f, 0.60f};  // surface colour when vertex_colors is empty, linear RGB in [0, 1]
  VertexColors vertex_colors;                  // #V x 3, or empty
  Rgba8 background{40, 44, 52, 255};
  float headlight = 0.60f;  // diffuse intensity of the light at the camera
  float key_light = 0.45f;  // diffuse intensity of the light above-left of the camera
  float ambient = 0.15f;
  bool wireframe = false;  // draw the triangle edges over the surface
  Eigen::Vector3f wireframe_color{0.12f, 0.12f, 0.14f};
  float wireframe_width_px = 1.0f;  // output pixels
  int supersample = 2;              // 1..4: render at k x the size and box-filter down
};

}  // namespace oris::render
