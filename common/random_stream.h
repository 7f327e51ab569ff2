#pragma once

#include <cmath>
#include <cstdint>

namespace deltabench {

/// A counter-based random stream: draw n of stream (seed, id) is a pure function of
/// (seed, id, n), so a stream can be re-created anywhere (any worker, any process) and
/// gives the same numbers. There is no global generator in the project: every consumer
/// (wind components, each sensor, parameter draws) owns its stream, derived from the
/// episode seed with `Derive`.
///
/// The mixing function is SplitMix64's finaliser applied to a Weyl sequence keyed by a
/// hash of (seed, id); normals come from the Box–Muller transform, computed with
/// std::log/std::sqrt/std::cos only, so results do not depend on the standard
/// library's distribution classes.
class RandomStream {
 public:
  RandomStream(std::uint64_t seed, std::uint64_t stream_id)
      : key_(Mix(Mix(seed ^ 0x6a09e667f3bcc909ULL) ^ (stream_id + 0x9e3779b97f4a7c15ULL))) {}

  /// A child stream, independent of this one and of its other children.
  [[nodiscard]] RandomStream Derive(std::uint64_t child_id) const {
    return RandomStream(key_, child_id);
  }

  /// Uniform 64-bit integer.
  std::uint64_t NextU64() { return Mix(key_ + (counter_++) * 0x9e3779b97f4a7c15ULL); }

  /// Uniform in [0, 1) with 53 random bits.
  double Uniform() { return static_cast<double>(NextU64() >> 11) * 0x1.0p-53; }

  /// Uniform in [a, b).
  double Uniform(double a, double b) { return a + (b - a) * Uniform(); }

  /// Standard normal N(0, 1).
  double Normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    // u1 in (0, 1] so that log(u1) is finite
    const double u1 = 1.0 - Uniform();
    const double u2 = Uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 2.0 * M_PI * u2;
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
  }

  /// Normal N(mean, sigma^2).
  double Normal(double mean, double sigma) { return mean + sigma * Normal(); }

  /// How many 64-bit draws this stream has made.
  [[nodiscard]] std::uint64_t counter() const { return counter_; }

 private:
  static constexpr std::uint64_t Mix(std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }

  std::uint64_t key_;
  std::uint64_t counter_{0};
  double spare_{0.0};
  bool has_spare_{false};
};

/// Fixed stream ids under an episode seed, so that changing one consumer never shifts
/// another's numbers (common random numbers across controllers).
namespace streams {
inline constexpr std::uint64_t kParameters = 1;
inline constexpr std::uint64_t kWind = 2;
inline constexpr std::uint64_t kImu = 3;
inline constexpr std::uint64_t kMocap = 4;
inline constexpr std::uint64_t kEncoders = 5;
inline constexpr std::uint64_t kInitialState = 6;
}  // namespace streams

}  // namespace deltabench
