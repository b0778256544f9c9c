// `oris inspect`: what a clip holds, as text and as JSON, against a clip whose contents the test chose.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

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

}  // namespace
