// Decoding a clip's correctives per sample (clip.h): the exact deltas whatever the codec
// (ClipCorrectiveDecoder) and the portable targets' evaluation (evaluate_portable_correctives).
#include <algorithm>
#include <cstring>

#include "clip_layout.h"
#include "oris/gltf/clip.h"

namespace oris::gltf {

using namespace internal;

namespace {

[[noreturn]] void fail(const std::string& field, const std::string& expected) {
  throw GltfError("clip", field, expected);
}

const ClipCorrectives& correctives_of(const ClipNode& node) {
  if (!node.correctives) fail("correctives", "a clip node with correctives (" + node.node_name + " has none)");
  return *node.correctives;
}

}  // namespace

ClipCorrectiveDecoder::ClipCorrectiveDecoder(const Clip& clip)
    : ClipCorrectiveDecoder(static_cast<const ClipNode&>(clip), clip.frame_count) {}

ClipCorrectiveDecoder::ClipCorrectiveDecoder(const ClipNode& node, int frame_count)
    : correctives_(&correctives_of(node)), frame_count_(frame_count) {
  const size_t floats = correctives_->vertices.size() * 3;
  if (frame_count_ < 1) fail("frame_count", "at least 1 sample");
  if (correctives_->codec == CorrectiveCodec::kRaw) {
    if (correctives_->deltas.size() != size_t(frame_count_) * floats)
      fail("correctives.deltas", std::to_string(size_t(frame_count_) * floats) +
                                     " values (frame_count x #vertices x 3), found " +
                                     std::to_string(correctives_->deltas.size()));
  } else {
    std::string error;
    if (!stream_.parse(reinterpret_cast<const uint8_t*>(correctives_->stream.data()), correctives_->stream.size(),
                       &error))
      fail("correctives.stream", "a valid corrective stream (" + error + ")");
    if (stream_.frame_count() != frame_count_ || size_t(stream_.vertex_count()) != correctives_->vertices.size())
      fail("correctives.stream", "frame_count " + std::to_string(frame_count_) + " and vertex_count " +
                                     std::to_string(correctives_->vertices.size()) + ", found " +
                                     std::to_string(stream_.frame_count()) + " and " +
                                     std::to_string(stream_.vertex_count()));
  }
}

void ClipCorrectiveDecoder::decode(int sample, float* out) const {
  if (sample < 0 || sample >= frame_count_)
    fail("sample", "a sample in 0.." + std::to_string(frame_count_ - 1) + ", found " + std::to_string(sample));
  const size_t floats = vertex_count() * 3;
  if (correctives_->codec == CorrectiveCodec::kRaw)
    std::memcpy(out, correctives_->deltas.data() + size_t(sample) * floats, floats * sizeof(float));
  else
    stream_.decode_frame(sample, out);
}

std::vector<float> ClipCorrectiveDecoder::decode(int sample) const {
  std::vector<float> out(vertex_count() * 3);
  decode(sample, out.data());
  return out;
}

std::vector<float> evaluate_portable_correctives(const ClipPortableCorrectives& portable, int sample) {
  const size_t targets = portable.target_deltas.size();
  if (targets == 0) fail("portable.target_deltas", "1 + P targets (the offset first)");
  if (sample < 0 || portable.weights.size() < (size_t(sample) + 1) * targets)
    fail("sample", "a sample in 0.." + std::to_string(int64_t(portable.weights.size() / targets) - 1) + ", found " +
                       std::to_string(sample));
  const size_t floats = portable.target_deltas[0].size();
  std::vector<float> out(floats, 0.0f);
  const float* weights = portable.weights.data() + size_t(sample) * targets;
  for (size_t k = 0; k < targets; ++k) {
    const std::vector<float>& target = portable.target_deltas[k];
    if (target.size() != floats)
      fail("portable.target_deltas[" + std::to_string(k) + "]", std::to_string(floats) + " values (#V x 3)");
    const float w = weights[k];
    if (w == 0.0f) continue;
    for (size_t j = 0; j < floats; ++j) out[j] += w * target[j];
  }
  return out;
}

}  // namespace oris::gltf
