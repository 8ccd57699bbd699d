#include "lpv/analysis/whole_set_check.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "lpv/analysis/symmetric_eigen.h"
#include "lpv/core/error.h"

namespace lpv {

namespace {

struct Cell {
  Eigen::VectorXd lo, hi;
};

std::vector<double> AxisPartition(double lo, double hi, const std::vector<double>& given,
                                  const std::vector<double>& breakpoints) {
  std::vector<double> points{lo, hi};
  for (double p : given) {
    if (p > lo && p < hi) points.push_back(p);
  }
  for (double p : breakpoints) {
    if (p > lo && p < hi) points.push_back(p);
  }
  std::sort(points.begin(), points.end());
  points.erase(std::unique(points.begin(), points.end()), points.end());
  return points;
}

// The product of the axis partitions as cells (degenerate axes: one point).
std::vector<Cell> InitialCells(const std::vector<std::vector<double>>& axes) {
  const std::size_t d = axes.size();
  const auto dd = static_cast<Eigen::Index>(d);
  std::vector<Cell> cells;
  std::vector<std::size_t> index(d, 0);
  while (true) {
    Cell cell{Eigen::VectorXd(dd), Eigen::VectorXd(dd)};
    for (std::size_t i = 0; i < d; ++i) {
      const auto ii = static_cast<Eigen::Index>(i);
      const bool degenerate = axes[i].size() == 1;
      cell.lo(ii) = axes[i][index[i]];
      cell.hi(ii) = degenerate ? axes[i][0] : axes[i][index[i] + 1];
    }
    cells.push_back(cell);
    std::size_t i = 0;
    for (; i < d; ++i) {
      const std::size_t on_axis = std::max<std::size_t>(axes[i].size() - 1, 1);
      if (++index[i] < on_axis) break;
      index[i] = 0;
    }
    if (i == d) break;
  }
  return cells;
}

// The second-order bound of the header: F(c + delta) = F(c) + sum_i delta_i
// D_i + R with D_i = dF/drho_i(c) and ||R||_2 <= 1/2 sum_ij r_i r_j
// curvature_ij (Taylor's theorem with the integral remainder; the cell
// does not straddle a breakpoint, so F is smooth on it), and
// lambda_min(F(c) + sum_i delta_i D_i) is concave in delta, hence least at a
// corner of the cell. So lambda_min(F) >= min over the corners of
// lambda_min(F(c) + sum_i s_i r_i D_i) - the remainder bound - the rounding
// allowances of the corner eigenvalues. -inf when the function gives no
// curvature bound. The first-order bound's sum r_i S(D_i) over the cell is
// replaced by the exact variation of the linear model, which is much smaller
// when the terms of F (A'P + PA) cancel: the slope bounds of a product are
// products of norms.
double SecondOrderLowerBound(const MatrixFunction& f, const Eigen::MatrixXd& at_centre,
                             const Eigen::VectorXd& centre, const Eigen::VectorXd& radius,
                             const CellBound& bound) {
  const double minus_inf = -std::numeric_limits<double>::infinity();
  const std::size_t d = f.dims();
  if (bound.curvature.size() != d * d) return minus_inf;
  std::vector<std::size_t> axes;
  double remainder = 0.0;
  for (std::size_t i = 0; i < d; ++i) {
    const double ri = radius(static_cast<Eigen::Index>(i));
    if (ri > 0.0) axes.push_back(i);
    for (std::size_t j = 0; j < d; ++j) {
      remainder += 0.5 * ri * radius(static_cast<Eigen::Index>(j)) * bound.curvature[i * d + j];
    }
  }
  if (!std::isfinite(remainder) || axes.size() > 10) return minus_inf;
  std::vector<Eigen::MatrixXd> step;  // r_i D_i, symmetrised
  // Rounding of D_i itself (formed from terms that may cancel): of the order
  // of eps times the slope bounds, which majorise those terms.
  double step_norms = 0.0;
  for (std::size_t i : axes) step_norms += radius(static_cast<Eigen::Index>(i)) * bound.slope[i];
  for (std::size_t i : axes) {
    const Eigen::MatrixXd D = f.Derivative(centre, i);
    step.push_back(radius(static_cast<Eigen::Index>(i)) * 0.5 * (D + D.transpose()));
    step_norms += step.back().cwiseAbs().sum();
  }
  const double eps = std::numeric_limits<double>::epsilon();
  double lowest = std::numeric_limits<double>::infinity();
  const std::size_t corners = std::size_t{1} << axes.size();
  for (std::size_t c = 0; c < corners; ++c) {
    Eigen::MatrixXd m = at_centre;
    for (std::size_t k = 0; k < axes.size(); ++k) m += ((c >> k) & 1U) ? step[k] : Eigen::MatrixXd(-step[k]);
    const SmallestEigenvalue e = SmallestSymmetricEigenvalue(m);
    // Rounding: the eigenvalue's own allowance, the sum of the corner terms
    // (entrywise, so an upper bound of their rounding), and the forming of
    // F(c) and D_i, majorised by the cell bounds as in the first-order test.
    const double allowance = e.allowance + 10.0 * static_cast<double>(f.rows()) * eps *
                                               (bound.value + step_norms);
    lowest = std::min(lowest, e.value - allowance);
  }
  return lowest - remainder;
}

}  // namespace

const char* WholeSetOutcomeName(WholeSetCheck::Outcome outcome) {
  switch (outcome) {
    case WholeSetCheck::Outcome::kCertified:
      return "certified";
    case WholeSetCheck::Outcome::kViolated:
      return "violated";
    case WholeSetCheck::Outcome::kInconclusive:
      return "inconclusive";
  }
  return "inconclusive";
}

PositiveDefiniteCheck CheckPositiveDefinite(const std::vector<MatrixFunctionPtr>& functions,
                                            const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                                            const std::vector<std::vector<double>>& axis_points,
                                            const WholeSetCheckOptions& options) {
  const auto d = static_cast<std::size_t>(lo.size());
  if (functions.empty()) throw std::invalid_argument("CheckPositiveDefinite: no functions");
  if (static_cast<std::size_t>(hi.size()) != d || axis_points.size() != d) {
    throw std::invalid_argument("CheckPositiveDefinite: sizes of lo, hi and axis_points differ");
  }
  for (const MatrixFunctionPtr& f : functions) {
    if (!f || f->dims() != d || f->rows() != f->cols()) {
      throw std::invalid_argument("CheckPositiveDefinite: each function must be square over lo.size() parameters");
    }
  }
  for (std::size_t i = 0; i < d; ++i) {
    if (!(lo(static_cast<Eigen::Index>(i)) <= hi(static_cast<Eigen::Index>(i)))) {
      throw std::invalid_argument("CheckPositiveDefinite: lo > hi");
    }
  }
  if (!(options.margin_fraction >= 0.0 && options.margin_fraction < 1.0) || options.max_cells < 1 ||
      options.max_violations < 1) {
    throw std::invalid_argument("CheckPositiveDefinite: need 0 <= margin_fraction < 1, max_cells >= 1, max_violations >= 1");
  }
  const std::size_t nf = functions.size();
  const std::vector<std::vector<double>> breakpoints = MergedBreakpoints(functions, d);
  std::vector<std::vector<double>> axes(d);
  std::vector<double> box_width(d);
  for (std::size_t i = 0; i < d; ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    axes[i] = AxisPartition(lo(ii), hi(ii), axis_points[i], breakpoints[i]);
    box_width[i] = hi(ii) - lo(ii);
  }
  // Breadth first: every region is looked at coarsely before any is refined
  // finely, so that a violation anywhere is found before the cell budget is
  // spent around a tight point elsewhere (a depth-first order could spend
  // all of it next to one grid point and report "inconclusive" for a
  // function that fails plainly in the middle of another grid cell). The
  // certified outcome and its bounds do not depend on the order.
  const std::vector<Cell> initial = InitialCells(axes);
  std::deque<Cell> queue(initial.begin(), initial.end());

  const double inf = std::numeric_limits<double>::infinity();
  PositiveDefiniteCheck result;
  result.lower_bound.assign(nf, inf);
  result.upper_norm.assign(nf, 0.0);
  result.smallest_centre_value = inf;
  bool budget_exhausted = false;
  bool too_fine = false;
  struct Violation {
    Eigen::VectorXd point;
    int function;
    double value;
  };
  std::vector<Violation> violations;

  while (!queue.empty()) {
    if (result.cells >= options.max_cells) {
      budget_exhausted = true;
      break;
    }
    if (static_cast<int>(violations.size()) >= options.max_violations) break;
    const Cell cell = std::move(queue.front());
    queue.pop_front();
    ++result.cells;
    const Eigen::VectorXd centre = 0.5 * (cell.lo + cell.hi);
    const Eigen::VectorXd radius = 0.5 * (cell.hi - cell.lo);

    bool violated = false;
    bool certified = true;
    std::vector<double> contribution(d, 0.0);
    std::vector<double> cell_lower(nf), cell_norm(nf);
    for (std::size_t f = 0; f < nf; ++f) {
      const Eigen::MatrixXd at_centre = functions[f]->Evaluate(centre);
      SmallestEigenvalue e = SmallestSymmetricEigenvalue(at_centre);
      const CellBound bound = functions[f]->Bound(cell.lo, cell.hi);
      // The rounding of forming F(c) from its terms (A'P + PA + ...) is of
      // the order of the sum of the terms' norms, which the cell bound
      // majorises even where the terms cancel.
      e.allowance = std::max(e.allowance, 10.0 * static_cast<double>(functions[f]->rows()) *
                                              std::numeric_limits<double>::epsilon() * bound.value);
      if (e.value < result.smallest_centre_value) {
        result.smallest_centre_value = e.value;
        result.smallest_centre_point = centre;
        result.smallest_centre_function = static_cast<int>(f);
      }
      if (!(e.value > e.allowance)) {
        violations.push_back({centre, static_cast<int>(f), e.value});
        violated = true;
        continue;
      }
      double drop = 0.0;
      for (std::size_t i = 0; i < d; ++i) {
        const double c = radius(static_cast<Eigen::Index>(i)) * bound.slope[i];
        drop += c;
        contribution[i] = std::max(contribution[i], c);
      }
      cell_lower[f] = e.value - e.allowance - drop;
      if (options.second_order &&
          !(cell_lower[f] > 0.0 && cell_lower[f] >= options.margin_fraction * e.value)) {
        cell_lower[f] = std::max(cell_lower[f], SecondOrderLowerBound(*functions[f], at_centre, centre,
                                                                     radius, bound));
      }
      cell_norm[f] = bound.value;
      // Certified when positive and within the requested fraction of the
      // centre value (so the reported bound is within that fraction of the
      // smallest centre value).
      if (!(cell_lower[f] > 0.0 && cell_lower[f] >= options.margin_fraction * e.value)) certified = false;
    }
    if (violated) continue;
    if (certified) {
      ++result.certified_cells;
      for (std::size_t f = 0; f < nf; ++f) {
        result.lower_bound[f] = std::min(result.lower_bound[f], cell_lower[f]);
        result.upper_norm[f] = std::max(result.upper_norm[f], cell_norm[f]);
      }
      continue;
    }
    // Split the axes that contribute most to the drop.
    const double largest = *std::max_element(contribution.begin(), contribution.end());
    std::vector<std::size_t> split;
    for (std::size_t i = 0; i < d; ++i) {
      if (radius(static_cast<Eigen::Index>(i)) > 0.0 && contribution[i] >= 0.25 * largest) split.push_back(i);
    }
    bool fine = split.empty();
    for (std::size_t i : split) {
      if (2.0 * radius(static_cast<Eigen::Index>(i)) <= 1e-12 * std::max(1.0, box_width[i])) fine = true;
    }
    if (fine) {
      too_fine = true;
      continue;
    }
    const std::size_t children = std::size_t{1} << split.size();
    for (std::size_t c = 0; c < children; ++c) {
      Cell child = cell;
      for (std::size_t k = 0; k < split.size(); ++k) {
        const auto ii = static_cast<Eigen::Index>(split[k]);
        if ((c >> k) & 1U) {
          child.lo(ii) = centre(ii);
        } else {
          child.hi(ii) = centre(ii);
        }
      }
      queue.push_back(std::move(child));
    }
  }

  std::sort(violations.begin(), violations.end(),
            [](const Violation& x, const Violation& y) { return x.value < y.value; });
  if (static_cast<int>(violations.size()) > options.max_violations) {
    violations.resize(static_cast<std::size_t>(options.max_violations));
  }
  for (const Violation& v : violations) {
    result.violation_points.push_back(v.point);
    result.violation_functions.push_back(v.function);
    result.violation_values.push_back(v.value);
  }
  std::ostringstream summary;
  if (!violations.empty()) {
    result.outcome = WholeSetCheck::Outcome::kViolated;
    summary << "violated: smallest eigenvalue " << FormatNumber(violations.front().value)
            << " at a cell centre after " << result.cells << " cells";
  } else if (budget_exhausted || too_fine) {
    result.outcome = WholeSetCheck::Outcome::kInconclusive;
    summary << "inconclusive: " << result.certified_cells << " of " << result.cells
            << " cells certified ("
            << (budget_exhausted ? "cell budget exhausted" : "cells too small to split further") << ")";
  } else {
    result.outcome = WholeSetCheck::Outcome::kCertified;
    summary << "certified over the whole box: " << result.cells << " cells";
  }
  if (result.outcome != WholeSetCheck::Outcome::kCertified) {
    std::fill(result.lower_bound.begin(), result.lower_bound.end(), 0.0);
  }
  result.summary = summary.str();
  return result;
}

WholeSetCheck CheckWholeSet(const MatrixFunction& A, const LyapunovBasis& basis,
                            const std::vector<Eigen::MatrixXd>& P,
                            const std::vector<Eigen::VectorXd>& rate_vertices, double alpha,
                            const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                            const std::vector<std::vector<double>>& axis_points,
                            const WholeSetCheckOptions& options) {
  const std::size_t d = basis.dims();
  const auto dd = static_cast<Eigen::Index>(d);
  if (A.dims() != d || lo.size() != dd || hi.size() != dd || axis_points.size() != d) {
    throw std::invalid_argument("CheckWholeSet: sizes differ from the basis' parameter count");
  }
  if (A.rows() != A.cols()) throw std::invalid_argument("CheckWholeSet: A is not square");
  if (rate_vertices.empty()) throw std::invalid_argument("CheckWholeSet: no rate vertices");
  for (const Eigen::VectorXd& v : rate_vertices) {
    if (v.size() != dd) throw std::invalid_argument("CheckWholeSet: rate vertex of a wrong size");
  }
  // The functions that must be positive definite: P, and for each rate
  // vertex v, M_v = -(A'P + PA + 2 alpha P + sum_j v_j dP/drho_j).
  // Leaves cached: each is evaluated and bounded once per cell, however
  // many of the functions share it.
  const MatrixFunctionPtr a = Cached(Borrowed(A));
  const MatrixFunctionPtr p = Cached(basis.Function(P));
  std::vector<MatrixFunctionPtr> dp(d);
  for (std::size_t j = 0; j < d; ++j) {
    if (basis.depends[j]) dp[j] = Cached(basis.DerivativeFunction(P, j));
  }
  std::vector<MatrixFunctionPtr> functions{p};
  const MatrixFunctionPtr lyapunov =
      Cached(Sum(Sum(Product(Transposed(a), p), Product(p, a)), Scaled(2.0 * alpha, p)));
  for (const Eigen::VectorXd& v : rate_vertices) {
    MatrixFunctionPtr m = lyapunov;
    for (std::size_t j = 0; j < d; ++j) {
      const double vj = v(static_cast<Eigen::Index>(j));
      if (vj != 0.0 && basis.depends[j]) m = Sum(m, Scaled(vj, dp[j]));
    }
    functions.push_back(Scaled(-1.0, m));
  }
  const PositiveDefiniteCheck check = CheckPositiveDefinite(functions, lo, hi, axis_points, options);

  WholeSetCheck result;
  result.outcome = check.outcome;
  result.cells = check.cells;
  result.certified_cells = check.certified_cells;
  result.p_min = check.lower_bound[0];
  result.p_max = check.upper_norm[0];
  result.margin = check.outcome == WholeSetCheck::Outcome::kCertified
                      ? *std::min_element(check.lower_bound.begin() + 1, check.lower_bound.end())
                      : 0.0;
  for (std::size_t k = 0; k < check.violation_points.size(); ++k) {
    const int f = check.violation_functions[k];
    result.violation_points.push_back(check.violation_points[k]);
    result.violation_rates.push_back(f == 0 ? Eigen::VectorXd() : rate_vertices[static_cast<std::size_t>(f - 1)]);
    result.violation_values.push_back(check.violation_values[k]);
  }
  result.smallest_centre_value = check.smallest_centre_value;
  result.smallest_centre_point = check.smallest_centre_point;
  std::ostringstream summary;
  summary << check.summary;
  if (check.outcome == WholeSetCheck::Outcome::kCertified) {
    summary << ", margin >= " << FormatNumber(result.margin) << ", P >= " << FormatNumber(result.p_min) << " I";
  }
  result.summary = summary.str();
  return result;
}

}  // namespace lpv
