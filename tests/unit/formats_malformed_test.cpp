// Malformed inputs of every interchange format (spec/formats.md), table-driven: each case must throw
// InputError whose message names the file, the JSON path (or CSV line and column, or PC2 field) and
// what was expected.
#include <gtest/gtest.h>

#include <bit>
#include <climits>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>

#include "oris/importer/formats/capture_io.h"
#include "oris/importer/core/input_error.h"
#include "oris/importer/formats/overrides_io.h"
#include "oris/importer/formats/point_cache_io.h"
#include "oris/importer/formats/rig_description_io.h"
#include "oris/importer/formats/weights_csv_io.h"

using namespace oris::importer;

namespace {

using nlohmann::json;
using Mutation = std::function<void(json&)>;

constexpr const char* kRigFile = "face.rig.json";
constexpr const char* kCaptureFile = "shot.capture.json";
constexpr const char* kCamerasFile = "helmet.cameras.json";
constexpr const char* kPc2File = "truth.pc2";
constexpr const char* kCsvFile = "weights.csv";
constexpr const char* kOverridesFile = "shot.overrides.json";

// A 4 x 3 grid of vertices (index = 4 row + column), two triangles per square, and two shapes.
oris::importer::BlendshapeRig small_rig() {
  oris::importer::BlendshapeRig rig;
  rig.neutral.resize(12, 3);
  for (int v = 0; v < 12; ++v) rig.neutral.row(v) << v % 4, v / 4, 0.0;
  rig.triangles.resize(12, 3);
  int t = 0;
  for (int row = 0; row < 2; ++row)
    for (int col = 0; col < 3; ++col) {
      const int a = 4 * row + col;
      rig.triangles.row(t++) << a, a + 1, a + 5;
      rig.triangles.row(t++) << a, a + 5, a + 4;
    }
  rig.shape_names = {"jawOpen", "eyeBlink_L"};
  rig.deltas.assign(2, oris::importer::Vertices::Zero(12, 3));
  return rig;
}

// A rig description that is valid for small_rig(): chains along grid edges, markers on triangles.
json valid_rig_json() {
  return json::parse(R"({
    "format": "oris.rig", "version": 1, "mesh": "actor.glb", "mesh_name": "face", "unit_m": 0.01,
    "weight_bounds": {"default": [-1, 1], "jawOpen": [0, 1]},
    "markers": [ {"name": "m0", "vertices": [0, 1, 5], "weights": [0.2, 0.3, 0.5]},
                 {"name": "m1", "vertices": [5, 6, 10], "weights": [0.6, 0.2, 0.2]} ],
    "contours": {
      "lip_upper": {"candidates": [ {"vertices": [4, 5, 6, 7], "middle": 1} ]},
      "lip_lower": {"candidates": [ {"vertices": [8, 9, 10, 11], "middle": 2} ]},
      "lid_upper_L": {"candidates": [ {"vertices": [0, 1, 2]} ], "eye": "L"},
      "lid_lower_L": {"candidates": [ {"vertices": [4, 5]} ], "eye": "L"},
      "lid_upper_R": {"candidates": [ {"vertices": [1, 2, 3]} ], "eye": "R"},
      "lid_lower_R": {"candidates": [ {"vertices": [5, 6]} ], "eye": "R"}
    },
    "eyes": { "L": {"cornea_center": [3.1, 2.0, 9.5], "cornea_radius": 0.8},
              "R": {"cornea_center": [-3.1, 2.0, 9.5], "cornea_radius": 0.8} },
    "corrective_vertices": [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11],
    "fixed_vertices": [0, 3],
    "regions": {"face": [0, 1, 2], "mouth": [4, 5, 6, 7, 8, 9, 10, 11], "eyes": [0, 1, 2, 3]}
  })");
}

json valid_capture_json() {
  return json::parse(R"({
    "format": "oris.capture", "version": 1, "fps": 30.0, "first_frame": 1001, "frame_count": 10,
    "cameras": [ {"name": "hmc_left", "width": 1920, "height": 1080,
                  "projection": [[1500, 0, 960, 0], [0, 1500, 540, 0], [0, 0, 1, 20]]},
                 {"name": "hmc_right", "width": 1920, "height": 1080,
                  "projection": [[1500, 0, 960, 5], [0, 1500, 540, 0], [0, 0, 1, 20]]} ],
    "frames": [
      { "frame": 1001,
        "markers": { "hmc_left": {"m0": [812.4, 455.1]}, "hmc_right": {"m1": [700, 400]} },
        "bundles": { "m1": [1.23, -4.5, 10.2] },
        "curves": [ {"camera": "hmc_left", "contour": "lip_upper", "span": [0.0, 0.5],
                     "points": [[900.5, 610.2], [904.1, 611.0]]},
                    {"camera": "hmc_right", "contour": "lid_upper_L", "span": [0.5, 1.0],
                     "points": [[100, 100], [110, 101], [120, 100]]} ] },
      { "frame": 1002, "markers": { "hmc_left": {"m0": [813.0, 455.0]} } },
      { "frame": 1004 }
    ]
  })");
}

json valid_cameras_json() {
  json j = {{"format", "oris.cameras"}, {"version", 1}};
  j["cameras"] = valid_capture_json()["cameras"];
  return j;
}

json valid_overrides_json() {
  return json::parse(R"({
    "format": "oris.overrides", "version": 1, "corrective_amount": 1.0,
    "layers": [ { "name": "extra blink", "node": "actor",
      "overrides": [
        {"target": "eyeBlink_L", "mode": "replace", "value": 1.0, "amount": 1.0, "frames": [1040, 1046], "fade": [2, 2]},
        {"target": "jawOpen", "mode": "multiply", "value": 0.8},
        {"target": "mouthSmile_R", "mode": "mute"} ] } ]
  })");
}

constexpr const char* kValidCsv = "frame,jawOpen,eyeBlink_L\n0,0.1,0.2\n1,0.3,0.4\n2,0.5,0.6\n";

// A valid PC2 of 4 points and 2 samples (128 bytes), built byte by byte.
std::string valid_pc2() {
  std::string b("POINTCACHE2\0", 12);
  auto put_i32 = [&](std::int32_t v) {
    const auto u = static_cast<std::uint32_t>(v);
    for (int k = 0; k < 4; ++k) b.push_back(static_cast<char>((u >> (8 * k)) & 0xff));
  };
  auto put_f32 = [&](float v) { put_i32(std::bit_cast<std::int32_t>(v)); };
  put_i32(1);
  put_i32(4);
  put_f32(1001.0f);
  put_f32(1.0f);
  put_i32(2);
  for (int i = 0; i < 2 * 4 * 3; ++i) put_f32(0.01f * static_cast<float>(i));
  return b;
}

void set_i32(std::string& bytes, size_t offset, std::int32_t v) {
  const auto u = static_cast<std::uint32_t>(v);
  for (int k = 0; k < 4; ++k) bytes[offset + static_cast<size_t>(k)] = static_cast<char>((u >> (8 * k)) & 0xff);
}

// ---- The readers under test, each fed a mutated valid input ----

std::function<void()> rig_text(std::string text) {
  return [text] { oris::importer::parse_rig_description(text, kRigFile); };
}
std::function<void()> rig_json(Mutation mutate) {
  json j = valid_rig_json();
  mutate(j);
  return rig_text(j.dump());
}
// The description parsed from valid JSON, changed in memory, then checked against small_rig().
std::function<void()> rig_against_mesh(std::function<void(oris::importer::RigDescription&)> mutate) {
  return [mutate] {
    oris::importer::RigDescription desc = oris::importer::parse_rig_description(valid_rig_json().dump(), kRigFile);
    mutate(desc);
    oris::importer::validate_rig_description(desc, small_rig(), kRigFile);
  };
}
std::function<void()> capture_json(Mutation mutate) {
  json j = valid_capture_json();
  mutate(j);
  return [text = j.dump()] { oris::importer::parse_capture(text, kCaptureFile); };
}
std::function<void()> capture_in_memory(std::function<void(oris::importer::Capture&)> mutate) {
  return [mutate] {
    oris::importer::Capture cap = oris::importer::parse_capture(valid_capture_json().dump(), kCaptureFile);
    mutate(cap);
    oris::importer::validate_capture(cap, kCaptureFile);
  };
}
std::function<void()> capture_against_rig(Mutation mutate_capture,
                                          std::function<void(oris::importer::RigDescription&)> mutate_rig) {
  json j = valid_capture_json();
  mutate_capture(j);
  return [text = j.dump(), mutate_rig] {
    oris::importer::RigDescription desc = oris::importer::parse_rig_description(valid_rig_json().dump(), kRigFile);
    mutate_rig(desc);
    oris::importer::validate_capture_against_rig(oris::importer::parse_capture(text, kCaptureFile), desc, kCaptureFile);
  };
}
std::function<void()> cameras_json(Mutation mutate) {
  json j = valid_cameras_json();
  mutate(j);
  return [text = j.dump()] { oris::importer::parse_cameras(text, kCamerasFile); };
}
std::function<void()> pc2(std::function<void(std::string&)> mutate) {
  std::string bytes = valid_pc2();
  mutate(bytes);
  return [bytes] { oris::importer::parse_point_cache(bytes, kPc2File); };
}
std::function<void()> csv(std::string text) {
  return [text] { oris::importer::parse_weights_csv(text, kCsvFile); };
}
std::function<void()> overrides_json(Mutation mutate) {
  json j = valid_overrides_json();
  mutate(j);
  return [text = j.dump()] { oris::importer::parse_overrides(text, kOverridesFile); };
}
std::function<void()> overrides_against(Mutation mutate) {
  json j = valid_overrides_json();
  mutate(j);
  return [text = j.dump()] {
    const oris::Overrides o = oris::importer::parse_overrides(text, kOverridesFile);
    oris::importer::validate_overrides_against(o, {"eyeBlink_L", "jawOpen", "mouthSmile_R"}, {"actor", "creature"},
                                     kOverridesFile);
  };
}

auto no_rig_change = [](oris::importer::RigDescription&) {};
auto no_capture_change = [](json&) {};

struct MalformedCase {
  std::string name;
  std::string file;                   // the message starts with it
  std::function<void()> read;         // must throw InputError
  std::vector<std::string> expected;  // each must appear in the message
};

std::vector<MalformedCase> malformed_cases() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  return {
      // ---- rig description, on its own ----
      {"rig: wrong format",
       kRigFile,
       rig_json([](json& j) { j["format"] = "oris.capture"; }),
       {"format", "expected \"oris.rig\""}},
      {"rig: newer version",
       kRigFile,
       rig_json([](json& j) { j["version"] = 2; }),
       {"version", "expected version 1", "newer"}},
      {"rig: missing mesh", kRigFile, rig_json([](json& j) { j.erase("mesh"); }), {": mesh:", "required"}},
      {"rig: unit_m of the wrong type",
       kRigFile,
       rig_json([](json& j) { j["unit_m"] = "cm"; }),
       {"unit_m", "expected a number, found a string"}},
      {"rig: unit_m not positive", kRigFile, rig_json([](json& j) { j["unit_m"] = 0; }), {"unit_m", "> 0"}},
      {"rig: not JSON",
       kRigFile,
       rig_text("{\"format\": \"oris.rig\",\n \"version\": 1,\n ]"),
       {"expected valid JSON", "line 3"}},
      {"rig: number too large for a double",
       kRigFile,
       rig_text("{\"format\": \"oris.rig\", \"version\": 1,\n \"mesh\": \"a.glb\",\n \"unit_m\": 1e999}"),
       {"line 3", "finite", "1e999"}},
      {"rig: negative vertex index",
       kRigFile,
       rig_json([](json& j) { j["markers"][0]["vertices"][1] = -3; }),
       {"markers[0].vertices[1]", ">= 0", "-3"}},
      {"rig: marker with 2 vertices",
       kRigFile,
       rig_json([](json& j) {
         j["markers"][1]["vertices"] = {5, 6};
       }),
       {"markers[1].vertices", "3 elements, got 2"}},
      {"rig: marker weights not summing to 1",
       kRigFile,
       rig_json([](json& j) {
         j["markers"][0]["weights"] = {0.2, 0.3, 0.4};
       }),
       {"markers[0].weights", "sum to 1"}},
      {"rig: marker weight outside [0, 1]",
       kRigFile,
       rig_json([](json& j) {
         j["markers"][1]["weights"] = {1.5, -0.25, -0.25};
       }),
       {"markers[1].weights[0]", "[0, 1]"}},
      {"rig: duplicate marker name",
       kRigFile,
       rig_json([](json& j) { j["markers"][1]["name"] = "m0"; }),
       {"markers[1].name", "unique", "\"m0\"", "markers[0]"}},
      {"rig: unknown contour name",
       kRigFile,
       rig_json([](json& j) { j["contours"]["lip_middle"] = j["contours"]["lip_upper"]; }),
       {"contours.lip_middle", "unknown contour \"lip_middle\""}},
      {"rig: lip_upper without lip_lower",
       kRigFile,
       rig_json([](json& j) { j["contours"].erase("lip_lower"); }),
       {": contours:", "both lip_upper and lip_lower", "only lip_upper"}},
      {"rig: lid contour without eye",
       kRigFile,
       rig_json([](json& j) { j["contours"]["lid_upper_L"].erase("eye"); }),
       {"contours.lid_upper_L.eye", "needs its eye"}},
      {"rig: lid contour on the other eye",
       kRigFile,
       rig_json([](json& j) { j["contours"]["lid_lower_R"]["eye"] = "L"; }),
       {"contours.lid_lower_R.eye", "expected \"R\"", "got \"L\""}},
      {"rig: lid of an eye without cornea",
       kRigFile,
       rig_json([](json& j) { j["eyes"].erase("R"); }),
       {"contours.lid_lower_R.eye", "in eyes"}},
      {"rig: cornea radius 0",
       kRigFile,
       rig_json([](json& j) { j["eyes"]["L"]["cornea_radius"] = 0.0; }),
       {"eyes.L.cornea_radius", "radius > 0"}},
      {"rig: unknown eye",
       kRigFile,
       rig_json([](json& j) { j["eyes"]["C"] = j["eyes"]["L"]; }),
       {"eyes.C", "\"L\" or \"R\""}},
      {"rig: middle out of range",
       kRigFile,
       rig_json([](json& j) { j["contours"]["lip_upper"]["candidates"][0]["middle"] = 4; }),
       {"contours.lip_upper.candidates[0].middle", "0..3", "got 4"}},
      {"rig: candidate with 1 vertex",
       kRigFile,
       rig_json([](json& j) { j["contours"]["lip_lower"]["candidates"][0]["vertices"] = {8}; }),
       {"contours.lip_lower.candidates[0].vertices", "at least 2 vertices, got 1"}},
      {"rig: contour without candidates",
       kRigFile,
       rig_json([](json& j) { j["contours"]["lid_upper_R"]["candidates"] = json::array(); }),
       {"contours.lid_upper_R.candidates", "at least 1 candidate"}},
      {"rig: bounds lo > hi",
       kRigFile,
       rig_json([](json& j) {
         j["weight_bounds"]["jawOpen"] = {1, 0};
       }),
       {"weight_bounds.jawOpen", "lo <= hi"}},
      {"rig: region of the wrong type",
       kRigFile,
       rig_json([](json& j) { j["regions"]["mouth"] = "lips"; }),
       {"regions.mouth", "expected an array, found a string"}},
      {"rig: fractional vertex index",
       kRigFile,
       rig_json([](json& j) { j["fixed_vertices"][1] = 2.5; }),
       {"fixed_vertices[1]", "expected an integer, got 2.5"}},

      {"rig: corrective_vertices empty",
       kRigFile,
       rig_json([](json& j) { j["corrective_vertices"] = json::array(); }),
       {"corrective_vertices", "at least one vertex", "leave the field out"}},

      // ---- rig description against its mesh ----
      {"rig: vertex index out of range",
       kRigFile,
       rig_against_mesh([](oris::importer::RigDescription& d) { d.markers[1].vertices[2] = 99; }),
       {"markers[1].vertices[2]", "< 12", "got 99"}},
      {"rig: marker vertices not a triangle",
       kRigFile,
       rig_against_mesh([](oris::importer::RigDescription& d) {
         d.markers[0].vertices = {0, 1, 2};
       }),
       {"markers[0].vertices", "one mesh triangle"}},
      {"rig: candidate not along mesh edges",
       kRigFile,
       rig_against_mesh([](oris::importer::RigDescription& d) {
         d.contours["lip_upper"].candidates[0].vertices = {4, 5, 7};
       }),
       {"contours.lip_upper.candidates[0].vertices[2]", "mesh edge from vertex 5 to vertex 7"}},
      {"rig: candidate vertex out of range",
       kRigFile,
       rig_against_mesh(
           [](oris::importer::RigDescription& d) { d.contours["lid_lower_L"].candidates[0].vertices.push_back(12); }),
       {"contours.lid_lower_L.candidates[0].vertices[2]", "< 12"}},
      {"rig: bounds of an unknown shape",
       kRigFile,
       rig_against_mesh([](oris::importer::RigDescription& d) {
         d.shape_bounds["mouthSmile_L"] = {0, 1};
       }),
       {"weight_bounds.mouthSmile_L", "unknown shape \"mouthSmile_L\""}},
      {"rig: fixed vertex out of range",
       kRigFile,
       rig_against_mesh([](oris::importer::RigDescription& d) { d.fixed_vertices.push_back(40); }),
       {"fixed_vertices[2]", "< 12", "got 40"}},
      {"rig: region vertex out of range",
       kRigFile,
       rig_against_mesh([](oris::importer::RigDescription& d) { d.regions["eyes"] = {12}; }),
       {"regions.eyes[0]", "< 12"}},
      {"rig: non-finite cornea centre",
       kRigFile,
       rig_against_mesh([nan](oris::importer::RigDescription& d) { d.eyes["R"].center.y() = nan; }),
       {"eyes.R.cornea_center", "finite"}},
      {"rig: in-memory weights summing to 2",
       kRigFile,
       rig_against_mesh([](oris::importer::RigDescription& d) {
         d.markers[1].weights = {1.0, 0.5, 0.5};
       }),
       {"markers[1].weights", "sum to 1"}},

      // ---- capture ----
      {"capture: wrong format",
       kCaptureFile,
       capture_json([](json& j) { j["format"] = "oris.rig"; }),
       {"format", "expected \"oris.capture\""}},
      {"capture: newer version",
       kCaptureFile,
       capture_json([](json& j) { j["version"] = 3; }),
       {"version", "expected version 1", "got 3"}},
      {"capture: missing fps", kCaptureFile, capture_json([](json& j) { j.erase("fps"); }), {"fps", "required"}},
      {"capture: missing frame number",
       kCaptureFile,
       capture_json([](json& j) { j["frames"][2].erase("frame"); }),
       {"frames[2].frame", "required"}},
      {"capture: frame number of the wrong type",
       kCaptureFile,
       capture_json([](json& j) { j["frames"][1]["frame"] = "1002"; }),
       {"frames[1].frame", "expected an integer, found a string"}},
      {"capture: unknown camera in a frame",
       kCaptureFile,
       capture_json([](json& j) {
         j["frames"][1]["markers"]["hmc_middle"] = {{"m0", {1, 2}}};
       }),
       {"frames[1].markers.hmc_middle", "unknown camera \"hmc_middle\"", "hmc_left, hmc_right"}},
      {"capture: unknown camera in a curve",
       kCaptureFile,
       capture_json([](json& j) { j["frames"][0]["curves"][1]["camera"] = "hmc_top"; }),
       {"frames[0].curves[1].camera", "unknown camera \"hmc_top\""}},
      {"capture: unknown contour in a curve",
       kCaptureFile,
       capture_json([](json& j) { j["frames"][0]["curves"][0]["contour"] = "lip_middle"; }),
       {"frames[0].curves[0].contour", "unknown contour \"lip_middle\""}},
      {"capture: frames out of order",
       kCaptureFile,
       capture_json([](json& j) { j["frames"][2]["frame"] = 1001; }),
       {"frames[2].frame", "strictly increasing", "comes after"}},
      {"capture: duplicate frame",
       kCaptureFile,
       capture_json([](json& j) { j["frames"][1]["frame"] = 1001; }),
       {"frames[1].frame", "strictly increasing", "1001 repeats"}},
      {"capture: frame outside the clip",
       kCaptureFile,
       capture_json([](json& j) { j["frames"][2]["frame"] = 1011; }),
       {"frames[2].frame", "[1001, 1010]", "got 1011"}},
      {"capture: frame_count below the frames listed",
       kCaptureFile,
       capture_json([](json& j) { j["frame_count"] = 2; }),
       {"frame_count", "at least the 3 frames"}},
      {"capture: a curve with one point",
       kCaptureFile,
       capture_json([](json& j) {
         j["frames"][0]["curves"][0]["points"] = {{900.5, 610.2}};
       }),
       {"frames[0].curves[0].points", "expected at least 2 points, got 1"}},
      {"capture: span beyond 1",
       kCaptureFile,
       capture_json([](json& j) {
         j["frames"][0]["curves"][1]["span"] = {0.5, 1.5};
       }),
       {"frames[0].curves[1].span", "0 <= s0 < s1 <= 1", "1.5"}},
      {"capture: span decreasing",
       kCaptureFile,
       capture_json([](json& j) {
         j["frames"][0]["curves"][0]["span"] = {0.5, 0.0};
       }),
       {"frames[0].curves[0].span", "0 <= s0 < s1 <= 1"}},
      {"capture: point with 3 coordinates",
       kCaptureFile,
       capture_json([](json& j) {
         j["frames"][0]["curves"][1]["points"][2] = {1, 2, 3};
       }),
       {"frames[0].curves[1].points[2]", "2 elements, got 3"}},
      {"capture: marker of the wrong type",
       kCaptureFile,
       capture_json([](json& j) { j["frames"][0]["markers"]["hmc_left"]["m0"] = 5; }),
       {"frames[0].markers.hmc_left.m0", "expected an array, found an integer"}},
      {"capture: bundle with 2 coordinates",
       kCaptureFile,
       capture_json([](json& j) {
         j["frames"][0]["bundles"]["m1"] = {1, 2};
       }),
       {"frames[0].bundles.m1", "3 elements, got 2"}},
      {"capture: projection row of 3",
       kCaptureFile,
       capture_json([](json& j) {
         j["cameras"][1]["projection"][1] = {0, 1500, 540};
       }),
       {"cameras[1].projection[1]", "4 elements, got 3"}},
      {"capture: projection of 2 rows",
       kCaptureFile,
       capture_json([](json& j) { j["cameras"][0]["projection"].erase(2); }),
       {"cameras[0].projection", "3 elements, got 2"}},
      {"capture: degenerate projection",
       kCaptureFile,
       capture_json([](json& j) {
         j["cameras"][0]["projection"] = {{0, 0, 0, 1}, {0, 0, 0, 1}, {0, 0, 0, 1}};
       }),
       {"cameras[0].projection", "invertible"}},
      {"capture: projection with two equal rows (determinant rounds to about -3e-11)",
       kCaptureFile,
       capture_json([](json& j) {
         j["cameras"][0]["projection"] = {{1500.1, 0.3, 960.7, 0.1}, {1500.1, 0.3, 960.7, 0.1}, {0.001, 0.002, 1, 20}};
       }),
       {"cameras[0].projection", "invertible", "singular value"}},
      {"capture: projection with entries whose squares overflow",
       kCaptureFile,
       capture_json([](json& j) { j["cameras"][1]["projection"][0][3] = 1e200; }),
       {"cameras[1].projection", "magnitude at most 1e100"}},
      {"capture: marker whose squares overflow",
       kCaptureFile,
       capture_json([](json& j) {
         j["frames"][0]["markers"]["hmc_left"]["m0"] = {1e308, 1e308};
       }),
       {"frames[0].markers.hmc_left.m0", "within 10 image sizes", "1920x1080"}},
      {"capture: marker 25 image widths away",
       kCaptureFile,
       capture_json([](json& j) {
         j["frames"][0]["markers"]["hmc_right"]["m1"] = {48000, 400};
       }),
       {"frames[0].markers.hmc_right.m1", "within 10 image sizes", "48000"}},
      {"capture: curve point far outside its camera",
       kCaptureFile,
       capture_json([](json& j) {
         j["frames"][0]["curves"][1]["points"][2] = {100, -1e9};
       }),
       {"frames[0].curves[1].points[2]", "within 10 image sizes"}},
      {"capture: bundle whose squares overflow",
       kCaptureFile,
       capture_json([](json& j) {
         j["frames"][0]["bundles"]["m1"] = {1.0, 1e200, 3.0};
       }),
       {"frames[0].bundles.m1", "magnitude at most 1e100"}},
      {"capture: bundle 50 m from the rig",
       kCaptureFile,
       capture_against_rig(
           [](json& j) {
             j["frames"][0]["bundles"]["m1"] = {5000.0, 0.0, 0.0};
           },
           no_rig_change),
       {"frames[0].bundles.m1", "within 10 m", "1000 rig units", "got one 50 m away"}},
      {"capture: zero width",
       kCaptureFile,
       capture_json([](json& j) { j["cameras"][0]["width"] = 0; }),
       {"cameras[0].width", "width > 0"}},
      {"capture: duplicate camera name",
       kCaptureFile,
       capture_json([](json& j) { j["cameras"][1]["name"] = "hmc_left"; }),
       {"cameras[1].name", "unique camera names"}},
      {"capture: NaN point in memory",
       kCaptureFile,
       capture_in_memory([nan](oris::importer::Capture& c) { c.frames[0].curves[1].points[1].x() = nan; }),
       {"frames[0].curves[1].points[1]", "finite"}},
      {"capture: infinite bundle in memory",
       kCaptureFile,
       capture_in_memory(
           [](oris::importer::Capture& c) { c.frames[0].bundles["m1"].z() = std::numeric_limits<double>::infinity(); }),
       {"frames[0].bundles.m1", "finite"}},
      {"capture: unknown marker for the rig",
       kCaptureFile,
       capture_against_rig(
           [](json& j) {
             j["frames"][1]["markers"]["hmc_left"]["m9"] = {1, 2};
           },
           no_rig_change),
       {"frames[1].markers.hmc_left.m9", "unknown marker \"m9\""}},
      {"capture: unknown bundle marker for the rig",
       kCaptureFile,
       capture_against_rig(
           [](json& j) {
             j["frames"][0]["bundles"]["m7"] = {1, 2, 3};
           },
           no_rig_change),
       {"frames[0].bundles.m7", "unknown marker \"m7\""}},
      {"capture: contour the rig does not have",
       kCaptureFile,
       capture_against_rig(no_capture_change,
                           [](oris::importer::RigDescription& d) {
                             d.contours.erase("lid_upper_L");
                             d.contours.erase("lid_lower_L");
                           }),
       {"frames[0].curves[1].contour", "unknown contour \"lid_upper_L\""}},

      // ---- cameras ----
      {"cameras: wrong format",
       kCamerasFile,
       cameras_json([](json& j) { j["format"] = "oris.capture"; }),
       {"format", "expected \"oris.cameras\""}},
      {"cameras: none",
       kCamerasFile,
       cameras_json([](json& j) { j["cameras"] = json::array(); }),
       {"cameras", "at least 1 camera"}},
      {"cameras: singular projection",
       kCamerasFile,
       cameras_json([](json& j) { j["cameras"][1]["projection"][2] = {0, 0, 0, 20}; }),
       {"cameras[1].projection", "invertible"}},
      {"cameras: a sensor a million pixels wide",
       kCamerasFile,
       cameras_json([](json& j) { j["cameras"][0]["width"] = 1000000; }),
       {"cameras[0].width", "at most 65536", "1000000"}},
      {"cameras: height negative",
       kCamerasFile,
       cameras_json([](json& j) { j["cameras"][1]["height"] = -1080; }),
       {"cameras[1].height", "height > 0"}},

      // ---- PC2 ----
      {"pc2: bad magic", kPc2File, pc2([](std::string& b) { b[0] = 'X'; }), {"header.magic", "POINTCACHE2"}},
      {"pc2: version 2",
       kPc2File,
       pc2([](std::string& b) { set_i32(b, 12, 2); }),
       {"header.version", "expected version 1", "got 2"}},
      {"pc2: truncated",
       kPc2File,
       pc2([](std::string& b) { b.resize(120); }),
       {"size", "expected 128 bytes", "got 120 bytes (truncated)"}},
      {"pc2: trailing bytes",
       kPc2File,
       pc2([](std::string& b) { b += "junk"; }),
       {"size", "expected 128 bytes", "got 132"}},
      {"pc2: shorter than its header", kPc2File, pc2([](std::string& b) { b.resize(20); }), {"header", "32-byte"}},
      {"pc2: zero points",
       kPc2File,
       pc2([](std::string& b) { set_i32(b, 16, 0); }),
       {"header.point_count", "> 0, got 0"}},
      {"pc2: negative samples",
       kPc2File,
       pc2([](std::string& b) { set_i32(b, 28, -2); }),
       {"header.sample_count", "> 0, got -2"}},
      {"pc2: counts whose product overflows",
       kPc2File,
       pc2([](std::string& b) {
         set_i32(b, 16, INT_MAX);
         set_i32(b, 28, INT_MAX);
       }),
       {"header.point_count x header.sample_count", "fits"}},
      {"pc2: NaN coordinate",
       kPc2File,
       pc2([](std::string& b) {
         set_i32(b, 32 + ((1 * 4 + 2) * 3 + 1) * 4, std::bit_cast<std::int32_t>(std::nanf("")));
       }),
       {"samples[1].points[2]", "finite"}},
      {"pc2: zero sample rate",
       kPc2File,
       pc2([](std::string& b) { set_i32(b, 24, 0); }),
       {"header.sample_rate", "> 0"}},

      // ---- weights CSV ----
      {"csv: wrong header",
       kCsvFile,
       csv("time,jawOpen,eyeBlink_L\n0,0.1,0.2\n"),
       {"line 1, column 1", "starting with \"frame\""}},
      {"csv: duplicate column",
       kCsvFile,
       csv("frame,jawOpen,eyeBlink_L,jawOpen\n0,1,2,3\n"),
       {"line 1, column jawOpen", "duplicate column \"jawOpen\""}},
      {"csv: empty column name",
       kCsvFile,
       csv("frame,jawOpen,,eyeBlink_L\n0,1,2,3\n"),
       {"line 1, column 3", "column name"}},
      {"csv: non-numeric cell",
       kCsvFile,
       csv("frame,jawOpen,eyeBlink_L\n0,0.1,0.2\n1,0.3,abc\n"),
       {"line 3, column eyeBlink_L", "expected a number, got \"abc\""}},
      {"csv: NaN cell",
       kCsvFile,
       csv("frame,jawOpen,eyeBlink_L\n0,nan,0.2\n"),
       {"line 2, column jawOpen", "finite", "nan"}},
      {"csv: infinite cell",
       kCsvFile,
       csv("frame,jawOpen,eyeBlink_L\n0,0.1,-inf\n"),
       {"line 2, column eyeBlink_L", "finite"}},
      {"csv: cell too large for a double",
       kCsvFile,
       csv("frame,jawOpen,eyeBlink_L\n0,1e999,0.2\n"),
       {"line 2, column jawOpen", "finite", "1e999"}},
      {"csv: empty cell",
       kCsvFile,
       csv("frame,jawOpen,eyeBlink_L\r\n0,,0.2\r\n"),
       {"line 2, column jawOpen", "empty field"}},
      {"csv: frames out of order",
       kCsvFile,
       csv("frame,jawOpen,eyeBlink_L\n0,0.1,0.2\n2,0.3,0.4\n1,0.5,0.6\n"),
       {"line 4, column frame", "strictly increasing", "frame 1 after frame 2"}},
      {"csv: duplicate frame",
       kCsvFile,
       csv("frame,jawOpen,eyeBlink_L\n0,0.1,0.2\n0,0.3,0.4\n"),
       {"line 3, column frame", "strictly increasing"}},
      {"csv: fractional frame",
       kCsvFile,
       csv("frame,jawOpen,eyeBlink_L\n0.5,0.1,0.2\n"),
       {"line 2, column frame", "integer frame number", "\"0.5\""}},
      {"csv: short row",
       kCsvFile,
       csv("frame,jawOpen,eyeBlink_L\n0,0.1,0.2\n1,0.3\n"),
       {"line 3", "expected 3 fields", "got 2"}},
      {"csv: long row",
       kCsvFile,
       csv("frame,jawOpen,eyeBlink_L\n0,0.1,0.2,0.3\n"),
       {"line 2", "expected 3 fields", "got 4"}},
      {"csv: header only", kCsvFile, csv("frame,jawOpen,eyeBlink_L\n"), {"at least one row"}},
      {"csv: empty file", kCsvFile, csv(""), {"line 1", "empty"}},

      // ---- overrides ----
      {"overrides: a value whose mesh overflows",
       kOverridesFile,
       overrides_json([](json& j) { j["layers"][0]["overrides"][1]["value"] = 1e308; }),
       {"layers[0].overrides[1].value", "within +-1000", "1e+308"}},
      {"overrides: an amount past 1000",
       kOverridesFile,
       overrides_json([](json& j) { j["layers"][0]["overrides"][0]["amount"] = -5000; }),
       {"layers[0].overrides[0].amount", "within +-1000", "-5000"}},
      {"overrides: wrong format",
       kOverridesFile,
       overrides_json([](json& j) { j["format"] = "oris.override"; }),
       {"format", "expected \"oris.overrides\""}},
      {"overrides: newer version",
       kOverridesFile,
       overrides_json([](json& j) { j["version"] = 2; }),
       {"version", "expected version 1"}},
      {"overrides: unknown mode",
       kOverridesFile,
       overrides_json([](json& j) { j["layers"][0]["overrides"][1]["mode"] = "blend"; }),
       {"layers[0].overrides[1].mode", "unknown mode \"blend\""}},
      {"overrides: replace without value",
       kOverridesFile,
       overrides_json([](json& j) { j["layers"][0]["overrides"][0].erase("value"); }),
       {"layers[0].overrides[0].value", "required"}},
      {"overrides: missing layers",
       kOverridesFile,
       overrides_json([](json& j) { j.erase("layers"); }),
       {"layers", "required"}},
      {"overrides: frames reversed",
       kOverridesFile,
       overrides_json([](json& j) {
         j["layers"][0]["overrides"][0]["frames"] = {1046, 1040};
       }),
       {"layers[0].overrides[0].frames", "first <= last"}},
      {"overrides: negative fade",
       kOverridesFile,
       overrides_json([](json& j) {
         j["layers"][0]["overrides"][0]["fade"] = {2, -1};
       }),
       {"layers[0].overrides[0].fade[1]", ">= 0 frames"}},
      {"overrides: amount of the wrong type",
       kOverridesFile,
       overrides_json([](json& j) { j["layers"][0]["overrides"][2]["amount"] = true; }),
       {"layers[0].overrides[2].amount", "expected a number, found a boolean"}},
      {"overrides: corrective amount above 1",
       kOverridesFile,
       overrides_json([](json& j) { j["corrective_amount"] = 1.5; }),
       {"corrective_amount", "expected an amount in [0, 1], got 1.5"}},
      {"overrides: unknown target",
       kOverridesFile,
       overrides_against([](json& j) { j["layers"][0]["overrides"][1]["target"] = "jawOpenX"; }),
       {"layers[0].overrides[1].target", "unknown target \"jawOpenX\""}},
      {"overrides: unknown node",
       kOverridesFile,
       overrides_against([](json& j) { j["layers"][0]["node"] = "dragon"; }),
       {"layers[0].node", "unknown node \"dragon\"", "actor, creature"}},
  };
}

TEST(FormatsMalformed, EveryCaseNamesFilePathAndExpectation) {
  const std::vector<MalformedCase> cases = malformed_cases();
  EXPECT_GE(cases.size(), 30u);
  for (const MalformedCase& c : cases) {
    SCOPED_TRACE(c.name);
    try {
      c.read();
      ADD_FAILURE() << "no InputError";
    } catch (const oris::importer::InputError& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.rfind(c.file + ": ", 0), 0u) << message;
      EXPECT_EQ(e.file(), c.file);
      for (const std::string& expected : c.expected)
        EXPECT_NE(message.find(expected), std::string::npos) << "missing \"" << expected << "\" in: " << message;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "threw something other than InputError: " << e.what();
    }
  }
}

// The valid inputs the cases start from are valid: each case fails for its own reason.
TEST(FormatsMalformed, BaseInputsAreValid) {
  const oris::importer::RigDescription desc = oris::importer::parse_rig_description(valid_rig_json().dump(), kRigFile);
  EXPECT_NO_THROW(oris::importer::validate_rig_description(desc, small_rig(), kRigFile));
  const oris::importer::Capture cap = oris::importer::parse_capture(valid_capture_json().dump(), kCaptureFile);
  EXPECT_NO_THROW(oris::importer::validate_capture_against_rig(cap, desc, kCaptureFile));
  EXPECT_EQ(oris::importer::parse_cameras(valid_cameras_json().dump(), kCamerasFile).size(), 2u);
  EXPECT_EQ(oris::importer::parse_point_cache(valid_pc2(), kPc2File).positions.size(), 24u);
  EXPECT_EQ(oris::importer::parse_weights_csv(kValidCsv, kCsvFile).frames.size(), 3u);
  const oris::Overrides o = oris::importer::parse_overrides(valid_overrides_json().dump(), kOverridesFile);
  EXPECT_NO_THROW(
      oris::importer::validate_overrides_against(o, {"eyeBlink_L", "jawOpen", "mouthSmile_R"}, {"actor"}, kOverridesFile));
}

// Never a crash nor another exception: every truncation and a few thousand random byte changes of each
// valid input either read or throw InputError.
TEST(FormatsMalformed, TruncatedAndCorruptedInputsThrowOnlyInputError) {
  const std::vector<std::pair<std::string, std::function<void(const std::string&)>>> readers = {
      {valid_rig_json().dump(1), [](const std::string& t) { oris::importer::parse_rig_description(t, kRigFile); }},
      {valid_capture_json().dump(1), [](const std::string& t) { oris::importer::parse_capture(t, kCaptureFile); }},
      {valid_cameras_json().dump(1), [](const std::string& t) { oris::importer::parse_cameras(t, kCamerasFile); }},
      {valid_overrides_json().dump(1), [](const std::string& t) { oris::importer::parse_overrides(t, kOverridesFile); }},
      {kValidCsv, [](const std::string& t) { oris::importer::parse_weights_csv(t, kCsvFile); }},
      {valid_pc2(), [](const std::string& t) { oris::importer::parse_point_cache(t, kPc2File); }},
  };
  std::mt19937 rng(2024);
  static const char kAlphabet[] = "{}[]\",:.-+0123456789eE \n\rabcxyz\0\xff";
  const std::string alphabet(kAlphabet, sizeof kAlphabet - 1);  // with the NUL
  size_t input_errors = 0;
  for (const auto& [valid, read] : readers) {
    std::vector<std::string> inputs;
    for (size_t n = 0; n < valid.size(); ++n) inputs.push_back(valid.substr(0, n));
    for (int k = 0; k < 500; ++k) {
      std::string t = valid;
      const int edits = 1 + static_cast<int>(rng() % 3);
      for (int e = 0; e < edits; ++e) t[rng() % t.size()] = alphabet[rng() % alphabet.size()];
      inputs.push_back(t);
    }
    for (const std::string& input : inputs) {
      try {
        read(input);
      } catch (const oris::importer::InputError&) {
        ++input_errors;
      } catch (const std::exception& e) {
        ADD_FAILURE() << "not an InputError: " << e.what() << "\nfor input:\n" << input;
      }
    }
  }
  EXPECT_GT(input_errors, 3000u);  // the truncations alone
}

TEST(FormatsMalformed, ReadingAMissingFileNamesIt) {
  EXPECT_THROW(oris::importer::read_capture("/nonexistent/shot.capture.json"), oris::importer::InputError);
  EXPECT_THROW(oris::importer::read_point_cache("/nonexistent/truth.pc2"), oris::importer::InputError);
  try {
    oris::importer::read_rig_description("/nonexistent/face.rig.json");
    FAIL();
  } catch (const oris::importer::InputError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/face.rig.json");
  }
}

TEST(FormatsMalformed, WritersRefuseInvalidValuesAndLeaveNothing) {
  oris::importer::Capture cap = oris::importer::parse_capture(valid_capture_json().dump(), kCaptureFile);
  cap.frames[0].curves[0].points.resize(1);
  const std::string path = ::testing::TempDir() + "oris_refused.capture.json";
  try {
    oris::importer::write_capture(cap, path);
    FAIL();
  } catch (const oris::importer::InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.path(), "frames[0].curves[0].points");
  }
  EXPECT_FALSE(std::filesystem::exists(path));
}

}  // namespace
