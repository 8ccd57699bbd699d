// CSV output of recorded signals: a header line, then one line per row with
// values in %.{digits}g form (std::setprecision, default float format; the
// lesson writes its CSV with 12 significant digits).
#ifndef LPV_SIM_CSV_WRITER_H_
#define LPV_SIM_CSV_WRITER_H_

#include <ostream>
#include <string>
#include <vector>

#include "lpv/sim/simulation_trace.h"

namespace lpv {

/// A table for CSV output: column names and one row per sample.
struct CsvTable {
  std::vector<std::string> header;  ///< column names (no commas or quotes).
  TraceMatrix rows;                 ///< rows x header.size() values.
};

/// The generic layout of a trace: time, reference[j], <state name>, error[j],
/// <input name>, <input name>_unsaturated, rho_raw[j], rho_filtered[j], then
/// the packed gains gain[i]. Names come from the given signal names (sizes
/// must match the trace's columns; InputError otherwise).
CsvTable TraceTable(const SimulationTrace& trace, const std::vector<std::string>& state_names,
                    const std::vector<std::string>& input_names);

/// Writes `table` as CSV with `significant_digits` (1..17) significant digits.
/// Throws InputError when the header size differs from the column count or a
/// header name contains a comma, quote or newline.
void WriteCsv(std::ostream& out, const CsvTable& table, int significant_digits = 12);

/// Writes `table` to the file `path`. Throws InputError (naming the path) when
/// the file cannot be written, and as WriteCsv.
void WriteCsvFile(const std::string& path, const CsvTable& table, int significant_digits = 12);

}  // namespace lpv

#endif  // LPV_SIM_CSV_WRITER_H_
