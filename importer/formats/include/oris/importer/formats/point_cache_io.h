// Reading and writing PC2 vertex caches (spec/formats.md): little-endian, a 32-byte header
// `char[12] "POINTCACHE2\0"`, int32 version = 1, int32 point_count, float32 start_frame,
// float32 sample_rate, int32 sample_count, then sample_count x point_count x 3 float32, metres.
// Errors: InputError naming the file and field; writing is atomic. One Pc2Writer per thread.
#pragma once

#include <cstdint>
#include <fstream>
#include <string>
#include <string_view>

#include "oris/importer/core/atomic_file.h"
#include "oris/importer/formats/blendshape_rig.h"
#include "oris/importer/formats/point_cache.h"

namespace oris::importer {

// Throws InputError naming the file and the field (`header.magic`, `header.version`,
// `header.point_count`, `header.sample_count`, `header.sample_rate`, `size`, `samples[s].points[p]`):
// bad magic, another version, counts <= 0, sizes that overflow, a file shorter or longer than its
// header says (expected vs actual bytes), non-finite numbers.
PointCache read_point_cache(const std::string& path);
PointCache parse_point_cache(std::string_view bytes, const std::string& path_for_errors);

// Writes `cache` atomically (checks it first: counts > 0, positions sized to match, all finite).
void write_point_cache(const PointCache& cache, const std::string& path);
std::string encode_point_cache(const PointCache& cache);

// Size in bytes of a PC2 file with these counts (header included).
std::uint64_t point_cache_file_size(int point_count, int sample_count);

// Streams a PC2 to disk one sample at a time (long shots need not fit in memory). Nothing appears at
// `path` until commit(), which throws InputError unless exactly `sample_count` samples were added.
class Pc2Writer {
 public:
  Pc2Writer(std::string path, int point_count, int sample_count, float start_frame, float sample_rate = 1.0f);
  Pc2Writer(const Pc2Writer&) = delete;
  Pc2Writer& operator=(const Pc2Writer&) = delete;

  // point_count x 3 floats, metres.
  void add_sample(const float* xyz_m);
  // #V x 3 positions in rig units, scaled by `unit_m` into metres.
  void add_sample(const Vertices& rig_units, double unit_m);

  int samples_added() const { return samples_added_; }
  void commit();

 private:
  AtomicFile file_;
  std::ofstream out_;
  int point_count_, sample_count_;
  int samples_added_ = 0;
  std::string buffer_;  // one encoded sample
};

}  // namespace oris::importer
