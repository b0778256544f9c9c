// Eyelids on the eye (paper 4.2, "Fitting 3D eyelid curves"): each lid vertex of the chosen occluding
// contour keeps its distance from the eye's centre (RigDescription::eyes), so its 2D target (the 2D lid
// correspondence) is lifted along its camera ray onto the sphere about the eye's centre through the
// vertex: a 3D target (eq. 2) that projects onto the 2D one. A ray missing that sphere by at most
// `miss_tolerance` eye radii takes the nearest sphere point, one missing by more gives no constraint.
// Units: rig units, pixels. Pure functions. Errors: InputError naming `file` (an unknown camera).
// Why a sphere per vertex: docs/solve.md, "Contours and lids".
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "oris/importer/formats/capture.h"
#include "oris/importer/formats/rig_description.h"
#include "oris/importer/solve/contour_correspondence.h"

namespace oris::importer {

// A camera ray: origin + t * direction, t >= 0 in front of the camera.
struct CameraRay {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();     // the camera centre, rig units
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();  // unit length, rig space
};

// The ray from P's centre through `pixel`: direction M^-1 [u, v, 1] (P = [M | p4]), the side where w > 0.
CameraRay camera_ray(const Projection& P, const Eigen::Vector2d& pixel);

// The first point of `ray` (t >= 0) on the sphere, or, when the ray misses it by at most
// miss_tolerance * radius, the sphere point nearest to the ray; nullopt otherwise (also when the
// sphere is behind the camera).
std::optional<Eigen::Vector3d> cast_onto_sphere(const CameraRay& ray, const Cornea& sphere, double miss_tolerance = 0.1);

// One vertex pulled towards a 3D point (eq. 2).
struct LidPointConstraint {
  int vertex = -1;                                   // rig vertex index
  int camera = -1;                                   // the camera that traced the curve
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  // rig units, on the vertex's sphere about the eye
  double weight = 0.5;                               // omega
  std::string contour;                               // "lid_upper_L", ...
};

struct EyelidOptions {
  double weight = 0.5;          // omega of every constraint
  double miss_tolerance = 0.1;  // eye sphere radii (cast_onto_sphere)
};

// The 3D lid constraints of `frame`: every lid curve (a contour with an eye in `desc`, whose eye has a
// sphere) uses `choices` (ContourCorrespondence::choices of the same frame) for its candidate, or
// choose_candidate on V when it has none. Curves whose camera is unknown throw InputError naming `file`.
//   V  #V x 3, the mesh that is projected for the correspondence and gives each vertex's distance
//      from the eye's centre, rig units
std::vector<LidPointConstraint> eyelid_cornea_constraints(const ContourSetup& setup, const RigDescription& desc,
                                                          const std::vector<Camera>& cameras, const CaptureFrame& frame,
                                                          const Vertices& V, const ContourChoices& choices,
                                                          const EyelidOptions& options = {},
                                                          const std::string& file = "capture");

// The constraints as the solver's 3D point constraints (eq. 2, point_constraints.h) on single
// vertices (barycentric weights 1, 0, 0), omega = weight.
std::vector<PointConstraint> as_point_constraints(const std::vector<LidPointConstraint>& lids);

}  // namespace oris::importer
