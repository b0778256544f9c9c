// What the helmet cameras film of a synthetic shot (spec/formats.md, "Ground truth": footage): the
// painted face (footage_surface.h) rendered through an ideal pinhole wide enough for the lens, resampled
// through the lens's Brown-Conrady distortion onto the sensor, then through SensorModel (blur,
// vignetting, shot and read noise, 8 bits). Lit by one lamp beside each camera on the helmet (it moves
// with the cameras, not the head). Optional motion blur: the mesh rendered at several instants of an
// open shutter that ends at the frame's time (the truth's instant). Units: rig units, pixels.
// Threads: a FootageScene is shared read-only; each thread has its own FootageThread (an OffscreenContext
// and a FootageRenderer). Deterministic for a seed and a frame index on any thread. Errors: RenderError.
//   FootageScene shot = make_footage_scene(scene, stipple, seed);
//   FootageThread gl;
//   std::vector<cv::Mat> images = render_footage_frame(shot, vertices, nullptr, frame_index, {}, gl);
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "oris/render/footage_renderer.h"
#include "oris/synth/footage_surface.h"
#include "oris/synth/sensor_model.h"
#include "oris/synth/synthesize.h"

namespace oris::synth {

struct FootageOptions {
  bool rgb = false;          // 8-bit BGR instead of 8-bit grey
  int shutter_samples = 1;   // instants rendered per frame (1: no motion blur)
  double shutter = 0.5;      // the open shutter, a fraction of the frame interval (with shutter_samples > 1)
  SensorModel sensor;
};

// One camera of the shot: its lens, the pinhole it renders through, and the sensor's resampling map.
struct FootageCamera {
  importer::Camera camera;      // with intrinsics and distortion (none: a pinhole from its projection)
  render::PinholeCamera pinhole;  // same centre and axes, the lens's focal length, wide enough for the sensor
  cv::Mat map_fixed, map_fraction;  // cv::remap's fixed-point map: sensor pixel -> pinhole pixel
};

struct FootageScene {
  const SynthScene* scene = nullptr;
  render::FootageSurface surface;
  Stipple stipple;
  std::vector<FootageCamera> cameras;  // scene->cameras' order
  std::vector<render::FootageLight> lamps;  // one beside each camera (the first four), lighting every camera's picture
};

// The shot's footage set-up for `scene` (whose cameras carry their lenses): paint, materials, pinholes,
// maps, lamps.
FootageScene make_footage_scene(const SynthScene& scene, std::uint64_t seed);

// The renderer of one thread (created on first use, on the thread that uses it).
struct FootageThread {
  std::unique_ptr<render::OffscreenContext> gl;
  std::unique_ptr<render::FootageRenderer> renderer;
};

// Each camera's 8-bit image of the mesh `vertices` (#V x 3, rig units) at frame `frame_index` (the noise's
// stream); `previous` (the frame before, or null) for motion blur.
std::vector<cv::Mat> render_footage_frame(const FootageScene& shot, const importer::Vertices& vertices,
                                          const importer::Vertices* previous, int frame_index, const FootageOptions& options,
                                          std::uint64_t seed, FootageThread& thread);

}  // namespace oris::synth
