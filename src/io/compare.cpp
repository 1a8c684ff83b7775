#include "mgd/io/compare.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "mgd/io/lexer.hpp"
#include "mgd/io/json.hpp"

namespace mgd {

namespace {

namespace fs = std::filesystem;

std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

std::string num(double v) { return fmt("%.9g", v); }
std::string err3(double v) { return fmt("%.3g", v); }

bool endsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

std::string plural(std::size_t n, const std::string& word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

void checkTolerance(double v, const std::string& what, const SourceLoc& loc = {}) {
  if (!std::isfinite(v) || v < 0) throw InputError(loc, what, "expected a finite number >= 0, got " + num(v));
}

/// The stem of a file name: "reference/converged/copper.csv" -> "copper".
std::string stemOf(const std::string& path) { return fs::path(path).stem().string(); }

/// f(words, lineNo) for each line of a tolerance file or manifest that holds words, after dropping
/// '#' comments (and a UTF-8 byte-order mark).
template <class F>
void forEachWordLine(const std::string& text, F f) {
  std::istringstream in(text);
  std::string line;
  for (int lineNo = 1; std::getline(in, line); ++lineNo) {
    if (lineNo == 1 && line.compare(0, 3, "\xEF\xBB\xBF") == 0) line.erase(0, 3);
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string x; words >> x;) w.push_back(x);
    if (!w.empty()) f(w, lineNo);
  }
}

// ------------------------------------------------------------------ the run, row by row

/// A run read from a table in memory, with the line numbers a file written from it would have.
class TableRows {
 public:
  explicit TableRows(const CsvTable& t) : t_(t) {}
  const std::vector<std::string>& columns() const { return t_.columns; }
  bool next(std::vector<double>& row) {
    if (i_ >= t_.rows.size()) return false;
    row = t_.rows[i_++];
    return true;
  }
  int line() const { return static_cast<int>(i_) + 1; }

 private:
  const CsvTable& t_;
  std::size_t i_ = 0;
};

class FileRows {
 public:
  explicit FileRows(const std::string& path) : r_(path) {}
  const std::vector<std::string>& columns() const { return r_.columns(); }
  bool next(std::vector<double>& row) { return r_.next(row); }
  int line() const { return r_.line(); }

 private:
  CsvReader r_;
};

int indexIn(const std::vector<std::string>& cols, const std::string& name) {
  const auto it = std::find(cols.begin(), cols.end(), name);
  return it == cols.end() ? -1 : static_cast<int>(it - cols.begin());
}

/// The key of one row, checked: present and finite.
double keyOf(const std::vector<double>& row, std::size_t k, const std::string& file, int line, const std::string& key) {
  const double x = row[k];
  if (std::isnan(x)) throw InputError({file, line}, key, "empty or NaN key cell (every row needs a number in " + key + ")");
  if (!std::isfinite(x)) throw InputError({file, line}, key, "non-finite key " + num(x));
  return x;
}

void notMonotone(const std::string& file, int line, const std::string& key, int dir, double from, double to) {
  throw InputError({file, line}, key,
                   std::string("the key must be monotone (") + (dir > 0 ? "increasing" : "decreasing") +
                       ", as the reference's), but it goes from " + num(from) + " to " + num(to));
}

/// What a compared column needs while the run streams by.
struct ColumnWork {
  ColumnResult res;
  int inReference = -1, inRun = -1;
  double firstFailS = std::numeric_limits<double>::infinity();
  void fail(double s) { firstFailS = std::min(firstFailS, s); }
  void bad(const std::string& where) {
    if (badCells++ == 0) res.firstBad = where;
  }
  std::size_t badCells = 0;
};

std::string cellWord(double v) { return std::isnan(v) ? "empty or NaN" : "non-finite (" + num(v) + ")"; }

/// The tolerance of column `name` of comparison `scene`: the per-unit default, then opt.rtol/atol, then
/// every matching entry in order.
ColumnTolerance toleranceFor(const std::string& scene, const std::string& name, const CompareOptions& opt) {
  ColumnTolerance t = defaultTolerance(name);
  if (opt.rtol) t.rtol = *opt.rtol;
  if (opt.atol) t.atol = *opt.atol;
  if (opt.rtol || opt.atol) t.from = "--rtol/--atol";
  for (const auto& e : opt.tolerances) {
    if (!wildcardMatch(e.scene, scene) || !wildcardMatch(e.column, name)) continue;
    if (e.rtol) t.rtol = *e.rtol;
    if (e.atol) t.atol = *e.atol;
    if (e.allowEmpty) t.allowEmpty = *e.allowEmpty;
    t.from = e.loc.line > 0 ? e.loc.file + ":" + std::to_string(e.loc.line) : e.loc.file;
  }
  return t;
}

template <class Rows>
CompareResult compareRows(Rows& run, const std::string& nameA, const CsvTable& b, const std::string& nameB,
                          const CompareOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  if (opt.rtol) checkTolerance(*opt.rtol, "rtol");
  if (opt.atol) checkTolerance(*opt.atol, "atol");
  checkTolerance(opt.keyTolerance, "key tolerance");
  const std::string& key = opt.key;
  CompareResult res;
  res.scene = opt.scene.empty() ? stemOf(nameB) : opt.scene;
  res.fileA = nameA;
  res.fileB = nameB;
  res.key = key;

  // The reference: its key checked (present, finite, monotone), the points (first row at each key).
  const int kbi = b.columnIndex(key);
  if (kbi < 0) throw InputError({nameB, 0}, key, "no key column in this file" + suggestion(key, b.columns));
  const auto kb = static_cast<std::size_t>(kbi);
  if (b.rows.empty()) throw InputError({nameB, 0}, "", "no data rows");
  const double firstKey = keyOf(b.rows.front(), kb, nameB, 2, key);
  const double lastKey = keyOf(b.rows.back(), kb, nameB, static_cast<int>(b.rows.size()) + 1, key);
  const int dir = lastKey < firstKey ? -1 : 1;
  res.decreasing = dir < 0;
  std::vector<std::size_t> points;  // reference rows compared
  std::vector<double> sRef;         // their keys times dir: non-decreasing
  for (std::size_t r = 0; r < b.rows.size(); ++r) {
    const double x = keyOf(b.rows[r], kb, nameB, static_cast<int>(r) + 2, key);
    const double s = dir * x;
    if (!sRef.empty() && s < sRef.back()) notMonotone(nameB, static_cast<int>(r) + 2, key, dir, dir * sRef.back(), x);
    if (!sRef.empty() && s == sRef.back()) continue;
    points.push_back(r);
    sRef.push_back(s);
  }
  res.referenceRows = b.rows.size();
  const double span = sRef.back() - sRef.front();
  const double tolAbs = opt.keyTolerance * (span > 0 ? span : std::abs(firstKey));

  // The columns: the reference's (or the listed ones), each with its tolerance.
  const std::vector<std::string>& runCols = run.columns();
  const int kai = indexIn(runCols, key);
  if (kai < 0) throw InputError({nameA, 0}, key, "no key column in this file" + suggestion(key, runCols));
  const auto ka = static_cast<std::size_t>(kai);
  std::vector<std::string> names;
  if (opt.columns.empty()) {
    for (const auto& c : b.columns)
      if (c != key && c != "segment" && std::find(names.begin(), names.end(), c) == names.end()) names.push_back(c);
    std::vector<std::string> onlyRun;
    for (const auto& c : runCols)
      if (c != key && c != "segment" && b.columnIndex(c) < 0) onlyRun.push_back(c);
    if (!onlyRun.empty()) {
      std::string list;
      for (const auto& c : onlyRun) list += (list.empty() ? "" : ", ") + c;
      res.notes.push_back("in the run but not in the reference (not compared): " + list);
    }
  } else {
    for (const auto& c : opt.columns) {
      if (b.columnIndex(c) < 0)
        throw InputError({nameB, 0}, c, "no such column in the reference" + suggestion(c, b.columns));
      if (c == key) throw InputError({}, c, "the key column is not compared with itself");
      if (std::find(names.begin(), names.end(), c) == names.end()) names.push_back(c);
    }
  }
  if (names.empty()) throw InputError({nameB, 0}, "", "no columns to compare besides the key " + key);
  std::vector<ColumnWork> cols(names.size());
  for (std::size_t j = 0; j < names.size(); ++j) {
    ColumnWork& w = cols[j];
    w.res.name = names[j];
    w.res.tol = toleranceFor(res.scene, names[j], opt);
    checkTolerance(w.res.tol.rtol, names[j] + " rtol");
    checkTolerance(w.res.tol.atol, names[j] + " atol");
    w.inReference = b.columnIndex(names[j]);
    w.inRun = indexIn(runCols, names[j]);
    w.res.missing = w.inRun < 0;
    for (const std::size_t r : points) {
      const double v = b.rows[r][static_cast<std::size_t>(w.inReference)];
      if (std::isfinite(v)) w.res.maxAbsReference = std::max(w.res.maxAbsReference, std::abs(v));
    }
    w.res.allowed = w.res.tol.atol + w.res.tol.rtol * w.res.maxAbsReference;
    if (opt.keepValues) {
      w.res.runValues.assign(points.size(), std::nan(""));
      for (const std::size_t r : points) w.res.referenceValues.push_back(b.rows[r][static_cast<std::size_t>(w.inReference)]);
    }
  }
  if (opt.keepValues)
    for (const std::size_t r : points) res.referenceKeys.push_back(b.rows[r][kb]);

  // Reference point k against the run between rows lo and hi at weight w (0: lo exactly).
  auto evaluate = [&](std::size_t k, const std::vector<double>& lo, const std::vector<double>& hi, double w) {
    const std::size_t r = points[k];
    const int refLine = static_cast<int>(r) + 2;
    for (ColumnWork& c : cols) {
      if (c.res.missing) continue;
      const auto ia = static_cast<std::size_t>(c.inRun);
      const double bv = b.rows[r][static_cast<std::size_t>(c.inReference)];
      double av = lo[ia];
      if (w > 0) av = std::isnan(lo[ia]) || std::isnan(hi[ia]) ? std::nan("") : lo[ia] + w * (hi[ia] - lo[ia]);
      if (opt.keepValues) c.res.runValues[k] = av;
      const bool allow = c.res.tol.allowEmpty;
      if (std::isfinite(av) && std::isfinite(bv)) {
        const double err = std::abs(av - bv);
        if (c.res.points++ == 0 || err > c.res.maxAbsError) {
          c.res.maxAbsError = err;
          c.res.worstKey = b.rows[r][kb];
          c.res.worstA = av;
          c.res.worstB = bv;
        }
        if (err > c.res.allowed) c.fail(sRef[k]);
      } else if (allow && std::isnan(av) && std::isnan(bv)) {
        ++c.res.emptyBoth;
      } else if (!std::isfinite(bv)) {
        c.bad("reference line " + std::to_string(refLine) + " (" + key + " = " + num(b.rows[r][kb]) + "): " +
              cellWord(bv) + (std::isnan(av) ? "" : ", the run has " + num(av)));
        c.fail(sRef[k]);
      } else if (allow || std::isinf(av)) {  // else the run's empty cell was counted when it was read
        c.bad("the run has no value at " + key + " = " + num(b.rows[r][kb]) + " (" + cellWord(av) +
              "), reference line " + std::to_string(refLine) + " has " + num(bv));
        c.fail(sRef[k]);
      } else {
        c.fail(sRef[k]);
      }
    }
  };

  // Stream the run.
  std::vector<double> prev, cur;
  bool havePrev = false;
  double prevS = 0, firstRunKey = 0;
  std::size_t k = 0, uncovered = 0, onGrid = 0, runKeysInRange = 0;
  std::size_t before = 0, after = 0;
  double beforeFrom = 0, beforeTo = 0, afterFrom = 0, afterTo = 0;
  const double lowS = sRef.front() - tolAbs, highS = sRef.back() + tolAbs;
  while (run.next(cur)) {
    const int line = run.line();
    const double x = keyOf(cur, ka, nameA, line, key);
    const double s = dir * x;
    if (havePrev && s < prevS) notMonotone(nameA, line, key, dir, dir * prevS, x);
    if (res.runRows++ == 0) firstRunKey = x;
    for (ColumnWork& c : cols) {
      if (c.res.missing) continue;
      const double v = cur[static_cast<std::size_t>(c.inRun)];
      if (std::isfinite(v) || (std::isnan(v) && c.res.tol.allowEmpty)) continue;
      c.bad("run line " + std::to_string(line) + " (" + key + " = " + num(x) + "): " + cellWord(v));
      c.fail(s);
    }
    if (s < lowS) {
      if (before++ == 0) beforeFrom = x;
      beforeTo = x;
    } else if (s > highS) {
      if (after++ == 0) afterFrom = x;
      afterTo = x;
    }
    if (havePrev && s == prevS) continue;  // a repeated key: its first row stands
    if (s >= lowS && s <= highS) ++runKeysInRange;
    for (; k < sRef.size() && sRef[k] <= s; ++k) {
      const bool near = s - sRef[k] <= tolAbs || (havePrev && sRef[k] - prevS <= tolAbs);
      if (near) ++onGrid;
      if (!havePrev) {  // before the run's first row: within the key tolerance it stands for the point
        if (near)
          evaluate(k, cur, cur, 0);
        else
          ++uncovered;
      } else if (sRef[k] == s) {
        evaluate(k, cur, cur, 0);
      } else {
        evaluate(k, prev, cur, (sRef[k] - prevS) / (s - prevS));
      }
    }
    std::swap(prev, cur);
    prevS = s;
    havePrev = true;
  }
  if (res.runRows == 0) throw InputError({nameA, 0}, "", "no data rows");
  std::size_t uncoveredAfter = 0;
  for (; k < sRef.size(); ++k) {
    if (sRef[k] - prevS <= tolAbs) {
      ++onGrid;
      evaluate(k, prev, prev, 0);
    } else {
      ++uncoveredAfter;
    }
  }
  uncovered += uncoveredAfter;

  // The verdicts and notes.
  res.uncovered = uncovered;
  const double lastRunKey = dir * prevS;
  if (uncovered > 0) {
    res.coverage = "the run covers " + key + " from " + num(firstRunKey) + " to " + num(lastRunKey) +
                   ", the reference from " + num(firstKey) + " to " + num(lastKey) + ": " +
                   plural(uncovered, "reference point") + " beyond the run (key tolerance " + num(tolAbs) + ")";
    res.pass = false;
  }
  if (before > 0)
    res.notes.push_back("the run starts before the reference: " + plural(before, "row") + " with " + key + " from " +
                        num(beforeFrom) + " to " + num(beforeTo) + " not checked");
  if (after > 0)
    res.notes.push_back("the run goes on past the reference: " + plural(after, "row") + " with " + key + " from " +
                        num(afterFrom) + " to " + num(afterTo) + " not checked");
  const std::size_t covered = sRef.size() - uncovered;
  if (onGrid < covered || runKeysInRange != onGrid) {
    std::string g = "the grids differ: " + std::to_string(covered - onGrid) + " of " + std::to_string(covered) +
                    " reference points fall between run rows (interpolated linearly), and the run has " +
                    plural(runKeysInRange, "key") + " in the reference's range against its " + std::to_string(sRef.size());
    if (opt.sameGrid) {
      res.gridFailed = true;
      res.pass = false;
      g += " (--same-grid: a failure)";
    }
    res.notes.push_back(g);
  }
  for (ColumnWork& c : cols) {
    ColumnResult& r = c.res;
    r.badCells = c.badCells;
    if (std::isfinite(c.firstFailS)) r.firstFailKey = dir * c.firstFailS;
    r.worstRatio = r.allowed > 0 ? r.maxAbsError / r.allowed
                                 : (r.maxAbsError > 0 ? std::numeric_limits<double>::infinity() : 0.0);
    r.pass = !r.missing && r.badCells == 0 && !r.firstFailKey;
    res.pass = res.pass && r.pass;
    res.columns.push_back(std::move(r));
  }
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

// ------------------------------------------------------------------ reports

std::string xmlEscape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (const char ch : s) {
    switch (ch) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      case '\n': out += "&#10;"; break;
      case '\t': out += "&#9;"; break;
      case '\r': out += "&#13;"; break;
      default:
        // Other control characters are not allowed in XML 1.0, not even as references.
        out += static_cast<unsigned char>(ch) < 0x20 ? '?' : ch;
    }
  }
  return out;
}

std::string jsonNumber(double v) { return std::isfinite(v) ? fmt("%.9g", v) : "null"; }

std::string seconds3(double s) { return fmt("%.3f", s); }

/// The tolerance of a column in words: "0.0862 = 0.05 + 1e-05 * 3.62e+03 (default (MPa))".
std::string toleranceWords(const ColumnResult& c) {
  return err3(c.allowed) + " = " + err3(c.tol.atol) + " + " + err3(c.tol.rtol) + " * " + err3(c.maxAbsReference) +
         " (" + c.tol.from + ")";
}

/// Why a column failed, in one line.
std::string failureWords(const ColumnResult& c, const std::string& key) {
  if (c.missing) return "missing from the run";
  std::string m;
  if (c.points > 0 && c.maxAbsError > c.allowed)
    m = "max |a - b| = " + err3(c.maxAbsError) + " > " + toleranceWords(c) + " at " + key + " = " + num(c.worstKey) +
        " (a = " + num(c.worstA) + ", b = " + num(c.worstB) + ", error/tolerance = " + err3(c.worstRatio) + ")";
  if (c.badCells > 0)
    m += (m.empty() ? "" : "; ") + plural(c.badCells, "bad cell") + " (empty or non-finite), first: " + c.firstBad;
  if (c.firstFailKey) m += (m.empty() ? "" : "; ") + std::string("first failure at ") + key + " = " + num(*c.firstFailKey);
  return m;
}

/// The numbers of a column in one line (the text report's and the JUnit system-out's).
std::string columnNumbers(const ColumnResult& c, const std::string& key) {
  if (c.missing) return "missing from the run";
  std::string s = "n=" + std::to_string(c.points) + " max|a-b| " + err3(c.maxAbsError) + " scaled " +
                  err3(c.scaledError()) + " tol " + toleranceWords(c) + " err/tol " + err3(c.worstRatio);
  if (c.points > 0)
    s += " worst " + key + "=" + num(c.worstKey) + " (a=" + num(c.worstA) + ", b=" + num(c.worstB) + ")";
  if (c.emptyBoth > 0) s += "; " + std::to_string(c.emptyBoth) + " empty in both";
  return s;
}

std::size_t failedColumns(const CompareResult& r) {
  return static_cast<std::size_t>(
      std::count_if(r.columns.begin(), r.columns.end(), [](const ColumnResult& c) { return !c.pass; }));
}

std::string closingLine(const CompareResult& r) {
  return "compare " + r.scene + ": " + plural(r.columns.size(), "column") + ", " + std::to_string(failedColumns(r)) +
         " failed" + (r.coverage.empty() ? "" : ", key range not covered") + (r.gridFailed ? ", grids differ" : "") +
         " (" + r.fileA + " vs " + r.fileB + ")\n";
}

std::string outcomeStatus(const CompareOutcome& o) {
  if (!o.error.empty()) return "error";
  return o.pass() ? "pass" : "fail";
}

}  // namespace

// ------------------------------------------------------------------ tolerances

ColumnTolerance defaultTolerance(const std::string& c) {
  ColumnTolerance t;
  const bool strain = c == "J" || c == "eta" || c == "alpha" ||
                      (c.size() == 3 && c[0] == 'F' && c[1] >= '1' && c[1] <= '3' && c[2] >= '1' && c[2] <= '3');
  // rtol 1e-5 of the column's range everywhere (the default integrator's error against the converged
  // references is at most 5e-8 of it); atol only matters where a column stays near 0.
  if (endsWith(c, "_MPa")) {
    t = {1e-5, 1e-4, false, "default (MPa)"};
  } else if (c == "T_K") {
    t = {1e-5, 1e-4, false, "default (K)"};
  } else if (endsWith(c, "_J_kg")) {
    t = {1e-5, 1e-3, false, "default (J/kg)"};
  } else if (strain) {
    t = {1e-5, 1e-9, false, "default (strain)"};
  } else if (endsWith(c, "_m_s")) {
    t = {1e-5, 1e-6, true, "default (m/s)"};
  } else {
    t = {1e-5, 0, false, "default"};
  }
  return t;
}

bool wildcardMatch(const std::string& pattern, const std::string& text) {
  std::size_t p = 0, s = 0, star = std::string::npos, mark = 0;
  while (s < text.size()) {
    if (p < pattern.size() && (pattern[p] == '?' || pattern[p] == text[s])) {
      ++p;
      ++s;
    } else if (p < pattern.size() && pattern[p] == '*') {
      star = p++;
      mark = s;
    } else if (star != std::string::npos) {
      p = star + 1;
      s = ++mark;
    } else {
      return false;
    }
  }
  while (p < pattern.size() && pattern[p] == '*') ++p;
  return p == pattern.size();
}

std::vector<ToleranceEntry> parseToleranceFile(const std::string& text, const std::string& fileName) {
  std::vector<ToleranceEntry> out;
  std::map<std::pair<std::string, std::string>, int> seen;
  forEachWordLine(text, [&](const std::vector<std::string>& w, int lineNo) {
    const SourceLoc loc{fileName, lineNo};
    if (w.size() < 3)
      throw InputError(loc, w[0], "expected SCENE COLUMN [rtol=X] [atol=X] [empty=allow|fail]");
    ToleranceEntry e;
    e.scene = w[0];
    e.column = w[1];
    e.loc = loc;
    for (std::size_t i = 2; i < w.size(); ++i) {
      const auto eq = w[i].find('=');
      const std::string field = w[i].substr(0, eq), value = eq == std::string::npos ? "" : w[i].substr(eq + 1);
      if (field == "empty") {
        if (value != "allow" && value != "fail") throw InputError(loc, w[i], "expected empty=allow or empty=fail");
        e.allowEmpty = value == "allow";
        continue;
      }
      if (field != "rtol" && field != "atol")
        throw InputError(loc, w[i], "expected rtol=X, atol=X or empty=allow|fail" +
                                        suggestion(field, {"rtol", "atol", "empty"}));
      char* end = nullptr;
      const double v = std::strtod(value.c_str(), &end);
      if (value.empty() || *end != '\0' || !std::isfinite(v) || v < 0)
        throw InputError(loc, w[i], "expected a finite number >= 0 after " + field + "=");
      (field == "rtol" ? e.rtol : e.atol) = v;
    }
    const auto [it, fresh] = seen.emplace(std::make_pair(e.scene, e.column), lineNo);
    if (!fresh)
      throw InputError(loc, e.scene + " " + e.column,
                       "repeats the entry of line " + std::to_string(it->second) + " (one line per SCENE COLUMN pair)");
    out.push_back(std::move(e));
  });
  return out;
}

std::vector<ToleranceEntry> loadToleranceFile(const std::string& path) {
  return parseToleranceFile(readTextFile(path), path);
}

// ------------------------------------------------------------------ comparisons

CompareResult compareTables(const CsvTable& a, const std::string& nameA, const CsvTable& b,
                            const std::string& nameB, const CompareOptions& opt) {
  TableRows rows(a);
  return compareRows(rows, nameA, b, nameB, opt);
}

CompareResult compareFiles(const std::string& run, const std::string& reference, const CompareOptions& opt) {
  CsvTable b;  // read row by row: no copy of the whole text beside the table
  {
    CsvReader in(reference);
    b.columns = in.columns();
    for (std::vector<double> row; in.next(row);) b.rows.push_back(row);
  }
  FileRows rows(run);
  return compareRows(rows, run, b, reference, opt);
}

namespace {

void noteRuns(const std::string& runsDir, const std::set<std::string>& used, std::vector<std::string>& unmatched) {
  std::error_code ec;
  if (!fs::is_directory(runsDir, ec)) throw InputError({runsDir, 0}, "--runs", "not a folder");
  std::vector<std::string> all;
  for (const auto& e : fs::directory_iterator(runsDir))
    if (e.path().extension() == ".csv") all.push_back(e.path().filename().string());
  std::sort(all.begin(), all.end());
  for (const auto& f : all)
    if (!used.count(f)) unmatched.push_back((fs::path(runsDir) / f).string());
}

CompareOutcome pairOf(const std::string& runsDir, const std::string& runName, const std::string& reference) {
  CompareOutcome o;
  o.scene = stemOf(reference);
  o.reference = reference;
  o.run = (fs::path(runsDir) / runName).string();
  std::error_code ec;
  o.missingRun = !fs::exists(o.run, ec);
  return o;
}

}  // namespace

std::vector<CompareOutcome> pairsByName(const std::string& runsDir, const std::vector<std::string>& referenceDirs,
                                        std::vector<std::string>& unmatchedRuns) {
  std::vector<CompareOutcome> out;
  std::set<std::string> used, scenes;
  for (const auto& dir : referenceDirs) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) throw InputError({dir, 0}, "--references", "not a folder");
    std::vector<std::string> refs;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().extension() == ".csv") refs.push_back(e.path().string());
    std::sort(refs.begin(), refs.end());
    for (const auto& ref : refs) {
      const std::string name = fs::path(ref).filename().string();
      if (!scenes.insert(name).second)
        throw InputError({ref, 0}, "--references", "a second reference named '" + name + "' (names pair runs)");
      used.insert(name);
      out.push_back(pairOf(runsDir, name, ref));
    }
  }
  if (out.empty()) throw InputError({}, "--references", "no reference CSV files in the folders given");
  noteRuns(runsDir, used, unmatchedRuns);
  return out;
}

std::vector<CompareOutcome> pairsFromManifest(const std::string& runsDir, const std::string& manifest,
                                              std::vector<std::string>& unmatchedRuns) {
  const std::string text = readTextFile(manifest);
  const fs::path base = fs::path(manifest).parent_path();
  std::vector<CompareOutcome> out;
  std::set<std::string> used;
  std::map<std::string, int> scenes;
  forEachWordLine(text, [&](const std::vector<std::string>& w, int lineNo) {
    const SourceLoc loc{manifest, lineNo};
    if (w.size() < 2 || w.size() > 3 || (w.size() == 3 && w[2].compare(0, 4, "key=") != 0))
      throw InputError(loc, w[0], "expected RUN REFERENCE [key=COLUMN]");
    std::string runName = w[0];
    if (!endsWith(runName, ".csv")) runName += ".csv";
    CompareOutcome o = pairOf(runsDir, runName, (base / w[1]).string());
    if (w.size() == 3) o.key = w[2].substr(4);
    const auto [it, fresh] = scenes.emplace(o.scene, lineNo);
    if (!fresh)
      throw InputError(loc, w[1], "the reference's name '" + o.scene + "' is already used on line " +
                                      std::to_string(it->second) + " (suite names must be unique)");
    used.insert(runName);
    out.push_back(std::move(o));
  });
  if (out.empty()) throw InputError({manifest, 0}, "", "no RUN REFERENCE lines");
  noteRuns(runsDir, used, unmatchedRuns);
  return out;
}

std::string compareReport(const CompareResult& r, bool quiet) {
  std::size_t width = 0;
  for (const auto& c : r.columns) width = std::max(width, c.name.size());
  std::string out;
  for (const auto& c : r.columns) {
    if (quiet && c.pass) continue;
    std::string name = c.name;
    name.resize(width, ' ');
    out += std::string(c.pass ? "PASS  " : "FAIL  ") + name + "  " + columnNumbers(c, r.key);
    if (c.badCells > 0) out += "; " + plural(c.badCells, "bad cell") + " (empty or non-finite), first: " + c.firstBad;
    if (c.firstFailKey) out += "; first failure " + r.key + "=" + num(*c.firstFailKey);
    out += '\n';
  }
  if (!r.coverage.empty()) out += "FAIL  coverage of " + r.key + ": " + r.coverage + "\n";
  if (!quiet || !r.pass)
    for (const auto& n : r.notes) out += "note: " + n + "\n";
  if (!quiet || !r.pass) out += closingLine(r);
  return out;
}

std::string outcomeLine(const CompareOutcome& o) {
  if (o.result) return closingLine(*o.result);
  if (o.missingRun) return "compare " + o.scene + ": FAIL, no run '" + o.run + "' for reference '" + o.reference + "'\n";
  return "compare " + o.scene + ": ERROR, " + o.error + "\n";
}

std::string compareSummary(const std::vector<CompareOutcome>& outcomes) {
  std::size_t passed = 0, errors = 0;
  for (const auto& o : outcomes) {
    passed += o.pass() ? 1 : 0;
    errors += o.error.empty() ? 0 : 1;
  }
  return "compare: " + plural(outcomes.size(), "file") + ", " + std::to_string(passed) + " passed, " +
         std::to_string(outcomes.size() - passed - errors) + " failed, " + plural(errors, "error") + "\n";
}

std::string compareJUnit(const std::vector<CompareOutcome>& outcomes) {
  std::size_t tests = 0, failures = 0, errors = 0;
  double total = 0;
  std::string suites;
  for (const auto& o : outcomes) {
    const std::string cls = xmlEscape("mgdriver.compare." + o.scene);
    std::string cases;
    std::size_t n = 0, f = 0, e = 0;
    const auto testcase = [&](const std::string& name, double seconds, const std::string& body) {
      cases += "    <testcase name=\"" + xmlEscape(name) + "\" classname=\"" + cls + "\" time=\"" + seconds3(seconds) +
               "\"" + (body.empty() ? "/>\n" : ">\n" + body + "    </testcase>\n");
      ++n;
    };
    const auto element = [](const std::string& tag, const std::string& type, const std::string& message) {
      return "      <" + tag + " message=\"" + xmlEscape(message) + "\" type=\"" + type + "\"/>\n";
    };
    if (!o.result) {
      const bool missing = o.missingRun;
      testcase(missing ? "run file" : "input", o.seconds,
               missing ? element("failure", "missing", "no run '" + o.run + "' for reference '" + o.reference + "'")
                       : element("error", "input", o.error));
      (missing ? f : e) += 1;
    } else {
      const CompareResult& r = *o.result;
      const double share = o.seconds / static_cast<double>(r.columns.size() + 1);
      testcase("coverage of " + r.key, share,
               r.coverage.empty() ? "" : element("failure", "coverage", r.coverage));
      f += r.coverage.empty() ? 0 : 1;
      for (const auto& c : r.columns) {
        std::string body;
        if (!c.pass) {
          body = element("failure", c.missing ? "missing" : "tolerance", failureWords(c, r.key));
          ++f;
        }
        body += "      <system-out>" + xmlEscape(columnNumbers(c, r.key)) + "</system-out>\n";
        testcase(c.name, share, body);
      }
      if (r.gridFailed) {
        testcase("same grid", 0, element("failure", "grid", r.notes.back()));
        ++f;
      }
    }
    std::string props = "    <properties>\n";
    props += "      <property name=\"run\" value=\"" + xmlEscape(o.run) + "\"/>\n";
    props += "      <property name=\"reference\" value=\"" + xmlEscape(o.reference) + "\"/>\n";
    if (o.result)
      for (const auto& note : o.result->notes) props += "      <property name=\"note\" value=\"" + xmlEscape(note) + "\"/>\n";
    props += "    </properties>\n";
    suites += "  <testsuite name=\"" + xmlEscape(o.scene) + "\" tests=\"" + std::to_string(n) + "\" failures=\"" +
              std::to_string(f) + "\" errors=\"" + std::to_string(e) + "\" skipped=\"0\" time=\"" +
              seconds3(o.seconds) + "\" timestamp=\"" + xmlEscape(o.timestamp) + "\">\n" + props + cases +
              "  </testsuite>\n";
    tests += n;
    failures += f;
    errors += e;
    total += o.seconds;
  }
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"mgdriver compare\" tests=\"" +
         std::to_string(tests) + "\" failures=\"" + std::to_string(failures) + "\" errors=\"" + std::to_string(errors) +
         "\" time=\"" + seconds3(total) + "\">\n" + suites + "</testsuites>\n";
}

std::string compareJson(const std::vector<CompareOutcome>& outcomes, int exitCode) {
  std::size_t passed = 0, errors = 0;
  double total = 0;
  std::string files;
  for (const auto& o : outcomes) {
    passed += o.pass() ? 1 : 0;
    errors += o.error.empty() ? 0 : 1;
    total += o.seconds;
    std::string f = "    {\"scene\": " + jsonQuoted(o.scene) + ", \"run\": " + jsonQuoted(o.run) +
                    ", \"reference\": " + jsonQuoted(o.reference) + ", \"status\": " + jsonQuoted(outcomeStatus(o)) +
                    ",\n     \"timestamp\": " + jsonQuoted(o.timestamp) + ", \"time_s\": " + jsonNumber(o.seconds) +
                    ", \"missing_run\": " + (o.missingRun ? "true" : "false") +
                    ", \"error\": " + (o.error.empty() ? "null" : jsonQuoted(o.error));
    if (o.result) {
      const CompareResult& r = *o.result;
      f += ",\n     \"key\": " + jsonQuoted(r.key) + ", \"key_direction\": \"" +
           (r.decreasing ? "decreasing" : "increasing") + "\", \"run_rows\": " + std::to_string(r.runRows) +
           ", \"reference_rows\": " + std::to_string(r.referenceRows) +
           ",\n     \"coverage\": {\"pass\": " + (r.coverage.empty() ? "true" : "false") +
           ", \"uncovered_reference_points\": " + std::to_string(r.uncovered) +
           ", \"message\": " + jsonQuoted(r.coverage) + "}, \"grid_failed\": " + (r.gridFailed ? "true" : "false") +
           ",\n     \"notes\": [";
      for (std::size_t i = 0; i < r.notes.size(); ++i) f += (i ? ", " : "") + jsonQuoted(r.notes[i]);
      f += "],\n     \"columns\": [";
      for (std::size_t i = 0; i < r.columns.size(); ++i) {
        const ColumnResult& c = r.columns[i];
        f += std::string(i ? "," : "") + "\n      {\"name\": " + jsonQuoted(c.name) + ", \"status\": \"" +
             (c.pass ? "pass" : "fail") + "\", \"missing\": " + (c.missing ? "true" : "false") +
             ", \"points\": " + std::to_string(c.points) + ", \"empty_both\": " + std::to_string(c.emptyBoth) +
             ", \"bad_cells\": " + std::to_string(c.badCells) + ", \"first_bad\": " +
             (c.firstBad.empty() ? "null" : jsonQuoted(c.firstBad)) + ", \"max_abs_error\": " + jsonNumber(c.maxAbsError) +
             ", \"max_abs_reference\": " + jsonNumber(c.maxAbsReference) + ", \"scaled_error\": " +
             jsonNumber(c.scaledError()) + ", \"rtol\": " + jsonNumber(c.tol.rtol) + ", \"atol\": " +
             jsonNumber(c.tol.atol) + ", \"allow_empty\": " + (c.tol.allowEmpty ? "true" : "false") +
             ", \"tolerance_from\": " + jsonQuoted(c.tol.from) + ", \"allowed\": " + jsonNumber(c.allowed) +
             ", \"error_over_tolerance\": " + jsonNumber(c.worstRatio) + ", \"worst\": " +
             (c.points > 0 ? "{\"key\": " + jsonNumber(c.worstKey) + ", \"a\": " + jsonNumber(c.worstA) +
                                 ", \"b\": " + jsonNumber(c.worstB) + "}"
                           : std::string("null")) +
             ", \"first_failure_key\": " + (c.firstFailKey ? jsonNumber(*c.firstFailKey) : "null") +
             ", \"message\": " + jsonQuoted(c.pass ? "" : failureWords(c, r.key)) + "}";
      }
      f += "]";
    }
    files += (files.empty() ? "\n" : ",\n") + f + "}";
  }
  return "{\n  \"schema\": \"mgdriver-compare-1\",\n  \"exit_code\": " + std::to_string(exitCode) +
         ",\n  \"pass\": " + (exitCode == 0 ? "true" : "false") + ",\n  \"summary\": {\"files\": " +
         std::to_string(outcomes.size()) + ", \"passed\": " + std::to_string(passed) + ", \"failed\": " +
         std::to_string(outcomes.size() - passed - errors) + ", \"errors\": " + std::to_string(errors) +
         ", \"time_s\": " + jsonNumber(total) + "},\n  \"files\": [" + files + "\n  ]\n}\n";
}

CompareOutcome outcomeOf(CompareResult result, const std::string& timestamp) {
  CompareOutcome o;
  o.scene = result.scene;
  o.run = result.fileA;
  o.reference = result.fileB;
  o.key = result.key;
  o.seconds = result.seconds;
  o.timestamp = timestamp;
  o.result = std::move(result);
  return o;
}

std::string utcTimestamp() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace mgd
