// Named, unit-tagged signals (states, inputs, outputs, references, parameters).
//
// §2 of the lesson: all local models and tables must use the same ordering,
// names, units and signs; interpolating incompatible coordinates yields a
// smooth but meaningless controller. SignalList carries that identity so that
// combining two objects can be checked (CheckCompatible) and rejected.
#ifndef LPV_MODEL_SIGNAL_H_
#define LPV_MODEL_SIGNAL_H_

#include <cstddef>
#include <string>
#include <vector>

namespace lpv {

/// One scalar signal: a name unique within its list and a unit string
/// ("rad", "m/s", "1" for dimensionless, "" when not given).
struct Signal {
  std::string name;
  std::string unit;
  bool operator==(const Signal& other) const { return name == other.name && unit == other.unit; }
  bool operator!=(const Signal& other) const { return !(*this == other); }
};

/// An ordered list of signals with unique, non-empty names.
class SignalList {
 public:
  SignalList() = default;
  /// Throws InputError (source `what`) for an empty or duplicate name.
  explicit SignalList(std::vector<Signal> signals, const std::string& what = "signal list");
  /// `n` signals named prefix0, prefix1, ... with an empty unit.
  static SignalList Anonymous(std::size_t n, const std::string& prefix);

  std::size_t size() const { return signals_.size(); }
  bool empty() const { return signals_.empty(); }
  const Signal& operator[](std::size_t i) const { return signals_[i]; }
  const std::vector<Signal>& signals() const { return signals_; }
  /// Index of `name`, or -1 if absent.
  int IndexOf(const std::string& name) const;

  bool operator==(const SignalList& other) const { return signals_ == other.signals_; }
  bool operator!=(const SignalList& other) const { return !(*this == other); }

 private:
  std::vector<Signal> signals_;
};

/// Throws InputError unless `a` and `b` have the same length, order, names and
/// units. `what` names the role ("states"), `a_source`/`b_source` the objects.
/// The message names the first position that differs and both values.
void CheckCompatible(const SignalList& a, const std::string& a_source, const SignalList& b,
                     const std::string& b_source, const std::string& what);

}  // namespace lpv

#endif  // LPV_MODEL_SIGNAL_H_
