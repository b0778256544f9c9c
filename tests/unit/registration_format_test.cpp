// The registration file (spec/formats.md, "Registration"): a round trip, what to_helmet computes, and the
// rules as named errors.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "oris/importer/core/input_error.h"
#include "oris/importer/formats/registration_io.h"

using namespace oris::importer;

namespace {

TEST(RegistrationFormat, RoundTripAndTheMapping) {
  Registration r;
  r.rig_to_helmet.leftCols<3>() = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, -1).normalized()).toRotationMatrix();
  r.rig_to_helmet.col(3) = Eigen::Vector3d(12.5, -40.0, 160.0);
  r.scale = 10.0;  // cm rig, mm helmet
  const Registration back = parse_registration(format_registration(r), "round trip");
  EXPECT_LT((back.rig_to_helmet - r.rig_to_helmet).norm(), 1e-12);
  EXPECT_EQ(back.scale, 10.0);
  const Eigen::Vector3d x(1.0, 2.0, 3.0);
  EXPECT_LT((back.to_helmet(x) - (10.0 * (r.rig_to_helmet.leftCols<3>() * x) + r.rig_to_helmet.col(3))).norm(), 1e-9);
}

TEST(RegistrationFormat, RulesAreNamedErrors) {
  auto error_of = [](const std::string& json) -> std::string {
    try {
      parse_registration(json, "t.registration.json");
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "t.registration.json");
      return e.path();
    }
    return "(accepted)";
  };
  const std::string head = R"({"format": "oris.registration", "version": 1, )";
  EXPECT_EQ(error_of(head + R"("rig_to_helmet": [[1,0,0,0],[0,1,0,0],[0,0,1,0]], "scale": 10})"), "(accepted)");
  EXPECT_EQ(error_of(head + R"("rig_to_helmet": [[2,0,0,0],[0,1,0,0],[0,0,1,0]], "scale": 10})"), "rig_to_helmet");
  EXPECT_EQ(error_of(head + R"("rig_to_helmet": [[-1,0,0,0],[0,1,0,0],[0,0,1,0]], "scale": 10})"), "rig_to_helmet");
  EXPECT_EQ(error_of(head + R"("rig_to_helmet": [[1,0,0,0],[0,1,0,0],[0,0,1,0]], "scale": 0})"), "scale");
  EXPECT_EQ(error_of(head + R"("rig_to_helmet": [[1,0,0],[0,1,0],[0,0,1]], "scale": 1})"), "rig_to_helmet[0]");
  EXPECT_EQ(error_of(head + R"("scale": 1})"), "rig_to_helmet");
}

}  // namespace
