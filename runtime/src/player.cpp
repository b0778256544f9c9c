// A clip instance on one node (sdk/include/oris/runtime/player.h).
#include "oris/runtime/player.h"

#include <cmath>
#include <stdexcept>

#include "oris/runtime/apply_overrides_job.h"
#include "oris/runtime/decode_correctives_job.h"
#include "oris/runtime/evaluate_normals_job.h"
#include "oris/runtime/evaluate_positions_job.h"
#include "oris/runtime/sample_weights_job.h"

namespace oris::runtime {

Player::Player(std::shared_ptr<const Clip> clip, size_t node) : clip_(std::move(clip)), node_index_(node) {
  if (!clip_) throw std::invalid_argument("Player: null clip");
  if (node >= clip_->node_count())
    throw std::invalid_argument("Player: node " + std::to_string(node) + ", the clip has " +
                                std::to_string(clip_->node_count()));
  node_ = &clip_->node(node);
  overrides_.target_count = node_->target_count();
  weights_.assign(node_->target_count(), 0.0f);
  scratch_.assign(4 * node_->vertex_count(), 0.0f);
  const NodeCorrectives& c = node_->correctives();
  if (c.present() && c.raw.empty())
    for (std::vector<float>& slot : cache_) slot.assign(3 * c.vertices.size(), 0.0f);
}

bool Player::set_overrides(const Overrides& overrides, std::string* error) {
  return compile_overrides(overrides, *clip_, node_index_, &overrides_, error);
}

void Player::clear_overrides() {
  overrides_ = CompiledOverrides();
  overrides_.target_count = node_->target_count();
}

const float* Player::corrective_frame(int frame, int keep) {
  const NodeCorrectives& c = node_->correctives();
  if (!c.raw.empty()) return c.raw.data() + size_t(frame) * 3 * c.vertices.size();
  for (int s = 0; s < 2; ++s)
    if (cache_frame_[s] == frame) return cache_[s].data();
  int slot = cache_next_;
  if (cache_frame_[slot] == keep && keep >= 0) slot = 1 - slot;
  cache_next_ = 1 - slot;
  cache_frame_[slot] = -1;
  if (!c.stream.decode_frame(frame, cache_[slot].data())) return nullptr;
  cache_frame_[slot] = frame;
  ++corrective_decodes_;
  return cache_[slot].data();
}

bool Player::evaluate(double time_s, StridedSpan<float> positions, StridedSpan<float> normals) {
  if (!std::isfinite(time_s)) return false;
  const size_t vertex_count = node_->vertex_count();
  if (positions.size() != vertex_count || !positions.valid_for(3)) return false;
  if (!normals.empty() && (normals.size() != vertex_count || !normals.valid_for(3))) return false;

  const SampleWeightsJob sample{&node_->weights(), time_s, node_->target_count(), Span<float>(weights_)};
  if (!sample.Run()) return false;
  const double at_sample = clip_->sample_at(time_s);
  const ApplyOverridesJob apply{&overrides_, clip_->start_frame() + at_sample, Span<float>(weights_)};
  if (!apply.Run()) return false;

  EvaluatePositionsJob evaluate;
  evaluate.node = node_;
  evaluate.weights = Span<const float>(weights_.data(), weights_.size());
  evaluate.corrective_amount = float(overrides_.corrective_amount);
  evaluate.positions = positions;
  evaluate.scratch = Span<float>(scratch_.data(), 3 * vertex_count);
  if (correctives_enabled_ && node_->correctives().present() && overrides_.corrective_amount != 0) {
    const size_t floats = 3 * node_->corrective_vertex_count();
    const int k = int(std::floor(at_sample));
    const float a = float(at_sample - k);
    const float* c0 = corrective_frame(k, a != 0.0f ? k + 1 : -1);
    if (!c0) return false;
    evaluate.corrective0 = Span<const float>(c0, floats);
    if (a != 0.0f) {
      const float* c1 = corrective_frame(k + 1, k);
      if (!c1) return false;
      evaluate.corrective1 = Span<const float>(c1, floats);
      evaluate.corrective_blend = a;
    }
  }
  if (!evaluate.Run()) return false;
  if (normals.empty()) return true;
  // The positions are in the caller's buffer by now, so the scratch is free for the normals' sums.
  const EvaluateNormalsJob shade{node_, StridedSpan<const float>(positions), normals, Span<float>(scratch_)};
  return shade.Run();
}

}  // namespace oris::runtime
