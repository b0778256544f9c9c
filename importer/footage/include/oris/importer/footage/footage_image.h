// Footage images: one frame of one camera as OpenCV holds it (cv::Mat, CV_8UC1, CV_8UC3, CV_16UC1 or
// CV_16UC3; colour in OpenCV's BGR order, alpha dropped), decoded from PNG or JPEG bytes after
// read_image_header has walked the container, and encoded as PNG for footage that oris writes. Pixel
// (i, j) covers [i, i + 1) x [j, j + 1) in oris's pixel coordinates (OpenCV's centre is oris's + 0.5).
// Errors: InputError naming the file (and "pixels" when the decoder rejects what the header promised).
// Safe from any thread (OpenCV's codecs are reentrant).
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <string_view>

#include "oris/importer/footage/image_header.h"

namespace oris::importer {

// The image in `bytes` (the file's contents) exactly as stored: 8 or 16 bits, 1 or 3 channels.
cv::Mat decode_footage_image(std::string_view bytes, const std::string& file);

// read_file then decode_footage_image.
cv::Mat read_footage_image(const std::string& path);

// A grey image of `image` in 8 bits (16-bit samples rounded from v / 257; colour by OpenCV's BGR->grey).
cv::Mat footage_grey8(const cv::Mat& image);

// How to trade PNG encoding speed against size (both lossless).
enum class PngPacking {
  general,  // zlib level 3: images with flat areas (a calibration board)
  noisy,    // zlib level 1, Huffman coding only: camera frames, whose sensor noise defeats matching (twice as
            // fast as general and 15% smaller on 1080p footage)
};

// PNG bytes of an 8/16-bit, 1 or 3-channel image.
std::string encode_footage_png(const cv::Mat& image, PngPacking packing = PngPacking::general);

}  // namespace oris::importer
