#include "lpv/sim/csv_writer.h"

#include <fstream>

#include "lpv/core/error.h"

namespace lpv {

namespace {

constexpr const char* kSource = "csv";

void AppendColumns(CsvTable* table, const TraceMatrix& block, const std::vector<std::string>& names,
                   Eigen::Index* column) {
  for (Eigen::Index j = 0; j < block.cols(); ++j) {
    table->header.push_back(names[static_cast<std::size_t>(j)]);
    table->rows.col(*column) = block.col(j);
    ++*column;
  }
}

std::vector<std::string> Indexed(const std::string& prefix, Eigen::Index count) {
  std::vector<std::string> names;
  for (Eigen::Index j = 0; j < count; ++j) names.push_back(prefix + std::to_string(j));
  return names;
}

}  // namespace

CsvTable TraceTable(const SimulationTrace& trace, const std::vector<std::string>& state_names,
                    const std::vector<std::string>& input_names) {
  if (static_cast<Eigen::Index>(state_names.size()) != trace.state.cols()) {
    ThrowInputError(kSource, "state_names", "count differs from the trace's states",
                    std::to_string(state_names.size()));
  }
  if (static_cast<Eigen::Index>(input_names.size()) != trace.control.cols()) {
    ThrowInputError(kSource, "input_names", "count differs from the trace's inputs",
                    std::to_string(input_names.size()));
  }
  std::vector<std::string> unsaturated;
  for (const std::string& name : input_names) unsaturated.push_back(name + "_unsaturated");
  CsvTable table;
  const Eigen::Index cols = 1 + trace.reference.cols() + trace.state.cols() +
                            trace.tracking_error.cols() + 2 * trace.control.cols() +
                            trace.schedule_raw.cols() + trace.schedule_filtered.cols() +
                            trace.gains.cols();
  table.rows.resize(static_cast<Eigen::Index>(trace.samples()), cols);
  table.header.push_back("time");
  table.rows.col(0) = trace.time;
  Eigen::Index column = 1;
  AppendColumns(&table, trace.reference, Indexed("reference", trace.reference.cols()), &column);
  AppendColumns(&table, trace.state, state_names, &column);
  AppendColumns(&table, trace.tracking_error, Indexed("error", trace.tracking_error.cols()),
                &column);
  AppendColumns(&table, trace.control, input_names, &column);
  AppendColumns(&table, trace.control_unsaturated, unsaturated, &column);
  AppendColumns(&table, trace.schedule_raw, Indexed("rho_raw", trace.schedule_raw.cols()), &column);
  AppendColumns(&table, trace.schedule_filtered,
                Indexed("rho_filtered", trace.schedule_filtered.cols()), &column);
  AppendColumns(&table, trace.gains, Indexed("gain", trace.gains.cols()), &column);
  return table;
}

void WriteCsv(std::ostream& out, const CsvTable& table, int significant_digits) {
  if (significant_digits < 1 || significant_digits > 17) {
    ThrowInputError(kSource, "significant_digits", "must be in 1..17",
                    std::to_string(significant_digits));
  }
  if (static_cast<Eigen::Index>(table.header.size()) != table.rows.cols()) {
    ThrowInputError(kSource, "header",
                    "size differs from the column count " + std::to_string(table.rows.cols()),
                    std::to_string(table.header.size()));
  }
  for (std::size_t j = 0; j < table.header.size(); ++j) {
    if (table.header[j].find_first_of(",\"\n\r") != std::string::npos) {
      ThrowInputError(kSource, "header[" + std::to_string(j) + "]",
                      "contains a comma, quote or newline", table.header[j]);
    }
    out << (j == 0 ? "" : ",") << table.header[j];
  }
  out << '\n';
  const std::ios::fmtflags old_flags = out.flags();
  const std::streamsize old_precision = out.precision(significant_digits);
  out.unsetf(std::ios::floatfield);
  for (Eigen::Index i = 0; i < table.rows.rows(); ++i) {
    for (Eigen::Index j = 0; j < table.rows.cols(); ++j) {
      if (j != 0) out << ',';
      out << table.rows(i, j);
    }
    out << '\n';
  }
  out.flags(old_flags);
  out.precision(old_precision);
}

void WriteCsvFile(const std::string& path, const CsvTable& table, int significant_digits) {
  std::ofstream file(path);
  if (!file) ThrowInputError(path, "", "cannot open the CSV file for writing");
  WriteCsv(file, table, significant_digits);
  file.flush();
  if (!file) ThrowInputError(path, "", "error while writing the CSV file");
}

}  // namespace lpv
