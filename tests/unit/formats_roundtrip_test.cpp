// Every interchange format (spec/formats.md) written and read back: values compare exactly, doubles
// bit for bit.
#include <gtest/gtest.h>

#include "temp_dir.h"
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>

#include "oris/importer/core/atomic_file.h"
#include "oris/importer/formats/capture_io.h"
#include "oris/importer/core/input_error.h"
#include "oris/importer/formats/overrides_io.h"
#include "oris/importer/formats/point_cache_io.h"
#include "oris/importer/formats/rig_description_io.h"
#include "oris/importer/formats/weights_csv_io.h"

using namespace oris::importer;

namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const char* name) { return oris::test::fresh_temp_dir(std::string("formats_") + name); }

size_t file_count(const fs::path& d) {
  return static_cast<size_t>(std::distance(fs::directory_iterator(d), fs::directory_iterator()));
}

// "m<i>" (built by appending: GCC 12 warns falsely about "m" + std::to_string(i)).
std::string marker_name(int i) {
  std::string s = "m";
  s += std::to_string(i);
  return s;
}

std::uint64_t bits(double v) {
  return std::bit_cast<std::uint64_t>(v);
}

// Doubles that a printer with too few digits would not bring back (all within a camera's reach, as
// the capture reader checks pixel positions).
double tricky(std::mt19937& rng) {
  static const double special[] = {1.0 / 3.0, 0.1, -0.0, 1e-300, 5e-324, 12345.678901234567, std::nextafter(1.0, 2.0),
                                   -2.0 / 7.0};
  std::uniform_int_distribution<int> pick(0, 15);
  const int k = pick(rng);
  if (k < 8) return special[k];
  return std::uniform_real_distribution<double>(-1000.0, 1000.0)(rng);
}

#define EXPECT_SAME_DOUBLE(a, b) EXPECT_EQ(bits(a), bits(b)) << (a) << " vs " << (b)

void expect_same_vector(const Eigen::Ref<const Eigen::VectorXd>& a, const Eigen::Ref<const Eigen::VectorXd>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (Eigen::Index i = 0; i < a.size(); ++i) EXPECT_SAME_DOUBLE(a[i], b[i]);
}

// ---- Rig description ----

oris::importer::RigDescription make_description() {
  std::mt19937 rng(7);
  oris::importer::RigDescription d;
  d.mesh = "meshes/actor face.glb";
  d.mesh_name = "face";
  d.unit_m = 0.01;
  d.default_bounds = {-1.0, 1.0};
  d.shape_bounds["jawOpen"] = {0.0, 1.0};
  d.shape_bounds["mouthSmile_L"] = {-0.25, 1.0 / 3.0};
  for (int i = 0; i < 20; ++i) {
    oris::importer::MarkerPoint m;
    m.name = marker_name(100 + i);
    m.vertices = {3 * i, 3 * i + 1, 3 * i + 2};
    const double a = std::uniform_real_distribution<double>(0.0, 0.5)(rng);
    const double b = std::uniform_real_distribution<double>(0.0, 0.5)(rng);
    m.weights = {a, b, 1.0 - a - b};
    d.markers.push_back(m);
  }
  d.eyes["L"] = {Eigen::Vector3d(3.1, 2.0, 9.5), 0.8};
  d.eyes["R"] = {Eigen::Vector3d(-3.1, 2.0, tricky(rng)), 1.0 / 3.0};
  for (const char* name : oris::importer::kContourNames) {
    oris::importer::Contour c;
    for (int k = 0; k < 3; ++k) {
      oris::importer::ContourCandidate cand;
      for (int v = 0; v < 5 + k; ++v) cand.vertices.push_back(1000 * k + 7 * v);
      cand.middle = k == 1 ? -1 : 2;
      c.candidates.push_back(cand);
    }
    const std::string n = name;
    if (n.rfind("lid_", 0) == 0) c.eye = n.substr(n.size() - 1);
    d.contours[n] = c;
  }
  std::vector<int> corrective;
  for (int v = 0; v < 500; ++v) corrective.push_back(2 * v);
  d.corrective_vertices = corrective;
  d.fixed_vertices = {9000, 9001, 9005};
  d.regions["face"] = {0, 1, 2, 3};
  d.regions["mouth"] = {1, 2};
  d.regions["eyes"] = {};
  return d;
}

void expect_same_description(const oris::importer::RigDescription& a, const oris::importer::RigDescription& b) {
  EXPECT_EQ(a.mesh, b.mesh);
  EXPECT_EQ(a.mesh_name, b.mesh_name);
  EXPECT_SAME_DOUBLE(a.unit_m, b.unit_m);
  EXPECT_SAME_DOUBLE(a.default_bounds.first, b.default_bounds.first);
  EXPECT_SAME_DOUBLE(a.default_bounds.second, b.default_bounds.second);
  ASSERT_EQ(a.shape_bounds.size(), b.shape_bounds.size());
  for (const auto& [name, bound] : a.shape_bounds) {
    ASSERT_TRUE(b.shape_bounds.count(name)) << name;
    EXPECT_SAME_DOUBLE(bound.first, b.shape_bounds.at(name).first);
    EXPECT_SAME_DOUBLE(bound.second, b.shape_bounds.at(name).second);
  }
  ASSERT_EQ(a.markers.size(), b.markers.size());
  for (size_t i = 0; i < a.markers.size(); ++i) {
    EXPECT_EQ(a.markers[i].name, b.markers[i].name);
    EXPECT_EQ(a.markers[i].vertices, b.markers[i].vertices);
    for (size_t k = 0; k < 3; ++k) EXPECT_SAME_DOUBLE(a.markers[i].weights[k], b.markers[i].weights[k]);
  }
  ASSERT_EQ(a.contours.size(), b.contours.size());
  for (const auto& [name, contour] : a.contours) {
    ASSERT_TRUE(b.contours.count(name)) << name;
    const oris::importer::Contour& other = b.contours.at(name);
    EXPECT_EQ(contour.eye, other.eye);
    ASSERT_EQ(contour.candidates.size(), other.candidates.size());
    for (size_t c = 0; c < contour.candidates.size(); ++c) {
      EXPECT_EQ(contour.candidates[c].vertices, other.candidates[c].vertices);
      EXPECT_EQ(contour.candidates[c].middle, other.candidates[c].middle);
    }
  }
  ASSERT_EQ(a.eyes.size(), b.eyes.size());
  for (const auto& [name, cornea] : a.eyes) {
    ASSERT_TRUE(b.eyes.count(name));
    expect_same_vector(cornea.center, b.eyes.at(name).center);
    EXPECT_SAME_DOUBLE(cornea.radius, b.eyes.at(name).radius);
  }
  EXPECT_EQ(a.corrective_vertices, b.corrective_vertices);
  EXPECT_EQ(a.fixed_vertices, b.fixed_vertices);
  EXPECT_EQ(a.regions, b.regions);
}

TEST(FormatsRoundTrip, RigDescription) {
  const fs::path d = fresh_dir("rig");
  const oris::importer::RigDescription desc = make_description();
  const std::string path = (d / "actor.rig.json").string();
  oris::importer::write_rig_description(desc, path);
  EXPECT_EQ(file_count(d), 1u);  // no temporary left behind
  expect_same_description(desc, oris::importer::read_rig_description(path));

  // Absent optional fields take the formats' defaults.
  oris::importer::RigDescription minimal;
  minimal.mesh = "a.glb";
  minimal.unit_m = 1.0;
  const oris::importer::RigDescription back = oris::importer::parse_rig_description(oris::importer::format_rig_description(minimal), "min.rig.json");
  EXPECT_FALSE(back.corrective_vertices.has_value());
  EXPECT_EQ(back.default_bounds, std::make_pair(-1.0, 1.0));
  expect_same_description(minimal, back);
  fs::remove_all(d);
}

TEST(FormatsRoundTrip, RigDescriptionTextIsReadable) {
  const std::string text = oris::importer::format_rig_description(make_description());
  // The header first, one field per line, long index lists wrapped rather than one number per line.
  EXPECT_EQ(text.rfind("{\n  \"format\": \"oris.rig\",\n  \"version\": 1,\n", 0), 0u) << text.substr(0, 80);
  size_t longest = 0, lines = 0;
  for (size_t start = 0; start < text.size(); ++lines) {
    const size_t end = text.find('\n', start);
    longest = std::max(longest, end - start);
    start = end + 1;
  }
  EXPECT_LE(longest, 110u);
  EXPECT_LT(lines, 250u);  // 500 corrective vertices plus ~20 markers and 18 candidates
}

// ---- Capture and cameras ----

oris::importer::Camera make_camera(const std::string& name, std::mt19937& rng) {
  oris::importer::Camera c;
  c.name = name;
  c.width = 1920;
  c.height = 1080;
  c.projection << 1500.0, 0.0, 960.0, tricky(rng), 0.0, 1500.0, 540.0, tricky(rng), 0.0, 0.0, 1.0, 20.0;
  return c;
}

oris::importer::Capture make_capture() {
  std::mt19937 rng(11);
  oris::importer::Capture cap;
  cap.fps = 29.97;
  cap.first_frame = 1001;
  cap.frame_count = 12;
  cap.cameras = {make_camera("hmc_left", rng), make_camera("hmc_right", rng)};
  const int frames[] = {1001, 1002, 1005, 1011};  // not contiguous
  for (int f : frames) {
    oris::importer::CaptureFrame frame;
    frame.frame = f;
    if (f == 1005) {  // nothing tracked: legal
      cap.frames.push_back(frame);
      continue;
    }
    for (int m = 0; m < 6; ++m) {
      frame.markers["hmc_left"][marker_name(m)] = {tricky(rng), tricky(rng)};
      if (m % 2) frame.markers["hmc_right"][marker_name(m)] = {tricky(rng), tricky(rng)};
    }
    frame.bundles["m3"] = {tricky(rng), tricky(rng), tricky(rng)};
    oris::importer::CurveTrack curve;
    curve.camera = "hmc_left";
    curve.contour = "lip_upper";
    curve.span = {0.0, 0.5};
    for (int k = 0; k < 9; ++k) curve.points.push_back({tricky(rng), tricky(rng)});
    frame.curves.push_back(curve);
    curve.camera = "hmc_right";
    curve.contour = "lid_lower_R";
    curve.span = {1.0 / 3.0, 1.0};
    frame.curves.push_back(curve);
    cap.frames.push_back(frame);
  }
  return cap;
}

void expect_same_cameras(const std::vector<oris::importer::Camera>& a, const std::vector<oris::importer::Camera>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].name, b[i].name);
    EXPECT_EQ(a[i].width, b[i].width);
    EXPECT_EQ(a[i].height, b[i].height);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) EXPECT_SAME_DOUBLE(a[i].projection(r, c), b[i].projection(r, c));
  }
}

void expect_same_capture(const oris::importer::Capture& a, const oris::importer::Capture& b) {
  EXPECT_SAME_DOUBLE(a.fps, b.fps);
  EXPECT_EQ(a.first_frame, b.first_frame);
  EXPECT_EQ(a.frame_count, b.frame_count);
  expect_same_cameras(a.cameras, b.cameras);
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (size_t f = 0; f < a.frames.size(); ++f) {
    const oris::importer::CaptureFrame &fa = a.frames[f], &fb = b.frames[f];
    EXPECT_EQ(fa.frame, fb.frame);
    ASSERT_EQ(fa.markers.size(), fb.markers.size());
    for (const auto& [camera, markers] : fa.markers) {
      ASSERT_TRUE(fb.markers.count(camera));
      ASSERT_EQ(markers.size(), fb.markers.at(camera).size());
      for (const auto& [name, p] : markers) {
        ASSERT_TRUE(fb.markers.at(camera).count(name));
        expect_same_vector(p, fb.markers.at(camera).at(name));
      }
    }
    ASSERT_EQ(fa.bundles.size(), fb.bundles.size());
    for (const auto& [name, p] : fa.bundles) {
      ASSERT_TRUE(fb.bundles.count(name));
      expect_same_vector(p, fb.bundles.at(name));
    }
    ASSERT_EQ(fa.curves.size(), fb.curves.size());
    for (size_t c = 0; c < fa.curves.size(); ++c) {
      EXPECT_EQ(fa.curves[c].camera, fb.curves[c].camera);
      EXPECT_EQ(fa.curves[c].contour, fb.curves[c].contour);
      EXPECT_SAME_DOUBLE(fa.curves[c].span[0], fb.curves[c].span[0]);
      EXPECT_SAME_DOUBLE(fa.curves[c].span[1], fb.curves[c].span[1]);
      ASSERT_EQ(fa.curves[c].points.size(), fb.curves[c].points.size());
      for (size_t k = 0; k < fa.curves[c].points.size(); ++k)
        expect_same_vector(fa.curves[c].points[k], fb.curves[c].points[k]);
    }
  }
}

TEST(FormatsRoundTrip, Capture) {
  const fs::path d = fresh_dir("capture");
  const oris::importer::Capture cap = make_capture();
  const std::string path = (d / "shot.capture.json").string();
  oris::importer::write_capture(cap, path);
  EXPECT_EQ(file_count(d), 1u);
  expect_same_capture(cap, oris::importer::read_capture(path));
  fs::remove_all(d);
}

TEST(FormatsRoundTrip, Cameras) {
  const fs::path d = fresh_dir("cameras");
  const std::vector<oris::importer::Camera> cameras = make_capture().cameras;
  const std::string path = (d / "helmet.cameras.json").string();
  oris::importer::write_cameras(cameras, path);
  expect_same_cameras(cameras, oris::importer::read_cameras(path));
  fs::remove_all(d);
}

TEST(FormatsRoundTrip, CaptureFromSpecExample) {
  // The example of spec/formats.md, hand-written: unknown extra fields are ignored.
  const std::string text = R"({
    "format": "oris.capture", "version": 1, "tracker": "some tool 3.2",
    "fps": 30.0, "first_frame": 1001, "frame_count": 335,
    "cameras": [ {"name": "hmc_left", "width": 1920, "height": 1080,
                  "projection": [[1500, 0, 960, 0], [0, 1500, 540, 0], [0, 0, 1, 20]]},
                 {"name": "hmc_right", "width": 1920, "height": 1080,
                  "projection": [[1500, 0, 960, 0], [0, 1500, 540, 0], [0, 0, 1, 20]]} ],
    "frames": [
      { "frame": 1001,
        "markers": { "hmc_left": {"m000": [812.4, 455.1]}, "hmc_right": { } },
        "bundles": { "m017": [1.23, -4.5, 10.2] },
        "curves": [ {"camera": "hmc_left", "contour": "lip_upper", "span": [0.0, 0.5],
                     "points": [[900.5, 610.2], [904.1, 611.0]]} ] },
      { "frame": 1003 }
    ]
  })";
  const oris::importer::Capture cap = oris::importer::parse_capture(text, "spec.capture.json");
  ASSERT_EQ(cap.cameras.size(), 2u);
  EXPECT_EQ(cap.cameras[0].projection(2, 3), 20.0);
  EXPECT_EQ(cap.cameras[0].projection(0, 2), 960.0);
  ASSERT_EQ(cap.frames.size(), 2u);
  EXPECT_EQ(cap.frames[0].markers.at("hmc_left").at("m000"), Eigen::Vector2d(812.4, 455.1));
  EXPECT_TRUE(cap.frames[0].markers.at("hmc_right").empty());
  EXPECT_EQ(cap.frames[0].bundles.at("m017"), Eigen::Vector3d(1.23, -4.5, 10.2));
  EXPECT_EQ(cap.frames[0].curves[0].points[1], Eigen::Vector2d(904.1, 611.0));
  EXPECT_EQ(cap.frames[1].frame, 1003);
  EXPECT_TRUE(cap.frames[1].markers.empty() && cap.frames[1].curves.empty());
}

// ---- PC2 ----

oris::importer::PointCache make_cache(int points, int samples) {
  std::mt19937 rng(5);
  oris::importer::PointCache c;
  c.point_count = points;
  c.sample_count = samples;
  c.start_frame = 1001.0f;
  c.sample_rate = 1.0f;
  c.positions.resize(static_cast<size_t>(points) * samples * 3);
  for (float& v : c.positions) v = std::uniform_real_distribution<float>(-0.2f, 0.2f)(rng);
  c.positions[1] = -0.0f;
  c.positions[2] = std::numeric_limits<float>::denorm_min();
  return c;
}

std::int32_t i32_at(const std::string& bytes, size_t offset) {
  const auto* b = reinterpret_cast<const unsigned char*>(bytes.data() + offset);
  return static_cast<std::int32_t>(std::uint32_t(b[0]) | std::uint32_t(b[1]) << 8 | std::uint32_t(b[2]) << 16 |
                                   std::uint32_t(b[3]) << 24);
}

float f32_at(const std::string& bytes, size_t offset) {
  return std::bit_cast<float>(i32_at(bytes, offset));
}

TEST(FormatsRoundTripPc2, WritesTheDocumentedLayoutAndReadsBack) {
  const fs::path d = fresh_dir("pc2");
  const oris::importer::PointCache cache = make_cache(7, 4);
  const std::string path = (d / "truth.pc2").string();
  oris::importer::write_point_cache(cache, path);
  EXPECT_EQ(file_count(d), 1u);

  // The layout of formats.md, decoded here independently of the reader.
  const std::string bytes = oris::importer::read_file(path);
  ASSERT_EQ(bytes.size(), 32u + 4u * 7u * 3u * 4u);
  EXPECT_EQ(std::memcmp(bytes.data(), "POINTCACHE2\0", 12), 0);
  EXPECT_EQ(i32_at(bytes, 12), 1);  // version
  EXPECT_EQ(i32_at(bytes, 16), 7);  // point_count
  EXPECT_EQ(f32_at(bytes, 20), 1001.0f);
  EXPECT_EQ(f32_at(bytes, 24), 1.0f);
  EXPECT_EQ(i32_at(bytes, 28), 4);  // sample_count
  // Sample 2, point 5, z.
  EXPECT_EQ(std::bit_cast<std::uint32_t>(f32_at(bytes, 32 + ((2 * 7 + 5) * 3 + 2) * 4)),
            std::bit_cast<std::uint32_t>(cache.positions[(2 * 7 + 5) * 3 + 2]));

  const oris::importer::PointCache back = oris::importer::read_point_cache(path);
  EXPECT_EQ(back.point_count, 7);
  EXPECT_EQ(back.sample_count, 4);
  EXPECT_EQ(back.start_frame, 1001.0f);
  EXPECT_EQ(back.sample_rate, 1.0f);
  ASSERT_EQ(back.positions.size(), cache.positions.size());
  EXPECT_EQ(std::memcmp(back.positions.data(), cache.positions.data(), cache.positions.size() * sizeof(float)), 0);
  EXPECT_EQ(back.sample(3)[0], cache.positions[3 * 7 * 3]);
  fs::remove_all(d);
}

TEST(FormatsRoundTripPc2, StreamingWriterMatchesWholeWriter) {
  const fs::path d = fresh_dir("pc2stream");
  const oris::importer::PointCache cache = make_cache(5, 6);
  const std::string whole = (d / "whole.pc2").string(), streamed = (d / "streamed.pc2").string();
  oris::importer::write_point_cache(cache, whole);
  {
    oris::importer::Pc2Writer writer(streamed, 5, 6, 1001.0f);
    for (int s = 0; s < 6; ++s) {
      writer.add_sample(cache.sample(s));
      EXPECT_FALSE(fs::exists(streamed));  // nothing at the destination before commit
    }
    writer.commit();
  }
  EXPECT_EQ(oris::importer::read_file(streamed), oris::importer::read_file(whole));
  EXPECT_EQ(file_count(d), 2u);
  fs::remove_all(d);
}

TEST(FormatsRoundTripPc2, StreamingWriterScalesRigUnitsToMetres) {
  const fs::path d = fresh_dir("pc2units");
  const std::string path = (d / "cm.pc2").string();
  oris::importer::Vertices v(2, 3);
  v << 1.0, 2.0, 3.0, -50.0, 0.5, 100.0;  // centimetres
  oris::importer::Pc2Writer writer(path, 2, 1, 0.0f);
  writer.add_sample(v, 0.01);
  writer.commit();
  const oris::importer::PointCache back = oris::importer::read_point_cache(path);
  const float expected[] = {0.01f, 0.02f, 0.03f, -0.5f, 0.005f, 1.0f};
  for (int k = 0; k < 6; ++k) EXPECT_FLOAT_EQ(back.positions[static_cast<size_t>(k)], expected[k]);
  fs::remove_all(d);
}

TEST(FormatsRoundTripPc2, UnfinishedStreamLeavesNothing) {
  const fs::path d = fresh_dir("pc2abort");
  {
    oris::importer::Pc2Writer writer((d / "partial.pc2").string(), 3, 10, 0.0f);
    const float xyz[9] = {};
    writer.add_sample(xyz);
    EXPECT_THROW(writer.commit(), oris::importer::InputError);  // 1 of 10 samples
  }
  EXPECT_TRUE(fs::is_empty(d));
  fs::remove_all(d);
}

// ---- Weights CSV ----

TEST(FormatsRoundTripCsv, WeightsTable) {
  const fs::path d = fresh_dir("csv");
  std::mt19937 rng(3);
  oris::importer::WeightsTable t;
  t.names = {"jawOpen", "eyeBlink_L", "eyeBlink_R", "mouthSmile_L"};
  t.frames = {-3, 0, 1, 2, 10, 1001};
  t.values.resize(6, 4);
  for (Eigen::Index r = 0; r < 6; ++r)
    for (Eigen::Index c = 0; c < 4; ++c) t.values(r, c) = tricky(rng);
  const std::string path = (d / "weights.csv").string();
  oris::importer::write_weights_csv(t, path);
  EXPECT_EQ(file_count(d), 1u);
  const std::string text = oris::importer::read_file(path);
  EXPECT_EQ(text.rfind("frame,jawOpen,eyeBlink_L,eyeBlink_R,mouthSmile_L\n-3,", 0), 0u) << text.substr(0, 80);

  const oris::importer::WeightsTable back = oris::importer::read_weights_csv(path);
  EXPECT_EQ(back.names, t.names);
  EXPECT_EQ(back.frames, t.frames);
  ASSERT_EQ(back.values.rows(), 6);
  ASSERT_EQ(back.values.cols(), 4);
  for (Eigen::Index r = 0; r < 6; ++r)
    for (Eigen::Index c = 0; c < 4; ++c) EXPECT_SAME_DOUBLE(t.values(r, c), back.values(r, c));
  fs::remove_all(d);
}

TEST(FormatsRoundTripCsv, ReadsCrlfBomAndSpaces) {
  const oris::importer::WeightsTable t = oris::importer::parse_weights_csv(
      "\xEF\xBB\xBF"
      "frame, a ,b\r\n0, 0.5 ,1\r\n\r\n2,+0.25,-1e-3\r\n",
      "x.csv");
  EXPECT_EQ(t.names, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(t.frames, (std::vector<int>{0, 2}));
  EXPECT_EQ(t.values(0, 0), 0.5);
  EXPECT_EQ(t.values(1, 0), 0.25);
  EXPECT_EQ(t.values(1, 1), -0.001);
}

// ---- Overrides ----

TEST(FormatsRoundTrip, Overrides) {
  const fs::path d = fresh_dir("overrides");
  oris::Overrides o;
  o.corrective_amount = 0.75;
  oris::OverrideLayer blink{"extra blink", "actor", {}};
  blink.overrides.push_back(
      {"eyeBlink_L", oris::OverrideMode::kReplace, 1.0, 1.0, std::array<int, 2>{1040, 1046}, {2, 2}});
  blink.overrides.push_back({"jawOpen", oris::OverrideMode::kMultiply, 0.8, 1.0 / 3.0, std::nullopt, {0, 0}});
  blink.overrides.push_back({"mouthSmile_R", oris::OverrideMode::kMute, 0.0, 1.0, std::nullopt, {0, 5}});
  oris::OverrideLayer all{"", "", {}};
  all.overrides.push_back({"browInnerUp", oris::OverrideMode::kAdd, -0.125, 0.5, std::array<int, 2>{1, 1}, {0, 0}});
  o.layers = {blink, all};
  const std::string path = (d / "shot.overrides.json").string();
  oris::importer::write_overrides(o, path);
  const oris::Overrides back = oris::importer::read_overrides(path);
  EXPECT_SAME_DOUBLE(back.corrective_amount, o.corrective_amount);
  ASSERT_EQ(back.layers.size(), 2u);
  for (size_t l = 0; l < 2; ++l) {
    EXPECT_EQ(back.layers[l].name, o.layers[l].name);
    EXPECT_EQ(back.layers[l].node, o.layers[l].node);
    ASSERT_EQ(back.layers[l].overrides.size(), o.layers[l].overrides.size());
    for (size_t i = 0; i < o.layers[l].overrides.size(); ++i) {
      const oris::WeightOverride &a = o.layers[l].overrides[i], &b = back.layers[l].overrides[i];
      EXPECT_EQ(a.target, b.target);
      EXPECT_EQ(a.mode, b.mode);
      EXPECT_SAME_DOUBLE(a.value, b.value);
      EXPECT_SAME_DOUBLE(a.amount, b.amount);
      EXPECT_EQ(a.frames, b.frames);
      EXPECT_EQ(a.fade, b.fade);
    }
  }
  fs::remove_all(d);
}

TEST(FormatsRoundTrip, OverridesSpecExampleDefaults) {
  const std::string text = R"({
    "format": "oris.overrides", "version": 1,
    "layers": [ { "name": "extra blink",
      "overrides": [ {"target": "jawOpen", "mode": "multiply", "value": 0.8},
                     {"target": "mouthSmile_R", "mode": "mute"} ] } ] })";
  const oris::Overrides o = oris::importer::parse_overrides(text, "o.json");
  EXPECT_EQ(o.corrective_amount, 1.0);
  ASSERT_EQ(o.layers.size(), 1u);
  EXPECT_EQ(o.layers[0].node, "");  // every node
  const oris::WeightOverride& mute = o.layers[0].overrides[1];
  EXPECT_EQ(mute.mode, oris::OverrideMode::kMute);
  EXPECT_EQ(mute.amount, 1.0);
  EXPECT_FALSE(mute.frames.has_value());
  EXPECT_EQ(mute.fade, (std::array<int, 2>{0, 0}));
  EXPECT_NO_THROW(oris::importer::validate_overrides_against(o, {"jawOpen", "mouthSmile_R"}, {"actor", "creature"}, "o.json"));
}

}  // namespace
