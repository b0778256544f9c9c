#include "oris/importer/solve_eyelid_cornea.h"

#include <Eigen/LU>
#include <cmath>

#include "oris/importer/input_error.h"

namespace oris {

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
  std::vector<LidPointConstraint> out;
  for (size_t ci = 0; ci < frame.curves.size(); ++ci) {
    const CurveTrack& curve = frame.curves[ci];
    auto contour = desc.contours.find(curve.contour);
    auto params = setup.contours.find(curve.contour);
    if (contour == desc.contours.end() || contour->second.eye.empty() || params == setup.contours.end() ||
        params->second.empty())
      continue;
    auto eye = desc.eyes.find(contour->second.eye);
    if (eye == desc.eyes.end()) continue;
    int camera = -1;
    for (size_t k = 0; k < cameras.size(); ++k)
      if (cameras[k].name == curve.camera) camera = static_cast<int>(k);
    if (camera < 0)
      throw InputError(file, "frames[frame " + std::to_string(frame.frame) + "].curves[" + std::to_string(ci) + "].camera",
                       "the name of one of the capture's cameras");
    const Projection& P = cameras[static_cast<size_t>(camera)].projection;

    std::vector<Eigen::Vector3d> lifted;
    for (const Eigen::Vector2d& px : curve.points)
      if (auto X = cast_onto_sphere(camera_ray(P, px), eye->second, options.miss_tolerance)) lifted.push_back(*X);
    if (lifted.size() < 2) continue;

    int candidate = -1;
    auto c = choices.find({curve.contour, camera});
    if (c != choices.end() && c->second >= 0 && c->second < static_cast<int>(params->second.size())) candidate = c->second;
    else candidate = choose_candidate(setup, curve.contour, V, projection_centre(P), curve.span);
    const CandidateParameter& chosen = params->second[static_cast<size_t>(candidate)];
    const std::array<int, 2> r = sub_chain_range(chosen.s, curve.span);

    Eigen::MatrixXd chain(r[1] - r[0] + 1, 3), traced(static_cast<Eigen::Index>(lifted.size()), 3);
    for (int i = r[0]; i <= r[1]; ++i) chain.row(i - r[0]) = V.row(chosen.vertices[static_cast<size_t>(i)]);
    for (size_t i = 0; i < lifted.size(); ++i) traced.row(static_cast<Eigen::Index>(i)) = lifted[i].transpose();
    const Eigen::MatrixXd targets = arc_length_correspondence(chain, traced);
    const Cornea& sphere = eye->second;
    for (int i = r[0]; i <= r[1]; ++i) {
      // Between two lifted points the polyline is a chord: back onto the sphere along its radius.
      Eigen::Vector3d target = targets.row(i - r[0]).transpose();
      if ((target - sphere.center).norm() > 0.0)
        target = sphere.center + sphere.radius * (target - sphere.center).normalized();
      out.push_back({chosen.vertices[static_cast<size_t>(i)], camera, target, options.weight, curve.contour});
    }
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

}  // namespace oris
