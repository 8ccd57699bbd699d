#include "lpv/trim/trim.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <map>
#include <sstream>
#include <utility>

#include "lpv/core/error.h"

namespace lpv {

namespace {

constexpr std::size_t kMaxNodes = 100000;

// The trim NLP's expressions, built once per plant: constraints f then the
// conditions, their gradients and the Hessian entries of every function.
class TrimProblem {
 public:
  explicit TrimProblem(const NonlinearPlant& plant) : plant_(plant) {
    n_ = plant.n_states() + plant.n_inputs();
    for (const Expression& f : plant.f) constraints_.push_back(f);
    for (const PlantTrimCondition& c : plant.trim.conditions) constraints_.push_back(c.value);
    objective_ = plant.trim.has_objective ? plant.trim.objective : Expression::Constant(0.0);
    for (std::size_t j = 0; j < n_; ++j) objective_gradient_.push_back(objective_.Derivative(j));
    // Functions: -1 the objective, i >= 0 constraint i.
    std::map<std::pair<std::size_t, std::size_t>, std::vector<std::pair<long, Expression>>> hessian;
    const auto add_hessian = [&](long which, const Expression& e) {
      for (std::size_t j = 0; j < n_; ++j) {
        if (!e.DependsOn(j)) continue;
        const Expression dj = e.Derivative(j);
        for (std::size_t k = 0; k <= j; ++k) {
          if (!dj.DependsOn(k)) continue;
          hessian[{j, k}].push_back({which, dj.Derivative(k)});
        }
      }
    };
    add_hessian(-1, objective_);
    for (std::size_t i = 0; i < constraints_.size(); ++i) {
      for (std::size_t j = 0; j < n_; ++j) {
        if (constraints_[i].DependsOn(j)) jacobian_.push_back({i, j, constraints_[i].Derivative(j)});
      }
      add_hessian(static_cast<long>(i), constraints_[i]);
    }
    for (auto& [at, terms] : hessian) hessian_.push_back({at.first, at.second, std::move(terms)});
  }

  NlpProblem At(const Eigen::VectorXd& rho, const std::vector<double>& start) const {
    NlpProblem p;
    p.n = n_;
    p.m = constraints_.size();
    for (const PlantVariable& v : plant_.states) {
      p.x_lo.push_back(v.min);
      p.x_hi.push_back(v.max);
    }
    for (const PlantVariable& v : plant_.inputs) {
      p.x_lo.push_back(v.min);
      p.x_hi.push_back(v.max);
    }
    for (std::size_t i = 0; i < plant_.n_states(); ++i) {
      p.g_lo.push_back(0.0);
      p.g_hi.push_back(0.0);
    }
    for (const PlantTrimCondition& c : plant_.trim.conditions) {
      p.g_lo.push_back(c.lo);
      p.g_hi.push_back(c.hi);
    }
    p.x0 = start;
    for (std::size_t j = 0; j < n_; ++j) p.x0[j] = std::clamp(p.x0[j], p.x_lo[j], p.x_hi[j]);
    for (const auto& e : jacobian_) p.jacobian.push_back({e.row, e.col});
    for (const auto& h : hessian_) p.hessian.push_back({h.row, h.col});
    // The point of the expressions: (x, u) then rho and the constants.
    std::vector<double> tail(rho.data(), rho.data() + rho.size());
    tail.insert(tail.end(), plant_.constant_values.begin(), plant_.constant_values.end());
    const auto point = [n = n_, tail](const double* z) {
      std::vector<double> v(z, z + n);
      v.insert(v.end(), tail.begin(), tail.end());
      return v;
    };
    p.objective = [this, point](const double* z) { return objective_.Evaluate(point(z)); };
    p.gradient = [this, point](const double* z, double* g) {
      const std::vector<double> v = point(z);
      for (std::size_t j = 0; j < n_; ++j) g[j] = objective_gradient_[j].Evaluate(v);
    };
    p.constraints = [this, point](const double* z, double* g) {
      const std::vector<double> v = point(z);
      for (std::size_t i = 0; i < constraints_.size(); ++i) g[i] = constraints_[i].Evaluate(v);
    };
    p.jacobian_values = [this, point](const double* z, double* values) {
      const std::vector<double> v = point(z);
      for (std::size_t k = 0; k < jacobian_.size(); ++k) values[k] = jacobian_[k].value.Evaluate(v);
    };
    p.hessian_values = [this, point](const double* z, double sigma, const double* lambda, double* values) {
      const std::vector<double> v = point(z);
      for (std::size_t k = 0; k < hessian_.size(); ++k) {
        double sum = 0.0;
        for (const auto& [which, e] : hessian_[k].terms) {
          const double w = which < 0 ? sigma : lambda[which];
          if (w != 0.0) sum += w * e.Evaluate(v);
        }
        values[k] = sum;
      }
    };
    return p;
  }

 private:
  struct Entry {
    std::size_t row, col;
    Expression value;
  };
  struct HessianEntry {
    std::size_t row, col;
    std::vector<std::pair<long, Expression>> terms;
  };
  const NonlinearPlant& plant_;
  std::size_t n_ = 0;
  std::vector<Expression> constraints_;
  Expression objective_;
  std::vector<Expression> objective_gradient_;
  std::vector<Entry> jacobian_;
  std::vector<HessianEntry> hessian_;
};

TrimNode Solve(const NonlinearPlant& plant, const TrimProblem& problem, const Eigen::VectorXd& rho,
               const std::vector<double>& start, NlpSolver& solver, const TrimOptions& options) {
  const NlpSolution s = solver.Solve(problem.At(rho, start), options.nlp);
  const std::size_t n = plant.n_states(), m = plant.n_inputs();
  TrimNode node;
  node.rho = rho;
  node.iterations = s.iterations;
  node.x = Eigen::Map<const Eigen::VectorXd>(s.x.data(), static_cast<Eigen::Index>(n));
  node.u = Eigen::Map<const Eigen::VectorXd>(s.x.data() + n, static_cast<Eigen::Index>(m));
  const PlantLinearisation l = plant.Linearise(node.x, node.u, rho);
  node.y = l.y;
  node.residual = l.f.size() == 0 ? 0.0 : l.f.cwiseAbs().maxCoeff();
  if (!std::isfinite(node.residual)) node.residual = std::numeric_limits<double>::infinity();
  node.violation = s.max_violation;
  double scale = 1.0;
  for (double v : s.x) scale = std::max(scale, std::abs(v));
  const double allowed = options.tolerance * scale;
  if (s.status != NlpStatus::kSolved) {
    node.status = s.message;
  } else if (!(node.residual <= allowed)) {
    node.status = "residual |f| = " + FormatNumber(node.residual) + " above " + FormatNumber(allowed);
  } else if (!(node.violation <= allowed)) {
    node.status = "conditions or bounds violated by " + FormatNumber(node.violation);
  } else {
    node.converged = true;
    node.status = "converged";
  }
  return node;
}

std::string PointText(const ParameterSet& parameters, const Eigen::VectorXd& rho) {
  std::ostringstream out;
  for (std::size_t k = 0; k < parameters.size(); ++k) {
    out << (k == 0 ? "" : ", ") << parameters[k].name() << " = " << rho(static_cast<Eigen::Index>(k));
  }
  return out.str();
}

}  // namespace

TrimNode TrimAt(const NonlinearPlant& plant, const Eigen::VectorXd& rho, const std::vector<double>& start,
                NlpSolver& solver, const TrimOptions& options) {
  if (start.size() != plant.n_states() + plant.n_inputs() ||
      static_cast<std::size_t>(rho.size()) != plant.parameters.size()) {
    throw std::invalid_argument("TrimAt: rho or the start has the wrong size");
  }
  const TrimProblem problem(plant);
  return Solve(plant, problem, rho, start, solver, options);
}

TrimReport TrimPlant(const NonlinearPlant& plant, NlpSolver& solver, const TrimOptions& options) {
  if (plant.parameters.empty()) {
    ThrowInputError(plant.source, "parameters", "a trim family needs scheduling parameters (their grids are the nodes)");
  }
  const RectilinearGrid grid = plant.parameters.Grid();
  if (grid.size() > kMaxNodes) {
    ThrowInputError(plant.source, "parameters", "more than " + std::to_string(kMaxNodes) + " grid nodes",
                    std::to_string(grid.size()));
  }
  const TrimProblem problem(plant);
  const std::size_t d = grid.dims(), count = grid.size();
  // The start: the node nearest the nominal point (scaled by the ranges).
  const Eigen::VectorXd nominal = plant.parameters.Nominal();
  std::size_t first = 0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < count; ++i) {
    double dist = 0.0;
    const Eigen::VectorXd p = grid.Point(i);
    for (std::size_t k = 0; k < d; ++k) {
      const double w = plant.parameters[k].max() - plant.parameters[k].min();
      const auto kk = static_cast<Eigen::Index>(k);
      dist += std::pow((p(kk) - nominal(kk)) / (w > 0 ? w : 1.0), 2);
    }
    if (dist < best) {
      best = dist;
      first = i;
    }
  }
  TrimReport report;
  report.nodes.resize(count);
  std::vector<bool> done(count, false);
  std::deque<std::pair<std::size_t, long>> queue;  // (node, the converged node to start from)
  queue.push_back({first, -1});
  done[first] = true;
  std::vector<std::size_t> index(d);
  while (!queue.empty()) {
    const auto [node, from] = queue.front();
    queue.pop_front();
    std::vector<double> start = plant.trim.initial;
    if (from >= 0) {
      const TrimNode& f = report.nodes[static_cast<std::size_t>(from)];
      start.assign(f.x.data(), f.x.data() + f.x.size());
      start.insert(start.end(), f.u.data(), f.u.data() + f.u.size());
    }
    TrimNode t = Solve(plant, problem, grid.Point(node), start, solver, options);
    t.started_from = from;
    // Not converged from a neighbour: try the initial guess once more.
    if (!t.converged && from >= 0) {
      TrimNode again = Solve(plant, problem, grid.Point(node), plant.trim.initial, solver, options);
      if (again.converged) {
        again.started_from = -1;
        t = std::move(again);
      }
    }
    report.nodes[node] = t;
    // Neighbours start from this node when it converged, else from its own
    // start (they are queued once).
    grid.MultiIndex(node, index.data());
    for (std::size_t k = 0; k < d; ++k) {
      for (int step : {-1, 1}) {
        if ((step < 0 && index[k] == 0) || (step > 0 && index[k] + 1 == grid.extent(k))) continue;
        std::vector<std::size_t> next = index;
        next[k] = step < 0 ? index[k] - 1 : index[k] + 1;
        const std::size_t flat = grid.FlatIndex(next.data());
        if (done[flat]) continue;
        done[flat] = true;
        queue.push_back({flat, t.converged ? static_cast<long>(node) : from});
      }
    }
  }
  for (const TrimNode& t : report.nodes) report.converged += t.converged ? 1 : 0;
  std::ostringstream branch;
  branch << "continuation from the node nearest the nominal point (" << PointText(plant.parameters, grid.Point(first))
         << "), started from the file's initial guess; each further node warm-started from a converged neighbour";
  std::size_t equalities = 0;
  for (const PlantTrimCondition& c : plant.trim.conditions) equalities += c.equality() ? 1 : 0;
  if (equalities < plant.n_inputs() && !plant.trim.has_objective) {
    branch << "; the trim conditions leave " << plant.n_inputs() - equalities
           << " degree(s) of freedom and there is no objective: the trims found depend on the start";
  }
  report.branch = branch.str();
  std::ostringstream summary;
  summary << report.converged << " of " << count << " nodes trimmed";
  if (report.converged < count) {
    summary << "; not trimmed:";
    std::size_t shown = 0;
    for (const TrimNode& t : report.nodes) {
      if (t.converged) continue;
      if (shown++ == 5) {
        summary << " ...";
        break;
      }
      summary << " (" << PointText(plant.parameters, t.rho) << ": " << t.status << ")";
    }
  }
  report.summary = summary.str();
  return report;
}

}  // namespace lpv
