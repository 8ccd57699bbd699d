// The Ipopt NLP of the pivot formulation (Vanderbei & Benson) over a subset
// of the blocks of a ReducedProblem: the pivots D_j(G_b(z)) >= 0 of every
// block as constraints (see docs/ipopt_backend.md; the barrier formulation is
// stage_nlp.h). Internal to solvers/ipopt.
#ifndef LPV_SOLVERS_IPOPT_LMI_NLP_H_
#define LPV_SOLVERS_IPOPT_LMI_NLP_H_

#include <IpTNLP.hpp>

#include <chrono>
#include <vector>

#include <Eigen/Core>

#include "lpv/lmi/reduced_problem.h"
#include "solvers/ipopt/block_factor.h"

namespace lpv::ipopt_internal {

struct NlpSetup {
  const ReducedProblem* reduced = nullptr;
  std::vector<int> vars;    ///< reduced scalars that are NLP variables (increasing)
  std::vector<int> blocks;  ///< blocks of `reduced` in this NLP
  /// Phase 1: a margin variable t (the last NLP variable), blocks G_b - t I,
  /// objective -t; otherwise the objective is the reduced cost.
  bool with_t = false;
  double box = 2e19;  ///< |z_j| <= box (>= 1e19: no bound)
  Eigen::VectorXd z_start;  ///< reduced size
  double t_start = 0.0;
  /// Phase 1: stop (user stop) once a positive definite point with
  /// t >= stop_t has been evaluated.
  double stop_t = 2e19;
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
};

struct NlpResult {
  int ipopt_status = -100;  ///< Ipopt::SolverReturn
  Eigen::VectorXd z;        ///< reduced size (entries outside vars from z_start)
  double t = 0.0;
  double objective = 0.0;
  /// Multiplier matrices Z_b (problem's block order, zero for blocks not in
  /// the NLP), from the pivot multipliers.
  std::vector<Eigen::MatrixXd> duals;
  bool early_stop = false;     ///< stopped at a point with t >= stop_t
  bool deadline_hit = false;
  bool have_final = false;     ///< finalize_solution ran
};

class LmiNlp : public Ipopt::TNLP {
 public:
  explicit LmiNlp(NlpSetup setup);
  const NlpResult& result() const { return result_; }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                    Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) override;
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override;
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z,
                          Ipopt::Number* z_l, Ipopt::Number* z_u, Ipopt::Index m,
                          bool init_lambda, Ipopt::Number* lambda) override;
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number& obj) override;
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x,
                   Ipopt::Number* grad) override;
  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m,
              Ipopt::Number* g) override;
  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m,
                  Ipopt::Index nele_jac, Ipopt::Index* i_row, Ipopt::Index* j_col,
                  Ipopt::Number* values) override;
  bool eval_h(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number obj_factor,
              Ipopt::Index m, const Ipopt::Number* lambda, bool new_lambda,
              Ipopt::Index nele_hess, Ipopt::Index* i_row, Ipopt::Index* j_col,
              Ipopt::Number* values) override;
  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number* z_l, const Ipopt::Number* z_u, Ipopt::Index m,
                         const Ipopt::Number* g, const Ipopt::Number* lambda,
                         Ipopt::Number obj_value, const Ipopt::IpoptData* ip_data,
                         Ipopt::IpoptCalculatedQuantities* ip_cq) override;
  bool intermediate_callback(Ipopt::AlgorithmMode mode, Ipopt::Index iter,
                             Ipopt::Number obj_value, Ipopt::Number inf_pr,
                             Ipopt::Number inf_du, Ipopt::Number mu, Ipopt::Number d_norm,
                             Ipopt::Number regularization_size, Ipopt::Number alpha_du,
                             Ipopt::Number alpha_pr, Ipopt::Index ls_trials,
                             const Ipopt::IpoptData* ip_data,
                             Ipopt::IpoptCalculatedQuantities* ip_cq) override;

 private:
  /// Factors every block at x (cached per new_x); false when some block is
  /// not positive definite.
  bool Update(const Ipopt::Number* x, bool new_x);
  /// NLP column of each variable of block b (t last when with_t).
  const std::vector<int>& BlockColumns(int b) const { return columns_[static_cast<std::size_t>(b)]; }
  Eigen::MatrixXd BlockValue(int b, const Ipopt::Number* x) const;
  double LinearObjective(const Ipopt::Number* x) const;
  /// Whitened coefficients of block b for its columns (t: -I).
  std::vector<Eigen::MatrixXd> WhitenedTerms(int b) const;

  NlpSetup s_;
  int n_ = 0;                                // NLP variables
  int m_ = 0;                                // constraints (pivot formulation)
  std::vector<int> col_of_var_;              // reduced j -> NLP column (-1)
  std::vector<std::vector<int>> columns_;    // per active block: NLP columns
  std::vector<std::vector<int>> term_of_col_;  // per active block: term index (-1 for t)
  std::vector<int> row_offset_;              // per active block: first constraint row
  std::vector<int> jac_offset_;              // per active block: first Jacobian entry
  int nnz_jac_ = 0;
  std::vector<int> hess_index_;              // lower triangle (r, c) -> entry, -1 if absent
  std::vector<int> hess_row_, hess_col_;
  std::vector<BlockFactor> factors_;
  bool factors_ok_ = false;
  bool factors_valid_ = false;
  NlpResult result_;
  double best_t_ = -2e19;
  Eigen::VectorXd best_x_;
};

}  // namespace lpv::ipopt_internal

#endif  // LPV_SOLVERS_IPOPT_LMI_NLP_H_
