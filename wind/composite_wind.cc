#include "wind/composite_wind.h"

#include <utility>

namespace deltabench::wind {

void CompositeWind::Add(std::string name, std::unique_ptr<WindField> component) {
  if (!component) return;
  names_.push_back(std::move(name));
  components_.push_back(std::move(component));
}

Eigen::Vector3d CompositeWind::VelocityAt(double t, const Eigen::Vector3d& p_W) {
  Eigen::Vector3d w_W = Eigen::Vector3d::Zero();
  for (auto& c : components_) w_W += c->VelocityAt(t, p_W);
  return w_W;
}

void CompositeWind::AddVelocitiesAt(double t, const Eigen::Vector3d* p_W, Eigen::Vector3d* w_W,
                                    std::size_t n) {
  for (auto& c : components_) c->AddVelocitiesAt(t, p_W, w_W, n);
}

void CompositeWind::Advance(double t, const Eigen::Vector3d& p_WB, const Eigen::Vector3d& v_WB) {
  for (auto& c : components_) c->Advance(t, p_WB, v_WB);
}

WindField* CompositeWind::Find(const std::string& name) {
  for (size_t i = 0; i < names_.size(); ++i) {
    if (names_[i] == name) return components_[i].get();
  }
  return nullptr;
}

}  // namespace deltabench::wind
