// oris-viewer-headless: the viewer's --screenshot build, linked with OSMesa (no window, no display):
// `oris-viewer --screenshot` runs it with the same arguments. Renders the UI and the 3D view of one
// frame into an offscreen framebuffer (oris::render::OffscreenContext) and writes it as a PNG.
// Deterministic: fixed size, built-in font, no clock (the script runs to its end, then --frame).
// `--script FILE` without --screenshot (and CLIP.glb optional, the script's `open PATH`): the script's
// `screenshot` commands only.
#include <imgui.h>

#include "oris/render/offscreen_context.h"
#include "viewer_app.h"
#include "viewer_main.h"

int main(int argc, char** argv) {
  using namespace oris::viewer;
  return run_main([&] {
    const std::optional<ViewerOptions> options = parse_viewer_options(argc, argv);
    if (!options) return 0;
    if (options->screenshot.empty() && options->script.empty())
      throw oris::cli::UsageError("oris-viewer-headless: --screenshot OUT.png (with CLIP.glb) or --script FILE is required");
    ViewerApp app(*options);
    if (!options->bake.empty()) app.bake();
    const int w = options->width, h = options->height;
    oris::render::OffscreenContext gl(w, h);
    gl.bind_framebuffer(w, h);
    app.create_ui();
    ImGuiIO& io = ImGui::GetIO();
    io.DisplaySize = ImVec2(float(w), float(h));
    io.DeltaTime = 1.0f / 60.0f;
    io.MousePos = ImVec2(-1, -1);
    app.init_gl();
    std::string pending;
    while (!app.script_done()) {
      const ScriptEffect e = app.step_script();
      if (e.quit) break;
      if (!e.screenshot.empty()) {
        gl.bind_framebuffer(w, h);
        app.frame(w, h, 0);
        app.frame(w, h, 0);
        write_framebuffer_png(w, h, e.screenshot);
      }
    }
    if (options->screenshot.empty()) {  // --script alone: its screenshots are the pictures
      app.shutdown_gl();
      app.destroy_ui();
      return 0;
    }
    if (options->frame) app.state().set_frame(double(*options->frame));
    app.state().set_playing(false);
    // Three frames: ImGui sizes its items on the first; the picture is the last.
    for (int i = 0; i < 3; ++i) {
      gl.bind_framebuffer(w, h);
      app.frame(w, h, 0);
    }
    write_framebuffer_png(w, h, options->screenshot);
    app.shutdown_gl();
    app.destroy_ui();
    return 0;
  });
}
