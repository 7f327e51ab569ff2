#pragma once

#include <cstddef>
#include <vector>

#include "estimator/nav_state.h"
#include "estimator/state_estimator.h"

namespace deltabench::estimator {

/// Stamps closer than this are the same instant [s] (stamps are k * dt in doubles).
inline constexpr double kStampTolerance = 1.0e-9;

/// A ring buffer of IMU samples in time order, its storage allocated once at
/// construction: the samples a delayed-horizon filter has not yet consumed.
class ImuHistory {
 public:
  /// Room for `capacity` (>= 2) samples.
  explicit ImuHistory(std::size_t capacity);

  void Clear() {
    head_ = 0;
    size_ = 0;
  }
  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] std::size_t capacity() const { return samples_.size(); }
  [[nodiscard]] bool empty() const { return size_ == 0; }
  [[nodiscard]] bool full() const { return size_ == samples_.size(); }
  /// Sample i, 0 the oldest. Requires i < size().
  [[nodiscard]] const ImuInput& operator[](std::size_t i) const {
    std::size_t index = head_ + i;
    if (index >= samples_.size()) {
      index -= samples_.size();
    }
    return samples_[index];
  }
  [[nodiscard]] const ImuInput& front() const { return samples_[head_]; }
  /// Appends a sample; requires !full() and a stamp after the newest.
  void Push(const ImuInput& sample);
  /// Drops the oldest sample; requires !empty().
  void PopFront();

  /// Drops the samples stamped at or before `t` and returns the IMU signal at `t`: the
  /// interpolation between the last dropped sample and the next, or the nearest sample
  /// held where `t` lies outside the buffered span. Requires !empty().
  ImuInput DropThrough(double t);
  /// Propagates `state` from state->t to `t` through the buffered samples and drops those
  /// it consumed (stamped at or before t); the last step ends at t on the interpolated
  /// signal. Samples stamped at or before state->t are dropped unused. Stops at the
  /// newest sample when t lies beyond it.
  void AdvanceTo(double t, double gravity, NavState* state);
  /// Propagates `state` through every buffered sample after state->t, to the newest
  /// stamp, dropping nothing.
  void PropagateToNewest(double gravity, NavState* state) const;

 private:
  std::vector<ImuInput> samples_;
  std::size_t head_{0};
  std::size_t size_{0};
};

}  // namespace deltabench::estimator
