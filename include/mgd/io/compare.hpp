// Curve comparison behind `mgdriver compare A.csv B.csv` (B is the reference): columns matched by
// name, A interpolated linearly in time onto each reference time t_s (never extrapolated), and each
// point checked against |a - b| <= atol + rtol * |b|; a text report and a JUnit XML report.
#pragma once

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "mgd/io/csv.hpp"

namespace mgd {

struct ColumnTolerance {
  double rtol = 1e-6;
  double atol = 1e-12;
};

struct CompareOptions {
  /// The independent variable both files are interpolated in (non-decreasing in both): time by
  /// default; e.g. eta for a reference curve given as a function of compression.
  std::string key = "t_s";
  double rtol = 1e-6;   ///< global relative tolerance (finite, >= 0)
  double atol = 1e-12;  ///< global absolute tolerance (finite, >= 0)
  /// Columns to compare; empty = every column present in both files except t_s and segment, in the
  /// reference's order.  A listed column missing from either file is an InputError.
  std::vector<std::string> columns;
  /// Per-column tolerances replacing the global pair; naming a column that is not compared is an
  /// InputError (catches misspellings).
  std::map<std::string, ColumnTolerance> perColumn;
};

struct ColumnResult {
  std::string name;
  ColumnTolerance tol;          ///< the tolerance applied
  std::size_t points = 0;       ///< reference points compared (both values present, inside A's range)
  std::size_t uncovered = 0;    ///< reference points outside A's time range (each one a failure)
  double maxAbsError = 0;       ///< max |a - b|
  double maxRelError = 0;       ///< max |a - b| / max(|b|, DBL_MIN)
  double maxAbsReference = 0;   ///< max |b|
  /// max |a - b| / max |b| (the bench's error measure; 0 when the reference is identically 0 and a = b)
  double scaledError() const { return maxAbsReference > 0 ? maxAbsError / maxAbsReference : maxAbsError; }
  double worstTime = 0, worstA = 0, worstB = 0;  ///< the point with the largest error/tolerance
  double worstRatio = 0;        ///< its |a - b| / (atol + rtol |b|); <= 1 passes
  std::optional<double> firstFailTime;  ///< earliest failing reference time (tolerance or coverage)
  bool pass = true;
  std::string note;             ///< e.g. "A does not cover t = 2 (3 reference points)"
};

struct CompareResult {
  std::string fileA, fileB;  ///< B is the reference
  std::vector<ColumnResult> columns;
  bool pass = true;          ///< every column passes
};

/// Compare table a (named nameA in messages) against the reference b.
///
/// Rows whose t_s is empty are skipped, and so is a point where either file's cell is empty (NaN).
/// Each file's times must be finite and non-decreasing; where several rows carry the same time only
/// the first one (per column, the first with a value) is used, so a jump written as two rows at one
/// time reads as its first row.  Non-finite values (inf) match only an identical value.
/// Throws InputError naming the file on a missing t_s, decreasing times, no data rows, a listed
/// column missing (with a suggestion), no common columns, or invalid tolerances.
CompareResult compareTables(const CsvTable& a, const std::string& nameA, const CsvTable& b,
                            const std::string& nameB, const CompareOptions& opt);

/// Read and parse both files (readTextFile + parseCsv), then compareTables.  Throws InputError.
CompareResult compareFiles(const std::string& fileA, const std::string& fileB, const CompareOptions& opt);

/// One aligned line per column (PASS/FAIL, points, max errors, worst point, first failing time,
/// note), then "compare: N columns, K failed".
std::string compareReport(const CompareResult& result);

/// JUnit XML: one <testsuite name="mgdriver compare"> holding one <testcase name=COLUMN
/// classname=REFERENCE-FILE> per column, with a <failure message=...> for each failing column.
std::string compareJUnit(const CompareResult& result);

/// Write compareJUnit(result) to path atomically (writeFileAtomically; throws std::runtime_error).
void writeCompareJUnit(const std::string& path, const CompareResult& result);

}  // namespace mgd
