// The `oris` commands against what a hostile (or careless) user gives them, one test per class of
// contract break: absurd numbers are bad input naming the file and field (exit 1), a degenerate camera
// is refused, an output is never renamed over something that is not a regular file, an output is
// never one of the inputs or another output (exit 2, nothing touched), a run that fails leaves no output
// at all, and a flag value the file does not hold is bad usage (exit 2) in every command alike.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "procedural_shot.h"
#include "run_oris.h"

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;
using oris::test::OrisRun;
using oris::test::run_oris;
using oris::test::slurp;

constexpr int kFirstFrame = 1, kFrames = 8;

const oris::test::ProceduralShot& shot() {
  static const oris::test::ProceduralShot k = oris::test::make_procedural_shot("cli_hostile", kFrames, kFirstFrame, 30.0);
  return k;
}

// A clip solved once from the shot (no PC2), for the commands that read clips.
const fs::path& solved_clip() {
  static const fs::path clip = [] {
    const fs::path c = shot().dir / "solved.glb";
    const OrisRun run = run_oris({"solve", "--rig", shot().rig.string(), "--capture", shot().capture.string(), "--out",
                                  c.string(), "--quiet"});
    EXPECT_EQ(run.exit_code, 0) << run.err;
    return c;
  }();
  return clip;
}

Json read_json(const fs::path& file) { return Json::parse(slurp(file)); }
void write_json(const fs::path& file, const Json& j) { std::ofstream(file, std::ios::binary) << j.dump(); }

std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

OrisRun solve(const fs::path& capture, const fs::path& out, const std::vector<std::string>& extra = {},
              const fs::path& rig = {}) {
  std::vector<std::string> args{"solve", "--rig", (rig.empty() ? shot().rig : rig).string(), "--capture",
                                capture.string(), "--out", out.string(), "--quiet"};
  args.insert(args.end(), extra.begin(), extra.end());
  return run_oris(args);
}

void expect_message(const OrisRun& run, int code, const std::vector<std::string>& needles, const std::string& what) {
  EXPECT_EQ(run.exit_code, code) << what << ": " << run.err;
  for (const std::string& n : needles) EXPECT_NE(run.err.find(n), std::string::npos) << what << ": " << run.err;
  EXPECT_EQ(run.err.find("internal"), std::string::npos) << what << ": " << run.err;
}

// The first marker the capture lists in frame 0, as {camera, name}.
std::pair<std::string, std::string> first_marker(const Json& capture) {
  for (auto& [camera, dots] : capture["frames"][0]["markers"].items())
    for (auto& [name, pixel] : dots.items()) return {camera, name};
  ADD_FAILURE() << "frame 0 sees no marker";
  return {};
}

// ---- 1. Absurd numbers: bad input naming the file and the field, never an internal error ----

TEST(CliHostileInputs, AbsurdMarkerIsBadInputNamingItsFieldWithAndWithoutCorrectives) {
  const fs::path dir = oris::test::fresh_temp_dir("hostile_marker");
  for (const double value : {1e308, 5e4}) {  // squares overflow; finite but 25 image widths away
    Json capture = read_json(shot().capture);
    const auto [camera, name] = first_marker(capture);
    capture["frames"][0]["markers"][camera][name] = {value, value};
    const fs::path bad = dir / "absurd.capture.json";
    write_json(bad, capture);
    const std::string field = "frames[0].markers." + camera + "." + name;
    for (const std::vector<std::string>& extra : {std::vector<std::string>{}, {"--no-correctives"}}) {
      const OrisRun run = solve(bad, dir / "out.glb", extra);
      expect_message(run, 1, {bad.string(), field, "pixel position"}, "marker " + std::to_string(value));
      EXPECT_EQ(run.err.find("out.glb"), std::string::npos) << "blames the output: " << run.err;
      EXPECT_EQ(names_in(dir), std::vector<std::string>{"absurd.capture.json"});
    }
  }
}

TEST(CliHostileInputs, AbsurdBundleIsBadInputNamingItsField) {
  const fs::path dir = oris::test::fresh_temp_dir("hostile_bundle");
  Json capture = read_json(shot().capture);
  ASSERT_FALSE(capture["frames"][0]["bundles"].empty());
  const std::string name = capture["frames"][0]["bundles"].begin().key();
  capture["frames"][0]["bundles"][name] = {1e200, 0.0, 0.0};
  const fs::path bad = dir / "bundle.capture.json";
  write_json(bad, capture);
  expect_message(solve(bad, dir / "out.glb"), 1, {bad.string(), "frames[0].bundles." + name}, "bundle 1e200");
  capture["frames"][0]["bundles"][name] = {5000.0, 0.0, 0.0};  // 50 m at the procedural rig's centimetres
  write_json(bad, capture);
  expect_message(solve(bad, dir / "out.glb"), 1, {bad.string(), "frames[0].bundles." + name, "10 m"}, "bundle 50 m");
  EXPECT_EQ(names_in(dir), std::vector<std::string>{"bundle.capture.json"});
}

TEST(CliHostileInputs, EmptyCorrectiveVerticesIsBadInputNamingTheRig) {
  const fs::path dir = shot().dir / "empty_corrective";
  fs::create_directories(dir);
  Json rig = read_json(shot().rig);
  rig["corrective_vertices"] = Json::array();
  rig["mesh"] = (shot().dir / rig["mesh"].get<std::string>()).string();
  const fs::path bad = dir / "empty.rig.json";
  write_json(bad, rig);
  for (const std::vector<std::string>& extra : {std::vector<std::string>{}, {"--no-correctives"}})
    expect_message(solve(shot().capture, dir / "out.glb", extra, bad), 1, {bad.string(), "corrective_vertices"},
                   "corrective_vertices []");
  EXPECT_EQ(names_in(dir), std::vector<std::string>{"empty.rig.json"});
}

TEST(CliHostileInputs, EmptyRegionIsBadInputForEvalNotAZeroError) {
  const fs::path dir = shot().dir / "empty_region";
  fs::create_directories(dir);
  Json rig = read_json(shot().rig);
  rig["regions"]["eyes"] = Json::array();
  const fs::path bad = dir / "region.rig.json";
  write_json(bad, rig);
  const std::string truth = (shot().dir / "capture" / "truth.pc2").string();
  expect_message(run_oris({"eval", "--rig", bad.string(), "--truth", truth, "--solved", truth}), 1,
                 {bad.string(), "regions.eyes", "at least one vertex"}, "eval with an empty region");
}

// ---- 2. A degenerate camera ----

TEST(CliHostileInputs, SingularProjectionIsRefusedWhateverItsDeterminantsRounding) {
  const fs::path dir = oris::test::fresh_temp_dir("hostile_camera");
  Json capture = read_json(shot().capture);
  Json& projection = capture["cameras"][0]["projection"];
  projection[1] = projection[0];  // two equal rows: the determinant rounds to about -3e-11, not 0
  const fs::path bad = dir / "singular.capture.json";
  write_json(bad, capture);
  for (const std::vector<std::string>& extra : {std::vector<std::string>{}, {"--no-correctives"}})
    expect_message(solve(bad, dir / "out.glb", extra), 1, {bad.string(), "cameras[0].projection", "invertible"},
                   "singular projection");
  EXPECT_EQ(names_in(dir), std::vector<std::string>{"singular.capture.json"});
}

// ---- 3. Outputs that are not regular files ----

TEST(CliHostileInputs, FifoOrFolderAsAnOutputIsRefusedAndLeftAsItWas) {
  const fs::path dir = oris::test::fresh_temp_dir("hostile_fifo");
  const fs::path fifo = dir / "pipe.glb", folder = dir / "folder.pc2";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  fs::create_directories(folder);
  expect_message(solve(shot().capture, fifo), 1, {fifo.string(), "a FIFO"}, "solve --out FIFO");
  expect_message(solve(shot().capture, dir / "out.glb", {"--pc2", folder.string()}), 1, {folder.string(), "a folder"},
                 "solve --pc2 folder");
  expect_message(run_oris({"bake", solved_clip().string(), "--node", "actor", "--pc2", fifo.string(), "--quiet"}), 1,
                 {fifo.string(), "a FIFO"}, "bake --pc2 FIFO");
  expect_message(run_oris({"rig", "procedural", "--out", fifo.string()}), 1, {fifo.string()}, "rig procedural FIFO");
  struct stat st {};
  ASSERT_EQ(::stat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode)) << "the FIFO was replaced";
  EXPECT_TRUE(fs::is_directory(folder));
  EXPECT_EQ(names_in(dir), (std::vector<std::string>{"folder.pc2", "pipe.glb"}));
}

// The reported case: `--out /dev/full` renamed a regular file over the device. The node here is made in
// the test's own folder (never /dev): a character device with /dev/full's numbers.
TEST(CliHostileInputs, DeviceNodeAsAnOutputIsRefusedAndLeftAsItWas) {
  const fs::path dir = oris::test::fresh_temp_dir("hostile_device");
  const fs::path device = dir / "full.glb";
  if (::mknod(device.c_str(), S_IFCHR | 0600, makedev(1, 7)) != 0)
    GTEST_SKIP() << "mknod needs CAP_MKNOD, which this process lacks: " << std::strerror(errno);
  expect_message(solve(shot().capture, device, {"--no-correctives"}), 1, {device.string(), "a character device"},
                 "solve --out device");
  struct stat st {};
  ASSERT_EQ(::stat(device.c_str(), &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode)) << "the device node was replaced";
  EXPECT_EQ(names_in(dir), std::vector<std::string>{"full.glb"});
}

// ---- 4. An output that is an input, or another output ----

TEST(CliHostileInputs, OutputOnAnInputOrAnotherOutputIsBadUsageAndTouchesNothing) {
  const fs::path dir = oris::test::fresh_temp_dir("hostile_same_file");
  const fs::path capture = dir / "c.capture.json";
  fs::copy_file(shot().capture, capture);
  const std::string before = slurp(capture);
  const fs::path clip = dir / "a.glb", clip_b = dir / "b.glb";
  fs::copy_file(solved_clip(), clip);
  fs::copy_file(solved_clip(), clip_b);
  const std::string clip_bytes = slurp(clip);

  expect_message(solve(capture, capture), 2, {"--out", "--capture", "same file"}, "solve --out = --capture");
  expect_message(solve(capture, dir / "x", {"--pc2", (dir / "x").string()}), 2, {"--pc2", "--out"}, "--out = --pc2");
  expect_message(solve(capture, dir / "x", {"--report", (dir / "sub" / ".." / "x").string()}), 2, {"--report"},
                 "--out = --report by another spelling");
  fs::create_symlink(capture, dir / "link.glb");
  expect_message(solve(capture, dir / "link.glb"), 2, {"same file"}, "--out a link to the capture");
  fs::create_hard_link(capture, dir / "hard.glb");
  expect_message(solve(capture, dir / "hard.glb"), 2, {"same file"}, "--out a hard link to the capture");
  const std::string mesh = (shot().dir / read_json(shot().rig)["mesh"].get<std::string>()).string();
  expect_message(solve(capture, mesh), 2, {"the rig's mesh"}, "--out the rig's glb");
  expect_message(run_oris({"bake", clip.string(), "--node", "actor", "--pc2", clip.string()}), 2, {"--pc2", "CLIP.glb"},
                 "bake CLIP --pc2 CLIP");
  expect_message(run_oris({"merge", clip.string(), clip_b.string(), "--out", clip.string()}), 2, {"--out", "CHUNK.glb"},
                 "merge a b --out a");
  expect_message(run_oris({"eval", "--rig", shot().rig.string(), "--truth", (shot().dir / "capture" / "truth.pc2").string(),
                           "--solved", (shot().dir / "capture" / "truth.pc2").string(), "--out",
                           (shot().dir / "capture" / "truth.pc2").string()}),
                 2, {"--out", "--truth"}, "eval --out = --truth");

  EXPECT_EQ(slurp(capture), before);
  EXPECT_EQ(slurp(clip), clip_bytes);
  EXPECT_EQ(slurp(mesh).empty(), false);
  EXPECT_TRUE(fs::is_symlink(dir / "link.glb"));
  EXPECT_EQ(names_in(dir), (std::vector<std::string>{"a.glb", "b.glb", "c.capture.json", "hard.glb", "link.glb"}));
}

// ---- 5. A run that fails leaves no output ----

TEST(CliHostileInputs, AnOutputFolderThatCannotBeWrittenFailsBeforeAnyOutput) {
  const fs::path dir = oris::test::fresh_temp_dir("hostile_folder");
  const fs::path report = dir / "no" / "such" / "report.json";
  expect_message(solve(shot().capture, dir / "out.glb", {"--report", report.string(), "--pc2", (dir / "s.pc2").string()}),
                 1, {report.string(), "does not exist"}, "--report in a missing folder");
  std::ofstream(dir / "file") << "x";
  const fs::path csv = dir / "file" / "w.csv";
  expect_message(solve(shot().capture, dir / "out.glb", {"--weights-csv", csv.string()}), 1, {csv.string(), "not"},
                 "--weights-csv under a file");
  EXPECT_EQ(names_in(dir), std::vector<std::string>{"file"});
}

TEST(CliHostileInputs, SynthLeavesNoFolderBehindWhenItFails) {
  const fs::path dir = oris::test::fresh_temp_dir("hostile_synth");
  const fs::path csv = dir / "none.csv";
  std::ofstream(csv) << "frame,notAShape\n1,0.5\n2,0.25\n";
  const fs::path out = dir / "new" / "shot";
  const OrisRun run = run_oris({"synth", "--rig", shot().rig.string(), "--weights", csv.string(), "--out", out.string(),
                                "--quiet"});
  // A weights CSV whose only column drives no shape has nothing to animate: an error, not a warning.
  expect_message(run, 1, {csv.string(), "line 1", "at least one column naming a shape"}, "synth, no shape column");
  EXPECT_EQ(names_in(dir), std::vector<std::string>{"none.csv"}) << "the folder synth made was left behind";
}

// The same class, found in synth: a weight of 1e308 was read, then reported as the truth PC2's
// non-finite coordinates; 1e5 went through and wrote a mesh kilometres wide.
TEST(CliHostileInputs, AbsurdWeightInTheCsvIsBadInputNamingItsCell) {
  const fs::path dir = oris::test::fresh_temp_dir("hostile_weights");
  for (const char* value : {"1e308", "1e5"}) {
    std::ofstream(dir / "w.csv") << "frame,jawOpen,eyeBlink_L\n1,0.5,0\n2," << value << ",0\n";
    const OrisRun run = run_oris({"synth", "--rig", shot().rig.string(), "--weights", (dir / "w.csv").string(), "--out",
                                  (dir / "shot").string(), "--quiet"});
    expect_message(run, 1, {(dir / "w.csv").string(), "line 3, column jawOpen", "within +-1000"}, value);
    EXPECT_EQ(run.err.find("truth.pc2"), std::string::npos) << "blames the output: " << run.err;
    EXPECT_EQ(names_in(dir), std::vector<std::string>{"w.csv"});
  }
}

// ---- 7. A flag value the file does not hold: bad usage in every command alike ----

TEST(CliHostileInputs, FramesOutsideTheFileAreBadUsageInSolveAndRender) {
  const fs::path dir = oris::test::fresh_temp_dir("hostile_frames");
  const std::string range = std::to_string(kFirstFrame) + ".." + std::to_string(kFirstFrame + kFrames - 1);
  expect_message(solve(shot().capture, dir / "out.glb", {"--frames", "1-50"}), 2, {"--frames", "outside", range},
                 "solve --frames past the end");
  expect_message(solve(shot().capture, dir / "out.glb", {"--frames", "6-3"}), 2, {"--frames", "A <= B"},
                 "solve --frames reversed");
  expect_message(run_oris({"render", solved_clip().string(), "--frame", "50", "--out", (dir / "f.png").string()}), 2,
                 {"--frame", "outside", range}, "render --frame past the end");
  EXPECT_TRUE(fs::is_empty(dir));
}

// Overrides whose frame range misses the clip change nothing: said, not silent.
TEST(CliHostileInputs, OverridesOutsideTheClipWarnAndBakeTheSameMeshes) {
  const fs::path dir = oris::test::fresh_temp_dir("hostile_overrides");
  const Json overrides = {{"format", "oris.overrides"},
                          {"version", 1},
                          {"layers",
                           {{{"name", "late"},
                             {"overrides", {{{"target", "jawOpen"}, {"mode", "replace"}, {"value", 1.0},
                                              {"frames", {1000, 1010}}}}}}}}};
  write_json(dir / "late.overrides.json", overrides);
  const OrisRun with = run_oris({"bake", solved_clip().string(), "--node", "actor", "--pc2",
                                 (dir / "with.pc2").string(), "--overrides", (dir / "late.overrides.json").string()});
  expect_message(with, 0, {"warning", "late.overrides.json", "layers[0].overrides[0]", "outside the clip's frames"},
                 "bake with overrides outside the clip");
  const OrisRun without = run_oris({"bake", solved_clip().string(), "--node", "actor", "--pc2",
                                    (dir / "without.pc2").string(), "--quiet"});
  ASSERT_EQ(without.exit_code, 0) << without.err;
  EXPECT_EQ(slurp(dir / "with.pc2"), slurp(dir / "without.pc2"));
}

}  // namespace
