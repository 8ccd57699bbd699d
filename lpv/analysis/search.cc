#include "lpv/analysis/search.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "lpv/analysis/box_polya.h"
#include "lpv/core/error.h"

namespace lpv {

namespace {

ParameterSet WithRange(const ParameterSet& parameters, std::size_t index, double s) {
  std::vector<Parameter> list;
  for (std::size_t j = 0; j < parameters.size(); ++j) {
    const Parameter& p = parameters[j];
    if (j != index) {
      list.push_back(p);
      continue;
    }
    const double nom = p.nominal();
    std::vector<double> grid;
    for (double g : p.grid()) grid.push_back(nom + s * (g - nom));
    // Keep the scaled grid inside the scaled range despite rounding.
    const double lo = nom - s * (nom - p.min());
    const double hi = nom + s * (p.max() - nom);
    for (double& g : grid) g = std::min(std::max(g, lo), hi);
    grid.erase(std::unique(grid.begin(), grid.end()), grid.end());
    list.emplace_back(p.name(), p.unit(), lo, hi, nom, p.rate(), p.has_grid() ? grid : std::vector<double>{});
  }
  return ParameterSet(std::move(list));
}

LpvModel WithSimplexRate(const LpvModel& model, double nu) {
  LpvModelData data;
  data.name = model.name();
  data.a = model.a();
  if (model.has_b()) data.b = model.b();
  if (model.has_c()) data.c = model.c();
  if (model.has_d()) data.d = model.d();
  if (model.has_bu()) data.bu = model.bu();
  if (model.has_du()) data.du = model.du();
  data.simplex_rate = nu == 0.0 ? RateBound::Zero() : RateBound::Symmetric(nu);
  data.states = model.states();
  if (model.has_b()) data.disturbances = model.disturbances();
  if (model.has_bu()) data.inputs = model.inputs();
  if (model.has_c()) data.outputs = model.outputs();
  return LpvModel(std::move(data), "search");
}

std::size_t ParameterIndex(const ParameterSet& parameters, const std::string& name) {
  const int index = parameters.IndexOf(name);
  if (index < 0) {
    std::string known;
    for (const Parameter& p : parameters.parameters()) known += (known.empty() ? "" : ", ") + p.name();
    ThrowInputError("search", "over", "unknown parameter (the set has: " + known + ")", name);
  }
  return static_cast<std::size_t>(index);
}

std::string Format(double x) {
  std::ostringstream s;
  s.precision(6);
  s << x;
  return s.str();
}

}  // namespace

SearchTarget SearchTarget::Parse(const std::string& text, const std::string& source) {
  SearchTarget t;
  if (text == "rate") return t;
  if (text == "decay") {
    t.kind = Kind::kDecay;
    return t;
  }
  for (const auto& [prefix, kind] :
       {std::pair<std::string, Kind>{"rate:", Kind::kRateOf}, {"range:", Kind::kRangeOf}}) {
    if (text.rfind(prefix, 0) == 0) {
      t.kind = kind;
      t.parameter = text.substr(prefix.size());
      if (t.parameter.empty()) ThrowInputError(source, "over", "a parameter name must follow '" + prefix + "'", text);
      return t;
    }
  }
  ThrowInputError(source, "over", "expected rate, rate:NAME, range:NAME or decay", text);
}

std::string SearchTarget::ToString() const {
  switch (kind) {
    case Kind::kRate:
      return "rate";
    case Kind::kRateOf:
      return "rate:" + parameter;
    case Kind::kRangeOf:
      return "range:" + parameter;
    case Kind::kDecay:
      return "decay";
  }
  return "rate";
}

void SearchOptions::Check() const {
  certify.Check();
  if (!(tolerance > 0.0 && tolerance < 1.0)) {
    ThrowInputError("search options", "tolerance", "must be in (0, 1)", FormatNumber(tolerance));
  }
  if (max_evaluations < 1) {
    ThrowInputError("search options", "max_evaluations", "must be >= 1", std::to_string(max_evaluations));
  }
  if (!(upper_limit > 0.0) || !std::isfinite(upper_limit)) {
    ThrowInputError("search options", "upper_limit", "must be finite and > 0", FormatNumber(upper_limit));
  }
}

// Wraps a certification so that each call starts from the previous call's
// margin solution (a bisection solves problems with the same variables).
std::function<CertifyReport(double)> WarmStarted(
    const std::function<CertifyReport(double, const LmiSolution*)>& certify, bool enabled) {
  auto last = std::make_shared<std::shared_ptr<const LmiSolution>>();
  return [certify, enabled, last](double v) {
    CertifyReport r = certify(v, enabled ? last->get() : nullptr);
    if (r.margin_solution) *last = r.margin_solution;
    return r;
  };
}

SearchResult BracketSearch(const std::function<CertifyReport(double)>& certify, double start,
                           double lower_limit, double upper_limit, const SearchOptions& options) {
  options.Check();
  if (!(lower_limit <= start && start <= upper_limit) || !std::isfinite(upper_limit)) {
    ThrowInputError("search", "range", "need lower_limit <= start <= upper_limit, all finite");
  }
  SearchResult result;
  bool have_best = false;
  auto evaluate = [&](double v) {
    const auto t0 = std::chrono::steady_clock::now();
    CertifyReport report = certify(v);
    SearchEvaluation e;
    e.value = v;
    e.verdict = report.verdict;
    e.margin = report.margin;
    e.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    e.solves = report.solves;
    result.history.push_back(e);
    ++result.evaluations;
    result.solves += report.solves;
    const bool ok = report.verdict == Verdict::kFeasible;

    if (ok) {
      if (!result.has_certified || v > result.certified) {
        result.has_certified = true;
        result.certified = v;
        result.best = std::move(report);
        have_best = true;
      }
    } else {
      if (!result.has_not_certified || v < result.not_certified) {
        result.has_not_certified = true;
        result.not_certified = v;
      }
      if (!have_best) result.best = std::move(report);
    }
    if (options.progress) {
      std::ostringstream line;
      line << "search: evaluation " << result.evaluations << " at " << Format(v) << ": "
           << (ok ? "certified" : "not certified") << " (" << Format(e.seconds) << " s); bracket ["
           << (result.has_certified ? Format(result.certified) : "none") << ", "
           << (result.has_not_certified ? Format(result.not_certified) : "not reached") << "]";
      options.progress(line.str());
    }
    return ok;
  };
  auto budget = [&] { return result.evaluations < options.max_evaluations; };

  double v = start;
  if (evaluate(v)) {
    // Grow until a value fails or the limit is reached.
    while (budget() && v > 0.0 && v < upper_limit) {
      v = std::min(upper_limit, 2.0 * v);
      if (!evaluate(v)) break;
    }
  } else if (v > lower_limit) {
    // Shrink towards the lower limit, which is tried exactly.
    while (budget()) {
      const double next = lower_limit + 0.5 * (v - lower_limit);
      v = next - lower_limit <= 1e-3 * (start - lower_limit) ? lower_limit : next;
      if (evaluate(v) || v == lower_limit) break;
    }
  }
  while (budget() && result.has_certified && result.has_not_certified &&
         result.not_certified - result.certified > options.tolerance * result.not_certified) {
    evaluate(0.5 * (result.certified + result.not_certified));
  }
  std::ostringstream s;
  s << "bracket [" << (result.has_certified ? Format(result.certified) : "none") << ", "
    << (result.has_not_certified ? Format(result.not_certified) : "not reached") << "] after "
    << result.evaluations << " evaluation" << (result.evaluations == 1 ? "" : "s") << " (" << result.solves
    << " LMI solve" << (result.solves == 1 ? "" : "s") << ")";
  result.summary = s.str();
  return result;
}

namespace {

// A constant P has no rate term: the one evaluation decides every rate.
void MarkRateIndependent(double upper_limit, const std::string& reason, SearchResult* result) {
  result->rate_independent = true;
  const std::string solves = " after 1 evaluation (" + std::to_string(result->solves) + " LMI solve" +
                             (result->solves == 1 ? ")" : "s)");
  if (result->has_certified) {
    result->certified = upper_limit;
    result->summary = "certified at every rate up to the search limit " + Format(upper_limit) + solves;
  } else {
    // Not even rate 0 (the verdict is the same at every rate).
    result->has_not_certified = true;
    result->not_certified = 0.0;
    result->summary = "not certified at any rate" + solves;
  }
  result->summary += " (" + reason + ": the verdict does not depend on the rate)";
}

// Certification of A over a (rate- or range-changed) parameter set.
using CertifyAt = std::function<CertifyReport(const ParameterSet&, const CertifyOptions&)>;

SearchResult SearchWith(const CertifyAt& certify_at, const MatrixFunction& A, const ParameterSet& parameters,
                        const SearchTarget& target, const SearchOptions& options) {
  SearchResult result;
  switch (target.kind) {
    case SearchTarget::Kind::kRate:
    case SearchTarget::Kind::kRateOf: {
      const int only = target.kind == SearchTarget::Kind::kRate
                           ? -1
                           : static_cast<int>(ParameterIndex(parameters, target.parameter));
      double start = 1.0;
      if (only >= 0) {
        const RateBound& r = parameters[static_cast<std::size_t>(only)].rate();
        if (r.bounded() && r.upper() > 0.0) start = std::max(std::abs(r.lower()), std::abs(r.upper()));
      }
      start = std::min(start, options.upper_limit);
      if (options.certify.lyapunov.kind == LyapunovClass::Kind::kConstant || parameters.size() == 0) {
        // A constant P has no rate term, nor has any P of a model without
        // parameters: one solve decides every rate.
        SearchOptions once = options;
        once.max_evaluations = 1;
        result = BracketSearch(
            [&](double nu) {
              return certify_at(WithSymmetricRate(parameters, only, nu), options.certify);
            },
            start, 0.0, options.upper_limit, once);
        MarkRateIndependent(options.upper_limit, parameters.size() == 0 ? "no parameters" : "constant P", &result);
        break;
      }
      result = BracketSearch(WarmStarted(
                                 [&](double nu, const LmiSolution* warm) {
                                   CertifyOptions o = options.certify;
                                   o.solve.warm_start = warm;
                                   return certify_at(WithSymmetricRate(parameters, only, nu), o);
                                 },
                                 options.warm_start),
                             start, 0.0, options.upper_limit, options);
      break;
    }
    case SearchTarget::Kind::kRangeOf: {
      const std::size_t index = ParameterIndex(parameters, target.parameter);
      // A function with breakpoints along the axis (gridded data) is not
      // defined beyond its data: no scaling above 1.
      const std::vector<std::vector<double>> breakpoints = A.Breakpoints();
      const bool data = index < breakpoints.size() && !breakpoints[index].empty();
      const double upper = data ? 1.0 : options.upper_limit;
      result = BracketSearch(WarmStarted(
                                 [&](double s, const LmiSolution* warm) {
                                   CertifyOptions o = options.certify;
                                   o.solve.warm_start = warm;
                                   return certify_at(WithRange(parameters, index, s), o);
                                 },
                                 // The samples move with the range: the previous
                                 // optimum is a poorer start than the default
                                 // (docs/benchmarks.md, "Figures behind defaults").
                                 false),
                             std::min(1.0, upper), 1e-3, upper, options);
      break;
    }
    case SearchTarget::Kind::kDecay: {
      CertifyOptions certify = options.certify;
      certify.decay_rate = 0.0;
      const CertifyReport first = certify_at(parameters, certify);
      // No decay rate beyond the slowest frozen mode can be certified.
      const double slowest = -first.frozen.worst_abscissa.spectral_abscissa;
      const double upper = slowest > 0.0 ? slowest : 0.0;
      result = BracketSearch(WarmStarted(
                                 [&](double alpha, const LmiSolution* warm) {
                                   CertifyOptions o = options.certify;
                                   o.decay_rate = alpha;
                                   o.solve.warm_start = warm;
                                   return certify_at(parameters, o);
                                 },
                                 options.warm_start),
                             upper, 0.0, upper, options);
      break;
    }
  }
  result.target = target;
  return result;
}

}  // namespace

SearchResult Search(const MatrixFunction& A, const ParameterSet& parameters, LmiSolver& solver,
                    const SearchTarget& target, const SearchOptions& options, bool vertex_convexity) {
  options.Check();
  if (options.certify.box_conditions == CertifyOptions::BoxConditions::kPolya) {
    ThrowInputError("search", "box_conditions",
                    "the box Polya conditions need A's polynomial terms: search the model (SearchModel)");
  }
  return SearchWith(
      [&](const ParameterSet& p, const CertifyOptions& o) { return Certify(A, p, solver, o, vertex_convexity); }, A,
      parameters, target, options);
}

SearchResult SearchModel(const LpvModel& model, LmiSolver& solver, const SearchTarget& target,
                         const SearchOptions& options) {
  options.Check();
  if (model.scheduling() == LpvModel::Scheduling::kSimplex) {
    if (target.kind == SearchTarget::Kind::kRate) {
      // The bound nu on every |alpha_i'| (the file's simplex_rate).
      const RateBound given = model.simplex_rate();
      const double start = given.bounded() && given.upper() > 0.0 ? given.upper() : 1.0;
      if (options.certify.lyapunov.kind == LyapunovClass::Kind::kConstant) {
        SearchOptions once = options;
        once.max_evaluations = 1;
        SearchResult result = BracketSearch(
            [&](double nu) { return CertifyModel(WithSimplexRate(model, nu), solver, options.certify); },
            std::min(start, options.upper_limit), 0.0, options.upper_limit, once);
        MarkRateIndependent(options.upper_limit, "constant P", &result);
        result.target = target;
        return result;
      }
      SearchResult result = BracketSearch(WarmStarted(
                                              [&](double nu, const LmiSolution* warm) {
                                                CertifyOptions o = options.certify;
                                                o.solve.warm_start = warm;
                                                return CertifyModel(WithSimplexRate(model, nu), solver, o);
                                              },
                                              options.warm_start),
                                          std::min(start, options.upper_limit), 0.0, options.upper_limit, options);
      result.target = target;
      return result;
    }
    if (target.kind != SearchTarget::Kind::kDecay) {
      ThrowInputError("LPV model '" + model.name() + "'", "over",
                      "a polytopic model has no named parameters (search 'rate' for its simplex_rate, or 'decay')",
                      target.ToString());
    }
    CertifyOptions certify = options.certify;
    certify.decay_rate = 0.0;
    const CertifyReport first = CertifyModel(model, solver, certify);
    const double upper = std::max(0.0, -first.frozen.worst_abscissa.spectral_abscissa);
    SearchResult result = BracketSearch(WarmStarted(
                                            [&](double alpha, const LmiSolution* warm) {
                                              CertifyOptions o = options.certify;
                                              o.decay_rate = alpha;
                                              o.solve.warm_start = warm;
                                              return CertifyModel(model, solver, o);
                                            },
                                            options.warm_start),
                                        upper, 0.0, upper, options);
    result.target = target;
    return result;
  }
  const MatrixFunctionPtr A = MakeFunction(model.a(), model.parameters().size());
  if (options.certify.box_conditions == CertifyOptions::BoxConditions::kPolya) {
    if (!BoxPolyaApplies(model)) CertifyBoxPolya(model, solver, options.certify);  // throws its InputError
    const std::vector<PolynomialTerm> terms = BoxPolynomialTerms(model.a(), model.parameters().size());
    const std::string source = "LPV model '" + model.name() + "'";
    return SearchWith(
        [&](const ParameterSet& p, const CertifyOptions& o) {
          return CertifyBoxPolynomial(terms, p, solver, o, source);
        },
        *A, model.parameters(), target, options);
  }
  return Search(*A, model.parameters(), solver, target, options, IsMultiAffine(model.a()));
}

}  // namespace lpv
