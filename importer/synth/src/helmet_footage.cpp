#include "oris/synth/helmet_footage.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "oris/importer/core/camera_projection.h"
#include "oris/synth/helmet_cameras.h"
#include "oris/synth/synth_camera.h"
#include "oris/synth/synth_random.h"
#include "oris/synth/synthesize.h"

using namespace oris::importer;

namespace oris::synth {

namespace {

constexpr double kLampAboveCm = 1.5;  // each lamp this far above its camera, on the helmet

// The camera's lens: its own, or (a camera given by its projection only) the pinhole of its projection.
Camera lensed(const Camera& c) {
  if (c.intrinsics && c.pose) return c;
  Camera out = c;
  Eigen::Matrix3d K;
  out.pose = decompose_projection(c.projection, &K);
  if (!c.intrinsics) {
    out.intrinsics = Intrinsics{K(0, 0), K(1, 1), K(0, 2), K(1, 2)};
    out.distortion = Distortion{};
  }
  return out;
}

FootageCamera footage_camera(const Camera& source, const Vertices& neutral) {
  FootageCamera fc;
  fc.camera = lensed(source);
  const Camera& c = fc.camera;
  const Lens lens = c.lens();
  const Intrinsics& k = lens.intrinsics;
  auto ideal = [&](double u, double v) {
    return undistort_normalized(lens.distortion, Eigen::Vector2d((u - k.cx) / k.fx, (v - k.cy) / k.fy));
  };
  // The ideal field the sensor sees: the bounds of its border's rays.
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  auto extend = [&](double u, double v) {
    if (const auto n = ideal(u, v)) {
      x0 = std::min(x0, n->x());
      x1 = std::max(x1, n->x());
      y0 = std::min(y0, n->y());
      y1 = std::max(y1, n->y());
    }
  };
  for (int i = 0; i <= c.width; i += 4) {
    extend(i, 0);
    extend(i, c.height);
  }
  for (int j = 0; j <= c.height; j += 4) {
    extend(0, j);
    extend(c.width, j);
  }
  const Intrinsics wide{k.fx, k.fy, -x0 * k.fx + 2.0, -y0 * k.fy + 2.0};
  Camera pin = c;
  pin.width = int(std::ceil((x1 - x0) * k.fx)) + 4;
  pin.height = int(std::ceil((y1 - y0) * k.fy)) + 4;
  pin.intrinsics = wide;
  pin.distortion = Distortion{};
  pin.projection = compose_projection(wide, *c.pose);
  fc.pinhole = pinhole_of(pin, neutral);
  // Sensor pixel centre -> the pinhole pixel it sees, in cv::remap's convention (pixel centres at integers).
  cv::Mat map(c.height, c.width, CV_32FC2);
  for (int j = 0; j < c.height; ++j) {
    cv::Vec2f* row = map.ptr<cv::Vec2f>(j);
    for (int i = 0; i < c.width; ++i) {
      const auto n = ideal(i + 0.5, j + 0.5);
      row[i] = n ? cv::Vec2f(float(wide.fx * n->x() + wide.cx - 0.5), float(wide.fy * n->y() + wide.cy - 0.5))
                 : cv::Vec2f(-10.f, -10.f);
    }
  }
  cv::convertMaps(map, cv::noArray(), fc.map_fixed, fc.map_fraction, CV_16SC2);
  return fc;
}

// The lamp beside camera `c`: above it, on the helmet; brightness 1 at the camera's distance to the face.
render::FootageLight helmet_lamp(const Camera& c, double cm) {
  const Eigen::Vector3d up = -c.pose->leftCols<3>().row(1).transpose();
  render::FootageLight lamp;
  lamp.position = camera_centre(c.projection) + kLampAboveCm * cm * up;
  lamp.reference = kHelmetDistanceCm * cm;
  lamp.intensity = 0.75;
  return lamp;
}

}  // namespace

FootageScene make_footage_scene(const SynthScene& scene, std::uint64_t seed) {
  FootageScene shot;
  shot.scene = &scene;
  shot.stipple = paint_stipple(scene, seed);
  shot.surface = footage_surface(scene, shot.stipple, seed);
  for (const SynthCamera& sc : scene.cameras) {
    shot.cameras.push_back(footage_camera(sc.camera, scene.rig->neutral));
    if (shot.lamps.size() < 4) shot.lamps.push_back(helmet_lamp(shot.cameras.back().camera, scene.cm));  // the renderer's limit
  }
  return shot;
}

std::vector<cv::Mat> render_footage_frame(const FootageScene& shot, const Vertices& vertices, const Vertices* previous,
                                          int frame_index, const FootageOptions& options, std::uint64_t seed,
                                          FootageThread& thread) {
  if (!thread.gl) thread.gl = std::make_unique<render::OffscreenContext>(64, 64);
  if (!thread.renderer) thread.renderer = std::make_unique<render::FootageRenderer>(*thread.gl, shot.surface);
  const int instants = previous && options.shutter_samples > 1 ? options.shutter_samples : 1;
  std::vector<Vertices> meshes;
  for (int s = 0; s < instants; ++s) {
    const double back = instants == 1 ? 0.0 : options.shutter * s / instants;  // frames before this one
    const Vertices v = back == 0.0 ? vertices : Vertices((1.0 - back) * vertices + back * *previous);
    meshes.push_back(curve_render_vertices(*shot.scene, v));
  }
  std::vector<cv::Mat> images;
  for (size_t ci = 0; ci < shot.cameras.size(); ++ci) {
    const FootageCamera& fc = shot.cameras[ci];
    cv::Mat light;  // the pinhole's radiance, 8 bits per channel
    cv::Mat sum;
    for (const Vertices& mesh : meshes) {
      render::PinholeCamera pin = fc.pinhole;
      const render::PinholeCamera framed = pinhole_of(fc.camera, mesh);
      pin.near_depth = framed.near_depth;
      pin.far_depth = framed.far_depth;
      render::RgbaImage rgba = thread.renderer->render(mesh, pin, shot.lamps);
      const cv::Mat wrapped(rgba.height, rgba.width, CV_8UC4, rgba.pixels.data());
      cv::Mat converted;
      cv::cvtColor(wrapped, converted, options.rgb ? cv::COLOR_RGBA2BGR : cv::COLOR_RGBA2GRAY);
      if (instants == 1) {
        light = converted;
      } else {
        if (sum.empty()) sum = cv::Mat::zeros(converted.size(), CV_32FC(converted.channels()));
        cv::accumulate(converted, sum);
      }
    }
    if (instants > 1) sum.convertTo(light, CV_8U, 1.0 / instants);
    cv::Mat sensor_light;
    cv::remap(light, sensor_light, fc.map_fixed, fc.map_fraction, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(0));
    cv::Mat radiance;
    sensor_light.convertTo(radiance, CV_32F, 1.0 / 255.0);
    SynthRandom random = SynthRandom::for_stream(seed, frame_index, int(ci), RandomStream::footage_noise);
    images.push_back(expose(radiance, options.sensor, random));
  }
  return images;
}

}  // namespace oris::synth
