#include "lpv/falsify/schedule_parametrisation.h"

#include <algorithm>
#include <cmath>

namespace lpv {

namespace {
constexpr double kHalfPi = 1.5707963267948966;
}  // namespace

ScheduleParametrisation::ScheduleParametrisation(const ScheduleSpace& space, int K, double time_scale)
    : space_(space), K_(K), time_scale_(time_scale) {
  const std::size_t d = space.dims();
  if (space.kind == ScheduleSpace::Kind::kSimplex) {
    moving_simplex_ = !space.Frozen(0);
    size_ = (moving_simplex_ ? K : 1) * static_cast<int>(d) + K;
    return;
  }
  for (std::size_t j = 0; j < d; ++j) {
    if (!space.Frozen(j)) {
      free_.push_back(j);
    } else if (space.hi(static_cast<Eigen::Index>(j)) > space.lo(static_cast<Eigen::Index>(j))) {
      shared_.push_back(j);
    }
  }
  size_ = K * static_cast<int>(free_.size()) + static_cast<int>(shared_.size()) + K;
}

PeriodicSchedule ScheduleParametrisation::Decode(const Eigen::VectorXd& z) const {
  const std::size_t d = space_.dims();
  const auto dd = static_cast<Eigen::Index>(d);
  std::vector<Eigen::VectorXd> w(static_cast<std::size_t>(K_));
  Eigen::Index at = 0;
  if (space_.kind == ScheduleSpace::Kind::kSimplex) {
    for (int k = 0; k < K_; ++k) {
      if (k == 0 || moving_simplex_) {
        Eigen::VectorXd q = z.segment(at, dd).array().square();
        at += dd;
        const double sum = q.sum();
        w[static_cast<std::size_t>(k)] = sum > 0.0 ? Eigen::VectorXd(q / sum) : Eigen::VectorXd::Constant(dd, 1.0 / dd);
      } else {
        w[static_cast<std::size_t>(k)] = w[0];
      }
    }
  } else {
    const Eigen::VectorXd mid = 0.5 * (space_.lo + space_.hi), half = 0.5 * (space_.hi - space_.lo);
    for (int k = 0; k < K_; ++k) w[static_cast<std::size_t>(k)] = mid;
    for (int k = 0; k < K_; ++k) {
      for (std::size_t j : free_) {
        const auto jj = static_cast<Eigen::Index>(j);
        w[static_cast<std::size_t>(k)](jj) = Clamp(mid(jj) + half(jj) * std::sin(z(at++)), jj);
      }
    }
    for (std::size_t j : shared_) {
      const auto jj = static_cast<Eigen::Index>(j);
      const double v = Clamp(mid(jj) + half(jj) * std::sin(z(at++)), jj);
      for (int k = 0; k < K_; ++k) w[static_cast<std::size_t>(k)](jj) = v;
    }
  }
  std::vector<double> dwells;
  for (int k = 0; k < K_; ++k) {
    const double v = z(at++);
    dwells.push_back(time_scale_ * v * v);
  }
  return PeriodicSchedule::Make(space_, std::move(w), std::move(dwells));
}

Eigen::VectorXd ScheduleParametrisation::Encode(const std::vector<Eigen::VectorXd>& w,
                                                const std::vector<double>& dwells) const {
  Eigen::VectorXd z(size_);
  Eigen::Index at = 0;
  const auto dd = static_cast<Eigen::Index>(space_.dims());
  if (space_.kind == ScheduleSpace::Kind::kSimplex) {
    for (int k = 0; k < (moving_simplex_ ? K_ : 1); ++k) {
      z.segment(at, dd) = w[static_cast<std::size_t>(k)].cwiseMax(0.0).cwiseSqrt();
      at += dd;
    }
  } else {
    const Eigen::VectorXd mid = 0.5 * (space_.lo + space_.hi), half = 0.5 * (space_.hi - space_.lo);
    for (int k = 0; k < K_; ++k) {
      for (std::size_t j : free_) {
        const auto jj = static_cast<Eigen::Index>(j);
        z(at++) = std::asin(std::clamp((w[static_cast<std::size_t>(k)](jj) - mid(jj)) / half(jj), -1.0, 1.0));
      }
    }
    for (std::size_t j : shared_) {
      const auto jj = static_cast<Eigen::Index>(j);
      z(at++) = std::asin(std::clamp((w[0](jj) - mid(jj)) / half(jj), -1.0, 1.0));
    }
  }
  for (int k = 0; k < K_; ++k) z(at++) = std::sqrt(std::max(0.0, dwells[static_cast<std::size_t>(k)]) / time_scale_);
  return z;
}

Eigen::VectorXd ScheduleParametrisation::Random(std::mt19937_64& rng) const {
  std::uniform_real_distribution<double> angle(-kHalfPi, kHalfPi), unit(0.0, 1.0), dwell(0.0, 3.0);
  Eigen::VectorXd z(size_);
  const int dwell_start = size_ - K_;
  for (int i = 0; i < size_; ++i) {
    if (i >= dwell_start) {
      z(i) = dwell(rng);
    } else {
      z(i) = space_.kind == ScheduleSpace::Kind::kSimplex ? unit(rng) : angle(rng);
    }
  }
  return z;
}

double ScheduleParametrisation::Clamp(double v, Eigen::Index j) const {
  return std::clamp(v, space_.lo(j), space_.hi(j));
}

}  // namespace lpv
