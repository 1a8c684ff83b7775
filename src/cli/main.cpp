// mgdriver command line (SPEC §7): run, check.  Exit codes: 0 success, 1 the run failed,
// 2 bad input or usage.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>

#include "mgd/bench.hpp"
#include "mgd/check.hpp"
#include "mgd/fit.hpp"
#include "mgd/hugoniot.hpp"
#include "mgd/run/driver.hpp"
#include "mgd/io/compare.hpp"
#include "mgd/io/csv.hpp"
#include "mgd/io/plot.hpp"
#include "mgd/run/provenance.hpp"
#include "mgd/io/scene.hpp"
#include "mgd/sweep.hpp"
#include "mgd/verify.hpp"

#ifdef MGD_WITH_MPI
#include <mpi.h>
#endif

namespace {

/// CLI11's PositiveNumber names its range's upper end, DBL_MAX in full ("not in range 0.000000 to 1797..."):
/// this check says what is wanted.
const CLI::Validator kPositive(
    [](std::string& in) -> std::string {
      char* end = nullptr;
      const double v = std::strtod(in.c_str(), &end);
      if (end == in.c_str() || *end != '\0' || !(v > 0.0) || !std::isfinite(v)) return "expected a number > 0, got '" + in + "'";
      return "";
    },
    "POSITIVE");

/// --rtol and --atol: a number in (0, kLoosestTolerance].
const CLI::Validator kTolerance(
    [](std::string& in) -> std::string {
      char* end = nullptr;
      const double v = std::strtod(in.c_str(), &end);
      if (end == in.c_str() || *end != '\0' || !mgd::acceptedTolerance(v))
        return std::string(mgd::kToleranceExpected) + ", got '" + in + "'";
      return "";
    },
    "TOL");

constexpr int kExitOk = 0;
constexpr int kExitFailed = 1;
constexpr int kExitBadInput = 2;

bool knownIntegrator(const std::string& name) {
  const auto names = mgd::integratorNames();
  return std::find(names.begin(), names.end(), name) != names.end();
}

void printWarnings(const mgd::Scene& s) {
  for (const auto& w : s.warnings) std::cerr << mgd::formatLoc(w.loc) << "warning: " << w.message << "\n";
}

/// An output whose folder does not exist is bad input (exit 2), found before the work rather than after
/// it (a review: `run -o /nonexistent/dir/x.csv` exited 1 naming the temporary file).
void requireOutputFolder(const std::string& file) {
  const std::filesystem::path dir = std::filesystem::path(file).parent_path();
  std::error_code ec;
  if (!dir.empty() && !std::filesystem::is_directory(dir, ec))
    throw mgd::InputError({}, "-o", "no folder '" + dir.string() + "' to write '" + file + "' in");
}

std::string defaultOutput(const std::string& pathFile) {
  return std::filesystem::path(pathFile).stem().string() + ".csv";
}

std::string partialPathFor(const std::string& out) {
  const std::string ext = ".csv";
  if (out.size() > ext.size() && out.compare(out.size() - ext.size(), ext.size(), ext) == 0)
    return out.substr(0, out.size() - ext.size()) + ".partial.csv";
  return out + ".partial.csv";
}

void printStats(const mgd::RunReport& rep) {
  const auto& st = rep.result.stats;
  std::fprintf(stderr,
               "stats (%s): steps %ld, rhs evals %ld, jacobian evals %ld, error-test failures %ld, "
               "convergence failures %ld, events %ld, plastic steps %ld\n",
               rep.result.integrator.c_str(), st.steps, st.rhsEvals, st.jacEvals, st.errTestFails, st.convFails,
               st.events, st.plasticSteps);
  if (st.sensRhsEvals)
    std::fprintf(stderr, "sensitivities: rhs evals %ld (2 model evaluations per parameter each; integrated with the "
                 "state as one system: its steps, failures and Jacobians above)\n", st.sensRhsEvals);
  const auto& iv = rep.result.invariants;
  std::fprintf(stderr,
               "invariants (largest residuals): seq over sigma_y %.3g, off the surface while flowing %.3g, alpha "
               "decrease %.3g, phi decrease %.3g J/kg, plastic increment/allowed %.3g, dissipation mismatch %.3g, stress "
               "target %.3g; steps redone %ld\n",
               iv.yieldExcess, iv.surfaceDistance, iv.alphaDecrease, iv.dissipationDecrease, iv.plasticJump,
               iv.dissipationMismatch, iv.stressTarget, iv.rejected);
  for (const auto& n : rep.result.notes) std::fprintf(stderr, "  %s\n", n.c_str());
  const auto& ev = rep.result.events;
  std::fprintf(stderr, "events (%zu%s):\n", ev.events.size() + static_cast<std::size_t>(ev.unlisted),
               ev.unlisted ? (", the first " + std::to_string(ev.events.size()) + " listed").c_str() : "");
  for (const auto& e : ev.events) std::fprintf(stderr, "  t = %-12.6g s  segment %zu  %s\n", e.t, e.segment + 1, e.name.c_str());
}

/// Where the wall time of `run` went (measured by the command, from the start to the last file written).
struct RunTiming {
  double wallSeconds = 0, writeSeconds = 0;
  std::size_t bytes = 0;
};

void printSummary(const mgd::RunReport& rep, const mgd::PathSpec& path, const std::string& out, const RunTiming& tm) {
  const auto& r = rep.result;
  const mgd::PointState& s = r.rows.back().state;
  const mgd::Mat3 sig = s.sigma();
  std::printf("mgdriver %s: %s, %ld steps, %zu rows -> %s (%.3g s wall: integration %.3g s, CSV write %.3g s, "
              "%.0f MB/s)\n",
              std::string(mgd::mgdriverVersion()).c_str(), r.integrator.c_str(), r.stepsUsed, r.rows.size(), out.c_str(),
              tm.wallSeconds, rep.wallSeconds, tm.writeSeconds,
              tm.writeSeconds > 0 ? static_cast<double>(tm.bytes) / tm.writeSeconds * 1e-6 : 0.0);
  // The last row is the final state unless the Output times stop before the path's end (a review: `Output
  // times 0` printed "final: t = 0 s" after a whole run).
  const double D = path.duration();
  if (s.t < D - mgd::kTimeMerge * D)
    std::printf("(the Output times end at t = %.6g s, before the path's end at %.6g s: the rows stop there)\n", s.t, D);
  std::printf("%s: t = %.6g s, J = %.6g, sxx = %.6g MPa, syy = %.6g MPa, p = %.6g MPa, seq = %.6g MPa,\n"
              "       U = %.6g J/kg, T = %.6g K, alpha = %.6g\n",
              s.t < D - mgd::kTimeMerge * D ? "last row" : "final", s.t, s.J(), sig(0, 0) * 1e-6, sig(1, 1) * 1e-6, s.p * 1e-6, mgd::vonMises(s.s) * 1e-6, s.U, s.T,
              s.alpha);
  if (rep.errorEstimate) {
    const mgd::ErrorEstimate& e = *rep.errorEstimate;
    if (!e.ok) {
      std::printf("error estimate: none (%s)\n", e.note.c_str());
    } else {
      std::printf("error estimate (max |err| / max |value|): overall %.3g (%s); %s\n", e.overall, e.worstColumn.c_str(),
                  e.method.c_str());
      std::string line = " ";
      for (const auto& [name, v] : e.columns) {
        char b[64];
        std::snprintf(b, sizeof b, " %s %.2g", name.c_str(), v);
        if (line.size() + std::strlen(b) > 110) {
          std::printf("%s\n", line.c_str());
          line = " ";
        }
        line += b;
      }
      if (line.size() > 1) std::printf("%s\n", line.c_str());
    }
  }
}

int cmdRun(const std::string& pathFile, std::string out, const mgd::RunOptions& opt, bool stats, bool estimate) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto since = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  };
  const mgd::Scene scene = mgd::loadScene(pathFile);
  printWarnings(scene);
  if (out.empty()) out = defaultOutput(pathFile);
  requireOutputFolder(out);
  mgd::RunReport rep = mgd::runScene(scene, opt);
  if (estimate && rep.result.ok) rep.errorEstimate = mgd::estimateError(scene, rep.options, rep);
  if (stats) printStats(rep);
  const std::string prov = mgd::provenancePathFor(out);
  // Where the result leaves the model's domain (warnings, not errors): the path's targets, then the rows.
  std::vector<mgd::Warning> domain = mgd::pathDomainWarnings(scene);
  for (auto& w : mgd::resultDomainWarnings(scene, rep.result.rows)) domain.push_back(std::move(w));
  if (!rep.result.ok) {
    const std::string partial = partialPathFor(out);
    mgd::writeCsvAtomically(partial, rep.result.rows, scene.path.hasShocks(), rep.physics.columns,
                             rep.result.sensitivityParams);
    mgd::writeFileAtomically(mgd::provenancePathFor(partial), mgd::provenanceJson(scene, rep, partial, domain));
    for (const auto& w : domain) std::cerr << mgd::formatLoc(w.loc) << "warning: " << w.message << "\n";
    std::cerr << "mgdriver: run failed: " << rep.result.failure << "\n"
              << "mgdriver: the " << rep.result.rows.size() << " rows computed until then are in '" << partial
              << "'; '" << out << "' was not written\n";
    return kExitFailed;
  }
  RunTiming tm;
  const auto w0 = std::chrono::steady_clock::now();
  tm.bytes = mgd::writeCsvAtomically(out, rep.result.rows, scene.path.hasShocks(), rep.physics.columns,
                                     rep.result.sensitivityParams);
  tm.writeSeconds = since(w0);
  mgd::writeFileAtomically(prov, mgd::provenanceJson(scene, rep, out, domain));
  tm.wallSeconds = since(t0);
  printSummary(rep, scene.path, out, tm);
  for (const auto& w : domain) std::printf("warning: %s%s\n", mgd::formatLoc(w.loc).c_str(), w.message.c_str());
  return kExitOk;
}

struct CompareCli {
  std::string fileA, fileB, runsDir, manifest, tolerancesFile, junit, json, plotsDir;
  std::vector<std::string> referenceDirs, tolSpecs;
  std::string rtol, atol, keyTol;  ///< read as text: checked here, one clear line when wrong
  bool quiet = false;
  mgd::CompareOptions opt;
};

/// A command-line number: finite and >= 0, or an InputError naming the option.
double nonNegative(const std::string& option, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v) || v < 0)
    throw mgd::InputError({}, option, "expected a finite number >= 0, got '" + text + "'");
  return v;
}

/// --tol NAME=RTOL[:ATOL] (NAME may hold wildcards) -> a tolerance entry for every scene; a NAME
/// given twice is an error.
std::vector<mgd::ToleranceEntry> parseColumnTolerances(const std::vector<std::string>& specs) {
  std::vector<mgd::ToleranceEntry> out;
  std::vector<std::string> given;
  for (const auto& spec : specs) {
    const auto eq = spec.find('=');
    if (eq == std::string::npos || eq == 0)
      throw mgd::InputError({}, "--tol", "expected NAME=RTOL[:ATOL], got '" + spec + "'");
    mgd::ToleranceEntry e;
    e.column = spec.substr(0, eq);
    e.loc = {"--tol " + spec, 0};
    for (std::size_t i = 0; i < out.size(); ++i)
      if (out[i].column == e.column)
        throw mgd::InputError({}, "--tol", "'" + e.column + "' is given twice ('" + given[i] + "' and '" + spec +
                                               "'); give it once");
    const std::string val = spec.substr(eq + 1);
    const auto colon = val.find(':');
    e.rtol = nonNegative("--tol " + e.column, val.substr(0, colon));
    if (colon != std::string::npos) e.atol = nonNegative("--tol " + e.column, val.substr(colon + 1));
    out.push_back(std::move(e));
    given.push_back(spec);
  }
  return out;
}

/// Each --tol must match a column of some reference compared (catches misspellings).
void checkTolMatches(const std::vector<mgd::ToleranceEntry>& tols, const std::vector<mgd::CompareOutcome>& pairs,
                     const std::string& key) {
  if (tols.empty()) return;
  std::vector<std::string> names;
  for (const auto& p : pairs) {
    try {
      const mgd::CsvReader header(p.reference);
      for (const auto& c : header.columns())
        if (c != key && std::find(names.begin(), names.end(), c) == names.end()) names.push_back(c);
    } catch (const mgd::InputError&) {
      // reported with its comparison
    }
  }
  for (const auto& t : tols) {
    const bool any =
        std::any_of(names.begin(), names.end(), [&](const std::string& n) { return mgd::wildcardMatch(t.column, n); });
    if (!any && !names.empty())
      throw mgd::InputError({}, "--tol", "'" + t.column + "' matches no column of the reference" +
                                             (pairs.size() > 1 ? "s" : "") + mgd::suggestion(t.column, names));
  }
}

/// For each failing column: DIR/SCENE.COLUMN.svg (the run over the reference) and
/// DIR/SCENE.COLUMN.diff.svg (a - b at the reference points, from DIR/SCENE.COLUMN.diff.csv).
void plotFailures(const mgd::CompareResult& r, const std::string& dir) {
  std::filesystem::create_directories(dir);
  for (const auto& c : r.columns) {
    if (c.pass || c.missing) continue;
    const std::string base = (std::filesystem::path(dir) / (r.scene + "." + c.name)).string();
    std::string csv = r.key + ",run,reference,a_minus_b\n";
    char buf[32];
    for (std::size_t k = 0; k < r.referenceKeys.size(); ++k) {
      const double a = c.runValues[k], b = c.referenceValues[k];
      for (const double v : {r.referenceKeys[k], a, b, a - b}) {
        if (std::isfinite(v)) {  // else empty: no value
          std::snprintf(buf, sizeof buf, "%.17g", v);
          csv += buf;
        }
        csv += ',';
      }
      csv.back() = '\n';
    }
    mgd::writeFileAtomically(base + ".diff.csv", csv);
    mgd::PlotSpec over;
    over.output = base + ".svg";
    over.title = r.scene + ": " + c.name + " (FAIL)";
    over.xLabel = r.key;
    over.yLabel = c.name;
    mgd::PlotSeries ref;
    ref.file = r.fileB;
    ref.xColumn = r.key;
    ref.yColumn = c.name;
    ref.title = "reference";
    ref.style = mgd::PlotSeries::Style::Points;
    mgd::PlotSeries run = ref;
    run.file = r.fileA;
    run.title = "run";
    run.style = mgd::PlotSeries::Style::Line;
    over.series = {ref, run};
    std::cerr << mgd::renderPlot(over);
    mgd::PlotSpec diff = over;
    diff.output = base + ".diff.svg";
    diff.title = r.scene + ": " + c.name + ", run - reference";
    diff.yLabel = c.name + ": a - b";
    mgd::PlotSeries d;
    d.file = base + ".diff.csv";
    d.xColumn = r.key;
    d.yColumn = "a_minus_b";
    d.title = "a - b";
    d.style = mgd::PlotSeries::Style::LinesPoints;
    diff.series = {d};
    std::cerr << mgd::renderPlot(diff);
  }
}

/// Writes the reports asked for; one that cannot be written (an old one is removed) makes the exit 2.
int writeCompareReports(const std::string& junit, const std::string& json,
                        const std::vector<mgd::CompareOutcome>& outcomes, int rc) {
  for (const bool isJUnit : {true, false}) {
    const std::string& path = isJUnit ? junit : json;
    if (path.empty()) continue;
    try {
      mgd::writeFileAtomically(path, isJUnit ? mgd::compareJUnit(outcomes) : mgd::compareJson(outcomes, rc));
    } catch (const std::exception& e) {
      std::cerr << "mgdriver: cannot write the " << (isJUnit ? "JUnit" : "JSON") << " report: " << e.what() << "\n";
      std::remove(path.c_str());
      rc = kExitBadInput;
    }
  }
  return rc;
}

/// A command line CLI11 rejected: the compare reports named on it still say so (value of --junit,
/// --json as "--junit F" or "--junit=F").
void reportParseError(int argc, char** argv, const std::string& message) {
  if (argc < 2 || std::string(argv[1]) != "compare") return;
  std::string junit, json;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    for (const auto& [flag, target] : {std::pair<std::string, std::string*>{"--junit", &junit}, {"--json", &json}}) {
      if (a == flag && i + 1 < argc) *target = argv[i + 1];
      if (a.compare(0, flag.size() + 1, flag + "=") == 0) *target = a.substr(flag.size() + 1);
    }
  }
  if (junit.empty() && json.empty()) return;
  mgd::CompareOutcome o;
  o.scene = "mgdriver compare";
  o.error = "command line: " + message;
  o.timestamp = mgd::utcTimestamp();
  (void)writeCompareReports(junit, json, {o}, kExitBadInput);
}

/// The comparisons; fills outcomes (each file's result or error) and returns the exit code.
int runComparisons(CompareCli& c, std::vector<mgd::CompareOutcome>& outcomes) {
  mgd::CompareOptions& opt = c.opt;
  if (!c.rtol.empty()) opt.rtol = nonNegative("--rtol", c.rtol);
  if (!c.atol.empty()) opt.atol = nonNegative("--atol", c.atol);
  if (!c.keyTol.empty()) opt.keyTolerance = nonNegative("--key-tol", c.keyTol);
  const bool folder = !c.runsDir.empty();
  if (folder && (!c.fileA.empty() || !c.fileB.empty()))
    throw mgd::InputError({}, "--runs", "give either RUN.csv REFERENCE.csv or --runs DIR, not both");
  if (!folder && (c.fileA.empty() || c.fileB.empty()))
    throw mgd::InputError({}, "compare", "expected RUN.csv REFERENCE.csv, or --runs DIR with --references DIR or --manifest FILE");
  if (folder && c.referenceDirs.empty() == c.manifest.empty())
    throw mgd::InputError({}, "--runs", "needs either --references DIR (repeatable) or --manifest FILE");
  if (!folder && (!c.referenceDirs.empty() || !c.manifest.empty()))
    throw mgd::InputError({}, c.manifest.empty() ? "--references" : "--manifest", "goes with --runs DIR");
  if (!c.plotsDir.empty() && !mgd::gnuplotAvailable())
    throw mgd::InputError({}, "--plots", "needs gnuplot on PATH (Debian/Ubuntu: apt-get install gnuplot-nox)");
  if (!c.tolerancesFile.empty()) opt.tolerances = mgd::loadToleranceFile(c.tolerancesFile);
  const auto cliTols = parseColumnTolerances(c.tolSpecs);
  opt.tolerances.insert(opt.tolerances.end(), cliTols.begin(), cliTols.end());
  opt.keepValues = !c.plotsDir.empty();

  std::vector<std::string> unmatched;
  std::vector<mgd::CompareOutcome> pairs;
  if (!folder) {
    mgd::CompareOutcome o;
    o.run = c.fileA;
    o.reference = c.fileB;
    o.scene = std::filesystem::path(c.fileB).stem().string();
    pairs.push_back(o);
  } else {
    pairs = c.manifest.empty() ? mgd::pairsByName(c.runsDir, c.referenceDirs, unmatched)
                               : mgd::pairsFromManifest(c.runsDir, c.manifest, unmatched);
  }
  checkTolMatches(cliTols, pairs, opt.key);

  bool anyError = false, anyFail = false;
  for (auto& o : pairs) {
    o.timestamp = mgd::utcTimestamp();
    const auto t0 = std::chrono::steady_clock::now();
    if (!o.missingRun) {
      mgd::CompareOptions each = opt;
      if (!o.key.empty()) each.key = o.key;
      each.scene = o.scene;
      try {
        o.result = mgd::compareFiles(o.run, o.reference, each);
      } catch (const mgd::InputError& e) {
        if (!folder) throw;
        o.error = e.what();
      }
    }
    o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (o.result) std::cout << mgd::compareReport(*o.result, c.quiet);
    else std::cout << mgd::outcomeLine(o);
    if (!o.error.empty()) std::cerr << "mgdriver: " << o.error << "\n";
    anyError = anyError || !o.error.empty();
    anyFail = anyFail || !o.pass();
    outcomes.push_back(o);
    if (o.result && !o.result->pass && !c.plotsDir.empty()) plotFailures(*o.result, c.plotsDir);
  }
  if (folder) {
    for (const auto& u : unmatched) std::cout << "note: no reference for run '" << u << "' (not compared)\n";
    std::cout << mgd::compareSummary(outcomes);
  }
  return anyError ? kExitBadInput : anyFail ? kExitFailed : kExitOk;
}

/// compare: every outcome, a bad input included, leaves its reports (--junit, --json) written;
/// a report that cannot be written is exit 2.
int cmdCompare(CompareCli& c) {
  std::vector<mgd::CompareOutcome> outcomes;
  int rc = kExitBadInput;
  try {
    rc = runComparisons(c, outcomes);
  } catch (const mgd::InputError& e) {
    std::cerr << "mgdriver: " << e.what() << "\n";
    mgd::CompareOutcome o;
    o.scene = c.fileB.empty() ? "mgdriver compare" : std::filesystem::path(c.fileB).stem().string();
    o.run = c.fileA.empty() ? c.runsDir : c.fileA;
    o.reference = c.fileB;
    o.error = e.what();
    o.timestamp = mgd::utcTimestamp();
    outcomes.push_back(o);
    rc = kExitBadInput;
  } catch (const std::exception& e) {  // e.g. a plot gnuplot could not draw
    std::cerr << "mgdriver: " << e.what() << "\n";
    rc = kExitBadInput;
  }
  return writeCompareReports(c.junit, c.json, outcomes, rc);
}

struct SweepCli {
  std::string pathFile, output, eachDir, sample = "grid";
  std::vector<std::string> params;
  long count = 0;
  unsigned long long seed = 1;
  int jobs = 0;
  bool estimateError = false;
};

/// Members are split over MPI ranks round-robin (member i on rank i mod size); rank 0 gathers the
/// rows and writes the summary, identical to a single-process run's but for wall_s.
struct HugoniotCli {
  std::string file, material, up, stress, eta, data, output = "hugoniot.csv";
  bool strengthless = false, single = false, release = false;
  double reshock = 0.0, rise = 1e-9;
  int jobs = 0;
};

/// A:B:N -> (A, B, N); A, B finite, N >= 1 (N = 1: A alone, B must equal A).
void parseRange(const std::string& text, const char* option, double scale, mgd::HugoniotOptions& o) {
  const auto c1 = text.find(':'), c2 = text.find(':', c1 == std::string::npos ? c1 : c1 + 1);
  auto bad = [&](const std::string& why) {
    return mgd::InputError({}, option, "expected A:B:N (from A to B in N points), got '" + text + "'" + why);
  };
  if (c1 == std::string::npos || c2 == std::string::npos) throw bad("");
  double a = 0, b = 0;
  long n = 0;
  try {
    std::size_t k = 0;
    const std::string sa = text.substr(0, c1), sb = text.substr(c1 + 1, c2 - c1 - 1), sn = text.substr(c2 + 1);
    a = std::stod(sa, &k);
    if (k != sa.size()) throw bad("");
    b = std::stod(sb, &k);
    if (k != sb.size()) throw bad("");
    n = std::stol(sn, &k);
    if (k != sn.size()) throw bad("");
  } catch (const std::logic_error&) {
    throw bad("");
  }
  if (!(std::isfinite(a) && std::isfinite(b)) || !(a > 0.0) || !(b >= a)) throw bad(": need 0 < A <= B");
  if (n < 1 || n > 100000) throw bad(": need 1 <= N <= 100000");
  if (n == 1 && b != a) throw bad(": one point (N = 1) needs A = B");
  o.from = a * scale;
  o.to = b * scale;
  o.count = n;
}

int cmdHugoniot(const HugoniotCli& c, const mgd::RunOptions& run) {
  requireOutputFolder(c.output);
  mgd::HugoniotOptions o;
  o.run = run;
  const int given = !c.up.empty() + !c.stress.empty() + !c.eta.empty();
  if (given != 1) throw mgd::InputError({}, "--up", "give exactly one of --up A:B:N (m/s), --stress A:B:N (MPa), --eta A:B:N");
  if (!c.up.empty()) {
    o.by = mgd::ShockTarget::ParticleVelocity;
    parseRange(c.up, "--up", 1.0, o);
  } else if (!c.stress.empty()) {
    o.by = mgd::ShockTarget::LongitudinalStress;
    parseRange(c.stress, "--stress", 1e6, o);
  } else {
    o.by = mgd::ShockTarget::Eta;
    parseRange(c.eta, "--eta", 1.0, o);
    if (!(o.to < 1.0)) throw mgd::InputError({}, "--eta", "the compressions must be below 1");
  }
  if (c.reshock != 0.0) {
    if (!(c.reshock > 1.0)) throw mgd::InputError({}, "--reshock", "FACTOR must exceed 1 (the reshock target is FACTOR x the shock's)");
    o.reshock = c.reshock;
  }
  o.strengthless = c.strengthless;
  o.single = c.single;
  o.release = c.release;
  o.rise = c.rise;
  o.jobs = c.jobs;
  if (!mgd::makeIntegrator(run.integrator))
    throw mgd::InputError({}, "--integrator", "unknown integrator '" + run.integrator + "'" +
                                                  mgd::suggestion(run.integrator, mgd::integratorNames()));
  const mgd::Scene scene = mgd::hugoniotScene(c.file, c.material);
  printWarnings(scene);
  std::vector<std::pair<double, double>> data;
  if (!c.data.empty()) data = mgd::readUsUpData(c.data);
  const auto t0 = std::chrono::steady_clock::now();
  const auto pts = mgd::computeHugoniot(scene, o);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  mgd::writeFileAtomically(c.output, mgd::renderHugoniotCsv(pts, o));
  std::size_t failed = 0, split = 0;
  for (const auto& p : pts) {
    failed += !p.ok;
    split += p.ok && p.split;
  }
  std::printf("hugoniot of '%s'%s: %zu points (%zu split into an elastic precursor and a plastic shock, %zu failed) "
              "in %.3g s -> %s\n",
              scene.material().id.c_str(), c.strengthless ? " (strengthless)" : "", pts.size(), split, failed, wall,
              c.output.c_str());
  for (std::size_t i = 0; i + 1 < pts.size(); ++i)
    if (pts[i].ok && pts[i + 1].ok && pts[i].melt == 0 && pts[i + 1].melt == 1)
      std::printf("melt: T reaches the melt temperature between points %zu and %zu: p %.6g .. %.6g MPa, T %.6g .. %.6g K\n",
                  i + 1, i + 2, pts[i].shock.p * 1e-6, pts[i + 1].shock.p * 1e-6, pts[i].shock.T, pts[i + 1].shock.T);
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (!pts[i].ok) std::fprintf(stderr, "point %zu (target %.6g): %s\n", i + 1, pts[i].target, pts[i].message.c_str());
  if (!data.empty()) {
    const auto r = mgd::dataResiduals(pts, data);
    std::printf("data %s: %zu points inside the computed up range (%zu outside); the data's own line Us = %.1f + %.4f up, "
                "scatter %.2f m/s; residual (data - model) rms %.2f m/s, mean %.2f m/s; chi2 %.1f (%zu dof, 99 %% "
                "quantile %.1f)",
                c.data.c_str(), r.n, r.outside, r.fitA, r.fitB, r.scatter, r.rms, r.mean, r.chi2, r.n, r.chi2q99);
    if (r.nLow) std::printf("; below the highest split point: %zu points, rms %.2f m/s", r.nLow, r.rmsLow);
    std::printf("\n");
  }
  return failed ? kExitFailed : kExitOk;
}

int cmdSweep(const SweepCli& c, const mgd::RunOptions& run) {
  int rank = 0, size = 1;
#ifdef MGD_WITH_MPI
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
#endif
  const mgd::Scene scene = mgd::loadScene(c.pathFile);
  requireOutputFolder(c.output);
  if (rank == 0) printWarnings(scene);
  const std::vector<std::string> sensitivities = mgd::checkSensitivities(scene, run);  // once, before any member
  const bool lhs = c.sample == "lhs";
  if (!lhs && c.sample != "grid")
    throw mgd::InputError({}, "--sample", "expected grid or lhs, got '" + c.sample + "'");
  if (!lhs && c.count > 0) throw mgd::InputError({}, "--count", "goes with --sample lhs (a grid's size is the product of the COUNTs)");
  std::vector<mgd::SweepParam> params;
  for (const auto& p : c.params)
    params.push_back(mgd::parseSweepParam(p, lhs ? mgd::SweepSampling::LatinHypercube : mgd::SweepSampling::Grid));
  if (lhs && c.count < 1) throw mgd::InputError({}, "--count", "--sample lhs needs --count N >= 1");
  const auto members = mgd::sweepMembers(params, lhs ? mgd::SweepSampling::LatinHypercube : mgd::SweepSampling::Grid,
                                         c.count, c.seed);
  if (!members.empty()) {  // bad names fail here once, before any run
    try {
      (void)mgd::applySweepMember(scene, params, members.front());
    } catch (const mgd::InputError& e) {
      if (e.detail().find("not a property") != std::string::npos || e.detail().find("no segment") != std::string::npos ||
          e.detail().find("unknown segment") != std::string::npos || e.detail().find("has no target") != std::string::npos ||
          e.detail().find("is not a Shock") != std::string::npos)
        throw;
    }
  }
  std::vector<std::size_t> mine;
  for (std::size_t i = static_cast<std::size_t>(rank); i < members.size(); i += static_cast<std::size_t>(size)) mine.push_back(i);
  mgd::SweepOptions so;
  so.run = run;
  so.run.sensitivities = sensitivities;
  so.jobs = c.jobs;
  so.eachDir = c.eachDir;
  so.progress = rank == 0;
  so.estimateError = c.estimateError;
  mgd::SweepSummary sum = mgd::runSweep(scene, params, members, so, mine);
  long failed = sum.failed;
#ifdef MGD_WITH_MPI
  // Gather "index \x1f row \x1e" records of every rank on rank 0.
  std::string mineText;
  for (std::size_t i : mine) mineText += std::to_string(i) + '\x1f' + sum.rows[i] + '\x1e';
  int len = static_cast<int>(mineText.size());
  std::vector<int> lens(static_cast<std::size_t>(size)), offs(static_cast<std::size_t>(size));
  MPI_Gather(&len, 1, MPI_INT, lens.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::string all;
  if (rank == 0) {
    int total = 0;
    for (int r = 0; r < size; ++r) offs[static_cast<std::size_t>(r)] = total, total += lens[static_cast<std::size_t>(r)];
    all.resize(static_cast<std::size_t>(total));
  }
  MPI_Gatherv(mineText.data(), len, MPI_CHAR, all.data(), lens.data(), offs.data(), MPI_CHAR, 0, MPI_COMM_WORLD);
  long failedAll = 0;
  MPI_Allreduce(&failed, &failedAll, 1, MPI_LONG, MPI_SUM, MPI_COMM_WORLD);
  failed = failedAll;
  if (rank == 0) {
    std::size_t pos = 0;
    while (pos < all.size()) {
      const std::size_t us = all.find('\x1f', pos), rs = all.find('\x1e', us);
      sum.rows[std::stoul(all.substr(pos, us - pos))] = all.substr(us + 1, rs - us - 1);
      pos = rs + 1;
    }
  }
#endif
  if (rank == 0) {
    std::string text = sum.header + "\n";
    for (const auto& r : sum.rows) text += r + "\n";
    mgd::writeFileAtomically(c.output, text);
    std::printf("sweep: %zu members (%s), %ld failed -> %s\n", members.size(), lhs ? "lhs" : "grid", failed,
                c.output.c_str());
    if (failed > 0)
      for (const auto& r : sum.rows)
        if (r.find(",failed,") != std::string::npos) std::fprintf(stderr, "failed member: %s\n", r.substr(0, 200).c_str());
  }
  return failed > 0 ? kExitFailed : kExitOk;
}

struct VerifyCli {
  std::string pathFile, csvFile;
  std::vector<std::string> aliases;
  bool lagged = false, notLagged = false;
};

int cmdVerify(const VerifyCli& c, mgd::VerifyOptions opt) {
  const mgd::Scene scene = mgd::loadScene(c.pathFile);
  for (const auto& a : c.aliases) {
    const auto eq = a.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == a.size())
      throw mgd::InputError({}, "--alias", "expected NAME=COLUMN, got '" + a + "'");
    opt.aliases[a.substr(0, eq)] = a.substr(eq + 1);
  }
  if (c.lagged) opt.laggedPressure = true;
  if (c.notLagged) opt.laggedPressure = false;
  const mgd::VerifyResult r = mgd::verifyFile(scene, c.csvFile, opt);
  std::cout << mgd::verifyReport(r);
  return r.pass() ? kExitOk : kExitFailed;
}

int cmdCheck(const std::string& pathFile) {
  const mgd::Scene scene = mgd::loadScene(pathFile);
  std::cout << mgd::checkReport(scene);
  return kExitOk;
}

}  // namespace

int runMain(int argc, char** argv);

int main(int argc, char** argv) {
#ifdef MGD_WITH_MPI
  MPI_Init(&argc, &argv);
  const int rc = runMain(argc, argv);
  MPI_Finalize();
  return rc;
#else
  return runMain(argc, argv);
#endif
}

int runMain(int argc, char** argv) {
  CLI::App app{"mgdriver: single-point driver for the Mie-Gruneisen elastic-plastic material (MGEOSMaterial)"};
  app.set_version_flag("--version", std::string(mgd::mgdriverVersion()));
  app.require_subcommand(1);

  std::string pathFile, out;
  mgd::RunOptions opt;
  long steps = 0;
  auto* run = app.add_subcommand("run", "Drive the material of PATHFILE along its path and write the CSV history");
  run->add_option("PATHFILE", pathFile, "path file (material blocks + one Path block)")->required();
  run->add_option("-o,--output", out, "output CSV (default: PATHFILE's name with .csv, in the current folder)");
  bool stats = false;
  std::string integratorHelp = "integrator:";
  for (const auto& e : mgd::integratorTable())
    integratorHelp += std::string("\n  ") + std::string(e.name) + ": " + std::string(e.summary);
  auto* integOpt = run->add_option("--integrator", opt.integrator, integratorHelp)->capture_default_str();
  run->add_flag("--stats", stats, "print integrator statistics and the physics decisions on stderr");
  bool estimate = false;
  run->add_flag("--estimate-error", estimate,
                "estimate the global error of every column from a second run at a tighter setting (rtol/1000 and "
                "atol/1000; incremental: 4x the steps with Richardson's first-order correction); printed in the "
                "summary and written to the provenance");
  run->add_flag("--no-skip", opt.noSkip, "integrate every part of the physics (no skipping of unneeded parts)");
  run->add_option("--columns", opt.columns, "output columns (default: all), e.g. --columns sxx_MPa,p_MPa,T_K")
      ->delimiter(',');
  run->add_option("--sensitivity", opt.sensitivities,
                  "forward sensitivities (CVODES; cvode-bdf or cvode-adams): material keywords (S1, Ajc, G, ...) or "
                  "Temperature; adds d(column)/d(parameter) columns, e.g. dsxx_MPa/dAjc, per unit of the input value")
      ->delimiter(',');
  run->add_option("--steps", steps, "incremental: total step count (default: the path's Steps, else 10000); implies "
                                     "--integrator incremental")
      ->check(CLI::Range(1L, 1000000000L));
  run->add_option("--rtol", opt.rtol, "relative tolerance of error-controlled integrators, at most 1e-3")
      ->check(kTolerance)->capture_default_str();
  run->add_option("--atol", opt.atol,
                  "absolute tolerance of error-controlled integrators, in units of each state's natural scale "
                  "(default: 1e-3 x rtol), at most 1e-3")
      ->check(kTolerance);

  auto* check = app.add_subcommand("check", "Validate PATHFILE and print K0, CTE, eta_max, wave speeds, HEL");
  std::string checkFile;
  check->add_option("PATHFILE", checkFile, "path file to validate")->required();

  auto* compare = app.add_subcommand(
      "compare",
      "Compare RUN.csv with REFERENCE.csv, or a folder of runs with their references: columns matched by name, the "
      "run interpolated onto the reference's key (never extrapolated), |a - b| <= atol + rtol max|b| per column "
      "(per-unit defaults, README). Exit 0 all pass, 1 a difference, 2 bad input or a report not written.");
  CompareCli cc;
  compare->add_option("RUN", cc.fileA, "CSV to check");
  compare->add_option("REFERENCE", cc.fileB, "reference CSV");
  compare->add_option("--runs", cc.runsDir, "folder mode: the folder of run CSVs");
  compare->add_option("--references", cc.referenceDirs,
                      "folder mode: a folder of reference CSVs, each paired with the run of the same file name "
                      "(repeatable; a reference without a run fails)");
  compare->add_option("--manifest", cc.manifest,
                      "folder mode: pairs from FILE, lines 'RUN REFERENCE [key=COLUMN]' (REFERENCE relative to FILE)");
  compare->add_option("--tolerances", cc.tolerancesFile,
                      "tolerance file: lines 'SCENE COLUMN [rtol=X] [atol=X] [empty=allow|fail]', wildcards allowed, "
                      "later lines override earlier ones (e.g. reference/tolerances.txt)");
  compare->add_option("--rtol", cc.rtol, "relative tolerance of every column, replacing the per-unit defaults");
  compare->add_option("--atol", cc.atol, "absolute tolerance of every column, replacing the per-unit defaults");
  compare->add_option("--tol", cc.tolSpecs,
                      "per-column tolerance NAME=RTOL[:ATOL] (NAME may hold wildcards; repeatable, once per NAME); "
                      "overrides the tolerance file");
  compare->add_option("--columns", cc.opt.columns, "compare only these columns (default: every reference column but "
                                                   "the key and segment)")
      ->delimiter(',');
  compare->add_option("--key", cc.opt.key, "independent variable, monotone (increasing or decreasing) in both files")
      ->capture_default_str();
  compare->add_option("--key-tol", cc.keyTol,
                      "the run must reach the reference's key range within X times its span (default 1e-9)");
  compare->add_flag("--same-grid", cc.opt.sameGrid, "fail unless the run has exactly the reference's keys");
  compare->add_option("--junit", cc.junit, "also write a JUnit XML report to FILE (one suite per file)");
  compare->add_option("--json", cc.json, "also write a JSON report to FILE (the same content)");
  compare->add_flag("--quiet", cc.quiet, "print failures only");
  compare->add_option("--plots", cc.plotsDir,
                      "on failure, draw each failing column (run over reference, and a - b) into DIR (needs gnuplot)");

  auto* bench = app.add_subcommand("bench", "Work-precision report of every integrator on the bench scenes");
  mgd::BenchOptions benchOpt;
  bench->add_option("-o,--output", benchOpt.output, "bench CSV")->capture_default_str();
  bench->add_flag("--quick", benchOpt.quick, "3 settings per integrator, median of 3 repeats; with --sweep a smoke run "
                                          "(16, 4 and 9 members, one repeat, no speed-up gate)");
  bool sweepBench = false;
  bench->add_flag("--sweep", sweepBench, "instead: the sweep scaling bench (400 members, 1 vs 2 threads); with -o "
                                        "its timings as CSV (members, jobs, repeats, median_wall_s)");
  bench->add_option("--paths", benchOpt.pathsDir, "folder of the shipped scenes (default: ./paths, else the source tree's)");
  bench->add_option("--plots", benchOpt.plotDir, "folder for the work-precision SVGs (default: next to the CSV)");

  auto* plot = app.add_subcommand("plot", "Draw a run's columns over its reference into an SVG (needs gnuplot-nox)");
  std::string plotRun, plotRef, plotOut, plotPreset = "stress-strain";
  plot->add_option("RUN", plotRun, "run CSV, or a sweep's --each folder: every member overlaid, the legend giving its "
                                   "swept values (from the folder's members.csv)")->required();
  plot->add_option("REFERENCE", plotRef, "reference CSV (optional; e.g. reference/converged/SCENE.csv)");
  plot->add_option("--preset", plotPreset, "stress-strain, p-J, T-t or Us-up (Us-up draws the Marsh 1980 points "
                                           "given as REFERENCE reference/hugoniot/copper_marsh1980.csv)")
      ->capture_default_str();
  plot->add_option("-o,--output", plotOut, "output .svg or .png (default: RUN with the preset's name and .svg)");
  std::string plotX, plotY;
  plot->add_option("--x", plotX, "x column (with --y: any two columns instead of a preset)");
  plot->add_option("--y", plotY, "y column");

  auto* sweep = app.add_subcommand("sweep", "Parameter study: one path, many parameter sets, one summary row each");
  SweepCli sw;
  sweep->add_option("PATHFILE", sw.pathFile, "path file")->required();
  sweep->add_option("--param", sw.params,
                    "NAME=START:STOP:COUNT or NAME=v1,v2,... (repeatable); NAME: a material property in input units "
                    "(S1, gamma0, Ajc, ...), Temperature, or segK.duration / segK.Fij / segK.sij / segK.shock")
      ->required();
  sweep->add_option("--sample", sw.sample, "grid (product of the lists) or lhs (seeded Latin hypercube)")->capture_default_str();
  sweep->add_option("--count", sw.count, "lhs: number of members");
  sweep->add_option("--seed", sw.seed, "lhs: seed")->capture_default_str();
  sweep->add_option("--jobs", sw.jobs, "threads (default: all cores)")->check(CLI::Range(1, 4096));
  sweep->add_option("-o,--output", sw.output, "summary CSV")->required();
  sweep->add_option("--each", sw.eachDir, "also write every member's CSV into this folder");
  sweep->add_option("--integrator", opt.integrator, "integrator of every member")->capture_default_str();
  sweep->add_option("--rtol", opt.rtol, "relative tolerance, at most 1e-3")->check(kTolerance);
  sweep->add_option("--atol", opt.atol, "absolute tolerance (default: 1e-3 x rtol), at most 1e-3")->check(kTolerance);
  sweep->add_option("--sensitivity", opt.sensitivities,
                    "add the final state's sensitivities d<column>/d<parameter> (as run --sensitivity) to the summary")
      ->delimiter(',');
  sweep->add_flag("--estimate-error", sw.estimateError,
                  "add an error_estimate column: each member's estimated global error (max over columns of "
                  "max |err| / max |value|, from a second run at a tighter setting, as run --estimate-error)");

  // mgdriver fit (issue 13): calibration by bounded least squares (src/fit.cpp).
  mgd::FitCliOptions fc;
  std::string fitJacobian;
  auto* fit = app.add_subcommand("fit", "Fit material parameters to curves and Us-up shock data (bounded least "
                                        "squares, Ceres Levenberg-Marquardt): values, standard errors, correlations");
  fit->add_option("FITFILE", fc.fitFile, "fit file: Parameter, Dataset curve|shock, ... lines (README \"Fitting\")")->required();
  fit->add_option("-o,--output", fc.outDir, "folder for report.txt, material.mat and one data-vs-fit CSV per dataset "
                                            "(default: FITFILE's name + _fit)");
  fit->add_option("--plot", fc.plotDir, "draw each dataset's data and fit into this folder (gnuplot)");
  fit->add_option("--jacobian", fitJacobian, "sensitivity (CVODES forward sensitivities), fd (forward differences), "
                                             "fd-central (central differences) or auto (sensitivity where the integrator has it; the default)");
  fit->add_option("--max-iterations", fc.maxIterations, "Levenberg-Marquardt iterations (default: the file's, or 50)")
      ->check(CLI::Range(1, 100000));
  fit->add_option("--jobs", fc.jobs, "threads (default: all cores)")->check(CLI::Range(1, 4096));

  auto* hugoniot = app.add_subcommand(
      "hugoniot",
      "The principal Hugoniot of a material: one Rankine-Hugoniot shock from rest per point (the engine of the path "
      "language's Shock: an elastic precursor and a plastic shock below overdrive), as CSV; optionally each state's "
      "release to zero longitudinal stress, a reshock, and residuals against measured Us-up data");
  HugoniotCli hc;
  hugoniot->add_option("MATERIAL_OR_PATH", hc.file, "a file with Material blocks (and optionally a Path: its "
                                                     "material and Temperature are used)")->required();
  hugoniot->add_option("--material", hc.material, "the material id (a file with several)");
  hugoniot->add_option("--up", hc.up, "particle velocities A:B:N, m/s");
  hugoniot->add_option("--stress", hc.stress, "longitudinal stresses A:B:N, MPa");
  hugoniot->add_option("--eta", hc.eta, "compressions eta = 1 - J, A:B:N");
  hugoniot->add_flag("--strengthless", hc.strengthless, "G = 0: the hydrodynamic Hugoniot");
  hugoniot->add_flag("--single", hc.single, "one jump per point even below overdrive (no elastic precursor)");
  hugoniot->add_flag("--release", hc.release,
                     "add each state's release to zero longitudinal stress: end state, free-surface velocity u_fs and "
                     "u_fs / (2 up), residual temperature");
  hugoniot->add_option("--reshock", hc.reshock, "add a reshock from each state to FACTOR x its target (same quantity; FACTOR > 1)");
  hugoniot->add_option("--rise", hc.rise, "shock rise time, s (rate-dependent hardening)")->check(kPositive)
      ->capture_default_str();
  hugoniot->add_option("--data", hc.data, "measured Us-up CSV (Marsh format: Up_km_s, Us_km_s; or up_m_s, Us_m_s): "
                                          "print the residuals against the computed Us(up)");
  hugoniot->add_option("-o,--output", hc.output, "output CSV")->capture_default_str();
  hugoniot->add_option("--jobs", hc.jobs, "threads over points (default: all cores)")->check(CLI::Range(1, 4096));
  hugoniot->add_option("--integrator", opt.integrator, "integrator of the shock rises and releases")->capture_default_str();
  hugoniot->add_option("--rtol", opt.rtol, "relative tolerance, at most 1e-3")->check(kTolerance);
  hugoniot->add_option("--atol", opt.atol, "absolute tolerance (default: 1e-3 x rtol), at most 1e-3")->check(kTolerance);

  auto* verify = app.add_subcommand(
      "verify",
      "Re-check a finished RUN.csv against the model's invariants: p = EOS(J, U) (eos), U - U0 - int (J/rho0) "
      "sigma:D dt - q = 0 by the trapezoid rule over the rows, Rankine-Hugoniot across shocks (energy, "
      "rankine-hugoniot), seq <= sigma_y(alpha, rate, T, p) and seq = sigma_y while alpha increases (yield-bound, "
      "yield-flow), alpha and phi non-decreasing (alpha-monotone, phi-monotone), the prescribed stresses "
      "(stress-targets). One line per check with its worst row; exit 0 if all pass, 1 if one fails, 2 bad input "
      "(a missing required column names the file and the column). Works on other codes' CSVs with SPEC's "
      "columns (see --alias, --allow-missing).");
  VerifyCli vc;
  mgd::VerifyOptions verifyOpt;
  verify->add_option("PATHFILE", vc.pathFile, "the path file the result was computed from (material and path)")
      ->required();
  verify->add_option("RUN", vc.csvFile, "the result CSV (SPEC §6 columns; a provenance sidecar is read if present)")
      ->required();
  verify->add_option("--tol", verifyOpt.tolScale, "scale every tolerance by X (default 1)")
      ->check(kPositive)->capture_default_str();
  verify->add_flag("--allow-missing", verifyOpt.allowMissing,
                   "skip the checks whose columns are missing instead of failing with exit 2 (absent F components "
                   "are the identity's where the path never changes them; J = det F, p = -tr(sigma)/3, seq from sigma)");
  verify->add_option("--alias", vc.aliases,
                     "NAME=COLUMN: read SPEC column NAME from the file's COLUMN (repeatable), e.g. "
                     "U_J_kg=work_J_per_kg for NairnMPM's archive");
  auto* lagFlag = verify->add_flag("--lagged-pressure", vc.lagged,
                                   "the rows hold p from U at the start of the step (incremental, NairnMPM): the eos "
                                   "and energy tolerances include one row's energy change (default: from the "
                                   "provenance sidecar's integrator)");
  verify->add_flag("--no-lagged-pressure", vc.notLagged, "the rows are consistent states (override the provenance)")
      ->excludes(lagFlag);

  // An unknown first word is an unknown subcommand (CLI11 alone says only "A subcommand is required").
  if (argc >= 2 && argv[1][0] != '-') {
    std::vector<std::string> names;
    for (const auto* sc : app.get_subcommands([](const CLI::App*) { return true; })) names.push_back(sc->get_name());
    if (std::find(names.begin(), names.end(), argv[1]) == names.end()) {
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      std::cerr << "mgdriver: error: unknown subcommand '" << argv[1] << "'" << mgd::suggestion(argv[1], names)
                << "; expected one of " << list << " (mgdriver --help)\n";
      return kExitBadInput;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    reportParseError(argc, argv, e.what());
    return kExitBadInput;
  }
  try {
    if (steps > 0) opt.steps = steps;
    opt.integratorGiven = integOpt->count() > 0;
    if ((*run || *sweep) && !knownIntegrator(opt.integrator)) {
      std::string list;
      for (const auto& n : mgd::integratorNames()) list += (list.empty() ? "" : ", ") + n;
      throw mgd::InputError({}, "--integrator", "unknown integrator '" + opt.integrator + "'" +
                                                    mgd::suggestion(opt.integrator, mgd::integratorNames()) +
                                                    "; expected one of " + list);
    }
    if (steps > 0 && opt.integratorGiven && opt.integrator != "incremental")
      throw mgd::InputError({}, "--steps",
                            "sets the step count of --integrator incremental (the fixed-step scheme) only; " +
                                opt.integrator + " chooses its own steps from --rtol and --atol (drop --steps, or "
                                                 "use --integrator incremental)");
    if (steps > 0 && !opt.integratorGiven) {  // --steps means the fixed-step scheme
      opt.integrator = "incremental";
      opt.integratorGiven = true;
    }
    if (*run) return cmdRun(pathFile, out, opt, stats, estimate);
    if (*check) return cmdCheck(checkFile);
    if (*verify) return cmdVerify(vc, verifyOpt);
    if (*sweep) return cmdSweep(sw, opt);
    if (*hugoniot) return cmdHugoniot(hc, opt);
    if (*fit) {
      if (!fitJacobian.empty()) fc.jacobian = mgd::parseJacobianSource(fitJacobian, {"--jacobian", 0});
      return mgd::runFitCommand(fc);
    }
    if (*bench) {
      if (!std::filesystem::is_directory(benchOpt.pathsDir) && bench->count("--paths") == 0)
        benchOpt.pathsDir = std::string(MGD_SOURCE_DIR) + "/paths";
      benchOpt.outputGiven = bench->count("-o") > 0;
      std::string log;
      const int rc = sweepBench ? mgd::runSweepBench(benchOpt, log) : mgd::runBench(benchOpt, log);
      std::cout << log;
      return rc == 0 ? kExitOk : kExitFailed;
    }
    if (*plot) {
      std::error_code dirEc;
      const bool sweepDir = std::filesystem::is_directory(plotRun, dirEc);  // a sweep's --each folder
      if (plotOut.empty()) {
        std::string stem = plotRun.size() > 4 && plotRun.substr(plotRun.size() - 4) == ".csv"
                               ? plotRun.substr(0, plotRun.size() - 4) : plotRun;
        while (sweepDir && stem.size() > 1 && stem.back() == '/') stem.pop_back();  // each/ -> each.PRESET.svg
        plotOut = stem + "." + (plotX.empty() ? plotPreset : plotY + "-" + plotX) + ".svg";
      }
      try {
        const std::string sweepFolder = sweepDir ? plotRun : std::string{};
        if (sweepDir) plotRun = mgd::firstSweepMemberFile(sweepFolder);
        mgd::PlotSpec spec;
        if (!plotX.empty() || !plotY.empty()) {
          if (plotX.empty() || plotY.empty()) throw std::invalid_argument("--x and --y go together");
          spec.output = plotOut;
          spec.xLabel = plotX;
          spec.yLabel = plotY;
          spec.title = plotY + " vs " + plotX;
          if (!plotRef.empty()) {
            mgd::PlotSeries r;
            r.file = plotRef;
            r.xColumn = plotX;
            r.yColumn = plotY;
            r.style = mgd::PlotSeries::Style::Points;
            r.title = "reference: " + std::filesystem::path(plotRef).stem().string();
            spec.series.push_back(r);
          }
          mgd::PlotSeries ours;
          ours.file = plotRun;
          ours.xColumn = plotX;
          ours.yColumn = plotY;
          ours.title = "run: " + std::filesystem::path(plotRun).stem().string();  // never the reference's name
          spec.series.push_back(ours);
        } else {
          spec = mgd::presetPlot(plotPreset, plotRun, plotRef, plotOut);
        }
        if (sweepDir) spec = mgd::sweepOverlayPlot(sweepFolder, spec);
        const std::string warnings = mgd::renderPlot(spec);
        if (!warnings.empty()) std::cerr << warnings;
      } catch (const std::invalid_argument& e) {
        std::cerr << "mgdriver: " << e.what() << "\n";
        return kExitBadInput;
      }
      std::cout << "wrote " << plotOut << "\n";
      return kExitOk;
    }
    if (*compare) return cmdCompare(cc);
  } catch (const mgd::InputError& e) {
    std::cerr << "mgdriver: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "mgdriver: " << e.what() << "\n";
    return kExitFailed;
  }
  return kExitBadInput;
}
