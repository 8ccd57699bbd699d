#include "lpv/synthesis/gain_interpolation.h"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "lpv/analysis/closed_loop.h"
#include "lpv/analysis/lyapunov_basis.h"
#include "lpv/analysis/lyapunov_lmi.h"
#include "lpv/core/error.h"
#include "lpv/synthesis/interpolation_lmi.h"

namespace lpv {

namespace {

constexpr const char* kSource = "interpolation";

double SpectralNorm(const Eigen::MatrixXd& K) { return Eigen::JacobiSVD<Eigen::MatrixXd>(K).singularValues()(0); }

// The cell of `grid` containing rho (lower corner multi-index; the last
// cell for the top breakpoint). rho is inside the grid's box.
std::vector<std::size_t> CellOf(const RectilinearGrid& grid, const Eigen::VectorXd& rho) {
  std::vector<std::size_t> lower(grid.dims(), 0);
  for (std::size_t j = 0; j < grid.dims(); ++j) {
    const std::vector<double>& p = grid.axis(j).points;
    if (p.size() == 1) continue;
    const auto it = std::upper_bound(p.begin(), p.end(), rho(static_cast<Eigen::Index>(j)));
    const std::size_t i = it == p.begin() ? 0 : static_cast<std::size_t>(it - p.begin()) - 1;
    lower[j] = std::min(i, p.size() - 2);
  }
  return lower;
}

// Axes of `grid` with each interval split into s parts.
std::vector<GridAxis> RefinedAxes(const RectilinearGrid& grid, int s) {
  std::vector<GridAxis> out;
  for (const GridAxis& axis : grid.axes()) {
    GridAxis r{axis.name, axis.unit, {}};
    for (std::size_t i = 0; i + 1 < axis.points.size(); ++i) {
      for (int k = 0; k < s; ++k) r.points.push_back(axis.points[i] + (axis.points[i + 1] - axis.points[i]) * k / s);
    }
    r.points.push_back(axis.points.back());
    out.push_back(std::move(r));
  }
  return out;
}

struct LmiOutcome {
  VerdictReport verdict;
  double margin = 0.0;
  std::vector<Eigen::MatrixXd> Y;  // per node, when feasible
  std::string form;                 // of the verified solution
  int solves = 0;
};

// Y per grid node from a solution.
std::vector<Eigen::MatrixXd> NodeMatrices(const InterpolationLmi& lmi, std::size_t nodes, const Eigen::VectorXd& x) {
  std::vector<Eigen::MatrixXd> Y;
  for (std::size_t c = 0; c < nodes; ++c) Y.push_back(lmi.problem.VariableValue(lmi.Y[lmi.node_variable[c]], x));
  return Y;
}

// At the given rate vertices: the margin form, verified at half its margin
// after pulling the nodal Y inside [I/kappa, I] (PullInsideUnitBounds: CSDP
// returns the active bound Y <= I violated by ~1e-8); when that is not
// verified, the homogeneous feasibility form at the same rates.
LmiOutcome SolveAtRates(const MatrixFunction& A, const MatrixFunction& Bu, const GainTable& table,
                        const std::vector<Eigen::MatrixXd>& K, const std::vector<bool>& varies,
                        const std::vector<Eigen::VectorXd>& rates, const ParameterSet& parameters,
                        LyapunovLmiOptions lmi_options, LmiSolver& solver, const InterpolationOptions& options) {
  LmiOutcome out;
  const std::size_t nodes = table.grid().size();
  lmi_options.form = LyapunovLmiOptions::Form::kMargin;
  const InterpolationLmi lmi =
      BuildInterpolationLmi(A, Bu, table.grid(), K, varies, rates, options.cell_samples, lmi_options, parameters.Min(),
                            parameters.Max());
  LmiSolution solution = solver.Solve(lmi.problem, options.solve);
  ++out.solves;
  const bool solved = solution.x.size() == lmi.problem.num_scalars();
  const double t_star = solved ? solution.x(lmi.problem.variable(lmi.t).offset) : std::numeric_limits<double>::quiet_NaN();
  if (solved && t_star > 0.0) {
    PullInsideUnitBounds(lmi.problem, lmi.Y, {}, options.condition_bound, &solution.x);
    solution.x(lmi.problem.variable(lmi.t).offset) = 0.5 * t_star;
    out.verdict = Verify(lmi.problem, solution, options.verdict);
    if (out.verdict.verdict == Verdict::kFeasible) {
      out.margin = t_star;
      out.form = "margin";
      out.Y = NodeMatrices(lmi, nodes, solution.x);
      return out;
    }
  }
  lmi_options.form = LyapunovLmiOptions::Form::kFeasibility;
  const InterpolationLmi feasibility =
      BuildInterpolationLmi(A, Bu, table.grid(), K, varies, rates, options.cell_samples, lmi_options, parameters.Min(),
                            parameters.Max());
  const LmiSolution s = solver.Solve(feasibility.problem, options.solve);
  ++out.solves;
  out.verdict = Verify(feasibility.problem, s, options.verdict);
  if (out.verdict.verdict == Verdict::kFeasible) {
    out.Y = NodeMatrices(feasibility, nodes, s.x);
    out.form = "feasibility";
  }
  return out;
}

}  // namespace

const char* InterpolationLevelName(InterpolationLevel level) {
  switch (level) {
    case InterpolationLevel::kRateBounded: return "rate-bounded";
    case InterpolationLevel::kFrozen: return "frozen";
    case InterpolationLevel::kNone: return "none";
  }
  return "none";
}

CertifyOptions InterpolationOptions::AffineCertify() {
  CertifyOptions o;
  o.lyapunov = LyapunovClass::Parse("affine");
  return o;
}

void InterpolationOptions::Check() const {
  if (cell_samples < 1 || cell_samples > 1000) ThrowInputError(kSource, "cell_samples", "must be in 1..1000");
  if (table_subdivisions < 1 || table_subdivisions > 1000) {
    ThrowInputError(kSource, "table_subdivisions", "must be in 1..1000");
  }
  if (!(decay_rate >= 0.0) || !std::isfinite(decay_rate)) ThrowInputError(kSource, "decay", "must be finite and >= 0", FormatNumber(decay_rate));
  if (!(condition_bound > 1.0) || !std::isfinite(condition_bound)) {
    ThrowInputError(kSource, "condition_bound", "must be finite and > 1", FormatNumber(condition_bound));
  }
  certify.Check();
  if (falsify) falsifier.Check();
}

namespace {

std::string RatesText(const ParameterSet& parameters) {
  std::string text;
  for (const Parameter& p : parameters.parameters()) {
    text += (text.empty() ? "" : ", ") + p.name() + "' " + p.rate().ToString();
  }
  return text;
}

// The sentences of InterpolationReport::findings.
void AddFindings(const ParameterSet& parameters, const InterpolationOptions& options, InterpolationReport* r) {
  std::vector<std::string>& f = r->findings;
  const std::string rates = RatesText(parameters);
  switch (r->level) {
    case InterpolationLevel::kRateBounded:
      f.push_back("nodal Lyapunov matrices Y_c exist at the stated rates (" + rates + ")");
      break;
    case InterpolationLevel::kFrozen:
      f.push_back("no nodal Y_c was found at the stated rates (" + rates +
                  "); Y_c exist for frozen parameters only, so the refinement preserves frozen stability, "
                  "not stability at these rates");
      break;
    case InterpolationLevel::kNone:
      f.push_back(r->verdict == Verdict::kInfeasible
                      ? "no nodal Y_c exists even for frozen parameters (verified certificate): no "
                        "stability-preserving interpolation of these node gains"
                      : "the interpolation LMI gave no verified answer");
      break;
  }
  auto loop = [&](const char* name, const CertifyReport& c) {
    f.push_back(std::string(name) + ": " +
                (c.verdict == Verdict::kFeasible
                     ? "certified over the whole set at the stated rates (" + c.lyapunov.ToString() +
                           " P, certified decay rate " + FormatNumber(c.certified_decay_rate) + " 1/s)"
                     : std::string("NOT certified at the stated rates (") + VerdictName(c.verdict) + " with " +
                           c.lyapunov.ToString() + " P" + (c.frozen.stable ? "; frozen stable" : "; frozen UNSTABLE") +
                           ")"));
  };
  loop("the given table's loop (plain interpolation of K)", r->plain);
  if (r->table) loop("the refined table's loop", r->preserved);
  if (r->falsified) {
    auto falsified = [&](const char* name, const FalsifyReport& fr) {
      f.push_back(std::string("falsifier on ") + name + ": " +
                  (fr.found ? "a destabilising schedule at the stated rates, growth " + FormatNumber(fr.growth_rate) +
                                  " 1/s (CVODE)"
                            : std::string("none found")));
    };
    falsified("the given table", r->plain_falsify);
    if (r->table) falsified("the refined table", r->preserved_falsify);
    if (r->table && r->preserved_falsify.found && !r->plain_falsify.found) {
      f.push_back("the refinement is LESS stable than the given table: keep the given table");
    }
  }
  if (r->table && r->verdict != Verdict::kFeasible && r->plain.verdict == Verdict::kFeasible) {
    f.push_back("the given table is certified and the refined one is not: keep the given table");
  }
  (void)options;
}

}  // namespace

InterpolationReport InterpolateTable(const LpvModel& model, const GainTable& table, LmiSolver& solver,
                                     const InterpolationOptions& options) {
  options.Check();
  const std::string source = "LPV model '" + model.name() + "'";
  if (model.scheduling() == LpvModel::Scheduling::kSimplex) {
    ThrowInputError(source, "A", "interpolation needs a parameter box (a polytope has no nodes for a gain table)");
  }
  // Checks Bu and that the table matches the model.
  const MatrixFunctionPtr plain_loop = ClosedLoopFunction(model, table, source);
  const ParameterSet& parameters = model.parameters();
  const std::size_t d = parameters.size();
  const MatrixFunctionPtr A = MakeFunction(model.a(), d), Bu = MakeFunction(model.bu(), d);
  const RectilinearGrid& grid = table.grid();
  std::vector<Eigen::MatrixXd> K;
  InterpolationReport report;
  for (const GainNode& node : table.nodes()) {
    K.push_back(node.K);
    report.largest_gain_given = std::max(report.largest_gain_given, SpectralNorm(node.K));
  }
  const std::vector<std::string> names = parameters.Names();
  LyapunovLmiOptions lmi_options;
  lmi_options.decay_rate = options.decay_rate;
  lmi_options.condition_bound = options.condition_bound;
  lmi_options.parameter_names = names;

  // 1. At the plant's rate bounds (Y constant along unbounded-rate axes);
  // then frozen (every rate 0, Y free along every axis).
  const LyapunovBasis affine = MakeLyapunovBasis(LyapunovClass::Parse("affine"), parameters);
  LmiOutcome outcome = SolveAtRates(*A, *Bu, table, K, affine.depends, RateVertices(affine, parameters), parameters,
                                    lmi_options, solver, options);
  report.solves += outcome.solves;
  bool any_rate = false;
  for (const Parameter& p : parameters.parameters()) any_rate = any_rate || p.rate().kind() != RateBoundKind::kZero;
  report.level = any_rate ? InterpolationLevel::kRateBounded : InterpolationLevel::kFrozen;
  if (outcome.Y.empty() && any_rate) {
    const std::vector<Eigen::VectorXd> zero(1, Eigen::VectorXd::Zero(static_cast<Eigen::Index>(d)));
    outcome = SolveAtRates(*A, *Bu, table, K, std::vector<bool>(d, true), zero, parameters, lmi_options, solver, options);
    report.solves += outcome.solves;
    report.level = InterpolationLevel::kFrozen;
  }
  report.lmi_verdict = outcome.verdict;
  report.lmi_margin = outcome.margin;
  report.lmi_form = outcome.form;

  // 3a. The plain table's loop, certified the same way as the refined one.
  CertifyOptions certify = options.certify;
  certify.decay_rate = options.decay_rate;
  report.plain = Certify(*plain_loop, parameters, solver, certify);
  report.solves += report.plain.solves;
  if (options.falsify) {
    report.plain_falsify =
        Falsify(*plain_loop, ScheduleSpace::FromParameters(parameters, options.falsifier.rate), options.falsifier);
    report.falsified = true;
  }

  std::ostringstream out;
  if (outcome.Y.empty()) {
    report.level = InterpolationLevel::kNone;
    AddFindings(parameters, options, &report);
    report.verdict = outcome.verdict.verdict == Verdict::kInfeasible ? Verdict::kInfeasible : Verdict::kUnknown;
    out << VerdictName(report.verdict) << ": "
        << (report.verdict == Verdict::kInfeasible
                ? "no stability-preserving interpolation: the interpolation LMI (W_c = K_c Y_c, at its samples, decay " +
                      FormatNumber(options.decay_rate) + ") has no solution even for frozen parameters ("
                : std::string("the interpolation LMI was not solved ("))
        << outcome.verdict.summary << "); plain interpolation: " << report.plain.summary;
    report.summary = out.str();
    return report;
  }
  report.Y = outcome.Y;

  // 2. K = W Y^-1 on the refined axes.
  double refined_nodes = 1.0;
  for (std::size_t j = 0; j < grid.dims(); ++j) {
    refined_nodes *= static_cast<double>(grid.extent(j) - 1) * options.table_subdivisions + 1.0;
  }
  if (refined_nodes > 1e6) {
    ThrowInputError(kSource, "table_subdivisions", "the refined table would have " + FormatNumber(refined_nodes) +
                                                       " nodes (more than 1000000)");
  }
  const RectilinearGrid refined(RefinedAxes(grid, options.table_subdivisions), "refined interpolation nodes");
  std::vector<GainNode> nodes;
  for (std::size_t f = 0; f < refined.size(); ++f) {
    const Eigen::VectorXd rho = refined.Point(f);
    const CellWeights weights = NodalWeights(grid, CellOf(grid, rho), rho);
    const GainNode& first = table.node(0);
    Eigen::MatrixXd Y = Eigen::MatrixXd::Zero(first.K.cols(), first.K.cols());
    Eigen::MatrixXd W = Eigen::MatrixXd::Zero(first.K.rows(), first.K.cols());
    GainNode node{Eigen::MatrixXd::Zero(first.K.rows(), first.K.cols()), Eigen::MatrixXd::Zero(first.Kr.rows(), first.Kr.cols()),
                  Eigen::VectorXd::Zero(first.x_trim.size()), Eigen::VectorXd::Zero(first.u_trim.size())};
    for (std::size_t c = 0; c < weights.nodes.size(); ++c) {
      const double w = weights.w(static_cast<Eigen::Index>(c));
      const std::size_t i = weights.nodes[c];
      Y += w * report.Y[i];
      W += w * K[i] * report.Y[i];
      node.Kr += w * table.node(i).Kr;
      node.x_trim += w * table.node(i).x_trim;
      node.u_trim += w * table.node(i).u_trim;
    }
    node.K = Y.transpose().partialPivLu().solve(W.transpose()).transpose();  // W Y^-1 (Y symmetric)
    report.largest_gain_refined = std::max(report.largest_gain_refined, SpectralNorm(node.K));
    nodes.push_back(std::move(node));
  }
  report.table = std::make_shared<const GainTable>(table.name() + " (stability-preserving interpolation)", table.version(),
                                                   refined, table.states(), table.inputs(), table.references(),
                                                   std::move(nodes));
  for (std::size_t c = 0; c < grid.size(); ++c) {
    const Eigen::VectorXd rho = grid.Point(c);
    const Eigen::MatrixXd Kc = GainFunction(*report.table)->Evaluate(rho);
    report.node_deviation = std::max(report.node_deviation, (Kc - K[c]).cwiseAbs().maxCoeff());
  }

  // 3b, 4. The refined table's loop.
  const MatrixFunctionPtr preserved_loop = ClosedLoopFunction(model, *report.table, source);
  report.preserved = Certify(*preserved_loop, parameters, solver, certify);
  report.solves += report.preserved.solves;
  if (options.falsify) {
    report.preserved_falsify =
        Falsify(*preserved_loop, ScheduleSpace::FromParameters(parameters, options.falsifier.rate), options.falsifier);
  }
  report.verdict = report.preserved.verdict;
  report.stability_preserving = report.verdict == Verdict::kFeasible;
  AddFindings(parameters, options, &report);
  out << VerdictName(report.verdict) << (report.stability_preserving ? "" : " (NOT stability-preserving)")
      << ": nodal Y found (" << InterpolationLevelName(report.level) << ", "
      << (report.lmi_form == "margin" ? "LMI margin " + FormatNumber(report.lmi_margin) : std::string("feasibility form"))
      << "); K = W Y^-1 tabulated at " << refined.size() << " nodes (given "
      << grid.size() << ", node gains kept to " << FormatNumber(report.node_deviation) << ", largest ||K|| "
      << FormatNumber(report.largest_gain_refined) << " vs " << FormatNumber(report.largest_gain_given)
      << " at the nodes); preserved: " << report.preserved.summary << "; plain: " << report.plain.summary;
  report.summary = out.str();
  return report;
}

}  // namespace lpv
