// CSV output (SPEC §6): one header row, one row per output state, %.17g numbers; written aside and
// renamed so an existing file is replaced only by a complete new one.  Also a small CSV reader.
#pragma once

#include <string>
#include <vector>

#include "mgd/integrate/integrator.hpp"

namespace mgd {

/// The column names, in order: SPEC §6's required columns, then eta, q_J_kg, segment; paths with
/// shocks add Us_m_s and up_m_s (set on shock rows, empty elsewhere).
std::vector<std::string> csvColumns(bool shockColumns = false);

/// Values of one row in the order of csvColumns() (without the shock columns).
std::vector<double> csvValues(const OutputRow& row);

/// Render the whole table (all columns, or only `columns`, in the order of csvColumns()).
std::string renderCsv(const std::vector<OutputRow>& rows, bool shockColumns = false,
                      const std::vector<std::string>& columns = {});

/// Write text to path through a temporary file in the same folder and an atomic rename.
/// Throws std::runtime_error naming the path on failure.
void writeFileAtomically(const std::string& path, const std::string& text);

/// A table read from a CSV file: header names and numeric rows.
struct CsvTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  int columnIndex(const std::string& name) const;  ///< -1 if absent
};

/// Parse CSV text with a header row and numeric cells (an empty cell reads as NaN: "no value");
/// throws InputError (file, line) on bad input.  textCellsAsMissing: a non-numeric cell (a label
/// column of a data file) also reads as NaN instead of being an error.
CsvTable parseCsv(const std::string& text, const std::string& fileName, bool textCellsAsMissing = false);

}  // namespace mgd
