// PNG files of RgbaImages (stb_image_write, stb_image).
#pragma once

#include <string>

#include "oris/render/image.h"

namespace oris::render {

// The PNG file's bytes (8-bit RGBA).
std::string encode_png(const RgbaImage& image);

// Writes `image` to `path` atomically (oris::importer::AtomicFile: temporary file, then rename). Throws
// oris::importer::InputError naming the path when it cannot.
void write_png(const RgbaImage& image, const std::string& path);

// Reads a PNG (any bit depth or channel count, converted to 8-bit RGBA). Throws oris::importer::InputError
// naming the path when it is not a readable PNG.
RgbaImage read_png(const std::string& path);

}  // namespace oris::render
