#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "wind/composite_wind.h"
#include "wind/episode_wind.h"
#include "wind/wind_config.h"
#include "wind/wind_field.h"

namespace deltabench::wind {

/// Sub-stream ids under RandomStream(episode_seed, streams::kWind): each component draws
/// from its own, so changing one component's settings never changes another's numbers.
namespace wind_streams {
inline constexpr std::uint64_t kTurbulence = 1;  ///< then Derive(0/1/2) for u, v, w
inline constexpr std::uint64_t kGusts = 2;       ///< then Derive(0) arrivals, Derive(1) shapes
}  // namespace wind_streams

/// Builds the wind of one episode: an EpisodeWind summing, in this order, "mean" (MeanWind, if
/// the speed is > 0), "turbulence" (DrydenTurbulence or VonKarmanTurbulence, if the model is
/// not none) and "gusts" (DiscreteGust, if any scheduled gust or a rate > 0).
/// `physics_dt` [s] is the tick at which Advance() will be called (it sets the turbulence
/// grid step). With the default ConvectionSpeed::kMean the realisation depends only on
/// (config, physics_dt, episode_seed) and the vehicle's initial position (the anchor of the
/// frozen field), not on how the vehicle then flies. Validates the configuration first;
/// throws std::invalid_argument naming the bad field.
std::unique_ptr<EpisodeWind> MakeWindField(const WindConfig& config, double physics_dt,
                                             std::uint64_t episode_seed);

/// The wind models MakeWindField builds, by name, in a fixed order: "mean" (the mean wind
/// and its shear alone), "dryden" and "von_karman" (the mean wind and that turbulence, which
/// the mean wind convects), "gusts" (the discrete gusts alone) and "composite" (mean wind,
/// turbulence and gusts summed). A suite run over these names covers every component the
/// factory can add.
[[nodiscard]] std::vector<std::string> ModelNames();

/// `settings` reduced to the model `name` of ModelNames(): the components that model does
/// not have are switched off (mean speed 0, turbulence model none, no gusts), the others keep
/// their settings; "dryden" and "von_karman" set the turbulence model, "composite" keeps
/// settings' turbulence model (Dryden when it is none). Throws std::invalid_argument for an
/// unknown name (the message lists the valid ones).
[[nodiscard]] WindConfig ModelConfig(const std::string& name, const WindConfig& settings);

}  // namespace deltabench::wind
