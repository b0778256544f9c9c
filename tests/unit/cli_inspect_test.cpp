// `oris inspect`: what a clip holds, as text and as JSON, against a clip whose contents the test chose.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>

#include "corrective_stream_writer.h"  // runtime/src (oris_runtime_internal)
#include "oris/corrective_stream.h"
#include "oris/gltf/clip.h"
#include "run_oris.h"

namespace {

namespace fs = std::filesystem;
using oris::test::fresh_temp_dir;
using oris::test::run_oris;

// 4 vertices, 2 triangles, 2 targets; frames 11..15 at 24 fps from a capture starting at frame 1; a
// corrective on vertices 1 and 2, 0.1 mm in every coordinate but one: frame 13, vertex 2, y = 3 mm.
oris::gltf::Clip test_clip(bool with_correctives) {
  oris::gltf::Clip c;
  c.mesh.positions = {0, 0, 0, 0.02f, 0, 0, 0, 0.02f, 0, 0.02f, 0.02f, 0};
  c.mesh.indices = {0, 1, 3, 0, 3, 2};
  c.mesh.target_names = {"jawOpen", "mouthSmile_L"};
  c.mesh.target_deltas.assign(2, std::vector<float>(12, 0.0f));
  c.mesh.target_deltas[0][2] = 0.001f;
  c.mesh.target_deltas[1][4] = 0.002f;
  c.fps = 24.0;
  c.time_origin_frame = 1;
  c.start_frame = 11;
  c.frame_count = 5;
  c.weights.assign(10, 0.25f);
  if (with_correctives) {
    c.correctives.emplace();
    c.correctives->vertices = {1, 2};
    c.correctives->deltas.assign(5 * 2 * 3, 0.0001f);
    c.correctives->deltas[(2 * 2 + 1) * 3 + 1] = 0.003f;
  }
  c.provenance_json = R"({"tool":"oris solve","rig":"face.rig.json","capture":"shot.json"})";
  return c;
}

fs::path write_clip(const std::string& name, bool with_correctives) {
  const fs::path dir = fresh_temp_dir("inspect");
  const fs::path file = dir / name;
  std::ofstream(file, std::ios::binary) << oris::gltf::encode_clip_glb(test_clip(with_correctives));
  return file;
}

TEST(CliInspect, JsonSaysWhatTheClipHolds) {
  const fs::path file = write_clip("clip.glb", true);
  const auto run = run_oris({"inspect", file.string(), "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["node"], "actor");
  EXPECT_EQ(j["vertices"], 4);
  EXPECT_EQ(j["triangles"], 2);
  EXPECT_EQ(j["targets"], (std::vector<std::string>{"jawOpen", "mouthSmile_L"}));
  EXPECT_EQ(j["fps"], 24.0);
  EXPECT_EQ(j["frames"], (std::vector<int>{11, 15}));
  EXPECT_EQ(j["frame_count"], 5);
  EXPECT_EQ(j["time_origin_frame"], 1);
  EXPECT_EQ(j["correctives"]["codec"], "raw");
  EXPECT_EQ(j["correctives"]["vertices"], 2);
  // (0.1, 3, 0.1) mm: the other two components of that delta are 0.0001 m like every other value.
  EXPECT_NEAR(j["correctives"]["largest_displacement_mm"].get<double>(), std::sqrt(0.01 + 9.0 + 0.01), 1e-4);
  EXPECT_EQ(j["correctives"]["bytes"].get<double>(), 4.0 * (5 * 2 * 3 + 2));
  EXPECT_EQ(j["file_bytes"].get<double>(), static_cast<double>(fs::file_size(file)));
  EXPECT_EQ(j["provenance"]["rig"], "face.rig.json");
}

TEST(CliInspect, TextNamesTheFramesAndSaysWhenThereAreNoCorrectives) {
  const fs::path file = write_clip("plain.glb", false);
  const auto run = run_oris({"inspect", file.string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("frames 11-15 (5), 24.000 fps"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("2 morph targets"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("correctives: none"), std::string::npos) << run.out;
}

TEST(CliInspect, ABrokenClipExitsOneNamingIt) {
  const fs::path file = write_clip("broken.glb", true);
  const auto size = fs::file_size(file);
  fs::resize_file(file, size / 2);
  const auto run = run_oris({"inspect", file.string()});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("broken.glb"), std::string::npos) << run.err;
  const auto missing = run_oris({"inspect", (file.parent_path() / "none.glb").string()});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("none.glb"), std::string::npos) << missing.err;
  EXPECT_EQ(run_oris({"inspect"}).exit_code, 2);
}

// test_clip with pca_residual correctives and 2 portable targets. The stream (built by hand, rank 1,
// int16): mean 0, column scale 1e-4 m, basis (10, 0, 0, 0, 20, 0), coefficient f in frame f, so vertex
// 1 moves 2 mm x f along y; plus one residual entry in frame 3 (vertex 1, q = (0, 0, 2), step 1e-4 m).
// The largest displacement is frame 4's vertex 1: 8 mm.
oris::gltf::Clip compressed_clip() {
  oris::gltf::Clip c = test_clip(false);
  c.correctives.emplace();
  c.correctives->vertices = {1, 2};
  c.correctives->codec = oris::gltf::CorrectiveCodec::kPcaResidual;
  std::vector<uint8_t> residual;
  std::vector<uint32_t> offsets = {0};
  for (int f = 0; f < 5; ++f) {
    if (f == 3)
      residual.insert(residual.end(), {1, 1, uint8_t((0 + 2) * 25 + (0 + 2) * 5 + (2 + 2))});
    else
      residual.push_back(0);
    offsets.push_back(uint32_t(residual.size()));
  }
  c.correctives->stream = oris::build_corrective_stream(5, 2, 1, 1e-4f, std::vector<float>(6, 0.0f), {1e-4f},
                                                        {10, 0, 0, 0, 20, 0}, {}, {0, 1, 2, 3, 4}, offsets, residual);
  c.correctives->tolerance_mm = 0.1;
  c.correctives->max_error_mm = 0.04;
  c.portable.emplace();
  c.portable->target_deltas.assign(2, std::vector<float>(12, 0.0f));
  c.portable->target_deltas[0][1 * 3 + 1] = 0.001f;  // vertex 1 only: sparse
  c.portable->target_deltas[1][2 * 3 + 0] = 0.002f;  // vertex 2 only
  for (int f = 0; f < 5; ++f) c.portable->weights.insert(c.portable->weights.end(), {1.0f, 0.2f * float(f)});
  c.portable->max_error_mm = 0.4;
  return c;
}

// The bytes of the bufferViews behind the POSITION accessors of morph targets first.. of mesh 0, read
// from the file's own JSON.
double target_view_bytes(const fs::path& file, size_t first) {
  const std::string glb = oris::test::slurp(file);
  uint32_t json_length;
  std::memcpy(&json_length, glb.data() + 12, 4);
  const auto doc = nlohmann::json::parse(glb.substr(20, json_length));
  const auto& targets = doc["meshes"][0]["primitives"][0]["targets"];
  double bytes = 0;
  for (size_t t = first; t < targets.size(); ++t) {
    const auto& a = doc["accessors"][targets[t]["POSITION"].get<size_t>()];
    if (a.contains("bufferView"))
      bytes += doc["bufferViews"][a["bufferView"].get<size_t>()]["byteLength"].get<double>();
    if (a.contains("sparse"))
      for (const char* part : {"indices", "values"})
        bytes += doc["bufferViews"][a["sparse"][part]["bufferView"].get<size_t>()]["byteLength"].get<double>();
  }
  return bytes;
}

TEST(CliInspect, JsonReportsTheCompressedStreamAndPortableTargets) {
  const fs::path file = fresh_temp_dir("inspect_pca") / "pca.glb";
  const oris::gltf::Clip clip = compressed_clip();
  std::ofstream(file, std::ios::binary) << oris::gltf::encode_clip_glb(clip);
  const auto run = run_oris({"inspect", file.string(), "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["targets"], (std::vector<std::string>{"jawOpen", "mouthSmile_L"}));  // the rig's shapes only
  const auto& c = j["correctives"];
  EXPECT_EQ(c["codec"], "pca_residual");
  EXPECT_EQ(c["vertices"], 2);
  const double stream_bytes = static_cast<double>(clip.correctives->stream.size());
  EXPECT_EQ(c["stream_bytes"].get<double>(), stream_bytes);
  EXPECT_EQ(c["raw_float32_bytes"].get<double>(), 5.0 * 2 * 12);
  EXPECT_DOUBLE_EQ(c["ratio_to_raw"].get<double>(), stream_bytes / 120.0);
  EXPECT_EQ(c["rank"], 1);
  EXPECT_EQ(c["int16_columns"], 1);
  EXPECT_EQ(c["residual_bytes"].get<double>(), 4 + 3.0);  // four empty frames, one with one entry
  EXPECT_EQ(c["tolerance_mm"].get<double>(), 0.1);
  EXPECT_EQ(c["max_error_mm"].get<double>(), 0.04);
  EXPECT_NEAR(c["largest_displacement_mm"].get<double>(), 8.0, 1e-4);
  const auto& p = j["portable_correctives"];
  EXPECT_EQ(p["targets"], 2);
  EXPECT_EQ(p["vertices"], 2);
  EXPECT_EQ(p["bytes"].get<double>(), target_view_bytes(file, 2));
  EXPECT_EQ(p["max_error_mm"].get<double>(), 0.4);
  EXPECT_EQ(j["file_bytes"].get<double>(), static_cast<double>(fs::file_size(file)));

  const auto text = run_oris({"inspect", file.string()});
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("codec pca_residual, 2 vertices"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("rank 1 (1 int16 columns)"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("tolerance 0.100 mm, measured max error 0.040 mm"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("portable correctives: 2 morph targets"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("max error 0.400 mm"), std::string::npos) << text.out;
}

TEST(CliInspect, RawClipsSayTheyHaveNoPortableTargets) {
  const fs::path file = write_clip("raw.glb", true);
  const auto run = run_oris({"inspect", file.string(), "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto j = nlohmann::json::parse(run.out);
  EXPECT_TRUE(j["portable_correctives"].is_null());
  EXPECT_EQ(j["correctives"]["raw_float32_bytes"].get<double>(), 5.0 * 2 * 12);
  EXPECT_EQ(j["correctives"]["ratio_to_raw"].get<double>(), 1.0);
  EXPECT_TRUE(j["correctives"]["rank"].is_null());
}

}  // namespace
