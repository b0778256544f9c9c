// How `oris solve` and `oris retarget` store a shot's correctives in the performance clip: the exact
// stream ("pca_residual", corrective_encoder.h) or raw float32 deltas, plus, unless turned off, the
// portable morph targets any glTF viewer plays. Fills the clip's correctives and portable targets and
// returns what the encode measured, for the solve report. Units: metres in, mm and bytes out.
// Errors: std::invalid_argument on bad options (the caller checks them first).
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>

#include "oris/gltf/clip.h"
#include "oris/importer/codec/corrective_encoder.h"

namespace oris::importer {

struct ClipCorrectiveOptions {
  gltf::CorrectiveCodec codec = gltf::CorrectiveCodec::kPcaResidual;
  CorrectiveEncodeOptions encode;  // tolerance_mm, rank, portable, portable_tolerance_mm, threads
};

// What the encode measured (errors are per-vertex Euclidean, mm, over every frame and corrective vertex).
struct ClipCorrectiveSummary {
  gltf::CorrectiveCodec codec = gltf::CorrectiveCodec::kRaw;
  int frames = 0;
  size_t vertices = 0;            // #C
  size_t raw_bytes = 0;           // frames x #C x 12: the float32 deltas
  size_t stored_bytes = 0;        // what the codec stores: the stream's bytes, or raw_bytes for "raw"
  int rank = -1;                  // pca_residual: the basis rank; -1 for raw
  int int16_columns = 0;
  size_t residual_bytes = 0;
  double tolerance_mm = 0;        // pca_residual: the bound asked for; 0 for raw (exact)
  double max_error_mm = 0, p99_error_mm = 0;
  bool portable = false;
  int portable_targets = 0;       // 1 + P (the offset and P basis targets)
  size_t portable_vertices = 0;   // K: the vertices they move
  double portable_tolerance_mm = 0, portable_max_error_mm = 0, portable_p99_error_mm = 0;
  double encode_ms = 0;           // wall time of the encode (0 when nothing was encoded)

  // The solve report's "correctives" object.
  nlohmann::ordered_json json() const;
};

// The options as they go into the clip's provenance (no timings, so files stay byte-identical).
nlohmann::ordered_json corrective_options_json(const ClipCorrectiveOptions& options);

// clip.correctives must hold raw deltas (codec "raw", frame_count x #C x 3 floats, metres). Encodes them
// as options say: for "pca_residual" the deltas are replaced by the stream; with options.encode.portable
// clip.portable gets the 1 + P targets scattered to #V x 3 and their weights. Throws
// std::invalid_argument on bad options (checked by the caller first).
ClipCorrectiveSummary encode_clip_correctives(gltf::Clip& clip, const ClipCorrectiveOptions& options);
// The same for any node of a clip of `frame_count` frames (the creature's, in `oris retarget`).
ClipCorrectiveSummary encode_clip_correctives(gltf::ClipNode& node, int frame_count,
                                              const ClipCorrectiveOptions& options);
// The same with the deltas read from `frames` (frames.frame_count() frames; clip.correctives holds the
// vertices, its deltas empty): a long shot's spilled correctives. Codec "raw" reads them all into
// clip.correctives (the clip stores them so); "pca_residual" never holds more than the encoder's chunks.
ClipCorrectiveSummary encode_clip_correctives(gltf::Clip& clip, const CorrectiveFrames& frames,
                                              const ClipCorrectiveOptions& options);

}  // namespace oris::importer
