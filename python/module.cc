// The deltabench Python module's native part (deltabench._deltabench): scenarios loaded and
// checked by the bench's key table, episodes flown by bench::Episode / RunEpisode, batches
// and sweeps by the batch engine (RunBatches, RunSweep) with their writers, so that Python
// and the CLI give the same bytes. The Python package (python/deltabench/__init__.py) adds
// the keyword interface, DataFrames and the spaces of the step API.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <sys/mman.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "bench/cli/cli.h"
#include "bench/cli/mc_options.h"
#include "bench/cli/run_command.h"
#include "bench/episode/episode.h"
#include "bench/episode/external_controller.h"
#include "bench/episode/plugin_controller.h"
#include "bench/io/atomic_file.h"
#include "bench/io/data_dir.h"
#include "bench/io/errors.h"
#include "bench/io/version.h"
#include "bench/montecarlo/batch.h"
#include "bench/montecarlo/randomize.h"
#include "bench/scenario/manifest.h"
#include "bench/scenario/param_types.h"
#include "bench/scenario/plugin_library.h"
#include "bench/scenario/scenario.h"
#include "bench/studies/sweep.h"
#include "common/number_text.h"
#include "python/py_controller.h"

namespace deltabench::python {
namespace {

using bench::InputError;
using bench::ScenarioConfig;

py::array_t<double> Array(const double* p, std::size_t n) {
  return py::array_t<double>(static_cast<py::ssize_t>(n), p);
}

template <std::size_t N>
py::array_t<double> Array(const double (&a)[N]) {
  return Array(a, N);
}

py::array_t<double> Array(const Eigen::Vector3d& v) { return Array(v.data(), 3); }
py::array_t<double> Array(const Eigen::Vector4d& v) { return Array(v.data(), 4); }
py::array_t<double> Array(const Eigen::Quaterniond& q) {
  const double wxyz[4] = {q.w(), q.x(), q.y(), q.z()};
  return Array(wxyz, 4);
}

template <typename T>
py::array_t<double> Flat(const T& s) {
  static_assert(sizeof(T) % sizeof(double) == 0, "the ABI structs hold doubles only");
  return Array(reinterpret_cast<const double*>(&s), sizeof(T) / sizeof(double));
}

template <typename T>
T FromFlat(const py::array_t<double, py::array::c_style | py::array::forcecast>& a,
           const char* what) {
  T s{};
  constexpr std::size_t n = sizeof(T) / sizeof(double);
  if (a.ndim() != 1 || static_cast<std::size_t>(a.size()) != n) {
    throw py::value_error(std::string(what) + ": expected " + std::to_string(n) + " numbers, got " +
                          std::to_string(a.size()));
  }
  std::memcpy(&s, a.data(), sizeof s);
  return s;
}

void Set3(const py::handle& v, double out[3], const char* field) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(v);
  if (!a || a.size() != 3) {
    if (PyErr_Occurred()) PyErr_Clear();
    throw py::value_error(std::string("Command.") + field + ": expected 3 numbers");
  }
  for (int i = 0; i < 3; ++i) out[i] = a.data()[i];
}

// the configuration of a scenario with the overrides, the events and the controller
ScenarioConfig Load(const std::string& path, const std::vector<std::string>& sets,
                    const std::vector<std::string>& events, const py::object& controller) {
  ScenarioConfig config = bench::LoadScenario(path, sets);
  for (std::size_t i = 0; i < events.size(); ++i) {
    const std::string where = "events[" + std::to_string(i) + "]";
    config.events.push_back({where, events[i], where});
  }
  if (!controller.is_none()) config.external_controller = std::make_shared<PySource>(controller);
  return config;
}

py::object JsonToPython(const nlohmann::ordered_json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

// ---------------------------------------------------------------- failures and Ctrl-C

// A failure of the bench or the machine (the command's exit code 1): deltabench.BenchError.
class BenchFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A message of the command for Python: without "error: " and the line's end, options named
// as the module's arguments
std::string PythonText(std::string text) {
  if (text.rfind("error: ", 0) == 0) text.erase(0, 7);
  while (!text.empty() && text.back() == '\n') text.pop_back();
  for (std::size_t at = 0; (at = text.find("--resume", at)) != std::string::npos;) {
    text.replace(at, 8, "resume=True");
  }
  return text;
}

// f(), its failures of the machine (an output that cannot be written, a process that
// cannot be started) as BenchFailure; input errors and Python's own as they are
template <typename F>
auto MachineFailuresAsBenchErrors(const F& f) {
  try {
    return f();
  } catch (const InputError&) {
    throw;
  } catch (const py::builtin_exception&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw BenchFailure(PythonText(e.what()));
  }
}

// Ctrl-C while the bench flies for Python. The interpreter's SIGINT handler only notes the
// signal (KeyboardInterrupt comes at its next bytecode): while run() or batch() hold the
// interpreter, the batch would fly on, and an update() interrupted on a worker would be
// that episode's controller_error, a flight result that resume=True keeps. So, for the
// length of the call, this process's SIGINT handler notes the interrupt in memory shared
// with its children and ends the episode's process of run(); the children (run()'s episode,
// the workers) take SIGINT's default action, as the command's do, so that a terminal's
// Ctrl-C ends them and their episodes are lost (status killed: not a result, flown again by
// resume=True), and a worker about to start an episode after the interrupt ends the same way.
// When the call returns, the interrupt is raised (KeyboardInterrupt, or the program's own
// SIGINT handler). Where SIGINT is ignored or left at its default, nothing changes.
struct SharedInterrupt {
  volatile sig_atomic_t interrupted;
  volatile sig_atomic_t child;  // run()'s episode process (0: none)
};

SharedInterrupt* Shared() {
  static SharedInterrupt* shared = [] {
    void* p = ::mmap(nullptr, sizeof(SharedInterrupt), PROT_READ | PROT_WRITE,
                     MAP_SHARED | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED) throw BenchFailure("cannot map memory for the interrupt flag");
    return static_cast<SharedInterrupt*>(p);
  }();
  return shared;
}

SharedInterrupt* g_shared = nullptr;  // what the handler reads (set before it is installed)

extern "C" void OnCallInterrupt(int /*sig*/) {
  g_shared->interrupted = 1;
  const pid_t child = g_shared->child;
  if (child > 0) ::kill(child, SIGINT);
}

// In a child (run()'s episode process, a worker): SIGINT's default action; ends it as
// Ctrl-C does when the caller was interrupted already.
void EndIfInterrupted() {
  std::signal(SIGINT, SIG_DFL);
  if (g_shared != nullptr && g_shared->interrupted != 0) std::raise(SIGINT);
}

class InterruptGuard {
 public:
  InterruptGuard() {
    g_shared = Shared();
    g_shared->interrupted = 0;
    g_shared->child = 0;
    struct sigaction current {};
    ::sigaction(SIGINT, nullptr, &current);
    if (current.sa_handler == SIG_DFL || current.sa_handler == SIG_IGN) return;
    struct sigaction mine {};
    mine.sa_handler = OnCallInterrupt;
    sigemptyset(&mine.sa_mask);
    mine.sa_flags = SA_RESTART;
    installed_ = ::sigaction(SIGINT, &mine, &previous_) == 0;
  }
  ~InterruptGuard() { Restore(); }
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

  // The handler of before; raises the interrupt that came meanwhile (throws
  // py::error_already_set).
  void Finish() {
    Restore();
    if (g_shared->interrupted == 0) return;
    g_shared->interrupted = 0;
    PyErr_SetInterrupt();
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  }

 private:
  void Restore() {
    g_shared->child = 0;
    if (installed_) ::sigaction(SIGINT, &previous_, nullptr);
    installed_ = false;
  }

  struct sigaction previous_ {};
  bool installed_{false};
};

// Python's stdout and stderr flushed (what a controller printed, before its process ends)
void FlushPythonStreams() {
  for (const char* name : {"stdout", "stderr"}) {
    try {
      const py::object stream = py::module_::import("sys").attr(name);
      if (!stream.is_none()) stream.attr("flush")();
    } catch (const py::error_already_set&) {
    }
  }
}

// The interpreter's fork handlers around the fork of run()'s episode process (the caller
// holds the interpreter throughout, so the child starts holding it).
bench::ForkHooks RunForkHooks() {
  bench::ForkHooks hooks = PythonForkHooks();
  const std::function<void()> child = hooks.child;
  hooks.child = [child] {
    child();
    if (g_shared != nullptr) g_shared->child = static_cast<sig_atomic_t>(::getpid());
    EndIfInterrupted();
  };
  return hooks;
}

// The time limit of an episode [s] (0: the command's default), as --episode-timeout is checked
double CheckedTimeout(double timeout) {
  try {
    bench::CheckEpisodeTimeout(timeout);
  } catch (const InputError& e) {
    const std::string text = e.what();
    const std::string option = "--episode-timeout";
    throw InputError("timeout" + text.substr(text.rfind(option, 0) == 0 ? option.size() : 0),
                     "timeout", FormatShort(timeout), "seconds in (0, 1e9], or None");
  }
  if (timeout > 0.0) bench::SetPluginLoadTimeLimit(timeout);
  return timeout;
}

// ---------------------------------------------------------------- run

// One episode as `deltabench run` flies it (bench/cli/run_command.h): the output directory
// locked and of its kind, the episode in a process of its own (forked: a Python controller
// flies in the child, on the interpreter's copy) under the time limit, the command's files.
py::dict Run(const std::string& path, const std::vector<std::string>& sets,
             const std::vector<std::string>& events, const py::object& controller,
             const std::string& out_dir, const std::vector<std::string>& command_line,
             double timeout) {
  bench::RunJob job;
  job.config = Load(path, sets, events, controller);
  job.episode_timeout_s = CheckedTimeout(timeout);
  // every input error before anything is written, without calling the Python controller
  // here: the check builds a stand-in of its name
  ScenarioConfig check = job.config;
  if (check.external_controller) {
    check.external_controller =
        std::make_shared<bench::HeldCommandSource>(check.external_controller->name());
  }
  bench::CheckEpisode(check, !out_dir.empty());  // "": fly only (no telemetry, no files)
  job.config_path = path;
  job.out_dir = out_dir;
  job.command_line = command_line;
  job.timeout_name = "run(timeout=...)";
  job.fork_hooks = RunForkHooks();
  job.child_done = FlushPythonStreams;
  InterruptGuard interrupt;
  const bench::RunOutcome o = MachineFailuresAsBenchErrors([&] { return bench::FlyRunJob(job); });
  interrupt.Finish();
  if (!o.flew) {
    if (o.code == bench::kExitBadInput) throw InputError(PythonText(o.err));
    throw BenchFailure(PythonText(o.err));
  }
  py::dict d;
  d["summary"] = py::module_::import("json").attr("loads")(o.summary);
  d["controller"] = bench::ControllerDisplayName(job.config);
  d["wall_s"] = o.wall_s;
  return d;
}

// ---------------------------------------------------------------- batch and sweep

struct BatchArgs {
  std::string path;
  std::vector<std::string> sets;
  std::vector<std::string> randomize;
  py::object controller;
  std::string out_dir;
  std::int64_t episodes{0};
  int jobs{0};
  std::optional<std::uint64_t> seed;
  bool resume{false};
  std::string telemetry{"none"};
  std::vector<std::string> command_line;
  double timeout{0.0};
};

// BatchOptions as the CLI's batch and sweep make them (bench/cli/mc_options.cc)
bench::BatchOptions Options(const BatchArgs& a, std::uint64_t config_seed,
                            std::shared_ptr<const bench::ExternalControllerSource> source) {
  if (a.out_dir.empty()) throw InputError("out: an output directory is needed");
  bench::BatchOptions o;
  o.episodes = a.episodes;
  o.jobs = a.jobs;
  o.seed = a.seed ? *a.seed : config_seed;
  o.resume = a.resume;
  o.telemetry = bench::ParseTelemetryPolicy(a.telemetry);
  o.command_line = a.command_line;
  o.episode_timeout_s = CheckedTimeout(a.timeout);
  // the workers end as Ctrl-C ends them (see InterruptGuard)
  o.fork_hooks = PythonForkHooks();
  const std::function<void()> child = o.fork_hooks.child;
  o.fork_hooks.child = [child] {
    child();
    std::signal(SIGINT, SIG_DFL);
  };
  o.before_episode = [](std::size_t, std::int64_t) { EndIfInterrupted(); };
  o.external_controller = std::move(source);
  return o;
}

std::shared_ptr<const bench::ExternalControllerSource> Source(const py::object& controller) {
  if (controller.is_none()) return nullptr;
  return std::make_shared<PySource>(controller);
}

py::dict Batch(const BatchArgs& a) {
  const auto source = Source(a.controller);
  bench::BatchCell cell;
  cell.scenario = bench::LoadBatchScenario(a.path, a.sets, a.randomize);
  cell.scenario.config.external_controller = source;
  cell.config_path = a.path;
  cell.out_dir = a.out_dir;
  const bench::BatchOptions options = Options(a, cell.scenario.config.episode.seed, source);
  std::vector<bench::BatchCell> cells = {cell};
  InterruptGuard interrupt;
  const bench::BatchReport report =
      MachineFailuresAsBenchErrors([&] { return bench::RunBatches(cells, options); });
  interrupt.Finish();
  // episodes lost to the bench or the machine: the command's exit code 1
  if (report.lost() > 0) throw BenchFailure(PythonText(bench::LostEpisodesText(cells, report)));
  py::dict d;
  d["episodes"] = report.cells[0].episodes;
  d["ran"] = report.cells[0].ran;
  d["failed"] = report.cells[0].failed;
  d["jobs"] = report.jobs;
  d["wall_s"] = report.wall_s;
  return d;
}

py::dict Sweep(const BatchArgs& a, const std::vector<std::string>& axis_texts,
               const std::vector<std::string>& metrics, const std::string& compare) {
  if (axis_texts.empty()) throw InputError("sweep: give at least one swept key");
  std::vector<bench::SweepAxis> axes;
  for (const std::string& s : axis_texts) axes.push_back(bench::ParseSweepAxis(s));
  bench::SweepOptions so;
  so.metrics = metrics;
  bench::ValidateMetricNames(so.metrics, "metrics");
  if (!compare.empty()) {
    so.compare_key = bench::ParamRef::Resolve(compare, "compare").key();
  } else {
    for (const bench::SweepAxis& axis : axes) {
      if (axis.key == "controller.name" && axis.values.size() > 1) so.compare_key = axis.key;
    }
  }
  const bench::BatchScenario base = bench::LoadBatchScenario(a.path, a.sets, a.randomize);
  const bench::BatchOptions options = Options(a, base.config.episode.seed, Source(a.controller));
  std::ostringstream text;
  InterruptGuard interrupt;
  const int code = MachineFailuresAsBenchErrors([&] {
    return bench::RunSweep(a.path, a.sets, a.randomize, axes, so, a.out_dir, options, text);
  });
  interrupt.Finish();
  if (code != bench::kExitOk) throw BenchFailure(PythonText(text.str()));
  py::dict d;
  d["text"] = text.str();
  d["exit_code"] = code;
  py::list cells;
  for (const bench::CellSpec& c : bench::GridCells(axes)) {
    py::dict labels;
    for (const auto& [key, value] : c.labels) labels[py::str(key)] = value;
    cells.append(py::make_tuple(c.dir_name, labels));
  }
  d["cells"] = cells;
  return d;
}

// ---------------------------------------------------------------- the step API

struct PyTruth {
  physics::TruthState s;
};

class Simulator {
 public:
  Simulator(const std::string& path, std::vector<std::string> sets,
            const std::vector<std::string>& events)
      : source_(std::make_shared<bench::HeldCommandSource>("python_step")) {
    sets.push_back("controller.name=external");
    config_ = Load(path, sets, events, py::none());
    config_.external_controller = source_;
    bench::CheckEpisode(config_, false);
  }

  PyObservation Reset(std::optional<std::uint64_t> seed) {
    if (seed) config_.episode.seed = *seed;
    episode_.reset();
    summary_ = py::none();
    episode_ = std::make_unique<bench::Episode>(config_, bench::EpisodeOptions{});
    source_->held().command = messages::Command{};
    Observe();
    return last_obs_;
  }

  py::tuple Step(const py::handle& command) {
    if (!episode_) throw py::value_error("Simulator.step: call reset() first");
    if (!episode_->done()) {
      source_->held().command = ToCommand(command);
      const std::int64_t period = episode_->control_period();
      for (std::int64_t i = 0; i < period; ++i) {
        if (!episode_->Step()) break;
      }
      Observe();
    }
    py::dict info;
    const bench::TickView v = episode_->view();
    info["t"] = v.sim.state().t;
    info["truth"] = PyTruth{v.sim.state()};
    info["reference"] = last_ref_;
    const bool done = episode_->done();
    info["done"] = done;
    if (done) {
      if (summary_.is_none()) summary_ = JsonToPython(bench::ResultJson(episode_->Finish()));
      info["status"] = summary_["status"];
      info["reason"] = summary_["reason"];
      info["summary"] = summary_;
    }
    return py::make_tuple(last_obs_, info);
  }

  [[nodiscard]] bool done() const { return !episode_ || episode_->done(); }
  [[nodiscard]] double dt() const { return config_.vehicle.world.dt; }
  [[nodiscard]] double control_dt() const {
    return dt() * static_cast<double>(
                      episode_ ? episode_->control_period()
                               : std::llround(1.0 / (config_.control.outer_loop_rate * dt())));
  }
  [[nodiscard]] PyReference reference() const { return last_ref_; }
  /// The trim a trimmed start begins in (None for a still-air start): what the episode's
  /// own controllers are given by Trim, for the caller's controller to start from.
  [[nodiscard]] py::object trim_point() const {
    if (!episode_) throw py::value_error("Simulator: call reset() first");
    const messages::TrimPoint* t = episode_->trim_point();
    if (t == nullptr) return py::none();
    return py::cast(PyTrimPoint{bench::AbiTrimPoint(*t)});
  }
  [[nodiscard]] PyTruth truth() const {
    if (!episode_) throw py::value_error("Simulator: call reset() first");
    return PyTruth{episode_->view().sim.state()};
  }
  [[nodiscard]] double thrust_max() const {
    const auto& q = config_.vehicle.quad;
    return 4.0 * q.k_f * q.omega_max * q.omega_max;
  }

 private:
  void Observe() {
    messages::Observation o;
    messages::Reference r;
    if (episode_->ControlInputs(&o, &r)) {
      last_obs_ = PyObservation{bench::AbiObservation(o, DELTABENCH_CONTROLLER_ABI_VERSION)};
      last_ref_ = PyReference{bench::AbiReference(r)};
    }
  }

  ScenarioConfig config_;
  std::shared_ptr<bench::HeldCommandSource> source_;
  std::unique_ptr<bench::Episode> episode_;
  PyObservation last_obs_;
  PyReference last_ref_;
  py::object summary_ = py::none();
};

// the InputError of the Python package (a ValueError carrying the key)
void TranslateInputError(const InputError& e) {
  const py::object cls = py::module_::import("deltabench").attr("InputError");
  const py::object err = cls(e.what(), e.key(), e.value(), e.expected());
  PyErr_SetObject(cls.ptr(), err.ptr());
}

#define DB_ARRAY(T, member, field) \
  def_property_readonly(#field, [](const T& x) { return Array(x.member.field); })
#define DB_SCALAR(T, member, field) \
  def_property_readonly(#field, [](const T& x) { return x.member.field; })

}  // namespace
}  // namespace deltabench::python

using namespace deltabench;          // NOLINT
using namespace deltabench::python;  // NOLINT

namespace {

// Estimate: the flight computer's state estimate
void BindEstimate(py::module_& m) {
  py::class_<PyEstimate>(m, "Estimate", "the flight computer's state estimate (dbc_estimate)")
      .DB_SCALAR(PyEstimate, e, stamp)
      .def_property_readonly("valid", [](const PyEstimate& x) { return x.e.valid > 0.0; })
      .DB_ARRAY(PyEstimate, e, p_WB)
      .DB_ARRAY(PyEstimate, e, v_WB)
      .DB_ARRAY(PyEstimate, e, q_WB)
      .DB_ARRAY(PyEstimate, e, omega_B)
      .DB_ARRAY(PyEstimate, e, accel_bias_B)
      .DB_ARRAY(PyEstimate, e, gyro_bias_B)
      .DB_ARRAY(PyEstimate, e, covariance_diag)
      .def("array", [](const PyEstimate& x) { return Flat(x.e); });
}

// Observation: what a controller is shown
void BindObservation(py::module_& m) {
  py::class_<PyObservation>(m, "Observation",
                            "what a controller is shown (dbc_observation): the sensors and the "
                            "state estimate, never the truth")
      .DB_SCALAR(PyObservation, o, t)
      .DB_SCALAR(PyObservation, o, mocap_stamp)
      .DB_ARRAY(PyObservation, o, p_WB)
      .DB_ARRAY(PyObservation, o, q_WB)
      .DB_ARRAY(PyObservation, o, v_WB)
      .DB_SCALAR(PyObservation, o, imu_stamp)
      .DB_ARRAY(PyObservation, o, specific_force_B)
      .DB_ARRAY(PyObservation, o, omega_B)
      .DB_SCALAR(PyObservation, o, servo_stamp)
      .DB_ARRAY(PyObservation, o, servo_q)
      .DB_ARRAY(PyObservation, o, servo_q_dot)
      .DB_ARRAY(PyObservation, o, motor_command)
      .def_property_readonly("estimate",
                             [](const PyObservation& x) { return PyEstimate{x.o.estimate}; })
      .def(
          "array", [](const PyObservation& x) { return Flat(x.o); },
          "every field in the ABI's order (deltabench.OBSERVATION_FIELDS)")
      .def_static("from_array",
                  [](const py::array_t<double, py::array::c_style | py::array::forcecast>& a) {
                    return PyObservation{FromFlat<dbc_observation>(a, "Observation.from_array")};
                  });
}

// Reference: the planner's references
void BindReference(py::module_& m) {
  py::class_<PyReference>(m, "Reference", "the planner's references (dbc_reference)")
      .DB_ARRAY(PyReference, r, p_WB)
      .DB_ARRAY(PyReference, r, v_WB)
      .DB_ARRAY(PyReference, r, a_WB)
      .DB_ARRAY(PyReference, r, j_WB)
      .DB_SCALAR(PyReference, r, yaw)
      .DB_SCALAR(PyReference, r, yaw_rate)
      .DB_SCALAR(PyReference, r, effector_frame)
      .DB_ARRAY(PyReference, r, p_E)
      .DB_ARRAY(PyReference, r, v_E)
      .DB_ARRAY(PyReference, r, a_E)
      .def("array", [](const PyReference& x) { return Flat(x.r); });
}

// TrimPoint: the steady flight a trimmed start begins in
void BindTrimPoint(py::module_& m) {
  py::class_<PyTrimPoint>(m, "TrimPoint",
                          "the steady flight a trimmed start begins in (dbc_trim_point): what "
                          "trim(point) is given")
      .DB_SCALAR(PyTrimPoint, p, t)
      .DB_ARRAY(PyTrimPoint, p, p_WB)
      .DB_ARRAY(PyTrimPoint, p, v_WB)
      .DB_ARRAY(PyTrimPoint, p, q_WB)
      .DB_SCALAR(PyTrimPoint, p, thrust)
      .DB_ARRAY(PyTrimPoint, p, motor_omega)
      .DB_ARRAY(PyTrimPoint, p, force_W)
      .DB_ARRAY(PyTrimPoint, p, torque_B)
      .DB_ARRAY(PyTrimPoint, p, servo_q)
      .def_property_readonly("reference",
                             [](const PyTrimPoint& x) { return PyReference{x.p.reference}; });
}

// Command: what a controller returns, built from Python
void BindCommand(py::module_& m) {
  py::class_<PyCommand>(m, "Command",
                        "what a controller returns (dbc_command): thrust [N], body rates "
                        "[rad/s], torque feed-forward [N m], servo velocities [rad/s]")
      .def(py::init([](double thrust, const py::object& body_rates, const py::object& torque_ff,
                       const py::object& servo_velocity) {
             PyCommand c;
             c.c.thrust = thrust;
             if (!body_rates.is_none()) Set3(body_rates, c.c.body_rates, "body_rates");
             if (!torque_ff.is_none()) Set3(torque_ff, c.c.torque_ff, "torque_ff");
             if (!servo_velocity.is_none())
               Set3(servo_velocity, c.c.servo_velocity, "servo_velocity");
             return c;
           }),
           py::arg("thrust") = 0.0, py::arg("body_rates") = py::none(),
           py::arg("torque_ff") = py::none(), py::arg("servo_velocity") = py::none())
      .def_property(
          "thrust", [](const PyCommand& x) { return x.c.thrust; },
          [](PyCommand& x, double v) { x.c.thrust = v; })
      .def_property(
          "body_rates", [](const PyCommand& x) { return Array(x.c.body_rates); },
          [](PyCommand& x, const py::object& v) { Set3(v, x.c.body_rates, "body_rates"); })
      .def_property(
          "torque_ff", [](const PyCommand& x) { return Array(x.c.torque_ff); },
          [](PyCommand& x, const py::object& v) { Set3(v, x.c.torque_ff, "torque_ff"); })
      .def_property(
          "servo_velocity", [](const PyCommand& x) { return Array(x.c.servo_velocity); },
          [](PyCommand& x, const py::object& v) { Set3(v, x.c.servo_velocity, "servo_velocity"); })
      .def("array", [](const PyCommand& x) { return Flat(x.c); })
      .def_static("from_array",
                  [](const py::array_t<double, py::array::c_style | py::array::forcecast>& a) {
                    return PyCommand{FromFlat<dbc_command>(a, "Command.from_array")};
                  });
}

// Truth: the simulator's true state
void BindTruth(py::module_& m) {
  py::class_<PyTruth>(m, "Truth", "the simulator's true state (for analysis, never a controller)")
      .def_property_readonly("t", [](const PyTruth& x) { return x.s.t; })
      .def_property_readonly("p_WB", [](const PyTruth& x) { return Array(x.s.p_WB); })
      .def_property_readonly("q_WB", [](const PyTruth& x) { return Array(x.s.q_WB); })
      .def_property_readonly("v_WB", [](const PyTruth& x) { return Array(x.s.v_WB); })
      .def_property_readonly("omega_B", [](const PyTruth& x) { return Array(x.s.omega_B); })
      .def_property_readonly("motor_omega", [](const PyTruth& x) { return Array(x.s.motor_omega); })
      .def_property_readonly("servo_q", [](const PyTruth& x) { return Array(x.s.servo_q); })
      .def_property_readonly("servo_q_dot", [](const PyTruth& x) { return Array(x.s.servo_q_dot); })
      .def_property_readonly("p_WE", [](const PyTruth& x) { return Array(x.s.p_WE); })
      .def_property_readonly("v_WE", [](const PyTruth& x) { return Array(x.s.v_WE); })
      .def_property_readonly("wind_W", [](const PyTruth& x) { return Array(x.s.wind_W); })
      .def_property_readonly("payload_attached",
                             [](const PyTruth& x) { return x.s.payload_attached; })
      .def_property_readonly("payload_mass", [](const PyTruth& x) { return x.s.payload_mass; })
      .def_property_readonly("p_WP", [](const PyTruth& x) { return Array(x.s.p_WP); });
}

// check_scenario and run: one scenario, one episode
void BindEpisodeFunctions(py::module_& m) {
  m.def(
      "check_scenario",
      [](const std::string& path, const std::vector<std::string>& sets) {
        const ScenarioConfig c = bench::LoadScenario(path, sets);
        py::dict d;
        d["controller"] = c.controller;
        d["duration"] = c.episode.duration;
        d["seed"] = c.episode.seed;
        d["dt"] = c.vehicle.world.dt;
        d["outer_loop_rate"] = c.control.outer_loop_rate;
        d["arm"] = c.vehicle.arm.enabled;
        return d;
      },
      py::arg("path"), py::arg("sets"));

  m.def("run", &Run, py::arg("path"), py::arg("sets"), py::arg("events"), py::arg("controller"),
        py::arg("out"), py::arg("command_line"), py::arg("timeout"));
}

// batch and sweep: the batch engine
void BindBatchFunctions(py::module_& m) {
  m.def(
      "batch",
      [](const std::string& path, const std::vector<std::string>& sets,
         const std::vector<std::string>& randomize, const py::object& controller,
         const std::string& out, std::int64_t episodes, int jobs, std::optional<std::uint64_t> seed,
         bool resume, const std::string& telemetry, const std::vector<std::string>& command_line,
         double timeout) {
        return Batch({path, sets, randomize, controller, out, episodes, jobs, seed, resume,
                      telemetry, command_line, timeout});
      },
      py::arg("path"), py::arg("sets"), py::arg("randomize"), py::arg("controller"), py::arg("out"),
      py::arg("episodes"), py::arg("jobs"), py::arg("seed"), py::arg("resume"),
      py::arg("telemetry"), py::arg("command_line"), py::arg("timeout"));

  m.def(
      "sweep",
      [](const std::string& path, const std::vector<std::string>& sets,
         const std::vector<std::string>& randomize, const std::vector<std::string>& axes,
         const std::vector<std::string>& metrics, const std::string& compare,
         const py::object& controller, const std::string& out, std::int64_t episodes, int jobs,
         std::optional<std::uint64_t> seed, bool resume, const std::string& telemetry,
         const std::vector<std::string>& command_line, double timeout) {
        return Sweep({path, sets, randomize, controller, out, episodes, jobs, seed, resume,
                      telemetry, command_line, timeout},
                     axes, metrics, compare);
      },
      py::arg("path"), py::arg("sets"), py::arg("randomize"), py::arg("axes"), py::arg("metrics"),
      py::arg("compare"), py::arg("controller"), py::arg("out"), py::arg("episodes"),
      py::arg("jobs"), py::arg("seed"), py::arg("resume"), py::arg("telemetry"),
      py::arg("command_line"), py::arg("timeout"));
}

// Simulator: the step API
void BindSimulator(py::module_& m) {
  py::class_<Simulator>(m, "Simulator")
      .def(
          py::init<const std::string&, std::vector<std::string>, const std::vector<std::string>&>(),
          py::arg("path"), py::arg("sets"), py::arg("events"))
      .def("reset", &Simulator::Reset, py::arg("seed") = py::none())
      .def("step", &Simulator::Step, py::arg("command"))
      .def_property_readonly("done", &Simulator::done)
      .def_property_readonly("dt", &Simulator::dt)
      .def_property_readonly("control_dt", &Simulator::control_dt)
      .def_property_readonly("reference", &Simulator::reference)
      .def_property_readonly("trim_point", &Simulator::trim_point)
      .def_property_readonly("truth", &Simulator::truth)
      .def_property_readonly("thrust_max", &Simulator::thrust_max);
}

}  // namespace

PYBIND11_MODULE(_deltabench, m) {
  m.doc() = "deltabench's native part; use the deltabench package";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      TranslateInputError(e);
    } catch (const BenchFailure& e) {
      PyErr_SetString(py::module_::import("deltabench").attr("BenchError").ptr(), e.what());
    } catch (const bench::OutputError& e) {
      PyErr_SetString(py::module_::import("deltabench").attr("BenchError").ptr(), e.what());
    }
  });
  BindEstimate(m);
  BindObservation(m);
  BindReference(m);
  BindTrimPoint(m);
  BindCommand(m);
  BindTruth(m);
  BindEpisodeFunctions(m);
  BindBatchFunctions(m);
  BindSimulator(m);
  m.attr("ABI_VERSION") = DELTABENCH_CONTROLLER_ABI_VERSION;
  m.attr("VERSION") = deltabench::bench::Version();
  // the shipped configs of an installed module (the package gives the directory it was
  // installed beside) and `python3 -m deltabench`: the command's commands, in this process
  // the command's check of a --seed text, for the seeds given to the package
  m.def(
      "parse_seed",
      [](const std::string& text, const std::string& name) {
        try {
          return bench::ParseSeedOption(text, name);
        } catch (const InputError& e) {
          throw InputError(e.what(), name, text,
                           "an integer in [0, " +
                               std::to_string(std::numeric_limits<std::uint64_t>::max()) + "]");
        }
      },
      py::arg("text"), py::arg("name"));
  m.def("set_data_dir", &deltabench::bench::SetDataDir, py::arg("dir"));
  m.def("data_dir", &deltabench::bench::DataDir);
  m.def(
      "main",
      [](const std::vector<std::string>& args) {
        const int code = deltabench::bench::RunCli(args, std::cout, std::cerr);
        std::cout.flush();
        return code;
      },
      py::arg("args"), py::call_guard<py::gil_scoped_release>());
}
