#pragma once

#include <algorithm>
#include <optional>

namespace deltabench::control {

/// When a controller's outer loop runs: at a fixed period on the controller's own clock
/// (Observation::t), whatever rate Update is called at. Shared by the built-in controllers.
class OuterLoopSchedule {
 public:
  explicit OuterLoopSchedule(double period) : period_(period) {}

  /// Forgets every step: the next Due starts the schedule afresh.
  void Reset() {
    started_ = false;
    t_last_ = 0.0;
    t_next_ = 0.0;
  }

  /// The time step of the outer step due at `t`, or nothing when none is due. The first call
  /// (and a clock that went back) starts the schedule at `t` with a step of one period;
  /// afterwards a step is due once `t` reaches the next multiple of the period (to 1e-6 of a
  /// period), with dt = the time since the last step, at most 5 periods.
  std::optional<double> Due(double t) {
    const double eps = 1e-6 * period_;
    const bool restart = !started_ || t < t_last_;
    if (!restart && t < t_next_ - eps) return std::nullopt;
    const double dt = restart ? period_ : std::min(t - t_last_, 5.0 * period_);
    if (restart) t_next_ = t;
    while (t_next_ <= t + eps) t_next_ += period_;
    t_last_ = t;
    started_ = true;
    return dt;
  }

  [[nodiscard]] double period() const { return period_; }

 private:
  double period_;
  bool started_{false};
  double t_last_{0.0};
  double t_next_{0.0};
};

}  // namespace deltabench::control
