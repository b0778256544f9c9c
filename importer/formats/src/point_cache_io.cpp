// PC2 vertex caches (spec/formats.md).
#include "oris/importer/formats/point_cache_io.h"

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "oris/importer/core/input_error.h"

namespace oris::importer {

namespace {

constexpr char kMagic[12] = {'P', 'O', 'I', 'N', 'T', 'C', 'A', 'C', 'H', 'E', '2', '\0'};
constexpr int kVersion = 1;
constexpr size_t kHeaderBytes = 32;

static_assert(std::endian::native == std::endian::little || std::endian::native == std::endian::big);

std::uint32_t load_u32_le(const char* p) {
  const auto* b = reinterpret_cast<const unsigned char*>(p);
  return std::uint32_t(b[0]) | (std::uint32_t(b[1]) << 8) | (std::uint32_t(b[2]) << 16) | (std::uint32_t(b[3]) << 24);
}
std::int32_t load_i32_le(const char* p) {
  return static_cast<std::int32_t>(load_u32_le(p));
}
float load_f32_le(const char* p) {
  return std::bit_cast<float>(load_u32_le(p));
}

void append_u32_le(std::string& out, std::uint32_t v) {
  const char b[4] = {char(v & 0xff), char((v >> 8) & 0xff), char((v >> 16) & 0xff), char((v >> 24) & 0xff)};
  out.append(b, 4);
}
void append_f32_le(std::string& out, float v) {
  append_u32_le(out, std::bit_cast<std::uint32_t>(v));
}

// Little-endian float32s from `bytes` into `out` (n floats).
void decode_floats(const char* bytes, size_t n, float* out) {
  if constexpr (std::endian::native == std::endian::little) {
    std::memcpy(out, bytes, n * sizeof(float));
  } else {
    for (size_t i = 0; i < n; ++i) out[i] = load_f32_le(bytes + 4 * i);
  }
}

// The header, checked; positions left empty.
PointCache decode_header(const char* header, std::uint64_t actual_bytes, const std::string& file) {
  if (actual_bytes < kHeaderBytes)
    throw InputError(file, "header",
                     "expected a 32-byte PC2 header, the file has only " + std::to_string(actual_bytes) + " bytes");
  if (std::memcmp(header, kMagic, sizeof kMagic) != 0)
    throw InputError(file, "header.magic", "expected \"POINTCACHE2\\0\" (not a PC2 file)");
  const std::int32_t version = load_i32_le(header + 12);
  if (version != kVersion)
    throw InputError(file, "header.version",
                     "expected version 1 (this oris reads version 1), got " + std::to_string(version));
  PointCache cache;
  cache.point_count = load_i32_le(header + 16);
  cache.start_frame = load_f32_le(header + 20);
  cache.sample_rate = load_f32_le(header + 24);
  cache.sample_count = load_i32_le(header + 28);
  if (cache.point_count <= 0)
    throw InputError(file, "header.point_count",
                     "expected a point count > 0, got " + std::to_string(cache.point_count));
  if (cache.sample_count <= 0)
    throw InputError(file, "header.sample_count",
                     "expected a sample count > 0, got " + std::to_string(cache.sample_count));
  if (!std::isfinite(cache.start_frame)) throw InputError(file, "header.start_frame", "expected a finite start frame");
  if (!std::isfinite(cache.sample_rate) || cache.sample_rate <= 0.0f)
    throw InputError(file, "header.sample_rate",
                     "expected frames between samples > 0, got " + message_number(cache.sample_rate));
  const std::uint64_t expected = point_cache_file_size(cache.point_count, cache.sample_count);
  if (expected == 0 || expected > static_cast<std::uint64_t>(PTRDIFF_MAX))
    throw InputError(file, "header.point_count x header.sample_count",
                     "expected a cache size that fits in memory, got " + std::to_string(cache.point_count) +
                         " points x " + std::to_string(cache.sample_count) + " samples");
  if (actual_bytes != expected)
    throw InputError(file, "size",
                     "expected " + std::to_string(expected) + " bytes for " + std::to_string(cache.sample_count) +
                         " samples of " + std::to_string(cache.point_count) + " points, got " +
                         std::to_string(actual_bytes) +
                         (actual_bytes < expected ? " bytes (truncated)" : " bytes (trailing data)"));
  return cache;
}

void check_finite(const PointCache& cache, const std::string& file) {
  const size_t n = cache.positions.size();
  const float* p = cache.positions.data();
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(p[i])) {
      const size_t point = i / 3, sample = point / static_cast<size_t>(cache.point_count);
      throw InputError(file,
                       "samples[" + std::to_string(sample) + "].points[" +
                           std::to_string(point % static_cast<size_t>(cache.point_count)) + "]",
                       "expected finite coordinates (x, y, z), got " + message_number(p[i]));
    }
  }
}

void check_for_writing(const PointCache& cache, const std::string& file) {
  if (cache.point_count <= 0) throw InputError(file, "point_count", "expected a point count > 0");
  if (cache.sample_count <= 0) throw InputError(file, "sample_count", "expected a sample count > 0");
  if (!std::isfinite(cache.start_frame)) throw InputError(file, "start_frame", "expected a finite start frame");
  if (!std::isfinite(cache.sample_rate) || cache.sample_rate <= 0.0f)
    throw InputError(file, "sample_rate", "expected frames between samples > 0");
  const std::uint64_t floats =
      static_cast<std::uint64_t>(cache.point_count) * static_cast<std::uint64_t>(cache.sample_count) * 3;
  if (cache.positions.size() != floats)
    throw InputError(file, "positions",
                     "expected sample_count x point_count x 3 = " + std::to_string(floats) + " floats, got " +
                         std::to_string(cache.positions.size()));
  check_finite(cache, file);
}

std::string encode_header(int point_count, float start_frame, float sample_rate, int sample_count) {
  std::string out(kMagic, sizeof kMagic);
  append_u32_le(out, static_cast<std::uint32_t>(kVersion));
  append_u32_le(out, static_cast<std::uint32_t>(point_count));
  append_f32_le(out, start_frame);
  append_f32_le(out, sample_rate);
  append_u32_le(out, static_cast<std::uint32_t>(sample_count));
  return out;
}

void append_floats(std::string& out, const float* values, size_t n) {
  if constexpr (std::endian::native == std::endian::little) {
    out.append(reinterpret_cast<const char*>(values), n * sizeof(float));
  } else {
    for (size_t i = 0; i < n; ++i) append_f32_le(out, values[i]);
  }
}

}  // namespace

std::uint64_t point_cache_file_size(int point_count, int sample_count) {
  if (point_count <= 0 || sample_count <= 0) return 0;
  std::uint64_t bytes = 0;
  if (__builtin_mul_overflow(static_cast<std::uint64_t>(point_count), static_cast<std::uint64_t>(sample_count),
                             &bytes) ||
      __builtin_mul_overflow(bytes, std::uint64_t{12}, &bytes) ||
      __builtin_add_overflow(bytes, std::uint64_t{kHeaderBytes}, &bytes))
    return 0;  // does not fit
  return bytes;
}

PointCache parse_point_cache(std::string_view bytes, const std::string& path_for_errors) {
  char header[kHeaderBytes] = {};
  if (!bytes.empty()) std::memcpy(header, bytes.data(), std::min(bytes.size(), kHeaderBytes));
  PointCache cache = decode_header(header, bytes.size(), path_for_errors);
  const size_t floats = static_cast<size_t>(cache.point_count) * static_cast<size_t>(cache.sample_count) * 3;
  cache.positions.resize(floats);
  decode_floats(bytes.data() + kHeaderBytes, floats, cache.positions.data());
  check_finite(cache, path_for_errors);
  return cache;
}

PointCache read_point_cache(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "", "expected a file, found a folder");
  const std::uintmax_t actual = std::filesystem::file_size(path, ec);
  if (ec) throw InputError(path, "", "could not be opened: " + ec.message());
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", std::string("could not be opened: ") + std::strerror(errno));
  char header[kHeaderBytes] = {};
  in.read(header, static_cast<std::streamsize>(std::min<std::uintmax_t>(actual, kHeaderBytes)));
  PointCache cache = decode_header(header, actual, path);
  const size_t floats = static_cast<size_t>(cache.point_count) * static_cast<size_t>(cache.sample_count) * 3;
  cache.positions.resize(floats);
  if constexpr (std::endian::native == std::endian::little) {
    in.read(reinterpret_cast<char*>(cache.positions.data()), static_cast<std::streamsize>(floats * sizeof(float)));
  } else {
    std::string raw(floats * sizeof(float), '\0');
    in.read(raw.data(), static_cast<std::streamsize>(raw.size()));
    decode_floats(raw.data(), floats, cache.positions.data());
  }
  if (!in) throw InputError(path, "samples", "could not be read (the file changed while reading?)");
  check_finite(cache, path);
  return cache;
}

std::string encode_point_cache(const PointCache& cache) {
  check_for_writing(cache, "(point cache being written)");
  std::string out = encode_header(cache.point_count, cache.start_frame, cache.sample_rate, cache.sample_count);
  out.reserve(kHeaderBytes + cache.positions.size() * sizeof(float));
  append_floats(out, cache.positions.data(), cache.positions.size());
  return out;
}

void write_point_cache(const PointCache& cache, const std::string& path) {
  check_for_writing(cache, path);
  // Streamed: no second copy of a cache that may be hundreds of megabytes.
  Pc2Writer writer(path, cache.point_count, cache.sample_count, cache.start_frame, cache.sample_rate);
  for (int s = 0; s < cache.sample_count; ++s) writer.add_sample(cache.sample(s));
  writer.commit();
}

// ---- Pc2Writer ----

Pc2Writer::Pc2Writer(std::string path, int point_count, int sample_count, float start_frame, float sample_rate)
    : file_(std::move(path)), point_count_(point_count), sample_count_(sample_count) {
  if (point_count <= 0) throw InputError(file_.path(), "point_count", "expected a point count > 0");
  if (sample_count <= 0) throw InputError(file_.path(), "sample_count", "expected a sample count > 0");
  if (point_cache_file_size(point_count, sample_count) == 0)
    throw InputError(file_.path(), "point_count x sample_count", "expected a cache size that fits in 64 bits");
  if (!std::isfinite(start_frame)) throw InputError(file_.path(), "start_frame", "expected a finite start frame");
  if (!std::isfinite(sample_rate) || sample_rate <= 0.0f)
    throw InputError(file_.path(), "sample_rate", "expected frames between samples > 0");
  out_.open(file_.temp_path(), std::ios::binary | std::ios::trunc);
  if (!out_) throw InputError(file_.path(), "", std::string("could not be created: ") + std::strerror(errno));
  const std::string header = encode_header(point_count, start_frame, sample_rate, sample_count);
  out_.write(header.data(), static_cast<std::streamsize>(header.size()));
}

void Pc2Writer::add_sample(const float* xyz_m) {
  const size_t n = static_cast<size_t>(point_count_) * 3;
  if (samples_added_ >= sample_count_)
    throw InputError(file_.path(), "samples", "expected " + std::to_string(sample_count_) + " samples, got more");
  for (size_t i = 0; i < n; ++i)
    if (!std::isfinite(xyz_m[i]))
      throw InputError(file_.path(),
                       "samples[" + std::to_string(samples_added_) + "].points[" + std::to_string(i / 3) + "]",
                       "expected finite coordinates (x, y, z)");
  buffer_.clear();
  append_floats(buffer_, xyz_m, n);
  out_.write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
  if (!out_)  // fail at the frame the disk filled, not at the end of a long solve
    throw InputError(file_.path(), "samples[" + std::to_string(samples_added_) + "]",
                     std::string("could not be written (disk full?): ") + std::strerror(errno));
  ++samples_added_;
}

void Pc2Writer::add_sample(const Vertices& rig_units, double unit_m) {
  if (rig_units.rows() != point_count_)
    throw InputError(file_.path(), "samples[" + std::to_string(samples_added_) + "]",
                     "expected " + std::to_string(point_count_) + " points, got " + std::to_string(rig_units.rows()));
  std::vector<float> metres(static_cast<size_t>(point_count_) * 3);
  for (Eigen::Index v = 0; v < rig_units.rows(); ++v)
    for (int k = 0; k < 3; ++k)
      metres[static_cast<size_t>(v) * 3 + static_cast<size_t>(k)] = static_cast<float>(rig_units(v, k) * unit_m);
  add_sample(metres.data());
}

void Pc2Writer::commit() {
  if (samples_added_ != sample_count_)
    throw InputError(file_.path(), "samples",
                     "expected " + std::to_string(sample_count_) + " samples, got " + std::to_string(samples_added_));
  out_.close();  // flushes: a full disk may only show with the last block
  if (!out_) throw InputError(file_.path(), "", std::string("could not be written (disk full?): ") + std::strerror(errno));
  file_.commit();
}

}  // namespace oris::importer
