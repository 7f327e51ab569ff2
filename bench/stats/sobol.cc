#include "bench/stats/sobol.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <boost/random/sobol.hpp>

#include "bench/stats/stats.h"
#include "common/random_stream.h"

namespace deltabench::bench {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// the dimensions of Boost's default Sobol table
constexpr int kMaxSequenceDimension = static_cast<int>(BOOST_RANDOM_SOBOL_MAX_DIMENSION);
static_assert(kMaxSequenceDimension == 3667, "the header documents 3667 dimensions");

using Sum = CompensatedSum;

// the values of the used samples, sample by sample: fa[k], fb[k], fab[k * dims + j]
struct Design {
  std::size_t samples{0};
  std::size_t dims{0};
  std::vector<double> fa;
  std::vector<double> fb;
  std::vector<double> fab;
};

// the indices (first, total) of every factor from the samples `pick` of the design, and
// the mean and variance of the A and B values; NaN when fewer than 2 samples or V = 0
struct Estimate {
  double mean{kNaN};
  double variance{kNaN};
  std::vector<double> first;
  std::vector<double> total;
};

Estimate Compute(const Design& design, const std::vector<std::size_t>& pick) {
  Estimate e;
  e.first.assign(design.dims, kNaN);
  e.total.assign(design.dims, kNaN);
  const std::size_t m = pick.size();
  if (m == 0) return e;
  Sum s;
  for (const std::size_t k : pick) {
    s.Add(design.fa[k]);
    s.Add(design.fb[k]);
  }
  const double count = 2.0 * static_cast<double>(m);
  e.mean = s.value() / count;
  if (m < 2) return e;
  // corrected two-pass variance
  Sum d;
  Sum d2;
  for (const std::size_t k : pick) {
    for (const double v : {design.fa[k], design.fb[k]}) {
      const double dev = v - e.mean;
      d.Add(dev);
      d2.Add(dev * dev);
    }
  }
  e.variance = std::max(0.0, (d2.value() - d.value() * d.value() / count) / (count - 1.0));
  if (!(e.variance > 0.0)) return e;
  const double md = static_cast<double>(m);
  for (std::size_t j = 0; j < design.dims; ++j) {
    Sum vj;
    Sum ej;
    for (const std::size_t k : pick) {
      const double fa = design.fa[k];
      const double fab = design.fab[k * design.dims + j];
      // f(B) centred on the mean: the same expectation (E[f(AB^j) - f(A)] = 0), far less
      // noise for a metric whose mean is large next to its spread
      vj.Add((design.fb[k] - e.mean) * (fab - fa));
      ej.Add((fa - fab) * (fa - fab));
    }
    e.first[j] = vj.value() / md / e.variance;
    e.total[j] = ej.value() / (2.0 * md) / e.variance;
  }
  return e;
}

// percentile interval of the finite replicates (sorted here); NaN with fewer than 2
void PercentileInterval(std::vector<double>* replicates, double level, double* lo, double* hi) {
  replicates->erase(std::remove_if(replicates->begin(), replicates->end(),
                                   [](double v) { return !std::isfinite(v); }),
                    replicates->end());
  if (replicates->size() < 2) {
    *lo = kNaN;
    *hi = kNaN;
    return;
  }
  std::sort(replicates->begin(), replicates->end());
  *lo = Quantile(*replicates, 0.5 * (1.0 - level));
  *hi = Quantile(*replicates, 0.5 * (1.0 + level));
}

}  // namespace

void SobolMatrices(std::int64_t n, int d, std::vector<std::vector<double>>* a,
                   std::vector<std::vector<double>>* b) {
  if (n < 2) throw std::invalid_argument("Sobol design needs n >= 2, got " + std::to_string(n));
  if (d < 1) throw std::invalid_argument("Sobol design needs d >= 1, got " + std::to_string(d));
  if (2 * d > kMaxSequenceDimension) {
    throw std::invalid_argument("Sobol design: 2 d = " + std::to_string(2 * d) +
                                " exceeds the sequence's " + std::to_string(kMaxSequenceDimension) +
                                " dimensions");
  }
  if (a == nullptr || b == nullptr) throw std::invalid_argument("Sobol design: null output");
  const auto rows = static_cast<std::size_t>(n);
  const auto cols = static_cast<std::size_t>(d);
  // Boost's engine already leaves out the origin: its first point is (1/2, ..., 1/2)
  boost::random::sobol engine(2 * cols);
  a->assign(rows, std::vector<double>(cols));
  b->assign(rows, std::vector<double>(cols));
  for (std::size_t i = 0; i < rows; ++i) {
    for (std::size_t c = 0; c < 2 * cols; ++c) {
      const std::uint64_t x = engine();
      const double u = static_cast<double>(x >> 11) * 0x1.0p-53;
      (c < cols ? (*a)[i][c] : (*b)[i][c - cols]) = u;
    }
  }
}

std::vector<std::vector<double>> SaltelliPoints(const std::vector<std::vector<double>>& a,
                                                const std::vector<std::vector<double>>& b) {
  if (a.empty() || a.size() != b.size()) {
    throw std::invalid_argument("Saltelli design: A and B need the same, non-zero number of rows");
  }
  const std::size_t d = a.front().size();
  if (d == 0) throw std::invalid_argument("Saltelli design: rows have no columns");
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].size() != d || b[i].size() != d) {
      throw std::invalid_argument("Saltelli design: row " + std::to_string(i) + " does not have " +
                                  std::to_string(d) + " columns");
    }
  }
  std::vector<std::vector<double>> points;
  points.reserve(a.size() * (d + 2));
  for (std::size_t i = 0; i < a.size(); ++i) {
    points.push_back(a[i]);
    points.push_back(b[i]);
    for (std::size_t j = 0; j < d; ++j) {
      std::vector<double> ab = a[i];
      ab[j] = b[i][j];
      points.push_back(std::move(ab));
    }
  }
  return points;
}

SobolAnalysis EstimateSobol(const std::vector<double>& y, std::int64_t n, int D, int resamples,
                            std::uint64_t seed, double level) {
  if (n < 2) throw std::invalid_argument("Sobol indices need n >= 2, got " + std::to_string(n));
  if (D < 1) throw std::invalid_argument("Sobol indices need D >= 1, got " + std::to_string(D));
  if (resamples < 1) {
    throw std::invalid_argument("Sobol indices need resamples >= 1, got " +
                                std::to_string(resamples));
  }
  if (!(level > 0.0 && level < 1.0)) {
    throw std::invalid_argument("confidence level must be in (0, 1), got " + std::to_string(level));
  }
  const auto samples = static_cast<std::size_t>(n);
  const auto dims = static_cast<std::size_t>(D);
  const std::size_t stride = dims + 2;
  if (y.size() / stride != samples || y.size() % stride != 0) {
    throw std::invalid_argument("Sobol indices: " + std::to_string(y.size()) +
                                " values, expected n (D + 2) = " + std::to_string(samples) + " x " +
                                std::to_string(stride));
  }

  // the samples whose D + 2 values are all finite
  Design design;
  design.dims = dims;
  for (std::size_t i = 0; i < samples; ++i) {
    const auto row = y.begin() + static_cast<std::ptrdiff_t>(i * stride);
    if (!std::all_of(row, row + static_cast<std::ptrdiff_t>(stride),
                     [](double v) { return std::isfinite(v); })) {
      continue;
    }
    design.fa.push_back(row[0]);
    design.fb.push_back(row[1]);
    design.fab.insert(design.fab.end(), row + 2, row + static_cast<std::ptrdiff_t>(stride));
  }
  design.samples = design.fa.size();

  SobolAnalysis result;
  result.samples = n;
  result.used = static_cast<std::int64_t>(design.samples);
  result.level = level;
  result.resamples = resamples;
  result.factors.assign(dims, SobolIndex{});

  std::vector<std::size_t> all(design.samples);
  for (std::size_t k = 0; k < all.size(); ++k) all[k] = k;
  const Estimate point = Compute(design, all);
  result.mean = point.mean;
  result.variance = point.variance;
  for (std::size_t j = 0; j < dims; ++j) {
    result.factors[j].first = point.first[j];
    result.factors[j].total = point.total[j];
  }
  if (!(point.variance > 0.0)) return result;

  // bootstrap over the used samples
  std::vector<std::vector<double>> first(dims);
  std::vector<std::vector<double>> total(dims);
  RandomStream rng(seed, kSobolBootstrapStreamId);
  std::vector<std::size_t> pick(design.samples);
  for (int r = 0; r < resamples; ++r) {
    for (std::size_t& k : pick) k = UniformIndex(rng, design.samples);
    const Estimate e = Compute(design, pick);
    for (std::size_t j = 0; j < dims; ++j) {
      first[j].push_back(e.first[j]);
      total[j].push_back(e.total[j]);
    }
  }
  for (std::size_t j = 0; j < dims; ++j) {
    SobolIndex& f = result.factors[j];
    PercentileInterval(&first[j], level, &f.first_lo, &f.first_hi);
    PercentileInterval(&total[j], level, &f.total_lo, &f.total_hi);
  }
  return result;
}

}  // namespace deltabench::bench
