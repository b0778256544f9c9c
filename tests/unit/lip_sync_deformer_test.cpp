// The lip-sync deformer (lip_sync_deformer.h) on the procedural face and its 1.6x wide-mouth creature:
// the talking portion the threshold picks, the rest pose left alone, the creature's inner-lip opening
// matching the actor's along the talking portion and the sealed stretch closed (and neither without the
// deformer), per-frame end-point overrides, and the JSON reader's errors.
#include "oris/importer/retarget/lip_sync_deformer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>
#include <thread>

#include "oris/importer/rig/creature_sculpt.h"
#include "oris/importer/retarget/deformation_transfer.h"
#include "oris/importer/core/input_error.h"
#include "oris/importer/rig/procedural_face.h"
#include "oris/importer/solve/contour_correspondence.h"
#include "temp_dir.h"

using namespace oris::importer;

namespace {

using oris::importer::Vertices;

struct Scene {
  oris::importer::BlendshapeRig actor = oris::importer::make_procedural_face();
  oris::importer::RigDescription desc = oris::importer::annotate_procedural(actor);
  oris::importer::CreatureSculpt sculpt = oris::importer::sculpt_wide_mouth(actor.neutral, desc, "face.rig.json");
  oris::importer::BlendshapeRig creature = oris::importer::transfer_blendshapes(actor, sculpt.neutral, desc.fixed_vertices);
};
const Scene& scene() {
  static const Scene s;
  return s;
}

// Rig units (cm on the procedural face) per mm.
double per_mm() { return 0.001 / scene().actor.unit_m; }

Eigen::VectorXd weights(const std::vector<std::pair<const char*, double>>& named) {
  const Scene& s = scene();
  Eigen::VectorXd w = Eigen::VectorXd::Zero(s.actor.shape_count());
  for (const auto& [name, value] : named) {
    const int k = s.actor.find_shape(name);
    EXPECT_GE(k, 0) << name;
    if (k >= 0) w[k] = value;
  }
  return w;
}

// A few talking poses: jaw, funnel, a one-sided smile, lower lip down.
std::vector<Eigen::VectorXd> talking_poses() {
  return {weights({{"jawOpen", 0.3}}), weights({{"jawOpen", 0.5}, {"mouthFunnel", 0.4}}),
          weights({{"jawOpen", 0.25}, {"mouthSmile_L", 0.6}}),
          weights({{"jawOpen", 0.15}, {"mouthLowerDown_L", 0.5}, {"mouthLowerDown_R", 0.5}, {"mouthUpperUp_L", 0.4}})};
}

TEST(LipSyncDeformer, ThresholdPicksATalkingPortionAsWideAsTheActorsMouth) {
  const Scene& s = scene();
  const oris::importer::LipSyncDeformer deformer(s.actor.neutral, s.creature.neutral, s.actor.triangles, s.desc, {});
  const oris::importer::LipPortion p = deformer.threshold_portion();
  EXPECT_GT(p.s_start, 0.05);
  EXPECT_LT(p.s_start, 0.45);
  EXPECT_GT(p.s_end, 0.55);
  EXPECT_LT(p.s_end, 0.95);
  // Its end points on the creature's upper lip are the actor's corner distance apart along the mouth axis.
  const oris::importer::MouthCorners mouth = oris::importer::find_mouth_corners(s.actor.neutral, s.desc, "face.rig.json");
  const oris::importer::ContourCandidate& upper =
      s.desc.contours.at("lip_upper").candidates.at(static_cast<size_t>(mouth.candidate));
  const std::vector<double> su = oris::importer::chain_parameter(s.creature.neutral, upper);
  const Eigen::MatrixXd chain = [&] {
    Eigen::MatrixXd c(static_cast<Eigen::Index>(upper.vertices.size()), 3);
    for (size_t i = 0; i < upper.vertices.size(); ++i)
      c.row(static_cast<Eigen::Index>(i)) = s.creature.neutral.row(upper.vertices[i]);
    return c;
  }();
  const auto at = [&](double t) {  // linear interpolation of the chain in s
    size_t i = 0;
    while (i + 2 < su.size() && su[i + 1] < t) ++i;
    const double f = (t - su[i]) / (su[i + 1] - su[i]);
    return Eigen::Vector3d((1 - f) * chain.row(static_cast<Eigen::Index>(i)) +
                           f * chain.row(static_cast<Eigen::Index>(i + 1)));
  };
  const Eigen::Vector3d axis = (chain.row(chain.rows() - 1) - chain.row(0)).normalized();
  EXPECT_NEAR((at(p.s_end) - at(p.s_start)).dot(axis), mouth.distance, 0.02 * mouth.distance);
  // A threshold at the mouth ratio or above takes the whole lip line.
  oris::importer::LipSyncOptions wide;
  wide.threshold = 1.7;
  const oris::importer::LipSyncDeformer whole(s.actor.neutral, s.creature.neutral, s.actor.triangles, s.desc, wide);
  EXPECT_EQ(whole.threshold_portion().s_start, 0.0);
  EXPECT_EQ(whole.threshold_portion().s_end, 1.0);
}

TEST(LipSyncDeformer, LeavesTheRestPoseAlone) {
  const Scene& s = scene();
  const oris::importer::LipSyncDeformer deformer(s.actor.neutral, s.creature.neutral, s.actor.triangles, s.desc, {});
  const Vertices dv = deformer.deform(s.actor.neutral, s.creature.neutral, 0);
  EXPECT_LT(dv.cwiseAbs().maxCoeff(), 1e-9);
}

TEST(LipSyncDeformer, MatchesTheActorsOpeningAndSealsTheRest) {
  const Scene& s = scene();
  const oris::importer::LipSyncDeformer deformer(s.actor.neutral, s.creature.neutral, s.actor.triangles, s.desc, {});
  oris::importer::LipSyncMetrics with, without;
  double max_dv_outside_mouth = 0.0;
  std::vector<char> mouth(static_cast<size_t>(s.actor.vertex_count()), 0);
  for (int v : s.desc.regions.at("mouth")) mouth[static_cast<size_t>(v)] = 1;
  int frame = 0;
  for (const Eigen::VectorXd& w : talking_poses()) {
    const Vertices actor = s.actor.evaluate(w), creature = s.creature.evaluate(w);
    const Vertices dv = deformer.deform(actor, creature, frame);
    ASSERT_TRUE(dv.allFinite());
    for (int v = 0; v < dv.rows(); ++v)
      if (!mouth[static_cast<size_t>(v)]) max_dv_outside_mouth = std::max(max_dv_outside_mouth, dv.row(v).norm());
    with.add(oris::importer::measure_lip_sync(deformer, actor, creature + dv, frame));
    without.add(oris::importer::measure_lip_sync(deformer, actor, creature, frame));
    ++frame;
  }
  ASSERT_FALSE(with.talking_errors.empty());
  ASSERT_FALSE(with.sealed_errors.empty());
  EXPECT_LT(with.talking_max, 0.5 * per_mm());
  EXPECT_LT(with.sealed_max, 0.2 * per_mm());
  EXPECT_GT(without.talking_max, 0.5 * per_mm());
  EXPECT_GT(without.sealed_max, 0.2 * per_mm());
  EXPECT_EQ(max_dv_outside_mouth, 0.0);
  RecordProperty("with_talking_max_mm", oris::importer::message_number(with.talking_max / per_mm()));
  RecordProperty("with_sealed_max_mm", oris::importer::message_number(with.sealed_max / per_mm()));
  RecordProperty("without_talking_max_mm", oris::importer::message_number(without.talking_max / per_mm()));
  RecordProperty("without_sealed_max_mm", oris::importer::message_number(without.sealed_max / per_mm()));
}

// The same properties checked without measure_lip_sync: the middles of the lips (creature s = 0.5 is
// actor s' = 0.5) open by the actor's amount, and each upper vertex of the sealed stretch keeps its
// distance to the lower vertex nearest it at rest.
TEST(LipSyncDeformer, MiddleOpensLikeTheActorAndTheCornersStayShut) {
  const Scene& s = scene();
  const oris::importer::LipSyncDeformer deformer(s.actor.neutral, s.creature.neutral, s.actor.triangles, s.desc, {});
  const oris::importer::MouthCorners mouth = oris::importer::find_mouth_corners(s.actor.neutral, s.desc, "face.rig.json");
  const oris::importer::ContourCandidate& upper =
      s.desc.contours.at("lip_upper").candidates.at(static_cast<size_t>(mouth.candidate));
  const oris::importer::ContourCandidate& lower =
      s.desc.contours.at("lip_lower").candidates.at(static_cast<size_t>(mouth.candidate));
  ASSERT_GE(upper.middle, 0);
  ASSERT_GE(lower.middle, 0);
  const int um = upper.vertices[static_cast<size_t>(upper.middle)],
            lm = lower.vertices[static_cast<size_t>(lower.middle)];
  const auto distance = [](const Vertices& v, int a, int b) { return (v.row(a) - v.row(b)).norm(); };
  const std::vector<double> su = oris::importer::chain_parameter(s.creature.neutral, upper);
  const double s_start = deformer.threshold_portion().s_start;
  std::vector<std::pair<int, int>> sealed_pairs;  // (upper vertex, nearest lower vertex at rest)
  for (size_t i = 1; i + 1 < upper.vertices.size(); ++i) {
    if (su[i] > s_start - 0.02) continue;
    int best = lower.vertices.front();
    for (int l : lower.vertices)
      if (distance(s.creature.neutral, upper.vertices[i], l) < distance(s.creature.neutral, upper.vertices[i], best))
        best = l;
    sealed_pairs.emplace_back(upper.vertices[i], best);
  }
  ASSERT_FALSE(sealed_pairs.empty());
  double worst_without = 0.0;
  int frame = 0;
  for (const Eigen::VectorXd& w : talking_poses()) {
    const Vertices actor = s.actor.evaluate(w), creature = s.creature.evaluate(w);
    const Vertices deformed = creature + deformer.deform(actor, creature, frame++);
    const double actor_opening = distance(actor, um, lm) - distance(s.actor.neutral, um, lm);
    const double creature_opening = distance(deformed, um, lm) - distance(s.creature.neutral, um, lm);
    EXPECT_GT(actor_opening, 1.0 * per_mm());  // every pose opens the lips
    EXPECT_NEAR(creature_opening, actor_opening, 0.5 * per_mm()) << frame;
    for (const auto& [u, l] : sealed_pairs) {
      EXPECT_NEAR(distance(deformed, u, l), distance(s.creature.neutral, u, l), 0.2 * per_mm()) << u;
      worst_without = std::max(worst_without, std::abs(distance(creature, u, l) - distance(s.creature.neutral, u, l)));
    }
  }
  EXPECT_GT(worst_without, 0.2 * per_mm());  // without the deformer the corners open
}

TEST(LipSyncDeformer, OverridesMoveTheEndPointsOnTheirFramesOnly) {
  const Scene& s = scene();
  const std::vector<oris::importer::LipEndPoints> overrides = {{3, 5, 0.3, 0.6}};
  const oris::importer::LipSyncDeformer deformer(s.actor.neutral, s.creature.neutral, s.actor.triangles, s.desc, {}, overrides);
  EXPECT_EQ(deformer.portion(2).s_start, deformer.threshold_portion().s_start);
  EXPECT_EQ(deformer.portion(4).s_start, 0.3);
  EXPECT_EQ(deformer.portion(5).s_end, 0.6);
  EXPECT_EQ(deformer.portion(6).s_end, deformer.threshold_portion().s_end);
  // On an overridden frame the narrower portion is the one matched and sealed.
  const Eigen::VectorXd w = talking_poses()[1];
  const Vertices actor = s.actor.evaluate(w), creature = s.creature.evaluate(w);
  const Vertices dv = deformer.deform(actor, creature, 4);
  const oris::importer::LipSyncMetrics m = oris::importer::measure_lip_sync(deformer, actor, creature + dv, 4);
  EXPECT_LT(m.talking_max, 0.5 * per_mm());
  EXPECT_LT(m.sealed_max, 0.2 * per_mm());
  EXPECT_NE(dv, deformer.deform(actor, creature, 2));
}

TEST(LipSyncDeformer, ThreadsGetTheSameAnswer) {
  const Scene& s = scene();
  const oris::importer::LipSyncDeformer deformer(s.actor.neutral, s.creature.neutral, s.actor.triangles, s.desc, {});
  const std::vector<Eigen::VectorXd> poses = talking_poses();
  std::vector<Vertices> alone, threaded(poses.size());
  for (size_t i = 0; i < poses.size(); ++i)
    alone.push_back(deformer.deform(s.actor.evaluate(poses[i]), s.creature.evaluate(poses[i]), static_cast<int>(i)));
  std::vector<std::thread> threads;
  for (size_t i = 0; i < poses.size(); ++i)
    threads.emplace_back([&, i] {
      threaded[i] = deformer.deform(s.actor.evaluate(poses[i]), s.creature.evaluate(poses[i]), static_cast<int>(i));
    });
  for (std::thread& t : threads) t.join();
  for (size_t i = 0; i < poses.size(); ++i) EXPECT_EQ(alone[i], threaded[i]) << i;
}

TEST(LipSyncDeformer, RejectsBadOptionsAndOverrides) {
  const Scene& s = scene();
  oris::importer::LipSyncOptions bad;
  bad.threshold = 0.0;
  EXPECT_THROW(oris::importer::LipSyncDeformer(s.actor.neutral, s.creature.neutral, s.actor.triangles, s.desc, bad),
               oris::importer::InputError);
  EXPECT_THROW(
      oris::importer::LipSyncDeformer(s.actor.neutral, s.creature.neutral, s.actor.triangles, s.desc, {}, {{0, 0, 0.6, 0.9}}),
      oris::importer::InputError);
  EXPECT_THROW(oris::importer::LipSyncDeformer(s.actor.neutral, s.creature.neutral, s.actor.triangles, s.desc, {},
                                     {{0, 4, 0.2, 0.8}, {4, 4, 0.2, 0.8}}),
               oris::importer::InputError);
  const Vertices fewer = s.creature.neutral.topRows(10);
  EXPECT_THROW(oris::importer::LipSyncDeformer(s.actor.neutral, fewer, s.actor.triangles, s.desc, {}), oris::importer::InputError);
}

void write(const std::filesystem::path& p, const std::string& text) { std::ofstream(p) << text; }

TEST(LipSyncDeformer, ReadsEndPointsAndNamesTheFieldOnErrors) {
  const std::filesystem::path dir = oris::test::fresh_temp_dir("lip_end_points");
  const std::string good = (dir / "good.json").string();
  write(good, R"({"format": "oris.lip_end_points", "version": 1, "frames": [
      {"frame": 10, "last_frame": 12, "s_start": 0.2, "s_end": 0.75}, {"frame": 3, "s_start": 0.1, "s_end": 0.9}]})");
  const std::vector<oris::importer::LipEndPoints> e = oris::importer::read_lip_end_points(good);
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0].frame, 3);  // sorted by frame
  EXPECT_EQ(e[0].last_frame, 3);
  EXPECT_EQ(e[1].last_frame, 12);
  EXPECT_EQ(e[1].s_end, 0.75);

  const auto expect_error = [&](const std::string& name, const std::string& text, const std::string& field) {
    const std::string path = (dir / name).string();
    write(path, text);
    try {
      oris::importer::read_lip_end_points(path);
      ADD_FAILURE() << name << ": no error";
    } catch (const oris::importer::InputError& err) {
      EXPECT_EQ(err.file(), path) << name;
      EXPECT_EQ(err.path(), field) << name << ": " << err.what();
    }
  };
  const std::string head = R"({"format": "oris.lip_end_points", "version": 1, "frames": )";
  expect_error("s_end.json", head + R"([{"frame": 1, "s_start": 0.2, "s_end": 0.4}]})", "frames[0].s_end");
  expect_error("s_start.json", head + R"([{"frame": 1, "s_start": -0.1, "s_end": 0.8}]})", "frames[0].s_start");
  expect_error("missing.json", head + R"([{"frame": 1, "s_end": 0.8}]})", "frames[0].s_start");
  expect_error("last.json", head + R"([{"frame": 5, "last_frame": 4, "s_start": 0.2, "s_end": 0.8}]})",
               "frames[0].last_frame");
  expect_error(
      "overlap.json",
      head +
          R"([{"frame": 1, "last_frame": 4, "s_start": 0.2, "s_end": 0.8}, {"frame": 4, "s_start": 0.2, "s_end": 0.8}]})",
      "frames[1].frame");
  expect_error("format.json", R"({"format": "oris.rig", "version": 1, "frames": []})", "format");
  EXPECT_THROW(oris::importer::read_lip_end_points((dir / "absent.json").string()), oris::importer::InputError);
  std::filesystem::remove_all(dir);
}

}  // namespace
