#include "lpv/schedule/gain_table.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <utility>

#include <nlohmann/json.hpp>

#include "lpv/core/input_limits.h"
#include "lpv/core/internal/file_format.h"
#include "lpv/core/internal/json_text.h"
#include "lpv/core/error.h"
#include "lpv/core/input_file.h"
#include "lpv/core/internal/json_keys.h"
#include "lpv/core/internal/json_values.h"
#include "lpv/model/interpolation.h"

namespace lpv {
namespace {

constexpr const char* kFormat = "lpv-gain-table/1";

std::string SizeText(Eigen::Index rows, Eigen::Index cols) {
  return std::to_string(rows) + "x" + std::to_string(cols);
}

// Throws unless every entry of `m` is finite and at most kMaxInputMagnitude
// in magnitude, naming the first bad entry.
void CheckFinite(const std::string& source, const std::string& field, const Eigen::MatrixXd& m,
                 bool is_vector) {
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) {
      if (!std::isfinite(m(i, j))) {
        const std::string where = is_vector ? "[" + std::to_string(i) + "]"
                                            : "[" + std::to_string(i) + "][" +
                                                  std::to_string(j) + "]";
        ThrowInputError(source, field + where, "entry is not finite", FormatNumber(m(i, j)));
      }
      if (std::abs(m(i, j)) > kMaxInputMagnitude) {
        const std::string where = is_vector ? "[" + std::to_string(i) + "]"
                                            : "[" + std::to_string(i) + "][" + std::to_string(j) + "]";
        ThrowInputError(source, field + where,
                        "magnitude above " + FormatNumber(kMaxInputMagnitude) + " (change the units)",
                        FormatNumber(m(i, j)));
      }
    }
  }
}

void CheckMatrix(const std::string& source, const std::string& field, const Eigen::MatrixXd& m,
                 Eigen::Index rows, Eigen::Index cols, const std::string& meaning) {
  if (m.rows() != rows || m.cols() != cols) {
    ThrowInputError(source, field, "must be " + SizeText(rows, cols) + " (" + meaning + ")",
                    SizeText(m.rows(), m.cols()));
  }
  CheckFinite(source, field, m, false);
}

void CheckVector(const std::string& source, const std::string& field, const Eigen::VectorXd& v,
                 Eigen::Index size, const std::string& meaning) {
  if (v.size() != size) {
    ThrowInputError(source, field,
                    "must have " + std::to_string(size) + " entries (" + meaning + ")",
                    std::to_string(v.size()) + " entries");
  }
  CheckFinite(source, field, v, true);
}

// ---- JSON reading helpers: every failure names the JSON field. ----

using Json = nlohmann::json;

const Json& Member(const Json& object, const char* key, const std::string& source,
                   const std::string& field) {
  const std::string path = field.empty() ? key : field + "." + key;
  if (!object.is_object()) {
    ThrowInputError(source, field.empty() ? "(document)" : field, "expected an object",
                    object.type_name());
  }
  const auto it = object.find(key);
  if (it == object.end()) ThrowInputError(source, path, "missing field");
  return *it;
}

std::string JoinField(const std::string& field, const char* key) {
  return field.empty() ? std::string(key) : field + "." + key;
}

const Json& Array(const Json& object, const char* key, const std::string& source,
                  const std::string& field) {
  const Json& value = Member(object, key, source, field);
  if (!value.is_array()) {
    ThrowInputError(source, JoinField(field, key), "expected an array", value.type_name());
  }
  return value;
}

std::string String(const Json& object, const char* key, const std::string& source,
                   const std::string& field) {
  return internal::ReadString(Member(object, key, source, field), source, JoinField(field, key));
}

// Throws unless `value` is an object whose keys are all in `allowed`
// (`field` is its path, "" for the document).
const Json& Object(const Json& value, const std::string& source, const std::string& field,
                   const std::set<std::string>& allowed) {
  if (!value.is_object()) {
    ThrowInputError(source, field.empty() ? "(document)" : field, "expected an object",
                    value.type_name());
  }
  internal::RejectUnknownKeys(value, source, field, allowed);
  return value;
}

double Number(const Json& value, const std::string& source, const std::string& field) {
  return internal::ReadNumber(value, source, field);
}

Eigen::VectorXd ReadVector(const Json& object, const char* key, const std::string& source,
                           const std::string& field) {
  const Json& array = Array(object, key, source, field);
  const std::string path = JoinField(field, key);
  Eigen::VectorXd v(static_cast<Eigen::Index>(array.size()));
  for (std::size_t i = 0; i < array.size(); ++i) {
    v[static_cast<Eigen::Index>(i)] =
        Number(array[i], source, path + "[" + std::to_string(i) + "]");
  }
  return v;
}

Eigen::MatrixXd ReadMatrix(const Json& object, const char* key, const std::string& source,
                           const std::string& field) {
  const Json& rows = Array(object, key, source, field);
  const std::string path = JoinField(field, key);
  const std::size_t n_rows = rows.size();
  std::size_t n_cols = 0;
  for (std::size_t i = 0; i < n_rows; ++i) {
    const std::string row_path = path + "[" + std::to_string(i) + "]";
    if (!rows[i].is_array()) {
      ThrowInputError(source, row_path, "expected an array (a matrix row)", rows[i].type_name());
    }
    if (i == 0) n_cols = rows[i].size();
    if (rows[i].size() != n_cols) {
      ThrowInputError(source, row_path, "ragged matrix: row length differs from row 0",
                      std::to_string(rows[i].size()) + " vs " + std::to_string(n_cols));
    }
  }
  Eigen::MatrixXd m(static_cast<Eigen::Index>(n_rows), static_cast<Eigen::Index>(n_cols));
  for (std::size_t i = 0; i < n_rows; ++i) {
    for (std::size_t j = 0; j < n_cols; ++j) {
      m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
          Number(rows[i][j], source,
                 path + "[" + std::to_string(i) + "][" + std::to_string(j) + "]");
    }
  }
  return m;
}

SignalList ReadSignals(const Json& document, const char* key, const std::string& source) {
  const Json& array = Array(document, key, source, "");
  std::vector<Signal> signals;
  signals.reserve(array.size());
  for (std::size_t i = 0; i < array.size(); ++i) {
    const std::string field = std::string(key) + "[" + std::to_string(i) + "]";
    Object(array[i], source, field, {"name", "unit"});
    signals.push_back({String(array[i], "name", source, field),
                       String(array[i], "unit", source, field)});
  }
  return SignalList(std::move(signals), source + ": " + key);
}

Json WriteSignals(const SignalList& signals) {
  Json array = Json::array();
  for (const Signal& s : signals.signals()) array.push_back({{"name", s.name}, {"unit", s.unit}});
  return array;
}

Json WriteMatrix(const Eigen::MatrixXd& m) {
  Json rows = Json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    Json row = Json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(std::move(row));
  }
  return rows;
}

Json WriteVector(const Eigen::VectorXd& v) {
  Json array = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) array.push_back(v[i]);
  return array;
}

}  // namespace

GainTable::GainTable(std::string name, int version, RectilinearGrid grid, SignalList states,
                     SignalList inputs, SignalList references, std::vector<GainNode> nodes)
    : name_(std::move(name)),
      version_(version),
      grid_(std::move(grid)),
      states_(std::move(states)),
      inputs_(std::move(inputs)),
      references_(std::move(references)),
      nodes_(std::move(nodes)) {
  const std::string source = "gain table '" + name_ + "' v" + std::to_string(version_);
  if (version_ < 1) ThrowInputError(source, "version", "must be >= 1", std::to_string(version_));
  if (grid_.dims() == 0) ThrowInputError(source, "grid", "the grid has no axes");
  if (grid_.dims() > kMaxScheduleDims) {
    ThrowInputError(source, "grid",
                    "at most " + std::to_string(kMaxScheduleDims) + " scheduling axes",
                    std::to_string(grid_.dims()) + " axes");
  }
  if (states_.empty()) ThrowInputError(source, "states", "a gain table needs at least one state");
  if (inputs_.empty()) ThrowInputError(source, "inputs", "a gain table needs at least one input");
  if (nodes_.size() != grid_.size()) {
    ThrowInputError(source, "nodes",
                    "must have one node per grid point (" + std::to_string(grid_.size()) + ")",
                    std::to_string(nodes_.size()) + " nodes");
  }
  const auto n = static_cast<Eigen::Index>(n_states());
  const auto m = static_cast<Eigen::Index>(n_inputs());
  const auto p = static_cast<Eigen::Index>(n_references());
  for (std::size_t k = 0; k < nodes_.size(); ++k) {
    const GainNode& node = nodes_[k];
    const std::string field = "nodes[" + std::to_string(k) + "]";
    CheckMatrix(source, field + ".K", node.K, m, n, "inputs x states");
    CheckMatrix(source, field + ".Kr", node.Kr, m, p, "inputs x references");
    CheckVector(source, field + ".x_trim", node.x_trim, n, "states");
    CheckVector(source, field + ".u_trim", node.u_trim, m, "inputs");
  }
  stride_ = static_cast<std::size_t>(m * n + m * p + n + m);
  packed_.resize(stride_ * nodes_.size());
  for (std::size_t k = 0; k < nodes_.size(); ++k) {
    const GainNode& node = nodes_[k];
    double* out = packed_.data() + k * stride_;
    for (Eigen::Index i = 0; i < m; ++i) {
      for (Eigen::Index j = 0; j < n; ++j) *out++ = node.K(i, j);
    }
    for (Eigen::Index i = 0; i < m; ++i) {
      for (Eigen::Index j = 0; j < p; ++j) *out++ = node.Kr(i, j);
    }
    for (Eigen::Index i = 0; i < n; ++i) *out++ = node.x_trim[i];
    for (Eigen::Index i = 0; i < m; ++i) *out++ = node.u_trim[i];
  }
}

std::string GainTable::ToJson() const {
  Json document;
  document["format"] = kFormat;
  document["name"] = name_;
  document["version"] = version_;
  Json grid = Json::array();
  for (const GridAxis& axis : grid_.axes()) {
    grid.push_back({{"name", axis.name}, {"unit", axis.unit}, {"points", axis.points}});
  }
  document["grid"] = std::move(grid);
  document["states"] = WriteSignals(states_);
  document["inputs"] = WriteSignals(inputs_);
  document["references"] = WriteSignals(references_);
  Json nodes = Json::array();
  for (const GainNode& node : nodes_) {
    nodes.push_back({{"K", WriteMatrix(node.K)},
                     {"Kr", WriteMatrix(node.Kr)},
                     {"x_trim", WriteVector(node.x_trim)},
                     {"u_trim", WriteVector(node.u_trim)}});
  }
  document["nodes"] = std::move(nodes);
  // nlohmann writes doubles in the shortest form that parses back to the
  // same value, so Save/Load round-trips bit-exactly.
  return document.dump(2) + "\n";
}

GainTable GainTable::FromJson(const std::string& text, const std::string& source) {
  const Json document = internal::ParseOrderedJsonText(text, source);
  internal::CheckFileFormat(document, source, kFormat);
  // After the format check, so that a file of another format is reported as
  // such rather than by its first foreign key.
  internal::RejectUnknownKeys(
      document, source, "",
      {"format", "name", "version", "grid", "states", "inputs", "references", "nodes"});
  std::string name = String(document, "name", source, "");
  // An integer as every loader reads one: 2 and 2.0 (a number with a zero
  // fraction part, an integer for JSON Schema too), not 2.5 or "2".
  const std::int64_t version_value = internal::ReadInteger(Member(document, "version", source, ""), source,
                                                           "version", 1, std::numeric_limits<int>::max());

  const Json& grid_json = Array(document, "grid", source, "");
  std::vector<GridAxis> axes;
  for (std::size_t a = 0; a < grid_json.size(); ++a) {
    const std::string field = "grid[" + std::to_string(a) + "]";
    Object(grid_json[a], source, field, {"name", "unit", "points"});
    GridAxis axis;
    axis.name = String(grid_json[a], "name", source, field);
    axis.unit = String(grid_json[a], "unit", source, field);
    const Eigen::VectorXd points = ReadVector(grid_json[a], "points", source, field);
    axis.points.assign(points.data(), points.data() + points.size());
    axes.push_back(std::move(axis));
  }
  RectilinearGrid grid(std::move(axes), source + ": grid");

  SignalList states = ReadSignals(document, "states", source);
  SignalList inputs = ReadSignals(document, "inputs", source);
  SignalList references = ReadSignals(document, "references", source);

  const Json& nodes_json = Array(document, "nodes", source, "");
  std::vector<GainNode> nodes;
  nodes.reserve(nodes_json.size());
  for (std::size_t k = 0; k < nodes_json.size(); ++k) {
    const std::string field = "nodes[" + std::to_string(k) + "]";
    Object(nodes_json[k], source, field, {"K", "Kr", "x_trim", "u_trim"});
    GainNode node;
    node.K = ReadMatrix(nodes_json[k], "K", source, field);
    node.Kr = ReadMatrix(nodes_json[k], "Kr", source, field);
    node.x_trim = ReadVector(nodes_json[k], "x_trim", source, field);
    node.u_trim = ReadVector(nodes_json[k], "u_trim", source, field);
    // A Kr written for p = 0 references is a list of m empty rows.
    if (node.Kr.rows() == 0 && references.empty()) node.Kr.resize(node.K.rows(), 0);
    nodes.push_back(std::move(node));
  }
  try {
    return GainTable(std::move(name), static_cast<int>(version_value), std::move(grid),
                     std::move(states), std::move(inputs), std::move(references),
                     std::move(nodes));
  } catch (const InputError& e) {
    throw InputError(source + ": " + e.what());
  }
}

GainTable GainTable::Load(const std::string& path) {
  return FromJson(ReadInputFile(path, "gain table file"), path);
}

void GainTable::Save(const std::string& path) const {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) ThrowInputError(path, "", "cannot open gain table file for writing");
  out << ToJson();
  out.flush();
  if (!out) ThrowInputError(path, "", "error while writing gain table file");
}

}  // namespace lpv
