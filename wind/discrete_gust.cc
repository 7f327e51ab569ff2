#include "wind/discrete_gust.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace deltabench::wind {

namespace {
constexpr double kDeg = M_PI / 180.0;

double EndOf(const ScheduledGust& g) { return g.start + g.rise + g.hold + g.fall; }
}  // namespace

double GustProfile(double tau, double rise, double hold, double fall) {
  if (tau < 0.0) return 0.0;
  if (tau < rise) return 0.5 * (1.0 - std::cos(M_PI * tau / rise));
  tau -= rise;
  if (tau < hold) return 1.0;
  tau -= hold;
  if (tau < fall) return 0.5 * (1.0 + std::cos(M_PI * tau / fall));
  return 0.0;
}

DiscreteGust::DiscreteGust(const GustConfig& config, double mean_direction_deg,
                           const RandomStream& stream)
    : scheduled_(config.scheduled),
      config_(config.random),
      mean_direction_rad_(mean_direction_deg * kDeg),
      arrivals_(stream.Derive(0)),
      parameters_(stream.Derive(1)),
      next_arrival_(std::numeric_limits<double>::infinity()) {
  if (config_.rate > 0.0) {
    next_arrival_ = config_.begin - std::log(1.0 - arrivals_.Uniform()) / config_.rate;
  }
}

void DiscreteGust::DrawUpTo(double t) {
  while (next_arrival_ <= t && next_arrival_ < config_.end) {
    RandomStream rng = parameters_.Derive(drawn_++);
    double magnitude = 0.0;
    if (config_.amplitude_distribution == GustAmplitudeDistribution::kUniform) {
      magnitude = rng.Uniform(config_.amplitude_min, config_.amplitude_max);
    } else {
      magnitude = rng.Normal(config_.amplitude_mean, config_.amplitude_std);
    }
    double azimuth = 0.0;
    if (config_.direction == GustDirection::kUniform) {
      azimuth = rng.Uniform(0.0, 2.0 * M_PI);
    } else {
      azimuth = rng.Normal(mean_direction_rad_, config_.direction_spread_deg * kDeg);
    }
    const double elevation =
        rng.Uniform(config_.elevation_min_deg, config_.elevation_max_deg) * kDeg;
    ScheduledGust g;
    g.start = next_arrival_;
    g.amplitude =
        magnitude * Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                                    std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
    g.rise = rng.Uniform(config_.rise_min, config_.rise_max);
    g.hold = rng.Uniform(config_.hold_min, config_.hold_max);
    g.fall = rng.Uniform(config_.fall_min, config_.fall_max);
    random_.push_back(g);
    next_arrival_ -= std::log(1.0 - arrivals_.Uniform()) / config_.rate;
  }
}

void DiscreteGust::AddScheduled(const ScheduledGust& gust) {
  if (!std::isfinite(gust.start) || !gust.amplitude.allFinite()) {
    throw std::invalid_argument("wind.gust: start and amplitude must be finite");
  }
  for (double d : {gust.rise, gust.hold, gust.fall}) {
    if (!(d >= 0.0) || !std::isfinite(d)) {
      throw std::invalid_argument("wind.gust: rise, hold and fall must be finite and >= 0 s");
    }
  }
  scheduled_.push_back(gust);
}

Eigen::Vector3d DiscreteGust::VelocityAt(double t, const Eigen::Vector3d& /*p_W*/) {
  Eigen::Vector3d w_W = Eigen::Vector3d::Zero();
  for (const ScheduledGust& g : scheduled_) {
    w_W += GustProfile(t - g.start, g.rise, g.hold, g.fall) * g.amplitude;
  }
  DrawUpTo(t);
  while (first_live_ < random_.size() && EndOf(random_[first_live_]) <= t) ++first_live_;
  for (size_t i = first_live_; i < random_.size(); ++i) {
    const ScheduledGust& g = random_[i];
    w_W += GustProfile(t - g.start, g.rise, g.hold, g.fall) * g.amplitude;
  }
  return w_W;
}

void DiscreteGust::AddVelocitiesAt(double t, const Eigen::Vector3d* p_W, Eigen::Vector3d* w_W,
                                   std::size_t n) {
  if (n == 0) return;
  const Eigen::Vector3d w = VelocityAt(t, p_W[0]);
  for (std::size_t k = 0; k < n; ++k) w_W[k] += w;
}

}  // namespace deltabench::wind
