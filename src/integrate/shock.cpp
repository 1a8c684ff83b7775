#include "mgd/integrate/shock.hpp"

#include <cmath>
#include <limits>
#include <sstream>

namespace mgd {

namespace {
/// Secant tolerance on sigma_L1 (relative).  The rise's deviator carries the integrator's error, so
/// the iteration may stall above it; it then accepts its best iterate if within kJumpAcceptRel.  The
/// Rankine-Hugoniot conditions hold to round-off either way: the end state is closed exactly (below).
constexpr double kJumpTolRel = 1e-12;
constexpr double kJumpAcceptRel = 1e-7;
/// Tolerance on the target (relative).  With an error-controlled rise the measured velocity or stress
/// carries the integrator's error, so the search also stops when the bracket stops shrinking and
/// accepts a result within kTargetAcceptRel.
constexpr double kTargetTolRel = 1e-12;
constexpr double kTargetAcceptRel = 1e-8;
constexpr int kMaxIterations = 80;
}  // namespace

RiseRunner incrementalRise(const MGEOSModel& model, const SegmentPlan& plan, const RigidRotation& rot,
                           const PointState& s0, long M, IntegratorStats& stats) {
  return [&model, &plan, &rot, s0, M, &stats](double J1, const std::optional<RayleighLine>& line, PointState& end,
                                               std::string& why) {
    const double rho0 = model.eos().rho0;
    const double t0 = plan.tStart(), t1 = plan.tEnd();
    const Mat3 Fb0 = rot.R(t0).transpose() * s0.F;
    const double J0 = Fb0.determinant();
    PointState s = s0, next;
    for (long j = 1; j <= M; ++j) {
      const double w = static_cast<double>(j) / static_cast<double>(M);
      const double tb = t0 + w * (t1 - t0);
      const double Jb = J0 - w * (J0 - J1);
      Mat3 Fb = Fb0;
      Fb(0, 0) = Fb0(0, 0) * Jb / J0;  // uniaxial strain along x: J is linear in F11
      ThermalStep th;
      if (line) {  // U on the Rayleigh line: U - U0 = integral of sigma_R d(-J) / rho0
        const double c = J0 - Jb;
        th.Uend = s0.U + (line->sigL0 * c + 0.5 * (line->sigL1 - line->sigL0) * c * c / (J0 - J1)) / rho0;
      }
      const StepStatus st = model.incrementalStep(s, rot.R(tb) * Fb, tb - s.t, th, next);
      ++stats.rhsEvals;
      if (!st.ok()) {
        why = st.message;
        return false;
      }
      s = next;
      s.t = tb;
    }
    s.p = model.eos().pressure(s.J(), s.U);  // the jump's end state is an equilibrium state: p = p(J1, U1)
    end = s;
    return true;
  };
}

ShockResult shockJump(const MGEOSModel& model, const SegmentPlan& plan, const RigidRotation& rot, const PointState& s0,
                      double up0, const RiseRunner& rise) {
  const Segment& seg = plan.segment();
  const double rho0 = model.eos().rho0;
  const double t0 = plan.tStart(), t1 = plan.tEnd();
  const Mat3 Fb0 = rot.R(t0).transpose() * s0.F;
  const double J0 = Fb0.determinant();
  const Mat3 sigB0 = rot.R(t0).transpose() * s0.sigma() * rot.R(t0);
  const double sigL0 = -sigB0(0, 0);
  const Mat3 R1 = rot.R(t1);
  auto longitudinal = [&](const PointState& s) { return -(R1.transpose() * s.sigma() * R1)(0, 0); };

  ShockResult out;
  // Solve sigma_L1 = sigma_L(end state) for a given J1: start from the adiabatic ramp's end stress
  // (the Rayleigh chord of a convex stress-volume curve lies above it, so the heat added is >= 0),
  // one fixed-point step (the map is increasing: more Rayleigh energy, more pressure), then secant.
  // Solutions found so far (J1, sigma_L1): the search for J1 calls jump() repeatedly, and from the
  // second call on the first guess is extrapolated from them, saving most of the rise integrations.
  std::vector<std::pair<double, double>> solved;
  auto jump = [&](double J1, PointState& end, double& sigL1, std::string& why) -> bool {
    double xa = 0.0, ga = 0.0;
    bool started = false;
    if (!solved.empty()) {
      const auto& [Ja, sa] = solved.back();
      xa = solved.size() == 1 ? sigL0 + (sa - sigL0) * (J0 - J1) / (J0 - Ja)
                              : sa + (sa - solved[solved.size() - 2].second) / (Ja - solved[solved.size() - 2].first) * (J1 - Ja);
      std::string ignored;
      if (xa > sigL0 && rise(J1, RayleighLine{J0, J1, sigL0, xa}, end, ignored)) {
        ga = longitudinal(end) - xa;
        started = true;
      }
    }
    if (!started) {
      if (!rise(J1, std::nullopt, end, why)) return false;
      xa = longitudinal(end);
      if (!rise(J1, RayleighLine{J0, J1, sigL0, xa}, end, why)) return false;
      ga = longitudinal(end) - xa;
    }
    double xb = xa + ga;
    double best = xa, bestG = ga;
    PointState bestEnd = end;
    for (int it = 0; it < kMaxIterations; ++it) {
      if (!rise(J1, RayleighLine{J0, J1, sigL0, xb}, end, why)) return false;
      const double gb = longitudinal(end) - xb;
      if (std::abs(gb) < std::abs(bestG)) {
        best = xb;
        bestG = gb;
        bestEnd = end;
      }
      if (std::abs(gb) <= kJumpTolRel * std::abs(xb) + 1e-6) break;
      if (gb == ga) break;
      if (it >= 3 && std::abs(gb) > 0.5 * std::abs(bestG) && std::abs(bestG) <= kJumpAcceptRel * std::abs(best))
        break;  // stalled at the rise's noise level
      const double xn = xb - gb * (xb - xa) / (gb - ga);
      xa = xb;
      ga = gb;
      xb = xn;
    }
    if (!(std::abs(bestG) <= kJumpAcceptRel * std::abs(best) + 1e-6)) {
      why = "the Rayleigh-line iteration for the shocked stress did not converge";
      return false;
    }
    // Close the jump exactly: with the rise's deviator s and J1, the energy condition
    // U1 = U0 + (sigL0 + sigL1)(J0 - J1)/(2 rho0) and sigL1 = -s_xx + p(J1, U1) are linear in U1.
    const MieGruneisen& e = model.eos();
    end = bestEnd;
    const Mat3 sB = R1.transpose() * end.s * R1;
    const double dJ = J0 - J1;
    const double U1 = (s0.U + 0.5 * (sigL0 - sB(0, 0) + e.coldPressure(J1)) * dJ / rho0) /
                      (1.0 - 0.5 * e.gamma0 * dJ);
    end.T += (U1 - end.U) / model.spec().Cv;  // the (tiny) energy correction enters as heat
    end.q += U1 - end.U;
    end.U = U1;
    end.p = e.pressure(J1, U1);
    sigL1 = longitudinal(end);
    solved.emplace_back(J1, sigL1);
    return true;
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
  // Bracket J1 around the hydrodynamic estimate (Us = C0 + S1 up relative to the state ahead, or
  // P_H(eta) = target - sigma_L0), widening geometrically; extreme compressions are never visited.
  const double Jmin = std::max(1.0 - 0.999 * etaMax, 1e-3);
  if (!(Jmin < J0)) return failed("no compression range left before the compression limit");
  const MieGruneisen& e = model.eos();
  double etaRel = 0.0;
  if (seg.shockBy == ShockTarget::ParticleVelocity) {
    const double dup = seg.shockValue - up0;
    etaRel = dup / (e.C0 + e.S1 * dup);
  } else {
    double lo = 0.0, hi = std::min(0.999 * etaMax, 0.999);
    for (int it = 0; it < 100; ++it) {
      const double mid = 0.5 * (lo + hi);
      (e.hugoniotPressure(mid) < seg.shockValue - sigL0 ? lo : hi) = mid;
    }
    etaRel = 0.5 * (lo + hi);
  }
  double Jest = std::clamp(J0 * (1.0 - etaRel), Jmin, J0 * (1.0 - 1e-9));
  double fest = measure(Jest, end, sigL1);
  if (!std::isfinite(fest)) return failed(why);
  double Jhi = J0, fhi = -std::abs(seg.shockValue - current), Jlo = Jmin, flo = 0.0;  // f(J0) < 0: no jump
  (fest > 0.0 ? Jlo : Jhi) = Jest;
  (fest > 0.0 ? flo : fhi) = fest;
  double width = 0.1 * (J0 - Jest) + 1e-9;
  for (int it = 0; (fest > 0.0 ? fhi >= 0.0 : flo <= 0.0) && it < 60; ++it, width *= 2.0) {
    if (fest > 0.0) {  // too strong: try less compression
      const double J = std::min(J0 * (1.0 - 1e-12), Jest + width);
      const double f = measure(J, end, sigL1);
      if (!std::isfinite(f)) return failed(why);
      if (f > 0.0) { Jlo = J; flo = f; } else { Jhi = J; fhi = f; break; }
    } else {           // too weak: more compression, not beyond the limit
      const double J = std::max(Jmin, Jest - width);
      const double f = measure(J, end, sigL1);
      if (!std::isfinite(f)) return failed(why);
      if (f < 0.0) { Jhi = J; fhi = f; } else { Jlo = J; flo = f; break; }
      if (J == Jmin) break;
    }
  }
  if (flo <= 0.0) {
    std::ostringstream o;
    o << "the target is beyond what the material reaches before the compression limit (eta = " << 1.0 - Jmin << ")";
    return failed(o.str());
  }
  int side = 0;
  double bestJ = 0.0, bestF = std::numeric_limits<double>::infinity(), bestSig = 0.0;
  PointState bestEnd;
  int stalled = 0;
  for (int it = 0; it < 200; ++it) {
    const double J = (Jlo * fhi - Jhi * flo) / (fhi - flo);
    const double f = measure(J, end, sigL1);
    if (!std::isfinite(f)) return failed(why);
    if (std::abs(f) < std::abs(bestF)) {
      bestJ = J, bestF = f, bestSig = sigL1, bestEnd = end;
      stalled = 0;
    } else {
      ++stalled;
    }
    if (std::abs(f) <= kTargetTolRel * std::abs(seg.shockValue) || Jhi - Jlo <= 1e-15) return finish(J, end, sigL1);
    if (stalled >= 4 && std::abs(bestF) <= kTargetAcceptRel * std::abs(seg.shockValue))
      return finish(bestJ, bestEnd, bestSig);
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
  if (std::abs(bestF) <= kTargetAcceptRel * std::abs(seg.shockValue)) return finish(bestJ, bestEnd, bestSig);
  return failed("the search for the shocked volume did not converge");
}

}  // namespace mgd
