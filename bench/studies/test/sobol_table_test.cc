#include "bench/studies/sobol_table.h"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>
#include <string>

namespace deltabench::bench {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(SobolTest, TableIsPaddedMarkdown) {
  SobolAnalysis s;
  s.level = 0.95;
  s.factors = {{0.31391, 0.3, 0.32, 0.5576, 0.55, 0.57}, {-0.0002, -0.01, 0.011, kNaN, kNaN, kNaN}};
  const std::string table = SobolTable(s, {"wind", "payload mass"});
  EXPECT_EQ(table,
            "| factor       | S_i [95 % CI]         | S_Ti [95 % CI]       |\n"
            "|--------------|-----------------------|----------------------|\n"
            "| wind         | 0.314 [0.300, 0.320]  | 0.558 [0.550, 0.570] |\n"
            "| payload mass | 0.000 [-0.010, 0.011] | nan [nan, nan]       |\n");
  EXPECT_THROW(SobolTable(s, {"wind"}), std::invalid_argument);
}

}  // namespace
}  // namespace deltabench::bench
