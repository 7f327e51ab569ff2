#include "python/py_controller.h"

#include <pybind11/numpy.h>

#include <csignal>
#include <utility>

#include "bench/io/child_process.h"
#include "common/number_text.h"

namespace deltabench::python {
namespace {

// a field of the command: a number, or 3 numbers
double Scalar(const py::handle& v, const char* field) {
  try {
    return v.cast<double>();
  } catch (const py::cast_error&) {
    throw bench::ControllerFailure(std::string("python controller: command field ") + field +
                                   " is not a number");
  }
}

void Vector3(const py::handle& v, const char* field, double out[3]) {
  py::array_t<double, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(v);
  } catch (const py::error_already_set&) {
  }
  if (!a || a.size() != 3) {
    if (PyErr_Occurred()) PyErr_Clear();
    throw bench::ControllerFailure(std::string("python controller: command field ") + field +
                                   " is not 3 numbers");
  }
  const double* p = a.data();
  for (int i = 0; i < 3; ++i) out[i] = p[i];
}

py::object Field(const py::handle& value, const char* field, bool required) {
  if (py::isinstance<py::dict>(value)) {
    const py::dict d = py::reinterpret_borrow<py::dict>(value);
    if (d.contains(field)) return d[field];
  } else if (py::hasattr(value, field)) {
    return value.attr(field);
  }
  if (required) {
    throw bench::ControllerFailure(std::string("python controller: the command has no ") + field +
                                   " (return a deltabench.Command, or an object or dict with "
                                   "thrust, body_rates, torque_ff, servo_velocity)");
  }
  return py::none();
}

// KeyboardInterrupt is not a flight result: in a process of the episode's own (run()'s, a
// batch worker) the process ends as Ctrl-C ends it (SIGINT at its default action: the episode
// is lost, and resume=True flies it again); elsewhere the exception goes on up. Call it while
// handling `e`.
void EndOnKeyboardInterrupt(const py::error_already_set& e) {
  if (!e.matches(PyExc_KeyboardInterrupt)) return;
  if (bench::ProcessIsDisposable()) {
    std::signal(SIGINT, SIG_DFL);
    std::raise(SIGINT);
  }
  throw;
}

}  // namespace

std::string PythonErrorText(const py::error_already_set& e) {
  std::string type = "Exception";
  std::string message;
  try {
    type = py::str(e.type().attr("__name__"));
    message = py::str(e.value());
  } catch (...) {
    message = e.what();
  }
  std::string text = message.empty() ? type : type + ": " + message;
  for (char& c : text) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return text;
}

messages::Command ToCommand(const py::handle& value) {
  if (py::isinstance<PyCommand>(value)) return bench::CommandFromAbi(value.cast<PyCommand&>().c);
  dbc_command c{};
  c.thrust = Scalar(Field(value, "thrust", true), "thrust");
  Vector3(Field(value, "body_rates", true), "body_rates", c.body_rates);
  const py::object torque = Field(value, "torque_ff", false);
  if (!torque.is_none()) Vector3(torque, "torque_ff", c.torque_ff);
  const py::object servo = Field(value, "servo_velocity", false);
  if (!servo.is_none()) Vector3(servo, "servo_velocity", c.servo_velocity);
  return bench::CommandFromAbi(c);
}

PyController::PyController(py::object object, std::string name)
    : object_(std::move(object)), name_(std::move(name)) {
  update_ = object_.attr("update");
}

PyController::~PyController() {
  py::gil_scoped_acquire gil;
  update_ = py::object();
  object_ = py::object();
}

void PyController::Reset() {
  trim_error_.clear();
  py::gil_scoped_acquire gil;
  try {
    if (py::hasattr(object_, "reset")) object_.attr("reset")();
  } catch (const py::error_already_set& e) {
    EndOnKeyboardInterrupt(e);
    throw bench::ControllerFailure("python controller " + name_ + ": reset() raised " +
                                   PythonErrorText(e));
  }
}

bool PyController::Trim(const messages::TrimPoint& trim) {
  py::gil_scoped_acquire gil;
  if (!py::hasattr(object_, "trim")) return false;
  try {
    return py::bool_(object_.attr("trim")(py::cast(PyTrimPoint{bench::AbiTrimPoint(trim)})));
  } catch (const py::error_already_set& e) {
    EndOnKeyboardInterrupt(e);
    trim_error_ = "python controller " + name_ + ": trim() raised " + PythonErrorText(e);
    return false;
  }
}

messages::Command PyController::Update(const messages::Observation& observation,
                                       const messages::Reference& reference) {
  if (!trim_error_.empty()) throw bench::ControllerFailure(trim_error_);
  py::gil_scoped_acquire gil;
  PyObservation o{bench::AbiObservation(observation, DELTABENCH_CONTROLLER_ABI_VERSION)};
  PyReference r{bench::AbiReference(reference)};
  try {
    const py::object command = update_(py::cast(std::move(o)), py::cast(std::move(r)));
    return ToCommand(command);
  } catch (const py::error_already_set& e) {
    EndOnKeyboardInterrupt(e);
    throw bench::ControllerFailure("python controller " + name_ + ": update() raised " +
                                   PythonErrorText(e) + " at t = " + FormatDouble(observation.t) +
                                   " s");
  } catch (const bench::ControllerFailure& e) {
    throw bench::ControllerFailure(std::string(e.what()) +
                                   " at t = " + FormatDouble(observation.t) + " s");
  }
}

PySource::PySource(py::object object) : object_(std::move(object)) {
  // a class (or another callable without update) makes one controller per episode
  factory_ = PyType_Check(object_.ptr()) != 0 ||
             (!py::hasattr(object_, "update") && PyCallable_Check(object_.ptr()) != 0);
  if (!factory_ && !py::hasattr(object_, "update")) {
    throw py::type_error(
        "controller: expected a controller name, an object with reset() and "
        "update(observation, reference), or a class / callable that makes one");
  }
  py::object name = py::getattr(object_, "name", py::none());
  if (py::isinstance<py::str>(name)) {
    name_ = name.cast<std::string>();
  } else if (factory_ && py::hasattr(object_, "__name__")) {
    name_ = py::str(object_.attr("__name__"));
  } else {
    name_ = py::str(py::type::of(object_).attr("__name__"));
  }
}

PySource::~PySource() {
  py::gil_scoped_acquire gil;
  object_ = py::object();
}

std::unique_ptr<control::Controller> PySource::Make() const {
  py::gil_scoped_acquire gil;
  py::object controller = object_;
  try {
    if (factory_) controller = object_();
  } catch (const py::error_already_set& e) {
    EndOnKeyboardInterrupt(e);
    throw bench::ControllerFailure("python controller " + name_ + ": making one raised " +
                                   PythonErrorText(e));
  }
  if (!py::hasattr(controller, "update")) {
    throw bench::ControllerFailure("python controller " + name_ +
                                   ": the factory returned an object without update()");
  }
  auto c = std::make_unique<PyController>(controller, name_);
  c->Reset();  // every episode starts from the controller's reset state
  return c;
}

bench::ForkHooks PythonForkHooks() {
  bench::ForkHooks hooks;
  hooks.before = [] { PyOS_BeforeFork(); };
  hooks.parent = [] { PyOS_AfterFork_Parent(); };
  hooks.child = [] { PyOS_AfterFork_Child(); };
  return hooks;
}

}  // namespace deltabench::python
