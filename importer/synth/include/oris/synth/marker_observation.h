// Painted dots as a helmet camera sees them: a dot is observed where its skin point passes the depth
// test against the frame's render and its triangle faces the camera; then Gaussian pixel noise and
// random dropouts. Bundles: the dots seen by at least two cameras, triangulated from their noisy
// observations.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "oris/importer/formats/blendshape_rig.h"
#include "oris/importer/formats/capture.h"
#include "oris/importer/formats/rig_description.h"
#include "oris/render/camera.h"
#include "oris/render/image.h"
#include "oris/synth/synth_random.h"

namespace oris::synth {

// A marker on its mesh triangle, its vertices in the triangle's own (counter-clockwise, outward)
// order so that the winding gives the outward normal.
struct SkinMarker {
  std::string name;
  std::array<int, 3> vertices{};
  std::array<double, 3> weights{};
};

// The markers of `desc` with their triangles' winding from `triangles` (a marker whose three vertices
// are no triangle of the mesh keeps the description's order). Throws InputError naming `file` when a
// marker's vertex is out of range.
std::vector<SkinMarker> skin_markers(const importer::RigDescription& desc, const importer::Triangles& triangles, int vertex_count,
                                     const std::string& file);

// The marker's skin point on the mesh `vertices` (rig units).
Eigen::Vector3d skin_point(const importer::Vertices& vertices, const SkinMarker& marker);

// True when the marker's triangle faces the camera (its outward normal towards the camera centre) and
// its skin point is not behind the rendered surface: its depth is at most the pixel's depth plus the
// surface's slope across the pixel. `depth` is the render of `camera` of the same mesh.
bool marker_visible(const importer::Vertices& vertices, const SkinMarker& marker, const render::PinholeCamera& camera,
                    const render::DepthImage& depth);

struct MarkerNoise {
  double noise_px = 0.0;  // standard deviation of the Gaussian noise per image axis, pixels
  double dropout = 0.0;   // probability that a visible dot is lost, [0, 1]
};

// Camera pixel of every marker visible in `camera`, minus dropouts, plus noise. `rng` draws the same
// numbers for each marker whether or not it is visible, so visibility does not shift the noise of the
// others.
std::map<std::string, Eigen::Vector2d> observe_markers(const importer::Vertices& vertices, const std::vector<SkinMarker>& markers,
                                                       const render::PinholeCamera& camera,
                                                       const render::DepthImage& depth, const MarkerNoise& noise,
                                                       SynthRandom& rng);

// Bundles: every marker observed by at least two of `cameras`, triangulated (DLT + Gauss-Newton) from
// `observed` (camera name -> marker name -> pixel). Rig units.
std::map<std::string, Eigen::Vector3d> triangulate_bundles(
    const std::vector<importer::Camera>& cameras, const std::map<std::string, std::map<std::string, Eigen::Vector2d>>& observed);

}  // namespace oris::synth
