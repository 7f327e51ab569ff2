#include "wind/episode_wind.h"

#include <utility>

#include "wind/discrete_gust.h"
#include "wind/mean_wind.h"
#include "wind/wind_factory.h"

namespace deltabench::wind {

EpisodeWind::EpisodeWind(std::unique_ptr<CompositeWind> components, const WindConfig& config,
                         const RandomStream& root)
    : components_(std::move(components)),
      mean_(config.mean),
      gust_mean_direction_deg_(config.mean.direction_deg),
      root_(root) {
  // the factory's components, by the names it gives them
  mean_wind_ = dynamic_cast<MeanWind*>(components_->Find("mean"));
  gusts_ = dynamic_cast<DiscreteGust*>(components_->Find("gusts"));
}

EpisodeWind::~EpisodeWind() = default;

Eigen::Vector3d EpisodeWind::VelocityAt(double t, const Eigen::Vector3d& p_W) {
  return components_->VelocityAt(t, p_W);
}

void EpisodeWind::AddVelocitiesAt(double t, const Eigen::Vector3d* p_W, Eigen::Vector3d* w_W,
                                  std::size_t n) {
  components_->AddVelocitiesAt(t, p_W, w_W, n);
}

void EpisodeWind::Advance(double t, const Eigen::Vector3d& p_WB, const Eigen::Vector3d& v_WB) {
  components_->Advance(t, p_WB, v_WB);
}

void EpisodeWind::SetMeanSpeed(double speed) {
  if (mean_wind_ != nullptr) {
    mean_wind_->set_speed(speed);
  } else if (speed > 0.0) {
    MeanWindConfig c = mean_;
    c.speed = speed;
    auto added = std::make_unique<MeanWind>(c);
    mean_wind_ = added.get();
    components_->Add("mean", std::move(added));
  }
  mean_.speed = speed;
}

void EpisodeWind::SetMeanDirection(double direction_deg) {
  if (mean_wind_ != nullptr) mean_wind_->set_direction_deg(direction_deg);
  mean_.direction_deg = direction_deg;
}

void EpisodeWind::AddGust(const ScheduledGust& gust) {
  if (gusts_ == nullptr) {
    // no gusts configured: a gust field without random gusts (it draws nothing)
    auto added = std::make_unique<DiscreteGust>(GustConfig{}, gust_mean_direction_deg_,
                                                root_.Derive(wind_streams::kGusts));
    gusts_ = added.get();
    components_->Add("gusts", std::move(added));
  }
  gusts_->AddScheduled(gust);
}

}  // namespace deltabench::wind
