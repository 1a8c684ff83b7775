// Regressions from fuzzing the input readers (fuzz/, .ci/fuzz.sh): every input here once crashed,
// read out of bounds, ran out of memory or was accepted although the contract rejects it (SPEC §2,
// §4: bad input is an InputError naming file, line and keyword; non-finite values are bad input),
// and the tricky inputs the fuzzer explored (binary junk, embedded NULs, huge numbers, 10^5
// segments, megabyte lines) must keep giving a clean answer.  The inputs that crashed are run in
// a child process (a gtest death test), so a crash fails that one test instead of the whole suite;
// the child reports how parseScene ended through its exit code.
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <new>
#include <string>
#include <vector>

#include "mgd/io/compare.hpp"
#include "mgd/io/csv.hpp"
#include "mgd/diagnostics.hpp"
#include "mgd/io/scene.hpp"
#include "mgd/path/path.hpp"

namespace {

namespace fs = std::filesystem;

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif
#else
constexpr bool kAddressSanitizer = false;
#endif

const std::string kMaterial =
    "Material \"cu\",\"Copper\",\"MGEOSMaterial\"\n  rho 8.96\n  G 48000\n  Cv 385\nDone\n";

/// A file holding kMaterial and a path with the given body (lines 6.. are the Path block).
std::string scene(const std::string& pathBody) { return kMaterial + "Path\n" + pathBody + "Done\n"; }

/// A fresh directory for a test's files, removed at the end of the test.
class TempDir {
 public:
  explicit TempDir(const std::string& name)
      : dir_(fs::temp_directory_path() / ("mgd_fuzz_regression_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  /// Write text to the file name in the directory; returns its path.
  std::string write(const std::string& name, const std::string& text) const {
    const std::string p = (dir_ / name).string();
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }

 private:
  fs::path dir_;
};

/// The InputError parseScene throws for text (an empty message and a test failure if it throws
/// nothing or something else).
mgd::InputError sceneError(const std::string& text, const std::string& file = "fuzz.path") {
  try {
    (void)mgd::parseScene(text, file);
    ADD_FAILURE() << "parseScene accepted the input";
  } catch (const mgd::InputError& e) {
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "parseScene threw something else than an InputError: " << e.what();
  }
  return mgd::InputError({}, "", "");
}

// How the child of a death test ended: parseScene threw an InputError, parsed the input, or
// something else escaped.  (Exit codes, read by the parent.)
constexpr int kChildInputError = 0;
constexpr int kChildParsed = 10;
constexpr int kChildBadAlloc = 11;
constexpr int kChildOtherException = 12;

/// In the child: limit its memory (2 GiB of address space; not under AddressSanitizer, whose
/// shadow memory needs far more) and its time, run parse, and exit with what happened.
[[noreturn]] void runInChild(const std::function<void()>& parse) {
  if (!kAddressSanitizer) {
    const rlimit limit{2ul << 30, 2ul << 30};
    setrlimit(RLIMIT_AS, &limit);
  }
  alarm(kAddressSanitizer ? 10 : 20);  // a runaway child dies by SIGALRM
  int code = kChildOtherException;
  try {
    parse();
    code = kChildParsed;
  } catch (const mgd::InputError& e) {
    std::fprintf(stderr, "InputError: %s\n", e.what());
    code = kChildInputError;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "std::bad_alloc escaped\n");
    code = kChildBadAlloc;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "exception escaped: %s\n", e.what());
  }
  std::fflush(stderr);
  std::_Exit(code);
}

/// The child exited normally after an InputError or a successful parse.
bool cleanEnd(int status) {
  return WIFEXITED(status) && (WEXITSTATUS(status) == kChildInputError || WEXITSTATUS(status) == kChildParsed);
}

// ---------------------------------------------------------------- inputs that crashed

// A Table segment starting at t = inf (the durations before it sum to more than DBL_MAX): the
// scene check evaluates the table at tau = clamp(inf - inf) = NaN and interp() in path.cpp reads
// one past the end of the table (heap-buffer-overflow under AddressSanitizer; without it the NaN
// happens to end in an InputError).  The path must be rejected for its infinite duration.
TEST(FuzzRegressionPath, TableStartingAtInfiniteTimeIsAnInputError) {
  const TempDir dir("infinite_start");
  dir.write("t.csv", "t_s,F11\n0,1\n1e-6,1\n");
  const std::string file = dir.file("s.path");
  const std::string text = scene("  Hold 1e308\n  Hold 1e308\n  Table t.csv\n");
  EXPECT_EXIT(runInChild([&] { (void)mgd::parseScene(text, file); }), ::testing::ExitedWithCode(kChildInputError),
              "InputError");
}

// 20000 nested 'Repeat 1' (180 kB): parseSegments recurses once per level and overflows the 8 MB
// stack (SIGSEGV from 7000-10000 levels in the -O3 build, 2000-4000 under AddressSanitizer).  A nesting
// limit (an InputError) or an iterative parser both pass.
TEST(FuzzRegressionPath, DeeplyNestedRepeatIsNotAStackOverflow) {
  std::string body;
  for (int k = 0; k < 20000; ++k) body += "Repeat 1\n";
  body += "Hold 1e-6\n";
  for (int k = 0; k < 20000; ++k) body += "End\n";
  const std::string text = scene(body);
  EXPECT_EXIT(runInChild([&] { (void)mgd::parseScene(text, "nested.path"); }), cleanEnd, "");
}

// A 3-line Repeat of a 19 kB, 2000-row table expands to 10^5 copies of the rows (about 16 GB): the
// Repeat cap counts segments (<= 1e6), not what each copy holds, so parseScene runs out of memory
// (std::bad_alloc, or the OOM killer).  Counting table rows against the cap (an InputError) or
// sharing the table between the copies (then it parses in little memory) both pass.
TEST(FuzzRegressionPath, RepeatedTableDoesNotExhaustMemory) {
  const TempDir dir("repeated_table");
  std::string csv = "t_s,F11\n";
  for (int r = 0; r < 2000; ++r) csv += std::to_string(r) + ",1\n";
  dir.write("t.csv", csv);
  const std::string file = dir.file("s.path");
  const std::string text = scene("  Repeat 100000\n    Table t.csv\n  End\n");
  EXPECT_EXIT(runInChild([&] { (void)mgd::parseScene(text, file); }), cleanEnd, "");
}

// ---------------------------------------------------------------- non-finite values accepted

// Values finite as written but not after the conversion to SI (g/cm^3 -> kg/m^3, MPa -> Pa) got
// through: rho 1e306 gave rho0 = inf ('mgdriver check' printed K0 'none' and NaN wave speeds; the
// run failed with CV_FIRST_RHSFUNC_ERR, exit 1 instead of 2).
TEST(FuzzRegressionMaterial, ValueInfiniteInSIIsAnInputError) {
  const std::string base = "Material \"cu\",\"Copper\",\"MGEOSMaterial\"\n";
  const std::string path = "Path\n  Ramp 1e-4 F11 0.9\nDone\n";
  EXPECT_EQ(sceneError(base + "  rho 1e306\n  G 48000\n  Cv 385\nDone\n" + path).keyword(), "rho");
  EXPECT_EQ(sceneError(base + "  rho 8.96\n  G 1e303\n  Cv 385\nDone\n" + path).keyword(), "G");
  EXPECT_EQ(sceneError(base + "  rho 8.96\n  G 48000\n  Cv 385\n  hardening \"Linear\"\n  yield 1e303\nDone\n" + path)
                .keyword(),
            "yield");
}

// The same in a path: stress targets and shock stresses are MPa, a heat rate is multiplied by the
// duration.
TEST(FuzzRegressionPath, TargetInfiniteInSIIsAnInputError) {
  EXPECT_EQ(sceneError(scene("  Ramp 1e-4 F11 0.9 syy 1e305\n")).where().line, 7);
  EXPECT_EQ(sceneError(scene("  Shock stress 1e305\n")).where().line, 7);
  EXPECT_EQ(sceneError(scene("  Hold 1e10 thermal heatrate 1e300\n")).where().line, 7);
}

// parseCsv reads 1e400 and inf as infinity: a Table whose last time is infinite made a path of
// infinite duration ('mgdriver check' printed "inf s"), so did durations summing past DBL_MAX, and
// an infinite F in a table passed the det F check.
TEST(FuzzRegressionPath, NonFiniteTableValueOrDurationIsAnInputError) {
  const TempDir dir("infinite_duration");
  const std::string file = dir.file("s.path");
  for (const char* last : {"1e400,1", "inf,1"}) {
    dir.write("t.csv", std::string("t_s,F11\n0,1\n") + last + "\n");
    const mgd::InputError e = sceneError(scene("  Table t.csv\n"), file);
    EXPECT_FALSE(e.detail().empty()) << last;
  }
  dir.write("t.csv", "t_s,F11\n0,1\n1e-6,inf\n");
  EXPECT_FALSE(sceneError(scene("  Table t.csv\n"), file).detail().empty());
  EXPECT_FALSE(sceneError(scene("  Hold 1e308\n  Hold 1e308\n")).detail().empty());
}

// ---------------------------------------------------------------- tricky inputs that stay clean

TEST(FuzzRegressionLexer, BinaryJunkAndEmbeddedNulsAreInputErrors) {
  std::string junk;
  for (int k = 0; k < 4; ++k)
    for (int b = 0; b < 256; ++b) junk += static_cast<char>(b);
  const mgd::InputError e = sceneError(junk);
  EXPECT_GE(e.where().line, 0);
  EXPECT_LE(e.where().line, 8);  // the junk holds 4 '\n'; 4 more lines at most from '\r' and the end
  // A NUL inside a number is not a number (strtod would stop there).
  std::string nul = kMaterial;
  nul.replace(nul.find("8.96"), 4, std::string("8.96\0" "7", 6));
  const mgd::InputError en = sceneError(nul + "Path\n  Hold 1\nDone\n");
  EXPECT_EQ(en.keyword(), "rho");
  EXPECT_EQ(en.where().line, 2);
  // A NUL in a quoted id is part of the id: the path must name it exactly.
  std::string id = kMaterial;
  id.replace(id.find("\"cu\""), 4, std::string("\"c\0u\"", 5));
  const mgd::Scene s = mgd::parseScene(id + "Path \"" + std::string("c\0u", 3) + "\"\n  Hold 1\nDone\n", "nul.path");
  EXPECT_EQ(s.material().id, std::string("c\0u", 3));
  EXPECT_EQ(sceneError(id + "Path \"cu\"\n  Hold 1\nDone\n").keyword(), "Path");
  // An unterminated quote on the last line of junk.
  EXPECT_EQ(sceneError(kMaterial + "Path \"\x01\x02\xff\n").where().line, 6);
}

TEST(FuzzRegressionPath, HugeAndTinyNumbersAreInputErrors) {
  EXPECT_EQ(sceneError(scene("  Ramp 1e400 F11 0.9\n")).keyword(), "Ramp");
  EXPECT_EQ(sceneError(scene("  Ramp 1e-400 F11 0.9\n")).keyword(), "Ramp");  // duration 0
  EXPECT_EQ(sceneError(scene("  Ramp 1e-4 F11 1e400\n")).keyword(), "Ramp");
  EXPECT_EQ(sceneError(scene("  Repeat 1000000000\n    Hold 1\n    Hold 1\n  End\n")).keyword(), "Repeat");
  EXPECT_EQ(sceneError(scene("  Repeat 10000000000\n    Hold 1\n  End\n")).keyword(), "Repeat");
  EXPECT_EQ(sceneError(scene("  Repeat 1000\n  Repeat 1001\n    Hold 1\n  End\n  End\n")).keyword(), "Repeat");
  EXPECT_EQ(sceneError(scene("  Output rows 99999999999999999999\n  Hold 1\n")).keyword(), "Output");
  EXPECT_EQ(sceneError(scene("  Temperature 1e-400\n  Hold 1\n")).keyword(), "Temperature");
  EXPECT_EQ(sceneError(scene("  Shock eta 1\n")).keyword(), "Shock");
  EXPECT_EQ(sceneError(scene("  Velgrad 1 L11 -1e300\n")).keyword(), "Velgrad");
  EXPECT_EQ(sceneError(scene("  Output times 0 1e308\n  Hold 1\n")).keyword(), "Output");
}

TEST(FuzzRegressionPath, HundredThousandSegmentsParse) {
  std::string body;
  for (int k = 0; k < 50000; ++k) body += "  Ramp 1e-6 F11 0.99\n  Ramp 1e-6 F11 1\n";
  const mgd::Scene s = mgd::parseScene(scene(body), "many.path");
  ASSERT_EQ(s.path.segments.size(), 100000u);
  EXPECT_NEAR(s.path.duration(), 0.1, 1e-9);
  EXPECT_EQ(s.path.segments.back().loc.line, 6 + 100000);
  // The same count from a Repeat, and one more segment is over the cap.
  const mgd::Scene r = mgd::parseScene(scene("  Repeat 50000\n    Ramp 1e-6 F11 0.99\n    Ramp 1e-6 F11 1\n  End\n"),
                                       "repeat.path");
  EXPECT_EQ(r.path.segments.size(), 100000u);
  EXPECT_EQ(sceneError(scene("  Repeat 1000001\n    Hold 1\n  End\n")).detail(),
            "the path expands to more than 1e6 segments and table rows");
}

TEST(FuzzRegressionLexer, MegabyteLinesAndTokens) {
  const std::string comment = "# " + std::string(1000000, 'x') + "\n";
  const std::string separators = std::string(500000, ' ') + std::string(500000, ',') + "\n";
  // Long blank and comment lines are dropped, and the lines after them still count.
  const mgd::InputError e = sceneError(comment + separators + kMaterial + "Path\n  Hold -1\nDone\n");
  EXPECT_EQ(e.where().line, 2 + 7);
  EXPECT_EQ(e.keyword(), "Hold");
  // A 200 kB unknown keyword is an error at once (the suggestion is linear in its length).
  const std::string word(200000, 'q');
  const mgd::InputError ew = sceneError(scene("  " + word + " 1\n"));
  EXPECT_EQ(ew.keyword(), word);
  EXPECT_EQ(ew.where().line, 7);
  // A 1 MB quoted id is an id.
  const std::string id(1000000, 'm');
  std::string text = kMaterial;
  text.replace(text.find("\"cu\""), 4, "\"" + id + "\"");
  const mgd::Scene s = mgd::parseScene(text + "Path\n  Hold 1\nDone\n", "long.path");
  EXPECT_EQ(s.material().id.size(), id.size());
}

TEST(FuzzRegressionCsv, JunkAndLargeTablesStayClean) {
  auto csvError = [](const std::string& text) {
    try {
      (void)mgd::parseCsv(text, "junk.csv");
      ADD_FAILURE() << "parseCsv accepted the input";
    } catch (const mgd::InputError& e) {
      return e;
    }
    return mgd::InputError({}, "", "");
  };
  const mgd::InputError e = csvError("t_s,x\n0,\x01\x02\xff\n");
  EXPECT_EQ(e.where().line, 2);
  EXPECT_EQ(e.keyword(), "x");
  EXPECT_EQ(csvError("t_s,x\n0,1\n1,2,3\n").where().line, 3);
  EXPECT_EQ(csvError("t_s,,x\n").where().line, 1);
  EXPECT_EQ(csvError(std::string("\0\0\0\n1,2\n", 8)).where().line, 2);  // a header cell "\0\0\0", then 2 cells
  EXPECT_EQ(csvError("\n \t\n\r\n").where().line, 0);             // no header row
  // Non-numeric junk in a data file's label column reads as missing when asked to.
  const mgd::CsvTable labels = mgd::parseCsv("t_s,x,label\n0,1,\xfe\xff\n1,2,abc\n", "labels.csv", true);
  ASSERT_EQ(labels.rows.size(), 2u);
  EXPECT_TRUE(std::isnan(labels.rows[1][2]));
  // A header-only table has no data to compare; times that turn back are an error (decreasing is a
  // monotone key, compared as such).
  const mgd::CsvTable header = mgd::parseCsv("t_s,x\n", "h.csv");
  EXPECT_THROW(mgd::compareTables(header, "h.csv", header, "h.csv", {}), mgd::InputError);
  const mgd::CsvTable back = mgd::parseCsv("t_s,x\n1,1\n0,1\n2,1\n", "b.csv");
  EXPECT_THROW(mgd::compareTables(back, "b.csv", back, "b.csv", {}), mgd::InputError);
  // 10^5 rows compare against themselves exactly.
  std::string big = "t_s,x,y\n";
  for (int r = 0; r < 100000; ++r) big += std::to_string(r) + "," + std::to_string(r % 7) + ",-1e300\n";
  const mgd::CsvTable t = mgd::parseCsv(big, "big.csv");
  ASSERT_EQ(t.rows.size(), 100000u);
  mgd::CompareOptions opt;
  opt.rtol = 0;
  opt.atol = 0;
  const mgd::CompareResult r = mgd::compareTables(t, "big.csv", t, "big.csv", opt);
  EXPECT_TRUE(r.pass) << mgd::compareReport(r);
  ASSERT_EQ(r.columns.size(), 2u);
  EXPECT_EQ(r.columns[0].points, 100000u);
  // A NaN tolerance is an error, not a silent pass.
  opt.rtol = std::nan("");
  EXPECT_THROW(mgd::compareTables(t, "big.csv", t, "big.csv", opt), mgd::InputError);
}

}  // namespace
