#include "lpv/lmi/sdpa_export.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <tuple>
#include <vector>

#include "lpv/core/error.h"

namespace lpv {
namespace {

// One nonzero of the SDPA data: F_matno, block blkno, entry (i, j), 1-based,
// i <= j.
struct SdpaEntry {
  int matno;
  int blkno;
  int i;
  int j;
  double value;
};

std::string Number(double value) {
  if (value == 0.0) return "0";  // not "-0"
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.17g", value);
  return buffer;
}

}  // namespace

void WriteSdpaSparse(const LmiProblem& problem, std::ostream& out) {
  if (problem.num_scalars() == 0) {
    ThrowInputError("SDPA export", "variables", "the problem has no decision variables");
  }
  if (problem.lmis().empty() && problem.equalities().empty()) {
    ThrowInputError("SDPA export", "constraints", "the problem has no constraint");
  }
  std::vector<SdpaEntry> entries;
  std::vector<long long> block_sizes;
  // One block per LMI: F_0 = -(constant - margin I), F_k = coefficient of x_k.
  for (const LmiConstraint& lmi : problem.lmis()) {
    const int blkno = static_cast<int>(block_sizes.size()) + 1;
    block_sizes.push_back(lmi.F.rows());
    const AffineCoefficients c = problem.Coefficients(lmi.F);
    for (Eigen::Index i = 0; i < c.constant.rows(); ++i) {
      for (Eigen::Index j = i; j < c.constant.cols(); ++j) {
        const double f0 = -(c.constant(i, j) - (i == j ? lmi.margin : 0.0));
        if (f0 != 0.0) {
          entries.push_back({0, blkno, static_cast<int>(i) + 1, static_cast<int>(j) + 1, f0});
        }
      }
    }
    for (std::size_t n = 0; n < c.scalars.size(); ++n) {
      const Eigen::SparseMatrix<double>& S = c.terms[n];
      for (int outer = 0; outer < S.outerSize(); ++outer) {
        for (Eigen::SparseMatrix<double>::InnerIterator it(S, outer); it; ++it) {
          if (it.row() > it.col()) continue;
          entries.push_back({c.scalars[n] + 1, blkno, static_cast<int>(it.row()) + 1,
                             static_cast<int>(it.col()) + 1, it.value()});
        }
      }
    }
  }
  // Every scalar equation a'x + b = 0 as the pair a'x + b >= 0 and
  // -(a'x + b) >= 0: two diagonal entries of one LP block.
  const LinearEqualities eq = problem.EqualityRows();
  if (eq.b.size() > 0) {
    const int blkno = static_cast<int>(block_sizes.size()) + 1;
    block_sizes.push_back(-2 * static_cast<long long>(eq.b.size()));
    for (Eigen::Index r = 0; r < eq.b.size(); ++r) {
      const int plus = 2 * static_cast<int>(r) + 1;
      const int minus = plus + 1;
      if (eq.b[r] != 0.0) {
        entries.push_back({0, blkno, plus, plus, -eq.b[r]});
        entries.push_back({0, blkno, minus, minus, eq.b[r]});
      }
      for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(eq.A, r); it; ++it) {
        if (it.value() == 0.0) continue;
        const int matno = static_cast<int>(it.col()) + 1;
        entries.push_back({matno, blkno, plus, plus, it.value()});
        entries.push_back({matno, blkno, minus, minus, -it.value()});
      }
    }
  }
  std::sort(entries.begin(), entries.end(), [](const SdpaEntry& a, const SdpaEntry& b) {
    return std::tie(a.matno, a.blkno, a.i, a.j) < std::tie(b.matno, b.blkno, b.i, b.j);
  });

  out << "\"lpv LMI problem: scalars " << problem.num_scalars() << ", LMI blocks "
      << problem.lmis().size() << ", equality rows " << eq.b.size() << "\n";
  out << "\"objective constant (not in the SDPA data): " << Number(problem.objective_constant())
      << "\n";
  out << problem.num_scalars() << "\n";
  out << block_sizes.size() << "\n";
  for (std::size_t b = 0; b < block_sizes.size(); ++b) {
    out << (b == 0 ? "" : " ") << block_sizes[b];
  }
  out << "\n";
  for (Eigen::Index k = 0; k < problem.objective().size(); ++k) {
    out << (k == 0 ? "" : " ") << Number(problem.objective()[k]);
  }
  out << "\n";
  for (const SdpaEntry& e : entries) {
    out << e.matno << " " << e.blkno << " " << e.i << " " << e.j << " " << Number(e.value) << "\n";
  }
}

void SaveSdpaSparse(const LmiProblem& problem, const std::string& path) {
  std::ofstream file(path);
  if (!file) ThrowInputError(path, "", "cannot open the file for writing");
  WriteSdpaSparse(problem, file);
  file.flush();
  if (!file) ThrowInputError(path, "", "cannot write the file");
}

}  // namespace lpv
