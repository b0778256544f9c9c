// Test creatures resculpted from the actor's neutral (`oris rig creature --preset wide-mouth`): same
// vertices and triangles, a different shape, made by a smooth space warp so nothing folds.
// Rig space as both presets have it: +Y up, +Z forward, the mouth corners apart in x; rig units.
// Deterministic, pure functions. Errors: InputError naming the description (no usable lip contours).
#pragma once

#include <Eigen/Core>
#include <string>

#include "oris/importer/formats/blendshape_rig.h"
#include "oris/importer/formats/rig_description.h"

namespace oris::importer {

// The mouth as the rig description gives it: the inner lip line is the lip_upper / lip_lower candidate
// pair whose chains lie closest together at rest (the lips meet there), its corners the chains' ends.
struct MouthCorners {
  int candidate = -1;                                // index into both lip contours' candidates
  int minus_x = -1, plus_x = -1;                     // the corner vertices (the chains' first and last)
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // midpoint of the corners, rig units
  double distance = 0.0;                             // corner to corner, rig units
};
// Throws InputError naming `path_for_errors` when the description has no usable lip contours.
MouthCorners find_mouth_corners(const Vertices& neutral, const RigDescription& desc,
                                const std::string& path_for_errors);

// Corner-to-corner distance of the inner lip line `corners.candidate` on another pose of the same mesh.
double mouth_corner_distance(const Vertices& pose, const MouthCorners& corners);

// The wide-mouth warp of rig space (rig units):
//  1. the mouth stretched sideways: around a vertical axis `axis_depth` behind the corners, angles
//     within the corners scale by `stretch`, easing back to identity at `falloff` times the corner
//     angle; full at the lips' height, easing to none `height_falloff` above and below;
//  2. a snout: everything in front of the axis pushed forward by up to `snout_forward`, a smooth bump
//     centred between the mouth and the nose that stays below the eyes.
// Both steps are monotone along the direction they move points, so the warp folds nothing.
struct WideMouthWarp {
  Eigen::Vector3d mouth_center = Eigen::Vector3d::Zero();  // midpoint of the actor's corners
  double half_width = 0.0;                                 // half the actor's corner distance
  double axis_depth = 0.0;                                 // distance of the stretch axis behind mouth_center
  double stretch = 1.0;                                    // angle scale within the corners
  double falloff = 4.0;                                    // identity beyond falloff x the corner angle
  double height_full = 0.0, height_falloff = 0.0;          // |y - mouth y|: full stretch below, none above
  Eigen::Vector3d snout_center = Eigen::Vector3d::Zero();  // the bump's centre (x, y; z unused)
  double snout_forward = 0.0;                              // peak push along +Z
  double snout_radius_x = 0.0, snout_radius_up = 0.0, snout_radius_down = 0.0;

  Eigen::Vector3d apply(const Eigen::Vector3d& p) const;
  Vertices apply(const Vertices& points) const;
};

struct WideMouthOptions {
  double mouth_ratio = 1.6;    // wanted creature / actor corner distance
  double snout_forward = 0.8;  // peak push, in actor mouth half-widths
};

struct CreatureSculpt {
  Vertices neutral;    // #V x 3 creature neutral, rig units
  WideMouthWarp warp;  // what made it (apply it to points that go with the mesh: corneas)
  MouthCorners actor_mouth;
  double mouth_ratio = 0.0;  // measured: creature corner distance / actor corner distance
};

// The wide-mouth creature of `actor` (deterministic: the stretch is found by bisection so the measured
// corner ratio meets options.mouth_ratio). `path_for_errors` names the description in errors.
CreatureSculpt sculpt_wide_mouth(const Vertices& actor_neutral, const RigDescription& desc,
                                 const std::string& path_for_errors, const WideMouthOptions& options = {});

}  // namespace oris::importer
