#include "lpv/core/internal/file_format.h"

#include <utility>

namespace lpv::internal {

namespace {

struct KnownFormat {
  const char* tag;
  const char* what;   // "an LPV model"
  const char* where;  // how it is given to lpv
};

constexpr KnownFormat kKnown[] = {
    {"lpv-problem/1", "an LPV model", "give it as the FILE of validate, certify, gain, synthesize, ..."},
    {"lpv-nonlinear/1", "a nonlinear plant", "give it as the FILE of validate, falsify, campaign models, ..."},
    {"lpv-gain-table/1", "a gain table", "give it with --table next to its model, or to lpv validate"},
    {"lpv-campaign/1", "a verification campaign", "run it with lpv campaign"},
    {"lpv-campaign-results/1", "campaign results", "merge them with lpv campaign merge"},
    {"lpv-evidence/1", "an evidence document", "check it with lpv verify DIR"},
};

}  // namespace

std::string FileFormatDescription(const std::string& format) {
  for (const KnownFormat& k : kKnown) {
    if (format == k.tag) return k.what;
  }
  return "";
}

void ThrowWrongFileFormat(const std::string& source, const std::string& found, const std::string& expected) {
  const std::string wanted = FileFormatDescription(expected);
  const std::string wanted_text = "\"" + expected + "\"" + (wanted.empty() ? "" : " (" + wanted + ")");
  for (const KnownFormat& k : kKnown) {
    if (found == k.tag) {
      ThrowInputError(source, "format",
                      std::string("this file is ") + k.what + " (\"" + k.tag + "\"), not " + wanted_text + "; " +
                          k.where);
    }
  }
  ThrowInputError(source, "format", "unsupported format (expected " + wanted_text + ")", "\"" + found + "\"");
}

}  // namespace lpv::internal
