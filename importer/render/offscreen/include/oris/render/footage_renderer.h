// FootageRenderer: what a helmet camera films of a face, as light reaching an ideal pinhole (the lens,
// the sensor and its noise are the caller's: synth/helmet_footage.h). One GLSL program on an
// OffscreenContext: skin with a procedural albedo (tone, pores, blemishes) painted in the neutral's
// surface, so that it stretches and foreshortens with the skin; paint spots (the stipple's dots, smudges)
// in the same surface; eyes with sclera, iris, pupil and a corneal highlight; a dark mouth interior and
// teeth; lit by point lights fixed to the helmet, diffuse plus a specular highlight. Units: rig units
// (positions, lights), pixels (images); radiance 1.0 is a white surface under one light at the
// reference distance, clamped at 1. Threads: one thread at a time, like its context (which must outlive
// it). Errors: RenderError (no GLSL 3.30, a shader that does not compile), std::invalid_argument on
// wrong sizes.
//   FootageRenderer footage(gl, surface);          // once per shot and thread
//   RgbaImage light = footage.render(vertices, camera, lights);
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "oris/render/camera.h"
#include "oris/render/image.h"
#include "oris/render/mesh_types.h"
#include "oris/render/offscreen_context.h"

namespace oris::render {

// What a triangle is made of.
enum class FootageMaterial : std::uint8_t { skin = 0, lip = 1, eyeball = 2, mouth_interior = 3, teeth = 4 };

// A patch of paint on the skin: every surface point whose neutral position is within `radius` of
// `centre` (a soft edge `softness` x radius wide) is darkened towards the paint by `opacity`.
struct PaintSpot {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // neutral, rig units
  double radius = 0.0;                               // rig units, > 0
  double opacity = 0.9;                              // [0, 1]
  double softness = 0.0;                             // [0, 1]
};

// An eye in the neutral: the eyeball's centre and radius, where it looks.
struct FootageEye {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // rig units
  double radius = 0.0;                               // rig units, > 0
  Eigen::Vector3d gaze = Eigen::Vector3d::UnitZ();   // unit
};

// What stays the same over a shot: the surface's material coordinates (the neutral) and its paint.
struct FootageSurface {
  Vertices neutral;                             // #V x 3, rig units: where the albedo and paint live
  Triangles triangles;                          // #R x 3, the triangles to render, CCW outward
  std::vector<FootageMaterial> materials;       // #R
  std::vector<PaintSpot> spots;                 // on skin and lip triangles only
  std::vector<FootageEye> eyes;                 // 0..2; an eyeball triangle belongs to the nearest
  double unit_per_mm = 1.0;                     // rig units per millimetre (the albedo's scales)
  std::uint32_t seed = 1;                       // the albedo's noise
};

// A point light fixed to the helmet.
struct FootageLight {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // rig units
  double intensity = 1.0;                              // radiance of a white surface facing it at `reference`
  double reference = 1.0;                              // rig units
};

class FootageRenderer {
 public:
  // Uploads the surface and compiles the program. Throws std::invalid_argument when the sizes disagree
  // or a triangle indexes outside the neutral; RenderError as the header says.
  FootageRenderer(OffscreenContext& gl, const FootageSurface& surface);
  ~FootageRenderer();
  FootageRenderer(const FootageRenderer&) = delete;
  FootageRenderer& operator=(const FootageRenderer&) = delete;

  // The surface deformed to `vertices` (#V x 3, rig units) seen by `camera` under `lights` (at most 4):
  // camera.width x camera.height RGBA, linear radiance in RGB, alpha 255 where a surface was hit, 0 elsewhere
  // (the background's radiance is `background`).
  RgbaImage render(const Vertices& vertices, const PinholeCamera& camera, const std::vector<FootageLight>& lights,
                   double background = 0.04);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace oris::render
