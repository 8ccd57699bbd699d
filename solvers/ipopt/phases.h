// The two phases of an Ipopt LMI solve on one set of blocks: phase 1 (max t
// s.t. G_b(z) >= t I, |z| <= box: a strictly feasible point or an
// infeasibility certificate; phase1.cc) and phase 2 (min c'z s.t.
// G_b(z) >= 0 from that point; phase2.cc), in the barrier or the pivot
// formulation (ipopt_options.h). Internal to solvers/ipopt.
#ifndef LPV_SOLVERS_IPOPT_PHASES_H_
#define LPV_SOLVERS_IPOPT_PHASES_H_

#include <limits>
#include <vector>

#include <Eigen/Core>

#include "lpv/lmi/ipopt_solver.h"
#include "lpv/lmi/lmi_solver.h"
#include "solvers/ipopt/barrier_path.h"
#include "solvers/ipopt/ipopt_call.h"
#include "solvers/ipopt/ipopt_options.h"

namespace lpv::ipopt_internal {

/// Outcome of solving on one set of blocks.
struct SubResult {
  SolverStatus status = SolverStatus::kNotSet;
  Eigen::VectorXd z;                  ///< reduced scalars
  std::vector<Eigen::MatrixXd> duals;  ///< per block of the reduced problem
  double objective = std::numeric_limits<double>::quiet_NaN();
  bool phase1_infeasible = false;
};

/// Smallest eigenvalue of block b at z.
double MinEigenvalue(const ReducedProblem& rp, int b, const Eigen::VectorXd& z);
/// The least eigenvalue of the blocks `blocks` at z (+inf when there are none).
double LeastEigenvalue(const ReducedProblem& rp, const std::vector<int>& blocks,
                       const Eigen::VectorXd& z);

/// The phases over the reduced problem ctx.reduced: `vars` are the reduced
/// scalars that appear in some block, `blocks` the blocks of the set solved.
class Phases {
 public:
  Phases(const IpoptBackendOptions& o, const IpoptExperimentOptions& e) : o_(o), e_(e) {}

  /// Phase 1 from z0 (SplitPhase1 first), then phase 2 when there is a cost
  /// (`has_cost`), from phase 1's point; phase 2's centred points go to
  /// *trail. A phase-1 certificate is reported as kPrimalInfeasible, t* = 0
  /// without one as kNumericalFailure.
  SubResult SolveBlocks(const std::vector<int>& vars, const std::vector<int>& blocks,
                        const Eigen::VectorXd& z0, bool has_cost, SolveContext& ctx,
                        std::vector<TrailPoint>* trail = nullptr) const;
  /// Phase 2: min c'z s.t. G_b(z) >= 0, from a strictly feasible z1.
  SubResult Phase2(const std::vector<int>& vars, const std::vector<int>& blocks,
                   const Eigen::VectorXd& z1, SolveContext& ctx,
                   std::vector<TrailPoint>* trail = nullptr) const;

 private:
  /// Phase 1: max t s.t. G_b(z) >= t I (b in blocks), |z| <= box, stopped
  /// once t >= stop_t; t in *t_out.
  SubResult Phase1(const std::vector<int>& vars, const std::vector<int>& blocks,
                   const Eigen::VectorXd& z0, double stop_t, SolveContext& ctx,
                   double* t_out) const;
  /// Phase 1 on the blocks without epigraph scalars (epigraph_split.h),
  /// then the scalars shifted so that their blocks are inside by the kept
  /// blocks' margin: true with the result in *p1 and its least eigenvalue
  /// in *t1 (a failure or certificate of the kept blocks included; when the
  /// shift fails, Phase1 on every block from the kept blocks' point). False
  /// (run Phase1) when the option is off, the problem has no such scalars,
  /// or the start is inside every block already.
  bool SplitPhase1(const std::vector<int>& vars, const std::vector<int>& blocks,
                   const Eigen::VectorXd& z0, double stop_t, SolveContext& ctx, SubResult* p1,
                   double* t1) const;
  /// The barrier formulation's phase-2 path (Phase2).
  PathEnd Phase2Path(const std::vector<int>& vars, const std::vector<int>& blocks,
                     const Eigen::VectorXd& z1, SolveContext& ctx,
                     std::vector<TrailPoint>* trail, PathShape* shape) const;

  IpoptBackendOptions o_;
  IpoptExperimentOptions e_;
};

}  // namespace lpv::ipopt_internal

#endif  // LPV_SOLVERS_IPOPT_PHASES_H_
