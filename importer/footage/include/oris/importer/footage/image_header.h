// ImageHeader: what a footage file says it holds, read from its bytes before any decoder sees them: the
// container (PNG or JPEG), width and height in pixels, channels (1 grey, 3 colour) and bits per sample
// (8 or 16). The whole container is walked, so a truncated file, a chunk or segment that runs past the
// end, a bad PNG chunk CRC, a missing IEND or EOI, a side of zero or over 32768 px, more than 8192 x 8192
// pixels, or a layout footage
// does not use (palette, alpha, interlace, 12-bit or CMYK JPEG) is an InputError naming the file and the
// field. Pure function of the bytes, safe from any thread; fuzzed (tests/fuzz, "footage_image").
#pragma once

#include <string>
#include <string_view>

namespace oris::importer {

enum class ImageContainer { kPng, kJpeg };

struct ImageHeader {
  ImageContainer container = ImageContainer::kPng;
  int width = 0, height = 0;  // pixels
  int channels = 0;           // 1 (grey) or 3 (RGB)
  int bits = 0;               // per sample: 8 or 16 (JPEG: 8)
};

inline constexpr int kMaxFootageImageSide = 32768;                 // pixels
inline constexpr long long kMaxFootageImagePixels = 8192LL * 8192;  // what a decoder may be asked to allocate

// Throws InputError(file, field, ...) for anything but a complete 8/16-bit grey or RGB PNG or an 8-bit
// grey or YCbCr baseline/progressive JPEG.
ImageHeader read_image_header(std::string_view bytes, const std::string& file);

}  // namespace oris::importer
