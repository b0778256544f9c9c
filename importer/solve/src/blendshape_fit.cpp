#include "oris/importer/solve/blendshape_fit.h"

#include <stdexcept>

#include "oris/importer/core/input_error.h"

namespace oris::importer {

std::vector<int> shape_subset(const BlendshapeRig& rig, const std::vector<std::string>& excluded,
                              const std::string& file) {
  std::vector<bool> keep(static_cast<size_t>(rig.shape_count()), true);
  for (const std::string& name : excluded) {
    const int s = rig.find_shape(name);
    if (s < 0) throw InputError(file, "exclude_shapes", "expected shape names of the rig, got \"" + name + "\"");
    keep[static_cast<size_t>(s)] = false;
  }
  std::vector<int> subset;
  for (int s = 0; s < rig.shape_count(); ++s)
    if (keep[static_cast<size_t>(s)]) subset.push_back(s);
  return subset;
}

BlendshapeFit::BlendshapeFit(const BlendshapeRig& rig, const RigDescription& desc, std::vector<int> shapes,
                             const std::vector<int>& vertices)
    : gathered_(rig, std::move(shapes), vertices), rig_shape_count_(rig.shape_count()) {
  const int n = gathered_.shape_count();
  lo_.resize(n);
  hi_.resize(n);
  for (int j = 0; j < n; ++j) {
    const auto [lo, hi] = desc.bounds_of(rig.shape_names[static_cast<size_t>(gathered_.shapes()[static_cast<size_t>(j)])]);
    lo_[j] = lo;
    hi_[j] = hi;
  }
}

BlendshapeFitResult BlendshapeFit::fit(std::vector<PointConstraint> constraints, const Eigen::VectorXd& previous,
                                       const std::vector<BoundState>& previous_active,
                                       const BlendshapeFitOptions& options) const {
  const int n = gathered_.shape_count();
  if (previous.size() != 0 && previous.size() != rig_shape_count_)
    throw std::invalid_argument("BlendshapeFit::fit: previous weights must have one entry per rig shape");
  if (!previous_active.empty() && static_cast<int>(previous_active.size()) != n)
    throw std::invalid_argument("BlendshapeFit::fit: previous active set must have one entry per subset shape");
  Eigen::VectorXd w_prev = Eigen::VectorXd::Zero(n);
  if (previous.size() != 0)
    for (int j = 0; j < n; ++j) w_prev[j] = previous[gathered_.shapes()[static_cast<size_t>(j)]];

  if (options.divide_by_depth) {
    if (options.depth_weights) {
      if (options.depth_weights->size() != rig_shape_count_)
        throw std::invalid_argument("BlendshapeFit::fit: depth weights must have one entry per rig shape");
      Eigen::VectorXd w_depth(n);
      for (int j = 0; j < n; ++j) w_depth[j] = (*options.depth_weights)[gathered_.shapes()[static_cast<size_t>(j)]];
      set_inverse_depths(constraints, gathered_, w_depth);
    } else {
      set_inverse_depths(constraints, gathered_, w_prev);
    }
  }
  const LinearRows rows = linear_rows(constraints, gathered_);

  BoundedStart start;
  start.x = w_prev;
  start.active = previous_active;
  // smooth |w - w_prev|^2 + ridge |w|^2 = (smooth + ridge) |w - smooth / (smooth + ridge) w_prev|^2 + const.
  const double ridge = rows.A.rows() > 0 ? options.ridge * rows.A.colwise().squaredNorm().mean() : options.ridge;
  const double lambda = options.smooth + ridge;
  const Eigen::VectorXd target = lambda > 0.0 ? Eigen::VectorXd((options.smooth / lambda) * w_prev) : w_prev;
  const BoundedSolution solution = solve_bounded_least_squares(rows.A, rows.b, lo_, hi_, lambda, target, start);

  BlendshapeFitResult result;
  result.weights = Eigen::VectorXd::Zero(rig_shape_count_);
  for (int j = 0; j < n; ++j) result.weights[gathered_.shapes()[static_cast<size_t>(j)]] = solution.x[j];
  result.active = solution.active;
  result.iterations = solution.iterations;
  result.energy = (rows.A * solution.x - rows.b).squaredNorm() + options.smooth * (solution.x - w_prev).squaredNorm();
  return result;
}

}  // namespace oris::importer
