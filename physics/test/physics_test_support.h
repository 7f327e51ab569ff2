#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <iostream>
#include <string>

#include "physics/aerial_manipulator.h"
#include "physics/vehicle_config.h"

namespace deltabench::physics::testing {

/// The default vehicle (model.md §1-2) with a sphere payload of `payload_mass` [kg].
inline VehicleConfig DefaultConfig(double payload_mass = 0.2) {
  VehicleConfig config;
  config.payload.mass = payload_mass;
  config.payload.shape = payloads::Shape::kSphere;
  config.payload.radius = 0.02;
  config.payload.com_offset = Eigen::Vector3d(0.0, 0.0, -0.02);
  return config;
}

/// Prints and records a measured figure (shows in the test log and the XML output).
inline void Measured(const std::string& name, double value, const std::string& unit) {
  std::cout << "measured: " << name << " = " << value << " " << unit << std::endl;
  ::testing::Test::RecordProperty(name, std::to_string(value) + " " + unit);
}

/// Sinusoidal servo velocity commands: q_i = A sin(2 pi f t + phase_i) about q_initial.
inline Eigen::Vector3d SinusoidRates(double t, double amplitude, double frequency,
                                     const Eigen::Vector3d& phase) {
  const double w = 2.0 * M_PI * frequency;
  Eigen::Vector3d rates;
  for (int i = 0; i < 3; ++i) rates[i] = amplitude * w * std::cos(w * t + phase[i]);
  return rates;
}

}  // namespace deltabench::physics::testing
