// One case of the LMI solver comparison (bench/lmi/lmi_compare.py): builds a
// common-Lyapunov or rate-bounded parameter-dependent margin problem, or a
// rate-bounded state-feedback synthesis problem (issue 6 item 5), solves
// it in this process with the Ipopt backend and with the CSDP library
// backend, each with and without constraint generation
// (lpv/lmi/constraint_generation.h), verifies each answer independently,
// exports the problem to SDPA sparse format for the csdp and sdpa binaries,
// and prints one JSON object.
//
// Solves (--only, comma-separated; default ipopt,csdp_lib, the libraries'
// defaults):
//   ipopt        MakeIpoptSolver(): constraint generation above 64 sampled LMIs
//   ipopt_nocg   the same without constraint generation (threshold -1)
//   csdp_lib     MakeCsdpSolver(): CSDP on every LMI
//   csdp_lib_cg  CSDP under the constraint-generation layer (default options)
//
// usage: lmi_compare_tool --kind common|rate|synthesis --n N --points N --seed S
//                         --export FILE.dat-s [--only LIST] [--skip-ipopt] [--skip-csdp]
//                         [--linear-solver auto|dense|mumps]  (Ipopt's KKT solver)
//                         [--no-epigraph-split]  (phase 1 over every block)
//                         [--no-interior-step]  (the optimum as the path ends)
//                         [--no-reuse-path] [--early-gap G] [--max-cosine C]
//                         (constraint generation; the first four are
//                         solvers/ipopt/ipopt_options.h, measurement only)
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>
#include <string>

#include "lpv/analysis/lyapunov_basis.h"
#include "lpv/analysis/matrix_function.h"
#include "lpv/core/build_info.h"
#include "lpv/lmi/constraint_generation.h"
#include "lpv/lmi/csdp_solver.h"
#include "lpv/lmi/ipopt_solver.h"
#include "lpv/lmi/sdpa_export.h"
#include "lpv/lmi/verdict.h"
#include "lpv/model/parameter.h"
#include "solvers/ipopt/ipopt_options.h"
#include "lpv/synthesis/state_feedback_lmi.h"
#include "tests/support/lmi_test_problems.h"
#include "tests/support/synthesis_test_problem.h"

namespace {

using Eigen::MatrixXd;
using lpv::LmiProblem;
using lpv::LmiSolution;
using lpv::VariableId;

/// Verdict on the stability question of a margin problem (is t* > 0?):
/// "stable(verified)" when t* > 1e-6 and the returned matrices with t set
/// to t*/2 pass the independent eigenvalue check (lpv/lmi/verdict.h);
/// "not-certified" when t* < -1e-6 (no Lyapunov function of the class with
/// this normalisation); "boundary" in between; "unknown" when the solve did
/// not end in kSolved.
std::string Verdict(const LmiProblem& problem, const LmiSolution& sol, int t_offset) {
  if (sol.status != lpv::SolverStatus::kSolved) return "unknown";
  const double t = -sol.primal_objective;
  if (t > 1e-6) {
    Eigen::VectorXd x = sol.x;
    x(t_offset) = 0.5 * t;
    return lpv::CheckFeasible(problem, x).passed ? "stable(verified)" : "stable(unverified)";
  }
  if (t < -1e-6) return "not-certified";
  return "boundary";
}

nlohmann::json Run(lpv::LmiSolver& solver, const LmiProblem& problem, int t_offset) {
  lpv::LmiSolveOptions options;
  options.verbose = std::getenv("LPV_LMI_VERBOSE") != nullptr;  // solver logs on stdout
  const LmiSolution sol = solver.Solve(problem, options);
  nlohmann::json j;
  j["status"] = lpv::SolverStatusName(sol.status);
  j["objective"] = sol.primal_objective;
  j["dual_objective"] = sol.dual_objective;
  // Smallest eigenvalue over the LMIs at the returned x (feasibility).
  j["min_eig"] = sol.x.size() == problem.num_scalars() ? lpv::testing::MinLmiEigenvalue(problem, sol.x)
                                                       : std::nan("");
  j["seconds"] = sol.seconds;
  j["iterations"] = sol.iterations;
  j["calls"] = sol.subproblems;
  j["active"] = sol.active_lmis.empty() ? static_cast<int>(problem.lmis().size())
                                        : static_cast<int>(sol.active_lmis.size());
  j["verdict"] = Verdict(problem, sol, t_offset);
  j["log"] = sol.raw_status;
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  std::string kind = "common";
  int n = 2;
  int points = 2;
  unsigned seed = 1;
  std::string export_path;
  std::set<std::string> only = {"ipopt", "csdp_lib"};
  lpv::IpoptBackendOptions ipopt_options;
  lpv::ipopt_internal::IpoptExperimentOptions experiments;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "missing value after " << a << "\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--kind") kind = next();
    else if (a == "--n") n = std::stoi(next());
    else if (a == "--points") points = std::stoi(next());
    else if (a == "--seed") seed = static_cast<unsigned>(std::stoul(next()));
    else if (a == "--export") export_path = next();
    else if (a == "--only") {
      only.clear();
      std::stringstream list(next());
      for (std::string item; std::getline(list, item, ',');) {
        if (item != "ipopt" && item != "ipopt_nocg" && item != "csdp_lib" && item != "csdp_lib_cg") {
          std::cerr << "bad --only entry " << item << "\n";
          return 2;
        }
        only.insert(item);
      }
    }
    else if (a == "--skip-ipopt") only.erase("ipopt");
    else if (a == "--skip-csdp") only.erase("csdp_lib");
    else if (a == "--no-epigraph-split") experiments.phase1_epigraph_split = false;
    else if (a == "--no-reuse-path") experiments.reuse_path = false;
    else if (a == "--early-gap") experiments.early_gap = std::stod(next());
    else if (a == "--no-interior-step") experiments.interior_step = false;
    else if (a == "--max-cosine") ipopt_options.constraint_generation.max_cosine = std::stod(next());
    else if (a == "--linear-solver") {
      const std::string v = next();
      if (v == "auto") ipopt_options.linear_solver = lpv::IpoptLinearSolver::kAuto;
      else if (v == "dense") ipopt_options.linear_solver = lpv::IpoptLinearSolver::kDense;
      else if (v == "mumps") ipopt_options.linear_solver = lpv::IpoptLinearSolver::kMumps;
      else {
        std::cerr << "bad --linear-solver " << v << "\n";
        return 2;
      }
    }
    else {
      std::cerr << "unknown argument " << a << "\n";
      return 2;
    }
  }
  if ((kind != "common" && kind != "rate" && kind != "synthesis") || n < 1 || points < 1) {
    std::cerr << "bad --kind/--n/--points\n";
    return 2;
  }
  // Problems near the stability boundary, so that some are certified and
  // some not: a random A0 with spectral abscissa -0.5 and perturbations of
  // size 0.3 (common), or A(rho) = A0 + rho A1 with |A1| ~ 0.3 and rate 1.
  std::unique_ptr<lpv::testing::MarginProblem> common;
  std::unique_ptr<lpv::testing::RateBoundedProblem> rate;
  std::unique_ptr<lpv::StateFeedbackLmi> synthesis;
  const LmiProblem* problem = nullptr;
  int t_offset = 0;
  const double kappa = 100.0;
  if (kind == "common") {
    common = lpv::testing::MakeMarginProblem(
        lpv::testing::RandomPolytope(n, points, 0.5, 0.3, seed), kappa, lpv::LmiRole::kSampled);
    problem = &common->problem;
    t_offset = problem->variable(common->t).offset;
  } else if (kind == "synthesis") {
    // The synthesis LMI of lpv synthesize (tests/support/synthesis_test_problem.h).
    synthesis = lpv::testing::MakeSynthesisBenchProblem(n, points, seed, kappa);
    problem = &synthesis->problem;
    t_offset = problem->variable(synthesis->t).offset;
  } else {
    const auto two = lpv::testing::RandomPolytope(n, 2, 0.5, 0.3, seed);
    rate = lpv::testing::MakeRateBoundedProblem(0.5 * (two[0] + two[1]), 0.5 * (two[1] - two[0]),
                                                points, 1.0, kappa, lpv::LmiRole::kSampled);
    problem = &rate->problem;
    t_offset = problem->variable(rate->t).offset;
  }
  nlohmann::json out;
  out["kind"] = kind;
  out["n"] = n;
  out["points"] = points;
  out["seed"] = seed;
  out["instruction_set"] = lpv::InstructionSet();
  out["lmis"] = problem->lmis().size();
  out["scalars"] = problem->num_scalars();
  if (!export_path.empty()) lpv::SaveSdpaSparse(*problem, export_path);
  // Whether the defaults apply constraint generation (the variants with and
  // without it differ only then).
  out["uses_cg"] = lpv::UsesConstraintGeneration(*problem, ipopt_options.constraint_generation);
  if (only.count("ipopt")) {
    auto ipopt = lpv::ipopt_internal::MakeIpoptSolverWith(ipopt_options, experiments);
    out["ipopt"] = Run(*ipopt, *problem, t_offset);
  }
  if (only.count("ipopt_nocg")) {
    lpv::IpoptBackendOptions all = ipopt_options;
    all.constraint_generation.threshold = -1;
    auto ipopt = lpv::ipopt_internal::MakeIpoptSolverWith(all, experiments);
    out["ipopt_nocg"] = Run(*ipopt, *problem, t_offset);
  }
  if (only.count("csdp_lib")) {
    auto csdp = lpv::MakeCsdpSolver();
    out["csdp_lib"] = Run(*csdp, *problem, t_offset);
  }
  if (only.count("csdp_lib_cg")) {
    auto csdp = lpv::MakeConstraintGenerationSolver(lpv::MakeCsdpSolver());
    out["csdp_lib_cg"] = Run(*csdp, *problem, t_offset);
  }
  std::cout << out.dump() << std::endl;
  return 0;
}
