#include "lpv/analysis/closed_loop.h"

#include <stdexcept>

#include "lpv/core/error.h"
#include "lpv/schedule/table_model_check.h"

namespace lpv {

MatrixFunctionPtr GainFunction(const GainTable& table) {
  std::vector<Eigen::MatrixXd> K;
  K.reserve(table.nodes().size());
  for (const GainNode& node : table.nodes()) K.push_back(node.K);
  return MakeFunction(ParameterMatrix::Gridded(table.grid(), std::move(K)), table.grid().dims());
}

MatrixFunctionPtr ClosedLoopFunction(MatrixFunctionPtr A, MatrixFunctionPtr Bu, MatrixFunctionPtr K) {
  if (!A || !Bu || !K) throw std::invalid_argument("ClosedLoopFunction: null function");
  if (A->rows() != A->cols() || Bu->rows() != A->rows() || K->rows() != Bu->cols() ||
      K->cols() != A->cols()) {
    throw std::invalid_argument("ClosedLoopFunction: sizes of A, Bu and K do not fit");
  }
  return Sum(std::move(A), Scaled(-1.0, Product(std::move(Bu), std::move(K))));
}

MatrixFunctionPtr ClosedLoopOutput(MatrixFunctionPtr C, MatrixFunctionPtr Du, MatrixFunctionPtr K) {
  if (!C || !Du || !K || Du->rows() != C->rows() || Du->cols() != K->rows() || K->cols() != C->cols()) {
    throw std::invalid_argument("ClosedLoopOutput: sizes of C, Du and K do not fit");
  }
  return Sum(std::move(C), Scaled(-1.0, Product(std::move(Du), std::move(K))));
}

MatrixFunctionPtr ClosedLoopFunction(const LpvModel& model, const GainTable& table,
                                     const std::string& model_source) {
  if (!model.has_bu()) {
    ThrowInputError(model_source, "Bu", "the closed loop needs the control input matrix Bu");
  }
  CheckTableMatchesModel(table, model, model_source);
  const std::size_t d = model.parameters().size();
  return ClosedLoopFunction(MakeFunction(model.a(), d), MakeFunction(model.bu(), d), GainFunction(table));
}

}  // namespace lpv
