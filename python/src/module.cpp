// mgdriver._core: the library's entry points for Python (pybind11).  Nothing here computes physics or
// formats output differently from the command line: a run is loadScene/parseScene + runScene as in
// `mgdriver run`, its columns are csvColumns/csvValues (what writeCsvAtomically writes, before the
// %.17g text), its provenance is provenanceJson, a sweep is runSweep, a comparison compareTables /
// compareFiles.  The pure-Python package (python/mgdriver) wraps these in Result, Material, Path.
// Every long call releases the GIL.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "mgd/check.hpp"
#include "mgd/run/driver.hpp"
#include "mgd/io/compare.hpp"
#include "mgd/io/csv.hpp"
#include "mgd/io/lexer.hpp"
#include "mgd/io/material_parser.hpp"
#include "mgd/run/provenance.hpp"
#include "mgd/io/scene.hpp"
#include "mgd/sweep.hpp"

namespace py = pybind11;

namespace {

double monotonicSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// One finished run (complete or partial): its scene (for the provenance) and report.
struct RunHandle {
  std::shared_ptr<const mgd::Scene> scene;
  mgd::RunReport report;
  bool shocks = false;
  /// steady_clock (CLOCK_MONOTONIC, Python's time.monotonic) seconds at the start and end of the work done
  /// without the GIL: two threads' intervals overlap only if the GIL is released (tests).
  double nogilStart = 0, nogilEnd = 0;

  /// The CSV's column names: the run's columns (csvColumns order), the shock columns when the path has shocks.
  std::vector<std::string> columnNames() const {
    if (!report.physics.columns.empty()) return report.physics.columns;
    return mgd::csvColumns(shocks);
  }
};

/// The columns of a run as one (rows x columns) float64 array, in columnNames() order, with exactly the
/// numbers the CLI writes: csvValues, 0 for -0, NaN for an empty Us/up cell.
py::array_t<double> columnMatrix(const RunHandle& h) {
  const auto all = mgd::csvColumns(h.shocks);
  const auto names = h.columnNames();
  std::vector<std::size_t> pick;
  for (const auto& n : names)
    for (std::size_t c = 0; c < all.size(); ++c)
      if (all[c] == n) pick.push_back(c);
  const auto& rows = h.report.result.rows;
  py::array_t<double> out({static_cast<py::ssize_t>(rows.size()), static_cast<py::ssize_t>(pick.size())});
  auto m = out.mutable_unchecked<2>();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const auto v = mgd::csvValues(rows[r]);
    for (std::size_t j = 0; j < pick.size(); ++j) {
      const std::size_t c = pick[j];
      double x;
      if (c < v.size()) x = v[c] == 0.0 ? 0.0 : v[c];
      else x = rows[r].shock ? (c == v.size() ? rows[r].Us : rows[r].up) : nan;
      m(static_cast<py::ssize_t>(r), static_cast<py::ssize_t>(j)) = x;
    }
  }
  return out;
}

py::dict statsDict(const RunHandle& h) {
  const auto& r = h.report.result;
  const auto& st = r.stats;
  const auto& iv = r.invariants;
  py::dict d;
  d["integrator"] = r.integrator;
  d["steps"] = st.steps;
  d["rhs_evals"] = st.rhsEvals;
  d["jacobian_evals"] = st.jacEvals;
  d["error_test_failures"] = st.errTestFails;
  d["convergence_failures"] = st.convFails;
  d["events"] = st.events;
  d["plastic_steps"] = st.plasticSteps;
  d["steps_used"] = r.stepsUsed;
  d["rows"] = r.rows.size();
  d["wall_s"] = h.report.wallSeconds;
  py::dict inv;
  inv["yield_excess"] = iv.yieldExcess;
  inv["surface_distance"] = iv.surfaceDistance;
  inv["alpha_decrease"] = iv.alphaDecrease;
  inv["dissipation_decrease"] = iv.dissipationDecrease;
  inv["plastic_jump"] = iv.plasticJump;
  inv["dissipation_mismatch"] = iv.dissipationMismatch;
  inv["stress_target"] = iv.stressTarget;
  inv["rejected_steps"] = iv.rejected;
  d["invariants"] = inv;
  d["notes"] = r.notes;
  d["decisions"] = h.report.physics.decisions;
  return d;
}

mgd::RunOptions runOptions(const std::string& integrator, std::optional<double> rtol, std::optional<double> atol,
                           std::optional<long> steps, const std::vector<std::string>& columns, bool noSkip) {
  mgd::RunOptions o;
  if (!integrator.empty()) {
    o.integrator = integrator;
    o.integratorGiven = true;
  }
  if (rtol) {
    if (!mgd::acceptedTolerance(*rtol)) throw mgd::InputError({}, "rtol", mgd::kToleranceExpected);
    o.rtol = *rtol;
  }
  if (atol) {
    if (!mgd::acceptedTolerance(*atol)) throw mgd::InputError({}, "atol", mgd::kToleranceExpected);
    o.atol = *atol;
  }
  if (steps) {  // as the CLI's --steps: implies incremental unless an integrator is named
    if (*steps < 1 || *steps > 1000000000L) throw mgd::InputError({}, "steps", "expected 1 <= steps <= 1e9");
    o.steps = *steps;
    if (!o.integratorGiven) {
      o.integrator = "incremental";
      o.integratorGiven = true;
    }
  }
  o.columns = columns;
  o.noSkip = noSkip;
  return o;
}

mgd::Scene sceneOf(const std::string& textOrFile, const std::string& name, bool isText) {
  return isText ? mgd::parseScene(textOrFile, name) : mgd::loadScene(textOrFile);
}

/// Run a scene (file, or text named `name`) with the GIL released.
std::shared_ptr<RunHandle> runScene(const std::string& source, const std::string& name, bool isText,
                                    const mgd::RunOptions& opt) {
  auto h = std::make_shared<RunHandle>();
  {
    py::gil_scoped_release nogil;
    h->nogilStart = monotonicSeconds();
    auto scene = std::make_shared<mgd::Scene>(sceneOf(source, name, isText));
    h->report = mgd::runScene(*scene, opt);
    h->shocks = scene->path.hasShocks();
    h->scene = std::move(scene);
    h->nogilEnd = monotonicSeconds();
  }
  return h;
}

/// Where the result leaves the model's domain, as `mgdriver run` lists them in its provenance: the
/// path's targets, then the rows (check.hpp).
std::vector<mgd::Warning> domainWarnings(const RunHandle& h) {
  std::vector<mgd::Warning> d = mgd::pathDomainWarnings(*h.scene);
  for (auto& w : mgd::resultDomainWarnings(*h.scene, h.report.result.rows)) d.push_back(std::move(w));
  return d;
}

/// The input's warnings as (file, line, message); line 0: not from a line.
std::vector<std::tuple<std::string, int, std::string>> sceneWarnings(const mgd::Scene& s) {
  std::vector<std::tuple<std::string, int, std::string>> w;
  for (const auto& x : s.warnings) w.emplace_back(x.loc.file, x.loc.line, x.message);
  return w;
}

// ------------------------------------------------------------------ sweep

struct SweepOut {
  std::string header;
  std::vector<std::string> rows;
  long failed = 0;
  std::vector<std::vector<double>> members;
  std::vector<std::shared_ptr<RunHandle>> runs;  ///< keep_runs: each member's run (null if rejected)
};

SweepOut runSweep(const std::string& source, const std::string& name, bool isText,
                  const std::vector<std::string>& paramSpecs, const std::string& sample, long count,
                  unsigned long long seed, int jobs, const mgd::RunOptions& opt, bool keepRuns,
                  const std::string& eachDir) {
  SweepOut out;
  py::gil_scoped_release nogil;
  const mgd::Scene scene = sceneOf(source, name, isText);
  const bool lhs = sample == "lhs";
  if (!lhs && sample != "grid") throw mgd::InputError({}, "sample", "expected 'grid' or 'lhs', got '" + sample + "'");
  std::vector<mgd::SweepParam> params;
  for (const auto& p : paramSpecs)
    params.push_back(mgd::parseSweepParam(p, lhs ? mgd::SweepSampling::LatinHypercube : mgd::SweepSampling::Grid));
  if (lhs && count < 1) throw mgd::InputError({}, "count", "sample='lhs' needs count >= 1");
  out.members = mgd::sweepMembers(params, lhs ? mgd::SweepSampling::LatinHypercube : mgd::SweepSampling::Grid, count, seed);
  // As `mgdriver sweep` (src/cli/main.cpp, cmdSweep): a bad parameter name fails once, before any run;
  // a bad value only fails its member.
  if (!out.members.empty()) {
    try {
      (void)mgd::applySweepMember(scene, params, out.members.front());
    } catch (const mgd::InputError& e) {
      const std::string& d = e.detail();
      for (const char* w : {"not a property", "no segment", "unknown segment", "has no target", "is not a Shock"})
        if (d.find(w) != std::string::npos) throw;
    }
  }
  mgd::SweepOptions so;
  so.run = opt;
  so.jobs = jobs;
  so.progress = false;
  so.eachDir = eachDir;
  if (keepRuns) {
    out.runs.assign(out.members.size(), nullptr);
    so.onMember = [&out](std::size_t i, const mgd::Scene& s, const mgd::RunReport& rep) {
      auto h = std::make_shared<RunHandle>();
      h->scene = std::make_shared<const mgd::Scene>(s);
      h->report = rep;
      h->shocks = s.path.hasShocks();
      out.runs[i] = std::move(h);  // each member writes its own slot
    };
  }
  mgd::SweepSummary sum = mgd::runSweep(scene, params, out.members, so);
  out.header = std::move(sum.header);
  out.rows = std::move(sum.rows);
  out.failed = sum.failed;
  return out;
}

// ------------------------------------------------------------------ compare

mgd::CsvTable tableOf(const RunHandle& h) {
  mgd::CsvTable t;
  t.columns = h.columnNames();
  const auto m = columnMatrix(h);
  const auto v = m.unchecked<2>();
  t.rows.assign(static_cast<std::size_t>(v.shape(0)), std::vector<double>(static_cast<std::size_t>(v.shape(1))));
  for (py::ssize_t r = 0; r < v.shape(0); ++r)
    for (py::ssize_t c = 0; c < v.shape(1); ++c) t.rows[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] = v(r, c);
  return t;
}

py::dict columnResultDict(const mgd::ColumnResult& c) {
  py::dict d;
  d["name"] = c.name;
  d["passed"] = c.pass;
  d["missing"] = c.missing;
  d["points"] = c.points;
  d["rtol"] = c.tol.rtol;
  d["atol"] = c.tol.atol;
  d["tolerance_from"] = c.tol.from;
  d["allowed"] = c.allowed;
  d["max_abs_error"] = c.maxAbsError;
  d["max_abs_reference"] = c.maxAbsReference;
  d["scaled_error"] = c.scaledError();
  d["err_over_tol"] = c.worstRatio;
  d["worst_key"] = c.worstKey;
  d["worst_run"] = c.worstA;
  d["worst_reference"] = c.worstB;
  d["first_fail_key"] = c.firstFailKey ? py::cast(*c.firstFailKey) : py::none();
  d["bad_cells"] = c.badCells;
  d["first_bad"] = c.firstBad;
  return d;
}

py::dict compareImpl(py::object run, py::object reference, const std::string& key, std::optional<double> rtol,
                     std::optional<double> atol, const std::vector<std::string>& columns,
                     const std::string& tolerancesFile, const std::vector<std::tuple<std::string, double, std::optional<double>>>& tol,
                     double keyTol, bool sameGrid, const std::string& scene) {
  mgd::CompareOptions opt;
  opt.key = key;
  opt.rtol = rtol;
  opt.atol = atol;
  opt.columns = columns;
  opt.keyTolerance = keyTol;
  opt.sameGrid = sameGrid;
  opt.scene = scene;
  for (const auto& [name, v] : std::vector<std::pair<const char*, std::optional<double>>>{{"rtol", rtol}, {"atol", atol}})
    if (v && !(std::isfinite(*v) && *v >= 0)) throw mgd::InputError({}, name, "expected a finite number >= 0");
  if (!tolerancesFile.empty()) opt.tolerances = mgd::loadToleranceFile(tolerancesFile);
  for (const auto& [col, r, a] : tol) {
    mgd::ToleranceEntry e;
    e.column = col;
    e.loc = {"tol[" + col + "]", 0};
    if (!(std::isfinite(r) && r >= 0)) throw mgd::InputError({}, "tol", "'" + col + "': expected rtol >= 0");
    e.rtol = r;
    if (a) {
      if (!(std::isfinite(*a) && *a >= 0)) throw mgd::InputError({}, "tol", "'" + col + "': expected atol >= 0");
      e.atol = *a;
    }
    opt.tolerances.push_back(e);
  }
  const bool runIsFile = py::isinstance<py::str>(run), refIsFile = py::isinstance<py::str>(reference);
  mgd::CompareResult r;
  if (runIsFile && refIsFile) {
    const std::string a = run.cast<std::string>(), b = reference.cast<std::string>();
    py::gil_scoped_release nogil;
    r = mgd::compareFiles(a, b, opt);
  } else {
    auto table = [](py::object o, std::string& name) {
      if (py::isinstance<py::str>(o)) {
        name = o.cast<std::string>();
        py::gil_scoped_release nogil;
        return mgd::parseCsv([&] {
          std::FILE* f = std::fopen(name.c_str(), "rb");
          if (!f) throw mgd::InputError({name, 0}, "compare", "cannot open the file");
          std::string text;
          char buf[65536];
          std::size_t n;
          while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
          std::fclose(f);
          return text;
        }(), name);
      }
      name = "<Result>";
      return tableOf(*o.cast<std::shared_ptr<RunHandle>>());
    };
    std::string na, nb;
    const mgd::CsvTable a = table(run, na), b = table(reference, nb);
    if (opt.scene.empty()) opt.scene = refIsFile ? std::filesystem::path(nb).stem().string() : "reference";
    py::gil_scoped_release nogil;
    r = mgd::compareTables(a, na, b, nb, opt);
  }
  // Each tol entry must match a reference column (as the CLI's --tol: catches misspellings).
  std::vector<std::string> refCols;
  for (const auto& c : r.columns) refCols.push_back(c.name);
  for (const auto& [col, rr, aa] : tol) {
    bool any = false;
    for (const auto& n : refCols) any = any || mgd::wildcardMatch(col, n);
    if (!any) throw mgd::InputError({}, "tol", "'" + col + "' matches no compared column" + mgd::suggestion(col, refCols));
  }
  py::dict d;
  d["passed"] = r.pass;
  d["scene"] = r.scene;
  d["run"] = r.fileA;
  d["reference"] = r.fileB;
  d["key"] = r.key;
  d["run_rows"] = r.runRows;
  d["reference_rows"] = r.referenceRows;
  d["uncovered"] = r.uncovered;
  d["coverage"] = r.coverage;
  d["grid_failed"] = r.gridFailed;
  d["notes"] = r.notes;
  py::list cols;
  for (const auto& c : r.columns) cols.append(columnResultDict(c));
  d["columns"] = cols;
  d["report"] = mgd::compareReport(r, false);
  d["json"] = mgd::compareJson({mgd::outcomeOf(r, mgd::utcTimestamp())}, r.pass ? 0 : 1);
  return d;
}

// ------------------------------------------------------------------ errors

/// mgd::InputError -> mgdriver.InputError(message, file=, line=, keyword=), defined in Python.
void translate(std::exception_ptr p) {
  try {
    if (p) std::rethrow_exception(p);
  } catch (const mgd::InputError& e) {
    py::object cls = py::module_::import("mgdriver._errors").attr("InputError");
    py::object file = e.where().file.empty() ? py::none() : py::cast(e.where().file);
    py::object line = e.where().line > 0 ? py::cast(e.where().line) : py::none();
    py::object kw = e.keyword().empty() ? py::none() : py::cast(e.keyword());
    py::object inst = cls(py::str(e.what()), file, line, kw, py::str(e.detail()));
    PyErr_SetObject(cls.ptr(), inst.ptr());
  }
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "mgdriver's C++ library (use the mgdriver package, not this module)";
  py::register_exception_translator(&translate);

  py::class_<RunHandle, std::shared_ptr<RunHandle>>(m, "RunHandle")
      .def_property_readonly("ok", [](const RunHandle& h) { return h.report.result.ok; })
      .def_property_readonly("failure", [](const RunHandle& h) { return h.report.result.failure; })
      .def_property_readonly("names", &RunHandle::columnNames)
      .def_property_readonly("nogil_interval", [](const RunHandle& h) { return py::make_tuple(h.nogilStart, h.nogilEnd); })
      .def_property_readonly("rows", [](const RunHandle& h) { return h.report.result.rows.size(); })
      .def("matrix", &columnMatrix)
      .def("stats", &statsDict)
      .def("warnings", [](const RunHandle& h) { return sceneWarnings(*h.scene); })
      .def("provenance_json", [](const RunHandle& h, const std::string& csvPath) {
        return mgd::provenanceJson(*h.scene, h.report, csvPath, domainWarnings(h));
      })
      .def("csv", [](const RunHandle& h) {
        return mgd::renderCsv(h.report.result.rows, h.shocks, h.report.physics.columns);
      })
      .def("write", [](const RunHandle& h, const std::string& csvPath) {
        py::gil_scoped_release nogil;
        mgd::writeCsvAtomically(csvPath, h.report.result.rows, h.shocks, h.report.physics.columns);
        mgd::writeFileAtomically(mgd::provenancePathFor(csvPath),
                                 mgd::provenanceJson(*h.scene, h.report, csvPath, domainWarnings(h)));
      })
      .def("last_segment", [](const RunHandle& h) -> py::object {
        const auto& rows = h.report.result.rows;
        if (rows.empty()) return py::none();
        return py::cast(rows.back().segment + 1);
      });

  m.def(
      "run",
      [](const std::string& source, const std::string& name, bool isText, const std::string& integrator,
         std::optional<double> rtol, std::optional<double> atol, std::optional<long> steps,
         const std::vector<std::string>& columns, bool noSkip) {
        return runScene(source, name, isText, runOptions(integrator, rtol, atol, steps, columns, noSkip));
      },
      py::arg("source"), py::arg("name"), py::arg("is_text"), py::arg("integrator"), py::arg("rtol"),
      py::arg("atol"), py::arg("steps"), py::arg("columns"), py::arg("no_skip"));

  m.def(
      "check",
      [](const std::string& source, const std::string& name, bool isText) {
        py::gil_scoped_release nogil;
        return sceneWarnings(sceneOf(source, name, isText));
      },
      "Parse and validate a scene; its warnings as (file, line, message).");

  m.def(
      "sweep",
      [](const std::string& source, const std::string& name, bool isText, const std::vector<std::string>& params,
         const std::string& sample, long count, unsigned long long seed, int jobs, const std::string& integrator,
         std::optional<double> rtol, std::optional<double> atol, std::optional<long> steps, bool keepRuns,
         const std::string& eachDir) {
        SweepOut o = runSweep(source, name, isText, params, sample, count, seed, jobs,
                              runOptions(integrator, rtol, atol, steps, {}, false), keepRuns, eachDir);
        return py::make_tuple(o.header, o.rows, o.failed, o.members, o.runs);
      });

  m.def("compare", &compareImpl);
  m.def("parse_param", [](const std::string& spec) { return mgd::parseSweepParam(spec).values; },
        "The values of one --param NAME=SPEC, as mgdriver sweep reads it.");

  m.def(
      "materials",
      [](const std::string& text, const std::string& name) {
        // The material blocks of text, read and validated by the parser (other commands skipped):
        // per block its id, display name, type, first and last (Done) line and every command.
        py::list out;
        std::vector<mgd::Command> cmds;
        std::vector<mgd::Warning> warnings;
        std::vector<mgd::MaterialSpec> specs;
        std::vector<std::pair<std::size_t, std::size_t>> ranges;
        {
          py::gil_scoped_release nogil;
          cmds = mgd::lexCommands(text, name);
          for (std::size_t i = 0; i < cmds.size();) {
            if (!mgd::iequals(cmds[i].keyword, "Material")) {
              ++i;
              continue;
            }
            const std::size_t first = i;
            mgd::MaterialSpec spec = mgd::parseMaterialBlock(cmds, i, warnings);
            mgd::validateMaterial(spec);
            specs.push_back(std::move(spec));
            ranges.emplace_back(first, i);
          }
        }
        for (std::size_t b = 0; b < specs.size(); ++b) {
          py::dict d;
          d["id"] = specs[b].id;
          d["name"] = specs[b].displayName;
          d["type"] = std::string(mgd::materialTypeName(specs[b].type));
          d["first"] = cmds[ranges[b].first].loc.line;
          d["last"] = cmds[ranges[b].second - 1].loc.line;
          py::list cl;
          for (std::size_t k = ranges[b].first; k < ranges[b].second; ++k) {
            std::vector<std::string> args;
            for (const auto& t : cmds[k].args) args.push_back(t.text);
            cl.append(py::make_tuple(cmds[k].keyword, cmds[k].loc.line, args));
          }
          d["commands"] = cl;
          out.append(d);
        }
        py::list w;
        for (const auto& x : warnings) w.append(py::make_tuple(x.loc.file, x.loc.line, x.message));
        return py::make_tuple(out, w);
      },
      "The material blocks of a text, parsed and validated.");
  m.def("material_keywords", &mgd::materialKeywords);
  m.def("version", [] { return std::string(mgd::mgdriverVersion()); });

  // The bench's baseline: the same run through the library alone, no Python in the loop (median of n).
  m.def("native_run_seconds", [](const std::string& file, int n) {
    py::gil_scoped_release nogil;
    std::vector<double> t;
    for (int i = 0; i < n; ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      const mgd::Scene s = mgd::loadScene(file);
      const mgd::RunReport rep = mgd::runScene(s, mgd::RunOptions{});
      if (!rep.result.ok) throw std::runtime_error(rep.result.failure);
      t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(t.begin(), t.end());
    return t[t.size() / 2];
  });
}
