// Clips seen by tools outside the project, through the npm packages that
// scripts/install-deps.sh installs into tests/interop/node_modules: the Khronos glTF validator reports 0
// errors and 0 warnings on a default (compressed, portable) clip, on a raw-codec clip and on a two-node clip
// (`oris retarget`: actor and creature), and a node script built on @gltf-transform/core
// (tests/interop/sample_clip.mjs: its own LINEAR sampling of the weights animation, POSITION + sum_k w_k
// target_k in float64) shows the same meshes as `oris bake --portable` to 1e-6 m on every vertex, the
// creature node too. Without node or the packages the tests skip and say so; with ORIS_REQUIRE_DATA=1
// (.ci/run) they fail instead.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>

#include "oris/gltf/clip.h"
#include "oris/importer/formats/point_cache_io.h"
#include "procedural_shot.h"
#include "run_oris.h"
#include "test_data.h"

using namespace oris::importer;

namespace {

namespace fs = std::filesystem;
using oris::test::run_oris;
using oris::test::shell_quote;
using oris::test::slurp;

constexpr int kFirstFrame = 7, kFrames = 7;

const fs::path kInterop = fs::path(ORIS_SOURCE_DIR) / "tests" / "interop";

// The node executable: $ORIS_NODE, else `node` on PATH; empty when there is none.
std::string node_exe() {
  if (const char* e = std::getenv("ORIS_NODE"); e && *e) return e;
  if (const char* path = std::getenv("PATH"))
    for (std::string rest = path; !rest.empty();) {
      const size_t colon = rest.find(':');
      const std::string dir = rest.substr(0, colon);
      rest = colon == std::string::npos ? "" : rest.substr(colon + 1);
      const fs::path candidate = fs::path(dir.empty() ? "." : dir) / "node";
      if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
    }
  return "";
}

// Why the npm tests cannot run here, or "" when they can.
std::string npm_missing() {
  if (node_exe().empty()) return "node is not installed (scripts/install-deps.sh installs Debian's nodejs)";
  for (const char* package : {"gltf-validator", "@gltf-transform/core"})
    if (!fs::exists(kInterop / "node_modules" / package / "package.json"))
      return (kInterop / "node_modules" / package).string() +
             " is missing (scripts/install-deps.sh runs npm ci --prefix tests/interop)";
  return "";
}

#define ORIS_REQUIRE_NPM()                                                              \
  do {                                                                                  \
    const std::string oris_npm_missing_ = npm_missing();                                \
    if (!oris_npm_missing_.empty()) {                                                   \
      if (::oris::test::data_required()) {                                              \
        FAIL() << "ORIS_REQUIRE_DATA=1 but " << oris_npm_missing_;                      \
      } else {                                                                          \
        GTEST_SKIP() << "npm interop tests skipped: " << oris_npm_missing_;             \
      }                                                                                 \
    }                                                                                   \
  } while (0)

// `node SCRIPT ARGS...` with stdout and stderr captured.
oris::test::OrisRun run_node(const std::string& script, const std::vector<std::string>& args) {
  const fs::path dir = fs::temp_directory_path();
  const std::string tag = "oris_node_" + std::to_string(::getpid());
  const fs::path out_file = dir / (tag + ".out"), err_file = dir / (tag + ".err");
  std::string command = shell_quote(node_exe()) + " " + shell_quote((kInterop / script).string());
  for (const std::string& a : args) command += " " + shell_quote(a);
  command += " </dev/null >" + shell_quote(out_file.string()) + " 2>" + shell_quote(err_file.string());
  const int status = std::system(command.c_str());
  oris::test::OrisRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
  run.out = slurp(out_file);
  run.err = slurp(err_file);
  fs::remove(out_file);
  fs::remove(err_file);
  return run;
}

struct Fixture {
  oris::test::ProceduralShot shot;
  fs::path compressed, raw;
};

// A short procedural shot solved with the default codec (pca_residual, portable targets) and with raw
// correctives.
const Fixture& fixture() {
  static const Fixture f = [] {
    Fixture k;
    k.shot = oris::test::make_procedural_shot("interop_npm", kFrames, kFirstFrame, 30.0);
    k.compressed = k.shot.dir / "default.glb";
    k.raw = k.shot.dir / "raw.glb";
    for (const auto& [out, extra] : {std::pair{k.compressed, std::vector<std::string>{}},
                                     std::pair{k.raw, std::vector<std::string>{"--corrective-codec", "raw"}}}) {
      std::vector<std::string> args = {"solve",     "--rig", k.shot.rig.string(), "--capture", k.shot.capture.string(),
                                       "--out",     out.string(), "--threads",    "2",          "--quiet"};
      args.insert(args.end(), extra.begin(), extra.end());
      const auto run = run_oris(args);
      EXPECT_EQ(run.exit_code, 0) << run.err;
    }
    return k;
  }();
  static const oris::test::RemoveDirIfAllPassed cleanup{f.shot.dir};
  return f;
}

// The compressed clip retargeted onto the rig's wide-mouth creature: nodes actor and creature.
const fs::path& two_node_clip() {
  static const fs::path clip = [] {
    const Fixture& k = fixture();
    const fs::path creature = k.shot.dir / "creature.glb", out = k.shot.dir / "two_nodes.glb";
    const auto sculpt = run_oris({"rig", "creature", (k.shot.dir / "procedural.glb").string(), "--preset",
                                  "wide-mouth", "--out", creature.string(), "--rig-description", k.shot.rig.string(),
                                  "--quiet"});
    EXPECT_EQ(sculpt.exit_code, 0) << sculpt.err;
    const auto retarget = run_oris({"retarget", "--clip", k.compressed.string(), "--creature", creature.string(),
                                    "--out", out.string(), "--threads", "2", "--quiet"});
    EXPECT_EQ(retarget.exit_code, 0) << retarget.err;
    return out;
  }();
  return clip;
}

TEST(InteropNpm, GltfValidatorReportsNoErrorsOrWarnings) {
  ORIS_REQUIRE_NPM();
  const Fixture& f = fixture();
  for (const fs::path& clip : {f.compressed, f.raw, two_node_clip()}) {
    const auto run = run_node("validate.mjs", {clip.string()});
    std::printf("%s", run.out.c_str());
    EXPECT_EQ(run.exit_code, 0) << run.out << run.err;
    EXPECT_NE(run.out.find(": 0 errors, 0 warnings"), std::string::npos) << run.out << run.err;
  }
  // The validator does find problems: the same clip with its first accessor claiming 10x its count.
  const std::string bytes = slurp(f.raw);
  ASSERT_GT(bytes.size(), 20u);
  uint32_t json_length = 0;
  std::memcpy(&json_length, bytes.data() + 12, 4);
  ASSERT_LE(20u + json_length, bytes.size());
  nlohmann::json doc = nlohmann::json::parse(bytes.substr(20, json_length));
  doc["accessors"][0]["count"] = doc["accessors"][0]["count"].get<int>() * 10;
  std::string text = doc.dump();
  while (text.size() % 4) text += ' ';
  const std::string bin_chunk = bytes.substr(20 + json_length);  // length, type, data
  const auto u32 = [](uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
  const std::string glb = bytes.substr(0, 8) + u32(static_cast<uint32_t>(12 + 8 + text.size() + bin_chunk.size())) +
                          u32(static_cast<uint32_t>(text.size())) + bytes.substr(16, 4) + text + bin_chunk;
  const fs::path broken = f.shot.dir / "broken.glb";
  std::ofstream(broken, std::ios::binary) << glb;
  const auto run = run_node("validate.mjs", {broken.string()});
  EXPECT_EQ(run.exit_code, 1) << run.out << run.err;
}

TEST(InteropNpm, GltfTransformSamplingMatchesOrisBakePortable) {
  ORIS_REQUIRE_NPM();
  const Fixture& f = fixture();
  const oris::gltf::Clip clip = oris::gltf::read_clip(f.compressed.string());
  ASSERT_TRUE(clip.portable.has_value()) << "the default solve writes portable targets";
  const size_t vertices = clip.mesh.vertex_count();
  const size_t all_targets = clip.mesh.target_count() + clip.portable->target_deltas.size();

  const fs::path baked = f.shot.dir / "portable.pc2";
  const auto bake = run_oris({"bake", f.compressed.string(), "--node", "actor", "--pc2", baked.string(), "--portable"});
  ASSERT_EQ(bake.exit_code, 0) << bake.err;
  const oris::importer::PointCache cache = oris::importer::read_point_cache(baked.string());
  ASSERT_EQ(cache.sample_count, kFrames);
  ASSERT_EQ(static_cast<size_t>(cache.point_count), vertices);

  const std::vector<int> frames = {kFirstFrame, kFirstFrame + kFrames / 2, kFirstFrame + kFrames - 1};
  const fs::path sampled = f.shot.dir / "sampled.f64";
  const auto run = run_node("sample_clip.mjs", {f.compressed.string(), "--node", "actor", "--out", sampled.string(),
                                                "--frames", std::to_string(frames[0]) + "," + std::to_string(frames[1]) +
                                                                "," + std::to_string(frames[2])});
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const nlohmann::json summary = nlohmann::json::parse(run.out);
  EXPECT_EQ(summary["vertices"], vertices);
  EXPECT_EQ(summary["targets"], all_targets);  // the rig's shapes and the portable corrective targets
  const std::string bytes = slurp(sampled);
  ASSERT_EQ(bytes.size(), frames.size() * vertices * 3 * sizeof(double));
  std::vector<double> positions(frames.size() * vertices * 3);
  std::memcpy(positions.data(), bytes.data(), bytes.size());

  double worst_m = 0.0;
  for (size_t i = 0; i < frames.size(); ++i) {
    const float* expected = cache.sample(frames[i] - kFirstFrame);
    for (size_t v = 0; v < vertices; ++v) {
      double d2 = 0.0;
      for (size_t c = 0; c < 3; ++c) {
        const double d = positions[(i * vertices + v) * 3 + c] - double{expected[v * 3 + c]};
        d2 += d * d;
      }
      worst_m = std::max(worst_m, std::sqrt(d2));
    }
  }
  std::printf("gltf-transform sampling vs oris bake --portable at frames %d, %d, %d: max %.3g m\n", frames[0],
              frames[1], frames[2], worst_m);
  EXPECT_LE(worst_m, 1e-6);
}

// The creature node of a two-node clip, as glTF Transform samples it, is what `oris bake --portable
// --node creature` bakes.
TEST(InteropNpm, GltfTransformSamplesTheCreatureNodeAsOrisBakePortable) {
  ORIS_REQUIRE_NPM();
  const Fixture& f = fixture();
  const fs::path baked = f.shot.dir / "creature_portable.pc2";
  const auto bake = run_oris(
      {"bake", two_node_clip().string(), "--node", "creature", "--pc2", baked.string(), "--portable", "--quiet"});
  ASSERT_EQ(bake.exit_code, 0) << bake.err;
  const oris::importer::PointCache cache = oris::importer::read_point_cache(baked.string());
  const size_t vertices = static_cast<size_t>(cache.point_count);
  const int frame = kFirstFrame + kFrames / 2;
  const fs::path sampled = f.shot.dir / "creature_sampled.f64";
  const auto run = run_node("sample_clip.mjs", {two_node_clip().string(), "--node", "creature", "--out",
                                                sampled.string(), "--frames", std::to_string(frame)});
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const std::string bytes = slurp(sampled);
  ASSERT_EQ(bytes.size(), vertices * 3 * sizeof(double));
  std::vector<double> positions(vertices * 3);
  std::memcpy(positions.data(), bytes.data(), bytes.size());
  const float* expected = cache.sample(frame - kFirstFrame);
  double worst_m = 0.0;
  for (size_t i = 0; i < positions.size(); ++i) worst_m = std::max(worst_m, std::abs(positions[i] - expected[i]));
  EXPECT_LE(worst_m, 1e-6);
}

}  // namespace
