#include "lpv/falsify/nonlinear_problem_file.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

#include "lpv/analysis/expression_function.h"
#include "lpv/core/internal/file_format.h"
#include "lpv/core/internal/json_text.h"
#include "lpv/core/internal/json_values.h"
#include "lpv/core/error.h"
#include "lpv/core/input_file.h"
#include "lpv/model/problem_file.h"

namespace lpv {

namespace {

using Json = nlohmann::json;
constexpr const char* kFormat = "lpv-nonlinear/1";

// df/dx(0, rho) of expressions over (x, rho), with its derivatives in rho
// and interval bounds over cells (|F|_2 <= the Frobenius norm of the
// entries' magnitudes).
class JacobianAtOrigin final : public MatrixFunction {
 public:
  JacobianAtOrigin(const std::vector<Expression>& f, std::size_t states, std::size_t dims, std::size_t inputs,
                   std::vector<double> constants)
      : n_(states), d_(dims), m_(inputs), constants_(std::move(constants)) {
    for (std::size_t i = 0; i < n_; ++i) {
      for (std::size_t j = 0; j < n_; ++j) {
        const Expression e = f[i].Derivative(j);
        value_.push_back(e);
        for (std::size_t k = 0; k < d_; ++k) {
          const Expression ek = e.Derivative(n_ + k);
          slope_.push_back(ek);
          for (std::size_t l = 0; l < d_; ++l) curvature_.push_back(ek.Derivative(n_ + l));
        }
      }
    }
  }
  Eigen::Index rows() const override { return static_cast<Eigen::Index>(n_); }
  Eigen::Index cols() const override { return static_cast<Eigen::Index>(n_); }
  std::size_t dims() const override { return d_; }
  Eigen::MatrixXd Evaluate(const Eigen::VectorXd& rho) const override {
    return Entries(rho, [&](std::size_t e) -> const Expression& { return value_[e]; });
  }
  Eigen::MatrixXd Derivative(const Eigen::VectorXd& rho, std::size_t i) const override {
    if (i >= d_) throw std::invalid_argument("nonlinear problem linearisation: derivative index out of range");
    return Entries(rho, [&](std::size_t e) -> const Expression& { return slope_[e * d_ + i]; });
  }
  CellBound Bound(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) const override {
    CheckSize(lo);
    CheckSize(hi);
    std::vector<Interval> box(n_ + d_ + m_ + constants_.size(), Interval::Point(0.0));
    for (std::size_t c = 0; c < constants_.size(); ++c) box[n_ + d_ + m_ + c] = Interval::Point(constants_[c]);
    for (std::size_t k = 0; k < d_; ++k) {
      const auto kk = static_cast<Eigen::Index>(k);
      if (!(lo(kk) <= hi(kk))) throw std::invalid_argument("nonlinear problem linearisation: lo > hi");
      box[n_ + k] = Interval::Of(lo(kk), hi(kk));
    }
    CellBound b;
    b.value = Magnitudes(box, value_, 0, 1);
    b.slope.resize(d_);
    for (std::size_t k = 0; k < d_; ++k) b.slope[k] = Magnitudes(box, slope_, k, d_);
    b.curvature.resize(d_ * d_);
    for (std::size_t k = 0; k < d_ * d_; ++k) b.curvature[k] = Magnitudes(box, curvature_, k, d_ * d_);
    return b;
  }
  std::vector<std::vector<double>> Breakpoints() const override { return std::vector<std::vector<double>>(d_); }

 private:
  void CheckSize(const Eigen::VectorXd& rho) const {
    if (static_cast<std::size_t>(rho.size()) != d_) {
      throw std::invalid_argument("nonlinear problem linearisation: rho has " + std::to_string(rho.size()) +
                                  " entries, expected " + std::to_string(d_));
    }
  }
  template <class Pick>
  Eigen::MatrixXd Entries(const Eigen::VectorXd& rho, Pick pick) const {
    CheckSize(rho);
    std::vector<double> point(n_ + d_ + m_, 0.0);  // x = 0, u = 0, the constants
    point.insert(point.end(), constants_.begin(), constants_.end());
    for (std::size_t k = 0; k < d_; ++k) point[n_ + k] = rho(static_cast<Eigen::Index>(k));
    Eigen::MatrixXd m(static_cast<Eigen::Index>(n_), static_cast<Eigen::Index>(n_));
    for (std::size_t i = 0; i < n_; ++i) {
      for (std::size_t j = 0; j < n_; ++j) {
        m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = pick(i * n_ + j).Evaluate(point);
      }
    }
    return m;
  }
  // sqrt(sum over entries e of |enclosure of list[e * stride + offset]|^2).
  double Magnitudes(const std::vector<Interval>& box, const std::vector<Expression>& list, std::size_t offset,
                    std::size_t stride) const {
    double sum = 0.0;
    for (std::size_t e = 0; e < n_ * n_; ++e) {
      const Interval r = list[e * stride + offset].Enclose(box);
      if (!r.defined()) return kUndefinedBound;
      sum += r.Magnitude() * r.Magnitude();
    }
    const double b = std::sqrt(sum);
    return std::isfinite(b) ? std::min(b, kUndefinedBound) : kUndefinedBound;
  }

  std::size_t n_, d_, m_;
  std::vector<double> constants_;
  std::vector<Expression> value_;      // n x n
  std::vector<Expression> slope_;      // (n x n) x d
  std::vector<Expression> curvature_;  // (n x n) x d x d
};

Json Parse(const std::string& text, const std::string& source) {
  return internal::ParseOrderedJsonText(text, source);
}

}  // namespace

bool IsNonlinearProblemText(const std::string& json_text) {
  if (internal::JsonDepth(json_text) > internal::kMaxJsonDepth) return false;
  const Json doc = Json::parse(json_text, nullptr, false);
  return doc.is_object() && doc.contains("format") && doc["format"].is_string() &&
         doc["format"].get<std::string>() == kFormat;
}

NonlinearProblem ParseNonlinearProblem(const std::string& json_text, const std::string& source) {
  const Json doc = Parse(json_text, source);
  internal::CheckFileFormat(doc, source, kFormat);
  static const std::set<std::string> allowed{"format", "name", "parameters", "states", "inputs", "constants", "f",
                                             "reference"};
  for (auto it = doc.begin(); it != doc.end(); ++it) {
    if (allowed.count(it.key()) == 0) {
      ThrowInputError(source, it.key(),
                      "unknown key (allowed: format, name, parameters, states, inputs, constants, f, reference)");
    }
  }
  NonlinearProblem p;
  p.source = source;
  p.name = source;
  if (doc.contains("name")) p.name = internal::ReadString(doc["name"], source, "name");
  if (doc.contains("reference")) {
    if (!doc["reference"].is_object()) ThrowInputError(source, "reference", "must be a JSON object");
    p.reference = doc["reference"].dump();
  }
  // The parameters by the lpv-problem/1 rules (same messages and fields).
  if (doc.contains("parameters")) {
    const Json shell{{"format", "lpv-problem/1"}, {"parameters", doc["parameters"]}, {"A", Json::array({Json::array({0})})}};
    p.parameters = ParseProblem(shell.dump(), source).model.parameters();
  }
  if (p.parameters.empty()) {
    ThrowInputError(source, "parameters", "at least one scheduling parameter is required (a loop without one is LTI)");
  }
  if (p.parameters.size() > 16) {
    ThrowInputError(source, "parameters", "at most 16 parameters", std::to_string(p.parameters.size()));
  }
  for (const Parameter& q : p.parameters.parameters()) {
    if (!std::isfinite(q.min()) || !std::isfinite(q.max())) {
      ThrowInputError(source, "parameters", "parameter '" + q.name() + "' needs a finite range");
    }
  }
  if (!doc.contains("states") || !doc["states"].is_array() || doc["states"].empty()) {
    ThrowInputError(source, "states", "a non-empty array of state names is required");
  }
  std::set<std::string> names;
  for (const std::string& q : p.parameters.Names()) names.insert(q);
  // The names of `key` (states, inputs), each new among all names so far.
  const auto read_names = [&](const char* key, const char* clash, std::vector<std::string>* out) {
    for (std::size_t i = 0; i < doc[key].size(); ++i) {
      const std::string field = std::string(key) + "[" + std::to_string(i) + "]";
      const std::string s = internal::ReadString(doc[key][i], source, field);
      if (s.empty()) ThrowInputError(source, field, "empty name");
      if (!names.insert(s).second) ThrowInputError(source, field, clash, s);
      out->push_back(s);
    }
  };
  read_names("states", "duplicate name (of a state or a parameter)", &p.states);
  if (doc.contains("inputs")) {
    internal::RequireList(doc["inputs"], source, "inputs");
    read_names("inputs", "duplicate name (of a state, parameter or input)", &p.inputs);
  }
  if (doc.contains("constants")) {
    internal::RequireObject(doc["constants"], source, "constants");
    for (const auto& [name, value] : doc["constants"].items()) {
      const std::string field = "constants." + name;
      if (name.empty()) ThrowInputError(source, "constants", "empty name");
      const double v = internal::ReadNumber(value, source, field);
      if (!names.insert(name).second) ThrowInputError(source, field, "duplicate name (of a state, parameter or input)");
      p.constant_names.push_back(name);
      p.constant_values.push_back(v);
    }
  }
  if (p.states.size() + p.parameters.size() + p.inputs.size() + p.constant_names.size() > 256) {
    ThrowInputError(source, "states", "at most 256 states, parameters, inputs and constants together");
  }
  if (!doc.contains("f") || !doc["f"].is_array() || doc["f"].size() != p.states.size()) {
    ThrowInputError(source, "f", "an array of " + std::to_string(p.states.size()) + " expressions (one per state) is required");
  }
  std::vector<std::string> variables = p.states;
  for (const std::string& q : p.parameters.Names()) variables.push_back(q);
  for (const std::string& u : p.inputs) variables.push_back(u);
  for (const std::string& c : p.constant_names) variables.push_back(c);
  for (std::size_t i = 0; i < p.states.size(); ++i) {
    const std::string field = "f[" + std::to_string(i) + "]";
    p.f.push_back(Expression::Parse(internal::ReadString(doc["f"][i], source, field), variables, source, field));
  }
  // Deviation coordinates: f(0, rho, 0) = 0 on a grid of 5 points per axis
  // (3 beyond 4 parameters, 2 beyond 8).
  const std::size_t n = p.states.size(), d = p.parameters.size(), m = p.inputs.size();
  const std::size_t last = d <= 4 ? 4 : d <= 8 ? 2 : 1;
  std::vector<std::size_t> index(d, 0);
  while (true) {
    std::vector<double> point(n + d + m, 0.0);
    point.insert(point.end(), p.constant_values.begin(), p.constant_values.end());
    for (std::size_t k = 0; k < d; ++k) {
      const Parameter& q = p.parameters[k];
      point[n + k] = q.min() + (q.max() - q.min()) * static_cast<double>(index[k]) / static_cast<double>(last);
    }
    for (std::size_t i = 0; i < n; ++i) {
      const double v = p.f[i].Evaluate(point);
      if (!(std::abs(v) <= 1e-12)) {
        ThrowInputError(source, "f[" + std::to_string(i) + "]",
                        "must vanish at x = 0 (deviation coordinates), is " + FormatNumber(v) + " there");
      }
    }
    std::size_t k = 0;
    for (; k < d; ++k) {
      if (++index[k] <= last) break;
      index[k] = 0;
    }
    if (k == d) break;
  }
  p.linearisation = std::make_shared<JacobianAtOrigin>(p.f, n, d, m, p.constant_values);
  return p;
}

NonlinearProblem LoadNonlinearProblemFile(const std::string& path) {
  return ParseNonlinearProblem(ReadInputFile(path, "nonlinear problem file"), path);
}

NonlinearLoop NonlinearProblem::Loop() const {
  if (!inputs.empty()) {
    ThrowInputError(source, "inputs",
                    "an open-loop plant (it has inputs): falsification needs a closed loop x' = f(x, rho); run "
                    "the plant in a verification campaign with a gain table (lpv campaign)");
  }
  NonlinearLoop loop;
  loop.states = states.size();
  loop.linearisation = linearisation;
  const std::vector<Expression> fs = f;
  const std::size_t n = states.size();
  const std::vector<double> constants = constant_values;
  loop.rhs = [fs, n, constants](const Eigen::VectorXd& rho, const double* x, double* xdot) {
    std::vector<double> point(n + static_cast<std::size_t>(rho.size()));
    for (std::size_t i = 0; i < n; ++i) point[i] = x[i];
    for (Eigen::Index k = 0; k < rho.size(); ++k) point[n + static_cast<std::size_t>(k)] = rho(k);
    point.insert(point.end(), constants.begin(), constants.end());
    for (std::size_t i = 0; i < n; ++i) xdot[i] = fs[i].Evaluate(point);
  };
  return loop;
}

}  // namespace lpv
