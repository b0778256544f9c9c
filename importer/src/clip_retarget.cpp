// retarget_clip (clip_retarget.h): the creature node of a clip from its actor node, by deformation
// transfer of the shapes and of every frame's corrective, with the lip-sync deformer on top when asked.
#include "oris/importer/clip_retarget.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>

#include "oris/importer/deformation_transfer.h"
#include "oris/importer/input_error.h"
#include "oris/importer/parallel_for.h"

namespace oris {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

Vertices to_vertices(const std::vector<float>& xyz) {
  Vertices v(static_cast<Eigen::Index>(xyz.size() / 3), 3);
  for (size_t i = 0; i < xyz.size(); ++i) v.data()[i] = static_cast<double>(xyz[i]);
  return v;
}

std::vector<float> to_floats(const Vertices& v) {
  std::vector<float> out(static_cast<size_t>(v.size()));
  for (size_t i = 0; i < out.size(); ++i) out[i] = static_cast<float>(v.data()[i]);
  return out;
}

// Runs job(i) for i in [0, count) on `threads` workers; the first exception is rethrown here.
// pose += sum_k weights[k] deltas[k] (weights of one frame, #T).
void add_shapes(Vertices& pose, const float* weights, const std::vector<Vertices>& deltas) {
  for (size_t k = 0; k < deltas.size(); ++k)
    if (weights[k] != 0.0f) pose.noalias() += static_cast<double>(weights[k]) * deltas[k];
}

}  // namespace

ClipRetargetResult retarget_clip(const gltf::Clip& actor, const BlendshapeRig& creature, const std::string& actor_file,
                                 const std::string& creature_file, const ClipRetargetOptions& options) {
  const gltf::GltfMesh& mesh = actor.mesh;
  const auto vertex_count = static_cast<int>(mesh.vertex_count());
  Triangles triangles(static_cast<Eigen::Index>(mesh.triangle_count()), 3);
  for (size_t i = 0; i < mesh.indices.size(); ++i) triangles.data()[i] = static_cast<int>(mesh.indices[i]);
  require_shared_topology(vertex_count, triangles, actor_file, creature.vertex_count(), creature.triangles,
                          creature_file);
  if (options.lip_sync && !options.actor_description)
    throw InputError(actor_file, "provenance.rig",
                     "the actor's rig description for the lip-sync deformer (give --rig, or --no-lip-sync)");
  std::vector<int> anchors;
  if (options.actor_description) anchors = options.actor_description->fixed_vertices;
  for (int a : anchors)
    if (a < 0 || a >= vertex_count)
      throw InputError(actor_file, "fixed_vertices",
                       "vertices of the clip's " + std::to_string(vertex_count) + "-vertex mesh, found " +
                           std::to_string(a) + " (is the rig description the clip's?)");

  ClipRetargetResult result;
  const auto start = Clock::now();
  const Vertices actor_neutral = to_vertices(mesh.positions);  // metres
  const Vertices creature_neutral = creature.neutral * creature.unit_m;
  const DeformationTransfer transfer(actor_neutral, creature_neutral, triangles, anchors);
  result.factor_s = seconds_since(start);

  // The shapes: the creature's own of the same name, else transferred.
  const auto shapes_start = Clock::now();
  const size_t shape_count = mesh.target_count();
  std::vector<Vertices> actor_deltas(shape_count), creature_deltas(shape_count);
  for (size_t k = 0; k < shape_count; ++k) actor_deltas[k] = to_vertices(mesh.target_deltas[k]);
  std::vector<int> own(shape_count);
  for (size_t k = 0; k < shape_count; ++k) own[k] = creature.find_shape(mesh.target_names[k]);
  // Displacements below float32's resolution of the positions (1e-7 of the mesh's size) are rounding
  // noise of the solve: zero, so the targets stay as sparse as the actor's (as `oris rig creature`).
  const double noise =
      1e-7 * (creature_neutral.colwise().maxCoeff() - creature_neutral.colwise().minCoeff()).norm();
  parallel_for(static_cast<int>(shape_count), options.threads, [&](int k) {
    const auto s = static_cast<size_t>(k);
    if (own[s] >= 0) {
      creature_deltas[s] = creature.deltas[static_cast<size_t>(own[s])] * creature.unit_m;
      return;
    }
    Vertices delta = transfer.transfer_delta(actor_deltas[s]);
    if (!delta.allFinite())
      throw InputError(creature_file, "shapes[" + mesh.target_names[s] + "]", "a finite transferred shape");
    for (Eigen::Index v = 0; v < delta.rows(); ++v)
      if (delta.row(v).norm() < noise) delta.row(v).setZero();
    creature_deltas[s] = std::move(delta);
  });
  for (int o : own) (o >= 0 ? result.shapes_from_creature : result.shapes_transferred)++;
  result.shapes_s = seconds_since(shapes_start);

  gltf::ClipNode& node = result.creature;
  node.node_name = "creature";
  node.mesh.name = "creature";
  node.mesh.positions = to_floats(creature_neutral);
  node.mesh.indices = mesh.indices;
  node.mesh.target_names = mesh.target_names;
  node.mesh.target_names_from_file = true;
  node.mesh.unit_m = 1.0;
  for (const Vertices& d : creature_deltas) node.mesh.target_deltas.push_back(to_floats(d));
  node.weights = actor.weights;

  // The correctives, frame by frame: transfer(B + dV) - transfer(B) (+ the lip-sync dV).
  const bool has_correctives = actor.correctives.has_value();
  if (!has_correctives && !options.lip_sync) return result;
  const auto correctives_start = Clock::now();
  std::unique_ptr<gltf::ClipCorrectiveDecoder> decoder;
  std::vector<uint32_t> actor_vertices;
  if (has_correctives) {
    try {
      decoder = std::make_unique<gltf::ClipCorrectiveDecoder>(actor);
    } catch (const gltf::GltfError& e) {
      throw InputError(actor_file, "ORIS_corrective_deltas", e.expected());
    }
    actor_vertices = actor.correctives->vertices;
  }
  std::unique_ptr<LipSyncDeformer> lip;
  double lip_unit_m = 1.0;  // the deformer works in the description's rig units
  if (options.lip_sync) {
    lip_unit_m = options.actor_description->unit_m;
    lip = std::make_unique<LipSyncDeformer>(actor_neutral / lip_unit_m, creature_neutral / lip_unit_m, triangles,
                                            *options.actor_description, options.lip, options.lip_end_points);
  }
  const int frames = actor.frame_count;
  const size_t floats = static_cast<size_t>(vertex_count) * 3;
  std::vector<float> full(static_cast<size_t>(frames) * floats);  // every frame's dV on every vertex
  std::vector<double> lip_largest(static_cast<size_t>(frames), 0.0);
  std::mutex progress_mutex;
  int done = 0;
  parallel_for(frames, options.threads, [&](int f) {
    const float* w = actor.weights.data() + static_cast<size_t>(f) * shape_count;
    Vertices dv = Vertices::Zero(vertex_count, 3);
    Vertices actor_pose = actor_neutral;  // the blendshape pose B, then B + dV
    add_shapes(actor_pose, w, actor_deltas);
    if (decoder) {
      std::vector<float> deltas(actor_vertices.size() * 3);
      decoder->decode(f, deltas.data());
      const Vertices blendshape_creature = transfer.transfer(actor_pose);
      for (size_t j = 0; j < actor_vertices.size(); ++j)
        for (int c = 0; c < 3; ++c)
          actor_pose(static_cast<Eigen::Index>(actor_vertices[j]), c) += static_cast<double>(deltas[j * 3 + size_t(c)]);
      dv = transfer.transfer(actor_pose) - blendshape_creature;
    }
    if (lip) {
      Vertices creature_pose = creature_neutral + dv;
      add_shapes(creature_pose, w, creature_deltas);
      const Vertices extra =
          lip->deform(actor_pose / lip_unit_m, creature_pose / lip_unit_m, actor.start_frame + f) * lip_unit_m;
      lip_largest[static_cast<size_t>(f)] = extra.rowwise().norm().maxCoeff();
      dv += extra;
    }
    if (!dv.allFinite())
      throw InputError(actor_file, "frame " + std::to_string(actor.start_frame + f),
                       "a finite creature corrective (the transferred pose is not finite)");
    float* out = full.data() + static_cast<size_t>(f) * floats;
    for (size_t i = 0; i < floats; ++i) out[i] = static_cast<float>(dv.data()[i]);
    if (options.on_frame) {
      const std::lock_guard<std::mutex> lock(progress_mutex);
      options.on_frame(++done, frames);
    }
  });

  // The creature's corrective vertices: where some frame moves more than the threshold.
  std::vector<float> largest(static_cast<size_t>(vertex_count), 0.0f);  // |dV| squared, metres^2
  for (int f = 0; f < frames; ++f) {
    const float* d = full.data() + static_cast<size_t>(f) * floats;
    for (size_t v = 0; v < largest.size(); ++v)
      largest[v] =
          std::max(largest[v], d[v * 3] * d[v * 3] + d[v * 3 + 1] * d[v * 3 + 1] + d[v * 3 + 2] * d[v * 3 + 2]);
  }
  const double threshold2 = options.corrective_vertex_threshold_m * options.corrective_vertex_threshold_m;
  std::vector<uint32_t> kept;
  for (size_t v = 0; v < largest.size(); ++v) {
    result.largest_corrective_mm = std::max(result.largest_corrective_mm, 1000.0 * std::sqrt(double(largest[v])));
    if (double(largest[v]) > threshold2) kept.push_back(static_cast<uint32_t>(v));
  }
  for (double l : lip_largest) result.largest_lip_mm = std::max(result.largest_lip_mm, 1000.0 * l);
  if (!kept.empty()) {
    gltf::ClipCorrectives& c = node.correctives.emplace();
    c.vertices = kept;
    c.codec = gltf::CorrectiveCodec::kRaw;
    c.deltas.reserve(static_cast<size_t>(frames) * kept.size() * 3);
    for (int f = 0; f < frames; ++f) {
      const float* d = full.data() + static_cast<size_t>(f) * floats;
      for (uint32_t v : kept) c.deltas.insert(c.deltas.end(), d + size_t(v) * 3, d + size_t(v) * 3 + 3);
    }
  }
  result.correctives_s = seconds_since(correctives_start);
  return result;
}

}  // namespace oris
