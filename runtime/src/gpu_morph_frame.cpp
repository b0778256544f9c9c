// The GPU path's per-frame inputs (sdk/include/oris/runtime/gpu_morph_frame.h).
#include "oris/runtime/gpu_morph_frame.h"

#include <cmath>
#include <stdexcept>

#include "oris/runtime/apply_overrides_job.h"
#include "oris/runtime/decode_correctives_job.h"
#include "oris/runtime/sample_weights_job.h"

namespace oris::runtime {

GpuMorphFrame::GpuMorphFrame(std::shared_ptr<const Clip> clip, size_t node) : clip_(std::move(clip)), node_index_(node) {
  if (!clip_) throw std::invalid_argument("GpuMorphFrame: null clip");
  if (node >= clip_->node_count())
    throw std::invalid_argument("GpuMorphFrame: node " + std::to_string(node) + ", the clip has " +
                                std::to_string(clip_->node_count()));
  node_ = &clip_->node(node);
  overrides_.target_count = node_->target_count();
  weights_.assign(node_->target_count(), 0.0f);
  active_.assign(node_->target_count(), GpuActiveTarget{});
  corrective_.assign(3 * node_->corrective_vertex_count(), 0.0f);
  next_.assign(corrective_.size(), 0.0f);
}

bool GpuMorphFrame::set_overrides(const Overrides& overrides, std::string* error) {
  return compile_overrides(overrides, *clip_, node_index_, &overrides_, error);
}

void GpuMorphFrame::clear_overrides() {
  overrides_ = CompiledOverrides();
  overrides_.target_count = node_->target_count();
}

bool GpuMorphFrame::evaluate(double time_s, float epsilon) {
  if (!std::isfinite(time_s)) return false;
  const SampleWeightsJob sample{&node_->weights(), time_s, node_->target_count(), Span<float>(weights_)};
  if (!sample.Run()) return false;
  const double at_sample = clip_->sample_at(time_s);
  const ApplyOverridesJob apply{&overrides_, clip_->start_frame() + at_sample, Span<float>(weights_)};
  if (!apply.Run()) return false;
  active_count_ = gpu_active_targets(Span<const float>(weights_.data(), weights_.size()), Span<GpuActiveTarget>(active_),
                                     epsilon);

  corrective_applied_ = false;
  if (!correctives_enabled_ || !node_->correctives().present() || overrides_.corrective_amount == 0) return true;
  const DecodeCorrectivesJob decode{node_, clip_->frame_count(), at_sample, Span<float>(corrective_), Span<float>(next_)};
  if (!decode.Run()) return false;
  const float amount = float(overrides_.corrective_amount);
  if (amount != 1.0f)
    for (float& c : corrective_) c *= amount;
  corrective_applied_ = true;
  return true;
}

}  // namespace oris::runtime
