// The fuzz body of the importer's file readers (rig description, capture, PC2 point cache, animator
// overrides, footage images, calibration board, registration), shared by their libFuzzer targets (importer_readers_fuzz.cpp, one executable per reader)
// and the unit test that replays seeds, the committed corpus and deterministic mutations
// (tests/unit/importer_readers_fuzz_test.cpp).
//
// Properties, for any bytes: the reader returns or throws oris::importer::InputError whose message names the file
// ("fuzz.input"); nothing else escapes. A file that parses is written back with the matching writer and
// must parse again to the same counts (what the writer emits, the reader takes). A footage image that
// decodes is encoded as PNG and must decode to the same pixels.
#pragma once

#include <cstdint>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "oris/importer/footage/footage_image.h"
#include "oris/importer/formats/calibration_board_io.h"
#include "oris/importer/formats/capture_io.h"
#include "oris/importer/core/input_error.h"
#include "oris/importer/formats/overrides_io.h"
#include "oris/importer/formats/point_cache_io.h"
#include "oris/importer/formats/registration_io.h"
#include "oris/importer/formats/rig_description_io.h"

namespace oris::fuzz {

using namespace oris::importer;  // the readers under test

enum class ImporterReader { kRigDescription, kCapture, kPointCache, kOverrides, kFootageImage, kBoard, kRegistration };

inline const char* importer_reader_name(ImporterReader r) {
  switch (r) {
    case ImporterReader::kRigDescription: return "rig_description";
    case ImporterReader::kCapture: return "capture";
    case ImporterReader::kPointCache: return "point_cache";
    case ImporterReader::kOverrides: return "overrides";
    case ImporterReader::kFootageImage: return "footage_image";
    case ImporterReader::kBoard: return "board";
    case ImporterReader::kRegistration: return "registration";
  }
  return "?";
}

constexpr const char* kFuzzPath = "fuzz.input";

// Parses, writes back and parses again; "" when the properties hold, else what broke.
inline std::string parse_and_round_trip(ImporterReader reader, const std::string& bytes) {
  switch (reader) {
    case ImporterReader::kRigDescription: {
      const importer::RigDescription a = parse_rig_description(bytes, kFuzzPath);
      const RigDescription b = parse_rig_description(format_rig_description(a), "round trip");
      if (a.markers.size() != b.markers.size() || a.contours.size() != b.contours.size() ||
          a.fixed_vertices != b.fixed_vertices)
        return "the rig description changed in a round trip";
      return "";
    }
    case ImporterReader::kCapture: {
      const importer::Capture a = parse_capture(bytes, kFuzzPath);
      const Capture b = parse_capture(format_capture(a), "round trip");
      if (a.frames.size() != b.frames.size() || a.cameras.size() != b.cameras.size() ||
          a.frame_count != b.frame_count || a.first_frame != b.first_frame)
        return "the capture changed in a round trip";
      return "";
    }
    case ImporterReader::kPointCache: {
      const importer::PointCache a = parse_point_cache(bytes, kFuzzPath);
      const PointCache b = parse_point_cache(encode_point_cache(a), "round trip");
      if (a.point_count != b.point_count || a.sample_count != b.sample_count || a.positions != b.positions)
        return "the point cache changed in a round trip";
      return "";
    }
    case ImporterReader::kOverrides: {
      const Overrides a = parse_overrides(bytes, kFuzzPath);
      const Overrides b = parse_overrides(format_overrides(a), "round trip");
      if (a.layers.size() != b.layers.size() || a.corrective_amount != b.corrective_amount)
        return "the overrides changed in a round trip";
      return "";
    }
    case ImporterReader::kFootageImage: {
      const cv::Mat a = decode_footage_image(bytes, kFuzzPath);
      const cv::Mat b = decode_footage_image(encode_footage_png(a, PngPacking::noisy), "round trip");
      if (a.size() != b.size() || a.type() != b.type() || cv::norm(a, b, cv::NORM_INF) != 0.0)
        return "the footage image changed in a PNG round trip";
      return "";
    }
    case ImporterReader::kBoard: {
      const CalibrationBoard a = parse_calibration_board(bytes, kFuzzPath);
      const CalibrationBoard b = parse_calibration_board(format_calibration_board(a), "round trip");
      if (a.type != b.type || a.columns != b.columns || a.rows != b.rows || a.square_m != b.square_m || a.marker_m != b.marker_m ||
          a.dictionary != b.dictionary)
        return "the board changed in a round trip";
      return "";
    }
    case ImporterReader::kRegistration: {
      const Registration a = parse_registration(bytes, kFuzzPath);
      const Registration b = parse_registration(format_registration(a), "round trip");
      if (a.scale != b.scale || a.rig_to_helmet != b.rig_to_helmet) return "the registration changed in a round trip";
      return "";
    }
  }
  return "unknown reader";
}

inline std::string check_importer_reader(ImporterReader reader, const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    return parse_and_round_trip(reader, bytes);
  } catch (const importer::InputError& e) {
    const std::string message = e.what();
    // A file the reader accepted must also be accepted after the round trip ("round trip" errors).
    if (message.find(kFuzzPath) == std::string::npos) return "an error that does not name the file: " + message;
    return "";
  } catch (const std::exception& e) {
    return std::string("an exception other than InputError: ") + e.what();
  }
}

// Small valid files of each format (the spec's examples, trimmed to what the reader checks on its own).
inline std::vector<std::string> importer_reader_seeds(ImporterReader reader) {
  switch (reader) {
    case ImporterReader::kRigDescription:
      return {
          R"({"format": "oris.rig", "version": 1, "mesh": "actor.glb", "unit_m": 0.01,
              "weight_bounds": {"default": [-1, 1], "jawOpen": [0, 1]},
              "markers": [{"name": "m000", "vertices": [0, 1, 2], "weights": [0.2, 0.3, 0.5]}],
              "contours": {"lip_upper": {"candidates": [{"vertices": [5, 6, 7, 8, 9], "middle": 2}]},
                           "lip_lower": {"candidates": [{"vertices": [5, 10, 11, 12, 9], "middle": 2}]},
                           "lid_upper_L": {"candidates": [{"vertices": [20, 21, 22]}], "eye": "L"}},
              "eyes": {"L": {"cornea_center": [3.1, 2.0, 9.5], "cornea_radius": 0.8}},
              "corrective_vertices": [0, 1, 2], "fixed_vertices": [30, 31],
              "regions": {"face": [0, 1, 2], "mouth": [5, 6]}})",
          R"({"format": "oris.rig", "version": 1, "mesh": "a.glb", "unit_m": 1})",
      };
    case ImporterReader::kCapture:
      return {
          R"({"format": "oris.capture", "version": 1, "fps": 30.0, "first_frame": 1001, "frame_count": 3,
              "cameras": [{"name": "hmc_left", "width": 1920, "height": 1080,
                           "projection": [[1500, 0, 960, 0], [0, 1500, 540, 0], [0, 0, 1, 20]]},
                          {"name": "hmc_right", "width": 1920, "height": 1080,
                           "projection": [[1500, 0, 960, -30], [0, 1500, 540, 0], [0, 0, 1, 20]]}],
              "frames": [{"frame": 1001, "markers": {"hmc_left": {"m000": [812.4, 455.1]}, "hmc_right": {}},
                          "bundles": {"m017": [1.23, -4.5, 10.2]},
                          "curves": [{"camera": "hmc_left", "contour": "lip_upper", "span": [0.0, 0.5],
                                      "points": [[900.5, 610.2], [904.1, 611.0]]}]},
                         {"frame": 1003}]})",
      };
    case ImporterReader::kPointCache: {
      importer::PointCache cache;
      cache.point_count = 3;
      cache.sample_count = 2;
      cache.start_frame = 1001;
      cache.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0.1f, 0, 0, 1, 0.1f, 0, 0, 1, 0.1f};
      return {encode_point_cache(cache)};
    }
    case ImporterReader::kFootageImage: {
      cv::Mat grey(6, 9, CV_8UC1), colour(5, 4, CV_16UC3);
      for (int i = 0; i < int(grey.total()); ++i) grey.data[i] = static_cast<unsigned char>(i * 29);
      for (int i = 0; i < int(colour.total() * 3); ++i) reinterpret_cast<unsigned short*>(colour.data)[i] = static_cast<unsigned short>(i * 2011);
      std::vector<unsigned char> jpeg;
      cv::imencode(".jpg", grey, jpeg);
      return {encode_footage_png(grey), encode_footage_png(colour), std::string(jpeg.begin(), jpeg.end())};
    }
    case ImporterReader::kBoard:
      return {R"({"format": "oris.board", "version": 1, "type": "chessboard", "inner_corners": [9, 6], "square_m": 0.01})",
              R"({"format": "oris.board", "version": 1, "type": "charuco", "squares": [12, 9], "square_m": 0.014, "marker_m": 0.01,
                  "dictionary": "DICT_4X4_100"})"};
    case ImporterReader::kRegistration:
      return {R"({"format": "oris.registration", "version": 1,
                  "rig_to_helmet": [[0.6, 0, -0.8, 33.68], [0, 1, 0, -7.42], [0.8, 0, 0.6, 268.9]],
                  "scale": 10})"};
    case ImporterReader::kOverrides:
      return {
          R"({"format": "oris.overrides", "version": 1, "corrective_amount": 1.0,
              "layers": [{"name": "extra blink", "node": "actor",
                          "overrides": [{"target": "eyeBlink_L", "mode": "replace", "value": 1.0, "amount": 1.0,
                                         "frames": [1040, 1046], "fade": [2, 2]},
                                        {"target": "jawOpen", "mode": "multiply", "value": 0.8},
                                        {"target": "mouthSmile_R", "mode": "mute"}]}]})",
      };
  }
  return {};
}

}  // namespace oris::fuzz
