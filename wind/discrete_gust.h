#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "common/random_stream.h"
#include "wind/wind_config.h"
#include "wind/wind_field.h"

namespace deltabench::wind {

/// The 1 - cosine gust profile in [0, 1] at time `tau` [s] after onset:
/// 0 for tau < 0; (1 - cos(pi tau / rise)) / 2 while rising; 1 during `hold`;
/// (1 + cos(pi (tau - rise - hold) / fall)) / 2 while falling; 0 after. A zero rise or fall
/// is a step. Durations in s, >= 0.
double GustProfile(double tau, double rise, double hold, double fall);

/// Discrete 1 - cosine gusts, uniform in space and defined in time: the scheduled list plus
/// random gusts arriving as a Poisson process.
///
/// Random gusts are drawn lazily as time advances, from two sub-streams of the stream
/// given: Derive(0) for the exponential inter-arrival times (so the arrival times do not
/// depend on the amplitude or shape settings) and Derive(1).Derive(k) for gust k's
/// amplitude, azimuth, elevation, rise, hold and fall (drawn in that order). The
/// realisation depends only on the configuration and the seed, never on the vehicle.
/// Queries must come in non-decreasing t (finished gusts are dropped).
class DiscreteGust final : public WindField {
 public:
  /// `mean_direction_deg` is MeanWindConfig::direction_deg (for GustDirection::kAroundMean).
  DiscreteGust(const GustConfig& config, double mean_direction_deg, const RandomStream& stream);

  Eigen::Vector3d VelocityAt(double t, const Eigen::Vector3d& p_W) override;
  /// Gusts are uniform in space: one evaluation for all points.
  void AddVelocitiesAt(double t, const Eigen::Vector3d* p_W, Eigen::Vector3d* w_W,
                       std::size_t n) override;

  /// Adds a scheduled gust at run time (timed events); it adds to the others from its
  /// start on and draws nothing from the streams. Throws std::invalid_argument for a
  /// negative or non-finite duration or a non-finite amplitude / start.
  void AddScheduled(const ScheduledGust& gust);

  /// The random gusts drawn so far (start, world amplitude, rise, hold, fall).
  [[nodiscard]] const std::vector<ScheduledGust>& random_gusts() const { return random_; }

 private:
  void DrawUpTo(double t);

  std::vector<ScheduledGust> scheduled_;
  RandomGustConfig config_;
  double mean_direction_rad_;
  RandomStream arrivals_;
  RandomStream parameters_;
  double next_arrival_;
  std::uint64_t drawn_{0};
  std::vector<ScheduledGust> random_;
  size_t first_live_{0};  // random gusts before it have ended
};

}  // namespace deltabench::wind
