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
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <thread>

#include "bench/cli/cli.h"
#include "bench/episode/episode.h"
#include "bench/io/errors.h"
#include "bench/montecarlo/stats.h"
#include "control/controller_factory.h"
#include "common/random_stream.h"
#include "wind/wind_factory.h"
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
  EXPECT_DOUBLE_EQ(rmse.p5, 1.2);   // type 7: 1 + 0.2 (2 - 1)
  EXPECT_DOUBLE_EQ(rmse.p95, 4.8);
  EXPECT_DOUBLE_EQ(rmse.stddev, std::sqrt(2.5));
  // t interval: 3 +- t(0.975, 4) sqrt(2.5/5), t = 2.7764451051977987
  EXPECT_NEAR(rmse.mean_ci.lo, 3.0 - 2.7764451051977987 * std::sqrt(0.5), 1e-12);
  // Wilson interval of 1/6
  const Interval w = WilsonInterval(1, 6);
  EXPECT_EQ(s.failure_ci.lo, w.lo);
  EXPECT_NEAR(w.lo, 0.030053, 1e-5);
  EXPECT_EQ(s.status_counts, (std::vector<std::pair<std::string, std::int64_t>>{{"flipped", 1}, {"ok", 5}}));
  ASSERT_EQ(s.drawn.size(), 1u);
  EXPECT_DOUBLE_EQ(s.drawn[0].second.max, 0.25);
  const std::string json = SummaryJson(s, 3);
  EXPECT_NE(json.find("\"failure_rate\": 0.16666666666666666"), std::string::npos) << json;
}

TEST(BatchSummary, ConfidenceIntervalsCoverAtTheirLevel) {
  // 2000 synthetic batches of 12 lognormal-ish episodes and 40 Bernoulli(0.1) failures
  RandomStream rng(5, 77);
  int mean_hits = 0;
  int rate_hits = 0;
  const int trials = 2000;
  for (int t = 0; t < trials; ++t) {
    std::vector<double> x;
    for (int i = 0; i < 12; ++i) x.push_back(0.02 + 0.005 * rng.Normal());
    mean_hits += Summarize(x).mean_ci.Contains(0.02);
    int failures = 0;
    for (int i = 0; i < 40; ++i) failures += rng.Uniform() < 0.1;
    rate_hits += WilsonInterval(failures, 40).Contains(0.1);
  }
  const double mean_cov = static_cast<double>(mean_hits) / trials;
  const double rate_cov = static_cast<double>(rate_hits) / trials;
  // binomial standard error of a 95 % coverage over 2000 trials: 0.5 %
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
  EXPECT_EQ(Slurp(dir + "/episodes.csv"), Slurp(ref + "/episodes.csv"));
  EXPECT_EQ(Slurp(dir + "/summary.json"), Slurp(ref + "/summary.json"));
  EXPECT_EQ(Slurp(dir + "/summary.md"), Slurp(ref + "/summary.md"));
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
  EXPECT_EQ(Slurp(dir + "/episodes.csv"), Slurp(ref + "/episodes.csv"));
  EXPECT_EQ(Slurp(dir + "/summary.json"), Slurp(ref + "/summary.json"));
  EXPECT_EQ(Slurp(dir + "/summary.md"), Slurp(ref + "/summary.md"));
  // resuming a complete batch changes nothing
  EXPECT_EQ(RunOne(Cell(dir), o).cells[0].ran, 0);
  EXPECT_EQ(Slurp(dir + "/episodes.csv"), Slurp(ref + "/episodes.csv"));
  // a different batch in the same directory is refused
  EXPECT_THROW(RunOne(Cell(dir, {"payload.radius=0.03"}), o), InputError);
  BatchOptions other_seed = o;
  other_seed.seed = 12;
  EXPECT_THROW(RunOne(Cell(dir), other_seed), InputError);
}

// ---------------------------------------------------------------- common random numbers

TEST(Batch, ControllersMeetTheSameWindAndDraws) {
  const std::vector<std::string> names = control::ControllerNames();
  const std::string other = names.size() > 1 ? names[1] : names[0];
  const std::string dir = FreshDir("crn");
  const std::vector<std::string> wind = {"wind.speed=3", "wind.turbulence=moderate",
                                         "wind.v_eff=mean", "wind.gust_rate=2"};
  std::vector<BatchCell> cells;
  for (const std::string& c : {std::string("px4"), other}) {
    std::vector<std::string> sets = wind;
    sets.push_back("controller.name=" + c);
    if (c == "px4" && other == "px4") sets.push_back("px4.xy_p=1.2");
    cells.push_back(Cell(dir + "/" + c + (cells.empty() ? "_a" : "_b"), sets));
  }
  BatchOptions o = Options(2, 2);
  o.telemetry = ParseTelemetryPolicy("all");
  RunBatches(cells, o);
  const EpisodeTable a = ReadEpisodeTable(cells[0].out_dir + "/episodes.csv");
  const EpisodeTable b = ReadEpisodeTable(cells[1].out_dir + "/episodes.csv");
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.drawn, b.drawn);
  EXPECT_NE(a.metrics[0], b.metrics[0]);  // different controllers fly differently
  // The same wind field realisation: rebuilt from each cell's episode configuration (its
  // draws applied, its seed), the two fields agree bit for bit at fixed probe points over
  // the whole episode. (The telemetry column samples the field where each vehicle is, and
  // the vehicles fly differently, so only its first row — both at the start point — agrees.)
  for (std::size_t row = 0; row < a.seed.size(); ++row) {
    std::vector<std::unique_ptr<wind::EpisodeWind>> fields;
    for (const BatchCell& cell : cells) {
      ScenarioConfig config = cell.scenario.config;
      config.episode.seed = a.seed[row];
      cell.scenario.randomizer.Apply(config, a.seed[row]);
      fields.push_back(
          wind::MakeWindField(ResolveWindConfig(config), config.vehicle.world.dt, a.seed[row]));
    }
    const double dt = cells[0].scenario.config.vehicle.world.dt;
    double spread = 0.0;
    const Eigen::Vector3d probe(0.0, 0.0, 1.0);
    Eigen::Vector3d first = Eigen::Vector3d::Zero();
    for (int k = 0; k < 1000; ++k) {
      const double t = k * dt;
      for (auto& f : fields) f->Advance(t, probe, Eigen::Vector3d::Zero());
      for (const Eigen::Vector3d& p :
           {probe, Eigen::Vector3d(0.3, -0.2, 1.1), Eigen::Vector3d(-1.0, 0.5, 0.8)}) {
        const Eigen::Vector3d wa = fields[0]->VelocityAt(t, p);
        const Eigen::Vector3d wb = fields[1]->VelocityAt(t, p);
        ASSERT_EQ(wa, wb) << "episode " << row << " t " << t;
      }
      const Eigen::Vector3d w = fields[0]->VelocityAt(t, probe);
      if (k == 0) first = w;
      spread = std::max(spread, (w - first).norm());
    }
    EXPECT_GT(spread, 0.01);  // the wind does vary (turbulence and gusts)
  }
  for (const char* episode : {"000000.csv", "000001.csv"}) {
    std::ifstream fa(cells[0].out_dir + "/telemetry/" + episode);
    std::ifstream fb(cells[1].out_dir + "/telemetry/" + episode);
    std::string la;
    std::string lb;
    std::getline(fa, la);
    std::getline(fb, lb);
    const std::vector<std::string> header = CsvSplit(la);
    const auto col = static_cast<std::size_t>(
        std::find(header.begin(), header.end(), "wind_W.x[m/s]") - header.begin());
    ASSERT_LT(col + 2, header.size());
    ASSERT_TRUE(std::getline(fa, la) && std::getline(fb, lb));
    const std::vector<std::string> ca = CsvSplit(la);
    const std::vector<std::string> cb = CsvSplit(lb);
    for (std::size_t k = col; k < col + 3; ++k) EXPECT_EQ(ca[k], cb[k]) << episode;
  }
}

// ---------------------------------------------------------------- failures

TEST(Batch, RecordsDivergedAndCrashedEpisodesAndCompletes) {
  const std::string dir = FreshDir("failures");
  // a 5 kg payload the vehicle cannot lift: every episode ends early
  BatchCell heavy = Cell(dir + "/heavy", {"episode.duration=2"}, {"payload.mass=uniform(4, 5)"});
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

// ---------------------------------------------------------------- bad input

TEST(BatchCli, BadInputIsExitTwoAndWritesNothing) {
  const std::string dir = FreshDir("bad");
  std::string err;
  EXPECT_EQ(Cli({"batch", kConfig, "--episodes", "0", "--out", dir}, &err), 2);
  EXPECT_NE(err.find("--episodes 0"), std::string::npos) << err;
  EXPECT_EQ(Cli({"batch", kConfig, "--episodes", "-3", "--out", dir}, &err), 2);
  EXPECT_EQ(Cli({"batch", kConfig, "--episodes", "2", "--jobs", "-1", "--out", dir}, &err), 2);
  EXPECT_EQ(Cli({"batch", kConfig, "--episodes", "2", "--randomize", "payload.mas=uniform(0,1)",
                 "--out", dir}, &err), 2);
  EXPECT_NE(err.find("unknown key 'payload.mas'"), std::string::npos) << err;
  EXPECT_EQ(Cli({"batch", kConfig, "--episodes", "2", "--randomize", "payload.mass=uniform(1)",
                 "--out", dir}, &err), 2);
  EXPECT_EQ(Cli({"batch", kConfig, "--episodes", "2", "--telemetry", "most", "--out", dir}, &err), 2);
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
