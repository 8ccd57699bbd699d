// Tests of the CSV writer of recorded signals.
#include "lpv/sim/csv_writer.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "lpv/core/error.h"

namespace lpv {
namespace {

TEST(CsvWriterTest, WritesHeaderAndRowsWithSignificantDigits) {
  CsvTable table;
  table.header = {"time", "value"};
  table.rows.resize(2, 2);
  table.rows << 0.0, 1.0 / 3.0, 0.002, -12345.678901234567;
  std::ostringstream out;
  out.precision(3);
  WriteCsv(out, table, 12);
  EXPECT_EQ(out.str(), "time,value\n0,0.333333333333\n0.002,-12345.6789012\n");
  EXPECT_EQ(out.precision(), 3);  // the stream's settings are restored
  std::ostringstream full;
  WriteCsv(full, table, 17);
  EXPECT_NE(full.str().find("0.33333333333333331"), std::string::npos) << full.str();
}

TEST(CsvWriterTest, RejectsBadTables) {
  CsvTable table;
  table.header = {"a"};
  table.rows.resize(1, 2);
  table.rows.setZero();
  std::ostringstream out;
  EXPECT_THROW(WriteCsv(out, table), InputError);  // header/column mismatch
  table.header = {"a", "b,c"};
  EXPECT_THROW(WriteCsv(out, table), InputError);  // comma in a name
  table.header = {"a", "b"};
  EXPECT_THROW(WriteCsv(out, table, 0), InputError);
  EXPECT_THROW(WriteCsvFile("/nonexistent-dir/x.csv", table), InputError);
}

TEST(CsvWriterTest, GenericTraceLayoutAndFile) {
  SimulationTrace trace;
  trace.Resize(2, 2, 1, 1, 1, 5);
  trace.time << 0.0, 0.1;
  trace.state << 1.0, 2.0, 3.0, 4.0;
  trace.reference.setConstant(0.5);
  trace.tracking_error.setConstant(-0.5);
  trace.control.setConstant(0.25);
  trace.control_unsaturated.setConstant(0.75);
  trace.schedule_raw.setConstant(0.1);
  trace.schedule_filtered.setConstant(0.2);
  trace.gains.setConstant(7.0);
  const CsvTable table = TraceTable(trace, {"pos", "vel"}, {"u"});
  ASSERT_EQ(table.header.size(), 14u);  // 1 + 1 + 2 + 1 + 2 + 1 + 1 + 5
  EXPECT_EQ(table.header[0], "time");
  EXPECT_EQ(table.header[2], "pos");
  EXPECT_EQ(table.header[5], "u");
  EXPECT_EQ(table.header[6], "u_unsaturated");
  EXPECT_EQ(table.rows(1, 3), 4.0);
  EXPECT_EQ(table.rows(1, 6), 0.75);
  EXPECT_THROW(TraceTable(trace, {"pos"}, {"u"}), InputError);

  const std::string path = ::testing::TempDir() + "lpv_csv_writer_test.csv";
  WriteCsvFile(path, table);
  std::ifstream in(path);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("time,reference0,pos,vel,error0,u,u_unsaturated,rho_raw0", 0), 0u)
      << header;
  std::remove(path.c_str());
}

}  // namespace
}  // namespace lpv
