// Tests of lpv/analysis/problem_scaling.h: the balancing is by powers of two
// (so the scaled problem is exact), balances the cases it exists for, leaves
// well-scaled data alone, and is homogeneous in A.
#include "lpv/analysis/problem_scaling.h"

#include <gtest/gtest.h>

#include <cmath>

namespace lpv {
namespace {

bool IsPowerOfTwo(double v) {
  int e = 0;
  return v > 0.0 && std::frexp(v, &e) == 0.5;
}

Eigen::MatrixXd M2(double a, double b, double c, double d) { return (Eigen::MatrixXd(2, 2) << a, b, c, d).finished(); }

TEST(ProblemScalingTest, JordanBlockIsBalancedExactly) {
  const Eigen::MatrixXd A = M2(-1.0, 1e4, 0.0, -1.0);
  const ProblemScaling s = ComputeProblemScaling({A});
  ASSERT_EQ(s.state_scale.size(), 2);
  EXPECT_TRUE(IsPowerOfTwo(s.time_scale));
  EXPECT_TRUE(IsPowerOfTwo(s.state_scale(0)));
  EXPECT_TRUE(IsPowerOfTwo(s.state_scale(1)));
  const Eigen::MatrixXd An = s.ScaleState(A);
  // The coupling is brought to the size of the diagonal (the walk stops once
  // a step gains less than 5 %), not to zero.
  EXPECT_LT(std::abs(An(0, 1)) * s.time_scale, 1.0);
  EXPECT_GT(std::abs(An(0, 1)) * s.time_scale, 0.1);
  // Exactness: D^-1 A D / sigma and back reproduce A bit for bit.
  const Eigen::VectorXd d = s.state_scale;
  const Eigen::MatrixXd back = s.time_scale * (d.asDiagonal() * An * d.cwiseInverse().asDiagonal());
  EXPECT_EQ(back, A);
  // The Lyapunov matrices map exactly too.
  const Eigen::MatrixXd P = M2(3.0, 0.1, 0.1, 7e7);
  EXPECT_EQ(s.ToOriginalLyapunov(s.ToScaledLyapunov(P)), P);
}

// Issue 24 item 10: a nilpotent A (no diagonal, a one-way coupling) walked
// the balancing to its bound 2^32 per state, making the coupling 2^-64 of
// itself, sigma 2^-64 and the scaled rate bounds 2^64 times larger (an
// affine P then had rounding allowances of 1e7 and no verdict). The floor
// keeps the coupling within ~1e-4 of its size (the two states walk apart
// until it nears the floor, 1e-6 in squares).
TEST(ProblemScalingTest, NilpotentCouplingIsNotScaledAway) {
  const ProblemScaling s = ComputeProblemScaling({M2(0.0, 1.0, 0.0, 0.0)});
  EXPECT_GE(s.time_scale, 1.0 / 16384.0);  // measured 2^-12 (was 2^-64)
  EXPECT_LE(s.time_scale, 1.0);
  // An integrator chain with one damped state: the same.
  Eigen::MatrixXd chain = Eigen::MatrixXd::Zero(3, 3);
  chain(0, 1) = 1.0;
  chain(1, 2) = 1.0;
  chain(2, 2) = -1.0;
  EXPECT_GE(ComputeProblemScaling({chain}).time_scale, 1.0 / 16384.0);
}

TEST(ProblemScalingTest, WellScaledDataKeepsItsStates) {
  // The missile's pitch axis: off-diagonals 1 and 10 (a factor 4.5 from
  // balancing, below 16): the states keep their units.
  const ProblemScaling s = ComputeProblemScaling({M2(-0.5, 1.0, 10.0, -0.5), M2(-4.0, 1.0, 12.0, -0.9)});
  EXPECT_EQ(s.state_scale, Eigen::VectorXd::Ones(2));
  EXPECT_TRUE(IsPowerOfTwo(s.time_scale));
}

TEST(ProblemScalingTest, SimilarityInMismatchedUnitsIsUndone) {
  // A feasible polytope after x -> diag(1e-4, 1e4) x: the balancing brings
  // the off-diagonal entries back to the size of the diagonal.
  const std::vector<Eigen::MatrixXd> v{M2(-1.0, 20000.0, 1e-4, -3.0), M2(-0.8, 15000.0, 1.3e-4, -2.7)};
  const ProblemScaling s = ComputeProblemScaling(v);
  for (const Eigen::MatrixXd& a : v) {
    const Eigen::MatrixXd an = s.ScaleState(a) * s.time_scale;
    EXPECT_LT(std::abs(an(0, 1)), 100.0);
    EXPECT_GT(std::abs(an(1, 0)), 1e-2);
  }
}

TEST(ProblemScalingTest, HomogeneousInA) {
  // A -> cA: the same balancing, the time scale and reference rate times c
  // (c a power of two: exactly; otherwise the reference rate to rounding).
  const std::vector<Eigen::MatrixXd> v{M2(-1e-9, 2e-11, 4e-11, -5e-10), M2(-1.2e-9, 1e-10, 2.5e-10, -5.7e-10)};
  const ProblemScaling s = ComputeProblemScaling(v);
  for (double c : {1e-280, 1e-12, 3.0, 1e9, 1e290}) {
    std::vector<Eigen::MatrixXd> w;
    for (const Eigen::MatrixXd& a : v) w.push_back(c * a);
    const ProblemScaling t = ComputeProblemScaling(w);
    EXPECT_EQ(t.state_scale, s.state_scale) << c;
    EXPECT_NEAR(t.reference_rate / c / s.reference_rate, 1.0, 1e-13) << c;
    const double ratio = t.time_scale / c / s.time_scale;
    EXPECT_GE(ratio, 0.5) << c;
    EXPECT_LE(ratio, 2.0) << c;
    // The scaled samples are within a factor 2 of each other.
    EXPECT_LE((t.ScaleState(w[0]) - s.ScaleState(v[0]) / ratio).norm(), 1e-13 * s.ScaleState(v[0]).norm());
  }
}

TEST(ProblemScalingTest, ZeroAndScalarFamilies) {
  const ProblemScaling zero = ComputeProblemScaling({Eigen::MatrixXd::Zero(3, 3)});
  EXPECT_EQ(zero.time_scale, 1.0);
  EXPECT_EQ(zero.reference_rate, 0.0);
  const ProblemScaling tiny = ComputeProblemScaling({Eigen::MatrixXd::Constant(1, 1, -1e-300)});
  EXPECT_TRUE(IsPowerOfTwo(tiny.time_scale));
  const double an = tiny.ScaleState(Eigen::MatrixXd::Constant(1, 1, -1e-300))(0, 0);
  EXPECT_LE(an, -0.5);
  EXPECT_GE(an, -2.0);
}

TEST(ProblemScalingTest, NoEntryLeavesTheNormalRange) {
  // Entries from 1e-300 to 1e300: no scaling may underflow or overflow; the
  // balancing is dropped when it would.
  const Eigen::MatrixXd A = M2(-1e300, 1e-300, 1e-300, -1.0);
  const ProblemScaling s = ComputeProblemScaling({A});
  const Eigen::MatrixXd an = s.ScaleState(A);
  for (Eigen::Index k = 0; k < an.size(); ++k) {
    EXPECT_TRUE(an(k) == 0.0 || std::isnormal(an(k))) << an(k);
  }
}

TEST(ProblemScalingTest, RowsColumnsAndRates) {
  const ParameterMatrix m = ParameterMatrix::Polytopic({M2(1, 2, 3, 4), M2(5, 6, 7, 8)});
  const Eigen::VectorXd l = (Eigen::VectorXd(2) << 0.5, 2.0).finished();
  const Eigen::VectorXd r = (Eigen::VectorXd(2) << 4.0, 0.25).finished();
  const ParameterMatrix scaled = ScaleRowsAndColumns(m, l, r);
  EXPECT_EQ(scaled.matrices()[1], M2(10.0, 0.75, 56.0, 4.0));
  EXPECT_THROW(ScaleRowsAndColumns(m, r, Eigen::VectorXd::Ones(3)), std::invalid_argument);

  const ParameterSet p({Parameter("a", "", 0.0, 1.0, std::nullopt, RateBound::Symmetric(3.0)),
                        Parameter("b", "", 0.0, 1.0, std::nullopt, RateBound::Interval(-1.0, 2.0)),
                        Parameter("c", "", 0.0, 1.0, std::nullopt, RateBound::Unbounded()),
                        Parameter("d", "", 0.0, 1.0, std::nullopt, RateBound::Zero())});
  const ParameterSet q = ScaleRates(p, 4.0);
  EXPECT_EQ(q[0].rate(), RateBound::Symmetric(0.75));
  EXPECT_EQ(q[1].rate(), RateBound::Interval(-0.25, 0.5));
  EXPECT_FALSE(q[2].rate().bounded());
  EXPECT_EQ(q[3].rate(), RateBound::Zero());
  EXPECT_THROW(ScaleRates(p, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace lpv
