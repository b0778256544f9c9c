// `oris rig creature RIG.glb --preset wide-mouth --out CREATURE.glb` on the procedural rig, run as a farm
// script would: deterministic bytes, the same topology, a mouth 1.5-1.7x wider corner to corner, a snout,
// finite shapes of a sane size, and a creature description that loads with the creature.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "oris/importer/core/input_error.h"
#include "oris/importer/formats/load_rig.h"
#include "oris/importer/formats/rig_description_io.h"
#include "oris/importer/formats/rig_gltf_io.h"
#include "run_oris.h"

using namespace oris::importer;

namespace {

using oris::test::run_oris;
using oris::test::slurp;

// The procedural face's lip edge, where the lips meet at rest, is its lip contours' candidate 3
// (procedural_face_annotation.cpp: candidates are mouth rings 6..11, the lip edge is ring 9).
constexpr size_t kProceduralLipEdgeCandidate = 3;

struct ActorFiles {
  std::filesystem::path dir;
  std::string glb, desc;
};

ActorFiles make_procedural_actor(const std::string& name) {
  ActorFiles a;
  a.dir = oris::test::fresh_temp_dir(name);
  a.glb = (a.dir / "actor.glb").string();
  a.desc = (a.dir / "actor.rig.json").string();
  EXPECT_EQ(run_oris({"rig", "procedural", "--out", a.glb}).exit_code, 0);
  EXPECT_EQ(run_oris({"rig", "annotate", a.glb, "--preset", "procedural", "--out", a.desc}).exit_code, 0);
  return a;
}

double corner_distance(const oris::importer::Vertices& V, const oris::importer::RigDescription& desc, size_t candidate) {
  const std::vector<int>& chain = desc.contours.at("lip_upper").candidates.at(candidate).vertices;
  return (V.row(chain.front()) - V.row(chain.back())).norm();
}

TEST(CliRigCreature, WideMouthCreatureOfTheProceduralRig) {
  const ActorFiles actor_files = make_procedural_actor("rig_creature");
  const auto first_dir = actor_files.dir / "one", second_dir = actor_files.dir / "two";
  std::filesystem::create_directories(first_dir);
  std::filesystem::create_directories(second_dir);
  const std::string first = (first_dir / "creature.glb").string(), second = (second_dir / "creature.glb").string();
  const auto run = run_oris({"rig", "creature", actor_files.glb, "--preset", "wide-mouth", "--out", first, "--quiet"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("ratio"), std::string::npos) << run.out;
  ASSERT_EQ(
      run_oris({"rig", "creature", actor_files.glb, "--preset", "wide-mouth", "--out", second, "--quiet"}).exit_code,
      0);
  EXPECT_TRUE(slurp(first) == slurp(second)) << "two runs, identical bytes";
  EXPECT_TRUE(slurp(first_dir / "creature.rig.json") == slurp(second_dir / "creature.rig.json"));

  const oris::importer::BlendshapeRig actor = oris::importer::load_rig_gltf(actor_files.glb);
  const oris::importer::RigDescription actor_desc = oris::importer::read_rig_description(actor_files.desc);
  const oris::importer::LoadedRig creature = oris::importer::load_rig((first_dir / "creature.rig.json").string());
  ASSERT_EQ(creature.rig.vertex_count(), actor.vertex_count());
  EXPECT_EQ(creature.rig.triangles, actor.triangles);
  EXPECT_EQ(creature.rig.shape_names, actor.shape_names);
  EXPECT_DOUBLE_EQ(creature.rig.unit_m, actor.unit_m);
  EXPECT_EQ(creature.description.fixed_vertices, actor_desc.fixed_vertices) << "the annotation carries over";
  EXPECT_EQ(creature.description.markers.size(), actor_desc.markers.size());

  const double ratio = corner_distance(creature.rig.neutral, creature.description, kProceduralLipEdgeCandidate) /
                       corner_distance(actor.neutral, actor_desc, kProceduralLipEdgeCandidate);
  EXPECT_GE(ratio, 1.5);
  EXPECT_LE(ratio, 1.7);
  RecordProperty("mouth_corner_ratio", oris::importer::message_number(ratio));
  for (size_t c = 0; c < actor_desc.contours.at("lip_upper").candidates.size(); ++c) {  // every lip line
    const double r =
        corner_distance(creature.rig.neutral, creature.description, c) / corner_distance(actor.neutral, actor_desc, c);
    EXPECT_GE(r, 1.5) << "candidate " << c;
    EXPECT_LE(r, 1.7) << "candidate " << c;
  }

  // The snout: the mouth region comes forward, the border of the face stays put.
  double forward = 0.0;
  for (int v : actor_desc.regions.at("mouth"))
    forward = std::max(forward, creature.rig.neutral(v, 2) - actor.neutral(v, 2));
  EXPECT_GT(forward, 0.5) << "rig units (cm)";
  for (int v : actor_desc.fixed_vertices)
    EXPECT_LT((creature.rig.neutral.row(v) - actor.neutral.row(v)).norm(), 1e-3) << v;

  // Finite shapes that move where and about as much as the actor's.
  for (int s = 0; s < actor.shape_count(); ++s) {
    const oris::importer::Vertices& a = actor.deltas[static_cast<size_t>(s)];
    const oris::importer::Vertices& c = creature.rig.deltas[static_cast<size_t>(s)];
    ASSERT_TRUE(c.allFinite()) << actor.shape_names[static_cast<size_t>(s)];
    const double actor_max = a.rowwise().norm().maxCoeff(), creature_max = c.rowwise().norm().maxCoeff();
    EXPECT_LE(creature_max, 2.5 * actor_max + 1e-4) << actor.shape_names[static_cast<size_t>(s)];
    if (actor_max > 0.05) {
      EXPECT_GE(creature_max, 0.3 * actor_max) << actor.shape_names[static_cast<size_t>(s)];
    }
  }
  std::filesystem::remove_all(actor_files.dir);
}

TEST(CliRigCreature, BadInputAndUsage) {
  const auto dir = oris::test::fresh_temp_dir("rig_creature_bad");
  const std::string glb = (dir / "actor.glb").string(), out = (dir / "creature.glb").string();
  ASSERT_EQ(run_oris({"rig", "procedural", "--out", glb}).exit_code, 0);
  // No description beside the rig: exit 1 naming it, nothing written.
  const auto missing = run_oris({"rig", "creature", glb, "--preset", "wide-mouth", "--out", out});
  EXPECT_EQ(missing.exit_code, 1) << missing.err;
  EXPECT_NE(missing.err.find("actor.rig.json"), std::string::npos) << missing.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_EQ(run_oris({"rig", "creature", glb, "--preset", "shark", "--out", out}).exit_code, 2);
  EXPECT_EQ(run_oris({"rig", "creature", glb, "--out", out}).exit_code, 2) << "--preset is required";
  EXPECT_EQ(run_oris({"rig", "creature", glb, "--preset", "wide-mouth", "--out", out, "--mouth-ratio", "3"}).exit_code,
            2);
  const auto help = run_oris({"rig", "creature", "--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--preset"), std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
