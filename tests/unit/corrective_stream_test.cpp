// oris::CorrectiveStream (sdk/include/oris/corrective_stream.h): known answers worked out by hand from the
// layout's formula, rejection of each malformed field by name, truncations and random byte edits.
#include "corrective_stream_writer.h"  // runtime/src (oris_runtime_internal)
#include "oris/corrective_stream.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "byte_corruption.h"

namespace oris {
namespace {

// The small stream of the known-answer tests: C = 3 vertices, R = 2 columns (column 0 int16, column 1
// int8), F = 2 frames, grid step 0.25 m. Every value is a small dyadic rational, so float32 arithmetic is
// exact whatever the summation order and the expected deltas can be compared with ==.
struct SmallStream {
  static constexpr uint32_t kFrames = 2, kVertices = 3, kInt16Columns = 1;
  static constexpr float kStep = 0.25f;
  std::vector<float> mean = {1, 2, 3, -1, 0, 0.5f, 4, -2, 0.25f};
  std::vector<float> scale = {0.5f, 0.125f};
  std::vector<int16_t> basis16 = {100, -200, 300, 0, 1, -1, 32767, -32768, 7};
  std::vector<int8_t> basis8 = {1, -1, 2, 127, -128, 0, 5, 6, -7};
  std::vector<float> coefficients = {2, 4, -1, 0.5f};  // frame 0: (2, 4); frame 1: (-1, 0.5)
  // Frame 0: vertex 0 q = (1, -2, 0): gap 0, code (1+2)*25 + (-2+2)*5 + (0+2) = 77; vertex 2 q = (3, 0, -1):
  // gap 1, escape 255, zigzag 6 0 1.
  // Frame 1: vertex 1 q = (0, 0, -2): gap 1, code 2*25 + 2*5 + 0 = 60; vertex 2 q = (-300, 2, 2): gap 0,
  // escape, zigzag(-300) = 599 = 0x257 -> LEB128 0xD7 0x04, zigzag(2) = 4, 4.
  std::vector<uint8_t> frame0 = {2, 0, 77, 1, 255, 6, 0, 1};
  std::vector<uint8_t> frame1 = {2, 1, 60, 0, 255, 0xD7, 0x04, 4, 4};
  std::vector<int32_t> q0 = {1, -2, 0, 0, 0, 0, 3, 0, -1};
  std::vector<int32_t> q1 = {0, 0, 0, 0, 0, -2, -300, 2, 2};

  std::vector<uint8_t> residual() const {
    std::vector<uint8_t> r = frame0;
    r.insert(r.end(), frame1.begin(), frame1.end());
    return r;
  }
  std::vector<uint32_t> offsets() const { return {0, uint32_t(frame0.size()), uint32_t(frame0.size() + frame1.size())}; }
  std::string bytes() const {
    return build_corrective_stream(kFrames, kVertices, kInt16Columns, kStep, mean, scale, basis16, basis8, coefficients,
                                   offsets(), residual());
  }
  // Byte offsets of the sections in bytes().
  static constexpr size_t kMean = 32, kScale = kMean + 4 * 9, kBasis16 = kScale + 4 * 2, kBasis8 = kBasis16 + 2 * 9,
                          kCoefficients = kBasis8 + 9, kOffsets = kCoefficients + 4 * 4, kResidual = kOffsets + 4 * 3;
};

bool parse(const std::string& bytes, CorrectiveStream& stream, std::string& error) {
  return stream.parse(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), &error);
}

// The error parse reports for `bytes` ("" when it parses).
std::string parse_error(const std::string& bytes) {
  CorrectiveStream stream;
  std::string error;
  if (parse(bytes, stream, error)) return "";
  EXPECT_TRUE(stream.empty());
  EXPECT_FALSE(error.empty());
  return error;
}

void put_u32(std::string& bytes, size_t at, uint32_t v) {
  for (int b = 0; b < 4; ++b) bytes[at + b] = char(uint8_t(v >> (8 * b)));
}

void put_f32(std::string& bytes, size_t at, float v) {
  uint32_t u;
  std::memcpy(&u, &v, 4);
  put_u32(bytes, at, u);
}

// The small stream with frame 1's residual span replaced by `frame1` (offsets and residual_bytes follow).
std::string with_frame1_residual(const std::vector<uint8_t>& frame1) {
  SmallStream s;
  s.frame1 = frame1;
  return s.bytes();
}

TEST(CorrectiveStream, ParsesTheHeaderAndCountsResidualEntries) {
  const SmallStream s;
  const std::string bytes = s.bytes();
  EXPECT_EQ(bytes.size(), SmallStream::kResidual + 17);  // 17 residual bytes
  EXPECT_EQ(std::memcmp(bytes.data(), "ORCS", 4), 0);
  CorrectiveStream stream;
  std::string error;
  ASSERT_TRUE(parse(bytes, stream, error)) << error;
  EXPECT_FALSE(stream.empty());
  EXPECT_EQ(stream.frame_count(), 2);
  EXPECT_EQ(stream.vertex_count(), 3);
  EXPECT_EQ(stream.rank(), 2);
  EXPECT_EQ(stream.int16_columns(), 1);
  EXPECT_EQ(stream.grid_step_m(), 0.25f);
  EXPECT_EQ(stream.residual_bytes(), 17u);
  EXPECT_EQ(stream.residual_entries(0), 2u);
  EXPECT_EQ(stream.residual_entries(1), 2u);
  EXPECT_EQ(stream.residual_entries(-1), 0u);
  EXPECT_EQ(stream.residual_entries(2), 0u);
}

TEST(CorrectiveStream, AppendFrameResidualWritesTheHandEncodedBytes) {
  const SmallStream s;
  std::vector<uint8_t> residual;
  EXPECT_EQ(append_frame_residual(s.q0, residual), 2u);
  EXPECT_EQ(residual, s.frame0);
  residual.clear();
  EXPECT_EQ(append_frame_residual(s.q1, residual), 2u);
  EXPECT_EQ(residual, s.frame1);
  // An all-zero residual is the entry count 0 alone; appending keeps what was there.
  residual = {7};
  EXPECT_EQ(append_frame_residual(std::vector<int32_t>(9, 0), residual), 0u);
  EXPECT_EQ(residual, (std::vector<uint8_t>{7, 0}));
  // A gap of 200 vertices is a two-byte varint (200 = 0x48 | 0x80, 0x01); q = (2, 2, 2) is code 124.
  std::vector<int32_t> far(3 * 201, 0);
  far[3 * 200] = far[3 * 200 + 1] = far[3 * 200 + 2] = 2;
  residual.clear();
  EXPECT_EQ(append_frame_residual(far, residual), 1u);
  EXPECT_EQ(residual, (std::vector<uint8_t>{1, 0xC8, 0x01, 124}));
}

TEST(CorrectiveStream, DecodesKnownAnswers) {
  const SmallStream s;
  CorrectiveStream stream;
  std::string error;
  ASSERT_TRUE(parse(s.bytes(), stream, error)) << error;
  // A few components by hand: delta = mean + (c0 * s0) * b16 + (c1 * s1) * b8 + q * step.
  // Frame 0: c0 s0 = 1, c1 s1 = 0.5. Vertex 0 x: 1 + 100 + 0.5 * 1 + 0.25 * 1 = 101.75.
  // Vertex 2 x: 4 + 32767 + 0.5 * 5 + 0.25 * 3 = 32774.25. Vertex 1 y: 0 + 1 - 64 = -63 (no residual).
  // Frame 1: c0 s0 = -0.5, c1 s1 = 0.0625. Vertex 2 x: 4 - 16383.5 + 0.3125 - 75 = -16454.1875.
  // Vertex 1 z: 0.5 + 0.5 + 0 - 0.5 = 0.5.
  std::vector<float> out(9), base(9);
  ASSERT_TRUE(stream.decode_frame(0, out.data()));
  EXPECT_EQ(out[0], 101.75f);
  EXPECT_EQ(out[6], 32774.25f);
  EXPECT_EQ(out[4], -63.0f);
  ASSERT_TRUE(stream.decode_frame(1, out.data()));
  EXPECT_EQ(out[6], -16454.1875f);
  EXPECT_EQ(out[5], 0.5f);

  // Every component of both frames from the formula, in double (exact here).
  const std::vector<int32_t>* q[2] = {&s.q0, &s.q1};
  for (int f = 0; f < 2; ++f) {
    ASSERT_TRUE(stream.decode_frame(f, out.data()));
    ASSERT_TRUE(stream.decode_frame_base(f, base.data()));
    const double w0 = double(s.coefficients[2 * f]) * s.scale[0];
    const double w1 = double(s.coefficients[2 * f + 1]) * s.scale[1];
    for (int j = 0; j < 9; ++j) {
      const double expected_base = s.mean[j] + w0 * s.basis16[j] + w1 * s.basis8[j];
      EXPECT_EQ(base[j], float(expected_base)) << "frame " << f << " float " << j;
      EXPECT_EQ(out[j], float(expected_base + SmallStream::kStep * (*q[f])[j])) << "frame " << f << " float " << j;
    }
  }
}

// Random streams of exact dyadic values with rank not a multiple of 4 (int16 and int8 tails), and one of
// more than one decode chunk (8,256 floats): decode equals the formula exactly.
TEST(CorrectiveStream, DecodesRankTailsAndChunkBoundariesExactly) {
  struct Shape {
    uint32_t vertices, rank, int16_columns;
  };
  std::mt19937 rng(7);
  for (const Shape shape : {Shape{700, 7, 5}, Shape{343, 0, 0}, Shape{400, 13, 0}, Shape{350, 6, 6}, Shape{1, 3, 2},
                            Shape{2900, 5, 2}}) {
    const uint32_t frames = 3;
    const size_t floats = 3 * size_t(shape.vertices);
    const uint32_t columns8 = shape.rank - shape.int16_columns;
    const float unit = 1.0f / 1024;  // every value a multiple of 2^-10, sums stay well inside 24 bits
    std::vector<float> mean(floats), scale(shape.rank), coefficients(frames * shape.rank);
    std::vector<int16_t> basis16(shape.int16_columns * floats);
    std::vector<int8_t> basis8(columns8 * floats);
    for (float& m : mean) m = float(int(rng() % 8193) - 4096) * unit;
    for (float& k : scale) k = unit;
    for (int16_t& b : basis16) b = int16_t(int(rng() % 65536) - 32768);
    for (int8_t& b : basis8) b = int8_t(int(rng() % 256) - 128);
    for (float& c : coefficients) c = float(int(rng() % 17) - 8);
    std::vector<std::vector<int32_t>> q(frames, std::vector<int32_t>(floats, 0));
    std::vector<uint32_t> offsets{0};
    std::vector<uint8_t> residual;
    for (uint32_t f = 0; f < frames; ++f) {
      for (int32_t& v : q[f])
        if (f > 0 && rng() % 3 == 0) v = (rng() % 5 == 0) ? int32_t(rng() % 2001) - 1000 : int32_t(rng() % 5) - 2;
      append_frame_residual(q[f], residual);
      offsets.push_back(uint32_t(residual.size()));
    }
    const std::string bytes = build_corrective_stream(frames, shape.vertices, shape.int16_columns, unit, mean, scale,
                                                      basis16, basis8, coefficients, offsets, residual);
    CorrectiveStream stream;
    std::string error;
    ASSERT_TRUE(parse(bytes, stream, error)) << error;
    EXPECT_EQ(stream.residual_entries(0), 0u);
    std::vector<float> out(floats);
    for (uint32_t f = 0; f < frames; ++f) {
      ASSERT_TRUE(stream.decode_frame(int(f), out.data()));
      size_t wrong = 0;
      for (size_t j = 0; j < floats; ++j) {
        double expected = mean[j] + double(unit) * q[f][j];
        for (uint32_t k = 0; k < shape.rank; ++k) {
          const double basis = k < shape.int16_columns ? basis16[k * floats + j] : basis8[(k - shape.int16_columns) * floats + j];
          expected += double(coefficients[f * shape.rank + k]) * unit * basis;
        }
        if (out[j] != float(expected)) ++wrong;
      }
      EXPECT_EQ(wrong, 0u) << "C " << shape.vertices << " rank " << shape.rank << " frame " << f;
    }
  }
}

TEST(CorrectiveStream, DecodeOutOfRangeReturnsFalseAndWritesNothing) {
  CorrectiveStream stream;
  std::string error;
  std::vector<float> out(9, -7.0f);
  EXPECT_FALSE(stream.decode_frame(0, out.data()));  // an empty stream has no frames
  ASSERT_TRUE(parse(SmallStream().bytes(), stream, error)) << error;
  for (int frame : {-1, 2, 3, std::numeric_limits<int>::max(), std::numeric_limits<int>::min()}) {
    EXPECT_FALSE(stream.decode_frame(frame, out.data())) << frame;
    EXPECT_FALSE(stream.decode_frame_base(frame, out.data())) << frame;
  }
  EXPECT_EQ(out, std::vector<float>(9, -7.0f));
}

TEST(CorrectiveStream, FailedParseLeavesTheStreamEmpty) {
  CorrectiveStream stream;
  std::string error;
  const std::string good = SmallStream().bytes();
  ASSERT_TRUE(parse(good, stream, error)) << error;
  ASSERT_FALSE(parse(good.substr(0, good.size() - 1), stream, error));
  EXPECT_TRUE(stream.empty());
  EXPECT_EQ(stream.frame_count(), 0);
  EXPECT_EQ(stream.vertex_count(), 0);
  EXPECT_EQ(stream.residual_bytes(), 0u);
  std::vector<float> out(9);
  EXPECT_FALSE(stream.decode_frame(0, out.data()));
  // No error string wanted: still fails cleanly.
  EXPECT_FALSE(stream.parse(reinterpret_cast<const uint8_t*>(good.data()), 10, nullptr));
  EXPECT_FALSE(stream.parse(nullptr, 0, &error));
  EXPECT_NE(error.find("header"), std::string::npos) << error;
}

TEST(CorrectiveStream, RejectsEachMalformedHeaderField) {
  const std::string good = SmallStream().bytes();
  ASSERT_EQ(parse_error(good), "");
  struct Case {
    size_t at;
    uint32_t value;
    const char* names;
  };
  const Case cases[] = {
      {0, 0x5843524Fu /* "ORCX" */, "magic"},
      {4, 2, "version: 2"},
      {4, 0, "version: 0"},
      {8, 0, "frame_count: 0"},
      {8, (1u << 24) + 1, "frame_count: 16777217"},
      {12, 0, "vertex_count: 0"},
      {12, (1u << 24) + 1, "vertex_count: 16777217"},
      {16, 1025, "rank: 1025"},
      {20, 3, "int16_columns: 3 > rank 2"},
      {28, 18, "truncated"},      // residual_bytes one more than the data holds
      {8, 3, "truncated"},        // a third frame's coefficients and offset are missing
      {12, 0x00FFFFFF, "truncated"},
  };
  for (const Case& c : cases) {
    std::string bad = good;
    put_u32(bad, c.at, c.value);
    const std::string error = parse_error(bad);
    EXPECT_NE(error.find(c.names), std::string::npos) << "want '" << c.names << "' in: " << error;
  }
  // residual_bytes 16 with 17 present: trailing bytes, not truncation.
  std::string bad = good;
  put_u32(bad, 28, 16);
  EXPECT_NE(parse_error(bad).find("trailing bytes: 1"), std::string::npos) << parse_error(bad);
}

TEST(CorrectiveStream, RejectsNonFiniteFloatsByName) {
  const std::string good = SmallStream().bytes();
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  struct Case {
    size_t at;
    float value;
    const char* names;
  };
  const Case cases[] = {
      {24, nan, "grid_step_m: nan"},
      {24, inf, "grid_step_m: inf"},
      {24, 0.0f, "grid_step_m: 0"},
      {24, -0.25f, "grid_step_m: -0.25"},
      {SmallStream::kMean + 4 * 4, nan, "mean[4]"},
      {SmallStream::kMean + 4 * 8, -inf, "mean[8]"},
      {SmallStream::kScale + 4 * 1, inf, "column_scale[1]"},
      {SmallStream::kCoefficients + 4 * 2, nan, "coefficients[1][0]"},
      {SmallStream::kCoefficients + 4 * 1, -inf, "coefficients[0][1]"},
  };
  for (const Case& c : cases) {
    std::string bad = good;
    put_f32(bad, c.at, c.value);
    const std::string error = parse_error(bad);
    EXPECT_NE(error.find(c.names), std::string::npos) << "want '" << c.names << "' in: " << error;
  }
}

TEST(CorrectiveStream, RejectsDeltasBeyondFloatRange) {
  // Finite parts whose product overflows float32 (1e30 x 1e30): parse refuses the frame instead of letting
  // decode produce inf.
  SmallStream s;
  s.coefficients[2] = 1e30f;
  s.scale[0] = 1e30f;
  const std::string error = parse_error(s.bytes());
  EXPECT_NE(error.find("frame 0: its deltas could reach"), std::string::npos) << error;
  std::string bad = SmallStream().bytes();
  put_f32(bad, 24, 1e30f);  // frame 1's q = -300 at a grid step of 1e30 m
  EXPECT_NE(parse_error(bad).find("could reach"), std::string::npos) << parse_error(bad);
}

TEST(CorrectiveStream, RejectsBadResidualOffsets) {
  const std::string good = SmallStream().bytes();
  const size_t offsets = SmallStream::kOffsets;
  std::string bad = good;
  put_u32(bad, offsets, 1);
  EXPECT_NE(parse_error(bad).find("residual_offsets[0]: 1, expected 0"), std::string::npos) << parse_error(bad);
  bad = good;
  put_u32(bad, offsets + 4, 18);  // offsets 0, 18, 17: decreasing
  EXPECT_NE(parse_error(bad).find("residual_offsets[2]: 17 < residual_offsets[1] 18"), std::string::npos)
      << parse_error(bad);
  bad = good;
  put_u32(bad, offsets + 8, 16);  // offsets end before residual_bytes 17
  EXPECT_NE(parse_error(bad).find("residual_offsets[2]: 16, expected residual_bytes 17"), std::string::npos)
      << parse_error(bad);
  bad = good;
  put_u32(bad, offsets + 4, 9);  // frame 0 takes a byte of frame 1: frame 1's span is no longer valid
  EXPECT_NE(parse_error(bad).find("frame 0 residual"), std::string::npos) << parse_error(bad);
}

TEST(CorrectiveStream, RejectsBadResidualEntriesNamingFrameAndEntry) {
  struct Case {
    std::vector<uint8_t> frame1;
    const char* names;
  };
  const Case cases[] = {
      // Vertex 3 is not below vertex_count 3.
      {{1, 3, 62}, "frame 1 residual entry 0: vertex 3 >= vertex_count 3"},
      {{2, 0, 62, 2, 62}, "frame 1 residual entry 1: vertex 3 >= vertex_count 3"},
      // A gap of 2^32 - 1 after vertex 1 would wrap back to vertex 1 in 32-bit arithmetic (a non-increasing
      // vertex); parse computes it exactly and rejects it.
      {{2, 1, 62, 0xFF, 0xFF, 0xFF, 0xFF, 0x0F, 62}, "frame 1 residual entry 1: vertex 4294967297 >= vertex_count 3"},
      // Varints: six bytes, a value of 2^32, and a span that ends inside one.
      {{1, 0x80, 0x80, 0x80, 0x80, 0x80, 0x00, 62}, "frame 1 residual entry 0: gap: varint longer than 5 bytes"},
      {{1, 0x80, 0x80, 0x80, 0x80, 0x10, 62}, "frame 1 residual entry 0: gap: varint value >= 2^32"},
      {{0x81, 0x80, 0x80, 0x80, 0x80, 0x01}, "frame 1 residual entry count: varint longer than 5 bytes"},
      {{}, "frame 1 residual entry count: the span ends inside the varint"},
      {{1, 0x80}, "frame 1 residual entry 0: gap: the span ends inside the varint"},
      // Codes: missing, 125 .. 254, an escape cut short, |q| = 2^24.
      {{1, 0}, "frame 1 residual entry 0: code: the span ends before it"},
      {{1, 0, 125}, "frame 1 residual entry 0: code 125, expected 0 .. 124 or 255"},
      {{1, 0, 254}, "code 254"},
      {{1, 0, 255, 6, 0}, "frame 1 residual entry 0: escaped q2: the span ends inside the varint"},
      {{1, 0, 255, 0x80, 0x80, 0x80, 0x10, 0, 0}, "frame 1 residual entry 0: escaped q0: |q| >= 2^24"},  // zigzag 2^25
      {{1, 0, 255, 0, 0xFF, 0xFF, 0xFF, 0x0F, 0}, "escaped q1: |q| >= 2^24"},  // zigzag 2^25 - 1: q = -2^24
      // The span must be consumed exactly: a byte after the last entry, or fewer entries than declared.
      {{1, 0, 62, 9}, "frame 1 residual: 1 bytes left after its 1 entries"},
      {{3, 0, 62, 0, 62}, "frame 1 residual entry 2: gap: the span ends inside the varint"},
  };
  for (const Case& c : cases) {
    const std::string error = parse_error(with_frame1_residual(c.frame1));
    EXPECT_NE(error.find(c.names), std::string::npos) << "want '" << c.names << "' in: " << error;
  }
  // The largest escaped |q| (2^24 - 1, zigzag 2^25 - 2) and a code-0 entry still parse.
  EXPECT_EQ(parse_error(with_frame1_residual({2, 0, 255, 0xFE, 0xFF, 0xFF, 0x0F, 0, 0, 0, 0})), "");
}

TEST(CorrectiveStream, EveryTruncationAndTrailingByteFailsCleanly) {
  const std::string good = SmallStream().bytes();
  for (size_t n = 0; n < good.size(); ++n) {
    const std::string error = parse_error(good.substr(0, n));
    EXPECT_TRUE(error.find("truncated") != std::string::npos || error.find("header") != std::string::npos ||
                error.find("magic") != std::string::npos)
        << n << " bytes: " << error;
  }
  EXPECT_NE(parse_error(good + "x").find("trailing bytes: 1"), std::string::npos);
  EXPECT_NE(parse_error(good + std::string(1000, '\0')).find("trailing bytes: 1000"), std::string::npos);
}

TEST(CorrectiveStream, RandomByteEditsNeverCrash) {
  // Small stream and one with escapes over several decode chunks; every edit either fails parse with a
  // message or parses and decodes to finite values.
  std::vector<std::string> streams = {SmallStream().bytes()};
  {
    const uint32_t vertices = 400, frames = 2;
    std::mt19937 rng(3);
    std::vector<float> mean(3 * vertices, 0.001f), scale = {1e-6f, 2e-6f, 3e-6f, 4e-6f, 5e-6f};
    std::vector<int16_t> basis16(2 * 3 * vertices);
    std::vector<int8_t> basis8(3 * 3 * vertices);
    for (int16_t& b : basis16) b = int16_t(int(rng() % 2001) - 1000);
    for (int8_t& b : basis8) b = int8_t(int(rng() % 255) - 127);
    std::vector<float> coefficients(frames * 5, 0.5f);
    std::vector<uint32_t> offsets{0};
    std::vector<uint8_t> residual;
    for (uint32_t f = 0; f < frames; ++f) {
      std::vector<int32_t> q(3 * vertices, 0);
      for (int32_t& v : q)
        if (rng() % 4 == 0) v = int32_t(rng() % 41) - 20;
      append_frame_residual(q, residual);
      offsets.push_back(uint32_t(residual.size()));
    }
    streams.push_back(build_corrective_stream(frames, vertices, 2, 1e-4f, mean, scale, basis16, basis8, coefficients,
                                              offsets, residual));
  }
  int parsed = 0;
  for (size_t s = 0; s < streams.size(); ++s) {
    const int rejected = test::count_rejected_random_edits<std::runtime_error>(
        streams[s], 3000, unsigned(11 + s), [&](const std::string& bytes) {
          CorrectiveStream stream;
          std::string error;
          if (!parse(bytes, stream, error)) {
            if (error.empty() || !stream.empty()) throw std::logic_error("failed parse without message or not empty");
            throw std::runtime_error(error);
          }
          ++parsed;
          std::vector<float> out(3 * size_t(stream.vertex_count()));
          for (int f = 0; f < stream.frame_count(); ++f) {
            if (!stream.decode_frame(f, out.data())) throw std::logic_error("decode failed after parse");
            for (float v : out)
              if (!std::isfinite(v)) throw std::logic_error("decoded a non-finite delta");
          }
        });
    EXPECT_GT(rejected, 0);
    EXPECT_LE(rejected, 3000);
  }
  EXPECT_GT(parsed, 0);  // some edits (inside the basis, say) keep the stream valid
}

}  // namespace
}  // namespace oris
