// Reading, checking and writing `oris.capture` and `oris.cameras` (spec/formats.md).
#include "oris/importer/formats/capture_io.h"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <set>

#include "capture_json.h"
#include "oris/importer/core/json_fields.h"
#include "oris/importer/core/atomic_file.h"
#include "oris/importer/core/camera_projection.h"
#include "oris/importer/core/input_error.h"

namespace oris::importer {

namespace {

using json::element_path;
using json::JsonField;
using json::member_path;

constexpr const char* kCaptureFormat = "oris.capture";
constexpr const char* kCamerasFormat = "oris.cameras";
constexpr int kVersion = 1;

// Magnitudes that survive being squared and summed (|x| <= 1e100); pixel positions further than
// kPixelReach image sizes from the image, which no lens produces.
constexpr double kMaxMagnitude = 1e100;
constexpr double kMinProjectionConditioning = 1e-9;
constexpr double kPixelReach = 10.0;
constexpr double kMaxBundleReachM = 10.0;
constexpr int kMaxImageSide = 65536;
constexpr double kMaxFocalPx = 1e6;
constexpr double kMaxDistortionCoefficient = 1000.0;
constexpr double kRotationTolerance = 1e-6;
constexpr double kProjectionAgreement = 1e-6;  // relative (formats.md)

std::string frame_path(size_t f) {
  return element_path("frames", f);
}
std::string curve_path(size_t f, size_t c) {
  return element_path(member_path(frame_path(f), "curves"), c);
}

}  // namespace

// ---- Parsing (types) ----

namespace {

Intrinsics parse_intrinsics(const JsonField& f) {
  Intrinsics k;
  k.fx = f.required("fx").as_double();
  k.fy = f.required("fy").as_double();
  k.cx = f.required("cx").as_double();
  k.cy = f.required("cy").as_double();
  return k;
}

Distortion parse_distortion(const JsonField& f) {
  const JsonField model = f.required("model");
  if (model.as_string() != "brown_conrady")
    model.fail("expected \"brown_conrady\" (OpenCV's k1, k2, p1, p2, k3), got \"" + model.as_string() + "\"");
  Distortion d;
  d.k = f.required("k").as_double_array<5>();
  return d;
}

Camera parse_camera(const JsonField& f) {
  Camera camera;
  camera.name = f.required("name").as_nonempty_string();
  camera.width = f.required("width").as_int();
  camera.height = f.required("height").as_int();
  if (const auto k = f.optional("intrinsics")) camera.intrinsics = parse_intrinsics(*k);
  if (const auto d = f.optional("distortion")) {
    if (!camera.intrinsics) d->fail("expected intrinsics beside a distortion (it acts on normalized coordinates)");
    camera.distortion = parse_distortion(*d);
  }
  if (const auto pose = f.optional("pose")) camera.pose = parse_matrix34(*pose);
  const std::optional<JsonField> projection = f.optional("projection");
  if (projection) {
    camera.projection = parse_matrix34(*projection);
  } else if (camera.intrinsics && camera.pose) {
    camera.projection = compose_projection(*camera.intrinsics, *camera.pose);
  } else {
    (void)f.required("projection");  // fails, naming it: without intrinsics and a pose it is required
  }
  return camera;
}

}  // namespace

Projection parse_matrix34(const JsonField& f) {
  Projection m;
  f.expect_array_size(3);
  for (size_t r = 0; r < 3; ++r) {
    const auto row = f.element(r).as_double_array<4>();
    for (size_t c = 0; c < 4; ++c) m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = row[c];
  }
  return m;
}

nlohmann::ordered_json matrix34_json(const Projection& m) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (int r = 0; r < 3; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
  return rows;
}

void check_rigid_pose(const Pose& pose, const std::string& file, const std::string& path) {
  if (!pose.allFinite() || pose.cwiseAbs().maxCoeff() > kMaxMagnitude)
    throw InputError(file, path, "expected a finite 3x4 [R | t] with entries of magnitude at most 1e100");
  const Eigen::Matrix3d r = pose.leftCols<3>();
  const double off = (r * r.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!(off <= kRotationTolerance) || !(r.determinant() > 0.0))
    throw InputError(file, path, "expected [R | t] with R a rotation (R R^T = I to 1e-6, det R = +1), R R^T is off by " +
                                     message_number(off));
}

std::vector<Camera> parse_camera_list(const JsonField& root) {
  const JsonField cameras = root.required("cameras");
  std::vector<Camera> out;
  for (size_t i = 0; i < cameras.array_size(); ++i) out.push_back(parse_camera(cameras.element(i)));
  return out;
}

namespace {

Eigen::Vector2d parse_pixel(const JsonField& f) {
  const auto p = f.as_double_array<2>();
  return {p[0], p[1]};
}

}  // namespace

CaptureFrame parse_capture_frame(const JsonField& f) {
  CaptureFrame frame;
  frame.frame = f.required("frame").as_int();
  if (auto markers = f.optional("markers")) {
    for (const std::string& camera : markers->keys()) {
      const JsonField on_camera = markers->required(camera);
      auto& out = frame.markers[camera];
      for (const std::string& name : on_camera.keys()) out[name] = parse_pixel(on_camera.required(name));
    }
  }
  if (auto bundles = f.optional("bundles")) {
    for (const std::string& name : bundles->keys()) {
      const auto p = bundles->required(name).as_double_array<3>();
      frame.bundles[name] = Eigen::Vector3d(p[0], p[1], p[2]);
    }
  }
  if (auto curves = f.optional("curves")) {
    for (size_t c = 0; c < curves->array_size(); ++c) {
      const JsonField cf = curves->element(c);
      CurveTrack curve;
      curve.camera = cf.required("camera").as_string();
      curve.contour = cf.required("contour").as_string();
      curve.span = cf.required("span").as_double_array<2>();
      const JsonField points = cf.required("points");
      for (size_t k = 0; k < points.array_size(); ++k) curve.points.push_back(parse_pixel(points.element(k)));
      frame.curves.push_back(std::move(curve));
    }
  }
  return frame;
}

Capture parse_capture_header(const JsonField& root) {
  json::check_header(root, kCaptureFormat, kVersion);
  Capture capture;
  capture.fps = root.required("fps").as_double();
  capture.first_frame = root.required("first_frame").as_int();
  capture.frame_count = root.required("frame_count").as_int();
  capture.cameras = parse_camera_list(root);
  return capture;
}

namespace {

// ---- Checks ----

// A camera's 3x4 projection: finite entries of a size whose squares stay finite, and a left 3x3 (K R
// up to scale) that is well conditioned. Its singular values are those of the intrinsics (about f, f
// and 1 for a focal length of f pixels), so a ratio of smallest to largest below 1e-9 is no camera:
// rows that repeat, a zero row, or rounding noise around them. The test is scale-free, unlike a
// determinant compared with zero.
void check_projection(const Eigen::Matrix<double, 3, 4>& projection, const std::string& file, const std::string& path) {
  if (!projection.allFinite() || projection.cwiseAbs().maxCoeff() > kMaxMagnitude)
    throw InputError(file, path, "expected a finite 3x4 projection with entries of magnitude at most 1e100");
  const Eigen::Matrix3d left = projection.leftCols<3>();
  const Eigen::Vector3d sv = Eigen::JacobiSVD<Eigen::Matrix3d>(left).singularValues();
  if (!(sv[0] > 0.0) || !(sv[2] > kMinProjectionConditioning * sv[0]))
    throw InputError(file, path,
                     "expected a projection whose left 3x3 is invertible (smallest / largest singular value " +
                         message_number(sv[0] > 0.0 ? sv[2] / sv[0] : 0.0) + ", at least 1e-9 for a camera)");
}

// A camera's lens: focal lengths > 0 and a principal point near the image; distortion coefficients of a
// size a lens has; a pose whose left 3x3 is a rotation; with intrinsics and a pose, the projection
// K [R | t] to 1e-6 relative (formats.md).
void check_lens(const Camera& c, const std::string& file, const std::string& path) {
  if (c.intrinsics) {
    const Intrinsics& k = *c.intrinsics;
    const std::string at = member_path(path, "intrinsics");
    if (!(k.fx > 0.0 && k.fx <= kMaxFocalPx) || !(k.fy > 0.0 && k.fy <= kMaxFocalPx))
      throw InputError(file, at, "expected focal lengths fx, fy > 0 and at most 1e6 pixels, got " +
                                     message_number(k.fx) + ", " + message_number(k.fy));
    const double reach = kPixelReach * std::max(c.width, c.height);
    if (!(std::abs(k.cx - 0.5 * c.width) <= reach) || !(std::abs(k.cy - 0.5 * c.height) <= reach))
      throw InputError(file, at, "expected a principal point (cx, cy) within " + message_number(kPixelReach) +
                                     " image sizes of the image, got " + message_number(k.cx) + ", " + message_number(k.cy));
  }
  if (c.distortion) {
    if (!c.intrinsics) throw InputError(file, member_path(path, "distortion"), "expected intrinsics beside a distortion");
    for (size_t i = 0; i < c.distortion->k.size(); ++i)
      if (!(std::abs(c.distortion->k[i]) <= kMaxDistortionCoefficient))
        throw InputError(file, element_path(member_path(member_path(path, "distortion"), "k"), i),
                         "expected a coefficient of magnitude at most 1000, got " + message_number(c.distortion->k[i]));
  }
  if (c.pose) check_rigid_pose(*c.pose, file, member_path(path, "pose"));
  if (c.intrinsics && c.pose) {
    const Projection expected = compose_projection(*c.intrinsics, *c.pose);
    const double difference = (c.projection - expected).norm();
    if (!(difference <= kProjectionAgreement * expected.norm()))
      throw InputError(file, member_path(path, "projection"),
                       "expected K [R | t] of the camera's intrinsics and pose (to 1e-6 relative), differs by " +
                           message_number(difference / expected.norm()) + " relative");
  }
}

void check_camera_list(const std::vector<Camera>& cameras, const std::string& file) {
  std::map<std::string, size_t> seen;
  for (size_t i = 0; i < cameras.size(); ++i) {
    const Camera& c = cameras[i];
    const std::string path = element_path("cameras", i);
    if (c.name.empty()) throw InputError(file, member_path(path, "name"), "expected a non-empty camera name");
    if (auto [it, inserted] = seen.emplace(c.name, i); !inserted)
      throw InputError(
          file, member_path(path, "name"),
          "expected unique camera names, \"" + c.name + "\" is also cameras[" + std::to_string(it->second) + "]");
    // Renders and footage are allocated at the camera's size: no sensor is 65,536 pixels a side.
    if (c.width <= 0 || c.width > kMaxImageSide)
      throw InputError(file, member_path(path, "width"),
                       "expected a width > 0 pixels, at most 65536, got " + std::to_string(c.width));
    if (c.height <= 0 || c.height > kMaxImageSide)
      throw InputError(file, member_path(path, "height"),
                       "expected a height > 0 pixels, at most 65536, got " + std::to_string(c.height));
    check_projection(c.projection, file, member_path(path, "projection"));
    check_lens(c, file, path);
  }
}

std::string known_cameras(const Capture& capture) {
  std::string s;
  for (const Camera& c : capture.cameras) s += (s.empty() ? "" : ", ") + c.name;
  return s.empty() ? "(none)" : s;
}

void check_known_camera(const Capture& capture, const std::string& camera, const std::string& file,
                        const std::string& path) {
  if (capture.find_camera(camera) < 0)
    throw InputError(
        file, path,
        "expected one of the capture's cameras (" + known_cameras(capture) + "), unknown camera \"" + camera + "\"");
}

void check_pixel(const Eigen::Vector2d& p, const Camera& camera, const std::string& file, const std::string& path) {
  if (!p.allFinite()) throw InputError(file, path, "expected a finite pixel position [u, v]");
  const double reach = kPixelReach * std::max(camera.width, camera.height);
  if (std::abs(p.x() - 0.5 * camera.width) > reach || std::abs(p.y() - 0.5 * camera.height) > reach)
    throw InputError(file, path,
                     "expected a pixel position within " + message_number(kPixelReach) + " image sizes of camera " +
                         camera.name + "'s " + std::to_string(camera.width) + "x" + std::to_string(camera.height) +
                         " image, got [" + message_number(p.x()) + ", " + message_number(p.y()) + "]");
}

void check_curve(const Capture& capture, const CurveTrack& curve, const std::string& file, const std::string& path) {
  check_known_camera(capture, curve.camera, file, member_path(path, "camera"));
  if (std::none_of(kContourNames.begin(), kContourNames.end(), [&](const char* c) { return curve.contour == c; })) {
    std::string names;
    for (const char* c : kContourNames) names += (names.empty() ? "" : ", ") + std::string(c);
    throw InputError(file, member_path(path, "contour"),
                     "expected one of " + names + ", unknown contour \"" + curve.contour + "\"");
  }
  const auto [s0, s1] = curve.span;
  if (!std::isfinite(s0) || !std::isfinite(s1) || s0 < 0.0 || s1 > 1.0 || !(s0 < s1))
    throw InputError(file, member_path(path, "span"),
                     "expected a span [s0, s1] with 0 <= s0 < s1 <= 1, got [" + message_number(s0) + ", " + message_number(s1) + "]");
  if (curve.points.size() < 2)
    throw InputError(file, member_path(path, "points"),
                     "expected at least 2 points, got " + std::to_string(curve.points.size()));
  const Camera& camera = capture.cameras[static_cast<size_t>(capture.find_camera(curve.camera))];
  for (size_t k = 0; k < curve.points.size(); ++k)
    check_pixel(curve.points[k], camera, file, element_path(member_path(path, "points"), k));
}

// ---- Writing ----

nlohmann::ordered_json camera_json(const Camera& c) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  j["name"] = c.name;
  j["width"] = c.width;
  j["height"] = c.height;
  if (c.intrinsics)
    j["intrinsics"] = {{"fx", c.intrinsics->fx}, {"fy", c.intrinsics->fy}, {"cx", c.intrinsics->cx}, {"cy", c.intrinsics->cy}};
  if (c.distortion) {
    nlohmann::ordered_json d = nlohmann::ordered_json::object();
    d["model"] = "brown_conrady";
    d["k"] = c.distortion->k;
    j["distortion"] = d;
  }
  if (c.pose) j["pose"] = matrix34_json(*c.pose);
  j["projection"] = matrix34_json(c.projection);
  return j;
}

nlohmann::ordered_json cameras_json(const std::vector<Camera>& cameras) {
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  for (const Camera& c : cameras) j.push_back(camera_json(c));
  return j;
}

constexpr const char* kWrittenValue = "(value being written)";

}  // namespace

void validate_capture_header(const Capture& capture, const std::string& file) {
  if (!std::isfinite(capture.fps) || capture.fps <= 0.0)
    throw InputError(file, "fps", "expected frames per second > 0, got " + message_number(capture.fps));
  if (capture.frame_count <= 0)
    throw InputError(file, "frame_count", "expected a frame count > 0, got " + std::to_string(capture.frame_count));
  check_camera_list(capture.cameras, file);
}

void validate_capture_frame(const Capture& capture, const CaptureFrame& frame, size_t f, const CaptureFrame* previous,
                            const std::string& file) {
  const std::int64_t first = capture.first_frame;
  const std::int64_t last = first + capture.frame_count - 1;
  const std::string path = frame_path(f);
  if (frame.frame < first || frame.frame > last)
    throw InputError(file, member_path(path, "frame"),
                     "expected a frame number in [first_frame, first_frame + frame_count - 1] = [" +
                         std::to_string(first) + ", " + std::to_string(last) + "], got " + std::to_string(frame.frame));
  if (previous && frame.frame <= previous->frame)
    throw InputError(file, member_path(path, "frame"),
                     "expected frames in strictly increasing order: frame " + std::to_string(frame.frame) +
                         (frame.frame == previous->frame ? " repeats" : " comes after") + " frame " +
                         std::to_string(previous->frame));
  const std::string markers_path = member_path(path, "markers");
  for (const auto& [camera, markers] : frame.markers) {
    const std::string camera_path = member_path(markers_path, camera);
    check_known_camera(capture, camera, file, camera_path);
    const Camera& cam = capture.cameras[static_cast<size_t>(capture.find_camera(camera))];
    for (const auto& [name, pixel] : markers) {
      if (name.empty()) throw InputError(file, camera_path, "expected non-empty marker names");
      check_pixel(pixel, cam, file, member_path(camera_path, name));
    }
  }
  for (const auto& [name, position] : frame.bundles) {
    if (name.empty()) throw InputError(file, member_path(path, "bundles"), "expected non-empty marker names");
    if (!position.allFinite() || position.cwiseAbs().maxCoeff() > kMaxMagnitude)
      throw InputError(file, member_path(member_path(path, "bundles"), name),
                       "expected a finite rig-space point [x, y, z] with coordinates of magnitude at most 1e100");
  }
  for (size_t c = 0; c < frame.curves.size(); ++c) check_curve(capture, frame.curves[c], file, curve_path(f, c));
}

void validate_capture(const Capture& capture, const std::string& file) {
  validate_capture_header(capture, file);
  if (capture.frames.size() > static_cast<size_t>(capture.frame_count))
    throw InputError(file, "frame_count",
                     "expected at least the " + std::to_string(capture.frames.size()) + " frames listed, got " +
                         std::to_string(capture.frame_count));
  for (size_t f = 0; f < capture.frames.size(); ++f)
    validate_capture_frame(capture, capture.frames[f], f, f > 0 ? &capture.frames[f - 1] : nullptr, file);
}

Capture parse_capture(const std::string& json_text, const std::string& path_for_errors) {
  const nlohmann::json doc = json::parse_json(json_text, path_for_errors);
  const JsonField root(doc, path_for_errors, "");
  Capture capture = parse_capture_header(root);
  const JsonField frames = root.required("frames");
  capture.frames.reserve(frames.array_size());
  for (size_t f = 0; f < frames.array_size(); ++f) capture.frames.push_back(parse_capture_frame(frames.element(f)));
  validate_capture(capture, path_for_errors);
  return capture;
}

Capture read_capture(const std::string& path) {
  return parse_capture(read_file(path), path);
}

void validate_capture_frame_against_rig(const CaptureFrame& frame, size_t f, const RigDescription& desc,
                                        const std::string& file) {
  std::set<std::string> markers;
  for (const MarkerPoint& m : desc.markers) markers.insert(m.name);
  const auto check_marker = [&](const std::string& name, const std::string& path) {
    if (!markers.count(name))
      throw InputError(file, path,
                       "expected a marker of the rig description (" + std::to_string(markers.size()) +
                           " markers), unknown marker \"" + name + "\"");
  };
  for (const auto& [camera, on_camera] : frame.markers)
    for (const auto& [name, pixel] : on_camera)
      check_marker(name, member_path(member_path(member_path(frame_path(f), "markers"), camera), name));
  for (const auto& [name, position] : frame.bundles) {
    const std::string path = member_path(member_path(frame_path(f), "bundles"), name);
    check_marker(name, path);
    // A helmet camera films a face within a metre; a bundle 10 m from the rig's origin is a unit mistake.
    if (position.norm() * desc.unit_m > kMaxBundleReachM)
      throw InputError(file, path,
                       "expected a rig-space point within " + message_number(kMaxBundleReachM) + " m of the rig's origin (" +
                           message_number(kMaxBundleReachM / desc.unit_m) + " rig units at unit_m " +
                           message_number(desc.unit_m) + "), got one " + message_number(position.norm() * desc.unit_m) +
                           " m away");
  }
  for (size_t c = 0; c < frame.curves.size(); ++c) {
    const std::string& contour = frame.curves[c].contour;
    if (!desc.contours.count(contour))
      throw InputError(file, member_path(curve_path(f, c), "contour"),
                       "expected a contour the rig description has, unknown contour \"" + contour + "\" in this rig");
  }
}

void validate_capture_against_rig(const Capture& capture, const RigDescription& desc, const std::string& file) {
  for (size_t f = 0; f < capture.frames.size(); ++f) validate_capture_frame_against_rig(capture.frames[f], f, desc, file);
}

std::string format_capture(const Capture& capture) {
  validate_capture(capture, kWrittenValue);
  nlohmann::ordered_json doc = json::document_header(kCaptureFormat, kVersion);
  doc["fps"] = capture.fps;
  doc["first_frame"] = capture.first_frame;
  doc["frame_count"] = capture.frame_count;
  doc["cameras"] = cameras_json(capture.cameras);
  nlohmann::ordered_json frames = nlohmann::ordered_json::array();
  for (const CaptureFrame& frame : capture.frames) {
    nlohmann::ordered_json jf = nlohmann::ordered_json::object();
    jf["frame"] = frame.frame;
    nlohmann::ordered_json markers = nlohmann::ordered_json::object();
    for (const auto& [camera, on_camera] : frame.markers) {
      nlohmann::ordered_json jc = nlohmann::ordered_json::object();
      for (const auto& [name, p] : on_camera) jc[name] = {p.x(), p.y()};
      markers[camera] = jc;
    }
    jf["markers"] = markers;
    nlohmann::ordered_json bundles = nlohmann::ordered_json::object();
    for (const auto& [name, p] : frame.bundles) bundles[name] = {p.x(), p.y(), p.z()};
    jf["bundles"] = bundles;
    nlohmann::ordered_json curves = nlohmann::ordered_json::array();
    for (const CurveTrack& curve : frame.curves) {
      nlohmann::ordered_json jc = nlohmann::ordered_json::object();
      jc["camera"] = curve.camera;
      jc["contour"] = curve.contour;
      jc["span"] = curve.span;
      nlohmann::ordered_json points = nlohmann::ordered_json::array();
      for (const Eigen::Vector2d& p : curve.points) points.push_back({p.x(), p.y()});
      jc["points"] = points;
      curves.push_back(jc);
    }
    jf["curves"] = curves;
    frames.push_back(jf);
  }
  doc["frames"] = frames;
  return json::format_json(doc);
}

void write_capture(const Capture& capture, const std::string& path) {
  write_file_atomically(path, format_for_file(path, [&] { return format_capture(capture); }));
}

void validate_cameras(const std::vector<Camera>& cameras, const std::string& file) {
  if (cameras.empty()) throw InputError(file, "cameras", "expected at least 1 camera");
  check_camera_list(cameras, file);
}

CamerasFile parse_cameras_file(const std::string& json_text, const std::string& path_for_errors) {
  const nlohmann::json doc = json::parse_json(json_text, path_for_errors);
  const JsonField root(doc, path_for_errors, "");
  json::check_header(root, kCamerasFormat, kVersion);
  CamerasFile file;
  file.cameras = parse_camera_list(root);
  if (const auto unit = root.optional("unit_m")) {
    file.unit_m = unit->as_double();
    if (!(file.unit_m > 0.0 && file.unit_m <= 1e6)) unit->fail("expected metres per unit > 0, at most 1e6");
  }
  if (const auto space = root.optional("space")) file.space = space->as_nonempty_string();
  validate_cameras(file.cameras, path_for_errors);
  return file;
}

CamerasFile read_cameras_file(const std::string& path) {
  return parse_cameras_file(read_file(path), path);
}

std::string format_cameras_file(const CamerasFile& file) {
  validate_cameras(file.cameras, kWrittenValue);
  if (file.unit_m != 0.0 && !(file.unit_m > 0.0 && std::isfinite(file.unit_m)))
    throw InputError(kWrittenValue, "unit_m", "expected metres per unit > 0, got " + message_number(file.unit_m));
  nlohmann::ordered_json doc = json::document_header(kCamerasFormat, kVersion);
  if (file.unit_m != 0.0) doc["unit_m"] = file.unit_m;
  if (!file.space.empty()) doc["space"] = file.space;
  doc["cameras"] = cameras_json(file.cameras);
  return json::format_json(doc);
}

void write_cameras_file(const CamerasFile& file, const std::string& path) {
  write_file_atomically(path, format_for_file(path, [&] { return format_cameras_file(file); }));
}

std::vector<Camera> parse_cameras(const std::string& json_text, const std::string& path_for_errors) {
  return parse_cameras_file(json_text, path_for_errors).cameras;
}

std::vector<Camera> read_cameras(const std::string& path) {
  return read_cameras_file(path).cameras;
}

std::string format_cameras(const std::vector<Camera>& cameras) {
  return format_cameras_file(CamerasFile{cameras, 0.0, ""});
}

void write_cameras(const std::vector<Camera>& cameras, const std::string& path) {
  write_cameras_file(CamerasFile{cameras, 0.0, ""}, path);
}

}  // namespace oris::importer
