// Curve comparison (mgdriver compare): A interpolated linearly onto the reference's times, the
// tolerance |a - b| <= atol + rtol |b| per column, coverage failures, skipped empty cells, input
// errors naming the file and column, and the text and JUnit reports.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include <unistd.h>

#include "mgd/io/compare.hpp"
#include "mgd/io/csv.hpp"
#include "mgd/diagnostics.hpp"
#include "mgd/io/lexer.hpp"

namespace {

using mgd::CompareOptions;
using mgd::CompareResult;
using mgd::CsvTable;

const double kNaN = std::numeric_limits<double>::quiet_NaN();

/// A table with t_s and the named columns, sampled at times ts.
CsvTable makeTable(const std::vector<double>& ts, const std::vector<std::string>& names,
                   const std::vector<std::function<double(double)>>& fs) {
  CsvTable t;
  t.columns.push_back("t_s");
  for (const auto& n : names) t.columns.push_back(n);
  for (const double x : ts) {
    std::vector<double> row{x};
    for (const auto& f : fs) row.push_back(f(x));
    t.rows.push_back(row);
  }
  return t;
}

std::vector<double> grid(double t0, double t1, int n) {
  std::vector<double> ts;
  for (int i = 0; i <= n; ++i) ts.push_back(t0 + (t1 - t0) * i / n);
  return ts;
}

const mgd::ColumnResult& column(const CompareResult& r, const std::string& name) {
  for (const auto& c : r.columns)
    if (c.name == name) return c;
  throw std::runtime_error("no column " + name);
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

/// Calls f, expecting an InputError; returns its message.
template <class F>
std::string inputError(F f) {
  try {
    f();
  } catch (const mgd::InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return {};
}

double sq(double x) { return x * x; }

TEST(Compare, IdenticalTablesPassWithZeroError) {
  const auto t = makeTable(grid(0, 1, 20), {"p_MPa", "T_K", "segment"},
                           {[](double x) { return 3 * x - 1; }, [](double x) { return 300 + sq(x); },
                            [](double) { return 1.0; }});
  const auto r = mgd::compareTables(t, "a.csv", t, "b.csv", {});
  EXPECT_TRUE(r.pass);
  ASSERT_EQ(r.columns.size(), 2u);  // t_s and segment are not compared by default
  EXPECT_EQ(r.columns[0].name, "p_MPa");
  EXPECT_EQ(r.columns[1].name, "T_K");
  for (const auto& c : r.columns) {
    EXPECT_TRUE(c.pass);
    EXPECT_EQ(c.points, 21u);
    EXPECT_EQ(c.maxAbsError, 0.0);
    EXPECT_EQ(c.scaledError(), 0.0);
    EXPECT_EQ(c.worstRatio, 0.0);
    EXPECT_FALSE(c.firstFailKey.has_value());
  }
  const std::string rep = mgd::compareReport(r);
  EXPECT_NE(rep.find("compare b: 2 columns, 0 failed (a.csv vs b.csv)"), std::string::npos) << rep;
}

TEST(Compare, PerturbedColumnFailsWithFirstFailingTimeAndWorstPoint) {
  const auto ts = grid(0, 1, 10);  // t = 0, 0.1, ..., 1
  const auto b = makeTable(ts, {"p_MPa", "T_K"}, {[](double x) { return 10 + x; }, [](double x) { return 300 + x; }});
  auto a = b;
  a.rows[3][1] += 1e-3;  // t = 0.3: small excess
  a.rows[7][1] -= 5e-3;  // t = 0.7: the worst
  a.rows[5][1] += 1e-9;  // t = 0.5: within rtol 1e-6 * max|b| = 1.1e-5
  CompareOptions opt;
  opt.rtol = 1e-6;
  opt.atol = 0;
  const auto r = mgd::compareTables(a, "a.csv", b, "b.csv", opt);
  EXPECT_FALSE(r.pass);
  const auto& p = column(r, "p_MPa");
  EXPECT_FALSE(p.pass);
  ASSERT_TRUE(p.firstFailKey.has_value());
  EXPECT_DOUBLE_EQ(*p.firstFailKey, ts[3]);
  EXPECT_DOUBLE_EQ(p.worstKey, ts[7]);
  EXPECT_DOUBLE_EQ(p.worstB, 10.7);
  EXPECT_NEAR(p.worstA, 10.7 - 5e-3, 1e-12);
  EXPECT_NEAR(p.maxAbsError, 5e-3, 1e-12);
  EXPECT_NEAR(p.scaledError(), 5e-3 / 11, 1e-12);  // relative to the column's range, max|b| = 11
  EXPECT_NEAR(p.allowed, 1.1e-5, 1e-15);
  EXPECT_NEAR(p.worstRatio, 5e-3 / 1.1e-5, 1e-6);
  EXPECT_TRUE(column(r, "T_K").pass);
  const std::string rep = mgd::compareReport(r);
  EXPECT_NE(rep.find("compare b: 2 columns, 1 failed"), std::string::npos) << rep;
  EXPECT_NE(rep.find("FAIL  p_MPa"), std::string::npos) << rep;
  EXPECT_NE(rep.find("PASS  T_K  "), std::string::npos) << rep;  // names padded to one width
  EXPECT_NE(rep.find("first failure t_s=0.3"), std::string::npos) << rep;
}

TEST(Compare, LinearInterpolationIsExactToRoundOff) {
  const auto f = [](double x) { return 2.5 * x - 0.75; };
  const auto a = makeTable(grid(0, 1, 1000), {"y"}, {f});
  std::vector<double> coarse;
  for (int k = 0; k <= 12; ++k) coarse.push_back(0.0007 + 0.0769 * k);  // mostly between A's times
  const auto b = makeTable(coarse, {"y"}, {f});
  CompareOptions opt;
  opt.rtol = 0;
  opt.atol = 1e-13;
  const auto r = mgd::compareTables(a, "fine.csv", b, "coarse.csv", opt);
  EXPECT_TRUE(r.pass) << mgd::compareReport(r);
  EXPECT_EQ(column(r, "y").points, coarse.size());
  EXPECT_LT(column(r, "y").maxAbsError, 1e-14);
}

TEST(Compare, QuadraticInterpolationErrorMatchesTheLinearBound) {
  // f = 3 t^2, f'' = 6: linear interpolation on spacing h errs by at most h^2/8 |f''|, reached at the
  // middle of an interval.  Reference times are midpoints (the bound) and a few quarter points.
  const int n = 100;
  const double h = 1.0 / n;
  const auto f = [](double x) { return 3 * x * x; };
  const auto a = makeTable(grid(0, 1, n), {"q"}, {f});
  std::vector<double> ref;
  for (int k = 0; k < n; k += 7) ref.push_back((k + 0.5) * h);
  for (int k = 3; k < n; k += 11) ref.push_back((k + 0.25) * h);
  std::sort(ref.begin(), ref.end());
  const auto b = makeTable(ref, {"q"}, {f});
  const double bound = h * h / 8 * 6;
  CompareOptions opt;
  opt.rtol = 0;
  opt.atol = 1.5 * bound;
  const auto r = mgd::compareTables(a, "fine.csv", b, "ref.csv", opt);
  const auto& q = column(r, "q");
  EXPECT_TRUE(q.pass);
  EXPECT_LE(q.maxAbsError, bound * (1 + 1e-6));
  EXPECT_GE(q.maxAbsError, bound * (1 - 1e-6));
  EXPECT_GT(q.worstA, q.worstB);  // chords lie above a convex function
  // With a tolerance below the bound the midpoints fail, the quarter points (3/4 of it) do not.
  opt.atol = 0.9 * bound;
  const auto r2 = mgd::compareTables(a, "fine.csv", b, "ref.csv", opt);
  EXPECT_FALSE(r2.pass);
  ASSERT_TRUE(column(r2, "q").firstFailKey.has_value());
  EXPECT_DOUBLE_EQ(*column(r2, "q").firstFailKey, 0.5 * h);
}

TEST(Compare, CriterionIsRelativeToTheColumnsRange) {
  // A column through zero: pointwise |a - b| <= rtol |b| fails at b = 0; the range criterion does not.
  const auto ts = grid(-1, 1, 20);
  const auto b = makeTable(ts, {"sxx_MPa"}, {[](double t) { return 100 * t; }});
  auto a = b;
  for (auto& row : a.rows) row[1] += 5e-4;
  CompareOptions opt;
  opt.rtol = 1e-5;  // allowed 1e-5 * 100 = 1e-3
  opt.atol = 0;
  auto r = mgd::compareTables(a, "a", b, "b", opt);
  EXPECT_TRUE(r.pass) << mgd::compareReport(r);
  EXPECT_DOUBLE_EQ(column(r, "sxx_MPa").maxAbsReference, 100.0);
  EXPECT_NEAR(column(r, "sxx_MPa").worstRatio, 0.5, 1e-9);
  opt.rtol = 4e-6;  // allowed 4e-4 < 5e-4
  r = mgd::compareTables(a, "a", b, "b", opt);
  EXPECT_FALSE(r.pass);
  // A reference that is identically 0: the error is shown as it is, never as 1e303.
  const auto zero = makeTable(ts, {"syy_MPa"}, {[](double) { return 0.0; }});
  auto off = zero;
  for (auto& row : off.rows) row[1] = 1e-3;
  r = mgd::compareTables(off, "a", zero, "b", opt);
  EXPECT_DOUBLE_EQ(column(r, "syy_MPa").scaledError(), 1e-3);
  const std::string rep = mgd::compareReport(r);
  EXPECT_EQ(rep.find("e+30"), std::string::npos) << rep;
  EXPECT_NE(rep.find("scaled 0.001"), std::string::npos) << rep;
}

TEST(Compare, DefaultsFollowTheUnits) {
  EXPECT_EQ(mgd::defaultTolerance("sxx_MPa").atol, 1e-4);
  EXPECT_EQ(mgd::defaultTolerance("T_K").atol, 1e-4);
  EXPECT_EQ(mgd::defaultTolerance("U_J_kg").atol, 1e-3);
  EXPECT_EQ(mgd::defaultTolerance("phi_J_kg").from, "default (J/kg)");
  for (const char* strain : {"F11", "F32", "J", "eta", "alpha"}) {
    EXPECT_EQ(mgd::defaultTolerance(strain).atol, 1e-9) << strain;
    EXPECT_EQ(mgd::defaultTolerance(strain).from, "default (strain)") << strain;
  }
  EXPECT_EQ(mgd::defaultTolerance("F41").from, "default");
  EXPECT_TRUE(mgd::defaultTolerance("Us_m_s").allowEmpty);
  EXPECT_FALSE(mgd::defaultTolerance("T_K").allowEmpty);
  for (const char* c : {"sxx_MPa", "T_K", "U_J_kg", "J", "up_m_s", "other"})
    EXPECT_EQ(mgd::defaultTolerance(c).rtol, 1e-5) << c;
  // Without options a compared column gets its unit's default.
  const auto t = makeTable({0, 1}, {"p_MPa", "T_K"}, {[](double s) { return s; }, [](double s) { return 300 + s; }});
  const auto r = mgd::compareTables(t, "a", t, "b", {});
  EXPECT_EQ(column(r, "p_MPa").tol.from, "default (MPa)");
  EXPECT_NEAR(column(r, "T_K").allowed, 1e-4 + 1e-5 * 301, 1e-15);
}

TEST(Compare, ToleranceFileWildcardsOverridesAndErrors) {
  EXPECT_TRUE(mgd::wildcardMatch("*_MPa", "sxx_MPa"));
  EXPECT_TRUE(mgd::wildcardMatch("copper_*_1e?", "copper_uniaxial_strain_1e3"));
  EXPECT_FALSE(mgd::wildcardMatch("*_MPa", "sxx_MPa2"));
  EXPECT_FALSE(mgd::wildcardMatch("F1?", "F1"));
  const std::string text =
      "\xEF\xBB\xBF# comment\n"
      "*        *_MPa  rtol=1e-3 atol=0.5\n"
      "\n"
      "scene_a  p_MPa  atol=2   # only atol: rtol stays 1e-3\n"
      "*        T_K    rtol=0 empty=allow\n"
      "*        nope   rtol=1\n";  // a column no table has: ignored
  const auto entries = mgd::parseToleranceFile(text, "tol.txt");
  ASSERT_EQ(entries.size(), 4u);
  EXPECT_EQ(entries[1].loc.line, 4);
  const auto t = makeTable({0, 1}, {"p_MPa", "sxx_MPa", "T_K"},
                           {[](double s) { return s; }, [](double s) { return s; }, [](double s) { return 300 + s; }});
  CompareOptions opt;
  opt.tolerances = entries;
  opt.scene = "scene_a";
  auto r = mgd::compareTables(t, "a", t, "b", opt);
  EXPECT_EQ(column(r, "p_MPa").tol.rtol, 1e-3);
  EXPECT_EQ(column(r, "p_MPa").tol.atol, 2.0);
  EXPECT_EQ(column(r, "p_MPa").tol.from, "tol.txt:4");
  EXPECT_EQ(column(r, "sxx_MPa").tol.atol, 0.5);
  EXPECT_EQ(column(r, "T_K").tol.rtol, 0.0);
  EXPECT_TRUE(column(r, "T_K").tol.allowEmpty);
  EXPECT_EQ(column(r, "T_K").tol.atol, 1e-4);  // the default's, not set by the file
  opt.scene = "scene_b";  // the scene_a line does not apply
  r = mgd::compareTables(t, "a", t, "b", opt);
  EXPECT_EQ(column(r, "p_MPa").tol.atol, 0.5);
  // A later entry (the command line's --tol) overrides the file.
  mgd::ToleranceEntry cli;
  cli.column = "p_MPa";
  cli.rtol = 0.25;
  cli.loc = {"--tol p_MPa=0.25", 0};
  opt.tolerances.push_back(cli);
  r = mgd::compareTables(t, "a", t, "b", opt);
  EXPECT_EQ(column(r, "p_MPa").tol.rtol, 0.25);
  EXPECT_EQ(column(r, "p_MPa").tol.from, "--tol p_MPa=0.25");
  // Errors name the file and line.
  std::string msg = inputError([] { mgd::parseToleranceFile("* x rtol=1\n* x atol=2\n", "t.txt"); });
  EXPECT_EQ(msg.rfind("t.txt:2:", 0), 0u) << msg;
  EXPECT_NE(msg.find("repeats the entry of line 1"), std::string::npos) << msg;
  msg = inputError([] { mgd::parseToleranceFile("\n* x rtl=1\n", "t.txt"); });
  EXPECT_EQ(msg.rfind("t.txt:2:", 0), 0u) << msg;
  EXPECT_NE(msg.find("did you mean 'rtol'"), std::string::npos) << msg;
  msg = inputError([] { mgd::parseToleranceFile("* x rtol=-1\n", "t.txt"); });
  EXPECT_NE(msg.find(">= 0"), std::string::npos) << msg;
  msg = inputError([] { mgd::parseToleranceFile("* x\n", "t.txt"); });
  EXPECT_NE(msg.find("expected SCENE COLUMN"), std::string::npos) << msg;
  EXPECT_THROW(mgd::parseToleranceFile("* x empty=yes\n", "t.txt"), mgd::InputError);
}

TEST(Compare, AColumnMissingFromTheRunFailsAndColumnsNarrow) {
  const std::vector<double> ts{0, 1};
  const auto b = makeTable(ts, {"sxx_MPa", "T_K"}, {[](double t) { return t; }, [](double t) { return 300 + t; }});
  const auto a = makeTable(ts, {"sxx_MPa", "q_J_kg"}, {[](double t) { return t; }, [](double t) { return t; }});
  auto r = mgd::compareTables(a, "a.csv", b, "b.csv", {});
  EXPECT_FALSE(r.pass);
  ASSERT_EQ(r.columns.size(), 2u);
  EXPECT_TRUE(column(r, "T_K").missing);
  EXPECT_FALSE(column(r, "T_K").pass);
  EXPECT_TRUE(column(r, "sxx_MPa").pass);
  const std::string rep = mgd::compareReport(r);
  EXPECT_NE(rep.find("FAIL  T_K      missing from the run"), std::string::npos) << rep;
  EXPECT_NE(rep.find("in the run but not in the reference (not compared): q_J_kg"), std::string::npos) << rep;
  EXPECT_NE(mgd::compareJUnit({mgd::outcomeOf(r, "2024-01-01T00:00:00Z")}).find("type=\"missing\""), std::string::npos);
  // --columns narrows: the run's missing T_K is not asked for.
  CompareOptions opt;
  opt.columns = {"sxx_MPa"};
  r = mgd::compareTables(a, "a.csv", b, "b.csv", opt);
  EXPECT_TRUE(r.pass);
  ASSERT_EQ(r.columns.size(), 1u);
  opt.columns = {"sxx_MPA"};  // misspelt: the reference named, with a suggestion
  std::string msg = inputError([&] { mgd::compareTables(a, "a.csv", b, "b.csv", opt); });
  EXPECT_EQ(msg.rfind("b.csv", 0), 0u) << msg;
  EXPECT_NE(msg.find("did you mean 'sxx_MPa'"), std::string::npos) << msg;
  opt.columns = {"q_J_kg"};  // in the run only: not a reference column
  msg = inputError([&] { mgd::compareTables(a, "a.csv", b, "b.csv", opt); });
  EXPECT_EQ(msg.rfind("b.csv", 0), 0u) << msg;
  opt.columns = {"T_K"};  // in the reference only: a failure
  EXPECT_FALSE(mgd::compareTables(a, "a.csv", b, "b.csv", opt).pass);
}

TEST(Compare, EmptyAndNonFiniteCellsFail) {
  const auto ts = grid(0, 2e-4, 200);
  const auto b = makeTable(ts, {"T_K", "p_MPa"}, {[](double t) { return 300 + 1e5 * t; }, [](double t) { return t; }});
  auto a = b;
  for (std::size_t r = 1; r < a.rows.size(); r += 2) a.rows[r][1] = kNaN;  // T_K = nan in 100 of 201 rows
  auto r = mgd::compareTables(a, "run.csv", b, "ref.csv", {});
  EXPECT_FALSE(r.pass);
  const auto& T = column(r, "T_K");
  EXPECT_FALSE(T.pass);
  EXPECT_EQ(T.badCells, 100u);
  EXPECT_EQ(T.points, 101u);
  EXPECT_EQ(T.firstBad, "run line 3 (t_s = 1e-06): empty or NaN");
  ASSERT_TRUE(T.firstFailKey.has_value());
  EXPECT_DOUBLE_EQ(*T.firstFailKey, 1e-6);
  EXPECT_TRUE(column(r, "p_MPa").pass);
  EXPECT_NE(mgd::compareReport(r).find("100 bad cells"), std::string::npos);
  // An infinity fails even where the other file has the same one.
  a = b;
  a.rows[7][2] = std::numeric_limits<double>::infinity();
  auto bInf = b;
  bInf.rows[7][2] = a.rows[7][2];
  r = mgd::compareTables(a, "run.csv", bInf, "ref.csv", {});
  EXPECT_EQ(column(r, "p_MPa").badCells, 2u);
  // A NaN in the reference fails (it used to be skipped: n = 200, PASS).
  auto bNaN = b;
  bNaN.rows[10][1] = kNaN;
  r = mgd::compareTables(b, "run.csv", bNaN, "ref.csv", {});
  EXPECT_FALSE(column(r, "T_K").pass);
  EXPECT_NE(column(r, "T_K").firstBad.find("reference line 12"), std::string::npos) << column(r, "T_K").firstBad;
  // An all-empty column is bad cells, not a coverage failure.
  auto allNaN = b;
  for (auto& row : allNaN.rows) row[1] = kNaN;
  r = mgd::compareTables(allNaN, "run.csv", b, "ref.csv", {});
  EXPECT_EQ(column(r, "T_K").badCells, 201u);
  EXPECT_TRUE(r.coverage.empty()) << r.coverage;
  // Allowed empties (Us_m_s, set on shock rows only, by default): empty in both matches; a value in one
  // file and none in the other fails.
  auto sb = makeTable(ts, {"Us_m_s"}, {[](double) { return kNaN; }});
  sb.rows[50][1] = 5440;
  auto sa = sb;
  r = mgd::compareTables(sa, "run.csv", sb, "ref.csv", {});
  EXPECT_TRUE(r.pass) << mgd::compareReport(r);
  EXPECT_EQ(column(r, "Us_m_s").emptyBoth, 200u);
  EXPECT_EQ(column(r, "Us_m_s").points, 1u);
  sa.rows[50][1] = kNaN;
  r = mgd::compareTables(sa, "run.csv", sb, "ref.csv", {});
  EXPECT_FALSE(r.pass);
  EXPECT_NE(column(r, "Us_m_s").firstBad.find("the run has no value at t_s = 5e-05"), std::string::npos)
      << column(r, "Us_m_s").firstBad;
}

TEST(Compare, TheRunMustCoverTheReferencesKeyRange) {
  const auto f = [](double t) { return 2e4 * t; };
  const auto b = makeTable(grid(0, 1e-4, 10), {"x"}, {f});
  // Twice as long: passes, and the unchecked half is reported.
  auto r = mgd::compareTables(makeTable(grid(0, 2e-4, 20), {"x"}, {f}), "a.csv", b, "b.csv", {});
  EXPECT_TRUE(r.pass);
  ASSERT_FALSE(r.notes.empty());
  EXPECT_NE(mgd::compareReport(r).find("the run goes on past the reference: 10 rows with t_s from 0.00011 to 0.0002 "
                                       "not checked"),
            std::string::npos)
      << mgd::compareReport(r);
  // Ending 1e-14 short (1e-10 of the span): within the key tolerance, the last row stands for the point.
  auto shortA = makeTable(grid(0, 1e-4, 10), {"x"}, {f});
  shortA.rows.back()[0] -= 1e-14;
  r = mgd::compareTables(shortA, "a.csv", b, "b.csv", {});
  EXPECT_TRUE(r.pass) << mgd::compareReport(r);
  EXPECT_EQ(column(r, "x").points, 11u);
  // 1e-12 short (1e-8 of the span): not covered, said so in the file's own words; a wider tolerance passes.
  shortA.rows.back()[0] = 1e-4 - 1e-12;
  r = mgd::compareTables(shortA, "a.csv", b, "b.csv", {});
  EXPECT_FALSE(r.pass);
  EXPECT_EQ(r.uncovered, 1u);
  EXPECT_NE(r.coverage.find("the run covers t_s from 0 to 9.9999999e-05, the reference from 0 to 0.0001: 1 reference "
                            "point beyond the run"),
            std::string::npos)
      << r.coverage;
  CompareOptions opt;
  opt.keyTolerance = 1e-7;
  EXPECT_TRUE(mgd::compareTables(shortA, "a.csv", b, "b.csv", opt).pass);
  // Starting late: the early reference points are not covered (never extrapolated, even where linear).
  r = mgd::compareTables(makeTable(grid(2e-5, 1e-4, 8), {"x"}, {f}), "a.csv", b, "b.csv", {});
  EXPECT_FALSE(r.pass);
  EXPECT_EQ(r.uncovered, 2u);
  const std::string xml = mgd::compareJUnit({mgd::outcomeOf(r, "2024-01-01T00:00:00Z")});
  EXPECT_NE(xml.find("<testcase name=\"coverage of t_s\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("type=\"coverage\""), std::string::npos) << xml;
}

TEST(Compare, AnyMonotoneKeyIncreasingOrDecreasing) {
  // F11 decreasing in compression: the reference as a function of F11, the run on another grid.
  const auto stress = [](double f11) { return -1e4 * (1 - f11); };
  CsvTable b, a;
  b.columns = a.columns = {"t_s", "F11", "sxx_MPa"};
  for (int i = 0; i <= 10; ++i) b.rows.push_back({i * 1e-5, 1 - 0.01 * i, stress(1 - 0.01 * i)});
  for (int i = 0; i <= 40; ++i) a.rows.push_back({i * 2.5e-6, 1 - 0.0025 * i, stress(1 - 0.0025 * i)});
  CompareOptions opt;
  opt.key = "F11";
  auto r = mgd::compareTables(a, "a.csv", b, "b.csv", opt);
  EXPECT_TRUE(r.pass) << mgd::compareReport(r);
  EXPECT_TRUE(r.decreasing);
  EXPECT_EQ(column(r, "sxx_MPa").points, 11u);
  a.rows[20][2] += 1;  // F11 = 0.95
  r = mgd::compareTables(a, "a.csv", b, "b.csv", opt);
  EXPECT_FALSE(r.pass);
  EXPECT_DOUBLE_EQ(*column(r, "sxx_MPa").firstFailKey, 0.95);
  EXPECT_NE(mgd::compareReport(r).find("worst F11=0.95"), std::string::npos) << mgd::compareReport(r);
  // The run against the reference's direction, or turning back: input errors naming file and line.
  CsvTable up = a;
  std::reverse(up.rows.begin(), up.rows.end());
  std::string msg = inputError([&] { mgd::compareTables(up, "a.csv", b, "b.csv", opt); });
  EXPECT_EQ(msg.rfind("a.csv:3:", 0), 0u) << msg;
  EXPECT_NE(msg.find("decreasing, as the reference's"), std::string::npos) << msg;
  CsvTable back = b;
  back.rows[5][1] = 1.2;
  msg = inputError([&] { mgd::compareTables(a, "a.csv", back, "b.csv", opt); });
  EXPECT_EQ(msg.rfind("b.csv:7:", 0), 0u) << msg;
  CsvTable hole = a;
  hole.rows[3][1] = kNaN;
  msg = inputError([&] { mgd::compareTables(hole, "a.csv", b, "b.csv", opt); });
  EXPECT_EQ(msg.rfind("a.csv:5:", 0), 0u) << msg;
  EXPECT_NE(msg.find("empty or NaN key cell"), std::string::npos) << msg;
  opt.key = "ts";
  msg = inputError([&] { mgd::compareTables(a, "a.csv", b, "b.csv", opt); });
  EXPECT_NE(msg.find("did you mean 't_s'"), std::string::npos) << msg;
  // A repeated key keeps its first row.
  CsvTable rep = makeTable({0, 1, 1, 2}, {"x"}, {[](double t) { return t; }});
  rep.rows[2][1] = 99;
  EXPECT_TRUE(mgd::compareTables(rep, "a.csv", makeTable({0, 1, 2}, {"x"}, {[](double t) { return t; }}), "b.csv", {}).pass);
}

TEST(Compare, DifferingGridsAreNotedAndCanBeRefused) {
  const auto f = [](double t) { return 3 * t; };
  const auto b = makeTable(grid(0, 1, 10), {"x"}, {f});
  auto r = mgd::compareTables(b, "a.csv", b, "b.csv", {});
  EXPECT_TRUE(r.notes.empty());
  const auto fine = makeTable(grid(0, 1, 40), {"x"}, {f});
  r = mgd::compareTables(fine, "a.csv", b, "b.csv", {});
  EXPECT_TRUE(r.pass);
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_NE(r.notes[0].find("the grids differ: 0 of 11 reference points fall between run rows"), std::string::npos)
      << r.notes[0];
  const auto other = makeTable(grid(0, 1, 7), {"x"}, {f});
  r = mgd::compareTables(other, "a.csv", b, "b.csv", {});
  EXPECT_TRUE(r.pass);
  EXPECT_NE(r.notes.at(0).find("9 of 11 reference points fall between run rows (interpolated linearly)"),
            std::string::npos)
      << r.notes[0];
  CompareOptions opt;
  opt.sameGrid = true;
  EXPECT_TRUE(mgd::compareTables(b, "a.csv", b, "b.csv", opt).pass);
  r = mgd::compareTables(fine, "a.csv", b, "b.csv", opt);
  EXPECT_FALSE(r.pass);
  EXPECT_TRUE(r.gridFailed);
  EXPECT_NE(mgd::compareReport(r).find("grids differ (a.csv vs b.csv)"), std::string::npos) << mgd::compareReport(r);
}

namespace fs = std::filesystem;

struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& name)
      : path(fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  std::string file(const std::string& name, const std::string& text) const {
    const std::string p = (path / name).string();
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
};

TEST(Compare, FilesAreStreamedWithBomCrlfAndClearErrors) {
  const TempDir dir("mgd_compare_files");
  const std::string fa = dir.file("a.csv", "\xEF\xBB\xBFt_s,p_MPa,T_K,segment\r\n0,1,300,1\r\n1,2,301,1\r\n2,3.5,302,2\r\n");
  const std::string fb = dir.file("b.csv", "t_s,T_K,p_MPa\n0.5,300.5,1.5\n1.5,301.5,2.75\n");
  const auto r = mgd::compareFiles(fa, fb, {});
  EXPECT_TRUE(r.pass) << mgd::compareReport(r);
  EXPECT_EQ(r.scene, "b");
  EXPECT_EQ(r.runRows, 3u);
  ASSERT_EQ(r.columns.size(), 2u);
  EXPECT_EQ(r.columns[0].name, "T_K");  // the reference's order
  // The same numbers as from tables in memory.
  const auto t = mgd::compareTables(mgd::parseCsv(mgd::readTextFile(fa), fa), fa, mgd::parseCsv(mgd::readTextFile(fb), fb),
                                    fb, {});
  EXPECT_EQ(t.columns[1].maxAbsError, r.columns[1].maxAbsError);
  // A bad row names the file and line; a folder given as a file is said to be one.
  const std::string bad = dir.file("bad.csv", "t_s,T_K\n0,300\n1,x\n");
  std::string msg = inputError([&] { mgd::compareFiles(bad, fb, {}); });
  EXPECT_EQ(msg.rfind(bad + ":3:", 0), 0u) << msg;
  msg = inputError([&] { mgd::compareFiles(dir.path.string(), fb, {}); });
  EXPECT_NE(msg.find("is a folder"), std::string::npos) << msg;
  msg = inputError([&] { mgd::compareFiles(fa, dir.path.string(), {}); });
  EXPECT_NE(msg.find("is a folder"), std::string::npos) << msg;
  msg = inputError([&] { mgd::compareFiles(dir.file("h.csv", "t_s,T_K\n"), fb, {}); });
  EXPECT_NE(msg.find("no data rows"), std::string::npos) << msg;
  msg = inputError([&] { mgd::compareFiles((dir.path / "none.csv").string(), fb, {}); });
  EXPECT_NE(msg.find("none.csv"), std::string::npos) << msg;
}

TEST(Compare, ReaderMatchesParseCsv) {
  const TempDir dir("mgd_csv_reader");
  std::string text = "t_s, x ,y\n\n";
  for (int i = 0; i < 5000; ++i) text += std::to_string(i) + ",+" + std::to_string(i % 7) + "e-3,\t0x1p3 \n";
  text += "5000,1e400,";  // no final newline; an overflow reads as inf, as strtod; a last empty cell
  const std::string path = dir.file("r.csv", text);
  const auto table = mgd::parseCsv(text, path);
  mgd::CsvReader reader(path);
  EXPECT_EQ(reader.columns(), table.columns);
  EXPECT_EQ(reader.columns()[1], "x");
  std::vector<double> row;
  std::size_t n = 0;
  while (reader.next(row)) {
    ASSERT_LT(n, table.rows.size());
    for (std::size_t c = 0; c < row.size(); ++c)
      EXPECT_TRUE(row[c] == table.rows[n][c] || (std::isnan(row[c]) && std::isnan(table.rows[n][c])));
    ++n;
  }
  EXPECT_EQ(n, 5001u);
  EXPECT_EQ(reader.line(), 5003);  // a header, a blank line, 5001 rows
  EXPECT_EQ(table.rows[10][2], 8.0);
  EXPECT_TRUE(std::isinf(table.rows.back()[1]));
  EXPECT_TRUE(std::isnan(table.rows.back()[2]));
}

TEST(Compare, FolderPairsByNameAndByManifest) {
  const TempDir dir("mgd_compare_pairs");
  fs::create_directories(dir.path / "runs");
  fs::create_directories(dir.path / "ref");
  const std::string t = "t_s,x\n0,1\n1,2\n";
  dir.file("runs/s1.csv", t);
  dir.file("runs/extra.csv", t);
  dir.file("ref/s1.csv", t);
  dir.file("ref/s2.csv", t);
  std::vector<std::string> unmatched;
  auto pairs = mgd::pairsByName((dir.path / "runs").string(), {(dir.path / "ref").string()}, unmatched);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0].scene, "s1");
  EXPECT_FALSE(pairs[0].missingRun);
  EXPECT_EQ(pairs[1].scene, "s2");
  EXPECT_TRUE(pairs[1].missingRun);  // a reference without its run: a failure, not a silent pass
  EXPECT_FALSE(pairs[1].pass());
  ASSERT_EQ(unmatched.size(), 1u);
  EXPECT_NE(unmatched[0].find("extra.csv"), std::string::npos);
  const std::string manifest = dir.file("m.txt", "# run reference\ns1 ref/s1.csv\nextra.csv ref/s2.csv key=x\n");
  unmatched.clear();
  pairs = mgd::pairsFromManifest((dir.path / "runs").string(), manifest, unmatched);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[1].run, (dir.path / "runs" / "extra.csv").string());
  EXPECT_EQ(pairs[1].reference, (dir.path / "ref" / "s2.csv").string());
  EXPECT_EQ(pairs[1].key, "x");
  EXPECT_TRUE(unmatched.empty());
  const std::string twice = dir.file("m2.txt", "s1 ref/s1.csv\nextra ref/s1.csv\n");
  const std::string msg = inputError([&] { mgd::pairsFromManifest((dir.path / "runs").string(), twice, unmatched); });
  EXPECT_EQ(msg.rfind(twice + ":2:", 0), 0u) << msg;
  EXPECT_THROW(mgd::pairsFromManifest((dir.path / "runs").string(), dir.file("m3.txt", "s1\n"), unmatched),
               mgd::InputError);
}

TEST(Compare, JUnitAndJsonReportsOneSuitePerFile) {
  const std::vector<double> ts{0, 1};
  const auto b = makeTable(ts, {"a<b", "x&y", "ok\"q"}, {[](double t) { return t; }, [](double t) { return t; },
                                                        [](double t) { return t; }});
  auto a = b;
  a.rows[1][1] += 1;
  a.rows[1][2] += 1;
  CompareOptions opt;
  opt.scene = "scene<1>";
  auto r = mgd::compareTables(a, "work/run.csv", b, "/somewhere/ref.csv", opt);
  std::vector<mgd::CompareOutcome> outcomes{mgd::outcomeOf(r, "2024-05-01T12:00:00Z")};
  mgd::CompareOutcome err;
  err.scene = "broken";
  err.run = "runs/broken.csv";
  err.reference = "ref/broken.csv";
  err.error = "runs/broken.csv:3: error: expected 2 cells, got 1";
  err.timestamp = "2024-05-01T12:00:01Z";
  outcomes.push_back(err);
  const std::string xml = mgd::compareJUnit(outcomes);
  EXPECT_EQ(xml.rfind("<?xml", 0), 0u);
  EXPECT_EQ(count(xml, "<testsuite "), 2u);
  EXPECT_NE(xml.find("<testsuites name=\"mgdriver compare\" tests=\"5\" failures=\"2\" errors=\"1\""), std::string::npos)
      << xml;
  EXPECT_NE(xml.find("<testsuite name=\"scene&lt;1&gt;\" tests=\"4\" failures=\"2\" errors=\"0\" skipped=\"0\" time=\""),
            std::string::npos)
      << xml;
  EXPECT_NE(xml.find("timestamp=\"2024-05-01T12:00:00Z\""), std::string::npos) << xml;
  EXPECT_EQ(count(xml, "classname=\"mgdriver.compare.scene&lt;1&gt;\""), 4u) << xml;  // not the typed path
  EXPECT_EQ(xml.find("classname=\"/somewhere"), std::string::npos);
  EXPECT_EQ(count(xml, "<system-out>n=2 max|a-b| "), 3u) << xml;  // passing cases carry their numbers too
  EXPECT_NE(xml.find("name=\"a&lt;b\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("name=\"x&amp;y\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("first failure at t_s = 1"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<error message=\"runs/broken.csv:3: error: expected 2 cells, got 1\" type=\"input\"/>"),
            std::string::npos)
      << xml;
  for (std::size_t p = xml.find('&'); p != std::string::npos; p = xml.find('&', p + 1)) {
    const std::string tail = xml.substr(p, 6);
    EXPECT_TRUE(tail.rfind("&lt;", 0) == 0 || tail.rfind("&gt;", 0) == 0 || tail.rfind("&amp;", 0) == 0 ||
                tail.rfind("&quot;", 0) == 0 || tail.rfind("&apos;", 0) == 0 || tail.rfind("&#", 0) == 0)
        << tail;
  }
  const std::string json = mgd::compareJson(outcomes, 2);
  EXPECT_NE(json.find("\"schema\": \"mgdriver-compare-1\""), std::string::npos);
  EXPECT_NE(json.find("\"exit_code\": 2,\n  \"pass\": false"), std::string::npos) << json;
  EXPECT_NE(json.find("\"summary\": {\"files\": 2, \"passed\": 0, \"failed\": 1, \"errors\": 1"), std::string::npos)
      << json;
  EXPECT_NE(json.find("\"scene\": \"scene<1>\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"name\": \"ok\\\"q\", \"status\": \"pass\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"name\": \"x&y\", \"status\": \"fail\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"status\": \"error\""), std::string::npos) << json;
  EXPECT_EQ(count(json, "\"name\": "), 3u);
  EXPECT_NE(mgd::compareSummary(outcomes).find("compare: 2 files, 0 passed, 1 failed, 1 error"), std::string::npos);
  EXPECT_NE(mgd::outcomeLine(err).find("compare broken: ERROR, runs/broken.csv:3"), std::string::npos);
  // quiet: the failing lines and the closing line only; nothing for a pass.
  const std::string quiet = mgd::compareReport(r, true);
  EXPECT_EQ(count(quiet, "\n"), 3u) << quiet;
  EXPECT_EQ(quiet.find("PASS"), std::string::npos) << quiet;
  EXPECT_EQ(mgd::compareReport(mgd::compareTables(b, "a", b, "b", {}), true), "");
}

TEST(Compare, InvalidTolerancesAreInputErrors) {
  const auto t = makeTable({0, 1}, {"x"}, {[](double s) { return s; }});
  CompareOptions opt;
  opt.rtol = -1;
  EXPECT_THROW(mgd::compareTables(t, "a", t, "b", opt), mgd::InputError);
  opt.rtol = 1e-6;
  opt.atol = kNaN;
  EXPECT_THROW(mgd::compareTables(t, "a", t, "b", opt), mgd::InputError);
  opt.atol = 0;
  opt.keyTolerance = -1;
  EXPECT_THROW(mgd::compareTables(t, "a", t, "b", opt), mgd::InputError);
  opt.keyTolerance = 0;
  opt.rtol = 0;  // zero tolerance: only exact agreement passes
  EXPECT_TRUE(mgd::compareTables(t, "a", t, "b", opt).pass);
}

TEST(Csv, FastWriterMatchesPrintfAndRenderCsv) {
  // to_chars' general format at precision 17 writes what %.17g writes.
  for (const double v : {0.0, 1.0, -1.5, 1e-300, 5e-324, 1.7976931348623157e308, 0.1, 1.0 / 3, -123456.789e10, 1e21,
                         298.15, 2.5e-7}) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    std::vector<mgd::OutputRow> rows(1);
    rows[0].state.T = v;
    const std::string csv = mgd::renderCsv(rows, false, {"T_K"});
    EXPECT_EQ(csv, std::string("T_K\n") + buf + "\n");
  }
  std::vector<mgd::OutputRow> rows(3);
  rows[1].shock = true;
  rows[1].Us = 5440.5;
  rows[1].up = 1000;
  rows[2].state.U = -0.0;
  const TempDir dir("mgd_csv_writer");
  const std::string path = (dir.path / "w.csv").string();
  const std::size_t bytes = mgd::writeCsvAtomically(path, rows, true);
  const std::string back = mgd::readTextFile(path);
  EXPECT_EQ(back, mgd::renderCsv(rows, true));
  EXPECT_EQ(bytes, back.size());
  EXPECT_NE(back.find(",5440.5,1000\n"), std::string::npos) << back;
  EXPECT_THROW(mgd::writeCsvAtomically((dir.path / "no" / "w.csv").string(), rows), std::runtime_error);
}

}  // namespace
