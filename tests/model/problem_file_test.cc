// Tests of the lpv-problem/1 loader: every malformed-file rule of docs/formats.md
// (and of problem_file.h) is rejected with a message naming the field path
// and the value; well-formed files load with the documented defaults.
#include "lpv/model/problem_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "lpv/core/error.h"

namespace lpv {
namespace {

using ::testing::HasSubstr;

constexpr const char* kSource = "test.json";

// The docs/formats.md example (compacted).
const std::string kSpring = R"({
  "format": "lpv-problem/1",
  "name": "spring",
  "parameters": [
    {"name": "rho", "min": 0.0, "max": 1.0, "nominal": 0.0, "rate": 0.5, "grid": [0.0, 0.5, 1.0]}
  ],
  "A": {"affine": {"1": [[0, 1], [-2, -0.5]], "rho": [[0, 0], [-1, 0]]}},
  "B": [[1], [0]],
  "C": [[0, 1]],
  "D": [[0]]
})";

// Two parameters, polynomial A with a cross term.
const std::string kTwoParameters = R"({
  "format": "lpv-problem/1",
  "parameters": [
    {"name": "th1", "min": -1, "max": 1},
    {"name": "th3", "min": 0, "max": 2, "grid": [0, 1, 2]}
  ],
  "A": {"affine": {"1": [[-1, 0], [0, -2]], "th1*th3": [[0, 1], [0, 0]]}}
})";

// A polytope with two vertices.
const std::string kPolytope = R"({
  "format": "lpv-problem/1",
  "A": {"vertices": [[[-1, 0], [0, -2]], [[-3, 1], [0, -1]]]},
  "B": {"vertices": [[[1], [0]], [[0], [1]]]},
  "simplex_rate": 0.5
})";

// A gridded model over a 2 x 3 grid.
const std::string kGridded = R"({
  "format": "lpv-problem/1",
  "parameters": [
    {"name": "v", "min": 0, "max": 1},
    {"name": "h", "min": 0, "max": 2, "grid": [0, 1, 2]}
  ],
  "A": {"grid": [[[-1]], [[-2]], [[-3]], [[-4]], [[-5]], [[-6]]]}
})";

// Returns `base` with the first occurrence of `find` replaced; records a test
// failure when `find` does not occur (so a stale case cannot pass silently).
std::string Variant(const std::string& base, const std::string& find, const std::string& replace) {
  const std::size_t at = base.find(find);
  if (at == std::string::npos) {
    ADD_FAILURE() << "case text not found in base document: " << find;
    return base;
  }
  std::string text = base;
  text.replace(at, find.size(), replace);
  return text;
}

std::string ErrorOf(const std::string& text) {
  try {
    ParseProblem(text, kSource);
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no error>";
}

struct MalformedCase {
  const char* label;
  std::string text;
  std::string field;  // expected field path ("" for the top level)
  std::string value;  // expected "(got VALUE" text ("" when the message has no value)
};

std::vector<MalformedCase> MalformedCases() {
  const std::string& s = kSpring;
  return {
      // --- Document and format.
      {"top level not an object", "[1, 2]", "", "[1,2]"},
      {"missing format", Variant(s, R"("format": "lpv-problem/1",)", ""), "format", ""},
      {"wrong format", Variant(s, "lpv-problem/1", "lpv-problem/2"), "format", "\"lpv-problem/2\""},
      {"format not a string", Variant(s, R"("lpv-problem/1")", "1"), "format", "1"},
      {"unknown top-level key", Variant(s, R"("D": [[0]])", R"("D": [[0]], "Bx": [[1]])"), "Bx",
       "\"Bx\""},
      {"misspelt parameters key", Variant(s, R"("parameters":)", R"("parameter":)"), "parameter",
       "\"parameter\""},
      {"name not a string", Variant(s, R"("spring")", "5"), "name", "5"},
      {"duplicate JSON key", Variant(s, R"("D": [[0]])", R"("D": [[0]], "D": [[1]])"), "D",
       "\"D\""},
      // --- Parameters.
      {"parameters not a list",
       R"({"format": "lpv-problem/1", "parameters": {"name": "rho"}, "A": [[-1]]})", "parameters",
       R"({"name":"rho"})"},
      {"parameter missing name", Variant(s, R"("name": "rho", )", ""), "parameters[0].name", ""},
      {"parameter missing min", Variant(s, R"("min": 0.0, )", ""), "parameters[0].min", ""},
      {"parameter missing max", Variant(s, R"("max": 1.0, )", ""), "parameters[0].max", ""},
      {"parameter name not a string", Variant(s, R"("name": "rho")", R"("name": 3)"),
       "parameters[0].name", "3"},
      {"parameter name with '*'", Variant(s, R"("name": "rho")", R"("name": "r*o")"),
       "parameters[0].name", "'r*o'"},
      {"unknown parameter key", Variant(s, R"("rate": 0.5,)", R"("rate": 0.5, "step": 2,)"),
       "parameters[0].step", "\"step\""},
      {"min equal to max", Variant(s, R"("max": 1.0)", R"("max": 0.0)"), "parameters[0].max",
       "min 0, max 0"},
      {"min greater than max", Variant(s, R"("min": 0.0, "max": 1.0)", R"("min": 2, "max": 1)"),
       "parameters[0].max", "min 2, max 1"},
      {"min NaN string", Variant(s, R"("min": 0.0)", R"("min": "NaN")"), "parameters[0].min",
       "\"NaN\""},
      {"max infinite string", Variant(s, R"("max": 1.0)", R"("max": "inf")"), "parameters[0].max",
       "\"inf\""},
      {"min not a number", Variant(s, R"("min": 0.0)", R"("min": "zero")"), "parameters[0].min",
       "\"zero\""},
      {"nominal above range", Variant(s, R"("nominal": 0.0)", R"("nominal": 2)"),
       "parameters[0].nominal", "2"},
      {"nominal below range", Variant(s, R"("nominal": 0.0)", R"("nominal": -0.25)"),
       "parameters[0].nominal", "-0.25"},
      {"negative rate", Variant(s, R"("rate": 0.5)", R"("rate": -0.5)"), "parameters[0].rate",
       "-0.5"},
      {"rate interval lo > hi", Variant(s, R"("rate": 0.5)", R"("rate": [1, -1])"),
       "parameters[0].rate", "[1,-1]"},
      {"rate interval excluding 0", Variant(s, R"("rate": 0.5)", R"("rate": [1, 2])"),
       "parameters[0].rate", "[1,2]"},
      {"rate interval of one number", Variant(s, R"("rate": 0.5)", R"("rate": [1])"),
       "parameters[0].rate", "[1]"},
      {"rate interval NaN entry", Variant(s, R"("rate": 0.5)", R"("rate": [-1, "nan"])"),
       "parameters[0].rate[1]", "\"nan\""},
      {"rate unknown word", Variant(s, R"("rate": 0.5)", R"("rate": "fast")"), "parameters[0].rate",
       "\"fast\""},
      {"rate infinite string", Variant(s, R"("rate": 0.5)", R"("rate": "inf")"),
       "parameters[0].rate", "\"inf\""},
      {"rate wrong type", Variant(s, R"("rate": 0.5)", R"("rate": true)"), "parameters[0].rate",
       "true"},
      {"grid not increasing (repeat)", Variant(s, "[0.0, 0.5, 1.0]", "[0.0, 0.5, 0.5]"),
       "parameters[0].grid[2]", "0.5 then 0.5"},
      {"grid decreasing", Variant(s, "[0.0, 0.5, 1.0]", "[0.0, 1.0, 0.5]"), "parameters[0].grid[2]",
       "1 then 0.5"},
      {"grid above range", Variant(s, "[0.0, 0.5, 1.0]", "[0.0, 0.5, 1.5]"),
       "parameters[0].grid[2]", "1.5"},
      {"grid below range", Variant(s, "[0.0, 0.5, 1.0]", "[-0.1, 0.5, 1.0]"),
       "parameters[0].grid[0]", "-0.1"},
      {"grid NaN string", Variant(s, "[0.0, 0.5, 1.0]", R"([0.0, "NaN", 1.0])"),
       "parameters[0].grid[1]", "\"NaN\""},
      {"grid empty", Variant(s, "[0.0, 0.5, 1.0]", "[]"), "parameters[0].grid", "[]"},
      {"grid not a list", Variant(s, "[0.0, 0.5, 1.0]", "0.5"), "parameters[0].grid", "0.5"},
      {"duplicate parameter name",
       Variant(s, R"("grid": [0.0, 0.5, 1.0]})",
               R"("grid": [0.0, 0.5, 1.0]}, {"name": "rho", "min": 0, "max": 1})"),
       "parameters[1].name", "\"rho\""},
      // --- Matrix syntax.
      {"A missing",
       Variant(s, R"("A": {"affine": {"1": [[0, 1], [-2, -0.5]], "rho": [[0, 0], [-1, 0]]}},)", ""),
       "A", ""},
      {"matrix not rectangular", Variant(s, R"("B": [[1], [0]])", R"("B": [[1], [0, 2]])"), "B[1]",
       "[0,2]"},
      {"matrix empty", Variant(s, R"("C": [[0, 1]])", R"("C": [])"), "C", "[]"},
      {"matrix with an empty row", Variant(s, R"("C": [[0, 1]])", R"("C": [[]])"), "C[0]", "[]"},
      {"matrix row not a list", Variant(s, R"("B": [[1], [0]])", R"("B": [1, 0])"), "B[0]", "1"},
      {"matrix wrong type", Variant(s, R"("D": [[0]])", R"("D": 0)"), "D", "0"},
      {"NaN string entry", Variant(s, R"("B": [[1], [0]])", R"("B": [[1], ["NaN"]])"), "B[1][0]",
       "\"NaN\""},
      {"nan string entry", Variant(s, R"("C": [[0, 1]])", R"("C": [[0, "nan"]])"), "C[0][1]",
       "\"nan\""},
      {"inf string entry", Variant(s, R"("D": [[0]])", R"("D": [["inf"]])"), "D[0][0]", "\"inf\""},
      {"-Infinity string entry", Variant(s, R"("D": [[0]])", R"("D": [["-Infinity"]])"), "D[0][0]",
       "\"-Infinity\""},
      {"overflowing number",
       Variant(s, R"("rho": [[0, 0], [-1, 0]])", R"("rho": [[0, 0], [-1e999, 0]])"),
       "A.affine.rho[1][0]", "-1e999"},
      {"boolean entry", Variant(s, R"("D": [[0]])", R"("D": [[true]])"), "D[0][0]", "true"},
      {"null entry", Variant(s, R"("D": [[0]])", R"("D": [[null]])"), "D[0][0]", "null"},
      {"string entry", Variant(s, R"("D": [[0]])", R"("D": [["zero"]])"), "D[0][0]", "\"zero\""},
      {"unknown matrix form", Variant(s, R"({"affine":)", R"({"poly":)"), "A.poly", "\"poly\""},
      {"two matrix forms",
       Variant(s, R"("D": [[0]])", R"("D": {"affine": {"1": [[0]]}, "grid": []})"), "D",
       "{affine, grid}"},
      // --- Affine / polynomial.
      {"unknown parameter in monomial",
       Variant(s, R"("rho": [[0, 0], [-1, 0]])", R"("rho*th9": [[0, 0], [-1, 0]])"),
       "A.affine.rho*th9", "\"rho*th9\""},
      {"monomial with empty factor",
       Variant(s, R"("rho": [[0, 0], [-1, 0]])", R"("rho**rho": [[0, 0], [-1, 0]])"),
       "A.affine.rho**rho", "\"rho**rho\""},
      {"duplicate monomial",
       Variant(kTwoParameters, R"("th1*th3": [[0, 1], [0, 0]])",
               R"("th1*th3": [[0, 1], [0, 0]], "th3*th1": [[1, 0], [0, 0]])"),
       "A.affine.th3*th1", "\"th3*th1\""},
      {"affine term wrong size",
       Variant(s, R"("rho": [[0, 0], [-1, 0]])", R"("rho": [[0, 0, 1], [-1, 0, 1]])"),
       "A.affine.rho", "2x3"},
      {"affine empty",
       Variant(s, R"({"affine": {"1": [[0, 1], [-2, -0.5]], "rho": [[0, 0], [-1, 0]]}})",
               R"({"affine": {}})"),
       "A.affine", "{}"},
      {"affine NaN coefficient",
       Variant(s, R"("rho": [[0, 0], [-1, 0]])", R"("rho": [[0, 0], ["NaN", 0]])"),
       "A.affine.rho[1][0]", "\"NaN\""},
      {"affine without parameters",
       Variant(s, R"("parameters": [
    {"name": "rho", "min": 0.0, "max": 1.0, "nominal": 0.0, "rate": 0.5, "grid": [0.0, 0.5, 1.0]}
  ],)",
               ""),
       "A.affine.rho", "\"rho\""},
      // --- Sizes across matrices.
      {"A not square",
       Variant(s, R"({"affine": {"1": [[0, 1], [-2, -0.5]], "rho": [[0, 0], [-1, 0]]}})",
               "[[0, 1]]"),
       "A", "1x2"},
      {"B wrong rows", Variant(s, R"("B": [[1], [0]])", R"("B": [[1], [0], [2]])"), "B", "3x1"},
      {"C wrong columns", Variant(s, R"("C": [[0, 1]])", R"("C": [[0, 1, 2]])"), "C", "1x3"},
      {"D wrong size", Variant(s, R"("D": [[0]])", R"("D": [[0, 0]])"), "D", "1x2"},
      {"D without B", Variant(s, R"("B": [[1], [0]],)", ""), "D", ""},
      {"Bu wrong rows", Variant(s, R"("D": [[0]])", R"("D": [[0]], "Bu": [[1]])"), "Bu", "1x1"},
      {"Du wrong size", Variant(s, R"("D": [[0]])", R"("D": [[0]], "Bu": [[1], [0]], "Du": [[1, 2]])"), "Du", "1x2"},
      {"Du without Bu", Variant(s, R"("D": [[0]])", R"("D": [[0]], "Du": [[1]])"), "Du", ""},
      // --- Polytopes.
      {"vertex counts differ",
       Variant(kPolytope, R"([[[1], [0]], [[0], [1]]])", R"([[[1], [0]], [[0], [1]], [[1], [1]]])"),
       "B.vertices", "3 vertices"},
      {"vertex sizes differ",
       Variant(kPolytope, R"([[-3, 1], [0, -1]])", R"([[-3, 1, 0], [0, -1, 0], [0, 0, 1]])"),
       "A.vertices[1]", "3x3"},
      {"vertices empty",
       Variant(kPolytope, R"({"vertices": [[[1], [0]], [[0], [1]]]})", R"({"vertices": []})"),
       "B.vertices", "[]"},
      // Issue 24 item 10: one vertex is a constant model, and the simplex
      // analyses (rate vertices, Polya) need N >= 2 (rates crashed with an
      // internal error).
      {"one-vertex polytope",
       Variant(Variant(kPolytope, R"({"vertices": [[[-1, 0], [0, -2]], [[-3, 1], [0, -1]]]})",
                       R"({"vertices": [[[-1, 0], [0, -2]]]})"),
               R"({"vertices": [[[1], [0]], [[0], [1]]]})", R"({"vertices": [[[1], [0]]]})"),
       "A.vertices", "1 vertex"},
      {"vertices not a list",
       Variant(kPolytope, R"({"vertices": [[[1], [0]], [[0], [1]]]})", R"({"vertices": 2})"),
       "B.vertices", "2"},
      {"polytope with parameters",
       Variant(kPolytope, R"("simplex_rate": 0.5)",
               R"("simplex_rate": 0.5, "parameters": [{"name": "p", "min": 0, "max": 1}])"),
       "parameters", "1 parameters"},
      {"polytope mixed with affine",
       Variant(s, R"("B": [[1], [0]])", R"("B": {"vertices": [[[1], [0]], [[0], [1]]]})"), "A",
       "polynomial"},
      {"negative simplex_rate",
       Variant(kPolytope, R"("simplex_rate": 0.5)", R"("simplex_rate": -1)"), "simplex_rate", "-1"},
      {"simplex_rate NaN string",
       Variant(kPolytope, R"("simplex_rate": 0.5)", R"("simplex_rate": "NaN")"), "simplex_rate",
       "\"NaN\""},
      {"simplex_rate without polytope",
       Variant(s, R"("D": [[0]])", R"("D": [[0]], "simplex_rate": 1)"), "simplex_rate",
       "|rate| <= 1"},
      // --- Magnitudes (lpv/core/input_limits.h: at most 1e100, so that the
      // analyses' products of entries stay finite; 1e200 used to pass and
      // fail inside the LMI naming no file or field).
      {"matrix entry above 1e100", Variant(s, "-0.5", "-1e200"), "A.affine.1[1][1]", "-1e+200"},
      {"parameter bound above 1e100", Variant(s, R"("max": 1.0)", R"("max": 1e300)"), "parameters[0].max",
       "1e+300"},
      {"rate above 1e100", Variant(s, R"("rate": 0.5)", R"("rate": 2e101)"), "parameters[0].rate", "2e+101"},
      // --- Gridded.
      {"grid matrix count", Variant(kGridded, R"(, [[-6]]])", "]"), "A.grid", "5 matrices"},
      {"grid matrix size", Variant(kGridded, R"([[-6]])", R"([[-6, 0]])"), "A.grid[5]", "1x2"},
      {"grid matrix without parameters",
       R"({"format": "lpv-problem/1", "A": {"grid": [[[-1]], [[-2]]]}})", "A.grid", ""},
      // --- Signal lists (extension).
      {"states wrong length",
       Variant(s, R"("D": [[0]])",
               R"("D": [[0]], "states": [{"name": "p"}, {"name": "v"}, {"name": "a"}])"),
       "states", "3 entries"},
      {"duplicate state name",
       Variant(s, R"("D": [[0]])", R"("D": [[0]], "states": [{"name": "p"}, {"name": "p"}])"),
       "states[1].name", "\"p\""},
      {"state without name",
       Variant(s, R"("D": [[0]])", R"("D": [[0]], "states": [{"unit": "m"}, {"name": "v"}])"),
       "states[0].name", ""},
      {"unknown key in a state",
       Variant(s, R"("D": [[0]])",
               R"("D": [[0]], "states": [{"name": "p", "units": "m"}, {"name": "v"}])"),
       "states[0].units", "\"units\""},
      {"inputs without Bu", Variant(s, R"("D": [[0]])", R"("D": [[0]], "inputs": [{"name": "u"}])"),
       "inputs", "1 entries"},
      {"outputs without C",
       Variant(Variant(s, R"("C": [[0, 1]],)", ""), R"("D": [[0]])",
               R"("outputs": [{"name": "z"}])"),
       "outputs", "1 entries"},
  };
}

TEST(ProblemFileTest, EveryMalformedCaseNamesFieldAndValue) {
  for (const MalformedCase& c : MalformedCases()) {
    SCOPED_TRACE(c.label);
    const std::string message = ErrorOf(c.text);
    const std::string prefix = c.field.empty() ? std::string(kSource) + ": "
                                               : std::string(kSource) + ": " + c.field + ": ";
    EXPECT_THAT(message, HasSubstr(prefix));
    if (!c.value.empty()) {
      EXPECT_THAT(message, HasSubstr("(got " + c.value + ")"));
    }
  }
}

TEST(ProblemFileTest, InvalidJsonReportsLineAndColumn) {
  const std::string text = "{\n  \"format\": \"lpv-problem/1\",\n  \"A\": [[1, 2],, [3, 4]]\n}";
  const std::string message = ErrorOf(text);
  EXPECT_THAT(message, HasSubstr("test.json: A[1]: invalid JSON"));
  EXPECT_THAT(message, HasSubstr("line 3, column"));
}

TEST(ProblemFileTest, TruncatedJsonIsRejected) {
  EXPECT_THAT(ErrorOf(kSpring.substr(0, 40)), HasSubstr("invalid JSON"));
  EXPECT_THAT(ErrorOf(""), HasSubstr("line 1, column 1"));
}

TEST(ProblemFileTest, SpringExampleLoadsWithItsValues) {
  const LpvProblem problem = ParseProblem(kSpring, kSource);
  const LpvModel& m = problem.model;
  EXPECT_EQ(problem.source, kSource);
  EXPECT_EQ(m.name(), "spring");
  EXPECT_EQ(m.scheduling(), LpvModel::Scheduling::kParameters);
  ASSERT_EQ(m.parameters().size(), 1u);
  const Parameter& rho = m.parameters()[0];
  EXPECT_EQ(rho.name(), "rho");
  EXPECT_EQ(rho.min(), 0.0);
  EXPECT_EQ(rho.max(), 1.0);
  EXPECT_EQ(rho.nominal(), 0.0);
  EXPECT_EQ(rho.rate().kind(), RateBoundKind::kSymmetric);
  EXPECT_EQ(rho.rate().upper(), 0.5);
  EXPECT_EQ(rho.grid(), (std::vector<double>{0.0, 0.5, 1.0}));
  EXPECT_EQ(m.n_states(), 2u);
  EXPECT_EQ(m.n_disturbances(), 1u);
  EXPECT_EQ(m.n_outputs(), 1u);
  EXPECT_EQ(m.n_inputs(), 0u);
  EXPECT_EQ(m.a().form(), ParameterMatrix::Form::kPolynomial);
  EXPECT_EQ(m.b().form(), ParameterMatrix::Form::kConstant);
  // A(0.5) = [[0, 1], [-2 - 0.5, -0.5]]; all values are exact in binary.
  Eigen::MatrixXd expected(2, 2);
  expected << 0, 1, -2.5, -0.5;
  EXPECT_EQ(m.a().Evaluate(Eigen::VectorXd::Constant(1, 0.5)), expected);
  EXPECT_EQ(m.states()[0].name, "x0");
  EXPECT_EQ(m.states()[1].name, "x1");
  EXPECT_EQ(m.disturbances()[0].name, "w0");
  EXPECT_EQ(m.outputs()[0].name, "z0");
}

TEST(ProblemFileTest, ParameterDefaults) {
  const std::string text = R"({"format": "lpv-problem/1",
    "parameters": [{"name": "p", "min": -2, "max": 4}], "A": [[-1]]})";
  const LpvModel m = ParseProblem(text, kSource).model;
  const Parameter& p = m.parameters()[0];
  EXPECT_EQ(p.nominal(), 1.0);  // middle of [-2, 4]
  EXPECT_EQ(p.rate().kind(), RateBoundKind::kUnbounded);
  EXPECT_FALSE(p.has_grid());
  EXPECT_EQ(p.grid(), (std::vector<double>{-2.0, 4.0}));
  EXPECT_EQ(p.unit(), "");
  EXPECT_EQ(m.name(), kSource);  // no name: the source
}

TEST(ProblemFileTest, RateForms) {
  auto rate_of = [](const std::string& rate) {
    const std::string text = R"({"format": "lpv-problem/1",
      "parameters": [{"name": "p", "min": 0, "max": 1, "rate": )" +
                             rate + R"(}], "A": [[-1]]})";
    return ParseProblem(text, kSource).model.parameters()[0].rate();
  };
  EXPECT_EQ(rate_of("0").kind(), RateBoundKind::kZero);
  EXPECT_EQ(rate_of("\"unbounded\"").kind(), RateBoundKind::kUnbounded);
  EXPECT_EQ(rate_of("2").kind(), RateBoundKind::kSymmetric);
  EXPECT_EQ(rate_of("2").lower(), -2.0);
  const RateBound interval = rate_of("[-1, 3]");
  EXPECT_EQ(interval.kind(), RateBoundKind::kInterval);
  EXPECT_EQ(interval.lower(), -1.0);
  EXPECT_EQ(interval.upper(), 3.0);
  EXPECT_EQ(rate_of("[0, 0]").kind(), RateBoundKind::kZero);
}

TEST(ProblemFileTest, UnitsAndSignalNamesAreKept) {
  const std::string text = R"({"format": "lpv-problem/1",
    "parameters": [{"name": "v", "unit": "m/s", "min": 10, "max": 20}],
    "A": [[-1, 0], [0, -2]], "Bu": [[1], [0]],
    "states": [{"name": "pos", "unit": "m"}, {"name": "vel"}],
    "inputs": [{"name": "force", "unit": "N"}]})";
  const LpvModel m = ParseProblem(text, kSource).model;
  EXPECT_EQ(m.parameters()[0].unit(), "m/s");
  EXPECT_EQ(m.states()[0], (Signal{"pos", "m"}));
  EXPECT_EQ(m.states()[1], (Signal{"vel", ""}));
  EXPECT_EQ(m.inputs()[0], (Signal{"force", "N"}));
}

TEST(ProblemFileTest, ControlFeedthroughDuIsRead) {
  const std::string text = R"({"format": "lpv-problem/1",
    "parameters": [{"name": "v", "min": 10, "max": 20}],
    "A": [[-1, 0], [0, -2]], "Bu": [[1], [0]], "B": [[0], [1]], "C": [[1, 0], [0, 0]],
    "Du": {"affine": {"1": [[0], [1]], "v": [[0], [0.1]]}}})";
  const LpvModel m = ParseProblem(text, kSource).model;
  ASSERT_TRUE(m.has_du());
  EXPECT_DOUBLE_EQ(m.du().Evaluate(Eigen::VectorXd::Constant(1, 10.0))(1, 0), 2.0);
}

TEST(ProblemFileTest, MonomialsMapToExponents) {
  const LpvModel m = ParseProblem(kTwoParameters, kSource).model;
  ASSERT_EQ(m.a().terms().size(), 2u);
  EXPECT_EQ(m.a().terms()[0].exponents, (std::vector<int>{0, 0}));
  EXPECT_EQ(m.a().terms()[1].exponents, (std::vector<int>{1, 1}));
  const std::string squared = Variant(kTwoParameters, "th1*th3", "th3 * th3");
  EXPECT_EQ(ParseProblem(squared, kSource).model.a().terms()[1].exponents,
            (std::vector<int>{0, 2}));
}

TEST(ProblemFileTest, PolytopeAndGridLoad) {
  const LpvModel p = ParseProblem(kPolytope, kSource).model;
  EXPECT_EQ(p.scheduling(), LpvModel::Scheduling::kSimplex);
  EXPECT_EQ(p.n_vertices(), 2u);
  EXPECT_EQ(p.simplex_rate().upper(), 0.5);
  const LpvModel g = ParseProblem(kGridded, kSource).model;
  EXPECT_EQ(g.a().form(), ParameterMatrix::Form::kGridded);
  // Grid point (v=1, h=2) is the last (row-major, first parameter slowest).
  Eigen::VectorXd rho(2);
  rho << 1.0, 2.0;
  EXPECT_EQ(g.a().Evaluate(rho)(0, 0), -6.0);
  rho << 0.0, 1.0;
  EXPECT_EQ(g.a().Evaluate(rho)(0, 0), -2.0);
}

TEST(ProblemFileTest, ExampleFilesLoad) {
  const std::string dir = std::string(LPV_SOURCE_DIR) + "/problems/";
  const LpvProblem spring = LoadProblemFile(dir + "spring.json");
  EXPECT_EQ(spring.model.name(), "spring with scheduled stiffness");
  EXPECT_EQ(spring.model.parameters()[0].grid().size(), 3u);

  const LpvProblem polytope = LoadProblemFile(dir + "polytope_two_vertex.json");
  EXPECT_EQ(polytope.model.scheduling(), LpvModel::Scheduling::kSimplex);
  EXPECT_EQ(polytope.model.n_vertices(), 2u);
  EXPECT_EQ(polytope.model.states()[1], (Signal{"velocity", "m/s"}));

  const LpvProblem gridded = LoadProblemFile(dir + "gridded_pitch_axis.json");
  EXPECT_EQ(gridded.model.parameters().size(), 2u);
  EXPECT_EQ(gridded.model.a().form(), ParameterMatrix::Form::kGridded);
  EXPECT_EQ(gridded.model.a().matrices().size(), 6u);
  EXPECT_EQ(gridded.model.n_inputs(), 1u);

  const LpvProblem affine = LoadProblemFile(dir + "affine_two_parameter.json");
  ASSERT_EQ(affine.model.a().terms().size(), 4u);
  EXPECT_EQ(affine.model.a().terms()[3].exponents, (std::vector<int>{0, 2}));
  EXPECT_EQ(affine.model.parameters()[1].rate().kind(), RateBoundKind::kInterval);
}

TEST(ProblemFileTest, MissingFileIsAnInputError) {
  const std::string path = std::string(LPV_SOURCE_DIR) + "/problems/no_such_file.json";
  try {
    LoadProblemFile(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr(path));
    EXPECT_THAT(std::string(e.what()), HasSubstr("cannot open"));
  }
}

TEST(ProblemFileTest, DirectoryIsNotARegularFile) {
  // Reading a directory as a stream yields no text; the loader must say what
  // is wrong with the path instead of "invalid JSON ... unexpected end".
  const std::string dir = std::string(LPV_SOURCE_DIR) + "/problems";
  try {
    LoadProblemFile(dir);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_THAT(what, HasSubstr(dir + ": cannot read the problem file: the path is not a regular "
                                      "file (it is a directory)"));
    EXPECT_THAT(what, ::testing::Not(HasSubstr("JSON")));
  }
}

TEST(ProblemFileTest, EmptyFileSaysItIsEmpty) {
  const std::string path = ::testing::TempDir() + "lpv_problem_file_empty_test.json";
  { std::ofstream out(path, std::ios::trunc); }
  try {
    LoadProblemFile(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr(path + ": the problem file is empty"));
  }
  std::remove(path.c_str());
}

}  // namespace
}  // namespace lpv
