#include "bench/studies/search.h"

#include <dirent.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <ostream>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "common/random_stream.h"

namespace deltabench::bench {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Three dimensions with asymmetric bounds; a smooth bump of height 1 at kPeak and a decoy of
// height 0.6 at kDecoy, so narrow and far that it adds less than 1e-37 at kPeak: the maximum
// is 1 at kPeak (to far below double precision of the test's tolerances).
const std::vector<SearchDim> kDims = {
    {"gust_amplitude", -2.0, 3.0}, {"gust_onset", 0.0, 10.0}, {"belief_mass", -5.0, -1.0}};
const std::vector<double> kPeak = {0.7, 6.2, -2.3};
const std::vector<double> kPeakWidth = {1.0, 2.5, 0.8};
const std::vector<double> kDecoy = {-1.3, 1.5, -4.2};
const std::vector<double> kDecoyWidth = {0.4, 1.0, 0.3};

double Bump(const std::vector<double>& x, const std::vector<double>& centre,
            const std::vector<double>& width) {
  double s = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double z = (x[i] - centre[i]) / width[i];
    s += z * z;
  }
  return std::exp(-s);
}

double Objective(const std::vector<double>& x) {
  return Bump(x, kPeak, kPeakWidth) + 0.6 * Bump(x, kDecoy, kDecoyWidth);
}

/// An evaluator of `Objective` (negated when `negate`), that checks it runs on `caller`.
SearchEvaluator ObjectiveEvaluator(bool negate, std::thread::id caller, int* calls) {
  return [negate, caller, calls](const std::vector<std::vector<double>>& points, int round) {
    EXPECT_EQ(std::this_thread::get_id(), caller);
    EXPECT_EQ(round, *calls);
    ++*calls;
    std::vector<SearchOutcome> out;
    for (const std::vector<double>& x : points) {
      const double f = Objective(x);
      out.push_back({negate ? -f : f, false});
    }
    return out;
  };
}

std::uint64_t Bits(double x) {
  std::uint64_t u;
  std::memcpy(&u, &x, sizeof u);
  return u;
}

/// Threads of this process (Linux: the entries of /proc/self/task).
int ThreadCount() {
  DIR* dir = opendir("/proc/self/task");
  if (dir == nullptr) return -1;
  int n = 0;
  while (const dirent* e = readdir(dir)) {
    if (e->d_name[0] != '.') ++n;
  }
  closedir(dir);
  return n;
}

/// Threads of this process once those that have been joined have left /proc too: a joined
/// thread can stay listed for a moment after join returns (its exit is not finished), so
/// wait up to 2 s for the count to come down to `expected`.
int ThreadCountSettled(int expected) {
  int n = ThreadCount();
  for (int i = 0; i < 2000 && n != expected; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    n = ThreadCount();
  }
  return n;
}

/// Same history, bit for bit.
void ExpectSameHistory(const SearchResult& a, const SearchResult& b) {
  ASSERT_EQ(a.history.size(), b.history.size());
  EXPECT_EQ(a.best, b.best);
  EXPECT_EQ(a.stop_reason, b.stop_reason);
  for (std::size_t i = 0; i < a.history.size(); ++i) {
    const SearchEvaluation& p = a.history[i];
    const SearchEvaluation& q = b.history[i];
    EXPECT_EQ(p.index, q.index);
    EXPECT_EQ(p.round, q.round);
    EXPECT_EQ(p.stage, q.stage);
    EXPECT_EQ(p.start, q.start);
    EXPECT_EQ(p.failed, q.failed);
    EXPECT_EQ(Bits(p.value), Bits(q.value));
    ASSERT_EQ(p.x.size(), q.x.size());
    for (std::size_t k = 0; k < p.x.size(); ++k) EXPECT_EQ(Bits(p.x[k]), Bits(q.x[k])) << i;
  }
}

/// The structure every history has: indices in order, exploration first, rounds rising,
/// points within bounds, no point evaluated twice.
void ExpectWellFormed(const SearchResult& r, const SearchOptions& o) {
  ASSERT_FALSE(r.history.empty());
  EXPECT_LE(static_cast<std::int64_t>(r.history.size()), o.budget);
  ASSERT_GE(r.best, 0);
  ASSERT_LT(r.best, static_cast<std::int64_t>(r.history.size()));
  std::set<std::vector<std::uint64_t>> seen;
  int last_round = 0;
  int last_start = -1;
  for (std::size_t i = 0; i < r.history.size(); ++i) {
    const SearchEvaluation& e = r.history[i];
    EXPECT_EQ(e.index, static_cast<std::int64_t>(i));
    EXPECT_EQ(e.stage, e.round == 0 ? 0 : 1);
    EXPECT_EQ(e.start < 0, e.stage == 0);
    EXPECT_LT(e.start, o.starts);
    EXPECT_TRUE(e.round == last_round || e.round == last_round + 1) << i;
    if (e.round == last_round && e.stage == 1) {
      EXPECT_GT(e.start, last_start) << i;
    }
    last_round = e.round;
    last_start = e.start;
    std::vector<std::uint64_t> key;
    for (std::size_t k = 0; k < e.x.size(); ++k) {
      EXPECT_GE(e.x[k], kDims[k].lo);
      EXPECT_LE(e.x[k], kDims[k].hi);
      key.push_back(Bits(e.x[k]));
    }
    EXPECT_TRUE(seen.insert(key).second) << "point evaluated twice at " << i;
  }
  // every local search asks for its start point first: the history answers it, so no local
  // point is an explored point again (not even to within rounding)
  for (const SearchEvaluation& e : r.history) {
    if (e.stage != 1) continue;
    for (const SearchEvaluation& x : r.history) {
      if (x.stage != 0) break;
      bool same = true;
      for (std::size_t k = 0; k < e.x.size(); ++k) {
        same = same && std::abs(e.x[k] - x.x[k]) <= 1e-12 * (kDims[k].hi - kDims[k].lo);
      }
      EXPECT_FALSE(same) << "local evaluation " << e.index << " repeats explored " << x.index;
    }
  }
}

struct FindCase {
  std::string algorithm;
  bool maximize;
  std::int64_t budget;
};

void PrintTo(const FindCase& c, std::ostream* os) {
  *os << c.algorithm << (c.maximize ? " max" : " min") << " budget " << c.budget;
}

class SearchFindsPeak : public ::testing::TestWithParam<FindCase> {};

TEST_P(SearchFindsPeak, WithinTheBudget) {
  SearchOptions o;
  o.budget = GetParam().budget;
  o.explore_fraction = 0.3;
  o.starts = 4;
  o.algorithm = GetParam().algorithm;
  o.maximize = GetParam().maximize;
  int calls = 0;
  const SearchResult r =
      Falsify(kDims, o, ObjectiveEvaluator(!o.maximize, std::this_thread::get_id(), &calls));
  ExpectWellFormed(r, o);
  // the exploration: round(200 * 0.3) Sobol points in round 0
  int explored = 0;
  for (const SearchEvaluation& e : r.history) explored += e.stage == 0 ? 1 : 0;
  EXPECT_EQ(explored, std::llround(0.3 * static_cast<double>(o.budget)));
  EXPECT_EQ(calls, r.history.back().round + 1);
  const SearchEvaluation& best = r.history[static_cast<std::size_t>(r.best)];
  EXPECT_FALSE(best.failed);
  const double peak = o.maximize ? 1.0 : -1.0;
  EXPECT_NEAR(best.value, peak, 1e-3) << r.stop_reason;
  for (std::size_t k = 0; k < kPeak.size(); ++k) EXPECT_NEAR(best.x[k], kPeak[k], 1e-2) << k;
  for (const SearchEvaluation& e : r.history) {
    EXPECT_TRUE(o.maximize ? e.value <= best.value : e.value >= best.value);
  }
  std::printf("%s %s: %zu evaluations, %d rounds, best %.9f at (%.5f, %.5f, %.5f), %s\n",
              o.algorithm.c_str(), o.maximize ? "max" : "min", r.history.size(), calls, best.value,
              best.x[0], best.x[1], best.x[2], r.stop_reason.c_str());
}

INSTANTIATE_TEST_SUITE_P(
    Algorithms, SearchFindsPeak,
    ::testing::Values(FindCase{"bobyqa", true, 200}, FindCase{"bobyqa", false, 200},
                      FindCase{"neldermead", true, 400}, FindCase{"neldermead", false, 400},
                      FindCase{"sbplx", true, 400}, FindCase{"cobyla", true, 200}));

TEST(Falsify, OneDimension) {
  // -(x - 0.3)^2 on [-1, 2]: the maximum 0 at x = 0.3
  const std::vector<SearchDim> dims = {{"release_time", -1.0, 2.0}};
  for (const std::string algorithm : {"bobyqa", "neldermead", "sbplx", "cobyla"}) {
    SearchOptions o;
    o.budget = 40;
    o.starts = 2;
    o.algorithm = algorithm;
    const SearchResult r = Falsify(dims, o, [](const std::vector<std::vector<double>>& p, int) {
      std::vector<SearchOutcome> out;
      for (const std::vector<double>& x : p) out.push_back({-(x[0] - 0.3) * (x[0] - 0.3), false});
      return out;
    });
    EXPECT_LE(r.history.size(), 40U);
    EXPECT_NEAR(r.history[static_cast<std::size_t>(r.best)].x[0], 0.3, 1e-4) << algorithm;
  }
}

TEST(Falsify, StartPointsAreAnsweredFromTheHistory) {
  // on [0.1, 0.7] some Sobol points do not come back to the same bits through the
  // normalised variables: a search asking for its start point must still get the history's
  // answer, not an evaluation of a point one ulp away
  const std::vector<SearchDim> dims = {{"mismatch", 0.1, 0.7}};
  SearchOptions o;
  o.budget = 100;
  o.starts = 30;  // every explored point starts a search
  const SearchResult r = Falsify(dims, o, [](const std::vector<std::vector<double>>& p, int) {
    std::vector<SearchOutcome> out;
    for (const std::vector<double>& x : p) out.push_back({-(x[0] - 0.37) * (x[0] - 0.37), false});
    return out;
  });
  ASSERT_EQ(r.history.size(), 100U);
  for (const SearchEvaluation& e : r.history) {
    if (e.stage != 1) continue;
    for (std::size_t i = 0; i < 30; ++i) {
      EXPECT_GT(std::abs(e.x[0] - r.history[i].x[0]), 1e-12) << e.index << " " << i;
    }
  }
  EXPECT_NEAR(r.history[static_cast<std::size_t>(r.best)].x[0], 0.37, 1e-3);
}

// The evaluator reports a failure inside a small box around the peak (2 % of each range on
// either side): the local searches climb into it, the search stops there and reports it.
bool InFailureBox(const std::vector<double>& x) {
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (std::abs(x[k] - kPeak[k]) > 0.02 * (kDims[k].hi - kDims[k].lo)) return false;
  }
  return true;
}

SearchEvaluator FailureEvaluator() {
  return [](const std::vector<std::vector<double>>& points, int) {
    std::vector<SearchOutcome> out;
    for (const std::vector<double>& x : points) {
      if (InFailureBox(x)) {
        out.push_back({kNaN, true});
      } else {
        out.push_back({Objective(x), false});
      }
    }
    return out;
  };
}

TEST(Falsify, StopsAtTheFirstFailure) {
  SearchOptions o;
  o.budget = 200;
  const SearchResult r = Falsify(kDims, o, FailureEvaluator());
  ExpectWellFormed(r, o);
  EXPECT_LT(static_cast<std::int64_t>(r.history.size()), o.budget);
  const SearchEvaluation& best = r.history[static_cast<std::size_t>(r.best)];
  EXPECT_TRUE(best.failed);
  EXPECT_TRUE(InFailureBox(best.x));
  EXPECT_EQ(r.stop_reason, "failure at evaluation " + std::to_string(r.best));
  // the failure is in the last round and it is the only one
  EXPECT_EQ(best.round, r.history.back().round);
  int failures = 0;
  for (const SearchEvaluation& e : r.history) failures += e.failed ? 1 : 0;
  EXPECT_EQ(failures, 1);
  std::printf("failure found at evaluation %lld of %zu (round %d)\n",
              static_cast<long long>(r.best), r.history.size(), best.round);
}

TEST(Falsify, FailuresRankFirstWhenTheSearchGoesOn) {
  SearchOptions o;
  o.budget = 120;
  o.stop_on_failure = false;
  o.maximize = true;
  const SearchResult r = Falsify(kDims, o, FailureEvaluator());
  ExpectWellFormed(r, o);
  std::int64_t first_failure = -1;
  int failures = 0;
  for (const SearchEvaluation& e : r.history) {
    if (e.failed && first_failure < 0) first_failure = e.index;
    failures += e.failed ? 1 : 0;
  }
  ASSERT_GE(first_failure, 0);
  EXPECT_EQ(r.best, first_failure);
  // the penalty keeps the searches near the failure: more than one point in the box
  EXPECT_GT(failures, 1);
  EXPECT_EQ(r.stop_reason.rfind("failure", 0), std::string::npos);
  std::printf("stop_on_failure off: %d failures in %zu evaluations, first at %lld, %s\n", failures,
              r.history.size(), static_cast<long long>(first_failure), r.stop_reason.c_str());
}

TEST(Falsify, StopsAtTheThreshold) {
  for (const bool maximize : {true, false}) {
    SearchOptions o;
    o.budget = 200;
    o.maximize = maximize;
    o.threshold = maximize ? 0.95 : -0.95;
    int calls = 0;
    const SearchResult r =
        Falsify(kDims, o, ObjectiveEvaluator(!maximize, std::this_thread::get_id(), &calls));
    ExpectWellFormed(r, o);
    EXPECT_LT(static_cast<std::int64_t>(r.history.size()), o.budget);
    // the first evaluation reaching the threshold is in the last round, none before it
    std::int64_t first = -1;
    for (const SearchEvaluation& e : r.history) {
      if ((maximize ? e.value >= 0.95 : e.value <= -0.95) && first < 0) first = e.index;
    }
    ASSERT_GE(first, 0);
    EXPECT_EQ(r.stop_reason, "threshold reached at evaluation " + std::to_string(first));
    EXPECT_EQ(r.history[static_cast<std::size_t>(first)].round, r.history.back().round);
    const double best = r.history[static_cast<std::size_t>(r.best)].value;
    EXPECT_TRUE(maximize ? best >= 0.95 : best <= -0.95);
  }
}

TEST(Falsify, BudgetSpent) {
  SearchOptions o;
  o.budget = 30;
  o.xtol = 1e-12;
  int calls = 0;
  const SearchResult r =
      Falsify(kDims, o, ObjectiveEvaluator(false, std::this_thread::get_id(), &calls));
  ExpectWellFormed(r, o);
  EXPECT_EQ(r.history.size(), 30U);
  EXPECT_EQ(r.stop_reason, "budget spent (30 evaluations)");
  // a budget below starts: the exploration takes all of it
  o.budget = 3;
  o.starts = 4;
  const SearchResult small =
      Falsify(kDims, o, ObjectiveEvaluator(false, std::this_thread::get_id(), &(calls = 0)));
  EXPECT_EQ(small.history.size(), 3U);
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(small.stop_reason, "budget spent (3 evaluations)");
}

// An evaluator that sleeps a pseudo-random 0-3 ms per call: the search threads' timing
// changes, the history must not.
SearchEvaluator SleepyEvaluator(std::uint64_t seed, std::thread::id caller) {
  auto rng = std::make_shared<RandomStream>(seed, 7);
  return [rng, caller](const std::vector<std::vector<double>>& points, int) {
    EXPECT_EQ(std::this_thread::get_id(), caller);
    std::this_thread::sleep_for(
        std::chrono::microseconds(static_cast<std::int64_t>(rng->Uniform(0.0, 3000.0))));
    std::vector<SearchOutcome> out;
    for (const std::vector<double>& x : points) out.push_back({Objective(x), false});
    return out;
  };
}

TEST(Falsify, DeterministicWhateverTheTiming) {
  for (const std::string algorithm : {"bobyqa", "neldermead"}) {
    SearchOptions o;
    o.budget = 80;
    o.algorithm = algorithm;
    o.xtol = 1e-12;
    const auto caller = std::this_thread::get_id();
    int calls = 0;
    const SearchResult plain = Falsify(kDims, o, ObjectiveEvaluator(false, caller, &calls));
    const SearchResult again = Falsify(kDims, o, ObjectiveEvaluator(false, caller, &(calls = 0)));
    const SearchResult sleepy1 = Falsify(kDims, o, SleepyEvaluator(1, caller));
    const SearchResult sleepy2 = Falsify(kDims, o, SleepyEvaluator(2, caller));
    ExpectWellFormed(plain, o);
    EXPECT_GT(plain.history.back().round, 5);
    ExpectSameHistory(plain, again);
    ExpectSameHistory(plain, sleepy1);
    ExpectSameHistory(plain, sleepy2);
    EXPECT_EQ(SearchHistoryCsv(kDims, plain), SearchHistoryCsv(kDims, sleepy2));
  }
}

struct EvaluatorBroke {};

TEST(Falsify, EvaluatorExceptionComesOutAndNoThreadIsLeft) {
  const int threads_before = ThreadCount();
  ASSERT_GT(threads_before, 0);
  SearchOptions o;
  o.budget = 100;
  o.starts = 5;
  int rounds = 0;
  const SearchEvaluator broken = [&rounds](const std::vector<std::vector<double>>& points,
                                           int round) {
    ++rounds;
    if (round == 3) throw EvaluatorBroke{};
    std::vector<SearchOutcome> out;
    for (const std::vector<double>& x : points) out.push_back({Objective(x), false});
    return out;
  };
  EXPECT_THROW(Falsify(kDims, o, broken), EvaluatorBroke);
  EXPECT_EQ(rounds, 4);
  EXPECT_EQ(ThreadCountSettled(threads_before), threads_before);
  // a wrong number of outcomes
  const SearchEvaluator short_answer = [](const std::vector<std::vector<double>>& points,
                                          int round) {
    return std::vector<SearchOutcome>(round == 2 ? points.size() - 1 : points.size(),
                                      SearchOutcome{0.5, false});
  };
  EXPECT_THROW(Falsify(kDims, o, short_answer), std::runtime_error);
  EXPECT_EQ(ThreadCountSettled(threads_before), threads_before);
  // and after an early stop and a normal end
  Falsify(kDims, o, FailureEvaluator());
  int calls = 0;
  Falsify(kDims, o, ObjectiveEvaluator(false, std::this_thread::get_id(), &calls));
  EXPECT_EQ(ThreadCountSettled(threads_before), threads_before);
}

TEST(Falsify, NonFiniteValuesAreFailures) {
  SearchOptions o;
  o.budget = 10;
  o.stop_on_failure = true;
  const SearchResult r = Falsify(kDims, o, [](const std::vector<std::vector<double>>& points, int) {
    std::vector<SearchOutcome> out(points.size(), SearchOutcome{0.25, false});
    out[2].value = kNaN;  // not marked failed, but cannot be ranked
    return out;
  });
  EXPECT_EQ(r.history.size(), 4U);  // the exploration of round(10 * 0.3) = 3, at least 4
  EXPECT_EQ(r.best, 2);
  EXPECT_TRUE(r.history[2].failed);
  EXPECT_EQ(r.stop_reason, "failure at evaluation 2");
}

TEST(SearchHistoryCsv, HeaderAndRows) {
  const std::vector<SearchDim> dims = {{"a", 0.0, 2.0}, {"b", -1.0, 1.0}};
  SearchOptions o;
  o.budget = 2;
  o.starts = 1;
  o.explore_fraction = 0.5;
  o.stop_on_failure = false;
  const SearchResult r =
      Falsify(dims, o, [](const std::vector<std::vector<double>>& points, int round) {
        return std::vector<SearchOutcome>(
            points.size(), round == 0 ? SearchOutcome{0.1, false} : SearchOutcome{kNaN, true});
      });
  ASSERT_EQ(r.history.size(), 2U);
  const std::string csv = SearchHistoryCsv(dims, r);
  // round 0: the first Sobol point (1/2, 1/2) scaled to the bounds
  const std::string head = "index,round,stage,start,a,b,value,failed\n0,0,0,-1,1,0,0.1,0\n";
  EXPECT_EQ(csv.substr(0, head.size()), head);
  const std::string last = csv.substr(csv.rfind('\n', csv.size() - 2) + 1);
  EXPECT_EQ(last.substr(0, 8), "1,1,1,0,");
  EXPECT_EQ(last.substr(last.size() - 7), ",nan,1\n");
  EXPECT_EQ(r.best, 1);
  SearchResult bad = r;
  bad.history[0].x.pop_back();
  EXPECT_THROW(SearchHistoryCsv(dims, bad), std::invalid_argument);
}

/// Falsify's std::invalid_argument message for `dims` and `o`, empty if it does not throw.
std::string Rejection(const std::vector<SearchDim>& dims, const SearchOptions& o) {
  try {
    Falsify(dims, o, [](const std::vector<std::vector<double>>& p, int) {
      return std::vector<SearchOutcome>(p.size(), SearchOutcome{0.0, false});
    });
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Falsify, BadOptionsThrow) {
  const SearchOptions good;
  EXPECT_EQ(Rejection(kDims, good), "");
  auto with = [&good](auto change) {
    SearchOptions o = good;
    change(o);
    return Rejection(kDims, o);
  };
  EXPECT_NE(with([](SearchOptions& o) { o.budget = 0; }).find("budget"), std::string::npos);
  EXPECT_NE(with([](SearchOptions& o) { o.starts = 0; }).find("starts"), std::string::npos);
  EXPECT_NE(with([](SearchOptions& o) { o.algorithm = "lbfgs"; }).find("algorithm"),
            std::string::npos);
  for (const double f : {0.0, 1.0, -0.1, kNaN}) {
    EXPECT_NE(with([f](SearchOptions& o) { o.explore_fraction = f; }).find("explore_fraction"),
              std::string::npos)
        << f;
  }
  EXPECT_NE(with([](SearchOptions& o) { o.initial_step = 0.0; }).find("initial_step"),
            std::string::npos);
  EXPECT_NE(with([](SearchOptions& o) { o.xtol = -1.0; }).find("xtol"), std::string::npos);
  const auto dims_error = [&good](const std::vector<SearchDim>& dims) {
    return Rejection(dims, good);
  };
  EXPECT_NE(dims_error({}).find("dims"), std::string::npos);
  EXPECT_NE(dims_error({{"a", 1.0, 1.0}}).find("lo"), std::string::npos);
  EXPECT_NE(dims_error({{"a", 2.0, 1.0}}).find("lo"), std::string::npos);
  EXPECT_NE(dims_error({{"a", kNaN, 1.0}}).find("lo"), std::string::npos);
  EXPECT_NE(dims_error({{"a", 0.0, 1.0}, {"a", 0.0, 1.0}}).find("name"), std::string::npos);
  EXPECT_NE(dims_error({{"a,b", 0.0, 1.0}}).find("name"), std::string::npos);
  EXPECT_NE(dims_error({{"", 0.0, 1.0}}).find("name"), std::string::npos);
  EXPECT_THROW(Falsify(kDims, good, SearchEvaluator()), std::invalid_argument);
}

}  // namespace
}  // namespace deltabench::bench
