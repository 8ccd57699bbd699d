// Tests of lpv/core/text_table.h: columns are as wide as their widest cell
// (header or value), at least the separator apart, so that no header runs
// into its neighbour (issue 24 item 9: the campaign summary's "sat
// [s]recovery [s]"); alignment, trailing spaces, and bad sizes.
#include "lpv/core/text_table.h"

#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace lpv {
namespace {

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(TextTableTest, ColumnsFitTheirWidestCellAndNeverTouch) {
  TextTable t({"kind", "sat [s]", "recovery [s]", "n"});
  t.AddRow({"monte_carlo", "0.072", "18", "123456"});
  t.AddRow({"fault", "1234567890", "0.71", "1"});
  std::ostringstream out;
  t.Print(out, "  ");
  const std::vector<std::string> lines = Lines(out.str());
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], "  kind            sat [s]  recovery [s]       n");
  EXPECT_EQ(lines[1], "  monte_carlo       0.072            18  123456");
  EXPECT_EQ(lines[2], "  fault        1234567890          0.71       1");
}

TEST(TextTableTest, HeaderWiderThanEveryValueStillSeparated) {
  // The defect's case: each header exactly as wide as a fixed width left
  // no gap. Here "recovery [s]" is wider than its values and the one before.
  TextTable t({"sat [s]", "recovery [s]", "hold [s]"}, std::vector<TextTable::Align>(3, TextTable::Align::kRight));
  t.AddRow({"0", "18", "0"});
  std::ostringstream out;
  t.Print(out);
  EXPECT_EQ(Lines(out.str())[0], "sat [s]  recovery [s]  hold [s]");
  EXPECT_EQ(Lines(out.str())[1], "      0            18         0");
}

TEST(TextTableTest, LeftColumnsAndSeparatorsAndNoTrailingSpaces) {
  TextTable t({"class", "verdict"}, std::vector<TextTable::Align>(2, TextTable::Align::kLeft));
  t.AddRow({"constant", "ok"});
  t.AddRow({"poly:2", "feasible, margin 0.5"});
  std::ostringstream out;
  t.Print(out, "", " | ");
  EXPECT_EQ(out.str(), "class    | verdict\nconstant | ok\npoly:2   | feasible, margin 0.5\n");
  EXPECT_EQ(t.rows(), 2u);
}

TEST(TextTableTest, NumbersAndBadSizes) {
  EXPECT_EQ(TextTable::Number(0.08354261, 4), "0.08354");
  EXPECT_EQ(TextTable::Number(1e100), "1e+100");
  EXPECT_THROW(TextTable({}), std::invalid_argument);
  EXPECT_THROW(TextTable({"a", "b"}, {TextTable::Align::kLeft}), std::invalid_argument);
  TextTable t({"a", "b"});
  EXPECT_THROW(t.AddRow({"1"}), std::invalid_argument);
}

}  // namespace
}  // namespace lpv
