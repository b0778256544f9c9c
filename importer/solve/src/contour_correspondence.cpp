#include "oris/importer/solve/contour_correspondence.h"

#include <stdexcept>

#include <algorithm>
#include <cmath>
#include <limits>

#include "oris/importer/core/input_error.h"
#include "oris/importer/core/triangulate.h"

namespace oris::importer {

namespace {

// s from a .. b of chain[i0 .. i1] by arc length on `neutral` (evenly by index when it has no length).
void parameterize_part(const Vertices& neutral, const std::vector<int>& chain, size_t i0, size_t i1, double a, double b,
                       std::vector<double>& s) {
  std::vector<double> length(i1 - i0 + 1, 0.0);
  for (size_t i = i0 + 1; i <= i1; ++i)
    length[i - i0] = length[i - i0 - 1] + (neutral.row(chain[i]) - neutral.row(chain[i - 1])).norm();
  const double total = length.back();
  for (size_t i = i0; i <= i1; ++i) {
    const double f = total > 0.0 ? length[i - i0] / total
                                 : (i1 > i0 ? static_cast<double>(i - i0) / static_cast<double>(i1 - i0) : 0.0);
    s[i] = a + (b - a) * f;
  }
}

}  // namespace

std::vector<double> chain_parameter(const Vertices& neutral, const ContourCandidate& candidate) {
  const std::vector<int>& chain = candidate.vertices;
  std::vector<double> s(chain.size(), 0.0);
  if (chain.size() < 2) return s;
  const size_t last = chain.size() - 1;
  if (candidate.middle > 0 && static_cast<size_t>(candidate.middle) < last) {
    const size_t m = static_cast<size_t>(candidate.middle);
    parameterize_part(neutral, chain, 0, m, 0.0, 0.5, s);
    parameterize_part(neutral, chain, m, last, 0.5, 1.0, s);
  } else {
    parameterize_part(neutral, chain, 0, last, 0.0, 1.0, s);
  }
  return s;
}

std::array<int, 2> sub_chain_range(std::span<const double> s, std::array<double, 2> span) {
  constexpr double eps = 1e-9;
  const int n = static_cast<int>(s.size());
  int first = -1, last = -1;
  for (int i = 0; i < n; ++i)
    if (s[static_cast<size_t>(i)] >= span[0] - eps && s[static_cast<size_t>(i)] <= span[1] + eps) {
      if (first < 0) first = i;
      last = i;
    }
  if (first >= 0 && last > first) return {first, last};
  // Too short a span: the vertices bracketing it.
  int lo = 0, hi = n - 1;
  for (int i = 0; i < n; ++i)
    if (s[static_cast<size_t>(i)] <= span[0] + eps) lo = i;
  for (int i = n - 1; i >= 0; --i)
    if (s[static_cast<size_t>(i)] >= span[1] - eps) hi = i;
  if (hi <= lo) hi = std::min(lo + 1, n - 1), lo = std::max(0, hi - 1);
  return {lo, hi};
}

ContourSetup make_contour_setup(const Vertices& neutral, const Triangles& F, const RigDescription& desc) {
  ContourSetup setup;
  setup.topology = silhouette_topology(F);
  for (const auto& [name, contour] : desc.contours) {
    std::vector<CandidateParameter>& out = setup.contours[name];
    for (const ContourCandidate& c : contour.candidates) out.push_back({c.vertices, chain_parameter(neutral, c)});
    setup.eye[name] = contour.eye;
  }
  return setup;
}

int choose_candidate(const ContourSetup& setup, const std::string& contour, const Vertices& V, const Eigen::Vector3d& C,
                     std::array<double, 2> span, int previous, int* silhouette_edges) {
  auto it = setup.contours.find(contour);
  if (it == setup.contours.end() || it->second.empty()) return -1;
  int best = -1, best_count = -1;
  for (size_t k = 0; k < it->second.size(); ++k) {
    const CandidateParameter& c = it->second[k];
    const std::array<int, 2> r = sub_chain_range(c.s, span);
    const std::span<const int> part(c.vertices.data() + r[0], static_cast<size_t>(r[1] - r[0] + 1));
    const int count = count_silhouette_edges(setup.topology, V, C, part);
    const int index = static_cast<int>(k);
    if (count > best_count || (count == best_count && index == previous)) best = index, best_count = count;
  }
  if (silhouette_edges) *silhouette_edges = best_count;
  return best;
}

double closest_arc_length(const Eigen::MatrixXd& curve, const Eigen::VectorXd& p) {
  double best_d2 = std::numeric_limits<double>::infinity(), best_t = 0.0, walked = 0.0;
  for (Eigen::Index i = 0; i + 1 < curve.rows(); ++i) {
    const Eigen::VectorXd a = curve.row(i).transpose(), ab = curve.row(i + 1).transpose() - a;
    const double len2 = ab.squaredNorm(), len = std::sqrt(len2);
    const double f = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const double d2 = (a + f * ab - p).squaredNorm();
    if (d2 < best_d2) best_d2 = d2, best_t = walked + f * len;
    walked += len;
  }
  return best_t;
}

Eigen::VectorXd point_at_arc_length(const Eigen::MatrixXd& curve, double t) {
  double walked = 0.0;
  for (Eigen::Index i = 0; i + 1 < curve.rows(); ++i) {
    const double len = (curve.row(i + 1) - curve.row(i)).norm();
    if (t <= walked + len && len > 0.0) {
      const double f = std::clamp((t - walked) / len, 0.0, 1.0);
      return ((1.0 - f) * curve.row(i) + f * curve.row(i + 1)).transpose();
    }
    walked += len;
  }
  return t <= 0.0 ? curve.row(0).transpose() : curve.row(curve.rows() - 1).transpose();
}

Eigen::MatrixXd arc_length_correspondence(const Eigen::MatrixXd& chain, const Eigen::MatrixXd& curve) {
  const Eigen::Index m = chain.rows();
  Eigen::MatrixXd out(m, chain.cols());
  if (m == 0) return out;
  const double t0 = closest_arc_length(curve, chain.row(0).transpose());
  const double t1 = closest_arc_length(curve, chain.row(m - 1).transpose());
  std::vector<double> length(static_cast<size_t>(m), 0.0);
  for (Eigen::Index i = 1; i < m; ++i)
    length[static_cast<size_t>(i)] = length[static_cast<size_t>(i - 1)] + (chain.row(i) - chain.row(i - 1)).norm();
  const double total = length.back();
  for (Eigen::Index i = 0; i < m; ++i) {
    const double f = m == 1 ? 0.0
                     : total > 0.0 ? length[static_cast<size_t>(i)] / total
                                   : static_cast<double>(i) / static_cast<double>(m - 1);
    out.row(i) = point_at_arc_length(curve, t0 + f * (t1 - t0)).transpose();
  }
  return out;
}

ContourCorrespondence contour_correspondence(const ContourSetup& setup, const std::vector<Camera>& cameras,
                                             const CaptureFrame& frame, const Vertices& V,
                                             const ContourChoices& previous, const ContourOptions& options,
                                             const std::string& file) {
  if (options.projection_mesh && options.projection_mesh->rows() != V.rows())
    throw std::invalid_argument("contour_correspondence: projection_mesh must have V's vertex count");
  ContourCorrespondence out;
  std::vector<Eigen::Vector3d> centres;
  for (const Camera& c : cameras) centres.push_back(camera_centre(c.projection));
  for (size_t ci = 0; ci < frame.curves.size(); ++ci) {
    const CurveTrack& curve = frame.curves[ci];
    const std::string path = "frames[frame " + std::to_string(frame.frame) + "].curves[" + std::to_string(ci) + "]";
    auto contour = setup.contours.find(curve.contour);
    if (contour == setup.contours.end() || contour->second.empty()) continue;
    auto eye = setup.eye.find(curve.contour);
    if (!options.lids && eye != setup.eye.end() && !eye->second.empty()) continue;
    int camera = -1;
    for (size_t k = 0; k < cameras.size(); ++k)
      if (cameras[k].name == curve.camera) camera = static_cast<int>(k);
    if (camera < 0) throw InputError(file, path + ".camera", "the name of one of the capture's cameras");
    if (curve.points.size() < 2) throw InputError(file, path + ".points", "at least 2 points");

    const std::pair<std::string, int> key{curve.contour, camera};
    ContourChoiceReport report{curve.contour, camera, -1, 0, false};
    if (options.fixed) {
      auto f = options.fixed->find(key);
      if (f != options.fixed->end() && f->second >= 0 && f->second < static_cast<int>(contour->second.size()))
        report.candidate = f->second, report.fixed = true;
    }
    if (report.candidate < 0) {
      auto p = previous.find(key);
      report.candidate = choose_candidate(setup, curve.contour, V, centres[static_cast<size_t>(camera)], curve.span,
                                          p == previous.end() ? -1 : p->second, &report.silhouette_edges);
    }
    const CandidateParameter& chosen = contour->second[static_cast<size_t>(report.candidate)];
    const std::array<int, 2> r = sub_chain_range(chosen.s, curve.span);
    if (report.fixed) {
      const std::span<const int> part(chosen.vertices.data() + r[0], static_cast<size_t>(r[1] - r[0] + 1));
      report.silhouette_edges = count_silhouette_edges(setup.topology, V, centres[static_cast<size_t>(camera)], part);
    }
    out.choices[key] = report.candidate;
    out.report.push_back(report);

    const Projection& P = cameras[static_cast<size_t>(camera)].projection;
    const Vertices& projection_mesh = options.projection_mesh ? *options.projection_mesh : V;
    Eigen::MatrixXd projected(r[1] - r[0] + 1, 2), traced(static_cast<Eigen::Index>(curve.points.size()), 2);
    for (int i = r[0]; i <= r[1]; ++i)
      projected.row(i - r[0]) = project(P, projection_mesh.row(chosen.vertices[static_cast<size_t>(i)]).transpose()).transpose();
    for (size_t i = 0; i < curve.points.size(); ++i) traced.row(static_cast<Eigen::Index>(i)) = curve.points[i].transpose();
    // Trim the sub-chain to the traced curve: its first and last vertices become the ones whose
    // projections lie nearest to the curve's end points (a candidate that runs past the traced corner
    // would otherwise have its end dragged onto the corner).
    Eigen::Index lo = 0, hi = projected.rows() - 1;
    if (options.trim_to_curve && projected.rows() > 2) {
      (projected.rowwise() - traced.row(0)).rowwise().squaredNorm().minCoeff(&lo);
      (projected.rowwise() - traced.row(traced.rows() - 1)).rowwise().squaredNorm().minCoeff(&hi);
      if (hi <= lo) lo = 0, hi = projected.rows() - 1;
    }
    const Eigen::MatrixXd targets = arc_length_correspondence(projected.middleRows(lo, hi - lo + 1), traced);
    for (Eigen::Index i = lo; i <= hi; ++i)
      out.points.push_back({chosen.vertices[static_cast<size_t>(r[0] + i)], camera, targets.row(i - lo).transpose(),
                            options.weight, curve.contour});
  }
  return out;
}

std::vector<PointConstraint> as_point_constraints(const std::vector<ContourPointConstraint>& points,
                                                  const std::vector<Camera>& cameras) {
  std::vector<PointConstraint> out;
  out.reserve(points.size());
  for (const ContourPointConstraint& p : points)
    out.push_back(pixel_constraint({p.vertex, p.vertex, p.vertex}, {1.0, 0.0, 0.0}, p.pixel,
                                   cameras.at(static_cast<size_t>(p.camera)).projection, p.weight));
  return out;
}

}  // namespace oris::importer
