#include "estimator/estimator_factory.h"

#include <stdexcept>

#include "estimator/complementary_estimator.h"
#include "estimator/ekf_estimator.h"
#include "estimator/raw_estimator.h"

namespace deltabench::estimator {

std::unique_ptr<StateEstimator> MakeStateEstimator(const std::string& type,
                                                   const EstimatorConfig& config) {
  Validate(config);
  if (type == "ekf") {
    return std::make_unique<EkfEstimator>(config);
  }
  if (type == "complementary") {
    return std::make_unique<ComplementaryEstimator>(config);
  }
  if (type == "raw") {
    return std::make_unique<RawEstimator>();
  }
  throw std::invalid_argument("estimator.type: '" + type + "' is not one of " +
                              std::string(kEstimatorTypes));
}

}  // namespace deltabench::estimator
