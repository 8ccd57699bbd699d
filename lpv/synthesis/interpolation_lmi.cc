#include "lpv/synthesis/interpolation_lmi.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

#include "lpv/core/error.h"

namespace lpv {

namespace {

constexpr const char* kSource = "interpolation LMI";

std::string IndexLabel(const std::vector<std::size_t>& lower) {
  std::string s = "[";
  for (std::size_t j = 0; j < lower.size(); ++j) s += (j ? "," : "") + std::to_string(lower[j]);
  return s + "]";
}

}  // namespace

CellWeights NodalWeights(const RectilinearGrid& grid, const std::vector<std::size_t>& lower, const Eigen::VectorXd& rho) {
  const std::size_t d = grid.dims();
  if (lower.size() != d || static_cast<std::size_t>(rho.size()) != d) {
    throw std::invalid_argument("NodalWeights: lower and rho need one entry per grid axis");
  }
  std::vector<std::size_t> moving;  // axes with more than one point
  for (std::size_t j = 0; j < d; ++j) {
    if (grid.extent(j) > 1) {
      if (lower[j] + 1 >= grid.extent(j)) throw std::invalid_argument("NodalWeights: cell index out of range");
      moving.push_back(j);
    } else if (lower[j] != 0) {
      throw std::invalid_argument("NodalWeights: cell index out of range");
    }
  }
  const std::size_t corners = std::size_t{1} << moving.size();
  CellWeights out;
  out.w = Eigen::VectorXd::Ones(static_cast<Eigen::Index>(corners));
  out.gradient.assign(corners, Eigen::VectorXd::Zero(static_cast<Eigen::Index>(d)));
  std::vector<std::size_t> index(lower);
  for (std::size_t c = 0; c < corners; ++c) {
    for (std::size_t b = 0; b < moving.size(); ++b) {
      const std::size_t j = moving[b];
      index[j] = lower[j] + ((c >> b) & 1u);
    }
    out.nodes.push_back(grid.FlatIndex(index.data()));
  }
  // w_c = prod_b f_b, f_b = alpha_j or 1 - alpha_j; d w_c / d rho_j =
  // (+-1 / h_j) prod_{b' != b} f_b'.
  for (std::size_t b = 0; b < moving.size(); ++b) {
    const std::size_t j = moving[b];
    const double lo = grid.axis(j).points[lower[j]], hi = grid.axis(j).points[lower[j] + 1];
    const double h = hi - lo, alpha = (rho(static_cast<Eigen::Index>(j)) - lo) / h;
    for (std::size_t c = 0; c < corners; ++c) {
      const bool upper = (c >> b) & 1u;
      const double f = upper ? alpha : 1.0 - alpha, df = (upper ? 1.0 : -1.0) / h;
      const Eigen::Index ci = static_cast<Eigen::Index>(c);
      for (std::size_t i = 0; i < d; ++i) out.gradient[c](static_cast<Eigen::Index>(i)) *= (i == j ? 0.0 : f);
      out.gradient[c](static_cast<Eigen::Index>(j)) = df * out.w(ci);
      out.w(ci) *= f;
    }
  }
  return out;
}

std::vector<std::vector<std::size_t>> GridCells(const RectilinearGrid& grid) {
  std::vector<std::vector<std::size_t>> cells(1, std::vector<std::size_t>());
  for (std::size_t j = 0; j < grid.dims(); ++j) {
    const std::size_t count = grid.extent(j) > 1 ? grid.extent(j) - 1 : 1;
    std::vector<std::vector<std::size_t>> next;
    for (const auto& prefix : cells) {
      for (std::size_t i = 0; i < count; ++i) {
        next.push_back(prefix);
        next.back().push_back(i);
      }
    }
    cells = std::move(next);
  }
  return cells;
}

std::vector<Eigen::VectorXd> CellSamples(const RectilinearGrid& grid, const std::vector<std::size_t>& lower,
                                         int intervals, const Eigen::VectorXd& box_lo, const Eigen::VectorXd& box_hi) {
  if (intervals < 1) throw std::invalid_argument("CellSamples: intervals must be >= 1");
  if (lower.size() != grid.dims()) throw std::invalid_argument("CellSamples: lower needs one entry per axis");
  const bool box = box_lo.size() > 0 || box_hi.size() > 0;
  if (box && (static_cast<std::size_t>(box_lo.size()) != grid.dims() ||
              static_cast<std::size_t>(box_hi.size()) != grid.dims())) {
    throw std::invalid_argument("CellSamples: the box needs one bound per axis");
  }
  std::vector<Eigen::VectorXd> points(1, Eigen::VectorXd(0));
  for (std::size_t j = 0; j < grid.dims(); ++j) {
    const std::vector<double>& p = grid.axis(j).points;
    const Eigen::Index ji = static_cast<Eigen::Index>(j);
    std::vector<double> values;
    auto span = [&](double lo, double hi, bool last) {  // [lo, hi) or [lo, hi]
      for (int k = 0; k < intervals; ++k) values.push_back(lo + (hi - lo) * k / intervals);
      if (last) values.push_back(hi);
    };
    if (p.size() == 1) {
      if (lower[j] != 0) throw std::invalid_argument("CellSamples: cell index out of range");
      if (box && box_lo(ji) < box_hi(ji)) {
        span(box_lo(ji), box_hi(ji), true);
      } else {
        values.push_back(p[0]);
      }
    } else {
      if (lower[j] + 1 >= p.size()) throw std::invalid_argument("CellSamples: cell index out of range");
      const double lo = p[lower[j]], hi = p[lower[j] + 1];
      // Edge cells reach out to the box (the runtime clamps rho to the grid
      // there, so K and Y are constant while the plant still varies).
      if (box && lower[j] == 0 && box_lo(ji) < lo) span(box_lo(ji), lo, false);
      span(lo, hi, true);
      if (box && lower[j] + 2 == p.size() && box_hi(ji) > hi) {
        for (int k = 1; k <= intervals; ++k) values.push_back(k == intervals ? box_hi(ji) : hi + (box_hi(ji) - hi) * k / intervals);
      }
    }
    std::vector<Eigen::VectorXd> next;
    for (const Eigen::VectorXd& prefix : points) {
      for (double v : values) {
        Eigen::VectorXd q(prefix.size() + 1);
        q << prefix, v;
        next.push_back(q);
      }
    }
    points = std::move(next);
  }
  return points;
}

InterpolationLmi BuildInterpolationLmi(const MatrixFunction& A, const MatrixFunction& Bu, const RectilinearGrid& grid,
                                       const std::vector<Eigen::MatrixXd>& K, const std::vector<bool>& varies,
                                       const std::vector<Eigen::VectorXd>& rate_vertices, int intervals,
                                       const LyapunovLmiOptions& options, const Eigen::VectorXd& box_lo,
                                       const Eigen::VectorXd& box_hi) {
  const std::size_t d = grid.dims();
  if (A.rows() != A.cols() || A.rows() < 1 || Bu.rows() != A.rows() || Bu.cols() < 1) {
    ThrowInputError(kSource, "A, Bu", "need A n x n and Bu n x m with n, m >= 1");
  }
  if (A.dims() != d || Bu.dims() != d) ThrowInputError(kSource, "A, Bu", "must be functions of the grid's parameters");
  const int n = static_cast<int>(A.rows()), m = static_cast<int>(Bu.cols());
  if (K.size() != grid.size()) {
    ThrowInputError(kSource, "K", "need one gain per grid node (" + std::to_string(grid.size()) + "), got " +
                                      std::to_string(K.size()));
  }
  for (std::size_t c = 0; c < K.size(); ++c) {
    if (K[c].rows() != m || K[c].cols() != n || !K[c].allFinite()) {
      ThrowInputError(kSource, "K[" + std::to_string(c) + "]", "must be a finite " + std::to_string(m) + " x " +
                                                                   std::to_string(n) + " matrix");
    }
  }
  if (varies.size() != d) ThrowInputError(kSource, "varies", "needs one entry per grid axis");
  if (rate_vertices.empty()) ThrowInputError(kSource, "rate_vertices", "no rate vertices");
  for (const Eigen::VectorXd& v : rate_vertices) {
    if (static_cast<std::size_t>(v.size()) != d || !v.allFinite()) {
      ThrowInputError(kSource, "rate_vertices", "each must have " + std::to_string(d) + " finite entries");
    }
    for (std::size_t j = 0; j < d; ++j) {
      if (!varies[j] && v(static_cast<Eigen::Index>(j)) != 0.0) {
        ThrowInputError(kSource, "rate_vertices", "must be zero on axes along which Y is constant");
      }
    }
  }
  if (intervals < 1 || intervals > 1000) ThrowInputError(kSource, "intervals", "must be in 1..1000");
  const bool box = box_lo.size() > 0 || box_hi.size() > 0;
  if (box) {
    if (static_cast<std::size_t>(box_lo.size()) != d || static_cast<std::size_t>(box_hi.size()) != d ||
        !box_lo.allFinite() || !box_hi.allFinite()) {
      ThrowInputError(kSource, "box", "needs finite lower and upper bounds, one per grid axis");
    }
    for (std::size_t j = 0; j < d; ++j) {
      const Eigen::Index ji = static_cast<Eigen::Index>(j);
      if (box_lo(ji) > grid.axis(j).points.front() || box_hi(ji) < grid.axis(j).points.back()) {
        ThrowInputError(kSource, "box", "must contain the grid (axis " + grid.axis(j).name + ")");
      }
    }
  }
  // Problem size: cells x samples per cell x rate vertices LMIs.
  double blocks = static_cast<double>(rate_vertices.size());
  for (std::size_t j = 0; j < d; ++j) blocks *= (grid.extent(j) > 1 ? grid.extent(j) + 2.0 : 1.0) * (intervals + 1.0);
  if (blocks > 2e5) {
    ThrowInputError(kSource, "intervals", "the LMI would have about " + FormatNumber(blocks) +
                                               " blocks (more than 200000): use fewer sample intervals");
  }
  if (!(options.decay_rate >= 0.0) || !std::isfinite(options.decay_rate)) {
    ThrowInputError(kSource, "decay_rate", "must be finite and >= 0", FormatNumber(options.decay_rate));
  }
  if (!(options.condition_bound > 1.0) || !std::isfinite(options.condition_bound)) {
    ThrowInputError(kSource, "condition_bound", "must be finite and > 1", FormatNumber(options.condition_bound));
  }
  const bool margin = options.form == LyapunovLmiOptions::Form::kMargin;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  InterpolationLmi lmi;
  LmiProblem& problem = lmi.problem;
  // Nodes that differ only along constant axes share their Y.
  std::map<std::vector<std::size_t>, std::size_t> distinct;
  std::vector<std::size_t> index(d);
  for (std::size_t c = 0; c < grid.size(); ++c) {
    grid.MultiIndex(c, index.data());
    std::vector<std::size_t> key(index);
    for (std::size_t j = 0; j < d; ++j) {
      if (!varies[j]) key[j] = 0;
    }
    auto it = distinct.find(key);
    if (it == distinct.end()) {
      it = distinct.emplace(key, lmi.Y.size()).first;
      lmi.Y.push_back(problem.AddSymmetric("Y" + std::to_string(lmi.Y.size()), n));
      const std::string label = PointLabel(options.parameter_names, grid.Point(c));
      // Margin form: I / kappa <= Y_c <= I, so that t is a margin on the
      // scale of Y (as P <= I in lyapunov_lmi.h); feasibility form: Y_c >= I.
      const LmiExpression Y = problem.Var(lmi.Y.back());
      if (margin) {
        problem.AddLmi("Y >= I/kappa at " + label, Y - LmiExpression::Constant(I / options.condition_bound));
        problem.AddLmi("Y <= I at " + label, LmiExpression::Constant(I) - Y);
      } else {
        problem.AddLmi("Y >= I at " + label, Y - LmiExpression::Constant(I));
      }
    }
    lmi.node_variable.push_back(it->second);
  }
  if (margin) lmi.t = problem.AddScalar("t");
  double largest = 0.0, largest_rate = 0.0;
  for (const std::vector<std::size_t>& cell : GridCells(grid)) {
    for (const Eigen::VectorXd& rho : CellSamples(grid, cell, intervals, box_lo, box_hi)) {
      // Outside the grid the weights are those of the clamped point and do
      // not change along the clamped axes.
      Eigen::VectorXd clamped = rho;
      std::vector<bool> outside(d, false);
      for (std::size_t j = 0; j < d; ++j) {
        const Eigen::Index ji = static_cast<Eigen::Index>(j);
        const std::vector<double>& p = grid.axis(j).points;
        if (rho(ji) < p.front() || rho(ji) > p.back()) {
          clamped(ji) = std::min(std::max(rho(ji), p.front()), p.back());
          outside[j] = true;
        }
      }
      CellWeights weights = NodalWeights(grid, cell, clamped);
      for (Eigen::VectorXd& g : weights.gradient) {
        for (std::size_t j = 0; j < d; ++j) {
          if (outside[j]) g(static_cast<Eigen::Index>(j)) = 0.0;
        }
      }
      const Eigen::MatrixXd a = A.Evaluate(rho), b = Bu.Evaluate(rho);
      const std::string label = PointLabel(options.parameter_names, rho);
      if (!a.allFinite() || !b.allFinite()) ThrowInputError(kSource, "A, Bu", "non-finite entry at " + label);
      // A Y + Y A' - Bu W - W' Bu' + 2 alpha Y, per corner: w_c (A Y_c + ...
      // - Bu K_c Y_c - ...), as structured terms L Y_c R.
      LmiExpression frozen(n, n);
      for (std::size_t c = 0; c < weights.nodes.size(); ++c) {
        const double wc = weights.w(static_cast<Eigen::Index>(c));
        if (wc == 0.0) continue;
        const std::size_t node = weights.nodes[c];
        const LmiExpression Yc = problem.Var(lmi.Y[lmi.node_variable[node]]);
        const Eigen::MatrixXd closed = a - b * K[node];
        largest = std::max(largest, closed.norm());
        const LmiExpression term = closed * Yc;
        frozen += wc * (term + term.Transposed() + (2.0 * options.decay_rate) * Yc);
      }
      for (const Eigen::VectorXd& v : rate_vertices) {
        LmiExpression inner = frozen;
        double rate_norm = 0.0;  // bounds ||rate term|| for Y_c <= I
        for (std::size_t c = 0; c < weights.nodes.size(); ++c) {
          const double r = weights.gradient[c].dot(v);
          rate_norm += std::abs(r);
          if (r != 0.0) inner -= r * problem.Var(lmi.Y[lmi.node_variable[weights.nodes[c]]]);
        }
        largest_rate = std::max(largest_rate, rate_norm);
        LmiExpression N = -inner;
        if (margin) N -= problem.Scaled(lmi.t, I);
        problem.AddLmi("interpolation at " + label + " in cell " + IndexLabel(cell) + (v.size() > 0 ? ", " + RateLabel(v) : ""),
                       N, margin ? 0.0 : 1.0, LmiRole::kSampled);
      }
    }
  }
  // A cap above any attainable t: ||N|| <= 2 max ||A - Bu K_c|| + 2 alpha +
  // the rate term's bound when every Y_c <= I.
  if (margin) AddMarginObjective(problem, lmi.t, 2.0 * largest + 2.0 * options.decay_rate + largest_rate + 1.0);
  return lmi;
}

}  // namespace lpv
