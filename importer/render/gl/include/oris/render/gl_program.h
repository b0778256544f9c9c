// GLSL programs and GL error checks on the current OpenGL 3.3 context, shared by the renderer's GPU path
// and the viewer's Solver QA view. GL calls only: the program that links this brings the GL library
// (OSMesa or libGL). Failures throw RenderError "<owner>: the <name> shader does not compile: <driver
// log>" (or "program does not link"), with nothing left allocated on the context.
#pragma once

#include <string>

namespace oris::render {

// One shader stage; kind is GL_VERTEX_SHADER or GL_FRAGMENT_SHADER (an unsigned GLenum). Returns its id.
unsigned compile_gl_shader(unsigned kind, const char* source, const std::string& owner, const std::string& name);

// A program of a vertex shader and a fragment shader, or (fragment null) a vertex shader with one
// transform-feedback varying (feedback_varying, interleaved). Returns its id.
unsigned link_gl_program(const char* vertex, const char* fragment, const char* feedback_varying,
                         const std::string& owner, const std::string& name);

// Throws RenderError "<owner>: OpenGL error 0x0502 during <step>" when glGetError reports an error
// (and clears any further queued errors); nothing otherwise.
void check_gl_error(const std::string& owner, const char* step);

}  // namespace oris::render
