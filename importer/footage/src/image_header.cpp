#include "oris/importer/footage/image_header.h"

#include <array>
#include <cstdint>
#include <cstdio>
#include <optional>

#include "oris/importer/core/input_error.h"

namespace oris::importer {

namespace {

std::uint32_t big_endian_32(std::string_view b, size_t at) {
  return (std::uint32_t(std::uint8_t(b[at])) << 24) | (std::uint32_t(std::uint8_t(b[at + 1])) << 16) |
         (std::uint32_t(std::uint8_t(b[at + 2])) << 8) | std::uint32_t(std::uint8_t(b[at + 3]));
}

int big_endian_16(std::string_view b, size_t at) { return (std::uint8_t(b[at]) << 8) | std::uint8_t(b[at + 1]); }

std::uint32_t crc32(std::string_view bytes) {  // PNG's CRC (ISO 3309), table built once
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t n = 0; n < 256; ++n) {
      std::uint32_t c = n;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[n] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFu;
  for (char ch : bytes) c = table[(c ^ std::uint8_t(ch)) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

void check_side(int side, const std::string& file, const std::string& field) {
  if (side < 1 || side > kMaxFootageImageSide)
    throw InputError(file, field, "expected 1.." + std::to_string(kMaxFootageImageSide) + " pixels, got " + std::to_string(side));
}

std::string chunk_name(std::string_view type) {
  std::string name;
  for (char c : type) name += (c >= 0x20 && c < 0x7F) ? c : '?';
  return name;
}

ImageHeader read_png_header(std::string_view b, const std::string& file) {
  ImageHeader h;
  h.container = ImageContainer::kPng;
  size_t at = 8;
  int chunk = 0;
  bool seen_idat = false;
  for (;; ++chunk) {
    const std::string where = "chunk " + std::to_string(chunk);
    if (b.size() - at < 12)
      throw InputError(file, where, "expected another chunk (12 bytes at least) before the end: the file is truncated (no IEND)");
    const std::uint32_t length = big_endian_32(b, at);
    const std::string_view type = b.substr(at + 4, 4);
    const std::string field = where + " (" + chunk_name(type) + ")";
    if (length > 0x7FFFFFFFu || length > b.size() - at - 12)
      throw InputError(file, field, "a length of " + std::to_string(length) + " bytes runs past the end of the file (truncated)");
    const std::string_view data = b.substr(at + 8, length);
    if (crc32(b.substr(at + 4, 4 + length)) != big_endian_32(b, at + 8 + length))
      throw InputError(file, field, "the chunk's CRC does not match its bytes (a damaged file)");
    if (chunk == 0) {
      if (type != "IHDR" || length != 13) throw InputError(file, field, "expected the 13-byte IHDR chunk first");
      const std::uint32_t w = big_endian_32(data, 0), hgt = big_endian_32(data, 4);
      check_side(w > 0x7FFFFFFFu ? -1 : int(w), file, "IHDR.width");
      check_side(hgt > 0x7FFFFFFFu ? -1 : int(hgt), file, "IHDR.height");
      h.width = int(w);
      h.height = int(hgt);
      const int depth = std::uint8_t(data[8]), colour = std::uint8_t(data[9]);
      if (colour != 0 && colour != 2 && colour != 4 && colour != 6)
        throw InputError(file, "IHDR.colour_type",
                         "expected grey (0) or RGB (2), with or without alpha (4, 6; ignored), got " + std::to_string(colour) +
                             (colour == 3 ? " (palette)" : ""));
      if (depth != 8 && depth != 16)
        throw InputError(file, "IHDR.bit_depth", "expected 8 or 16 bits per sample, got " + std::to_string(depth));
      if (data[10] != 0 || data[11] != 0 || std::uint8_t(data[12]) > 1)
        throw InputError(file, "IHDR", "expected compression 0, filter 0 and interlace 0 or 1");
      h.bits = depth;
      h.channels = (colour == 0 || colour == 4) ? 1 : 3;
    } else if (type == "IHDR") {
      throw InputError(file, field, "a second IHDR chunk");
    } else if (type == "IDAT") {
      seen_idat = true;
    } else if (type == "IEND") {
      if (!seen_idat) throw InputError(file, field, "expected image data (IDAT) before IEND");
      return h;
    }
    at += 12 + length;
  }
}

ImageHeader read_jpeg_header(std::string_view b, const std::string& file) {
  ImageHeader h;
  h.container = ImageContainer::kJpeg;
  size_t at = 2;
  bool seen_frame = false, seen_scan = false;
  for (;;) {
    if (at >= b.size() || std::uint8_t(b[at]) != 0xFF)
      throw InputError(file, "byte " + std::to_string(at),
                       at >= b.size() ? "expected a marker before the end: the file is truncated (no EOI)" : "expected a marker (0xFF)");
    while (at < b.size() && std::uint8_t(b[at]) == 0xFF) ++at;  // fill bytes
    if (at >= b.size()) throw InputError(file, "byte " + std::to_string(at), "the file is truncated (no EOI)");
    const int marker = std::uint8_t(b[at++]);
    char name[16];
    std::snprintf(name, sizeof name, "marker 0x%02X", marker);
    if (marker == 0xD9) {
      if (!seen_frame || !seen_scan) throw InputError(file, name, "expected a frame header and a scan before EOI");
      return h;
    }
    if (marker == 0xD8 || marker == 0x00) throw InputError(file, name, "expected a segment marker");
    if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) continue;  // no length
    if (b.size() - at < 2) throw InputError(file, name, "the segment's length runs past the end of the file (truncated)");
    const int length = big_endian_16(b, at);
    if (length < 2 || size_t(length) > b.size() - at)
      throw InputError(file, name, "a segment length of " + std::to_string(length) + " bytes runs past the end of the file (truncated)");
    const std::string_view seg = b.substr(at + 2, size_t(length) - 2);
    if (marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC) {
      if (marker != 0xC0 && marker != 0xC1 && marker != 0xC2)
        throw InputError(file, name, "expected a baseline, extended or progressive Huffman JPEG (SOF0..2), not lossless, hierarchical or arithmetic");
      if (seen_frame) throw InputError(file, name, "a second frame header");
      if (seg.size() < 6) throw InputError(file, name, "a frame header shorter than 6 bytes");
      if (std::uint8_t(seg[0]) != 8)
        throw InputError(file, std::string(name) + ".precision", "expected 8 bits per sample, got " + std::to_string(std::uint8_t(seg[0])));
      h.height = big_endian_16(seg, 1);
      h.width = big_endian_16(seg, 3);
      check_side(h.height, file, std::string(name) + ".height");
      check_side(h.width, file, std::string(name) + ".width");
      const int components = std::uint8_t(seg[5]);
      if (components != 1 && components != 3)
        throw InputError(file, std::string(name) + ".components", "expected 1 (grey) or 3 (YCbCr), got " + std::to_string(components));
      if (seg.size() < 6 + 3 * size_t(components)) throw InputError(file, name, "a frame header shorter than its components");
      h.channels = components;
      h.bits = 8;
      seen_frame = true;
    }
    at += size_t(length);
    if (marker == 0xDA) {  // entropy-coded data up to the next marker that is not a stuffed 0xFF00 or a restart
      if (!seen_frame) throw InputError(file, name, "a scan before the frame header");
      seen_scan = true;
      for (;;) {
        if (at + 1 >= b.size()) throw InputError(file, "scan data", "the file ends inside the image data (truncated, no EOI)");
        if (std::uint8_t(b[at]) == 0xFF) {
          const int next = std::uint8_t(b[at + 1]);
          if (next != 0x00 && next != 0xFF && !(next >= 0xD0 && next <= 0xD7)) break;
        }
        ++at;
      }
    }
  }
}

}  // namespace

ImageHeader read_image_header(std::string_view bytes, const std::string& file) {
  static constexpr char kPngSignature[] = "\x89PNG\r\n\x1a\n";
  std::optional<ImageHeader> header;
  if (bytes.size() >= 8 && bytes.substr(0, 8) == std::string_view(kPngSignature, 8)) header = read_png_header(bytes, file);
  else if (bytes.size() >= 2 && std::uint8_t(bytes[0]) == 0xFF && std::uint8_t(bytes[1]) == 0xD8) header = read_jpeg_header(bytes, file);
  if (header) {
    if (static_cast<long long>(header->width) * header->height > kMaxFootageImagePixels)
      throw InputError(file, "size", "expected at most 8192 x 8192 pixels, got " + std::to_string(header->width) + "x" +
                                         std::to_string(header->height));
    return *header;
  }
  throw InputError(file, "signature",
                   bytes.empty() ? "expected a PNG or JPEG image, got an empty file" : "expected a PNG or JPEG image (neither signature)");
}

}  // namespace oris::importer
