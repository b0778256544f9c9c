// Baking animator overrides into a clip (importer/retarget/include/oris/importer/retarget/clip_overrides_bake.h).
#include "oris/importer/retarget/clip_overrides_bake.h"

#include <vector>

#include "oris/importer/core/atomic_file.h"
#include "oris/importer/core/input_error.h"
#include "oris/runtime/apply_overrides_job.h"
#include "oris/runtime/compiled_overrides.h"

namespace oris::importer {

void bake_overrides_into_clip(gltf::Clip& clip, const Overrides& overrides, const std::string& overrides_path,
                              const std::string& clip_path) {
  std::vector<std::string> node_names;
  for (size_t n = 0; n < clip.node_count(); ++n) node_names.push_back(clip.node(n).node_name);
  const int first_frame = clip.start_frame, last_frame = clip.start_frame + clip.frame_count - 1;
  const float amount = float(overrides.corrective_amount);
  for (size_t n = 0; n < clip.node_count(); ++n) {
    gltf::ClipNode& node = clip.node(n);
    runtime::CompiledOverrides compiled;
    std::string error;
    if (!runtime::compile_overrides(overrides, node.node_name, node_names, node.mesh.target_names, first_frame,
                                    last_frame, &compiled, &error))
      throw InputError(overrides_path, "", "overrides that apply to " + clip_path + " (" + error + ")");
    const size_t targets = node.mesh.target_count();
    if (node.weights.size() != size_t(clip.frame_count) * targets)
      throw InputError(clip_path, "animations.performance", "frame_count x #targets weights for node " + node.node_name);
    for (int i = 0; i < clip.frame_count; ++i) {
      runtime::ApplyOverridesJob job;
      job.overrides = &compiled;
      job.frame = double(clip.start_frame + i);
      job.weights = runtime::Span<float>(node.weights.data() + size_t(i) * targets, targets);
      if (!job.Run()) throw InputError(clip_path, "frame " + std::to_string(clip.start_frame + i), "weights the overrides apply to");
    }
    if (amount == 1.0f) continue;
    if (node.correctives) {
      std::vector<float> raw;
      try {
        const gltf::ClipCorrectiveDecoder decoder(node, clip.frame_count);
        raw.resize(size_t(clip.frame_count) * decoder.vertex_count() * 3);
        for (int i = 0; i < clip.frame_count; ++i)
          decoder.decode(i, raw.data() + size_t(i) * decoder.vertex_count() * 3);
      } catch (const gltf::GltfError& e) {
        throw InputError(clip_path, e.field(), e.expected());
      }
      for (float& d : raw) d *= amount;
      node.correctives->codec = gltf::CorrectiveCodec::kRaw;
      node.correctives->deltas = std::move(raw);
      node.correctives->stream.clear();
      node.correctives->tolerance_mm = node.correctives->max_error_mm = 0;
    }
    if (node.portable)
      for (std::vector<float>& target : node.portable->target_deltas)
        for (float& d : target) d *= amount;
  }
}

void write_clip_with_overrides(const std::string& clip_path, const Overrides& overrides,
                               const std::string& overrides_path, const std::string& out_path) {
  gltf::Clip clip;
  try {
    clip = gltf::read_clip(clip_path);
  } catch (const gltf::GltfError& e) {
    throw InputError(e.file(), e.field(), e.expected());
  }
  bake_overrides_into_clip(clip, overrides, overrides_path, clip_path);
  std::string bytes;
  try {
    bytes = gltf::encode_clip_glb(clip);
  } catch (const gltf::GltfError& e) {
    throw InputError(out_path, e.field(), e.expected());
  }
  write_file_atomically(out_path, bytes);
}

}  // namespace oris::importer
