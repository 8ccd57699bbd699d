#include "examples/lesson/lesson_lpv.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "lpv/analysis/closed_loop.h"
#include "lpv/core/error.h"
#include "examples/lesson/lesson_axis.h"

namespace lpv::lesson {

namespace {

constexpr double kPole = -1.25;  // 1 + 0.8 rho = 0

class LessonInputFunction final : public MatrixFunction {
 public:
  Eigen::Index rows() const override { return 2; }
  Eigen::Index cols() const override { return 1; }
  std::size_t dims() const override { return 1; }
  Eigen::MatrixXd Evaluate(const Eigen::VectorXd& rho) const override {
    Check(rho);
    Eigen::MatrixXd b = Eigen::MatrixXd::Zero(2, 1);
    b(1, 0) = LessonPlantCoefficients(rho(0)).g;
    return b;
  }
  Eigen::MatrixXd Derivative(const Eigen::VectorXd& rho, std::size_t i) const override {
    Check(rho);
    if (i != 0) throw std::invalid_argument("lesson input matrix: one parameter");
    const double g = LessonPlantCoefficients(rho(0)).g;
    Eigen::MatrixXd d = Eigen::MatrixXd::Zero(2, 1);
    d(1, 0) = -0.8 * g * g;
    return d;
  }
  CellBound Bound(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) const override {
    Check(lo);
    Check(hi);
    if (!(lo(0) <= hi(0))) throw std::invalid_argument("lesson input matrix: lo > hi");
    const double g = LessonPlantCoefficients(lo(0)).g;  // g decreasing: largest at lo
    // |g'| = 0.8 g^2, g'' = 1.28 g^3: also largest at lo.
    return {g, {0.8 * g * g}, {1.28 * g * g * g}};
  }
  std::vector<std::vector<double>> Breakpoints() const override { return {{}}; }

 private:
  static void Check(const Eigen::VectorXd& rho) {
    if (rho.size() != 1) throw std::invalid_argument("lesson input matrix: rho must have one entry");
    if (!(rho(0) > kPole)) {
      throw std::invalid_argument("lesson input matrix: g(rho) = 1 / (1 + 0.8 rho) has a pole at rho = -1.25");
    }
  }
};

}  // namespace

MatrixFunctionPtr LessonStateMatrix() {
  Eigen::MatrixXd a0(2, 2), a1(2, 2);
  a0 << 0, 1, -1.4, -0.8;  // -b(0), -a(0)
  a1 << 0, 0, 0.5, -0.7;   // -db/drho, -da/drho
  return MakePolynomialFunction({{{0}, a0}, {{1}, a1}}, Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1));
}

MatrixFunctionPtr LessonInputMatrix() { return std::make_shared<LessonInputFunction>(); }

ParameterSet LessonParameters(double rate, const std::vector<double>& nodes) {
  if (!(rate >= 0.0) || !std::isfinite(rate)) {
    ThrowInputError("lesson", "rate", "must be finite and >= 0 [1/s]", FormatNumber(rate));
  }
  return ParameterSet({Parameter("rho", "1", kEnvelopeMin, kEnvelopeMax, std::nullopt,
                                 rate == 0.0 ? RateBound::Zero() : RateBound::Symmetric(rate), nodes,
                                 "lesson", "rho")});
}

MatrixFunctionPtr LessonClosedLoop(const GainTable& table) {
  return ClosedLoopFunction(LessonStateMatrix(), LessonInputMatrix(), GainFunction(table));
}

}  // namespace lpv::lesson
