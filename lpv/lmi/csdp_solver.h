// The CSDP backend (solvers/csdp, through Debian's libsdp-dev): the second
// opinion for the Ipopt backend in tests and the peer in benchmarks.
#ifndef LPV_LMI_CSDP_SOLVER_H_
#define LPV_LMI_CSDP_SOLVER_H_

#include <memory>

#include "lpv/lmi/lmi_solver.h"

namespace lpv {

/// A CSDP-backed LmiSolver. The problem is posed as CSDP's dual form
/// (y = x, Z = blockdiag of the LMIs' F(x) - margin I); the primal matrices X
/// are returned as lmi_duals. Every LMI is handed to CSDP: no constraint
/// generation by default, so that the second opinion does not share the
/// product's constraint-generation layer (measured with it:
/// docs/benchmarks.md, "Constraint generation as a layer"); for it, wrap it:
/// MakeConstraintGenerationSolver(MakeCsdpSolver()) (constraint_generation.h).
std::unique_ptr<LmiSolver> MakeCsdpSolver();

}  // namespace lpv

#endif  // LPV_LMI_CSDP_SOLVER_H_
