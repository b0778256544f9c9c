// The corrective stream fuzz body, shared by the libFuzzer target (corrective_stream_fuzz.cpp) and the unit
// test that replays the seed corpus and deterministic mutations (tests/unit/corrective_stream_fuzz_test.cpp).
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "corrective_stream_writer.h"  // runtime/src (oris_runtime_internal)
#include "oris/corrective_stream.h"

namespace oris::fuzz {

// Decoding work (floats x (rank + 1), summed over decoded frames) allowed for one input; frames past it are
// skipped so a tiny input with huge counts cannot stall the fuzzer (parse already bounds sizes by the input).
constexpr uint64_t kMaxDecodeWork = uint64_t(1) << 24;

// Parses `size` bytes and, when they parse, decodes every frame (within kMaxDecodeWork). Returns "" when
// every property holds, else what broke: a failed parse must say why and leave the stream empty; a parsed
// stream decodes each frame (out-of-range frames return false and write nothing) to finite deltas, equal
// to the base decode wherever the frame stores no residual entry for that vertex.
inline std::string check_corrective_stream(const uint8_t* data, size_t size) {
  CorrectiveStream stream;
  std::string error;
  if (!stream.parse(data, size, &error)) {
    if (error.empty()) return "parse failed without an error message";
    if (!stream.empty() || stream.frame_count() != 0 || stream.residual_bytes() != 0)
      return "a failed parse left the stream non-empty";
    return "";
  }
  if (stream.empty() || stream.frame_count() < 1 || stream.vertex_count() < 1) return "parsed stream is empty";
  if (stream.int16_columns() > stream.rank() || stream.rank() > int(CorrectiveStream::kMaxRank))
    return "parsed column counts out of range";
  if (!(stream.grid_step_m() > 0) || !std::isfinite(stream.grid_step_m())) return "parsed grid step not finite > 0";
  const size_t floats = 3 * size_t(stream.vertex_count());
  std::vector<float> out(floats + 1), base(floats + 1);
  const float sentinel = 12345.0f;
  out[floats] = base[floats] = sentinel;  // one float past the frame: decode must not write it
  for (int bad : {-1, stream.frame_count(), -2147483647 - 1}) {
    out[0] = sentinel;
    if (stream.decode_frame(bad, out.data()) || stream.decode_frame_base(bad, out.data()))
      return "decode of frame " + std::to_string(bad) + " returned true";
    if (out[0] != sentinel) return "decode of an out-of-range frame wrote output";
    if (stream.residual_entries(bad) != 0) return "residual_entries of an out-of-range frame is not 0";
  }
  const uint64_t frame_work = uint64_t(floats) * (uint64_t(stream.rank()) + 1);
  uint64_t work = 0;
  for (int f = 0; f < stream.frame_count() && work + frame_work <= kMaxDecodeWork; ++f, work += frame_work) {
    if (stream.residual_entries(f) > uint32_t(stream.vertex_count()))
      return "frame " + std::to_string(f) + " has more residual entries than vertices";
    if (!stream.decode_frame(f, out.data())) return "decode_frame(" + std::to_string(f) + ") failed on a parsed stream";
    if (!stream.decode_frame_base(f, base.data())) return "decode_frame_base(" + std::to_string(f) + ") failed";
    if (out[floats] != sentinel || base[floats] != sentinel) return "decode wrote past 3C floats";
    uint32_t changed_vertices = 0;
    for (size_t i = 0; i < floats / 3; ++i) {
      bool changed = false;
      for (size_t c = 0; c < 3; ++c) {
        const size_t j = 3 * i + c;
        if (!std::isfinite(out[j]) || !std::isfinite(base[j]))
          return "frame " + std::to_string(f) + " float " + std::to_string(j) + " is not finite";
        changed = changed || std::memcmp(&out[j], &base[j], sizeof(float)) != 0;
      }
      if (changed) ++changed_vertices;
    }
    // A residual entry may leave a vertex unchanged (q = 0, or a step below the float's precision), but no
    // vertex changes without one.
    if (changed_vertices > stream.residual_entries(f))
      return "frame " + std::to_string(f) + ": " + std::to_string(changed_vertices) + " vertices differ from the base, " +
             std::to_string(stream.residual_entries(f)) + " residual entries";
  }
  return "";
}

// Small valid streams covering every section (rank 0, int16 only, int8 only, rank not a multiple of 4,
// escapes, empty frames, chunk boundaries): the fuzzer's seeds and the regression test's starting points.
inline std::vector<std::string> seed_corrective_streams() {
  struct Shape {
    uint32_t frames, vertices, rank, int16_columns;
    int residual_every;  // a non-zero q every this many components (0: none)
  };
  const Shape shapes[] = {{1, 1, 0, 0, 1}, {2, 3, 2, 1, 2}, {3, 4, 5, 0, 3}, {2, 7, 9, 5, 2},
                          {4, 5, 4, 4, 0}, {2, 350, 6, 2, 7}, {1, 2, 1, 1, 1}};
  std::vector<std::string> seeds;
  std::mt19937 rng(20261212);
  for (const Shape& s : shapes) {
    const size_t floats = 3 * size_t(s.vertices);
    std::vector<float> mean(floats), scale(s.rank), coefficients(size_t(s.frames) * s.rank);
    std::vector<int16_t> basis16(size_t(s.int16_columns) * floats);
    std::vector<int8_t> basis8(size_t(s.rank - s.int16_columns) * floats);
    for (float& m : mean) m = float(int(rng() % 2001) - 1000) * 1e-5f;
    for (float& k : scale) k = float(1 + rng() % 100) * 1e-7f;
    for (int16_t& b : basis16) b = int16_t(int(rng() % 65535) - 32767);
    for (int8_t& b : basis8) b = int8_t(int(rng() % 255) - 127);
    for (float& c : coefficients) c = float(int(rng() % 2001) - 1000) * 1e-2f;
    std::vector<uint32_t> offsets{0};
    std::vector<uint8_t> residual;
    for (uint32_t f = 0; f < s.frames; ++f) {
      std::vector<int32_t> q(floats, 0);
      if (s.residual_every > 0)
        for (size_t j = 0; j < floats; ++j)
          if (rng() % uint32_t(s.residual_every) == 0) q[j] = (rng() % 4 == 0) ? int32_t(rng() % 601) - 300 : int32_t(rng() % 5) - 2;
      append_frame_residual(q, residual);
      offsets.push_back(uint32_t(residual.size()));
    }
    seeds.push_back(build_corrective_stream(s.frames, s.vertices, s.int16_columns, 1e-4f, mean, scale, basis16, basis8,
                                            coefficients, offsets, residual));
  }
  return seeds;
}

}  // namespace oris::fuzz
