// Linear parameter-varying model
//   dx/dt = A(rho) x + B(rho) w + Bu(rho) u,   z = C(rho) x + D(rho) w + Du(rho) u
// with named, unit-tagged states x (n), disturbances w (m_w), control inputs
// u (m_u) and performance outputs z (p), scheduled either by a ParameterSet
// (constant, polynomial and gridded matrices) or by the weights alpha of a
// unit simplex (polytopic matrices, §6.1).
#ifndef LPV_MODEL_LPV_MODEL_H_
#define LPV_MODEL_LPV_MODEL_H_

#include <cstddef>
#include <optional>
#include <string>

#include "lpv/model/parameter.h"
#include "lpv/model/parameter_matrix.h"
#include "lpv/model/signal.h"

namespace lpv {

/// Everything an LpvModel is built from. Optional members are "not given".
struct LpvModelData {
  std::string name;
  /// Scheduling parameters; must be empty for a polytopic model.
  ParameterSet parameters;
  /// n x n state matrix (required).
  ParameterMatrix a;
  /// n x m_w disturbance input, p x n output, p x m_w feedthrough, n x m_u
  /// control input, p x m_u control feedthrough to z (the control penalty of
  /// an L2 design). D needs B and C; Du needs Bu and C.
  std::optional<ParameterMatrix> b, c, d, bu, du;
  /// Bound on |d alpha_i / dt| of a polytopic model (unbounded when absent).
  std::optional<RateBound> simplex_rate;
  /// Signal names; absent lists become x0.., w0.., u0.., z0.. without units.
  std::optional<SignalList> states, disturbances, inputs, outputs;
};

/// An immutable, validated LPV model.
class LpvModel {
 public:
  /// How the matrices are scheduled.
  enum class Scheduling {
    kParameters,  ///< Functions of rho over parameters() (or LTI if all constant).
    kSimplex,     ///< At least one polytopic matrix: functions of alpha.
  };

  /// Validates and builds the model. Throws InputError with source `source`
  /// and field "A", "B", "C", "D", "Bu", "simplex_rate", "states", ... when
  ///  - A is empty or not square;
  ///  - B or Bu has not n rows, C has not n columns, D is not p x m_w or is
  ///    given without B and C, Du is not p x m_u or is given without Bu and C;
  ///  - a polynomial matrix is over a different number of parameters, or a
  ///    gridded matrix over a different grid, than `parameters` (whose
  ///    Grid() is the required one);
  ///  - polytopic matrices are mixed with polynomial/gridded ones, have
  ///    different vertex counts, or come with a non-empty parameter set;
  ///  - simplex_rate is given for a model that is not polytopic;
  ///  - a signal list has the wrong length, or disturbances/inputs/outputs
  ///    are named without B/Bu/C.
  explicit LpvModel(LpvModelData data, const std::string& source = "LPV model");

  const std::string& name() const { return data_.name; }
  Scheduling scheduling() const { return scheduling_; }
  /// Parameters (empty for a polytopic or an all-constant parameterless model).
  const ParameterSet& parameters() const { return data_.parameters; }
  /// Vertex count N of a polytopic model (0 otherwise).
  std::size_t n_vertices() const { return n_vertices_; }
  /// Rate bound on the simplex weights (unbounded unless given).
  RateBound simplex_rate() const { return data_.simplex_rate.value_or(RateBound()); }

  std::size_t n_states() const { return static_cast<std::size_t>(data_.a.rows()); }
  /// m_w (0 without B).
  std::size_t n_disturbances() const;
  /// m_u (0 without Bu).
  std::size_t n_inputs() const;
  /// p (0 without C).
  std::size_t n_outputs() const;

  const ParameterMatrix& a() const { return data_.a; }
  bool has_b() const { return data_.b.has_value(); }
  bool has_c() const { return data_.c.has_value(); }
  bool has_d() const { return data_.d.has_value(); }
  bool has_bu() const { return data_.bu.has_value(); }
  bool has_du() const { return data_.du.has_value(); }
  /// The optional matrices; each throws std::logic_error when absent.
  const ParameterMatrix& b() const;
  const ParameterMatrix& c() const;
  const ParameterMatrix& d() const;
  const ParameterMatrix& bu() const;
  const ParameterMatrix& du() const;

  /// States (n), disturbances (m_w), control inputs (m_u), outputs (p).
  const SignalList& states() const { return *data_.states; }
  const SignalList& disturbances() const { return *data_.disturbances; }
  const SignalList& inputs() const { return *data_.inputs; }
  const SignalList& outputs() const { return *data_.outputs; }

 private:
  LpvModelData data_;
  Scheduling scheduling_ = Scheduling::kParameters;
  std::size_t n_vertices_ = 0;
};

}  // namespace lpv

#endif  // LPV_MODEL_LPV_MODEL_H_
