#pragma once

// Controllers under test written in Python: any object with reset() and
// update(observation, reference) -> command, flown through the bench's
// ExternalControllerSource (controller.name = external) like every other controller.

#include <pybind11/pybind11.h>

#include <memory>
#include <string>

#include "bench/episode/plugin_controller.h"
#include "bench/montecarlo/worker_pool.h"
#include "bench/scenario/scenario_config.h"
#include "control/controller.h"
#include "control/plugin_abi.h"
#include "messages/command.h"
#include "messages/observation.h"
#include "messages/reference.h"
#include "messages/trim_point.h"

namespace deltabench::python {

namespace py = pybind11;

/// What update() is given: copies of the ABI's structs, their fields read as numpy arrays.
struct PyEstimate {
  dbc_estimate e{};
};
struct PyObservation {
  dbc_observation o{};
};
struct PyReference {
  dbc_reference r{};
};
/// What trim() is given on a trimmed start (dbc_trim_point).
struct PyTrimPoint {
  dbc_trim_point p{};
};
/// What update() returns (or any object / dict with the same fields).
struct PyCommand {
  dbc_command c{};
};

/// The command of a Python value: a deltabench.Command, a dict or an object with the fields
/// thrust, body_rates, torque_ff (optional) and servo_velocity (optional). Throws
/// bench::ControllerFailure naming the field that is missing or not of the right size.
messages::Command ToCommand(const py::handle& value);

/// One episode's controller: the Python object's update() at each control tick; its
/// exception ends the episode (status controller_error, the exception's type and message),
/// except KeyboardInterrupt, which is no flight result: in the episode's own process or a
/// batch worker it ends the process as Ctrl-C does (SIGINT), so that the episode is lost
/// (status killed) and flown again by resume.
class PyController : public control::Controller {
 public:
  PyController(py::object object, std::string name);
  ~PyController() override;
  PyController(const PyController&) = delete;
  PyController& operator=(const PyController&) = delete;
  void Reset() override;
  messages::Command Update(const messages::Observation& observation,
                           const messages::Reference& reference) override;
  /// The object's optional trim(point) on a trimmed start, as the plug-ins' dbc_trim: true
  /// when it returned a true value; without trim() the controller starts cold. An exception
  /// from trim() ends the episode at its first update (status controller_error).
  bool Trim(const messages::TrimPoint& trim) override;
  [[nodiscard]] std::string name() const override { return name_; }

 private:
  py::object object_;
  py::object update_;
  std::string name_;
  std::string trim_error_;  // what trim() raised, reported by the first Update
};

/// The source of one Python controller: `object` is either a controller (an object with
/// update; each episode calls its reset() first and flies it) or a factory (a callable,
/// e.g. a class, without update: called once per episode for a fresh controller).
class PySource : public bench::ExternalControllerSource {
 public:
  explicit PySource(py::object object);
  ~PySource() override;
  PySource(const PySource&) = delete;
  PySource& operator=(const PySource&) = delete;
  [[nodiscard]] std::string name() const override { return name_; }
  [[nodiscard]] std::unique_ptr<control::Controller> Make() const override;

 private:
  py::object object_;
  bool factory_{false};
  std::string name_;
};

/// The interpreter's fork handlers around each fork of a batch worker (the caller holds
/// the GIL throughout a batch, so the worker starts holding it).
bench::ForkHooks PythonForkHooks();

/// "TypeError: message" of the Python exception being handled, on one line.
std::string PythonErrorText(const py::error_already_set& e);

}  // namespace deltabench::python
