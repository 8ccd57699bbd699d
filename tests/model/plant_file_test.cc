// lpv-plant/1 files (lpv/model/plant_file.h): a pendulum with a scheduled
// length and a tabulated drag, its exact Jacobians against the closed form
// and against central differences, and the loader's errors naming fields.
#include "lpv/model/plant_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "lpv/core/error.h"

namespace lpv {
namespace {

// theta'' = (-m g L sin(theta) - c omega - drag(omega) omega + torque) / J,
// J = m L^2, drag |omega| tabulated (linear, V-shaped), y = -L cos(theta).
const char* kPendulum = R"json({
  "format": "lpv-plant/1",
  "name": "pendulum",
  "parameters": [{"name": "L", "unit": "m", "min": 0.5, "max": 1.5, "rate": 0.1, "grid": [0.5, 1, 1.5]}],
  "states": [{"name": "theta", "unit": "rad"}, {"name": "omega", "unit": "rad/s", "min": -20, "max": 20}],
  "inputs": [{"name": "torque", "unit": "N m", "min": -2, "max": 2}],
  "constants": {"g": 9.81, "m": 1.0, "c": 0.1},
  "tables": {"drag": {"arguments": ["omega"], "breakpoints": [[-10, 0, 10]], "values": [5, 0, 5]}},
  "definitions": [{"name": "J", "value": "m * L^2"}, {"name": "weight", "value": "m * g * L / J"}],
  "f": ["omega", "-weight * sin(theta) + (-c * omega - drag(omega) * omega + torque) / J"],
  "outputs": [{"name": "height", "unit": "m", "value": "-L * cos(theta)"}]
})json";

std::string ErrorOf(const std::string& text) {
  try {
    ParsePlantFile(text, "p.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// kPendulum with `from` replaced by `to` (once).
std::string With(const std::string& from, const std::string& to) {
  std::string s = kPendulum;
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

TEST(PlantFileTest, LoadsNamesUnitsLimitsAndTables) {
  const NonlinearPlant p = ParsePlantFile(kPendulum, "p.json");
  EXPECT_EQ(p.name, "pendulum");
  ASSERT_EQ(p.n_states(), 2u);
  EXPECT_EQ(p.states[1].unit, "rad/s");
  EXPECT_EQ(p.states[1].max, 20.0);
  EXPECT_EQ(p.inputs[0].min, -2.0);
  EXPECT_EQ(p.n_outputs(), 1u);
  ASSERT_EQ(p.tables.size(), 1u);
  EXPECT_EQ(p.tables[0]->name(), "drag");
  EXPECT_EQ(p.Variables(), (std::vector<std::string>{"theta", "omega", "torque", "L", "g", "m", "c"}));
}

TEST(PlantFileTest, JacobiansAreExactAgainstTheClosedForm) {
  const NonlinearPlant p = ParsePlantFile(kPendulum, "p.json");
  Eigen::VectorXd x(2), u(1), rho(1);
  x << 0.3, 2.5;
  u << 0.5;
  rho << 1.2;
  const PlantLinearisation l = p.Linearise(x, u, rho);
  const double L = 1.2, g = 9.81, c = 0.1, J = L * L;
  // drag(omega) = omega / 2 for omega in [0, 10]: drag * omega = omega^2 / 2.
  EXPECT_NEAR(l.f(1), -g / L * std::sin(0.3) + (-c * 2.5 - 0.5 * 2.5 * 2.5 + 0.5) / J, 1e-14);
  EXPECT_NEAR(l.A(0, 0), 0.0, 0.0);
  EXPECT_NEAR(l.A(0, 1), 1.0, 0.0);
  EXPECT_NEAR(l.A(1, 0), -g / L * std::cos(0.3), 1e-14);
  EXPECT_NEAR(l.A(1, 1), (-c - 2.5) / J, 1e-14);  // d(omega^2/2)/domega = omega
  EXPECT_NEAR(l.B(1, 0), 1.0 / J, 1e-15);
  EXPECT_NEAR(l.y(0), -L * std::cos(0.3), 1e-15);
  EXPECT_NEAR(l.C(0, 0), L * std::sin(0.3), 1e-15);
  EXPECT_EQ(l.C(0, 1), 0.0);
  EXPECT_EQ(l.D(0, 0), 0.0);
}

TEST(PlantFileTest, JacobiansAgreeWithCentralDifferences) {
  const NonlinearPlant p = ParsePlantFile(kPendulum, "p.json");
  const double h = 1e-6;
  for (double omega : {-7.3, -0.4, 3.1, 12.0}) {  // inside cells and past the last breakpoint
    Eigen::VectorXd z(3);
    z << -1.1, omega, -0.7;
    Eigen::VectorXd rho(1);
    rho << 0.8;
    const PlantLinearisation l = p.Linearise(z.head(2), z.tail(1), rho);
    for (int j = 0; j < 3; ++j) {
      Eigen::VectorXd up = z, down = z;
      up(j) += h;
      down(j) -= h;
      const PlantLinearisation lu = p.Linearise(up.head(2), up.tail(1), rho);
      const PlantLinearisation ld = p.Linearise(down.head(2), down.tail(1), rho);
      const Eigen::VectorXd df = (lu.f - ld.f) / (2 * h), dy = (lu.y - ld.y) / (2 * h);
      const Eigen::VectorXd exact_f = j < 2 ? Eigen::VectorXd(l.A.col(j)) : Eigen::VectorXd(l.B.col(0));
      const Eigen::VectorXd exact_y = j < 2 ? Eigen::VectorXd(l.C.col(j)) : Eigen::VectorXd(l.D.col(0));
      // Truncation O(h^2 f''') ~ 1e-11 and rounding ~ 1e-16 |f| / h ~ 1e-9.
      EXPECT_LT((df - exact_f).norm(), 1e-7 * (1 + exact_f.norm())) << "omega " << omega << ", column " << j;
      EXPECT_LT((dy - exact_y).norm(), 1e-7 * (1 + exact_y.norm()));
    }
  }
}

TEST(PlantFileTest, ErrorsNameTheFieldAndTheValue) {
  EXPECT_NE(ErrorOf(With("-weight * sin(theta)", "-weigth * sin(theta)")).find("f[1]: unknown name 'weigth'"),
            std::string::npos)
      << ErrorOf(With("-weight * sin(theta)", "-weigth * sin(theta)"));
  EXPECT_NE(ErrorOf(With("\"c\": 0.1", "\"omega\": 0.1")).find("constants.omega: name used twice"),
            std::string::npos);
  EXPECT_NE(ErrorOf(With("[[-10, 0, 10]]", "[[-10, 10, 0]]")).find("breakpoints must be strictly increasing"),
            std::string::npos);
  EXPECT_NE(ErrorOf(With("\"values\": [5, 0, 5]", "\"values\": [5, 0]")).find("values: must have 3 entries"),
            std::string::npos);
  EXPECT_NE(ErrorOf(With("drag(omega) * omega", "drag(omega, theta) * omega")).find("table drag takes 1 argument, not 2"),
            std::string::npos);
  EXPECT_NE(ErrorOf(With("\"f\": [\"omega\", ", "\"f\": [")).find("f: must have one expression per state (2)"),
            std::string::npos);
  EXPECT_NE(ErrorOf(With("\"value\": \"m * L^2\"", "\"value\": \"m * weight\"")).find("unknown name 'weight'"),
            std::string::npos);  // a definition may use only earlier ones
  EXPECT_NE(ErrorOf(With("\"breakpoints\"", "\"extrapolation\": \"cubic\", \"breakpoints\"")).find("tables.drag.extrapolation"),
            std::string::npos);
  EXPECT_NE(ErrorOf(With("\"min\": -2, \"max\": 2", "\"min\": 3, \"max\": 2")).find("inputs[0].max: must not be below min 3"),
            std::string::npos);
  EXPECT_NE(ErrorOf(With("\"name\": \"pendulum\"", "\"nmae\": \"pendulum\"")).find("nmae: unknown key"),
            std::string::npos);
  EXPECT_NE(ErrorOf(With("{\"name\": \"J\"", "{\"name\": \"sin\"")).find("name used twice"), std::string::npos);
}

TEST(PlantFileTest, NestedTableValuesMustMatchTheBreakpoints) {
  const std::string two_d = With("\"tables\": {", R"("tables": {"k": {"breakpoints": [[0, 1], [0, 1, 2]], "values": [[1, 2, 3], [4, 5]]}, )");
  EXPECT_NE(ErrorOf(two_d).find("tables.k.values[1]: must have 3 entries (the breakpoints of axis 1)"),
            std::string::npos)
      << ErrorOf(two_d);
  const std::string ok = With("\"tables\": {", R"("tables": {"k": {"breakpoints": [[0, 1], [0, 1, 2]], "values": [[1, 2, 3], [4, 5, 6]]}, )");
  const NonlinearPlant p = ParsePlantFile(ok, "p.json");
  const double at[2] = {1.0, 1.5};
  EXPECT_EQ(p.tables[0]->Evaluate(at), 5.5);
}

}  // namespace
}  // namespace lpv
