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
#include <cstdint>
#include <vector>

#include "lpv/sim/cvode_factory.h"
#include "lpv/sim/integrator.h"

namespace lpv {

/// BDF + Newton + dense direct linear solver with our own Jacobian routine
/// (CVodeSetJacFn): the plant's analytic ContinuousPlant::Jacobian when it
/// provides one, otherwise forward differences of Derivative into the dense
/// matrix. (CVODE's built-in difference-quotient Jacobian clones an N_Vector,
/// i.e. calls malloc, on every evaluation, and CVodeReInit forces one
/// evaluation per control interval.)
/// Initialize creates the SUNContext, the serial N_Vectors, the dense matrix,
/// the dense linear solver, the CVODE memory and the Jacobian workspace
/// (reused when the next plant has the same state count); Advance
/// re-initialises CVODE at t0 (CVodeReInit), sets the one-shot stop time
/// t0 + h and integrates with CV_NORMAL, accepting CV_TSTOP_RETURN or
/// CV_SUCCESS. After Initialize, Advance calls no allocator.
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
  /// CVLsJacFn: J = df/dy at (t, y) with fy = f(t, y); 0 on success, 1
  /// (recoverable: CVODE retries with a smaller step) for a non-finite entry.
  static int Jacobian(double t, N_Vector y, N_Vector fy, SUNMatrix jacobian, void* user_data,
                      N_Vector tmp1, N_Vector tmp2, N_Vector tmp3);
  /// Forward differences of the plant's Derivative into `columns` (n x n,
  /// column-major); returns false for a non-finite entry.
  bool FiniteDifferenceJacobian(double t, const double* y, const double* fy,
                                double* columns) noexcept;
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
  N_Vector weights_ = nullptr;  ///< CVODE's error weights, read for the increments.
  std::vector<double> perturbed_state_;       ///< n: y with one entry perturbed.
  std::vector<double> perturbed_derivative_;  ///< n: f at the perturbed state.
  std::uint64_t jacobian_rhs_ = 0;  ///< Derivative calls of the finite differences.
  SUNMatrix matrix_ = nullptr;
  SUNLinearSolver solver_ = nullptr;
  void* cvode_mem_ = nullptr;
  IntegratorStats stats_;
  int last_code_ = 0;
  std::array<char, 256> message_{};
};

}  // namespace lpv

#endif  // LPV_SOLVERS_CVODE_CVODE_INTEGRATOR_H_
