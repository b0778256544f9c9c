#include "oris/render/visibility.h"

#include <cmath>

using namespace oris::importer;

namespace oris::render {

bool point_visible(const DepthImage& depth, const PinholeCamera& camera, const Eigen::Vector3d& point,
                   double tolerance) {
  const double d = camera_depth(camera.projection, point);
  if (!(d >= camera.near_depth && d <= camera.far_depth)) return false;
  const Eigen::Vector2d uv = project(camera.projection, point);
  const double x = std::floor(uv.x()), y = std::floor(uv.y());
  if (!(x >= 0 && y >= 0 && x < depth.width && y < depth.height)) return false;
  const float surface = depth.at(static_cast<int>(x), static_cast<int>(y));
  return !(d > static_cast<double>(surface) + tolerance);  // an empty pixel (+inf) hides nothing
}

}  // namespace oris::render
