// `oris retarget` on a procedural shot: retargeting the actor's clip onto the actor's own rig
// gives a creature node whose runtime bake is the actor's bake to 1e-5 m on every vertex of every frame
// (raw correctives, and with the default pca_residual codec within the tolerance plus that); the
// wide-mouth creature of `oris rig creature` plays in the runtime (bake --node creature), moves from
// frame to frame and differs from the actor by millimetres where the sculpt differs; the output keeps the
// actor node byte for byte in meaning (its bake is unchanged); a creature of another vertex count or
// triangle list is an error naming both files with nothing written; `oris merge` refuses two-node clips;
// `oris inspect` lists both nodes.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "oris/gltf/clip.h"
#include "oris/gltf/gltf_mesh.h"
#include "oris/importer/formats/point_cache_io.h"
#include "procedural_shot.h"
#include "run_oris.h"

using namespace oris::importer;

namespace {

namespace fs = std::filesystem;
using oris::test::max_vertex_distance_m;
using oris::test::run_oris;

constexpr int kFirstFrame = 30, kFrames = 6;

// The shot and its raw-codec solve; the default solve and the creature rig are made when a test asks
// (each test runs in its own process).
struct Fixture {
  oris::test::ProceduralShot shot;
  fs::path actor_glb, raw_clip;
};

fs::path solve(const oris::test::ProceduralShot& shot, const std::string& name, const std::vector<std::string>& extra) {
  const fs::path out = shot.dir / (name + ".glb");
  std::vector<std::string> args = {"solve", "--rig",   shot.rig.string(), "--capture", shot.capture.string(),
                                   "--out", out.string(), "--threads", "2", "--quiet"};
  args.insert(args.end(), extra.begin(), extra.end());
  const auto run = run_oris(args);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  return out;
}

const Fixture& fixture() {
  static const Fixture f = [] {
    Fixture k;
    k.shot = oris::test::make_procedural_shot("cli_retarget", kFrames, kFirstFrame, 30.0);
    k.actor_glb = k.shot.dir / "procedural.glb";  // the rig the shot was made from
    k.raw_clip = solve(k.shot, "raw", {"--corrective-codec", "raw"});
    return k;
  }();
  static const oris::test::RemoveDirIfAllPassed cleanup{f.shot.dir};
  return f;
}

// The shot solved with the default codec (pca_residual, portable targets).
const fs::path& default_clip() {
  static const fs::path clip = solve(fixture().shot, "default", {});
  return clip;
}

// The wide-mouth creature of the actor's rig (`oris rig creature`).
const fs::path& creature_glb() {
  static const fs::path creature = [] {
    const Fixture& f = fixture();
    const fs::path out = f.shot.dir / "creature.glb";
    const auto run = run_oris({"rig", "creature", f.actor_glb.string(), "--preset", "wide-mouth", "--out", out.string(),
                               "--rig-description", f.shot.rig.string(), "--quiet"});
    EXPECT_EQ(run.exit_code, 0) << run.err;
    return out;
  }();
  return creature;
}

fs::path retarget(const fs::path& clip, const fs::path& creature, const std::string& name,
                  const std::vector<std::string>& extra = {}) {
  const fs::path out = fixture().shot.dir / (name + ".glb");
  std::vector<std::string> args = {"retarget", "--clip",  clip.string(), "--creature", creature.string(),
                                   "--out",    out.string(), "--threads", "2", "--quiet"};
  args.insert(args.end(), extra.begin(), extra.end());
  const auto run = run_oris(args);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  return out;
}

oris::importer::PointCache bake(const fs::path& clip, const std::string& node) {
  const fs::path out = fixture().shot.dir / (clip.stem().string() + "." + node + ".pc2");
  const auto run = run_oris({"bake", clip.string(), "--node", node, "--pc2", out.string(), "--quiet"});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  return oris::importer::read_point_cache(out.string());
}

TEST(CliRetarget, OntoTheActorItselfReproducesTheActorsBakeRaw) {
  const Fixture& f = fixture();
  const fs::path self = retarget(f.raw_clip, f.actor_glb, "self_raw", {"--no-lip-sync"});
  const oris::importer::PointCache actor = bake(self, "actor"), creature = bake(self, "creature");
  ASSERT_EQ(actor.sample_count, kFrames);
  EXPECT_LT(max_vertex_distance_m(creature, actor), 1e-5);
  // The actor node is the input clip's.
  EXPECT_EQ(max_vertex_distance_m(actor, bake(f.raw_clip, "actor")), 0.0);
  // The correctives were transferred, not dropped: without them the bakes differ by more.
  const oris::gltf::Clip clip = oris::gltf::read_clip(self.string());
  ASSERT_EQ(clip.node_count(), 2u);
  ASSERT_TRUE(clip.more_nodes[0].correctives.has_value());
  EXPECT_EQ(clip.more_nodes[0].correctives->codec, oris::gltf::CorrectiveCodec::kRaw);
}

TEST(CliRetarget, OntoTheActorItselfWithTheLipSyncDeformerStillReproducesTheActor) {
  const Fixture& f = fixture();
  // The rig description comes from the clip's provenance (the solve's --rig).
  const fs::path self = retarget(f.raw_clip, f.actor_glb, "self_lips");
  EXPECT_LT(max_vertex_distance_m(bake(self, "creature"), bake(self, "actor")), 1e-5);
}

TEST(CliRetarget, CompressedClipRetargetsWithinTheActorsTolerance) {
  const Fixture& f = fixture();
  const fs::path self = retarget(default_clip(), f.actor_glb, "self_default", {"--no-lip-sync"});
  const oris::gltf::Clip clip = oris::gltf::read_clip(self.string());
  ASSERT_EQ(clip.node_count(), 2u);
  ASSERT_TRUE(clip.more_nodes[0].correctives.has_value());
  EXPECT_EQ(clip.more_nodes[0].correctives->codec, oris::gltf::CorrectiveCodec::kPcaResidual);
  EXPECT_EQ(clip.more_nodes[0].correctives->tolerance_mm, clip.correctives->tolerance_mm);
  EXPECT_EQ(clip.more_nodes[0].portable.has_value(), clip.portable.has_value());
  // Creature vs actor: the creature's encode error (<= the tolerance) and the dropped small vertices.
  const double bound_m = (clip.correctives->tolerance_mm * 1.05 + 0.01) * 1e-3;
  EXPECT_LT(max_vertex_distance_m(bake(self, "creature"), bake(self, "actor")), bound_m);
}

TEST(CliRetarget, TheWideMouthCreaturePlaysAndDiffersFromTheActor) {
  const Fixture& f = fixture();
  const fs::path out = retarget(f.raw_clip, creature_glb(), "creature_clip");
  const oris::importer::PointCache actor = bake(out, "actor"), creature = bake(out, "creature");
  ASSERT_EQ(creature.sample_count, kFrames);
  EXPECT_EQ(creature.start_frame, float(kFirstFrame));
  EXPECT_GT(max_vertex_distance_m(creature, actor), 2e-3);  // the mouth is 1.6x wider, with a snout
  // It moves as the actor does: its largest change from the first frame is comparable to the actor's.
  const auto moved = [](const oris::importer::PointCache& c) {
    double most = 0.0;
    const size_t floats = size_t(c.point_count) * 3;
    for (size_t s = 1; s < size_t(c.sample_count); ++s)
      for (size_t i = 0; i < floats; ++i)
        most = std::max(most, std::abs(double(c.positions[s * floats + i]) - c.positions[i]));
    return most;
  };
  EXPECT_GT(moved(actor), 1e-4);
  EXPECT_GT(moved(creature), 0.5 * moved(actor));
  // Its shapes are the creature rig's own (same names), its correctives transferred.
  const oris::gltf::Clip clip = oris::gltf::read_clip(out.string());
  const oris::gltf::GltfMesh rig = oris::gltf::read_gltf_mesh(creature_glb().string());
  ASSERT_EQ(clip.node_count(), 2u);
  EXPECT_EQ(clip.more_nodes[0].mesh.target_names, clip.mesh.target_names);
  EXPECT_EQ(clip.more_nodes[0].weights, clip.weights);
  EXPECT_TRUE(clip.more_nodes[0].correctives.has_value());
  const nlohmann::json provenance = nlohmann::json::parse(clip.provenance_json);
  EXPECT_EQ(provenance["retargeted"]["shapes_from_creature"], rig.target_count());
  // `oris inspect` lists both nodes.
  const auto inspect = run_oris({"inspect", out.string()});
  EXPECT_EQ(inspect.exit_code, 0) << inspect.err;
  EXPECT_NE(inspect.out.find("node actor"), std::string::npos) << inspect.out;
  EXPECT_NE(inspect.out.find("node creature"), std::string::npos) << inspect.out;
  const auto json = run_oris({"inspect", out.string(), "--json"});
  EXPECT_EQ(nlohmann::json::parse(json.out)["nodes"].size(), 2u);
}

// The creature corrective of sample s of `clip` on every vertex (#V x 3, metres; zero off its vertex set).
std::vector<float> creature_corrective(const oris::gltf::Clip& clip, int s) {
  const oris::gltf::ClipNode& creature = clip.node(1);
  const oris::gltf::ClipCorrectiveDecoder decoder(creature, clip.frame_count);
  const std::vector<float> deltas = decoder.decode(s);
  std::vector<float> full(creature.mesh.positions.size(), 0.0f);
  for (size_t j = 0; j < creature.correctives->vertices.size(); ++j)
    for (size_t c = 0; c < 3; ++c) full[3 * creature.correctives->vertices[j] + c] = deltas[3 * j + c];
  return full;
}

TEST(CliRetarget, LipEndPointsChangeOnlyTheirFrames) {
  const Fixture& f = fixture();
  const fs::path ends = f.shot.dir / "ends_ok.json";
  std::ofstream(ends) << R"({"format": "oris.lip_end_points", "version": 1,
                            "frames": [{"frame": 32, "last_frame": 33, "s_start": 0.4, "s_end": 0.6}]})";
  const oris::gltf::Clip plain = oris::gltf::read_clip(retarget(f.raw_clip, creature_glb(), "lips_plain").string());
  const oris::gltf::Clip moved = oris::gltf::read_clip(
      retarget(f.raw_clip, creature_glb(), "lips_ends", {"--lip-end-points", ends.string()}).string());
  ASSERT_EQ(plain.node_count(), 2u);
  ASSERT_EQ(moved.node_count(), 2u);
  ASSERT_TRUE(plain.node(1).correctives && moved.node(1).correctives);
  for (int s = 0; s < kFrames; ++s) {
    const std::vector<float> a = creature_corrective(plain, s), b = creature_corrective(moved, s);
    double most = 0.0;
    for (size_t i = 0; i < a.size(); ++i) most = std::max(most, std::abs(double(a[i]) - double(b[i])));
    const int frame = kFirstFrame + s;
    if (frame == 32 || frame == 33)
      EXPECT_GT(most, 1e-6) << "frame " << frame;  // a narrower talking portion there
    else
      EXPECT_EQ(most, 0.0) << "frame " << frame;
  }
}

TEST(CliRetarget, AnotherTopologyIsAnErrorNamingBothFiles) {
  const Fixture& f = fixture();
  oris::gltf::GltfMesh mesh = oris::gltf::read_gltf_mesh(f.actor_glb.string());
  // Another triangle list: one triangle's corners in another order.
  std::swap(mesh.indices[3], mesh.indices[4]);
  const fs::path reordered = f.shot.dir / "reordered.glb";
  std::ofstream(reordered, std::ios::binary) << oris::gltf::encode_rig_glb(mesh);
  // Another vertex count: one vertex fewer (and the triangles that used it gone).
  oris::gltf::GltfMesh fewer = oris::gltf::read_gltf_mesh(f.actor_glb.string());
  const uint32_t last = uint32_t(fewer.vertex_count() - 1);
  fewer.positions.resize(fewer.positions.size() - 3);
  std::vector<uint32_t> kept;
  for (size_t t = 0; t + 2 < fewer.indices.size(); t += 3)
    if (fewer.indices[t] != last && fewer.indices[t + 1] != last && fewer.indices[t + 2] != last)
      kept.insert(kept.end(), fewer.indices.begin() + long(t), fewer.indices.begin() + long(t + 3));
  fewer.indices = kept;
  for (auto& d : fewer.target_deltas) d.resize(d.size() - 3);
  const fs::path smaller = f.shot.dir / "smaller.glb";
  std::ofstream(smaller, std::ios::binary) << oris::gltf::encode_rig_glb(fewer);

  for (const auto& [creature, field] : {std::pair{reordered, std::string("triangles[1]")},
                                        std::pair{smaller, std::string("neutral")}}) {
    const fs::path out = f.shot.dir / "wrong.glb";
    const auto run = run_oris({"retarget", "--clip", f.raw_clip.string(), "--creature", creature.string(), "--out",
                               out.string(), "--quiet"});
    EXPECT_EQ(run.exit_code, 1) << run.err;
    EXPECT_NE(run.err.find(creature.string()), std::string::npos) << run.err;
    EXPECT_NE(run.err.find(f.raw_clip.string()), std::string::npos) << run.err;
    EXPECT_NE(run.err.find(field), std::string::npos) << run.err;
    EXPECT_FALSE(fs::exists(out));
  }
}

TEST(CliRetarget, BadInputIsAClearError) {
  const Fixture& f = fixture();
  const fs::path out = f.shot.dir / "bad.glb";
  // No rig description to be found for the lip-sync deformer.
  const auto no_rig = run_oris({"retarget", "--clip", f.raw_clip.string(), "--creature", f.actor_glb.string(),
                                "--out", out.string(), "--rig", (f.shot.dir / "missing.rig.json").string()});
  EXPECT_EQ(no_rig.exit_code, 1) << no_rig.err;
  EXPECT_NE(no_rig.err.find("missing.rig.json"), std::string::npos) << no_rig.err;
  // A malformed end-point file.
  const fs::path end_points = f.shot.dir / "ends.json";
  std::ofstream(end_points) << R"({"format": "oris.lip_end_points", "version": 1, "frames": [{"frame": 31}]})";
  const auto bad_ends = run_oris({"retarget", "--clip", f.raw_clip.string(), "--creature", f.actor_glb.string(),
                                  "--out", out.string(), "--lip-end-points", end_points.string()});
  EXPECT_EQ(bad_ends.exit_code, 1) << bad_ends.err;
  EXPECT_NE(bad_ends.err.find("ends.json"), std::string::npos) << bad_ends.err;
  EXPECT_FALSE(fs::exists(out));
  // Usage errors exit 2.
  EXPECT_EQ(run_oris({"retarget", "--clip", f.raw_clip.string(), "--creature", f.actor_glb.string(), "--out",
                      out.string(), "--threads", "0"})
                .exit_code,
            2);
}

TEST(CliRetarget, MergeRefusesATwoNodeClip) {
  const Fixture& f = fixture();
  const fs::path self = retarget(f.raw_clip, f.actor_glb, "self_for_merge", {"--no-lip-sync"});
  const fs::path out = f.shot.dir / "merged.glb";
  const auto run = run_oris({"merge", self.string(), "--out", out.string()});
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find("retarget"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
