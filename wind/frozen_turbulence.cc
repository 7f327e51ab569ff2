#include "wind/frozen_turbulence.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace deltabench::wind {

namespace {
// grid indices beyond this are treated as invalid (non-finite or absurd coordinates)
constexpr double kMaxIndex = 1e15;
// a query within this fraction of a grid cell of a grid point is taken at the grid point
constexpr double kSnap = 1e-6;
}  // namespace

FrozenTurbulence::FrozenTurbulence(const std::array<RationalShape, 3>& shapes,
                                   const TurbulenceParameters& params, const MeanWindProfile& mean,
                                   const FrozenFieldOptions& options, const RandomStream& stream)
    : mean_(mean), mode_(options.mode), v_min_(options.v_min), e_hat_(mean.along_W()) {
  if (!(options.v_min > 0.0) || !(options.history > 0.0) || !(options.physics_dt > 0.0) ||
      !std::isfinite(options.history) || !std::isfinite(options.physics_dt)) {
    throw std::invalid_argument(
        "wind.turbulence: v_min, history and physics_dt must be finite and > 0");
  }
  convection_speed_ = std::max(params.convection_speed, v_min_);
  grid_step_ = convection_speed_ * options.physics_dt;
  const double cells = std::ceil(options.history / grid_step_) + 2.0;
  if (cells > static_cast<double>(kMaxSamples)) {
    throw std::invalid_argument(
        "wind.history: " + std::to_string(options.history) + " m at a grid step of " +
        std::to_string(grid_step_) + " m needs " + std::to_string(cells) + " samples (at most " +
        std::to_string(kMaxSamples) + "); shorten the history or raise the physics dt");
  }
  capacity_ = static_cast<std::int64_t>(cells);
  offset_ = capacity_ - 2;
  jump_limit_ =
      std::max(static_cast<double>(capacity_), 50.0 * params.filter_length.maxCoeff() / grid_step_);

  filters_.reserve(3);
  streams_.reserve(3);
  for (int c = 0; c < 3; ++c) {
    filters_.emplace_back(shapes[static_cast<size_t>(c)], params.sigma(c), params.filter_length(c),
                          grid_step_);
    streams_.push_back(stream.Derive(static_cast<std::uint64_t>(c)));
  }
  // the ring holds a power of two of samples (an index is a mask, not a division); only the
  // newest capacity_ of them are ever read
  std::size_t ring_size = 1;
  while (ring_size < static_cast<std::size_t>(capacity_)) ring_size *= 2;
  ring_mask_ = ring_size - 1;
  ring_.assign(ring_size, Eigen::Vector3d::Zero());
  // stationary start at grid index 0 (xi = -offset * grid_step)
  for (int c = 0; c < 3; ++c) {
    filters_[static_cast<size_t>(c)].DrawStationary(streams_[static_cast<size_t>(c)]);
    Slot(0)(c) = filters_[static_cast<size_t>(c)].Output();
  }
  newest_ = 0;
}

Eigen::Vector3d& FrozenTurbulence::Slot(std::int64_t k) {
  return ring_[static_cast<std::size_t>(k) & ring_mask_];  // k >= 0
}

void FrozenTurbulence::GenerateUpTo(std::int64_t k) {
  if (k <= newest_) return;
  if (static_cast<double>(k - newest_) > jump_limit_) {
    // a jump far beyond the correlation length: restart from the stationary distribution
    newest_ = k - capacity_ + 1;
    for (int c = 0; c < 3; ++c) {
      filters_[static_cast<size_t>(c)].DrawStationary(streams_[static_cast<size_t>(c)]);
      Slot(newest_)(c) = filters_[static_cast<size_t>(c)].Output();
    }
  }
  while (newest_ < k) {
    ++newest_;
    Eigen::Vector3d& slot = Slot(newest_);
    for (int c = 0; c < 3; ++c) {
      slot(c) = filters_[static_cast<size_t>(c)].Step(streams_[static_cast<size_t>(c)]);
    }
  }
}

Eigen::Vector3d FrozenTurbulence::ComponentsAt(double xi) {
  double x = xi / grid_step_ + static_cast<double>(offset_);
  if (!std::isfinite(x) || std::abs(x) > kMaxIndex) {
    return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  }
  const double nearest = std::round(x);
  if (std::abs(x - nearest) <= kSnap) x = nearest;
  const auto upper = static_cast<std::int64_t>(std::ceil(x));
  GenerateUpTo(upper);
  // points downstream of the kept history see the oldest kept sample
  const std::int64_t oldest = std::max<std::int64_t>(0, newest_ - capacity_ + 1);
  if (x <= static_cast<double>(oldest)) return Slot(oldest);
  const auto lower = static_cast<std::int64_t>(std::floor(x));
  const double f = x - static_cast<double>(lower);
  if (f == 0.0) return Slot(lower);
  return (1.0 - f) * Slot(lower) + f * Slot(lower + 1);
}

double FrozenTurbulence::CoordinateOf(double t, const Eigen::Vector3d& p_W) const {
  if (mode_ == ConvectionSpeed::kMean) {
    return convection_speed_ * (t - t0_) - (p_W - p0_).dot(mean_.along_W());
  }
  return s_ - (p_W - p_ref_).dot(e_hat_);
}

Eigen::Vector3d FrozenTurbulence::ToWorld(const Eigen::Vector3d& uvw) const {
  return uvw(0) * mean_.along_W() + uvw(1) * mean_.across_W() + uvw(2) * Eigen::Vector3d::UnitZ();
}

Eigen::Vector3d FrozenTurbulence::VelocityAt(double t, const Eigen::Vector3d& p_W) {
  // a query before any Advance() anchors the field at the origin and t = 0
  anchored_ = true;
  return ToWorld(ComponentsAt(CoordinateOf(t, p_W)));
}

void FrozenTurbulence::Advance(double t, const Eigen::Vector3d& p_WB, const Eigen::Vector3d& v_WB) {
  if (mode_ == ConvectionSpeed::kMean) {
    if (!anchored_) {
      anchored_ = true;
      t0_ = t;
      p0_ = p_WB;
    }
  } else {
    const Eigen::Vector3d rel_W = mean_.VelocityAt(p_WB.z()) - v_WB;
    const double speed = rel_W.norm();
    if (!anchored_) {
      anchored_ = true;
    } else {
      const double dt = std::max(0.0, t - t_prev_);
      s_ += std::max(speed, v_min_) * dt;
    }
    t_prev_ = t;
    p_ref_ = p_WB;
    e_hat_ = speed > 1e-9 ? Eigen::Vector3d(rel_W / speed) : mean_.along_W();
  }
  // keep the generator level with the reference point
  ComponentsAt(CoordinateOf(t, p_WB));
}

double FrozenTurbulence::variance(int channel) const { return filter(channel).variance(); }

const ShapingFilter& FrozenTurbulence::filter(int channel) const {
  return filters_.at(static_cast<size_t>(channel));
}

}  // namespace deltabench::wind
