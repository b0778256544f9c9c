// `oris merge` end to end, as a farm script calls it: chunks of a clip (cut here from one whole clip)
// join back into exactly the whole clip in any order; gaps, overlaps, other meshes and missing files
// are refused with exit 1, a message naming the file, and no output.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "oris/gltf/clip.h"
#include "run_oris.h"

namespace {

namespace fs = std::filesystem;
using oris::gltf::Clip;

constexpr int kTargets = 3, kCorrectiveVertices = 2;

// A 4-vertex, 2-triangle face with 3 targets; 12 frames from capture frame 1001 at 30 fps, with
// correctives on vertices 0 and 3. Every weight and delta differs from every other.
Clip whole_clip() {
  Clip c;
  c.mesh.positions = {0, 0, 0, 0.02f, 0, 0, 0, 0.02f, 0, 0.02f, 0.02f, 0.001f};
  c.mesh.indices = {0, 1, 3, 0, 3, 2};
  c.mesh.target_names = {"jawOpen", "eyeBlink_L", "eyeBlink_R"};
  c.mesh.target_deltas.assign(kTargets, std::vector<float>(12, 0.0f));
  for (int t = 0; t < kTargets; ++t) c.mesh.target_deltas[t][3 * t + 2] = 0.001f * float(t + 1);
  c.fps = 30.0;
  c.time_origin_frame = 1001;
  c.start_frame = 1001;
  c.frame_count = 12;
  for (int i = 0; i < 12 * kTargets; ++i) c.weights.push_back(0.01f * float(i));
  c.correctives.emplace();
  c.correctives->vertices = {0, 3};
  for (int i = 0; i < 12 * kCorrectiveVertices * 3; ++i) c.correctives->deltas.push_back(-1e-5f * float(i + 1));
  c.provenance_json = R"({"rig":"face.rig.json","capture":"shot.capture.json"})";
  return c;
}

// Frames first..first+count-1 of `whole` as a chunk (what `oris solve --frames` writes).
Clip chunk_of(const Clip& whole, int first, int count) {
  Clip c = whole;
  const size_t offset = static_cast<size_t>(first - whole.start_frame);
  c.start_frame = first;
  c.frame_count = count;
  c.weights.assign(whole.weights.begin() + long(offset * kTargets),
                   whole.weights.begin() + long((offset + size_t(count)) * kTargets));
  const size_t per_frame = kCorrectiveVertices * 3;
  c.correctives->deltas.assign(whole.correctives->deltas.begin() + long(offset * per_frame),
                               whole.correctives->deltas.begin() + long((offset + size_t(count)) * per_frame));
  return c;
}

std::string write(const fs::path& file, const Clip& clip) {
  std::ofstream(file, std::ios::binary) << oris::gltf::encode_clip_glb(clip);
  return file.string();
}

struct Chunks {
  fs::path dir;
  std::string a, b, c;  // frames 1001-1004, 1005-1008, 1009-1012
};

Chunks write_chunks(const std::string& name) {
  Chunks k;
  k.dir = oris::test::fresh_temp_dir(name);
  const Clip whole = whole_clip();
  k.a = write(k.dir / "a.glb", chunk_of(whole, 1001, 4));
  k.b = write(k.dir / "b.glb", chunk_of(whole, 1005, 4));
  k.c = write(k.dir / "c.glb", chunk_of(whole, 1009, 4));
  return k;
}

void expect_whole(const std::string& file) {
  const Clip whole = whole_clip();
  const Clip merged = oris::gltf::read_clip(file);
  EXPECT_EQ(merged.start_frame, 1001);
  EXPECT_EQ(merged.frame_count, 12);
  EXPECT_EQ(merged.time_origin_frame, 1001);
  EXPECT_EQ(merged.fps, 30.0);
  EXPECT_EQ(merged.weights, whole.weights);
  ASSERT_TRUE(merged.correctives.has_value());
  EXPECT_EQ(merged.correctives->vertices, whole.correctives->vertices);
  EXPECT_EQ(merged.correctives->deltas, whole.correctives->deltas);
  EXPECT_EQ(merged.mesh.positions, whole.mesh.positions);
  EXPECT_EQ(merged.mesh.target_deltas, whole.mesh.target_deltas);
  const nlohmann::json provenance = nlohmann::json::parse(merged.provenance_json);
  EXPECT_EQ(provenance["capture"], "shot.capture.json");
  EXPECT_EQ(provenance["merged_from"], nlohmann::json::array({"a.glb", "b.glb", "c.glb"}));
}

TEST(CliMerge, ThreeChunksGiveTheWholeClip) {
  const Chunks k = write_chunks("merge_ok");
  const fs::path out = k.dir / "shot" / "shot.glb";
  const auto run = oris::test::run_oris({"merge", k.a, k.b, k.c, "--out", out.string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  expect_whole(out.string());
}

TEST(CliMerge, ChunksOutOfOrderStillMerge) {
  const Chunks k = write_chunks("merge_order");
  const fs::path out = k.dir / "shot.glb";
  const auto run = oris::test::run_oris({"merge", k.c, k.a, k.b, "--out", out.string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  expect_whole(out.string());
}

void expect_refused(const oris::test::OrisRun& run, const fs::path& out, const std::vector<std::string>& named) {
  EXPECT_EQ(run.exit_code, 1) << run.err;
  for (const std::string& s : named) EXPECT_NE(run.err.find(s), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(CliMerge, RefusesAGapNamingBothFiles) {
  const Chunks k = write_chunks("merge_gap");
  const fs::path out = k.dir / "shot.glb";
  expect_refused(oris::test::run_oris({"merge", k.a, k.c, "--out", out.string()}), out,
                 {k.a, k.c, "1001-1004", "1009-1012", "gap"});
}

TEST(CliMerge, RefusesAnOverlapNamingBothFiles) {
  const Chunks k = write_chunks("merge_overlap");
  const std::string late = write(k.dir / "late.glb", chunk_of(whole_clip(), 1003, 10));
  const fs::path out = k.dir / "shot.glb";
  expect_refused(oris::test::run_oris({"merge", late, k.a, "--out", out.string()}), out,
                 {k.a, late, "1003-1012", "overlap"});
  expect_refused(oris::test::run_oris({"merge", k.a, k.a, "--out", out.string()}), out, {k.a, "overlap"});
}

TEST(CliMerge, RefusesADifferentMeshFpsOrCorrectiveSet) {
  const Chunks k = write_chunks("merge_mesh");
  const fs::path out = k.dir / "shot.glb";
  Clip other = chunk_of(whole_clip(), 1005, 4);
  other.mesh.positions[4] += 0.001f;
  const std::string moved = write(k.dir / "moved.glb", other);
  expect_refused(oris::test::run_oris({"merge", k.a, moved, "--out", out.string()}), out, {moved, "POSITION"});

  other = chunk_of(whole_clip(), 1005, 4);
  other.mesh.target_names[1] = "blink";
  const std::string renamed = write(k.dir / "renamed.glb", other);
  expect_refused(oris::test::run_oris({"merge", k.a, renamed, "--out", out.string()}), out, {renamed, "targetNames"});

  other = chunk_of(whole_clip(), 1005, 4);
  other.fps = 24.0;
  const std::string slow = write(k.dir / "slow.glb", other);
  expect_refused(oris::test::run_oris({"merge", k.a, slow, "--out", out.string()}), out, {slow, "fps"});

  other = chunk_of(whole_clip(), 1005, 4);
  other.correctives->vertices = {0, 2};
  const std::string shifted = write(k.dir / "shifted.glb", other);
  expect_refused(oris::test::run_oris({"merge", k.a, shifted, "--out", out.string()}), out, {shifted, "vertices"});
}

TEST(CliMerge, RefusesAMissingOrCorruptFile) {
  const Chunks k = write_chunks("merge_missing");
  const fs::path out = k.dir / "shot.glb";
  const std::string missing = (k.dir / "nope.glb").string();
  expect_refused(oris::test::run_oris({"merge", k.a, missing, "--out", out.string()}), out, {missing});
  const std::string bytes = oris::test::slurp(k.b);
  const std::string cut = (k.dir / "cut.glb").string();
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  expect_refused(oris::test::run_oris({"merge", k.a, cut, "--out", out.string()}), out, {cut});
}

TEST(CliMerge, HelpAndUsage) {
  const auto help = oris::test::run_oris({"merge", "--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--out"), std::string::npos);
  EXPECT_EQ(oris::test::run_oris({"merge", "--out", "x.glb"}).exit_code, 2);  // no chunk
  EXPECT_EQ(oris::test::run_oris({"merge", "a.glb"}).exit_code, 2);           // no --out
}

}  // namespace
