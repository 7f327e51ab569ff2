#pragma once

#include <memory>
#include <string>

#include "estimator/estimator_config.h"
#include "estimator/state_estimator.h"

namespace deltabench::estimator {

/// Names MakeStateEstimator accepts, for messages and help texts.
inline constexpr const char* kEstimatorTypes = "ekf, complementary, raw";

/// A new estimator of `type` ("ekf", "complementary" or "raw"). Throws
/// std::invalid_argument naming `estimator.type` for another type, and Validate's
/// message for a bad config (checked for every type, raw included, so that a config
/// does not become wrong by switching the type).
[[nodiscard]] std::unique_ptr<StateEstimator> MakeStateEstimator(const std::string& type,
                                                                 const EstimatorConfig& config);

}  // namespace deltabench::estimator
