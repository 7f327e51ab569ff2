#pragma once

#include <string>

#include "messages/command.h"
#include "messages/observation.h"
#include "messages/reference.h"
#include "messages/trim_point.h"

namespace deltabench::control {

// The messages the controller exchanges with the bench (messages/): what it may know, the
// planner's reference, what it returns and the trim it may start at.
using messages::Command;
using messages::Observation;
using messages::Reference;
using messages::TrimPoint;

/// The controller under test: flight and arm, one object.
class Controller {
 public:
  virtual ~Controller() = default;
  /// Back to the state right after construction.
  virtual void Reset() = 0;
  /// One control step. Must not throw for finite inputs; a non-finite command ends the
  /// episode with a reason.
  virtual Command Update(const Observation& observation, const Reference& reference) = 0;
  /// Short name ("px4", "ndob", ...).
  [[nodiscard]] virtual std::string name() const = 0;
  /// The flight computer is told a new payload mass [kg] (a `payload.belief` event, or an
  /// attach / release with belief=update); the controller uses it from its next Update.
  /// Returns false when the controller cannot take a belief update (the default), and the
  /// bench then rejects such events. Never called with a negative or non-finite mass.
  virtual bool SetPayloadBelief(double mass_kg) {
    (void)mass_kg;
    return false;
  }
  /// Called at most once, after construction or Reset and before the first Update: the
  /// vehicle starts at `trim`, so integrators, disturbance estimates and filters start at
  /// the values that steady flight there implies (computed from the controller's own
  /// belief and the motor speeds, as it would have estimated them), and the first Update
  /// at that point returns the trim thrust and attitude. Returns false when the controller
  /// starts cold (the default); it is then unchanged.
  virtual bool Trim(const TrimPoint& trim) {
    (void)trim;
    return false;
  }
};

}  // namespace deltabench::control
