// The lip-sync deformer (paper section 5.1): see lip_sync_deformer.h.
#include "oris/importer/retarget/lip_sync_deformer.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <utility>

#include "oris/importer/core/json_fields.h"
#include "oris/importer/core/atomic_file.h"
#include "oris/importer/rig/creature_sculpt.h"
#include "oris/importer/core/error_summary.h"
#include "oris/importer/core/input_error.h"
#include "oris/importer/solve/contour_correspondence.h"
#include "oris/importer/solve/corrective_solver.h"

namespace oris::importer {

namespace {

constexpr const char* kWho = "LipSyncDeformer";
constexpr const char* kFormat = "oris.lip_end_points";
constexpr int kVersion = 1;
constexpr double kMinHalf = 1e-3;  // the shortest half of a portion, in s

// A point of a chain at parameter s: (1 - t) V[a] + t V[b].
struct ChainPoint {
  int a = 0, b = 0;
  double t = 0.0;
};

ChainPoint point_at(const std::vector<int>& chain, const std::vector<double>& s, double at) {
  const size_t n = chain.size();
  if (at <= s.front()) return {chain.front(), chain.front(), 0.0};
  if (at >= s.back()) return {chain.back(), chain.back(), 0.0};
  size_t i = 0;
  while (i + 2 < n && s[i + 1] < at) ++i;
  const double span = s[i + 1] - s[i];
  const double t = span > 0.0 ? std::clamp((at - s[i]) / span, 0.0, 1.0) : 0.0;
  return {chain[i], chain[i + 1], t};
}

Eigen::Vector3d evaluate(const Vertices& V, const ChainPoint& p) {
  return (1.0 - p.t) * V.row(p.a).transpose() + p.t * V.row(p.b).transpose();
}

}  // namespace

// One constrained sample: the skin point g = V[self] - other(s) (sign +1: self on the upper chain, so g is
// upper minus lower; sign -1: self on the lower chain, the skin point is other - self = upper minus lower).
struct LipSample {
  int self = 0;
  ChainPoint other;
  double s = 0.0;  // creature contour parameter
  double sign = 1.0;
};

struct LipSyncDeformer::Impl {
  int vertex_count = 0;
  LipSyncOptions options;
  std::vector<int> upper, lower;             // the inner lip chains (shared by both meshes)
  std::vector<double> s_upper_c, s_lower_c;  // s on the creature neutral
  std::vector<double> s_upper_a, s_lower_a;  // s on the actor neutral
  Vertices actor_neutral, creature_neutral;
  std::vector<LipSample> samples;  // every chain vertex not shared by both chains
  LipPortion threshold;
  std::vector<LipEndPoints> overrides;  // sorted by frame
  std::unique_ptr<CorrectiveSolver> solver;

  // g(s) = U(s) - L(s) on V with the given parameterization.
  Eigen::Vector3d gap(const Vertices& V, const std::vector<double>& su, const std::vector<double>& sl, double s) const {
    return evaluate(V, point_at(upper, su, s)) - evaluate(V, point_at(lower, sl, s));
  }
  Eigen::Vector3d creature_gap(const Vertices& V, double s) const { return gap(V, s_upper_c, s_lower_c, s); }
  Eigen::Vector3d actor_gap(const Vertices& V, double s) const { return gap(V, s_upper_a, s_lower_a, s); }
  Eigen::Vector3d sample_gap(const Vertices& V, const LipSample& k) const {
    return k.sign * (V.row(k.self).transpose() - evaluate(V, k.other));
  }

  LipPortion portion(int frame) const {
    for (const LipEndPoints& o : overrides)
      if (frame >= o.frame && frame <= o.last_frame) return {o.s_start, o.s_end};
    return threshold;
  }
};

namespace {

bool inside(const LipPortion& p, double s) { return s >= p.s_start && s <= p.s_end; }

// Creature s in the portion -> actor s: [s_start, 0.5] -> [0, 0.5] and [0.5, s_end] -> [0.5, 1].
double actor_parameter(const LipPortion& p, double s) {
  if (s <= 0.5) return 0.5 * (s - p.s_start) / (0.5 - p.s_start);
  return 0.5 + 0.5 * (s - 0.5) / (p.s_end - 0.5);
}

void check_end_points(const LipEndPoints& e, const std::string& file, const std::string& path) {
  if (!(e.s_start >= 0.0 && e.s_start <= 0.5 - kMinHalf))
    throw InputError(file, json::member_path(path, "s_start"),
                     "expected a contour parameter in [0, 0.5), got " + message_number(e.s_start));
  if (!(e.s_end >= 0.5 + kMinHalf && e.s_end <= 1.0))
    throw InputError(file, json::member_path(path, "s_end"),
                     "expected a contour parameter in (0.5, 1], got " + message_number(e.s_end));
  if (e.last_frame < e.frame)
    throw InputError(
        file, json::member_path(path, "last_frame"),
        "expected last_frame >= frame (" + std::to_string(e.frame) + "), got " + std::to_string(e.last_frame));
}

void check_no_overlap(std::vector<LipEndPoints>& overrides, const std::string& file) {
  std::vector<size_t> order(overrides.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return overrides[a].frame < overrides[b].frame; });
  for (size_t k = 1; k < order.size(); ++k)
    if (overrides[order[k]].frame <= overrides[order[k - 1]].last_frame)
      throw InputError(file, json::member_path(json::element_path("frames", order[k]), "frame"),
                       "expected frame ranges that do not overlap: frame " + std::to_string(overrides[order[k]].frame) +
                           " is already in frames[" + std::to_string(order[k - 1]) + "]");
  std::vector<LipEndPoints> sorted;
  for (size_t i : order) sorted.push_back(overrides[i]);
  overrides = std::move(sorted);
}

// s where the creature's upper chain, walking from the middle towards `step` (-1: s = 0, +1: s = 1), first
// reaches lateral distance `limit` from the mouth centre (along `axis`); 0 or 1 when it never does.
double threshold_end(const Vertices& V, const std::vector<int>& chain, const std::vector<double>& s, int middle,
                     const Eigen::Vector3d& centre, const Eigen::Vector3d& axis, double limit, int step) {
  const int n = static_cast<int>(chain.size());
  const auto lateral = [&](int i) {
    return std::abs((V.row(chain[static_cast<size_t>(i)]).transpose() - centre).dot(axis));
  };
  for (int i = middle; i + step >= 0 && i + step < n; i += step) {
    const double a = lateral(i), b = lateral(i + step);
    if (b > limit) {
      const double si = s[static_cast<size_t>(i)], sj = s[static_cast<size_t>(i + step)];
      if (a >= limit) return si;
      return si + (sj - si) * (limit - a) / (b - a);
    }
  }
  return step < 0 ? 0.0 : 1.0;
}

}  // namespace

std::vector<LipEndPoints> read_lip_end_points(const std::string& path) {
  const std::string text = read_file(path);
  const nlohmann::json doc = json::parse_json(text, path);
  const json::JsonField root(doc, path, "");
  json::check_header(root, kFormat, kVersion);
  const json::JsonField frames = root.required("frames");
  frames.expect_array();
  std::vector<LipEndPoints> out;
  for (size_t i = 0; i < frames.array_size(); ++i) {
    const json::JsonField f = frames.element(i);
    f.expect_object();
    LipEndPoints e;
    e.frame = f.required("frame").as_nonnegative_int();
    e.last_frame = e.frame;
    if (auto last = f.optional("last_frame")) e.last_frame = last->as_nonnegative_int();
    e.s_start = f.required("s_start").as_double();
    e.s_end = f.required("s_end").as_double();
    check_end_points(e, path, f.path());
    out.push_back(e);
  }
  check_no_overlap(out, path);
  return out;
}

LipSyncDeformer::LipSyncDeformer(const Vertices& actor_neutral, const Vertices& creature_neutral,
                                 const Triangles& triangles, const RigDescription& actor_description,
                                 const LipSyncOptions& options, std::vector<LipEndPoints> overrides)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  if (actor_neutral.rows() != creature_neutral.rows())
    throw InputError(kWho, "creature_neutral",
                     "expected the actor's " + std::to_string(actor_neutral.rows()) + " vertices, got " +
                         std::to_string(creature_neutral.rows()));
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(options.threshold))
    throw InputError(kWho, "threshold", "expected a ratio > 0, got " + message_number(options.threshold));
  if (!positive(options.laplacian_weight))
    throw InputError(kWho, "laplacian_weight",
                     "expected a weight > 0, got " + message_number(options.laplacian_weight));
  if (!(std::isfinite(options.talking_weight) && options.talking_weight >= 0.0))
    throw InputError(kWho, "talking_weight", "expected a weight >= 0, got " + message_number(options.talking_weight));
  if (!(std::isfinite(options.sealed_weight) && options.sealed_weight >= 0.0))
    throw InputError(kWho, "sealed_weight", "expected a weight >= 0, got " + message_number(options.sealed_weight));
  for (size_t i = 0; i < overrides.size(); ++i)
    check_end_points(overrides[i], "lip end points", json::element_path("frames", i));
  check_no_overlap(overrides, "lip end points");

  m.vertex_count = static_cast<int>(creature_neutral.rows());
  m.options = options;
  m.overrides = std::move(overrides);
  m.actor_neutral = actor_neutral;
  m.creature_neutral = creature_neutral;

  const MouthCorners actor_mouth = find_mouth_corners(actor_neutral, actor_description, "rig description");
  const size_t c = static_cast<size_t>(actor_mouth.candidate);
  const ContourCandidate& up = actor_description.contours.at("lip_upper").candidates.at(c);
  const ContourCandidate& low = actor_description.contours.at("lip_lower").candidates.at(c);
  m.upper = up.vertices;
  m.lower = low.vertices;
  m.s_upper_c = chain_parameter(creature_neutral, up);
  m.s_lower_c = chain_parameter(creature_neutral, low);
  m.s_upper_a = chain_parameter(actor_neutral, up);
  m.s_lower_a = chain_parameter(actor_neutral, low);

  // The threshold's talking portion on the creature neutral.
  const Eigen::Vector3d minus = creature_neutral.row(m.upper.front()), plus = creature_neutral.row(m.upper.back());
  const Eigen::Vector3d centre = 0.5 * (minus + plus);
  const Eigen::Vector3d axis = (plus - minus).normalized();
  const double limit = options.threshold * 0.5 * actor_mouth.distance;
  int middle = 0;
  for (size_t i = 0; i < m.s_upper_c.size(); ++i)
    if (std::abs(m.s_upper_c[i] - 0.5) < std::abs(m.s_upper_c[static_cast<size_t>(middle)] - 0.5))
      middle = static_cast<int>(i);
  m.threshold.s_start =
      std::min(threshold_end(creature_neutral, m.upper, m.s_upper_c, middle, centre, axis, limit, -1), 0.5 - kMinHalf);
  m.threshold.s_end =
      std::max(threshold_end(creature_neutral, m.upper, m.s_upper_c, middle, centre, axis, limit, +1), 0.5 + kMinHalf);

  // Samples: every chain vertex against the other chain's point at its s (vertices the chains share,
  // the corners, have no gap to constrain).
  const std::set<int> upper_set(m.upper.begin(), m.upper.end()), lower_set(m.lower.begin(), m.lower.end());
  for (size_t i = 0; i < m.upper.size(); ++i)
    if (!lower_set.count(m.upper[i]))
      m.samples.push_back({m.upper[i], point_at(m.lower, m.s_lower_c, m.s_upper_c[i]), m.s_upper_c[i], 1.0});
  for (size_t i = 0; i < m.lower.size(); ++i)
    if (!upper_set.count(m.lower[i]))
      m.samples.push_back({m.lower[i], point_at(m.upper, m.s_upper_c, m.s_lower_c[i]), m.s_lower_c[i], -1.0});

  // The solve's region: the mouth region (else the corrective vertices, else all) plus its one-ring, the
  // ring and the description's fixed border held at dV = 0.
  std::vector<char> in_region(static_cast<size_t>(m.vertex_count), 0);
  const auto region = actor_description.regions.find("mouth");
  if (region != actor_description.regions.end() && !region->second.empty()) {
    for (int v : region->second)
      if (v >= 0 && v < m.vertex_count) in_region[static_cast<size_t>(v)] = 1;
  } else if (actor_description.corrective_vertices) {
    for (int v : *actor_description.corrective_vertices)
      if (v >= 0 && v < m.vertex_count) in_region[static_cast<size_t>(v)] = 1;
  } else {
    std::fill(in_region.begin(), in_region.end(), 1);
  }
  for (int v : m.upper) in_region[static_cast<size_t>(v)] = 1;
  for (int v : m.lower) in_region[static_cast<size_t>(v)] = 1;
  std::vector<char> ring(static_cast<size_t>(m.vertex_count), 0);
  for (Eigen::Index f = 0; f < triangles.rows(); ++f) {
    bool any = false;
    for (int k = 0; k < 3; ++k) {
      const int v = triangles(f, k);
      if (v < 0 || v >= m.vertex_count)
        throw InputError(kWho, "triangles[" + std::to_string(f) + "]",
                         "expected vertex indices below " + std::to_string(m.vertex_count));
      any = any || in_region[static_cast<size_t>(v)];
    }
    if (any)
      for (int k = 0; k < 3; ++k)
        if (!in_region[static_cast<size_t>(triangles(f, k))]) ring[static_cast<size_t>(triangles(f, k))] = 1;
  }
  std::vector<int> corrective, fixed = actor_description.fixed_vertices;
  for (int v = 0; v < m.vertex_count; ++v) {
    if (in_region[static_cast<size_t>(v)] || ring[static_cast<size_t>(v)]) corrective.push_back(v);
    if (ring[static_cast<size_t>(v)]) fixed.push_back(v);
  }
  std::vector<int> hint(m.upper);
  hint.insert(hint.end(), m.lower.begin(), m.lower.end());
  m.solver = std::make_unique<CorrectiveSolver>(creature_neutral, triangles, corrective, fixed,
                                                options.laplacian_weight, hint);
}

LipSyncDeformer::~LipSyncDeformer() = default;

Vertices LipSyncDeformer::deform(const Vertices& actor_pose, const Vertices& creature_pose, int frame) const {
  const Impl& m = *impl_;
  if (actor_pose.rows() != m.vertex_count)
    throw InputError(
        kWho, "actor_pose",
        "expected " + std::to_string(m.vertex_count) + " vertices, got " + std::to_string(actor_pose.rows()));
  if (creature_pose.rows() != m.vertex_count)
    throw InputError(
        kWho, "creature_pose",
        "expected " + std::to_string(m.vertex_count) + " vertices, got " + std::to_string(creature_pose.rows()));
  const LipPortion p = m.portion(frame);
  std::vector<PointConstraint> constraints;
  constraints.reserve(m.samples.size());
  for (const LipSample& k : m.samples) {
    // Target of g_C(s): the creature neutral's gap plus, on the talking portion, the actor's opening at
    // the corresponding s' (both relative to their neutrals, so the rest pose asks for no change).
    Eigen::Vector3d target = m.creature_gap(m.creature_neutral, k.s);
    double omega = m.options.sealed_weight;
    if (inside(p, k.s)) {
      // The direction: the creature's rest gap moved as the actor's moved; the length: the creature's
      // rest distance plus the actor's opening (distance beyond rest), so |g_C| - |g_C0| = |g_A| - |g_A0|
      // even where the two rest gaps differ in length or direction.
      const double sa = actor_parameter(p, k.s);
      const Eigen::Vector3d actor_gap = m.actor_gap(actor_pose, sa), actor_rest = m.actor_gap(m.actor_neutral, sa);
      const Eigen::Vector3d moved = target + (actor_gap - actor_rest);
      const double length = std::max(0.0, target.norm() + actor_gap.norm() - actor_rest.norm());
      const double moved_length = moved.norm();
      target = moved_length > 0.0 ? Eigen::Vector3d(moved * (length / moved_length)) : moved;
      omega = m.options.talking_weight;
    }
    // The skin point sign * (V[self] - (1 - t) V[a] - t V[b]) (equal indices merge in the solver).
    PointConstraint c = point_constraint({k.self, k.other.a, k.other.b},
                                         {k.sign, -k.sign * (1.0 - k.other.t), -k.sign * k.other.t}, target, omega);
    constraints.push_back(c);
  }
  return m.solver->solve(creature_pose, constraints);
}

LipPortion LipSyncDeformer::portion(int frame) const { return impl_->portion(frame); }
LipPortion LipSyncDeformer::threshold_portion() const { return impl_->threshold; }

namespace {

void summarize(std::vector<double> v, double& mean, double& p99, double& max) {
  const ErrorSummary s = summarize_errors(v);
  mean = s.mean;
  p99 = s.p99;
  max = s.max;
}

void recompute(LipSyncMetrics& m) {
  summarize(m.talking_errors, m.talking_mean, m.talking_p99, m.talking_max);
  summarize(m.sealed_errors, m.sealed_mean, m.sealed_p99, m.sealed_max);
}

}  // namespace

void LipSyncMetrics::add(const LipSyncMetrics& other) {
  talking_errors.insert(talking_errors.end(), other.talking_errors.begin(), other.talking_errors.end());
  sealed_errors.insert(sealed_errors.end(), other.sealed_errors.begin(), other.sealed_errors.end());
  recompute(*this);
}

LipSyncMetrics measure_lip_sync(const LipSyncDeformer& deformer, const Vertices& actor_pose,
                                const Vertices& creature_pose, int frame) {
  const LipSyncDeformer::Impl& m = *deformer.impl_;
  if (actor_pose.rows() != m.vertex_count || creature_pose.rows() != m.vertex_count)
    throw InputError(kWho, "measure_lip_sync", "expected poses of " + std::to_string(m.vertex_count) + " vertices");
  const LipPortion p = m.portion(frame);
  LipSyncMetrics out;
  for (const LipSample& k : m.samples) {
    const Eigen::Vector3d g = m.sample_gap(creature_pose, k), g0 = m.sample_gap(m.creature_neutral, k);
    if (inside(p, k.s)) {
      const double sa = actor_parameter(p, k.s);
      const double actor_opening = m.actor_gap(actor_pose, sa).norm() - m.actor_gap(m.actor_neutral, sa).norm();
      out.talking_errors.push_back(std::abs((g.norm() - g0.norm()) - actor_opening));
    } else {
      out.sealed_errors.push_back((g - g0).norm());
    }
  }
  recompute(out);
  return out;
}

}  // namespace oris::importer
