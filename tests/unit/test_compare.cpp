// Curve comparison (mgdriver compare): A interpolated linearly onto the reference's times, the
// tolerance |a - b| <= atol + rtol |b| per column, coverage failures, skipped empty cells, input
// errors naming the file and column, and the text and JUnit reports.
#include <gtest/gtest.h>

#include <algorithm>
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
#include "mgd/io/diagnostics.hpp"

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
    EXPECT_EQ(c.maxRelError, 0.0);
    EXPECT_EQ(c.worstRatio, 0.0);
    EXPECT_FALSE(c.firstFailTime.has_value());
  }
  const std::string rep = mgd::compareReport(r);
  EXPECT_NE(rep.find("compare: 2 columns, 0 failed"), std::string::npos) << rep;
}

TEST(Compare, PerturbedColumnFailsWithFirstFailingTimeAndWorstPoint) {
  const auto ts = grid(0, 1, 10);  // t = 0, 0.1, ..., 1
  const auto b = makeTable(ts, {"p_MPa", "T_K"}, {[](double x) { return 10 + x; }, [](double x) { return 300 + x; }});
  auto a = b;
  a.rows[3][1] += 1e-3;  // t = 0.3: small excess
  a.rows[7][1] -= 5e-3;  // t = 0.7: the worst
  a.rows[5][1] += 1e-9;  // t = 0.5: within rtol 1e-6 * 10.5
  const auto r = mgd::compareTables(a, "a.csv", b, "b.csv", {});
  EXPECT_FALSE(r.pass);
  const auto& p = column(r, "p_MPa");
  EXPECT_FALSE(p.pass);
  ASSERT_TRUE(p.firstFailTime.has_value());
  EXPECT_DOUBLE_EQ(*p.firstFailTime, ts[3]);
  EXPECT_DOUBLE_EQ(p.worstTime, ts[7]);
  EXPECT_DOUBLE_EQ(p.worstB, 10.7);
  EXPECT_NEAR(p.worstA, 10.7 - 5e-3, 1e-12);
  EXPECT_NEAR(p.maxAbsError, 5e-3, 1e-12);
  EXPECT_NEAR(p.maxRelError, 5e-3 / 10.7, 1e-12);
  EXPECT_NEAR(p.worstRatio, 5e-3 / (1e-12 + 1e-6 * 10.7), 1e-3);
  EXPECT_TRUE(column(r, "T_K").pass);
  const std::string rep = mgd::compareReport(r);
  EXPECT_NE(rep.find("compare: 2 columns, 1 failed"), std::string::npos) << rep;
  EXPECT_NE(rep.find("FAIL  p_MPa"), std::string::npos) << rep;
  EXPECT_NE(rep.find("PASS  T_K  "), std::string::npos) << rep;  // names padded to one width
  EXPECT_NE(rep.find("first failure t=0.3"), std::string::npos) << rep;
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
  ASSERT_TRUE(column(r2, "q").firstFailTime.has_value());
  EXPECT_DOUBLE_EQ(*column(r2, "q").firstFailTime, 0.5 * h);
}

TEST(Compare, RtolScalesWithTheReferenceAndAtolDoesNot) {
  const std::vector<double> ts{0, 1};
  const auto b = makeTable(ts, {"big", "small"}, {[](double) { return 1e6; }, [](double) { return 1e-3; }});
  const auto a = makeTable(ts, {"big", "small"}, {[](double) { return 1e6 + 0.5; }, [](double) { return 1e-3 + 0.5; }});
  CompareOptions relOnly;
  relOnly.rtol = 1e-6;  // allows 1 on "big", 1e-9 on "small"
  relOnly.atol = 0;
  auto r = mgd::compareTables(a, "a", b, "b", relOnly);
  EXPECT_TRUE(column(r, "big").pass);
  EXPECT_FALSE(column(r, "small").pass);
  EXPECT_NEAR(column(r, "big").worstRatio, 0.5, 1e-9);
  CompareOptions absOnly;
  absOnly.rtol = 0;
  absOnly.atol = 0.6;  // allows 0.6 on both
  r = mgd::compareTables(a, "a", b, "b", absOnly);
  EXPECT_TRUE(r.pass);
  absOnly.atol = 0.4;
  r = mgd::compareTables(a, "a", b, "b", absOnly);
  EXPECT_FALSE(column(r, "big").pass);
  EXPECT_FALSE(column(r, "small").pass);
  CompareOptions both;  // 0.4 + 1e-6 * 1e6 = 1.4 on "big", ~0.4 on "small"
  both.rtol = 1e-6;
  both.atol = 0.4;
  r = mgd::compareTables(a, "a", b, "b", both);
  EXPECT_TRUE(column(r, "big").pass);
  EXPECT_FALSE(column(r, "small").pass);
  EXPECT_NEAR(column(r, "small").maxRelError, 0.5 / 1e-3, 1e-6);
}

TEST(Compare, PerColumnOverrideReplacesTheGlobalTolerance) {
  const std::vector<double> ts{0, 1, 2};
  const auto b = makeTable(ts, {"x", "y"}, {[](double t) { return t; }, [](double t) { return t; }});
  const auto a = makeTable(ts, {"x", "y"}, {[](double t) { return t + 0.01; }, [](double t) { return t + 0.01; }});
  CompareOptions opt;
  auto r = mgd::compareTables(a, "a", b, "b", opt);
  EXPECT_FALSE(column(r, "x").pass);
  EXPECT_FALSE(column(r, "y").pass);
  opt.perColumn["y"] = {0, 0.02};
  r = mgd::compareTables(a, "a", b, "b", opt);
  EXPECT_FALSE(column(r, "x").pass);
  EXPECT_TRUE(column(r, "y").pass);
  EXPECT_EQ(column(r, "y").tol.atol, 0.02);
  EXPECT_FALSE(r.pass);
  opt.perColumn["x"] = {0.5, 0.0};  // rtol alone cannot cover b = 0 at t = 0
  r = mgd::compareTables(a, "a", b, "b", opt);
  EXPECT_FALSE(column(r, "x").pass);
  ASSERT_TRUE(column(r, "x").firstFailTime.has_value());
  EXPECT_EQ(*column(r, "x").firstFailTime, 0.0);
  // An override for a column that is not compared is a mistake worth reporting.
  opt.perColumn.clear();
  opt.perColumn["yy"] = {0, 1};
  const std::string msg = inputError([&] { mgd::compareTables(a, "a", b, "b", opt); });
  EXPECT_NE(msg.find("'yy'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean 'y'"), std::string::npos) << msg;
}

TEST(Compare, ExplicitColumnsAndMissingColumnErrors) {
  const std::vector<double> ts{0, 1};
  const auto b = makeTable(ts, {"sxx_MPa", "p_MPa"}, {[](double t) { return t; }, [](double t) { return 2 * t; }});
  const auto a = makeTable(ts, {"sxx_MPa", "T_K"}, {[](double t) { return t; }, [](double t) { return 300 + t; }});
  CompareOptions opt;
  opt.columns = {"sxx_MPa"};
  auto r = mgd::compareTables(a, "a.csv", b, "b.csv", opt);
  ASSERT_EQ(r.columns.size(), 1u);
  EXPECT_TRUE(r.pass);
  opt.columns = {"sxx_MPA"};  // misspelt: a suggestion, and the file named
  std::string msg = inputError([&] { mgd::compareTables(a, "a.csv", b, "b.csv", opt); });
  EXPECT_NE(msg.find("a.csv"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'sxx_MPA'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean 'sxx_MPa'"), std::string::npos) << msg;
  opt.columns = {"p_MPa"};  // in B only: the error names A
  msg = inputError([&] { mgd::compareTables(a, "a.csv", b, "b.csv", opt); });
  EXPECT_EQ(msg.rfind("a.csv", 0), 0u) << msg;
  opt.columns = {"T_K"};  // in A only: the error names B
  msg = inputError([&] { mgd::compareTables(a, "a.csv", b, "b.csv", opt); });
  EXPECT_EQ(msg.rfind("b.csv", 0), 0u) << msg;
  // Without a column list the common columns are compared (only sxx_MPa here).
  r = mgd::compareTables(a, "a.csv", b, "b.csv", {});
  ASSERT_EQ(r.columns.size(), 1u);
  EXPECT_EQ(r.columns[0].name, "sxx_MPa");
}

TEST(Compare, TimeColumnErrorsNameTheFile) {
  const auto good = makeTable({0, 1, 2}, {"x"}, {[](double t) { return t; }});
  CsvTable noTime = good;
  noTime.columns[0] = "t";
  std::string msg = inputError([&] { mgd::compareTables(noTime, "a.csv", good, "b.csv", {}); });
  EXPECT_EQ(msg.rfind("a.csv", 0), 0u) << msg;
  EXPECT_NE(msg.find("t_s"), std::string::npos) << msg;
  CsvTable backwards = good;
  backwards.rows[2][0] = 0.5;
  msg = inputError([&] { mgd::compareTables(good, "a.csv", backwards, "b.csv", {}); });
  EXPECT_EQ(msg.rfind("b.csv", 0), 0u) << msg;
  EXPECT_NE(msg.find("non-decreasing"), std::string::npos) << msg;
  // A repeated time is accepted; its first row is the one used.
  CsvTable repeated = good;
  repeated.rows.insert(repeated.rows.begin() + 2, {1.0, 99.0});
  const auto r = mgd::compareTables(repeated, "a.csv", good, "b.csv", {});
  EXPECT_TRUE(r.pass) << mgd::compareReport(r);
  EXPECT_EQ(column(r, "x").points, 3u);
}

TEST(Compare, ReferenceTimesOutsideAAreAFailureNotExtrapolated) {
  const auto f = [](double t) { return 2 * t; };
  const auto a = makeTable(grid(0, 1, 10), {"x"}, {f});
  const auto b = makeTable({0.5, 1.0, 1.5, 2.0}, {"x"}, {f});  // linear: extrapolation would pass
  const auto r = mgd::compareTables(a, "a.csv", b, "b.csv", {});
  EXPECT_FALSE(r.pass);
  const auto& x = column(r, "x");
  EXPECT_FALSE(x.pass);
  EXPECT_EQ(x.points, 2u);
  EXPECT_EQ(x.uncovered, 2u);
  ASSERT_TRUE(x.firstFailTime.has_value());
  EXPECT_EQ(*x.firstFailTime, 1.5);
  EXPECT_NE(x.note.find("A does not cover t = 1.5"), std::string::npos) << x.note;
  EXPECT_NE(mgd::compareReport(r).find("A does not cover t = 1.5"), std::string::npos);
  // Before A's start as well.
  const auto late = makeTable(grid(0.2, 1, 8), {"x"}, {f});
  const auto r2 = mgd::compareTables(late, "a.csv", a, "b.csv", {});
  EXPECT_FALSE(r2.pass);
  EXPECT_EQ(*column(r2, "x").firstFailTime, 0.0);
}

TEST(Compare, EmptyCellsAreSkipped) {
  const auto ts = grid(0, 1, 4);
  auto b = makeTable(ts, {"x", "Us_m_s"}, {[](double t) { return t; }, [](double) { return kNaN; }});
  auto a = b;
  b.rows[1][1] = kNaN;  // no reference values at t = 0.25 and 0.75: skipped
  b.rows[3][1] = kNaN;
  a.rows[2][1] = kNaN;  // no value in A at t = 0.5: interpolated across (x is linear)
  const auto r = mgd::compareTables(a, "a.csv", b, "b.csv", {});
  EXPECT_TRUE(r.pass) << mgd::compareReport(r);
  EXPECT_EQ(column(r, "x").points, 3u);  // t = 0, 0.5, 1
  EXPECT_EQ(column(r, "Us_m_s").points, 0u);
  EXPECT_TRUE(column(r, "Us_m_s").pass);
  // A row without a time is skipped too.
  a.rows[3][0] = kNaN;
  EXPECT_TRUE(mgd::compareTables(a, "a.csv", b, "b.csv", {}).pass);
  // ...but reference values beyond A's last value are a coverage failure.
  a.rows[4][1] = kNaN;  // A's x now ends at t = 0.25
  const auto r2 = mgd::compareTables(a, "a.csv", b, "b.csv", {});
  EXPECT_FALSE(column(r2, "x").pass);
  EXPECT_EQ(column(r2, "x").uncovered, 2u);
  EXPECT_EQ(*column(r2, "x").firstFailTime, 0.5);
}

TEST(Compare, FilesAreReadAndParsed) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("mgd_compare_files_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string fa = (dir / "a.csv").string(), fb = (dir / "b.csv").string();
  std::ofstream(fa) << "t_s,p_MPa,T_K,segment\n0,1,300,1\n1,2,,1\n2,3.5,302,2\n";
  std::ofstream(fb) << "t_s,T_K,p_MPa\n0.5,300.5,1.5\n1.5,301.5,2.75\n";
  CompareOptions opt;
  const auto r = mgd::compareFiles(fa, fb, opt);
  EXPECT_TRUE(r.pass) << mgd::compareReport(r);
  EXPECT_EQ(r.fileB, fb);
  ASSERT_EQ(r.columns.size(), 2u);
  EXPECT_EQ(r.columns[0].name, "T_K");  // the reference's order
  opt.columns = {"p_mpa"};
  const std::string msg = inputError([&] { mgd::compareFiles(fa, fb, opt); });
  EXPECT_NE(msg.find("did you mean 'p_MPa'"), std::string::npos) << msg;
  const std::string missing = inputError([&] { mgd::compareFiles((dir / "none.csv").string(), fb, {}); });
  EXPECT_NE(missing.find("none.csv"), std::string::npos) << missing;
  std::filesystem::remove_all(dir);
}

TEST(Compare, JUnitIsWellFormedAndEscaped) {
  const std::vector<double> ts{0, 1};
  const auto b = makeTable(ts, {"a<b", "x&y", "ok\"q"}, {[](double t) { return t; }, [](double t) { return t; },
                                                        [](double t) { return t; }});
  auto a = b;
  a.rows[1][1] += 1;
  a.rows[1][2] += 1;
  const auto r = mgd::compareTables(a, "run.csv", b, "ref<1>&.csv", {});
  const std::string xml = mgd::compareJUnit(r);
  EXPECT_EQ(xml.rfind("<?xml", 0), 0u);
  EXPECT_EQ(count(xml, "<testsuite "), 1u);
  EXPECT_NE(xml.find("<testsuite name=\"mgdriver compare\" tests=\"3\" failures=\"2\""), std::string::npos) << xml;
  EXPECT_EQ(count(xml, "<testcase "), 3u);
  EXPECT_EQ(count(xml, "<failure "), 2u);
  EXPECT_EQ(count(xml, "</failure>"), 2u);
  EXPECT_NE(xml.find("name=\"a&lt;b\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("name=\"x&amp;y\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("name=\"ok&quot;q\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("classname=\"ref&lt;1&gt;&amp;.csv\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("first failure at t = 1"), std::string::npos) << xml;
  // Outside markup, no raw '<' or '&' survives: every '<' opens a known tag, every '&' an entity.
  for (std::size_t p = xml.find('<'); p != std::string::npos; p = xml.find('<', p + 1)) {
    const std::string tail = xml.substr(p, 12);
    EXPECT_TRUE(tail.rfind("<?xml", 0) == 0 || tail.rfind("<testsuite", 0) == 0 || tail.rfind("</testsuite", 0) == 0 ||
                tail.rfind("<testcase", 0) == 0 || tail.rfind("</testcase", 0) == 0 ||
                tail.rfind("<failure", 0) == 0 || tail.rfind("</failure", 0) == 0)
        << tail;
  }
  for (std::size_t p = xml.find('&'); p != std::string::npos; p = xml.find('&', p + 1)) {
    const std::string tail = xml.substr(p, 6);
    EXPECT_TRUE(tail.rfind("&lt;", 0) == 0 || tail.rfind("&gt;", 0) == 0 || tail.rfind("&amp;", 0) == 0 ||
                tail.rfind("&quot;", 0) == 0 || tail.rfind("&apos;", 0) == 0 || tail.rfind("&#", 0) == 0)
        << tail;
  }
  // Written atomically: the file holds the same text and no temporary is left.
  const auto dir = std::filesystem::temp_directory_path() / ("mgd_compare_junit_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / "report.xml";
  mgd::writeCompareJUnit(path.string(), r);
  std::ifstream in(path);
  const std::string back((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(back, xml);
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1u);
  std::filesystem::remove_all(dir);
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
  opt.perColumn["x"] = {std::numeric_limits<double>::infinity(), 0};
  EXPECT_THROW(mgd::compareTables(t, "a", t, "b", opt), mgd::InputError);
  opt.perColumn["x"] = {0, 0};  // zero tolerance: only exact agreement passes
  EXPECT_TRUE(mgd::compareTables(t, "a", t, "b", opt).pass);
}

}  // namespace
