// A player: one instance of a shared clip on one of its nodes (actor or creature), with its overrides
// and all the scratch a frame needs, allocated once at construction. evaluate() runs the jobs
// (sample weights, apply overrides, decode correctives, positions, normals) and allocates nothing.
// A player is not thread-safe; give each thread its own (any number may share one clip). Units: metres,
// seconds. Errors: evaluate() and set_overrides() return false; the constructor throws on a bad node.
// C++17, standard library only.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "oris/overrides.h"
#include "oris/runtime/clip.h"
#include "oris/runtime/compiled_overrides.h"
#include "oris/runtime/span.h"

namespace oris::runtime {

class Player {
 public:
  // Throws std::invalid_argument when clip is null or node >= clip->node_count() (a programming error).
  Player(std::shared_ptr<const Clip> clip, size_t node);

  const Clip& clip() const { return *clip_; }
  const ClipNode& node() const { return *node_; }
  size_t node_index() const { return node_index_; }
  size_t vertex_count() const { return node_->vertex_count(); }

  // Compiles `overrides` for this node (compiled_overrides.h). False, keeping the previous ones and
  // setting *error, when they name an unknown node or target or hold a bad value. Allocates.
  bool set_overrides(const Overrides& overrides, std::string* error);
  void clear_overrides();
  const CompiledOverrides& overrides() const { return overrides_; }

  // Applies the exact correctives (scaled by the overrides' corrective_amount) when the node has them;
  // on by default.
  void set_correctives_enabled(bool enabled) { correctives_enabled_ = enabled; }

  // The node's mesh at `time_s` (seconds; clamped to the clip): positions (#V x 3, metres) and, when
  // `normals` is not empty, unit normals (#V x 3). False (buffers untouched) on a wrong-sized or
  // misaligned buffer or a non-finite time. No allocation.
  bool evaluate(double time_s, StridedSpan<float> positions, StridedSpan<float> normals = {});

  // The weights of the last evaluate(), after the overrides (#T).
  Span<const float> weights() const { return Span<const float>(weights_.data(), weights_.size()); }
  // How many corrective frames evaluate() has decoded so far (the two-frame cache's misses).
  size_t corrective_decodes() const { return corrective_decodes_; }

 private:
  // Frame `frame`'s #C x 3 deltas: raw ones in place, stream ones decoded into a cache slot other
  // than the one holding `keep`.
  const float* corrective_frame(int frame, int keep);

  std::shared_ptr<const Clip> clip_;
  size_t node_index_;
  const ClipNode* node_;
  CompiledOverrides overrides_;
  bool correctives_enabled_ = true;
  std::vector<float> weights_;        // #T
  std::vector<float> scratch_;        // #V x 4: positions with a byte stride other than 12 (the first
                                      // #V x 3), then the normals' sums (EvaluateNormalsJob)
  std::vector<float> cache_[2];       // #C x 3 decoded frames
  int cache_frame_[2] = {-1, -1};
  int cache_next_ = 0;                // the slot to reuse when neither is kept
  size_t corrective_decodes_ = 0;
};

}  // namespace oris::runtime
