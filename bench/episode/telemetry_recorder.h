#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "bench/io/csv.h"
#include "kinematics/delta_kinematics.h"
#include "messages/command.h"
#include "messages/reference.h"
#include "messages/state_estimate.h"
#include "physics/truth_state.h"

namespace deltabench::bench {

/// What one telemetry row shows besides the truth.
struct TelemetryInputs {
  const messages::Reference& reference;    ///< of the last control step
  const Eigen::Vector3d& p_WE_des;         ///< m, desired end-effector, world
  const Eigen::Vector3d& p_AE_des;         ///< m, the same in frame A (q_cmd solved from it)
  const Eigen::Vector3d& servo_q_measured; ///< rad, encoders as the controller saw them
  const messages::Command& command;        ///< of the last control step
  const messages::StateEstimate& estimate;  ///< the flight computer's, now
  bool motor_saturated;
};

/// The telemetry CSV of an episode: one row at t = 0, then every `period` ticks and at the
/// last tick, with units in the header (TelemetryColumns); the last column lists the events
/// applied since the previous row.
class TelemetryRecorder {
 public:
  /// Creates the temporary of `path` (bench/io/atomic_file.h): the file takes its name,
  /// complete, at Commit(). Throws OutputError when it cannot.
  TelemetryRecorder(const std::string& path, const kinematics::DeltaKinematics& kin);

  /// The column names (with units), in order.
  static std::vector<std::string> Columns();

  void Row(const physics::TruthState& s, const TelemetryInputs& in, const std::string& status,
           const std::string& events);
  void Flush();
  /// The file under its name, complete. Throws OutputError naming it.
  void Commit();
  /// Drops the file (nothing under its name).
  void Discard() noexcept;

 private:
  CsvWriter writer_;
  const kinematics::DeltaKinematics& kin_;
};

}  // namespace deltabench::bench
