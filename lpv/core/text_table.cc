#include "lpv/core/text_table.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace lpv {

TextTable::TextTable(std::vector<std::string> header, std::vector<Align> align)
    : header_(std::move(header)), align_(std::move(align)) {
  if (header_.empty()) throw std::invalid_argument("TextTable: needs at least one column");
  if (align_.empty()) {
    align_.assign(header_.size(), Align::kRight);
    align_[0] = Align::kLeft;
  }
  if (align_.size() != header_.size()) throw std::invalid_argument("TextTable: one alignment per column");
}

void TextTable::AddRow(std::vector<std::string> cells) {
  if (cells.size() != header_.size()) throw std::invalid_argument("TextTable: one cell per column");
  rows_.push_back(std::move(cells));
}

void TextTable::Print(std::ostream& out, const std::string& indent, const std::string& separator) const {
  std::vector<std::size_t> width(header_.size(), 0);
  auto measure = [&](const std::vector<std::string>& row) {
    for (std::size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
  };
  measure(header_);
  for (const auto& row : rows_) measure(row);
  auto line = [&](const std::vector<std::string>& row) {
    std::string text = indent;
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (c > 0) text += separator;
      const std::string pad(width[c] - row[c].size(), ' ');
      text += align_[c] == Align::kLeft ? row[c] + pad : pad + row[c];
    }
    text.erase(text.find_last_not_of(' ') + 1);
    out << text << '\n';
  };
  line(header_);
  for (const auto& row : rows_) line(row);
}

std::string TextTable::Number(double value, int precision) {
  std::ostringstream s;
  s.precision(precision);
  s << value;
  return s.str();
}

}  // namespace lpv
