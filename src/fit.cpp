// `mgdriver fit` (include/mgd/fit.hpp): bounded least squares over material parameters, Ceres Solver's
// Levenberg-Marquardt with a Jacobian we supply (forward sensitivities of the runs, or finite differences),
// standard errors s^2 (J^T J)^-1 at the optimum.
#include "mgd/fit.hpp"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <utility>
#include <mutex>
#include <thread>

#include "mgd/hugoniot.hpp"
#include "mgd/run/driver.hpp"
#include "mgd/integrate/shock.hpp"
#include "mgd/io/csv.hpp"
#include "mgd/io/lexer.hpp"
#include "mgd/io/plot.hpp"
#include "mgd/sweep.hpp"

namespace mgd {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// Forward-difference step, relative to max(|p|, 1e-3 (hi - lo)): the runs' error (rtol 1e-10 by default)
/// over this step is ~1e-4 of a derivative at most, the truncation error ~1e-6 relative.
constexpr double kFdStep = 1e-6;
/// Central-difference step (same scale): the runs' error over it is ~1e-6 of a derivative, the truncation
/// error (second order) ~1e-8 relative.
constexpr double kCentralFdStep = 1e-4;
/// The sensitivities' relative tolerance in the fit's runs (RunOptions::sensitivityRtol; `run --sensitivity`:
/// 1e-8).  The Jacobian steers Levenberg-Marquardt's steps, whose optimum the residuals alone fix, and gives
/// the standard errors, printed to 5 digits: 1e-6 relative is ample, and the runs take 17 % fewer
/// instructions than at 1e-8 (the JC fit of examples/fit/, callgrind), their sensitivities' error test no
/// longer setting the steps the state's would not.
constexpr double kFitSensitivityRtol = 1e-6;
/// The Jacobians that only steer Levenberg-Marquardt (at the start and at each accepted step) come from a
/// curve's second run at this relative tolerance (when looser than the fit's own), beside the run at the fit's
/// tolerance that gives the residuals; the Jacobian at the best point, the standard errors', from a run at the
/// fit's tolerance with the sensitivities error-controlled (kFitSensitivityRtol).  At 1e-4 the copper run's
/// d(seq)/dp agree with the 1e-10 run's to 3e-5 of their largest, and take 160 steps instead of 662 (README
/// "Fitting", Speed).  Their sensitivities are out of the error test (RunOptions::sensitivityErrorControl), their
/// steps the state's: the JC fit of examples/fit/ 262 M instructions instead of 281 M (callgrind), the same
/// optimum and standard errors to 1e-3 of their (2e-10 relative) size.
constexpr double kSteeringRtol = 1e-4;
/// A candidate less than this (|p - x| / |x|, x the last Jacobian's point) from the last Jacobian's point is near
/// the optimum: its Jacobian comes from its run at the fit's tolerance, no steering run, so Levenberg-Marquardt's
/// last steps are taken with accurate Jacobians (a steering one's 3e-5 error had the noisy uniaxial-stress fit
/// of the tests take 19 iterations instead of 10) and the best point's is usually at hand.
constexpr double kSteeringStep = 1e-5;
/// A scaled Jacobian singular value below this fraction of the largest: the parameter is not determined.
constexpr double kRankTol = 1e-8;
/// Ceres' parameter tolerance: it stops when a candidate's step |p - x| <= tol (|x| + tol), x the point of the
/// last Jacobian (trust_region_minimizer.cc, ParameterToleranceReached), after the candidate's residuals and
/// before its Jacobian (FitCost runs such a candidate without sensitivities).
constexpr double kParameterTolerance = 1e-10;

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

/// s padded with blanks to width, on the left (right-aligned) or the right.
std::string padded(const std::string& s, std::size_t width, bool right) {
  const std::string pad(s.size() < width ? width - s.size() : 0, ' ');
  return right ? pad + s : s + pad;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string resolve(const std::string& fitFile, const std::string& name) {
  const std::filesystem::path p(name);
  if (p.is_absolute()) return name;
  return (std::filesystem::path(fitFile).parent_path() / p).lexically_normal().string();
}

/// "LO:HI" -> (lo, hi); InputError naming the command otherwise.
std::pair<double, double> parseRangeArg(const Token& tok, const Command& cmd, const std::string& what) {
  const auto c = tok.text.find(':');
  if (c == std::string::npos)
    throw InputError(cmd.loc, cmd.keyword, what + ": expected LO:HI, got '" + tok.text + "'");
  const Token a{tok.text.substr(0, c), false}, b{tok.text.substr(c + 1), false};
  return {parseNumber(a, cmd, what + " (LO)"), parseNumber(b, cmd, what + " (HI)")};
}

/// Splits "key=value" (value may be empty); key "" for a plain word.
std::pair<std::string, std::string> keyValue(const std::string& t) {
  const auto e = t.find('=');
  if (e == std::string::npos) return {"", t};
  return {lower(t.substr(0, e)), t.substr(e + 1)};
}

/// Run `read` (the files a Dataset line names); an error in them is reported at that line too, so a missing
/// or empty file, or an error inside it, names the fit file's line as well as the file's own.
template <class Read>
void fromDatasetLine(const Command& cmd, Read read) {
  try {
    read();
  } catch (const InputError& e) {
    if (e.where().file == cmd.loc.file) throw;  // already at a line of the fit file
    throw InputError(cmd.loc, "Dataset", e.what());
  } catch (const std::runtime_error& e) {
    throw InputError(cmd.loc, "Dataset", e.what());
  }
}

void readCurveData(FitDataset& ds, const std::string& sigmaCol) {
  const CsvTable t = parseCsv(readTextFile(ds.dataFile), ds.dataFile, true);
  auto col = [&](const std::string& name) {
    const int i = t.columnIndex(name);
    if (i < 0) {
      std::string list;
      for (const auto& c : t.columns) list += (list.empty() ? "" : ", ") + c;
      throw InputError(ds.loc, "Dataset", ds.dataFile + " has no column '" + name + "'" + suggestion(name, t.columns) +
                                              " (its columns: " + list + ")");
    }
    return static_cast<std::size_t>(i);
  };
  const std::size_t ix = col(ds.xData), iy = col(ds.yData);
  const int is = sigmaCol.empty() ? -1 : static_cast<int>(col(sigmaCol));
  for (const auto& r : t.rows) {
    const double x = r[ix], y = r[iy], s = is < 0 ? 1.0 : r[static_cast<std::size_t>(is)];
    if (!std::isfinite(x) || !std::isfinite(y)) continue;
    if (!(s > 0.0) || !std::isfinite(s))
      throw InputError(ds.loc, "sigma", ds.dataFile + ": sigma must be finite and > 0 (got " + fmt("%g", s) + ")");
    ds.x.push_back(x);
    ds.y.push_back(y);
    ds.sigma.push_back(s);
  }
}

FitDataset parseDataset(const Command& cmd, const std::string& fitFile, std::size_t index) {
  FitDataset ds;
  ds.loc = cmd.loc;
  if (cmd.args.size() < 3)
    throw InputError(cmd.loc, "Dataset", "expected 'Dataset curve PATHFILE DATA.csv x=COL y=COL ...' or 'Dataset shock "
                                         "MATERIAL-or-PATH DATA.csv ...'");
  const std::string kind = lower(cmd.args[0].text);
  if (kind != "curve" && kind != "shock")
    throw InputError(cmd.loc, "Dataset", "unknown dataset kind '" + cmd.args[0].text + "'; expected curve or shock");
  ds.kind = kind == "curve" ? FitDataset::Kind::Curve : FitDataset::Kind::Shock;
  const std::string sceneFile = resolve(fitFile, cmd.args[1].text);
  ds.dataFile = resolve(fitFile, cmd.args[2].text);
  ds.name = std::to_string(index + 1) + "_" + std::filesystem::path(ds.dataFile).stem().string();
  ds.label = "dataset " + std::to_string(index + 1) + " (" + kind + " " + cmd.args[2].text + ")";
  std::string sigmaCol, materialId;
  std::optional<std::pair<double, double>> upRange;
  for (std::size_t a = 3; a < cmd.args.size(); ++a) {
    const auto [k, v] = keyValue(cmd.args[a].text);
    auto runData = [&](std::string& run, std::string& data) {
      const auto c = v.find(':');
      run = v.substr(0, c);
      data = c == std::string::npos ? run : v.substr(c + 1);
      if (run.empty() || data.empty()) throw InputError(cmd.loc, k, "expected " + k + "=RUNCOLUMN[:DATACOLUMN]");
    };
    if (k == "x" && ds.kind == FitDataset::Kind::Curve) runData(ds.xColumn, ds.xData);
    else if (k == "y" && ds.kind == FitDataset::Kind::Curve) runData(ds.yColumn, ds.yData);
    else if (k == "sigma" && ds.kind == FitDataset::Kind::Curve) sigmaCol = v;
    else if (k == "weight") {
      ds.weight = parseNumber(Token{v, false}, cmd, "weight");
      if (!(ds.weight > 0.0)) throw InputError(cmd.loc, "weight", "must be > 0");
    } else if (k == "up" && ds.kind == FitDataset::Kind::Shock) {
      upRange = parseRangeArg(Token{v, false}, cmd, "up");
      if (!(upRange->first < upRange->second))
        throw InputError(cmd.loc, "up", "the range " + v + " is reversed or empty (need LO < HI, m/s)");
    } else if (k == "material" && ds.kind == FitDataset::Kind::Shock) materialId = v;
    else if (k.empty() && ds.kind == FitDataset::Kind::Shock && iequals(v, "strengthless")) ds.strengthless = true;
    else if (k.empty() && ds.kind == FitDataset::Kind::Shock && iequals(v, "single")) ds.single = true;
    else
      throw InputError(cmd.loc, cmd.args[a].text,
                       ds.kind == FitDataset::Kind::Curve
                           ? "unknown curve option; expected x=RUNCOL[:DATACOL], y=RUNCOL[:DATACOL], sigma=DATACOL, weight=W"
                           : "unknown shock option; expected strengthless, single, up=LO:HI (m/s), weight=W, material=ID");
  }
  if (ds.kind == FitDataset::Kind::Curve) {
    if (ds.xColumn.empty() || ds.yColumn.empty()) throw InputError(cmd.loc, "Dataset", "a curve needs x=COLUMN and y=COLUMN");
    const auto cols = csvColumns(false);
    for (const std::string* c : {&ds.xColumn, &ds.yColumn})
      if (std::find(cols.begin(), cols.end(), *c) == cols.end())
        throw InputError(cmd.loc, *c, "not an output column of a run" + suggestion(*c, cols));
    fromDatasetLine(cmd, [&] {
      ds.scene = loadScene(sceneFile);
      readCurveData(ds, sigmaCol);
    });
  } else {
    std::vector<std::pair<double, double>> data;
    fromDatasetLine(cmd, [&] {
      ds.scene = hugoniotScene(sceneFile, materialId);
      data = readUsUpData(ds.dataFile);
    });
    ds.xData = "up_m_s";
    ds.yData = "Us_m_s";
    for (const auto& [up, Us] : data) {
      if (!(up > 0.0)) continue;  // a sound-speed entry (up = 0) is no shock
      if (upRange && (up < upRange->first || up > upRange->second)) continue;
      ds.x.push_back(up);
      ds.y.push_back(Us);
      ds.sigma.push_back(1.0);
    }
  }
  if (ds.x.empty()) throw InputError(cmd.loc, "Dataset", ds.dataFile + ": no data points" +
                                                           (upRange ? std::string(" in the up range") : std::string()));
  return ds;
}

}  // namespace

std::string jacobianSourceName(JacobianSource s) {
  switch (s) {
    case JacobianSource::Sensitivity: return "sensitivity";
    case JacobianSource::FiniteDifference: return "fd";
    case JacobianSource::CentralDifference: return "fd-central";
    default: return "auto";
  }
}

JacobianSource parseJacobianSource(const std::string& text, const SourceLoc& loc) {
  if (iequals(text, "sensitivity")) return JacobianSource::Sensitivity;
  if (iequals(text, "fd")) return JacobianSource::FiniteDifference;
  if (iequals(text, "fd-central")) return JacobianSource::CentralDifference;
  if (iequals(text, "auto")) return JacobianSource::Auto;
  throw InputError(loc, "Jacobian", "expected sensitivity, fd, fd-central or auto, got '" + text + "'");
}

FitSpec loadFitSpec(const std::string& file) {
  FitSpec spec;
  spec.file = file;
  const auto cmds = lexCommands(readTextFile(file), file);
  for (const Command& c : cmds) {
    const std::string k = lower(c.keyword);
    auto need = [&](std::size_t n, const char* form) {
      if (c.args.size() != n) throw InputError(c.loc, c.keyword, std::string("expected '") + form + "'");
    };
    if (k == "parameter") {
      need(3, "Parameter NAME START LO:HI");
      FitParameter p;
      p.name = c.args[0].text;
      p.loc = c.loc;
      p.start = parseNumber(c.args[1], c, "start value");
      std::tie(p.lo, p.hi) = parseRangeArg(c.args[2], c, "bounds");
      if (!(p.lo < p.hi))
        throw InputError(c.loc, p.name, "bounds " + c.args[2].text + " are reversed or empty (need LO < HI)");
      if (!(p.start >= p.lo && p.start <= p.hi))
        throw InputError(c.loc, p.name, "start " + c.args[1].text + " is outside the bounds " + c.args[2].text);
      for (const auto& q : spec.params)
        if (iequals(q.name, p.name)) throw InputError(c.loc, p.name, "given twice (first at line " + std::to_string(q.loc.line) + ")");
      spec.params.push_back(p);
    } else if (k == "material") {
      if (c.args.empty() || c.args.size() > 2) throw InputError(c.loc, c.keyword, "expected 'Material FILE [ID]'");
      if (!spec.material.file.empty()) throw InputError(c.loc, c.keyword, "given twice");
      spec.material = hugoniotScene(resolve(file, c.args[0].text), c.args.size() > 1 ? c.args[1].text : "");
    } else if (k == "dataset") {
      spec.datasets.push_back(parseDataset(c, file, spec.datasets.size()));
    } else if (k == "jacobian") {
      need(1, "Jacobian sensitivity|fd|auto");
      spec.jacobian = parseJacobianSource(c.args[0].text, c.loc);
    } else if (k == "integrator") {
      need(1, "Integrator NAME");
      spec.run.integrator = c.args[0].text;
      spec.run.integratorGiven = true;
      if (!makeIntegrator(spec.run.integrator))
        throw InputError(c.loc, "Integrator", "unknown integrator '" + spec.run.integrator + "'" +
                                                  suggestion(spec.run.integrator, integratorNames()));
    } else if (k == "rtol") {
      need(1, "Rtol X");
      spec.run.rtol = parseNumber(c.args[0], c, "rtol");
      if (!acceptedTolerance(spec.run.rtol)) throw InputError(c.loc, "Rtol", kToleranceExpected);
    } else if (k == "maxiterations") {
      need(1, "MaxIterations N");
      spec.maxIterations = static_cast<int>(parseCount(c.args[0], c, "iterations"));
    } else {
      throw InputError(c.loc, c.keyword, "unknown fit keyword" +
                                             suggestion(c.keyword, {"Parameter", "Dataset", "Material", "Jacobian",
                                                                    "Integrator", "Rtol", "MaxIterations"}) +
                                             "; expected Parameter, Dataset, Material, Jacobian, Integrator, Rtol, "
                                             "MaxIterations");
    }
  }
  if (!spec.material.file.empty())  // every dataset drives the Material line's material, under its own id
    for (auto& ds : spec.datasets) {
      for (auto& m : ds.scene.materials)
        if (m.id == ds.scene.path.materialId) {
          const std::string id = m.id;
          m = spec.material.material();
          m.id = id;
        }
      try {
        validateScene(ds.scene);
      } catch (const InputError& e) {
        throw InputError(ds.loc, "Material", ds.label + " with the Material line's material: " + e.detail());
      }
    }
  if (spec.params.empty()) throw InputError({file, 0}, "Parameter", "no parameter to fit (Parameter NAME START LO:HI)");
  if (spec.datasets.empty()) throw InputError({file, 0}, "Dataset", "no dataset (Dataset curve|shock ...)");
  // Every parameter must exist in every dataset's material (or be a path quantity): sweep's names.
  std::vector<SweepParam> sp;
  std::vector<double> start;
  for (const auto& p : spec.params) {
    sp.push_back(SweepParam{p.name, {}, 0.0, 0.0});
    start.push_back(p.start);
  }
  for (const auto& ds : spec.datasets)
    for (std::size_t j = 0; j < sp.size(); ++j) {
      try {
        (void)applySweepMember(ds.scene, {sp[j]}, {start[j]});
      } catch (const InputError& e) {
        throw InputError(spec.params[j].loc, spec.params[j].name, "in " + ds.label + ": " + e.detail());
      }
    }
  std::size_t m = 0;
  for (const auto& ds : spec.datasets) m += ds.x.size();
  if (m < spec.params.size())
    throw InputError({file, 0}, "Dataset", std::to_string(m) + " data points cannot determine " +
                                               std::to_string(spec.params.size()) + " parameters");
  return spec;
}

namespace {

/// One evaluation's failure: bad = the data do not fit the run (outside its x range: bad input).
struct EvalError {
  std::string what;
  bool bad = false;
};

/// The model at the data of every dataset, and optionally its Jacobian d(model)/dp, at a parameter vector.
class Evaluator {
 public:
  explicit Evaluator(const FitSpec& spec) : spec_(spec) {
    for (const auto& p : spec.params) params_.push_back(SweepParam{p.name, {}, 0.0, 0.0});
    for (const auto& p : spec.params) names_.push_back(p.name);
    const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
    jobs_ = static_cast<unsigned>(spec.jobs > 0 ? spec.jobs : static_cast<int>(hw));
    for (const auto& ds : spec.datasets) {
      offset_.push_back(m_);
      m_ += ds.x.size();
    }
  }
  std::size_t size() const { return m_; }
  std::size_t offset(std::size_t d) const { return offset_[d]; }
  long evaluations() const { return evaluations_; }
  long jacobians() const { return jacobians_; }
  /// Whether the steering Jacobians come from runs of their own (a curve dataset, and kSteeringRtol looser
  /// than the fit's rtol).
  bool steers() const {
    return spec_.economicalJacobians && kSteeringRtol > spec_.run.rtol &&
           std::any_of(spec_.datasets.begin(), spec_.datasets.end(), [](const FitDataset& d) { return d.kind == FitDataset::Kind::Curve; });
  }

  /// Model values (length size()); with jac, d(model_i)/dp_j row-major.  Returns false and sets err on a
  /// failed run.
  /// base: the model at p already computed (FD then runs only the perturbed vectors, steering sensitivities
  /// only the curves' Jacobian runs).  steering (sensitivities): a curve's Jacobian from its own run at
  /// kSteeringRtol, the residuals from a run without sensitivities (the two on threads).
  bool evaluate(const std::vector<double>& p, std::vector<double>& model, std::vector<double>* jac,
                JacobianSource src, EvalError& err, const std::vector<double>* base = nullptr, bool steering = false) {
    const std::size_t n = p.size();
    const bool fd = jac && (src == JacobianSource::FiniteDifference || src == JacobianSource::CentralDifference);
    const bool sens = jac && src == JacobianSource::Sensitivity;
    const bool steer = sens && steering && steers();
    if (!fd && !steer) base = nullptr;
    // Parameter vectors: p, then the differences' moved vectors; d(model)/dp_j = (sum over its terms of
    // w * model(vector v)) / divisor[j].
    std::vector<std::vector<double>> vec{p};
    std::vector<std::vector<std::pair<std::size_t, double>>> terms(fd ? n : 0);
    std::vector<double> divisor(fd ? n : 0);
    auto moved = [&](std::size_t j, double dp) {
      vec.push_back(p);
      vec.back()[j] += dp;
      return vec.size() - 1;
    };
    if (fd)
      for (std::size_t j = 0; j < n; ++j) {
        const FitParameter& q = spec_.params[j];
        const double scale = std::max(std::abs(p[j]), 1e-3 * (q.hi - q.lo));
        if (src == JacobianSource::FiniteDifference) {
          double h = kFdStep * scale;
          if (p[j] + h > q.hi) h = -h;  // stay inside the bounds
          terms[j] = {{moved(j, h), 1.0}, {0, -1.0}};
          divisor[j] = h;
        } else if (p[j] - kCentralFdStep * scale >= q.lo && p[j] + kCentralFdStep * scale <= q.hi) {
          const double h = kCentralFdStep * scale;  // (f(p + h) - f(p - h)) / 2h
          terms[j] = {{moved(j, h), 1.0}, {moved(j, -h), -1.0}};
          divisor[j] = 2.0 * h;
        } else {  // next to a bound, into the interior: (-3 f(p) + 4 f(p + h) - f(p + 2h)) / 2h, also second order
          const double h = p[j] + 2.0 * kCentralFdStep * scale <= q.hi ? kCentralFdStep * scale : -kCentralFdStep * scale;
          terms[j] = {{0, -3.0}, {moved(j, h), 4.0}, {moved(j, 2.0 * h), -1.0}};
          divisor[j] = 2.0 * h;
        }
      }
    const std::size_t nv = vec.size(), nd = spec_.datasets.size();
    // The scenes of every (vector, dataset), built before the threads (a bad value is an InputError).
    std::vector<Scene> scenes(nv * nd);
    std::vector<std::shared_ptr<PrecursorCache>> caches(nv * nd);
    for (std::size_t v = 0; v < nv; ++v)
      for (std::size_t d = 0; d < nd; ++d) {
        scenes[v * nd + d] = applySweepMember(spec_.datasets[d].scene, params_, vec[v]);
        caches[v * nd + d] = std::make_shared<PrecursorCache>();
      }
    std::vector<std::vector<double>> values(nv, std::vector<double>(m_, kNaN));
    std::vector<double> dmodel(sens ? m_ * n : 0, 0.0);
    // Tasks: a curve is one run; a shock dataset one task per datum.
    struct Task {
      std::size_t v, d, i;
      bool jacobianRun = false;  ///< a curve's steering run (kSteeringRtol): its Jacobian, its values discarded
    };
    std::vector<double> discarded(steer ? m_ : 0);
    std::vector<Task> tasks;
    if (base) values[0] = *base;
    if (steer && base)  // the residuals are known: the curves' Jacobian runs, and the shock data (one run each)
      for (std::size_t d = 0; d < nd; ++d) {
        const FitDataset& ds = spec_.datasets[d];
        if (ds.kind == FitDataset::Kind::Curve) tasks.push_back({0, d, 0, true});
        else
          for (std::size_t i = 0; i < ds.x.size(); ++i) tasks.push_back({0, d, i});
      }
    for (std::size_t v = base ? 1 : 0; v < nv; ++v)
      for (std::size_t d = 0; d < nd; ++d) {
        const FitDataset& ds = spec_.datasets[d];
        if (ds.kind == FitDataset::Kind::Curve) {
          tasks.push_back({v, d, 0});
          if (steer) tasks.push_back({v, d, 0, true});
        } else
          for (std::size_t i = 0; i < ds.x.size(); ++i) tasks.push_back({v, d, i});
      }
    std::mutex mu;
    std::optional<EvalError> first;
    std::atomic<std::size_t> next{0};
    auto worker = [&] {
      for (std::size_t t; (t = next++) < tasks.size();) {
        const Task& k = tasks[t];
        const FitDataset& ds = spec_.datasets[k.d];
        const bool curveSens = ds.kind == FitDataset::Kind::Curve && sens && (!steer || k.jacobianRun);
        double* out = (k.jacobianRun ? discarded.data() : values[k.v].data()) + offset_[k.d];
        double* dout = sens && (ds.kind != FitDataset::Kind::Curve || curveSens) ? dmodel.data() + offset_[k.d] * n : nullptr;
        EvalError e;
        bool ok = false;
        try {
          ok = ds.kind == FitDataset::Kind::Curve
                   ? curve(ds, scenes[k.v * nd + k.d], out, dout, curveSens, e, k.jacobianRun ? kSteeringRtol : 0.0)
                   : shock(ds, scenes[k.v * nd + k.d], caches[k.v * nd + k.d], k.i, out, dout, sens, e);
        } catch (const InputError& ex) {
          e = {ex.what(), true};
        } catch (const std::exception& ex) {
          e = {ex.what(), false};
        }
        if (!ok) {
          std::lock_guard<std::mutex> lock(mu);
          if (!first) first = EvalError{ds.label + ": " + e.what, e.bad};
        }
      }
    };
    const unsigned nth = static_cast<unsigned>(std::clamp<std::size_t>(jobs_, 1, tasks.size()));
    std::vector<std::thread> th;
    for (unsigned k = 1; k < nth; ++k) th.emplace_back(worker);
    worker();
    for (auto& t : th) t.join();
    evaluations_ += static_cast<long>(base ? nv - 1 : nv);
    if (jac) ++jacobians_;
    if (first) {
      err = *first;
      return false;
    }
    model = values[0];
    if (fd) {
      jac->assign(m_ * n, 0.0);
      for (std::size_t j = 0; j < n; ++j)
        for (std::size_t i = 0; i < m_; ++i) {
          double sum = 0.0;
          for (const auto& [v, w] : terms[j]) sum += w * values[v][i];
          (*jac)[i * n + j] = sum / divisor[j];
        }
    } else if (sens) {
      *jac = dmodel;
    }
    return true;
  }

 private:
  /// A curve: one run, interpolated linearly in x at each datum (the interpolant's derivative for the
  /// sensitivities: with x_a, x_b the bracketing rows and th = (x - x_a)/(x_b - x_a),
  /// dy/dp = (1 - th) dy_a/dp + th dy_b/dp + (y_b - y_a) dth/dp, dth/dp = -((1 - th) dx_a/dp + th dx_b/dp)/(x_b - x_a):
  /// the chain rule dr/dp = dy/dp - (dy/dx)(dx/dp) along the run where x is a state column).
  /// rtol: the run's relative tolerance when looser than the fit's (a steering run), its atol the default for it.
  bool curve(const FitDataset& ds, Scene sc, double* out, double* dout, bool sens, EvalError& e, double rtol = 0.0) const {
    if (ds.xColumn == "t_s") {  // output exactly at the data's times
      std::vector<double> t = ds.x;
      t.push_back(0.0);
      t.push_back(sc.path.duration());
      std::sort(t.begin(), t.end());
      t.erase(std::unique(t.begin(), t.end()), t.end());
      t.erase(std::remove_if(t.begin(), t.end(), [&](double v) { return v < 0.0 || v > sc.path.duration(); }), t.end());
      sc.path.output.mode = OutputControl::Mode::Times;
      sc.path.output.times = t;
    }
    RunOptions opt = spec_.run;
    const bool steering = rtol > opt.rtol;
    if (steering) {
      opt.rtol = rtol;
      opt.atol = -1.0;
    }
    if (sens) {
      opt.sensitivities = names_;
      opt.sensitivityRtol = kFitSensitivityRtol;
      opt.sensitivityForwardDifferences = spec_.economicalJacobians;
      opt.sensitivityErrorControl = !steering;  // kSteeringRtol
    }
    const RunReport rep = runScene(sc, opt);
    if (!rep.result.ok) {
      e = {"the run failed: " + rep.result.failure, false};
      return false;
    }
    const auto cols = csvColumns(false);
    const auto ix = static_cast<std::size_t>(std::find(cols.begin(), cols.end(), ds.xColumn) - cols.begin());
    const auto iy = static_cast<std::size_t>(std::find(cols.begin(), cols.end(), ds.yColumn) - cols.begin());
    const auto& rows = rep.result.rows;
    std::vector<double> X, Y;
    for (const auto& r : rows) {
      const auto v = csvValues(r);
      X.push_back(v[ix]);
      Y.push_back(v[iy]);
    }
    if (rows.size() < 2) {
      e = {"the run has fewer than 2 rows", true};
      return false;
    }
    const double dir = X.back() >= X.front() ? 1.0 : -1.0;
    for (std::size_t k = 1; k < X.size(); ++k)
      if (dir * (X[k] - X[k - 1]) < 0.0) {
        e = {ds.xColumn + " is not monotone along the run (row " + std::to_string(k + 1) + "): choose t_s or a monotone x", true};
        return false;
      }
    const std::size_t n = names_.size();
    if (sens && rows.front().sensitivities.size() != n) {
      e = {"the run returned no sensitivities", false};  // sensitivityCapable admitted it: a defect
      return false;
    }
    const double span = std::abs(X.back() - X.front());
    for (std::size_t i = 0; i < ds.x.size(); ++i) {
      const double x = ds.x[i];
      const double tol = 1e-9 * span;
      if (dir * (x - X.front()) < -tol || dir * (X.back() - x) < -tol) {
        e = {"datum " + std::to_string(i + 1) + " (" + ds.xData + " = " + fmt("%.9g", x) + ") is outside the run's " +
                 ds.xColumn + " range [" + fmt("%.9g", std::min(X.front(), X.back())) + ", " +
                 fmt("%.9g", std::max(X.front(), X.back())) + "]",
             true};
        return false;
      }
      // The interval [a, b] holding x (x_b != x_a).
      std::size_t b = static_cast<std::size_t>(
          std::lower_bound(X.begin(), X.end(), x, [&](double xa, double xv) { return dir * (xa - xv) < 0.0; }) - X.begin());
      b = std::clamp<std::size_t>(b, 1, X.size() - 1);
      std::size_t a = b - 1;
      while (a > 0 && X[a] == X[b]) --a;
      const double th = X[b] == X[a] ? 1.0 : std::clamp((x - X[a]) / (X[b] - X[a]), 0.0, 1.0);
      out[i] = Y[a] + th * (Y[b] - Y[a]);
      if (dout)
        for (std::size_t j = 0; j < n; ++j) {
          const auto& sa = rows[a].sensitivities[j];
          const auto& sb = rows[b].sensitivities[j];
          const double dth = X[b] == X[a] ? 0.0 : -((1.0 - th) * sa[ix] + th * sb[ix]) / (X[b] - X[a]);
          dout[i * n + j] = (1.0 - th) * sa[iy] + th * sb[iy] + (Y[b] - Y[a]) * dth;
        }
    }
    return true;
  }

  /// One shock datum: the principal Hugoniot at the datum's up (the `mgdriver hugoniot` engine, one point).
  bool shock(const FitDataset& ds, const Scene& sc, const std::shared_ptr<PrecursorCache>& cache, std::size_t i,
             double* out, double* dout, bool sens, EvalError& e) const {
    HugoniotOptions o;
    o.by = ShockTarget::ParticleVelocity;
    o.from = o.to = ds.x[i];
    o.count = 1;
    o.jobs = 1;
    o.strengthless = ds.strengthless;
    o.single = ds.single;
    o.run = spec_.run;
    o.run.precursors = cache;  // one precursor per material, shared by the points
    if (sens) {
      o.run.sensitivities = names_;
      o.run.sensitivityRtol = kFitSensitivityRtol;
      o.run.sensitivityForwardDifferences = spec_.economicalJacobians;
    }
    o.run.shockSpeedSensitivitiesOnly = true;  // the datum reads dUs/dp alone
    const auto pts = computeHugoniot(sc, o);
    if (pts.empty() || !pts[0].ok) {
      e = {"the shock to up = " + fmt("%.6g", ds.x[i]) + " m/s failed: " + (pts.empty() ? "" : pts[0].message), false};
      return false;
    }
    out[i] = pts[0].shock.Us;
    if (dout) {
      const std::size_t n = names_.size();
      if (pts[0].dUs.size() != n) {
        e = {"the shock returned no sensitivities", false};
        return false;
      }
      for (std::size_t j = 0; j < n; ++j) dout[i * n + j] = pts[0].dUs[j];
    }
    return true;
  }

  const FitSpec& spec_;
  std::vector<SweepParam> params_;
  std::vector<std::string> names_;
  unsigned jobs_ = 1;
  std::vector<std::size_t> offset_;
  std::size_t m_ = 0;
  long evaluations_ = 0, jacobians_ = 0;
};

/// r_i = sqrt(W) (model_i - y_i) / sigma_i and its Jacobian, over all datasets.
struct Residuals {
  const FitSpec& spec;
  const Evaluator& ev;
  void apply(const std::vector<double>& model, const std::vector<double>* dmodel, double* r, double* J,
             std::size_t n) const {
    for (std::size_t d = 0; d < spec.datasets.size(); ++d) {
      const FitDataset& ds = spec.datasets[d];
      const double sw = std::sqrt(ds.weight);
      for (std::size_t i = 0; i < ds.x.size(); ++i) {
        const std::size_t k = ev.offset(d) + i;
        const double f = sw / ds.sigma[i];
        r[k] = f * (model[k] - ds.y[i]);
        if (J && dmodel)
          for (std::size_t j = 0; j < n; ++j) J[k * n + j] = f * (*dmodel)[k * n + j];
      }
    }
  }
};

/// The cost function Ceres sees: one parameter block of all parameters.  The last evaluation is kept, so
/// the Jacobian at a point whose residuals were just computed costs only its extra runs... and the start's
/// rank check is reused by Ceres' first evaluation.
class FitCost : public ceres::CostFunction {
 public:
  FitCost(const FitSpec& spec, Evaluator& ev, JacobianSource src) : spec_(spec), ev_(ev), src_(src) {
    set_num_residuals(static_cast<int>(ev.size()));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(spec.params.size()));
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const std::size_t n = spec_.params.size();
    const std::vector<double> p(parameters[0], parameters[0] + n);
    const bool wantJ = jacobians && jacobians[0];
    if (wantJ && !jacP_.empty() && p == jacP_) seed(p, jacModel_, &jacJ_, jacSteered_);  // back at the last Jacobian's point
    // Ceres asks for a candidate's residuals, then, if it accepts the step, for the Jacobian there.
    if (wantJ) {
      accepted_ = true;
      pending_ = false;
    } else if (p != lastP_) {
      if (pending_) accepted_ = false;  // the last candidate was not asked for its Jacobian: rejected
      pending_ = true;
    }
    if (!(p == lastP_ && (hasJ_ || !wantJ))) {
      EvalError err;
      std::vector<double> model, dmodel;
      const bool known = p == lastP_;  // the residuals are known: only the Jacobian's extra runs
      // The sensitivities come with the runs that give the residuals: after an accepted step the next
      // candidate is run with them, so if it is accepted too its Jacobian costs nothing more (one sensitivity
      // run per step instead of a run and a sensitivity run; after a rejection, residuals only).  Not a
      // candidate Ceres stops at whatever its cost (a step within the parameter tolerance): its Jacobian is
      // never asked for (JC fit of examples/fit/: 1 of 7 sensitivity runs).
      const auto [step, norm] = stepFromJacobianPoint(p);
      const bool withJ = wantJ || (src_ == JacobianSource::Sensitivity && accepted_ &&
                                   !(step <= kParameterTolerance * (norm + kParameterTolerance)));
      const bool steering = !(step < kSteeringStep * norm);
      bool ok = false;
      try {  // nothing may be thrown through Ceres: a parameter value the material rejects is a failed step
        ok = ev_.evaluate(p, model, withJ ? &dmodel : nullptr, src_, err, known ? &lastModel_ : nullptr, steering);
      } catch (const std::exception& e) {
        err.what = e.what();
      }
      if (!ok) {
        lastError_ = err.what;
        outcomes_.push_back(false);
        return false;  // Ceres takes a shorter step
      }
      lastP_ = p;
      lastModel_ = model;
      hasJ_ = withJ;
      if (withJ) {
        lastJ_ = dmodel;
        lastSteered_ = steering && steers();
      }
    }
    if (wantJ) seed(p, lastModel_, &lastJ_, lastSteered_);
    Residuals{spec_, ev_}.apply(lastModel_, &lastJ_, residuals, wantJ ? jacobians[0] : nullptr, n);
    outcomes_.push_back(true);
    return true;
  }
  /// Whether one of the last `k` evaluations Ceres asked for failed (a step blocked by the model).
  bool recentFailure(std::size_t k) const {
    for (std::size_t i = outcomes_.size() > k ? outcomes_.size() - k : 0; i < outcomes_.size(); ++i)
      if (!outcomes_[i]) return true;
    return false;
  }
  /// Keep an evaluation (the start's, computed for the rank check, is Ceres' first); steered: its Jacobian a
  /// steering one (Evaluator::evaluate).
  void seed(const std::vector<double>& p, const std::vector<double>& model, const std::vector<double>* dmodel,
            bool steered) const {
    lastP_ = p;
    lastModel_ = model;
    hasJ_ = dmodel != nullptr;
    if (dmodel) {
      lastJ_ = *dmodel;
      lastSteered_ = steered;
      jacP_ = p;
      jacModel_ = model;
      jacJ_ = *dmodel;
      jacSteered_ = steered;
    }
  }
  const std::string& lastError() const { return lastError_; }
  /// Whether a Jacobian asked for steering is a steering one (the sensitivities, Evaluator::steers).
  bool steers() const { return src_ == JacobianSource::Sensitivity && ev_.steers(); }
  /// |p - x| and |x|, x the last Jacobian's point (none yet: infinite): Ceres stops after the candidate p's
  /// residuals when |p - x| <= tol (|x| + tol) (kParameterTolerance).
  std::pair<double, double> stepFromJacobianPoint(const std::vector<double>& p) const {
    if (jacP_.empty()) return {std::numeric_limits<double>::infinity(), 0.0};
    double step = 0.0, norm = 0.0;
    for (std::size_t j = 0; j < p.size(); ++j) {
      step += (p[j] - jacP_[j]) * (p[j] - jacP_[j]);
      norm += jacP_[j] * jacP_[j];
    }
    return {std::sqrt(step), std::sqrt(norm)};
  }
  mutable std::vector<bool> outcomes_;  ///< each evaluation's success, in order
  /// The kept evaluation at p with its Jacobian, if there is one and it is not a steering one.
  bool cached(const std::vector<double>& p, std::vector<double>& model, std::vector<double>& dmodel) const {
    if (jacP_.empty() || p != jacP_ || jacSteered_) return false;
    model = jacModel_;
    dmodel = jacJ_;
    return true;
  }

 private:
  const FitSpec& spec_;
  Evaluator& ev_;
  JacobianSource src_;
  mutable std::vector<double> lastP_, lastModel_, lastJ_;  ///< the last evaluation (lastJ_ when hasJ_)
  mutable std::vector<double> jacP_, jacModel_, jacJ_;     ///< the last point Ceres took the Jacobian of
  mutable bool hasJ_ = false;
  mutable bool lastSteered_ = false, jacSteered_ = false;  ///< lastJ_, jacJ_ steering Jacobians
  mutable bool accepted_ = true, pending_ = false;  ///< the last step accepted; a candidate not yet judged
  mutable std::string lastError_;
};

/// Whether every run of the fit can carry forward sensitivities: a CVODE integrator, and no dataset whose
/// material's nairnCompat makes the driver choose the incremental scheme.
bool sensitivityCapable(const FitSpec& spec, std::string& why) {
  const std::string& in = spec.run.integrator;
  std::string capable;
  if (!hasForwardSensitivities(in, &capable)) {
    why = "the integrator is " + in + " (forward sensitivities need " + capable + ")";
    return false;
  }
  for (const auto& ds : spec.datasets)
    if (ds.scene.material().nairnCompat.any() && !spec.run.integratorGiven) {
      why = ds.label + ": nairnCompat runs NairnMPM's incremental update (no sensitivities)";
      return false;
    }
  return true;
}

}  // namespace

FitResult runFit(const FitSpec& spec) {
  const auto t0 = std::chrono::steady_clock::now();
  FitResult res;
  const std::size_t n = spec.params.size();
  Evaluator ev(spec);
  const std::size_t m = ev.size();
  res.residuals = m;
  // The Jacobian source.
  std::string why;
  const bool capable = sensitivityCapable(spec, why);
  JacobianSource src = spec.jacobian;
  if (src == JacobianSource::Sensitivity && !capable)
    throw InputError({spec.file, 0}, "Jacobian", "sensitivity is not possible here: " + why + " (use Jacobian fd)");
  if (src == JacobianSource::Auto) src = capable ? JacobianSource::Sensitivity : JacobianSource::FiniteDifference;
  std::vector<double> p0;
  for (const auto& q : spec.params) p0.push_back(q.start);
  // The start: model and Jacobian, rank check (a parameter the data cannot determine is bad input).
  std::vector<double> model, dmodel;
  EvalError err;
  const bool ok = ev.evaluate(p0, model, &dmodel, src, err, nullptr, true);
  res.jacobianUsed = src;
  if (!ok) {
    if (err.bad) throw InputError({spec.file, 0}, "Dataset", err.what);
    res.message = "the model failed at the start: " + err.what;
    res.values = p0;
    return res;
  }
  auto rankCheck = [&](const std::vector<double>& p, const std::vector<double>& dm) {
    std::vector<double> J(m * n);
    std::vector<double> r(m);
    Residuals{spec, ev}.apply(model, &dm, r.data(), J.data(), n);
    Eigen::MatrixXd Js(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(n));
    for (std::size_t i = 0; i < m; ++i)
      for (std::size_t j = 0; j < n; ++j) {
        const FitParameter& q = spec.params[j];
        Js(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
            J[i * n + j] * std::max(std::abs(p[j]), 1e-3 * (q.hi - q.lo));
      }
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(Js, Eigen::ComputeThinV);
    const auto& sv = svd.singularValues();
    res.singularValues.assign(sv.data(), sv.data() + sv.size());
    const double smax = sv.size() ? sv(0) : 0.0;
    for (Eigen::Index k = 0; k < sv.size(); ++k)
      if (!(sv(k) > kRankTol * smax)) {
        // The parameter with the largest share of the null direction.
        Eigen::Index jmax = 0;
        svd.matrixV().col(k).cwiseAbs().maxCoeff(&jmax);
        const FitParameter& q = spec.params[static_cast<std::size_t>(jmax)];
        std::string dir;
        for (std::size_t j = 0; j < n; ++j)
          if (std::abs(svd.matrixV()(static_cast<Eigen::Index>(j), k)) > 1e-3)
            dir += (dir.empty() ? "" : ", ") + spec.params[j].name + " " +
                   fmt("%+.3f", svd.matrixV()(static_cast<Eigen::Index>(j), k));
        throw InputError(q.loc, q.name,
                         "the data cannot determine " + q.name + ": the Jacobian has rank " + std::to_string(k) + " of " +
                             std::to_string(n) + " (scaled singular values " + fmt("%.3g", smax) + " .. " +
                             fmt("%.3g", sv(sv.size() - 1)) + "; the undetermined direction: " + dir + ")");
      }
  };
  rankCheck(p0, dmodel);

  FitCost* cost = new FitCost(spec, ev, src);
  cost->seed(p0, model, &dmodel, cost->steers());
  std::vector<double> p = p0;
  ceres::Problem problem;
  problem.AddResidualBlock(cost, nullptr, p.data());
  for (std::size_t j = 0; j < n; ++j) {
    problem.SetParameterLowerBound(p.data(), static_cast<int>(j), spec.params[j].lo);
    problem.SetParameterUpperBound(p.data(), static_cast<int>(j), spec.params[j].hi);
  }
  ceres::Solver::Options so;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = spec.maxIterations;
  so.function_tolerance = 1e-12;
  so.parameter_tolerance = kParameterTolerance;
  so.gradient_tolerance = 1e-14;
  so.num_threads = 1;  // our evaluator runs the datasets on threads
  // No projected line search along the step (with bounds Ceres runs one, and it asks for the Jacobian at every
  // candidate: n + 1 runs for a point that may be rejected); a step is still clamped onto the bounds.
  so.max_num_line_search_step_size_iterations = 0;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  res.iterations = static_cast<int>(summary.iterations.size()) - 1;
  res.converged = summary.termination_type == ceres::CONVERGENCE;
  res.message = summary.message;
  if (summary.termination_type == ceres::FAILURE && !cost->lastError().empty())
    res.message += " (last model failure: " + cost->lastError() + ")";
  res.values = p;  // Levenberg-Marquardt keeps the best point it accepted
  // Converged only on a tolerance reached by free steps: when the last steps were ones the model could not
  // be evaluated at (a datum's x outside the run's range, a value the material rejects), the step sizes
  // shrank against a wall, not at an optimum (issue 13 review: 'converged' at cost 2887 where 3e-14 is
  // reachable).
  if (res.converged) {
    if (cost->recentFailure(3)) {
      res.converged = false;
      res.message = "the last steps toward a lower cost were blocked, the model could not be evaluated "
                    "there (" + cost->lastError() + ")";
    }
  }
  if (summary.termination_type == ceres::NO_CONVERGENCE)
    res.message = "no convergence in " + std::to_string(spec.maxIterations) + " iterations (" + summary.message + ")";

  // At the best point: model, Jacobian, s^2 (J^T J)^-1.
  // A steering Jacobian (sensitivities) is not the one the standard errors come from: a run at the fit's tolerance.
  if (!cost->cached(res.values, model, dmodel) && !ev.evaluate(res.values, model, &dmodel, src, err)) {
    res.converged = false;
    res.message += "; the model failed at the best point: " + err.what;
  } else {
    std::vector<double> r(m), J(m * n);
    Residuals{spec, ev}.apply(model, &dmodel, r.data(), J.data(), n);
    double ss = 0;
    for (double v : r) ss += v * v;
    res.cost = 0.5 * ss;
    res.s2 = m > n ? ss / static_cast<double>(m - n) : kNaN;
    Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> Jm(
        J.data(), static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(n));
    const Eigen::MatrixXd JtJ = Jm.transpose() * Jm;
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(JtJ, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::MatrixXd C = res.s2 * svd.solve(Eigen::MatrixXd::Identity(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n)));
    res.stdErrors.resize(n);
    res.correlation.assign(n, std::vector<double>(n, kNaN));
    for (std::size_t j = 0; j < n; ++j) res.stdErrors[j] = std::sqrt(C(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(j)));
    if (m <= n) res.notes.push_back("as many parameters as data (no degrees of freedom): s^2 and the standard errors are undefined");
    // J^T J singular at the best point (the start's rank check passed, but here the data no longer
    // determine a direction): its parameters get no standard error, instead of the pseudo-inverse's 0.
    {
      Eigen::MatrixXd Js = Jm;
      for (std::size_t j = 0; j < n; ++j)
        Js.col(static_cast<Eigen::Index>(j)) *= std::max(std::abs(res.values[j]), 1e-3 * (spec.params[j].hi - spec.params[j].lo));
      Eigen::JacobiSVD<Eigen::MatrixXd> ssvd(Js, Eigen::ComputeThinV);
      const auto& sv = ssvd.singularValues();
      const double smax = sv.size() ? sv(0) : 0.0;
      for (Eigen::Index k = 0; k < sv.size(); ++k)
        if (!(sv(k) > kRankTol * smax))
          for (std::size_t j = 0; j < n; ++j)
            if (std::abs(ssvd.matrixV()(static_cast<Eigen::Index>(j), k)) > 1e-3 && std::isfinite(res.stdErrors[j])) {
              res.stdErrors[j] = kNaN;
              res.notes.push_back(spec.params[j].name + " is not determined by the data at the best point (the Jacobian " +
                                  "there has rank " + std::to_string(k) + " of " + std::to_string(n) + "): no standard error");
            }
    }
    for (std::size_t j = 0; j < n; ++j)
      for (std::size_t k = 0; k < n; ++k)
        res.correlation[j][k] = C(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(k)) /
                                (res.stdErrors[j] * res.stdErrors[k]);
    for (std::size_t d = 0; d < spec.datasets.size(); ++d) {
      const FitDataset& ds = spec.datasets[d];
      FitDatasetResult dr;
      double sa = 0, sr = 0;
      for (std::size_t i = 0; i < ds.x.size(); ++i) {
        const std::size_t k = ev.offset(d) + i;
        dr.model.push_back(model[k]);
        sa += std::pow(model[k] - ds.y[i], 2);
        sr += r[k] * r[k];
      }
      dr.rms = std::sqrt(sa / static_cast<double>(ds.x.size()));
      dr.rmsResidual = std::sqrt(sr / static_cast<double>(ds.x.size()));
      res.datasets.push_back(dr);
    }
    for (std::size_t j = 0; j < n; ++j) {
      const FitParameter& q = spec.params[j];
      const double tolB = 1e-9 * (q.hi - q.lo);
      if (res.values[j] <= q.lo + tolB || res.values[j] >= q.hi - tolB)
        res.notes.push_back(q.name + " is at a bound: its standard error assumes it free");
    }
  }
  res.modelEvaluations = ev.evaluations();
  res.jacobianEvaluations = ev.jacobians();
  res.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

std::string renderFitReport(const FitSpec& spec, const FitResult& res) {
  std::string o;
  o += "fit " + spec.file + ": " + (res.converged ? "converged" : "NOT converged") + " (" + res.message + ")\n";
  o += "  " + std::to_string(res.iterations) + " iterations, " + std::to_string(res.modelEvaluations) +
       " model evaluations (" + std::to_string(res.jacobianEvaluations) + " with a Jacobian, " +
       jacobianSourceName(res.jacobianUsed) + "), " + std::to_string(res.residuals) + " residuals, " +
       fmt("%.3g", res.wallSeconds) + " s\n";
  o += "  s^2 = " + fmt("%.6g", res.s2) + " (sum r^2 / (m - n)), cost " + fmt("%.6g", res.cost) + "\n";
  o += "parameter        value              std error        start            bounds\n";
  for (std::size_t j = 0; j < spec.params.size(); ++j) {
    const FitParameter& q = spec.params[j];
    char b[256];
    std::snprintf(b, sizeof b, "  %-14s %-18.10g %-16.6g %-16.8g %g:%g\n", q.name.c_str(), res.values[j],
                  j < res.stdErrors.size() ? res.stdErrors[j] : kNaN, q.start, q.lo, q.hi);
    o += b;
  }
  if (!res.correlation.empty()) {
    o += "correlation\n  " + std::string(14, ' ');
    for (const auto& q : spec.params) o += " " + padded(q.name.substr(0, 9), 9, true);
    o += "\n";
    for (std::size_t j = 0; j < spec.params.size(); ++j) {
      o += "  " + padded(spec.params[j].name, 14, false);
      for (std::size_t k = 0; k < spec.params.size(); ++k) o += fmt("%10.4f", res.correlation[j][k]);
      o += "\n";
    }
  }
  for (std::size_t d = 0; d < res.datasets.size(); ++d) {
    const FitDataset& ds = spec.datasets[d];
    o += "  " + ds.label + ": " + std::to_string(ds.x.size()) + " points, rms (model - data) " +
         fmt("%.6g", res.datasets[d].rms) + " " + ds.yData + ", rms residual " + fmt("%.6g", res.datasets[d].rmsResidual) +
         ", weight " + fmt("%g", ds.weight) + "\n";
  }
  for (const auto& nt : res.notes) o += "  note: " + nt + "\n";
  return o;
}

std::string fittedMaterialBlock(const FitSpec& spec, const FitResult& res) {
  const Scene& sc = spec.material.file.empty() ? spec.datasets.front().scene : spec.material;
  const MaterialSpec& mat = sc.material();
  std::string text;
  if (mat.loc.file == sc.file) text = sc.text;
  for (const auto& [f, t] : sc.includes)
    if (f == mat.loc.file) text = t;
  std::vector<std::string> lines;
  for (std::size_t a = 0, b; a <= text.size(); a = b + 1) {
    b = text.find('\n', a);
    if (b == std::string::npos) b = text.size();
    lines.push_back(text.substr(a, b - a));
  }
  if (mat.loc.line < 1 || static_cast<std::size_t>(mat.loc.line) > lines.size())
    return "# the material block of '" + mat.id + "' could not be found in " + mat.loc.file + "\n";
  std::size_t first = static_cast<std::size_t>(mat.loc.line - 1), done = first;
  while (done < lines.size()) {
    const auto w = lines[done].find_first_not_of(" \t");
    if (done > first && w != std::string::npos && lines[done].size() >= w + 4 && iequals(lines[done].substr(w, 4), "done")) break;
    ++done;
  }
  std::vector<std::string> block(lines.begin() + static_cast<long>(first),
                                 lines.begin() + static_cast<long>(std::min(done + 1, lines.size())));
  std::string tail;
  for (std::size_t j = 0; j < spec.params.size(); ++j) {
    const FitParameter& q = spec.params[j];
    const std::string se = j < res.stdErrors.size() ? fmt("%.3g", res.stdErrors[j]) : "?";
    const std::string line = "  " + q.name + " " + fmt("%.10g", res.values[j]) + "    # fitted, std error " + se;
    if (iequals(q.name, "Temperature")) {
      tail += "# Path: Temperature " + fmt("%.10g", res.values[j]) + " (fitted, std error " + se + ")\n";
      continue;
    }
    const SourceLoc at = mat.locOf(lower(q.name));
    if (mat.wasSet(lower(q.name)) && at.file == mat.loc.file && at.line > mat.loc.line &&
        static_cast<std::size_t>(at.line - mat.loc.line) < block.size())
      block[static_cast<std::size_t>(at.line - mat.loc.line)] = line;
    else
      block.insert(block.end() - 1, line);
  }
  std::string o;
  for (const auto& l : block) o += l + "\n";
  return o + tail;
}

std::string renderFitCsv(const FitDataset& ds, const FitDatasetResult& r) {
  std::string o = ds.xData + "," + ds.yData + ",sigma,model,residual\n";
  for (std::size_t i = 0; i < ds.x.size(); ++i) {
    const double mdl = i < r.model.size() ? r.model[i] : kNaN;
    o += fmt("%.17g", ds.x[i]) + "," + fmt("%.17g", ds.y[i]) + "," + fmt("%.17g", ds.sigma[i]) + "," +
         fmt("%.17g", mdl) + "," + fmt("%.17g", mdl - ds.y[i]) + "\n";
  }
  return o;
}

int runFitCommand(const FitCliOptions& cli) {
  FitSpec spec = loadFitSpec(cli.fitFile);
  if (cli.jacobian) spec.jacobian = *cli.jacobian;
  if (cli.maxIterations > 0) spec.maxIterations = cli.maxIterations;
  spec.jobs = cli.jobs;
  for (const auto& ds : spec.datasets)
    for (const auto& w : ds.scene.warnings) std::fprintf(stderr, "%swarning: %s\n", formatLoc(w.loc).c_str(), w.message.c_str());
  const FitResult res = runFit(spec);
  const std::string outDir =
      cli.outDir.empty() ? std::filesystem::path(cli.fitFile).stem().string() + "_fit" : cli.outDir;
  std::filesystem::create_directories(outDir);
  const std::string report = renderFitReport(spec, res), block = fittedMaterialBlock(spec, res);
  writeFileAtomically(outDir + "/report.txt", report + "\n" + block);
  writeFileAtomically(outDir + "/material.mat", block);
  for (std::size_t d = 0; d < res.datasets.size(); ++d)
    writeFileAtomically(outDir + "/" + spec.datasets[d].name + ".csv", renderFitCsv(spec.datasets[d], res.datasets[d]));
  std::printf("%s\nfitted material block (%s/material.mat):\n%s", report.c_str(), outDir.c_str(), block.c_str());
  if (!cli.plotDir.empty() && !res.datasets.empty()) {
    std::filesystem::create_directories(cli.plotDir);
    for (const auto& ds : spec.datasets) {
      PlotSpec ps;
      ps.output = cli.plotDir + "/" + ds.name + ".svg";
      ps.title = ds.label;
      ps.xLabel = ds.xData;
      ps.yLabel = ds.yData;
      PlotSeries data;
      data.file = outDir + "/" + ds.name + ".csv";
      data.xColumn = ds.xData;
      data.yColumn = ds.yData;
      data.style = PlotSeries::Style::Points;
      data.title = "data";
      PlotSeries fit = data;
      fit.yColumn = "model";
      fit.style = ds.kind == FitDataset::Kind::Shock ? PlotSeries::Style::LinesPoints : PlotSeries::Style::Line;
      fit.title = "fit";
      ps.series = {data, fit};
      const std::string w = renderPlot(ps);
      if (!w.empty()) std::fprintf(stderr, "%s", w.c_str());
      std::printf("wrote %s\n", ps.output.c_str());
    }
  }
  if (!res.converged) {
    std::fprintf(stderr, "mgdriver: fit did not converge: %s (the best point found and its report are in %s)\n",
                 res.message.c_str(), outDir.c_str());
    return 1;
  }
  return 0;
}

}  // namespace mgd
