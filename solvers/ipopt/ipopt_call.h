// One Ipopt call of an LMI solve and the bookkeeping of the whole solve:
// the application (created once per solve), the linear solver's choice, the
// iteration budget, the deadline, the process-wide lock. Internal to
// solvers/ipopt.
#ifndef LPV_SOLVERS_IPOPT_IPOPT_CALL_H_
#define LPV_SOLVERS_IPOPT_IPOPT_CALL_H_

#include <IpIpoptApplication.hpp>

#include <Eigen/Core>
#include <chrono>
#include <functional>
#include <limits>
#include <mutex>
#include <string>

#include "lpv/lmi/ipopt_solver.h"
#include "lpv/lmi/lmi_solver.h"
#include "lpv/lmi/reduced_problem.h"
#include "solvers/ipopt/lmi_nlp.h"

namespace lpv::ipopt_internal {

using Clock = std::chrono::steady_clock;

/// Ipopt 3.11 with MUMPS keeps global state: one solve at a time per process.
std::mutex& IpoptMutex();

/// Bookkeeping of one LmiSolver::Solve.
struct SolveContext {
  const ReducedProblem* reduced = nullptr;
  const LmiSolveOptions* options = nullptr;
  Clock::time_point deadline = Clock::time_point::max();
  int iterations = 0;
  int calls = 0;
  std::string log;  // raw status trail
  /// One application per Solve, initialised once: creating and
  /// initialising one per Ipopt call (option registry, journals) was a
  /// visible part of the time of small solves.
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  /// Constraint generation's early check (IpoptExperimentOptions::
  /// early_gap): called with the reduced z of every centred phase-2 point
  /// whose relative gap is at most early_gap; true (some inactive LMI
  /// violated there) ends the path at that point with `interrupted` set.
  /// Empty: no check.
  std::function<bool(const Eigen::VectorXd&)> early_check;
  double early_gap = 0.0;
  bool interrupted = false;  ///< the last phase-2 path ended by the check
  IpoptLinearSolver linear_solver = IpoptLinearSolver::kAuto;
  int dense_calls = 0;            ///< Ipopt calls run with the dense LDL'
  long dense_factorizations = 0;  ///< factorisations it did in them
};

/// Whether an Ipopt call on `nlp` uses the dense LDL' (IpoptLinearSolver).
bool UseDenseSolver(IpoptLinearSolver choice, Ipopt::TNLP& nlp);

/// Runs Ipopt on `nlp` with tolerance tol within the solve's iteration
/// budget (and at most `cap` iterations); the Ipopt status, and the
/// iterations in *iterations.
int OptimizeTnlp(const Ipopt::SmartPtr<Ipopt::TNLP>& nlp, double tol, SolveContext& ctx,
                 int* iterations, int cap = std::numeric_limits<int>::max());

/// What one Ipopt call returned.
struct CallOutcome {
  int app_status = Ipopt::Internal_Error;
  int iterations = 0;
  NlpResult result;
};

/// One Ipopt call on the pivot formulation's NLP (lmi_nlp.h).
CallOutcome RunIpopt(NlpSetup setup, double tol, SolveContext& ctx);

}  // namespace lpv::ipopt_internal

#endif  // LPV_SOLVERS_IPOPT_IPOPT_CALL_H_
