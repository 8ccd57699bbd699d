#include "lpv/campaign/time_signal.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <stdexcept>
#include <optional>
#include <random>
#include <set>

#include "lpv/campaign/campaign.h"
#include "lpv/core/error.h"
#include "lpv/core/internal/json_keys.h"
#include "lpv/core/internal/json_text.h"
#include "lpv/core/internal/json_values.h"
#include "lpv/core/internal/named_registry.h"

namespace lpv {

namespace {

struct RegisteredSignal {
  std::function<double(double)> f;
  std::vector<double> events;
};

internal::NamedRegistry<RegisteredSignal>& SignalRegistry() {
  static internal::NamedRegistry<RegisteredSignal> registry;
  return registry;
}

const RegisteredSignal* FindRegisteredSignal(const std::string& name) { return SignalRegistry().Find(name); }

std::vector<std::string> RegisteredSignalNames() { return SignalRegistry().Names(); }

double Number(const nlohmann::json& spec, const char* key, const std::string& source, const std::string& field,
              std::optional<double> fallback = std::nullopt) {
  if (!spec.contains(key)) {
    if (fallback) return *fallback;
    ThrowInputError(source, field + "." + key, "is required");
  }
  return internal::ReadNumber(spec.at(key), source, field + "." + key);
}

// The keys of each signal type: any other key (a misspelt "hld") is refused.
const std::set<std::string>& SignalKeys(const std::string& type) {
  static const std::map<std::string, std::set<std::string>> keys = {
      {"constant", {"type", "value"}},
      {"step", {"type", "at", "from", "to"}},
      {"ramp", {"type", "from", "to", "start", "rate"}},
      {"reversal", {"type", "from", "to", "start", "rate", "hold"}},
      {"sine", {"type", "amplitude", "frequency", "offset", "phase"}},
      {"noisy", {"type", "center", "amplitude", "rate", "segment", "duration", "seed"}},
      {"sum", {"type", "terms"}}};
  // A registered signal (RegisterTimeSignal) takes no parameters; an
  // unknown type is refused below, naming the known ones.
  static const std::set<std::string> registered = {"type"};
  static const std::set<std::string> none;
  const auto it = keys.find(type);
  if (it != keys.end()) return it->second;
  return FindRegisteredSignal(type) != nullptr ? registered : none;
}

// Piecewise-linear interpolation through (times, values), constant outside.
double Interpolate(const std::vector<double>& t, const std::vector<double>& v, double x) {
  if (x <= t.front()) return v.front();
  if (x >= t.back()) return v.back();
  const auto it = std::upper_bound(t.begin(), t.end(), x);
  const std::size_t k = static_cast<std::size_t>(it - t.begin());
  const double s = (x - t[k - 1]) / (t[k] - t[k - 1]);
  return v[k - 1] + s * (v[k] - v[k - 1]);
}

}  // namespace

TimeSignal::TimeSignal() : f_([](double) { return 0.0; }) {}

TimeSignal TimeSignal::Constant(double value) {
  TimeSignal s;
  s.f_ = [value](double) { return value; };
  return s;
}

void RegisterTimeSignal(const std::string& name, std::function<double(double)> f, std::vector<double> events) {
  for (const char* builtin : {"constant", "step", "ramp", "reversal", "sine", "noisy", "sum"}) {
    if (name == builtin) throw std::invalid_argument("RegisterTimeSignal: '" + name + "' is a built-in signal type");
  }
  if (name.empty() || !f) throw std::invalid_argument("RegisterTimeSignal: a signal needs a name and a function");
  SignalRegistry().Put(name, RegisteredSignal{std::move(f), std::move(events)});
}

TimeSignal TimeSignal::Parse(const nlohmann::json& spec, const std::string& source, const std::string& field,
                             std::uint64_t seed) {
  if (spec.is_number()) return Constant(internal::ReadNumber(spec, source, field));
  if (!spec.is_object() || !spec.contains("type") || !spec.at("type").is_string()) {
    ThrowInputError(source, field, "a signal is a number or an object with a \"type\"", internal::QuoteJson(spec));
  }
  const std::string type = spec.at("type").get<std::string>();
  // An unknown type is reported below, by its "type"; a known one's keys first.
  if (!SignalKeys(type).empty()) internal::RejectUnknownKeys(spec, source, field, SignalKeys(type));
  TimeSignal s;
  auto positive = [&](const char* key) {
    const double v = Number(spec, key, source, field);
    if (!(v > 0.0)) ThrowInputError(source, field + "." + key, "must be > 0", FormatNumber(v));
    return v;
  };
  if (type == "constant") return Constant(Number(spec, "value", source, field));
  if (type == "step") {
    const double at = Number(spec, "at", source, field), from = Number(spec, "from", source, field, 0.0),
                 to = Number(spec, "to", source, field);
    s.f_ = [=](double t) { return t >= at ? to : from; };
    s.events_ = {at};
    return s;
  }
  if (type == "ramp" || type == "reversal") {
    const double from = Number(spec, "from", source, field), to = Number(spec, "to", source, field),
                 start = Number(spec, "start", source, field), rate = positive("rate");
    const double hold = type == "reversal" ? Number(spec, "hold", source, field, 0.0) : 0.0;
    if (hold < 0.0) ThrowInputError(source, field + ".hold", "must be >= 0", FormatNumber(hold));
    const double leg = std::abs(to - from) / rate;
    std::vector<double> t{start, start + leg}, v{from, to};
    if (type == "reversal") {
      t.push_back(start + leg + hold);
      v.push_back(to);
      t.push_back(start + 2 * leg + hold);
      v.push_back(from);
    }
    s.events_ = t;
    if (leg == 0.0) {
      s.f_ = [from](double) { return from; };
      return s;
    }
    s.f_ = [t, v](double x) { return Interpolate(t, v, x); };
    return s;
  }
  if (type == "sine") {
    const double a = Number(spec, "amplitude", source, field), w = Number(spec, "frequency", source, field),
                 c = Number(spec, "offset", source, field, 0.0), p = Number(spec, "phase", source, field, 0.0);
    s.f_ = [=](double t) { return c + a * std::sin(w * t + p); };
    return s;
  }
  if (type == "noisy") {
    const double c = Number(spec, "center", source, field), a = Number(spec, "amplitude", source, field),
                 rate = positive("rate"), segment = positive("segment");
    if (a < 0.0) ThrowInputError(source, field + ".amplitude", "must be >= 0", FormatNumber(a));
    const double duration = Number(spec, "duration", source, field, 3600.0);
    std::uint64_t own_seed = seed;  // a 64-bit seed does not survive a round trip through double
    if (spec.contains("seed")) {
      own_seed = static_cast<std::uint64_t>(internal::ReadInteger(spec.at("seed"), source, field + ".seed", 0,
                                                                  std::int64_t{1} << 53));
    }
    std::mt19937_64 rng(own_seed);
    std::uniform_real_distribution<double> target(c - a, c + a);
    std::exponential_distribution<double> wait(1.0 / segment);
    std::vector<double> t{0.0}, v{c};
    while (t.back() < duration && t.size() < 1000000) {
      const double next = target(rng);
      const double move = std::abs(next - v.back()) / rate;
      if (move > 0.0) {
        t.push_back(t.back() + move);
        v.push_back(next);
      }
      const double dwell = wait(rng);
      if (dwell > 0.0) {
        t.push_back(t.back() + dwell);
        v.push_back(v.back());
      }
    }
    s.f_ = [t, v](double x) { return Interpolate(t, v, x); };
    return s;
  }
  if (const RegisteredSignal* registered = FindRegisteredSignal(type)) {
    s.f_ = registered->f;
    s.events_ = registered->events;
    return s;
  }
  if (type == "sum") {
    if (!spec.contains("terms")) ThrowInputError(source, field + ".terms", "missing required key (a list of signals)");
    internal::RequireList(spec.at("terms"), source, field + ".terms");
    std::vector<TimeSignal> terms;
    for (std::size_t k = 0; k < spec.at("terms").size(); ++k) {
      // Terms draw from seeds far from the other signals' (seed + 1, + 2).
      terms.push_back(Parse(spec.at("terms")[k], source, field + ".terms[" + std::to_string(k) + "]",
                            RunSeed(seed, 1000 + k)));
      s.events_.insert(s.events_.end(), terms.back().events_.begin(), terms.back().events_.end());
    }
    std::sort(s.events_.begin(), s.events_.end());
    s.f_ = [terms](double t) {
      double sum = 0.0;
      for (const TimeSignal& term : terms) sum += term.Evaluate(t);
      return sum;
    };
    return s;
  }
  std::string known = "constant, step, ramp, reversal, sine, noisy, sum";
  for (const std::string& name : RegisteredSignalNames()) known += ", " + name;
  ThrowInputError(source, field + ".type", "unknown signal type (" + known + ")", type);
}

}  // namespace lpv
