#include "lpv/trim/linearised_problem.h"

#include <string>
#include <vector>

#include "lpv/core/error.h"

namespace lpv {

namespace {

using Json = nlohmann::ordered_json;

Json MatrixJson(const Eigen::MatrixXd& m) {
  Json rows = Json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    Json row = Json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

Json VectorJson(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

Json Signals(const std::vector<PlantVariable>& list) {
  Json out = Json::array();
  for (const PlantVariable& v : list) out.push_back({{"name", v.name}, {"unit", v.unit}});
  return out;
}

Json ParameterJson(const Parameter& p) {
  Json j{{"name", p.name()}, {"unit", p.unit()}, {"min", p.min()}, {"max", p.max()}, {"nominal", p.nominal()}};
  const RateBound& r = p.rate();
  if (r.bounded()) {
    if (r.lower() == -r.upper()) {
      j["rate"] = r.upper();
    } else {
      j["rate"] = Json::array({r.lower(), r.upper()});
    }
  }
  j["grid"] = p.grid();
  return j;
}

bool AllFinite(const Eigen::MatrixXd& m) { return m.allFinite(); }

}  // namespace

Json LinearisedProblemJson(const NonlinearPlant& plant, const TrimReport& trims) {
  const RectilinearGrid grid = plant.parameters.Grid();
  if (trims.nodes.size() != grid.size()) {
    ThrowInputError(plant.source, "trim", "the trims do not match the plant's grid");
  }
  if (trims.converged != trims.nodes.size()) {
    ThrowInputError(plant.source, "trim",
                    "not written: " + std::to_string(trims.nodes.size() - trims.converged) + " of " +
                        std::to_string(trims.nodes.size()) +
                        " nodes have no trim (a gridded model needs every node; see the trim report)");
  }
  Json A = Json::array(), Bu = Json::array(), C = Json::array(), Du = Json::array();
  Json xs = Json::array(), us = Json::array(), ys = Json::array();
  for (std::size_t i = 0; i < trims.nodes.size(); ++i) {
    const TrimNode& t = trims.nodes[i];
    const PlantLinearisation l = plant.Linearise(t.x, t.u, t.rho);
    if (!AllFinite(l.A) || !AllFinite(l.B) || !AllFinite(l.C) || !AllFinite(l.D)) {
      ThrowInputError(plant.source, "f", "a derivative is not finite at the trim of node " + std::to_string(i));
    }
    A.push_back(MatrixJson(l.A));
    Bu.push_back(MatrixJson(l.B));
    C.push_back(MatrixJson(l.C));
    Du.push_back(MatrixJson(l.D));
    xs.push_back(VectorJson(t.x));
    us.push_back(VectorJson(t.u));
    ys.push_back(VectorJson(t.y));
  }
  Json doc;
  doc["format"] = "lpv-problem/1";
  doc["name"] = plant.name + " linearised at its trims";
  Json parameters = Json::array();
  for (const Parameter& p : plant.parameters.parameters()) parameters.push_back(ParameterJson(p));
  doc["parameters"] = parameters;
  doc["states"] = Signals(plant.states);
  doc["A"] = {{"grid", A}};
  if (plant.n_inputs() > 0) {
    doc["inputs"] = Signals(plant.inputs);
    doc["Bu"] = {{"grid", Bu}};
  }
  Json trim{{"x", xs}};
  if (plant.n_inputs() > 0) trim["u"] = us;
  if (plant.n_outputs() > 0) {
    Json outputs = Json::array();
    for (const PlantOutput& o : plant.outputs) outputs.push_back({{"name", o.name}, {"unit", o.unit}});
    doc["outputs"] = outputs;
    doc["C"] = {{"grid", C}};
    if (plant.n_inputs() > 0) doc["Du"] = {{"grid", Du}};
    trim["y"] = ys;
  }
  doc["trim"] = trim;
  doc["reference"] = {{"plant", plant.source}, {"how", "lpv trim --out: exact derivatives at the trims"},
                      {"branch", trims.branch}};
  return doc;
}

}  // namespace lpv
