// The exact corrective stream's decoder (layout: sdk/include/oris/corrective_stream.h) and its writer
// (corrective_stream_writer.h, the encoder's side).
#include "oris/corrective_stream.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <type_traits>

#include "corrective_stream_writer.h"
#include "simd_dispatch.h"

namespace oris {
namespace {

constexpr size_t kHeaderBytes = 32;
constexpr uint8_t kEscapeCode = 255;
constexpr uint8_t kPackedCodes = 125;     // codes 0 .. 124 pack q in [-2, 2]^3
constexpr int64_t kMaxEscapedQ = 1 << 24;  // |q| of an escaped entry is below this
// A frame whose deltas could exceed this (metres) is rejected, so decoding never overflows float32.
constexpr double kMaxDeltaBoundM = 1e30;
// Output floats decoded at a time: 2,752 whole vertices (32 KiB, in L1 or L2) while every column and the
// chunk's residual entries pass over them. Each column is read in runs of this many codes, long enough
// for the hardware prefetcher (shorter runs are slower: docs/benchmarks.md, "The runtime").
constexpr size_t kDecodeChunkFloats = 8256;

// ---------------------------------------------------------------------------------------------------
// Little-endian reads.

uint32_t load_u32(const uint8_t* p) {
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}

// std::bit_cast without C++20 (the runtime is C++17).
template <class To, class From>
To bits_as(From from) {
  static_assert(sizeof(To) == sizeof(From));
  To to;
  std::memcpy(&to, &from, sizeof(To));
  return to;
}

// True on a little-endian host (folded to a constant by the compiler).
bool host_is_little_endian() {
  const uint16_t one = 1;
  uint8_t first;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

float load_f32(const uint8_t* p) { return bits_as<float>(load_u32(p)); }

// Copies `count` little-endian values of T from `src` into `dst`.
template <class T>
void load_array(const uint8_t* src, size_t count, T* dst) {
  if (host_is_little_endian() || sizeof(T) == 1) {
    if (count > 0) std::memcpy(dst, src, count * sizeof(T));
  } else {
    using U = std::make_unsigned_t<std::conditional_t<std::is_floating_point_v<T>, int32_t, T>>;
    for (size_t i = 0; i < count; ++i) {
      U v = 0;
      for (size_t b = 0; b < sizeof(T); ++b) v = U(v | U(U(src[i * sizeof(T) + b]) << (8 * b)));
      dst[i] = bits_as<T>(v);
    }
  }
}

template <class T>
void store_le(std::string& out, T value) {
  using U = std::make_unsigned_t<std::conditional_t<std::is_floating_point_v<T>, int32_t, T>>;
  const U v = bits_as<U>(value);
  for (size_t b = 0; b < sizeof(T); ++b) out.push_back(char(uint8_t(v >> (8 * b))));
}

template <class T>
void store_array(std::string& out, const std::vector<T>& values) {
  if (host_is_little_endian() || sizeof(T) == 1) {
    if (!values.empty()) out.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
  } else {
    for (const T& v : values) store_le(out, v);
  }
}

// ---------------------------------------------------------------------------------------------------
// Residual entries: one bounds-checked walk shared by parse (validation) and decode (defensive).

enum class VarintStatus { kOk, kTruncated, kTooLong, kTooLarge };

// LEB128, at most 5 bytes, value < 2^32. Advances p only on success.
inline VarintStatus read_varint(const uint8_t*& p, const uint8_t* end, uint32_t& value) {
  if (p != end && *p < 0x80) {  // the common one-byte case
    value = *p++;
    return VarintStatus::kOk;
  }
  uint64_t v = 0;
  const uint8_t* q = p;
  for (int i = 0; i < 5; ++i) {
    if (q == end) return VarintStatus::kTruncated;
    const uint8_t byte = *q++;
    v |= uint64_t(byte & 0x7F) << (7 * i);
    if (!(byte & 0x80)) {
      if (v > std::numeric_limits<uint32_t>::max()) return VarintStatus::kTooLarge;
      value = uint32_t(v);
      p = q;
      return VarintStatus::kOk;
    }
  }
  return VarintStatus::kTooLong;
}

int64_t unzigzag(uint32_t z) { return (z & 1) ? -int64_t(z >> 1) - 1 : int64_t(z >> 1); }

uint32_t zigzag(int32_t q) { return (uint32_t(q) << 1) ^ uint32_t(q >> 31); }

void append_varint(std::vector<uint8_t>& out, uint32_t v) {
  while (v >= 0x80) {
    out.push_back(uint8_t(v | 0x80));
    v >>= 7;
  }
  out.push_back(uint8_t(v));
}

struct ResidualWalk {
  enum class Problem {
    kNone,
    kCountVarint,   // the entry count
    kGapVarint,     // an entry's gap
    kCodeMissing,   // the span ends before an entry's code
    kBadCode,       // a code in 125 .. 254
    kEscapeVarint,  // one of an escape's three values
    kEscapeRange,   // |q| >= 2^24
    kVertexRange,   // vertex >= C
    kLeftover,      // bytes after the last entry
  };
  Problem problem = Problem::kNone;
  VarintStatus varint = VarintStatus::kOk;
  uint32_t entries = 0;    // the entry count the span declares
  uint32_t entry = 0;      // the entry with the problem
  uint64_t value = 0;      // the offending vertex, code, q or leftover byte count
};

// Reads one frame's residual span [p, end) for vertex_count C entry by entry, checking every byte it reads
// against the span: start() reads the entry count, next() one entry (vertex < C guaranteed), finish() that
// the span was consumed exactly. The first problem is recorded in walk() and every later call fails.
class ResidualReader {
 public:
  ResidualReader(const uint8_t* begin, const uint8_t* end, uint32_t vertex_count)
      : p_(begin), end_(end), vertex_count_(vertex_count) {}

  bool start() {
    if ((walk_.varint = read_varint(p_, end_, walk_.entries)) != VarintStatus::kOk)
      return fail(ResidualWalk::Problem::kCountVarint, 0);
    return true;
  }
  bool done() const { return read_ == walk_.entries; }

  bool next(uint32_t& vertex, int32_t q[3]) {
    if (walk_.problem != ResidualWalk::Problem::kNone || done()) return false;
    walk_.entry = read_;
    uint32_t gap = 0;
    if ((walk_.varint = read_varint(p_, end_, gap)) != VarintStatus::kOk)
      return fail(ResidualWalk::Problem::kGapVarint, 0);
    const uint64_t v = next_vertex_ + gap;
    if (v >= vertex_count_) return fail(ResidualWalk::Problem::kVertexRange, v);
    if (p_ == end_) return fail(ResidualWalk::Problem::kCodeMissing, 0);
    const uint8_t code = *p_++;
    if (code < kPackedCodes) {
      q[0] = code / 25 - 2;
      q[1] = code / 5 % 5 - 2;
      q[2] = code % 5 - 2;
    } else if (code == kEscapeCode) {
      for (int c = 0; c < 3; ++c) {
        uint32_t z = 0;
        if ((walk_.varint = read_varint(p_, end_, z)) != VarintStatus::kOk)
          return fail(ResidualWalk::Problem::kEscapeVarint, uint64_t(c));
        const int64_t value = unzigzag(z);
        if (value <= -kMaxEscapedQ || value >= kMaxEscapedQ) return fail(ResidualWalk::Problem::kEscapeRange, uint64_t(c));
        q[c] = int32_t(value);
      }
    } else {
      return fail(ResidualWalk::Problem::kBadCode, code);
    }
    vertex = uint32_t(v);
    next_vertex_ = v + 1;
    ++read_;
    return true;
  }

  bool finish() {
    if (walk_.problem != ResidualWalk::Problem::kNone) return false;
    if (p_ != end_) return fail(ResidualWalk::Problem::kLeftover, uint64_t(end_ - p_));
    return true;
  }

  const ResidualWalk& walk() const { return walk_; }

 private:
  bool fail(ResidualWalk::Problem problem, uint64_t value) {
    walk_.problem = problem;
    walk_.value = value;
    return false;
  }

  const uint8_t* p_;
  const uint8_t* end_;
  uint32_t vertex_count_;
  uint32_t read_ = 0;        // entries read
  uint64_t next_vertex_ = 0;  // previous vertex + 1 (0 before the first)
  ResidualWalk walk_;
};

const char* varint_problem(VarintStatus status) {
  switch (status) {
    case VarintStatus::kTruncated: return "the span ends inside the varint";
    case VarintStatus::kTooLong: return "varint longer than 5 bytes";
    case VarintStatus::kTooLarge: return "varint value >= 2^32";
    case VarintStatus::kOk: break;
  }
  return "varint";
}

std::string describe(const ResidualWalk& walk, uint32_t frame, uint32_t vertex_count, uint64_t span_bytes) {
  const std::string where = "frame " + std::to_string(frame) + " residual";
  const std::string entry = where + " entry " + std::to_string(walk.entry) + ": ";
  using P = ResidualWalk::Problem;
  switch (walk.problem) {
    case P::kCountVarint:
      return where + " entry count: " + varint_problem(walk.varint) + " (span of " + std::to_string(span_bytes) +
             " bytes)";
    case P::kGapVarint: return entry + "gap: " + varint_problem(walk.varint);
    case P::kCodeMissing: return entry + "code: the span ends before it";
    case P::kBadCode: return entry + "code " + std::to_string(walk.value) + ", expected 0 .. 124 or 255";
    case P::kEscapeVarint:
      return entry + "escaped q" + std::to_string(walk.value) + ": " + varint_problem(walk.varint);
    case P::kEscapeRange: return entry + "escaped q" + std::to_string(walk.value) + ": |q| >= 2^24";
    case P::kVertexRange:
      return entry + "vertex " + std::to_string(walk.value) + " >= vertex_count " + std::to_string(vertex_count) +
             " (vertices must increase strictly and stay below vertex_count)";
    case P::kLeftover:
      return where + ": " + std::to_string(walk.value) + " bytes left after its " + std::to_string(walk.entries) +
             " entries, expected the span consumed exactly";
    case P::kNone: break;
  }
  return where;
}

std::string number_text(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", v);
  return buffer;
}

std::string float_text(float v) { return number_text(double(v)); }

// A valid stream has at least one byte per frame; this stands in for an empty residual's data().
constexpr uint8_t kNoResidual = 0;

// out[j0 .. j1) += sum over the four columns of w[c] * column_c[j] (columns `floats` apart).
template <class T>
ORIS_ALWAYS_INLINE void add_four_columns(const T* column0, size_t floats, size_t j0, size_t j1, const float* w, float* out) {
  const T* b0 = column0;
  const T* b1 = b0 + floats;
  const T* b2 = b1 + floats;
  const T* b3 = b2 + floats;
  const float w0 = w[0], w1 = w[1], w2 = w[2], w3 = w[3];
  for (size_t j = j0; j < j1; ++j)
    out[j] += w0 * float(b0[j]) + w1 * float(b1[j]) + w2 * float(b2[j]) + w3 * float(b3[j]);
}

template <class T>
ORIS_ALWAYS_INLINE void add_one_column(const T* column, size_t j0, size_t j1, float w, float* out) {
  for (size_t j = j0; j < j1; ++j) out[j] += w * float(column[j]);
}

// out[j0 .. j1) += the `count` columns of `basis` (column-major, `floats` per column) times w[0 .. count).
template <class T>
ORIS_ALWAYS_INLINE void add_columns(const T* basis, size_t count, size_t floats, size_t j0, size_t j1, const float* w,
                        float* out) {
  size_t k = 0;
  for (; k + 4 <= count; k += 4) add_four_columns(basis + k * floats, floats, j0, j1, w + k, out);
  for (; k < count; ++k) add_one_column(basis + k * floats, j0, j1, w[k], out);
}

// w[k] = coefficients[k] * column_scale[k]: metres per basis unit of column k in one frame.
inline void column_weights(const float* coefficients, const float* column_scale, size_t rank, float* w) {
  for (size_t k = 0; k < rank; ++k) w[k] = coefficients[k] * column_scale[k];
}

// out[j0 .. j1) = mean + the int16 columns then the int8 columns (column-major, `floats` per column) x w.
ORIS_ALWAYS_INLINE void base_chunk_body(const float* mean, const int16_t* basis16, size_t columns16,
                                        const int8_t* basis8, size_t columns8, size_t floats, const float* w,
                                        size_t j0, size_t j1, float* out) {
  std::memcpy(out + j0, mean + j0, (j1 - j0) * sizeof(float));
  add_columns(basis16, columns16, floats, j0, j1, w, out);
  add_columns(basis8, columns8, floats, j0, j1, w + columns16, out);
}

// The same loop compiled three times (simd_dispatch.h): for AVX-512, for AVX2 + FMA and for the
// baseline target; base_chunk picks one by the CPU.
ORIS_TARGET_AVX2_FMA ORIS_NOINLINE void base_chunk_avx2(
    const float* mean, const int16_t* basis16, size_t columns16, const int8_t* basis8, size_t columns8,
    size_t floats, const float* w, size_t j0, size_t j1, float* out) {
  base_chunk_body(mean, basis16, columns16, basis8, columns8, floats, w, j0, j1, out);
}

ORIS_TARGET_AVX512 ORIS_NOINLINE void base_chunk_avx512(
    const float* mean, const int16_t* basis16, size_t columns16, const int8_t* basis8, size_t columns8,
    size_t floats, const float* w, size_t j0, size_t j1, float* out) {
  base_chunk_body(mean, basis16, columns16, basis8, columns8, floats, w, j0, j1, out);
}

ORIS_NOINLINE void base_chunk_baseline(const float* mean, const int16_t* basis16, size_t columns16,
                                       const int8_t* basis8, size_t columns8, size_t floats, const float* w,
                                       size_t j0, size_t j1, float* out) {
  base_chunk_body(mean, basis16, columns16, basis8, columns8, floats, w, j0, j1, out);
}

inline void base_chunk(const float* mean, const int16_t* basis16, size_t columns16, const int8_t* basis8,
                       size_t columns8, size_t floats, const float* w, size_t j0, size_t j1, float* out) {
  if (runtime::detail::cpu_has_avx512())
    base_chunk_avx512(mean, basis16, columns16, basis8, columns8, floats, w, j0, j1, out);
  else if (runtime::detail::cpu_has_avx2_fma())
    base_chunk_avx2(mean, basis16, columns16, basis8, columns8, floats, w, j0, j1, out);
  else
    base_chunk_baseline(mean, basis16, columns16, basis8, columns8, floats, w, j0, j1, out);
}

// The header's fields (formats.md, "The corrective stream").
struct StreamHeader {
  uint32_t frames = 0, vertices = 0, rank = 0, int16_columns = 0, residual_bytes = 0;
  float grid_step = 0;
};

// Byte sizes of the sections after the header, in 64 bits: every count is bounded above (2^24 frames and
// vertices, 1024 columns), so no product comes near 2^64.
struct StreamSections {
  uint64_t floats = 0;  // 3C
  uint64_t mean = 0, scale = 0, basis16 = 0, basis8 = 0, coefficients = 0, offsets = 0, total = 0;
};

StreamSections sections_of(const StreamHeader& h) {
  StreamSections s;
  s.floats = 3 * uint64_t(h.vertices);
  s.mean = 4 * s.floats;
  s.scale = 4 * uint64_t(h.rank);
  s.basis16 = 2 * uint64_t(h.int16_columns) * s.floats;
  s.basis8 = uint64_t(h.rank - h.int16_columns) * s.floats;
  s.coefficients = 4 * uint64_t(h.frames) * h.rank;
  s.offsets = 4 * (uint64_t(h.frames) + 1);
  s.total = kHeaderBytes + s.mean + s.scale + s.basis16 + s.basis8 + s.coefficients + s.offsets + uint64_t(h.residual_bytes);
  return s;
}

// Reads and checks the header, and that `size` is exactly what its counts need. "" or the problem.
std::string read_header(const uint8_t* data, size_t size, StreamHeader& h) {
  if (!data && size > 0) return "no data";
  if (size < kHeaderBytes)
    return "header: truncated, " + std::to_string(size) + " bytes, expected at least " + std::to_string(kHeaderBytes);
  if (std::memcmp(data, "ORCS", 4) != 0) return "magic: expected \"ORCS\"";
  const uint32_t version = load_u32(data + 4);
  h.frames = load_u32(data + 8);
  h.vertices = load_u32(data + 12);
  h.rank = load_u32(data + 16);
  h.int16_columns = load_u32(data + 20);
  h.grid_step = load_f32(data + 24);
  h.residual_bytes = load_u32(data + 28);
  using S = CorrectiveStream;
  if (version != S::kVersion) return "version: " + std::to_string(version) + ", expected " + std::to_string(S::kVersion);
  if (h.frames < 1 || h.frames > S::kMaxFrames)
    return "frame_count: " + std::to_string(h.frames) + ", expected 1 .. " + std::to_string(S::kMaxFrames);
  if (h.vertices < 1 || h.vertices > S::kMaxVertices)
    return "vertex_count: " + std::to_string(h.vertices) + ", expected 1 .. " + std::to_string(S::kMaxVertices);
  if (h.rank > S::kMaxRank) return "rank: " + std::to_string(h.rank) + ", expected 0 .. " + std::to_string(S::kMaxRank);
  if (h.int16_columns > h.rank)
    return "int16_columns: " + std::to_string(h.int16_columns) + " > rank " + std::to_string(h.rank);
  if (!std::isfinite(h.grid_step) || !(h.grid_step > 0))
    return "grid_step_m: " + float_text(h.grid_step) + ", expected finite and > 0";
  const uint64_t expected = sections_of(h).total;
  if (uint64_t(size) < expected)
    return "truncated: " + std::to_string(size) + " bytes, the header's counts need " + std::to_string(expected);
  if (uint64_t(size) > expected)
    return "trailing bytes: " + std::to_string(uint64_t(size) - expected) + " after the residual section (" +
           std::to_string(expected) + " bytes expected)";
  return "";
}

// "" when every value is finite, else "name[i]: value, expected finite" for the first that is not.
std::string check_finite(const std::vector<float>& values, const char* name) {
  for (size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i]))
      return std::string(name) + "[" + std::to_string(i) + "]: " + float_text(values[i]) + ", expected finite";
  return "";
}

// The F x R coefficients, named by frame and column.
std::string check_coefficients(const std::vector<float>& coefficients, uint32_t rank) {
  for (size_t i = 0; i < coefficients.size(); ++i)
    if (!std::isfinite(coefficients[i]))
      return "coefficients[" + std::to_string(i / rank) + "][" + std::to_string(i % rank) + "]: " +
             float_text(coefficients[i]) + ", expected finite";
  return "";
}

// F + 1 offsets into the residual section: from 0, non-decreasing, ending at residual_bytes.
std::string check_offsets(const std::vector<uint32_t>& offsets, uint32_t frames, uint32_t residual_bytes) {
  if (offsets[0] != 0) return "residual_offsets[0]: " + std::to_string(offsets[0]) + ", expected 0";
  for (size_t f = 1; f < offsets.size(); ++f)
    if (offsets[f] < offsets[f - 1])
      return "residual_offsets[" + std::to_string(f) + "]: " + std::to_string(offsets[f]) + " < residual_offsets[" +
             std::to_string(f - 1) + "] " + std::to_string(offsets[f - 1]) + ", expected non-decreasing";
  if (offsets[frames] != residual_bytes)
    return "residual_offsets[" + std::to_string(frames) + "]: " + std::to_string(offsets[frames]) +
           ", expected residual_bytes " + std::to_string(residual_bytes);
  return "";
}

// Walks every frame's residual entries (counting them into `entries`) and bounds |delta| (mean + basis
// part + residual) in double: a frame that could leave float32's range is rejected, so decode_frame's
// outputs are always finite.
std::string check_frames(const StreamHeader& h, const std::vector<float>& mean, const std::vector<float>& column_scale,
                         const std::vector<float>& coefficients, const std::vector<uint32_t>& offsets,
                         const std::vector<uint8_t>& residual_bytes, std::vector<uint32_t>& entries) {
  double max_abs_mean = 0;
  for (float m : mean) max_abs_mean = std::max(max_abs_mean, double(std::fabs(m)));
  entries.resize(h.frames);
  const uint8_t* residual = residual_bytes.empty() ? &kNoResidual : residual_bytes.data();
  for (uint32_t f = 0; f < h.frames; ++f) {
    const uint8_t* begin = residual + offsets[f];
    const uint8_t* end = residual + offsets[f + 1];
    ResidualReader reader(begin, end, h.vertices);
    int64_t max_abs_q = 0;
    uint32_t vertex = 0;
    int32_t q[3];
    if (reader.start())
      while (!reader.done() && reader.next(vertex, q))
        for (int32_t v : q) max_abs_q = std::max<int64_t>(max_abs_q, v < 0 ? -int64_t(v) : int64_t(v));
    if (!reader.finish()) return describe(reader.walk(), f, h.vertices, uint64_t(end - begin));
    entries[f] = reader.walk().entries;
    double bound = max_abs_mean + double(max_abs_q) * double(h.grid_step);
    const float* c = coefficients.data() + size_t(f) * h.rank;
    for (uint32_t k = 0; k < h.rank; ++k)
      bound += std::fabs(double(c[k]) * double(column_scale[k])) * (k < h.int16_columns ? 32768.0 : 128.0);
    if (!(bound <= kMaxDeltaBoundM))
      return "frame " + std::to_string(f) + ": its deltas could reach " + number_text(bound) +
             " m (mean, coefficients x column_scale x basis, residual), expected at most 1e30";
  }
  return "";
}

// Copies `count` values from p into `values` and moves p past them.
template <typename T>
void take_section(const uint8_t*& p, uint64_t count, std::vector<T>& values) {
  values.resize(size_t(count));
  load_array(p, values.size(), values.data());
  p += values.size() * sizeof(T);
}

}  // namespace

// ---------------------------------------------------------------------------------------------------

bool CorrectiveStream::parse(const uint8_t* data, size_t size, std::string* error) {
  *this = CorrectiveStream();
  auto fail = [&](const std::string& message) {
    *this = CorrectiveStream();
    if (error) *error = "corrective stream: " + message;
    return false;
  };
  StreamHeader h;
  std::string problem = read_header(data, size, h);
  if (!problem.empty()) return fail(problem);
  // Every section fits in `size` now, so these allocations are bounded by the input.
  const StreamSections s = sections_of(h);
  const uint8_t* p = data + kHeaderBytes;
  take_section(p, s.floats, mean_);
  if (!(problem = check_finite(mean_, "mean")).empty()) return fail(problem);
  take_section(p, h.rank, column_scale_);
  if (!(problem = check_finite(column_scale_, "column_scale")).empty()) return fail(problem);
  take_section(p, uint64_t(h.int16_columns) * s.floats, basis16_);
  take_section(p, s.basis8, basis8_);
  take_section(p, uint64_t(h.frames) * h.rank, coefficients_);
  if (!(problem = check_coefficients(coefficients_, h.rank)).empty()) return fail(problem);
  take_section(p, uint64_t(h.frames) + 1, offsets_);
  if (!(problem = check_offsets(offsets_, h.frames, h.residual_bytes)).empty()) return fail(problem);
  take_section(p, h.residual_bytes, residual_);
  problem = check_frames(h, mean_, column_scale_, coefficients_, offsets_, residual_, entries_);
  if (!problem.empty()) return fail(problem);
  frame_count_ = h.frames;
  vertex_count_ = h.vertices;
  rank_ = h.rank;
  int16_columns_ = h.int16_columns;
  grid_step_ = h.grid_step;
  return true;
}

uint32_t CorrectiveStream::residual_entries(int frame) const {
  if (frame < 0 || uint32_t(frame) >= frame_count_) return 0;
  return entries_[size_t(frame)];
}

bool CorrectiveStream::decode_frame_base(int frame, float* out) const {
  if (frame < 0 || uint32_t(frame) >= frame_count_ || !out) return false;
  float w[kMaxRank];
  column_weights(coefficients_.data() + size_t(frame) * rank_, column_scale_.data(), rank_, w);
  const size_t floats = mean_.size();
  for (size_t j0 = 0; j0 < floats; j0 += kDecodeChunkFloats)
    base_chunk(mean_.data(), basis16_.data(), int16_columns_, basis8_.data(), rank_ - int16_columns_, floats, w, j0,
               std::min(floats, j0 + kDecodeChunkFloats), out);
  return true;
}

bool CorrectiveStream::decode_frame(int frame, float* out) const {
  if (frame < 0 || uint32_t(frame) >= frame_count_ || !out) return false;
  float w[kMaxRank];
  column_weights(coefficients_.data() + size_t(frame) * rank_, column_scale_.data(), rank_, w);
  const size_t floats = mean_.size();
  // The residual is read again with every bound checked (parse validated it; a bad entry stops decoding
  // before it touches out). Entries are in vertex order, so each chunk takes its own while it is in L1.
  const uint8_t* residual = residual_.empty() ? &kNoResidual : residual_.data();
  ResidualReader reader(residual + offsets_[size_t(frame)], residual + offsets_[size_t(frame) + 1], vertex_count_);
  if (!reader.start()) return false;
  const float step = grid_step_;
  bool pending = false;  // vertex and q hold an entry read but not yet added (it belongs to a later chunk)
  uint32_t vertex = 0;
  int32_t q[3] = {0, 0, 0};
  for (size_t j0 = 0; j0 < floats; j0 += kDecodeChunkFloats) {
    const size_t j1 = std::min(floats, j0 + kDecodeChunkFloats);
    base_chunk(mean_.data(), basis16_.data(), int16_columns_, basis8_.data(), rank_ - int16_columns_, floats, w, j0, j1,
               out);
    const size_t chunk_vertex_end = j1 / 3;  // chunks hold whole vertices
    for (;;) {
      if (!pending) {
        if (reader.done()) break;
        if (!reader.next(vertex, q)) return false;
        pending = true;
      }
      if (vertex >= chunk_vertex_end) break;
      float* o = out + 3 * size_t(vertex);
      o[0] += step * float(q[0]);
      o[1] += step * float(q[1]);
      o[2] += step * float(q[2]);
      pending = false;
    }
  }
  return !pending && reader.finish();
}

// ---------------------------------------------------------------------------------------------------

std::string build_corrective_stream(uint32_t frame_count, uint32_t vertex_count, uint32_t int16_columns,
                                    float grid_step_m, const std::vector<float>& mean,
                                    const std::vector<float>& column_scale, const std::vector<int16_t>& basis16,
                                    const std::vector<int8_t>& basis8, const std::vector<float>& coefficients,
                                    const std::vector<uint32_t>& residual_offsets,
                                    const std::vector<uint8_t>& residual) {
  std::string out;
  out.reserve(kHeaderBytes + 4 * (mean.size() + column_scale.size() + coefficients.size() + residual_offsets.size()) +
              2 * basis16.size() + basis8.size() + residual.size());
  out.append("ORCS", 4);
  store_le(out, CorrectiveStream::kVersion);
  store_le(out, frame_count);
  store_le(out, vertex_count);
  store_le(out, uint32_t(column_scale.size()));
  store_le(out, int16_columns);
  store_le(out, grid_step_m);
  store_le(out, uint32_t(residual.size()));
  store_array(out, mean);
  store_array(out, column_scale);
  store_array(out, basis16);
  store_array(out, basis8);
  store_array(out, coefficients);
  store_array(out, residual_offsets);
  store_array(out, residual);
  return out;
}

uint32_t append_frame_residual(const std::vector<int32_t>& q, std::vector<uint8_t>& residual) {
  const size_t vertices = q.size() / 3;
  uint32_t count = 0;
  for (size_t i = 0; i < vertices; ++i)
    if (q[3 * i] != 0 || q[3 * i + 1] != 0 || q[3 * i + 2] != 0) ++count;
  append_varint(residual, count);
  size_t next_vertex = 0;
  for (size_t i = 0; i < vertices; ++i) {
    const int32_t* v = q.data() + 3 * i;
    if (v[0] == 0 && v[1] == 0 && v[2] == 0) continue;
    append_varint(residual, uint32_t(i - next_vertex));
    if (v[0] >= -2 && v[0] <= 2 && v[1] >= -2 && v[1] <= 2 && v[2] >= -2 && v[2] <= 2) {
      residual.push_back(uint8_t((v[0] + 2) * 25 + (v[1] + 2) * 5 + (v[2] + 2)));
    } else {
      residual.push_back(kEscapeCode);
      for (int c = 0; c < 3; ++c) append_varint(residual, zigzag(v[c]));
    }
    next_vertex = i + 1;
  }
  return count;
}

}  // namespace oris
