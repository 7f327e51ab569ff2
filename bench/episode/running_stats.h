#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace deltabench::bench {

/// Streaming statistics of a scalar series in O(1) memory (Welford's update):
/// count, mean, standard deviation, root mean square, min, max.
class RunningStats {
 public:
  void Add(double x) {
    ++n_;
    const double d = x - mean_;
    mean_ += d / static_cast<double>(n_);
    m2_ += d * (x - mean_);
    sum_sq_ += x * x;
    min_ = std::min(min_, x);
    max_ = std::max(max_, x);
  }
  [[nodiscard]] std::int64_t count() const { return n_; }
  [[nodiscard]] double mean() const { return n_ > 0 ? mean_ : 0.0; }
  /// Population standard deviation (divides by n).
  [[nodiscard]] double stddev() const {
    return n_ > 0 ? std::sqrt(std::max(0.0, m2_ / static_cast<double>(n_))) : 0.0;
  }
  [[nodiscard]] double rms() const {
    return n_ > 0 ? std::sqrt(sum_sq_ / static_cast<double>(n_)) : 0.0;
  }
  [[nodiscard]] double min() const { return n_ > 0 ? min_ : 0.0; }
  [[nodiscard]] double max() const { return n_ > 0 ? max_ : 0.0; }

 private:
  std::int64_t n_{0};
  double mean_{0.0};
  double m2_{0.0};
  double sum_sq_{0.0};
  double min_{std::numeric_limits<double>::infinity()};
  double max_{-std::numeric_limits<double>::infinity()};
};

}  // namespace deltabench::bench
