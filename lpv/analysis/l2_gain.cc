#include "lpv/analysis/l2_gain.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "lpv/analysis/lyapunov_lmi.h"
#include "lpv/analysis/simplex_lyapunov.h"
#include "lpv/analysis/simplex_polynomial.h"
#include "lpv/analysis/frozen_analysis.h"
#include "lpv/analysis/sample_points.h"
#include "lpv/analysis/symmetric_eigen.h"
#include "lpv/core/error.h"
#include "lpv/lmi/definiteness.h"

namespace lpv {

namespace {

constexpr const char* kSource = "L2 gain";

struct Plant {
  const MatrixFunction& A;
  const MatrixFunction& B;
  const MatrixFunction& C;
  const MatrixFunction& D;
};

struct BrlLmi {
  LmiProblem problem;
  std::vector<VariableId> P;
  VariableId gamma;  // kMinGamma only
  VariableId t;      // kMargin only
};

// The bounded-real-lemma LMI at the samples: kMinGamma (gamma_fixed < 0):
// min gamma s.t. P(rho_s) >= 0, -N >= 0; kMargin: max t s.t.
// t I <= P(rho_s) <= p_cap I, -N(gamma_fixed) >= t I, t <= 1.
BrlLmi BuildBrl(const Plant& plant, const LyapunovBasis& basis, const std::vector<Eigen::VectorXd>& samples,
                const std::vector<Eigen::VectorXd>& rates, double gamma_fixed, double p_cap,
                const std::vector<std::string>& names) {
  const bool min_gamma = gamma_fixed < 0.0;
  const int n = static_cast<int>(plant.A.rows());
  const Eigen::Index m = plant.B.cols(), p = plant.C.rows();
  BrlLmi lmi;
  LmiProblem& problem = lmi.problem;
  for (std::size_t k = 0; k < basis.size(); ++k) {
    lmi.P.push_back(problem.AddSymmetric(basis.size() == 1 ? "P" : "P" + std::to_string(k), n));
  }
  if (min_gamma) {
    lmi.gamma = problem.AddScalar("gamma");
  } else {
    lmi.t = problem.AddScalar("t");
  }
  const bool constant = basis.size() == 1;
  const LmiRole role = LmiRole::kSampled;
  auto margin_term = [&](Eigen::Index size) {
    return min_gamma ? LmiExpression(size, size)
                     : problem.Scaled(lmi.t, Eigen::MatrixXd::Identity(size, size));
  };
  for (std::size_t s = 0; s < samples.size(); ++s) {
    const Eigen::VectorXd& rho = samples[s];
    const Eigen::VectorXd w = basis.Values(rho);
    LmiExpression P(n, n);
    for (std::size_t k = 0; k < basis.size(); ++k) {
      if (w(static_cast<Eigen::Index>(k)) != 0.0) P += w(static_cast<Eigen::Index>(k)) * problem.Var(lmi.P[k]);
    }
    const std::string label = PointLabel(names, rho);
    if (!constant || s == 0) {
      problem.AddLmi(constant ? "P > 0" : "P > 0 at " + label, P - margin_term(n), 0.0,
                     constant ? LmiRole::kRequired : role);
      // The margin form is not homogeneous in P: cap it so that it stays bounded.
      if (!min_gamma) {
        problem.AddLmi(constant ? "P <= cap I" : "P <= cap I at " + label,
                       LmiExpression::Constant(p_cap * Eigen::MatrixXd::Identity(n, n)) - P, 0.0,
                       constant ? LmiRole::kRequired : role);
      }
    }
    const Eigen::MatrixXd a = plant.A.Evaluate(rho), b = plant.B.Evaluate(rho), c = plant.C.Evaluate(rho),
                          d = plant.D.Evaluate(rho);
    if (!a.allFinite() || !b.allFinite() || !c.allFinite() || !d.allFinite()) {
      ThrowInputError(kSource, "model", "non-finite entry at " + label);
    }
    for (const Eigen::VectorXd& v : rates) {
      const Eigen::VectorXd rate = basis.RateDerivatives(rho, v);
      LmiExpression top(n, n);
      for (std::size_t k = 0; k < basis.size(); ++k) {
        const auto kk = static_cast<Eigen::Index>(k);
        const LmiExpression X = problem.Var(lmi.P[k]);
        if (w(kk) != 0.0) top += w(kk) * (a.transpose() * X + X * a);
        if (rate(kk) != 0.0) top += rate(kk) * X;
      }
      const LmiExpression pb = P * b;
      const LmiExpression gamma_w =
          min_gamma ? problem.Scaled(lmi.gamma, -Eigen::MatrixXd::Identity(m, m))
                    : LmiExpression::Constant(-gamma_fixed * Eigen::MatrixXd::Identity(m, m));
      const LmiExpression gamma_z =
          min_gamma ? problem.Scaled(lmi.gamma, -Eigen::MatrixXd::Identity(p, p))
                    : LmiExpression::Constant(-gamma_fixed * Eigen::MatrixXd::Identity(p, p));
      const LmiExpression N = LmiExpression::Block(
          {{top, pb, LmiExpression::Constant(c.transpose())},
           {pb.Transposed(), gamma_w, LmiExpression::Constant(d.transpose())},
           {LmiExpression::Constant(c), LmiExpression::Constant(d), gamma_z}});
      std::ostringstream name;
      name << "bounded real at " << label;
      if (rates.size() > 1) name << ", rate " << v.transpose();
      problem.AddLmi(name.str(), -N - margin_term(N.rows()), 0.0,
                     constant && samples.size() == 1 ? LmiRole::kRequired : role);
    }
  }
  if (min_gamma) {
    MinimiseScalar(problem, lmi.gamma);
  } else {
    AddMarginObjective(problem, lmi.t, 1.0);
  }
  return lmi;
}

// The leaves of the bounded-real matrix, cached so that the functions of
// all rate vertices share one evaluation and bound per cell.
struct BrlLeaves {
  MatrixFunctionPtr a, b, c, d, p, pb;
  std::vector<MatrixFunctionPtr> dp;  // dP/drho_j (null where P does not depend on rho_j)
};

BrlLeaves MakeLeaves(const Plant& plant, const LyapunovBasis& basis, const std::vector<Eigen::MatrixXd>& P) {
  BrlLeaves l;
  l.a = Cached(Borrowed(plant.A));
  l.b = Cached(Borrowed(plant.B));
  l.c = Cached(Borrowed(plant.C));
  l.d = Cached(Borrowed(plant.D));
  l.p = Cached(basis.Function(P));
  l.pb = Cached(Product(l.p, l.b));
  l.dp.resize(basis.dims());
  for (std::size_t j = 0; j < basis.dims(); ++j) {
    if (basis.depends[j]) l.dp[j] = Cached(basis.DerivativeFunction(P, j));
  }
  return l;
}

// -N(rho, v) at gamma as a MatrixFunction, for the whole-set check.
MatrixFunctionPtr NegatedBrl(const BrlLeaves& l, const Eigen::VectorXd& v, double gamma) {
  const std::size_t d = l.dp.size();
  MatrixFunctionPtr top = Sum(Product(Transposed(l.a), l.p), Product(l.p, l.a));
  for (std::size_t j = 0; j < d; ++j) {
    const double vj = v(static_cast<Eigen::Index>(j));
    if (vj != 0.0 && l.dp[j]) top = Sum(top, Scaled(vj, l.dp[j]));
  }
  const Eigen::Index m = l.b->cols(), p = l.c->rows();
  const MatrixFunctionPtr gw = MakeConstantFunction(-gamma * Eigen::MatrixXd::Identity(m, m), d);
  const MatrixFunctionPtr gz = MakeConstantFunction(-gamma * Eigen::MatrixXd::Identity(p, p), d);
  return Scaled(-1.0, Block({{top, l.pb, Transposed(l.c)}, {Transposed(l.pb), gw, Transposed(l.d)}, {l.c, l.d, gz}}));
}

void Finish(L2GainReport* report) {
  if (report->verdict != Verdict::kFeasible) report->gamma = std::numeric_limits<double>::infinity();
  std::ostringstream s;
  s << VerdictName(report->verdict) << " (" << report->lyapunov.ToString() << " P, "
    << CertificateGuaranteeName(report->guarantee) << ")";
  if (report->verdict == Verdict::kFeasible) s << ": gamma <= " << FormatNumber(report->gamma);
  if (report->verdict == Verdict::kInfeasible) s << ": " << report->lmi_verdict.summary;
  s << "; frozen " << (report->frozen.stable ? "stable" : "unstable") << "; " << report->rounds << " round"
    << (report->rounds == 1 ? "" : "s") << ", " << report->solves << " solves";
  report->summary = s.str();
}

// Step 2 of the file comment at gamma_c: max t with t I <= P <= p_cap I and
// -N(gamma_c) >= t I at report's samples and rate vertices, then the P of
// t*/2, checked by lpv/lmi/verdict.h (report->lmi_verdict when the check
// ran). Counts the solve in *report. False (no P) when the solve returned no
// point, t* <= 0 or the check failed.
bool StrictlyFeasibleP(const Plant& plant, double gamma_c, double p_cap, const std::vector<std::string>& names,
                       LmiSolver& solver, const L2GainOptions& options, L2GainReport* report,
                       std::vector<Eigen::MatrixXd>* P) {
  const BrlLmi lmi = BuildBrl(plant, report->basis, report->samples, report->rate_vertices, gamma_c, p_cap, names);
  LmiSolution s = solver.Solve(lmi.problem, options.solve);
  ++report->solves;
  report->solver_status = s.status;
  if (s.x.size() != lmi.problem.num_scalars()) return false;
  const int t = lmi.problem.variable(lmi.t).offset;
  if (!(s.x(t) > 0.0)) return false;
  s.x(t) *= 0.5;
  report->lmi_verdict = Verify(lmi.problem, s, options.verdict);
  if (report->lmi_verdict.verdict != Verdict::kFeasible) return false;
  P->clear();
  for (VariableId v : lmi.P) P->push_back(lmi.problem.VariableValue(v, s.x));
  return true;
}

// The functions that must be positive definite for gamma: P and -N(., v,
// gamma) at every rate vertex of report.
std::vector<MatrixFunctionPtr> BrlFunctions(const Plant& plant, const L2GainReport& report,
                                            const std::vector<Eigen::MatrixXd>& P, double gamma) {
  const BrlLeaves leaves = MakeLeaves(plant, report.basis, P);
  std::vector<MatrixFunctionPtr> functions{leaves.p};
  for (const Eigen::VectorXd& v : report.rate_vertices) functions.push_back(NegatedBrl(leaves, v, gamma));
  return functions;
}

L2GainReport Run(const Plant& plant, const ParameterSet* parameters, const std::vector<Eigen::VectorXd>* vertices,
                 FrozenAnalysis frozen, LyapunovBasis basis, std::vector<Eigen::VectorXd> rates,
                 std::vector<std::string> names, LmiSolver& solver, const L2GainOptions& options,
                 bool convexity) {
  L2GainReport report;
  report.lyapunov = options.lyapunov;
  report.frozen = std::move(frozen);
  report.basis = std::move(basis);
  report.rate_vertices = std::move(rates);
  const std::size_t d = report.basis.dims();
  std::vector<std::vector<double>> axes;
  Eigen::VectorXd lo(static_cast<Eigen::Index>(d)), hi(static_cast<Eigen::Index>(d));
  if (vertices != nullptr) {
    report.samples = *vertices;
  } else {
    std::vector<MatrixFunctionPtr> all{Borrowed(plant.A), Borrowed(plant.B), Borrowed(plant.C), Borrowed(plant.D)};
    axes = SampleAxes(*parameters, MergedBreakpoints(all, d), options.min_axis_samples);
    report.samples = convexity ? BoxCorners(*parameters) : ProductPoints(axes);
      for (std::size_t j = 0; j < d; ++j) {
      lo(static_cast<Eigen::Index>(j)) = (*parameters)[j].min();
      hi(static_cast<Eigen::Index>(j)) = (*parameters)[j].max();
    }
  }
  const auto start = std::chrono::steady_clock::now();
  // Only positivity matters here (no margin is reported): refine no further.
  WholeSetCheckOptions whole_set = options.whole_set;
  whole_set.margin_fraction = 0.0;
  double slack = options.slack;
  double failed_slack = 0.0;  // the last slack whose whole-set check failed (0: none)
  for (report.rounds = 1; report.rounds <= options.max_rounds; ++report.rounds) {
    const BrlLmi first = BuildBrl(plant, report.basis, report.samples, report.rate_vertices, -1.0, 0.0, names);
    const LmiSolution s1 = solver.Solve(first.problem, options.solve);
    ++report.solves;
    report.solver = s1.solver;
    report.solver_status = s1.status;
    if (s1.x.size() != first.problem.num_scalars() || s1.status != SolverStatus::kSolved) {
      report.lmi_verdict = Verify(first.problem, s1, options.verdict);
      report.verdict = report.lmi_verdict.verdict == Verdict::kInfeasible ? Verdict::kInfeasible : Verdict::kUnknown;
      report.guarantee = CertificateGuarantee::kNone;
      break;
    }
    report.gamma_lmi = s1.x(first.problem.variable(first.gamma).offset);
    const double gamma_c = std::max(0.0, report.gamma_lmi) * (1.0 + slack) + 1e-12;
    // P of the margin form: at most 100 times the largest P of the optimum.
    double p_cap = 0.0;
    for (const Eigen::VectorXd& rho : report.samples) {
      Eigen::MatrixXd p1 = Eigen::MatrixXd::Zero(plant.A.rows(), plant.A.rows());
      const Eigen::VectorXd w = report.basis.Values(rho);
      for (std::size_t k = 0; k < first.P.size(); ++k) {
        p1 += w(static_cast<Eigen::Index>(k)) * first.problem.VariableValue(first.P[k], s1.x);
      }
      p_cap = std::max(p_cap, SmallestSymmetricEigenvalue(p1).largest);
    }
    p_cap = 100.0 * std::max(p_cap, 1e-12);
    if (!StrictlyFeasibleP(plant, gamma_c, p_cap, names, solver, options, &report, &report.P)) {
      report.verdict = Verdict::kUnknown;
      break;
    }
    // The guarantee's check of P at gamma: at the vertices when N is affine
    // (polytope) or multi-affine (box, constant P) in the parameters, else
    // the cell refinement over the box.
    const bool at_vertices = convexity || vertices != nullptr;
    auto whole_set_ok = [&](const std::vector<Eigen::MatrixXd>& P, double gamma, PositiveDefiniteCheck* check) {
      const std::vector<MatrixFunctionPtr> functions = BrlFunctions(plant, report, P, gamma);
      if (at_vertices) {
        for (const Eigen::VectorXd& rho : report.samples) {
          for (const MatrixFunctionPtr& f : functions) {
            if (!PositiveDefiniteBound(f->Evaluate(rho)).positive) return false;
          }
        }
        return true;
      }
      *check = CheckPositiveDefinite(functions, lo, hi, axes, whole_set);
      return check->outcome == WholeSetCheck::Outcome::kCertified;
    };
    PositiveDefiniteCheck first_check;
    if (whole_set_ok(report.P, gamma_c, &first_check)) {
      report.verdict = Verdict::kFeasible;
      report.guarantee = at_vertices ? CertificateGuarantee::kWholeSetConvexity : CertificateGuarantee::kWholeSetRefinement;
      report.gamma = gamma_c;
      report.whole_set = std::move(first_check);
      // The smallest gamma the guarantee allows: the slack bisected (in log)
      // between the last one that failed (or kMinL2Slack) and this one, on
      // the same samples, until the two gammas differ by less than
      // options.gamma_tolerance (relative) or tighten_steps run out.
      // With the cell refinement each step is a whole-set check that may
      // need up to max_cells cells, and near the smallest slack that closes
      // it needs ever more: at most refinement_tighten_steps there (the
      // ROLMIP mass-spring with an affine P took 13.7 min with 20, 30 s with
      // 3); the vertex checks are cheap and go to gamma_tolerance.
      const int steps = at_vertices ? options.tighten_steps : options.refinement_tighten_steps;
      double failed = failed_slack > 0.0 && failed_slack < slack ? failed_slack : kMinL2Slack, works = slack;
      for (int step = 0; step < steps && (works - failed) / (1.0 + works) > options.gamma_tolerance; ++step) {
        const double mid = std::sqrt(failed * works);
        const double gamma_m = std::max(0.0, report.gamma_lmi) * (1.0 + mid) + 1e-12;
        std::vector<Eigen::MatrixXd> tight_p;
        PositiveDefiniteCheck tight_check;
        const VerdictReport kept = report.lmi_verdict;
        const bool ok = StrictlyFeasibleP(plant, gamma_m, p_cap, names, solver, options, &report, &tight_p) &&
                        whole_set_ok(tight_p, gamma_m, &tight_check);
        if (ok) {
          works = mid;
          report.gamma = gamma_m;
          report.P = std::move(tight_p);
          report.whole_set = std::move(tight_check);
        } else {
          failed = mid;
          report.lmi_verdict = kept;  // the certificate's check, not the failed attempt's
        }
      }
      break;
    }
    if (at_vertices) {
      report.verdict = Verdict::kUnknown;
      report.guarantee = CertificateGuarantee::kSamplesOnly;
      break;
    }
    report.whole_set = std::move(first_check);
    report.verdict = Verdict::kUnknown;
    report.guarantee = CertificateGuarantee::kSamplesOnly;
    // The bound at the samples is tight between them (violated) or too tight
    // to be closed by refinement (inconclusive): add the violating points
    // and give gamma ten times more room.
    for (const Eigen::VectorXd& point : report.whole_set.violation_points) {
      if (!NearPoint(report.samples, point)) report.samples.push_back(point);
    }
    failed_slack = slack;
    slack = std::min(10.0 * slack, 1.0);
  }
  report.rounds = std::min(report.rounds, options.max_rounds);
  report.solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  Finish(&report);
  return report;
}

void CheckPlant(const Plant& plant, std::size_t dims) {
  const MatrixFunction& A = plant.A;
  if (A.rows() != A.cols() || A.rows() < 1) ThrowInputError(kSource, "A", "must be square and non-empty");
  if (plant.B.rows() != A.rows() || plant.C.cols() != A.rows() || plant.D.rows() != plant.C.rows() ||
      plant.D.cols() != plant.B.cols() || plant.B.cols() < 1 || plant.C.rows() < 1) {
    ThrowInputError(kSource, "B, C, D", "sizes do not fit A (B n x m, C p x n, D p x m)");
  }
  for (const MatrixFunction* f : {&plant.A, &plant.B, &plant.C, &plant.D}) {
    if (f->dims() != dims) ThrowInputError(kSource, "model", "matrices over different parameter counts");
  }
}

// The vertex matrices of a constant or polytopic matrix (a constant is the
// same at every vertex: M(alpha) = sum alpha_i M on the simplex).
std::vector<Eigen::MatrixXd> VertexMatrices(const ParameterMatrix& m, std::size_t nv) {
  if (m.form() == ParameterMatrix::Form::kPolytopic) return m.matrices();
  return std::vector<Eigen::MatrixXd>(nv, m.matrices().front());
}

// The blocks of N(alpha) for rate vertex v as homogeneous polynomials of
// degree g + 1 times (sum alpha)^d, assembled per exponent and divided by
// the multinomial weight: -N must be positive definite coefficient-wise.
template <typename T, typename Gamma, typename Assemble>
std::vector<T> BrlCoefficients(const std::vector<Eigen::MatrixXd>& A, const std::vector<Eigen::MatrixXd>& B,
                               const std::vector<Eigen::MatrixXd>& C, const std::vector<Eigen::MatrixXd>& D,
                               const std::vector<SimplexExponent>& exponents, const std::vector<T>& P,
                               const Eigen::VectorXd& v, int polya, const Gamma& gamma_identity,
                               const Assemble& assemble) {
  const std::size_t nv = A.size();
  const int g = exponents.empty() ? 0 : [&] { int s = 0; for (int k : exponents[0]) s += k; return s; }();
  SimplexPoly<T> top, pb;
  for (std::size_t k = 0; k < exponents.size(); ++k) {
    for (std::size_t i = 0; i < nv; ++i) {
      SimplexExponent e = exponents[k];
      ++e[i];
      AddTerm(&top, e, T(A[i].transpose() * P[k] + P[k] * A[i]));
      AddTerm(&pb, e, T(P[k] * B[i]));
    }
  }
  for (const auto& [m, r] : HomogenisedRateTerm(exponents, P, v, nv)) AddTerm(&top, m, r);
  SimplexPoly<Eigen::MatrixXd> c, d;
  for (std::size_t i = 0; i < nv; ++i) {
    SimplexExponent e(nv, 0);
    e[i] = 1;
    AddTerm(&c, e, C[i]);
    AddTerm(&d, e, D[i]);
  }
  c = TimesSumPower(c, nv, g);
  d = TimesSumPower(d, nv, g);
  SimplexPoly<double> one;
  one.emplace(SimplexExponent(nv, 0), 1.0);
  one = TimesSumPower(one, nv, g + 1);
  top = TimesSumPower(top, nv, polya);
  pb = TimesSumPower(pb, nv, polya);
  c = TimesSumPower(c, nv, polya);
  d = TimesSumPower(d, nv, polya);
  one = TimesSumPower(one, nv, polya);
  std::vector<T> out;
  for (const auto& [m, t] : top) {
    const double w = Multinomial(m);
    out.push_back(assemble(t, pb.at(m), c.at(m), d.at(m), gamma_identity(one.at(m)), 1.0 / w));
  }
  return out;
}

L2GainReport PolytopeL2Gain(const LpvModel& model, LmiSolver& solver, const L2GainOptions& options) {
  const std::string source = "LPV model '" + model.name() + "'";
  const std::size_t nv = model.n_vertices();
  if (options.lyapunov.kind == LyapunovClass::Kind::kBasis) {
    ThrowInputError(source, "lyapunov",
                    "basis functions are for box parameter sets; on a polytope use poly:G (homogeneous in the weights)",
                    options.lyapunov.ToString());
  }
  const int g = options.lyapunov.degree;
  const RateBound rate = model.simplex_rate();
  const double nu = std::max(std::abs(rate.lower()), std::abs(rate.upper()));
  const std::vector<Eigen::MatrixXd> A = VertexMatrices(model.a(), nv), B = VertexMatrices(model.b(), nv),
                                     C = VertexMatrices(model.c(), nv);
  const std::vector<Eigen::MatrixXd> D =
      model.has_d() ? VertexMatrices(model.d(), nv)
                    : std::vector<Eigen::MatrixXd>(nv, Eigen::MatrixXd::Zero(C[0].rows(), B[0].cols()));
  const std::vector<SimplexExponent> exponents = HomogeneousExponents(nv, g);
  const std::vector<Eigen::VectorXd> rates = SimplexRateVertices(nv, nu);
  const Eigen::Index n = A[0].rows(), m = B[0].cols(), p = C[0].rows();
  L2GainReport report;
  report.lyapunov = options.lyapunov;
  report.frozen = AnalyseFrozenPolytope(A, options.frozen);
  report.basis = HomogeneousBasis(nv, g);
  report.rate_vertices = rates;
  report.rounds = 1;
  const auto start = std::chrono::steady_clock::now();

  // Builds and solves one form: gamma < 0: min gamma; else max t at gamma.
  auto solve = [&](double gamma, double p_cap, std::vector<Eigen::MatrixXd>* P_out, double* value) {
    LmiProblem problem;
    std::vector<VariableId> vars;
    std::vector<LmiExpression> P;
    for (std::size_t k = 0; k < exponents.size(); ++k) {
      vars.push_back(problem.AddSymmetric("P" + std::to_string(k), static_cast<int>(n)));
      P.push_back(problem.Var(vars.back()));
    }
    const bool min_gamma = gamma < 0.0;
    const VariableId var = problem.AddScalar(min_gamma ? "gamma" : "t");
    const Eigen::MatrixXd In = Eigen::MatrixXd::Identity(n, n);
    // P(alpha) (sum alpha)^d coefficient-wise positive (and capped).
    SimplexPoly<LmiExpression> pp;
    for (std::size_t k = 0; k < exponents.size(); ++k) AddTerm(&pp, exponents[k], P[k]);
    for (const auto& [e, coefficient] : TimesSumPower(pp, nv, options.polya_order)) {
      const LmiExpression b = (1.0 / Multinomial(e)) * coefficient;
      problem.AddLmi("P coefficient", min_gamma ? b : b - problem.Scaled(var, In));
      if (!min_gamma) problem.AddLmi("P coefficient <= cap", LmiExpression::Constant(p_cap * In) - b);
    }
    for (const Eigen::VectorXd& v : rates) {
      const auto gamma_block = [&](double weight) {
        // -gamma I times the homogenising weight, as (w, p) identity blocks.
        return weight;
      };
      const auto assemble = [&](const LmiExpression& top, const LmiExpression& pb, const Eigen::MatrixXd& c,
                                const Eigen::MatrixXd& d, double w, double scale) {
        const LmiExpression gw = min_gamma ? problem.Scaled(var, -w * Eigen::MatrixXd::Identity(m, m))
                                           : LmiExpression::Constant(-gamma * w * Eigen::MatrixXd::Identity(m, m));
        const LmiExpression gz = min_gamma ? problem.Scaled(var, -w * Eigen::MatrixXd::Identity(p, p))
                                           : LmiExpression::Constant(-gamma * w * Eigen::MatrixXd::Identity(p, p));
        const LmiExpression N = LmiExpression::Block({{top, pb, LmiExpression::Constant(c.transpose())},
                                                      {pb.Transposed(), gw, LmiExpression::Constant(d.transpose())},
                                                      {LmiExpression::Constant(c), LmiExpression::Constant(d), gz}});
        return LmiExpression(-scale * N);
      };
      for (LmiExpression& negated : BrlCoefficients<LmiExpression>(A, B, C, D, exponents, P, v, options.polya_order,
                                                                   gamma_block, assemble)) {
        if (!min_gamma) negated -= problem.Scaled(var, Eigen::MatrixXd::Identity(negated.rows(), negated.rows()));
        problem.AddLmi("bounded real coefficient", negated);
      }
    }
    Eigen::VectorXd objective = Eigen::VectorXd::Zero(problem.num_scalars());
    if (!min_gamma) {
      problem.AddLmi("t <= 1", LmiExpression::Constant(Eigen::MatrixXd::Ones(1, 1)) -
                                   problem.Scaled(var, Eigen::MatrixXd::Ones(1, 1)));
    }
    objective(problem.variable(var).offset) = min_gamma ? 1.0 : -1.0;
    problem.SetObjective(objective);
    LmiSolution solution = solver.Solve(problem, options.solve);
    ++report.solves;
    report.solver = solution.solver;
    report.solver_status = solution.status;
    if (solution.x.size() != problem.num_scalars()) return false;
    *value = solution.x(problem.variable(var).offset);
    if (min_gamma && solution.status != SolverStatus::kSolved) {
      report.lmi_verdict = Verify(problem, solution, options.verdict);
      return false;
    }
    if (!min_gamma) {
      if (!(*value > 0.0)) return false;
      solution.x(problem.variable(var).offset) = 0.5 * *value;
      report.lmi_verdict = Verify(problem, solution, options.verdict);
      if (report.lmi_verdict.verdict != Verdict::kFeasible) return false;
    }
    P_out->clear();
    for (VariableId v : vars) P_out->push_back(problem.VariableValue(v, solution.x));
    return true;
  };

  // The independent check of a P at gamma: every coefficient recomputed in
  // doubles, each proven definite.
  auto coefficients_ok = [&](const std::vector<Eigen::MatrixXd>& P2, double gamma) {
    SimplexPoly<Eigen::MatrixXd> pp;
    for (std::size_t k = 0; k < exponents.size(); ++k) AddTerm(&pp, exponents[k], P2[k]);
    for (const auto& [e, coefficient] : TimesSumPower(pp, nv, options.polya_order)) {
      if (!PositiveDefiniteBound(coefficient / Multinomial(e)).positive) return false;
    }
    for (const Eigen::VectorXd& v : rates) {
      const auto assemble = [&](const Eigen::MatrixXd& top, const Eigen::MatrixXd& pb, const Eigen::MatrixXd& c,
                                const Eigen::MatrixXd& d, double w, double scale) {
        Eigen::MatrixXd N(n + m + p, n + m + p);
        N << top, pb, c.transpose(), pb.transpose(), -gamma * w * Eigen::MatrixXd::Identity(m, m), d.transpose(), c, d,
            -gamma * w * Eigen::MatrixXd::Identity(p, p);
        return Eigen::MatrixXd(-scale * N);
      };
      for (const Eigen::MatrixXd& negated : BrlCoefficients<Eigen::MatrixXd>(
               A, B, C, D, exponents, P2, v, options.polya_order, [](double w) { return w; }, assemble)) {
        if (!PositiveDefiniteBound(negated).positive) return false;
      }
    }
    return true;
  };
  std::vector<Eigen::MatrixXd> P1, P2;
  double gamma_lmi = 0.0, t = 0.0;
  if (!solve(-1.0, 0.0, &P1, &gamma_lmi)) {
    report.verdict = Verdict::kUnknown;  // a failing relaxation proves nothing
  } else {
    report.gamma_lmi = gamma_lmi;
    double p_cap = 1e-12;
    for (const Eigen::MatrixXd& pk : P1) p_cap = std::max(p_cap, SmallestSymmetricEigenvalue(pk).largest);
    p_cap *= 100.0 * static_cast<double>(P1.size());
    auto gamma_at = [&](double slack) { return std::max(0.0, gamma_lmi) * (1.0 + slack) + 1e-12; };
    double slack = options.slack;
    if (solve(gamma_at(slack), p_cap, &P2, &t) && coefficients_ok(P2, gamma_at(slack))) {
      report.verdict = Verdict::kFeasible;
      report.guarantee = CertificateGuarantee::kWholeSetPolya;
      report.gamma = gamma_at(slack);
      report.P = P2;
      // The smallest certified gamma (L2Gain's step 4).
      double failed = kMinL2Slack;
      for (int step = 0; step < options.tighten_steps && (slack - failed) / (1.0 + slack) > options.gamma_tolerance;
           ++step) {
        const double mid = std::sqrt(failed * slack);
        const VerdictReport kept = report.lmi_verdict;
        std::vector<Eigen::MatrixXd> tight;
        if (solve(gamma_at(mid), p_cap, &tight, &t) && coefficients_ok(tight, gamma_at(mid))) {
          slack = mid;
          report.gamma = gamma_at(mid);
          report.P = std::move(tight);
        } else {
          failed = mid;
          report.lmi_verdict = kept;
        }
      }
    }
  }
  report.solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  Finish(&report);
  return report;
}

}  // namespace

void L2GainOptions::Check() const {
  const char* source = "L2 gain options";
  if (!(slack > 0.0) || !std::isfinite(slack)) ThrowInputError(source, "slack", "must be finite and > 0", FormatNumber(slack));
  if (min_axis_samples < 2) ThrowInputError(source, "min_axis_samples", "must be >= 2", std::to_string(min_axis_samples));
  if (max_rounds < 1) ThrowInputError(source, "max_rounds", "must be >= 1", std::to_string(max_rounds));
  if (refinement_tighten_steps < 0 || refinement_tighten_steps > 40) {
    ThrowInputError(source, "refinement_tighten_steps", "must be in 0..40", std::to_string(refinement_tighten_steps));
  }
  if (tighten_steps < 0 || tighten_steps > 40) {
    ThrowInputError(source, "tighten_steps", "must be in 0..40", std::to_string(tighten_steps));
  }
  if (!(gamma_tolerance > 0.0) || !std::isfinite(gamma_tolerance)) {
    ThrowInputError(source, "gamma_tolerance", "must be finite and > 0", FormatNumber(gamma_tolerance));
  }
  if (polya_order < 0 || polya_order > 12) {
    ThrowInputError(source, "polya_order", "must be an integer in 0..12", std::to_string(polya_order));
  }
  if (whole_set.max_cells < 1 || whole_set.max_violations < 1 ||
      !(whole_set.margin_fraction >= 0.0 && whole_set.margin_fraction < 1.0)) {
    ThrowInputError(source, "whole_set", "max_cells and max_violations must be >= 1, margin_fraction in [0, 1)");
  }
  CheckSolveOptions(solve, source);
}

L2GainReport L2Gain(const MatrixFunction& A, const MatrixFunction& B, const MatrixFunction& C,
                    const MatrixFunction& D, const ParameterSet& parameters, LmiSolver& solver,
                    const L2GainOptions& options, bool multi_affine) {
  options.Check();
  const Plant plant{A, B, C, D};
  CheckPlant(plant, parameters.size());
  std::vector<std::string> names = parameters.Names();
  std::vector<MatrixFunctionPtr> all{Borrowed(A), Borrowed(B), Borrowed(C), Borrowed(D)};
  const std::vector<std::vector<double>> axes =
      SampleAxes(parameters, MergedBreakpoints(all, parameters.size()), options.min_axis_samples);
  FrozenAnalysis frozen = AnalyseFrozen(A, axes, names, options.frozen);
  LyapunovBasis basis = MakeLyapunovBasis(options.lyapunov, parameters);
  std::vector<Eigen::VectorXd> rates = RateVertices(basis, parameters);
  const bool convexity = multi_affine && basis.size() == 1;
  return Run(plant, &parameters, nullptr, std::move(frozen), std::move(basis), std::move(rates), names, solver,
             options, convexity);
}

L2GainReport L2GainModel(const LpvModel& model, LmiSolver& solver, const L2GainOptions& options) {
  options.Check();
  const std::string source = "LPV model '" + model.name() + "'";
  if (!model.has_b() || !model.has_c()) {
    ThrowInputError(source, "B, C", "the L2 gain w -> z needs B (disturbance input) and C (performance output)");
  }
  const Eigen::MatrixXd zero_d = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(model.n_outputs()),
                                                       static_cast<Eigen::Index>(model.n_disturbances()));
  if (model.scheduling() == LpvModel::Scheduling::kSimplex) {
    // Weights that move arbitrarily fast: P constant in them, whatever the
    // class (a box parameter with an unbounded rate is treated the same).
    const bool weights_fixed_p = !model.simplex_rate().bounded();
    if (options.lyapunov.kind != LyapunovClass::Kind::kConstant && !weights_fixed_p) {
      return PolytopeL2Gain(model, solver, options);
    }
    const std::size_t nv = model.n_vertices();
    const auto dims = static_cast<Eigen::Index>(nv);
    auto weights = [nv](const ParameterMatrix& m) { return WeightFunction(m, nv); };
    const MatrixFunctionPtr A = weights(model.a()), B = weights(model.b()), C = weights(model.c());
    const MatrixFunctionPtr D = model.has_d() ? weights(model.d()) : MakeConstantFunction(zero_d, nv);
    const Plant plant{*A, *B, *C, *D};
    CheckPlant(plant, nv);
    LyapunovBasis basis = HomogeneousBasis(nv, 0);
    const std::vector<Eigen::VectorXd> vertices = SimplexVertices(nv);
    std::vector<std::string> names;
    for (std::size_t i = 0; i < nv; ++i) names.push_back("alpha" + std::to_string(i + 1));
    L2GainReport report = Run(plant, nullptr, &vertices, AnalyseFrozenPolytope(model.a().matrices(), options.frozen),
                              std::move(basis), {Eigen::VectorXd::Zero(dims)}, names, solver, options, true);
    if (weights_fixed_p && options.lyapunov.kind != LyapunovClass::Kind::kConstant) {
      report.summary += " (P constant in the weights: their rates are unbounded, as a box parameter's would be)";
    }
    return report;
  }
  const std::size_t d = model.parameters().size();
  const MatrixFunctionPtr A = MakeFunction(model.a(), d), B = MakeFunction(model.b(), d),
                          C = MakeFunction(model.c(), d);
  const MatrixFunctionPtr D = model.has_d() ? MakeFunction(model.d(), d) : MakeConstantFunction(zero_d, d);
  const bool multi_affine = IsMultiAffine(model.a()) && IsMultiAffine(model.b()) && IsMultiAffine(model.c()) &&
                            (!model.has_d() || IsMultiAffine(model.d()));
  return L2Gain(*A, *B, *C, *D, model.parameters(), solver, options, multi_affine);
}

}  // namespace lpv
