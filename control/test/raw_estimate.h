#pragma once

// For tests that feed controllers hand-made sensor readings: the estimate the `raw`
// estimator gives from them (the latest mocap pose and velocity, the gyro, no biases).

#include "control/controller.h"

namespace deltabench::control::test {

/// `o` with its estimate set from its motion-capture and gyro fields, marked valid.
inline Observation WithRawEstimate(Observation o) {
  o.estimate.stamp = o.mocap_stamp;
  o.estimate.p_WB = o.p_WB;
  o.estimate.v_WB = o.v_WB;
  o.estimate.q_WB = o.q_WB;
  o.estimate.omega_B = o.omega_B;
  o.estimate.valid = true;
  return o;
}

}  // namespace deltabench::control::test
