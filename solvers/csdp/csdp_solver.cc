// The CSDP backend of LmiSolver (Debian's libsdp-dev, CSDP 6.2).
//
// Formulation. CSDP solves the pair
//   (P)  max tr(C X)   s.t. tr(A_i X) = a_i (i = 1..k),  X >= 0,
//   (D)  min a'y       s.t. sum_i y_i A_i - C = Z >= 0.
// An LmiProblem  min c'x + c0  s.t.  F_b(x) = F0_b + sum_k x_k F_kb >= m_b I,
// E x + e = 0  is posed as (D), one block per LMI:
//   y = z (see below), a = the objective, A_i(block b) = the coefficient of
//   y_i in F_b, C(block b) = -(F0_b - m_b I),  so that Z_b = F_b(x) - m_b I.
// CSDP's X (the multipliers of (D)) is returned as lmi_duals.
//
// Equalities are eliminated before CSDP sees the problem: x = x0 + N z with
// x0 the least-norm solution of E x = -e and N an orthonormal basis of the
// null space of E (both from an SVD of E). The alternative, writing each row
// as the pair of inequalities +-(E x + e) >= 0 in a diagonal block, forces
// that block's slack to zero at every feasible point, so (D) has no interior
// point and (P) an unbounded optimal set: an interior-point method then
// loses accuracy or stalls. The elimination costs the sparsity of the F_k
// (each z_j mixes several x_k), which does not matter for a second opinion.
//
// Parameters. libsdp's only driver that allocates CSDP's work space,
// easy_sdp(), takes no parameters: it calls initparams(), which reads
// ./param.csdp from the working directory (and prints at printlevel 1 by
// default), and it calls user_exit(), CSDP's per-iteration hook (a routine
// of its own in libsdp whose default never stops), at every iteration.
// libsdp.so calls both through its PLT (objdump: initparams@plt,
// user_exit@plt), so the definitions in this file take precedence. While a CsdpSolver::Solve is
// running on the calling thread, they return the solver's own parameters
// (never reading the working directory) and count iterations / enforce the
// time limit; on any other thread, or outside a solve, they forward to
// libsdp's own definitions (dlsym RTLD_NEXT), so other users of CSDP in the
// process see no change.
//
// Thread safety. CSDP keeps no documented re-entrancy guarantee; every call
// into it is serialised by one process-wide mutex.
//
// Memory. Every structure handed to CSDP is allocated with malloc (CSDP
// frees it with free_prob()); the guard below frees it on every path.
// CSDP itself calls exit() when its own allocations fail.
#include "lpv/lmi/csdp_solver.h"

#include <dlfcn.h>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <mutex>
#include <new>
#include <string>
#include <utility>
#include <vector>

extern "C" {
#include <csdp/declarations.h>
}

#include "lpv/core/error.h"
#include "lpv/lmi/reduced_problem.h"

namespace lpv {
namespace {

/// What the interposed CSDP hooks need while one of our solves runs.
struct CsdpCallContext {
  paramstruc params{};
  int printlevel = 0;
  int iterations = 0;
  std::chrono::steady_clock::time_point start;
  double time_limit_seconds = std::numeric_limits<double>::infinity();
  bool time_limit_hit = false;
};

/// The context of the solve running on this thread (null outside a solve).
thread_local CsdpCallContext* active_context = nullptr;

/// The process-wide lock around every call into CSDP.
std::mutex& CsdpMutex() {
  static std::mutex mutex;
  return mutex;
}

/// CSDP 6.2's documented defaults (the values initparams() uses when no
/// param.csdp exists; CSDP user's guide, "param.csdp").
paramstruc CsdpDefaultParameters() {
  paramstruc p{};
  p.axtol = 1.0e-8;
  p.atytol = 1.0e-8;
  p.objtol = 1.0e-8;
  p.pinftol = 1.0e8;
  p.dinftol = 1.0e8;
  p.maxiter = 100;
  p.minstepfrac = 0.90;
  p.maxstepfrac = 0.97;
  p.minstepp = 1.0e-8;
  p.minstepd = 1.0e-8;
  p.usexzgap = 1;
  p.tweakgap = 0;
  p.affine = 0;
  p.perturbobj = 1;
  p.fastmode = 0;
  return p;
}

using InitParamsFn = void (*)(paramstruc*, int*);
using UserExitFn = int (*)(int, int, blockmatrix, double*, double, double, double,
                           constraintmatrix*, blockmatrix, double*, blockmatrix, paramstruc);

template <typename Fn>
Fn NextDefinition(const char* symbol) {
  void* p = dlsym(RTLD_NEXT, symbol);
  Fn fn = nullptr;
  static_assert(sizeof(fn) == sizeof(p), "function and object pointers differ in size");
  std::memcpy(&fn, &p, sizeof(fn));
  return fn;
}

/// The CSDP problem data and solution, owned; freed with free_prob().
class CsdpData {
 public:
  CsdpData() = default;
  CsdpData(const CsdpData&) = delete;
  CsdpData& operator=(const CsdpData&) = delete;
  ~CsdpData() { Free(); }

  /// Allocates C (blocks of the given sizes, zero), a and the constraint
  /// array for k scalars (empty lists). Throws std::bad_alloc.
  void Allocate(const std::vector<int>& block_sizes, int k) {
    k_ = k;
    n_ = 0;
    C_.nblocks = static_cast<int>(block_sizes.size());
    C_.blocks = static_cast<blockrec*>(Calloc(block_sizes.size() + 1, sizeof(blockrec)));
    for (int b = 1; b <= C_.nblocks; ++b) {
      const int size = block_sizes[static_cast<std::size_t>(b - 1)];
      C_.blocks[b].blockcategory = MATRIX;
      C_.blocks[b].blocksize = size;
      C_.blocks[b].data.mat = static_cast<double*>(
          Calloc(static_cast<std::size_t>(size) * static_cast<std::size_t>(size), sizeof(double)));
      n_ += size;
    }
    a_ = static_cast<double*>(Calloc(static_cast<std::size_t>(k) + 1, sizeof(double)));
    constraints_ = static_cast<constraintmatrix*>(
        Calloc(static_cast<std::size_t>(k) + 1, sizeof(constraintmatrix)));
  }

  /// Appends block `block` (1-based) of constraint i (1-based) with the given
  /// upper-triangle entries (1-based row <= col). Blocks must be appended in
  /// increasing block order per constraint.
  void AppendBlock(int i, int block, const std::vector<std::pair<int, int>>& ij,
                   const std::vector<double>& values) {
    auto* sb = static_cast<sparseblock*>(Calloc(1, sizeof(sparseblock)));
    const std::size_t nnz = values.size();
    sb->entries = static_cast<double*>(Calloc(nnz + 1, sizeof(double)));
    sb->iindices = static_cast<int*>(Calloc(nnz + 1, sizeof(int)));
    sb->jindices = static_cast<int*>(Calloc(nnz + 1, sizeof(int)));
    for (std::size_t e = 0; e < nnz; ++e) {
      sb->entries[e + 1] = values[e];
      sb->iindices[e + 1] = ij[e].first;
      sb->jindices[e + 1] = ij[e].second;
    }
    sb->numentries = static_cast<int>(nnz);
    sb->blocknum = block;
    sb->blocksize = C_.blocks[block].blocksize;
    sb->constraintnum = i;
    sb->issparse = 1;
    sb->next = nullptr;
    sb->nextbyblock = nullptr;
    sparseblock** tail = &constraints_[i].blocks;
    while (*tail != nullptr) tail = &(*tail)->next;
    *tail = sb;
  }

  blockmatrix& C() { return C_; }
  double* a() { return a_; }
  constraintmatrix* constraints() { return constraints_; }
  blockmatrix& X() { return X_; }
  double*& y() { return y_; }
  blockmatrix& Z() { return Z_; }
  int n() const { return n_; }
  int k() const { return k_; }
  void MarkSolutionAllocated() { solution_allocated_ = true; }

 private:
  static void* Calloc(std::size_t count, std::size_t size) {
    void* p = std::calloc(count, size);
    if (p == nullptr) throw std::bad_alloc();
    return p;
  }

  void Free() {
    if (solution_allocated_) {
      // Frees C, a, the constraints (every block list) and X, y, Z.
      free_prob(n_, k_, C_, a_, constraints_, X_, y_, Z_);
      return;
    }
    if (constraints_ != nullptr) {
      for (int i = 1; i <= k_; ++i) {
        sparseblock* sb = constraints_[i].blocks;
        while (sb != nullptr) {
          sparseblock* next = sb->next;
          std::free(sb->entries);
          std::free(sb->iindices);
          std::free(sb->jindices);
          std::free(sb);
          sb = next;
        }
      }
      std::free(constraints_);
    }
    std::free(a_);
    if (C_.blocks != nullptr) {
      for (int b = 1; b <= C_.nblocks; ++b) std::free(C_.blocks[b].data.mat);
      std::free(C_.blocks);
    }
  }

  int n_ = 0;
  int k_ = 0;
  blockmatrix C_{0, nullptr};
  double* a_ = nullptr;
  constraintmatrix* constraints_ = nullptr;
  blockmatrix X_{0, nullptr};
  double* y_ = nullptr;
  blockmatrix Z_{0, nullptr};
  bool solution_allocated_ = false;
};

/// Entry (i, j) (0-based) of block `b` of a CSDP block matrix.
double BlockEntry(const blockrec& block, int i, int j) {
  if (block.blockcategory == DIAG) return i == j ? block.data.vec[i + 1] : 0.0;
  return block.data.mat[ijtok(i + 1, j + 1, block.blocksize)];
}

/// CSDP return codes (CSDP user's guide, "easy_sdp" return values).
const char* CsdpCodeText(int code) {
  switch (code) {
    case 0:
      return "success: problem solved to full accuracy";
    case 1:
      return "success: problem (P) primal infeasible";
    case 2:
      return "success: problem (D) dual infeasible";
    case 3:
      return "partial success: solution found, full accuracy not achieved";
    case 4:
      return "failure: maximum iterations reached";
    case 5:
      return "failure: stuck at edge of primal feasibility";
    case 6:
      return "failure: stuck at edge of dual feasibility";
    case 7:
      return "failure: lack of progress";
    case 8:
      return "failure: X, Z or O singular";
    case 9:
      return "failure: NaN or Inf detected";
    case 10:
      return "failure (code 10)";
    default:
      return "failure";
  }
}

/// Maps a CSDP return code to the library's status.
///
/// Our LMI problem is CSDP's (D): "primal" in our enum means the LMI set,
/// CSDP's "primal" means (P). Hence:
///  - code 1, (P) infeasible: CSDP found y with a'y < 0 and sum y_i A_i >= 0,
///    a direction along which (D) stays feasible and its objective decreases
///    without bound; (D) is unbounded below if it is feasible at all (or
///    infeasible too). Our kDualInfeasible: "objective unbounded below".
///  - code 2, (D) infeasible: CSDP found X >= 0 with tr(A_i X) = 0 and
///    tr(C X) > 0, a theorem-of-alternatives certificate that no x satisfies
///    the LMIs. Our kPrimalInfeasible: "the LMI set is empty"; X is returned
///    in lmi_duals for the verdict layer to check.
///  - 3 (accuracy not reached) and 5..10 are numerical failures; 4 is the
///    iteration limit. A stop requested by our user_exit() is the time limit
///    (CSDP 6.2 then returns 10, measured; the flag, not the code, decides).
SolverStatus MapCsdpCode(int code, bool time_limit_hit) {
  if (time_limit_hit && code != 0 && code != 1 && code != 2) return SolverStatus::kTimeLimit;
  switch (code) {
    case 0:
      return SolverStatus::kSolved;
    case 1:
      return SolverStatus::kDualInfeasible;
    case 2:
      return SolverStatus::kPrimalInfeasible;
    case 4:
      return SolverStatus::kIterationLimit;
    default:
      return SolverStatus::kNumericalFailure;
  }
}

class CsdpSolver final : public LmiSolver {
 public:
  std::string name() const override { return "csdp"; }
  bool available() const override { return true; }
  LmiSolution Solve(const LmiProblem& problem, const LmiSolveOptions& options) override;
};

LmiSolution CsdpSolver::Solve(const LmiProblem& problem, const LmiSolveOptions& options) {
  CheckSolveOptions(options, "csdp solver options");
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&start] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  LmiSolution sol;
  sol.solver = name();
  const int nx = problem.num_scalars();
  sol.x = Eigen::VectorXd::Zero(nx);
  if (problem.lmis().empty() || nx == 0) {
    sol.status = SolverStatus::kInvalidProblem;
    sol.raw_status = "csdp backend needs at least one LMI and one decision scalar";
    sol.seconds = elapsed();
    return sol;
  }

  // Equalities eliminated (x = x0 + T z, lpv/lmi/reduced_problem.h); the
  // blocks are F_b(x0 + T z) - margin I = G0 + sum_j z_j G_j.
  const ReducedProblem reduced = ReduceProblem(problem);
  if (!reduced.equalities_consistent) {
    sol.status = SolverStatus::kPrimalInfeasible;
    sol.x = reduced.x0;
    sol.raw_status = "equality constraints inconsistent (least-squares residual " +
                     FormatNumber(reduced.equality_residual) + "); CSDP not called";
    sol.seconds = elapsed();
    return sol;
  }
  const int m = reduced.num_reduced;
  const std::vector<ReducedBlock>& blocks = reduced.blocks;
  const std::vector<bool>& used = reduced.used;
  const Eigen::VectorXd& c_red = reduced.cost;
  const double offset = reduced.cost_offset;

  // Scalars that appear in no LMI are left at 0 (CSDP cannot take a zero
  // constraint matrix); with a nonzero cost the objective is unbounded below
  // whenever the rest is feasible.
  std::vector<int> csdp_index(static_cast<std::size_t>(m), 0);  // 1-based, 0 = unused
  std::vector<int> reduced_of;                                  // csdp i-1 -> j
  bool free_direction_with_cost = false;
  const double c_scale = std::max(1.0, c_red.size() > 0 ? c_red.cwiseAbs().maxCoeff() : 0.0);
  for (int j = 0; j < m; ++j) {
    if (used[static_cast<std::size_t>(j)]) {
      reduced_of.push_back(j);
      csdp_index[static_cast<std::size_t>(j)] = static_cast<int>(reduced_of.size());
    } else if (std::abs(c_red(j)) > 1e-12 * c_scale) {
      free_direction_with_cost = true;
    }
  }
  const int k = static_cast<int>(reduced_of.size());

  Eigen::VectorXd z = Eigen::VectorXd::Zero(m);
  const auto set_x = [&] { sol.x = reduced.Expand(z); };

  if (k == 0) {
    // Nothing for CSDP to decide: x = x0; check the LMIs by eigenvalues.
    set_x();
    bool feasible = true;
    for (const ReducedBlock& rb : blocks) {
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(rb.constant, Eigen::EigenvaluesOnly);
      const double scale = std::max(1.0, rb.constant.cwiseAbs().maxCoeff());
      // 1e-9 relative: roundoff of the eigenvalue computation and of x0.
      if (eig.eigenvalues().minCoeff() < -1e-9 * scale) feasible = false;
    }
    sol.status = !feasible                  ? SolverStatus::kPrimalInfeasible
                 : free_direction_with_cost ? SolverStatus::kDualInfeasible
                                            : SolverStatus::kSolved;
    sol.primal_objective = offset;
    sol.raw_status = "no free scalar after eliminating the equalities; CSDP not called";
    sol.seconds = elapsed();
    return sol;
  }

  CsdpData data;
  {
    std::vector<int> sizes;
    for (const ReducedBlock& rb : blocks) sizes.push_back(static_cast<int>(rb.constant.rows()));
    data.Allocate(sizes, k);
  }
  for (int b = 0; b < static_cast<int>(blocks.size()); ++b) {
    const ReducedBlock& rb = blocks[static_cast<std::size_t>(b)];
    blockrec& cb = data.C().blocks[b + 1];
    for (int j = 1; j <= cb.blocksize; ++j) {
      for (int i = 1; i <= cb.blocksize; ++i) {
        cb.data.mat[ijtok(i, j, cb.blocksize)] = -rb.constant(i - 1, j - 1);
      }
    }
  }
  for (int i = 1; i <= k; ++i) data.a()[i] = c_red(reduced_of[static_cast<std::size_t>(i - 1)]);
  // Per CSDP index, its blocks in increasing block order.
  std::vector<std::vector<std::pair<int, const Eigen::SparseMatrix<double>*>>> by_scalar(
      static_cast<std::size_t>(k));
  for (int b = 0; b < static_cast<int>(blocks.size()); ++b) {
    const ReducedBlock& rb = blocks[static_cast<std::size_t>(b)];
    for (std::size_t t = 0; t < rb.vars.size(); ++t) {
      const int i = csdp_index[static_cast<std::size_t>(rb.vars[t])];
      if (i == 0 || rb.terms[t].nonZeros() == 0) continue;
      by_scalar[static_cast<std::size_t>(i - 1)].emplace_back(b + 1, &rb.terms[t]);
    }
  }
  for (int i = 1; i <= k; ++i) {
    for (const auto& [block, G] : by_scalar[static_cast<std::size_t>(i - 1)]) {
      std::vector<std::pair<int, int>> ij;
      std::vector<double> values;
      for (int col = 0; col < G->outerSize(); ++col) {
        for (Eigen::SparseMatrix<double>::InnerIterator it(*G, col); it; ++it) {
          if (it.row() > it.col() || it.value() == 0.0) continue;  // upper triangle
          ij.emplace_back(static_cast<int>(it.row()) + 1, static_cast<int>(it.col()) + 1);
          values.push_back(it.value());
        }
      }
      if (!values.empty()) data.AppendBlock(i, block, ij, values);
    }
  }

  CsdpCallContext context;
  context.params = CsdpDefaultParameters();
  context.params.maxiter = options.max_iterations;
  context.params.axtol = options.tolerance;
  context.params.atytol = options.tolerance;
  context.params.objtol = options.tolerance;
  context.printlevel = options.verbose ? 1 : 0;
  context.start = start;
  context.time_limit_seconds = options.time_limit_seconds;

  int code = -1;
  double pobj = 0.0;
  double dobj = 0.0;
  {
    std::lock_guard<std::mutex> lock(CsdpMutex());
    active_context = &context;
    initsoln(data.n(), data.k(), data.C(), data.a(), data.constraints(), &data.X(), &data.y(),
             &data.Z());
    data.MarkSolutionAllocated();
    code = easy_sdp(data.n(), data.k(), data.C(), data.a(), data.constraints(), 0.0, &data.X(),
                    &data.y(), &data.Z(), &pobj, &dobj);
    active_context = nullptr;
  }

  for (int i = 1; i <= k; ++i) z(reduced_of[static_cast<std::size_t>(i - 1)]) = data.y()[i];
  set_x();
  sol.lmi_duals.reserve(blocks.size());
  for (int b = 1; b <= data.X().nblocks; ++b) {
    const blockrec& xb = data.X().blocks[b];
    Eigen::MatrixXd Xb(xb.blocksize, xb.blocksize);
    for (int j = 0; j < xb.blocksize; ++j) {
      for (int i = 0; i < xb.blocksize; ++i) Xb(i, j) = BlockEntry(xb, i, j);
    }
    sol.lmi_duals.push_back(std::move(Xb));
  }
  // Equality multipliers of the Lagrangian
  //   c'x - sum_b tr(X_b (F_b(x) - m_b I)) + lambda'(E x + e).
  sol.equality_duals = reduced.EqualityDuals(problem, sol.lmi_duals);
  // (D) is our minimisation: its value a'y (+ offset) is our primal
  // objective; (P)'s tr(C X) (+ offset) is the value of our dual.
  sol.primal_objective = dobj + offset;
  sol.dual_objective = pobj + offset;
  sol.iterations = context.iterations;
  sol.status = MapCsdpCode(code, context.time_limit_hit);
  if (sol.status == SolverStatus::kSolved && free_direction_with_cost) {
    sol.status = SolverStatus::kDualInfeasible;
  }
  sol.raw_status = "csdp " + std::to_string(code) + ": " + CsdpCodeText(code);
  if (context.time_limit_hit) sol.raw_status += " (stopped at the time limit)";
  if (free_direction_with_cost) {
    sol.raw_status += "; a scalar with nonzero cost appears in no LMI (objective unbounded)";
  }
  sol.seconds = elapsed();
  return sol;
}

}  // namespace

std::unique_ptr<LmiSolver> MakeCsdpSolver() { return std::make_unique<CsdpSolver>(); }

}  // namespace lpv

// Replacements of libsdp's hooks (see the file comment). Exported with
// default visibility so that libsdp.so's PLT calls bind to them.
extern "C" {

__attribute__((visibility("default"))) void initparams(struct paramstruc* params,
                                                       int* pprintlevel) {
  if (lpv::active_context != nullptr) {
    *params = lpv::active_context->params;
    *pprintlevel = lpv::active_context->printlevel;
    return;
  }
  static const auto next = lpv::NextDefinition<lpv::InitParamsFn>("initparams");
  if (next != nullptr) {
    next(params, pprintlevel);
  } else {
    *params = lpv::CsdpDefaultParameters();
    *pprintlevel = 1;
  }
}

__attribute__((visibility("default"))) int user_exit(
    int n, int k, struct blockmatrix C, double* a, double dobj, double pobj, double constant_offset,
    struct constraintmatrix* constraints, struct blockmatrix X, double* y, struct blockmatrix Z,
    struct paramstruc params) {
  lpv::CsdpCallContext* context = lpv::active_context;
  if (context != nullptr) {
    ++context->iterations;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - context->start).count();
    if (elapsed > context->time_limit_seconds) {
      context->time_limit_hit = true;
      return 1;
    }
    return 0;
  }
  static const auto next = lpv::NextDefinition<lpv::UserExitFn>("user_exit");
  return next != nullptr
             ? next(n, k, C, a, dobj, pobj, constant_offset, constraints, X, y, Z, params)
             : 0;
}

}  // extern "C"
