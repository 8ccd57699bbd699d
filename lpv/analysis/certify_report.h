// The outcome of a certification (CertifyReport): a value that the
// strategies (box_polya.h, simplex_lyapunov.h, certify_scaling.h) and the
// dispatcher (certify.h) fill and everything above them (search, gain,
// evidence, JSON, the CLI) reads.
#ifndef LPV_ANALYSIS_CERTIFY_REPORT_H_
#define LPV_ANALYSIS_CERTIFY_REPORT_H_

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "lpv/analysis/frozen_analysis.h"
#include "lpv/analysis/lyapunov_basis.h"
#include "lpv/analysis/problem_scaling.h"
#include "lpv/analysis/whole_set_check.h"
#include "lpv/lmi/lmi_solver.h"
#include "lpv/lmi/verdict.h"

namespace lpv {

/// The rate term of a parameter-dependent P on a polytope bounded by slack
/// matrices instead of enumerated at the rate vertices (simplex_lyapunov.h):
/// with Q(alpha), Z(alpha) and X_j(alpha) homogeneous of degree g - 1
/// (exponents of HomogeneousExponents(N, g - 1)), X_j >= +-(dP/dalpha_j - Q)
/// and Z >= sum_j X_j on the simplex give dP/dt <= nu Z for every
/// admissible rate.
struct SimplexRateSlack {
  double nu = 0.0;                           ///< the bound on |alpha_i'| [1/s]
  std::vector<Eigen::MatrixXd> Q;            ///< one per exponent
  std::vector<Eigen::MatrixXd> Z;            ///< one per exponent
  std::vector<std::vector<Eigen::MatrixXd>> X;  ///< X[j][m], j over the N vertices
};

/// What a feasible verdict covers.
enum class CertificateGuarantee {
  kWholeSetRefinement,  ///< every point of the box: cell refinement closed
  kWholeSetConvexity,   ///< every point: vertex conditions and convexity
  kWholeSetPolya,       ///< every point of the simplex: Polya coefficient conditions
  kWholeSetBoxPolya,    ///< every point of the box: Bernstein (Polya) coefficient conditions
  kSamplesOnly,         ///< only the sample points (the verdict is then unknown)
  kNone,                ///< no certificate
};
/// "whole-set (cell refinement)", "whole-set (vertex convexity)",
/// "whole-set (Polya coefficients)", "whole-set (Bernstein coefficients on
/// the box)", "sample points only", "none".
const char* CertificateGuaranteeName(CertificateGuarantee g);

/// The outcome of Certify.
struct CertifyReport {
  Verdict verdict = Verdict::kUnknown;
  CertificateGuarantee guarantee = CertificateGuarantee::kNone;
  /// Feasible: alpha + margin / (2 p_max), a certified exponential decay
  /// rate of |x| in the metric of P [1/s] (coordinate-free: the figure to
  /// compare between classes and backends). 0 otherwise.
  double certified_decay_rate = 0.0;
  /// Feasible: certified_decay_rate / scaling.reference_rate, the decay
  /// rate in units of A's own rate: the same for A and cA. 0 otherwise.
  double scale_free_margin = 0.0;
  /// Feasible: certified lower bound of lambda_min(-(A'P + PA + 2 alpha P +
  /// dP/dt)) over the set and the rates [1/s], with p_min I <= P <= p_max I
  /// over the set, both in the scaled state coordinates z = D^{-1} x (P
  /// normalised by P <= I at the samples when the margin form found it, by
  /// P >= I when the feasibility form did). 0 otherwise.
  double margin = 0.0;
  double p_min = 0.0, p_max = 0.0;
  /// A verified P (feasible or marginal): ||x_P||_2 / min(p_min, margin /
  /// sigma), x_P the P_k's entries (upper triangles) in the scaled problem:
  /// the norm of the point that P gives in the feasibility form (P >= I,
  /// -Vdot >= I), which an infeasibility certificate of radius R excludes
  /// when it is below R. NaN otherwise.
  double condition_ratio = 0.0;
  /// A P passed the whole-set check but its condition_ratio is at least
  /// verdict.min_certified_radius: the verdict is unknown (see the file
  /// comment), margin and certified_decay_rate are 0, and these keep the
  /// figures of that P.
  bool marginal = false;
  double marginal_decay_rate = 0.0;
  /// The margin-form optimum t* of the last solve [1/s] (NaN when not
  /// solved).
  double lmi_margin = 0.0;
  /// The scale-free form the problem was solved and checked in.
  ProblemScaling scaling;
  /// A is constant and Hurwitz: P solves the Lyapunov equation (no LMI was
  /// solved; lyapunov_equation.h). The verdict is then exact (Lyapunov's
  /// theorem), so the resolution rule does not apply.
  bool lyapunov_equation = false;
  /// What was certified, for the summary: "affine P", "affine homogeneous P
  /// on the simplex, Polya order 0", ...
  std::string method;
  /// Unknown or infeasible: what the verdict rests on (one phrase; may be
  /// empty).
  std::string note;
  /// Infeasible: the verified certificate, one matrix per LMI of the
  /// feasibility form at `samples` (BuildLyapunovLmi kFeasibility, in the
  /// scaled problem), so that an evidence package can be re-checked.
  std::vector<Eigen::MatrixXd> infeasibility_certificate;
  FrozenAnalysis frozen;
  LyapunovClass lyapunov;
  LyapunovBasis basis;
  /// The certificate's P_k (feasible or marginal), in the original state
  /// coordinates: V = x' P(rho) x.
  std::vector<Eigen::MatrixXd> P;
  /// Part of a polytope certificate whose rate term was bounded by slack
  /// matrices (has_rate_slack; the matrices in the original coordinates,
  /// like P).
  bool has_rate_slack = false;
  SimplexRateSlack rate_slack;
  std::vector<Eigen::VectorXd> samples;
  std::vector<Eigen::VectorXd> rate_vertices;
  std::vector<std::string> parameter_names;
  /// The initial sample axes (per parameter; the whole-set check's first
  /// partition); empty for a polytope.
  std::vector<std::vector<double>> axes;
  /// Box Polya conditions: the number of Bernstein coefficient LMIs (P's
  /// and the derivative condition's over all rate vertices); 0 otherwise.
  std::size_t bernstein_coefficients = 0;
  int rounds = 0;  ///< LMI rounds (sample sets)
  int solves = 0;  ///< LMI solver calls
  double solve_seconds = 0.0;
  WholeSetCheck whole_set;        ///< last whole-set check (when run)
  /// The margin form's solution of the last round (a warm start for the
  /// next certification of a problem with the same decision variables, as
  /// in a bisection; null when not solved).
  std::shared_ptr<const LmiSolution> margin_solution;
  VerdictReport lmi_verdict;      ///< verification of the last solve
  SolverStatus solver_status = SolverStatus::kNotSet;
  std::string solver;
  std::string summary;  ///< one line
};

}  // namespace lpv

#endif  // LPV_ANALYSIS_CERTIFY_REPORT_H_
