#include "oris/importer/rig/creature_sculpt.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "oris/importer/core/input_error.h"

namespace oris::importer {

namespace {

// 3t^2 - 2t^3 on [0, 1], clamped outside: 0 at t <= 0, 1 at t >= 1, C1.
double smoothstep(double t) {
  t = std::clamp(t, 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

// Mean distance from each vertex of `from` to the nearest vertex of `to`, rig units.
double mean_chain_gap(const Vertices& V, const std::vector<int>& from, const std::vector<int>& to) {
  double sum = 0.0;
  for (int a : from) {
    double nearest = std::numeric_limits<double>::infinity();
    for (int b : to) nearest = std::min(nearest, (V.row(a) - V.row(b)).norm());
    sum += nearest;
  }
  return sum / static_cast<double>(from.size());
}

}  // namespace

MouthCorners find_mouth_corners(const Vertices& neutral, const RigDescription& desc,
                                const std::string& path_for_errors) {
  const auto upper = desc.contours.find("lip_upper"), lower = desc.contours.find("lip_lower");
  if (upper == desc.contours.end() || lower == desc.contours.end())
    throw InputError(path_for_errors, "contours", "expected lip_upper and lip_lower contours to find the mouth");
  const size_t count = std::min(upper->second.candidates.size(), lower->second.candidates.size());
  const auto vertex_ok = [&](int v) { return v >= 0 && v < neutral.rows(); };
  MouthCorners best;
  double best_gap = std::numeric_limits<double>::infinity();
  for (size_t c = 0; c < count; ++c) {
    const std::vector<int>& up = upper->second.candidates[c].vertices;
    const std::vector<int>& low = lower->second.candidates[c].vertices;
    if (up.size() < 2 || low.size() < 2) continue;
    if (!std::all_of(up.begin(), up.end(), vertex_ok) || !std::all_of(low.begin(), low.end(), vertex_ok))
      throw InputError(path_for_errors, "contours.lip_upper.candidates[" + std::to_string(c) + "]",
                       "expected vertex indices below " + std::to_string(neutral.rows()));
    // Drop the shared corners from the gap: they meet by construction.
    const std::vector<int> up_inner(up.begin() + 1, up.end() - 1), low_inner(low.begin() + 1, low.end() - 1);
    const double gap = up_inner.empty() || low_inner.empty() ? std::numeric_limits<double>::infinity()
                                                             : mean_chain_gap(neutral, up_inner, low_inner);
    if (best.candidate < 0 || gap < best_gap) {
      best_gap = gap;
      best.candidate = static_cast<int>(c);
      best.minus_x = up.front();
      best.plus_x = up.back();
    }
  }
  if (best.candidate < 0)
    throw InputError(path_for_errors, "contours.lip_upper",
                     "expected a lip candidate pair of at least 2 vertices each");
  const Eigen::Vector3d a = neutral.row(best.minus_x), b = neutral.row(best.plus_x);
  best.center = 0.5 * (a + b);
  best.distance = (b - a).norm();
  if (!(b.x() - a.x() > 0.5 * best.distance))
    throw InputError(path_for_errors, "contours.lip_upper.candidates[" + std::to_string(best.candidate) + "]",
                     "expected the lip chains to run from the -X mouth corner to the +X one");
  return best;
}

double mouth_corner_distance(const Vertices& pose, const MouthCorners& corners) {
  return (pose.row(corners.plus_x) - pose.row(corners.minus_x)).norm();
}

Eigen::Vector3d WideMouthWarp::apply(const Eigen::Vector3d& p) const {
  Eigen::Vector3d q = p;
  // 1. The sideways stretch, in cylindrical coordinates around the vertical axis behind the mouth.
  const double ax = mouth_center.x(), az = mouth_center.z() - axis_depth;
  const double dx = p.x() - ax, dz = p.z() - az;
  const double radius = std::hypot(dx, dz);
  const double corner_angle = std::atan2(half_width, axis_depth);
  const double angle = std::atan2(dx, dz);  // 0 straight ahead (+Z), positive towards +X
  const double u = std::abs(angle) / corner_angle;
  const double near_axis = smoothstep((radius / std::hypot(half_width, axis_depth) - 0.25) / 0.25);
  const double dy = std::abs(p.y() - mouth_center.y());
  const double height = 1.0 - smoothstep((dy - height_full) / (height_falloff - height_full));
  const double ease = 1.0 - smoothstep((u - 1.0) / (falloff - 1.0));  // 1 within the corners, 0 past falloff
  const double new_angle = angle + height * near_axis * (stretch - 1.0) * angle * ease;
  if (new_angle != angle) {
    q.x() = ax + radius * std::sin(new_angle);
    q.z() = az + radius * std::cos(new_angle);
  }
  // 2. The snout: a bump in (x, y), pushing along +Z what lies in front of the axis.
  const double rx = (q.x() - snout_center.x()) / snout_radius_x;
  const double ry = (q.y() - snout_center.y()) / (q.y() >= snout_center.y() ? snout_radius_up : snout_radius_down);
  const double r2 = rx * rx + ry * ry;
  if (r2 < 1.0) {
    const double bump = (1.0 - r2) * (1.0 - r2);
    const double in_front = smoothstep((q.z() - az + half_width) / (2.0 * half_width));
    q.z() += snout_forward * bump * in_front;
  }
  return q;
}

Vertices WideMouthWarp::apply(const Vertices& points) const {
  Vertices out(points.rows(), 3);
  for (Eigen::Index v = 0; v < points.rows(); ++v) out.row(v) = apply(Eigen::Vector3d(points.row(v))).transpose();
  return out;
}

CreatureSculpt sculpt_wide_mouth(const Vertices& actor_neutral, const RigDescription& desc,
                                 const std::string& path_for_errors, const WideMouthOptions& options) {
  if (!(options.mouth_ratio >= 1.0 && options.mouth_ratio <= 2.0))
    throw InputError(path_for_errors, "mouth ratio",
                     "expected a mouth ratio in [1, 2], got " + message_number(options.mouth_ratio));
  CreatureSculpt out;
  out.actor_mouth = find_mouth_corners(actor_neutral, desc, path_for_errors);
  const MouthCorners& mouth = out.actor_mouth;
  const double w = 0.5 * mouth.distance;

  // The eyes' height bounds the snout from above; without corneas assume a human face's proportions.
  double mouth_to_eyes = 2.8 * w;
  if (!desc.eyes.empty()) {
    double eye_y = 0.0;
    for (const auto& [side, cornea] : desc.eyes) eye_y += cornea.center.y();
    eye_y /= static_cast<double>(desc.eyes.size());
    if (eye_y - mouth.center.y() > w) mouth_to_eyes = eye_y - mouth.center.y();
  }

  WideMouthWarp warp;
  warp.mouth_center = mouth.center;
  warp.half_width = w;
  warp.axis_depth = 3.0 * w;
  warp.falloff = 4.0;
  warp.height_full = 0.6 * w;
  warp.height_falloff = 2.5 * w;
  warp.snout_center = Eigen::Vector3d(mouth.center.x(), mouth.center.y() + 0.35 * mouth_to_eyes, 0.0);
  warp.snout_forward = options.snout_forward * w;
  warp.snout_radius_x = 1.3 * options.mouth_ratio * w;
  warp.snout_radius_up = 0.45 * mouth_to_eyes;            // up to 0.2 of it below the eyes' centres
  warp.snout_radius_down = (0.35 + 0.7) * mouth_to_eyes;  // down to 0.7 of it below the mouth (the chin)

  // The stretch whose measured corner ratio meets the wanted one: the ratio grows with the stretch.
  const Eigen::Vector3d corner_a = actor_neutral.row(mouth.minus_x), corner_b = actor_neutral.row(mouth.plus_x);
  const auto ratio_of = [&](double stretch) {
    WideMouthWarp trial = warp;
    trial.stretch = stretch;
    return (trial.apply(corner_b) - trial.apply(corner_a)).norm() / mouth.distance;
  };
  double lo = 1.0, hi = 1.9;  // the warp stays monotone below 1.92 (falloff 4)
  if (ratio_of(hi) <= options.mouth_ratio) {
    lo = hi;
  } else {
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (lo + hi);
      (ratio_of(mid) < options.mouth_ratio ? lo : hi) = mid;
    }
  }
  warp.stretch = lo;
  out.warp = warp;
  out.neutral = warp.apply(actor_neutral);
  out.mouth_ratio = mouth_corner_distance(out.neutral, mouth) / mouth.distance;
  if (!out.neutral.allFinite())
    throw InputError(path_for_errors, "neutral", "expected a finite actor neutral to sculpt the creature from");
  return out;
}

}  // namespace oris::importer
