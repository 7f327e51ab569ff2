#include "estimator/imu_history.h"

#include <algorithm>
#include <cmath>

namespace deltabench::estimator {

ImuHistory::ImuHistory(std::size_t capacity) : samples_(std::max<std::size_t>(capacity, 2)) {}

void ImuHistory::Push(const ImuInput& sample) {
  std::size_t index = head_ + size_;
  if (index >= samples_.size()) {
    index -= samples_.size();
  }
  samples_[index] = sample;
  ++size_;
}

void ImuHistory::PopFront() {
  if (++head_ == samples_.size()) {
    head_ = 0;
  }
  --size_;
}

ImuInput ImuHistory::DropThrough(double t) {
  ImuInput last = front();
  if (last.stamp > t + kStampTolerance) {
    // before the buffered span: the first sample held backward
    last.stamp = t;
    return last;
  }
  while (!empty() && front().stamp <= t + kStampTolerance) {
    last = front();
    PopFront();
  }
  if (empty() || std::abs(last.stamp - t) <= kStampTolerance) {
    last.stamp = t;
    return last;
  }
  return Interpolate(last, front(), t);
}

void ImuHistory::AdvanceTo(double t, double gravity, NavState* state) {
  while (!empty() && front().stamp <= state->t + kStampTolerance) {
    PopFront();
  }
  while (!empty() && front().stamp <= t + kStampTolerance) {
    StrapdownStep(front(), gravity, state);
    PopFront();
  }
  if (!empty() && t > state->t + kStampTolerance) {
    StrapdownStep(Interpolate(state->imu, front(), t), gravity, state);
  }
}

void ImuHistory::PropagateToNewest(double gravity, NavState* state) const {
  for (std::size_t i = 0; i < size_; ++i) {
    const ImuInput& sample = (*this)[i];
    if (sample.stamp > state->t + kStampTolerance) {
      StrapdownStep(sample, gravity, state);
    }
  }
}

}  // namespace deltabench::estimator
