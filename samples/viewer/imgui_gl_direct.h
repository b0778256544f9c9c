// Force-included (-include) into Debian's imgui_impl_opengl3.cpp, built with IMGUI_IMPL_OPENGL_LOADER_CUSTOM:
// the backend calls the GL entry points directly, resolved at link time by whichever GL library the
// program links (libGL for the window, libOSMesa for --screenshot), instead of the bundled gl3w loader
// that dlopens libGL.so and would mix it into the OSMesa process.
#pragma once
#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
