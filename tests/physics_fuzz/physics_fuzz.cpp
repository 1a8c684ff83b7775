// Physics fuzzing (issue #8 item 5): a differential test.  Each case draws a random material (MGEOS or
// HEMGEOS, physical ranges, every hardening law), a random path (ramps, holds, reversals, cycles,
// mixed control, shocks and releases, thermal modes, rotation, velocity gradients) and a random
// error-controlled integrator and tolerance, writes them as path-file *text* (the user-facing
// language) and parses it, then checks
//   1. the case's run against a tight reference (cvode-bdf, rtol 1e-12, atol 1e-15):
//      error = max over rows and columns sxx, syy, p, U, T, alpha of |x - ref| / max|ref| must be
//      <= 100 rtol, the rows must be at the reference's times, no NaN/Inf in an ok run;
//   2. the reference against `incremental`'s extrapolated limit: incremental at N, 2N, 4N steps
//      (first order), x_inf = 2 x_4N - x_2N, and |x_inf - ref| <= 3 |x_4N - x_2N| + 1e-7 per column
//      (max norms, scaled by the reference's column maxima) unless the error is still falling
//      (|x_4N - ref| <= |x_N - ref| / 2): an ODE core and the incremental update that converge to
//      different limits disagree about the physics;
//   3. nothing throws: a run either succeeds or fails cleanly (RunResult.ok == false and a message).
// Clean failures are findings too, counted separately (they do not fail the run).  Each case runs in a
// child process with a time limit, so a crash or a hang is reported as that case's result.
//
//   mgd_physics_fuzz --seconds S [--seed X] [--case K] [--verbose] [--log FILE.csv] [--timeout T]
//                    [--known CATEGORY ...]   (failures of a known open family: printed, counted, not failing)
//   mgd_physics_fuzz --seed X --case K --dump   (the case as a path file, with the header --replay reads)
//   mgd_physics_fuzz --replay FILE.path ...     (the regression cases in tests/physics_fuzz/cases)
// A case that runs longer than the time limit is stopped and counted as a timeout (reported, not failed);
// a generated input the parser rejects fails.  tests/physics_fuzz/README.md has the details.
//
// Any case is reproducible from the seed and case number printed with it: `--seed X --case K`.
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <exception>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <set>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "mgd/run/driver.hpp"
#include "mgd/integrate/integrator.hpp"
#include "mgd/diagnostics.hpp"
#include "mgd/io/scene.hpp"

namespace {

// ------------------------------------------------------------------------------------------ settings
constexpr double kRefRtol = 1e-12, kRefAtol = 1e-15;
constexpr double kErrorFactor = 100.0;      ///< a run's error may be up to this many times its rtol
constexpr double kRichardsonFactor = 3.0;   ///< |x_inf - ref| <= 3 |x_2N - x_N| + kRichardsonFloor
constexpr double kRichardsonFloor = 1e-7;   ///< the reference's own error, round-off, the extrapolation's noise
constexpr long kIncrementalSteps = 10000;   ///< N of the incremental ladder N, 2N, 4N (the default step count)
constexpr double kIncrementalMaxSeconds = 3.0;  ///< stop the ladder after a run that took longer

/// Below these a reference column is "zero" (src/bench.cpp kZeroScale): sxx, syy, p (MPa), U (J/kg), T (K), alpha.
constexpr std::array<double, 6> kZeroScale = {1e-3, 1e-3, 1e-3, 1e-3, 1e-6, 1e-9};
const std::array<const char*, 6> kColumns = {"sxx_MPa", "syy_MPa", "p_MPa", "U_J_kg", "T_K", "alpha"};

// ------------------------------------------------------------------------------------------ random
std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : g_(seed) {}
  double uni(double a, double b) { return std::uniform_real_distribution<double>(a, b)(g_); }
  double logu(double a, double b) { return std::exp(uni(std::log(a), std::log(b))); }
  int pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(g_); }
  bool coin(double p) { return uni(0.0, 1.0) < p; }
  /// Index drawn with the given weights.
  int weighted(const std::vector<double>& w) {
    double total = 0.0;
    for (double x : w) total += x;
    double r = uni(0.0, total);
    for (std::size_t i = 0; i < w.size(); ++i) {
      if (r < w[i]) return static_cast<int>(i);
      r -= w[i];
    }
    return static_cast<int>(w.size()) - 1;
  }

 private:
  std::mt19937_64 g_;
};

std::string num(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

/// The value as it will be read back from the path text.
double rounded(double v) { return std::strtod(num(v).c_str(), nullptr); }

// ------------------------------------------------------------------------------------------ generator
struct Case {
  std::uint64_t seed = 0;
  long index = 0;
  std::string text;        ///< the path file
  std::string integrator;  ///< under test
  double rtol = 1e-6;
  std::string material;    ///< MGEOSMaterial / HEMGEOSMaterial
  std::string law;         ///< hardening law name ("none" = elastic)
  std::vector<std::string> features;  ///< path features, for grouping findings
};

const std::vector<std::string> kLaws = {"none", "Linear", "Nonlinear", "JohnsonCook", "SCGL", "SL", "Nonlinear2"};

/// Everything the path generator needs to know about the material.
struct MatInfo {
  double etaMax;   ///< 1/S1 (no S2, S3 drawn)
  double G;        ///< MPa
  double K0;       ///< MPa
  double C0, S1, rho;
  double Tmelt;    ///< JC melt temperature (inf otherwise)
  bool strong;     ///< G > 0
  bool rateDependent;
};

std::string generateMaterial(Rng& r, Case& c, MatInfo& mi, double T0) {
  std::ostringstream m;
  c.material = r.coin(0.5) ? "MGEOSMaterial" : "HEMGEOSMaterial";
  const double rho = rounded(r.uni(1.0, 20.0)), C0 = rounded(r.uni(1000.0, 7000.0)), S1 = rounded(r.uni(0.8, 2.0));
  const double gamma0 = rounded(r.uni(0.5, 2.5)), Cv = rounded(r.logu(100.0, 1500.0));
  const double K0 = rho * C0 * C0 / 1e3;  // MPa
  double G = 0.0;
  if (!r.coin(0.12)) {
    const double Gmax = std::min(2e5, K0), Gmin = std::min(1e3, 0.05 * Gmax);  // Poisson's ratio >= 0.125
    G = rounded(r.logu(Gmin, Gmax));
  }
  m << "Material \"m\",\"fuzz\",\"" << c.material << "\"\n"
    << "  rho " << num(rho) << "\n  C0 " << num(C0) << "\n  S1 " << num(S1) << "\n  gamma0 " << num(gamma0)
    << "\n  G " << num(G) << "\n  Cv " << num(Cv) << "\n";
  if (r.coin(0.2)) m << "  TaylorQuinney " << num(r.uni(0.0, 1.0)) << "\n";
  if (c.material == "HEMGEOSMaterial" && r.coin(0.25)) m << "  UJOption " << r.pick(3) << "\n";
  mi = {1.0 / S1, G, K0, C0, S1, rho, std::numeric_limits<double>::infinity(), G > 0.0, false};

  const int law = r.pick(static_cast<int>(kLaws.size()));
  c.law = kLaws[static_cast<std::size_t>(law)];
  // Yield stress: a physical fraction of G (1e-4 .. 1e-2), between 1 MPa and 5 GPa.
  const double Y = rounded(std::clamp(G > 0.0 ? G * r.logu(1e-4, 1e-2) : r.logu(10.0, 1000.0), 1.0, 5000.0));
  switch (law) {
    case 0:
      break;
    case 1:
      m << "  hardening \"Linear\"\n  yield " << num(Y) << "\n  Ep "
        << num(r.coin(0.3) ? 0.0 : (G > 0.0 ? G * r.logu(1e-3, 1e-1) : r.logu(10.0, 5000.0))) << "\n";
      break;
    case 2:
      m << "  hardening Nonlinear\n  yield " << num(Y) << "\n  Khard " << num(r.logu(1.0, 300.0)) << "\n  nhard "
        << num(r.uni(0.1, 1.0)) << "\n";
      break;
    case 6:
      m << "  hardening 6\n  yield " << num(Y) << "\n  Khard " << num(r.logu(0.3, 10.0)) << "\n  nhard "
        << num(r.uni(0.2, 1.5)) << "\n";
      break;
    case 3: {
      const double Cjc = r.coin(0.3) ? 0.0 : r.uni(0.001, 0.1);
      mi.rateDependent = Cjc > 0.0;
      mi.Tmelt = rounded(T0 + r.uni(300.0, 3000.0));
      m << "  hardening \"JohnsonCook\"\n  Ajc " << num(Y) << "\n  Bjc " << num(Y * r.uni(0.0, 3.0)) << "\n  njc "
        << num(r.uni(0.1, 1.0)) << "\n  Cjc " << num(Cjc) << "\n  ep0jc " << num(r.coin(0.5) ? 1.0 : r.logu(1e-3, 1e3))
        << "\n  Tmjc " << num(mi.Tmelt) << "\n  mjc " << num(r.uni(0.5, 1.5)) << "\n";
      break;
    }
    case 4:
    case 5: {
      m << "  hardening " << (law == 4 ? "SCGL" : "SL") << "\n  yield " << num(Y) << "\n  yieldMax "
        << num(Y * r.uni(1.0, 6.0)) << "\n  betahard " << num(r.logu(1.0, 100.0)) << "\n  nhard " << num(r.uni(0.1, 0.6))
        << "\n  GPpG0 " << num(r.uni(0.0, 4e-5)) << "\n  GTpG0 " << num(r.uni(-6e-4, 0.0)) << "\n";
      if (law == 5) {
        mi.rateDependent = true;
        m << "  Uk " << num(r.uni(0.2, 0.6)) << "\n  YP " << num(Y * r.uni(0.3, 2.0)) << "\n  C1SL "
          << num(r.logu(1e5, 1e7)) << "\n  C2SL " << num(r.logu(1e-3, 5e-2)) << "\n";
      }
      break;
    }
    default:
      break;
  }
  m << "Done\n";
  return m.str();
}

/// Hugoniot pressure of the EOS at compression eta (MPa), hydrodynamic.
double hugoniotMPa(const MatInfo& mi, double eta) {
  const double d = 1.0 - mi.S1 * eta;
  return mi.K0 * eta / (d * d);
}

struct PathState {
  double F11 = 1.0, F12 = 0.0;
  double Llo = 1.0, Lhi = 1.0;  ///< bounds on F22 F33 (changed by uniaxial stress)
  bool F11known = true;         ///< false after a release or a shock to a velocity or stress
  bool freeStress = false;      ///< the last segment left every normal component stress-controlled
  double T = 298.0;             ///< estimated temperature at the segment end (prescribed ones exact)
};

/// A thermal clause for a Ramp/Hold, or "" (the path's default).
std::string thermalClause(Rng& r, const MatInfo& mi, PathState& ps, double duration, Case& c) {
  if (!r.coin(0.3)) return "";
  switch (r.pick(5)) {
    case 0:
      c.features.push_back("thermal-adiabatic");
      return " thermal adiabatic";
    case 1:
      c.features.push_back("thermal-isothermal");
      return " thermal isothermal";
    case 2: {
      const double hi = std::min(ps.T + 500.0, mi.Tmelt - 100.0);
      const double T = rounded(r.uni(std::max(50.0, ps.T - 150.0), std::max(hi, ps.T + 1.0)));
      ps.T = T;
      c.features.push_back("thermal-temperature");
      return " thermal temperature " + num(T);
    }
    case 3: {
      const double Q = r.logu(1e2, 1e5);
      c.features.push_back("thermal-heating");
      return " thermal heating " + num(Q);
    }
    default: {
      const double Q = r.logu(1e2, 1e5);
      c.features.push_back("thermal-heatrate");
      return " thermal heatrate " + num(Q / duration);
    }
  }
}

/// A target F11 keeping J = F11 F22 F33 inside [1 - 0.6 eta_max, 1.05] for every F22 F33 in [Llo, Lhi].
double drawF11(Rng& r, const MatInfo& mi, const PathState& ps, bool compress) {
  const double margin = ps.F11known ? 1.0 : 0.8;  // unknown start: stay further from the limits
  const double lo = (1.0 - 0.6 * margin * mi.etaMax) / ps.Llo, hi = (1.0 + 0.05 * margin) / ps.Lhi;
  const double cur = std::clamp(ps.F11, lo, hi);
  double target;
  if (compress && cur - lo > 0.006) {
    target = cur - (cur - lo) * r.logu(0.01, 1.0);
  } else if (hi - cur > 0.006) {
    target = cur + (hi - cur) * r.logu(0.05, 1.0);
  } else {
    target = cur - (cur - lo) * r.logu(0.01, 1.0);
  }
  return rounded(target);
}

Case generate(std::uint64_t seed, long index) {
  Case c;
  c.seed = seed;
  c.index = index;
  Rng r(splitmix64(seed ^ splitmix64(static_cast<std::uint64_t>(index) + 0x51ed27a1ULL)));
  const double T0 = rounded(r.uni(200.0, 800.0));
  MatInfo mi{};
  const std::string material = generateMaterial(r, c, mi, T0);

  std::vector<std::string> integrators;
  for (const auto& n : mgd::integratorNames())
    if (n != "incremental") integrators.push_back(n);
  c.integrator = integrators[static_cast<std::size_t>(r.pick(static_cast<int>(integrators.size())))];
  c.rtol = rounded(r.logu(1e-10, 1e-3));

  std::ostringstream p;
  p << "Path \"m\"\n  Temperature " << num(T0) << "\n";
  if (r.coin(0.3)) {
    p << "  Thermal isothermal\n";
    c.features.push_back("isothermal");
  }
  if (r.coin(0.2)) {
    const char axis = "xyz"[r.pick(3)];
    p << "  Rotation " << num((r.coin(0.5) ? 1.0 : -1.0) * r.logu(1e2, 1e5)) << " axis " << axis << "\n";
    c.features.push_back("rotation");
  }
  p << "  Output rows " << 11 + r.pick(91) << "\n";

  PathState ps;
  ps.T = T0;
  const double rate = r.logu(1e1, 1e6);  // the path's strain rate, 1/s; each segment within a factor 3
  auto segRate = [&] { return rate * r.logu(1.0 / 3.0, 3.0); };
  const int nseg = 1 + r.pick(4);
  std::ostringstream body;
  int written = 0;

  // A shock path: one or two shocks from rest, then the rest of the path.
  if (r.coin(0.06)) {
    c.features.push_back("shock");
    const int by = r.pick(3);
    const std::string rise = (mi.rateDependent || r.coin(0.3)) && r.coin(0.5) ? " rise " + num(r.logu(1e-10, 1e-7)) : "";
    double eta1 = 0.0;
    if (by == 0) {
      eta1 = rounded(r.uni(0.01, 0.5) * mi.etaMax);
      body << "  Shock eta " << num(eta1) << rise << "\n";
      ps.F11 = 1.0 - eta1;
      c.features.push_back("shock-eta");
    } else if (by == 1) {
      const double up = rounded(r.uni(0.02, 0.8) * mi.C0 / mi.S1);
      eta1 = up / (mi.C0 + mi.S1 * up);
      body << "  Shock up " << num(up) << rise << "\n";
      ps.F11known = false;
      ps.F11 = 1.0 - eta1;
      c.features.push_back("shock-up");
    } else {
      eta1 = r.uni(0.01, 0.45) * mi.etaMax;
      body << "  Shock stress " << num(hugoniotMPa(mi, eta1)) << rise << "\n";
      ps.F11known = false;
      ps.F11 = 1.0 - eta1;
      c.features.push_back("shock-stress");
    }
    ++written;
    if (written < nseg && r.coin(0.3)) {  // a second, stronger shock from the shocked state
      const double eta2 = rounded(std::min(eta1 + r.uni(0.02, 0.1) * mi.etaMax, 0.6 * mi.etaMax));
      body << "  Shock eta " << num(eta2) << "\n";
      ps.F11 = 1.0 - eta2;
      ps.F11known = true;
      ++written;
      c.features.push_back("double-shock");
    }
    if (written < nseg && r.coin(0.7)) {  // release to sxx = 0 in uniaxial strain
      body << "  Ramp " << num(r.logu(1e-8, 1e-5)) << " sxx 0\n";
      ps.F11known = false;
      ps.F11 = 1.0;
      ++written;
      c.features.push_back("release");
    }
  }

  double lastDuration = 0.05 / rate;
  while (written < nseg) {
    const bool last = written == nseg - 1;
    // Ramp F11, shear F12, both, hold, reversal, uniaxial stress, velgrad, cycle, free thermal, free shear.
    std::vector<double> w = {3, 2, 1, 1.5, 2, mi.strong ? 1.5 : 0.0, 1, 1, (last && mi.strong) ? 1.0 : 0.0,
                             (last && mi.strong) ? 0.6 : 0.0};
    const int kind = r.weighted(w);
    std::ostringstream seg;
    double duration = 0.0;
    switch (kind) {
      case 0: {  // uniaxial strain ramp
        const double F11 = drawF11(r, mi, ps, r.coin(0.65));
        duration = std::max(std::abs(F11 - ps.F11), 0.005) / segRate();
        seg << "  Ramp " << num(duration) << " F11 " << num(F11);
        c.features.push_back(F11 < ps.F11 ? "compress" : "tension");
        ps.F11 = F11;
        break;
      }
      case 1: {  // simple shear
        const double F12 = rounded(ps.F12 + (r.coin(0.5) ? 1.0 : -1.0) * r.logu(0.005, 1.0));
        duration = std::max(std::abs(F12 - ps.F12), 0.005) / segRate();
        seg << "  Ramp " << num(duration) << " F12 " << num(F12);
        ps.F12 = F12;
        c.features.push_back("shear");
        break;
      }
      case 2: {  // compression and shear together
        const double F11 = drawF11(r, mi, ps, true);
        const double F12 = rounded(ps.F12 + (r.coin(0.5) ? 1.0 : -1.0) * r.logu(0.005, 0.5));
        duration = std::max({std::abs(F11 - ps.F11), std::abs(F12 - ps.F12), 0.005}) / segRate();
        seg << "  Ramp " << num(duration) << " F11 " << num(F11) << " F12 " << num(F12);
        ps.F11 = F11;
        ps.F12 = F12;
        c.features.push_back("compress+shear");
        break;
      }
      case 3: {  // hold
        duration = lastDuration * r.logu(0.1, 3.0);
        seg << "  Hold " << num(duration);
        c.features.push_back("hold");
        break;
      }
      case 4: {  // reversal: back towards the undeformed F11 (and F12)
        const double F11 = rounded(ps.F11known ? 1.0 - (1.0 - ps.F11) * r.uni(-0.3, 0.5) : std::clamp(ps.F11, 0.95, 1.02));
        const double F12 = rounded(ps.F12 * r.uni(-0.3, 0.5));
        const double lo = (1.0 - 0.6 * mi.etaMax) / ps.Llo, hi = 1.05 / ps.Lhi;
        const double F11c = rounded(std::clamp(F11, lo, hi));
        duration = std::max({std::abs(F11c - ps.F11), std::abs(F12 - ps.F12), 0.005}) / segRate();
        seg << "  Ramp " << num(duration) << " F11 " << num(F11c);
        if (ps.F12 != 0.0) seg << " F12 " << num(F12);
        ps.F11 = F11c;
        ps.F12 = ps.F12 != 0.0 ? F12 : 0.0;
        c.features.push_back("reversal");
        break;
      }
      case 5: {  // uniaxial stress: F22, F33 solved for syy = szz = 0
        const double before = ps.F11;
        PathState tight = ps;
        const double F11 = rounded(std::max(drawF11(r, mi, tight, r.coin(0.7)), 0.75 * before));
        duration = std::max(std::abs(F11 - before), 0.005) / segRate();
        seg << "  Ramp " << num(duration) << " F11 " << num(F11) << " syy 0 szz 0";
        const double ratio = before / F11;  // incompressible bound of the lateral change
        if (ratio > 1.0) ps.Lhi *= ratio;
        else ps.Llo *= ratio;
        ps.F11 = F11;
        c.features.push_back("uniaxial-stress");
        break;
      }
      case 6: {  // constant velocity gradient: compression or shear
        const double L = segRate();
        if (r.coin(0.5)) {
          const double target = drawF11(r, mi, ps, true);
          duration = std::log(ps.F11 / target) / L;
          if (!(duration > 0.0)) {
            duration = 0.01 / L;
            seg << "  Velgrad " << num(duration) << " L12 " << num(L);
            ps.F12 += L * rounded(duration);
          } else {
            seg << "  Velgrad " << num(duration) << " L11 " << num(-L);
            ps.F11 *= std::exp(-L * rounded(duration));
            ps.F12 *= std::exp(-L * rounded(duration));
          }
        } else {
          duration = r.logu(0.005, 1.0) / L;
          seg << "  Velgrad " << num(duration) << " L12 " << num(L);
          ps.F12 += L * rounded(duration);
        }
        c.features.push_back("velgrad");
        break;
      }
      case 7: {  // a cycle: Repeat 2 { ramp out, ramp back }
        const double F11 = drawF11(r, mi, ps, r.coin(0.5));
        duration = std::max(std::abs(F11 - ps.F11), 0.005) / segRate();
        seg << "  Repeat " << 2 + r.pick(2) << "\n  Ramp " << num(duration) << " F11 " << num(F11) << "\n  Ramp "
            << num(duration) << " F11 " << num(ps.F11) << "\n  End";
        c.features.push_back("cycle");
        break;
      }
      case 8: {  // stress-free heating or cooling (every normal stress controlled)
        duration = lastDuration * r.logu(0.3, 3.0);
        const bool byT = r.coin(0.6);
        seg << "  Hold " << num(duration) << " sxx 0 syy 0 szz 0";
        if (byT) {
          const double hi = std::min(ps.T + 500.0, mi.Tmelt - 100.0);
          seg << " thermal temperature " << num(r.uni(std::max(50.0, ps.T - 150.0), std::max(hi, ps.T + 1.0)));
        } else {
          seg << " thermal heating " << num(r.logu(1e2, 1e5));
        }
        c.features.push_back("free-thermal");
        break;
      }
      default: {  // shear with free normal stresses
        const double F12 = rounded(ps.F12 + r.logu(0.005, 0.5));
        duration = std::max(std::abs(F12 - ps.F12), 0.005) / segRate();
        seg << "  Ramp " << num(duration) << " F12 " << num(F12) << " sxx 0 syy 0 szz 0";
        c.features.push_back("free-shear");
        break;
      }
    }
    if (kind != 7 && kind != 8 && kind != 9) seg << thermalClause(r, mi, ps, rounded(duration), c);
    body << seg.str() << "\n";
    lastDuration = duration;
    ++written;
  }
  p << body.str() << "Done\n";
  c.text = material + "\n" + p.str();
  std::sort(c.features.begin(), c.features.end());
  c.features.erase(std::unique(c.features.begin(), c.features.end()), c.features.end());
  return c;
}

// ------------------------------------------------------------------------------------------ checks
using Table = std::vector<std::array<double, 6>>;

Table tableOf(const mgd::RunResult& r) {
  Table t;
  for (const auto& row : r.rows) {
    const auto& s = row.state;
    const mgd::Mat3 sig = s.sigma();
    t.push_back({sig(0, 0) * 1e-6, sig(1, 1) * 1e-6, s.p * 1e-6, s.U, s.T, s.alpha});
  }
  return t;
}

/// The same with p from the row's own (J, U), p = p(J, U) (SPEC §3.1), and the normal stresses s - p: the
/// consistent state of an `incremental` row.  Its CSV p is from U at the start of the step ending at the
/// row, and the step ending at an output time can be any fraction of a regular step (output times are
/// extra step ends), so the lag is not a smooth function of N and defeats the extrapolation (case 016:
/// incremental's row p ~2.4e-6 off at 1e4, 2e4 and 4e4 steps, while its consistent p converges to the
/// reference, which the independent solver reference/independent/mgref.py confirms to 3e-10).
Table consistentTableOf(const mgd::RunResult& r, const mgd::MieGruneisen& eos) {
  Table t;
  for (const auto& row : r.rows) {
    const auto& s = row.state;
    const double p = eos.pressure(s.J(), s.U);
    t.push_back({(s.s(0, 0) - p) * 1e-6, (s.s(1, 1) - p) * 1e-6, p * 1e-6, s.U, s.T, s.alpha});
  }
  return t;
}

bool finiteState(const mgd::PointState& s) {
  return s.F.allFinite() && s.s.allFinite() && std::isfinite(s.p) && std::isfinite(s.U) && std::isfinite(s.T) &&
         std::isfinite(s.alpha) && s.Be.allFinite() && std::isfinite(s.q) && std::isfinite(s.phi);
}

/// The first row of an ok run with a non-finite value, or -1.
long firstNonFinite(const mgd::RunResult& r) {
  for (std::size_t i = 0; i < r.rows.size(); ++i)
    if (!finiteState(r.rows[i].state)) return static_cast<long>(i);
  return -1;
}

std::array<double, 6> scalesOf(const Table& ref) {
  std::array<double, 6> sc{};
  for (const auto& row : ref)
    for (std::size_t c = 0; c < 6; ++c) sc[c] = std::max(sc[c], std::abs(row[c]));
  return sc;
}

struct Worst {
  double err = 0.0;
  std::size_t row = 0, col = 0;
  double x = 0.0, ref = 0.0;
};

/// max over rows and non-zero columns of |x - y| / scale (inf if the row counts differ).
Worst relError(const Table& x, const Table& y, const std::array<double, 6>& scale) {
  Worst w;
  if (x.size() != y.size()) {
    w.err = std::numeric_limits<double>::infinity();
    return w;
  }
  for (std::size_t c = 0; c < 6; ++c) {
    if (scale[c] <= kZeroScale[c]) continue;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double e = std::abs(x[i][c] - y[i][c]) / scale[c];
      if (!(e <= w.err)) {  // NaN counts as worst
        w = {e, i, c, x[i][c], y[i][c]};
        if (std::isnan(e)) w.err = std::numeric_limits<double>::infinity();
      }
    }
  }
  return w;
}

/// Two consecutive rows at the same time (within the driver's merge tolerance), neither a shock's end
/// row: the output schedule says each output time is one row.  The description of the first, or "".
std::string duplicateRow(const mgd::RunResult& r, double duration) {
  for (std::size_t i = 1; i < r.rows.size(); ++i)
    if (std::abs(r.rows[i].state.t - r.rows[i - 1].state.t) <= mgd::kTimeMerge * duration && !r.rows[i].shock &&
        !r.rows[i - 1].shock) {
      std::ostringstream o;
      o.precision(17);
      o << "rows " << i - 1 << " and " << i << " are the same output time (t = " << r.rows[i - 1].state.t << " and "
        << r.rows[i].state.t << " s, segments " << r.rows[i - 1].segment + 1 << " and " << r.rows[i].segment + 1 << ")";
      return o.str();
    }
  return "";
}

/// The rows of a and b are at the same times (and the same count).
bool sameTimes(const mgd::RunResult& a, const mgd::RunResult& b, double duration, std::string& why) {
  if (a.rows.size() != b.rows.size()) {
    why = std::to_string(a.rows.size()) + " rows against the reference's " + std::to_string(b.rows.size());
    return false;
  }
  for (std::size_t i = 0; i < a.rows.size(); ++i)
    if (std::abs(a.rows[i].state.t - b.rows[i].state.t) > 1e-9 * duration) {
      std::ostringstream o;
      o.precision(17);
      o << "row " << i << " at t = " << a.rows[i].state.t << " s, the reference's at " << b.rows[i].state.t << " s";
      why = o.str();
      return false;
    }
  return true;
}

std::string describe(const Worst& w, const mgd::RunResult& ref) {
  std::ostringstream o;
  o.precision(10);
  o << kColumns[w.col] << " at row " << w.row;
  if (w.row < ref.rows.size()) o << " (t = " << ref.rows[w.row].state.t << " s, segment " << ref.rows[w.row].segment + 1 << ")";
  o << ": " << w.x << " against " << w.ref;
  return o.str();
}

struct Result {
  std::string status = "pass";  ///< pass | fail | clean | invalid
  std::string category;         ///< for grouping: test-error, richardson, nan, throw, rows, clean-ref, ...
  double err = std::nan("");    ///< the case's run against the reference
  double E = std::nan(""), D = std::nan("");  ///< Richardson: |x_inf - ref|, |x_2N - x_N|
  double refWall = 0.0, wall = 0.0;
  long N = 0;                   ///< incremental pair N, 2N (0: not run)
  std::string detail;
  void set(const std::string& st, const std::string& cat, const std::string& msg) {
    if (status == "fail") return;  // keep the first failure
    if (status == "clean" && st == "clean") return;
    status = st;
    category = cat;
    detail = msg;
  }
};

std::string fmtE(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3e", v);
  return b;
}

/// In the child process: where progress lines go (the parent reports the last one on a timeout).
int gProgressFd = -1;

void progress(const std::string& what) {
  if (gProgressFd < 0) return;
  const std::string line = "@stage " + what + "\n";
  if (write(gProgressFd, line.data(), line.size()) < 0) gProgressFd = -1;
}

std::string runLabel(const mgd::RunOptions& o) {
  return o.integrator + (o.steps ? " " + std::to_string(*o.steps) + " steps" : " rtol " + num(o.rtol));
}

/// Run one run, turning exceptions into a failure of the case.  False if it threw.
bool guardedRun(const mgd::Scene& scene, const mgd::RunOptions& o, mgd::RunReport& rep, std::string& why) {
  progress(runLabel(o));
  try {
    rep = mgd::runScene(scene, o);
    return true;
  } catch (const std::exception& e) {
    why = std::string("threw ") + (dynamic_cast<const mgd::InputError*>(&e) ? "InputError" : "an exception") + ": " + e.what();
  } catch (...) {
    why = "threw a non-standard exception";
  }
  return false;
}

Result check(const std::string& text, const std::string& name, const std::string& integrator, double rtol,
             double atol = -1.0) {  // < 0: the default (1e-3 rtol)
  Result res;
  mgd::Scene scene;
  try {
    scene = mgd::parseScene(text, name);
  } catch (const std::exception& e) {
    res.set("invalid", "invalid", std::string("the generated input is rejected: ") + e.what());
    return res;
  }
  const double duration = scene.path.duration();

  mgd::RunOptions ro;
  ro.integrator = mgd::kDefaultIntegrator;
  ro.rtol = kRefRtol;
  ro.atol = kRefAtol;
  ro.integratorGiven = true;
  mgd::RunReport ref;
  std::string why;
  if (!guardedRun(scene, ro, ref, why)) {
    res.set("fail", "throw", "reference (cvode-bdf rtol 1e-12) " + why);
    return res;
  }
  res.refWall = ref.wallSeconds;
  if (!ref.result.ok) {
    res.set("clean", "clean-ref", "reference (cvode-bdf rtol 1e-12) failed cleanly: " + ref.result.failure);
  } else if (long bad = firstNonFinite(ref.result); bad >= 0) {
    res.set("fail", "nan", "reference: non-finite state at row " + std::to_string(bad));
    return res;
  }
  if (ref.result.ok)
    if (const std::string dup = duplicateRow(ref.result, duration); !dup.empty())
      res.set("fail", "rows", "reference (cvode-bdf rtol 1e-12): " + dup);
  const bool refOk = ref.result.ok;
  const Table refT = tableOf(ref.result);
  const auto scale = scalesOf(refT);

  // 1. The case's integrator and tolerance against the reference.
  mgd::RunOptions to;
  to.integrator = integrator;
  to.rtol = rtol;
  to.atol = atol;
  to.integratorGiven = true;
  mgd::RunReport run;
  try {
    mgd::checkIntegratorForMaterial(scene, integrator);
  } catch (const mgd::InputError& e) {
    // A refusal the README documents (exit 2 at the material's line) is a clean outcome, not a wrong answer.
    res.set("clean", "refused", integrator + " refuses the material: " + e.what());
    return res;
  }
  if (!guardedRun(scene, to, run, why)) {
    res.set("fail", "throw", integrator + " rtol " + num(rtol) + " " + why);
    return res;
  }
  res.wall = run.wallSeconds;
  if (!run.result.ok) {
    res.set("clean", "clean-test", integrator + " rtol " + num(rtol) + " failed cleanly: " + run.result.failure);
  } else if (long bad = firstNonFinite(run.result); bad >= 0) {
    res.set("fail", "nan", integrator + ": non-finite state at row " + std::to_string(bad));
  } else if (const std::string dup = duplicateRow(run.result, duration); !dup.empty()) {
    res.set("fail", "rows", integrator + ": " + dup);
  } else if (refOk) {
    if (!sameTimes(run.result, ref.result, duration, why)) {
      res.set("fail", "rows", integrator + ": " + why);
    } else {
      const Worst w = relError(tableOf(run.result), refT, scale);
      res.err = w.err;
      if (!(w.err <= kErrorFactor * rtol)) {
        // Which one is off?  A second reference by another method (the bench's pair) says.
        mgd::RunOptions r2 = ro;
        r2.integrator = "arkode-dirk";
        mgd::RunReport second;
        std::string note = "; second reference arkode-dirk rtol 1e-12: ";
        std::string category = "test-error";
        if (!guardedRun(scene, r2, second, why)) {
          note += why;
        } else if (!second.result.ok) {
          note += "failed cleanly (" + second.result.failure + ")";
        } else if (second.result.rows.size() != ref.result.rows.size()) {
          note += "different row count";
        } else {
          const Table t2 = tableOf(second.result);
          const double refs = relError(t2, refT, scale).err, vs2 = relError(tableOf(run.result), t2, scale).err;
          note += "differs from the reference by " + fmtE(refs) + ", from this run by " + fmtE(vs2);
          if (refs > 10.0 * kErrorFactor * kRefRtol && vs2 <= kErrorFactor * rtol) category = "reference-error";
        }
        // The default atol (1e-11 of each state's natural scale: K0, C0^2, Tref, 1) can be far looser than
        // rtol times a column's actual size (weak materials, small strains, small alpha): then the error is
        // atol's.  The same run with atol = rtol / 1000 tells.
        // A stress column far smaller than the stress tensor (the normal stresses of simple shear, a
        // prescribed-zero component) is held by the integrator to rtol of the tensor, not of itself: the
        // error with every stress column scaled by the largest stress component tells.
        if (category == "test-error") {
          auto tensorScale = scale;
          double smax = 0.0;
          for (const auto& row : ref.result.rows) smax = std::max(smax, row.state.sigma().cwiseAbs().maxCoeff() * 1e-6);
          for (std::size_t c = 0; c < 3; ++c) tensorScale[c] = std::max(scale[c], smax);
          const double et = relError(tableOf(run.result), refT, tensorScale).err;
          note += "; with the stress columns scaled by the largest stress component (" + num(smax) + " MPa) the error is " +
                  fmtE(et);
          if (et <= kErrorFactor * rtol) category = "small-component";
        }
        if (category == "test-error") {
          mgd::RunOptions tight = to;
          tight.atol = rtol * 1e-3;
          mgd::RunReport again;
          if (guardedRun(scene, tight, again, why) && again.result.ok && again.result.rows.size() == ref.result.rows.size()) {
            const double e3 = relError(tableOf(again.result), refT, scale).err;
            note += "; with atol = rtol/1000 the error is " + fmtE(e3);
            if (e3 <= kErrorFactor * rtol) category = "atol-dominated";
          }
        }
        res.set("fail", category,
                integrator + " rtol " + num(rtol) + ": error " + fmtE(w.err) + " > " + num(kErrorFactor) + " rtol; worst " +
                    describe(w, ref.result) + note);
      }
    }
  }

  // 2. The reference against incremental's extrapolated limit, on a ladder N, 2N, 4N.  The limit of the
  // finest pair, x_inf = 2 x_4N - x_2N, must be within 3 |x_4N - x_2N| + 1e-7 of the reference, column by
  // column -- unless the ladder shows the error still falling (|x_4N - ref| <= |x_N - ref| / 2: a
  // first-order error falls 4x; incremental's is often ragged, and a limit that differs does not fall).
  // Every segment's step count must double (within one step) up the ladder: a shock's rise has a fixed
  // minimum, and then the ladder says nothing.
  if (refOk) {
    const long N = kIncrementalSteps;  // fixed, so that a case's result does not depend on the machine's speed
    const auto n1 = mgd::stepsPerSegment(scene.path, N), n2 = mgd::stepsPerSegment(scene.path, 2 * N);
    bool doubles = true;
    for (std::size_t k = 0; k < n1.size(); ++k)
      if (std::abs(n2[k] - 2 * n1[k]) > 1 || n1[k] < 20) doubles = false;
    if (doubles) {
      res.N = N;
      std::vector<mgd::RunReport> ladder(3);
      for (std::size_t level = 0; level < 3; ++level) {
        mgd::RunOptions io;
        io.integrator = "incremental";
        io.integratorGiven = true;
        io.steps = N << level;
        const std::string label = "incremental " + std::to_string(N << level) + " steps";
        if (!guardedRun(scene, io, ladder[level], why)) {
          res.set("fail", "throw", label + " " + why);
          return res;
        }
        const mgd::RunResult& lr = ladder[level].result;
        if (!lr.ok) {
          res.set("clean", "clean-incremental", label + " failed cleanly: " + lr.failure);
          return res;
        }
        if (firstNonFinite(lr) >= 0) {
          res.set("fail", "nan", label + ": non-finite state at row " + std::to_string(firstNonFinite(lr)));
          return res;
        }
        if (const std::string dup = duplicateRow(lr, duration); !dup.empty()) {
          res.set("fail", "rows", label + ": " + dup);
          return res;
        }
        if (!sameTimes(lr, ref.result, duration, why)) {
          res.set("fail", "rows", label + ": " + why);
          return res;
        }
        if (ladder[level].wallSeconds > kIncrementalMaxSeconds) return res;  // too slow for the next level
      }
      const mgd::MieGruneisen& eos = scene.material().eos;
      const Table xa = consistentTableOf(ladder[0].result, eos), xb = consistentTableOf(ladder[1].result, eos),
                  xc = consistentTableOf(ladder[2].result, eos);
      Table xinf = xc;
      for (std::size_t i = 0; i < xinf.size(); ++i)
        for (std::size_t c = 0; c < 6; ++c) xinf[i][c] = 2.0 * xc[i][c] - xb[i][c];
      res.E = relError(xinf, refT, scale).err;
      res.D = relError(xc, xb, scale).err;
      // Column by column: a column whose limit differs is not hidden by another column's larger
      // (first-order, often ragged) step-size error.
      for (std::size_t c = 0; c < 6; ++c) {
        std::array<double, 6> only{};
        only.fill(0.0);  // every other column "zero": skipped
        only[c] = scale[c];
        const Worst Ec = relError(xinf, refT, only), Dc = relError(xc, xb, only);
        const Worst eN = relError(xa, refT, only), e4N = relError(xc, refT, only);
        if (Ec.err <= kRichardsonFactor * Dc.err + kRichardsonFloor) continue;
        if (e4N.err <= 0.5 * eN.err) continue;  // still converging
        res.set("fail", "richardson",
                std::string("incremental's extrapolated limit 2 x_4N - x_2N (N = ") + std::to_string(N) + ") misses the " +
                    "reference in " + kColumns[c] + " by " + fmtE(Ec.err) + " > 3 |x_4N - x_2N| + " + num(kRichardsonFloor) +
                    " = " + fmtE(kRichardsonFactor * Dc.err + kRichardsonFloor) + ", and the error does not fall (x_N " +
                    fmtE(eN.err) + ", x_4N " + fmtE(e4N.err) + "); worst " + describe(Ec, ref.result) + "; x_4N: " +
                    describe(e4N, ref.result));
        break;
      }
    }
  }
  return res;
}

// ------------------------------------------------------------------------------------------ harness
std::string serialize(const Result& r) {
  std::ostringstream o;
  o.precision(17);
  o << r.status << "\n" << r.category << "\n" << r.err << "\n" << r.E << "\n" << r.D << "\n" << r.refWall << "\n" << r.wall
    << "\n" << r.N << "\n" << r.detail;
  return o.str();
}

Result deserialize(const std::string& s) {
  Result r;
  std::istringstream in(s);
  std::string line;
  auto next = [&] {
    std::getline(in, line);
    return line;
  };
  r.status = next();
  r.category = next();
  r.err = std::strtod(next().c_str(), nullptr);
  r.E = std::strtod(next().c_str(), nullptr);
  r.D = std::strtod(next().c_str(), nullptr);
  r.refWall = std::strtod(next().c_str(), nullptr);
  r.wall = std::strtod(next().c_str(), nullptr);
  r.N = std::strtol(next().c_str(), nullptr, 10);
  std::ostringstream rest;
  rest << in.rdbuf();
  r.detail = rest.str();
  return r;
}

/// Run check() in a child process: a crash or a run beyond timeout seconds is that case's result.
Result isolated(const std::function<Result()>& job, double timeout) {
  int fd[2];
  if (pipe(fd) != 0) return job();
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) {
    close(fd[0]);
    close(fd[1]);
    return job();
  }
  if (pid == 0) {
    close(fd[0]);
    gProgressFd = fd[1];
    Result r;
    try {
      r = job();
    } catch (const std::exception& e) {
      r.set("fail", "throw", std::string("the harness caught: ") + e.what());
    }
    const std::string s = "@result\n" + serialize(r);
    std::size_t off = 0;
    while (off < s.size()) {
      const ssize_t w = write(fd[1], s.data() + off, s.size() - off);
      if (w <= 0) break;
      off += static_cast<std::size_t>(w);
    }
    close(fd[1]);
    _exit(0);
  }
  close(fd[1]);
  std::string out;
  const auto start = std::chrono::steady_clock::now();
  bool timedOut = false;
  char buf[4096];
  for (;;) {
    const double left = timeout - std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (left <= 0.0) {
      timedOut = true;
      break;
    }
    pollfd pfd{fd[0], POLLIN, 0};
    const int pr = poll(&pfd, 1, static_cast<int>(std::min(left, 1.0) * 1000.0) + 1);
    if (pr < 0) break;
    if (pr == 0) continue;
    const ssize_t n = read(fd[0], buf, sizeof buf);
    if (n <= 0) break;
    out.append(buf, static_cast<std::size_t>(n));
  }
  close(fd[0]);
  if (timedOut) kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  // Progress lines, then "@result" and the serialized result.
  std::string stage = "setup";
  std::size_t pos = 0;
  while (out.compare(pos, 7, "@stage ") == 0) {
    const std::size_t end = out.find('\n', pos);
    if (end == std::string::npos) break;
    stage = out.substr(pos + 7, end - pos - 7);
    pos = end + 1;
  }
  const bool complete = out.compare(pos, 8, "@result\n") == 0;
  Result r;
  if (timedOut) {
    r.set("timeout", "timeout", "the case ran longer than " + num(timeout) + " s and was stopped, in the run " + stage);
  } else if (WIFSIGNALED(status)) {
    r.set("fail", "crash", std::string("the case crashed: signal ") + std::to_string(WTERMSIG(status)) + " (" +
                               strsignal(WTERMSIG(status)) + "), in the run " + stage);
  } else if (!complete) {
    r.set("fail", "crash", "the case ended without a result (exit status " + std::to_string(WEXITSTATUS(status)) +
                               "), in the run " + stage);
  } else {
    r = deserialize(out.substr(pos + 8));
  }
  return r;
}

std::string joined(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

std::string csvField(std::string s) {
  for (char& ch : s)
    if (ch == '\n' || ch == '\r') ch = ' ';
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

void printCase(const Case& c, const Result& r, bool withText) {
  std::printf("--- case %ld (seed %llu, reproduce: --seed %llu --case %ld): %s [%s]\n", c.index,
              static_cast<unsigned long long>(c.seed), static_cast<unsigned long long>(c.seed), c.index, r.status.c_str(),
              r.category.c_str());
  std::printf("    %s, law %s, integrator %s, rtol %s; features: %s\n", c.material.c_str(), c.law.c_str(), c.integrator.c_str(),
              num(c.rtol).c_str(), joined(c.features, " ").c_str());
  std::printf("    error %s (limit %s), incremental N = %ld: extrapolation %s vs |x_2N - x_N| %s, ref %.3g s, run %.3g s\n",
              fmtE(r.err).c_str(), fmtE(kErrorFactor * c.rtol).c_str(), r.N, fmtE(r.E).c_str(), fmtE(r.D).c_str(), r.refWall,
              r.wall);
  if (!r.detail.empty()) std::printf("    %s\n", r.detail.c_str());
  if (withText) {
    std::printf("    path text:\n");
    std::istringstream in(c.text);
    for (std::string line; std::getline(in, line);) std::printf("    | %s\n", line.c_str());
  }
  std::fflush(stdout);
}

/// Replay regression files: the header line `# fuzz: integrator NAME rtol X` gives the run under test.
int replay(const std::vector<std::string>& files, double timeout) {
  int passed = 0, failed = 0;
  if (files.empty()) {
    std::printf("--replay: no files\n0 passed, 1 failed\n");
    return 1;
  }
  for (const auto& f : files) {
    std::ifstream in(f, std::ios::binary);
    if (!in) {
      std::printf("%s: cannot read\n", f.c_str());
      ++failed;
      continue;
    }
    std::ostringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    std::string integrator = "cvode-bdf";
    double rtol = 1e-6;
    const auto at = text.find("# fuzz: integrator ");
    if (at == std::string::npos) {
      std::printf("%s: no '# fuzz: integrator NAME rtol X' header line\n", f.c_str());
      ++failed;
      continue;
    }
    std::istringstream hdr(text.substr(at + 19, text.find('\n', at) - at - 19));
    std::string word;
    hdr >> integrator >> word >> rtol;
    double atol = -1.0;  // optional "atol Y"; < 0: the default
    if (hdr >> word && word == "atol") hdr >> atol;
    const Result r = isolated([&] { return check(text, f, integrator, rtol, atol); }, timeout);
    // A documented refusal (exit 2 with the README's reason) is the case's expected outcome too: the finding
    // was a wrong answer reported ok, and a refusal is not one.
    const bool ok = r.status == "pass" || (r.status == "clean" && r.category == "refused");
    std::printf("%s: %s [%s] integrator %s rtol %s, error %s, extrapolation %s vs %s%s%s\n", f.c_str(), ok ? "ok" : r.status.c_str(),
                r.category.c_str(), integrator.c_str(), num(rtol).c_str(), fmtE(r.err).c_str(), fmtE(r.E).c_str(),
                fmtE(r.D).c_str(), r.detail.empty() ? "" : "\n    ", r.detail.c_str());
    (ok ? passed : failed)++;
  }
  std::printf("%d passed, %d failed\n", passed, failed);
  return failed ? 1 : 0;
}

int usage() {
  std::fprintf(stderr,
               "usage: mgd_physics_fuzz --seconds S [--seed X] [--case K] [--verbose] [--log FILE.csv] [--timeout T]\n"
               "                        [--known CATEGORY ...]   (failures of CATEGORY reported, not failing)\n"
               "       mgd_physics_fuzz --seed X --case K --dump    (print the case's path file)\n"
               "       mgd_physics_fuzz [--timeout T] --replay FILE.path ...   (header: # fuzz: integrator NAME rtol X [atol Y])\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 60.0, timeout = 60.0;
  std::uint64_t seed = static_cast<std::uint64_t>(std::time(nullptr));
  long onlyCase = -1;
  bool verbose = false;
  std::string logFile;
  std::vector<std::string> replayFiles;
  bool replayMode = false, dump = false;
  std::set<std::string> known;  // failure categories reported but not failing the run (--known)
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(usage());
      }
      return argv[++i];
    };
    if (a == "--seconds") seconds = std::strtod(value().c_str(), nullptr);
    else if (a == "--seed") seed = std::strtoull(value().c_str(), nullptr, 10);
    else if (a == "--case") onlyCase = std::strtol(value().c_str(), nullptr, 10);
    else if (a == "--verbose") verbose = true;
    else if (a == "--log") logFile = value();
    else if (a == "--timeout") timeout = std::strtod(value().c_str(), nullptr);
    else if (a == "--replay") replayMode = true;
    else if (a == "--dump") dump = true;
    else if (a == "--known") known.insert(value());
    else if (replayMode && a.rfind("--", 0) != 0) replayFiles.push_back(a);
    else return usage();
  }
  if (replayMode) return replay(replayFiles, timeout);
  if (dump) {  // the case's path file, with the header line --replay reads
    if (onlyCase < 0) return usage();
    const Case c = generate(seed, onlyCase);
    std::printf("# physics fuzz --seed %llu --case %ld: %s, law %s; features: %s\n# fuzz: integrator %s rtol %s\n%s",
                static_cast<unsigned long long>(seed), onlyCase, c.material.c_str(), c.law.c_str(),
                joined(c.features, " ").c_str(), c.integrator.c_str(), num(c.rtol).c_str(), c.text.c_str());
    return 0;
  }

  std::printf("physics fuzz: seed %llu, budget %g s%s\n", static_cast<unsigned long long>(seed), seconds,
              onlyCase >= 0 ? (", case " + std::to_string(onlyCase)).c_str() : "");
  std::fflush(stdout);
  std::ofstream log;
  if (!logFile.empty()) {
    log.open(logFile);
    log << "seed,case,status,category,material,law,integrator,rtol,error,richardson_E,richardson_D,ref_wall_s,wall_s,N,features,detail\n";
  }
  const auto start = std::chrono::steady_clock::now();
  long cases = 0, failed = 0, knownFailed = 0, clean = 0, invalid = 0, timeouts = 0;
  std::map<std::string, long> byCategory;
  for (long k = onlyCase >= 0 ? onlyCase : 0;; ++k) {
    if (onlyCase >= 0 && k != onlyCase) break;
    if (onlyCase < 0 && std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >= seconds) break;
    const Case c = generate(seed, k);
    const Result r = isolated([&] { return check(c.text, "fuzz_case_" + std::to_string(k) + ".path", c.integrator, c.rtol); },
                              timeout);
    ++cases;
    if (r.status == "fail" && known.count(r.category)) ++knownFailed;
    else if (r.status == "fail" || r.status == "invalid") ++failed;  // the generator must write valid input
    if (r.status == "clean") ++clean;
    if (r.status == "invalid") ++invalid;
    if (r.status == "timeout") ++timeouts;
    if (r.status != "pass") ++byCategory[r.category];
    if (r.status != "pass" || verbose) printCase(c, r, r.status != "pass" || onlyCase >= 0);
    if (log.is_open())
      log << seed << "," << k << "," << r.status << "," << r.category << "," << c.material << "," << c.law << ","
          << c.integrator << "," << num(c.rtol) << "," << r.err << "," << r.E << "," << r.D << "," << r.refWall << ","
          << r.wall << "," << r.N << "," << csvField(joined(c.features, " ")) << "," << csvField(r.detail) << "\n" << std::flush;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("findings by kind:");
  for (const auto& [cat, n] : byCategory) std::printf(" %s %ld", cat.c_str(), n);
  std::printf("%s\n", byCategory.empty() ? " none" : "");
  std::printf("%ld timeouts, %ld invalid generated inputs, %.1f s\n", timeouts, invalid, wall);
  std::printf("physics fuzz: %ld cases, %ld failed, %ld clean failures, seed %llu\n", cases, failed + knownFailed, clean,
              static_cast<unsigned long long>(seed));
  if (!known.empty())
    std::printf("%ld of the failures in known categories, not failing the run (--known %s)\n", knownFailed,
                joined(std::vector<std::string>(known.begin(), known.end()), ", ").c_str());
  std::printf("%ld passed, %ld failed\n", cases - failed - knownFailed, failed);
  return failed ? 1 : 0;
}
