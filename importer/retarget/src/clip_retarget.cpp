// retarget_clip (clip_retarget.h): the creature node of a clip from its actor node, by deformation
// transfer of the shapes and of every frame's corrective, with the lip-sync deformer on top when asked.
#include "oris/importer/retarget/clip_retarget.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>

#include "oris/importer/retarget/deformation_transfer.h"
#include "oris/importer/core/input_error.h"
#include "oris/importer/core/parallel_for.h"

namespace oris::importer {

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

// The mesh's triangles as rows of vertex indices.
Triangles mesh_triangles(const gltf::GltfMesh& mesh) {
  Triangles triangles(static_cast<Eigen::Index>(mesh.triangle_count()), 3);
  for (size_t i = 0; i < mesh.indices.size(); ++i) triangles.data()[i] = static_cast<int>(mesh.indices[i]);
  return triangles;
}

// The transfer's anchors: the actor description's fixed vertices, each checked against the clip's mesh
// (and the description required when the lip-sync deformer is asked for).
std::vector<int> transfer_anchors(const ClipRetargetOptions& options, int vertex_count, const std::string& actor_file) {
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
  return anchors;
}

// Every shape of the actor's mesh, on the actor and on the creature (metres).
struct RetargetShapes {
  std::vector<Vertices> actor_deltas, creature_deltas;
};

// The shapes: the creature's own of the same name, else transferred.
RetargetShapes retarget_shapes(const gltf::GltfMesh& mesh, const BlendshapeRig& creature,
                               const Vertices& creature_neutral, const DeformationTransfer& transfer,
                               const std::string& creature_file, int threads, ClipRetargetResult& result) {
  const auto shapes_start = Clock::now();
  const size_t shape_count = mesh.target_count();
  RetargetShapes shapes;
  std::vector<Vertices>& actor_deltas = shapes.actor_deltas;
  std::vector<Vertices>& creature_deltas = shapes.creature_deltas;
  actor_deltas.resize(shape_count);
  creature_deltas.resize(shape_count);
  for (size_t k = 0; k < shape_count; ++k) actor_deltas[k] = to_vertices(mesh.target_deltas[k]);
  std::vector<int> own(shape_count);
  for (size_t k = 0; k < shape_count; ++k) own[k] = creature.find_shape(mesh.target_names[k]);
  // Displacements below float32's resolution of the positions (1e-7 of the mesh's size) are rounding
  // noise of the solve: zero, so the targets stay as sparse as the actor's (as `oris rig creature`).
  const double noise =
      1e-7 * (creature_neutral.colwise().maxCoeff() - creature_neutral.colwise().minCoeff()).norm();
  parallel_for(static_cast<int>(shape_count), threads, [&](int k) {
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
  return shapes;
}

// The creature node's mesh (its neutral, the actor's triangles and target names, the creature's
// shapes) and the actor's weights.
void fill_creature_node(gltf::ClipNode& node, const gltf::Clip& actor, const Vertices& creature_neutral,
                        const std::vector<Vertices>& creature_deltas) {
  const gltf::GltfMesh& mesh = actor.mesh;
  node.node_name = "creature";
  node.mesh.name = "creature";
  node.mesh.positions = to_floats(creature_neutral);
  node.mesh.indices = mesh.indices;
  node.mesh.target_names = mesh.target_names;
  node.mesh.target_names_from_file = true;
  node.mesh.unit_m = 1.0;
  for (const Vertices& d : creature_deltas) node.mesh.target_deltas.push_back(to_floats(d));
  node.weights = actor.weights;
}

// What the frame-by-frame correctives work from: the actor's clip, both neutrals (metres), the
// triangles, the transfer and the shapes.
struct CorrectiveSources {
  const gltf::Clip& actor;
  const Vertices& actor_neutral;
  const Vertices& creature_neutral;
  const Triangles& triangles;
  const DeformationTransfer& transfer;
  const RetargetShapes& shapes;
};

// Every frame's creature corrective dV on every vertex (frames x #V x 3, metres): transfer(B + dV) -
// transfer(B) (+ the lip-sync dV, whose largest vertex a frame goes to lip_largest).
std::vector<float> creature_frame_correctives(const CorrectiveSources& in, const std::string& actor_file,
                                              const ClipRetargetOptions& options, std::vector<double>& lip_largest) {
  const gltf::Clip& actor = in.actor;
  const Vertices& actor_neutral = in.actor_neutral;
  const Vertices& creature_neutral = in.creature_neutral;
  const DeformationTransfer& transfer = in.transfer;
  const std::vector<Vertices>& actor_deltas = in.shapes.actor_deltas;
  const std::vector<Vertices>& creature_deltas = in.shapes.creature_deltas;
  const auto vertex_count = static_cast<int>(actor.mesh.vertex_count());
  const size_t shape_count = actor.mesh.target_count();
  std::unique_ptr<gltf::ClipCorrectiveDecoder> decoder;
  std::vector<uint32_t> actor_vertices;
  if (actor.correctives.has_value()) {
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
    lip = std::make_unique<LipSyncDeformer>(actor_neutral / lip_unit_m, creature_neutral / lip_unit_m, in.triangles,
                                            *options.actor_description, options.lip, options.lip_end_points);
  }
  const int frames = actor.frame_count;
  const size_t floats = static_cast<size_t>(vertex_count) * 3;
  std::vector<float> full(static_cast<size_t>(frames) * floats);  // every frame's dV on every vertex
  lip_largest.assign(static_cast<size_t>(frames), 0.0);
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
  return full;
}

// The creature's corrective vertices: where some frame moves more than the threshold; their deltas
// stored raw in the node, and the largest corrective and lip-sync displacement in the result.
void keep_creature_correctives(const std::vector<float>& full, const std::vector<double>& lip_largest,
                               int vertex_count, int frames, const ClipRetargetOptions& options,
                               ClipRetargetResult& result) {
  const size_t floats = static_cast<size_t>(vertex_count) * 3;
  gltf::ClipNode& node = result.creature;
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
}

}  // namespace

ClipRetargetResult retarget_clip(const gltf::Clip& actor, const BlendshapeRig& creature, const std::string& actor_file,
                                 const std::string& creature_file, const ClipRetargetOptions& options) {
  const gltf::GltfMesh& mesh = actor.mesh;
  const auto vertex_count = static_cast<int>(mesh.vertex_count());
  const Triangles triangles = mesh_triangles(mesh);
  require_shared_topology(vertex_count, triangles, actor_file, creature.vertex_count(), creature.triangles,
                          creature_file);
  const std::vector<int> anchors = transfer_anchors(options, vertex_count, actor_file);

  ClipRetargetResult result;
  const auto start = Clock::now();
  const Vertices actor_neutral = to_vertices(mesh.positions);  // metres
  const Vertices creature_neutral = creature.neutral * creature.unit_m;
  const DeformationTransfer transfer(actor_neutral, creature_neutral, triangles, anchors);
  result.factor_s = seconds_since(start);

  const RetargetShapes shapes =
      retarget_shapes(mesh, creature, creature_neutral, transfer, creature_file, options.threads, result);
  fill_creature_node(result.creature, actor, creature_neutral, shapes.creature_deltas);

  // The correctives, frame by frame: transfer(B + dV) - transfer(B) (+ the lip-sync dV).
  if (!actor.correctives.has_value() && !options.lip_sync) return result;
  const auto correctives_start = Clock::now();
  std::vector<double> lip_largest;
  const std::vector<float> full = creature_frame_correctives(
      {actor, actor_neutral, creature_neutral, triangles, transfer, shapes}, actor_file, options, lip_largest);
  keep_creature_correctives(full, lip_largest, vertex_count, actor.frame_count, options, result);
  result.correctives_s = seconds_since(correctives_start);
  return result;
}

}  // namespace oris::importer
