// The runtime's GPU path on the offscreen context (importer/render/offscreen/include/oris/render/gpu_morph_renderer.h):
// GpuMorphPipeline (the GL half, oris_render_gl) run on the OSMesa context, drawn into its framebuffer.
#include "oris/render/gpu_morph_renderer.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <cstdio>
#include <stdexcept>
#include <string>

#include "oris/render/camera.h"
#include "oris/render/gpu_morph_pipeline.h"
#include "oris/render/render_error.h"

namespace oris::render {

struct GpuMorphRenderer::State {
  OffscreenContext* gl = nullptr;
  std::unique_ptr<GpuMorphPipeline> pipeline;
};

GpuMorphRenderer::GpuMorphRenderer(OffscreenContext& gl, const runtime::ClipNode& node)
    : state_(std::make_unique<State>()) {
  state_->gl = &gl;
  gl.make_current();
  state_->pipeline = std::make_unique<GpuMorphPipeline>(node);
}

GpuMorphRenderer::~GpuMorphRenderer() {
  try {
    state_->gl->make_current();
    state_->pipeline.reset();
  } catch (...) {
    // The context could not be made current: its objects go with it.
    (void)state_->pipeline.release();
  }
}

const runtime::GpuMorphLayout& GpuMorphRenderer::layout() const { return state_->pipeline->layout(); }

void GpuMorphRenderer::morph(runtime::Span<const runtime::GpuActiveTarget> active, runtime::Span<const float> corrective) {
  state_->gl->make_current();
  state_->pipeline->morph(active, corrective);
}

void GpuMorphRenderer::read_back(std::vector<float>* positions, std::vector<float>* normals) {
  if (!state_->pipeline->morphed()) throw std::logic_error("GpuMorphRenderer::read_back: no morph() yet");
  state_->gl->make_current();
  state_->pipeline->read_back(positions, normals);
}

RgbaImage GpuMorphRenderer::draw(const PinholeCamera& camera, const ShadedStyle& style) {
  State& s = *state_;
  if (!s.pipeline->morphed()) throw std::logic_error("GpuMorphRenderer::draw: no morph() yet");
  if (style.supersample < 1 || style.supersample > 4)
    throw std::invalid_argument("GpuMorphRenderer::draw: expected a supersample factor in 1..4, got " +
                                std::to_string(style.supersample));
  const int k = style.supersample;
  const PinholeCamera big = scaled_camera(camera, k);
  s.gl->bind_framebuffer(big.width, big.height);
  glClearColor(style.background.r / 255.0f, style.background.g / 255.0f, style.background.b / 255.0f,
               style.background.a / 255.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  s.pipeline->draw(big, GlRows::image_order, style, float(k));

  RgbaImage image;
  image.width = big.width;
  image.height = big.height;
  image.pixels.resize(size_t(big.width) * size_t(big.height) * 4);
  glReadPixels(0, 0, big.width, big.height, GL_RGBA, GL_UNSIGNED_BYTE, image.pixels.data());
  const GLenum e = glGetError();
  if (e != GL_NO_ERROR) {
    char code[16];
    std::snprintf(code, sizeof code, "0x%04x", e);
    while (glGetError() != GL_NO_ERROR) {
    }
    throw RenderError(std::string("OpenGL error during GPU morph colour read-back: ") + code);
  }
  return k == 1 ? image : downsample_box(image, k);
}

}  // namespace oris::render
