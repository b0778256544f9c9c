// A short synthetic shot on the procedural rig, made through `oris` itself (rig procedural, rig annotate,
// synth script, synth), and comparisons of PC2 files vertex by vertex. For the command-line tests that
// need a solved clip (bake, interop).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include "oris/importer/formats/point_cache.h"
#include "run_oris.h"

namespace oris::test {

using namespace oris::importer;  // test helpers speak the importer's types

struct ProceduralShot {
  std::filesystem::path dir, rig, capture;
};

// The procedural rig (DIR/procedural.glb) and its description (DIR/procedural.rig.json, returned), through `oris`.
inline std::filesystem::path write_procedural_rig(const std::filesystem::path& dir) {
  const auto glb = dir / "procedural.glb", desc = dir / "procedural.rig.json";
  const auto rig = run_oris({"rig", "procedural", "--out", glb.string()});
  EXPECT_EQ(rig.exit_code, 0) << rig.err;
  const auto annotate = run_oris({"rig", "annotate", glb.string(), "--preset", "procedural", "--out", desc.string()});
  EXPECT_EQ(annotate.exit_code, 0) << annotate.err;
  return desc;
}

// The procedural rig and a `frames`-frame capture of the scripted performance from `first_frame`, in a
// fresh temp folder named after `name`.
inline ProceduralShot make_procedural_shot(const std::string& name, int frames, int first_frame, double fps) {
  ProceduralShot k;
  k.dir = fresh_temp_dir(name);
  k.rig = write_procedural_rig(k.dir);
  const auto script = k.dir / "script.csv", cap = k.dir / "capture";
  const auto scripted = run_oris({"synth", "script", "--frames", std::to_string(frames), "--first-frame",
                                  std::to_string(first_frame), "--out", script.string()});
  EXPECT_EQ(scripted.exit_code, 0) << scripted.err;
  const auto synth = run_oris({"synth", "--rig", k.rig.string(), "--weights", script.string(), "--out", cap.string(),
                               "--threads", "2", "--fps", std::to_string(fps), "--quiet"});
  EXPECT_EQ(synth.exit_code, 0) << synth.err;
  k.capture = cap / "capture.json";
  return k;
}

// Removes a test program's scratch folder at exit unless a test failed (then it is kept to look at).
struct RemoveDirIfAllPassed {
  std::filesystem::path dir;
  ~RemoveDirIfAllPassed() {
    std::error_code ec;
    if (!::testing::UnitTest::GetInstance()->Failed()) std::filesystem::remove_all(dir, ec);
  }
};

// The largest per-vertex Euclidean distance (metres) between two caches of the same shape; fails the
// test (returning infinity) when their counts or start frames differ.
inline double max_vertex_distance_m(const importer::PointCache& a, const importer::PointCache& b) {
  EXPECT_EQ(a.point_count, b.point_count);
  EXPECT_EQ(a.sample_count, b.sample_count);
  EXPECT_EQ(a.start_frame, b.start_frame);
  if (a.point_count != b.point_count || a.sample_count != b.sample_count) return INFINITY;
  double worst = 0.0;
  for (size_t i = 0; i + 2 < a.positions.size(); i += 3) {
    double d2 = 0.0;
    for (size_t c = 0; c < 3; ++c) {
      const double d = double{a.positions[i + c]} - double{b.positions[i + c]};
      d2 += d * d;
    }
    worst = std::max(worst, std::sqrt(d2));
  }
  return worst;
}

}  // namespace oris::test
