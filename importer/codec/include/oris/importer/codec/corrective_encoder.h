// Compressing a shot's per-frame corrective deltas for the performance clip, two ways: the exact
// "pca_residual" stream the runtime decodes (sdk/include/oris/corrective_stream.h: a per-shot PCA basis
// plus a residual rounded so every vertex is within tolerance_mm), and portable extra glTF morph targets
// any viewer plays (1 + P targets, weights in [0, 1], within portable_tolerance_mm). Both errors are
// measured at encode time. Frames are read a chunk at a time from a CorrectiveFrames source, so memory
// is bounded by the rig; the bytes do not depend on the source or on options.threads. Units: metres in,
// mm for tolerances and errors. Errors: std::invalid_argument, std::runtime_error (below). The method:
// docs/architecture.md, "The performance clip and its correctives".
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "oris/importer/codec/corrective_frames.h"

namespace oris::importer {

// The grid the exact stream's residual is rounded to, metres: a step of 2 t / sqrt(3) (t the tolerance,
// mm) keeps each component's rounding within t / sqrt(3) and so a vertex's Euclidean error within t;
// the step is 0.1% smaller so that the decode's float rounding stays inside the bound too.
float residual_grid_step_m(double tolerance_mm);

struct CorrectiveEncodeOptions {
  double tolerance_mm = 0.1;            // exact stream: max per-vertex Euclidean error, mm, > 0
  int max_rank = 48;                    // exact stream: the largest basis rank tried (decode time grows with it)
  int rank = -1;                        // exact stream: >= 0 forces this rank; -1 picks the smallest stream
                                        // among ranks 0, 8, 16, ... max_rank
  double int8_budget_mm = 0.01;         // a column is int8 when its rounding moves no component by more
  bool portable = true;                 // also build the portable morph targets
  double portable_tolerance_mm = 0.5;   // portable: max per-vertex Euclidean error, mm, > 0
  double portable_vertex_threshold = 0.8;  // portable: fraction of portable_tolerance_mm, in (0, 1]
  int max_portable_rank = 128;
  int threads = 1;                      // worker threads for the encode (results identical for any count)
};

// The portable part: morph targets on the clip's mesh, in addition to the rig's shapes.
struct PortableCorrectiveTargets {
  std::vector<uint32_t> vertices;          // K <= C: the vertices the targets move (mesh indices, increasing)
  std::vector<std::vector<float>> deltas;  // 1 + P targets of K x 3 floats, metres; [0] is the offset
  std::vector<float> weights;              // frame_count x (1 + P), frame-major, each in [0, 1]; column 0 is 1
  double max_error_mm = 0;                 // measured: max over frames and all C vertices, float32 evaluation
  double p99_error_mm = 0;
};

struct EncodedCorrectives {
  std::string stream;             // the exact stream's bytes
  int rank = 0;                   // exact stream's basis rank
  int int16_columns = 0;
  double max_error_mm = 0;        // exact stream, measured by decoding every frame with CorrectiveStream
  double p99_error_mm = 0;
  size_t residual_bytes = 0;
  PortableCorrectiveTargets portable;  // empty when options.portable is false
  double encode_seconds = 0;      // wall time of the whole encode
};

// Encodes frame_count frames of C = vertices.size() corrective deltas (deltas: frame_count x C x 3
// floats, metres, frame-major). `vertices` are the mesh vertex indices of the C corrective vertices
// (kept for the portable targets' index list). Throws std::invalid_argument on inconsistent sizes,
// non-finite values or bad options; std::runtime_error if the measured exact error exceeds the
// tolerance (a bug, never expected).
EncodedCorrectives encode_correctives(const std::vector<uint32_t>& vertices, int frame_count,
                                      const std::vector<float>& deltas, const CorrectiveEncodeOptions& options = {});
// The same from frames read as needed (frames.floats_per_frame() must be 3 x vertices.size()).
EncodedCorrectives encode_correctives(const std::vector<uint32_t>& vertices, const CorrectiveFrames& frames,
                                      const CorrectiveEncodeOptions& options = {});

}  // namespace oris::importer
