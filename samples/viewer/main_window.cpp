// oris-viewer: the viewer in a GLFW window (OpenGL 3.3, libGL). --screenshot runs the OSMesa build
// beside it (oris-viewer-headless, same arguments), since libGL and libOSMesa must not share a process;
// --bake alone writes the clip and opens no window.
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <unistd.h>

#if defined(__SANITIZE_ADDRESS__)
#include <dlfcn.h>
#include <link.h>
#endif

#include <cerrno>
#include <cstring>
#include <string>
#include <vector>

#include "viewer_app.h"
#include "viewer_main.h"

namespace {

std::string executable_dir() {
  std::vector<char> buf(4096);
  const ssize_t n = ::readlink("/proc/self/exe", buf.data(), buf.size() - 1);
  if (n <= 0) return ".";
  std::string path(buf.data(), size_t(n));
  const size_t slash = path.rfind('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

#if defined(__SANITIZE_ADDRESS__)
// Sanitized builds only: keep the GL driver (Mesa's dri/*.so, which libGLX dlopens) loaded until exit.
// glfwTerminate unloads it while memory it allocated is still referenced from its own globals; LeakSanitizer
// runs after that, no longer sees those globals, and reports the memory (112 bytes in 2 blocks from
// swrast_dri.so on Debian 12) as leaked, below frames it cannot name. RTLD_NODELETE on the loaded driver
// keeps its globals mapped, so LeakSanitizer still checks everything the viewer itself allocates.
void pin_gl_driver() {
  dl_iterate_phdr(
      [](dl_phdr_info* info, size_t, void*) {
        if (info->dlpi_name && std::strstr(info->dlpi_name, "/dri/"))
          ::dlopen(info->dlpi_name, RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);  // a reference never closed
        return 0;
      },
      nullptr);
}
#else
void pin_gl_driver() {}
#endif

void glfw_error(int code, const char* message) { std::fprintf(stderr, "oris-viewer: GLFW error %d: %s\n", code, message); }

}  // namespace

int main(int argc, char** argv) {
  using namespace oris::viewer;
  return run_main([&] {
    const std::optional<ViewerOptions> options = parse_viewer_options(argc, argv);
    if (!options) return 0;
    if (!options->screenshot.empty()) {
      const std::string headless = executable_dir() + "/oris-viewer-headless";
      std::vector<char*> args(argv, argv + argc);
      args[0] = const_cast<char*>(headless.c_str());
      args.push_back(nullptr);
      ::execv(headless.c_str(), args.data());
      throw std::runtime_error("cannot run " + headless + " (the --screenshot build): " + std::strerror(errno));
    }
    ViewerApp app(*options);
    if (!options->bake.empty()) {
      app.bake();
      if (options->script.empty()) return 0;
    }
    glfwSetErrorCallback(glfw_error);
    if (!glfwInit()) throw std::runtime_error("cannot open a window (no display? --screenshot renders without one)");
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
    GLFWwindow* window = glfwCreateWindow(options->width, options->height, "oris-viewer", nullptr, nullptr);
    if (!window) {
      glfwTerminate();
      throw std::runtime_error("cannot create an OpenGL 3.3 window");
    }
    glfwMakeContextCurrent(window);
    pin_gl_driver();
    glfwSwapInterval(1);
    try {
      app.create_ui();
      ImGui_ImplGlfw_InitForOpenGL(window, true);
      app.init_gl();
      double last = glfwGetTime();
      bool quit = false;
      while (!quit && !glfwWindowShouldClose(window)) {
        glfwPollEvents();
        const ScriptEffect e = app.step_script();
        quit = e.quit;
        int w = 0, h = 0;
        glfwGetFramebufferSize(window, &w, &h);
        const double now = glfwGetTime();
        ImGui_ImplGlfw_NewFrame();
        app.frame(std::max(w, 1), std::max(h, 1), now - last);
        last = now;
        if (!e.screenshot.empty()) {
          glReadBuffer(GL_BACK);
          write_framebuffer_png(w, h, e.screenshot);
        }
        glfwSwapBuffers(window);
      }
    } catch (...) {
      app.shutdown_gl();
      ImGui_ImplGlfw_Shutdown();
      app.destroy_ui();
      glfwDestroyWindow(window);
      glfwTerminate();
      throw;
    }
    app.shutdown_gl();
    ImGui_ImplGlfw_Shutdown();
    app.destroy_ui();
    glfwDestroyWindow(window);
    glfwTerminate();
    return 0;
  });
}
