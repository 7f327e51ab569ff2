#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "wind/wind_field.h"

namespace deltabench::wind {

/// The sum of several wind fields (mean + turbulence + gusts). Advance() is forwarded to
/// every component, VelocityAt() sums them in the order added.
class CompositeWind final : public WindField {
 public:
  /// Adds a component under a short name ("mean", "turbulence", "gusts"); null is ignored.
  void Add(std::string name, std::unique_ptr<WindField> component);

  Eigen::Vector3d VelocityAt(double t, const Eigen::Vector3d& p_W) override;
  /// Adds every component's velocities in the order added (each point's sum in the same
  /// order as VelocityAt's).
  void AddVelocitiesAt(double t, const Eigen::Vector3d* p_W, Eigen::Vector3d* w_W,
                       std::size_t n) override;
  void Advance(double t, const Eigen::Vector3d& p_WB, const Eigen::Vector3d& v_WB) override;

  [[nodiscard]] size_t size() const { return components_.size(); }
  [[nodiscard]] const std::string& name(size_t i) const { return names_.at(i); }
  /// The component of index i (for the bench's per-component dumps); throws
  /// std::out_of_range.
  [[nodiscard]] WindField& component(size_t i) { return *components_.at(i); }
  /// The component named `name`, or null.
  [[nodiscard]] WindField* Find(const std::string& name);

 private:
  std::vector<std::string> names_;
  std::vector<std::unique_ptr<WindField>> components_;
};

}  // namespace deltabench::wind
