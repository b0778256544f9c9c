// `oris bake` of clips `oris solve` wrote on a procedural shot: the default (compressed) clip bakes to
// the uncompressed solve (`oris solve --pc2`) within the corrective tolerance on every vertex of every
// frame, `--portable` (the morph targets alone, what a plain glTF viewer shows) within the portable
// tolerance, a raw-codec clip to float precision, `--no-correctives` to the blendshape sum; bad input
// exits 1 naming the file or node, with nothing written. --overrides: a mute and a faded replace give the
// mesh of the weights computed here by hand from formats.md, corrective_amount scales the corrective (0 is
// --no-correctives), an unknown target exits 1 naming it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "oris/gltf/clip.h"
#include "oris/importer/formats/point_cache_io.h"
#include "procedural_shot.h"
#include "run_oris.h"

using namespace oris::importer;

namespace {

namespace fs = std::filesystem;
using oris::test::max_vertex_distance_m;
using oris::test::run_oris;

constexpr int kFirstFrame = 40, kFrames = 8;
constexpr double kToleranceMm = 0.1, kPortableToleranceMm = 0.5;
constexpr double kFloatSlackM = 1e-6;  // float32 positions of about 0.1 m, summed over 60 targets

struct Solved {
  fs::path clip, pc2;
};

struct Fixture {
  oris::test::ProceduralShot shot;
  Solved compressed, raw;
};

Solved solve(const oris::test::ProceduralShot& shot, const std::string& name, const std::vector<std::string>& extra) {
  Solved s{shot.dir / (name + ".glb"), shot.dir / (name + ".pc2")};
  std::vector<std::string> args = {"solve",          "--rig", shot.rig.string(),    "--capture", shot.capture.string(),
                                   "--out",          s.clip.string(), "--pc2", s.pc2.string(), "--threads",
                                   "2",              "--quiet"};
  args.insert(args.end(), extra.begin(), extra.end());
  const auto run = run_oris(args);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  return s;
}

// The shot, solved once with the default codec and once with raw correctives.
const Fixture& fixture() {
  static const Fixture f = [] {
    Fixture k;
    k.shot = oris::test::make_procedural_shot("cli_bake", kFrames, kFirstFrame, 30.0);
    k.compressed = solve(k.shot, "default", {});
    k.raw = solve(k.shot, "raw", {"--corrective-codec", "raw"});
    return k;
  }();
  static const oris::test::RemoveDirIfAllPassed cleanup{f.shot.dir};
  return f;
}

// `oris bake CLIP --node actor --pc2 OUT` plus `extra`; returns the cache (after asserting success).
oris::importer::PointCache bake(const fs::path& clip, const std::string& name, const std::vector<std::string>& extra = {}) {
  const fs::path out = fixture().shot.dir / (name + ".baked.pc2");
  std::vector<std::string> args = {"bake", clip.string(), "--node", "actor", "--pc2", out.string()};
  args.insert(args.end(), extra.begin(), extra.end());
  const auto run = run_oris(args);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  return oris::importer::read_point_cache(out.string());
}

TEST(CliBake, DefaultClipMatchesTheUncompressedSolveWithinTheTolerance) {
  const Fixture& f = fixture();
  const oris::gltf::Clip clip = oris::gltf::read_clip(f.compressed.clip.string());
  ASSERT_TRUE(clip.correctives.has_value());
  EXPECT_EQ(clip.correctives->codec, oris::gltf::CorrectiveCodec::kPcaResidual);
  EXPECT_TRUE(clip.correctives->deltas.empty());
  EXPECT_FALSE(clip.correctives->stream.empty());

  const oris::importer::PointCache solved = oris::importer::read_point_cache(f.compressed.pc2.string());
  const oris::importer::PointCache baked = bake(f.compressed.clip, "default");
  EXPECT_EQ(baked.start_frame, static_cast<float>(kFirstFrame));
  EXPECT_EQ(baked.sample_count, kFrames);
  const double error_m = max_vertex_distance_m(baked, solved);
  std::printf("bake of the default clip vs oris solve --pc2: max %.6f mm (tolerance %.3f mm)\n", error_m * 1e3,
              kToleranceMm);
  EXPECT_LE(error_m, kToleranceMm * 1e-3 + kFloatSlackM);

  // Not vacuous: without the corrective the meshes are further off than the tolerance.
  const double blend_only_m = max_vertex_distance_m(bake(f.compressed.clip, "default_nocorr", {"--no-correctives"}), solved);
  std::printf("blendshapes only vs oris solve --pc2: max %.6f mm\n", blend_only_m * 1e3);
  EXPECT_GT(blend_only_m, 2 * kToleranceMm * 1e-3);
}

TEST(CliBake, PortableMorphTargetsMatchTheSolveWithinThePortableTolerance) {
  const Fixture& f = fixture();
  const oris::gltf::Clip clip = oris::gltf::read_clip(f.compressed.clip.string());
  ASSERT_TRUE(clip.portable.has_value());
  EXPECT_GE(clip.portable->target_deltas.size(), 1u);
  const oris::importer::PointCache baked = bake(f.compressed.clip, "portable", {"--portable"});
  const double error_m = max_vertex_distance_m(baked, oris::importer::read_point_cache(f.compressed.pc2.string()));
  std::printf("bake --portable vs oris solve --pc2: max %.6f mm (tolerance %.3f mm)\n", error_m * 1e3,
              kPortableToleranceMm);
  EXPECT_LE(error_m, kPortableToleranceMm * 1e-3 + kFloatSlackM);
}

TEST(CliBake, RawClipBakesToTheSolveToFloatPrecision) {
  const Fixture& f = fixture();
  const oris::gltf::Clip clip = oris::gltf::read_clip(f.raw.clip.string());
  ASSERT_TRUE(clip.correctives.has_value());
  EXPECT_EQ(clip.correctives->codec, oris::gltf::CorrectiveCodec::kRaw);
  // --pc2 is the uncompressed solve whatever the codec.
  EXPECT_EQ(oris::test::slurp(f.raw.pc2), oris::test::slurp(f.compressed.pc2));
  const double error_m = max_vertex_distance_m(bake(f.raw.clip, "raw"), oris::importer::read_point_cache(f.raw.pc2.string()));
  std::printf("bake of the raw clip vs oris solve --pc2: max %.3g m\n", error_m);
  EXPECT_LE(error_m, 1e-6);
}

TEST(CliBake, NoCorrectivesIsTheBlendshapeSum) {
  const Fixture& f = fixture();
  const oris::gltf::Clip clip = oris::gltf::read_clip(f.compressed.clip.string());
  const oris::importer::PointCache baked = bake(f.compressed.clip, "nocorr", {"--no-correctives"});
  ASSERT_EQ(baked.sample_count, kFrames);
  ASSERT_EQ(static_cast<size_t>(baked.point_count), clip.mesh.vertex_count());
  const size_t targets = clip.mesh.target_count();
  double worst_m = 0.0;
  for (int s = 0; s < kFrames; ++s) {
    for (size_t i = 0; i < clip.mesh.positions.size(); ++i) {
      double x = clip.mesh.positions[i];
      for (size_t t = 0; t < targets; ++t) x += double{clip.weights[s * targets + t]} * clip.mesh.target_deltas[t][i];
      worst_m = std::max(worst_m, std::abs(x - baked.sample(s)[i]));
    }
  }
  EXPECT_LE(worst_m, 1e-6);
}

TEST(CliBake, BadInputExits1NamingTheFileOrNodeAndWritesNothing) {
  const Fixture& f = fixture();
  const fs::path out = f.shot.dir / "refused.pc2";
  const fs::path missing = f.shot.dir / "no_such_clip.glb";
  auto run = run_oris({"bake", missing.string(), "--node", "actor", "--pc2", out.string()});
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find(missing.string()), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(out));

  for (const char* node : {"creature", "nose"}) {
    run = run_oris({"bake", f.compressed.clip.string(), "--node", node, "--pc2", out.string()});
    EXPECT_EQ(run.exit_code, 1) << node << ": " << run.err;
    EXPECT_NE(run.err.find(node), std::string::npos) << run.err;
    EXPECT_NE(run.err.find(f.compressed.clip.string()), std::string::npos) << run.err;
    EXPECT_FALSE(fs::exists(out)) << node;
  }

  // A clip cut short.
  const std::string bytes = oris::test::slurp(f.compressed.clip);
  const fs::path truncated = f.shot.dir / "truncated.glb";
  {
    std::ofstream(truncated, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  }
  run = run_oris({"bake", truncated.string(), "--node", "actor", "--pc2", out.string()});
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find(truncated.string()), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(out));
}

// The overrides file `name`.overrides.json holding `json_text`, in the shot's folder.
fs::path write_overrides_file(const std::string& name, const std::string& json_text) {
  const fs::path path = fixture().shot.dir / (name + ".overrides.json");
  std::ofstream(path) << json_text;
  return path;
}

// The raw clip's sample s with the shape weights `weights` (#T): neutral + sum_t w_t shape_t + corrective_scale
// x the raw corrective, in double.
std::vector<double> expected_raw_mesh(const oris::gltf::Clip& clip, int s, const std::vector<double>& weights,
                                      double corrective_scale) {
  std::vector<double> x(clip.mesh.positions.begin(), clip.mesh.positions.end());
  for (size_t t = 0; t < weights.size(); ++t)
    for (size_t i = 0; i < x.size(); ++i) x[i] += weights[t] * clip.mesh.target_deltas[t][i];
  const std::vector<uint32_t>& vertices = clip.correctives->vertices;
  for (size_t c = 0; c < vertices.size(); ++c)
    for (size_t a = 0; a < 3; ++a)
      x[3 * size_t{vertices[c]} + a] +=
          corrective_scale * clip.correctives->deltas[(size_t(s) * vertices.size() + c) * 3 + a];
  return x;
}

double max_difference(const std::vector<double>& want, const float* got) {
  double worst = 0.0;
  for (size_t i = 0; i < want.size(); ++i) worst = std::max(worst, std::abs(want[i] - double{got[i]}));
  return worst;
}

TEST(CliBake, MuteAndFadedReplaceGiveTheHandComputedWeights) {
  const Fixture& f = fixture();
  const oris::gltf::Clip clip = oris::gltf::read_clip(f.raw.clip.string());
  ASSERT_TRUE(clip.correctives.has_value());
  const std::vector<std::string>& names = clip.mesh.target_names;
  const auto index_of = [&](const std::string& name) {
    return size_t(std::find(names.begin(), names.end(), name) - names.begin());
  };
  const size_t jaw = index_of("jawOpen"), brow = index_of("browInnerUp"), targets = names.size();
  ASSERT_LT(jaw, targets);
  ASSERT_LT(brow, targets);
  const fs::path overrides = write_overrides_file("mute_fade", R"({
    "format": "oris.overrides", "version": 1, "corrective_amount": 1.0,
    "layers": [
      {"name": "no jaw", "node": "actor", "overrides": [{"target": "jawOpen", "mode": "mute"}]},
      {"name": "brow raise", "overrides": [
        {"target": "browInnerUp", "mode": "replace", "value": 0.9, "amount": 0.5, "frames": [42, 46], "fade": [2, 2]}]}
    ]})");
  const oris::importer::PointCache baked = bake(f.raw.clip, "mute_fade", {"--overrides", overrides.string()});
  ASSERT_EQ(baked.sample_count, kFrames);
  // formats.md: frames [42, 46] inclusive, fading in and out over 2 frames: no override before 42 and after
  // 46, 1/3 and 2/3 of it on the two fade frames at each end, all of it on frame 44.
  const double ramp[kFrames] = {0, 0, 1.0 / 3, 2.0 / 3, 1, 2.0 / 3, 1.0 / 3, 0};  // frames 40 .. 47
  double worst = 0.0, moved = 0.0;
  for (int s = 0; s < kFrames; ++s) {
    std::vector<double> w(targets);
    for (size_t t = 0; t < targets; ++t) w[t] = clip.weights[s * targets + t];
    const double solved_brow = w[brow];
    w[jaw] = 0.0;                                      // mute: lerp(w, 0, 1)
    const double a = 0.5 * ramp[s];                    // amount x ramp
    w[brow] = solved_brow + a * (0.9 - solved_brow);   // replace: lerp(w, 0.9, a)
    worst = std::max(worst, max_difference(expected_raw_mesh(clip, s, w, 1.0), baked.sample(s)));
    std::vector<double> unedited(targets);
    for (size_t t = 0; t < targets; ++t) unedited[t] = clip.weights[s * targets + t];
    moved = std::max(moved, max_difference(expected_raw_mesh(clip, s, unedited, 1.0), baked.sample(s)));
  }
  std::printf("bake --overrides (mute + faded replace) vs the hand-computed weights: max %.3g m (the edit moves %.3g m)\n",
              worst, moved);
  EXPECT_LE(worst, 1e-6);
  EXPECT_GT(moved, 1e-4);  // not vacuous
}

TEST(CliBake, CorrectiveAmountScalesTheCorrectiveAndZeroIsNoCorrectives) {
  const Fixture& f = fixture();
  const oris::gltf::Clip clip = oris::gltf::read_clip(f.raw.clip.string());
  const fs::path zero = write_overrides_file("amount0", R"({"format": "oris.overrides", "version": 1,
      "corrective_amount": 0.0, "layers": []})");
  const fs::path half = write_overrides_file("amount_half", R"({"format": "oris.overrides", "version": 1,
      "corrective_amount": 0.5, "layers": []})");
  const oris::importer::PointCache off = bake(f.raw.clip, "amount_nocorr", {"--no-correctives"});
  const oris::importer::PointCache at_zero = bake(f.raw.clip, "amount0", {"--overrides", zero.string()});
  const oris::importer::PointCache at_half = bake(f.raw.clip, "amount_half", {"--overrides", half.string()});
  EXPECT_EQ(max_vertex_distance_m(at_zero, off), 0.0);
  const size_t targets = clip.mesh.target_count();
  double worst = 0.0;
  for (int s = 0; s < kFrames; ++s) {
    const std::vector<double> w(clip.weights.begin() + long(s * targets), clip.weights.begin() + long((s + 1) * targets));
    worst = std::max(worst, max_difference(expected_raw_mesh(clip, s, w, 0.5), at_half.sample(s)));
  }
  EXPECT_LE(worst, 1e-6);
}

TEST(CliBake, OverridesWithAnUnknownTargetOrBadFileExit1NamingItAndWriteNothing) {
  const Fixture& f = fixture();
  const fs::path out = f.shot.dir / "unknown_target.pc2";
  const fs::path unknown = write_overrides_file("unknown_target", R"({"format": "oris.overrides", "version": 1,
      "layers": [{"name": "typo", "overrides": [{"target": "mouthSmile_X", "mode": "mute"}]}]})");
  auto run = run_oris({"bake", f.raw.clip.string(), "--node", "actor", "--pc2", out.string(), "--overrides",
                       unknown.string()});
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find("mouthSmile_X"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find(unknown.string()), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(out));

  const fs::path missing = f.shot.dir / "no_such.overrides.json";
  run = run_oris({"bake", f.raw.clip.string(), "--node", "actor", "--pc2", out.string(), "--overrides",
                  missing.string()});
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find(missing.string()), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(CliBake, UsageErrors) {
  const fs::path dir = oris::test::fresh_temp_dir("cli_bake_usage");
  const fs::path out = dir / "usage.pc2", clip = dir / "clip.glb";
  EXPECT_EQ(run_oris({"bake", "--help"}).exit_code, 0);
  EXPECT_EQ(run_oris({"bake", clip.string(), "--pc2", out.string()}).exit_code, 2);  // no --node
  EXPECT_EQ(run_oris({"bake", clip.string(), "--node", "actor", "--pc2", out.string(), "--portable", "--no-correctives"})
                .exit_code,
            2);
  EXPECT_EQ(run_oris({"bake", clip.string(), "--node", "actor", "--pc2", out.string(), "--portable", "--overrides",
                      "o.json"})
                .exit_code,
            2);
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(dir);
}

}  // namespace
