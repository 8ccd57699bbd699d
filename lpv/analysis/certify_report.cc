#include "lpv/analysis/certify_report.h"

namespace lpv {

const char* CertificateGuaranteeName(CertificateGuarantee g) {
  switch (g) {
    case CertificateGuarantee::kWholeSetRefinement:
      return "whole-set (cell refinement)";
    case CertificateGuarantee::kWholeSetConvexity:
      return "whole-set (vertex convexity)";
    case CertificateGuarantee::kWholeSetPolya:
      return "whole-set (Polya coefficients)";
    case CertificateGuarantee::kWholeSetBoxPolya:
      return "whole-set (Bernstein coefficients on the box)";
    case CertificateGuarantee::kSamplesOnly:
      return "sample points only";
    case CertificateGuarantee::kNone:
      return "none";
  }
  return "none";
}

}  // namespace lpv
