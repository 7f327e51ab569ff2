#pragma once

#include <Eigen/Core>

#include "wind/wind_config.h"
#include "wind/wind_field.h"

namespace deltabench::wind {

/// The mean wind's speed profile and direction: a pure function of height, no state.
class MeanWindProfile {
 public:
  explicit MeanWindProfile(const MeanWindConfig& config);

  /// Mean wind speed [m/s] at `height` [m] above ground (world z), per the shear model.
  [[nodiscard]] double SpeedAt(double height) const;

  /// Mean wind velocity [m/s], world frame, at `height` [m].
  [[nodiscard]] Eigen::Vector3d VelocityAt(double height) const {
    return SpeedAt(height) * along_W_;
  }

  /// Unit vector the wind blows toward (horizontal, world frame); defined from
  /// direction_deg even when the speed is zero. The turbulence's u axis.
  [[nodiscard]] const Eigen::Vector3d& along_W() const { return along_W_; }
  /// z_W x along_W: the turbulence's v axis (to the left of the wind).
  [[nodiscard]] const Eigen::Vector3d& across_W() const { return across_W_; }
  [[nodiscard]] const MeanWindConfig& config() const { return config_; }

 private:
  MeanWindConfig config_;
  Eigen::Vector3d along_W_;
  Eigen::Vector3d across_W_;
};

/// The mean wind as a field: MeanWindProfile::VelocityAt(p_W.z()), constant in time.
class MeanWind final : public WindField {
 public:
  explicit MeanWind(const MeanWindConfig& config) : profile_(config) {}
  Eigen::Vector3d VelocityAt(double t, const Eigen::Vector3d& p_W) override;
  [[nodiscard]] const MeanWindProfile& profile() const { return profile_; }
  /// Changes the speed [m/s, at reference_height, >= 0] from now on (timed events); the
  /// shear model and direction stay. Throws std::invalid_argument for a negative or
  /// non-finite speed.
  void set_speed(double speed);
  /// Changes the direction [deg, MeanWindConfig::direction_deg] from now on. Throws
  /// std::invalid_argument when not finite.
  void set_direction_deg(double direction_deg);

 private:
  MeanWindProfile profile_;
};

}  // namespace deltabench::wind
