#include "oris/synth/synth_camera.h"

#include <algorithm>
#include <cmath>
#include <limits>

using namespace oris::importer;

namespace oris::synth {

render::PinholeCamera pinhole_of(const Camera& camera, const Vertices& vertices) {
  render::PinholeCamera c;
  c.projection = camera.projection;
  c.width = camera.width;
  c.height = camera.height;
  double nearest = std::numeric_limits<double>::infinity(), farthest = 0.0;
  for (int v = 0; v < vertices.rows(); ++v) {
    const double d = render::camera_depth(camera.projection, vertices.row(v).transpose());
    if (d > 0.0) {
      nearest = std::min(nearest, d);
      farthest = std::max(farthest, d);
    }
  }
  if (farthest > 0.0) {
    c.near_depth = 0.5 * nearest;
    c.far_depth = 2.0 * farthest;
  }
  return c;
}

render::PinholeCamera crop_camera(const render::PinholeCamera& camera, const ImageCrop& crop) {
  render::PinholeCamera c = camera;
  c.projection.row(0) -= crop.x0 * camera.projection.row(2);
  c.projection.row(1) -= crop.y0 * camera.projection.row(2);
  c.width = crop.width;
  c.height = crop.height;
  return c;
}

ImageCrop crop_around(const render::PinholeCamera& camera, const Vertices& points, const std::vector<int>& rows,
                      double margin_px) {
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  for (int r : rows) {
    const Eigen::Vector3d p = points.row(r).transpose();
    if (!(render::camera_depth(camera.projection, p) > camera.near_depth)) continue;
    const Eigen::Vector2d uv = render::project(camera.projection, p);
    x0 = std::min(x0, uv.x()), x1 = std::max(x1, uv.x());
    y0 = std::min(y0, uv.y()), y1 = std::max(y1, uv.y());
  }
  ImageCrop crop;
  if (!(x1 >= x0)) return crop;
  const int ix0 = std::max(0, static_cast<int>(std::floor(x0 - margin_px)));
  const int iy0 = std::max(0, static_cast<int>(std::floor(y0 - margin_px)));
  const int ix1 = std::min(camera.width, static_cast<int>(std::ceil(x1 + margin_px)));
  const int iy1 = std::min(camera.height, static_cast<int>(std::ceil(y1 + margin_px)));
  if (ix1 <= ix0 || iy1 <= iy0) return crop;
  crop = {ix0, iy0, ix1 - ix0, iy1 - iy0};
  return crop;
}

}  // namespace oris::synth
