// Scalar signals of time for verification campaigns (§9.2): schedules,
// reference commands and disturbances, from a JSON description.
//
// Forms (times in s, rates in units per s):
//   3.5                                   a constant
//   {"type": "constant", "value": v}
//   {"type": "step", "at": t0, "from": a, "to": b}            (from defaults to 0)
//   {"type": "ramp", "from": a, "to": b, "start": t0, "rate": nu}
//   {"type": "reversal", "from": a, "to": b, "start": t0, "rate": nu, "hold": h}
//        a ramp a -> b at nu, h s at b, and the ramp back to a
//   {"type": "sine", "amplitude": A, "frequency": w, "offset": c, "phase": p}   (w in rad/s)
//   {"type": "noisy", "center": c, "amplitude": A, "rate": nu, "segment": T, "seed": s}
//        a random piecewise-linear path inside [c - A, c + A] moving at
//        exactly nu (the maximum admissible rate) towards uniformly drawn
//        targets, T s between targets on average; deterministic for its seed
//   {"type": NAME}                        a signal registered under NAME by the
//        program (RegisterTimeSignal; the lesson's "lesson_schedule" and
//        "lesson_reference", §10, by lpv::lesson::RegisterLesson)
//   {"type": "sum", "terms": [signal, ...]}
// Events() lists the times where the signal changes abruptly or starts to
// move (step times, ramp starts and ends), from which campaigns measure
// recovery times.
#ifndef LPV_CAMPAIGN_TIME_SIGNAL_H_
#define LPV_CAMPAIGN_TIME_SIGNAL_H_

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace lpv {

/// Registers a named signal f(t) [its units; t in s] with the times where
/// it changes abruptly, for {"type": name} (replacing one of that name).
/// Throws std::invalid_argument for a built-in type's name or an empty one.
/// Register before parsing (campaign_plant.h: thread safety).
void RegisterTimeSignal(const std::string& name, std::function<double(double)> f, std::vector<double> events = {});

class TimeSignal {
 public:
  /// The zero signal.
  TimeSignal();
  /// Parses a description (above). `seed` seeds a noisy signal that gives
  /// no "seed" of its own. Throws InputError (source, field) naming the
  /// offending entry: an unknown type, a missing or non-finite number, a
  /// rate <= 0, a negative duration.
  static TimeSignal Parse(const nlohmann::json& spec, const std::string& source, const std::string& field,
                          std::uint64_t seed = 1);
  static TimeSignal Constant(double value);

  double Evaluate(double t) const { return f_(t); }
  const std::vector<double>& Events() const { return events_; }

 private:
  std::function<double(double)> f_;
  std::vector<double> events_;
};

}  // namespace lpv

#endif  // LPV_CAMPAIGN_TIME_SIGNAL_H_
