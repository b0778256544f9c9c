#include "oris/synth/helmet_cameras.h"

#include <array>
#include <cmath>
#include <iterator>
#include <utility>

#include "oris/importer/core/camera_projection.h"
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

Lens default_hmc_lens(int index, int width, int height) {
  struct Preset {
    double fx, fy, dcx, dcy;  // focal at 1920 wide; principal point offset from the centre, pixels at 1920
    std::array<double, 5> k;
  };
  static constexpr Preset kPresets[] = {
      {851.6, 850.9, 2.3, -1.9, {-0.203, 0.048, 3.1e-4, -1.9e-4, -0.0041}},
      {849.2, 848.7, -2.6, 2.6, {-0.197, 0.052, -2.2e-4, 2.6e-4, -0.0037}},
      {850.4, 850.1, 1.1, 1.4, {-0.208, 0.055, 1.2e-4, 1.5e-4, -0.0048}},
  };
  const Preset& p = kPresets[static_cast<size_t>(index) % std::size(kPresets)];
  const double scale = width / 1920.0;
  Lens lens;
  lens.intrinsics.fx = p.fx * scale;
  lens.intrinsics.fy = p.fy * scale;
  lens.intrinsics.cx = 0.5 * width + p.dcx * scale;
  lens.intrinsics.cy = 0.5 * height + p.dcy * scale;
  lens.distortion.k = p.k;
  return lens;
}

Camera with_lens(Camera camera, const Lens& lens) {
  const Pose pose = camera.pose ? *camera.pose : decompose_projection(camera.projection);
  camera.intrinsics = lens.intrinsics;
  camera.distortion = lens.distortion;
  camera.pose = pose;
  camera.projection = compose_projection(lens.intrinsics, pose);
  return camera;
}

}  // namespace oris::synth
