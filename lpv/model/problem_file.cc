#include "lpv/model/problem_file.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <utility>
#include <vector>

#include "lpv/core/input_limits.h"
#include "lpv/core/internal/file_format.h"
#include "lpv/core/internal/json_text.h"
#include "lpv/core/error.h"
#include "lpv/core/input_file.h"
#include "lpv/core/internal/json_keys.h"

namespace lpv {

namespace {

using Json = nlohmann::ordered_json;

constexpr const char* kFormat = "lpv-problem/1";

// ---------------------------------------------------------------------------
// Field readers.
// ---------------------------------------------------------------------------

std::string Describe(const Json& j) {
  std::string text = j.is_string() ? "\"" + j.get<std::string>() + "\"" : internal::QuoteJson(j, 200);
  constexpr std::size_t kMax = 60;
  if (text.size() > kMax) text = text.substr(0, kMax) + "...";
  return text;
}

std::string SizeText(const Eigen::MatrixXd& m) {
  return std::to_string(m.rows()) + "x" + std::to_string(m.cols());
}

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool IsNonFiniteWord(const std::string& s) {
  static const std::set<std::string> words = {"nan",  "+nan",     "-nan",      "inf",      "+inf",
                                              "-inf", "infinity", "+infinity", "-infinity"};
  return words.count(Lower(s)) > 0;
}

class ProblemReader {
 public:
  explicit ProblemReader(std::string source) : source_(std::move(source)) {}

  LpvProblem Read(const Json& doc);

 private:
  [[noreturn]] void Fail(const std::string& field, const std::string& problem,
                         const std::string& value = "") const {
    ThrowInputError(source_, field, problem, value);
  }

  void CheckKeys(const Json& object, const std::string& field,
                 const std::set<std::string>& allowed) const;
  const Json& RequireObject(const Json& j, const std::string& field) const;
  const Json& RequireArray(const Json& j, const std::string& field) const;
  std::string String(const Json& j, const std::string& field) const;
  double Number(const Json& j, const std::string& field) const;
  Eigen::MatrixXd Matrix(const Json& j, const std::string& field) const;

  Parameter ReadParameter(const Json& j, const std::string& field) const;
  RateBound ReadRate(const Json& j, const std::string& field) const;
  ProblemTrim ReadTrim(const Json& trim, const LpvModel& model) const;
  SignalList ReadSignals(const Json& j, const std::string& field) const;
  ParameterMatrix ReadParameterMatrix(const Json& j, const std::string& field,
                                      const ParameterSet& parameters) const;
  ParameterMatrix ReadAffine(const Json& j, const std::string& field,
                             const ParameterSet& parameters) const;
  std::vector<int> ParseMonomial(const std::string& monomial, const std::string& field,
                                 const ParameterSet& parameters) const;

  std::string source_;
};

void ProblemReader::CheckKeys(const Json& object, const std::string& field,
                              const std::set<std::string>& allowed) const {
  internal::RejectUnknownKeys(object, source_, field, allowed);
}

const Json& ProblemReader::RequireObject(const Json& j, const std::string& field) const {
  if (!j.is_object()) Fail(field, "expected a JSON object", Describe(j));
  return j;
}

const Json& ProblemReader::RequireArray(const Json& j, const std::string& field) const {
  if (!j.is_array()) Fail(field, "expected a JSON list", Describe(j));
  return j;
}

std::string ProblemReader::String(const Json& j, const std::string& field) const {
  if (!j.is_string()) Fail(field, "expected a string", Describe(j));
  return j.get<std::string>();
}

double ProblemReader::Number(const Json& j, const std::string& field) const {
  if (j.is_number()) {
    const double value = j.get<double>();
    if (!std::isfinite(value)) Fail(field, "number is not finite", FormatNumber(value));
    if (std::abs(value) > kMaxInputMagnitude) {
      Fail(field, "magnitude above " + FormatNumber(kMaxInputMagnitude) + " (change the units: verdicts do not depend on them)",
           FormatNumber(value));
    }
    return value;
  }
  if (j.is_string() && IsNonFiniteWord(j.get<std::string>())) {
    Fail(field, "NaN and infinite values are not allowed (a finite number is required)",
         Describe(j));
  }
  Fail(field, "expected a number", Describe(j));
}

Eigen::MatrixXd ProblemReader::Matrix(const Json& j, const std::string& field) const {
  if (!j.is_array()) Fail(field, "expected a matrix (a list of rows)", Describe(j));
  if (j.empty()) Fail(field, "a matrix needs at least one row", Describe(j));
  Eigen::Index cols = 0;
  for (std::size_t r = 0; r < j.size(); ++r) {
    const std::string row_field = field + "[" + std::to_string(r) + "]";
    const Json& row = j[r];
    if (!row.is_array()) Fail(row_field, "expected a row (a list of numbers)", Describe(row));
    if (row.empty()) Fail(row_field, "a matrix row needs at least one entry", Describe(row));
    if (r == 0) {
      cols = static_cast<Eigen::Index>(row.size());
    } else if (static_cast<Eigen::Index>(row.size()) != cols) {
      Fail(row_field,
           "matrix is not rectangular: row has " + std::to_string(row.size()) +
               " entries, row 0 has " + std::to_string(cols),
           Describe(row));
    }
  }
  Eigen::MatrixXd m(static_cast<Eigen::Index>(j.size()), cols);
  for (std::size_t r = 0; r < j.size(); ++r) {
    for (std::size_t c = 0; c < j[r].size(); ++c) {
      m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) =
          Number(j[r][c], field + "[" + std::to_string(r) + "][" + std::to_string(c) + "]");
    }
  }
  return m;
}

RateBound ProblemReader::ReadRate(const Json& j, const std::string& field) const {
  if (j.is_string()) {
    if (j.get<std::string>() == "unbounded") return RateBound::Unbounded();
    if (IsNonFiniteWord(j.get<std::string>())) {
      Fail(field, "rate must be finite (use \"unbounded\" for an arbitrarily fast parameter)",
           Describe(j));
    }
    Fail(field, "expected a rate bound nu >= 0, a pair [lo, hi] or \"unbounded\"", Describe(j));
  }
  if (j.is_array()) {
    if (j.size() != 2) Fail(field, "a rate interval is a pair [lo, hi]", Describe(j));
    const double lo = Number(j[0], field + "[0]");
    const double hi = Number(j[1], field + "[1]");
    if (lo > hi) Fail(field, "rate interval needs lo <= hi", Describe(j));
    if (lo > 0.0 || hi < 0.0) {
      Fail(field,
           "a rate interval must contain 0: a parameter whose rate stays in it leaves its range [min, max] in finite "
           "time, so no schedule obeys it for all time (one that only increases has [0, hi])",
           Describe(j));
    }
    return RateBound::Interval(lo, hi);
  }
  if (!j.is_number()) {
    Fail(field, "expected a rate bound nu >= 0, a pair [lo, hi] or \"unbounded\"", Describe(j));
  }
  const double nu = Number(j, field);
  if (nu < 0.0) Fail(field, "negative rate bound (a bound on |rate| is >= 0)", FormatNumber(nu));
  return RateBound::Symmetric(nu);
}

Parameter ProblemReader::ReadParameter(const Json& j, const std::string& field) const {
  RequireObject(j, field);
  CheckKeys(j, field, {"name", "unit", "min", "max", "nominal", "rate", "grid"});
  for (const char* key : {"name", "min", "max"}) {
    if (!j.contains(key)) Fail(field + "." + key, "missing required key");
  }
  const std::string name = String(j["name"], field + ".name");
  const std::string unit = j.contains("unit") ? String(j["unit"], field + ".unit") : "";
  const double min = Number(j["min"], field + ".min");
  const double max = Number(j["max"], field + ".max");
  if (!(min < max)) {
    Fail(field + ".max", "need min < max",
         "min " + FormatNumber(min) + ", max " + FormatNumber(max));
  }
  std::optional<double> nominal;
  if (j.contains("nominal")) nominal = Number(j["nominal"], field + ".nominal");
  const RateBound rate = j.contains("rate") ? ReadRate(j["rate"], field + ".rate") : RateBound();
  std::vector<double> grid;
  if (j.contains("grid")) {
    const Json& g = RequireArray(j["grid"], field + ".grid");
    if (g.empty()) Fail(field + ".grid", "a grid needs at least one point", Describe(g));
    for (std::size_t i = 0; i < g.size(); ++i) {
      grid.push_back(Number(g[i], field + ".grid[" + std::to_string(i) + "]"));
    }
  }
  // The Parameter constructor checks name syntax, nominal and grid against
  // the range, with the same field paths.
  return Parameter(name, unit, min, max, nominal, rate, std::move(grid), source_, field);
}

SignalList ProblemReader::ReadSignals(const Json& j, const std::string& field) const {
  RequireArray(j, field);
  std::vector<Signal> signals;
  std::set<std::string> names;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string at = field + "[" + std::to_string(i) + "]";
    RequireObject(j[i], at);
    CheckKeys(j[i], at, {"name", "unit"});
    if (!j[i].contains("name")) Fail(at + ".name", "missing required key");
    const std::string name = String(j[i]["name"], at + ".name");
    if (name.empty()) Fail(at + ".name", "empty signal name", "\"\"");
    if (!names.insert(name).second) Fail(at + ".name", "duplicate signal name", "\"" + name + "\"");
    const std::string unit = j[i].contains("unit") ? String(j[i]["unit"], at + ".unit") : "";
    signals.push_back({name, unit});
  }
  return SignalList(std::move(signals), source_ + ": " + field);
}

std::vector<int> ProblemReader::ParseMonomial(const std::string& monomial, const std::string& field,
                                              const ParameterSet& parameters) const {
  std::vector<int> exponents(parameters.size(), 0);
  if (monomial == "1") return exponents;
  std::size_t start = 0;
  while (true) {
    const std::size_t star = monomial.find('*', start);
    std::string factor =
        monomial.substr(start, star == std::string::npos ? std::string::npos : star - start);
    const std::size_t first = factor.find_first_not_of(" \t");
    const std::size_t last = factor.find_last_not_of(" \t");
    factor = first == std::string::npos ? "" : factor.substr(first, last - first + 1);
    if (factor.empty()) {
      Fail(field,
           "empty factor in monomial (names are joined by a single '*'; \"1\" is the "
           "constant term)",
           "\"" + monomial + "\"");
    }
    const int index = parameters.IndexOf(factor);
    if (index < 0) {
      std::string known;
      for (const Parameter& p : parameters.parameters())
        known += (known.empty() ? "" : ", ") + p.name();
      Fail(
          field,
          "unknown parameter '" + factor + "' in monomial (" +
              (known.empty() ? std::string("the file declares no parameters") : "known: " + known) +
              ")",
          "\"" + monomial + "\"");
    }
    ++exponents[static_cast<std::size_t>(index)];
    if (star == std::string::npos) break;
    start = star + 1;
  }
  return exponents;
}

ParameterMatrix ProblemReader::ReadAffine(const Json& j, const std::string& field,
                                          const ParameterSet& parameters) const {
  if (!j.is_object()) Fail(field, "expected an object {MONOMIAL: matrix, ...}", Describe(j));
  if (j.empty()) Fail(field, "a polynomial needs at least one term", Describe(j));
  std::vector<PolynomialTerm> terms;
  std::map<std::vector<int>, std::string> seen;
  std::string first_field;
  const std::vector<std::string> names = parameters.Names();
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string term_field = field + "." + it.key();
    std::vector<int> exponents = ParseMonomial(it.key(), term_field, parameters);
    const auto inserted = seen.emplace(exponents, it.key());
    if (!inserted.second) {
      Fail(term_field, "duplicate monomial (same as \"" + inserted.first->second + "\")",
           "\"" + it.key() + "\"");
    }
    Eigen::MatrixXd m = Matrix(it.value(), term_field);
    if (terms.empty()) {
      first_field = term_field;
    } else if (m.rows() != terms[0].coefficient.rows() || m.cols() != terms[0].coefficient.cols()) {
      Fail(term_field,
           "wrong size: every term must be " + SizeText(terms[0].coefficient) + " (as " +
               first_field + ")",
           SizeText(m));
    }
    terms.push_back({std::move(exponents), std::move(m)});
  }
  return ParameterMatrix::Polynomial(parameters.size(), std::move(terms));
}

ParameterMatrix ProblemReader::ReadParameterMatrix(const Json& j, const std::string& field,
                                                   const ParameterSet& parameters) const {
  if (j.is_array()) return ParameterMatrix::Constant(Matrix(j, field));
  if (!j.is_object()) {
    Fail(field, "expected a matrix: a list of rows, or {\"affine\"|\"vertices\"|\"grid\": ...}",
         Describe(j));
  }
  if (j.size() != 1) {
    std::string keys;
    for (auto it = j.begin(); it != j.end(); ++it) keys += (keys.empty() ? "" : ", ") + it.key();
    Fail(field, "a matrix object has exactly one key: \"affine\", \"vertices\" or \"grid\"",
         "{" + keys + "}");
  }
  const std::string form = j.begin().key();
  const Json& body = j.begin().value();
  const std::string form_field = field + "." + form;
  if (form == "affine") return ReadAffine(body, form_field, parameters);
  if (form == "vertices") {
    if (!body.is_array()) Fail(form_field, "expected a list of vertex matrices", Describe(body));
    if (body.empty()) Fail(form_field, "a polytope needs at least one vertex", Describe(body));
    std::vector<Eigen::MatrixXd> vertices;
    for (std::size_t i = 0; i < body.size(); ++i) {
      const std::string at = form_field + "[" + std::to_string(i) + "]";
      vertices.push_back(Matrix(body[i], at));
      if (i > 0 &&
          (vertices[i].rows() != vertices[0].rows() || vertices[i].cols() != vertices[0].cols())) {
        Fail(at,
             "wrong size: every vertex must be " + SizeText(vertices[0]) + " (as " + form_field +
                 "[0])",
             SizeText(vertices[i]));
      }
    }
    return ParameterMatrix::Polytopic(std::move(vertices));
  }
  if (form == "grid") {
    if (parameters.empty()) {
      Fail(form_field, "a gridded matrix needs \"parameters\" (the file declares none)");
    }
    if (!body.is_array())
      Fail(form_field, "expected a list of matrices, one per grid point", Describe(body));
    const RectilinearGrid grid = parameters.Grid();
    std::string shape;
    for (std::size_t a = 0; a < grid.dims(); ++a) {
      shape += (a == 0 ? "" : " x ") + std::to_string(grid.extent(a));
    }
    if (body.size() != grid.size()) {
      Fail(form_field,
           "expected " + std::to_string(grid.size()) + " matrices, one per grid point (" + shape +
               " grid of the parameters, first parameter slowest)",
           std::to_string(body.size()) + " matrices");
    }
    std::vector<Eigen::MatrixXd> values;
    for (std::size_t i = 0; i < body.size(); ++i) {
      const std::string at = form_field + "[" + std::to_string(i) + "]";
      values.push_back(Matrix(body[i], at));
      if (i > 0 && (values[i].rows() != values[0].rows() || values[i].cols() != values[0].cols())) {
        Fail(at,
             "wrong size: every grid matrix must be " + SizeText(values[0]) + " (as " + form_field +
                 "[0])",
             SizeText(values[i]));
      }
    }
    return ParameterMatrix::Gridded(grid, std::move(values));
  }
  Fail(field + "." + form, "unknown matrix form (expected \"affine\", \"vertices\" or \"grid\")",
       "\"" + form + "\"");
}

LpvProblem ProblemReader::Read(const Json& doc) {
  // The format first: a file of another lpv format is named as such, not by
  // its first foreign key.
  internal::CheckFileFormat(doc, source_, kFormat);
  CheckKeys(doc, "",
            {"format", "name", "parameters", "A", "B", "C", "D", "Bu", "Du", "simplex_rate", "states",
             "disturbances", "inputs", "outputs", "reference", "trim"});
  std::string reference;
  if (doc.contains("reference")) {
    if (!doc["reference"].is_object()) Fail("reference", "must be a JSON object", Describe(doc["reference"]));
    reference = doc["reference"].dump();
  }

  LpvModelData data;
  data.name = doc.contains("name") ? String(doc["name"], "name") : source_;

  if (doc.contains("parameters")) {
    const Json& list = RequireArray(doc["parameters"], "parameters");
    std::vector<Parameter> parameters;
    std::set<std::string> names;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string field = "parameters[" + std::to_string(i) + "]";
      parameters.push_back(ReadParameter(list[i], field));
      if (!names.insert(parameters.back().name()).second) {
        Fail(field + ".name", "duplicate parameter name", "\"" + parameters.back().name() + "\"");
      }
    }
    data.parameters = ParameterSet(std::move(parameters), source_);
  }

  if (!doc.contains("A")) Fail("A", "missing required key (the state matrix)");
  data.a = ReadParameterMatrix(doc["A"], "A", data.parameters);
  if (doc.contains("B")) data.b = ReadParameterMatrix(doc["B"], "B", data.parameters);
  if (doc.contains("C")) data.c = ReadParameterMatrix(doc["C"], "C", data.parameters);
  if (doc.contains("D")) data.d = ReadParameterMatrix(doc["D"], "D", data.parameters);
  if (doc.contains("Bu")) data.bu = ReadParameterMatrix(doc["Bu"], "Bu", data.parameters);
  if (doc.contains("Du")) data.du = ReadParameterMatrix(doc["Du"], "Du", data.parameters);

  if (doc.contains("simplex_rate")) {
    const Json& j = doc["simplex_rate"];
    const double nu = Number(j, "simplex_rate");
    if (nu < 0.0)
      Fail("simplex_rate", "negative rate bound (a bound on |rate| is >= 0)", FormatNumber(nu));
    data.simplex_rate = RateBound::Symmetric(nu);
  }
  if (doc.contains("states")) data.states = ReadSignals(doc["states"], "states");
  if (doc.contains("disturbances"))
    data.disturbances = ReadSignals(doc["disturbances"], "disturbances");
  if (doc.contains("inputs")) data.inputs = ReadSignals(doc["inputs"], "inputs");
  if (doc.contains("outputs")) data.outputs = ReadSignals(doc["outputs"], "outputs");

  // Cross-matrix sizes and the single scheduling description.
  LpvProblem problem{source_, LpvModel(std::move(data), source_), reference, {}};
  if (doc.contains("trim")) problem.trim = ReadTrim(doc["trim"], problem.model);
  return problem;
}

ProblemTrim ProblemReader::ReadTrim(const Json& trim, const LpvModel& model) const {
  if (!trim.is_object()) Fail("trim", "must be a JSON object {\"x\", \"u\", \"y\"}", Describe(trim));
  CheckKeys(trim, "trim", {"x", "u", "y"});
  if (model.parameters().empty() || model.scheduling() == LpvModel::Scheduling::kSimplex) {
    Fail("trim", "needs gridded parameters (one trim per grid point)");
  }
  const std::size_t points = model.parameters().Grid().size();
  const auto read = [&](const char* key, std::size_t size, const char* what) {
    std::vector<Eigen::VectorXd> out;
    const std::string field = std::string("trim.") + key;
    if (!trim.contains(key)) {
      if (size == 0) return out;
      Fail(field, std::string("missing required key (") + what + " at every grid point)");
    }
    const Json& list = RequireArray(trim[key], field);
    if (list.size() != points) {
      Fail(field, "expected " + std::to_string(points) + " entries, one per grid point (first parameter slowest)",
           std::to_string(list.size()) + " entries");
    }
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string at = field + "[" + std::to_string(i) + "]";
      const Json& v = RequireArray(list[i], at);
      if (v.size() != size) {
        Fail(at, "expected " + std::to_string(size) + " entries (" + what + ")", std::to_string(v.size()) + " entries");
      }
      Eigen::VectorXd e(static_cast<Eigen::Index>(size));
      for (std::size_t k = 0; k < size; ++k) e(static_cast<Eigen::Index>(k)) = Number(v[k], at + "[" + std::to_string(k) + "]");
      out.push_back(std::move(e));
    }
    return out;
  };
  ProblemTrim t;
  t.x = read("x", model.n_states(), "the states");
  t.u = read("u", model.has_bu() ? model.n_inputs() : 0, "the inputs, one per column of Bu");
  t.y = read("y", model.has_c() ? model.n_outputs() : 0, "the outputs, one per row of C");
  return t;
}

}  // namespace

LpvProblem ParseProblem(const std::string& json_text, const std::string& source) {
  const Json doc = internal::ParseOrderedJsonText(json_text, source);
  return ProblemReader(source).Read(doc);
}

LpvProblem LoadProblemFile(const std::string& path) {
  return ParseProblem(ReadInputFile(path, "problem file"), path);
}

}  // namespace lpv
