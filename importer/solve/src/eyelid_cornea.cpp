#include "oris/importer/solve/eyelid_cornea.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "oris/importer/core/input_error.h"

namespace oris::importer {

CameraRay camera_ray(const Projection& P, const Eigen::Vector2d& pixel) {
  const Eigen::Matrix3d M = P.leftCols<3>();
  const Eigen::PartialPivLU<Eigen::Matrix3d> lu(M);
  CameraRay ray;
  ray.origin = -lu.solve(P.col(3));
  // P [origin + t d, 1] = t M d = t [u, v, 1]: w = t, positive in front.
  ray.direction = lu.solve(Eigen::Vector3d(pixel.x(), pixel.y(), 1.0)).normalized();
  return ray;
}

std::optional<Eigen::Vector3d> cast_onto_sphere(const CameraRay& ray, const Cornea& sphere, double miss_tolerance) {
  const Eigen::Vector3d oc = sphere.center - ray.origin;
  const double t_closest = oc.dot(ray.direction);  // foot of the centre on the ray's line
  if (t_closest < 0.0) return std::nullopt;        // the sphere's centre is behind the camera
  const Eigen::Vector3d foot = ray.origin + t_closest * ray.direction;
  const double d2 = (foot - sphere.center).squaredNorm(), r2 = sphere.radius * sphere.radius;
  if (d2 <= r2) return Eigen::Vector3d(foot - std::sqrt(r2 - d2) * ray.direction);  // first intersection
  const double miss = std::sqrt(d2) - sphere.radius;
  if (miss > miss_tolerance * sphere.radius) return std::nullopt;
  return Eigen::Vector3d(sphere.center + sphere.radius * (foot - sphere.center).normalized());
}

std::vector<LidPointConstraint> eyelid_cornea_constraints(const ContourSetup& setup, const RigDescription& desc,
                                                          const std::vector<Camera>& cameras, const CaptureFrame& frame,
                                                          const Vertices& V, const ContourChoices& choices,
                                                          const EyelidOptions& options, const std::string& file) {
  // The lid curves only, with their candidates fixed to `choices` (the rest chosen on V as there).
  CaptureFrame lids = frame;
  lids.curves.clear();
  for (size_t ci = 0; ci < frame.curves.size(); ++ci) {
    const CurveTrack& curve = frame.curves[ci];
    auto contour = desc.contours.find(curve.contour);
    if (contour == desc.contours.end() || contour->second.eye.empty()) continue;
    if (desc.eyes.find(contour->second.eye) == desc.eyes.end()) continue;
    if (std::none_of(cameras.begin(), cameras.end(), [&](const Camera& c) { return c.name == curve.camera; }))
      throw InputError(file, "frames[frame " + std::to_string(frame.frame) + "].curves[" + std::to_string(ci) + "].camera",
                       "the name of one of the capture's cameras");
    lids.curves.push_back(curve);
  }
  std::vector<LidPointConstraint> out;
  if (lids.curves.empty()) return out;
  ContourOptions contour_options;
  contour_options.weight = options.weight;
  contour_options.fixed = &choices;
  const ContourCorrespondence correspondence = contour_correspondence(setup, cameras, lids, V, choices, contour_options, file);
  for (const ContourPointConstraint& p : correspondence.points) {
    const Cornea& eye = desc.eyes.at(desc.contours.at(p.contour).eye);
    // The vertex slides on the eye: the sphere about the eye's centre through the vertex.
    const Cornea shell{eye.center, (V.row(p.vertex).transpose() - eye.center).norm()};
    if (!(shell.radius > 0.0)) continue;
    const CameraRay ray = camera_ray(cameras[static_cast<size_t>(p.camera)].projection, p.pixel);
    if (auto X = cast_onto_sphere(ray, shell, options.miss_tolerance * eye.radius / shell.radius))
      out.push_back({p.vertex, p.camera, *X, options.weight, p.contour});
  }
  return out;
}

std::vector<PointConstraint> as_point_constraints(const std::vector<LidPointConstraint>& lids) {
  std::vector<PointConstraint> out;
  out.reserve(lids.size());
  for (const LidPointConstraint& p : lids)
    out.push_back(point_constraint({p.vertex, p.vertex, p.vertex}, {1.0, 0.0, 0.0}, p.target, p.weight));
  return out;
}

}  // namespace oris::importer
