// Scheduler array shards: `batch --shard K/N` runs index % N == K-1, `merge` gives the
// bytes of a single run and refuses missing, duplicated, foreign or incomplete shards.
// Episodes are 1 s long to keep the suite fast.

#include "bench/montecarlo/shard.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <utility>
#include <vector>

#include "bench/montecarlo/batch.h"
#include "bench/cli/cli.h"
#include "bench/io/csv.h"
#include "bench/io/errors.h"
#include "bench/montecarlo/episode_table.h"
#include "tests/test_support.h"

namespace deltabench::bench {
namespace {

using test::Cli;

namespace fs = std::filesystem;

using test::Slurp;

std::string FreshDir(const std::string& name) { return test::FreshDir("shard_test", name); }

// batch of 10 one-second episodes with a drawn payload mass; `extra` appended
std::vector<std::string> Batch(const std::string& out, std::vector<std::string> extra = {},
                               const std::string& seed = "11") {
  std::vector<std::string> a = {"batch", "configs/hover_arm_payload.ini", "--episodes", "10",
                                "--seed", seed, "--set", "episode.duration=1", "--set",
                                "episode.settle_time=0.5", "--randomize",
                                "payload.mass=uniform(0.1, 0.3)", "--quiet", "--out", out};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

const std::string& SingleDir() {
  static const std::string dir = [] {
    const std::string d = FreshDir("single");
    EXPECT_EQ(Cli(Batch(d, {"--jobs", "2"})).code, 0);
    return d;
  }();
  return dir;
}

// shards 1..3 of 3 of the same batch (run once)
const std::string& ShardRoot() {
  static const std::string dir = [] {
    const std::string d = FreshDir("shards");
    for (int k = 1; k <= 3; ++k) {
      EXPECT_EQ(Cli(Batch(d + "/s" + std::to_string(k), {"--jobs", "1", "--shard", std::to_string(k) + "/3"})).code, 0);
    }
    return d;
  }();
  return dir;
}

std::string S(int k) { return ShardRoot() + "/s" + std::to_string(k); }

std::vector<std::int64_t> Indices(const std::string& csv) {
  return ReadEpisodeTable(csv).index;
}

TEST(Shard, ParsesKOverN) {
  EXPECT_EQ(ParseShard("2/8").index, 1);
  EXPECT_EQ(ParseShard("2/8").count, 8);
  EXPECT_EQ(ParseShard("1/1").count, 1);
  for (const char* bad : {"0/3", "4/3", "3", "a/b", "1/0", "-1/3", "1/3x", ""}) {
    EXPECT_THROW(ParseShard(bad), InputError) << bad;
  }
}

TEST(Shard, RunsOnlyItsEpisodesAndRecordsTheBatch) {
  EXPECT_EQ(Indices(S(1) + "/episodes.csv"), (std::vector<std::int64_t>{0, 3, 6, 9}));
  EXPECT_EQ(Indices(S(2) + "/episodes.csv"), (std::vector<std::int64_t>{1, 4, 7}));
  EXPECT_EQ(Indices(S(3) + "/episodes.csv"), (std::vector<std::int64_t>{2, 5, 8}));
  EXPECT_FALSE(fs::exists(S(1) + "/summary.json"));  // merge writes it
  const auto single = nlohmann::json::parse(Slurp(SingleDir() + "/manifest.json"));
  const auto shard = nlohmann::json::parse(Slurp(S(2) + "/manifest.json"));
  EXPECT_EQ(shard["batch"]["hash"], single["batch"]["hash"]);  // the batch identity
  EXPECT_EQ(shard["batch"]["shard"]["index"], 2);
  EXPECT_EQ(shard["batch"]["shard"]["count"], 3);
  EXPECT_EQ(shard["batch"]["shard"]["episodes"], 3);
  EXPECT_EQ(shard["batch"]["complete"], true);
  // every row of a shard is byte-identical to the single run's row of that index
  const std::string all = Slurp(SingleDir() + "/episodes.csv");
  std::istringstream rows(Slurp(S(3) + "/episodes.csv"));
  std::string line;
  while (std::getline(rows, line)) EXPECT_NE(all.find(line + "\n"), std::string::npos) << line;
}

TEST(Merge, ThreeShardsGiveTheBytesOfASingleRun) {
  const std::string out = FreshDir("merged");
  std::string err;
  ASSERT_EQ(Cli({"merge", S(2), S(3), S(1), "--out", out}, &err), 0) << err;
  for (const char* f : {"episodes.csv", "summary.json", "summary.md"}) {
    EXPECT_TRUE(test::SameFileBytes(out + "/" + f, SingleDir() + "/" + f)) << f;
  }
  const auto single = nlohmann::json::parse(Slurp(SingleDir() + "/manifest.json"));
  const auto merged = nlohmann::json::parse(Slurp(out + "/manifest.json"));
  EXPECT_EQ(merged["batch"]["hash"], single["batch"]["hash"]);
  EXPECT_EQ(merged["config"], single["config"]);
  EXPECT_FALSE(merged["batch"].contains("shard"));
  EXPECT_FALSE(merged["batch"].contains("jobs"));  // the bytes do not depend on the workers
  EXPECT_EQ(merged["batch"]["merged_from"].size(), 3u);
  EXPECT_EQ(merged["batch"]["merged_from"][0], S(1));
}

TEST(Merge, NamesTheMissingShards) {
  const std::string out = FreshDir("missing");
  std::string err;
  EXPECT_EQ(Cli({"merge", S(1), S(3), "--out", out}, &err), 2);
  EXPECT_NE(err.find("missing shard 2/3"), std::string::npos) << err;
  EXPECT_EQ(Cli({"merge", S(2), "--out", out}, &err), 2);
  EXPECT_NE(err.find("missing shards 1/3, 3/3"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out));  // nothing written
}

TEST(Merge, RefusesADuplicatedShard) {
  const std::string out = FreshDir("duplicated");
  const std::string copy = FreshDir("copy_of_s2");
  fs::copy(S(2), copy, fs::copy_options::recursive);
  std::string err;
  EXPECT_EQ(Cli({"merge", S(1), S(2), copy, S(3), "--out", out}, &err), 2);
  EXPECT_NE(err.find("shard 2/3 is given twice: " + S(2) + " and " + copy), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(Merge, RefusesAForeignShard) {
  const std::string foreign = FreshDir("foreign");
  ASSERT_EQ(Cli(Batch(foreign, {"--jobs", "1", "--shard", "2/3"}, "12")).code, 0);  // another seed
  const std::string out = FreshDir("with_foreign");
  std::string err;
  EXPECT_EQ(Cli({"merge", S(1), foreign, S(3), "--out", out}, &err), 2);
  EXPECT_NE(err.find(foreign + " is a shard of another batch"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out));
  // a whole batch is not a shard
  EXPECT_EQ(Cli({"merge", S(1), SingleDir(), S(3), "--out", out}, &err), 2);
  EXPECT_NE(err.find("not a shard"), std::string::npos) << err;
  // another shard count
  const std::string other = FreshDir("other_count");
  ASSERT_EQ(Cli(Batch(other, {"--jobs", "1", "--shard", "2/2"})).code, 0);
  EXPECT_EQ(Cli({"merge", S(1), other, "--out", out}, &err), 2);
  EXPECT_NE(err.find("different shard counts"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(Merge, RefusesAnIncompleteShardAndAnOccupiedOutput) {
  const std::string cut = FreshDir("incomplete");
  fs::copy(S(2), cut, fs::copy_options::recursive);
  std::string manifest = Slurp(cut + "/manifest.json");
  manifest.replace(manifest.find("\"complete\": true"), 16, "\"complete\": false");
  std::ofstream(cut + "/manifest.json") << manifest;
  std::string err;
  const std::string out = FreshDir("incomplete_out");
  EXPECT_EQ(Cli({"merge", S(1), cut, S(3), "--out", out}, &err), 2);
  EXPECT_NE(err.find("incomplete shard 2/3"), std::string::npos) << err;
  EXPECT_EQ(Cli({"merge", S(1), S(2), S(3), "--out", SingleDir()}, &err), 2);
  EXPECT_NE(err.find("already holds a batch"), std::string::npos) << err;
  EXPECT_EQ(Cli({"merge", "--out", out}, &err), 2);
}

// A completed shard's manifest records the hash of its rows; merge refuses a shard whose
// episodes.csv was edited since (a metric, a status, a row dropped), naming the shard's file,
// and nothing is written. A shard without the record (an older deltabench's) is refused too.
TEST(Merge, RefusesAShardWhoseRowsWereEdited) {
  const auto shard = nlohmann::json::parse(Slurp(S(2) + "/manifest.json"));
  ASSERT_TRUE(shard["batch"]["shard"].contains("rows")) << shard.dump(2);
  EXPECT_EQ(shard["batch"]["shard"]["rows"], EpisodeRowsHash(Slurp(S(2) + "/episodes.csv")));
  EXPECT_EQ(shard["batch"]["shard"]["rows"].get<std::string>().rfind("fnv1a64:", 0), 0u);

  const std::string csv = Slurp(S(2) + "/episodes.csv");
  const std::size_t row = csv.find('\n') + 1;  // the first row
  const std::size_t eol = csv.find('\n', row);
  const std::string first = csv.substr(row, eol - row);
  ASSERT_NE(first.find(",ok,"), std::string::npos) << first;
  std::string metric = csv;
  const std::size_t digit = metric.find_last_of("0123456789", metric.find(",ok,", row));
  metric[digit] = metric[digit] == '1' ? '2' : '1';  // the last digit of the last metric
  std::string status = csv;
  status.replace(status.find(",ok,", row), 4, ",flipped,");
  std::string dropped = csv;
  dropped.erase(row, eol - row + 1);
  for (const auto& [what, text] : std::vector<std::pair<std::string, std::string>>{
           {"metric", metric}, {"status", status}, {"dropped", dropped}}) {
    const std::string edited = FreshDir("edited_" + what);
    fs::remove_all(edited);
    fs::copy(S(2), edited, fs::copy_options::recursive);
    std::ofstream(edited + "/episodes.csv", std::ios::binary | std::ios::trunc) << text;
    const std::string out = FreshDir("edited_out_" + what);
    fs::remove_all(out);
    std::string err;
    EXPECT_EQ(Cli({"merge", S(1), edited, S(3), "--out", out}, &err), 2) << what;
    EXPECT_NE(err.find("merge: " + edited + "/episodes.csv is not the file shard 2/3 wrote"),
              std::string::npos)
        << what << ": " << err;
    EXPECT_FALSE(fs::exists(out)) << what << ": written";
  }
  const std::string old = FreshDir("no_rows_hash");
  fs::remove_all(old);
  fs::copy(S(2), old, fs::copy_options::recursive);
  nlohmann::ordered_json m = nlohmann::ordered_json::parse(Slurp(old + "/manifest.json"));
  m["batch"]["shard"].erase("rows");
  std::ofstream(old + "/manifest.json", std::ios::trunc) << m.dump(2) << "\n";
  std::string err;
  EXPECT_EQ(Cli({"merge", S(1), old, S(3), "--out", FreshDir("no_rows_hash_out")}, &err), 2);
  EXPECT_NE(err.find("records no hash of its rows"), std::string::npos) << err;
}

// What merge reads of a shard and trusts, each refused as bad input (exit 2) before anything
// is written: a manifest without the fields the summary names, an episode count far past
// the rows given (no table of that size is made), a header other than the manifest's
// columns, a status no batch writes, a metric cell that is not a number (the fuzz targets'
// findings, tests/fuzz/corpus/merge and episodes).
TEST(Merge, RefusesWhatItCannotUseBeforeWriting) {
  const auto broken = [](const std::string& name, const std::function<void(nlohmann::json&)>& edit,
                         const std::string& csv_from = "", const std::string& csv_to = "") {
    const std::string dir = FreshDir(name);
    fs::copy(S(1), dir, fs::copy_options::recursive);
    nlohmann::json m = nlohmann::json::parse(Slurp(dir + "/manifest.json"));
    edit(m);
    if (!csv_from.empty()) {
      std::string csv = Slurp(dir + "/episodes.csv");
      const std::size_t at = csv.find(csv_from, csv.find('\n'));
      EXPECT_NE(at, std::string::npos);
      csv.replace(at, csv_from.size(), csv_to);
      std::ofstream(dir + "/episodes.csv") << csv;
      // the rows' hash made to match, as a forged shard's would: the checks behind it are
      // what is tested here (the hash itself: RefusesAShardWhoseRowsWereEdited)
      m["batch"]["shard"]["rows"] = EpisodeRowsHash(csv);
    }
    std::ofstream(dir + "/manifest.json") << m.dump(2) << "\n";
    return dir;
  };
  const auto refused = [](const std::string& dir, const std::string& text) {
    const std::string out = FreshDir("refused_out");
    std::string err;
    EXPECT_EQ(Cli({"merge", dir, S(2), S(3), "--out", out}, &err), 2) << err;
    EXPECT_NE(err.find(text), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(out + "/episodes.csv")) << "nothing is written for bad input";
  };
  refused(broken("no_cell", [](nlohmann::json& m) { m["batch"].erase("cell"); }),
          "is not a batch manifest");
  refused(broken("no_controller", [](nlohmann::json& m) { m.erase("controller"); }),
          "is not a batch manifest");
  refused(broken("episodes_huge", [](nlohmann::json& m) { m["batch"]["episodes"] = 1000000000; }),
          "missing from the shards");
  refused(broken("episodes_negative", [](nlohmann::json& m) { m["batch"]["episodes"] = -3; }),
          "batch.episodes -3");
  refused(broken("columns", [](nlohmann::json& m) { m["batch"]["columns"][2] = "payload.mas"; }),
          "the header is not the manifest's batch.columns");
  refused(broken(
              "status", [](nlohmann::json&) {}, ",ok,", ",0k,"),
          "has no batch's status ('0k')");
  // a metric cell: the row's first metric after the drawn payload mass
  const std::string row =
      Slurp(S(1) + "/episodes.csv").substr(Slurp(S(1) + "/episodes.csv").find('\n') + 1);
  const std::vector<std::string> cells = CsvSplit(row.substr(0, row.find('\n')));
  ASSERT_GT(cells.size(), 4u);
  const std::string junk = broken(
      "metric_junk", [](nlohmann::json&) {}, "," + cells[3] + ",", ",1.5abc,");
  refused(junk, "is not a number");
  // and the reader says so itself, as its std::runtime_error (std::stod read "1.5abc" as 1.5
  // and threw std::invalid_argument for "abc")
  try {
    (void)ReadEpisodeTable(junk + "/episodes.csv");
    ADD_FAILURE() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'1.5abc' is not a number"), std::string::npos)
        << e.what();
  }
}

TEST(Shard, ResumeFinishesAShardAndRefusesAnotherShardsDirectory) {
  const std::string dir = FreshDir("resume");
  fs::copy(S(1), dir, fs::copy_options::recursive);
  // drop the last row (as a kill would) and resume
  std::string csv = Slurp(dir + "/episodes.csv");
  csv.erase(csv.rfind('\n', csv.size() - 2) + 1);
  std::ofstream(dir + "/episodes.csv") << csv;
  ASSERT_EQ(Cli(Batch(dir, {"--jobs", "1", "--shard", "1/3", "--resume"})).code, 0);
  EXPECT_TRUE(test::SameFileBytes(dir + "/episodes.csv", S(1) + "/episodes.csv"));
  std::string err;
  EXPECT_EQ(Cli(Batch(dir, {"--jobs", "1", "--shard", "2/3", "--resume"}), &err), 2);
  EXPECT_NE(err.find("holds shard 1/3"), std::string::npos) << err;
  EXPECT_EQ(Cli(Batch(dir, {"--jobs", "1", "--resume"}), &err), 2);
  EXPECT_EQ(Cli(Batch(FreshDir("bad_spec"), {"--shard", "4/3"}), &err), 2);
  EXPECT_NE(err.find("--shard '4/3'"), std::string::npos) << err;
}

}  // namespace
}  // namespace deltabench::bench
