#include "oris/importer/codec/clip_corrective_encoding.h"

#include <stdexcept>
#include <string>
#include <utility>

namespace oris::importer {

nlohmann::ordered_json ClipCorrectiveSummary::json() const {
  nlohmann::ordered_json j;
  j["codec"] = gltf::corrective_codec_name(codec);
  j["frames"] = frames;
  j["vertices"] = vertices;
  j["rank"] = rank >= 0 ? nlohmann::ordered_json(rank) : nlohmann::ordered_json();
  j["int16_columns"] = int16_columns;
  j["stream_bytes"] = stored_bytes;
  j["residual_bytes"] = residual_bytes;
  j["raw_bytes"] = raw_bytes;
  j["ratio"] = raw_bytes ? static_cast<double>(stored_bytes) / static_cast<double>(raw_bytes) : 0.0;
  j["tolerance_mm"] = tolerance_mm;
  j["max_error_mm"] = max_error_mm;
  j["p99_error_mm"] = p99_error_mm;
  if (portable)
    j["portable"] = {{"targets", portable_targets},
                     {"vertices", portable_vertices},
                     {"tolerance_mm", portable_tolerance_mm},
                     {"max_error_mm", portable_max_error_mm},
                     {"p99_error_mm", portable_p99_error_mm}};
  else
    j["portable"] = nullptr;
  j["encode_ms"] = encode_ms;
  return j;
}

nlohmann::ordered_json corrective_options_json(const ClipCorrectiveOptions& options) {
  const CorrectiveEncodeOptions& e = options.encode;
  nlohmann::ordered_json j;
  j["codec"] = gltf::corrective_codec_name(options.codec);
  if (options.codec == gltf::CorrectiveCodec::kPcaResidual) {
    j["tolerance_mm"] = e.tolerance_mm;
    j["rank"] = e.rank >= 0 ? nlohmann::ordered_json(e.rank) : nlohmann::ordered_json("auto");
  }
  j["portable"] = e.portable;
  if (e.portable) j["portable_tolerance_mm"] = e.portable_tolerance_mm;
  return j;
}

ClipCorrectiveSummary encode_clip_correctives(gltf::Clip& clip, const ClipCorrectiveOptions& options) {
  return encode_clip_correctives(static_cast<gltf::ClipNode&>(clip), clip.frame_count, options);
}

namespace {

// frames: where the deltas are read from; null: clip.correctives->deltas.
ClipCorrectiveSummary encode_node_correctives(gltf::ClipNode& clip, int frame_count, const CorrectiveFrames* frames,
                                              const ClipCorrectiveOptions& options) {
  if (!clip.correctives) throw std::invalid_argument("encode_clip_correctives: the clip has no correctives");
  gltf::ClipCorrectives& c = *clip.correctives;
  ClipCorrectiveSummary s;
  s.codec = options.codec;
  s.frames = frame_count;
  s.vertices = c.vertices.size();
  s.raw_bytes = static_cast<size_t>(frame_count) * c.vertices.size() * 12;
  s.stored_bytes = s.raw_bytes;
  s.portable = options.encode.portable;
  const bool raw = options.codec == gltf::CorrectiveCodec::kRaw;
  if (frames && raw) {  // the clip stores the deltas themselves
    c.deltas.resize(size_t(frames->frame_count()) * frames->floats_per_frame());
    frames->read(0, frames->frame_count(), c.deltas.data());
    frames = nullptr;
  }
  if (raw && !options.encode.portable) return s;  // nothing to encode

  const EncodedCorrectives encoded = frames ? encode_correctives(c.vertices, *frames, options.encode)
                                            : encode_correctives(c.vertices, frame_count, c.deltas, options.encode);
  s.encode_ms = encoded.encode_seconds * 1000.0;
  if (!raw) {
    s.rank = encoded.rank;
    s.int16_columns = encoded.int16_columns;
    s.residual_bytes = encoded.residual_bytes;
    s.stored_bytes = encoded.stream.size();
    s.tolerance_mm = options.encode.tolerance_mm;
    s.max_error_mm = encoded.max_error_mm;
    s.p99_error_mm = encoded.p99_error_mm;
    c.codec = gltf::CorrectiveCodec::kPcaResidual;
    c.stream = encoded.stream;
    c.tolerance_mm = options.encode.tolerance_mm;
    c.max_error_mm = encoded.max_error_mm;
    std::vector<float>().swap(c.deltas);
  }
  if (options.encode.portable && !encoded.portable.deltas.empty()) {  // empty: no vertex needs one
    const PortableCorrectiveTargets& p = encoded.portable;
    const size_t vertex_count = clip.mesh.vertex_count();
    gltf::ClipPortableCorrectives portable;
    portable.target_deltas.reserve(p.deltas.size());
    for (const std::vector<float>& sparse : p.deltas) {  // K x 3 -> #V x 3
      if (sparse.size() != p.vertices.size() * 3)
        throw std::logic_error("encode_clip_correctives: a portable target's size differs from its vertex list");
      std::vector<float> dense(vertex_count * 3, 0.0f);
      for (size_t k = 0; k < p.vertices.size(); ++k) {
        const size_t v = p.vertices[k];
        if (v >= vertex_count) throw std::logic_error("encode_clip_correctives: a portable vertex is outside the mesh");
        for (size_t a = 0; a < 3; ++a) dense[v * 3 + a] = sparse[k * 3 + a];
      }
      portable.target_deltas.push_back(std::move(dense));
    }
    portable.weights = p.weights;
    portable.max_error_mm = p.max_error_mm;
    s.portable_targets = static_cast<int>(p.deltas.size());
    s.portable_vertices = p.vertices.size();
    s.portable_tolerance_mm = options.encode.portable_tolerance_mm;
    s.portable_max_error_mm = p.max_error_mm;
    s.portable_p99_error_mm = p.p99_error_mm;
    clip.portable = std::move(portable);
  } else if (options.encode.portable) {
    s.portable_max_error_mm = encoded.portable.max_error_mm;
    s.portable_p99_error_mm = encoded.portable.p99_error_mm;
    s.portable_tolerance_mm = options.encode.portable_tolerance_mm;
  }
  return s;
}

}  // namespace

ClipCorrectiveSummary encode_clip_correctives(gltf::ClipNode& clip, int frame_count,
                                              const ClipCorrectiveOptions& options) {
  return encode_node_correctives(clip, frame_count, nullptr, options);
}

ClipCorrectiveSummary encode_clip_correctives(gltf::Clip& clip, const CorrectiveFrames& frames,
                                              const ClipCorrectiveOptions& options) {
  if (frames.frame_count() != clip.frame_count)
    throw std::invalid_argument("encode_clip_correctives: the spilled correctives have " +
                                std::to_string(frames.frame_count()) + " frames, the clip " +
                                std::to_string(clip.frame_count));
  return encode_node_correctives(clip, clip.frame_count, &frames, options);
}

}  // namespace oris::importer
