// CVODE (SUNDIALS 6.4.1) adapter of the lpv Integrator interface. Internal to
// the library: users reach it through lpv/sim/cvode_factory.h, so no SUNDIALS
// header appears in a public lpv/ header.
#ifndef LPV_SOLVERS_CVODE_CVODE_INTEGRATOR_H_
#define LPV_SOLVERS_CVODE_CVODE_INTEGRATOR_H_

#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>

#include <array>
#include <vector>

#include "lpv/sim/cvode_factory.h"
#include "lpv/sim/integrator.h"

namespace lpv {

/// BDF + Newton + dense direct linear solver (difference-quotient Jacobian).
/// Initialize creates the SUNContext, the serial N_Vector, the dense matrix,
/// the dense linear solver and the CVODE memory (reused when the next plant
/// has the same state count); Advance re-initialises CVODE at t0
/// (CVodeReInit), sets the one-shot stop time t0 + h and integrates with
/// CV_NORMAL, accepting CV_TSTOP_RETURN or CV_SUCCESS.
class CvodeIntegrator final : public Integrator {
 public:
  /// Throws InputError when !options.IsValid().
  explicit CvodeIntegrator(CvodeOptions options);
  ~CvodeIntegrator() override;
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  const char* name() const noexcept override { return "cvode"; }
  /// Throws InputError for a plant with no states; std::runtime_error when
  /// SUNDIALS cannot create its objects (out of memory).
  void Initialize(const ContinuousPlant& plant) override;
  IntegrationStatus Advance(double t0, double h, const double* u, const double* p,
                            double* x) noexcept override;
  IntegratorStats stats() const noexcept override { return stats_; }
  int last_solver_code() const noexcept override { return last_code_; }
  const char* last_solver_message() const noexcept override { return message_.data(); }

  const CvodeOptions& options() const { return options_; }

 private:
  static int Rhs(double t, N_Vector y, N_Vector ydot, void* user_data);
  static void ErrorHandler(int error_code, const char* module, const char* function, char* msg,
                           void* user_data);
  void Free() noexcept;

  CvodeOptions options_;
  const ContinuousPlant* plant_ = nullptr;
  std::size_t n_ = 0;
  std::vector<double> held_u_;
  std::vector<double> held_p_;
  SUNContext context_ = nullptr;
  N_Vector y_ = nullptr;
  SUNMatrix matrix_ = nullptr;
  SUNLinearSolver solver_ = nullptr;
  void* cvode_mem_ = nullptr;
  IntegratorStats stats_;
  int last_code_ = 0;
  std::array<char, 256> message_{};
};

}  // namespace lpv

#endif  // LPV_SOLVERS_CVODE_CVODE_INTEGRATOR_H_
