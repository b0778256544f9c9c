// `oris merge` end to end, as a farm script calls it: chunks of a clip (cut here from one whole clip)
// join back into the whole clip in any order (exactly with --corrective-codec raw, within the
// tolerances when re-encoded; compressed chunks are decoded first); gaps, overlaps, other meshes and
// missing files are refused with exit 1, a message naming the file, and no output.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "oris/gltf/clip.h"
#include "oris/importer/codec/corrective_encoder.h"
#include "run_oris.h"

using namespace oris::importer;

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

// The largest per-vertex Euclidean distance (mm) between `clip`'s decoded correctives and `whole`'s.
double corrective_error_mm(const Clip& clip, const Clip& whole) {
  const oris::gltf::ClipCorrectiveDecoder decoder(clip);
  double worst = 0;
  for (int f = 0; f < clip.frame_count; ++f) {
    const std::vector<float> d = decoder.decode(f);
    for (size_t i = 0; i < d.size(); i += 3) {
      double sum = 0;
      for (size_t a = 0; a < 3; ++a) {
        const double e = double(d[i + a]) - whole.correctives->deltas[size_t(f) * d.size() + i + a];
        sum += e * e;
      }
      worst = std::max(worst, std::sqrt(sum) * 1000.0);
    }
  }
  return worst;
}

// The same for the portable targets, at the corrective vertices (elsewhere the whole clip moves nothing).
double portable_error_mm(const Clip& clip, const Clip& whole) {
  double worst = 0;
  const std::vector<uint32_t>& vertices = whole.correctives->vertices;
  for (int f = 0; f < clip.frame_count; ++f) {
    const std::vector<float> p = oris::gltf::evaluate_portable_correctives(*clip.portable, f);
    for (size_t k = 0; k < vertices.size(); ++k) {
      double sum = 0;
      for (size_t a = 0; a < 3; ++a) {
        const double e =
            double(p[vertices[k] * 3 + a]) - whole.correctives->deltas[(size_t(f) * vertices.size() + k) * 3 + a];
        sum += e * e;
      }
      worst = std::max(worst, std::sqrt(sum) * 1000.0);
    }
  }
  return worst;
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
  EXPECT_EQ(merged.correctives->codec, oris::gltf::CorrectiveCodec::kRaw);
  EXPECT_EQ(merged.correctives->deltas, whole.correctives->deltas);
  EXPECT_FALSE(merged.portable.has_value());
  EXPECT_EQ(merged.mesh.positions, whole.mesh.positions);
  EXPECT_EQ(merged.mesh.target_deltas, whole.mesh.target_deltas);
  const nlohmann::json provenance = nlohmann::json::parse(merged.provenance_json);
  EXPECT_EQ(provenance["capture"], "shot.capture.json");
  EXPECT_EQ(provenance["merged_from"], nlohmann::json::array({"a.glb", "b.glb", "c.glb"}));
}

TEST(CliMerge, ThreeChunksGiveTheWholeClip) {
  const Chunks k = write_chunks("merge_ok");
  const fs::path out = k.dir / "shot" / "shot.glb";
  const auto run = oris::test::run_oris(
      {"merge", k.a, k.b, k.c, "--out", out.string(), "--corrective-codec", "raw", "--no-portable"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  expect_whole(out.string());
}

TEST(CliMerge, ChunksOutOfOrderStillMerge) {
  const Chunks k = write_chunks("merge_order");
  const fs::path out = k.dir / "shot.glb";
  const auto run = oris::test::run_oris(
      {"merge", k.c, k.a, k.b, "--out", out.string(), "--corrective-codec", "raw", "--no-portable"});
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

TEST(CliMerge, ByDefaultReencodesWithinTheTolerancesWithPortableTargets) {
  const Chunks k = write_chunks("merge_pca");
  const fs::path out = k.dir / "shot.glb";
  const auto run = oris::test::run_oris({"merge", k.b, k.c, k.a, "--out", out.string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const Clip whole = whole_clip();
  const Clip merged = oris::gltf::read_clip(out.string());
  EXPECT_EQ(merged.frame_count, 12);
  EXPECT_EQ(merged.weights, whole.weights);
  EXPECT_EQ(merged.mesh.target_names, whole.mesh.target_names);  // the portable targets are split off
  ASSERT_TRUE(merged.correctives.has_value());
  EXPECT_EQ(merged.correctives->codec, oris::gltf::CorrectiveCodec::kPcaResidual);
  EXPECT_EQ(merged.correctives->tolerance_mm, 0.1);
  EXPECT_LE(corrective_error_mm(merged, whole), 0.1 + 1e-4);
  ASSERT_TRUE(merged.portable.has_value());
  EXPECT_LE(portable_error_mm(merged, whole), 0.5 + 1e-4);
  const nlohmann::json provenance = nlohmann::json::parse(merged.provenance_json);
  EXPECT_EQ(provenance["options"]["corrective_codec"]["codec"], "pca_residual");
  EXPECT_EQ(provenance["merged_from"], nlohmann::json::array({"a.glb", "b.glb", "c.glb"}));

  const fs::path raw = k.dir / "raw.glb";  // raw exact deltas, portable targets still rebuilt
  ASSERT_EQ(oris::test::run_oris({"merge", k.a, k.b, k.c, "--out", raw.string(), "--corrective-codec", "raw",
                                  "--portable-tolerance-mm", "0.2"})
                .exit_code,
            0);
  const Clip exact = oris::gltf::read_clip(raw.string());
  EXPECT_EQ(exact.correctives->codec, oris::gltf::CorrectiveCodec::kRaw);
  EXPECT_EQ(exact.correctives->deltas, whole.correctives->deltas);
  ASSERT_TRUE(exact.portable.has_value());
  EXPECT_LE(portable_error_mm(exact, whole), 0.2 + 1e-4);

  const fs::path bare = k.dir / "bare.glb";
  ASSERT_EQ(oris::test::run_oris({"merge", k.a, k.b, k.c, "--out", bare.string(), "--no-portable"}).exit_code, 0);
  EXPECT_FALSE(oris::gltf::read_clip(bare.string()).portable.has_value());
}

// A chunk stored as pca_residual (with its own portable targets) merges with raw chunks: decoded,
// joined, the chunk's portable targets dropped for the shot's.
TEST(CliMerge, CompressedChunksAreDecodedAndJoined) {
  const Chunks k = write_chunks("merge_compressed");
  Clip middle = chunk_of(whole_clip(), 1005, 4);
  oris::importer::CorrectiveEncodeOptions options;
  options.tolerance_mm = 0.05;
  const oris::importer::EncodedCorrectives encoded =
      oris::importer::encode_correctives(middle.correctives->vertices, middle.frame_count, middle.correctives->deltas, options);
  middle.correctives->codec = oris::gltf::CorrectiveCodec::kPcaResidual;
  middle.correctives->stream = encoded.stream;
  middle.correctives->tolerance_mm = 0.05;
  middle.correctives->max_error_mm = encoded.max_error_mm;
  middle.correctives->deltas.clear();
  middle.portable.emplace();  // one offset target at weight 1: what the chunk's viewers play
  middle.portable->target_deltas.assign(1, std::vector<float>(12, 0.0f));
  middle.portable->target_deltas[0][2] = 1e-4f;
  middle.portable->weights.assign(4, 1.0f);
  const std::string compressed = write(k.dir / "b_pca.glb", middle);
  const Clip chunk = oris::gltf::read_clip(compressed);
  const oris::gltf::ClipCorrectiveDecoder chunk_decoder(chunk);

  const fs::path out = k.dir / "shot.glb";
  const auto run = oris::test::run_oris(
      {"merge", k.a, compressed, k.c, "--out", out.string(), "--corrective-codec", "raw", "--no-portable"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const Clip whole = whole_clip();
  const Clip merged = oris::gltf::read_clip(out.string());
  ASSERT_EQ(merged.correctives->deltas.size(), whole.correctives->deltas.size());
  const size_t per_frame = kCorrectiveVertices * 3;
  for (int f = 0; f < 12; ++f) {  // frames 4..7 as the chunk decodes them, the others exactly
    const std::vector<float> got(merged.correctives->deltas.begin() + long(f * per_frame),
                                 merged.correctives->deltas.begin() + long((f + 1) * per_frame));
    if (f >= 4 && f < 8)
      EXPECT_EQ(got, chunk_decoder.decode(f - 4)) << f;
    else
      EXPECT_EQ(got, std::vector<float>(whole.correctives->deltas.begin() + long(f * per_frame),
                                        whole.correctives->deltas.begin() + long((f + 1) * per_frame)))
          << f;
  }
  EXPECT_LE(corrective_error_mm(merged, whole), 0.05 + 1e-4);
  EXPECT_FALSE(merged.portable.has_value());

  const fs::path again = k.dir / "again.glb";  // re-encoded: the two tolerances add
  ASSERT_EQ(oris::test::run_oris({"merge", k.a, compressed, k.c, "--out", again.string()}).exit_code, 0);
  const Clip reencoded = oris::gltf::read_clip(again.string());
  EXPECT_EQ(reencoded.correctives->codec, oris::gltf::CorrectiveCodec::kPcaResidual);
  EXPECT_LE(corrective_error_mm(reencoded, whole), 0.05 + 0.1 + 1e-4);
  ASSERT_TRUE(reencoded.portable.has_value());
  EXPECT_GT(reencoded.portable->target_deltas.size(), 0u);
}

TEST(CliMerge, HelpAndUsage) {
  const auto help = oris::test::run_oris({"merge", "--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--out"), std::string::npos);
  EXPECT_NE(help.out.find("--corrective-codec"), std::string::npos);
  EXPECT_NE(help.out.find("oris solve --corrective-codec raw"), std::string::npos) << help.out;
  EXPECT_NE(help.out.find("--no-portable"), std::string::npos);
  EXPECT_EQ(oris::test::run_oris({"merge", "--out", "x.glb"}).exit_code, 2);  // no chunk
  EXPECT_EQ(oris::test::run_oris({"merge", "a.glb"}).exit_code, 2);           // no --out
  EXPECT_EQ(oris::test::run_oris({"merge", "a.glb", "--out", "x.glb", "--corrective-codec", "zstd"}).exit_code, 2);
  EXPECT_EQ(oris::test::run_oris({"merge", "a.glb", "--out", "x.glb", "--corrective-tolerance-mm", "0"}).exit_code, 2);
  EXPECT_EQ(oris::test::run_oris({"merge", "a.glb", "--out", "x.glb", "--portable-tolerance-mm", "-1"}).exit_code, 2);
}

}  // namespace
