// GpuMorphFrame: one instance of a clip node on the GPU path. Per frame it computes what the GPU
// needs and nothing else: the weights (sampled, overrides applied: the Player's jobs), the active
// target list (gpu_morph_layout.h) and the corrective (#C x 3, the two neighbouring frames blended
// and scaled by corrective_amount, as EvaluatePositionsJob adds it). Positions and normals are left to
// the shaders (gpu_morph_shaders.h). Scratch is allocated once at construction; evaluate() allocates
// nothing. Not thread-safe; give each thread its own. C++17, standard library only.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "oris/overrides.h"
#include "oris/runtime/clip.h"
#include "oris/runtime/compiled_overrides.h"
#include "oris/runtime/gpu_morph_layout.h"
#include "oris/runtime/span.h"

namespace oris::runtime {

class GpuMorphFrame {
 public:
  // Throws std::invalid_argument when clip is null or node >= clip->node_count().
  GpuMorphFrame(std::shared_ptr<const Clip> clip, size_t node);

  const Clip& clip() const { return *clip_; }
  const ClipNode& node() const { return *node_; }

  // As Player::set_overrides / clear_overrides / set_correctives_enabled.
  bool set_overrides(const Overrides& overrides, std::string* error);
  void clear_overrides();
  void set_correctives_enabled(bool enabled) { correctives_enabled_ = enabled; }

  // The frame at `time_s` (seconds, clamped to the clip). False on a non-finite time or a corrective
  // the node cannot decode. No allocation.
  bool evaluate(double time_s, float epsilon = kGpuActiveWeightEpsilon);

  // The last evaluate()'s results.
  Span<const float> weights() const { return Span<const float>(weights_.data(), weights_.size()); }  // #T
  Span<const GpuActiveTarget> active_targets() const { return Span<const GpuActiveTarget>(active_.data(), active_count_); }
  // #C x 3 metres (what the shader adds on the vertices with a corrective slot), or empty when no
  // corrective applies (none in the node, disabled, or corrective_amount 0).
  Span<const float> corrective() const {
    return corrective_applied_ ? Span<const float>(corrective_.data(), corrective_.size()) : Span<const float>();
  }

 private:
  std::shared_ptr<const Clip> clip_;
  size_t node_index_;
  const ClipNode* node_;
  CompiledOverrides overrides_;
  bool correctives_enabled_ = true;
  std::vector<float> weights_;            // #T
  std::vector<GpuActiveTarget> active_;   // #T
  size_t active_count_ = 0;
  std::vector<float> corrective_, next_;  // #C x 3 each
  bool corrective_applied_ = false;
};

}  // namespace oris::runtime
