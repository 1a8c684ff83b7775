// CSV output (SPEC §6): one header row, one row per output state, %.17g numbers; written aside and
// renamed so an existing file is replaced only by a complete new one.  Also a small CSV reader.
#pragma once

#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

#include "mgd/integrate/integrator.hpp"

namespace mgd {

/// The column names, in order: SPEC §6's required columns, then eta, q_J_kg, segment; paths with
/// shocks add Us_m_s and up_m_s (set on shock rows, empty elsewhere).
std::vector<std::string> csvColumns(bool shockColumns = false);

/// Values of one row in the order of csvColumns() (without the shock columns).
std::vector<double> csvValues(const OutputRow& row);

/// The derivative of csvValues(row) along a tangent d of the row's state (d: d(state)/dp in PointState's
/// layout), in closed form: the columns are the state's components, sigma = s - p I, J = det F
/// (dJ = J tr(F^-1 dF)), eta = 1 - J and seq = sqrt(3/2 s:s) (dseq = 3/2 s:ds / seq; 0 where s = 0, where
/// seq has no derivative); t and segment 0.
std::vector<double> csvDerivatives(const OutputRow& row, const PointState& d);

/// The name of the column of d(column)/d(param): "dsxx_MPa/dAjc".
std::string sensitivityColumn(const std::string& column, const std::string& param);

/// Render the whole table (all columns, or only `columns`, in the order of csvColumns()); with
/// sensitivityParams (RunResult::sensitivityParams) then, per parameter, d(column)/d(parameter) of
/// every written column but t_s and segment (dUs_m_s, dup_m_s on shock rows only).
std::string renderCsv(const std::vector<OutputRow>& rows, bool shockColumns = false,
                      const std::vector<std::string>& columns = {},
                      const std::vector<std::string>& sensitivityParams = {});

/// Write text to path through a temporary file in the same folder and an atomic rename.
/// Throws std::runtime_error naming the path on failure.
void writeFileAtomically(const std::string& path, const std::string& text);

/// renderCsv's text written straight to path (aside and renamed, as writeFileAtomically) without
/// holding it in memory.  Returns the bytes written.  Throws std::runtime_error.
std::size_t writeCsvAtomically(const std::string& path, const std::vector<OutputRow>& rows, bool shockColumns = false,
                               const std::vector<std::string>& columns = {},
                               const std::vector<std::string>& sensitivityParams = {});

/// A table read from a CSV file: header names and numeric rows.
struct CsvTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  int columnIndex(const std::string& name) const;  ///< -1 if absent
};

/// Parse CSV text with a header row and numeric cells (an empty cell reads as NaN: "no value");
/// throws InputError (file, line) on bad input.  textCellsAsMissing: a non-numeric cell (a label
/// column of a data file) also reads as NaN instead of being an error.
/// A leading UTF-8 byte-order mark is skipped and a line may end in CRLF.
CsvTable parseCsv(const std::string& text, const std::string& fileName, bool textCellsAsMissing = false);

/// A CSV file read one row at a time, as parseCsv reads it (same errors, BOM and CRLF accepted), in
/// memory independent of the file's length.
class CsvReader {
 public:
  /// Opens path and reads its header row.  Throws InputError naming the file: cannot be opened, is a
  /// folder, has no header row or an empty column name.
  explicit CsvReader(const std::string& path, bool textCellsAsMissing = false);
  ~CsvReader();
  CsvReader(const CsvReader&) = delete;
  CsvReader& operator=(const CsvReader&) = delete;

  const std::vector<std::string>& columns() const { return columns_; }
  int columnIndex(const std::string& name) const;  ///< -1 if absent
  /// The next data row into row (resized to columns().size()); false at the end of the file.
  /// Throws InputError (file, line) on a bad row or a read error.
  bool next(std::vector<double>& row);
  int line() const { return line_; }  ///< the line number of the row (or header) last read

 private:
  bool nextLine(std::string& line);
  std::string path_;
  bool textCellsAsMissing_;
  std::FILE* file_ = nullptr;
  std::vector<std::string> columns_;
  std::string buf_, line_text_;
  std::vector<std::string_view> cells_;
  std::size_t pos_ = 0;
  bool eof_ = false;
  int line_ = 0;
};

}  // namespace mgd
