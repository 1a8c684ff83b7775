// libFuzzer target 3: the CSV reader and the comparison behind `mgdriver compare`.
//
// Input: one flag byte, then the text of table A, optionally followed by a line "%%B%%" and the
// text of table B (without it, B is A).  Both are read with mgd::parseCsv and compared with
// mgd::compareTables(a, "a.csv", b, "b.csv", options); the report and the JUnit XML are rendered.
// Flag bits: 0 and 1 textCellsAsMissing for A and B; 2-3 the key column (t_s, eta, B's first
// column, t_s); 4 compare an explicit column list (B's first two non-key columns); 5 a per-column
// tolerance for B's second column; 6-7 the global tolerances (defaults, 0 and 0, 1e-3 and 1e-9,
// NaN: an InputError).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_common.hpp"
#include "mgd/io/compare.hpp"
#include "mgd/io/csv.hpp"

namespace {

constexpr const char* kTarget = "fuzz_csv";
const std::string kSecondTable = "\n%%B%%\n";

void checkTable(const mgd::CsvTable& t) {
  if (t.columns.empty()) mgd_fuzz::bug(kTarget, "a table parsed without columns");
  for (const auto& c : t.columns)
    if (c.empty()) mgd_fuzz::bug(kTarget, "a table parsed with an empty column name");
  for (const auto& r : t.rows)
    if (r.size() != t.columns.size()) mgd_fuzz::bug(kTarget, "a row parsed with the wrong number of cells");
}

void checkResult(const mgd::CompareResult& r, const mgd::CsvTable& b) {
  bool all = true;
  for (const auto& c : r.columns) {
    all = all && c.pass;
    if (c.points + c.emptyBoth > b.rows.size()) mgd_fuzz::bug(kTarget, "more points compared than B has rows");
    if ((c.badCells > 0 || c.missing) && c.pass) mgd_fuzz::bug(kTarget, "a column passes with bad cells or missing");
    if (c.maxAbsError < 0 || c.scaledError() < 0) mgd_fuzz::bug(kTarget, "a negative error");
  }
  if (r.uncovered > 0 && r.pass) mgd_fuzz::bug(kTarget, "a pass with uncovered reference points");
  if (all && r.coverage.empty() && !r.gridFailed && !r.pass) mgd_fuzz::bug(kTarget, "a failure without a cause");
  if (!all && r.pass) mgd_fuzz::bug(kTarget, "a pass with a failing column");
  if (mgd::compareReport(r).empty()) mgd_fuzz::bug(kTarget, "an empty report");
  // XML 1.0 allows no control characters but tab, newline and carriage return (escaped here).
  for (const char ch : mgd::compareJUnit({mgd::outcomeOf(r, mgd::utcTimestamp())}))
    if (static_cast<unsigned char>(ch) < 0x20 && ch != '\n')
      mgd_fuzz::bug(kTarget, "a control character in the JUnit XML");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const unsigned flags = data[0];
  const std::string rest(reinterpret_cast<const char*>(data) + 1, size - 1);
  const std::size_t marker = rest.find(kSecondTable);
  const std::string textA = marker == std::string::npos ? rest : rest.substr(0, marker + 1);
  const std::string textB = marker == std::string::npos ? rest : rest.substr(marker + kSecondTable.size());
  const std::vector<mgd_fuzz::Source> sources = {{"a.csv", mgd_fuzz::lineCount(textA)},
                                                 {"b.csv", mgd_fuzz::lineCount(textB)}};
  mgd_fuzz::guarded(kTarget, sources, [&] {
    const mgd::CsvTable a = mgd::parseCsv(textA, "a.csv", (flags & 1u) != 0);
    checkTable(a);
    const mgd::CsvTable b = mgd::parseCsv(textB, "b.csv", (flags & 2u) != 0);
    checkTable(b);

    mgd::CompareOptions opt;
    switch ((flags >> 2) & 3u) {
      case 1: opt.key = "eta"; break;
      case 2: opt.key = b.columns.front(); break;
      default: opt.key = "t_s"; break;
    }
    std::vector<std::string> others;
    for (const auto& c : b.columns)
      if (c != opt.key) others.push_back(c);
    if ((flags & 16u) != 0)
      for (std::size_t k = 0; k < others.size() && k < 2; ++k) opt.columns.push_back(others[k]);
    if ((flags & 32u) != 0 && others.size() > 1) {
      mgd::ToleranceEntry e;
      e.column = others[1];
      e.rtol = 1e-2;
      e.atol = 1e-6;
      e.allowEmpty = true;
      opt.tolerances.push_back(e);
    }
    switch ((flags >> 6) & 3u) {
      case 1: opt.rtol = 0; opt.atol = 0; break;
      case 2: opt.rtol = 1e-3; opt.atol = 1e-9; break;
      case 3: opt.rtol = std::nan(""); opt.sameGrid = true; break;
      default: break;
    }
    const mgd::CompareResult r = mgd::compareTables(a, "a.csv", b, "b.csv", opt);
    if (opt.rtol && std::isnan(*opt.rtol)) mgd_fuzz::bug(kTarget, "a NaN tolerance was accepted");
    checkResult(r, b);
  });
  return 0;
}
