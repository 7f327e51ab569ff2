#include "bench/studies/search.h"

#include <algorithm>
#include <boost/random/sobol.hpp>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <nlopt.hpp>
#include <set>
#include <stdexcept>
#include <thread>
#include <utility>

#include "common/number_text.h"

namespace deltabench::bench {
namespace {

void Require(bool ok, const std::string& field, const std::string& what) {
  if (!ok) throw std::invalid_argument("falsify: " + field + " " + what);
}

nlopt::algorithm AlgorithmOf(const std::string& name) {
  if (name == "bobyqa") return nlopt::LN_BOBYQA;
  if (name == "cobyla") return nlopt::LN_COBYLA;
  if (name == "neldermead") return nlopt::LN_NELDERMEAD;
  if (name == "sbplx") return nlopt::LN_SBPLX;
  throw std::invalid_argument("falsify: algorithm '" + name +
                              "' is not one of bobyqa, cobyla, neldermead, sbplx");
}

}  // namespace

void ValidateSearch(const std::vector<SearchDim>& dims, const SearchOptions& o) {
  Require(!dims.empty(), "dims", "must name at least one dimension");
  std::set<std::string> names;
  for (const SearchDim& d : dims) {
    Require(!d.name.empty() && d.name.find_first_of(",\"\r\n") == std::string::npos, "dims.name",
            "'" + d.name + "' must be non-empty, without comma, quote or newline");
    Require(names.insert(d.name).second, "dims.name", "'" + d.name + "' is repeated");
    Require(std::isfinite(d.lo) && std::isfinite(d.hi) && d.lo < d.hi, "dims.lo/hi",
            "of '" + d.name + "' must be finite with lo < hi");
  }
  Require(o.budget >= 1, "budget", "must be >= 1");
  Require(o.explore_fraction > 0.0 && o.explore_fraction < 1.0, "explore_fraction",
          "must be in (0, 1)");
  Require(o.starts >= 1, "starts", "must be >= 1");
  AlgorithmOf(o.algorithm);
  Require(o.initial_step > 0.0 && o.initial_step <= 0.5, "initial_step", "must be in (0, 0.5]");
  Require(o.xtol > 0.0 && std::isfinite(o.xtol), "xtol", "must be finite and > 0");
}

namespace {

/// True when evaluation a is a worse case than b (ranks before it).
bool Worse(const SearchEvaluation& a, const SearchEvaluation& b, bool maximize) {
  if (a.failed != b.failed) return a.failed;
  if (a.failed) return false;
  return maximize ? a.value > b.value : a.value < b.value;
}

bool ReachesThreshold(const SearchEvaluation& e, const SearchOptions& o) {
  if (e.failed) return true;
  if (std::isnan(o.threshold)) return false;
  return o.maximize ? e.value >= o.threshold : e.value <= o.threshold;
}

/// Exact key of a point: its coordinates' bits (so -0.0 and 0.0 differ, which only costs
/// an evaluation).
std::vector<std::uint64_t> KeyOf(const std::vector<double>& x) {
  std::vector<std::uint64_t> key(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) std::memcpy(&key[i], &x[i], sizeof(double));
  return key;
}

/// The shared state of the search threads and the calling thread, all under `mutex`.
struct Lockstep {
  struct Slot {
    std::vector<double> ask;  // normalised point asked for
    bool asking{false};       // ask is waiting for an answer
    bool answered{false};     // answer is ready for the search thread
    double answer{0.0};
    bool stop{false};  // the search must end (forced stop)
    bool done{false};  // the search thread has left NLopt
  };
  std::mutex mutex;
  std::condition_variable to_main;
  std::condition_variable to_searches;
  std::vector<Slot> slots;
};

/// NLopt's objective for one search: hands the point to the calling thread and waits for
/// its answer.
struct SearchObjective {
  Lockstep* lockstep;
  std::size_t slot;
};

double AskPoint(const std::vector<double>& u, std::vector<double>& /*grad*/, void* data) {
  auto* obj = static_cast<SearchObjective*>(data);
  Lockstep& ls = *obj->lockstep;
  std::unique_lock<std::mutex> lock(ls.mutex);
  Lockstep::Slot& s = ls.slots[obj->slot];
  if (s.stop) throw nlopt::forced_stop();
  s.ask = u;
  s.asking = true;
  s.answered = false;
  ls.to_main.notify_one();
  ls.to_searches.wait(lock, [&s] { return s.answered || s.stop; });
  if (s.stop) throw nlopt::forced_stop();
  s.answered = false;
  return s.answer;
}

/// The search threads of one Falsify call; every thread is stopped and joined when this
/// goes out of scope, also on an exception.
class SearchThreads {
 public:
  explicit SearchThreads(Lockstep* lockstep) : lockstep_(lockstep) {}
  SearchThreads(const SearchThreads&) = delete;
  SearchThreads& operator=(const SearchThreads&) = delete;
  ~SearchThreads() { StopAndJoin(); }

  /// Room for `n` threads, so that Add never has to grow the list with a thread in hand.
  void Reserve(std::size_t n) { threads_.reserve(n); }
  void Add(std::thread thread) { threads_.push_back(std::move(thread)); }

  void StopAndJoin() {
    {
      std::lock_guard<std::mutex> lock(lockstep_->mutex);
      for (Lockstep::Slot& s : lockstep_->slots) s.stop = true;
    }
    lockstep_->to_searches.notify_all();
    for (std::thread& t : threads_) {
      if (t.joinable()) t.join();
    }
    threads_.clear();
  }

 private:
  Lockstep* lockstep_;
  std::vector<std::thread> threads_;
};

std::vector<double> Scale(const std::vector<SearchDim>& dims, const std::vector<double>& u) {
  std::vector<double> x(dims.size());
  for (std::size_t i = 0; i < dims.size(); ++i) {
    const double ui = std::clamp(u[i], 0.0, 1.0);
    x[i] = std::clamp(dims[i].lo + ui * (dims[i].hi - dims[i].lo), dims[i].lo, dims[i].hi);
  }
  return x;
}

std::vector<double> Normalise(const std::vector<SearchDim>& dims, const std::vector<double>& x) {
  std::vector<double> u(dims.size());
  for (std::size_t i = 0; i < dims.size(); ++i) {
    u[i] = std::clamp((x[i] - dims[i].lo) / (dims[i].hi - dims[i].lo), 0.0, 1.0);
  }
  return u;
}

/// The search proper: the history, its ranking and the stop rules.
class Search {
 public:
  Search(const std::vector<SearchDim>& dims, const SearchOptions& options,
         const SearchEvaluator& evaluate)
      : dims_(dims), o_(options), evaluate_(evaluate) {}

  SearchResult Run() {
    Explore();
    if (!Stopped() && Remaining() > 0) LocalSearches();
    if (result_.stop_reason.empty()) {
      result_.stop_reason = Remaining() == 0
                                ? "budget spent (" + std::to_string(o_.budget) + " evaluations)"
                                : "local searches converged";
    }
    return std::move(result_);
  }

 private:
  [[nodiscard]] std::int64_t Remaining() const {
    return o_.budget - static_cast<std::int64_t>(result_.history.size());
  }
  [[nodiscard]] bool Stopped() const { return !result_.stop_reason.empty(); }

  /// Evaluates `points` (real coordinates) as one round and appends them to the history.
  void EvaluateRound(const std::vector<std::vector<double>>& points, int stage,
                     const std::vector<int>& starts) {
    const std::vector<SearchOutcome> outcomes = evaluate_(points, round_);
    if (outcomes.size() != points.size()) {
      throw std::runtime_error("falsify: the evaluator returned " +
                               std::to_string(outcomes.size()) + " outcomes for " +
                               std::to_string(points.size()) + " points");
    }
    for (std::size_t i = 0; i < points.size(); ++i) {
      SearchEvaluation e;
      e.index = static_cast<std::int64_t>(result_.history.size());
      e.round = round_;
      e.stage = stage;
      e.start = starts[i];
      e.x = points[i];
      e.value = outcomes[i].value;
      e.failed = outcomes[i].failed || !std::isfinite(outcomes[i].value);
      if (result_.best < 0 ||
          Worse(e, result_.history[static_cast<std::size_t>(result_.best)], o_.maximize)) {
        result_.best = e.index;
      }
      if (!e.failed) {
        finite_lo_ = std::min(finite_lo_, e.value);
        finite_hi_ = std::max(finite_hi_, e.value);
        any_finite_ = true;
      }
      cache_.emplace(KeyOf(e.x), e.index);
      result_.history.push_back(std::move(e));
    }
    ++round_;
    // stop rules, in the order of the evaluations of the round
    for (std::size_t i = result_.history.size() - points.size(); i < result_.history.size(); ++i) {
      const SearchEvaluation& e = result_.history[i];
      if (e.failed && o_.stop_on_failure) {
        result_.stop_reason = "failure at evaluation " + std::to_string(e.index);
        return;
      }
      if (ReachesThreshold(e, o_) && !std::isnan(o_.threshold)) {
        result_.stop_reason = "threshold reached at evaluation " + std::to_string(e.index);
        return;
      }
    }
  }

  void Explore() {
    const auto wanted = static_cast<std::int64_t>(
        std::llround(static_cast<double>(o_.budget) * o_.explore_fraction));
    const std::int64_t count = std::min(o_.budget, std::max<std::int64_t>({wanted, o_.starts, 1}));
    boost::random::sobol sobol(static_cast<unsigned>(dims_.size()));
    std::vector<std::vector<double>> points;
    while (static_cast<std::int64_t>(points.size()) < count) {
      std::vector<double> u(dims_.size());
      bool origin = true;
      for (double& ui : u) {
        ui = static_cast<double>(sobol() >> 11) * 0x1.0p-53;
        origin = origin && ui == 0.0;
      }
      if (!origin) points.push_back(Scale(dims_, u));
    }
    EvaluateRound(points, 0, std::vector<int>(points.size(), -1));
  }

  /// What NLopt is told for evaluation e: its value, or the penalty of a failure.
  [[nodiscard]] double NloptValue(const SearchEvaluation& e) const {
    if (!e.failed) return e.value;
    if (!any_finite_) return o_.maximize ? 1.0 : -1.0;
    const double spread = finite_hi_ - finite_lo_ + 1.0;
    return o_.maximize ? finite_hi_ + spread : finite_lo_ - spread;
  }

  void LocalSearches() {
    const std::vector<std::vector<double>> x0 = StartPoints();
    const std::size_t n = x0.size();
    Lockstep ls;
    ls.slots.resize(n);
    std::vector<SearchObjective> objectives(n);
    for (std::size_t s = 0; s < n; ++s) objectives[s] = SearchObjective{&ls, s};
    // each nlopt::opt stays where it is made: its objective keeps a pointer to it
    const std::vector<std::unique_ptr<nlopt::opt>> opts = MakeOptimisers(&objectives);
    SearchThreads threads(&ls);
    StartSearches(x0, opts, &ls, &threads);
    while (!Stopped() && LockstepRound(ls)) {
    }
    threads.StopAndJoin();
  }

  /// The normalised start points of the local searches: the best distinct explored points,
  /// in rank order. Also caches the normalised form of every explored point, so that a
  /// search asking for its start point (or another explored point) gets the history's
  /// answer even where scaling back does not give the same bits.
  std::vector<std::vector<double>> StartPoints() {
    std::vector<std::int64_t> order(result_.history.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<std::int64_t>(i);
    std::stable_sort(order.begin(), order.end(), [this](std::int64_t a, std::int64_t b) {
      return Worse(result_.history[static_cast<std::size_t>(a)],
                   result_.history[static_cast<std::size_t>(b)], o_.maximize);
    });
    std::vector<std::vector<double>> x0;
    std::set<std::vector<std::uint64_t>> seen;
    for (std::int64_t i : order) {
      if (static_cast<int>(x0.size()) >= o_.starts) break;
      const std::vector<double>& x = result_.history[static_cast<std::size_t>(i)].x;
      if (seen.insert(KeyOf(x)).second) x0.push_back(Normalise(dims_, x));
    }
    for (const SearchEvaluation& e : result_.history) {
      normalised_cache_.emplace(KeyOf(Normalise(dims_, e.x)), e.index);
    }
    return x0;
  }

  /// One NLopt optimiser per objective, on the unit cube.
  std::vector<std::unique_ptr<nlopt::opt>> MakeOptimisers(
      std::vector<SearchObjective>* objectives) const {
    const unsigned d = static_cast<unsigned>(dims_.size());
    const nlopt::algorithm algorithm = AlgorithmOf(o_.algorithm);
    std::vector<std::unique_ptr<nlopt::opt>> opts;
    for (SearchObjective& objective : *objectives) {
      opts.push_back(std::make_unique<nlopt::opt>(algorithm, d));
      nlopt::opt& opt = *opts.back();
      opt.set_lower_bounds(std::vector<double>(d, 0.0));
      opt.set_upper_bounds(std::vector<double>(d, 1.0));
      opt.set_initial_step(std::vector<double>(d, o_.initial_step));
      opt.set_xtol_abs(std::vector<double>(d, o_.xtol));
      // the calling thread enforces the shared budget; NLopt's own count also takes the
      // answers from the history (its start point first), so it only bounds the asks
      opt.set_maxeval(static_cast<int>(std::min<std::int64_t>(2 * Remaining() + 1, 1 << 30)));
      if (o_.maximize) {
        opt.set_max_objective(AskPoint, &objective);
      } else {
        opt.set_min_objective(AskPoint, &objective);
      }
    }
    return opts;
  }

  /// Starts search s from x0[s] on a thread of its own, one thread at a time until it has
  /// asked its first point (or ended): NLopt's start-up touches library-wide state.
  static void StartSearches(const std::vector<std::vector<double>>& x0,
                            const std::vector<std::unique_ptr<nlopt::opt>>& opts, Lockstep* ls,
                            SearchThreads* threads) {
    threads->Reserve(x0.size());
    for (std::size_t s = 0; s < x0.size(); ++s) {
      threads->Add(std::thread([ls, opt = opts[s].get(), start = &x0[s], s] {
        std::vector<double> x = *start;
        double f = 0.0;
        try {
          opt->optimize(x, f);
        } catch (...) {
          // forced stop, round-off limit or any other end: the search is over
        }
        std::lock_guard<std::mutex> lock(ls->mutex);
        ls->slots[s].asking = false;
        ls->slots[s].done = true;
        ls->to_main.notify_one();
      }));
      std::unique_lock<std::mutex> lock(ls->mutex);
      ls->to_main.wait(lock, [ls, s] { return ls->slots[s].asking || ls->slots[s].done; });
    }
  }

  /// The points one round of the searches asks for.
  struct AskedRound {
    std::vector<std::vector<double>> points;             // the new points, by start index
    std::vector<int> point_starts;                       // the start that asked each
    std::vector<std::int64_t> answer_from;               // by start: history index, or -2 - point
    std::vector<std::vector<std::uint64_t>> asked_keys;  // normalised, of each new point
  };

  /// The round's new points; repeated points are answered from the history or from the
  /// lower start's evaluation of the same round, and a start whose point the budget does
  /// not cover is stopped. Called with ls.mutex held.
  AskedRound CollectAsks(Lockstep& ls, const std::vector<std::size_t>& asking) const {
    AskedRound r;
    r.answer_from.assign(ls.slots.size(), -1);
    std::map<std::vector<std::uint64_t>, std::size_t> in_round;
    for (std::size_t s : asking) {
      const std::vector<std::uint64_t> asked = KeyOf(ls.slots[s].ask);
      const auto known = normalised_cache_.find(asked);
      if (known != normalised_cache_.end()) {
        r.answer_from[s] = known->second;
        continue;
      }
      std::vector<double> x = Scale(dims_, ls.slots[s].ask);
      const std::vector<std::uint64_t> key = KeyOf(x);
      const auto cached = cache_.find(key);
      if (cached != cache_.end()) {
        r.answer_from[s] = cached->second;
        continue;
      }
      const auto same = in_round.find(key);
      if (same != in_round.end()) {
        r.answer_from[s] = -2 - static_cast<std::int64_t>(same->second);
        continue;
      }
      if (static_cast<std::int64_t>(r.points.size()) >= Remaining()) {
        ls.slots[s].stop = true;  // no budget left for this start's point
        ls.slots[s].asking = false;
        continue;
      }
      in_round.emplace(key, r.points.size());
      r.answer_from[s] = -2 - static_cast<std::int64_t>(r.points.size());
      r.asked_keys.push_back(asked);
      r.points.push_back(std::move(x));
      r.point_starts.push_back(static_cast<int>(s));
    }
    return r;
  }

  /// One round in lock step: waits until every running search has asked its point,
  /// evaluates the new points together and answers each search. False when every search
  /// has ended or the search has stopped.
  bool LockstepRound(Lockstep& ls) {
    std::unique_lock<std::mutex> lock(ls.mutex);
    ls.to_main.wait(lock, [&ls] {
      return std::all_of(ls.slots.begin(), ls.slots.end(),
                         [](const Lockstep::Slot& s) { return s.done || (s.asking && !s.stop); });
    });
    std::vector<std::size_t> asking;
    for (std::size_t s = 0; s < ls.slots.size(); ++s) {
      if (ls.slots[s].asking && !ls.slots[s].done) asking.push_back(s);
    }
    if (asking.empty()) return false;  // every search has ended
    const AskedRound round = CollectAsks(ls, asking);
    const std::size_t first = result_.history.size();
    if (!round.points.empty()) {
      lock.unlock();  // the evaluator runs with the search threads waiting
      EvaluateRound(round.points, 1, round.point_starts);
      lock.lock();
      for (std::size_t i = 0; i < round.points.size(); ++i) {
        normalised_cache_.emplace(round.asked_keys[i], static_cast<std::int64_t>(first + i));
      }
    }
    if (Stopped()) return false;
    for (std::size_t s : asking) {
      Lockstep::Slot& slot = ls.slots[s];
      if (slot.stop) continue;
      const std::int64_t from = round.answer_from[s];
      const std::size_t index =
          from >= 0 ? static_cast<std::size_t>(from) : first + static_cast<std::size_t>(-2 - from);
      slot.answer = NloptValue(result_.history[index]);
      slot.asking = false;
      slot.answered = true;
    }
    ls.to_searches.notify_all();
    return true;
  }

  const std::vector<SearchDim>& dims_;
  const SearchOptions& o_;
  const SearchEvaluator& evaluate_;
  SearchResult result_;
  int round_{0};
  std::map<std::vector<std::uint64_t>, std::int64_t> cache_;  // point -> first evaluation
  // normalised point (as NLopt asks it) -> first evaluation
  std::map<std::vector<std::uint64_t>, std::int64_t> normalised_cache_;
  double finite_lo_{std::numeric_limits<double>::infinity()};
  double finite_hi_{-std::numeric_limits<double>::infinity()};
  bool any_finite_{false};
};

}  // namespace

SearchResult Falsify(const std::vector<SearchDim>& dims, const SearchOptions& options,
                     const SearchEvaluator& evaluate) {
  ValidateSearch(dims, options);
  if (!evaluate) throw std::invalid_argument("falsify: evaluate must be set");
  return Search(dims, options, evaluate).Run();
}

std::string SearchHistoryCsv(const std::vector<SearchDim>& dims, const SearchResult& result) {
  std::string out = "index,round,stage,start";
  for (const SearchDim& d : dims) out += "," + d.name;
  out += ",value,failed\n";
  for (const SearchEvaluation& e : result.history) {
    if (e.x.size() != dims.size()) {
      throw std::invalid_argument("search history: evaluation " + std::to_string(e.index) +
                                  " has " + std::to_string(e.x.size()) + " coordinates for " +
                                  std::to_string(dims.size()) + " dimensions");
    }
    out += std::to_string(e.index) + "," + std::to_string(e.round) + "," + std::to_string(e.stage) +
           "," + std::to_string(e.start);
    for (double v : e.x) out += "," + FormatDouble(v);
    out += "," + (std::isnan(e.value) ? std::string("nan") : FormatDouble(e.value)) + "," +
           (e.failed ? "1" : "0") + "\n";
  }
  return out;
}

}  // namespace deltabench::bench
