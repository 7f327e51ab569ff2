// CSV: quoting both ways, complete lines, and the time-series writer (shortest round-trip
// numbers, checked rows, a file that appears only when committed).

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/io/csv.h"
#include "tests/test_files.h"

namespace deltabench::bench {
namespace {

namespace fs = std::filesystem;

using test::Slurp;

fs::path Dir(const std::string& name) { return test::EmptyDir("csv_test", name); }

TEST(CsvTest, QuotesOnlyWhatNeedsItAndSplitsItBack) {
  EXPECT_EQ(CsvQuote("plain"), "plain");
  EXPECT_EQ(CsvQuote("a,b"), "\"a,b\"");
  EXPECT_EQ(CsvQuote("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(CsvQuote("two\nlines"), "\"two\nlines\"");
  const std::vector<std::string> cells = {"0", "", "a,b", "say \"hi\"", "uniform(0,5)"};
  std::string line;
  for (const std::string& c : cells) line += (line.empty() ? "" : ",") + CsvQuote(c);
  EXPECT_EQ(line, "0,,\"a,b\",\"say \"\"hi\"\"\",\"uniform(0,5)\"");
  EXPECT_EQ(CsvSplit(line), cells);
  EXPECT_EQ(CsvSplit(""), std::vector<std::string>{""});
  EXPECT_THROW((void)CsvSplit("a,\"open"), std::runtime_error);
}

TEST(CsvTest, CompleteLinesDropsALineCutShort) {
  EXPECT_EQ(CompleteLines("a,b\n1,2\n3,"), (std::vector<std::string>{"a,b", "1,2"}));
  EXPECT_EQ(CompleteLines("a,b\n1,2\n"), (std::vector<std::string>{"a,b", "1,2"}));
  EXPECT_TRUE(CompleteLines("no newline").empty());
  EXPECT_TRUE(CompleteLines("").empty());
}

TEST(CsvTest, WriterWritesHeaderAndShortestRoundTripNumbersOnCommit) {
  const fs::path d = Dir("writer");
  const std::string path = (d / "telemetry.csv").string();
  CsvWriter w(path, {"t[s]", "p_WB.x[m]", "event"});
  EXPECT_EQ(w.columns(), 3u);
  w.Add(0.0);
  w.Add(0.1);
  w.AddText("");
  w.EndRow();
  w.Add(1e-3);
  w.Add(-2.5);
  w.AddText("1 payload.attach mass=0.2, belief=update");
  w.EndRow();
  w.Flush();
  EXPECT_FALSE(fs::exists(path)) << "the name appears at Commit";
  w.Commit();
  const std::string text = Slurp(path);
  EXPECT_EQ(text,
            "t[s],p_WB.x[m],event\n"
            "0,0.1,\n"
            "0.001,-2.5,\"1 payload.attach mass=0.2, belief=update\"\n");
  EXPECT_FALSE(fs::exists(path + kTemporarySuffix));
  // the numbers read back to the same doubles
  EXPECT_EQ(std::stod(CsvSplit(CompleteLines(text)[1])[1]), 0.1);
}

TEST(CsvTest, WriterRejectsARowOfTheWrongWidth) {
  const fs::path d = Dir("width");
  CsvWriter w((d / "t.csv").string(), {"a", "b"});
  w.Add(1.0);
  try {
    w.EndRow();
    ADD_FAILURE() << "no error";
  } catch (const std::logic_error& e) {
    EXPECT_EQ(std::string(e.what()), "csv row with 1 cells, expected 2");
  }
}

TEST(CsvTest, WriterDiscardedOrDestroyedLeavesNothing) {
  const fs::path d = Dir("discard");
  const std::string kept = (d / "kept.csv").string();
  {
    CsvWriter w(kept, {"a"});
    w.Add(1.0);
    w.EndRow();
    w.Flush();
    EXPECT_TRUE(fs::exists(kept + kTemporarySuffix));
    w.Discard();
  }
  EXPECT_FALSE(fs::exists(kept));
  EXPECT_FALSE(fs::exists(kept + kTemporarySuffix));
  {
    CsvWriter w(kept, {"a"});
    w.Add(2.0);
    w.EndRow();
  }
  EXPECT_FALSE(fs::exists(kept));
  EXPECT_FALSE(fs::exists(kept + kTemporarySuffix));
}

}  // namespace
}  // namespace deltabench::bench
