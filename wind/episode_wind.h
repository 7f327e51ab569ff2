#pragma once

#include <memory>

#include <Eigen/Core>

#include "common/random_stream.h"
#include "wind/composite_wind.h"
#include "wind/wind_config.h"
#include "wind/wind_field.h"

namespace deltabench::wind {

class MeanWind;
class DiscreteGust;

/// The wind of one episode as MakeWindField builds it — the sum of "mean", "turbulence" and
/// "gusts" (each present when configured) — with the changes a timed event can make while it
/// flies: a new mean speed or direction, an added gust. The components are summed in the
/// order they were added; a mean wind or a gust field that an event creates is added last.
class EpisodeWind final : public WindField {
 public:
  /// `components` as built from `config`; `root` is RandomStream(episode_seed,
  /// streams::kWind), the stream a gust field created later derives its streams from.
  EpisodeWind(std::unique_ptr<CompositeWind> components, const WindConfig& config,
              const RandomStream& root);
  ~EpisodeWind() override;

  Eigen::Vector3d VelocityAt(double t, const Eigen::Vector3d& p_W) override;
  void AddVelocitiesAt(double t, const Eigen::Vector3d* p_W, Eigen::Vector3d* w_W,
                       std::size_t n) override;
  void Advance(double t, const Eigen::Vector3d& p_WB, const Eigen::Vector3d& v_WB) override;

  /// The mean wind speed [m/s, at the reference height] from now on; shear and direction
  /// stay. A mean wind is added when there was none (and the speed is > 0). The turbulence
  /// keeps the intensities and axes of the configured mean wind. Throws
  /// std::invalid_argument for a negative or non-finite speed.
  void SetMeanSpeed(double speed);
  /// The mean wind direction [deg, MeanWindConfig::direction_deg] from now on.
  void SetMeanDirection(double direction_deg);
  /// A scheduled 1 - cosine gust from its start on; a gust field with no random gusts is
  /// added when there was none. Throws std::invalid_argument for a bad gust.
  void AddGust(const ScheduledGust& gust);

  /// The mean wind as it is now (speed and direction after events).
  [[nodiscard]] const MeanWindConfig& mean() const { return mean_; }
  /// The components, for per-component dumps (`deltabench wind`) and tests.
  [[nodiscard]] CompositeWind& components() { return *components_; }

 private:
  std::unique_ptr<CompositeWind> components_;
  MeanWindConfig mean_;
  double gust_mean_direction_deg_;  // the configured direction, for a created gust field
  RandomStream root_;
  MeanWind* mean_wind_{nullptr};     // owned by components_
  DiscreteGust* gusts_{nullptr};     // owned by components_
};

}  // namespace deltabench::wind
