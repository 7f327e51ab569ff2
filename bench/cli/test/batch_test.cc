// Monte Carlo batches: statistics of the episode table, determinism whatever the number of
// workers, resume after SIGKILL, common random numbers, failing and crashing episodes,
// telemetry policy and bad input. Episodes are 1 s long to keep the suite fast.

#include "bench/montecarlo/batch.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bench/cli/cli.h"
#include "bench/episode/episode.h"
#include "bench/io/errors.h"
#include "bench/stats/stats.h"
#include "common/random_stream.h"
#include "control/controller_factory.h"
#include "tests/test_support.h"

namespace deltabench::bench {
namespace {

using test::Cli;

namespace fs = std::filesystem;

const char* kConfig = "configs/hover_arm_payload.ini";

using test::Slurp;

std::string FreshDir(const std::string& name) { return test::FreshDir("batch_test", name); }

std::size_t Lines(const std::string& path) {
  const std::string text = Slurp(path);
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

BatchCell Cell(const std::string& dir, std::vector<std::string> sets = {},
               std::vector<std::string> randomize = {"payload.mass=uniform(0.1, 0.3)"}) {
  sets.insert(sets.begin(), {"episode.duration=1", "episode.settle_time=0.5"});
  BatchCell c;
  c.scenario = LoadBatchScenario(kConfig, sets, randomize);
  c.config_path = kConfig;
  c.out_dir = dir;
  return c;
}

BatchOptions Options(std::int64_t episodes, int jobs) {
  BatchOptions o;
  o.episodes = episodes;
  o.jobs = jobs;
  o.seed = 11;
  return o;
}

BatchReport RunOne(BatchCell cell, const BatchOptions& o) {
  std::vector<BatchCell> cells = {std::move(cell)};
  return RunBatches(cells, o);
}

// the reference batch every determinism / resume test compares with: 8 episodes, 2 workers
const std::string& ReferenceDir() {
  static const std::string dir = [] {
    const std::string d = FreshDir("reference");
    RunOne(Cell(d), Options(8, 2));
    return d;
  }();
  return dir;
}

// ---------------------------------------------------------------- statistics

TEST(BatchSummary, PercentilesAndCountsAreExactOnASmallTable) {
  const std::string dir = FreshDir("table");
  fs::create_directories(dir);
  // five ok episodes with base_rmse 1..5, one flipped with a huge error
  std::string csv = "index,seed,payload.mass";
  for (const auto& [name, v] : MetricList(EpisodeMetrics{})) csv += "," + name;
  csv += ",status,reason\n";
  const int metric_count = static_cast<int>(MetricList(EpisodeMetrics{}).size());
  for (int i = 0; i < 6; ++i) {
    csv += std::to_string(i) + ",0," + (i == 2 ? "0.25" : "0.1");
    for (int m = 0; m < metric_count; ++m) {
      csv += "," + (m == 0 ? std::to_string(i == 5 ? 100 : i + 1) : std::string("0"));
    }
    csv += i == 5 ? ",flipped,\"tilt 1.5 rad, past 1.4\"\n" : ",ok,\n";
  }
  std::ofstream(dir + "/episodes.csv") << csv;
  const EpisodeTable t = ReadEpisodeTable(dir + "/episodes.csv");
  ASSERT_EQ(t.index.size(), 6u);
  EXPECT_EQ(t.reason[5], "tilt 1.5 rad, past 1.4");
  EXPECT_EQ(t.drawn_keys, std::vector<std::string>{"payload.mass"});
  const BatchSummary s = SummarizeTable(t);
  EXPECT_EQ(s.episodes, 6);
  EXPECT_EQ(s.failures, 1);
  const Summary& rmse = s.metrics[0].second;
  EXPECT_EQ(s.metrics[0].first, "base_rmse");
  EXPECT_EQ(rmse.count, 5);  // the flipped episode is in the failure rate, not the mean
  EXPECT_DOUBLE_EQ(rmse.mean, 3.0);
  EXPECT_DOUBLE_EQ(rmse.p50, 3.0);
  EXPECT_DOUBLE_EQ(rmse.p5, 1.2);  // type 7: 1 + 0.2 (2 - 1)
  EXPECT_DOUBLE_EQ(rmse.p95, 4.8);
  EXPECT_DOUBLE_EQ(rmse.stddev, std::sqrt(2.5));
  // t interval: 3 +- t(0.975, 4) sqrt(2.5/5), t = 2.7764451051977987
  EXPECT_NEAR(rmse.mean_ci.lo, 3.0 - 2.7764451051977987 * std::sqrt(0.5), 1e-12);
  // Wilson interval of 1/6
  const Interval w = WilsonInterval(1, 6);
  EXPECT_EQ(s.failure_ci.lo, w.lo);
  EXPECT_NEAR(w.lo, 0.030053, 1e-5);
  EXPECT_EQ(s.status_counts,
            (std::vector<std::pair<std::string, std::int64_t>>{{"flipped", 1}, {"ok", 5}}));
  ASSERT_EQ(s.drawn.size(), 1u);
  EXPECT_DOUBLE_EQ(s.drawn[0].second.max, 0.25);
  const std::string json = SummaryJson(s, 3);
  EXPECT_NE(json.find("\"failure_rate\": 0.16666666666666666"), std::string::npos) << json;
}

// A synthetic episode table of `rows` episodes: each fails with probability `p_fail`
// (status "diverged", its metrics a large 1.0, which must not enter the means); the ok ones
// have base_rmse ~ N(mean, sd^2) and every other metric 0.
EpisodeTable SyntheticTable(RandomStream& rng, int rows, double p_fail, double mean, double sd) {
  EpisodeTable t;
  t.drawn_keys = {"payload.mass"};
  t.metric_names = MetricNames();
  t.drawn.assign(1, {});
  t.metrics.assign(t.metric_names.size(), {});
  for (int i = 0; i < rows; ++i) {
    const bool failed = rng.Uniform() < p_fail;
    const double rmse = mean + sd * rng.Normal();
    t.index.push_back(i);
    t.seed.push_back(static_cast<std::uint64_t>(i));
    t.status.push_back(failed ? "diverged" : "ok");
    t.reason.push_back(failed ? "base error 2.1 m, past 2" : "");
    t.drawn[0].push_back("0.2");
    for (std::size_t m = 0; m < t.metric_names.size(); ++m) {
      t.metrics[m].push_back(failed ? 1.0 : m == 0 ? rmse : 0.0);
    }
  }
  return t;
}

// The intervals of summary.json, through SummarizeTable on 2000 synthetic batches of 40
// episodes (Bernoulli(0.1) failures; base_rmse normal over the ok ones, so the Student-t
// interval is exact): the mean's 95 % interval covers the true mean, the failure rate's
// Wilson interval the true rate, at their level. The binomial standard error of a 95 %
// coverage over 2000 trials is 0.49 %: the mean's bound is 3 of those (+-1.5 %). Wilson's
// coverage at n = 40, p = 0.1 is not exactly 95 % (it oscillates with n), hence its wider
// band [92 %, 98.5 %].
TEST(BatchSummary, ConfidenceIntervalsCoverAtTheirLevel) {
  RandomStream rng(5, 77);
  int mean_hits = 0;
  int rate_hits = 0;
  const int trials = 2000;
  ASSERT_EQ(MetricNames()[0], "base_rmse");
  for (int t = 0; t < trials; ++t) {
    const BatchSummary s = SummarizeTable(SyntheticTable(rng, 40, 0.1, 0.02, 0.005));
    ASSERT_EQ(s.metrics[0].first, "base_rmse");
    ASSERT_EQ(s.metrics[0].second.count, 40 - s.failures);  // over the ok episodes only
    mean_hits += s.metrics[0].second.mean_ci.Contains(0.02);
    rate_hits += s.failure_ci.Contains(0.1);
  }
  const double mean_cov = static_cast<double>(mean_hits) / trials;
  const double rate_cov = static_cast<double>(rate_hits) / trials;
  std::printf("coverage through SummarizeTable: mean %.4f, failure rate %.4f\n", mean_cov,
              rate_cov);
  EXPECT_NEAR(mean_cov, 0.95, 0.015) << mean_cov;
  EXPECT_GT(rate_cov, 0.92) << rate_cov;
  EXPECT_LT(rate_cov, 0.985) << rate_cov;
}

TEST(Csv, QuotesAndSplitsRoundTrip) {
  for (const std::string s : {"plain", "a,b", "say \"hi\"", "", "x\"y,z"}) {
    const std::vector<std::string> cells = CsvSplit("1," + CsvQuote(s) + ",end");
    ASSERT_EQ(cells.size(), 3u) << s;
    EXPECT_EQ(cells[1], s);
  }
  EXPECT_THROW(CsvSplit("1,\"open"), std::runtime_error);
}

// ---------------------------------------------------------------- determinism and resume

TEST(Batch, BytesDoNotDependOnTheNumberOfWorkers) {
  const std::string ref = ReferenceDir();
  const std::string dir = FreshDir("one_worker");
  const BatchReport r = RunOne(Cell(dir), Options(8, 1));
  EXPECT_EQ(r.jobs, 1);
  EXPECT_EQ(r.cells[0].ran, 8);
  EXPECT_EQ(Lines(dir + "/episodes.csv"), 9u);
  EXPECT_TRUE(test::SameFileBytes(dir + "/episodes.csv", ref + "/episodes.csv"));
  EXPECT_TRUE(test::SameFileBytes(dir + "/summary.json", ref + "/summary.json"));
  EXPECT_TRUE(test::SameFileBytes(dir + "/summary.md", ref + "/summary.md"));
  // every row carries its seed and its drawn payload mass in [0.1, 0.3)
  const EpisodeTable t = ReadEpisodeTable(dir + "/episodes.csv");
  for (std::size_t i = 0; i < t.index.size(); ++i) {
    EXPECT_EQ(t.index[i], static_cast<std::int64_t>(i));
    EXPECT_EQ(t.seed[i], EpisodeSeed(11, i));
    const double m = std::stod(t.drawn[0][i]);
    EXPECT_GE(m, 0.1);
    EXPECT_LT(m, 0.3);
    EXPECT_EQ(t.status[i], "ok") << t.reason[i];
  }
}

TEST(Batch, ResumesAfterSigkillWithIdenticalResults) {
  const std::string ref = ReferenceDir();
  const std::string dir = FreshDir("killed");
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    try {
      // slow every episode down so that the kill lands mid-batch on any machine
      BatchOptions slow = Options(8, 2);
      slow.before_episode = [](std::size_t, std::int64_t) {
        std::this_thread::sleep_for(std::chrono::milliseconds(150));
      };
      RunOne(Cell(dir), slow);
    } catch (...) {
      ::_exit(3);
    }
    ::_exit(0);
  }
  // kill the batch (and so its workers) once 3 rows are in
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline &&
         (!fs::exists(dir + "/episodes.csv") || Lines(dir + "/episodes.csv") < 4)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the batch finished before it could be killed";
  const std::size_t rows_before = Lines(dir + "/episodes.csv") - 1;
  EXPECT_GE(rows_before, 3u);
  EXPECT_LT(rows_before, 8u);
  // as if the kill had also cut a row in half
  std::ofstream(dir + "/episodes.csv", std::ios::app) << "7," << EpisodeSeed(11, 7) << ",0.2";

  // without --resume the directory is refused
  EXPECT_THROW(RunOne(Cell(dir), Options(8, 2)), InputError);
  BatchOptions o = Options(8, 2);
  o.resume = true;
  const BatchReport r = RunOne(Cell(dir), o);
  EXPECT_EQ(r.cells[0].ran, static_cast<std::int64_t>(8 - rows_before));
  EXPECT_TRUE(test::SameFileBytes(dir + "/episodes.csv", ref + "/episodes.csv"));
  EXPECT_TRUE(test::SameFileBytes(dir + "/summary.json", ref + "/summary.json"));
  EXPECT_TRUE(test::SameFileBytes(dir + "/summary.md", ref + "/summary.md"));
  // resuming a complete batch changes nothing
  EXPECT_EQ(RunOne(Cell(dir), o).cells[0].ran, 0);
  EXPECT_TRUE(test::SameFileBytes(dir + "/episodes.csv", ref + "/episodes.csv"));
  // a different batch in the same directory is refused
  EXPECT_THROW(RunOne(Cell(dir, {"payload.radius=0.03"}), o), InputError);
  BatchOptions other_seed = o;
  other_seed.seed = 12;
  EXPECT_THROW(RunOne(Cell(dir), other_seed), InputError);
}

// ---------------------------------------------------------------- common random numbers

// A CSV file as its header and its rows of cells.
struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  [[nodiscard]] std::size_t Column(const std::string& name) const {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  }
};

CsvTable ReadCsv(const std::string& path) {
  CsvTable t;
  std::istringstream in(Slurp(path));
  std::string line;
  if (std::getline(in, line)) t.header = CsvSplit(line);
  while (std::getline(in, line)) t.rows.push_back(CsvSplit(line));
  return t;
}

// Two controllers on the same seeds meet the same wind: compared where the episodes recorded
// it, the telemetry's wind_W columns. Those hold the wind at the base's own position, and the
// two vehicles fly differently, so the field must not vary in space for the comparison to be
// exact: the mean wind without shear plus random gusts (uniform in space by construction).
// Turbulence is left out on purpose: a frozen field convected at the mean wind (v_eff = mean)
// is the same function of time and place for every controller, but it varies along the wind,
// so the two bases, millimetres apart, sample different values of it (that property is
// wind_field_test's TwoControllersMeetTheSameWindAtFixedPoints). What this test adds is that
// each episode's seed and drawn wind (random speed and direction, gust arrivals and shapes)
// reach both controllers' episodes: every row's wind is the same bytes, while the wind
// varies within an episode, differs between episodes, and the bases are not at the same place.
// --resume keeps only the rows of this batch, once each: a row whose seed is not its
// episode's (another batch's row, or one altered) is flown again, and a row recorded twice
// is kept once; the result is then the reference's bytes
TEST(Batch, ResumeFliesARowOfAnotherSeedAgainAndKeepsARepeatedRowOnce) {
  const std::string ref = ReferenceDir();
  const std::string dir = FreshDir("foreign_seed");
  fs::copy(ref, dir, fs::copy_options::recursive);
  std::vector<std::string> lines;
  {
    std::istringstream in(Slurp(dir + "/episodes.csv"));
    for (std::string line; std::getline(in, line);) lines.push_back(line);
  }
  ASSERT_EQ(lines.size(), 9u);
  // episode 3's row (line 4) with episode 4's seed; episode 5's row (line 6) again at the end
  const std::size_t a = lines[4].find(',');
  const std::size_t b = lines[4].find(',', a + 1);
  ASSERT_EQ(lines[4].substr(a + 1, b - a - 1), std::to_string(EpisodeSeed(11, 3)));
  lines[4] = lines[4].substr(0, a + 1) + std::to_string(EpisodeSeed(11, 4)) + lines[4].substr(b);
  lines.push_back(lines[6]);
  {
    std::ofstream out(dir + "/episodes.csv", std::ios::binary | std::ios::trunc);
    for (const std::string& line : lines) out << line << "\n";
  }
  BatchOptions o = Options(8, 2);
  o.resume = true;
  EXPECT_EQ(RunOne(Cell(dir), o).cells[0].ran, 1);
  EXPECT_TRUE(test::SameFileBytes(dir + "/episodes.csv", ref + "/episodes.csv"));
  EXPECT_TRUE(test::SameFileBytes(dir + "/summary.json", ref + "/summary.json"));
}

TEST(Batch, ControllersMeetTheSameWindAndDraws) {
  const std::vector<std::string> names = control::ControllerNames();
  const std::string other = names.size() > 1 ? names[1] : names[0];
  const std::string dir = FreshDir("crn");
  const std::vector<std::string> wind = {"wind.turbulence=none", "wind.shear=none",
                                         "wind.v_eff=mean", "wind.gust_rate=5"};
  const std::vector<std::string> draws = {"payload.mass=uniform(0.1, 0.3)",
                                          "wind.speed=uniform(1, 4)",
                                          "wind.direction=uniform(0, 360)"};
  std::vector<BatchCell> cells;
  for (const std::string& c : {std::string("px4"), other}) {
    std::vector<std::string> sets = wind;
    sets.push_back("controller.name=" + c);
    if (c == "px4" && other == "px4") sets.push_back("px4.xy_p=1.2");
    cells.push_back(Cell(dir + "/" + c + (cells.empty() ? "_a" : "_b"), sets, draws));
  }
  BatchOptions o = Options(2, 2);
  o.telemetry = ParseTelemetryPolicy("all");
  RunBatches(cells, o);
  const EpisodeTable a = ReadEpisodeTable(cells[0].out_dir + "/episodes.csv");
  const EpisodeTable b = ReadEpisodeTable(cells[1].out_dir + "/episodes.csv");
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.drawn, b.drawn);
  EXPECT_NE(a.metrics[0], b.metrics[0]);  // different controllers fly differently
  std::vector<std::vector<Eigen::Vector3d>> episode_wind;
  for (const char* episode : {"000000.csv", "000001.csv"}) {
    const CsvTable ta = ReadCsv(cells[0].out_dir + "/telemetry/" + episode);
    const CsvTable tb = ReadCsv(cells[1].out_dir + "/telemetry/" + episode);
    ASSERT_EQ(ta.header, tb.header);
    ASSERT_GT(ta.rows.size(), 90u) << episode;  // 1 s at 100 Hz
    ASSERT_EQ(ta.rows.size(), tb.rows.size()) << episode;
    const std::size_t t_col = ta.Column("t[s]");
    const std::size_t w_col = ta.Column("wind_W.x[m/s]");
    const std::size_t p_col = ta.Column("p_WB.x[m]");
    ASSERT_LT(w_col + 2, ta.header.size());
    ASSERT_LT(p_col + 2, ta.header.size());
    double base_apart = 0.0;
    double wind_change = 0.0;
    std::vector<Eigen::Vector3d> w;
    for (std::size_t r = 0; r < ta.rows.size(); ++r) {
      ASSERT_EQ(ta.rows[r][t_col], tb.rows[r][t_col]) << episode << " row " << r;
      for (std::size_t k = w_col; k < w_col + 3; ++k) {
        ASSERT_EQ(ta.rows[r][k], tb.rows[r][k]) << episode << " row " << r << " " << ta.header[k];
      }
      Eigen::Vector3d pa, pb, wr;
      for (int i = 0; i < 3; ++i) {
        pa(i) = std::stod(ta.rows[r][p_col + static_cast<std::size_t>(i)]);
        pb(i) = std::stod(tb.rows[r][p_col + static_cast<std::size_t>(i)]);
        wr(i) = std::stod(ta.rows[r][w_col + static_cast<std::size_t>(i)]);
      }
      w.push_back(wr);
      base_apart = std::max(base_apart, (pa - pb).norm());
      // (row 0 is written before the first tick samples the wind: zero)
      if (r >= 1) wind_change = std::max(wind_change, (wr - w[1]).norm());
    }
    std::printf(
        "%s: bases up to %.2f mm apart; wind %.3f m/s after the first tick, changes by "
        "up to %.3f m/s\n",
        episode, base_apart * 1e3, w[1].norm(), wind_change);
    // the bases flew apart (a wind that depended on the place would show), the wind varies
    EXPECT_GT(base_apart, 1e-4) << episode;
    EXPECT_GT(wind_change, 0.05) << episode;
    episode_wind.push_back(w);
  }
  // and each episode has its own draws (the seed reaches the wind)
  EXPECT_GT((episode_wind[0][1] - episode_wind[1][1]).norm(), 0.1);
}

// ---------------------------------------------------------------- failures

TEST(Batch, RecordsDivergedAndCrashedEpisodesAndCompletes) {
  const std::string dir = FreshDir("failures");
  // a 5 kg payload the vehicle cannot lift: every episode ends early (started in still air:
  // there is no trim to start it at)
  BatchCell heavy = Cell(dir + "/heavy", {"episode.duration=2", "episode.start=still_air"},
                         {"payload.mass=uniform(4, 5)"});
  BatchCell crash = Cell(dir + "/crash");
  std::vector<BatchCell> cells = {heavy, crash};
  BatchOptions o = Options(3, 2);
  o.before_episode = [](std::size_t cell, std::int64_t index) {
    if (cell == 1 && index == 1) ::raise(SIGSEGV);
  };
  const BatchReport r = RunBatches(cells, o);
  EXPECT_EQ(r.cells[0].failed, 3);
  EXPECT_EQ(r.cells[1].failed, 1);
  const EpisodeTable h = ReadEpisodeTable(dir + "/heavy/episodes.csv");
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NE(h.status[i], "ok");
    EXPECT_FALSE(h.reason[i].empty());
    EXPECT_LT(h.metrics[h.metrics.size() - 1][i], 2.0);  // duration: ended early
  }
  const EpisodeTable c = ReadEpisodeTable(dir + "/crash/episodes.csv");
  EXPECT_EQ(c.status, (std::vector<std::string>{"ok", "crashed", "ok"}));
  EXPECT_NE(c.reason[1].find("signal 11"), std::string::npos) << c.reason[1];
  EXPECT_EQ(c.seed[1], EpisodeSeed(11, 1));
  EXPECT_FALSE(c.drawn[0][1].empty());  // the draw is known even for a crashed episode
  EXPECT_TRUE(std::isnan(c.metrics[0][1]));
  const std::string json = Slurp(dir + "/heavy/summary.json");
  EXPECT_NE(json.find("\"failure_rate\": 1.0"), std::string::npos) << json;
}

TEST(Batch, KeepsTelemetryByPolicy) {
  const std::string dir = FreshDir("telemetry");
  BatchOptions o = Options(3, 2);
  o.telemetry = ParseTelemetryPolicy("first:2");
  RunOne(Cell(dir), o);
  EXPECT_TRUE(fs::exists(dir + "/telemetry/000000.csv"));
  EXPECT_TRUE(fs::exists(dir + "/telemetry/000001.csv"));
  EXPECT_FALSE(fs::exists(dir + "/telemetry/000002.csv"));
  EXPECT_FALSE(fs::exists(dir + "/telemetry/000002.csv.partial"));
  EXPECT_GT(Lines(dir + "/telemetry/000000.csv"), 90u);  // 1 s at 100 Hz
  EXPECT_THROW(ParseTelemetryPolicy("first:0"), InputError);
  EXPECT_THROW(ParseTelemetryPolicy("some"), InputError);
}

TEST(Batch, EpisodeEndingBeforeTheSettleTimeHasNoWindowedMetrics) {
  // a 5 kg payload the vehicle cannot lift: on the ground before t = 0.5 s, before 1.9 s
  // (started in still air: there is no trim to start a trimmed episode from)
  const std::string dir = FreshDir("early");
  std::string out, err;
  ASSERT_EQ(Cli({"batch", kConfig, "--episodes", "2", "--set", "payload.mass=5", "--set",
                 "episode.duration=2", "--set", "episode.settle_time=1.9", "--set",
                 "episode.start=still_air", "-q", "--out", dir},
                &out, &err),
            0)
      << err;
  const std::string csv = Slurp(dir + "/episodes.csv");
  // base_rmse .. servo_saturation_time empty; closure_error_max and duration over all ticks;
  // the time in the reason to six significant digits
  EXPECT_NE(csv.find(",,,,,,,,,"), std::string::npos) << csv;
  // the flown duration (tick x dt, every digit) and the time in the reason, written short
  // (at most 6 digits)
  const std::regex row(
      R"(,(0\.4[0-9]{1,4})[0-9]*,ground_contact,vehicle touched the ground at t = \1 s\n)");
  EXPECT_EQ(
      std::distance(std::sregex_iterator(csv.begin(), csv.end(), row), std::sregex_iterator()), 2)
      << csv;
  const std::string json = Slurp(dir + "/summary.json");
  EXPECT_NE(json.find("\"count\": 0,\n      \"mean\": null"), std::string::npos) << json;
}

TEST(BatchCli, EventsOfTheScenarioFileWorkInBatchAndSweep) {
  // configs/payload_release.ini: [events] release = 5 payload.release
  const std::string dir = FreshDir("events");
  std::string out, err;
  ASSERT_EQ(Cli({"batch", "configs/payload_release.ini", "--episodes", "2", "--set",
                 "episode.duration=6", "-q", "--out", dir + "/batch"},
                &out, &err),
            0)
      << err;
  EXPECT_NE(Slurp(dir + "/batch/manifest.json").find("\"text\": \"5 payload.release\""),
            std::string::npos);
  ASSERT_EQ(Cli({"sweep", "configs/payload_release.ini", "--sweep", "controller=px4,ndob",
                 "--episodes", "1", "--set", "episode.duration=6", "-q", "--out", dir + "/sweep"},
                &out, &err),
            0)
      << err;
  // the event is part of the batch's identity: a batch without it is another batch
  EXPECT_EQ(Cli({"batch", "configs/payload_release.ini", "--episodes", "2", "--set",
                 "episode.duration=6", "--set", "events.release=5.5 payload.release", "-q",
                 "--resume", "--out", dir + "/batch"},
                &out, &err),
            2);
  EXPECT_NE(err.find("holds a different batch"), std::string::npos) << err;
}

// ---------------------------------------------------------------- bad input

TEST(BatchCli, OutOfRangeCountsSeedsAndTimeoutsAreExitTwo) {
  const std::string dir = FreshDir("bounds");
  std::string err;
  EXPECT_EQ(Cli({"batch", kConfig, "--episodes", "1000000000000", "--out", dir}, &err), 2);
  EXPECT_NE(err.find("--episodes 1000000000000: expected an integer in [1, 1000000000]"),
            std::string::npos)
      << err;
  EXPECT_EQ(Cli({"batch", kConfig, "--episodes", "20000000", "--out", dir}, &err), 2);
  EXPECT_NE(err.find("split the batch with --shard K/N"), std::string::npos) << err;
  EXPECT_EQ(Cli({"batch", kConfig, "--episodes", "2", "--seed", "-1", "--out", dir}, &err), 2);
  EXPECT_NE(err.find("--seed '-1': expected an integer in [0, 18446744073709551615]"),
            std::string::npos)
      << err;
  EXPECT_EQ(Cli({"run", kConfig, "--seed", "-1"}, &err), 2);
  EXPECT_EQ(
      Cli({"batch", kConfig, "--episodes", "2", "--episode-timeout", "-1", "--out", dir}, &err), 2);
  EXPECT_NE(err.find("--episode-timeout -1: expected seconds"), std::string::npos) << err;
  EXPECT_EQ(
      Cli({"sweep", kConfig, "--sweep", "controller=px4,ndob", "--episodes", "0", "--out", dir},
          &err),
      2);
  EXPECT_FALSE(fs::exists(dir));
  EXPECT_EQ(DefaultEpisodeTimeout(1.0), 60.0);
  EXPECT_EQ(DefaultEpisodeTimeout(20.0), 400.0);
}

TEST(BatchCli, BadInputIsExitTwoAndWritesNothing) {
  const std::string dir = FreshDir("bad");
  std::string err;
  EXPECT_EQ(Cli({"batch", kConfig, "--episodes", "0", "--out", dir}, &err), 2);
  EXPECT_NE(err.find("--episodes 0"), std::string::npos) << err;
  EXPECT_EQ(Cli({"batch", kConfig, "--episodes", "-3", "--out", dir}, &err), 2);
  EXPECT_EQ(Cli({"batch", kConfig, "--episodes", "2", "--jobs", "-1", "--out", dir}, &err), 2);
  EXPECT_EQ(Cli({"batch", kConfig, "--episodes", "2", "--randomize", "payload.mas=uniform(0,1)",
                 "--out", dir},
                &err),
            2);
  EXPECT_NE(err.find("unknown key 'payload.mas'"), std::string::npos) << err;
  EXPECT_EQ(Cli({"batch", kConfig, "--episodes", "2", "--randomize", "payload.mass=uniform(1)",
                 "--out", dir},
                &err),
            2);
  EXPECT_EQ(Cli({"batch", kConfig, "--episodes", "2", "--telemetry", "most", "--out", dir}, &err),
            2);
  EXPECT_EQ(Cli({"batch", kConfig, "--episodes", "2"}, &err), 2);  // no --out
  EXPECT_FALSE(fs::exists(dir));
  // an output directory that cannot be created: below a regular file
  fs::create_directories(::testing::TempDir() + "/batch_test");
  const std::string file = ::testing::TempDir() + "/batch_test/a_file";
  std::ofstream(file) << "x";
  EXPECT_EQ(Cli({"batch", kConfig, "--episodes", "2", "--out", file + "/sub"}, &err), 2);
  EXPECT_NE(err.find("cannot create the output directory"), std::string::npos) << err;
  EXPECT_EQ(Cli({"batch", kConfig, "--episodes", "2", "--out", file}, &err), 2);
  EXPECT_EQ(Slurp(file), "x");
}

}  // namespace
}  // namespace deltabench::bench
