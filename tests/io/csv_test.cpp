#include "midhmi/io/csv.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "midhmi/core/error.hpp"
#include "thrown_message.hpp"

namespace midhmi::io {
namespace {

std::string error_of(const std::string& text) {
  return test::thrown_message([&] { CsvTable::parse(text, "imu.csv"); });
}

TEST(CsvTable, ReadsColumnsByName) {
  const auto t = CsvTable::parse("# a comment\nt, ax ,gy\n0.0,1.5,-2e-3\n\n0.01,+2,3\n", "x.csv");
  EXPECT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.cols(), 3u);
  EXPECT_EQ(t.column("ax"), (std::vector<double>{1.5, 2.0}));
  EXPECT_DOUBLE_EQ(t.value(0, t.column_index("gy")), -2e-3);
  EXPECT_EQ(t.line_of(1), 5u);
  EXPECT_TRUE(t.has_column("t"));
  EXPECT_FALSE(t.has_column("qw"));
}

TEST(CsvTable, ErrorsNameLineAndColumn) {
  EXPECT_EQ(error_of("t,ax\n0,1\n1,abc\n"), "imu.csv:3: column 'ax': 'abc' is not a number");
  EXPECT_EQ(error_of("t,ax\n0,nan\n"), "imu.csv:2: column 'ax': 'nan' is not finite");
  EXPECT_EQ(error_of("t,ax\n0,\n"), "imu.csv:2: column 'ax': missing value");
  EXPECT_EQ(error_of("t,ax\n0,1,2\n"), "imu.csv:2: has 3 fields, the header has 2");
  EXPECT_EQ(error_of("t,t\n"), "imu.csv:1: duplicate column 't'");
  EXPECT_EQ(error_of(""), "imu.csv: no header line");
  EXPECT_EQ(error_of("t,ax\n1e999,1\n"), "imu.csv:2: column 't': '1e999' is out of range");
}

TEST(CsvTable, MissingColumnListsWhatIsThere) {
  const auto t = CsvTable::parse("t,ax\n0,1\n", "imu.csv");
  EXPECT_EQ(test::thrown_message([&] { t.column_index("gz"); }), "imu.csv: missing column 'gz' (columns: t, ax)");
}

TEST(CsvTable, NonMonotonicTimeNamesTheLine) {
  const auto t = CsvTable::parse("t,ax\n0,1\n0.1,1\n0.1,1\n", "imu.csv");
  EXPECT_EQ(test::thrown_message([&] { t.require_increasing("t"); }),
            "imu.csv:4: column 't': 0.1 does not increase (previous line 3: 0.1)");
}

TEST(CsvWriter, WritesHeaderAndRowsThatReadBack) {
  std::ostringstream os;
  CsvWriter w(os, {"t", "px"});
  const double r1[] = {0.0025, -1.0 / 3.0};
  w.row(r1);
  const double r2[] = {1e-300, 6.02214076e23};
  w.row(r2);
  EXPECT_EQ(os.str(), "t,px\n0.0025,-0.3333333333333333\n1e-300,6.02214076e+23\n");
  // Every value reads back to the same double, bit for bit.
  const auto t = CsvTable::parse(os.str(), "out");
  EXPECT_EQ(t.value(0, 1), -1.0 / 3.0);
  EXPECT_EQ(t.value(1, 0), 1e-300);
  EXPECT_EQ(t.value(1, 1), 6.02214076e23);
}

}  // namespace
}  // namespace midhmi::io
