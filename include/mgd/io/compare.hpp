// Curve comparison behind `mgdriver compare RUN.csv REFERENCE.csv` and its folder mode: columns matched
// by name, the run interpolated linearly in the key (t_s by default; any monotone column) onto each
// reference point (never extrapolated), and each column checked against
//   |a - b| <= atol + rtol * max|b|   (max over the reference column: a criterion relative to its range)
// with per-unit defaults, a tolerance file and command-line overrides.  Nothing passes silently: empty
// or non-finite cells, a column the run lacks, and reference points the run does not reach all fail.
// The run is streamed (memory independent of its row count); the reference is held in memory.
// Reports: text (one line per column, a closing line per file, a summary), JUnit XML and JSON.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "mgd/io/csv.hpp"
#include "mgd/diagnostics.hpp"

namespace mgd {

struct ColumnTolerance {
  double rtol = 1e-6;
  double atol = 0;
  /// A cell empty (or NaN) in both files at one reference point matches; by default such a cell is a
  /// failure.  A value in one file and none in the other always fails.
  bool allowEmpty = false;
  std::string from = "default";  ///< where the values come from: "default (MPa)", "tol.txt:12", "--tol", ...
};

/// The per-unit default of a column (README, "compare"), by its name: *_MPa stresses, T_K, *_J_kg
/// energies, the strains (F.., J, eta, alpha), *_m_s velocities (allowEmpty: set on shock rows only),
/// anything else.
ColumnTolerance defaultTolerance(const std::string& column);

/// Shell-style wildcards: '*' any run of characters, '?' one character; everything else literal.
bool wildcardMatch(const std::string& pattern, const std::string& text);

/// One line of a tolerance file (or one --tol): for comparisons whose name matches `scene` and
/// columns matching `column`, set the fields given.  Later entries override earlier ones field by field.
struct ToleranceEntry {
  std::string scene = "*", column;
  std::optional<double> rtol, atol;
  std::optional<bool> allowEmpty;
  SourceLoc loc;  ///< file and line, or {"--tol", 0}
};

/// Parse a tolerance file: '#' comments, blank lines, and lines
///   SCENE  COLUMN  [rtol=X] [atol=X] [empty=allow|fail]
/// (SCENE and COLUMN may hold wildcards).  Throws InputError (file, line) on an unknown field, a bad or
/// negative number, a line setting nothing, or a repeated SCENE COLUMN pair (naming the first line).
std::vector<ToleranceEntry> parseToleranceFile(const std::string& text, const std::string& fileName);
std::vector<ToleranceEntry> loadToleranceFile(const std::string& path);

struct CompareOptions {
  /// The independent variable both files are interpolated in: monotone (non-strictly) in both files,
  /// increasing or decreasing, the run in the reference's direction.
  std::string key = "t_s";
  /// Replace every column's per-unit default rtol / atol (finite, >= 0).
  std::optional<double> rtol, atol;
  /// Columns to compare (narrows the default: every reference column but the key and `segment`); a
  /// listed column missing from the reference is an InputError, one missing from the run a failure.
  std::vector<std::string> columns;
  /// Tolerance layers applied in order after the defaults (and rtol/atol): the tolerance file's entries,
  /// then the command line's --tol (scene "*").  Entries for columns a comparison lacks are ignored.
  std::vector<ToleranceEntry> tolerances;
  /// Name the tolerance entries' SCENE is matched against (default: the reference file's stem).
  std::string scene;
  /// The run must reach the reference's first and last key within keyTolerance * the reference's key
  /// span (inclusive); points within it use the run's end row.
  double keyTolerance = 1e-9;
  /// Require the same grid: every reference key is a run key (within keyTolerance) and the run has no
  /// other keys in the reference's range.  Otherwise a differing grid is noted and interpolated.
  bool sameGrid = false;
  /// Keep, per column, the run's value at every reference point (for the a - b plots of failing columns).
  bool keepValues = false;
};

struct ColumnResult {
  std::string name;
  ColumnTolerance tol;            ///< the tolerance applied
  double allowed = 0;             ///< atol + rtol * maxAbsReference
  bool missing = false;           ///< absent from the run (a failure)
  std::size_t points = 0;         ///< reference points compared (both values finite)
  std::size_t emptyBoth = 0;      ///< points empty in both files (allowEmpty)
  std::size_t badCells = 0;       ///< empty or non-finite cells not allowed (run rows and reference points)
  std::string firstBad;           ///< the first of them: "run line 7 (t_s = 1e-06): empty"
  double maxAbsError = 0;         ///< max |a - b| over the compared points
  double maxAbsReference = 0;     ///< max |b| over the reference's finite values
  /// max |a - b| / max |b|: the error relative to the column's range (max |a - b| when b is all 0)
  double scaledError() const { return maxAbsReference > 0 ? maxAbsError / maxAbsReference : maxAbsError; }
  double worstKey = 0, worstA = 0, worstB = 0;  ///< the point of max |a - b|
  double worstRatio = 0;          ///< max |a - b| / allowed (<= 1 passes; inf if allowed = 0 < error)
  std::optional<double> firstFailKey;  ///< earliest reference key (in the key's order) that fails
  bool pass = true;
  std::vector<double> runValues;  ///< with keepValues: the run at each reference point (NaN: none)
  std::vector<double> referenceValues;  ///< with keepValues: the reference at each point
};

struct CompareResult {
  std::string scene;              ///< the comparison's name (reference stem unless given)
  std::string fileA, fileB;       ///< the run, the reference
  std::string key;
  bool decreasing = false;        ///< the key decreases along the reference
  std::size_t runRows = 0, referenceRows = 0;
  std::size_t uncovered = 0;      ///< reference points beyond the run's key range (a failure)
  std::string coverage;           ///< what the run misses, e.g. "the run ends at t_s = 5e-05, ..."; "" if covered
  bool gridFailed = false;        ///< sameGrid asked and the grids differ
  std::vector<std::string> notes; ///< differing grid, run rows beyond the reference, columns only in the run
  std::vector<double> referenceKeys;  ///< with keepValues: the reference points' keys
  std::vector<ColumnResult> columns;
  double seconds = 0;             ///< wall time of the comparison
  bool pass = true;               ///< every column passes, covered, grid as required
};

/// Compare run table a (named nameA in messages) against the reference b.  Line numbers in messages
/// count a header line 1 and one line per row (as a file written by `run`).
/// Throws InputError naming the file on: no key column, an empty or non-finite key, a key that is not
/// monotone or runs against the reference's direction, no data rows, a listed column not in the
/// reference, invalid tolerances.
CompareResult compareTables(const CsvTable& a, const std::string& nameA, const CsvTable& b,
                            const std::string& nameB, const CompareOptions& opt);

/// The same, reading the reference whole and streaming the run from its file (UTF-8 BOM and CRLF
/// accepted).  Throws InputError (as compareTables, and for a file that cannot be read or is a folder).
CompareResult compareFiles(const std::string& run, const std::string& reference, const CompareOptions& opt);

/// One comparison of a folder run: its name, files and either a result or the input error that stopped it.
struct CompareOutcome {
  std::string scene, run, reference;
  std::string key;                ///< the manifest's key for this pair ("" = the command line's)
  std::optional<CompareResult> result;
  std::string error;              ///< input error (exit 2) when there is no result
  bool missingRun = false;        ///< the reference has no run (a failure, exit 1)
  std::string timestamp;          ///< ISO 8601 UTC start time
  double seconds = 0;
  bool pass() const { return result && result->pass && error.empty() && !missingRun; }
};

/// The pairs of folder mode.  By name: every *.csv of each references folder (sorted), paired with the
/// run of the same file name in runsDir (missing: missingRun).  By manifest: lines "RUN REFERENCE
/// [key=COLUMN]" ('#' comments), RUN a file name in runsDir (".csv" optional), REFERENCE relative to
/// the manifest's folder.  A repeated reference is an InputError (its suite name would repeat).
/// unmatchedRuns receives the runs no pair uses (reported, not compared).
std::vector<CompareOutcome> pairsByName(const std::string& runsDir, const std::vector<std::string>& referenceDirs,
                                        std::vector<std::string>& unmatchedRuns);
std::vector<CompareOutcome> pairsFromManifest(const std::string& runsDir, const std::string& manifest,
                                              std::vector<std::string>& unmatchedRuns);

/// One aligned line per column (PASS/FAIL, points, max |a - b|, relative to the range, tolerance,
/// err/tol, worst point, first failure, bad cells), the file's notes, then its closing line
/// "compare SCENE: N columns, K failed (RUN vs REFERENCE)".  quiet: failing lines and a failing
/// closing line only.
std::string compareReport(const CompareResult& result, bool quiet = false);

/// The closing line of a file that could not be compared (error or missing run).
std::string outcomeLine(const CompareOutcome& o);

/// "compare: F files, P passed, K failed, E errors" (folder mode's last line).
std::string compareSummary(const std::vector<CompareOutcome>& outcomes);

/// JUnit XML: <testsuites> with one <testsuite name=SCENE> per outcome (time, timestamp, the files as
/// properties), one <testcase name=COLUMN classname="mgdriver.compare.SCENE"> per column carrying its
/// numbers in <system-out>, a testcase "coverage of KEY", and <failure>/<error> elements.
std::string compareJUnit(const std::vector<CompareOutcome>& outcomes);

/// JSON with the same content (schema "mgdriver-compare-1", README): exit code, summary, files, columns.
std::string compareJson(const std::vector<CompareOutcome>& outcomes, int exitCode);

/// An outcome wrapping one finished comparison (single-file mode).
CompareOutcome outcomeOf(CompareResult result, const std::string& timestamp);

/// The current time as ISO 8601 UTC ("2024-05-01T12:00:00Z").
std::string utcTimestamp();

}  // namespace mgd
