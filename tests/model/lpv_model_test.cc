// Tests of LpvModel: size consistency between A, B, C, D, Bu, one scheduling
// description for all matrices, and signal names.
#include "tests/support/input_error_of.h"
#include "lpv/model/lpv_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "lpv/core/error.h"

namespace lpv {
namespace {

using ::testing::HasSubstr;

std::string ErrorOf(const std::function<void()>& f) { return testing_support::InputErrorOf(f); }

ParameterMatrix Zeros(Eigen::Index rows, Eigen::Index cols) {
  return ParameterMatrix::Constant(Eigen::MatrixXd::Zero(rows, cols));
}

LpvModelData TwoStateData() {
  LpvModelData data;
  data.name = "m";
  data.parameters = ParameterSet({Parameter("rho", "", 0.0, 1.0)});
  data.a = ParameterMatrix::Polynomial(
      1, {{{0}, -Eigen::MatrixXd::Identity(2, 2)}, {{1}, Eigen::MatrixXd::Ones(2, 2)}});
  data.b = Zeros(2, 1);
  data.c = Zeros(3, 2);
  data.d = Zeros(3, 1);
  data.bu = Zeros(2, 4);
  return data;
}

TEST(LpvModelTest, SizesAndAnonymousSignals) {
  const LpvModel m(TwoStateData(), "model.json");
  EXPECT_EQ(m.n_states(), 2u);
  EXPECT_EQ(m.n_disturbances(), 1u);
  EXPECT_EQ(m.n_outputs(), 3u);
  EXPECT_EQ(m.n_inputs(), 4u);
  EXPECT_EQ(m.scheduling(), LpvModel::Scheduling::kParameters);
  EXPECT_EQ(m.states()[1], (Signal{"x1", ""}));
  EXPECT_EQ(m.disturbances()[0].name, "w0");
  EXPECT_EQ(m.inputs()[3].name, "u3");
  EXPECT_EQ(m.outputs()[2].name, "z2");
}

TEST(LpvModelTest, ControlFeedthroughDuIsKept) {
  LpvModelData data = TwoStateData();
  data.du = ParameterMatrix::Constant(Eigen::MatrixXd::Ones(3, 4));
  const LpvModel m(data, "model.json");
  ASSERT_TRUE(m.has_du());
  EXPECT_EQ(m.du().rows(), 3);
  EXPECT_EQ(m.du().cols(), 4);
  EXPECT_FALSE(LpvModel(TwoStateData()).has_du());
  EXPECT_THROW(LpvModel(TwoStateData()).du(), std::logic_error);
}

TEST(LpvModelTest, OptionalMatricesMayBeAbsent) {
  LpvModelData data;
  data.a = Zeros(3, 3);
  const LpvModel m(data);
  EXPECT_FALSE(m.has_b());
  EXPECT_EQ(m.n_disturbances(), 0u);
  EXPECT_EQ(m.n_inputs(), 0u);
  EXPECT_TRUE(m.inputs().empty());
  EXPECT_THROW(m.b(), std::logic_error);
}

TEST(LpvModelTest, SizeErrorsNameFieldAndSizes) {
  struct Case {
    const char* label;
    std::function<void(LpvModelData*)> edit;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {"A not square", [](LpvModelData* d) { d->a = Zeros(2, 3); },
       "model.json: A: A must be square (got 2x3)"},
      {"A empty", [](LpvModelData* d) { d->a = ParameterMatrix(); },
       "model.json: A: A is empty (got 0x0)"},
      {"B rows", [](LpvModelData* d) { d->b = Zeros(3, 1); }, "model.json: B: B must have 2 rows"},
      {"C columns", [](LpvModelData* d) { d->c = Zeros(3, 1); },
       "model.json: C: C must have 2 columns"},
      {"D size", [](LpvModelData* d) { d->d = Zeros(3, 2); },
       "model.json: D: D must be 3x1 (rows of C x columns of B) (got 3x2)"},
      {"D without C", [](LpvModelData* d) { d->c.reset(); }, "model.json: D: D is given without C"},
      {"Bu rows", [](LpvModelData* d) { d->bu = Zeros(1, 4); },
       "model.json: Bu: Bu must have 2 rows"},
      {"Du size", [](LpvModelData* d) { d->du = Zeros(3, 1); },
       "model.json: Du: Du must be 3x4 (rows of C x columns of Bu) (got 3x1)"},
      {"Du without Bu",
       [](LpvModelData* d) {
         d->du = Zeros(3, 4);
         d->bu.reset();
       },
       "model.json: Du: Du is given without Bu"},
      {"Du without C",
       [](LpvModelData* d) {
         d->du = Zeros(3, 4);
         d->c.reset();
         d->d.reset();
       },
       "model.json: Du: Du is given without C"},
      {"states length",
       [](LpvModelData* d) {
         d->states = SignalList(std::vector<Signal>{{"p", "m"}});
       },
       "model.json: states: expected 2 entries (the number of states, from A) (got 1 entries)"},
      {"inputs length",
       [](LpvModelData* d) {
         d->inputs = SignalList(std::vector<Signal>{{"u", ""}});
       },
       "model.json: inputs: expected 4 entries"},
      {"polynomial over other parameter count",
       [](LpvModelData* d) {
         d->b = ParameterMatrix::Polynomial(2, {{{1, 0}, Eigen::MatrixXd::Ones(2, 1)}});
       },
       "model.json: B: polynomial over 2 parameters, the model has 1"},
      {"gridded over another grid",
       [](LpvModelData* d) {
         d->b = ParameterMatrix::Gridded(RectilinearGrid({{"rho", "", {0.0, 0.5, 1.0}}}),
                                         {Eigen::MatrixXd::Ones(2, 1), Eigen::MatrixXd::Ones(2, 1),
                                          Eigen::MatrixXd::Ones(2, 1)});
       },
       "model.json: B.grid: grid differs from the parameters' grid (2 points) (got 3 points)"},
      {"polytope mixed with polynomial",
       [](LpvModelData* d) {
         d->b =
             ParameterMatrix::Polytopic({Eigen::MatrixXd::Ones(2, 1), Eigen::MatrixXd::Ones(2, 1)});
       },
       "model.json: A: a polynomial matrix cannot be combined with the polytopic B"},
      {"simplex_rate without polytope",
       [](LpvModelData* d) { d->simplex_rate = RateBound::Symmetric(1.0); },
       "model.json: simplex_rate: simplex_rate is only for polytopic models"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.label);
    LpvModelData data = TwoStateData();
    c.edit(&data);
    EXPECT_THAT(ErrorOf([&] { LpvModel(data, "model.json"); }), HasSubstr(c.expected));
  }
}

TEST(LpvModelTest, PolytopeVertexCountsMustAgree) {
  LpvModelData data;
  data.a = ParameterMatrix::Polytopic(
      {-Eigen::MatrixXd::Identity(2, 2), -2 * Eigen::MatrixXd::Identity(2, 2)});
  data.bu = ParameterMatrix::Polytopic({Eigen::MatrixXd::Ones(2, 1), Eigen::MatrixXd::Ones(2, 1)});
  data.simplex_rate = RateBound::Symmetric(0.3);
  const LpvModel ok(data);
  EXPECT_EQ(ok.scheduling(), LpvModel::Scheduling::kSimplex);
  EXPECT_EQ(ok.n_vertices(), 2u);
  EXPECT_EQ(ok.simplex_rate().upper(), 0.3);

  data.bu = ParameterMatrix::Polytopic(
      {Eigen::MatrixXd::Ones(2, 1), Eigen::MatrixXd::Ones(2, 1), Eigen::MatrixXd::Zero(2, 1)});
  EXPECT_THAT(
      ErrorOf([&] { LpvModel(data, "p.json"); }),
      HasSubstr("p.json: Bu.vertices: vertex count differs from A (2 vertices) (got 3 vertices)"));

  data.bu.reset();
  data.parameters = ParameterSet({Parameter("rho", "", 0.0, 1.0)});
  EXPECT_THAT(ErrorOf([&] { LpvModel(data, "p.json"); }),
              HasSubstr("p.json: parameters: a polytopic model has no parameters"));
}

}  // namespace
}  // namespace lpv
