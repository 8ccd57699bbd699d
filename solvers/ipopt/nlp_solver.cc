// lpv::NlpSolver on Ipopt (lpv/core/nlp_solver.h): a TNLP over the
// problem's callbacks, one IpoptApplication per solve, under the
// process-wide Ipopt lock (ipopt_call.h).
#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>

#include "lpv/core/error.h"
#include "lpv/core/nlp_solver.h"
#include "solvers/ipopt/ipopt_call.h"

namespace lpv {

namespace {

using Ipopt::Index;
using Ipopt::Number;

// Ipopt's representation of an infinite bound (its default nlp_*_bound_inf).
constexpr double kInf = 1e19;

double Finite(double v) { return std::isinf(v) ? (v > 0 ? kInf : -kInf) : v; }

class ProblemTnlp final : public Ipopt::TNLP {
 public:
  explicit ProblemTnlp(const NlpProblem& p) : p_(p) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h, IndexStyleEnum& style) override {
    n = static_cast<Index>(p_.n);
    m = static_cast<Index>(p_.m);
    nnz_jac = static_cast<Index>(p_.jacobian.size());
    nnz_h = static_cast<Index>(p_.hessian.size());
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l, Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = Finite(p_.x_lo[static_cast<std::size_t>(i)]);
      x_u[i] = Finite(p_.x_hi[static_cast<std::size_t>(i)]);
    }
    for (Index i = 0; i < m; ++i) {
      g_l[i] = Finite(p_.g_lo[static_cast<std::size_t>(i)]);
      g_u[i] = Finite(p_.g_hi[static_cast<std::size_t>(i)]);
    }
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number*, Number*, Index, bool init_lambda,
                          Number*) override {
    if (!init_x || init_z || init_lambda) return false;
    std::copy(p_.x0.begin(), p_.x0.begin() + n, x);
    return true;
  }
  bool eval_f(Index, const Number* x, bool, Number& f) override {
    f = p_.objective(x);
    return std::isfinite(f);
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* g) override {
    p_.gradient(x, g);
    return AllFinite(g, n);
  }
  bool eval_g(Index, const Number* x, bool, Index m, Number* g) override {
    p_.constraints(x, g);
    return AllFinite(g, m);
  }
  bool eval_jac_g(Index, const Number* x, bool, Index, Index nele, Index* rows, Index* cols, Number* values) override {
    if (values == nullptr) {
      for (Index k = 0; k < nele; ++k) {
        rows[k] = static_cast<Index>(p_.jacobian[static_cast<std::size_t>(k)].first);
        cols[k] = static_cast<Index>(p_.jacobian[static_cast<std::size_t>(k)].second);
      }
      return true;
    }
    p_.jacobian_values(x, values);
    return AllFinite(values, nele);
  }
  bool eval_h(Index, const Number* x, bool, Number sigma, Index, const Number* lambda, bool, Index nele, Index* rows,
              Index* cols, Number* values) override {
    if (values == nullptr) {
      for (Index k = 0; k < nele; ++k) {
        rows[k] = static_cast<Index>(p_.hessian[static_cast<std::size_t>(k)].first);
        cols[k] = static_cast<Index>(p_.hessian[static_cast<std::size_t>(k)].second);
      }
      return true;
    }
    p_.hessian_values(x, sigma, lambda, values);
    return AllFinite(values, nele);
  }
  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*, const Number*, Index,
                         const Number*, const Number*, Number obj_value, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    x_.assign(x, x + n);
    objective_ = obj_value;
  }

  const std::vector<double>& x() const { return x_; }
  double objective() const { return objective_; }

 private:
  static bool AllFinite(const Number* v, Index n) {
    for (Index i = 0; i < n; ++i) {
      if (!std::isfinite(v[i])) return false;
    }
    return true;
  }
  const NlpProblem& p_;
  std::vector<double> x_;
  double objective_ = 0.0;
};

void Check(const NlpProblem& p) {
  const bool sizes = p.x_lo.size() == p.n && p.x_hi.size() == p.n && p.x0.size() == p.n && p.g_lo.size() == p.m &&
                     p.g_hi.size() == p.m;
  const bool functions = p.objective && p.gradient && p.constraints && p.jacobian_values &&
                         (p.hessian.empty() || p.hessian_values);
  if (!sizes || !functions || p.n == 0) {
    throw std::invalid_argument("NlpSolver: the problem's sizes or functions are inconsistent");
  }
  for (const auto& [r, c] : p.jacobian) {
    if (r >= p.m || c >= p.n) throw std::invalid_argument("NlpSolver: a Jacobian entry is out of range");
  }
  for (const auto& [r, c] : p.hessian) {
    if (r >= p.n || c > r) throw std::invalid_argument("NlpSolver: a Hessian entry is not in the lower triangle");
  }
}

// The largest violation of bounds and constraints at x.
double Violation(const NlpProblem& p, const std::vector<double>& x) {
  double v = 0.0;
  for (std::size_t i = 0; i < p.n; ++i) v = std::max({v, p.x_lo[i] - x[i], x[i] - p.x_hi[i]});
  std::vector<double> g(p.m);
  if (p.m > 0) p.constraints(x.data(), g.data());
  for (std::size_t i = 0; i < p.m; ++i) {
    if (!std::isfinite(g[i])) return std::numeric_limits<double>::infinity();
    v = std::max({v, p.g_lo[i] - g[i], g[i] - p.g_hi[i]});
  }
  return v;
}

class IpoptNlpSolver final : public NlpSolver {
 public:
  NlpSolution Solve(const NlpProblem& problem, const NlpOptions& options) override {
    Check(problem);
    Ipopt::SmartPtr<ProblemTnlp> tnlp = new ProblemTnlp(problem);
    Ipopt::ApplicationReturnStatus status = Ipopt::Internal_Error;
    int iterations = 0;
    {
      const std::lock_guard<std::mutex> lock(ipopt_internal::IpoptMutex());
      Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
      Ipopt::OptionsList& o = *app->Options();
      o.SetStringValue("sb", "yes");
      o.SetIntegerValue("print_level", options.verbose ? 5 : 0);
      o.SetNumericValue("tol", options.tolerance);
      o.SetNumericValue("constr_viol_tol", options.constraint_tolerance);
      o.SetIntegerValue("max_iter", options.max_iterations);
      o.SetStringValue("linear_solver", "mumps");
      // Bounds exactly as given (Ipopt relaxes them by 1e-8 by default, and
      // a trim at an actuator limit must not lie beyond it).
      o.SetNumericValue("bound_relax_factor", 0.0);
      o.SetStringValue("hessian_approximation", problem.hessian.empty() ? "limited-memory" : "exact");
      // "": no options file (an ipopt.opt in the working directory must not
      // change what the library computes).
      if (app->Initialize("") != Ipopt::Solve_Succeeded) {
        NlpSolution failed;
        failed.message = "Ipopt could not be initialised";
        return failed;
      }
      status = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(tnlp)));
      if (Ipopt::IsValid(app->Statistics())) iterations = app->Statistics()->IterationCount();
    }
    NlpSolution out;
    out.x = tnlp->x().empty() ? problem.x0 : tnlp->x();
    out.objective = tnlp->objective();
    out.iterations = iterations;
    out.max_violation = Violation(problem, out.x);
    switch (status) {
      case Ipopt::Solve_Succeeded:
      case Ipopt::Solved_To_Acceptable_Level:
        out.status = NlpStatus::kSolved;
        out.message = status == Ipopt::Solve_Succeeded ? "solved" : "solved to Ipopt's acceptable level";
        break;
      case Ipopt::Infeasible_Problem_Detected:
        out.status = NlpStatus::kInfeasible;
        out.message = "Ipopt found the constraints locally infeasible";
        break;
      case Ipopt::Maximum_Iterations_Exceeded:
        out.status = NlpStatus::kIterationLimit;
        out.message = "iteration limit (" + std::to_string(options.max_iterations) + ") reached";
        break;
      default:
        out.status = NlpStatus::kFailed;
        out.message = "Ipopt status " + std::to_string(static_cast<int>(status));
    }
    // A converged status is believed only within the violation tolerance
    // (Ipopt's is on the scaled problem).
    if (out.status == NlpStatus::kSolved && !(out.max_violation <= 10.0 * options.constraint_tolerance)) {
      out.status = NlpStatus::kFailed;
      out.message += ", but the constraints or bounds are violated by " + FormatNumber(out.max_violation);
    }
    return out;
  }
};

}  // namespace

std::unique_ptr<NlpSolver> MakeIpoptNlpSolver() { return std::make_unique<IpoptNlpSolver>(); }

}  // namespace lpv
