// A deterministic two-node runtime::Clip made in memory from the procedural rig, for the GPU path and
// the golden render tests: "actor" (the procedural face, metres) and "creature" (its wide-mouth sculpt,
// creature_sculpt.h, with every shape deformation-transferred onto it), both driven by the same weight
// track (smooth curves on a handful of shapes, the rest 0) and raw correctives on the mouth region (a
// few mm forward and sideways, changing with the frame). Frames 100 .. 123 at 30 fps, time origin 100.
#pragma once

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "oris/importer/rig/creature_sculpt.h"
#include "oris/importer/retarget/deformation_transfer.h"
#include "oris/runtime/clip.h"
#include "procedural_setup.h"

namespace oris::test {

using namespace oris::importer;  // test helpers speak the importer's types

constexpr int kRuntimeClipStartFrame = 100, kRuntimeClipFrames = 24;

// The animated shapes: name, peak weight, phase (cycles), cycles over the clip.
struct AnimatedShape {
  const char* name;
  double peak, phase, cycles;
};
inline const std::vector<AnimatedShape>& animated_shapes() {
  static const std::vector<AnimatedShape> shapes = {
      {"jawOpen", 0.8, 0.0, 1.0},       {"mouthSmile_L", 0.7, 0.25, 1.0}, {"mouthSmile_R", 0.5, 0.4, 1.0},
      {"eyeBlink_L", 1.0, 0.1, 2.0},    {"eyeBlink_R", 1.0, 0.1, 2.0},    {"browInnerUp", 0.6, 0.6, 1.0},
      {"mouthFunnel", 0.5, 0.5, 1.5},   {"cheekPuff", 0.4, 0.8, 1.0},
  };
  return shapes;
}

// Weight of `shape` on sample i: peak x (1 - cos(2 pi (cycles i / frames + phase))) / 2.
inline float animated_weight(const AnimatedShape& s, int i) {
  const double t = s.cycles * double(i) / kRuntimeClipFrames + s.phase;
  return float(s.peak * 0.5 * (1.0 - std::cos(2.0 * 3.14159265358979323846 * t)));
}

inline runtime::NodeData procedural_runtime_node(const std::string& name, const importer::Vertices& neutral,
                                                 const importer::BlendshapeRig& shapes_rig, const importer::RigDescription& desc,
                                                 const runtime::ClipData& clip) {
  const double m = shapes_rig.unit_m;
  runtime::NodeData node;
  node.name = name;
  for (Eigen::Index v = 0; v < neutral.rows(); ++v)
    for (int c = 0; c < 3; ++c) node.positions.push_back(float(neutral(v, c) * m));
  for (Eigen::Index f = 0; f < shapes_rig.triangles.rows(); ++f)
    for (int c = 0; c < 3; ++c) node.triangles.push_back(uint32_t(shapes_rig.triangles(f, c)));
  std::vector<std::vector<float>> dense;
  for (const importer::Vertices& d : shapes_rig.deltas) {
    std::vector<float> t(size_t(d.rows()) * 3);
    for (Eigen::Index v = 0; v < d.rows(); ++v)
      for (int c = 0; c < 3; ++c) t[size_t(v) * 3 + size_t(c)] = float(d(v, c) * m);
    dense.push_back(std::move(t));
  }
  node.targets = runtime::sparse_morph_targets(shapes_rig.shape_names, dense);

  const size_t nt = shapes_rig.deltas.size();
  node.weights.interpolation = runtime::Interpolation::kLinear;
  for (int i = 0; i < clip.frame_count; ++i) {
    node.weights.times.push_back(float((clip.start_frame + i - clip.time_origin_frame) / clip.fps));
    std::vector<float> w(nt, 0.0f);
    for (const AnimatedShape& s : animated_shapes()) {
      const int k = shapes_rig.find_shape(s.name);
      if (k >= 0) w[size_t(k)] = animated_weight(s, i);
    }
    node.weights.values.insert(node.weights.values.end(), w.begin(), w.end());
  }

  // Raw correctives on the mouth region: up to 3 mm forward and 1.5 mm sideways, fading away from
  // the region's centre, their size following a curve of their own.
  std::vector<int> mouth = desc.regions.at("mouth");
  std::sort(mouth.begin(), mouth.end());
  mouth.erase(std::unique(mouth.begin(), mouth.end()), mouth.end());
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (int v : mouth) centre += neutral.row(v).transpose();
  centre /= double(mouth.size());
  double radius = 0;
  for (int v : mouth) radius = std::max(radius, (neutral.row(v).transpose() - centre).norm());
  for (int v : mouth) node.correctives.vertices.push_back(uint32_t(v));
  for (int i = 0; i < clip.frame_count; ++i) {
    const double a = std::sin(2.0 * 3.14159265358979323846 * (i + 0.5) / kRuntimeClipFrames);
    for (int v : mouth) {
      const Eigen::Vector3d p = neutral.row(v).transpose();
      const double falloff = 1.0 - (p - centre).norm() / (radius * 1.0001);
      const double side = (p.x() - centre.x()) / radius;
      node.correctives.raw.push_back(float(0.0015 * a * side * falloff));
      node.correctives.raw.push_back(0.0f);
      node.correctives.raw.push_back(float(0.003 * a * falloff));
    }
  }
  return node;
}

// The clip (built once per test program: the creature's deformation transfer is the slow part).
inline std::shared_ptr<const runtime::Clip> procedural_runtime_clip() {
  static const std::shared_ptr<const runtime::Clip> clip = [] {
    const ProceduralSetup& s = procedural_setup();
    runtime::ClipData data;
    data.fps = 30.0;
    data.time_origin_frame = kRuntimeClipStartFrame;
    data.start_frame = kRuntimeClipStartFrame;
    data.frame_count = kRuntimeClipFrames;
    data.nodes.push_back(procedural_runtime_node("actor", s.rig.neutral, s.rig, s.desc, data));
    const CreatureSculpt sculpt = sculpt_wide_mouth(s.rig.neutral, s.desc, "procedural");
    const importer::BlendshapeRig creature = transfer_blendshapes(s.rig, sculpt.neutral, s.desc.fixed_vertices);
    data.nodes.push_back(procedural_runtime_node("creature", creature.neutral, creature, s.desc, data));
    std::string error;
    std::shared_ptr<const runtime::Clip> c = runtime::Clip::create(std::move(data), &error);
    if (!c) throw std::runtime_error("procedural_runtime_clip: " + error);
    return c;
  }();
  return clip;
}

}  // namespace oris::test
