// Immutable, versioned gain tables for the scheduled law
//   u = u_trim(rho) - K(rho) (x - x_trim(rho)) + K_r(rho) r        (§4, §5)
// with K (m x n), K_r (m x p), x_trim (n), u_trim (m) at every grid node.
//
// Trim and feedforward are scheduled with the gains (§5). Tables round-trip
// through JSON (format "lpv-gain-table/1"):
//   {"format": "lpv-gain-table/1", "name": ..., "version": int >= 1,
//    "grid": [{"name", "unit", "points": [...]}, ...],
//    "states": [{"name", "unit"}...], "inputs": [...], "references": [...],
//    "nodes": [{"K": [[..]], "Kr": [[..]], "x_trim": [..], "u_trim": [..]}, ...]}
// with nodes row-major over the grid (first axis slowest).
#ifndef LPV_SCHEDULE_GAIN_TABLE_H_
#define LPV_SCHEDULE_GAIN_TABLE_H_

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "lpv/model/grid.h"
#include "lpv/model/signal.h"

namespace lpv {

/// Controller data at one grid node.
struct GainNode {
  Eigen::MatrixXd K;       ///< m x n state-feedback gain (u = -K dx).
  Eigen::MatrixXd Kr;      ///< m x p reference feedforward gain.
  Eigen::VectorXd x_trim;  ///< n trim state.
  Eigen::VectorXd u_trim;  ///< m trim input.
};

class GainTable {
 public:
  /// Validates and builds a table. Throws InputError (source "gain table
  /// '<name>' v<version>", naming the field, e.g. "nodes[3].K[1][0]", and the
  /// value or size) for: version < 1, a grid without axes or with more than
  /// kMaxScheduleDims axes, no states or no inputs (references may be empty:
  /// Kr is then m x 0), a node count different from grid.size(), any size
  /// mismatch with states/inputs/references, or a non-finite entry or one
  /// of magnitude above kMaxInputMagnitude (1e100, lpv/core/input_limits.h:
  /// what Save writes, Load reads).
  GainTable(std::string name, int version, RectilinearGrid grid, SignalList states,
            SignalList inputs, SignalList references, std::vector<GainNode> nodes);

  const std::string& name() const { return name_; }
  int version() const { return version_; }
  const RectilinearGrid& grid() const { return grid_; }
  const SignalList& states() const { return states_; }
  const SignalList& inputs() const { return inputs_; }
  const SignalList& references() const { return references_; }
  std::size_t n_states() const { return states_.size(); }
  std::size_t n_inputs() const { return inputs_.size(); }
  std::size_t n_references() const { return references_.size(); }
  const std::vector<GainNode>& nodes() const { return nodes_; }
  const GainNode& node(std::size_t flat) const { return nodes_[flat]; }

  /// Packed node data for the real-time path: per node, contiguous doubles
  /// [K row-major (m*n) | Kr row-major (m*p) | x_trim (n) | u_trim (m)].
  const double* packed_node(std::size_t flat) const { return packed_.data() + flat * stride_; }
  std::size_t packed_stride() const { return stride_; }

  /// JSON text of the table (format "lpv-gain-table/1").
  std::string ToJson() const;
  /// Parses JSON text; `source` names the origin in error messages. Throws
  /// InputError for invalid JSON, a missing field, an unknown key at any
  /// level (the document, grid axes, signals, nodes: a misspelt "x_trm" is
  /// rejected as "nodes[0].x_trm: unknown key (allowed: ...)"), a wrong JSON
  /// type, a format other than "lpv-gain-table/1", a ragged matrix, and
  /// everything the constructor rejects; the message names the JSON path
  /// ("nodes[2].x_trim", "grid[0].points[1]").
  static GainTable FromJson(const std::string& text, const std::string& source = "gain table");
  /// File I/O. Throw InputError when the file cannot be read/written or is
  /// malformed; Load names the path and says when it does not exist, is a
  /// directory (not a regular file) or is empty (see ReadInputFile). Save
  /// then Load reproduces every double bit-exactly.
  static GainTable Load(const std::string& path);
  void Save(const std::string& path) const;

 private:
  std::string name_;
  int version_ = 0;
  RectilinearGrid grid_;
  SignalList states_, inputs_, references_;
  std::vector<GainNode> nodes_;
  std::vector<double> packed_;
  std::size_t stride_ = 0;
};

}  // namespace lpv

#endif  // LPV_SCHEDULE_GAIN_TABLE_H_
