// Constraint generation's choice of the LMIs to add (cut_selection.h).
#include "lpv/lmi/cut_selection.h"

#include <Eigen/Dense>
#include <cstddef>

namespace lpv {

Eigen::VectorXd CutNormal(const ReducedProblem& rp, int b, const Eigen::VectorXd& z) {
  const ReducedBlock& rb = rp.blocks[static_cast<std::size_t>(b)];
  Eigen::VectorXd g = Eigen::VectorXd::Zero(rp.num_reduced);
  if (rb.vars.empty()) return g;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(rp.BlockValue(b, z));
  const Eigen::VectorXd v = eig.eigenvectors().col(0);
  for (std::size_t t = 0; t < rb.vars.size(); ++t) {
    g(rb.vars[t]) = v.dot(rb.terms[t] * v);
  }
  const double norm = g.norm();
  if (norm > 0.0) g /= norm;
  return g;
}

std::vector<int> SelectDiverseCuts(const ReducedProblem& rp,
                                   const std::vector<std::pair<double, int>>& violated,
                                   const Eigen::VectorXd& z, int batch, double max_cosine) {
  std::vector<int> taken;
  std::vector<Eigen::VectorXd> normals;
  for (const auto& [lambda, b] : violated) {
    (void)lambda;
    if (static_cast<int>(taken.size()) >= batch) break;
    if (!(max_cosine < 1.0)) {
      taken.push_back(b);
      continue;
    }
    const Eigen::VectorXd g = CutNormal(rp, b, z);
    bool parallel = false;
    for (const Eigen::VectorXd& h : normals) {
      if (h.dot(g) > max_cosine) {
        parallel = true;
        break;
      }
    }
    if (parallel) continue;
    taken.push_back(b);
    normals.push_back(g);
  }
  return taken;
}

}  // namespace lpv
