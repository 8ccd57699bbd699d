// Deliberately independent of the lpv runtime: everything below follows the
// lesson's program line by line (same formulas, same order of operations).
#include "examples/lesson/lesson_reference.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lpv::lesson {

namespace {

struct Node {
  double rho;
  double k1;
  double k2;
  double kr;
};

struct AxisState {
  double x1;
  double x2;
};

double Clamp(double value, double lower, double upper) {
  return std::max(lower, std::min(upper, value));
}

void Coefficients(double rho, double* a, double* b, double* g) {
  *a = 0.8 + 0.7 * rho;
  *b = 1.4 - 0.5 * rho;
  *g = 1.0 / (1.0 + 0.8 * rho);
}

Node Design(double rho) {
  double a, b, g;
  Coefficients(rho, &a, &b, &g);
  const double zeta = 0.85;
  const double wn = 2.2 - 0.4 * rho;
  return {rho, (wn * wn - b) / g, (2.0 * zeta * wn - a) / g, wn * wn / g};
}

Node Interpolate(const std::vector<Node>& nodes, double rho) {
  const double clamped = Clamp(rho, nodes.front().rho, nodes.back().rho);
  for (std::size_t i = 0; i + 1 < nodes.size(); ++i) {
    const Node& left = nodes[i];
    const Node& right = nodes[i + 1];
    if (clamped <= right.rho) {
      const double span = right.rho - left.rho;
      if (span <= 0.0) throw std::invalid_argument("nodes must have strictly increasing rho");
      const double alpha = (clamped - left.rho) / span;
      auto lerp = [alpha](double v0, double v1) { return (1.0 - alpha) * v0 + alpha * v1; };
      return {clamped, lerp(left.k1, right.k1), lerp(left.k2, right.k2), lerp(left.kr, right.kr)};
    }
  }
  return nodes.back();
}

double Reference(double t) {
  const double step = (t >= 8.0) ? 0.20 : 0.0;
  return 0.40 * std::sin(0.30 * t) + step;
}

double RawSchedule(double t) {
  return Clamp(0.50 + 0.40 * std::sin(0.12 * t) + 0.08 * std::sin(0.90 * t), 0.0, 1.0);
}

AxisState Derivative(const AxisState& s, double u, double rho) {
  double a, b, g;
  Coefficients(rho, &a, &b, &g);
  const double cubic = 0.08 * s.x1 * s.x1 * s.x1;
  return {s.x2, -a * s.x2 - b * s.x1 - cubic + g * u};
}

AxisState AddScaled(const AxisState& s, const AxisState& d, double scale) {
  return {s.x1 + scale * d.x1, s.x2 + scale * d.x2};
}

AxisState Rk4(const AxisState& s, double u, double rho, double dt) {
  const AxisState k1 = Derivative(s, u, rho);
  const AxisState k2 = Derivative(AddScaled(s, k1, 0.5 * dt), u, rho);
  const AxisState k3 = Derivative(AddScaled(s, k2, 0.5 * dt), u, rho);
  const AxisState k4 = Derivative(AddScaled(s, k3, dt), u, rho);
  return {s.x1 + dt * (k1.x1 + 2.0 * k2.x1 + 2.0 * k3.x1 + k4.x1) / 6.0,
          s.x2 + dt * (k1.x2 + 2.0 * k2.x2 + 2.0 * k3.x2 + k4.x2) / 6.0};
}

}  // namespace

ReferenceMetrics RunLessonReference(const std::vector<double>& node_rhos, double dt,
                                    double duration, std::vector<ReferenceRow>* trace) {
  if (node_rhos.size() < 2) throw std::invalid_argument("at least two gain nodes are required");
  std::vector<Node> nodes;
  for (double rho : node_rhos) nodes.push_back(Design(rho));

  const double tau = 0.25;
  const double rate_limit = 0.90;
  const double control_limit = 8.0;

  AxisState state{0.0, 0.0};
  double rho_filtered = RawSchedule(0.0);
  double sum_squared_error = 0.0;
  ReferenceMetrics metrics;
  const long long steps = std::llround(duration / dt);
  if (trace != nullptr) {
    trace->clear();
    trace->reserve(static_cast<std::size_t>(steps + 1));
  }
  for (long long index = 0; index <= steps; ++index) {
    const double t = static_cast<double>(index) * dt;
    const double rho_raw = RawSchedule(t);
    const double rho_dot = Clamp((rho_raw - rho_filtered) / tau, -rate_limit, rate_limit);
    rho_filtered = Clamp(rho_filtered + dt * rho_dot, 0.0, 1.0);

    const Node gains = Interpolate(nodes, rho_filtered);
    const double reference = Reference(t);
    const double unsaturated = -gains.k1 * state.x1 - gains.k2 * state.x2 + gains.kr * reference;
    const double control = Clamp(unsaturated, -control_limit, control_limit);
    const double error = reference - state.x1;
    if (trace != nullptr) {
      trace->push_back({t, reference, state.x1, state.x2, error, control, rho_raw, rho_filtered,
                        gains.k1, gains.k2, gains.kr});
    }
    sum_squared_error += error * error;
    metrics.peak_error = std::max(metrics.peak_error, std::abs(error));
    metrics.peak_control = std::max(metrics.peak_control, std::abs(control));
    ++metrics.samples;

    state = Rk4(state, control, rho_raw, dt);
  }
  metrics.rms_error = std::sqrt(sum_squared_error / static_cast<double>(metrics.samples));
  return metrics;
}

}  // namespace lpv::lesson
