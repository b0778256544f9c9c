// Decoding a node's correctives at a sample (sdk/include/oris/runtime/decode_correctives_job.h).
#include "oris/runtime/decode_correctives_job.h"

#include <algorithm>
#include <cmath>

namespace oris::runtime {

namespace {

// Frame `frame`'s #C x 3 deltas into out (raw: copied; stream: decoded). False when out of range or the
// node has no correctives.
bool decode_corrective_frame(const NodeCorrectives& correctives, int frame, float* out) {
  if (!correctives.present() || frame < 0 || !out) return false;
  if (!correctives.raw.empty()) {
    const size_t floats = 3 * correctives.vertices.size();
    if (size_t(frame) >= correctives.raw.size() / floats) return false;
    std::copy_n(correctives.raw.data() + size_t(frame) * floats, floats, out);
    return true;
  }
  return correctives.stream.decode_frame(frame, out);
}

}  // namespace

bool DecodeCorrectivesJob::Validate() const {
  if (!node || !node->correctives().present() || frame_count < 1 || !std::isfinite(sample)) return false;
  const size_t floats = 3 * node->corrective_vertex_count();
  if (output.size() != floats || !output.data()) return false;
  const double s = std::clamp(sample, 0.0, double(frame_count - 1));
  const bool between = s != std::floor(s);
  return !between || (scratch.size() == floats && scratch.data());
}

bool DecodeCorrectivesJob::Run() const {
  if (!Validate()) return false;
  const double s = std::clamp(sample, 0.0, double(frame_count - 1));
  const int k = int(std::floor(s));
  const float a = float(s - k);
  if (!decode_corrective_frame(node->correctives(), k, output.data())) return false;
  if (a == 0.0f) return true;
  if (!decode_corrective_frame(node->correctives(), k + 1, scratch.data())) return false;
  const float b = 1.0f - a;
  for (size_t i = 0; i < output.size(); ++i) output[i] = b * output[i] + a * scratch[i];
  return true;
}

}  // namespace oris::runtime
