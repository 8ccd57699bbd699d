// Ipopt's application statuses: their names and what they mean for an LMI
// solve. Internal to solvers/ipopt.
#ifndef LPV_SOLVERS_IPOPT_IPOPT_STATUS_H_
#define LPV_SOLVERS_IPOPT_IPOPT_STATUS_H_

#include "lpv/lmi/lmi_solver.h"

namespace lpv::ipopt_internal {

/// Ipopt's name of an ApplicationReturnStatus ("Solve_Succeeded", ...).
const char* IpoptStatusText(int status);

/// Every Ipopt application status mapped to the library's status. The NLPs
/// posed here are always feasible (phase 1) or start strictly feasible
/// (phase 2), so Ipopt's "infeasible" and restoration failures are numerical
/// failures, never statements about the LMI; diverging iterates (possible
/// only in the pivot formulation's phase 2, which has no box) mean the
/// objective is unbounded below.
SolverStatus MapIpoptStatus(int status);

}  // namespace lpv::ipopt_internal

#endif  // LPV_SOLVERS_IPOPT_IPOPT_STATUS_H_
