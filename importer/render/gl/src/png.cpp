#include "oris/render/png.h"

#include <cstring>

#include "oris/importer/core/atomic_file.h"
#include "oris/importer/core/input_error.h"

// The stb implementations live here, static, so they cannot clash with another copy in the program.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wunused-but-set-variable"
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb_image_write.h>
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#include <stb_image.h>

using namespace oris::importer;
#pragma GCC diagnostic pop

namespace oris::render {

namespace {

void append_bytes(void* context, void* data, int size) {
  static_cast<std::string*>(context)->append(static_cast<const char*>(data), static_cast<size_t>(size));
}

}  // namespace

std::string encode_png(const RgbaImage& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.pixels.size() != static_cast<size_t>(image.width) * image.height * 4)
    throw std::invalid_argument("encode_png: expected a non-empty image with width x height x 4 bytes");
  std::string bytes;
  if (!stbi_write_png_to_func(append_bytes, &bytes, image.width, image.height, 4, image.pixels.data(), image.width * 4))
    throw std::runtime_error("encode_png: stb_image_write failed");
  return bytes;
}

void write_png(const RgbaImage& image, const std::string& path) { write_file_atomically(path, encode_png(image)); }

RgbaImage read_png(const std::string& path) {
  const std::string bytes = read_file(path);
  int width = 0, height = 0, channels = 0;
  stbi_uc* data = stbi_load_from_memory(reinterpret_cast<const stbi_uc*>(bytes.data()), static_cast<int>(bytes.size()),
                                        &width, &height, &channels, 4);
  if (!data) throw InputError(path, "", std::string("a PNG image (") + stbi_failure_reason() + ")");
  RgbaImage image;
  image.width = width;
  image.height = height;
  image.pixels.assign(data, data + static_cast<size_t>(width) * height * 4);
  stbi_image_free(data);
  return image;
}

}  // namespace oris::render
