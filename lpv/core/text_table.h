// A table of text for people: columns as wide as their widest cell (header
// included), separated by at least two spaces, so that no header or value
// runs into its neighbour whatever the numbers (issue 24 item 9).
#ifndef LPV_CORE_TEXT_TABLE_H_
#define LPV_CORE_TEXT_TABLE_H_

#include <ostream>
#include <string>
#include <vector>

namespace lpv {

class TextTable {
 public:
  enum class Align { kLeft, kRight };

  /// `header` names the columns (at least one); `align` gives each column's
  /// alignment (empty: the first left, the others right, as for a label and
  /// numbers). Throws std::invalid_argument when align's size differs from
  /// the header's.
  explicit TextTable(std::vector<std::string> header, std::vector<Align> align = {});

  /// Appends a row with one cell per column (std::invalid_argument
  /// otherwise).
  void AddRow(std::vector<std::string> cells);

  std::size_t rows() const { return rows_.size(); }

  /// Writes the header and the rows, each line starting with `indent` and
  /// cells separated by `separator` (with the padding), each line ending
  /// in '\n'. Trailing spaces of a line are not written.
  void Print(std::ostream& out, const std::string& indent = "", const std::string& separator = "  ") const;

  /// `value` with `precision` significant digits as std::ostream writes it
  /// (6 -> "0.0835426", "1e+100", "inf", "nan").
  static std::string Number(double value, int precision = 6);

 private:
  std::vector<std::string> header_;
  std::vector<Align> align_;
  std::vector<std::vector<std::string>> rows_;
};

}  // namespace lpv

#endif  // LPV_CORE_TEXT_TABLE_H_
