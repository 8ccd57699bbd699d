// A smooth nonlinear program and the solver interface for it (Ipopt's
// MakeIpoptNlpSolver, solvers/ipopt/nlp_solver.cc): trim of nonlinear
// plants (lpv/trim) poses its NLPs here, with exact first derivatives and,
// when given, the exact Hessian of the Lagrangian.
//
//   minimise objective(x)  subject to  x_lo <= x <= x_hi,  g_lo <= g(x) <= g_hi
//
// Sizes: n variables, m constraints; an equality has g_lo = g_hi; an
// infinite bound is absent. The Jacobian and the Hessian are sparse, given
// by their structure (row, column) once and their values in that order.
#ifndef LPV_CORE_NLP_SOLVER_H_
#define LPV_CORE_NLP_SOLVER_H_

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace lpv {

struct NlpProblem {
  std::size_t n = 0;  ///< variables
  std::size_t m = 0;  ///< constraints
  std::vector<double> x_lo, x_hi;  ///< n each (+-inf: unbounded)
  std::vector<double> g_lo, g_hi;  ///< m each
  std::vector<double> x0;          ///< n: the starting point
  /// Structure of dg/dx: (constraint, variable) pairs.
  std::vector<std::pair<std::size_t, std::size_t>> jacobian;
  /// Structure of the Lagrangian's Hessian, lower triangle (row >= column);
  /// empty: Ipopt's limited-memory quasi-Newton approximation is used.
  std::vector<std::pair<std::size_t, std::size_t>> hessian;
  std::function<double(const double* x)> objective;
  std::function<void(const double* x, double* gradient)> gradient;         ///< n values
  std::function<void(const double* x, double* g)> constraints;            ///< m values
  std::function<void(const double* x, double* values)> jacobian_values;   ///< in `jacobian`'s order
  /// sigma * Hessian(objective) + sum_i lambda_i Hessian(g_i), in `hessian`'s order.
  std::function<void(const double* x, double sigma, const double* lambda, double* values)> hessian_values;
};

struct NlpOptions {
  double tolerance = 1e-10;             ///< Ipopt's tol (scaled KKT error)
  double constraint_tolerance = 1e-10;  ///< largest violation accepted as converged (absolute)
  int max_iterations = 500;
  bool verbose = false;  ///< Ipopt's iteration log on stdout
};

enum class NlpStatus { kSolved, kInfeasible, kIterationLimit, kFailed };

struct NlpSolution {
  NlpStatus status = NlpStatus::kFailed;
  std::vector<double> x;  ///< the last iterate (n)
  double objective = 0.0;
  /// Largest violation of the constraints and bounds at x (absolute).
  double max_violation = 0.0;
  int iterations = 0;
  std::string message;  ///< the solver's status in words
};

class NlpSolver {
 public:
  virtual ~NlpSolver() = default;
  /// Solves `problem` from problem.x0. Throws std::invalid_argument for
  /// inconsistent sizes or missing functions; a failed solve is a status,
  /// not an exception. Safe to call from several threads (solves are
  /// serialised where the backend needs it).
  virtual NlpSolution Solve(const NlpProblem& problem, const NlpOptions& options) = 0;
};

/// Ipopt (the product's solver), MUMPS linear algebra.
std::unique_ptr<NlpSolver> MakeIpoptNlpSolver();

}  // namespace lpv

#endif  // LPV_CORE_NLP_SOLVER_H_
