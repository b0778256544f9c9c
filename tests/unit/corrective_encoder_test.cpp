// encode_correctives (corrective_encoder.h) on synthetic correctives of known structure: a rank-3 field
// on part of 2,000 vertices, sparse spikes and small noise, 60 frames. Errors are measured here, by
// decoding the stream with CorrectiveStream and by evaluating the portable targets, against the input.
#include "oris/importer/codec/corrective_encoder.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "oris/corrective_stream.h"

using namespace oris::importer;

namespace {

using oris::importer::CorrectiveEncodeOptions;
using oris::CorrectiveStream;
using oris::importer::encode_correctives;
using oris::importer::EncodedCorrectives;

struct SyntheticShot {
  std::vector<uint32_t> vertices;  // C mesh indices (3i + 1: increasing, not contiguous)
  int frames = 0;
  std::vector<float> deltas;       // frames x C x 3, metres
  std::vector<int> spike_vertices; // corrective vertex indices carrying a spike
  int field_vertices = 0;          // vertices 0 .. field_vertices-1 carry the rank-3 field; the rest only noise
};

constexpr int kVertices = 2000;
constexpr int kFrames = 60;
constexpr int kSpikes = 20;
constexpr double kNoiseM = 1e-5;  // per component, uniform in [-kNoiseM, kNoiseM]: |noise| <= 0.0174 mm

// Mean + sum_{k<3} a_k(f) p_k(i) (a few mm) on the first 1,400 vertices, kSpikes spikes of 2 mm (one
// vertex, one frame each; some in the quiet part), and noise everywhere when `noisy`.
SyntheticShot synthetic_shot(bool spikes, bool noisy, int frames = kFrames, int vertices = kVertices) {
  SyntheticShot s;
  s.frames = frames;
  s.field_vertices = vertices * 7 / 10;
  for (int i = 0; i < vertices; ++i) s.vertices.push_back(uint32_t(3 * i + 1));
  s.deltas.assign(size_t(frames) * size_t(vertices) * 3, 0.0f);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> noise(-kNoiseM, kNoiseM);
  std::uniform_int_distribution<int> pick_vertex(0, vertices - 1), pick_frame(0, frames - 1);
  std::uniform_real_distribution<double> direction(-1.0, 1.0);
  for (int f = 0; f < frames; ++f)
    for (int i = 0; i < vertices; ++i)
      for (int c = 0; c < 3; ++c) {
        double v = 0;
        if (i < s.field_vertices) {
          const double t = double(i) / s.field_vertices;
          v = 0.5e-3 * std::cos(5 * t + c);  // mean
          for (int k = 0; k < 3; ++k) {
            const double pattern = 1e-3 * std::sin((k + 1) * 7.0 * t + 2.0 * c + k);
            const double amplitude = 3.0 * std::sin(0.13 * (k + 1) * f + k);
            v += amplitude * pattern;
          }
        }
        if (noisy) v += noise(rng);
        s.deltas[(size_t(f) * size_t(vertices) + size_t(i)) * 3 + size_t(c)] = float(v);
      }
  if (spikes) {
    for (int n = 0; n < kSpikes; ++n) {
      // Every 4th in the quiet part.
      const int i = n % 4 == 0 ? s.field_vertices + (n / 4) % (vertices - s.field_vertices) : pick_vertex(rng);
      const int f = pick_frame(rng);
      double d[3] = {direction(rng), direction(rng), direction(rng)};
      const double norm = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      for (int c = 0; c < 3; ++c) s.deltas[(size_t(f) * size_t(vertices) + size_t(i)) * 3 + size_t(c)] += float(2e-3 * d[c] / norm);
      s.spike_vertices.push_back(i);
    }
  }
  return s;
}

double distance_mm(const float* a, const float* b) {
  const double dx = double(a[0]) - b[0], dy = double(a[1]) - b[1], dz = double(a[2]) - b[2];
  return std::sqrt(dx * dx + dy * dy + dz * dz) * 1e3;
}

CorrectiveStream parse(const std::string& bytes) {
  CorrectiveStream stream;
  std::string error;
  EXPECT_TRUE(stream.parse(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), &error)) << error;
  return stream;
}

// Decodes every frame with the runtime decoder: the max per-vertex Euclidean error against the input, mm.
double decoded_max_error_mm(const SyntheticShot& s, const EncodedCorrectives& e) {
  const CorrectiveStream stream = parse(e.stream);
  EXPECT_EQ(stream.frame_count(), s.frames);
  EXPECT_EQ(stream.vertex_count(), int(s.vertices.size()));
  const size_t floats = s.vertices.size() * 3;
  std::vector<float> out(floats);
  double worst = 0;
  for (int f = 0; f < s.frames; ++f) {
    EXPECT_TRUE(stream.decode_frame(f, out.data()));
    const float* x = s.deltas.data() + size_t(f) * floats;
    for (size_t i = 0; i < s.vertices.size(); ++i) worst = std::max(worst, distance_mm(out.data() + 3 * i, x + 3 * i));
  }
  return worst;
}

// Evaluates the portable targets in double (offset + sum_k weight_k target_k on K, zero elsewhere):
// the max per-vertex error against the input over every frame and all C vertices, mm.
double portable_max_error_mm(const SyntheticShot& s, const oris::importer::PortableCorrectiveTargets& p) {
  const size_t count = s.vertices.size();
  const size_t targets = p.deltas.size();
  std::vector<int> slot(count, -1);  // corrective vertex -> row in the targets
  size_t next = 0;
  for (size_t i = 0; i < count && next < p.vertices.size(); ++i)
    if (s.vertices[i] == p.vertices[next]) slot[i] = int(next++);
  EXPECT_EQ(next, p.vertices.size()) << "portable vertices are not a subset of the input's";
  double worst = 0;
  for (int f = 0; f < s.frames; ++f) {
    const float* w = p.weights.data() + size_t(f) * targets;
    for (size_t i = 0; i < count; ++i) {
      float value[3] = {0, 0, 0};
      if (slot[i] >= 0)
        for (int c = 0; c < 3; ++c) {
          double v = 0;
          for (size_t t = 0; t < targets; ++t) v += double(w[t]) * p.deltas[t][3 * size_t(slot[i]) + size_t(c)];
          value[c] = float(v);
        }
      worst = std::max(worst, distance_mm(value, s.deltas.data() + (size_t(f) * count + i) * 3));
    }
  }
  return worst;
}

TEST(CorrectiveEncoder, ExactStreamMeetsTheToleranceAtEveryVertex) {
  const SyntheticShot s = synthetic_shot(true, true);
  for (const double tolerance : {0.1, 0.02}) {
    CorrectiveEncodeOptions options;
    options.tolerance_mm = tolerance;
    options.portable = false;
    const EncodedCorrectives e = encode_correctives(s.vertices, s.frames, s.deltas, options);
    const double measured = decoded_max_error_mm(s, e);
    EXPECT_LE(measured, tolerance) << "tolerance " << tolerance;
    EXPECT_NEAR(e.max_error_mm, measured, 1e-4) << "the encoder's own measurement";
    EXPECT_LE(e.p99_error_mm, e.max_error_mm);
    EXPECT_LT(e.stream.size(), s.deltas.size() * sizeof(float)) << "smaller than raw float32";
    EXPECT_TRUE(e.portable.deltas.empty());
  }
}

TEST(CorrectiveEncoder, PicksTheSmallestOfTheRanksTried) {
  const SyntheticShot s = synthetic_shot(true, true);
  CorrectiveEncodeOptions options;
  options.portable = false;
  const EncodedCorrectives picked = encode_correctives(s.vertices, s.frames, s.deltas, options);
  for (const int rank : {0, 8, 16}) {
    options.rank = rank;
    const EncodedCorrectives forced = encode_correctives(s.vertices, s.frames, s.deltas, options);
    EXPECT_EQ(forced.rank, rank);
    EXPECT_LE(decoded_max_error_mm(s, forced), options.tolerance_mm) << "rank " << rank;
    EXPECT_LE(picked.stream.size(), forced.stream.size()) << "rank " << rank;
  }
}

TEST(CorrectiveEncoder, PureRankThreeFieldNeedsALowRankAndNoResidual) {
  const SyntheticShot s = synthetic_shot(false, false);
  CorrectiveEncodeOptions options;
  options.portable = false;
  const EncodedCorrectives picked = encode_correctives(s.vertices, s.frames, s.deltas, options);
  EXPECT_LE(picked.rank, 8);
  EXPECT_LT(picked.stream.size() * 8, s.deltas.size() * sizeof(float)) << "under 1/8 of raw";
  EXPECT_LE(decoded_max_error_mm(s, picked), options.tolerance_mm);

  // At rank 3 the basis holds the whole field: the int16 rounding is far below the residual grid, so
  // no frame stores a residual entry.
  options.rank = 3;
  const EncodedCorrectives rank3 = encode_correctives(s.vertices, s.frames, s.deltas, options);
  EXPECT_EQ(rank3.rank, 3);
  const CorrectiveStream stream = parse(rank3.stream);
  for (int f = 0; f < s.frames; ++f) EXPECT_EQ(stream.residual_entries(f), 0u) << "frame " << f;
  EXPECT_EQ(rank3.residual_bytes, size_t(s.frames)) << "one varint 0 a frame";
  EXPECT_LE(decoded_max_error_mm(s, rank3), options.tolerance_mm);
}

TEST(CorrectiveEncoder, PortableTargetsMeetTheirToleranceWithWeightsInZeroOne) {
  const SyntheticShot s = synthetic_shot(true, true);
  CorrectiveEncodeOptions options;
  const EncodedCorrectives e = encode_correctives(s.vertices, s.frames, s.deltas, options);
  const oris::importer::PortableCorrectiveTargets& p = e.portable;
  ASSERT_GE(p.deltas.size(), 1u);
  const size_t targets = p.deltas.size();
  // The field (rank 3) and the spikes (one rank each) span the data up to the noise.
  EXPECT_LE(int(targets) - 1, 3 + kSpikes);
  EXPECT_TRUE(std::is_sorted(p.vertices.begin(), p.vertices.end()));
  EXPECT_EQ(std::set<uint32_t>(p.vertices.begin(), p.vertices.end()).size(), p.vertices.size());
  for (const auto& d : p.deltas) EXPECT_EQ(d.size(), p.vertices.size() * 3);
  ASSERT_EQ(p.weights.size(), size_t(s.frames) * targets);
  for (int f = 0; f < s.frames; ++f) {
    EXPECT_EQ(p.weights[size_t(f) * targets], 1.0f) << "frame " << f;
    for (size_t t = 0; t < targets; ++t) {
      EXPECT_GE(p.weights[size_t(f) * targets + t], 0.0f);
      EXPECT_LE(p.weights[size_t(f) * targets + t], 1.0f);
    }
  }
  // K: every spike's vertex; none of the quiet vertices without a spike (|delta| <= 0.0174 mm, below 0.8 x 0.5 mm).
  const std::set<uint32_t> k(p.vertices.begin(), p.vertices.end());
  const std::set<int> spiked(s.spike_vertices.begin(), s.spike_vertices.end());
  for (int i : s.spike_vertices) EXPECT_TRUE(k.count(s.vertices[size_t(i)])) << "spike vertex " << i;
  for (int i = s.field_vertices; i < kVertices; ++i) {
    if (!spiked.count(i)) {
      EXPECT_FALSE(k.count(s.vertices[size_t(i)])) << "quiet vertex " << i;
    }
  }

  const double measured = portable_max_error_mm(s, p);
  EXPECT_LE(measured, options.portable_tolerance_mm + 1e-4);
  EXPECT_NEAR(p.max_error_mm, measured, 1e-3);
  EXPECT_LE(p.p99_error_mm, p.max_error_mm);
  EXPECT_LE(decoded_max_error_mm(s, e), options.tolerance_mm);
}

TEST(CorrectiveEncoder, PortableRankStopsAtItsCapAndSaysWhatItReached) {
  const SyntheticShot s = synthetic_shot(true, true);
  CorrectiveEncodeOptions options;
  options.max_portable_rank = 2;  // the field alone needs 3
  const EncodedCorrectives e = encode_correctives(s.vertices, s.frames, s.deltas, options);
  EXPECT_EQ(e.portable.deltas.size(), 3u);
  const double measured = portable_max_error_mm(s, e.portable);
  EXPECT_GT(measured, options.portable_tolerance_mm);
  EXPECT_NEAR(e.portable.max_error_mm, measured, 1e-3);
}

TEST(CorrectiveEncoder, ThreadCountDoesNotChangeTheResult) {
  const SyntheticShot s = synthetic_shot(true, true);
  CorrectiveEncodeOptions options;
  options.threads = 1;
  const EncodedCorrectives one = encode_correctives(s.vertices, s.frames, s.deltas, options);
  options.threads = 3;
  const EncodedCorrectives three = encode_correctives(s.vertices, s.frames, s.deltas, options);
  EXPECT_TRUE(one.stream == three.stream);
  EXPECT_EQ(one.rank, three.rank);
  EXPECT_EQ(one.portable.vertices, three.portable.vertices);
  EXPECT_TRUE(one.portable.deltas == three.portable.deltas);
  EXPECT_TRUE(one.portable.weights == three.portable.weights);
  EXPECT_EQ(one.max_error_mm, three.max_error_mm);
  EXPECT_EQ(one.portable.max_error_mm, three.portable.max_error_mm);
}

TEST(CorrectiveEncoder, AllZeroCorrectivesDecodeToZero) {
  SyntheticShot s;
  s.frames = 10;
  for (uint32_t i = 0; i < 500; ++i) s.vertices.push_back(i);
  s.deltas.assign(size_t(s.frames) * 500 * 3, 0.0f);
  const EncodedCorrectives e = encode_correctives(s.vertices, s.frames, s.deltas);
  EXPECT_EQ(e.rank, 0);
  EXPECT_EQ(decoded_max_error_mm(s, e), 0.0);
  EXPECT_TRUE(e.portable.vertices.empty());
  ASSERT_EQ(e.portable.deltas.size(), 1u);
  EXPECT_TRUE(e.portable.deltas[0].empty());
  EXPECT_EQ(e.portable.weights, std::vector<float>(size_t(s.frames), 1.0f));
  EXPECT_EQ(e.portable.max_error_mm, 0.0);
}

TEST(CorrectiveEncoder, SingleFrameAndFewFrames) {
  const SyntheticShot one = synthetic_shot(true, true, 1, 300);
  const EncodedCorrectives e1 = encode_correctives(one.vertices, one.frames, one.deltas);
  EXPECT_EQ(e1.rank, 0);
  EXPECT_LE(decoded_max_error_mm(one, e1), 0.1);
  EXPECT_LE(portable_max_error_mm(one, e1.portable), 0.5);
  EXPECT_EQ(e1.portable.deltas.size(), 1u) << "the mean is the frame: no basis target";

  // Fewer frames than the forced rank: the rank is capped at frames - 1.
  const SyntheticShot five = synthetic_shot(true, true, 5, 300);
  CorrectiveEncodeOptions options;
  options.rank = 16;
  const EncodedCorrectives e5 = encode_correctives(five.vertices, five.frames, five.deltas, options);
  EXPECT_LE(e5.rank, 4);
  EXPECT_LE(decoded_max_error_mm(five, e5), 0.1);
  EXPECT_LE(portable_max_error_mm(five, e5.portable), 0.5 + 1e-4);
}

TEST(CorrectiveEncoder, LongShotTakesItsBasisFromEvenlySpacedFrames) {
  const SyntheticShot s = synthetic_shot(true, true, 1100, 40);  // more frames than the basis uses
  const EncodedCorrectives e = encode_correctives(s.vertices, s.frames, s.deltas);
  EXPECT_GT(e.rank, 0);
  EXPECT_LE(decoded_max_error_mm(s, e), 0.1);
  EXPECT_LE(int(e.portable.deltas.size()) - 1, 3 + kSpikes);
  EXPECT_LE(portable_max_error_mm(s, e.portable), 0.5 + 1e-4);
}

TEST(CorrectiveEncoder, InvalidArgumentsThrow) {
  const SyntheticShot s = synthetic_shot(false, true, 4, 50);
  const auto encode = [&](const std::vector<uint32_t>& v, int frames, const std::vector<float>& d,
                          const CorrectiveEncodeOptions& o) { return encode_correctives(v, frames, d, o); };
  const CorrectiveEncodeOptions ok;
  EXPECT_NO_THROW(encode(s.vertices, s.frames, s.deltas, ok));
  EXPECT_THROW(encode({}, s.frames, {}, ok), std::invalid_argument);
  EXPECT_THROW(encode(s.vertices, 0, {}, ok), std::invalid_argument);
  EXPECT_THROW(encode(s.vertices, s.frames + 1, s.deltas, ok), std::invalid_argument);
  std::vector<float> short_deltas(s.deltas.begin(), s.deltas.end() - 1);
  EXPECT_THROW(encode(s.vertices, s.frames, short_deltas, ok), std::invalid_argument);
  std::vector<float> nan = s.deltas;
  nan[17] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(encode(s.vertices, s.frames, nan, ok), std::invalid_argument);
  nan[17] = std::numeric_limits<float>::infinity();
  EXPECT_THROW(encode(s.vertices, s.frames, nan, ok), std::invalid_argument);
  std::vector<uint32_t> unsorted = s.vertices;
  std::swap(unsorted[3], unsorted[4]);
  EXPECT_THROW(encode(unsorted, s.frames, s.deltas, ok), std::invalid_argument);
  std::vector<uint32_t> repeated = s.vertices;
  repeated[4] = repeated[3];
  EXPECT_THROW(encode(repeated, s.frames, s.deltas, ok), std::invalid_argument);

  const auto bad = [&](auto edit) {
    CorrectiveEncodeOptions o;
    edit(o);
    EXPECT_THROW(encode(s.vertices, s.frames, s.deltas, o), std::invalid_argument);
  };
  bad([](CorrectiveEncodeOptions& o) { o.tolerance_mm = 0; });
  bad([](CorrectiveEncodeOptions& o) { o.tolerance_mm = -0.1; });
  bad([](CorrectiveEncodeOptions& o) { o.tolerance_mm = std::numeric_limits<double>::quiet_NaN(); });
  bad([](CorrectiveEncodeOptions& o) { o.max_rank = -1; });
  bad([](CorrectiveEncodeOptions& o) { o.max_rank = 5000; });
  bad([](CorrectiveEncodeOptions& o) { o.rank = -2; });
  bad([](CorrectiveEncodeOptions& o) { o.int8_budget_mm = -1; });
  bad([](CorrectiveEncodeOptions& o) { o.portable_tolerance_mm = 0; });
  bad([](CorrectiveEncodeOptions& o) { o.max_portable_rank = -1; });
  bad([](CorrectiveEncodeOptions& o) { o.threads = 0; });
  // A tolerance so fine that the residual would not fit the stream's 24-bit codes.
  bad([](CorrectiveEncodeOptions& o) {
    o.tolerance_mm = 1e-12;
    o.rank = 0;
  });
}

}  // namespace
