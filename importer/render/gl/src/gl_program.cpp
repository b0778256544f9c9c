// GLSL programs on the current context (importer/render/gl/include/oris/render/gl_program.h).
#include "oris/render/gl_program.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <cstdio>

#include "oris/render/render_error.h"

namespace oris::render {

void check_gl_error(const std::string& owner, const char* step) {
  const GLenum e = glGetError();
  if (e == GL_NO_ERROR) return;
  char code[16];
  std::snprintf(code, sizeof code, "0x%04x", e);
  while (glGetError() != GL_NO_ERROR) {
  }
  throw RenderError(owner + ": OpenGL error " + code + " during " + step);
}

unsigned compile_gl_shader(unsigned kind, const char* source, const std::string& owner, const std::string& name) {
  const GLuint shader = glCreateShader(GLenum(kind));
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096] = {0};
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    glDeleteShader(shader);
    throw RenderError(owner + ": the " + name + " shader does not compile: " + log);
  }
  return shader;
}

unsigned link_gl_program(const char* vertex, const char* fragment, const char* feedback_varying,
                         const std::string& owner, const std::string& name) {
  const GLuint vs = compile_gl_shader(GL_VERTEX_SHADER, vertex, owner, name);
  GLuint fs = 0;
  if (fragment) {
    try {
      fs = compile_gl_shader(GL_FRAGMENT_SHADER, fragment, owner, name);
    } catch (...) {
      glDeleteShader(vs);
      throw;
    }
  }
  const GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  if (fs) glAttachShader(program, fs);
  if (feedback_varying) glTransformFeedbackVaryings(program, 1, &feedback_varying, GL_INTERLEAVED_ATTRIBS);
  glLinkProgram(program);
  glDeleteShader(vs);
  if (fs) glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096] = {0};
    glGetProgramInfoLog(program, sizeof log, nullptr, log);
    glDeleteProgram(program);
    throw RenderError(owner + ": the " + name + " program does not link: " + log);
  }
  return program;
}

}  // namespace oris::render
