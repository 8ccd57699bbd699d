// The verdict's step from a barrier optimum into the interior
// (interior_step.h).
#include "solvers/ipopt/interior_step.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

namespace lpv::ipopt_internal {

double LeastScaledSlack(const ReducedProblem& rp, const Eigen::VectorXd& z) {
  double least = std::numeric_limits<double>::infinity();
  for (std::size_t b = 0; b < rp.blocks.size(); ++b) {
    const Eigen::Index m = rp.blocks[b].constant.rows();
    if (m == 0) continue;
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(rp.BlockValue(static_cast<int>(b), z),
                                                             Eigen::EigenvaluesOnly);
    const double lo = eig.eigenvalues()(0);
    const double hi = eig.eigenvalues()(m - 1);
    const double norm = std::max(std::abs(lo), std::abs(hi));
    least = std::min(least, lo / (static_cast<double>(m) * std::max(1.0, norm)));
  }
  return least;
}

InteriorStep StepInside(const ReducedProblem& rp, const Eigen::VectorXd& z,
                        const Eigen::VectorXd& inside, double budget) {
  InteriorStep step;
  step.z = z;
  const Eigen::VectorXd d = inside - z;
  const double rise = rp.cost.dot(d);
  step.theta = rise > 0.0 ? std::min(1.0, budget / rise) : 1.0;
  const Eigen::VectorXd moved = z + step.theta * d;
  step.slack_before = LeastScaledSlack(rp, z);
  step.slack_after = LeastScaledSlack(rp, moved);
  step.taken = step.slack_after > step.slack_before;
  if (step.taken) step.z = moved;
  return step;
}

}  // namespace lpv::ipopt_internal
