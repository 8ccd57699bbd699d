// Export of an LmiProblem to the SDPA sparse format (.dat-s), so that any SDP
// solver (csdp, sdpa, ...) can cross-check a problem.
//
// SDPA's primal form is: minimise c'x subject to sum_k x_k F_k - F_0 >= 0
// (block diagonal). Mapping: x = the problem's scalars, c = objective();
// each LMI F(x) >= margin I is one block with F_0 = -(constant - margin I);
// each equality row a'x + b = 0 becomes the pair a'x + b >= 0, -(a'x + b) >= 0
// in one diagonal (LP) block. The objective constant is written as a comment.
#ifndef LPV_LMI_SDPA_EXPORT_H_
#define LPV_LMI_SDPA_EXPORT_H_

#include <ostream>
#include <string>

#include "lpv/lmi/lmi_problem.h"

namespace lpv {

/// Writes `problem` in SDPA sparse format (entries with 17 significant
/// digits, upper triangles only). Throws InputError for a problem with no
/// decision variables or no constraint.
void WriteSdpaSparse(const LmiProblem& problem, std::ostream& out);
/// Writes to a file; throws InputError when it cannot be written.
void SaveSdpaSparse(const LmiProblem& problem, const std::string& path);

}  // namespace lpv

#endif  // LPV_LMI_SDPA_EXPORT_H_
