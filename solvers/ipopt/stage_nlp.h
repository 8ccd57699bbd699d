// The Ipopt NLP of one barrier stage in scaled coordinates (scaled_stage.h):
//
//   min_w  c'w - sum_b log det(I + smat(Q_b w)) - sum_i log(1 + (Q_s w)_i),
//
// unconstrained, with dense blocks (Q_b is m_b (m_b + 1) / 2 x n: column j is
// svec of the symmetric coefficient of w_j) and scalar blocks (the rows of
// Q_s). svec (lpv/lmi/svec.h) stacks the lower triangle column by column with
// the off-diagonal entries times sqrt(2), so that svec(A)'svec(B) = <A, B>: the
// Hessian's rank updates and the stage's QR work on m (m + 1) / 2 rows per
// block instead of m^2 (measured: see docs/ipopt_backend.md). The
// cost already carries 1/mu, so the Hessian is I at w = 0 and the gradient
// is of the size of the Newton decrement. All derivatives are exact and
// computed with dense level-3 kernels: for a block with Cholesky factor L,
// W_j = L^{-1} Q_j L^{-T} for all j by two products of the explicit L^{-1}
// with the m x (m n) matrix [Q_1 ... Q_n]; gradient -tr W_j, Hessian
// <W_j, W_k>.
// Internal to solvers/ipopt.
#ifndef LPV_SOLVERS_IPOPT_STAGE_NLP_H_
#define LPV_SOLVERS_IPOPT_STAGE_NLP_H_

#include <IpTNLP.hpp>

#include <chrono>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "lpv/lmi/svec.h"

namespace lpv::ipopt_internal {

struct StageBlock {
  Eigen::Index m = 0;
  Eigen::MatrixXd Q;  ///< SvecSize(m) x n
};

struct StageSetup {
  Eigen::Index n = 0;
  std::vector<StageBlock> blocks;
  Eigen::MatrixXd Qs;    ///< scalar blocks (rows x n), may have no rows
  Eigen::VectorXd cost;  ///< n
  Eigen::VectorXd w_start;  ///< n (empty: 0); must be inside the domain
  /// Stop (user stop, centred) once an iterate's Newton decrement is at most
  /// this.
  double decrement_stop = 0.25;
  /// Phase 1: stop (user stop, early_stop) once a point with
  /// t = t_offset + t_direction'w >= stop_t has been evaluated (when
  /// t_direction has n entries).
  Eigen::VectorXd t_direction;
  double t_offset = 0.0;
  double stop_t = 2e19;
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
};

struct StageResult {
  bool have_final = false;
  Eigen::VectorXd w;
  double t = 0.0;
  /// Newton-corrected multipliers Zhat_b = Ghat^{-1} - Ghat^{-1} dG Ghat^{-1}
  /// (dG the Newton step's change of the block) and the same for the
  /// scalars: they satisfy the stage's dual equations exactly and are PSD
  /// when decrement < 1.
  std::vector<Eigen::MatrixXd> Z;
  Eigen::VectorXd zs;
  double decrement = std::numeric_limits<double>::quiet_NaN();
  /// sum <Ghat_b, Zhat_b> + sum s_i zs_i; +inf unless decrement < 1.
  double gap = std::numeric_limits<double>::infinity();
  /// The scalar blocks' part of gap, sum s_i zs_i.
  double gap_scalars = 0.0;
  /// Z and zs are the Newton-corrected multipliers (the Newton step at w was
  /// computed); otherwise they are the central-path estimate Ghat^{-1},
  /// which does not satisfy the dual equations.
  bool duals_exact = false;
  bool centred = false;
  bool early_stop = false;
  bool deadline_hit = false;
};

/// The stage problem's factors at a stage's final point (StageNlp::TakeEnd),
/// from which the next stage can be built without a new QR
/// (ScaledStage::Rebase).
struct StageEnd {
  bool valid = false;
  std::vector<Eigen::MatrixXd> L;  ///< Cholesky factor of Ghat_b(w), per block
  std::vector<Eigen::MatrixXd> V;  ///< whitened coefficients svec(L^{-1} smat(Q_bj) L^{-T})
  Eigen::VectorXd slack;           ///< 1 + Q_s w (scalar blocks; empty when none)
  Eigen::MatrixXd H;               ///< the barrier Hessian at w (lower triangle)
};

class StageNlp : public Ipopt::TNLP {
 public:
  /// Holds `setup` by reference (it must outlive every call Ipopt makes on
  /// this NLP; the IpoptApplication keeps its last TNLP alive until the next
  /// OptimizeTNLP but calls none of its methods, so ReOptimizeTNLP must not
  /// be used on it once the setup is gone): a stage's data are
  /// Sum_b SvecSize(m_b) x n doubles, and copying them per stage showed as
  /// page faults and memmove in perf.
  explicit StageNlp(const StageSetup& setup);
  const StageResult& result() const { return result_; }
  /// After finalize_solution: moves the factors, whitened coefficients and
  /// Hessian at result().w into *end (end->valid false when they are not
  /// those of that point). The NLP must not be evaluated afterwards.
  void TakeEnd(StageEnd* end);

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
  /// Factors every block at x (cached); false outside the domain.
  bool Factor(const Ipopt::Number* x, bool new_x);
  /// The whitened coefficients V_b = [svec W_j] of every block (after Factor).
  void Whiten();
  void Gradient(Eigen::VectorXd* g) const;
  /// The Hessian at the factored point, computed once per point.
  const Eigen::MatrixXd& CurrentHessian();
  void Hessian(Eigen::MatrixXd* H) const;
  /// Newton step -H^{-1} g; false when H is not positive definite.
  static bool Step(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, Eigen::VectorXd* step);

  const StageSetup& s_;
  Eigen::VectorXd x_;                  // point of the factors
  std::vector<Eigen::MatrixXd> L_;     // Cholesky factors
  std::vector<Eigen::MatrixXd> V_;     // whitened coefficients (SvecSize(m) x n)
  Eigen::MatrixXd full_;               // work: [Q_1 ... Q_n] or [W_1 ... W_n], m x (m n)
  Eigen::MatrixXd half_;               // work: L^{-1} [Q_1 ... Q_n], then [W_1 ... W_n]
  Eigen::MatrixXd linv_;               // work: L^{-1} of the block being whitened
  Eigen::VectorXd slack_;              // 1 + Qs x
  bool factored_ = false;
  bool factor_ok_ = false;
  bool whitened_ = false;
  Eigen::MatrixXd hessian_;
  bool hessian_valid_ = false;
  double best_t_ = -std::numeric_limits<double>::infinity();
  Eigen::VectorXd best_x_;
  StageResult result_;
};

}  // namespace lpv::ipopt_internal

#endif  // LPV_SOLVERS_IPOPT_STAGE_NLP_H_
