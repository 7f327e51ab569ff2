// The wind-notes validation recipe for the turbulence models, run through the public
// factory: 64 independent runs of max(600 s, 250 tau) each from the stationary start,
// variance, autocorrelation at 0.25/0.5/1/2 tau and Welch PSD in 1/3-decade bands against
// the exact PSD of the SAMPLED process, at two time steps (0.01 s and 0.05 s).

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "wind/frozen_turbulence.h"
#include "wind/shaping_filter.h"
#include "wind/test/spectral_utils.h"
#include "wind/wind_config.h"
#include "wind/wind_factory.h"

namespace deltabench::wind {
namespace {

using test::Band;
using test::NextPowerOfTwo;
using test::SampledProcess;
using test::WelchPsd;

constexpr int kRuns = 64;
constexpr double kMeanSpeed = 10.0;     // m/s, convection speed of the recipe runs
constexpr double kDirectionDeg = 30.0;  // mean wind direction (checks the rotation too)

/// What the recipe compares one channel against.
struct ChannelTheory {
  std::string name;
  double variance;                         // (m/s)^2, of the process
  double sigma2;                           // (m/s)^2, the configured sigma^2 (reported)
  double tau;                              // s
  double c;                                // variance tolerance constant
  double acf_tolerance;                    // absolute
  std::function<double(double)> acf;       // rho(lag [s])
  std::function<double(double)> spectrum;  // two-sided S(theta) of the sampled process
};

struct ChannelResult {
  double var_ratio;  // measured variance / process variance
  double var_tolerance;
  double acf_error;     // worst |rho_hat - rho|
  double psd_error_db;  // worst |band error| in dB
  double psd_margin;    // worst band error / its tolerance
  int bands;
};

WindConfig RecipeConfig(TurbulenceModel model, TurbulenceForm form, const Eigen::Vector3d& sigma,
                        const Eigen::Vector3d& length) {
  WindConfig c;
  c.mean.speed = kMeanSpeed;
  c.mean.direction_deg = kDirectionDeg;
  c.turbulence.model = model;
  c.turbulence.form = form;
  c.turbulence.intensity = TurbulenceIntensity::kDirect;
  c.turbulence.sigma = sigma;
  c.turbulence.length = length;
  c.turbulence.height = 5.0;
  return c;
}

std::array<ChannelResult, 3> RunRecipe(const WindConfig& config, double dt,
                                       const std::array<ChannelTheory, 3>& theory,
                                       const std::string& label, std::uint64_t first_seed) {
  double tau_max = 0.0;
  for (const auto& th : theory) tau_max = std::max(tau_max, th.tau);
  const double duration = std::max(600.0, 250.0 * tau_max);
  const auto n = static_cast<size_t>(std::llround(duration / dt));

  const double a = kDirectionDeg * M_PI / 180.0;
  const Eigen::Vector3d along(std::cos(a), std::sin(a), 0.0);
  const Eigen::Vector3d across(-std::sin(a), std::cos(a), 0.0);
  const Eigen::Vector3d p0(1.0, -2.0, 5.0);

  std::array<std::vector<int>, 3> lags;
  const std::array<double, 4> lag_taus = {0.25, 0.5, 1.0, 2.0};
  std::vector<WelchPsd> welch;
  for (int c = 0; c < 3; ++c) {
    for (double m : lag_taus)
      lags[c].push_back(static_cast<int>(std::lround(m * theory[c].tau / dt)));
    welch.emplace_back(NextPowerOfTwo(50.0 * theory[c].tau / dt), dt);
  }
  std::array<double, 3> sum_sq{};
  std::array<std::array<double, 4>, 3> sum_lag{};

  std::array<std::vector<double>, 3> x;
  for (auto& v : x) v.resize(n);
  for (int run = 0; run < kRuns; ++run) {
    auto field = MakeWindField(config, dt, first_seed + static_cast<std::uint64_t>(run));
    for (size_t k = 0; k < n; ++k) {
      const double t = static_cast<double>(k) * dt;
      field->Advance(t, p0, Eigen::Vector3d::Zero());
      const Eigen::Vector3d w = field->VelocityAt(t, p0) - kMeanSpeed * along;
      x[0][k] = w.dot(along);
      x[1][k] = w.dot(across);
      x[2][k] = w.z();
    }
    for (int c = 0; c < 3; ++c) {
      const auto& s = x[static_cast<size_t>(c)];
      double ss = 0.0;
      for (double v : s) ss += v * v;
      sum_sq[c] += ss;
      for (size_t j = 0; j < 4; ++j) {
        const auto lag = static_cast<size_t>(lags[c][j]);
        double acc = 0.0;
        for (size_t k = 0; k + lag < n; ++k) acc += s[k] * s[k + lag];
        sum_lag[c][j] += acc;
      }
      welch[static_cast<size_t>(c)].Add(s);
    }
  }

  std::array<ChannelResult, 3> results{};
  const double total = static_cast<double>(kRuns) * duration;
  for (int c = 0; c < 3; ++c) {
    const ChannelTheory& th = theory[c];
    ChannelResult& r = results[c];
    const double var = sum_sq[c] / (static_cast<double>(kRuns) * static_cast<double>(n));
    r.var_ratio = var / th.variance;
    r.var_tolerance = 4.0 * std::sqrt(th.c * th.tau / total);
    r.acf_error = 0.0;
    for (size_t j = 0; j < 4; ++j) {
      const auto lag = static_cast<size_t>(lags[c][j]);
      const double cov =
          sum_lag[c][j] / (static_cast<double>(kRuns) * static_cast<double>(n - lag));
      const double rho = cov / var;
      r.acf_error = std::max(r.acf_error, std::abs(rho - th.acf(static_cast<double>(lag) * dt)));
    }
    const WelchPsd& w = welch[static_cast<size_t>(c)];
    const std::vector<double> psd = w.Psd();
    const std::vector<Band> bands = test::ThirdDecadeBands(w.n_fft());
    r.bands = static_cast<int>(bands.size());
    r.psd_error_db = 0.0;
    r.psd_margin = 0.0;
    for (const Band& b : bands) {
      double meas = 0.0;
      double theo = 0.0;
      for (int k = b.k_lo; k < b.k_hi; ++k) {
        meas += psd[static_cast<size_t>(k)];
        theo += 2.0 * dt * th.spectrum(2.0 * M_PI * k / w.n_fft());
      }
      const int m = b.k_hi - b.k_lo;
      const double err = 10.0 * std::log10(meas / theo);
      // 1.43 / sqrt(N_seg m) is the RELATIVE standard deviation of a band average of a
      // Hann, 50 %-overlap Welch estimate (sqrt(1.056 overlap x 1.944 adjacent-bin
      // correlation)); four of them, in dB, or 0.1 dB, whichever is larger
      const double rel = 4.0 * 1.43 / std::sqrt(static_cast<double>(w.segments()) * m);
      const double tol = std::max(10.0 * std::log10(1.0 + rel), 0.1);
      r.psd_error_db = std::max(r.psd_error_db, std::abs(err));
      r.psd_margin = std::max(r.psd_margin, std::abs(err) / tol);
      EXPECT_LE(std::abs(err), tol)
          << label << " " << th.name << " band bins [" << b.k_lo << ", " << b.k_hi << ")";
    }
    std::printf(
        "[recipe] %-26s dt=%.3f %s: var/var_process=%.4f (tol +-%.4f, var/sigma^2=%.4f) "
        "worst acf err=%.4f (tol %.2f) worst PSD band err=%.3f dB (%.2f of tol, %d bands, "
        "%lld segs of %d)\n",
        label.c_str(), dt, th.name.c_str(), r.var_ratio, r.var_tolerance, var / th.sigma2,
        r.acf_error, th.acf_tolerance, r.psd_error_db, r.psd_margin, r.bands,
        static_cast<long long>(w.segments()), w.n_fft());
    EXPECT_NEAR(r.var_ratio, 1.0, r.var_tolerance) << label << " " << th.name;
    EXPECT_LE(r.acf_error, th.acf_tolerance) << label << " " << th.name;
  }
  return results;
}

std::array<ChannelTheory, 3> DrydenTheory(const Eigen::Vector3d& sigma,
                                          const Eigen::Vector3d& tau_vw, double dt) {
  // u: rho = e^{-t/tau}; v, w: rho = (1 - t/(2 tau)) e^{-t/tau}
  std::array<ChannelTheory, 3> th;
  const std::array<std::string, 3> names = {"u", "v", "w"};
  for (int c = 0; c < 3; ++c) {
    const double s2 = sigma(c) * sigma(c);
    const double tau = tau_vw(c);
    const double d = dt / tau;
    th[c].name = names[c];
    th[c].variance = s2;
    th[c].sigma2 = s2;
    th[c].tau = tau;
    if (c == 0) {
      th[c].c = 2.0;
      th[c].acf_tolerance = 0.05;
      th[c].acf = [tau](double t) { return std::exp(-t / tau); };
      th[c].spectrum = [s2, d](double theta) { return test::DrydenSpectrumU(s2, d, theta); };
    } else {
      th[c].c = 1.25;
      th[c].acf_tolerance = 0.02;
      th[c].acf = [tau](double t) { return (1.0 - t / (2.0 * tau)) * std::exp(-t / tau); };
      th[c].spectrum = [s2, d](double theta) { return test::DrydenSpectrumVW(s2, d, theta); };
    }
  }
  return th;
}

const Eigen::Vector3d kSigma(1.5, 1.2, 0.8);            // m/s
const Eigen::Vector3d kLength8785c(23.1, 23.1, 3.048);  // m: low-altitude values at <= 10 ft

class TurbulenceRecipe : public ::testing::TestWithParam<double> {};

TEST_P(TurbulenceRecipe, MilF8785cMatchesSampledProcess) {
  const double dt = GetParam();
  const WindConfig config =
      RecipeConfig(TurbulenceModel::kDryden, TurbulenceForm::kMilF8785c, kSigma, kLength8785c);
  const Eigen::Vector3d tau = kLength8785c / kMeanSpeed;
  RunRecipe(config, dt, DrydenTheory(kSigma, tau, dt), "dryden mil_f_8785c", 1000);
}

TEST_P(TurbulenceRecipe, MilHdbk1797MatchesSampledProcess) {
  const double dt = GetParam();
  // 1797 lengths: L_v = L_u / 2, L_w = h / 2. Its v, w spectrum
  // sigma^2 (2L/pi)(1 + 12 (L Omega)^2)/(1 + 4 (L Omega)^2)^2 has the autocorrelation
  // (1 - x/(4L)) e^{-x/(2L)}: tau = 2 L / V.
  const Eigen::Vector3d l1797(23.1, 11.55, 1.524);
  const WindConfig config =
      RecipeConfig(TurbulenceModel::kDryden, TurbulenceForm::kMilHdbk1797, kSigma, l1797);
  const Eigen::Vector3d tau(l1797(0) / kMeanSpeed, 2.0 * l1797(1) / kMeanSpeed,
                            2.0 * l1797(2) / kMeanSpeed);
  // other seeds than the 8785C case: the same seed would give the bit-identical series
  RunRecipe(config, dt, DrydenTheory(kSigma, tau, dt), "dryden mil_hdbk_1797", 3000);
}

TEST_P(TurbulenceRecipe, VonKarmanMatchesItsRationalFilter) {
  const double dt = GetParam();
  const WindConfig config =
      RecipeConfig(TurbulenceModel::kVonKarman, TurbulenceForm::kMilF8785c, kSigma, kLength8785c);
  // the rational filters of wind-notes, as written there (independent of the library's
  // coefficient tables), sampled every h = V dt / L
  const std::vector<double> num_u = {1.0, 0.25}, den_u = {1.0, 1.357, 0.1987};
  const std::vector<double> num_vw = {1.0, 2.7478, 0.3398};
  const std::vector<double> den_vw = {1.0, 2.9958, 1.9754, 0.1539};
  std::array<ChannelTheory, 3> th;
  const std::array<std::string, 3> names = {"u", "v", "w"};
  for (int c = 0; c < 3; ++c) {
    const double l = kLength8785c(c);
    const double tau = l / kMeanSpeed;
    const auto proc =
        std::make_shared<SampledProcess>(c == 0 ? num_u : num_vw, c == 0 ? den_u : den_vw,
                                         c == 0 ? 2.0 : 1.0, kSigma(c), kMeanSpeed * dt / l);
    th[c].name = names[c];
    th[c].variance = proc->Variance();
    th[c].sigma2 = kSigma(c) * kSigma(c);
    th[c].tau = tau;
    th[c].c = c == 0 ? 2.0 : 1.25;
    th[c].acf_tolerance = c == 0 ? 0.05 : 0.02;
    th[c].acf = [proc, tau](double t) { return proc->Autocovariance(t / tau) / proc->Variance(); };
    th[c].spectrum = [proc](double theta) { return proc->Spectrum(theta); };
  }
  RunRecipe(config, dt, th, "von_karman mil_f_8785c", 7000);
}

INSTANTIATE_TEST_SUITE_P(TimeSteps, TurbulenceRecipe, ::testing::Values(0.01, 0.05));

// Vehicle-relative convection: the relative speed sweeps 0..8 m/s (V_eff = max(., v_min)),
// the process must keep its variance (it is stationary in distance, whatever the speed).
TEST(TurbulenceVariance, PreservedWhenVehicleSpeedVariesThroughZero) {
  WindConfig config;
  config.turbulence.model = TurbulenceModel::kDryden;
  config.turbulence.intensity = TurbulenceIntensity::kDirect;
  config.turbulence.sigma = kSigma;
  config.turbulence.length = kLength8785c;
  config.turbulence.v_eff = ConvectionSpeed::kVehicle;
  const double dt = 0.05;
  const double duration = 600.0;
  const auto n = static_cast<std::int64_t>(std::llround(duration / dt));
  const double period = 40.0;
  std::array<double, 3> sum_sq{};
  double distance = 0.0;
  std::int64_t samples = 0;
  for (int run = 0; run < kRuns; ++run) {
    auto field = MakeWindField(config, dt, 5000 + static_cast<std::uint64_t>(run));
    Eigen::Vector3d p = Eigen::Vector3d(0.0, 0.0, 2.0);
    for (std::int64_t k = 0; k < n; ++k) {
      const double t = static_cast<double>(k) * dt;
      const double speed = 4.0 * (1.0 - std::cos(2.0 * M_PI * t / period));  // 0..8 m/s
      const Eigen::Vector3d v(speed, 0.0, 0.0);
      field->Advance(t, p, v);
      const Eigen::Vector3d w = field->VelocityAt(t, p);
      for (int c = 0; c < 3; ++c) sum_sq[static_cast<size_t>(c)] += w(c) * w(c);
      distance += std::max(speed, config.turbulence.v_min) * dt;
      p += v * dt;
      ++samples;
    }
  }
  // tolerance: 4 standard deviations of the time-averaged x^2, computed for this speed
  // profile (slow stretches weigh more, so distance / L overstates the independent samples):
  // var = (2 sigma^4 / T^2) int int rho^2(s(t) - s(t')) dt dt', on a 0.5 s grid
  const double step = 0.5;
  std::vector<double> s;
  double acc = 0.0;
  for (double t = 0.0; t < duration; t += step) {
    s.push_back(acc);
    // exact integral of max(speed, v_min) over the step is close to this midpoint rule
    const double tm = t + 0.5 * step;
    acc +=
        std::max(4.0 * (1.0 - std::cos(2.0 * M_PI * tm / period)), config.turbulence.v_min) * step;
  }
  for (int c = 0; c < 3; ++c) {
    const double l = kLength8785c(c);
    double sum = static_cast<double>(s.size());  // the diagonal
    for (size_t i = 0; i < s.size(); ++i) {
      for (size_t j = i + 1; j < s.size(); ++j) {
        const double x = (s[j] - s[i]) / l;
        const double rho = c == 0 ? std::exp(-x) : (1.0 - 0.5 * x) * std::exp(-x);
        sum += 2.0 * rho * rho;
      }
    }
    const double n_coarse = static_cast<double>(s.size());
    const double tol = 4.0 * std::sqrt(2.0 * sum / (n_coarse * n_coarse) / kRuns);
    const double ratio =
        sum_sq[static_cast<size_t>(c)] / static_cast<double>(samples) / (kSigma(c) * kSigma(c));
    std::printf(
        "[recipe] varying V_eff 0..8 m/s channel %d: var/sigma^2=%.4f (tol +-%.4f; %.0f m "
        "travelled per run)\n",
        c, ratio, tol, distance / kRuns);
    EXPECT_NEAR(ratio, 1.0, tol) << "channel " << c;
  }
}

}  // namespace
}  // namespace deltabench::wind
