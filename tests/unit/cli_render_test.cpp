// `oris render` on a clip .glb written here from the procedural rig (a few frames of jawOpen and a
// smile, raw correctives on the mouth): it writes a PNG of the asked size showing the face, the
// picture changes between frames and with overrides, a helmet camera of an oris.cameras file works;
// a frame outside the clip exits 2 naming the range, an unknown node or camera exits with a message
// naming it, and neither leaves a file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "oris/gltf/clip.h"
#include "oris/importer/formats/capture_io.h"
#include "oris/importer/formats/rig_gltf_io.h"
#include "oris/render/png.h"
#include "procedural_setup.h"
#include "procedural_shot.h"
#include "run_oris.h"

using namespace oris::importer;

namespace {

namespace fs = std::filesystem;
using oris::test::run_oris;

constexpr int kFirst = 10, kFrames = 6;

struct Files {
  fs::path dir, clip, cameras, overrides;
};

const Files& files() {
  static const Files f = [] {
    Files k;
    k.dir = oris::test::fresh_temp_dir("cli_render");
    const oris::test::ProceduralSetup& s = oris::test::procedural_setup();
    oris::gltf::Clip clip;
    clip.mesh = oris::importer::rig_gltf_mesh(s.rig, s.rig.unit_m, "actor", "procedural");
    clip.mesh.unit_m = 1.0;
    clip.fps = 30;
    clip.time_origin_frame = kFirst;
    clip.start_frame = kFirst;
    clip.frame_count = kFrames;
    const int jaw = s.rig.find_shape("jawOpen"), smile = s.rig.find_shape("mouthSmile_L");
    for (int i = 0; i < kFrames; ++i)
      for (int t = 0; t < s.rig.shape_count(); ++t)
        clip.weights.push_back(t == jaw ? 0.9f * float(i) / (kFrames - 1) : t == smile ? 0.5f : 0.0f);
    oris::gltf::ClipCorrectives c;
    for (int v : s.desc.regions.at("mouth")) c.vertices.push_back(uint32_t(v));
    std::sort(c.vertices.begin(), c.vertices.end());
    c.vertices.erase(std::unique(c.vertices.begin(), c.vertices.end()), c.vertices.end());
    for (int i = 0; i < kFrames; ++i)
      for (size_t v = 0; v < c.vertices.size(); ++v) c.deltas.insert(c.deltas.end(), {0.0f, 0.0f, 0.0005f * float(i)});
    clip.correctives = c;
    k.clip = k.dir / "clip.glb";
    std::ofstream(k.clip, std::ios::binary) << oris::gltf::encode_clip_glb(clip);
    k.cameras = k.dir / "helmet.cameras.json";
    oris::importer::write_cameras(s.cameras, k.cameras.string());
    k.overrides = k.dir / "mute_jaw.overrides.json";
    std::ofstream(k.overrides) << R"({"format": "oris.overrides", "version": 1, "layers": [
      {"name": "no jaw", "overrides": [{"target": "jawOpen", "mode": "mute"}]}]})";
    return k;
  }();
  static const oris::test::RemoveDirIfAllPassed cleanup{f.dir};
  return f;
}

oris::render::RgbaImage render(const std::string& name, std::vector<std::string> extra) {
  const fs::path out = files().dir / (name + ".png");
  std::vector<std::string> args = {"render", files().clip.string(), "--out", out.string(), "--quiet"};
  args.insert(args.end(), extra.begin(), extra.end());
  const auto run = run_oris(args);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  return oris::render::read_png(out.string());
}

// Pixels unlike the background by more than 8/255 in some channel.
double covered_fraction(const oris::render::RgbaImage& image) {
  const oris::render::Rgba8 bg = image.pixel(0, 0);
  size_t n = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const oris::render::Rgba8 p = image.pixel(x, y);
      n += std::abs(p.r - bg.r) > 8 || std::abs(p.g - bg.g) > 8 || std::abs(p.b - bg.b) > 8;
    }
  return double(n) / (double(image.width) * image.height);
}

// Pixels that differ by more than 8/255 in some channel.
double changed_fraction(const oris::render::RgbaImage& a, const oris::render::RgbaImage& b) {
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  size_t n = 0;
  for (size_t i = 0; i + 3 < std::min(a.pixels.size(), b.pixels.size()); i += 4) {
    bool differs = false;
    for (size_t c = 0; c < 3; ++c) differs |= std::abs(int(a.pixels[i + c]) - int(b.pixels[i + c])) > 8;
    n += differs;
  }
  return double(n) / (double(a.width) * a.height);
}

TEST(CliRender, WritesAPngOfTheAskedSizeShowingTheFace) {
  const auto image = render("size", {"--frame", "12", "--size", "96x64"});
  EXPECT_EQ(image.width, 96);
  EXPECT_EQ(image.height, 64);
  EXPECT_GT(covered_fraction(image), 0.2);
  EXPECT_LT(covered_fraction(image), 0.95);
}

TEST(CliRender, ThePictureChangesBetweenFramesAndWithOverrides) {
  const auto first = render("first", {"--frame", "10", "--size", "128x128", "--camera", "mouth"});
  const auto last = render("last", {"--frame", "15", "--size", "128x128", "--camera", "mouth"});
  const auto muted = render("muted", {"--frame", "15", "--size", "128x128", "--camera", "mouth", "--overrides",
                                      files().overrides.string()});
  EXPECT_GT(changed_fraction(first, last), 0.02);  // the jaw opens
  EXPECT_GT(changed_fraction(last, muted), 0.02);  // the override closes it again
  // Muted, only the corrective (0 to 2.5 mm) still differs from frame 10: far less than the jaw.
  EXPECT_LT(changed_fraction(first, muted), 0.5 * changed_fraction(first, last));
}

TEST(CliRender, ViewsWireframeAndAHelmetCameraFromAFile) {
  const auto front = render("front", {"--frame", "11", "--size", "64x64"});
  const auto left = render("left", {"--frame", "11", "--size", "64x64", "--camera", "left"});
  const auto wire = render("wire", {"--frame", "11", "--size", "64x64", "--wireframe"});
  EXPECT_GT(changed_fraction(front, left), 0.05);
  EXPECT_GT(changed_fraction(front, wire), 0.05);
  const std::string camera = oris::test::procedural_setup().cameras.at(0).name;
  const auto helmet = render("helmet", {"--frame", "11", "--size", "160x90", "--camera",
                                        files().cameras.string() + ":" + camera});
  EXPECT_EQ(helmet.width, 160);
  EXPECT_GT(covered_fraction(helmet), 0.1);
}

TEST(CliRender, AFrameOutsideTheClipExitsTwoNamingTheRange) {
  for (const char* frame : {"9", "16", "12.5"}) {
    const fs::path out = files().dir / "bad_frame.png";
    const auto run = run_oris({"render", files().clip.string(), "--frame", frame, "--out", out.string()});
    EXPECT_EQ(run.exit_code, 2) << frame;
    if (std::string(frame) != "12.5") {
      EXPECT_NE(run.err.find("10..15"), std::string::npos) << run.err;
    }
    EXPECT_FALSE(fs::exists(out));
  }
}

TEST(CliRender, AnUnknownNodeOrCameraIsAnErrorNamingIt) {
  const fs::path out = files().dir / "bad.png";
  auto run = run_oris({"render", files().clip.string(), "--frame", "12", "--out", out.string(), "--node", "dragon"});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("dragon"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("actor"), std::string::npos) << run.err;  // what the clip has
  run = run_oris({"render", files().clip.string(), "--frame", "12", "--out", out.string(), "--camera", "top"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("top"), std::string::npos) << run.err;
  run = run_oris({"render", files().clip.string(), "--frame", "12", "--out", out.string(), "--camera",
                  files().cameras.string() + ":nope"});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("nope"), std::string::npos) << run.err;
  run = run_oris({"render", (files().dir / "missing.glb").string(), "--frame", "12", "--out", out.string()});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("missing.glb"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
