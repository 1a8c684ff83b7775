#include "mgd/integrate/shock.hpp"

#include <cmath>
#include <sstream>

namespace mgd {

namespace {
constexpr double kJumpTolRel = 1e-13;  ///< secant tolerance on sigma_L1, relative
constexpr double kTargetTolRel = 1e-12;
constexpr int kMaxIterations = 80;
}  // namespace

ShockResult shockJump(const MGEOSModel& model, const SegmentPlan& plan, const RigidRotation& rot, const PointState& s0,
                      double up0, long M, IntegratorStats& stats) {
  const Segment& seg = plan.segment();
  const double rho0 = model.eos().rho0;
  const double t0 = plan.tStart(), t1 = plan.tEnd();
  const Mat3 Fb0 = rot.R(t0).transpose() * s0.F;
  const double J0 = Fb0.determinant();
  const Mat3 sigB0 = rot.R(t0).transpose() * s0.sigma() * rot.R(t0);
  const double sigL0 = -sigB0(0, 0);

  ShockResult out;
  // Run the Rayleigh-line path to J1 assuming the end stress sigL1; returns the material's sigma_L there.
  auto rayleigh = [&](double J1, double sigL1, PointState& end, std::string& why) -> double {
    PointState s = s0, next;
    const double dJ = J0 - J1;
    for (long j = 1; j <= M; ++j) {
      const double w = static_cast<double>(j) / static_cast<double>(M);
      const double tb = t0 + w * (t1 - t0);
      const double Jb = J0 - w * dJ;
      Mat3 Fb = Fb0;
      Fb(0, 0) = Fb0(0, 0) * Jb / J0;  // uniaxial strain along x: J is linear in F11
      ThermalStep th;
      const double c = J0 - Jb;        // U on the Rayleigh line sigma_R(J), linear in J
      th.Uend = s0.U + (sigL0 * c + 0.5 * (sigL1 - sigL0) * c * c / dJ) / rho0;
      const StepStatus st = model.incrementalStep(s, rot.R(tb) * Fb, tb - s.t, th, next);
      ++stats.rhsEvals;
      if (!st.ok()) {
        why = st.message;
        return std::nan("");
      }
      s = next;
      s.t = tb;
    }
    s.p = model.eos().pressure(s.J(), s.U);  // the jump's end state is an equilibrium state: p = p(J1, U1)
    end = s;
    const Mat3 R1 = rot.R(t1);
    return -(R1.transpose() * s.sigma() * R1)(0, 0);
  };

  // The same path without added heat (adiabatic ramp): its end stress starts the iteration.  The
  // Rayleigh chord of a convex stress-volume curve lies above it, so the heat added is >= 0.
  auto adiabaticRamp = [&](double J1, std::string& why) -> double {
    PointState s = s0, next;
    for (long j = 1; j <= M; ++j) {
      const double w = static_cast<double>(j) / static_cast<double>(M);
      const double tb = t0 + w * (t1 - t0);
      Mat3 Fb = Fb0;
      Fb(0, 0) = Fb0(0, 0) * (J0 - w * (J0 - J1)) / J0;
      const StepStatus st = model.incrementalStep(s, rot.R(tb) * Fb, tb - s.t, ThermalStep{}, next);
      ++stats.rhsEvals;
      if (!st.ok()) {
        why = st.message;
        return std::nan("");
      }
      s = next;
      s.t = tb;
    }
    const Mat3 R1 = rot.R(t1);
    return -(R1.transpose() * s.sigma() * R1)(0, 0);
  };

  // Solve sigma_L1 = sigma_L(end state) for a given J1: one fixed-point step from the adiabatic-ramp
  // stress (the map is increasing: more Rayleigh energy, more pressure), then secant steps.
  auto jump = [&](double J1, PointState& end, double& sigL1, std::string& why) -> bool {
    double xa = adiabaticRamp(J1, why);
    if (!std::isfinite(xa)) return false;
    double ga = rayleigh(J1, xa, end, why) - xa;
    if (!std::isfinite(ga)) return false;
    double xb = xa + ga;
    for (int it = 0; it < kMaxIterations; ++it) {
      const double gb = rayleigh(J1, xb, end, why) - xb;
      if (!std::isfinite(gb)) return false;
      if (std::abs(gb) <= kJumpTolRel * std::abs(xb) + 1e-6) {
        sigL1 = xb;
        return true;
      }
      const double xn = gb == ga ? xb + gb : xb - gb * (xb - xa) / (gb - ga);
      xa = xb;
      ga = gb;
      xb = xn;
    }
    why = "the Rayleigh-line iteration for the shocked stress did not converge";
    return false;
  };

  auto finish = [&](double J1, const PointState& end, double sigL1) {
    const double UL = std::sqrt((sigL1 - sigL0) / (rho0 * (J0 - J1)));
    out.state = end;
    out.up = up0 + UL * (J0 - J1);
    out.Us = up0 + UL * J0;
    return out;
  };
  auto failed = [&](const std::string& why) {
    out.ok = false;
    out.message = "shock: " + why;
    return out;
  };

  const double etaMax = model.eos().etaMax();
  PointState end;
  double sigL1 = 0.0;
  std::string why;
  if (seg.shockBy == ShockTarget::Eta) {
    const double J1 = 1.0 - seg.shockValue;
    if (!(J1 < J0)) return failed("the target eta does not compress beyond the current state");
    if (!jump(J1, end, sigL1, why)) return failed(why);
    if (!(sigL1 > sigL0)) return failed("the longitudinal stress does not rise across the jump");
    return finish(J1, end, sigL1);
  }
  // Velocity or stress target: find J1 in (Jlo, J0) by bisection with secant steps (regula falsi, Illinois).
  auto measure = [&](double J1, PointState& e, double& sL) -> double {
    if (!jump(J1, e, sL, why)) return std::nan("");
    if (seg.shockBy == ShockTarget::LongitudinalStress) return sL - seg.shockValue;
    const double UL = std::sqrt(std::max(0.0, (sL - sigL0) / (rho0 * (J0 - J1))));
    return up0 + UL * (J0 - J1) - seg.shockValue;
  };
  const double current = seg.shockBy == ShockTarget::LongitudinalStress ? sigL0 : up0;
  if (!(seg.shockValue > current))
    return failed("the target must exceed the current " +
                  std::string(seg.shockBy == ShockTarget::LongitudinalStress ? "longitudinal stress" : "particle velocity"));
  double Jhi = J0 * (1.0 - 1e-9), Jlo = std::max(1.0 - 0.999 * etaMax, 1e-3);
  if (!(Jlo < Jhi)) return failed("no compression range left before the compression limit");
  double fhi = measure(Jhi, end, sigL1), flo = measure(Jlo, end, sigL1);
  if (!std::isfinite(fhi) || !std::isfinite(flo)) return failed(why);
  if (flo < 0.0) {
    std::ostringstream o;
    o << "the target is beyond what the material reaches before the compression limit (eta = " << 1.0 - Jlo << ")";
    return failed(o.str());
  }
  int side = 0;
  for (int it = 0; it < 200; ++it) {
    const double J = (Jlo * fhi - Jhi * flo) / (fhi - flo);
    const double f = measure(J, end, sigL1);
    if (!std::isfinite(f)) return failed(why);
    if (std::abs(f) <= kTargetTolRel * std::abs(seg.shockValue) || Jhi - Jlo <= 1e-15) return finish(J, end, sigL1);
    if (f > 0.0) {  // too strong: J too small
      Jlo = J;
      flo = f;
      if (side == -1) fhi *= 0.5;
      side = -1;
    } else {
      Jhi = J;
      fhi = f;
      if (side == 1) flo *= 0.5;
      side = 1;
    }
  }
  return failed("the search for the shocked volume did not converge");
}

}  // namespace mgd
