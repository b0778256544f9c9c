// oris-viewer (samples/viewer), run as a user runs it: the procedural two-node clip
// (tests/support/procedural_runtime_clip.h) written as a clip .glb, then
//   - headless screenshots (oris-viewer --screenshot, OSMesa, panels included) against the goldens in
//     tests/golden/viewer/ with the golden render tests' tolerance (per channel at most 5/255 on at least
//     99.9% of the pixels; render and diff written to golden_failures/ on a mismatch;
//     ORIS_REGENERATE_GOLDENS=1 rewrites them: scripts/regenerate-goldens.sh);
//   - --bake OUT.glb: loads with oris::loader::load_clip and, played without overrides, equals
//     `oris bake --overrides` on the original (both nodes);
//   - the save path (script `save`): what it writes reads back through overrides_io with the values
//     the script set, and loading and saving again gives the same bytes;
//   - bad usage (exit 2) and bad input (exit 1 naming the file, no partial output);
//   - the real GLFW window under Xvfb with scripted input (skips without Xvfb unless ORIS_REQUIRE_DATA=1).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "golden_compare.h"
#include "golden_overrides.h"
#include "oris/gltf/clip.h"
#include "oris/importer/core/atomic_file.h"
#include "oris/importer/formats/overrides_io.h"
#include "oris/importer/formats/point_cache_io.h"
#include "oris/loader/load_clip.h"
#include "oris/render/png.h"
#include "procedural_runtime_clip.h"
#include "procedural_setup.h"
#include "procedural_shot.h"
#include "oris/importer/formats/capture_io.h"
#include "run_oris.h"
#include "temp_dir.h"
#include "test_data.h"

namespace {

namespace fs = std::filesystem;
using namespace oris;
using namespace oris::importer;

constexpr int kWidth = 960, kHeight = 540;

std::string viewer_exe() {
  const char* e = std::getenv("ORIS_VIEWER_EXE");
  return e ? e : "oris-viewer";
}

test::OrisRun run(const std::string& exe, const std::vector<std::string>& args, const std::string& env = "") {
  static int counter = 0;
  const fs::path dir = fs::temp_directory_path();
  const std::string tag = std::to_string(::getpid()) + "_v" + std::to_string(counter++);
  const fs::path out = dir / ("viewer_" + tag + ".out"), err = dir / ("viewer_" + tag + ".err");
  std::string command = env + (env.empty() ? "" : " ") + test::shell_quote(exe);
  for (const std::string& a : args) command += " " + test::shell_quote(a);
  command += " </dev/null >" + test::shell_quote(out.string()) + " 2>" + test::shell_quote(err.string());
  const int status = std::system(command.c_str());
  test::OrisRun r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
  r.out = test::slurp(out);
  r.err = test::slurp(err);
  fs::remove(out);
  fs::remove(err);
  return r;
}

// The procedural runtime clip as a clip .glb (dense targets, raw correctives), written once.
std::string procedural_clip_glb() {
  static const std::string path = [] {
    const std::shared_ptr<const runtime::Clip> rc = test::procedural_runtime_clip();
    gltf::Clip clip;
    clip.fps = rc->fps();
    clip.time_origin_frame = rc->time_origin_frame();
    clip.start_frame = rc->start_frame();
    clip.frame_count = rc->frame_count();
    for (size_t n = 0; n < rc->node_count(); ++n) {
      const runtime::ClipNode& rn = rc->node(n);
      gltf::ClipNode node;
      node.node_name = rn.name();
      node.mesh.name = rn.name();
      node.mesh.positions = rn.positions();
      node.mesh.indices = rn.triangles();
      node.mesh.unit_m = 1.0;
      const runtime::MorphTargets& t = rn.targets();
      node.mesh.target_names = t.names;
      for (size_t k = 0; k < t.count(); ++k) {
        std::vector<float> dense(rn.vertex_count() * 3, 0.0f);
        for (uint32_t e = t.offsets[k]; e < t.offsets[k + 1]; ++e)
          for (int c = 0; c < 3; ++c) dense[size_t(t.vertices[e]) * 3 + size_t(c)] = t.deltas[size_t(e) * 3 + size_t(c)];
        node.mesh.target_deltas.push_back(std::move(dense));
      }
      node.weights = rn.weights().values;  // LINEAR, one key per frame
      gltf::ClipCorrectives c;
      c.vertices = rn.correctives().vertices;
      c.deltas = rn.correctives().raw;
      node.correctives = c;
      if (n == 0)
        static_cast<gltf::ClipNode&>(clip) = node;
      else
        clip.more_nodes.push_back(node);
    }
    const fs::path dir = test::fresh_temp_dir("viewer_clip");
    const std::string p = (dir / "procedural.clip.glb").string();
    write_file_atomically(p, gltf::encode_clip_glb(clip));
    return p;
  }();
  return path;
}

// The golden render test's overrides (tests/support/golden_overrides.h), as the viewer's own layer.
std::string golden_overrides_file(const fs::path& dir) {
  const std::string p = (dir / "golden.overrides.json").string();
  write_overrides(test::golden_overrides("viewer"), p);
  return p;
}

fs::path golden_dir() { return fs::path(ORIS_SOURCE_DIR) / "tests" / "golden" / "viewer"; }

void expect_matches_golden(const std::string& name, const std::string& actual_path) {
  const render::RgbaImage actual = render::read_png(actual_path);
  const fs::path golden_path = golden_dir() / (name + ".png");
  const char* regen = std::getenv("ORIS_REGENERATE_GOLDENS");
  if (regen && std::string(regen) == "1") {
    render::write_png(actual, golden_path.string());
    std::printf("wrote %s\n", golden_path.c_str());
    return;
  }
  test::expect_matches_golden(actual, golden_path, name, "viewer_" + name);
}

std::string write_text(const fs::path& p, const std::string& text) {
  write_file_atomically(p.string(), text);
  return p.string();
}

TEST(Viewer, ScreenshotsMatchTheGoldens) {
  // Run in the clip's folder with relative paths: the panels show them, the same on every run.
  const fs::path dir = fs::path(procedural_clip_glb()).parent_path();
  const std::string in_dir = "cd " + test::shell_quote(dir.string()) + " &&";
  const std::string clip = fs::path(procedural_clip_glb()).filename().string();
  const std::string size[] = {"--width", std::to_string(kWidth), "--height", std::to_string(kHeight)};
  // Frame 106, the actor alone, no overrides.
  const std::string plain = (dir / "actor_106.png").string();
  test::OrisRun r = run(viewer_exe(), {clip, "--screenshot", plain, "--frame", "106", size[0], size[1], size[2], size[3]}, in_dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_matches_golden("actor_106", plain);
  // Frame 118 with the overrides, actor and creature side by side, jawOpen selected in the panel.
  write_text(dir / "both.script", "view both\nselect jawOpen\n");
  golden_overrides_file(dir);
  const std::string edited = (dir / "both_118_overrides.png").string();
  r = run(viewer_exe(), {clip, "--overrides", "golden.overrides.json", "--script", "both.script", "--screenshot", edited,
                         "--frame", "118", size[0], size[1], size[2], size[3]}, in_dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_matches_golden("both_118_overrides", edited);
  // The two show what they claim: the overrides and the second node change the picture.
  EXPECT_GT(test::changed_fraction(render::read_png(plain), render::read_png(edited)), 0.02);
}

TEST(Viewer, ScreenshotIsDeterministic) {
  const fs::path dir = test::fresh_temp_dir("viewer_determinism");
  const std::string a = (dir / "a.png").string(), b = (dir / "b.png").string();
  for (const std::string& p : {a, b}) {
    const test::OrisRun r = run(viewer_exe(), {procedural_clip_glb(), "--screenshot", p, "--frame", "110"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  EXPECT_EQ(test::slurp(a), test::slurp(b));
  const render::RgbaImage img = render::read_png(a);
  EXPECT_EQ(img.width, 1280);
  EXPECT_EQ(img.height, 720);
}

TEST(Viewer, BakedClipPlaysAsOrisBakeWithOverrides) {
  const fs::path dir = test::fresh_temp_dir("viewer_bake");
  const std::string clip = procedural_clip_glb(), overrides = golden_overrides_file(dir);
  const std::string baked = (dir / "baked.clip.glb").string();
  test::OrisRun r = run(viewer_exe(), {clip, "--overrides", overrides, "--bake", baked});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::shared_ptr<const runtime::Clip> loaded = loader::load_clip(baked);
  ASSERT_EQ(loaded->node_count(), 2u);
  for (const char* node : {"actor", "creature"}) {
    const std::string expected = (dir / (std::string(node) + "_expected.pc2")).string(),
                      actual = (dir / (std::string(node) + "_baked.pc2")).string();
    r = test::run_oris({"bake", clip, "--node", node, "--overrides", overrides, "--pc2", expected, "--quiet"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    r = test::run_oris({"bake", baked, "--node", node, "--pc2", actual, "--quiet"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const PointCache e = read_point_cache(expected), a = read_point_cache(actual);
    ASSERT_EQ(e.positions.size(), a.positions.size()) << node;
    double worst = 0;
    for (size_t i = 0; i < e.positions.size(); ++i) worst = std::max(worst, double(std::fabs(e.positions[i] - a.positions[i])));
    EXPECT_LT(worst, 1e-6) << node << ": metres";
    // And the overrides did something: the baked clip differs from the original.
    const std::string original = (dir / (std::string(node) + "_original.pc2")).string();
    ASSERT_EQ(test::run_oris({"bake", clip, "--node", node, "--pc2", original, "--quiet"}).exit_code, 0);
    const PointCache o = read_point_cache(original);
    double moved = 0;
    for (size_t i = 0; i < o.positions.size(); ++i) moved = std::max(moved, double(std::fabs(o.positions[i] - a.positions[i])));
    EXPECT_GT(moved, 1e-3) << node;
  }
}

// "Opens anywhere": the Khronos glTF validator (tests/interop, npm) finds no error or warning in a baked
// clip. Skips without node or the packages unless ORIS_REQUIRE_DATA=1.
TEST(Viewer, BakedClipPassesTheKhronosValidator) {
  const fs::path interop = fs::path(ORIS_SOURCE_DIR) / "tests" / "interop";
  const bool node = std::system("command -v node >/dev/null 2>&1") == 0;
  if (!node || !fs::exists(interop / "node_modules" / "gltf-validator" / "package.json")) {
    if (test::data_required()) FAIL() << "ORIS_REQUIRE_DATA=1 but node or tests/interop/node_modules is missing";
    GTEST_SKIP() << "node or tests/interop/node_modules missing (scripts/install-deps.sh): validator check skipped";
  }
  const fs::path dir = test::fresh_temp_dir("viewer_validate");
  const std::string baked = (dir / "baked.clip.glb").string();
  test::OrisRun r = run(viewer_exe(), {procedural_clip_glb(), "--overrides", golden_overrides_file(dir), "--bake", baked});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run("node", {(interop / "validate.mjs").string(), baked});
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
}

TEST(Viewer, SavedOverridesRoundTripThroughOverridesIo) {
  const fs::path dir = test::fresh_temp_dir("viewer_save");
  const std::string saved = (dir / "saved.json").string(), again = (dir / "again.json").string();
  const std::string script = write_text(dir / "edit.script",
                                        "set-override jawOpen replace 0.8 0.5\n"
                                        "override-range jawOpen 104 115 2 3\n"
                                        "set-override mouthSmile_L multiply 1.5\n"
                                        "mirror mouthSmile_L\n"
                                        "mute browInnerUp\n"
                                        "corrective-amount 0.25\n"
                                        "save " + saved + "\n");
  test::OrisRun r = run(viewer_exe(), {procedural_clip_glb(), "--script", script, "--screenshot", (dir / "s.png").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Overrides o = read_overrides(saved);
  EXPECT_DOUBLE_EQ(o.corrective_amount, 0.25);
  ASSERT_EQ(o.layers.size(), 1u);
  const std::vector<WeightOverride>& w = o.layers[0].overrides;
  auto find = [&](const std::string& t, OverrideMode m) -> const WeightOverride* {
    for (const WeightOverride& x : w)
      if (x.target == t && x.mode == m) return &x;
    return nullptr;
  };
  const WeightOverride* jaw = find("jawOpen", OverrideMode::kReplace);
  ASSERT_NE(jaw, nullptr);
  EXPECT_DOUBLE_EQ(jaw->value, 0.8);
  EXPECT_DOUBLE_EQ(jaw->amount, 0.5);
  ASSERT_TRUE(jaw->frames.has_value());
  EXPECT_EQ((*jaw->frames)[0], 104);
  EXPECT_EQ((*jaw->frames)[1], 115);
  EXPECT_EQ(jaw->fade[0], 2);
  EXPECT_EQ(jaw->fade[1], 3);
  ASSERT_NE(find("mouthSmile_L", OverrideMode::kMultiply), nullptr);
  const WeightOverride* mirrored = find("mouthSmile_R", OverrideMode::kMultiply);
  ASSERT_NE(mirrored, nullptr);
  EXPECT_DOUBLE_EQ(mirrored->value, 1.5);
  EXPECT_NE(find("browInnerUp", OverrideMode::kMute), nullptr);
  EXPECT_EQ(w.size(), 4u);
  // The writer's text parses back to the same text, and the viewer loading and saving it changes nothing.
  EXPECT_EQ(format_overrides(parse_overrides(test::slurp(saved), saved)), test::slurp(saved));
  const std::string script2 = write_text(dir / "again.script", "save " + again + "\n");
  r = run(viewer_exe(), {procedural_clip_glb(), "--overrides", saved, "--script", script2, "--screenshot",
                         (dir / "s2.png").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(test::slurp(again), test::slurp(saved));
}

TEST(Viewer, BadUsageAndBadInput) {
  const fs::path dir = test::fresh_temp_dir("viewer_errors");
  EXPECT_EQ(run(viewer_exe(), {"--help"}).exit_code, 0);
  // No clip: --screenshot and --bake need one (exit 2 naming the flag), so do --overrides and --frame.
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"--screenshot", (dir / "none.png").string()},
        std::vector<std::string>{"--bake", (dir / "none.glb").string()}, std::vector<std::string>{"--overrides", "o.json"},
        std::vector<std::string>{"--frame", "3"}}) {
    const test::OrisRun u = run(viewer_exe(), args);
    EXPECT_EQ(u.exit_code, 2) << args[0];
    EXPECT_NE(u.err.find(args[0] + " needs CLIP.glb"), std::string::npos) << u.err;
  }
  EXPECT_FALSE(fs::exists(dir / "none.png"));
  EXPECT_FALSE(fs::exists(dir / "none.glb"));
  EXPECT_EQ(run(viewer_exe(), {procedural_clip_glb(), "--width", "12"}).exit_code, 2);
  EXPECT_EQ(run(viewer_exe(), {procedural_clip_glb(), "--capture", "c.json"}).exit_code, 2);
  const std::string out = (dir / "out.png").string();
  EXPECT_EQ(run(viewer_exe(), {procedural_clip_glb(), "--screenshot", out, "--frame", "5000"}).exit_code, 2);
  EXPECT_FALSE(fs::exists(out));
  const std::string missing = (dir / "missing.glb").string();
  test::OrisRun r = run(viewer_exe(), {missing, "--screenshot", out});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(missing), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  // Overrides naming a target the clip lacks: exit 1 naming the overrides file, no baked clip.
  const std::string bad = write_text(dir / "bad.json", test::slurp(golden_overrides_file(dir)));
  Overrides o = read_overrides(bad);
  o.layers[0].overrides[0].target = "noSuchTarget";
  write_overrides(o, bad);
  const std::string baked = (dir / "baked.glb").string();
  r = run(viewer_exe(), {procedural_clip_glb(), "--overrides", bad, "--bake", baked});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(bad), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("noSuchTarget"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(baked));
  // A script with an unknown command: exit 1 naming the script and line.
  const std::string script = write_text(dir / "bad.script", "scrub 104\nfly away\n");
  r = run(viewer_exe(), {procedural_clip_glb(), "--script", script, "--screenshot", out});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(script + ": line 2"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

std::string headless_exe() { return (fs::path(viewer_exe()).parent_path() / "oris-viewer-headless").string(); }

// No clip on the command line: the script's `open PATH` (the "Open clip" button's path) loads it. A file
// that does not load is an error in the UI and on stderr, not an exit; a later open of a good clip
// shows what the clip on the command line shows, and opening again drops the edits.
TEST(Viewer, OpenLoadsAClipAsTheCommandLineDoes) {
  const fs::path dir = test::fresh_temp_dir("viewer_open");
  const std::string clip = procedural_clip_glb(), missing = (dir / "missing.glb").string();
  const std::string reference = (dir / "reference.png").string();
  test::OrisRun r = run(viewer_exe(), {clip, "--screenshot", reference});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string empty = (dir / "empty.png").string(), failed = (dir / "failed.png").string(),
                    opened = (dir / "opened.png").string(), reopened = (dir / "reopened.png").string();
  const std::string script = write_text(dir / "open.script", "screenshot " + empty + "\nopen " + missing + "\nscreenshot " +
                                                                 failed + "\nopen " + clip + "\nscreenshot " + opened +
                                                                 "\nset-override jawOpen replace 0.9\nscrub 112\nopen " + clip +
                                                                 "\nscreenshot " + reopened + "\n");
  r = run(headless_exe(), {"--script", script});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find(missing), std::string::npos) << r.err;  // the failed open names the file
  const render::RgbaImage ref = render::read_png(reference);
  EXPECT_EQ(test::changed_fraction(render::read_png(opened), ref), 0.0);
  EXPECT_EQ(test::changed_fraction(render::read_png(reopened), ref), 0.0);  // the edits and the frame reset
  // The empty viewer shows no clip; the failed open adds its error line to it.
  EXPECT_GT(test::changed_fraction(render::read_png(empty), ref), 0.02);
  EXPECT_GT(test::changed_fraction(render::read_png(failed), render::read_png(empty)), 0.0);
  // With no clip open, a command that needs one is bad input naming the script line.
  const std::string needs = write_text(dir / "needs.script", "wait 1\nscrub 104\n");
  r = run(headless_exe(), {"--script", needs});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(needs + ": line 2"), std::string::npos) << r.err;
}

// --capture/--rig: the Solver QA view (samples/viewer/capture_qa_view.h) beside the 3D view, with the
// capture's tracked markers drawn over the helmet camera's picture. The capture is synthesized from the
// procedural rig (whose neutral, in metres, is the clip's actor) over four of the clip's frames.
TEST(Viewer, CaptureShowsTheSolverQaView) {
  const fs::path dir = test::fresh_temp_dir("viewer_qa");
  const std::string desc = test::write_procedural_rig(dir).string();
  const std::string weights = write_text(dir / "w.csv", "frame,jawOpen,mouthSmile_L\n100,0,0\n101,0.3,0.1\n102,0.6,0.2\n103,0.8,0.3\n");
  test::OrisRun r = test::run_oris({"synth", "--rig", desc, "--weights", weights, "--out", (dir / "cap").string(), "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string capture = (dir / "cap" / "capture.json").string();
  const std::string with_qa = (dir / "qa.png").string(), without = (dir / "plain.png").string();
  r = run(viewer_exe(), {procedural_clip_glb(), "--capture", capture, "--rig", desc, "--frame", "102", "--screenshot", with_qa});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run(viewer_exe(), {procedural_clip_glb(), "--frame", "102", "--screenshot", without});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The tracked dots are green (CaptureQaStyle::tracked_color): many in the QA half of the 3D view, none without.
  auto green = [](const render::RgbaImage& img) {
    int n = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = img.width / 2; x < img.width; ++x) {
        const render::Rgba8 p = img.pixel(x, y);
        n += p.g > 180 && p.r < 90 && p.b < 120;
      }
    return n;
  };
  EXPECT_GT(green(render::read_png(with_qa)), 50);
  EXPECT_EQ(green(render::read_png(without)), 0);
  // A capture that is not there: exit 1 naming it.
  const std::string missing = (dir / "missing.capture.json").string();
  r = run(viewer_exe(), {procedural_clip_glb(), "--capture", missing, "--rig", desc, "--screenshot", with_qa + ".2"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(missing), std::string::npos) << r.err;
}

TEST(Viewer, FootageBehindTheSolverQaView) {
  const fs::path dir = test::fresh_temp_dir("viewer_footage");
  const std::string desc = test::write_procedural_rig(dir).string();
  const std::string weights = write_text(dir / "w.csv", "frame,jawOpen,mouthSmile_L\n101,0.3,0.1\n102,0.6,0.2\n");
  std::vector<Camera> cameras = test::procedural_setup().cameras;  // the default helmet at 640x360
  for (Camera& c : cameras) {
    c.width = 640;
    c.height = 360;
  }
  write_cameras(cameras, (dir / "small.cameras.json").string());
  test::OrisRun r = test::run_oris({"synth", "--rig", desc, "--weights", weights, "--cameras", (dir / "small.cameras.json").string(),
                                    "--out", (dir / "cap").string(), "--footage", "--calibration-poses", "1", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string capture = (dir / "cap" / "capture.json").string();
  const std::string footage = "hmc_left=" + (dir / "cap" / "footage" / "hmc_left" / "frame.%05d.png").string();
  const std::string with_footage = (dir / "footage.png").string(), without = (dir / "mesh.png").string();
  r = run(viewer_exe(), {procedural_clip_glb(), "--capture", capture, "--rig", desc, "--footage", footage, "--frame", "102",
                         "--screenshot", with_footage});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run(viewer_exe(), {procedural_clip_glb(), "--capture", capture, "--rig", desc, "--frame", "102", "--screenshot", without});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The QA half: the grey footage (r = g = b, lit skin) instead of the reddish shaded mesh (the panels' grey
  // text is in both).
  auto grey = [](const render::RgbaImage& img) {
    int n = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = img.width / 2; x < img.width; ++x) {
        const render::Rgba8 p = img.pixel(x, y);
        n += p.r > 60 && p.r == p.g && p.g == p.b;
      }
    return n;
  };
  EXPECT_GT(grey(render::read_png(with_footage)), grey(render::read_png(without)) + 2000);
  // --footage needs --capture; a camera the capture lacks is named.
  EXPECT_EQ(run(viewer_exe(), {procedural_clip_glb(), "--footage", footage, "--screenshot", (dir / "x.png").string()}).exit_code, 2);
  r = run(viewer_exe(), {procedural_clip_glb(), "--capture", capture, "--rig", desc, "--footage", "hmc_top=" + footage.substr(9),
                         "--screenshot", (dir / "y.png").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("hmc_top"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "y.png"));
}

// Xvfb on a display it picks itself (-displayfd), killed by its pid at the end.
class Xvfb {
 public:
  Xvfb() {
    int fds[2];
    if (::pipe(fds) != 0) return;
    pid_ = ::fork();
    if (pid_ == 0) {
      ::close(fds[0]);
      const std::string fd = std::to_string(fds[1]);
      // -noreset: no server regeneration when a client leaves (Xvfb would write -displayfd again).
      ::execlp("Xvfb", "Xvfb", "-displayfd", fd.c_str(), "-noreset", "-screen", "0", "1280x800x24", "-nolisten",
               "tcp", static_cast<char*>(nullptr));
      ::_exit(127);
    }
    ::close(fds[1]);
    display_fd_ = fds[0];  // kept open while Xvfb runs: a later write to a closed pipe would kill it (SIGPIPE)
    char buf[32] = {0};
    const ssize_t n = ::read(display_fd_, buf, sizeof buf - 1);
    if (n > 0) display_ = ":" + std::string(buf, size_t(n)).substr(0, std::string(buf).find('\n'));
  }
  ~Xvfb() {
    if (display_fd_ >= 0) ::close(display_fd_);
    if (pid_ > 0) {
      ::kill(pid_, SIGTERM);
      int status = 0;
      ::waitpid(pid_, &status, 0);
    }
  }
  const std::string& display() const { return display_; }

 private:
  pid_t pid_ = -1;
  int display_fd_ = -1;
  std::string display_;
};

bool xvfb_installed() { return std::system("command -v Xvfb >/dev/null 2>&1") == 0; }

TEST(Viewer, WindowUnderXvfbRunsAScriptAndExitsCleanly) {
  if (!xvfb_installed()) {
    if (test::data_required()) FAIL() << "ORIS_REQUIRE_DATA=1 but Xvfb is not installed (scripts/install-deps.sh)";
    GTEST_SKIP() << "Xvfb is not installed (scripts/install-deps.sh installs it): the window test is skipped";
  }
  const Xvfb x;
  ASSERT_FALSE(x.display().empty()) << "Xvfb did not start";
  const fs::path dir = test::fresh_temp_dir("viewer_window");
  const std::string saved = (dir / "window.json").string(), shot = (dir / "window.png").string();
  const std::string script = write_text(dir / "window.script",
                                        "wait 2\n"
                                        "set-override jawOpen replace 0.8\n"
                                        "scrub 110\n"
                                        "wait 2\n"
                                        "screenshot " + shot + "\n"
                                        "save " + saved + "\n"
                                        "quit\n");
  const test::OrisRun r = run(viewer_exe(), {procedural_clip_glb(), "--script", script, "--width", "1024", "--height", "600"},
                              "DISPLAY=" + x.display() + " LIBGL_ALWAYS_SOFTWARE=1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Overrides o = read_overrides(saved);
  ASSERT_EQ(o.layers.size(), 1u);
  ASSERT_EQ(o.layers[0].overrides.size(), 1u);
  EXPECT_EQ(o.layers[0].overrides[0].target, "jawOpen");
  EXPECT_EQ(o.layers[0].overrides[0].mode, OverrideMode::kReplace);
  EXPECT_DOUBLE_EQ(o.layers[0].overrides[0].value, 0.8);
  const render::RgbaImage window = render::read_png(shot);
  EXPECT_EQ(window.width, 1024);
  EXPECT_EQ(window.height, 600);
  // The window shows what --screenshot renders for the same state (both llvmpipe): the same panels and mesh.
  const std::string headless = (dir / "headless.png").string();
  const std::string script2 = write_text(dir / "same.script", "set-override jawOpen replace 0.8\nscrub 110\n");
  const test::OrisRun h = run(viewer_exe(), {procedural_clip_glb(), "--script", script2, "--screenshot", headless,
                                             "--width", "1024", "--height", "600"});
  ASSERT_EQ(h.exit_code, 0) << h.err;
  EXPECT_LT(test::changed_fraction(window, render::read_png(headless)), 0.02);
}

// The window with no clip: the script's `open` (the Open button's path) of a missing file leaves it
// running with the error, a later open of the clip shows what --screenshot renders for it.
TEST(Viewer, WindowWithoutAClipOpensOneFromTheScript) {
  if (!xvfb_installed()) {
    if (test::data_required()) FAIL() << "ORIS_REQUIRE_DATA=1 but Xvfb is not installed (scripts/install-deps.sh)";
    GTEST_SKIP() << "Xvfb is not installed (scripts/install-deps.sh installs it): the window test is skipped";
  }
  const Xvfb x;
  ASSERT_FALSE(x.display().empty()) << "Xvfb did not start";
  const fs::path dir = test::fresh_temp_dir("viewer_window_open");
  const std::string missing = (dir / "missing.glb").string(), shot = (dir / "window.png").string();
  const std::string script = write_text(dir / "open.script", "wait 2\nopen " + missing + "\nwait 2\nopen " +
                                                                 procedural_clip_glb() + "\nwait 2\nscreenshot " + shot +
                                                                 "\nquit\n");
  const test::OrisRun r = run(viewer_exe(), {"--script", script, "--width", "1024", "--height", "600"},
                              "DISPLAY=" + x.display() + " LIBGL_ALWAYS_SOFTWARE=1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find(missing), std::string::npos) << r.err;
  const std::string headless = (dir / "headless.png").string();
  const test::OrisRun h =
      run(viewer_exe(), {procedural_clip_glb(), "--screenshot", headless, "--width", "1024", "--height", "600"});
  ASSERT_EQ(h.exit_code, 0) << h.err;
  EXPECT_LT(test::changed_fraction(render::read_png(shot), render::read_png(headless)), 0.02);
}

}  // namespace
