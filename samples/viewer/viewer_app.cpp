// oris-viewer's program logic (samples/viewer/viewer_app.h).
#include "viewer_app.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#include <imgui.h>
#include <backends/imgui_impl_opengl3.h>

#include <algorithm>
#include <map>
#include <cstdio>
#include <cstdlib>

#include "arg_parser.h"
#include "command_files.h"
#include "oris/importer/formats/capture_io.h"
#include "oris/importer/retarget/clip_overrides_bake.h"
#include "oris/importer/core/input_error.h"
#include "oris/importer/formats/load_rig.h"
#include "oris/importer/formats/rig_description_io.h"
#include "oris/loader/load_clip.h"
#include "oris/render/png.h"
#include "viewer_scene.h"
#include "viewer_ui.h"
#if ORIS_VIEWER_HAS_QA
#include "capture_qa_view.h"
#include "footage_backdrop.h"

using namespace oris::importer;
#endif

namespace oris::viewer {

std::optional<ViewerOptions> parse_viewer_options(int argc, char** argv) {
  cli::ArgParser args("oris-viewer",
                      "Plays a performance clip on the runtime's GPU path with its animator overrides: timeline, "
                      "actor and creature, every target's curve and override, the solver QA view; --screenshot "
                      "renders headless (OSMesa), --bake writes the clip with the overrides applied. Without CLIP.glb "
                      "the window opens empty with an \"Open clip\" row (or the script's `open PATH`).");
  args.positional_list("clip", "CLIP.glb (optional: at most one), written by `oris solve`, `oris merge` or `oris retarget`; "
                               "--screenshot, --bake, --overrides, --capture and --frame need it", 0);
  args.option("overrides", "O.json", "animator overrides (oris.overrides, spec/formats.md) to start from");
  args.option("capture", "CAPTURE.capture.json", "the capture the clip was solved from (the Solver QA view; needs --rig)");
  args.option("rig", "RIG.rig.json", "the actor's rig description (markers, for the Solver QA view)");
  args.repeated_option("footage", "NAME=PATTERN", "a helmet camera's footage (frame pattern or video) behind the Solver QA "
                       "view, undistorted with the capture camera's lens (needs --capture)");
  args.option("screenshot", "OUT.png", "render one frame headless (OSMesa, no window or display), panels included");
  args.option("frame", "N", "the capture frame to show (default: the clip's first)");
  args.option("bake", "OUT.glb", "write the clip with the overrides applied (plays anywhere without them)");
  args.option("width", "W", "window or screenshot width in pixels", false, "1280");
  args.option("height", "H", "window or screenshot height in pixels", false, "720");
  args.option("script", "FILE", "scripted input: one command a line (scrub 40, set-override jawOpen replace 0.8, "
                                "save O.json, screenshot S.png, quit; samples/viewer/viewer_script.h)");
  if (!args.parse(argc, argv)) return std::nullopt;
  ViewerOptions o;
  const std::vector<std::string>& clips = args.list("clip");
  if (clips.size() > 1) throw cli::UsageError("oris-viewer: one CLIP.glb at most, got '" + clips[1] + "' after it");
  if (!clips.empty()) o.clip = clips[0];
  for (auto [flag, field] : {std::pair{"overrides", &o.overrides}, std::pair{"capture", &o.capture},
                             std::pair{"rig", &o.rig}, std::pair{"screenshot", &o.screenshot},
                             std::pair{"bake", &o.bake}, std::pair{"script", &o.script}})
    if (args.has(flag)) *field = args.get(flag);
  if (args.has("frame")) o.frame = args.get_int("frame");
  o.footage = args.list("footage");
  if (!o.footage.empty() && o.capture.empty())
    throw cli::UsageError("oris-viewer: --footage needs --capture and --rig (the footage is the Solver QA view's backdrop)");
  const long w = args.get_int("width"), h = args.get_int("height");
  if (w < 320 || h < 240 || w > 8192 || h > 8192)
    throw cli::UsageError("oris-viewer: --width and --height expect 320..8192 x 240..8192 pixels, got " +
                          std::to_string(w) + " x " + std::to_string(h));
  o.width = int(w);
  o.height = int(h);
  if (o.capture.empty() != o.rig.empty())
    throw cli::UsageError("oris-viewer: --capture and --rig go together (the QA view needs the rig's markers)");
  if (o.clip.empty())
    for (auto [flag, given] : {std::pair{"--screenshot", !o.screenshot.empty()}, std::pair{"--bake", !o.bake.empty()},
                               std::pair{"--overrides", !o.overrides.empty()}, std::pair{"--capture", !o.capture.empty()},
                               std::pair{"--frame", o.frame.has_value()}})
      if (given)
        throw cli::UsageError(std::string("oris-viewer: ") + flag + " needs CLIP.glb (usage: oris-viewer CLIP.glb " + flag +
                              " ...; without a clip the window opens empty: see --help)");
  if (o.frame && o.screenshot.empty() && o.script.empty() && !o.bake.empty())
    throw cli::UsageError("oris-viewer: --frame applies to the window or --screenshot, not to --bake");
  // --bake over the clip it reads, a screenshot over the overrides, a FIFO as an output: refused here.
  cli::CommandFiles files("oris-viewer");
  for (auto [flag, path] : {std::pair{"CLIP.glb", &o.clip}, std::pair{"--overrides", &o.overrides},
                            std::pair{"--capture", &o.capture}, std::pair{"--rig", &o.rig},
                            std::pair{"--script", &o.script}})
    if (!path->empty()) files.input(flag, *path);
  for (auto [flag, path] : {std::pair{"--screenshot", &o.screenshot}, std::pair{"--bake", &o.bake}})
    if (!path->empty()) files.output(flag, *path);
  files.check();
  return o;
}

struct ViewerApp::Qa {
  Capture capture;
  LoadedRig rig;
#if ORIS_VIEWER_HAS_QA
  std::map<std::string, std::unique_ptr<FootageBackdrop>> footage;  // by camera name
  std::unique_ptr<CaptureQaView> view;
#endif
  std::string summary;
};

struct ViewerApp::Gl {
  std::unique_ptr<ViewerScene> scene;
  TargetCurves curves;
  bool imgui_renderer = false;
};

namespace {

std::shared_ptr<const runtime::Clip> load_clip_file(const std::string& path) {
  try {
    return loader::load_clip(path);
  } catch (const gltf::GltfError& e) {
    throw InputError(e.file(), e.field(), e.expected());
  }
}

}  // namespace

ViewerApp::ViewerApp(const ViewerOptions& options) : options_(options) {
  open_path_.fill('\0');
  if (!options.script.empty()) script_ = read_script(options.script);
  if (options.clip.empty()) return;  // the empty viewer: parse_viewer_options refused what needs a clip
  std::copy_n(options.clip.begin(), std::min(options.clip.size(), open_path_.size() - 1), open_path_.begin());
  const std::shared_ptr<const runtime::Clip> clip = load_clip_file(options.clip);
  state_ = std::make_unique<ViewerState>(clip, options.clip);
  if (!options.overrides.empty()) {
    state_->load_overrides(options.overrides);
    state_->status().clear();  // the path field says which file; the status line is for what the user does
  }
  if (options.frame) {
    if (*options.frame < clip->start_frame() || *options.frame > clip->last_frame())
      throw cli::UsageError("oris-viewer: --frame " + std::to_string(*options.frame) + " is outside the clip's frames " +
                            std::to_string(clip->start_frame()) + ".." + std::to_string(clip->last_frame()) + " (" +
                            options.clip + ")");
    state_->set_frame(double(*options.frame));
  }
  if (!options.capture.empty()) {
    qa_ = std::make_unique<Qa>();
    qa_->capture = read_capture(options.capture);
    qa_->rig = load_rig(options.rig);
    validate_capture_against_rig(qa_->capture, qa_->rig.description, options.capture);
    if (qa_->capture.cameras.empty()) throw InputError(options.capture, "cameras", "at least one helmet camera");
#if ORIS_VIEWER_HAS_QA
    for (const std::string& argument : options.footage) {
      const FootageSource source = parse_footage_source(argument, "--footage");
      const int c = qa_->capture.find_camera(source.camera);
      if (c < 0) throw InputError(options.capture, "cameras", "a camera \"" + source.camera + "\" (named by --footage " + argument + ")");
      if (qa_->footage.count(source.camera)) throw cli::UsageError("oris-viewer: --footage names camera " + source.camera + " twice");
      qa_->footage[source.camera] =
          std::make_unique<FootageBackdrop>(qa_->capture.cameras[size_t(c)], source.path, qa_->capture.first_frame);
    }
#endif
  }
}

bool ViewerApp::open_clip(const std::string& path) {
  const size_t shown = std::min(path.size(), open_path_.size() - 1);  // the path field shows it, to correct
  std::copy_n(path.begin(), shown, open_path_.begin());
  open_path_[shown] = '\0';
  std::shared_ptr<const runtime::Clip> clip;
  try {
    clip = load_clip_file(path);
  } catch (const std::exception& e) {
    const std::string what = e.what();  // InputError's names the file already
    open_error_ = "cannot open the clip: " + (what.find(path) == std::string::npos ? path + ": " + what : what);
    std::fprintf(stderr, "oris-viewer: %s\n", open_error_.c_str());
    if (state_) state_->status() = open_error_;
    return false;
  }
  open_error_.clear();
  if (gl_) gl_->scene.reset();  // its GPU buffers are the old clip's
  state_ = std::make_unique<ViewerState>(clip, path);  // fresh edits, playback and view: the overrides reset
  if (gl_) {
    gl_->curves = TargetCurves();
    gl_->scene = std::make_unique<ViewerScene>(*state_);
  }
  return true;
}

ViewerApp::~ViewerApp() = default;

void ViewerApp::bake() const {
  if (!state_) throw cli::UsageError("oris-viewer: --bake needs CLIP.glb");
  write_clip_with_overrides(options_.clip, state_->overrides(),
                            options_.overrides.empty() ? std::string("(the viewer's edits)") : options_.overrides,
                            options_.bake);
}

void ViewerApp::create_ui() {
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // no saved window layout: the same panels every run
  io.LogFilename = nullptr;
  io.Fonts->AddFontDefault();  // ProggyClean, built in: no font file to find
  ImGui::StyleColorsDark();
  ImGui::GetStyle().WindowRounding = 0;
}

void ViewerApp::init_gl() {
  gl_ = std::make_unique<Gl>();
  if (!ImGui_ImplOpenGL3_Init("#version 330")) throw std::runtime_error("oris-viewer: the ImGui OpenGL 3 renderer does not start");
  gl_->imgui_renderer = true;
  if (state_) gl_->scene = std::make_unique<ViewerScene>(*state_);
#if ORIS_VIEWER_HAS_QA
  if (qa_) qa_->view = std::make_unique<CaptureQaView>();
#endif
}

void ViewerApp::shutdown_gl() {
  if (gl_) {
    gl_->scene.reset();
    if (gl_->imgui_renderer) ImGui_ImplOpenGL3_Shutdown();
  }
#if ORIS_VIEWER_HAS_QA
  if (qa_) qa_->view.reset();
#endif
  gl_.reset();
}

void ViewerApp::destroy_ui() {
  if (ImGui::GetCurrentContext()) ImGui::DestroyContext();
}

void ViewerApp::frame(int width, int height, double dt_s) {
  ImGuiIO& io = ImGui::GetIO();
  const UiLayout layout = ui_layout(width, height, qa_ != nullptr);
  ImGui_ImplOpenGL3_NewFrame();
  ImGui::NewFrame();
  if (!state_) {  // the empty viewer: the "Open clip" row, empty panels and 3D view
    glViewport(0, 0, width, height);
    glClearColor(0.08f, 0.09f, 0.10f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    const bool open = draw_empty_panels(open_path_.data(), open_path_.size(), open_error_, layout);
    ImGui::Render();
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    if (open) open_clip(open_path_.data());  // after the draw: the next frame shows the clip
    return;
  }

  // The mouse over the 3D view: left drag orbits, right drag pans, the wheel zooms.
  const GlRect& s = layout.scene;
  const ImVec2 m = io.MousePos;
  const bool over_scene = m.x >= float(s.x) && m.x < float(s.x + s.width) && m.y >= float(height - s.y - s.height) &&
                          m.y < float(height - s.y);
  if (over_scene && !io.WantCaptureMouse) {
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Left)) state_->orbit(-0.4 * io.MouseDelta.x, 0.4 * io.MouseDelta.y);
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Right))
      state_->pan_by(-2.0 * io.MouseDelta.x / std::max(1, s.height), 2.0 * io.MouseDelta.y / std::max(1, s.height));
    if (io.MouseWheel != 0) state_->zoom_by(io.MouseWheel > 0 ? 1.1 : 1.0 / 1.1);
  }
  if (!io.WantCaptureKeyboard && ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Space))) state_->set_playing(!state_->playback().playing);
  state_->advance(dt_s);

  gl_->curves.update(*state_);
  std::vector<float> weights;
  const int i = state_->current_frame() - state_->clip().start_frame();
  for (size_t k = 0; k < state_->target_names().size(); ++k) weights.push_back(gl_->curves.edited(k)[size_t(i)]);

  glViewport(0, 0, width, height);
  glClearColor(0.08f, 0.09f, 0.10f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  gl_->scene->draw(*state_, layout.scene);
#if ORIS_VIEWER_HAS_QA
  if (qa_ && qa_->view) {
    const std::vector<float>& metres = gl_->scene->actor_positions();
    std::vector<float> rig_units(metres.size());
    const double unit_m = qa_->rig.rig.unit_m > 0 ? qa_->rig.rig.unit_m : 1.0;
    for (size_t k = 0; k < metres.size(); ++k) rig_units[k] = float(metres[k] / unit_m);
    const runtime::ClipNode& node = state_->clip().node(0);
    const int nv = int(node.vertex_count());
    const std::string& chosen = state_->view().qa_camera;
    const std::string camera = qa_->capture.find_camera(chosen) >= 0 ? chosen : qa_->capture.cameras.front().name;
    const CaptureQaFrame f = make_capture_qa_frame(qa_->capture, qa_->rig.description, state_->current_frame(),
                                                   camera, rig_units.data(), nv);
    // The camera's footage frame behind the overlays; a frame that cannot be read says why in the panel.
    std::optional<QaBackdrop> backdrop;
    std::string footage_note;
    if (const auto it = qa_->footage.find(camera); it != qa_->footage.end()) {
      try {
        backdrop = it->second->frame(state_->current_frame());
        if (!backdrop) footage_note = "; no footage frame " + std::to_string(state_->current_frame()) + " (dropped)";
      } catch (const InputError& e) {
        footage_note = std::string("; footage: ") + e.what();
      }
    }
    qa_->view->draw(rig_units.data(), nv, node.triangles().data(), int(node.triangle_count()), f,
                    {layout.qa.x, layout.qa.y, layout.qa.width, layout.qa.height}, {}, backdrop ? &*backdrop : nullptr);
    qa_->summary = summary_text(f) + footage_note;
  }
#else
  if (qa_) qa_->summary = "the Solver QA view is not built (samples/viewer/capture_qa_view.h missing)";
#endif
  glViewport(0, 0, width, height);
  std::vector<std::string> cameras;
  if (qa_)
    for (const Camera& c : qa_->capture.cameras) cameras.push_back(c.name);
  draw_panels(*state_, gl_->curves, weights, layout, qa_ ? qa_->summary : std::string(), cameras);
  ImGui::Render();
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

ScriptEffect ViewerApp::step_script() {
  if (wait_ > 0) {
    --wait_;
    return {};
  }
  if (next_command_ >= script_.size()) return {};
  const ScriptCommand& command = script_[next_command_++];
  const std::string& word = command.words[0];
  if (word == "open") {  // as the Open button: a file that does not open is shown, the viewer goes on
    open_clip(command.words[1]);
    return {};
  }
  if (!state_ && word != "wait" && word != "screenshot" && word != "quit")
    throw InputError(options_.script, "line " + std::to_string(command.line),
                     "a clip open (CLIP.glb or `open PATH`) before '" + word + "'");
  if (!state_) {
    ScriptEffect e;
    if (word == "wait") e.wait_frames = int(std::strtod(command.words[1].c_str(), nullptr));  // read_script: whole
    if (word == "screenshot") e.screenshot = command.words[1];
    e.quit = word == "quit";
    wait_ = e.wait_frames;
    return e;
  }
  ScriptEffect e = run_script_command(*state_, command, options_.script);
  wait_ = e.wait_frames;
  if (!e.qa_camera.empty()) {
    if (!qa_) throw InputError(options_.script, "line " + std::to_string(command.line), "qa-camera with --capture and --rig");
    if (qa_->capture.find_camera(e.qa_camera) < 0)
      throw InputError(options_.script, "line " + std::to_string(command.line),
                       "a camera of " + options_.capture + ", got '" + e.qa_camera + "'");
    state_->view().qa_camera = e.qa_camera;
  }
  return e;
}

void write_framebuffer_png(int width, int height, const std::string& path) {
  render::RgbaImage image(width, height);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  std::vector<std::uint8_t> rows(size_t(width) * size_t(height) * 4);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rows.data());
  const size_t stride = size_t(width) * 4;
  for (int y = 0; y < height; ++y)
    std::copy_n(rows.data() + size_t(height - 1 - y) * stride, stride, image.pixels.data() + size_t(y) * stride);
  for (size_t p = 3; p < image.pixels.size(); p += 4) image.pixels[p] = 255;  // opaque, whatever GL's alpha
  render::write_png(image, path);
}

}  // namespace oris::viewer
