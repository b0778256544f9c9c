// retarget_clip on ICT-FaceKit (26,719 vertices, 53 shapes): a 12-frame clip made here (weights a
// smooth motion of every shape, raw correctives a smooth 0.5 mm field on the description's corrective
// vertices) retargeted onto ICT itself plays, through the runtime (loader + Player, both nodes of one
// .glb), the actor's meshes to 1e-5 m on every vertex of every frame; onto the wide-mouth creature (a
// bare neutral: every shape transferred) the creature node plays, finite, millimetres away from the actor
// around the mouth, with its corrective carried over (its largest displacement within 2x the actor's).
#include <gtest/gtest.h>

#include <cmath>

#include "oris/gltf/clip.h"
#include "oris/importer/retarget/clip_retarget.h"
#include "oris/importer/rig/creature_sculpt.h"
#include "oris/importer/core/input_error.h"
#include "oris/importer/formats/load_rig.h"
#include "oris/importer/formats/rig_description_io.h"
#include "oris/importer/formats/rig_gltf_io.h"
#include "oris/loader/load_clip.h"
#include "oris/runtime/player.h"
#include "test_data.h"

using namespace oris::importer;

namespace {

constexpr int kFrames = 12;

const oris::importer::LoadedRig& ict() {
  static const oris::importer::LoadedRig loaded = oris::importer::load_rig(oris::test::build_data_dir() + "/ict/ict.rig.json");
  return loaded;
}

// The actor clip (metres).
oris::gltf::Clip actor_clip() {
  const oris::importer::BlendshapeRig& rig = ict().rig;
  oris::gltf::Clip clip;
  clip.mesh = oris::importer::rig_gltf_mesh(rig, rig.unit_m, "actor", "ict.rig.json");
  clip.mesh.unit_m = 1.0;
  clip.fps = 30.0;
  clip.time_origin_frame = clip.start_frame = 1;
  clip.frame_count = kFrames;
  for (int f = 0; f < kFrames; ++f)
    for (int k = 0; k < rig.shape_count(); ++k)
      clip.weights.push_back(float(0.5 + 0.5 * std::sin(0.4 * f + 1.3 * k)));
  oris::gltf::ClipCorrectives& c = clip.correctives.emplace();
  if (const auto& chosen = ict().description.corrective_vertices)
    for (int v : *chosen) c.vertices.push_back(uint32_t(v));
  if (c.vertices.empty())
    for (int v = 0; v < rig.vertex_count(); ++v) c.vertices.push_back(uint32_t(v));
  for (int f = 0; f < kFrames; ++f)
    for (uint32_t v : c.vertices)
      for (int a = 0; a < 3; ++a)
        c.deltas.push_back(float(5e-4 * std::sin(0.3 * f + 30.0 * rig.neutral(v, (a + 1) % 3) * rig.unit_m + a)));
  return clip;
}

// Every frame of both nodes of `clip` (actor + `creature`) played by the runtime: [node][frame] #V x 3.
std::vector<std::vector<std::vector<float>>> play(oris::gltf::Clip clip, oris::gltf::ClipNode creature) {
  clip.more_nodes = {std::move(creature)};
  const auto runtime_clip = oris::loader::load_clip_from_memory(oris::gltf::encode_clip_glb(clip), "ict_clip.glb");
  std::vector<std::vector<std::vector<float>>> meshes(2);
  for (size_t n = 0; n < 2; ++n) {
    oris::runtime::Player player(runtime_clip, n);
    for (int i = 0; i < kFrames; ++i) {
      std::vector<float> positions(runtime_clip->node(n).vertex_count() * 3);
      EXPECT_TRUE(player.evaluate((clip.start_frame + i - clip.time_origin_frame) / clip.fps,
                                  oris::runtime::StridedSpan<float>::packed(oris::runtime::Span<float>(positions))));
      meshes[n].push_back(std::move(positions));
    }
  }
  return meshes;
}

double max_distance(const std::vector<float>& a, const std::vector<float>& b) {
  double worst = 0.0;
  for (size_t i = 0; i + 2 < a.size(); i += 3)
    worst = std::max(worst, std::hypot(double(a[i]) - b[i], double(a[i + 1]) - b[i + 1], double(a[i + 2]) - b[i + 2]));
  return worst;
}

TEST(RetargetClipIct, OntoItselfThroughTheRuntimeReproducesTheActor) {
  ORIS_REQUIRE_PATH(oris::test::build_data_dir() + "/ict/ict.rig.json");
  const oris::gltf::Clip clip = actor_clip();
  oris::importer::ClipRetargetOptions options;
  options.threads = 2;
  options.actor_description = &ict().description;
  const oris::importer::ClipRetargetResult r = oris::importer::retarget_clip(clip, ict().rig, "actor.glb", "ict.glb", options);
  EXPECT_EQ(r.shapes_from_creature, 53);
  ASSERT_TRUE(r.creature.correctives.has_value());
  const auto meshes = play(clip, r.creature);
  double worst = 0.0;
  for (int i = 0; i < kFrames; ++i) worst = std::max(worst, max_distance(meshes[0][size_t(i)], meshes[1][size_t(i)]));
  RecordProperty("worst_self_retarget_error_m", oris::importer::message_number(worst));
  EXPECT_LT(worst, 1e-5);
}

TEST(RetargetClipIct, TheWideMouthCreaturePlaysAndDiffers) {
  ORIS_REQUIRE_PATH(oris::test::build_data_dir() + "/ict/ict.rig.json");
  const oris::importer::BlendshapeRig& rig = ict().rig;
  oris::importer::BlendshapeRig creature;
  creature.neutral = oris::importer::sculpt_wide_mouth(rig.neutral, ict().description, "ict.rig.json").neutral;
  creature.triangles = rig.triangles;
  creature.unit_m = rig.unit_m;
  const oris::gltf::Clip clip = actor_clip();
  oris::importer::ClipRetargetOptions options;
  options.threads = 2;
  options.actor_description = &ict().description;
  const oris::importer::ClipRetargetResult r = oris::importer::retarget_clip(clip, creature, "actor.glb", "creature.glb", options);
  EXPECT_EQ(r.shapes_transferred, 53);
  ASSERT_TRUE(r.creature.correctives.has_value());
  EXPECT_GT(r.largest_corrective_mm, 0.1);
  EXPECT_LT(r.largest_corrective_mm, 2 * 0.5 * std::sqrt(3.0));  // the actor's field is at most 0.87 mm
  const auto meshes = play(clip, r.creature);
  double apart = 0.0;
  for (int i = 0; i < kFrames; ++i) {
    for (float x : meshes[1][size_t(i)]) ASSERT_TRUE(std::isfinite(x));
    apart = std::max(apart, max_distance(meshes[0][size_t(i)], meshes[1][size_t(i)]));
  }
  EXPECT_GT(apart, 5e-3);  // the snout and the wider mouth
  RecordProperty("factor_s", oris::importer::message_number(r.factor_s));
  RecordProperty("correctives_s", oris::importer::message_number(r.correctives_s));
}

TEST(RetargetClipIct, AnotherTopologyIsAnError) {
  ORIS_REQUIRE_PATH(oris::test::build_data_dir() + "/ict/ict.rig.json");
  oris::importer::BlendshapeRig creature = ict().rig;
  std::swap(creature.triangles(100, 0), creature.triangles(100, 1));  // one triangle turned over
  EXPECT_THROW(oris::importer::retarget_clip(actor_clip(), creature, "actor.glb", "creature.glb"), oris::importer::InputError);
}

}  // namespace
