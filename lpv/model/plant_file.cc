#include "lpv/model/plant_file.h"

#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <utility>

#include "lpv/core/error.h"
#include "lpv/core/input_file.h"
#include "lpv/core/internal/file_format.h"
#include "lpv/core/internal/json_text.h"
#include "lpv/core/internal/json_values.h"
#include "lpv/model/problem_file.h"

namespace lpv {

namespace {

using Json = nlohmann::ordered_json;
constexpr const char* kFormat = "lpv-plant/1";
constexpr std::size_t kMaxNames = 512;

// Every name of the file, each once; the built-in function names and pi
// are taken.
class NameSet {
 public:
  NameSet() : names_{"sqrt", "exp", "log", "sin", "cos", "pi"} {}
  void Add(const std::string& name, const std::string& source, const std::string& field) {
    if (name.empty()) ThrowInputError(source, field, "empty name");
    if (!names_.insert(name).second) {
      ThrowInputError(source, field,
                      "name used twice (states, inputs, outputs, parameters, constants, tables, definitions and "
                      "the built-in sqrt, exp, log, sin, cos, pi share one namespace)",
                      name);
    }
    if (names_.size() > kMaxNames + 6) {
      ThrowInputError(source, field, "more than " + std::to_string(kMaxNames) + " names in one plant");
    }
  }

 private:
  std::set<std::string> names_;
};

void AllowKeys(const Json& object, const std::set<std::string>& allowed, const std::string& source,
               const std::string& where) {
  for (auto it = object.begin(); it != object.end(); ++it) {
    if (allowed.count(it.key()) != 0) continue;
    std::string list;
    for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
    ThrowInputError(source, where.empty() ? it.key() : where + "." + it.key(), "unknown key (allowed: " + list + ")");
  }
}

std::vector<PlantVariable> ReadVariables(const Json& doc, const char* key, bool required, NameSet* names,
                                         const std::string& source) {
  std::vector<PlantVariable> out;
  if (!doc.contains(key)) {
    if (required) ThrowInputError(source, key, "a non-empty list of {\"name\", \"unit\"} objects is required");
    return out;
  }
  const Json& list = internal::RequireList(doc[key], source, key);
  if (required && list.empty()) ThrowInputError(source, key, "at least one entry is required");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string field = std::string(key) + "[" + std::to_string(i) + "]";
    const Json& v = internal::RequireObject(list[i], source, field);
    AllowKeys(v, {"name", "unit", "min", "max"}, source, field);
    PlantVariable var;
    var.name = internal::ReadString(internal::RequireKey(v, "name", source, field), source, field + ".name");
    names->Add(var.name, source, field + ".name");
    if (v.contains("unit")) var.unit = internal::ReadString(v["unit"], source, field + ".unit");
    if (v.contains("min")) var.min = internal::ReadNumber(v["min"], source, field + ".min");
    if (v.contains("max")) var.max = internal::ReadNumber(v["max"], source, field + ".max");
    if (!(var.min <= var.max)) {
      ThrowInputError(source, field + ".max", "must not be below min " + FormatNumber(var.min), FormatNumber(var.max));
    }
    out.push_back(std::move(var));
  }
  return out;
}

LookupTablePtr ReadTable(const std::string& name, const Json& t, const std::string& source) {
  const std::string field = "tables." + name;
  internal::RequireObject(t, source, field);
  AllowKeys(t, {"breakpoints", "values", "extrapolation", "arguments", "source"}, source, field);
  const Json& b = internal::RequireList(internal::RequireKey(t, "breakpoints", source, field), source,
                                        field + ".breakpoints");
  std::vector<std::vector<double>> breakpoints;
  for (std::size_t k = 0; k < b.size(); ++k) {
    const std::string bf = field + ".breakpoints[" + std::to_string(k) + "]";
    const Json& axis = internal::RequireList(b[k], source, bf);
    std::vector<double> points;
    for (std::size_t i = 0; i < axis.size(); ++i) {
      points.push_back(internal::ReadNumber(axis[i], source, bf + "[" + std::to_string(i) + "]"));
    }
    breakpoints.push_back(std::move(points));
  }
  const Json& values = internal::RequireList(internal::RequireKey(t, "values", source, field), source, field + ".values");
  std::vector<double> flat;
  // Nested: one list level per axis; flat: one list.
  const bool nested = !values.empty() && values[0].is_array();
  if (nested) {
    // Each level must have the axis's size (checked here, so that a ragged
    // table names the level that is wrong).
    const std::function<void(const Json&, std::size_t, const std::string&)> walk =
        [&](const Json& v, std::size_t k, const std::string& at) {
          if (k == breakpoints.size()) {
            flat.push_back(internal::ReadNumber(v, source, at));
            return;
          }
          const Json& level = internal::RequireList(v, source, at);
          if (level.size() != breakpoints[k].size()) {
            ThrowInputError(source, at,
                            "must have " + std::to_string(breakpoints[k].size()) + " entries (the breakpoints of axis " +
                                std::to_string(k) + ")",
                            std::to_string(level.size()) + " entries");
          }
          for (std::size_t i = 0; i < level.size(); ++i) walk(level[i], k + 1, at + "[" + std::to_string(i) + "]");
        };
    walk(values, 0, field + ".values");
  } else {
    for (std::size_t i = 0; i < values.size(); ++i) {
      flat.push_back(internal::ReadNumber(values[i], source, field + ".values[" + std::to_string(i) + "]"));
    }
  }
  LookupTable::Extrapolation e = LookupTable::Extrapolation::kLinear;
  if (t.contains("extrapolation")) {
    const std::string s = internal::ReadString(t["extrapolation"], source, field + ".extrapolation");
    if (s == "clamp") {
      e = LookupTable::Extrapolation::kClamp;
    } else if (s != "linear") {
      ThrowInputError(source, field + ".extrapolation", "must be \"linear\" (the end cell continued) or \"clamp\"", s);
    }
  }
  if (t.contains("arguments")) {
    const Json& a = internal::RequireList(t["arguments"], source, field + ".arguments");
    if (a.size() != breakpoints.size()) {
      ThrowInputError(source, field + ".arguments", "one name per breakpoint list (" +
                                                        std::to_string(breakpoints.size()) + ")",
                      std::to_string(a.size()) + " names");
    }
    for (std::size_t k = 0; k < a.size(); ++k) {
      internal::ReadString(a[k], source, field + ".arguments[" + std::to_string(k) + "]");
    }
  }
  if (t.contains("source")) internal::ReadString(t["source"], source, field + ".source");
  return std::make_shared<const LookupTable>(name, std::move(breakpoints), std::move(flat), e, source + ": " + field);
}

// "LHS = RHS" (or <=, >=): the comparator's position and kind, exactly one.
PlantTrimCondition ReadCondition(const std::string& text, const std::vector<std::string>& variables,
                                 const std::vector<LookupTablePtr>& tables, const std::string& source,
                                 const std::string& field) {
  std::size_t at = std::string::npos, width = 0, count = 0;
  int kind = 0;  // 0 =, -1 <=, +1 >=
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '=' && text[i] != '<' && text[i] != '>') continue;
    ++count;
    at = i;
    if ((text[i] == '<' || text[i] == '>') && i + 1 < text.size() && text[i + 1] == '=') {
      kind = text[i] == '<' ? -1 : 1;
      width = 2;
      ++i;
    } else if (text[i] == '=') {
      kind = 0;
      width = 1;
    } else {
      ThrowInputError(source, field, "use <= or >= (strict < and > are not trim conditions)", text);
    }
  }
  if (count != 1) ThrowInputError(source, field, "a condition needs exactly one of =, <=, >= (LHS = RHS)", text);
  // Each side parsed alone first, so that an error names its side.
  Expression::Parse(text.substr(0, at), variables, tables, source, field + " (left side)");
  Expression::Parse(text.substr(at + width), variables, tables, source, field + " (right side)");
  PlantTrimCondition c;
  c.text = text;
  // value = lhs - rhs, built through the parser's own tree: "(lhs) - (rhs)".
  c.value = Expression::Parse("(" + text.substr(0, at) + ") - (" + text.substr(at + width) + ")", variables, tables,
                              source, field);
  const double inf = std::numeric_limits<double>::infinity();
  c.lo = kind == 1 ? 0.0 : kind == -1 ? -inf : 0.0;
  c.hi = kind == -1 ? 0.0 : kind == 1 ? inf : 0.0;
  return c;
}

template <typename Inline>
PlantTrimSpec ReadTrim(const Json& t, const NonlinearPlant& p, const std::vector<std::string>& variables,
                       const Inline& inline_all, const std::string& source) {
  internal::RequireObject(t, source, "trim");
  AllowKeys(t, {"conditions", "objective", "initial"}, source, "trim");
  PlantTrimSpec spec;
  std::size_t equalities = 0;
  if (t.contains("conditions")) {
    const Json& list = internal::RequireList(t["conditions"], source, "trim.conditions");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string field = "trim.conditions[" + std::to_string(i) + "]";
      PlantTrimCondition c = ReadCondition(internal::ReadString(list[i], source, field), variables, p.tables, source, field);
      c.value = inline_all(c.value);
      equalities += c.equality() ? 1 : 0;
      spec.conditions.push_back(std::move(c));
    }
  }
  if (equalities > p.n_inputs()) {
    ThrowInputError(source, "trim.conditions",
                    "over-determine the trim: f = 0 gives " + std::to_string(p.n_states()) + " equations and the " +
                        std::to_string(equalities) + " equalities more, for " + std::to_string(p.n_states()) +
                        " states and " + std::to_string(p.n_inputs()) + " inputs",
                    std::to_string(equalities) + " equalities");
  }
  if (t.contains("objective")) {
    spec.has_objective = true;
    spec.objective = inline_all(Expression::Parse(internal::ReadString(t["objective"], source, "trim.objective"),
                                                  variables, p.tables, source, "trim.objective"));
  }
  spec.initial.assign(p.n_states() + p.n_inputs(), 0.0);
  if (t.contains("initial")) {
    const Json& init = internal::RequireObject(t["initial"], source, "trim.initial");
    for (auto it = init.begin(); it != init.end(); ++it) {
      const std::string field = "trim.initial." + it.key();
      std::size_t index = spec.initial.size();
      for (std::size_t j = 0; j < p.n_states(); ++j) {
        if (p.states[j].name == it.key()) index = j;
      }
      for (std::size_t j = 0; j < p.n_inputs(); ++j) {
        if (p.inputs[j].name == it.key()) index = p.n_states() + j;
      }
      if (index == spec.initial.size()) ThrowInputError(source, field, "is not a state or an input");
      spec.initial[index] = internal::ReadNumber(it.value(), source, field);
    }
  }
  return spec;
}

}  // namespace

std::vector<std::string> NonlinearPlant::Variables() const {
  std::vector<std::string> v;
  for (const PlantVariable& s : states) v.push_back(s.name);
  for (const PlantVariable& u : inputs) v.push_back(u.name);
  for (const std::string& p : parameters.Names()) v.push_back(p);
  for (const std::string& c : constant_names) v.push_back(c);
  return v;
}

std::vector<double> NonlinearPlant::Point(const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                                          const Eigen::VectorXd& rho) const {
  if (static_cast<std::size_t>(x.size()) != n_states() || static_cast<std::size_t>(u.size()) != n_inputs() ||
      static_cast<std::size_t>(rho.size()) != parameters.size()) {
    throw std::invalid_argument("NonlinearPlant::Point: x, u, rho must have " + std::to_string(n_states()) + ", " +
                                std::to_string(n_inputs()) + ", " + std::to_string(parameters.size()) + " entries");
  }
  std::vector<double> p(x.data(), x.data() + x.size());
  p.insert(p.end(), u.data(), u.data() + u.size());
  p.insert(p.end(), rho.data(), rho.data() + rho.size());
  p.insert(p.end(), constant_values.begin(), constant_values.end());
  return p;
}

PlantLinearisation NonlinearPlant::Linearise(const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                                             const Eigen::VectorXd& rho) const {
  const std::vector<double> p = Point(x, u, rho);
  const auto n = static_cast<Eigen::Index>(n_states()), m = static_cast<Eigen::Index>(n_inputs()),
             q = static_cast<Eigen::Index>(n_outputs());
  PlantLinearisation l;
  l.f.resize(n);
  l.y.resize(q);
  for (Eigen::Index i = 0; i < n; ++i) l.f(i) = f[static_cast<std::size_t>(i)].Evaluate(p);
  for (Eigen::Index i = 0; i < q; ++i) l.y(i) = outputs[static_cast<std::size_t>(i)].value.Evaluate(p);
  l.A.resize(n, n);
  l.B.resize(n, m);
  l.C.resize(q, n);
  l.D.resize(q, m);
  const auto cols = static_cast<std::size_t>(n + m);
  for (Eigen::Index i = 0; i < n + q; ++i) {
    for (Eigen::Index j = 0; j < n + m; ++j) {
      const double v = jacobian[static_cast<std::size_t>(i) * cols + static_cast<std::size_t>(j)].Evaluate(p);
      if (i < n) {
        (j < n ? l.A(i, j) : l.B(i, j - n)) = v;
      } else {
        (j < n ? l.C(i - n, j) : l.D(i - n, j - n)) = v;
      }
    }
  }
  return l;
}

bool IsPlantFileText(const std::string& json_text) {
  if (internal::JsonDepth(json_text) > internal::kMaxJsonDepth) return false;
  const Json doc = Json::parse(json_text, nullptr, false);
  return doc.is_object() && doc.contains("format") && doc["format"].is_string() &&
         doc["format"].get<std::string>() == kFormat;
}

NonlinearPlant ParsePlantFile(const std::string& json_text, const std::string& source) {
  const Json doc = internal::ParseOrderedJsonText(json_text, source);
  internal::CheckFileFormat(doc, source, kFormat);
  AllowKeys(doc, {"format", "name", "parameters", "states", "inputs", "constants", "tables", "definitions", "f",
                  "outputs", "trim"},
            source, "");
  NonlinearPlant p;
  p.source = source;
  p.name = doc.contains("name") ? internal::ReadString(doc["name"], source, "name") : source;
  NameSet names;
  if (doc.contains("parameters")) {
    // The parameters by the lpv-problem/1 rules (same messages and fields).
    const Json shell{{"format", "lpv-problem/1"}, {"parameters", doc["parameters"]}, {"A", Json::array({Json::array({0})})}};
    p.parameters = ParseProblem(shell.dump(), source).model.parameters();
    for (std::size_t k = 0; k < p.parameters.size(); ++k) {
      names.Add(p.parameters[k].name(), source, "parameters[" + std::to_string(k) + "].name");
    }
  }
  p.states = ReadVariables(doc, "states", true, &names, source);
  p.inputs = ReadVariables(doc, "inputs", false, &names, source);
  if (doc.contains("constants")) {
    const Json& c = internal::RequireObject(doc["constants"], source, "constants");
    for (auto it = c.begin(); it != c.end(); ++it) {
      names.Add(it.key(), source, "constants." + it.key());
      p.constant_names.push_back(it.key());
      p.constant_values.push_back(internal::ReadNumber(it.value(), source, "constants." + it.key()));
    }
  }
  if (doc.contains("tables")) {
    const Json& t = internal::RequireObject(doc["tables"], source, "tables");
    for (auto it = t.begin(); it != t.end(); ++it) {
      names.Add(it.key(), source, "tables." + it.key());
      p.tables.push_back(ReadTable(it.key(), it.value(), source));
    }
  }
  const std::vector<std::string> base = p.Variables();
  // Definitions: parsed over the base variables and the earlier definitions
  // (appended as variables), then inlined, so that every expression ends up
  // over the base variables alone.
  std::vector<std::string> variables = base;
  std::vector<Expression> inlined;
  const auto inline_all = [&](Expression e) {
    for (std::size_t k = 0; k < inlined.size(); ++k) e = e.Substitute(base.size() + k, inlined[k]);
    return e;
  };
  if (doc.contains("definitions")) {
    const Json& defs = internal::RequireList(doc["definitions"], source, "definitions");
    for (std::size_t k = 0; k < defs.size(); ++k) {
      const std::string field = "definitions[" + std::to_string(k) + "]";
      const Json& d = internal::RequireObject(defs[k], source, field);
      AllowKeys(d, {"name", "value", "unit"}, source, field);
      const std::string name =
          internal::ReadString(internal::RequireKey(d, "name", source, field), source, field + ".name");
      names.Add(name, source, field + ".name");
      if (d.contains("unit")) internal::ReadString(d["unit"], source, field + ".unit");
      const std::string text =
          internal::ReadString(internal::RequireKey(d, "value", source, field), source, field + ".value");
      inlined.push_back(inline_all(Expression::Parse(text, variables, p.tables, source, field + ".value")));
      variables.push_back(name);
    }
  }
  if (!doc.contains("f")) ThrowInputError(source, "f", "missing required key (one expression per state)");
  const Json& f = internal::RequireList(doc["f"], source, "f");
  if (f.size() != p.states.size()) {
    ThrowInputError(source, "f", "must have one expression per state (" + std::to_string(p.states.size()) + ")",
                    std::to_string(f.size()) + " expressions");
  }
  for (std::size_t i = 0; i < f.size(); ++i) {
    const std::string field = "f[" + std::to_string(i) + "]";
    p.f.push_back(inline_all(Expression::Parse(internal::ReadString(f[i], source, field), variables, p.tables, source, field)));
  }
  if (doc.contains("outputs")) {
    const Json& list = internal::RequireList(doc["outputs"], source, "outputs");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string field = "outputs[" + std::to_string(i) + "]";
      const Json& o = internal::RequireObject(list[i], source, field);
      AllowKeys(o, {"name", "unit", "value"}, source, field);
      PlantOutput out;
      out.name = internal::ReadString(internal::RequireKey(o, "name", source, field), source, field + ".name");
      names.Add(out.name, source, field + ".name");
      if (o.contains("unit")) out.unit = internal::ReadString(o["unit"], source, field + ".unit");
      const std::string text =
          internal::ReadString(internal::RequireKey(o, "value", source, field), source, field + ".value");
      out.value = inline_all(Expression::Parse(text, variables, p.tables, source, field + ".value"));
      p.outputs.push_back(std::move(out));
    }
  }
  if (doc.contains("trim")) p.trim = ReadTrim(doc["trim"], p, variables, inline_all, source);
  const std::size_t n = p.n_states(), m = p.n_inputs();
  p.trim.initial.resize(n + m, 0.0);
  for (std::size_t i = 0; i < n + p.n_outputs(); ++i) {
    const Expression& e = i < n ? p.f[i] : p.outputs[i - n].value;
    for (std::size_t j = 0; j < n + m; ++j) p.jacobian.push_back(e.Derivative(j));
  }
  return p;
}

NonlinearPlant LoadPlantFile(const std::string& path) {
  return ParsePlantFile(ReadInputFile(path, "plant file"), path);
}

}  // namespace lpv
