// The exact corrective stream of a performance clip (codec "pca_residual" of the clip's
// ORIS_corrective_deltas extension): per-frame corrective deltas as a per-shot PCA basis plus a sparse
// residual whose rounding bounds every vertex's error. This is the runtime's decoder: standard library
// only, no allocation after parse(), safe on corrupt or hostile bytes (parse() validates everything and
// returns false naming the field). Units: metres; C x 3 floats a frame. Threads: a parsed stream is
// read-only: any number of threads may decode frames at once. The byte layout is below, by the class;
// the writer the importer's encoder uses is private to the runtime (runtime/src/corrective_stream_writer.h).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace oris {

// Byte layout, version 1, little-endian, sections packed in this order with no padding:
//   header (32 bytes)
//     char[4]  magic          "ORCS"
//     uint32   version        1
//     uint32   frame_count    F, 1 .. 2^24
//     uint32   vertex_count   C, 1 .. 2^24 (the clip's corrective vertices; deltas are C x 3 floats)
//     uint32   rank           R, 0 .. 1024 basis columns
//     uint32   int16_columns  R16 <= R: columns 0 .. R16-1 are int16, the rest int8
//     float32  grid_step_m    the residual quantum, metres, finite and > 0
//     uint32   residual_bytes size of the residual section
//   float32 mean[3C]               metres
//   float32 column_scale[R]        metres per integer unit of column k, finite
//   int16   basis16[R16][3C]       column-major: column k is 3C consecutive values
//   int8    basis8[R - R16][3C]
//   float32 coefficients[F][R]     finite
//   uint32  residual_offsets[F + 1] offsets[0] = 0, non-decreasing, offsets[F] = residual_bytes
//   uint8   residual[residual_bytes]
// The total size is exactly the sum of the sections. Frame f's residual is the byte span
// [offsets[f], offsets[f+1]): varint n, then n entries of (varint gap, code): the entry's vertex is the
// previous entry's vertex + 1 + gap (the first: gap), < C, strictly increasing; code is one byte
// (q0+2)*25 + (q1+2)*5 + (q2+2) for q in [-2, 2]^3, or 255 followed by three zigzag varints q0 q1 q2
// (each |q| < 2^24). The entry adds q * grid_step_m to the vertex's three components. The span must be
// consumed exactly. Varints are LEB128, at most 5 bytes, value < 2^32.
//
// Frame f's deltas: delta[j] = mean[j] + sum_k (coefficients[f][k] * column_scale[k]) * basis_k[j]
// + residual, j over 3C floats (vertex i's x y z at 3i .. 3i+2), in float32 arithmetic.
// Valid frames stay far inside float32: max_j |mean[j]| + sum_k |coefficients[f][k] * column_scale[k]| * 2^15
// (int16 column) or 2^7 (int8) + max |q| * grid_step_m must be <= 1e30 m, so decoding never overflows.
class CorrectiveStream {
 public:
  static constexpr uint32_t kVersion = 1;
  static constexpr uint32_t kMaxFrames = 1u << 24;
  static constexpr uint32_t kMaxVertices = 1u << 24;
  static constexpr uint32_t kMaxRank = 1024;

  CorrectiveStream() = default;

  // Parses and fully validates `size` bytes (every section size, every offset, every frame's residual
  // entries, every float finite). Copies what it needs; `data` may be freed afterwards. On failure
  // returns false, leaves *this empty and sets *error (when not null) to what is wrong, naming the
  // field ("residual_offsets[12]", "frame 40 residual entry 7: vertex 9600 >= vertex_count 9522").
  bool parse(const uint8_t* data, size_t size, std::string* error);

  bool empty() const { return frame_count_ == 0; }
  int frame_count() const { return int(frame_count_); }
  int vertex_count() const { return int(vertex_count_); }  // C
  int rank() const { return int(rank_); }
  int int16_columns() const { return int(int16_columns_); }
  float grid_step_m() const { return grid_step_; }
  size_t residual_bytes() const { return residual_.size(); }
  // Residual entries stored for frame f (0 <= f < frame_count).
  uint32_t residual_entries(int frame) const;

  // Writes frame `frame`'s C x 3 deltas (metres) to out[0 .. 3C). No allocation; thread-safe on a
  // const stream. Returns false (writing nothing) when frame is out of range.
  bool decode_frame(int frame, float* out) const;
  // The same without the residual: mean + basis x coefficients (what the encoder rounds against).
  bool decode_frame_base(int frame, float* out) const;

 private:
  uint32_t frame_count_ = 0, vertex_count_ = 0, rank_ = 0, int16_columns_ = 0;
  float grid_step_ = 0;
  std::vector<float> mean_;            // 3C
  std::vector<float> column_scale_;    // R
  std::vector<int16_t> basis16_;       // R16 x 3C
  std::vector<int8_t> basis8_;         // (R - R16) x 3C
  std::vector<float> coefficients_;    // F x R
  std::vector<uint32_t> offsets_;      // F + 1
  std::vector<uint8_t> residual_;      // residual_bytes
  std::vector<uint32_t> entries_;      // F: residual entries per frame (from parse)
};

}  // namespace oris
