#include "lpv/model/lpv_model.h"

#include <stdexcept>
#include <utility>
#include <vector>

#include "lpv/core/error.h"

namespace lpv {

namespace {

std::string SizeText(const ParameterMatrix& m) {
  return std::to_string(m.rows()) + "x" + std::to_string(m.cols());
}

std::string Count(Eigen::Index n, const char* what) { return std::to_string(n) + " " + what; }

struct NamedMatrix {
  const char* field;
  const ParameterMatrix* matrix;
};

// Checks one matrix against the scheduling description.
void CheckScheduling(const NamedMatrix& m, const ParameterSet& parameters,
                     const std::string& source) {
  const ParameterMatrix& pm = *m.matrix;
  switch (pm.form()) {
    case ParameterMatrix::Form::kConstant:
    case ParameterMatrix::Form::kPolytopic:
      return;
    case ParameterMatrix::Form::kPolynomial:
      if (pm.n_parameters() != parameters.size()) {
        ThrowInputError(source, m.field,
                        "polynomial over " + std::to_string(pm.n_parameters()) +
                            " parameters, the model has " + std::to_string(parameters.size()),
                        std::to_string(pm.n_parameters()));
      }
      return;
    case ParameterMatrix::Form::kGridded:
      break;
  }
  if (parameters.empty()) {
    ThrowInputError(source, m.field, "a gridded matrix needs parameters");
  }
  const RectilinearGrid expected = parameters.Grid();
  if (pm.grid() != expected) {
    ThrowInputError(
        source, m.field + std::string(".grid"),
        "grid differs from the parameters' grid (" + std::to_string(expected.size()) + " points)",
        std::to_string(pm.grid().size()) + " points");
  }
  if (pm.matrices().size() != expected.size()) {
    ThrowInputError(source, m.field + std::string(".grid"),
                    "expected one matrix per grid point (" + std::to_string(expected.size()) + ")",
                    std::to_string(pm.matrices().size()));
  }
}

SignalList CheckedSignals(const std::optional<SignalList>& given, std::size_t n,
                          const std::string& prefix, const std::string& source,
                          const std::string& field, const std::string& size_origin) {
  if (!given.has_value()) return SignalList::Anonymous(n, prefix);
  if (given->size() != n) {
    ThrowInputError(source, field,
                    "expected " + std::to_string(n) + " entries (" + size_origin + ")",
                    std::to_string(given->size()) + " entries");
  }
  return *given;
}

}  // namespace

LpvModel::LpvModel(LpvModelData data, const std::string& source) : data_(std::move(data)) {
  const ParameterMatrix& a = data_.a;
  if (a.rows() == 0 || a.cols() == 0) ThrowInputError(source, "A", "A is empty", SizeText(a));
  if (a.rows() != a.cols()) ThrowInputError(source, "A", "A must be square", SizeText(a));
  const Eigen::Index n = a.rows();

  std::vector<NamedMatrix> all = {{"A", &data_.a}};
  if (data_.b) all.push_back({"B", &*data_.b});
  if (data_.c) all.push_back({"C", &*data_.c});
  if (data_.d) all.push_back({"D", &*data_.d});
  if (data_.bu) all.push_back({"Bu", &*data_.bu});
  if (data_.du) all.push_back({"Du", &*data_.du});

  // Sizes.
  if (data_.b && data_.b->rows() != n) {
    ThrowInputError(source, "B", "B must have " + Count(n, "rows (the number of states, from A)"),
                    SizeText(*data_.b));
  }
  if (data_.bu && data_.bu->rows() != n) {
    ThrowInputError(source, "Bu", "Bu must have " + Count(n, "rows (the number of states, from A)"),
                    SizeText(*data_.bu));
  }
  if (data_.c && data_.c->cols() != n) {
    ThrowInputError(source, "C",
                    "C must have " + Count(n, "columns (the number of states, from A)"),
                    SizeText(*data_.c));
  }
  if (data_.d) {
    if (!data_.b) ThrowInputError(source, "D", "D is given without B (D maps the inputs w of B)");
    if (!data_.c) ThrowInputError(source, "D", "D is given without C (D feeds the outputs z of C)");
    if (data_.d->rows() != data_.c->rows() || data_.d->cols() != data_.b->cols()) {
      ThrowInputError(source, "D",
                      "D must be " + std::to_string(data_.c->rows()) + "x" +
                          std::to_string(data_.b->cols()) + " (rows of C x columns of B)",
                      SizeText(*data_.d));
    }
  }

  if (data_.du) {
    if (!data_.bu) ThrowInputError(source, "Du", "Du is given without Bu (Du maps the control inputs u of Bu)");
    if (!data_.c) ThrowInputError(source, "Du", "Du is given without C (Du feeds the outputs z of C)");
    if (data_.du->rows() != data_.c->rows() || data_.du->cols() != data_.bu->cols()) {
      ThrowInputError(source, "Du",
                      "Du must be " + std::to_string(data_.c->rows()) + "x" +
                          std::to_string(data_.bu->cols()) + " (rows of C x columns of Bu)",
                      SizeText(*data_.du));
    }
  }

  // One scheduling description for all matrices.
  const NamedMatrix* first_polytope = nullptr;
  const NamedMatrix* first_parametric = nullptr;
  for (const NamedMatrix& m : all) {
    const ParameterMatrix::Form form = m.matrix->form();
    if (form == ParameterMatrix::Form::kPolytopic) {
      if (first_polytope == nullptr) {
        first_polytope = &m;
      } else if (m.matrix->n_vertices() != first_polytope->matrix->n_vertices()) {
        ThrowInputError(source, std::string(m.field) + ".vertices",
                        "vertex count differs from " + std::string(first_polytope->field) + " (" +
                            std::to_string(first_polytope->matrix->n_vertices()) + " vertices)",
                        std::to_string(m.matrix->n_vertices()) + " vertices");
      }
    } else if (form != ParameterMatrix::Form::kConstant && first_parametric == nullptr) {
      first_parametric = &m;
    }
  }
  if (first_polytope != nullptr) {
    if (first_parametric != nullptr) {
      ThrowInputError(source, first_parametric->field,
                      "a " + std::string(FormName(first_parametric->matrix->form())) +
                          " matrix cannot be combined with the polytopic " + first_polytope->field +
                          " (simplex weights are not parameters)",
                      FormName(first_parametric->matrix->form()));
    }
    if (!data_.parameters.empty()) {
      ThrowInputError(source, "parameters",
                      "a polytopic model has no parameters (it is scheduled by simplex weights)",
                      std::to_string(data_.parameters.size()) + " parameters");
    }
    if (first_polytope->matrix->n_vertices() < 2) {
      // One vertex: the weight is 1 for ever, a constant model; every
      // simplex analysis (rate vertices, Polya) is of N >= 2 weights.
      ThrowInputError(source, std::string(first_polytope->field) + ".vertices",
                      "a polytope needs at least 2 vertices (one vertex is a constant matrix: give it as a plain "
                      "matrix with \"parameters\": [])",
                      "1 vertex");
    }
    scheduling_ = Scheduling::kSimplex;
    n_vertices_ = first_polytope->matrix->n_vertices();
  } else if (data_.simplex_rate.has_value()) {
    ThrowInputError(source, "simplex_rate", "simplex_rate is only for polytopic models",
                    data_.simplex_rate->ToString());
  }
  for (const NamedMatrix& m : all) CheckScheduling(m, data_.parameters, source);

  // Signals.
  data_.states = CheckedSignals(data_.states, static_cast<std::size_t>(n), "x", source, "states",
                                "the number of states, from A");
  const auto reject_without = [&source](const std::optional<SignalList>& list, bool has_matrix,
                                        const char* field, const char* matrix) {
    if (!has_matrix && list && !list->empty()) {
      ThrowInputError(source, field, std::string(field) + " are given without " + matrix,
                      std::to_string(list->size()) + " entries");
    }
  };
  reject_without(data_.disturbances, data_.b.has_value(), "disturbances", "B");
  reject_without(data_.inputs, data_.bu.has_value(), "inputs", "Bu");
  reject_without(data_.outputs, data_.c.has_value(), "outputs", "C");
  data_.disturbances = CheckedSignals(data_.disturbances, n_disturbances(), "w", source,
                                      "disturbances", "the columns of B");
  data_.inputs =
      CheckedSignals(data_.inputs, n_inputs(), "u", source, "inputs", "the columns of Bu");
  data_.outputs =
      CheckedSignals(data_.outputs, n_outputs(), "z", source, "outputs", "the rows of C");
}

std::size_t LpvModel::n_disturbances() const {
  return data_.b ? static_cast<std::size_t>(data_.b->cols()) : 0;
}
std::size_t LpvModel::n_inputs() const {
  return data_.bu ? static_cast<std::size_t>(data_.bu->cols()) : 0;
}
std::size_t LpvModel::n_outputs() const {
  return data_.c ? static_cast<std::size_t>(data_.c->rows()) : 0;
}

namespace {
const ParameterMatrix& Required(const std::optional<ParameterMatrix>& m, const char* name) {
  if (!m) throw std::logic_error(std::string("LpvModel: the model has no ") + name);
  return *m;
}
}  // namespace

const ParameterMatrix& LpvModel::b() const { return Required(data_.b, "B"); }
const ParameterMatrix& LpvModel::c() const { return Required(data_.c, "C"); }
const ParameterMatrix& LpvModel::d() const { return Required(data_.d, "D"); }
const ParameterMatrix& LpvModel::bu() const { return Required(data_.bu, "Bu"); }
const ParameterMatrix& LpvModel::du() const { return Required(data_.du, "Du"); }

}  // namespace lpv
