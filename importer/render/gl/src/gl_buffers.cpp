// GL buffer objects (importer/render/gl/include/oris/render/gl_buffers.h).
#include "oris/render/gl_buffers.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>

namespace oris::render {

unsigned make_gl_buffer(unsigned target, size_t bytes, const void* data, unsigned usage) {
  GLuint b = 0;
  glGenBuffers(1, &b);
  glBindBuffer(GLenum(target), b);
  glBufferData(GLenum(target), GLsizeiptr(std::max<size_t>(bytes, 16)), nullptr, GLenum(usage));
  if (data && bytes) glBufferSubData(GLenum(target), 0, GLsizeiptr(bytes), data);
  glBindBuffer(GLenum(target), 0);
  return b;
}

unsigned make_gl_buffer_texture(unsigned buffer, unsigned format) {
  GLuint t = 0;
  glGenTextures(1, &t);
  glBindTexture(GL_TEXTURE_BUFFER, t);
  glTexBuffer(GL_TEXTURE_BUFFER, GLenum(format), buffer);
  glBindTexture(GL_TEXTURE_BUFFER, 0);
  return t;
}

}  // namespace oris::render
