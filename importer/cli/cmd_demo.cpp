// `oris demo [--out DIR]`: the whole pipeline that exists so far, on the built-in procedural rig,
// run through the same subcommands a user would call, then a list of where everything is.
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "arg_parser.h"
#include "commands.h"
#include "oris/importer/formats/overrides_io.h"
#include "oris/importer/formats/weights_csv_io.h"

using namespace oris::importer;

namespace oris::cli {

namespace fs = std::filesystem;

namespace {

// Runs one subcommand in-process with `args` (args[0] is its name), as `oris` would.
int run_step(const char* title, int (*command)(int, char**), std::vector<std::string> args) {
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::printf("== %s\n", title);
  std::fflush(stdout);
  const auto start = std::chrono::steady_clock::now();
  const int rc = command(static_cast<int>(args.size()), argv.data());
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("   (%.2f s)\n", s);
  return rc;
}

// Runs the viewer's headless build (samples/viewer, ORIS_VIEWER_HEADLESS_EXE: set by its CMake when the
// viewer is built) with `args`; returns its exit status, or -1 when this build has no viewer.
int run_viewer_step(const char* title, const std::vector<std::string>& args) {
#ifdef ORIS_VIEWER_HEADLESS_EXE
  std::string command = "'" + std::string(ORIS_VIEWER_HEADLESS_EXE) + "'";
  for (const std::string& a : args) command += " '" + a + "'";  // demo paths: no quotes in them
  std::printf("== %s\n", title);
  std::fflush(stdout);
  const auto start = std::chrono::steady_clock::now();
  const int status = std::system(command.c_str());
  std::printf("   (%.2f s)\n", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  return status == 0 ? 0 : 1;
#else
  (void)title;
  (void)args;
  return -1;
#endif
}

// A small animator layer for the demo's override render: the jaw held shut over the speech, a smile
// added (spec/formats.md "Animator overrides").
void write_demo_overrides(const std::string& path) {
  Overrides o;
  OverrideLayer layer;
  layer.name = "demo: hold the jaw, add a smile";
  WeightOverride jaw;
  jaw.target = "jawOpen";
  jaw.mode = OverrideMode::kMultiply;
  jaw.value = 0.2;
  jaw.frames = std::array<int, 2>{60, 90};
  jaw.fade = {3, 0};
  WeightOverride smile;
  smile.target = "mouthSmile_L";
  smile.mode = OverrideMode::kAdd;
  smile.value = 0.6;
  layer.overrides = {jaw, smile};
  o.layers.push_back(layer);
  write_overrides(o, path);
}

// Every file the demo writes, in --out.
struct DemoPaths {
  explicit DemoPaths(const fs::path& dir) : out(dir) {}
  const fs::path out;
  const std::string glb = (out / "procedural.glb").string();
  const std::string rig = (out / "procedural.rig.json").string();
  const std::string front = (out / "procedural-annotation.png").string();
  const std::string mouth = (out / "procedural-annotation-mouth.png").string();
  const std::string performance = (out / "performance.csv").string();
  const std::string capture = (out / "capture").string();
  const std::string clip = (out / "performance.glb").string();
  const std::string solved = (out / "solved.pc2").string();
  const std::string report = (out / "solve-report.json").string();
  const std::string metrics = (out / "metrics.json").string();
  const std::string plot = (out / "error-per-frame.png").string();
  const std::string baked = (out / "baked.pc2").string();
  const std::string baked_portable = (out / "baked-portable.pc2").string();
  const std::string bake_metrics = (out / "bake-vs-solve.json").string();
  const std::string portable_metrics = (out / "portable-vs-solve.json").string();
  const std::string creature = (out / "creature.glb").string();
  const std::string creature_rig = (out / "creature.rig.json").string();
  const std::string creature_front = (out / "creature-front.png").string();
  const std::string both = (out / "performance-creature.glb").string();
  const std::string creature_baked = (out / "creature-baked.pc2").string();
  const std::string overrides = (out / "overrides.json").string();
  const std::string helmet_shot = (out / "helmet").string();
  const std::string footage_performance = (out / "footage-performance.csv").string();
  const std::string helmet = (out / "helmet.cameras.json").string();
  const std::string calibration_report = (out / "calibration-report.json").string();
  const std::string calibration_error = (out / "calibration-vs-truth.json").string();
};

// Three frames of the performance as the helmet films them (a smile, a blink), with the helmet's calibration
// sequence through the same wide HMC lenses; the helmet calibrated, against its truth.
int calibrate_demo_helmet(const DemoPaths& p) {
  const WeightsTable performance = read_weights_csv(p.performance);
  WeightsTable slice = performance;
  constexpr int kFirst = 38, kCount = 3;  // a smile and the blink at row 40
  slice.frames.assign(performance.frames.begin() + kFirst, performance.frames.begin() + kFirst + kCount);
  slice.values = performance.values.middleRows(kFirst, kCount);
  write_weights_csv(slice, p.footage_performance);
  if (int rc = run_step("film three frames with the helmet cameras (skin, painted dots, eyes, wide lenses, sensor noise) "
                        "and the helmet's calibration sequence: a ChArUco board at 30 poses through the same lenses",
                        run_synth, {"synth", "--rig", p.rig, "--weights", p.footage_performance, "--out", p.helmet_shot,
                                    "--footage", "--calibration-poses", "30"}))
    return rc;
  const std::string board = p.helmet_shot + "/calibration/board.board.json";
  if (int rc = run_step("calibrate the helmet: lenses, then the cameras' relative pose (OpenCV)", run_calibrate,
                        {"calibrate", "--board", board, "--camera", "hmc_left=" + p.helmet_shot + "/calibration/hmc_left/calib.%04d.png",
                         "--camera", "hmc_right=" + p.helmet_shot + "/calibration/hmc_right/calib.%04d.png", "--out", p.helmet,
                         "--report", p.calibration_report}))
    return rc;
  return run_step("the calibration against the true lenses (goals: focal 0.2%, rotation 0.05 deg, baseline 0.2 mm)",
                  run_eval_calibration, {"calibration", "--helmet", p.helmet, "--truth", p.helmet_shot + "/truth.cameras.json",
                                         "--out", p.calibration_error});
}

// The procedural face rig, annotated, and its annotation rendered.
int build_demo_rig(const DemoPaths& p) {
  if (int rc = run_step("build the procedural face rig", run_rig_procedural, {"procedural", "--out", p.glb})) return rc;
  if (int rc = run_step("annotate it", run_rig_annotate, {"annotate", p.glb, "--preset", "procedural", "--out", p.rig}))
    return rc;
  if (int rc = run_step("render the annotation", run_rig_preview, {"preview", p.rig, "--out", p.front, "--view", "front"}))
    return rc;
  if (int rc = run_step("render the mouth contours", run_rig_preview, {"preview", p.rig, "--out", p.mouth, "--view", "mouth"}))
    return rc;
  return 0;
}

// A scripted performance, its synthetic capture, the solve and its error against the ground truth.
int solve_demo_performance(const DemoPaths& p) {
  if (int rc = run_step("script a performance (blinks, smiles, speech, lip rolls)", run_synth,
                        {"synth", "script", "--out", p.performance, "--frames", "90"}))
    return rc;
  if (int rc = run_step("synthesize its capture through two helmet cameras", run_synth,
                        {"synth", "--rig", p.rig, "--weights", p.performance, "--out", p.capture}))
    return rc;
  if (int rc = run_step("solve it: blendshape fit with sliding contours, then Laplacian correctives", run_solve,
                        {"solve", "--rig", p.rig, "--capture", p.capture + "/capture.json", "--out", p.clip, "--pc2",
                         p.solved, "--report", p.report}))
    return rc;
  if (int rc = run_step("measure the solve against the ground truth", run_eval,
                        {"eval", "--rig", p.rig, "--truth", p.capture + "/truth.pc2", "--solved", p.solved, "--out",
                         p.metrics, "--plot", p.plot}))
    return rc;
  return 0;
}

// The clip inspected, baked exactly and as a glTF viewer plays it, both against the solve.
int bake_demo_clip(const DemoPaths& p) {
  if (int rc = run_step("what the clip holds", run_inspect, {"inspect", p.clip})) return rc;
  if (int rc = run_step("bake the clip: blendshapes + exact (decoded) correctives", run_bake,
                        {"bake", p.clip, "--node", "actor", "--pc2", p.baked}))
    return rc;
  if (int rc = run_step("the baked clip against the uncompressed solve (goal: max 0.1 mm)", run_eval,
                        {"eval", "--rig", p.rig, "--truth", p.solved, "--solved", p.baked, "--out", p.bake_metrics}))
    return rc;
  if (int rc = run_step("bake what a glTF viewer shows: morph targets only, portable correctives", run_bake,
                        {"bake", p.clip, "--node", "actor", "--pc2", p.baked_portable, "--portable"}))
    return rc;
  if (int rc = run_step("the viewer's version against the solve (goal: max 0.5 mm)", run_eval,
                        {"eval", "--rig", p.rig, "--truth", p.solved, "--solved", p.baked_portable, "--out",
                         p.portable_metrics}))
    return rc;
  return 0;
}

// The creature sculpted and rendered, the clip retargeted onto it, inspected and baked.
int retarget_demo_creature(const DemoPaths& p) {
  if (int rc = run_step("sculpt a wide-mouthed creature and deformation-transfer every shape onto it", run_rig_creature,
                        {"creature", p.glb, "--preset", "wide-mouth", "--out", p.creature, "--rig-description", p.rig,
                         "--out-rig-description", p.creature_rig}))
    return rc;
  if (int rc = run_step("render the creature", run_rig_preview,
                        {"preview", p.creature_rig, "--out", p.creature_front, "--view", "front"}))
    return rc;
  if (int rc = run_step("retarget the clip: weights copied, correctives transferred, lip-sync deformer", run_retarget,
                        {"retarget", "--clip", p.clip, "--creature", p.creature, "--out", p.both, "--rig", p.rig}))
    return rc;
  if (int rc = run_step("what the retargeted clip holds (nodes actor and creature)", run_inspect, {"inspect", p.both}))
    return rc;
  if (int rc = run_step("bake the creature through the runtime", run_bake,
                        {"bake", p.both, "--node", "creature", "--pc2", p.creature_baked}))
    return rc;
  return 0;
}

// Actor and creature rendered at two frames and two views, and the actor with animator overrides.
int render_demo_frames(const DemoPaths& p) {
  // Frame 66 is mid-speech (the jaw open on a syllable), frame 36 mid-smile.
  write_demo_overrides(p.overrides);
  for (const char* node : {"actor", "creature"})
    for (const char* frame : {"36", "66"})
      for (const char* view : {"front", "mouth"}) {
        const std::string png = (p.out / (std::string(node) + "-" + frame + "-" + view + ".png")).string();
        const std::string title = std::string("render the ") + node + " at frame " + frame + ", " + view +
                                  " (runtime GPU path, OSMesa)";
        if (int rc = run_step(title.c_str(), run_render,
                              {"render", p.both, "--node", node, "--frame", frame, "--camera", view, "--out", png,
                               "--size", "384x384"}))
          return rc;
      }
  if (int rc = run_step("render the actor at frame 66 with animator overrides (jaw x 0.2 from frame 60, smile added)", run_render,
                        {"render", p.both, "--node", "actor", "--frame", "66", "--camera", "front", "--overrides",
                         p.overrides, "--out", (p.out / "actor-66-overrides.png").string(), "--size", "384x384"}))
    return rc;
  return 0;
}

// The viewer's screenshot at frame 66 from a scripted input: 0 when taken, -1 when this build has no
// viewer, 1 when it failed or the script could not be written.
int demo_viewer(const DemoPaths& p) {
  const std::string viewer_script = (p.out / "viewer-script.txt").string();
  {
    std::ofstream script(viewer_script);  // the viewer's scripted input (samples/viewer/viewer_script.h)
    script << "view both\nselect jawOpen\n";
    if (!script) {
      std::fprintf(stderr, "oris demo: %s: cannot write\n", viewer_script.c_str());
      return 1;
    }
  }
  return run_viewer_step(
      "the viewer at frame 66, actor and creature, with the overrides (oris-viewer --screenshot, OSMesa)",
      {p.both, "--overrides", p.overrides, "--frame", "66", "--script", viewer_script, "--screenshot",
       (p.out / "viewer-66.png").string()});
}

// What the demo wrote, one line a file.
void print_demo_contents(const DemoPaths& p, int viewer) {
  std::printf("\nDone. In %s:\n", p.out.string().c_str());
  std::printf("  %-34s the procedural face rig (glTF 2.0, morph targets)\n", "procedural.glb");
  std::printf("  %-34s its rig description (markers, contours, corneas, border)\n", "procedural.rig.json");
  std::printf("  %-34s the annotation, front view\n", "procedural-annotation.png");
  std::printf("  %-34s the lip candidate contours\n", "procedural-annotation-mouth.png");
  std::printf("  %-34s a scripted 90-frame performance (weights CSV)\n", "performance.csv");
  std::printf("  %-34s its synthetic capture: markers, bundles, traced curves\n", "capture/capture.json");
  std::printf("  %-34s the ground truth (meshes in metres, weights)\n", "capture/truth.pc2, truth_weights.csv");
  std::printf("  %-34s the helmet cameras used\n", "capture/cameras.json");
  std::printf("  %-34s the solved performance clip (glTF 2.0: weights animation, compressed correctives)\n", "performance.glb");
  std::printf("  %-34s every solved frame's mesh (metres)\n", "solved.pc2");
  std::printf("  %-34s per-frame residuals, contour choices, ms per stage\n", "solve-report.json");
  std::printf("  %-34s vertex error per region in mm, and its plot per frame\n", "metrics.json, error-per-frame.png");
  std::printf("  %-34s the clip baked (exact correctives) and as a glTF viewer plays it\n", "baked.pc2, baked-portable.pc2");
  std::printf("  %-34s both against the uncompressed solve, mm\n", "bake-vs-solve.json, portable-vs-solve.json");
  std::printf("  %-34s the wide-mouth creature rig (same topology) and its description\n", "creature.glb, .rig.json");
  std::printf("  %-34s the creature, front view\n", "creature-front.png");
  std::printf("  %-34s one clip, nodes actor and creature (lip-sync deformer applied)\n", "performance-creature.glb");
  std::printf("  %-34s every creature frame, baked by the runtime\n", "creature-baked.pc2");
  std::printf("  %-34s actor and creature at frames 36 and 66, front and mouth\n", "{actor,creature}-{36,66}-*.png");
  std::printf("  %-34s animator overrides, and frame 66 rendered with them\n", "overrides.json, actor-66-overrides.png");
  std::printf("  %-34s three frames as each helmet camera films them (PNG, 1920x1080 grey)\n", "helmet/footage/<camera>/");
  std::printf("  %-34s what a perfect tracker returns from them; the true lenses\n", "helmet/truth_tracks.json, truth.cameras.json");
  std::printf("  %-34s the helmet's calibration sequence (ChArUco board, both cameras, the same lenses)\n", "helmet/calibration");
  std::printf("  %-34s the calibrated helmet, its report, and its error against the truth\n",
              "helmet.cameras.json, calibration-*.json");
  if (viewer == 0)
    std::printf("  %-34s the viewer's picture of frame 66 (panels included, viewer-script.txt); open it with\n"
                "  %-34s oris-viewer %s --overrides %s\n",
                "viewer-66.png", "", p.both.c_str(), p.overrides.c_str());
  else
    std::printf("\nThis build has no viewer (samples/viewer needs GLFW, Dear ImGui and OSMesa).\n");
}

}  // namespace

int run_demo(int argc, char** argv) {
  ArgParser args("oris demo", "Runs everything oris can do so far on the built-in procedural face rig.");
  args.option("out", "DIR", "where to write the results", false, "oris-demo");
  if (!args.parse(argc, argv)) return 0;
  const fs::path out = args.get("out");
  fs::create_directories(out);
  const DemoPaths paths(out);

  if (int rc = build_demo_rig(paths)) return rc;
  if (int rc = solve_demo_performance(paths)) return rc;
  if (int rc = bake_demo_clip(paths)) return rc;
  if (int rc = retarget_demo_creature(paths)) return rc;
  if (int rc = render_demo_frames(paths)) return rc;
  if (int rc = calibrate_demo_helmet(paths)) return rc;
  const int viewer = demo_viewer(paths);
  if (viewer > 0) return viewer;

  print_demo_contents(paths, viewer);
  return 0;
}

}  // namespace oris::cli
