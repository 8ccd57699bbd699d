// Loader of "lpv-problem/1" files (docs/formats.md): an LPV system
//   dx/dt = A(rho) x + B(rho) w + Bu(rho) u,   z = C(rho) x + D(rho) w + Du(rho) u.
//
// Accepted document (a JSON object; every other top-level key is rejected
// with its name, so that a misspelt "Bu" or "parameter" cannot be silently
// ignored; duplicate keys anywhere are rejected too):
//   "format":       "lpv-problem/1"                              (required)
//   "name":         string                                      (default: the source)
//   "parameters":   [{"name": string (no '*', no whitespace, not "1"),
//                     "unit": string (optional, extension),
//                     "min": number, "max": number  (finite, min < max),
//                     "nominal": number (default (min+max)/2, inside [min, max]),
//                     "rate": nu >= 0 | [lo, hi] with lo <= hi | 0 | "unbounded"
//                             (default "unbounded"; nu = 0 means time-invariant),
//                     "grid": [strictly increasing numbers inside [min, max]]
//                             (optional; default [min, max])}, ...]
//                   Unknown keys inside a parameter are rejected as well.
//   "A":            matrix (required, n x n)
//   "B", "C", "D", "Bu": matrices (optional; n x m_w, p x n, p x m_w, n x m_u;
//                   D needs B and C)
//   "Du" (extension, optional): p x m_u matrix, the control's feedthrough to
//                   z (the control penalty of `lpv synthesize --l2`); needs
//                   Bu and C
//   "simplex_rate": number >= 0 bounding |d alpha_i/dt| (polytopic models only)
//   "reference" (extension, optional): a JSON object, kept as text in
//                                         LpvProblem::reference (catalog
//                                         citations and published numbers)
//   "states", "disturbances", "inputs", "outputs" (extension, optional):
//                   [{"name": string, "unit": string (optional)}, ...] naming
//                   x (n), w (columns of B), u (columns of Bu), z (rows of C);
//                   absent lists become x0.., w0.., u0.., z0... Names must be
//                   non-empty and unique within a list.
// A matrix is one of
//   [[row], ...]                          constant: a non-empty list of
//                                         non-empty rows of equal length;
//   {"affine": {"1": M, "rho": M, "th1*th3": M, "rho*rho": M, ...}}
//                                         polynomial; "1" the constant term,
//                                         otherwise known parameter names
//                                         joined by '*' (spaces around a name
//                                         are ignored); each monomial once;
//   {"vertices": [M1, ..., MN]}           polytope over the unit simplex
//                                         (N >= 1; then the file has no
//                                         "parameters", and no matrix may be
//                                         affine or gridded);
//   {"grid": [M, ...]}                    one matrix per point of the
//                                         parameters' grid, row-major, first
//                                         parameter slowest.
// Entries are finite JSON numbers. Strings such as "NaN", "nan", "inf" used as
// entries are rejected as non-finite; numbers that overflow a double
// (1e999) are rejected with the path where they occur.
//
// Every violation throws InputError "<source>: <field path>: <problem> (got
// <value>)" with paths such as "parameters[0].grid[2]", "A.affine.rho[1]",
// "B.vertices[1][0][2]". Invalid JSON text is reported with the line and
// column of nlohmann-json's parse error.
#ifndef LPV_MODEL_PROBLEM_FILE_H_
#define LPV_MODEL_PROBLEM_FILE_H_

#include <string>

#include "lpv/model/lpv_model.h"

namespace lpv {

/// A loaded problem: the validated model (model.name() is the problem name)
/// and where it came from.
/// The operating points a gridded model was linearised about (the optional
/// "trim" key, written by `lpv trim --out`): one vector per point of the
/// parameters' grid, first parameter slowest.
struct ProblemTrim {
  std::vector<Eigen::VectorXd> x;  ///< n_states entries each
  std::vector<Eigen::VectorXd> u;  ///< n_inputs (columns of Bu) entries each
  std::vector<Eigen::VectorXd> y;  ///< n_outputs (rows of C) entries each; empty without C
  bool empty() const { return x.empty(); }
};

struct LpvProblem {
  /// The file path or the `source` passed to ParseProblem.
  std::string source;
  LpvModel model;
  /// The optional top-level "reference" object as JSON text (empty when
  /// absent): where a catalog problem comes from and its published numbers;
  /// free-form, not interpreted by the loader.
  std::string reference;
  ProblemTrim trim;  ///< empty unless the file has "trim"
};

/// Parses and validates an lpv-problem/1 document. `source` names the origin
/// in error messages (usually the file path). Throws InputError for any
/// violation of the format (see above).
LpvProblem ParseProblem(const std::string& json_text, const std::string& source);

/// Reads `path` and parses it with ParseProblem(text, path). Throws
/// InputError when the file cannot be read (the message names the path and
/// says when it does not exist, is a directory rather than a regular file,
/// or is empty; see ReadInputFile) or is malformed.
LpvProblem LoadProblemFile(const std::string& path);

}  // namespace lpv

#endif  // LPV_MODEL_PROBLEM_FILE_H_
