// GL buffer objects on the current OpenGL 3.3 context, shared by the renderer's GPU path and the footage
// program. GL calls only (the program that links this brings the GL library). Each call leaves its target
// unbound (0), so a vertex array being recorded must bind the buffer again itself. No error checks: callers
// check_gl_error after their set-up.
#pragma once

#include <cstddef>

namespace oris::render {

// A buffer on `target` (a GLenum) of `bytes` (at least 16, so that empty data still makes a valid buffer
// texture) holding `data` (nullptr: uninitialized), with `usage` (GL_STATIC_DRAW, ...). Returns its id.
unsigned make_gl_buffer(unsigned target, size_t bytes, const void* data, unsigned usage);

// A GL_TEXTURE_BUFFER texture over `buffer` with `format` (GL_RGBA32F, GL_R32I, ...). Returns its id.
unsigned make_gl_buffer_texture(unsigned buffer, unsigned format);

}  // namespace oris::render
