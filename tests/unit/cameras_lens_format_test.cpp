// The cameras format's lens fields (spec/formats.md, "Cameras"): intrinsics, distortion, pose, unit_m and
// space read and written back exactly; the projection computed from K [R | t] when left out; and each
// inconsistency an InputError naming the file and the field.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "oris/importer/core/camera_projection.h"
#include "oris/importer/core/input_error.h"
#include "oris/importer/formats/capture_io.h"

using namespace oris::importer;
using json = nlohmann::json;

namespace {

constexpr const char* kFile = "helmet.cameras.json";

// formats.md's example: a camera with its lens, 20 units in front of the origin.
json lens_camera() {
  return json::parse(R"({"name": "hmc_left", "width": 1920, "height": 1080,
    "intrinsics": {"fx": 1500.0, "fy": 1500.0, "cx": 960.0, "cy": 540.0},
    "distortion": {"model": "brown_conrady", "k": [-0.21, 0.05, 0.0004, -0.0002, 0.0]},
    "pose": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 20]],
    "projection": [[1500, 0, 960, 19200], [0, 1500, 540, 10800], [0, 0, 1, 20]]})");
}

json cameras_doc(const json& camera) {
  json doc = {{"format", "oris.cameras"}, {"version", 1}, {"unit_m", 0.001}, {"space", "helmet"}};
  doc["cameras"] = json::array({camera});
  return doc;
}

// Parses `doc` and returns the InputError's message ("" when it parses).
std::string refusal(const json& doc) {
  try {
    parse_cameras_file(doc.dump(), kFile);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(CamerasLens, ReadsTheLensFieldsAndWritesThemBack) {
  const CamerasFile file = parse_cameras_file(cameras_doc(lens_camera()).dump(), kFile);
  ASSERT_EQ(file.cameras.size(), 1u);
  EXPECT_EQ(file.unit_m, 0.001);
  EXPECT_EQ(file.space, "helmet");
  const Camera& c = file.cameras[0];
  ASSERT_TRUE(c.intrinsics && c.distortion && c.pose);
  EXPECT_EQ(c.intrinsics->fx, 1500.0);
  EXPECT_EQ(c.intrinsics->cy, 540.0);
  EXPECT_EQ(c.distortion->k[0], -0.21);
  EXPECT_EQ(c.distortion->k[3], -0.0002);
  EXPECT_EQ((*c.pose)(2, 3), 20.0);

  const CamerasFile again = parse_cameras_file(format_cameras_file(file), kFile);
  ASSERT_EQ(again.cameras.size(), 1u);
  EXPECT_EQ(again.unit_m, file.unit_m);
  EXPECT_EQ(again.space, file.space);
  EXPECT_EQ(again.cameras[0].projection, c.projection);
  EXPECT_EQ(again.cameras[0].intrinsics->fy, c.intrinsics->fy);
  EXPECT_EQ(again.cameras[0].distortion->k, c.distortion->k);
  EXPECT_EQ(*again.cameras[0].pose, *c.pose);
}

TEST(CamerasLens, ACameraWithoutALensIsWrittenAsBefore) {
  json camera = lens_camera();
  camera.erase("intrinsics");
  camera.erase("distortion");
  camera.erase("pose");
  json doc = cameras_doc(camera);
  doc.erase("unit_m");
  doc.erase("space");
  const std::string text = format_cameras(parse_cameras(doc.dump(), kFile));
  EXPECT_EQ(text.find("intrinsics"), std::string::npos);
  EXPECT_EQ(text.find("unit_m"), std::string::npos);
  EXPECT_EQ(text.find("space"), std::string::npos);
  EXPECT_NE(text.find("projection"), std::string::npos);
}

TEST(CamerasLens, AnOmittedProjectionIsKTimesThePose) {
  json camera = lens_camera();
  camera.erase("projection");
  const Camera c = parse_cameras_file(cameras_doc(camera).dump(), kFile).cameras[0];
  Projection expected;
  expected << 1500, 0, 960, 19200, 0, 1500, 540, 10800, 0, 0, 1, 20;
  EXPECT_EQ(c.projection, expected);
  // Without intrinsics and a pose the projection is required.
  camera.erase("pose");
  EXPECT_NE(refusal(cameras_doc(camera)).find("cameras[0].projection"), std::string::npos) << refusal(cameras_doc(camera));
}

TEST(CamerasLens, InconsistentLensesAreRefusedNamingTheField) {
  struct Case {
    const char* what;
    std::function<void(json&)> change;
    const char* field;
  };
  const std::vector<Case> cases = {
      {"projection unlike K [R | t]", [](json& c) { c["projection"][0][3] = 19300; }, "cameras[0].projection"},
      {"pose not a rotation", [](json& c) { c["pose"][0][0] = 1.01; }, "cameras[0].pose"},
      {"pose a reflection", [](json& c) { c["pose"][2][2] = -1; c["projection"][2][2] = -1; }, "cameras[0].pose"},
      {"unknown distortion model", [](json& c) { c["distortion"]["model"] = "kannala_brandt"; }, "cameras[0].distortion.model"},
      {"four coefficients", [](json& c) { c["distortion"]["k"] = {-0.2, 0.05, 0.0, 0.0}; }, "cameras[0].distortion.k"},
      {"absurd coefficient", [](json& c) { c["distortion"]["k"][1] = 1e9; }, "cameras[0].distortion.k[1]"},
      {"distortion without intrinsics", [](json& c) { c.erase("intrinsics"); }, "cameras[0].distortion"},
      {"zero focal length", [](json& c) { c["intrinsics"]["fx"] = 0.0; c.erase("pose"); }, "cameras[0].intrinsics"},
      {"principal point far away", [](json& c) { c["intrinsics"]["cx"] = 1e6; c.erase("pose"); }, "cameras[0].intrinsics"},
  };
  for (const Case& k : cases) {
    json camera = lens_camera();
    k.change(camera);
    const std::string message = refusal(cameras_doc(camera));
    EXPECT_NE(message.find(kFile), std::string::npos) << k.what << ": " << message;
    EXPECT_NE(message.find(k.field), std::string::npos) << k.what << ": " << message;
  }
  json doc = cameras_doc(lens_camera());
  doc["unit_m"] = -1.0;
  EXPECT_NE(refusal(doc).find("unit_m"), std::string::npos) << refusal(doc);
  doc = cameras_doc(lens_camera());
  doc["space"] = "";
  EXPECT_NE(refusal(doc).find("space"), std::string::npos) << refusal(doc);
}
