// The robustness analyses end to end on a short scenario: experiment designs on the batch
// engine (rows fly their values and seeds; the disturbances become events), sensitivity's
// bytes whatever the number of workers and across shards, the envelope and falsify outputs,
// the worst case replayed by `run` to the same metric, and bad input as exit 2 naming the
// key.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "bench/cli/cli.h"
#include "bench/io/csv.h"
#include "bench/io/errors.h"
#include "bench/io/plot.h"
#include "bench/montecarlo/design.h"
#include "bench/montecarlo/episode_table.h"
#include "bench/scenario/scenario.h"
#include "tests/test_support.h"

namespace deltabench::bench {
namespace {

namespace fs = std::filesystem;
using test::Slurp;

const char* kConfig = "configs/hover_arm_payload.ini";

// a short flight: 1.5 s, light turbulence
std::vector<std::string> Short() {
  return {"--set", "episode.duration=1.5", "--set", "episode.settle_time=0.5", "--quiet"};
}

struct Result {
  int rc{0};
  std::string out;
  std::string err;
};

Result Cli(std::vector<std::string> args, const std::vector<std::string>& more = Short()) {
  args.insert(args.end(), more.begin(), more.end());
  std::ostringstream out;
  std::ostringstream err;
  Result r;
  r.rc = RunCli(args, out, err);
  r.out = out.str();
  r.err = err.str();
  return r;
}

std::string Fresh(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/analysis_cli_test/" + name;
  fs::remove_all(dir);
  return dir;
}

TEST(DesignKeys, DisturbancesBecomeEvents) {
  const std::vector<std::string> e = DisturbanceEvents({{"gust.amplitude", 4.0},
                                                        {"gust.direction", 90.0},
                                                        {"gust.time", 1.25},
                                                        {"release.time", 2.0}});
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0], "1.25 wind.gust amplitude=0,4,0 rise=1 hold=0");
  EXPECT_EQ(e[1], "2 payload.release");
  EXPECT_EQ(DisturbanceEvents({{"dropout.duration", 0.3}})[0], "2 mocap.dropout duration=0.3");
  EXPECT_TRUE(DisturbanceEvents({{"payload.mass", 0.1}}).empty());
}

TEST(DesignKeys, ResolveNamesWhatIsAccepted) {
  EXPECT_TRUE(DesignKey::Resolve("gust.rise", "--search").disturbance());
  EXPECT_FALSE(DesignKey::Resolve("payload.mass", "--search").disturbance());
  EXPECT_THROW(DesignKey::Resolve("gust.strength", "--search"), InputError);
  EXPECT_THROW(DesignKey::Resolve("controller.name", "--search"), InputError);  // not a number
}

TEST(DesignBatch, RowsFlyTheirValuesAndSeeds) {
  // a falsify run with a budget of 4: its rounds are design batches; every row's seed is the
  // same and its drawn columns are the searched values
  const std::string dir = Fresh("design_rows");
  const Result r = Cli({"falsify", kConfig, "--search", "gust.amplitude=0:4", "--search",
                        "payload.mass=0.05:0.3", "--fix", "gust.time=0.5", "--budget", "4",
                        "--starts", "1", "--jobs", "2", "--out", dir});
  ASSERT_EQ(r.rc, 0) << r.err;
  const EpisodeTable t = ReadEpisodeTable(dir + "/rounds/000/episodes.csv");
  ASSERT_GE(t.index.size(), 1u);
  // the searched keys, then the fixed one
  ASSERT_EQ(t.drawn_keys,
            (std::vector<std::string>{"gust.amplitude", "payload.mass", "gust.time"}));
  for (const std::string& v : t.drawn[2]) EXPECT_EQ(v, "0.5");
  for (std::size_t i = 0; i < t.seed.size(); ++i) EXPECT_EQ(t.seed[i], t.seed[0]);
  const nlohmann::json m = nlohmann::json::parse(Slurp(dir + "/rounds/000/manifest.json"));
  EXPECT_EQ(m["batch"]["design"]["keys"][0], "gust.amplitude");
  // the same search on one worker: the same history, byte for byte
  const std::string one = Fresh("design_rows_j1");
  const Result r1 = Cli({"falsify", kConfig, "--search", "gust.amplitude=0:4", "--search",
                         "payload.mass=0.05:0.3", "--fix", "gust.time=0.5", "--budget", "4",
                         "--starts", "1", "--jobs", "1", "--out", one});
  ASSERT_EQ(r1.rc, 0) << r1.err;
  // (SameFileBytes: two missing files are not the same history)
  EXPECT_TRUE(test::SameFileBytes(one + "/history.csv", dir + "/history.csv"));
}

TEST(SensitivityCli, SameBytesWhateverTheWorkersAndShards) {
  const std::vector<std::string> base = {"sensitivity", kConfig,
                                         "--factor",    "payload.mass=uniform(0.05,0.35)",
                                         "--factor",    "wind.speed=uniform(0,4)",
                                         "--samples",   "8",
                                         "--metrics",   "base_rmse,ee_rmse",
                                         "--bootstrap", "200"};
  const std::string one = Fresh("sens_j1");
  const std::string two = Fresh("sens_j2");
  std::vector<std::string> a = base;
  a.insert(a.end(), {"--jobs", "1", "--out", one});
  const Result r1 = Cli(a);
  ASSERT_EQ(r1.rc, 0) << r1.err;
  std::vector<std::string> b = base;
  b.insert(b.end(), {"--jobs", "2", "--out", two});
  const Result r2 = Cli(b);
  ASSERT_EQ(r2.rc, 0) << r2.err;
  const std::string csv = Slurp(one + "/sensitivity.csv");
  EXPECT_EQ(csv, Slurp(two + "/sensitivity.csv"));
  EXPECT_TRUE(test::SameFileBytes(one + "/design/episodes.csv", two + "/design/episodes.csv"));
  // 8 samples x (2 factors + noise + 2) episodes; one row per metric and factor
  EXPECT_EQ(ReadEpisodeTable(one + "/design/episodes.csv").index.size(), 40u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 2 * 3) << csv;
  EXPECT_NE(r1.out.find("noise"), std::string::npos) << r1.out;
  if (GnuplotAvailable()) {
    EXPECT_GT(Slurp(one + "/sensitivity_base_rmse.png").size(), 1000u);
  }

  // two shards merged and resumed give the same indices
  const std::string s1 = Fresh("sens_s1");
  const std::string s2 = Fresh("sens_s2");
  const std::string all = Fresh("sens_all");
  for (const auto& [shard, dir] : {std::pair<std::string, std::string>{"1/2", s1}, {"2/2", s2}}) {
    std::vector<std::string> c = base;
    c.insert(c.end(), {"--shard", shard, "--jobs", "2", "--out", dir});
    const Result r = Cli(c);
    ASSERT_EQ(r.rc, 0) << r.err;
  }
  const Result merged =
      Cli({"merge", s1 + "/design", s2 + "/design", "--out", all + "/design"}, {});
  ASSERT_EQ(merged.rc, 0) << merged.err;
  std::vector<std::string> c = base;
  c.insert(c.end(), {"--resume", "--out", all});
  const Result rr = Cli(c);
  ASSERT_EQ(rr.rc, 0) << rr.err;
  EXPECT_EQ(Slurp(all + "/sensitivity.csv"), csv);
}

TEST(EnvelopeCli, MapsAndWritesItsFiles) {
  const std::string dir = Fresh("envelope");
  const std::vector<std::string> args = {"envelope",
                                         kConfig,
                                         "--x",
                                         "payload.mass=0.05:0.4",
                                         "--y",
                                         "gust.amplitude=0:8",
                                         "--fix",
                                         "gust.time=0.5",
                                         "--fail-if",
                                         "base_max_error>0.05",
                                         "--grid",
                                         "2",
                                         "--levels",
                                         "1",
                                         "--episodes",
                                         "2",
                                         "--extra-episodes",
                                         "0",
                                         "--out",
                                         dir};
  std::vector<std::string> first = args;
  first.insert(first.end(), {"--jobs", "2"});
  const Result r = Cli(first);
  ASSERT_EQ(r.rc, 0) << r.err;
  const std::string csv = Slurp(dir + "/envelope.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "x0,x1,y0,y1,level,leaf,round,trials,failures,p,p_lo,p_hi");
  EXPECT_TRUE(fs::exists(dir + "/rounds/00/episodes.csv"));
  EXPECT_TRUE(fs::exists(dir + "/contour.csv"));
  EXPECT_NE(r.out.find("failure envelope"), std::string::npos) << r.out;
  // the same command again, on one worker, resumes every round and writes the same map
  std::vector<std::string> again = args;
  again.insert(again.end(), {"--jobs", "1", "--resume"});
  const Result r2 = Cli(again);
  ASSERT_EQ(r2.rc, 0) << r2.err;
  EXPECT_EQ(Slurp(dir + "/envelope.csv"), csv);
}

// A model whose answer is known: the metric "duration" is the flown duration, i.e.
// episode.duration rounded to the 1 ms physics step, whatever the controller does. Flights
// of 0.3 to 0.5 s (settle 0.1 s) keep these tests short.
std::vector<std::string> KnownModel() { return {"--set", "episode.settle_time=0.1", "--quiet"}; }

// the rows of a CSV file (header first), each split into its cells
std::vector<std::vector<std::string>> CsvRows(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  for (const std::string& line : CompleteLines(Slurp(path))) rows.push_back(CsvSplit(line));
  return rows;
}

// Wilson's score interval of k in n at 95 %, from its definition (Wilson 1927)
std::pair<double, double> Wilson95(double k, double n) {
  const double z = 1.959963984540054;  // Phi^-1(0.975)
  const double centre = (k + z * z / 2.0) / (n + z * z);
  const double half = z / (n + z * z) * std::sqrt(k * (n - k) / n + z * z / 4.0);
  return {centre - half, centre + half};
}

// The failure probability through the command, where it is known. (1) A boundary: failure
// is duration > 0.4 s with the duration the x factor, so every cell whose centre lies
// above 0.4 s fails every episode and every other cell none. (2) A probability: the
// duration drawn per episode, uniform(0.3, 0.5), failure duration > 0.44 s: p = 0.3 in
// every cell (x and y play no part). Each cell's 40 episodes are the same 40 draws
// (common random numbers), so the map is the same in every cell; the 40 draws are
// independent, so their failures are Binomial(40, 0.3): mean 12, sd 2.9, and the test
// accepts 12 +- 4 sd, and asks the Wilson interval the command writes to be Wilson's
// (recomputed here) and to hold 0.3.
TEST(EnvelopeCli, FailureProbabilityOfAKnownModel) {
  const std::string edge = Fresh("envelope_edge");
  const Result a = Cli({"envelope",
                        kConfig,
                        "--x",
                        "episode.duration=0.3:0.5",
                        "--y",
                        "payload.mass=0.05:0.35",
                        "--fail-if",
                        "duration>0.4",
                        "--grid",
                        "4",
                        "--levels",
                        "0",
                        "--episodes",
                        "2",
                        "--extra-episodes",
                        "0",
                        "--jobs",
                        "2",
                        "--out",
                        edge},
                       KnownModel());
  ASSERT_EQ(a.rc, 0) << a.err;
  const auto cells = CsvRows(edge + "/envelope.csv");
  ASSERT_EQ(cells.size(), 1u + 16u);
  for (std::size_t r = 1; r < cells.size(); ++r) {
    const double x = 0.5 * (std::stod(cells[r][0]) + std::stod(cells[r][1]));
    EXPECT_EQ(cells[r][7], "2");
    EXPECT_EQ(cells[r][8], x > 0.4 ? "2" : "0") << "cell at duration " << x;
  }

  const std::string dir = Fresh("envelope_p");
  const Result b = Cli({"envelope",
                        kConfig,
                        "--x",
                        "payload.mass=0.05:0.35",
                        "--y",
                        "wind.speed=0:1",
                        "--randomize",
                        "episode.duration=uniform(0.3,0.5)",
                        "--fail-if",
                        "duration>0.44",
                        "--grid",
                        "2",
                        "--levels",
                        "0",
                        "--episodes",
                        "40",
                        "--extra-episodes",
                        "0",
                        "--max-cell-episodes",
                        "40",
                        "--jobs",
                        "2",
                        "--out",
                        dir},
                       KnownModel());
  ASSERT_EQ(b.rc, 0) << b.err;
  // the flights: duration is the drawn episode.duration to the step; count the failures
  const EpisodeTable t = ReadEpisodeTable(dir + "/rounds/00/episodes.csv");
  ASSERT_EQ(t.index.size(), 4u * 40u);
  const auto key = std::find(t.drawn_keys.begin(), t.drawn_keys.end(), "episode.duration");
  ASSERT_NE(key, t.drawn_keys.end());
  const std::vector<std::string>& drawn = t.drawn[key - t.drawn_keys.begin()];
  const std::vector<double> duration = t.OkValues("duration");
  std::map<std::uint64_t, bool> failed;  // by seed: the same draws in every cell
  for (std::size_t i = 0; i < t.index.size(); ++i) {
    ASSERT_EQ(t.status[i], "ok") << t.reason[i];
    const double d = std::stod(drawn[i]);
    EXPECT_NEAR(duration[i], d, 0.5e-3 + 1e-12) << "episode " << t.index[i];
    failed[t.seed[i]] = d > 0.44;
  }
  ASSERT_EQ(failed.size(), 40u);
  int k = 0;
  for (const auto& [seed, f] : failed) k += f ? 1 : 0;
  EXPECT_NEAR(k, 12.0, 4.0 * std::sqrt(40.0 * 0.3 * 0.7)) << k << " of 40 draws above 0.44 s";
  const auto [lo, hi] = Wilson95(k, 40);
  const auto rows = CsvRows(dir + "/envelope.csv");
  ASSERT_EQ(rows.size(), 1u + 4u);
  for (std::size_t r = 1; r < rows.size(); ++r) {
    EXPECT_EQ(rows[r][7], "40");
    EXPECT_EQ(std::stoi(rows[r][8]), k);
    EXPECT_NEAR(std::stod(rows[r][9]), k / 40.0, 1e-15);
    EXPECT_NEAR(std::stod(rows[r][10]), lo, 1e-12);
    EXPECT_NEAR(std::stod(rows[r][11]), hi, 1e-12);
    EXPECT_LE(std::stod(rows[r][10]), 0.3);
    EXPECT_GE(std::stod(rows[r][11]), 0.3);
  }
}

// Sensitivity through the command on the same known model: the metric is a function of
// episode.duration alone, so S = ST = 1 for it, and for payload.mass and the noise the
// differences f(AB^j) - f(A) are all zero: their indices and intervals are exactly 0.
// The mean and variance are those of uniform(0.3, 0.5): 0.4 s and 0.2^2 / 12 (within 0.01 s
// and 20 %: the sample of 64 quasi-random values). The points S and ST of the duration are
// ratios of two estimates of V from 32 samples: within 0.15 of 1 (measured 1.07 and 1.08),
// and their intervals hold 1.
TEST(SensitivityCli, IndicesOfAKnownModel) {
  const std::string dir = Fresh("sens_known");
  const Result r = Cli({"sensitivity", kConfig, "--factor", "payload.mass=uniform(0.05,0.35)",
                        "--factor", "episode.duration=uniform(0.3,0.5)", "--samples", "32",
                        "--metrics", "duration", "--bootstrap", "500", "--jobs", "2", "--out", dir},
                       KnownModel());
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto rows = CsvRows(dir + "/sensitivity.csv");
  ASSERT_EQ(rows.size(), 1u + 3u);
  ASSERT_EQ(rows[0][1], "factor");
  std::map<std::string, std::vector<double>> index;  // first, lo, hi, total, lo, hi
  for (std::size_t k = 1; k < rows.size(); ++k) {
    ASSERT_EQ(rows[k][0], "duration");
    ASSERT_EQ(rows[k][10], "32") << "every sample used";
    for (std::size_t c = 3; c <= 8; ++c) index[rows[k][1]].push_back(std::stod(rows[k][c]));
    EXPECT_NEAR(std::stod(rows[k][11]), 0.4, 0.01) << "mean";
    EXPECT_NEAR(std::stod(rows[k][12]), 0.04 / 12.0, 0.2 * 0.04 / 12.0) << "variance";
  }
  for (const char* none : {"payload.mass", "noise"}) {
    ASSERT_EQ(index[none].size(), 6u) << none;
    for (const double v : index[none]) EXPECT_EQ(v, 0.0) << none;
  }
  const std::vector<double>& d = index["episode.duration"];
  ASSERT_EQ(d.size(), 6u);
  EXPECT_NEAR(d[0], 1.0, 0.15);
  EXPECT_LE(d[1], 1.0);
  EXPECT_GE(d[2], 1.0);
  EXPECT_NEAR(d[3], 1.0, 0.15);
  EXPECT_LE(d[4], 1.0);
  EXPECT_GE(d[5], 1.0);
}

TEST(FalsifyCli, WorstCaseReplaysToTheSameMetricWithRun) {
  const std::string dir = Fresh("falsify");
  const Result r =
      Cli({"falsify", kConfig, "--search", "gust.amplitude=0:6", "--search", "gust.direction=0:360",
           "--search", "gust.time=0.2:1", "--objective", "max:base_max_error", "--budget", "10",
           "--starts", "2", "--jobs", "2", "--out", dir});
  ASSERT_EQ(r.rc, 0) << r.err;
  const nlohmann::json w = nlohmann::json::parse(Slurp(dir + "/worst_case.json"));
  ASSERT_EQ(w["status"], "ok") << w.dump();
  const std::string script = Slurp(dir + "/worst_case.events");
  EXPECT_NE(script.find("wind.gust amplitude="), std::string::npos) << script;
  // replay: the printed command's arguments (the short scenario's --set, the seed, the script)
  const std::string run_dir = Fresh("falsify_replay");
  const Result replay =
      Cli({"run", kConfig, "--set", "episode.duration=1.5", "--set", "episode.settle_time=0.5",
           "--seed", std::to_string(w["seed"].get<std::uint64_t>()), "--script",
           dir + "/worst_case.events", "--out", run_dir},
          {});
  ASSERT_EQ(replay.rc, 0) << replay.err;
  const nlohmann::json s = nlohmann::json::parse(Slurp(run_dir + "/summary.json"));
  EXPECT_EQ(s["metrics"]["base_max_error"].get<double>(), w["value"].get<double>());
  EXPECT_NE(w["replay"].get<std::string>().find("--script"), std::string::npos);
  const std::string history = Slurp(dir + "/history.csv");
  EXPECT_GT(std::count(history.begin(), history.end(), '\n'), 1) << history;
}

TEST(AnalysisCli, BadInputIsExitTwoNamingTheKey) {
  const std::string dir = Fresh("bad");
  const auto expect = [&](const std::vector<std::string>& args, const std::string& text) {
    const Result r = Cli(args);
    EXPECT_EQ(r.rc, 2) << r.out << r.err;
    EXPECT_NE(r.err.find(text), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir)) << "nothing is written for bad input";
  };
  const std::string cfg = kConfig;
  const auto sensitivity = [&](const std::string& factor, const std::string& samples,
                               const std::string& text) {
    expect({"sensitivity", cfg, "--factor", factor, "--samples", samples, "--out", dir}, text);
  };
  sensitivity("payload.mas=uniform(0,1)", "4", "payload.mas");
  sensitivity("payload.mass=uniform(0,90)", "4", "payload.mass");
  sensitivity("payload.mass=choice(0,1)", "4", "numeric distribution");
  sensitivity("payload.mass=uniform(0,0.3)", "1", "--samples");
  expect({"envelope", cfg, "--x", "payload.mass=0.3:0.1", "--y", "wind.speed=0:5", "--out", dir},
         "lower bound");
  expect({"envelope", cfg, "--x", "payload.mass=0:0.3", "--y", "wind.speed=0:5", "--grid", "1",
          "--out", dir},
         "--grid");
  expect({"falsify", cfg, "--search", "gust.amplitude=0:99", "--out", dir}, "gust.amplitude");
  expect({"falsify", cfg, "--search", "gust.time=0:50", "--out", dir}, "gust.time");
  expect({"falsify", cfg, "--search", "gust.amplitude=0:5", "--budget", "0", "--out", dir},
         "--budget");
  expect(
      {"falsify", cfg, "--search", "gust.amplitude=0:5", "--objective", "max:speed", "--out", dir},
      "speed");
  expect({"falsify", cfg, "--search", "gust.amplitude=0:5", "--fix", "gust.rise=0", "--out", dir},
         "gust.rise");
}

}  // namespace
}  // namespace deltabench::bench
