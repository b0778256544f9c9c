// CaptureReader (capture_reader.h) against the whole-file reader (read_capture): the same Capture for
// valid files (header members in any order, "frames" before "cameras", the fuzz corpus seed), and for
// malformed ones an InputError both ways, naming the same JSON path with the same message, except a
// JSON syntax error, which both report as invalid JSON (the streaming reader naming the frame).
#include "oris/importer/formats/capture_reader.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "oris/importer/formats/capture_io.h"
#include "oris/importer/core/input_error.h"
#include "temp_dir.h"

using namespace oris::importer;

namespace {

using ordered = nlohmann::ordered_json;

ordered valid_capture() {
  return ordered::parse(R"({
    "format": "oris.capture", "version": 1, "fps": 30.0, "first_frame": 1001, "frame_count": 10,
    "cameras": [ {"name": "hmc_left", "width": 1920, "height": 1080,
                  "projection": [[1500, 0, 960, 0], [0, 1500, 540, 0], [0, 0, 1, 20]]},
                 {"name": "hmc_right", "width": 1920, "height": 1080,
                  "projection": [[1500, 0, 960, 5], [0, 1500, 540, 0], [0, 0, 1, 20]]} ],
    "frames": [
      { "frame": 1001,
        "markers": { "hmc_left": {"m0": [812.4, 455.1], "m\"2": [1e-3, 2.5e2]}, "hmc_right": {"m1": [700, 400]} },
        "bundles": { "m1": [1.23, -4.5, 10.2] },
        "curves": [ {"camera": "hmc_left", "contour": "lip_upper", "span": [0.0, 0.5],
                     "points": [[900.5, 610.2], [904.1, 611.0]]},
                    {"camera": "hmc_right", "contour": "lid_upper_L", "span": [0.5, 1.0],
                     "points": [[100, 100], [110, 101], [120, 100]]} ] },
      { "frame": 1002, "markers": { "hmc_left": {"m0": [813.0, 455.0]} } },
      { "frame": 1004 }
    ]
  })");
}

std::string write(const std::filesystem::path& dir, const std::string& name, const std::string& text) {
  const std::filesystem::path path = dir / name;
  std::ofstream(path, std::ios::binary) << text;
  return path.string();
}

struct Outcome {
  std::optional<oris::importer::Capture> capture;
  std::optional<oris::importer::InputError> error;
};

Outcome outcome(const std::function<oris::importer::Capture()>& read) {
  Outcome o;
  try {
    o.capture = read();
  } catch (const oris::importer::InputError& e) {
    o.error = e;
  }
  return o;
}

// The same capture both ways (compared as written by format_capture, which prints every double exactly).
void expect_same_capture(const std::string& path) {
  const oris::importer::Capture dom = oris::importer::read_capture(path);
  const oris::importer::Capture streamed = oris::importer::read_capture_streamed(path);
  EXPECT_EQ(oris::importer::format_capture(streamed), oris::importer::format_capture(dom)) << path;
  EXPECT_EQ(streamed.frames.size(), dom.frames.size());
}

TEST(CaptureReader, ReadsTheSameCaptureAsTheWholeFileReader) {
  const auto dir = oris::test::fresh_temp_dir("capture_reader_same");
  expect_same_capture(write(dir, "compact.json", valid_capture().dump()));
  expect_same_capture(write(dir, "indented.json", valid_capture().dump(2)));
  // "frames" first, then the header: the header is found wherever it is.
  const ordered original = valid_capture();
  ordered reordered = ordered::object();
  reordered["frames"] = original["frames"];
  for (auto it = original.begin(); it != original.end(); ++it)
    if (it.key() != "frames") reordered[it.key()] = it.value();
  const std::string frames_first = write(dir, "frames_first.json", reordered.dump(1));
  expect_same_capture(frames_first);
  EXPECT_EQ(oris::importer::read_capture_streamed(frames_first).frames.size(), 3u);
  // No frames at all.
  ordered empty = valid_capture();
  empty["frames"] = ordered::array();
  expect_same_capture(write(dir, "no_frames.json", empty.dump()));
  // The fuzz corpus seed (the capture format as oris writes it).
  expect_same_capture(std::string(ORIS_SOURCE_DIR) + "/tests/fuzz/corpus/capture/seed-0.json");
}

TEST(CaptureReader, HandsOutFramesOneAtATimeWithTheHeaderFirst) {
  const auto dir = oris::test::fresh_temp_dir("capture_reader_next");
  oris::importer::CaptureReader reader(write(dir, "c.json", valid_capture().dump()));
  EXPECT_EQ(reader.header().first_frame, 1001);
  EXPECT_EQ(reader.header().frame_count, 10);
  ASSERT_EQ(reader.header().cameras.size(), 2u);
  EXPECT_TRUE(reader.header().frames.empty());
  std::vector<int> numbers;
  oris::importer::CaptureFrame frame;
  while (reader.next(frame)) numbers.push_back(frame.frame);
  EXPECT_EQ(numbers, (std::vector<int>{1001, 1002, 1004}));
  EXPECT_EQ(reader.frames_read(), 3u);
  EXPECT_FALSE(reader.next(frame));
  reader.rewind();  // the same frames again
  std::vector<int> again;
  while (reader.next(frame)) again.push_back(frame.frame);
  EXPECT_EQ(again, numbers);
}

using Mutation = std::function<void(ordered&)>;

TEST(CaptureReader, RefusesWhatTheWholeFileReaderRefusesNamingTheSamePath) {
  const std::vector<std::pair<std::string, Mutation>> cases = {
      {"wrong format", [](ordered& j) { j["format"] = "oris.rig"; }},
      {"newer version", [](ordered& j) { j["version"] = 3; }},
      {"missing fps", [](ordered& j) { j.erase("fps"); }},
      {"missing frames", [](ordered& j) { j.erase("frames"); }},
      {"frames not an array", [](ordered& j) { j["frames"] = ordered::object(); }},
      {"cameras not an array", [](ordered& j) { j["cameras"] = 3; }},
      {"zero width", [](ordered& j) { j["cameras"][0]["width"] = 0; }},
      {"duplicate camera", [](ordered& j) { j["cameras"][1]["name"] = "hmc_left"; }},
      {"zero frame_count", [](ordered& j) { j["frame_count"] = 0; }},
      {"missing frame number", [](ordered& j) { j["frames"][2].erase("frame"); }},
      {"frame number of the wrong type", [](ordered& j) { j["frames"][1]["frame"] = "1002"; }},
      {"frame not an object", [](ordered& j) { j["frames"][1] = 5; }},
      {"unknown camera in a frame", [](ordered& j) { j["frames"][1]["markers"]["hmc_top"] = ordered::object(); }},
      {"unknown camera in a curve", [](ordered& j) { j["frames"][0]["curves"][1]["camera"] = "hmc_top"; }},
      {"unknown contour", [](ordered& j) { j["frames"][0]["curves"][0]["contour"] = "lip_middle"; }},
      {"frames out of order", [](ordered& j) { j["frames"][2]["frame"] = 1001; }},
      {"duplicate frame", [](ordered& j) { j["frames"][1]["frame"] = 1001; }},
      {"frame outside the clip", [](ordered& j) { j["frames"][2]["frame"] = 1011; }},
      {"curve with one point", [](ordered& j) { j["frames"][0]["curves"][1]["points"] = {{1, 2}}; }},
      {"span beyond 1", [](ordered& j) { j["frames"][0]["curves"][0]["span"] = {0.5, 1.5}; }},
      {"point with 3 coordinates", [](ordered& j) { j["frames"][0]["curves"][1]["points"][2] = {1, 2, 3}; }},
      {"marker of the wrong type", [](ordered& j) { j["frames"][0]["markers"]["hmc_left"]["m0"] = 5; }},
      {"bundle with 2 coordinates", [](ordered& j) { j["frames"][0]["bundles"]["m1"] = {1, 2}; }},
      {"empty marker name", [](ordered& j) { j["frames"][1]["markers"]["hmc_left"][""] = {1, 2}; }},
  };
  const auto dir = oris::test::fresh_temp_dir("capture_reader_malformed");
  int index = 0;
  for (const auto& [name, mutate] : cases) {
    ordered j = valid_capture();
    mutate(j);
    const std::string path = write(dir, "case" + std::to_string(index++) + ".json", j.dump(1));
    const Outcome dom = outcome([&] { return oris::importer::read_capture(path); });
    const Outcome streamed = outcome([&] { return oris::importer::read_capture_streamed(path); });
    ASSERT_TRUE(dom.error) << name << ": the whole-file reader accepted it";
    ASSERT_TRUE(streamed.error) << name << ": the streaming reader accepted it";
    EXPECT_EQ(streamed.error->file(), path) << name;
    EXPECT_EQ(streamed.error->path(), dom.error->path()) << name << ": " << streamed.error->what();
    EXPECT_EQ(streamed.error->expected(), dom.error->expected()) << name;
  }
}

TEST(CaptureReader, RefusesBrokenJsonNamingTheFile) {
  const std::string text = valid_capture().dump(1);
  const size_t second_frame = text.find("\"frame\": 1002");
  ASSERT_NE(second_frame, std::string::npos);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"truncated in the frames", text.substr(0, text.size() / 2 + text.size() / 4)},
      {"truncated in the header", text.substr(0, 120)},
      {"garbage in a frame", text.substr(0, second_frame) + "\"frame\": 10x02" + text.substr(second_frame + 13)},
      {"trailing garbage", text + " {}"},
      {"no comma between frames", [&] {
         std::string t = text;
         const size_t comma = t.rfind(',', second_frame);
         t.erase(comma, 1);
         return t;
       }()},
      {"not an object", "[1, 2, 3]"},
      {"empty file", ""},
      {"number too large", text.substr(0, second_frame) + "\"frame\": 1e999" + text.substr(second_frame + 13)},
  };
  const auto dir = oris::test::fresh_temp_dir("capture_reader_syntax");
  int index = 0;
  for (const auto& [name, bytes] : cases) {
    const std::string path = write(dir, "case" + std::to_string(index++) + ".json", bytes);
    const Outcome dom = outcome([&] { return oris::importer::read_capture(path); });
    const Outcome streamed = outcome([&] { return oris::importer::read_capture_streamed(path); });
    ASSERT_TRUE(dom.error) << name;
    ASSERT_TRUE(streamed.error) << name << ": the streaming reader accepted it";
    EXPECT_EQ(streamed.error->file(), path) << name;
    EXPECT_NE(streamed.error->expected().find("expected"), std::string::npos) << name;
  }
  // A syntax error inside a frame names that frame.
  const std::string garbled = write(dir, "garbled.json", text.substr(0, second_frame) + "\"frame\": 10x02" +
                                                             text.substr(second_frame + 13));
  const Outcome streamed = outcome([&] { return oris::importer::read_capture_streamed(garbled); });
  ASSERT_TRUE(streamed.error);
  EXPECT_EQ(streamed.error->path(), "frames[1]") << streamed.error->what();
}

TEST(CaptureReader, RefusesAMissingFileAndAFolder) {
  const auto dir = oris::test::fresh_temp_dir("capture_reader_missing");
  EXPECT_THROW(oris::importer::CaptureReader((dir / "none.json").string()), oris::importer::InputError);
  EXPECT_THROW(oris::importer::CaptureReader(dir.string()), oris::importer::InputError);
}

}  // namespace
