#include "wind/wind_factory.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "wind/discrete_gust.h"
#include "wind/dryden_turbulence.h"
#include "wind/mean_wind.h"
#include "common/random_stream.h"
#include "wind/turbulence_parameters.h"
#include "wind/von_karman_turbulence.h"

namespace deltabench::wind {

std::unique_ptr<EpisodeWind> MakeWindField(const WindConfig& config, double physics_dt,
                                             std::uint64_t episode_seed) {
  Validate(config);
  if (!(physics_dt > 0.0) || !std::isfinite(physics_dt)) {
    throw std::invalid_argument("wind: physics dt " + std::to_string(physics_dt) +
                                " s must be finite and > 0");
  }
  const RandomStream root(episode_seed, streams::kWind);
  const MeanWindProfile profile(config.mean);
  auto wind = std::make_unique<CompositeWind>();

  if (config.mean.speed > 0.0) wind->Add("mean", std::make_unique<MeanWind>(config.mean));

  const TurbulenceConfig& tc = config.turbulence;
  if (tc.model != TurbulenceModel::kNone) {
    const TurbulenceParameters params = ResolveTurbulence(config);
    FrozenFieldOptions options;
    options.mode = tc.v_eff;
    options.v_min = tc.v_min;
    options.history = tc.history;
    options.physics_dt = physics_dt;
    const RandomStream stream = root.Derive(wind_streams::kTurbulence);
    if (tc.model == TurbulenceModel::kDryden) {
      wind->Add("turbulence", std::make_unique<DrydenTurbulence>(params, profile, options, stream));
    } else {
      wind->Add("turbulence",
                std::make_unique<VonKarmanTurbulence>(params, profile, options, stream));
    }
  }

  if (!config.gusts.scheduled.empty() || config.gusts.random.rate > 0.0) {
    wind->Add("gusts", std::make_unique<DiscreteGust>(config.gusts, config.mean.direction_deg,
                                                      root.Derive(wind_streams::kGusts)));
  }
  return std::make_unique<EpisodeWind>(std::move(wind), config, root);
}

std::vector<std::string> ModelNames() {
  return {"mean", "dryden", "von_karman", "gusts", "composite"};
}

WindConfig ModelConfig(const std::string& name, const WindConfig& settings) {
  WindConfig c = settings;
  if (name == "mean") {
    c.turbulence.model = TurbulenceModel::kNone;
    c.gusts = GustConfig{};
  } else if (name == "dryden" || name == "von_karman") {
    c.turbulence.model = name == "dryden" ? TurbulenceModel::kDryden : TurbulenceModel::kVonKarman;
    c.gusts = GustConfig{};
  } else if (name == "gusts") {
    c.mean.speed = 0.0;
    c.turbulence.model = TurbulenceModel::kNone;
  } else if (name == "composite") {
    if (c.turbulence.model == TurbulenceModel::kNone) c.turbulence.model = TurbulenceModel::kDryden;
  } else {
    std::ostringstream message;
    message << "wind: unknown model '" << name << "' (expected";
    for (const std::string& valid : ModelNames()) message << ' ' << valid;
    message << ')';
    throw std::invalid_argument(message.str());
  }
  return c;
}

}  // namespace deltabench::wind
