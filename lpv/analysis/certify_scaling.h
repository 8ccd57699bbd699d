// The scale-free form of a certification and its report in the user's units
// (issue 24 items 0 and 6): every certification path (certify.h,
// simplex_lyapunov.h, box_polya.h) solves and checks the scaled problem of
// problem_scaling.h, then hands its report to FinishCertifyReport, which
//  - classifies a verified P by its condition ratio against the resolution
//    of the infeasibility certificates (feasible, or unknown and marginal;
//    certify.h's file comment);
//  - divides a verified P whose largest eigenvalue over the set is above 1
//    (the feasibility form's P >= I) by it, with the margin, so that every
//    report has P <= I and comparable margins;
//  - converts the report to the original problem: P_k = D^{-1} P_n,k D^{-1},
//    rates, margins and decay rates times sigma, frozen modes times sigma;
//  - writes the one-line summary, led by the certified decay rate.
#ifndef LPV_ANALYSIS_CERTIFY_SCALING_H_
#define LPV_ANALYSIS_CERTIFY_SCALING_H_

#include <Eigen/Core>
#include <vector>

#include "lpv/analysis/certify_options.h"
#include "lpv/analysis/certify_report.h"
#include "lpv/analysis/problem_scaling.h"
#include "lpv/model/lpv_model.h"

namespace lpv {

/// The options of the scaled problem: the decay rate divided by sigma.
CertifyOptions ScaledCertifyOptions(const CertifyOptions& options, const ProblemScaling& scaling);

/// The model in scaled form: A_n = D^{-1} A D / sigma, Bu_n = D^{-1} Bu /
/// sigma (when present), the parameters' rates and the simplex rate divided
/// by sigma; the other matrices are dropped (certification reads A only).
LpvModel ScaledStabilityModel(const LpvModel& model, const ProblemScaling& scaling);

/// The scaling of a model's A: from its vertices (polytope), or from A at
/// the product of `axes` (the sample axes) and the box corners.
ProblemScaling ModelScaling(const LpvModel& model, const std::vector<std::vector<double>>& axes);

/// The scaling of a function's samples (the points given).
ProblemScaling FunctionScaling(const MatrixFunction& A, const std::vector<Eigen::VectorXd>& points,
                               bool balance = true);

/// ||x||_2 of the P_k's scalars (upper triangles), as in the LMI problems.
double LyapunovScalarNorm(const std::vector<Eigen::MatrixXd>& P);

/// Finishes a report of the scaled problem (file comment). `options` are
/// the caller's (unscaled). Sets condition_ratio and marginal, converts the
/// figures and writes report->summary.
void FinishCertifyReport(const ProblemScaling& scaling, const CertifyOptions& options, CertifyReport* report);

/// Writes report->summary again from its fields (after they changed, e.g.
/// when a nested class's certificate is reported).
void RewriteCertifySummary(const CertifyOptions& options, CertifyReport* report);

}  // namespace lpv

#endif  // LPV_ANALYSIS_CERTIFY_SCALING_H_
