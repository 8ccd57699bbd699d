// One Ipopt call of an LMI solve (ipopt_call.h), and Ipopt's clocks.
#include "solvers/ipopt/ipopt_call.h"

#include <IpSolveStatistics.hpp>
#include <IpUtils.hpp>

#include <algorithm>
#include <ctime>
#include <utility>

#include "solvers/ipopt/dense_ma27.h"

namespace lpv::ipopt_internal {

std::mutex& IpoptMutex() {
  static std::mutex mutex;
  return mutex;
}

bool UseDenseSolver(IpoptLinearSolver choice, Ipopt::TNLP& nlp) {
  if (choice != IpoptLinearSolver::kAuto) return choice == IpoptLinearSolver::kDense;
  Ipopt::Index n = 0, m = 0, nnz_jac = 0, nnz_h = 0;
  Ipopt::TNLP::IndexStyleEnum style = Ipopt::TNLP::C_STYLE;
  if (!nlp.get_nlp_info(n, m, nnz_jac, nnz_h, style)) return false;
  // Ipopt's augmented system: x, the inequalities' slacks and both
  // multiplier blocks, at most n + 2m rows; its lower triangle holds the
  // Hessian, the Jacobians and the diagonals.
  const double rows = static_cast<double>(n) + 2.0 * static_cast<double>(m);
  if (rows > kDenseKktLimit) return false;
  const double entries = static_cast<double>(nnz_h) + 2.0 * static_cast<double>(nnz_jac) + rows;
  return entries >= 0.05 * rows * (rows + 1.0) / 2.0;
}

int OptimizeTnlp(const Ipopt::SmartPtr<Ipopt::TNLP>& nlp, double tol, SolveContext& ctx,
                 int* iterations, int cap) {
  *iterations = 0;
  if (Ipopt::IsNull(ctx.app)) {
    ctx.app = IpoptApplicationFactory();
    Ipopt::OptionsList& o = *ctx.app->Options();
    o.SetStringValue("sb", "yes");
    o.SetIntegerValue("print_level", ctx.options->verbose ? 5 : 0);
    o.SetIntegerValue("acceptable_iter", 3);
    o.SetStringValue("mu_strategy", "adaptive");
    o.SetStringValue("hessian_approximation", "exact");
    // MUMPS reserves mumps_mem_percent extra workspace (default 1000%) at
    // every factorisation set-up; on these small dense KKT systems the page
    // faults of that allocation dominated the time of a solve (perf). Ipopt
    // enlarges it and refactors if MUMPS reports too little.
    o.SetIntegerValue("mumps_mem_percent", 20);
    // "": no options file (an ipopt.opt in the working directory must not
    // change what the library computes).
    if (ctx.app->Initialize("") != Ipopt::Solve_Succeeded) {
      ctx.app = nullptr;
      return Ipopt::Invalid_Option;
    }
  }
  Ipopt::OptionsList& o = *ctx.app->Options();
  const bool dense = UseDenseSolver(ctx.linear_solver, *nlp);
  if (dense) {
    InstallDenseMa27();
    o.SetStringValue("linear_solver", "ma27");
    // No MC19 scaling (the MUMPS runs use none either), and the workspace
    // the dense factor needs, no more (Ipopt's default reserves 5x).
    o.SetStringValue("linear_system_scaling", "none");
    o.SetNumericValue("ma27_la_init_factor", 1.0);
    o.SetNumericValue("ma27_liw_init_factor", 1.0);
  } else {
    o.SetStringValue("linear_solver", "mumps");
  }
  const long factorizations_before = lpv_dense_ma27_factorizations();
  o.SetNumericValue("tol", tol);
  o.SetNumericValue("acceptable_tol", std::max(100.0 * tol, 1e-6));
  const int remaining = std::max(1, std::min(cap, ctx.options->max_iterations - ctx.iterations));
  o.SetIntegerValue("max_iter", remaining);
  const int status = static_cast<int>(ctx.app->OptimizeTNLP(nlp));
  if (Ipopt::IsValid(ctx.app->Statistics())) {
    *iterations = ctx.app->Statistics()->IterationCount();
  }
  ctx.iterations += *iterations;
  ++ctx.calls;
  // Solves are serialised (IpoptMutex), so the difference is this call's.
  ctx.dense_factorizations += lpv_dense_ma27_factorizations() - factorizations_before;
  if (dense) ++ctx.dense_calls;
  return status;
}

CallOutcome RunIpopt(NlpSetup setup, double tol, SolveContext& ctx) {
  CallOutcome out;
  setup.deadline = ctx.deadline;
  Ipopt::SmartPtr<LmiNlp> nlp = new LmiNlp(std::move(setup));
  out.app_status = OptimizeTnlp(Ipopt::SmartPtr<Ipopt::TNLP>(nlp), tol, ctx, &out.iterations);
  out.result = nlp->result();
  return out;
}

}  // namespace lpv::ipopt_internal

// Ipopt's timing clocks, replaced for the processes that load liblpv.
//
// Ipopt 3.11 times every algorithm step unconditionally (TimedTask Start
// and End around the linear solves, the evaluations, the line search, ...)
// with Ipopt::CpuTime() and Ipopt::SysTime(), both getrusage(RUSAGE_SELF)
// system calls, even when no statistics are printed: a large part of each
// iteration's time on small problems (measured: docs/ipopt_backend.md,
// "Ipopt's clocks").
//
// libipopt.so calls both through its PLT (objdump: 159 and 149 call sites
// to CpuTime@plt and SysTime@plt), so these definitions, exported by
// liblpv, which comes before libipopt in the lookup order of every program
// linked against lpv alone, take their place for the whole process. Ipopt's
// "CPU time" is then the monotonic wall clock (clock_gettime through the
// vDSO, no system call) and its system time 0: Ipopt's timing statistics
// and its max_cpu_time option then measure elapsed time. The LMI backend
// uses neither (its time limit is its own deadline). A program that lists
// libipopt before liblpv when linking keeps Ipopt's own clocks (only slower).
// They are defined in this file, the one every Ipopt call of the backend
// goes through (OptimizeTnlp), not a file of their own, so that a static
// liblpv.a links them into every program that uses the Ipopt backend.
namespace Ipopt {

Number CpuTime() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<Number>(t.tv_sec) + 1e-9 * static_cast<Number>(t.tv_nsec);
}

Number SysTime() { return 0.0; }

}  // namespace Ipopt
