// Synthesizing a capture: a rig driven by known weights, seen through helmet cameras, tracked the way a
// tracker and a roto artist would (markers, bundles, traced lip and lid curves), with the truth kept.
// Rig units, pixels. Threads: one SynthRenderers per thread; synthesize_capture runs options.threads
// of them, the result the same for any count. Errors: InputError naming the rig description file,
// RenderError from the renderer.
//
//   SynthScene scene = make_synth_scene(rig, desc, cameras, "face.rig.json");
//   SynthRenderers gl;
//   CaptureFrame f = synthesize_frame(scene, rig.evaluate(w), 1001, 0, SynthOptions{}, gl);
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "oris/importer/formats/blendshape_rig.h"
#include "oris/importer/formats/capture.h"
#include "oris/importer/formats/rig_description.h"
#include "oris/render/offscreen_context.h"
#include "oris/synth/marker_observation.h"
#include "oris/synth/synth_labels.h"

namespace oris::synth {

struct SynthOptions {
  double noise_px = 0.3;          // marker noise (std. dev. per axis) and curve noise scale, pixels
  double dropout = 0.02;          // probability that a visible marker is lost in one camera and frame
  std::uint64_t seed = 1;         // every random number follows from it (synth_random.h)
  int curve_supersample = 4;      // label renders for tracing at this many times the resolution, 1..4
  double curve_spacing_px = 4.0;  // traced points at least this far apart, pixels
  int threads = 1;                // frames rendered in parallel, one OffscreenContext each (same result)
};

// One curve a camera traces: which contour, which label edge, which part of s.
struct CurveJob {
  std::string contour;           // kContourNames
  std::array<double, 2> span{};  // [0, 0.5], [0.5, 1] or [0, 1]
  std::uint32_t inside = 0, outside = 0;  // label bit sets (label_bit)
  OutlineEnds outline;                    // the outline's edge loop on the mesh: the samples' s
  int crop = 0;                  // index into SynthCamera::crop_vertices
};

struct SynthCamera {
  importer::Camera camera;
  bool on_actor_left = false;          // camera centre at +X of the mouth: traces s in [0.5, 1] and eye L
  std::vector<CurveJob> curves;
  std::vector<std::vector<int>> crop_vertices;  // per crop (mouth, eye): vertices its render must see
};

// What stays the same over a shot.
struct SynthScene {
  const importer::BlendshapeRig* rig = nullptr;
  FaceLabeling labeling;
  std::vector<SkinMarker> markers;
  std::vector<SynthCamera> cameras;
  double cm = 1.0;  // rig units per centimetre
};

// The scene of `rig` with `desc` seen by `cameras` (default_helmet_cameras when empty). Throws
// InputError naming `file` when the rig has no labeler (synth_labels.h) or a marker is bad.
SynthScene make_synth_scene(const importer::BlendshapeRig& rig, const importer::RigDescription& desc, std::vector<importer::Camera> cameras,
                            const std::string& file);

// What one camera saw on one frame, before noise (for pictures and tests).
struct CameraFrameDebug {
  std::map<std::string, Eigen::Vector2d> markers;  // noise-free pixels of the visible markers
  std::vector<importer::CurveTrack> curves;                  // noise-free traced curves
};

// The offscreen contexts of one thread: one for the full-size depth render of the markers and one per
// crop kind (mouth, eye), so that each keeps its framebuffer size from frame to frame.
struct SynthRenderers {
  render::OffscreenContext full{64, 64};
  std::vector<render::OffscreenContext> crops;  // grown on demand
  render::OffscreenContext& crop(size_t i);
};

// The mesh the curve renders see (docs/synth.md): `vertices` (#V x 3, rig units) with, on ICT-FaceKit,
// each eyeball pressed onto the sphere of its sclera behind the cornea bulge, fitted on this frame
// (the bulge pokes through ICT's lid mesh where the gaze turns under a lid). Other rigs: unchanged.
importer::Vertices curve_render_vertices(const SynthScene& scene, const importer::Vertices& vertices);

// outline_samples' hidden_depth for `job` (rig units): lids 0.1 mm; ICT's lips -0.2 mm (their edge must
// be their occluding contour: ICT's closed lips run into each other); other lips infinite.
double outline_hidden_depth(const SynthScene& scene, const CurveJob& job);

// One frame: `vertices` is the frame's true mesh (#V x 3, rig units); noise from the streams of
// `frame_index` (the frame's position in the shot, so a frame's noise does not depend on the others).
// `debug`, when given, receives each camera's noise-free observations.
importer::CaptureFrame synthesize_frame(const SynthScene& scene, const importer::Vertices& vertices, int frame_number, int frame_index,
                              const SynthOptions& options, SynthRenderers& gl,
                              std::vector<CameraFrameDebug>* debug = nullptr);

// Every frame of a shot: `weights` is frames x #S (rig shape order), `frame_numbers` increasing. Frames
// render on options.threads threads; the result does not depend on the count. `progress(done)` is
// called from the calling thread as frames finish.
importer::Capture synthesize_capture(const SynthScene& scene, const Eigen::MatrixXd& weights, const std::vector<int>& frame_numbers,
                           double fps, const SynthOptions& options,
                           const std::function<void(int frames_done)>& progress = {});

}  // namespace oris::synth
