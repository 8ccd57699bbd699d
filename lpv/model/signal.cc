#include "lpv/model/signal.h"

#include <set>

#include "lpv/core/error.h"

namespace lpv {

SignalList::SignalList(std::vector<Signal> signals, const std::string& what)
    : signals_(std::move(signals)) {
  std::set<std::string> seen;
  for (std::size_t i = 0; i < signals_.size(); ++i) {
    const std::string field = "[" + std::to_string(i) + "].name";
    if (signals_[i].name.empty()) ThrowInputError(what, field, "empty signal name");
    if (!seen.insert(signals_[i].name).second) {
      ThrowInputError(what, field, "duplicate signal name", "'" + signals_[i].name + "'");
    }
  }
}

SignalList SignalList::Anonymous(std::size_t n, const std::string& prefix) {
  std::vector<Signal> signals;
  signals.reserve(n);
  for (std::size_t i = 0; i < n; ++i) signals.push_back({prefix + std::to_string(i), ""});
  return SignalList(std::move(signals), prefix);
}

int SignalList::IndexOf(const std::string& name) const {
  for (std::size_t i = 0; i < signals_.size(); ++i) {
    if (signals_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

namespace {
std::string Describe(const Signal& s) {
  return "'" + s.name + "' [" + (s.unit.empty() ? std::string("no unit") : s.unit) + "]";
}
}  // namespace

void CheckCompatible(const SignalList& a, const std::string& a_source, const SignalList& b,
                     const std::string& b_source, const std::string& what) {
  if (a.size() != b.size()) {
    ThrowInputError(a_source + " vs " + b_source, what,
                    "different numbers of signals",
                    std::to_string(a.size()) + " vs " + std::to_string(b.size()));
  }
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] != b[i]) {
      ThrowInputError(a_source + " vs " + b_source, what + "[" + std::to_string(i) + "]",
                      "signals differ in name, order or unit",
                      Describe(a[i]) + " vs " + Describe(b[i]));
    }
  }
}

}  // namespace lpv
