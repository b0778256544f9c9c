// `oris solve` on a capture read frame by frame with its correctives spilled to a temporary file beside
// the output: the temporary file is gone after a run that succeeds and after one that fails
// once the frames are solved; a capture that is wrong in its last frame fails before anything is
// written; "frames" before the header reads as well as after it, giving the same clip.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "procedural_shot.h"
#include "run_oris.h"

namespace {

namespace fs = std::filesystem;
using oris::test::run_oris;
using oris::test::slurp;

const oris::test::ProceduralShot& shot() {
  static const oris::test::ProceduralShot s = oris::test::make_procedural_shot("cli_solve_long_shot", 8, 31, 24.0);
  static const oris::test::RemoveDirIfAllPassed cleanup{s.dir};
  return s;
}

std::vector<std::string> files_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename().string());
  return names;
}

TEST(CliSolveLongShot, LeavesNoTemporaryFileWhenItSucceedsOrFailsLate) {
  const fs::path dir = shot().dir / "outputs";
  fs::create_directories(dir);
  const auto ok = run_oris({"solve", "--rig", shot().rig.string(), "--capture", shot().capture.string(), "--out",
                            (dir / "clip.glb").string(), "--threads", "2", "--quiet"});
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_EQ(files_in(dir), std::vector<std::string>{"clip.glb"});

  // A tolerance the encoder refuses (no float32 grid step that small) fails after every frame is solved
  // and spilled: nothing is written and the spill file is removed.
  fs::remove(dir / "clip.glb");
  const auto late = run_oris({"solve", "--rig", shot().rig.string(), "--capture", shot().capture.string(), "--out",
                              (dir / "clip.glb").string(), "--pc2", (dir / "clip.pc2").string(), "--threads", "2",
                              "--quiet", "--corrective-tolerance-mm", "1e-40"});
  EXPECT_NE(late.exit_code, 0);
  EXPECT_NE(late.err.find("tolerance"), std::string::npos) << late.err;
  EXPECT_TRUE(files_in(dir).empty()) << "left: " << (files_in(dir).empty() ? "" : files_in(dir)[0]);
}

TEST(CliSolveLongShot, ABadLastFrameFailsBeforeAnythingIsSolved) {
  nlohmann::ordered_json capture = nlohmann::ordered_json::parse(slurp(shot().capture));
  ASSERT_GE(capture["frames"].size(), 2u);
  auto& last = capture["frames"].back();
  ASSERT_TRUE(last.contains("markers"));
  last["markers"].begin()->emplace("no_such_marker", nlohmann::ordered_json::array({10.0, 20.0}));
  const fs::path dir = shot().dir / "bad_last";
  fs::create_directories(dir);
  const fs::path bad = dir / "capture.json";
  std::ofstream(bad, std::ios::binary) << capture.dump(1);
  const auto run = run_oris({"solve", "--rig", shot().rig.string(), "--capture", bad.string(), "--out",
                             (dir / "clip.glb").string(), "--threads", "2"});
  EXPECT_EQ(run.exit_code, 1) << run.err;
  const std::string path = "frames[" + std::to_string(capture["frames"].size() - 1) + "].markers.";
  EXPECT_NE(run.err.find(path), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("no_such_marker"), std::string::npos) << run.err;
  EXPECT_EQ(files_in(dir), std::vector<std::string>{"capture.json"});
}

TEST(CliSolveLongShot, FramesBeforeTheHeaderGiveTheSameClip) {
  const nlohmann::ordered_json capture = nlohmann::ordered_json::parse(slurp(shot().capture));
  nlohmann::ordered_json reordered = nlohmann::ordered_json::object();
  reordered["frames"] = capture["frames"];
  for (auto it = capture.begin(); it != capture.end(); ++it)
    if (it.key() != "frames") reordered[it.key()] = it.value();
  const fs::path dir = shot().dir / "reordered";
  fs::create_directories(dir);
  std::ofstream(dir / "capture.json", std::ios::binary) << reordered.dump();
  const auto solve = [&](const fs::path& capture_file, const std::string& name) {
    return run_oris({"solve", "--rig", shot().rig.string(), "--capture", capture_file.string(), "--out",
                     (dir / (name + ".glb")).string(), "--pc2", (dir / (name + ".pc2")).string(), "--weights-csv",
                     (dir / (name + ".csv")).string(), "--threads", "2", "--quiet"});
  };
  const auto a = solve(shot().capture, "a"), b = solve(dir / "capture.json", "b");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  // The clips record the capture's path; the meshes and weights must be the same bytes.
  EXPECT_EQ(slurp(dir / "a.pc2"), slurp(dir / "b.pc2"));
  EXPECT_EQ(slurp(dir / "a.csv"), slurp(dir / "b.csv"));
  EXPECT_GT(slurp(dir / "a.pc2").size(), 1000u);
}

}  // namespace
