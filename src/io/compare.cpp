#include "mgd/io/compare.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <cstdio>
#include <limits>

#include "mgd/io/diagnostics.hpp"
#include "mgd/io/lexer.hpp"

namespace mgd {

namespace {


std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

std::string num(double v) { return fmt("%.9g", v); }
std::string err3(double v) { return fmt("%.3g", v); }

/// One column of one file as a curve: strictly increasing finite times, values without NaN.
struct Series {
  std::vector<double> t, v;
};

/// The time column's index, after checking the times (finite where present, non-decreasing).
std::size_t checkedTimeColumn(const CsvTable& tab, const std::string& name, const std::string& key) {
  const int it = tab.columnIndex(key);
  if (it < 0)
    throw InputError({name, 0}, key, "no time column in this file" + suggestion(key, tab.columns));
  const auto c = static_cast<std::size_t>(it);
  bool any = false;
  double last = 0;
  for (std::size_t r = 0; r < tab.rows.size(); ++r) {
    const double t = tab.rows[r][c];
    if (std::isnan(t)) continue;
    if (!std::isfinite(t))
      throw InputError({name, 0}, key, "non-finite time in data row " + std::to_string(r + 1));
    if (any && t < last)
      throw InputError({name, 0}, key,
                       "times must be non-decreasing, but data row " + std::to_string(r + 1) + " goes from " +
                           num(last) + " back to " + num(t));
    any = true;
    last = t;
  }
  if (!any) throw InputError({name, 0}, "", "no data rows with a time");
  return c;
}

/// The points of column col: rows with both a time and a value; a repeated time keeps its first point.
Series series(const CsvTable& tab, std::size_t timeCol, std::size_t col) {
  Series s;
  for (const auto& row : tab.rows) {
    const double t = row[timeCol], v = row[col];
    if (std::isnan(t) || std::isnan(v)) continue;
    if (!s.t.empty() && t == s.t.back()) continue;
    s.t.push_back(t);
    s.v.push_back(v);
  }
  return s;
}

/// The curve's value at time t by linear interpolation; nullopt outside its time range.
std::optional<double> interpolate(const Series& s, double t) {
  if (s.t.empty() || t < s.t.front() || t > s.t.back()) return std::nullopt;
  const auto hi = std::upper_bound(s.t.begin(), s.t.end(), t);
  const auto j = static_cast<std::size_t>(hi - s.t.begin()) - 1;  // s.t[j] <= t
  if (s.t[j] == t) return s.v[j];
  const double w = (t - s.t[j]) / (s.t[j + 1] - s.t[j]);
  return s.v[j] + w * (s.v[j + 1] - s.v[j]);
}

void checkTolerance(const ColumnTolerance& tol, const std::string& what) {
  auto ok = [](double x) { return std::isfinite(x) && x >= 0; };
  if (!ok(tol.rtol)) throw InputError({}, what, "rtol must be finite and >= 0, got " + num(tol.rtol));
  if (!ok(tol.atol)) throw InputError({}, what, "atol must be finite and >= 0, got " + num(tol.atol));
}

ColumnResult compareColumn(const std::string& name, const Series& a, const Series& b, const ColumnTolerance& tol) {
  ColumnResult r;
  r.name = name;
  r.tol = tol;
  constexpr double inf = std::numeric_limits<double>::infinity();
  constexpr double tiny = std::numeric_limits<double>::min();
  std::optional<double> firstUncovered;
  bool haveWorst = false;
  for (std::size_t k = 0; k < b.t.size(); ++k) {
    const double t = b.t[k], bv = b.v[k];
    const auto av = interpolate(a, t);
    if (!av) {
      ++r.uncovered;
      if (!firstUncovered) firstUncovered = t;
      if (!r.firstFailTime) r.firstFailTime = t;
      continue;
    }
    ++r.points;
    double err = 0, rel = 0, ratio = 0;
    bool ok = true;
    if (*av == bv) {
      // exact (also an identical infinity)
    } else if (!std::isfinite(*av) || !std::isfinite(bv)) {
      err = rel = ratio = inf;
      ok = false;
    } else {
      err = std::abs(*av - bv);
      const double allowed = tol.atol + tol.rtol * std::abs(bv);
      rel = err / std::max(std::abs(bv), tiny);
      ratio = allowed > 0 ? err / allowed : inf;
      ok = err <= allowed;
    }
    r.maxAbsError = std::max(r.maxAbsError, err);
    r.maxRelError = std::max(r.maxRelError, rel);
    r.maxAbsReference = std::max(r.maxAbsReference, std::abs(bv));
    if (!haveWorst || ratio > r.worstRatio) {
      haveWorst = true;
      r.worstTime = t;
      r.worstA = *av;
      r.worstB = bv;
      r.worstRatio = ratio;
    }
    if (!ok) {
      r.pass = false;
      if (!r.firstFailTime) r.firstFailTime = t;
    }
  }
  if (r.uncovered > 0) {
    r.pass = false;
    r.note = "A does not cover t = " + num(*firstUncovered) + " (" + std::to_string(r.uncovered) +
             " reference point" + (r.uncovered == 1 ? "" : "s") + " outside A's time range)";
  } else if (b.t.empty()) {
    r.note = "no reference values";
  }
  return r;
}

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

std::string failureMessage(const ColumnResult& c) {
  std::string m;
  if (c.points > 0 && c.worstRatio > 1)
    m = "|a - b| = " + err3(std::abs(c.worstA - c.worstB)) + " > atol + rtol*|b| at t = " + num(c.worstTime) +
        " (a = " + num(c.worstA) + ", b = " + num(c.worstB) + ", error/tolerance = " + err3(c.worstRatio) + ")";
  if (c.firstFailTime) m += std::string(m.empty() ? "" : "; ") + "first failure at t = " + num(*c.firstFailTime);
  if (!c.note.empty()) m += "; " + c.note;
  return m;
}

}  // namespace

CompareResult compareTables(const CsvTable& a, const std::string& nameA, const CsvTable& b,
                            const std::string& nameB, const CompareOptions& opt) {
  checkTolerance({opt.rtol, opt.atol}, "tolerance");
  for (const auto& [name, tol] : opt.perColumn) checkTolerance(tol, name);
  const std::size_t ta = checkedTimeColumn(a, nameA, opt.key);
  const std::size_t tb = checkedTimeColumn(b, nameB, opt.key);

  std::vector<std::string> names;
  if (opt.columns.empty()) {
    const std::set<std::string> inA(a.columns.begin(), a.columns.end());  // O(n log n) for wide headers
    std::set<std::string> taken;
    for (const auto& c : b.columns)
      if (c != opt.key && c != "segment" && inA.count(c) && taken.insert(c).second) names.push_back(c);
    if (names.empty())
      throw InputError({nameB, 0}, "", "no columns besides the key column in common with '" + nameA + "'");
  } else {
    for (const auto& c : opt.columns) {
      if (a.columnIndex(c) < 0)
        throw InputError({nameA, 0}, c, "no such column in this file" + suggestion(c, a.columns));
      if (b.columnIndex(c) < 0)
        throw InputError({nameB, 0}, c, "no such column in this file" + suggestion(c, b.columns));
      if (std::find(names.begin(), names.end(), c) == names.end()) names.push_back(c);
    }
  }
  for (const auto& entry : opt.perColumn)
    if (std::find(names.begin(), names.end(), entry.first) == names.end())
      throw InputError({}, entry.first, "tolerance given for a column that is not compared" +
                                            suggestion(entry.first, names));

  CompareResult res;
  res.fileA = nameA;
  res.fileB = nameB;
  for (const auto& name : names) {
    const auto ca = static_cast<std::size_t>(a.columnIndex(name));
    const auto cb = static_cast<std::size_t>(b.columnIndex(name));
    const auto over = opt.perColumn.find(name);
    const ColumnTolerance tol = over != opt.perColumn.end() ? over->second : ColumnTolerance{opt.rtol, opt.atol};
    res.columns.push_back(compareColumn(name, series(a, ta, ca), series(b, tb, cb), tol));
    res.pass = res.pass && res.columns.back().pass;
  }
  return res;
}

CompareResult compareFiles(const std::string& fileA, const std::string& fileB, const CompareOptions& opt) {
  const CsvTable a = parseCsv(readTextFile(fileA), fileA);
  const CsvTable b = parseCsv(readTextFile(fileB), fileB);
  return compareTables(a, fileA, b, fileB, opt);
}

std::string compareReport(const CompareResult& result) {
  std::size_t width = 0;
  for (const auto& c : result.columns) width = std::max(width, c.name.size());
  std::string out;
  std::size_t failed = 0;
  char buf[160];
  for (const auto& c : result.columns) {
    if (!c.pass) ++failed;
    std::snprintf(buf, sizeof buf, "%s  %-*s  n=%-6zu max abs %-9s max rel %-9s scaled %-9s", c.pass ? "PASS" : "FAIL",
                  static_cast<int>(width), c.name.c_str(), c.points, err3(c.maxAbsError).c_str(),
                  err3(c.maxRelError).c_str(), err3(c.scaledError()).c_str());
    out += buf;
    if (c.points > 0)
      out += " worst t=" + num(c.worstTime) + " (a=" + num(c.worstA) + ", b=" + num(c.worstB) +
             ", err/tol=" + err3(c.worstRatio) + ")";
    if (c.firstFailTime) out += "; first failure t=" + num(*c.firstFailTime);
    if (!c.note.empty()) out += "; " + c.note;
    out += '\n';
  }
  out += "compare: " + std::to_string(result.columns.size()) + " column" +
         (result.columns.size() == 1 ? "" : "s") + ", " + std::to_string(failed) + " failed\n";
  return out;
}

std::string compareJUnit(const CompareResult& result) {
  std::size_t failed = 0;
  for (const auto& c : result.columns)
    if (!c.pass) ++failed;
  std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<testsuite name=\"mgdriver compare\" tests=\"" + std::to_string(result.columns.size()) +
         "\" failures=\"" + std::to_string(failed) + "\" errors=\"0\" skipped=\"0\">\n";
  const std::string cls = xmlEscape(result.fileB);
  for (const auto& c : result.columns) {
    out += "  <testcase name=\"" + xmlEscape(c.name) + "\" classname=\"" + cls + "\"";
    if (c.pass) {
      out += "/>\n";
      continue;
    }
    out += ">\n    <failure message=\"" + xmlEscape(failureMessage(c)) + "\" type=\"tolerance\">" +
           xmlEscape(result.fileA + " vs reference " + result.fileB + ": " + std::to_string(c.points) +
                     " points, max abs error " + err3(c.maxAbsError) + ", max rel error " +
                     err3(c.maxRelError) + ", rtol " + err3(c.tol.rtol) + ", atol " + err3(c.tol.atol)) +
           "</failure>\n  </testcase>\n";
  }
  out += "</testsuite>\n";
  return out;
}

void writeCompareJUnit(const std::string& path, const CompareResult& result) {
  writeFileAtomically(path, compareJUnit(result));
}

}  // namespace mgd
