// JSON form of a CertifyReport (the keys of `lpv certify --json`, docs/formats.md,
// and the certificate part of an evidence package).
#ifndef LPV_ANALYSIS_CERTIFY_JSON_H_
#define LPV_ANALYSIS_CERTIFY_JSON_H_

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <vector>

#include "lpv/analysis/certify.h"

namespace lpv {

/// A matrix as a list of rows (numbers in full precision).
nlohmann::ordered_json MatrixJson(const Eigen::MatrixXd& m);
/// A vector as a list.
nlohmann::ordered_json VectorJson(const Eigen::VectorXd& v);
/// x, or null when it is not finite (JSON has no NaN or infinity).
nlohmann::ordered_json NumberOrNull(double x);

/// The scaling of a report: {"time_scale", "state_scale", "reference_rate"}.
nlohmann::ordered_json ScalingJson(const ProblemScaling& scaling);

/// The report as one object with the keys
///   "verdict" (feasible | infeasible | unknown), "certified_decay_rate"
///   [1/s] (the figure to compare; 0 unless feasible), "scale_free_margin"
///   (its ratio to A's reference rate), "margin" (> 0 when feasible; see
///   CertifyReport::margin), "frozen" (stable | unstable), "guarantee",
///   "lyapunov", "decay", "marginal" (bool), "condition_ratio" (of a
///   verified P; null otherwise), "marginal_decay_rate" (marginal only),
///   "scaling" (ScalingJson), "p_min",
///   "p_max", "lmi_margin" (t* of the last margin solve; null when none),
///   "rounds", "solves", "solver", "solver_status", "solve_seconds",
///   "samples" (count), "rate_vertices" (list of rate vectors),
///   "whole_set" {"outcome", "cells", "certified_cells", "summary"},
///   "frozen_check" {"points", "subdivisions", "worst_abscissa" {"label",
///   "rho", "spectral_abscissa", "min_damping"}, "worst_damping" {...},
///   "unstable" [labels]},
///   "certificate" (feasible or marginal) {"basis": [exponent vectors], "offset",
///   "scale", "P": [matrices], and for a polytope whose rate term is bounded
///   by slack matrices "rate_slack": {"nu", "Q": [matrices], "Z": [matrices], "X": [[matrices]
///   per vertex]}}, "infeasibility_radius" (infeasible only: the
///   certificate excludes every P of the class, scaled to P >= I and
///   -Vdot >= I at the samples, with coefficients of norm below it),
///   "note" (what an unknown or infeasible verdict rests on, when known),
///   "lmi_check" (the verdict summary),
///   "summary".
/// `decay` is the requested decay rate alpha.
/// A certificate P(rho) = sum_k phi_k(rho) P_k of `basis`: "basis"
/// (exponents), "functions", "mix", "shift" and "P_user_form" for user basis
/// functions, "offset", "scale", "P" (what ReadEvidence reads back).
nlohmann::ordered_json CertificateJson(const LyapunovBasis& basis, const std::vector<Eigen::MatrixXd>& P);

nlohmann::ordered_json CertifyReportJson(const CertifyReport& report, double decay);

}  // namespace lpv

#endif  // LPV_ANALYSIS_CERTIFY_JSON_H_
