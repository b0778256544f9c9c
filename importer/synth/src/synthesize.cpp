#include "oris/synth/synthesize.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <set>
#include <thread>

#include "oris/importer/rig/ict_parts.h"
#include "oris/importer/core/parallel_for.h"
#include "oris/importer/core/sphere_fit.h"
#include "oris/render/camera.h"
#include "oris/synth/curve_noise.h"
#include "oris/synth/curve_tracing.h"
#include "oris/synth/helmet_cameras.h"
#include "oris/synth/synth_camera.h"

using namespace oris::importer;

namespace oris::synth {

namespace {

using render::FaceLabel;

constexpr double kCropMarginPx = 16.0;
constexpr int kCropQuantumPx = 64;
// outline_samples' hidden_depth, cm. Lids: an edge where the part beyond it (the eyeball, the other
// lid) is nearer than the lid by more than 0.1 mm hides the lid's own edge. ICT's lips: the lip's edge
// must be its occluding contour, the part beyond it at least 0.2 mm farther: ICT's closed lips run
// into each other, and the line where the two meshes cross is on neither lip's edge loops
// (docs/synth.md). The procedural face's lips touch without crossing: every edge is kept.
constexpr double kHiddenDepthCm = 0.01, kIctLipHiddenDepthCm = -0.02;  // crop sizes rounded up to this, so framebuffers are rarely resized

std::vector<int> vertices_of(const FaceLabeling& labeling, const Triangles& F, std::initializer_list<FaceLabel> which,
                             const std::function<bool(int)>& keep) {
  std::set<int> out;
  for (int t = 0; t < F.rows(); ++t) {
    const std::uint8_t l = labeling.labels[t];
    if (std::none_of(which.begin(), which.end(), [&](FaceLabel w) { return render::label_value(w) == l; })) continue;
    for (int k = 0; k < 3; ++k)
      if (keep(F(t, k))) out.insert(F(t, k));
  }
  return {out.begin(), out.end()};
}

// `crop` grown to a multiple of kCropQuantumPx about its centre, kept inside the image.
ImageCrop quantized(const ImageCrop& crop, int width, int height) {
  if (crop.width == 0) return crop;
  auto grow = [](int x0, int size, int limit) {
    int want = std::min(limit, (size + kCropQuantumPx - 1) / kCropQuantumPx * kCropQuantumPx);
    int start = x0 - (want - size) / 2;
    start = std::clamp(start, 0, limit - want);
    return std::pair<int, int>{start, want};
  };
  const auto [x0, w] = grow(crop.x0, crop.width, width);
  const auto [y0, h] = grow(crop.y0, crop.height, height);
  return {x0, y0, w, h};
}

// ICT's cornea bulge pokes through the lid mesh where the gaze turns under a lid (ICT hides that with
// its eye occlusion and blend meshes, which are not rendered), and the lids would be traced against
// the bulge instead of along their margins. The curve renders therefore see each ICT eyeball with
// every vertex pressed onto the frame's sclera sphere: the sphere fitted to the sclera behind the
// bulge (its vertices more than 4 mm behind the neutral's front), which moves with the eye. Other
// rigs' meshes are returned as they are. #V x 3, rig units.
Vertices pressed_eyeballs(const SynthScene& scene, const Vertices& vertices) {
  if (scene.labeling.preset != "ict" || vertices.rows() != ict::kVertexCount) return vertices;
  constexpr int kScleraCount = 770;  // each eyeball range starts with its sclera; the iris follows
  const double bulge = 0.4 * scene.cm;
  const Vertices& neutral = scene.rig->neutral;
  Vertices out = vertices;
  for (const ict::VertexRange& eyeball : {ict::kEyeballL, ict::kEyeballR}) {
    const int sclera_last = std::min(eyeball.last, eyeball.first + kScleraCount - 1);
    double z_max = neutral(eyeball.first, 2);
    for (int v = eyeball.first; v <= sclera_last; ++v) z_max = std::max(z_max, neutral(v, 2));
    std::vector<int> behind;
    for (int v = eyeball.first; v <= sclera_last; ++v)
      if (neutral(v, 2) < z_max - bulge) behind.push_back(v);
    if (behind.size() < 10) continue;
    const SphereFit sphere = fit_sphere(vertices, behind);
    for (int v = eyeball.first; v <= eyeball.last; ++v) {
      const Eigen::Vector3d d = vertices.row(v).transpose() - sphere.center;
      if (d.norm() > sphere.radius) out.row(v) = (sphere.center + sphere.radius * d.normalized()).transpose();
    }
  }
  return out;
}

}  // namespace

Vertices curve_render_vertices(const SynthScene& scene, const Vertices& vertices) { return pressed_eyeballs(scene, vertices); }

double outline_hidden_depth(const SynthScene& scene, const CurveJob& job) {
  if (job.contour.rfind("lip_", 0) != 0) return kHiddenDepthCm * scene.cm;
  return scene.labeling.preset == "ict" ? kIctLipHiddenDepthCm * scene.cm : std::numeric_limits<double>::infinity();
}

render::OffscreenContext& SynthRenderers::crop(size_t i) {
  while (crops.size() <= i) crops.emplace_back(64, 64);
  return crops[i];
}

SynthScene make_synth_scene(const BlendshapeRig& rig, const RigDescription& desc, std::vector<Camera> cameras,
                            const std::string& file) {
  SynthScene scene;
  scene.rig = &rig;
  scene.cm = 0.01 / desc.unit_m;
  scene.labeling = label_face(rig, desc, file);
  scene.markers = skin_markers(desc, rig.triangles, rig.vertex_count(), file);
  if (cameras.empty()) cameras = default_helmet_cameras(rig, desc);
  const double mouth_x = mouth_center(rig, desc).x();
  const Vertices& V = rig.neutral;
  const std::vector<int> lips = vertices_of(scene.labeling, rig.triangles, {FaceLabel::upper_lip, FaceLabel::lower_lip},
                                            [](int) { return true; });
  std::array<std::vector<int>, 2> lids;  // R, L
  for (int e = 0; e < 2; ++e)
    lids[static_cast<size_t>(e)] = vertices_of(scene.labeling, rig.triangles, {FaceLabel::upper_lid, FaceLabel::lower_lid},
                                               [&](int v) { return (V(v, 0) > mouth_x) == (e == 1); });

  const std::uint32_t lip_opening = label_bit(FaceLabel::mouth_interior) | label_bit(FaceLabel::teeth) |
                                    label_bit(FaceLabel::background);
  for (Camera& c : cameras) {
    SynthCamera sc;
    sc.camera = c;
    sc.on_actor_left = render::camera_centre(c.projection).x() > mouth_x;
    sc.crop_vertices = {lips, lids[sc.on_actor_left ? 1 : 0]};
    const std::string eye = sc.on_actor_left ? "L" : "R";
    auto add = [&](const std::string& contour, std::uint32_t inside, std::uint32_t outside, int crop, bool half) {
      auto it = scene.labeling.outlines.find(contour);
      if (it == scene.labeling.outlines.end() || !desc.contours.count(contour)) return;
      CurveJob job;
      job.contour = contour;
      job.inside = inside;
      job.outside = outside;
      job.crop = crop;
      job.outline = it->second;
      job.span = !half ? std::array<double, 2>{0.0, 1.0}
                       : (sc.on_actor_left ? std::array<double, 2>{0.5, 1.0} : std::array<double, 2>{0.0, 0.5});
      sc.curves.push_back(job);
    };
    add("lip_upper", label_bit(FaceLabel::upper_lip), lip_opening | label_bit(FaceLabel::lower_lip), 0, true);
    add("lip_lower", label_bit(FaceLabel::lower_lip), lip_opening | label_bit(FaceLabel::upper_lip), 0, true);
    add("lid_upper_" + eye, label_bit(FaceLabel::upper_lid), label_bit(FaceLabel::eyeball) | label_bit(FaceLabel::lower_lid), 1,
        false);
    add("lid_lower_" + eye, label_bit(FaceLabel::lower_lid), label_bit(FaceLabel::eyeball) | label_bit(FaceLabel::upper_lid), 1,
        false);
    scene.cameras.push_back(std::move(sc));
  }
  return scene;
}

CaptureFrame synthesize_frame(const SynthScene& scene, const Vertices& vertices, int frame_number, int frame_index,
                              const SynthOptions& options, SynthRenderers& gl, std::vector<CameraFrameDebug>* debug) {
  CaptureFrame frame;
  frame.frame = frame_number;
  const FaceLabeling& L = scene.labeling;
  if (debug) debug->assign(scene.cameras.size(), {});
  render::LabelRender labels;
  std::vector<Camera> cameras;
  Vertices curve_vertices;  // the mesh the curve renders see (curve_render_vertices)
  for (size_t ci = 0; ci < scene.cameras.size(); ++ci) {
    const SynthCamera& sc = scene.cameras[ci];
    cameras.push_back(sc.camera);
    const render::PinholeCamera pin = pinhole_of(sc.camera, vertices);
    const render::DepthImage depth = gl.full.render_depth(vertices, L.rendered, pin);

    SynthRandom marker_rng = SynthRandom::for_stream(options.seed, frame_index, static_cast<int>(ci), RandomStream::marker_noise);
    auto seen = observe_markers(vertices, scene.markers, pin, depth, {options.noise_px, options.dropout}, marker_rng);
    if (!seen.empty()) frame.markers[sc.camera.name] = std::move(seen);
    if (debug) {
      SynthRandom unused(0);
      (*debug)[ci].markers = observe_markers(vertices, scene.markers, pin, depth, {}, unused);
    }

    if (ci == 0) curve_vertices = curve_render_vertices(scene, vertices);
    SynthRandom curve_rng = SynthRandom::for_stream(options.seed, frame_index, static_cast<int>(ci), RandomStream::curve_noise);
    for (size_t crop_index = 0; crop_index < sc.crop_vertices.size(); ++crop_index) {
      bool rendered = false;
      ImageCrop crop;
      for (const CurveJob& job : sc.curves) {
        if (job.crop != static_cast<int>(crop_index)) continue;
        std::vector<Eigen::Vector2d> points;
        if (!rendered) {
          crop = quantized(crop_around(pin, vertices, sc.crop_vertices[crop_index], kCropMarginPx), pin.width, pin.height);
          if (crop.width > 0)
            gl.crop(crop_index).render_labels(curve_vertices, L.rendered, L.rendered_labels, crop_camera(pin, crop),
                                              options.curve_supersample, labels);
          rendered = true;
        }
        if (crop.width > 0) {
          std::vector<OutlineSample> samples =
              outline_samples(labels, crop, job.inside, job.outside, outline_hidden_depth(scene, job));
          parameterize_along_chain(samples, vertices, job.outline.chain, job.outline.middle_index);
          points = trace_outline(std::move(samples), job.span[0], job.span[1], options.curve_spacing_px);
        }
        if (debug && points.size() >= 2) (*debug)[ci].curves.push_back({sc.camera.name, job.contour, job.span, points});
        add_curve_noise(points, options.noise_px, curve_rng);  // draws the same count for an absent curve
        if (points.size() >= 2) frame.curves.push_back({sc.camera.name, job.contour, job.span, std::move(points)});
      }
    }
  }
  frame.bundles = triangulate_bundles(cameras, frame.markers);
  return frame;
}

Capture synthesize_capture(const SynthScene& scene, const Eigen::MatrixXd& weights, const std::vector<int>& frame_numbers,
                           double fps, const SynthOptions& options, const std::function<void(int)>& progress) {
  Capture capture;
  capture.fps = fps;
  for (const SynthCamera& c : scene.cameras) capture.cameras.push_back(c.camera);
  const int n = static_cast<int>(frame_numbers.size());
  capture.first_frame = n > 0 ? frame_numbers.front() : 0;
  capture.frame_count = n > 0 ? frame_numbers.back() - frame_numbers.front() + 1 : 0;
  capture.frames.resize(static_cast<size_t>(n));

  std::atomic<int> done{0};
  int reported = 0;
  parallel_for_with_state(
      n, std::max(1, options.threads), [] { return std::make_unique<SynthRenderers>(); },
      [&](std::unique_ptr<SynthRenderers>& gl, int i) {
        const Vertices V = scene.rig->evaluate(weights.row(i).transpose());
        capture.frames[static_cast<size_t>(i)] =
            synthesize_frame(scene, V, frame_numbers[static_cast<size_t>(i)], i, options, *gl);
        ++done;
      },
      [&] {
        if (progress && done.load() != reported) progress(reported = done.load());
      });
  if (progress && reported != n) progress(n);
  return capture;
}

}  // namespace oris::synth
