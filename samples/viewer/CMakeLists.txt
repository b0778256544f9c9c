# oris-viewer. libGL (GLX through GLFW) and libOSMesa both define the gl* entry points and must
# not meet in one process, so the viewer's code is a library linking neither (oris_viewer_core: GL calls
# against the headers, ImGui and its OpenGL3 backend built here with direct calls), linked twice:
#   oris-viewer           GLFW + libGL, the window; --screenshot runs oris-viewer-headless beside it
#   oris-viewer-headless  OSMesa (oris_render's OffscreenContext), --screenshot with no display
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(ORIS_GLFW QUIET IMPORTED_TARGET glfw3)
  pkg_check_modules(ORIS_IMGUI QUIET IMPORTED_TARGET imgui)
endif()
find_file(ORIS_IMGUI_OPENGL3_SOURCE imgui_impl_opengl3.cpp
          PATHS /usr/share/doc/libimgui-dev/examples/backends /usr/share/imgui/backends NO_DEFAULT_PATH)
find_library(ORIS_LIBGL GL)
set(ORIS_VIEWER_DEPS_FOUND OFF)
if(ORIS_GLFW_FOUND AND ORIS_IMGUI_FOUND AND ORIS_IMGUI_OPENGL3_SOURCE AND ORIS_LIBGL AND OSMESA_LIBRARY)
  set(ORIS_VIEWER_DEPS_FOUND ON)
endif()
option(ORIS_BUILD_VIEWER "Build oris-viewer (needs GLFW, Dear ImGui with its backend sources, libGL, OSMesa)"
       ${ORIS_VIEWER_DEPS_FOUND})
if(NOT ORIS_BUILD_VIEWER)
  message(STATUS "oris-viewer: not built (ORIS_BUILD_VIEWER off or GLFW / imgui / OSMesa missing)")
  return()
endif()
if(NOT ORIS_VIEWER_DEPS_FOUND)
  message(FATAL_ERROR "ORIS_BUILD_VIEWER is on but GLFW, imgui (with imgui_impl_opengl3.cpp), libGL or OSMesa is missing")
endif()

# Debian's imgui_impl_opengl3.cpp with direct GL calls instead of its bundled gl3w loader (which dlopens
# libGL.so and so would pull libGL into the OSMesa build): IMGUI_IMPL_OPENGL_LOADER_CUSTOM and the GL
# headers force-included. Third-party code: built without the project's warnings.
add_library(oris_imgui_opengl3 STATIC ${ORIS_IMGUI_OPENGL3_SOURCE})
target_link_libraries(oris_imgui_opengl3 PUBLIC PkgConfig::ORIS_IMGUI)
target_compile_definitions(oris_imgui_opengl3 PRIVATE IMGUI_IMPL_OPENGL_LOADER_CUSTOM)
target_compile_options(oris_imgui_opengl3 PRIVATE -w -include ${CMAKE_CURRENT_SOURCE_DIR}/imgui_gl_direct.h)
target_include_directories(oris_imgui_opengl3 PUBLIC /usr/include/imgui PRIVATE /usr/include/imgui/backends)

add_library(oris_viewer_core STATIC viewer_state.cpp viewer_script.cpp viewer_scene.cpp viewer_ui.cpp viewer_app.cpp)
target_include_directories(oris_viewer_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(oris_viewer_core PUBLIC oris_imgui_opengl3 PkgConfig::ORIS_IMGUI oris_render_gl oris_importer_formats oris_importer_retarget
                      oris_runtime_gltf oris_gltf oris_cli_args oris_cli_files)
if(TARGET oris_viewer_qa)
  target_link_libraries(oris_viewer_core PUBLIC oris_viewer_qa)
  target_compile_definitions(oris_viewer_core PRIVATE ORIS_VIEWER_HAS_QA=1)
else()
  target_compile_definitions(oris_viewer_core PRIVATE ORIS_VIEWER_HAS_QA=0)
endif()

add_executable(oris-viewer main_window.cpp)
target_link_libraries(oris-viewer PRIVATE oris_viewer_core PkgConfig::ORIS_GLFW ${ORIS_LIBGL} ${CMAKE_DL_LIBS})

add_executable(oris-viewer-headless main_headless.cpp)
target_link_libraries(oris-viewer-headless PRIVATE oris_viewer_core oris_render)
add_dependencies(oris-viewer oris-viewer-headless)  # --screenshot runs it from the same folder

# `oris demo` ends with a viewer screenshot of its clip.
if(TARGET oris)
  target_compile_definitions(oris PRIVATE ORIS_VIEWER_HEADLESS_EXE="$<TARGET_FILE:oris-viewer-headless>")
  add_dependencies(oris oris-viewer-headless)
endif()
