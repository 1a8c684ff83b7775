#include "mgd/bench.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>

#include "mgd/run/driver.hpp"
#include "mgd/io/csv.hpp"
#include "mgd/io/plot.hpp"
#include "mgd/io/scene.hpp"
#include "mgd/sweep.hpp"

namespace mgd {

namespace {

/// Target of the error ladder summaries and of the speed comparison.
constexpr double kTargetError = 1e-6;
/// The reference integrators' tolerance, and their agreement that makes a reference trustworthy.
constexpr double kRefRtol = 1e-12;
constexpr double kRefAgreement = 1e-8;
/// A run that reports ok is within this multiple of its rtol (issue 8 item 1).
constexpr double kProportionalityConstant = 100.0;

struct SceneDef {
  std::string name;
  bool closedForm = false;
};

const std::vector<SceneDef>& benchScenes() {
  static const std::vector<SceneDef> s = {
      {"copper_uniaxial_strain_1e3"}, {"copper_uniaxial_strain_1e5"}, {"pmma_uniaxial_strain_1e3"},
      {"copper_isentrope_ramp"},      {"copper_thermal_cycle_free", true}, {"copper_shock_release"},
  };
  return s;
}

const std::vector<std::string> kErrorColumns = {"sxx_MPa", "syy_MPa", "p_MPa", "U_J_kg", "T_K", "alpha"};

/// Values of the error columns at each row.
using Table = std::vector<std::array<double, 6>>;

Table tableOf(const RunResult& r) {
  Table t;
  for (const auto& row : r.rows) {
    const auto& s = row.state;
    const Mat3 sig = s.sigma();
    t.push_back({sig(0, 0) * 1e-6, sig(1, 1) * 1e-6, s.p * 1e-6, s.U, s.T, s.alpha});
  }
  return t;
}

/// Below these the reference of a column is "zero" (a stress-free path's stresses are solver noise):
/// the column is left out, its relative error being undefined.  sxx, syy, p (MPa), U (J/kg), T (K), alpha.
constexpr std::array<double, 6> kZeroScale = {1e-3, 1e-3, 1e-3, 1e-3, 1e-6, 1e-9};

/// One lines-and-points series of a diagram: column y against column x of file f.
PlotSeries linesPoints(const std::string& f, const std::string& x, const std::string& y, const std::string& title) {
  PlotSeries s;
  s.file = f;
  s.xColumn = x;
  s.yColumn = y;
  s.title = title;
  s.style = PlotSeries::Style::LinesPoints;
  return s;
}

/// max over rows and columns of |x - ref| / max|ref|.
double benchError(const Table& x, const Table& ref) {
  if (x.size() != ref.size()) return std::numeric_limits<double>::infinity();
  double err = 0.0;
  for (std::size_t c = 0; c < 6; ++c) {
    double scale = 0.0;
    for (const auto& r : ref) scale = std::max(scale, std::abs(r[c]));
    if (scale <= kZeroScale[c]) continue;
    for (std::size_t i = 0; i < x.size(); ++i) err = std::max(err, std::abs(x[i][c] - ref[i][c]) / scale);
  }
  return err;
}

/// Closed form of copper_thermal_cycle_free (notes/reference-data.md §5c): stress free, T prescribed,
/// U = q(T) = -(C0^2/g0^2) ln((Tinf - T)/(Tinf - T0)), p = 0; the deviator and alpha are zero.
Table closedFormThermalCycle(const Scene& scene, const std::vector<double>& times) {
  const MaterialSpec& m = scene.material();
  const double C0 = m.eos.C0, g0 = m.eos.gamma0, Cv = m.Cv, T0 = scene.path.T0;
  const double Tinf = C0 * C0 / (Cv * g0 * g0);
  const double Tpeak = scene.path.segments.front().thermal->Tend;
  const double d1 = scene.path.segments[0].duration, d2 = scene.path.segments[1].duration;
  Table t;
  for (double time : times) {
    const double T = time <= d1 ? T0 + (Tpeak - T0) * time / d1 : Tpeak + (T0 - Tpeak) * (time - d1) / d2;
    const double q = -(C0 * C0 / (g0 * g0)) * std::log((Tinf - T) / (Tinf - T0));
    t.push_back({0.0, 0.0, 0.0, q, T, 0.0});
  }
  return t;
}

struct Timed {
  RunResult result;
  double medianWall;
};

Timed timedRun(const Scene& scene, const RunOptions& opt, int repeats) {
  std::vector<double> walls;
  Timed out;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    RunReport rep = runScene(scene, opt);
    walls.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    out.result = std::move(rep.result);
  }
  std::sort(walls.begin(), walls.end());
  out.medianWall = walls[walls.size() / 2];
  return out;
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

}  // namespace

int runSweepBench(const BenchOptions& bo, std::string& log) {
  std::ostringstream L;
  const int repeats = bo.quick ? 1 : bo.repeats;
  const Scene scene = loadScene(bo.pathsDir + "/copper_uniaxial_strain_1e3.path");
  auto members = [&](int n) {  // n x n grid over S1 and Ajc
    const std::vector<SweepParam> params = {parseSweepParam("S1=1.4:1.6:" + std::to_string(n)),
                                            parseSweepParam("Ajc=80:100:" + std::to_string(n))};
    return std::make_pair(params, sweepMembers(params, SweepSampling::Grid, 0, 0));
  };
  std::ostringstream csv;  // -o: one row per timed sweep
  csv << "members,jobs,repeats,median_wall_s\n";
  auto timeSweep = [&](int n, int jobs) {
    const auto [params, m] = members(n);
    std::fprintf(stderr, "bench --sweep: %d members, --jobs %d, %d repeats ...\n", n * n, jobs, repeats);
    std::vector<double> walls;
    for (int r = 0; r < repeats; ++r) {
      SweepOptions so;
      so.jobs = jobs;
      so.progress = false;
      const auto t0 = std::chrono::steady_clock::now();
      const SweepSummary sum = runSweep(scene, params, m, so);
      walls.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      if (sum.failed) L << "  (" << sum.failed << " members failed)\n";
    }
    std::sort(walls.begin(), walls.end());
    csv << n * n << "," << jobs << "," << repeats << "," << fmt("%.6g", walls[walls.size() / 2]) << "\n";
    return walls[walls.size() / 2];
  };
  // --quick: a smoke run of the same machinery (16, 4 and 9 members), no speed-up gate (ctest bench.sweep_quick).
  const int nBig = bo.quick ? 4 : 20, nA = bo.quick ? 2 : 10, nB = bo.quick ? 3 : 14;
  const double t1 = timeSweep(nBig, 1), t2 = timeSweep(nBig, 2);
  L << "sweep of " << nBig * nBig << " members (copper_uniaxial_strain_1e3, S1 x Ajc grid), median of " << repeats
    << ":\n"
    << "  --jobs 1: " << fmt("%.3f", t1) << " s, --jobs 2: " << fmt("%.3f", t2) << " s, speed-up " << fmt("%.2f", t1 / t2)
    << (bo.quick ? " (--quick: not gated)\n" : " (target >= 1.6 on 2 cores)\n");
  const double a = timeSweep(nA, 2), b = timeSweep(nB, 2), c = t2;
  L << "  linearity (--jobs 2): " << nA * nA << " members " << fmt("%.3f", a) << " s, " << nB * nB << " members "
    << fmt("%.3f", b) << " s, " << nBig * nBig << " members " << fmt("%.3f", c) << " s; per member "
    << fmt("%.2f", a / (nA * nA) * 1e3) << ", " << fmt("%.2f", b / (nB * nB) * 1e3) << ", "
    << fmt("%.2f", c / (nBig * nBig) * 1e3) << " ms\n";
  if (bo.outputGiven) {
    writeFileAtomically(bo.output, csv.str());
    L << "  wrote " << bo.output << "\n";
  }
  log = L.str();
  return bo.quick || t1 / t2 >= 1.6 ? 0 : 1;
}

int runBench(const BenchOptions& bo, std::string& log) {
  std::ostringstream L;
  std::vector<BenchRow> rows;
  std::ostringstream skipCsv;
  skipCsv << "scene,integrator,wall_skip_s,wall_noskip_s,speedup,difference\n";
  std::vector<std::string> sundials = integratorNames();  // the one list of integrator names
  std::erase(sundials, std::string("incremental"));
  const std::vector<long> stepsLadder =
      bo.quick ? std::vector<long>{1000, 10000, 100000}
               : std::vector<long>{100, 300, 1000, 3000, 10000, 30000, 100000, 300000, 1000000};
  std::vector<double> rtolLadder;
  if (bo.quick) rtolLadder = {1e-4, 1e-6, 1e-8};
  else
    for (int e = 3; e <= 11; ++e) rtolLadder.push_back(std::pow(10.0, -e));  // 1e-3: the loosest accepted; 1e-12 is the reference
  bool targetOk = true;
  // --quick: the median of 3 (not 5) repeats per setting.
  const int repeats = bo.quick ? std::min(bo.repeats, 3) : bo.repeats;
  const std::size_t runsPerScene = stepsLadder.size() + sundials.size() * rtolLadder.size();

  for (const auto& def : benchScenes()) {
    const std::string file = bo.pathsDir + "/" + def.name + ".path";
    const Scene scene = loadScene(file);
    std::fprintf(stderr, "bench: %s ...\n", def.name.c_str());
    // Reference.
    Table ref;
    std::string refNote;
    RunOptions r1;
    r1.integrator = "cvode-bdf";
    r1.rtol = kRefRtol;
    r1.atol = kRefRtol * 1e-4;
    const RunReport a = runScene(scene, r1);
    if (!a.result.ok) {
      L << def.name << ": reference run failed: " << a.result.failure << "\n";
      log = L.str();
      return 1;
    }
    std::vector<double> times;
    for (const auto& row : a.result.rows) times.push_back(row.state.t);
    if (def.closedForm) {
      ref = closedFormThermalCycle(scene, times);
      refNote = "closed form (notes/reference-data.md §5c); cvode-bdf at rtol 1e-12 differs by " +
                fmt("%.2e", benchError(tableOf(a.result), ref));
    } else {
      RunOptions r2 = r1;
      r2.integrator = "cvode-adams";
      const RunReport b = runScene(scene, r2);
      const double agree = b.result.ok ? benchError(tableOf(b.result), tableOf(a.result)) : 1.0;
      ref = tableOf(a.result);
      refNote = "converged run: cvode-bdf at rtol 1e-12, atol 1e-16, agreed by cvode-adams (Adams-Moulton, another "
                "method) at the same tolerance to " + fmt("%.2e", agree);
      if (!(agree <= kRefAgreement)) {
        refNote += " (WORSE than " + fmt("%.0e", kRefAgreement) + ": reference not trusted)";
        targetOk = false;
      }
    }
    L << def.name << ": reference = " << refNote << "\n";

    std::size_t done = 0;
    const bool dirkSkipped = bo.quick && def.name == "copper_shock_release";  // as below
    const std::size_t runsHere = runsPerScene - (dirkSkipped ? rtolLadder.size() : 0);
    auto record = [&](const std::string& integ, const std::string& setting, const RunOptions& o) {
      // progress: one line per setting, so a slow scene (the shock's) shows where it is
      std::fprintf(stderr, "bench: %s: %s %s (%zu/%zu)\n", def.name.c_str(), integ.c_str(), setting.c_str(), ++done,
                   runsHere);
      const Timed t = timedRun(scene, o, repeats);
      const double err = t.result.ok ? benchError(tableOf(t.result), ref) : std::numeric_limits<double>::infinity();
      rows.push_back({def.name, integ, setting, err, t.medianWall, t.result.stats.steps, t.result.stats.rhsEvals});
    };
    for (long n : stepsLadder) {
      RunOptions o;
      o.integrator = "incremental";
      o.steps = n;
      record("incremental", std::to_string(n), o);
    }
    for (const auto& integ : sundials)
      for (double rt : rtolLadder) {
        // --quick: the implicit ARKODE methods take seconds per shock run (a Newton solve per stage
        // through every rise); the full bench has them.
        if (bo.quick && def.name == "copper_shock_release" && integ == "arkode-dirk") continue;
        RunOptions o;
        o.integrator = integ;
        o.rtol = rt;  // the default atol (1e-3 rtol): tolerance proportionality as a user gets it
        record(integ, fmt("%.0e", rt), o);
      }
    // Skipping: default integrator and tolerance with and without the skip rules.
    const RunOptions dflt;  // the default integrator and tolerances
    RunOptions noskip = dflt;
    noskip.noSkip = true;
    const Timed ts = timedRun(scene, dflt, repeats), tn = timedRun(scene, noskip, repeats);
    const double diff = benchError(tableOf(ts.result), tableOf(tn.result));
    skipCsv << def.name << ",cvode-bdf," << ts.medianWall << "," << tn.medianWall << "," << tn.medianWall / ts.medianWall
            << "," << diff << "\n";
    const double gain = tn.medianWall / ts.medianWall;
    L << "  skip rules: " << fmt("%.3g", ts.medianWall * 1e3) << " ms, --no-skip " << fmt("%.3g", tn.medianWall * 1e3)
      << " ms: " << (gain >= 1.0 ? fmt("%.3g", gain) + "x faster" : fmt("%.3g", 1.0 / gain) + "x slower")
      << " with the skip rules, results differ by " << fmt("%.2e", diff) << "\n";
  }

  // CSV.
  std::ostringstream csv;
  csv << "scene,integrator,setting,error,wall_s,steps,rhs_evals\n";
  csv.precision(10);
  for (const auto& r : rows)
    csv << r.scene << "," << r.integrator << "," << r.setting << "," << r.error << "," << r.wall_s << "," << r.steps << ","
        << r.rhs_evals << "\n";
  writeFileAtomically(bo.output, csv.str());
  const std::string stem = bo.output.size() > 4 && bo.output.substr(bo.output.size() - 4) == ".csv"
                               ? bo.output.substr(0, bo.output.size() - 4) : bo.output;
  writeFileAtomically(stem + ".skip.csv", skipCsv.str());

  // Summary: fastest run at error <= 1e-6 per scene and integrator; the speed target on copper.
  L << "\nfastest run with error <= " << fmt("%.0e", kTargetError) << " (median wall time):\n";
  std::map<std::string, double> bestByIntegrator;
  std::map<std::string, std::string> missedBy;  // the scenes where an integrator has no run at error <= 1e-6
  std::map<std::string, std::string> notRunOn;  // the scenes --quick does not run it on
  for (const auto& def : benchScenes()) {
    double bestInc = std::numeric_limits<double>::infinity(), bestSun = bestInc;
    std::string bestSunName;
    for (const auto& r : rows) {
      if (r.scene != def.name || !(r.error <= kTargetError)) continue;
      if (r.integrator == "incremental") bestInc = std::min(bestInc, r.wall_s);
      else if (r.wall_s < bestSun) bestSun = r.wall_s, bestSunName = r.integrator + " rtol " + r.setting;
    }
    for (const auto& integ : sundials) {
      double b = std::numeric_limits<double>::infinity();
      bool ran = false;
      for (const auto& r : rows)
        if (r.scene == def.name && r.integrator == integ) {
          ran = true;
          if (r.error <= kTargetError) b = std::min(b, r.wall_s);
        }
      bestByIntegrator[integ] += b;
      std::string& list = ran ? missedBy[integ] : notRunOn[integ];
      if (!std::isfinite(b)) list += (list.empty() ? "" : ", ") + def.name;
    }
    L << "  " << def.name << ": SUNDIALS " << bestSunName << " " << fmt("%.3g", bestSun * 1e3) << " ms; incremental "
      << (std::isfinite(bestInc) ? fmt("%.3g", bestInc * 1e3) + " ms"
                              : "cannot reach it within " + std::to_string(stepsLadder.back()) + " steps");
    if (std::isfinite(bestInc) && std::isfinite(bestSun)) L << "; ratio " << fmt("%.3g", bestInc / bestSun);
    L << "\n";
    if (def.name.find("copper_uniaxial") != std::string::npos && std::isfinite(bestInc) &&
        !(bestInc / bestSun >= 10.0))
      targetOk = false;
  }
  L << "sum over scenes of each SUNDIALS integrator's fastest run at error <= 1e-6:\n";
  for (const auto& [integ, t] : bestByIntegrator) {
    std::string settings;
    for (double rt : rtolLadder) settings += (settings.empty() ? "" : ", ") + fmt("%.0e", rt);
    L << "  " << integ << ": ";
    if (std::isfinite(t)) L << fmt("%.4g", t * 1e3) << " ms";
    else L << "no sum:";
    if (!missedBy[integ].empty()) L << " does not reach error 1e-6 at rtol " << settings << " on " << missedBy[integ] << ";";
    if (!notRunOn[integ].empty()) L << " not run on " << notRunOn[integ] << " (--quick);";
    L << "\n";
  }
  // Tolerance proportionality: error / rtol of every run that reported ok (issue 8 item 1).
  auto worstRatio = [&](const std::string& integ, double rt) {
    const std::string setting = fmt("%.0e", rt);
    double worst = 0.0;
    for (const auto& r : rows)
      if (r.integrator == integ && r.setting == setting && std::isfinite(r.error)) worst = std::max(worst, r.error / rt);
    return worst;
  };
  L << "tolerance proportionality (largest error/rtol over the bench scenes; a run that reports ok must be "
       "within 100 rtol):\n";
  std::ostringstream prop;
  prop << "integrator,rtol,max_error_over_rtol\n";
  for (const auto& integ : sundials) {
    L << "  " << integ << ":";
    for (double rt : rtolLadder) {
      const double worst = worstRatio(integ, rt);
      L << " " << fmt("%.0e", rt) << " " << fmt("%.3g", worst);
      prop << integ << "," << rt << "," << worst << "\n";
      if (worst > kProportionalityConstant) {
        L << " (OVER)";
        targetOk = false;
      }
    }
    L << "\n";
  }
  writeFileAtomically(stem + ".proportionality.csv", prop.str());
  L << "speed target (copper JC scenes: SUNDIALS >= 10x faster than incremental at error <= 1e-6): "
    << (targetOk ? "met" : "NOT met") << "\n";

  // Work-precision diagrams, one per scene (gnuplot, optional).
  if (gnuplotAvailable()) {
    const std::string dir = bo.plotDir.empty() ? stem + "-plots" : bo.plotDir;
    std::filesystem::create_directories(dir);
    for (const auto& def : benchScenes()) {
      PlotSpec ps;
      ps.output = dir + "/" + def.name + ".svg";
      ps.title = "work-precision: " + def.name;
      ps.xLabel = "wall time per run (s, median)";
      ps.yLabel = "error (max |x - x_ref| / max |x_ref|)";
      ps.logX = ps.logY = true;
      ps.key = "top right";
      std::vector<std::string> integs = {"incremental"};
      integs.insert(integs.end(), sundials.begin(), sundials.end());
      for (const auto& integ : integs) {
        const std::string f = dir + "/" + def.name + "." + integ + ".csv";
        std::ostringstream d;
        d << "wall_s,error\n";
        d.precision(10);
        bool any = false;
        for (const auto& r : rows)
          if (r.scene == def.name && r.integrator == integ && std::isfinite(r.error) && r.error > 0.0) {
            d << r.wall_s << "," << r.error << "\n";
            any = true;
          }
        if (!any) continue;
        writeFileAtomically(f, d.str());
        ps.series.push_back(linesPoints(f, "wall_s", "error", integ));
      }
      renderPlot(ps);
    }
    {
      PlotSpec ps;
      ps.output = dir + "/tolerance_proportionality.svg";
      ps.title = "tolerance proportionality: largest error / rtol over the bench scenes";
      ps.xLabel = "rtol (atol = 1e-3 rtol)";
      ps.yLabel = "error / rtol";
      ps.logX = ps.logY = true;
      ps.key = "top left";
      for (const auto& integ : sundials) {
        const std::string f = dir + "/proportionality." + integ + ".csv";
        std::ostringstream d;
        d << "rtol,ratio\n";
        d.precision(10);
        for (double rt : rtolLadder) {
          const double worst = worstRatio(integ, rt);
          if (worst > 0.0) d << rt << "," << worst << "\n";
        }
        writeFileAtomically(f, d.str());
        ps.series.push_back(linesPoints(f, "rtol", "ratio", integ));
      }
      renderPlot(ps);
    }
    L << "work-precision diagrams: " << dir << "/*.svg (and tolerance_proportionality.svg)\n";
  } else {
    L << "work-precision diagrams: skipped (gnuplot not found; apt-get install gnuplot-nox)\n";
  }
  log = L.str();
  return targetOk ? 0 : 1;
}

}  // namespace mgd
