// oris_runtime_gltf's load_clip: a clip .glb written by encode_clip_glb (a small hand-made mesh, raw and
// pca_residual correctives, portable targets) loads into a runtime clip whose Player evaluates every
// sample to neutral + sum_k w_k shape_k + the corrective, computed here in double from the gltf::Clip
// (the stream from its hand-set parts, not with the decoder); the portable targets are not runtime
// targets; every truncation and random byte edits throw std::runtime_error only; a missing file is named.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "byte_corruption.h"
#include "glb_parts.h"
#include "corrective_stream_writer.h"  // runtime/src (oris_runtime_internal)
#include "oris/corrective_stream.h"
#include "oris/gltf/clip.h"
#include "oris/loader/load_clip.h"
#include "oris/runtime/player.h"
#include "temp_dir.h"

namespace {

using oris::gltf::Clip;

constexpr int kColumns = 5, kRows = 4, kVertices = kColumns * kRows, kFrames = 6;
const std::vector<uint32_t> kCorrectiveVertices = {2, 5, 11, 17};
constexpr size_t kCorrectiveFloats = 12;

// The pca_residual stream's parts: rank 2 (column 0 int16, column 1 int8), grid step 1e-4 m, and one
// residual entry per odd frame f on corrective vertex f % 4 with q = (1, -2, 0).
constexpr float kGridStep = 1e-4f;
const float kColumnScale[2] = {3e-5f, 2e-4f};
float mean_of(size_t j) { return 2e-4f * float(j % 4) - 3e-4f; }
int16_t basis16_of(size_t j) { return int16_t(250 * int(j % 6) - 700); }
int8_t basis8_of(size_t j) { return int8_t(int(j % 7) - 3); }
float coefficient_of(int f, int k) { return k == 0 ? float(f) - 2.5f : 0.25f * float(f * f) - 1.0f; }
int residual_q(int f, size_t j) {
  if (f % 2 == 0 || j / 3 != size_t(f % 4)) return 0;
  return j % 3 == 0 ? 1 : j % 3 == 1 ? -2 : 0;
}

std::string pca_stream() {
  std::vector<float> mean, coefficients;
  std::vector<int16_t> basis16;
  std::vector<int8_t> basis8;
  for (size_t j = 0; j < kCorrectiveFloats; ++j) {
    mean.push_back(mean_of(j));
    basis16.push_back(basis16_of(j));
    basis8.push_back(basis8_of(j));
  }
  std::vector<uint8_t> residual;
  std::vector<uint32_t> offsets = {0};
  for (int f = 0; f < kFrames; ++f) {
    coefficients.insert(coefficients.end(), {coefficient_of(f, 0), coefficient_of(f, 1)});
    std::vector<int32_t> q(kCorrectiveFloats);
    for (size_t j = 0; j < kCorrectiveFloats; ++j) q[j] = residual_q(f, j);
    oris::append_frame_residual(q, residual);
    offsets.push_back(uint32_t(residual.size()));
  }
  return oris::build_corrective_stream(kFrames, uint32_t(kCorrectiveVertices.size()), 1, kGridStep, mean,
                                       {kColumnScale[0], kColumnScale[1]}, basis16, basis8, coefficients, offsets,
                                       residual);
}

// The stream's frame f, float j, from its parts (corrective_stream.h's formula), in double.
double pca_delta(int f, size_t j) {
  return double(mean_of(j)) + double(coefficient_of(f, 0)) * double(kColumnScale[0]) * double(basis16_of(j)) +
         double(coefficient_of(f, 1)) * double(kColumnScale[1]) * double(basis8_of(j)) +
         double(residual_q(f, j)) * double(kGridStep);
}

// A 5 x 4 grid (24 triangles), 3 shapes, 6 samples from capture frame 102 (time origin 100) at 30 fps,
// correctives on 4 vertices with `codec`, and 1 + 2 portable targets.
Clip test_clip(const std::string& codec) {
  Clip c;
  for (int y = 0; y < kRows; ++y)
    for (int x = 0; x < kColumns; ++x)
      c.mesh.positions.insert(c.mesh.positions.end(), {0.01f * x, 0.012f * y, 0.003f * float(x * y % 3)});
  for (uint32_t y = 0; y + 1 < kRows; ++y)
    for (uint32_t x = 0; x + 1 < kColumns; ++x) {
      const uint32_t a = y * kColumns + x;
      c.mesh.indices.insert(c.mesh.indices.end(), {a, a + 1, a + kColumns + 1, a, a + kColumns + 1, a + kColumns});
    }
  c.mesh.target_names = {"jawOpen", "eyeBlink_L", "mouthSmile_R"};
  c.mesh.target_deltas.assign(3, std::vector<float>(3 * kVertices, 0.0f));
  for (int v = 0; v < kVertices; ++v) {
    if (v >= 10) c.mesh.target_deltas[0][3 * v + 1] = -0.004f * float(v % 3 + 1);  // the lower rows
    if (v % 4 == 1) c.mesh.target_deltas[1][3 * v + 2] = 0.002f;
    for (int a = 0; a < 3; ++a) c.mesh.target_deltas[2][3 * v + a] = 0.0007f * float((v + a) % 5) - 0.001f;
  }
  c.fps = 30.0;
  c.time_origin_frame = 100;
  c.start_frame = 102;
  c.frame_count = kFrames;
  for (int f = 0; f < kFrames; ++f)
    c.weights.insert(c.weights.end(), {0.15f * f, 1.0f - 0.125f * f, f % 2 ? 0.6f : 0.2f});
  oris::gltf::ClipCorrectives k;
  k.vertices = kCorrectiveVertices;
  k.codec = *oris::gltf::parse_corrective_codec(codec);
  if (codec == "raw") {
    for (int f = 0; f < kFrames; ++f)
      for (size_t j = 0; j < kCorrectiveFloats; ++j) k.deltas.push_back(1e-4f * float((3 * f + int(j)) % 11) - 5e-4f);
  } else {
    k.stream = pca_stream();
    k.tolerance_mm = 0.1;
    k.max_error_mm = 0.05;
  }
  c.correctives = k;
  oris::gltf::ClipPortableCorrectives p;
  p.target_deltas.assign(3, std::vector<float>(3 * kVertices, 0.0f));
  for (uint32_t v : kCorrectiveVertices)
    for (int a = 0; a < 3; ++a) {
      p.target_deltas[0][3 * v + a] = 1e-4f;
      p.target_deltas[1][3 * v + a] = 3e-4f * float(a + 1);
      p.target_deltas[2][3 * v + a] = -2e-4f * float(v % 3);
    }
  for (int f = 0; f < kFrames; ++f) p.weights.insert(p.weights.end(), {1.0f, f / 5.0f, 1.0f - f / 5.0f});
  p.max_error_mm = 0.3;
  c.portable = p;
  c.provenance_json = R"({"rig":"grid","capture":"test"})";
  return c;
}

// Sample f's expected mesh (#V x 3, metres), in double.
std::vector<double> expected_mesh(const Clip& c, int f, bool correctives) {
  std::vector<double> x(c.mesh.positions.begin(), c.mesh.positions.end());
  const size_t shapes = c.mesh.target_count();
  for (size_t k = 0; k < shapes; ++k)
    for (size_t i = 0; i < x.size(); ++i) x[i] += double(c.weights[f * shapes + k]) * c.mesh.target_deltas[k][i];
  if (!correctives) return x;
  for (size_t j = 0; j < kCorrectiveFloats; ++j) {
    const double d = c.correctives->codec == oris::gltf::CorrectiveCodec::kRaw ? double(c.correctives->deltas[f * kCorrectiveFloats + j])
                                                   : pca_delta(f, j);
    x[3 * kCorrectiveVertices[j / 3] + j % 3] += d;
  }
  return x;
}

double max_difference(const std::vector<double>& want, const std::vector<float>& got) {
  double worst = 0;
  for (size_t i = 0; i < want.size(); ++i) worst = std::max(worst, std::abs(want[i] - double(got[i])));
  return worst;
}

class RuntimeLoader : public ::testing::TestWithParam<std::string> {};

TEST_P(RuntimeLoader, PlayerEvaluatesEverySampleToTheShapeSumPlusTheCorrective) {
  const Clip clip = test_clip(GetParam());
  const auto runtime_clip = oris::loader::load_clip_from_memory(oris::gltf::encode_clip_glb(clip), "grid.glb");
  ASSERT_EQ(runtime_clip->node_count(), 1u);
  EXPECT_EQ(runtime_clip->frame_count(), kFrames);
  EXPECT_EQ(runtime_clip->start_frame(), 102);
  EXPECT_EQ(runtime_clip->time_origin_frame(), 100);
  const oris::runtime::ClipNode& node = runtime_clip->node(0);
  EXPECT_EQ(node.name(), "actor");
  EXPECT_EQ(node.vertex_count(), size_t(kVertices));
  EXPECT_EQ(node.triangle_count(), size_t(2 * (kColumns - 1) * (kRows - 1)));
  // The rig's shapes only: no portable corrective target.
  EXPECT_EQ(node.targets().names, (std::vector<std::string>{"jawOpen", "eyeBlink_L", "mouthSmile_R"}));
  EXPECT_EQ(node.find_target("oris_corrective_offset"), -1);
  EXPECT_EQ(node.find_target("oris_corrective_000"), -1);
  EXPECT_EQ(node.correctives().vertices, kCorrectiveVertices);
  EXPECT_EQ(node.correctives().raw.empty(), GetParam() == "pca_residual");
  EXPECT_EQ(node.correctives().stream.empty(), GetParam() == "raw");
  EXPECT_EQ(node.weights().interpolation, oris::runtime::Interpolation::kLinear);
  ASSERT_EQ(node.weights().times.size(), size_t(kFrames));
  EXPECT_NEAR(node.weights().times[0], 2.0 / 30.0, 1e-7);

  oris::runtime::Player player(runtime_clip, 0);
  std::vector<float> positions(3 * kVertices), normals(3 * kVertices);
  const auto packed = [](std::vector<float>& v) {
    return oris::runtime::StridedSpan<float>::packed(oris::runtime::Span<float>(v));
  };
  for (bool correctives : {true, false}) {
    player.set_correctives_enabled(correctives);
    double worst = 0, corrective_size = 0;
    for (int f = 0; f < kFrames; ++f) {
      ASSERT_TRUE(player.evaluate((102 + f - 100) / 30.0, packed(positions), packed(normals))) << f;
      worst = std::max(worst, max_difference(expected_mesh(clip, f, correctives), positions));
      corrective_size = std::max(corrective_size, max_difference(expected_mesh(clip, f, false), positions));
      for (int v = 0; v < kVertices; ++v)
        EXPECT_NEAR(std::hypot(normals[3 * v], normals[3 * v + 1], normals[3 * v + 2]), 1.0, 1e-5);
    }
    EXPECT_LE(worst, 1e-6) << GetParam() << (correctives ? " with" : " without") << " correctives";
    if (correctives) {
      EXPECT_GT(corrective_size, 1e-4);  // not vacuous: the corrective moves the mesh
    }
  }
}

TEST_P(RuntimeLoader, EveryTruncationAndRandomEditsThrowRuntimeErrorOnly) {
  const std::string glb = oris::gltf::encode_clip_glb(test_clip(GetParam()));
  for (size_t n = 0; n < glb.size(); ++n)
    EXPECT_THROW(oris::loader::load_clip_from_memory(glb.substr(0, n), "cut.glb"), std::runtime_error) << n;
  const int rejected = oris::test::count_rejected_random_edits<std::runtime_error>(
      glb, 2000, 6, [](const std::string& bytes) { oris::loader::load_clip_from_memory(bytes, "edited.glb"); });
  EXPECT_GT(rejected, 0);
}

INSTANTIATE_TEST_SUITE_P(Codecs, RuntimeLoader, ::testing::Values("raw", "pca_residual"));

TEST(RuntimeLoaderErrors, MissingFileAndBadBytesNameTheFile) {
  const std::filesystem::path dir = oris::test::fresh_temp_dir("runtime_loader");
  const std::string missing = (dir / "no_such_clip.glb").string();
  try {
    oris::loader::load_clip(missing);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
  const std::string on_disk = (dir / "grid.glb").string();
  {
    std::ofstream out(on_disk, std::ios::binary);
    out << oris::gltf::encode_clip_glb(test_clip("raw"));
  }
  EXPECT_EQ(oris::loader::load_clip(on_disk)->node(0).vertex_count(), size_t(kVertices));
  try {
    oris::loader::load_clip_from_memory("not a glb", "garbage.glb");
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("garbage.glb"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

// load_clip.h: a STEP weights sampler loads as the LINEAR track on the same keys; CUBICSPLINE is refused,
// the error naming the sampler's interpolation.
TEST(RuntimeLoaderErrors, StepLoadsAsLinearAndCubicSplineIsRefused) {
  const std::string glb = oris::gltf::encode_clip_glb(test_clip("raw"));
  const auto with_interpolation = [&](const char* interpolation) {
    oris::test::GlbParts parts = oris::test::split_glb(glb);
    for (auto& animation : parts.doc["animations"])
      for (auto& sampler : animation["samplers"]) sampler["interpolation"] = interpolation;
    return oris::test::join_glb(parts);
  };
  const auto linear = oris::loader::load_clip_from_memory(glb, "linear.glb");
  const auto step = oris::loader::load_clip_from_memory(with_interpolation("STEP"), "step.glb");
  EXPECT_EQ(step->node(0).weights().interpolation, oris::runtime::Interpolation::kLinear);
  EXPECT_EQ(step->node(0).weights().times, linear->node(0).weights().times);
  EXPECT_EQ(step->node(0).weights().values, linear->node(0).weights().values);
  try {
    oris::loader::load_clip_from_memory(with_interpolation("CUBICSPLINE"), "cubic.glb");
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("cubic.glb"), std::string::npos) << what;
    EXPECT_NE(what.find(".interpolation"), std::string::npos) << what;
    EXPECT_NE(what.find("CUBICSPLINE"), std::string::npos) << what;
  }
}

}  // namespace
