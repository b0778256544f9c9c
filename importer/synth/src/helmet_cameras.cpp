#include "oris/synth/helmet_cameras.h"

#include <cmath>
#include <utility>

#include "oris/render/camera.h"

using namespace oris::importer;

namespace oris::synth {

Eigen::Vector3d mouth_center(const BlendshapeRig& rig, const RigDescription& desc) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int n = 0;
  for (const char* lip : {"lip_upper", "lip_lower"}) {
    auto it = desc.contours.find(lip);
    if (it == desc.contours.end() || it->second.candidates.empty()) continue;
    for (int v : it->second.candidates.front().vertices) {
      sum += rig.neutral.row(v).transpose();
      ++n;
    }
  }
  if (n == 0) {
    if (auto it = desc.regions.find("mouth"); it != desc.regions.end())
      for (int v : it->second) {
        sum += rig.neutral.row(v).transpose();
        ++n;
      }
  }
  if (n == 0) return rig.neutral.colwise().mean().transpose();
  return sum / n;
}

std::vector<Camera> default_helmet_cameras(const BlendshapeRig& rig, const RigDescription& desc) {
  const double cm = 0.01 / desc.unit_m;  // rig units per centimetre
  const Eigen::Vector3d mouth = mouth_center(rig, desc);
  Eigen::Vector3d eyes = mouth + Eigen::Vector3d(0, 6.5 * cm, 0);
  if (desc.eyes.count("L") && desc.eyes.count("R"))
    eyes = 0.5 * (desc.eyes.at("L").center + desc.eyes.at("R").center);
  const Eigen::Vector3d target = mouth + 0.4 * (eyes - mouth);
  const double forward = std::sqrt(kHelmetDistanceCm * kHelmetDistanceCm - kHelmetSideCm * kHelmetSideCm -
                                   kHelmetBelowCm * kHelmetBelowCm);

  render::Intrinsics k;
  k.fx = k.fy = kHelmetFocalPx;
  k.cx = 0.5 * kHelmetWidth;
  k.cy = 0.5 * kHelmetHeight;
  std::vector<Camera> cameras;
  for (const auto& [name, side] : {std::pair<const char*, double>{"hmc_left", 1.0}, {"hmc_right", -1.0}}) {
    Camera c;
    c.name = name;
    c.width = kHelmetWidth;
    c.height = kHelmetHeight;
    const Eigen::Vector3d eye = mouth + cm * Eigen::Vector3d(side * kHelmetSideCm, -kHelmetBelowCm, forward);
    c.projection = render::make_projection(k, render::look_at_rotation(eye, target, Eigen::Vector3d::UnitY()), eye);
    cameras.push_back(c);
  }
  return cameras;
}

}  // namespace oris::synth
