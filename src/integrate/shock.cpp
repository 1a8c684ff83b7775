#include "mgd/integrate/shock.hpp"

#include <cmath>
#include <cstdio>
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
/// carries the integrator's error, so the search also stops after two trials that do not improve on
/// the best and accepts it if within kTargetAcceptRel.
constexpr double kTargetTolRel = 1e-12;
constexpr double kTargetAcceptRel = 1e-8;
constexpr int kMaxIterations = 80;
/// The search for J1 ends without a last rise when the secant's J1 is this close (squared, relative to the
/// compression) to its two trials: the interpolated end state is then off by about this (below).
constexpr double kInterpolateDistance2 = 1e-12;
}  // namespace

RiseRunner incrementalRise(const MGEOSModel& model, const RigidRotation& rot, long M, IntegratorStats& stats) {
  return [&model, &rot, M, &stats](const PointState& s0, double t0, double t1, double J1,
                                   const std::optional<RayleighLine>& line, PointState& end, std::string& why) {
    const double rho0 = model.eos().rho0;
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
      if (line) th.Uend = s0.U + line->energyGain(Jb, rho0);  // U on the Rayleigh line (PathConstraints)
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

double hydroEtaEstimate(const MieGruneisen& e, ShockTarget by, double value, double J0, double sigL0, double up0) {
  if (by == ShockTarget::Eta) return std::max(1e-12, (J0 - (1.0 - value)) / J0);
  if (by == ShockTarget::ParticleVelocity) {
    const double dup = std::max(value - up0, 0.0);
    return dup / (e.C0 + e.S1 * dup);
  }
  double lo = 0.0, hi = std::min(0.999 * e.etaMax(), 0.999);
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (lo + hi);
    (e.hugoniotPressure(mid) < value - sigL0 ? lo : hi) = mid;
  }
  return std::max(1e-12, 0.5 * (lo + hi));
}

/// The energy behind a jump from (J0, sigma_L0, U0) to J1, sxx the deviator's xx component there (path frame):
/// U1 = U0 + (sigma_L0 + sigma_L1)(J0 - J1)/(2 rho0) with sigma_L1 = -sxx + p(J1, U1) and p = p_c(J) + rho0 gamma0 U
/// (mie_gruneisen.hpp) is linear in U1.
double jumpEnergy(const MieGruneisen& e, double J0, double sigL0, double U0, double J1, double sxx) {
  const double dJ = J0 - J1;
  return (U0 + 0.5 * (sigL0 - sxx + e.coldPressure(J1)) * dJ / e.rho0) / (1.0 - 0.5 * e.gamma0 * dJ);
}

namespace {

struct Target {
  ShockTarget by = ShockTarget::Eta;
  double value = 0.0;
};

/// What one wave's jump from s0 (particle velocity up0) over [t0, t1] refers to: the state ahead's J0 and
/// sigma_L0 in the path frame, and the frame R(t1) at the end of the rise.
struct JumpFrame {
  JumpFrame(const MGEOSModel& m, const RigidRotation& rot, const PointState& ahead, double upAhead, double t0, double t1)
      : model(m), s0(ahead), up0(upAhead), rho0(m.eos().rho0), R1(rot.R(t1)) {
    const Mat3 R0 = rot.R(t0);
    J0 = (R0.transpose() * s0.F).determinant();
    sigL0 = -(R0.transpose() * s0.sigma() * R0)(0, 0);
  }
  double longitudinal(const PointState& s) const { return -(R1.transpose() * s.sigma() * R1)(0, 0); }
  /// Close the jump exactly: with the rise's deviator s and J1, the energy condition
  /// U1 = U0 + (sigL0 + sigL1)(J0 - J1)/(2 rho0) and sigL1 = -s_xx + p(J1, U1) are linear in U1.
  /// Returns sigma_L1.
  double close(double J1, PointState& end) const {
    const MieGruneisen& e = model.eos();
    const Mat3 sB = R1.transpose() * end.s * R1;
    const double U1 = jumpEnergy(e, J0, sigL0, s0.U, J1, sB(0, 0));
    // The Hugoniot's energy beyond the rise's work: the shock's irreversible heating (17-23 % of the jump's
    // energy on copper_shock_release, README "The CSV", q_J_kg), booked as heat so that U = work + q.
    end.T += (U1 - end.U) / model.spec().Cv;
    end.q += U1 - end.U;
    end.U = U1;
    end.p = e.pressure(J1, U1);
    return longitudinal(end);
  }
  /// The Lagrangian speed of the jump to (J1, sigma_L1) (mass and momentum, SPEC §3.6).
  double UL(double J1, double sigL1) const { return std::sqrt(std::max(0.0, (sigL1 - sigL0) / (rho0 * (J0 - J1)))); }
  /// Us and up behind the jump to (J1, sigma_L1) into `r`.
  void speeds(double J1, double sigL1, double& Us, double& up) const {
    const double u = UL(J1, sigL1);
    up = up0 + u * (J0 - J1);
    Us = up0 + u * J0;
  }
  /// The end stress of the Rayleigh line a velocity or stress target gives at J1: the target itself, or
  /// sigma_L1 = sigma_L0 + rho0 (up_target - up0)^2 / (J0 - J1) (mass and momentum).
  double lineEnd(ShockTarget by, double value, double J1) const {
    const double dup = value - up0;
    return by == ShockTarget::LongitudinalStress ? value : sigL0 + rho0 * dup * dup / (J0 - J1);
  }
  /// The residual of a velocity or stress target at the closed end (J1, sigma_L1).
  double targetResidual(ShockTarget by, double value, double J1, double sigL1) const {
    return by == ShockTarget::LongitudinalStress ? sigL1 - value : up0 + UL(J1, sigL1) * (J0 - J1) - value;
  }
  const MGEOSModel& model;
  const PointState& s0;
  double up0, rho0, J0 = 1.0, sigL0 = 0.0;
  Mat3 R1;
};

/// One Rankine-Hugoniot jump from s0 (particle velocity up0) over [t0, t1] to the target.
/// guessJ: a first trial for J1 (velocity and stress targets; else the hydrodynamic estimate).
ShockResult singleJump(const MGEOSModel& model, const Target& target, const RigidRotation& rot, const PointState& s0,
                       double up0, double t0, double t1, const RiseRunner& riseFrom,
                       std::optional<double> guessJ = std::nullopt) {
  auto rise = [&](double J1, const std::optional<RayleighLine>& line, PointState& end, std::string& why) {
    return riseFrom(s0, t0, t1, J1, line, end, why);
  };
  struct {
    ShockTarget shockBy;
    double shockValue;
  } seg{target.by, target.value};
  const JumpFrame frame(model, rot, s0, up0, t0, t1);
  const double J0 = frame.J0, sigL0 = frame.sigL0;
  const Mat3 Fb0 = rot.R(t0).transpose() * s0.F;
  const Mat3 R1 = frame.R1;
  auto longitudinal = [&](const PointState& s) { return frame.longitudinal(s); };
  auto close = [&](double J1, PointState& end) { return frame.close(J1, end); };

  ShockResult out;
  // Solve sigma_L1 = sigma_L(end state) for a given J1: start from the adiabatic ramp's end stress
  // (the Rayleigh chord of a convex stress-volume curve lies above it, so the heat added is >= 0),
  // one fixed-point step (the map is increasing: more Rayleigh energy, more pressure), then secant.
  // Solutions found so far (J1, sigma_L1): when jump() is called again (a velocity or stress target's
  // fallback, below), the first guess is extrapolated from them, saving most of the rise integrations.
  std::vector<std::pair<double, double>> solved;
  // The end state at J1 = Ja + w (Jb - Ja) from the closed end states a and b at Ja and Jb: a + w (b - a)
  // for every history component; F the uniaxial strain to J1 (as the rise makes it), Be_bar back to det 1.
  auto interpolatedEnd = [&](const PointState& a, const PointState& b, double w, double J1) {
    PointState m = a;
    auto lerp = [w](const auto& x, const auto& y) { return x + w * (y - x); };
    m.s = lerp(a.s, b.s);
    m.U = lerp(a.U, b.U);
    m.T = lerp(a.T, b.T);
    m.alpha = lerp(a.alpha, b.alpha);
    m.alphaRate = lerp(a.alphaRate, b.alphaRate);
    m.plasticStrain = lerp(a.plasticStrain, b.plasticStrain);
    m.phi = lerp(a.phi, b.phi);
    m.q = lerp(a.q, b.q);
    m.pendingHeatK = lerp(a.pendingHeatK, b.pendingHeatK);
    m.Be = lerp(a.Be, b.Be);
    m.Be /= std::cbrt(m.Be.determinant());
    Mat3 Fb = Fb0;
    Fb(0, 0) = Fb0(0, 0) * J1 / J0;
    m.F = R1 * Fb;
    return m;
  };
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
    end = bestEnd;
    sigL1 = close(J1, end);
    solved.emplace_back(J1, sigL1);
    return true;
  };

  auto finish = [&](double J1, const PointState& end, double sigL1) {
    out.state = end;
    frame.speeds(J1, sigL1, out.Us, out.up);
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
  // Velocity or stress target: the target gives the end stress of the Rayleigh line for each trial J1,
  // sigma_L1 = the target, or sigma_L1 = sigma_L0 + rho0 (up_target - up0)^2 / (J0 - J1) (mass and
  // momentum), so one rise on that line and the exact closure measure the target's residual: at its root
  // the closed end stress is the line's, the jump's condition and the target hold together (one rise per
  // trial instead of the secant on sigma_L1 inside each trial).  A trial whose line the rise cannot follow
  // (far from the root: the line's heat drives T to 0 or the rise fails) falls back to that secant.
  auto measure = [&](double J1, PointState& e, double& sL) -> double {
    std::string ignored;
    const double sR = frame.lineEnd(seg.shockBy, seg.shockValue, J1);
    bool measured = false;
    if (sR > sigL0 && std::isfinite(sR) && rise(J1, RayleighLine{J0, J1, sigL0, sR}, e, ignored)) {
      sL = close(J1, e);
      measured = sL > sigL0;
    }
    if (!measured && !jump(J1, e, sL, why)) return std::nan("");
    return frame.targetResidual(seg.shockBy, seg.shockValue, J1, sL);
  };
  const double current = seg.shockBy == ShockTarget::LongitudinalStress ? sigL0 : up0;
  if (!(seg.shockValue > current))
    return failed("the target must exceed the current " +
                  std::string(seg.shockBy == ShockTarget::LongitudinalStress ? "longitudinal stress" : "particle velocity"));
  const double Jmin = std::max(1.0 - 0.999 * etaMax, 1e-3);
  if (!(Jmin < J0)) return failed("no compression range left before the compression limit");
  const double Jtop = J0 * (1.0 - 1e-12);  // the least compression tried
  // The first trial: the caller's guess, else the hydrodynamic Hugoniot relative to the state ahead
  // (Us = C0 + S1 up, or P_H(eta) = target - sigma_L0); the second: a Newton step with that Hugoniot's slope.
  const MieGruneisen& e = model.eos();
  auto hydroTarget = [&](double J) {  // the target quantity on that Hugoniot at J
    const double eta = 1.0 - J / J0;
    return seg.shockBy == ShockTarget::ParticleVelocity ? up0 + e.C0 * eta / (1.0 - e.S1 * eta)
                                                        : sigL0 + e.hugoniotPressure(eta);
  };
  const double etaRel = hydroEtaEstimate(e, seg.shockBy, seg.shockValue, J0, sigL0, up0);
  double J = std::clamp(guessJ ? *guessJ : J0 * (1.0 - etaRel), Jmin, Jtop);
  // Secant steps kept inside the bracket (Dekker): f > 0 (too strong) bounds J from below, f < 0 from
  // above (f(J0) < 0: no jump); a step that leaves the half of the bracket next to the last trial bisects.
  double Jlo = Jmin, Jhi = J0;
  bool haveLo = false;
  double Jprev = 0.0, fprev = 0.0;
  bool havePrev = false;
  PointState endPrev;
  double bestJ = 0.0, bestF = std::numeric_limits<double>::infinity(), bestSig = 0.0;
  PointState bestEnd;
  int stalled = 0;
  for (int it = 0; it < 200; ++it) {
    const double f = measure(J, end, sigL1);
    if (!std::isfinite(f)) return failed(why);
    if (std::abs(f) < std::abs(bestF)) {
      bestJ = J, bestF = f, bestSig = sigL1, bestEnd = end;
      stalled = 0;
    } else {
      ++stalled;
    }
    if (f > 0.0) {
      Jlo = J;
      haveLo = true;
    } else {
      Jhi = J;
    }
    if (std::abs(f) <= kTargetTolRel * std::abs(seg.shockValue) || (haveLo && Jhi - Jlo <= 1e-15))
      return finish(J, end, sigL1);
    if (stalled >= 2 && std::abs(bestF) <= kTargetAcceptRel * std::abs(seg.shockValue))
      return finish(bestJ, bestEnd, bestSig);  // at the rise's noise level
    if (!haveLo && J <= Jmin) break;            // still too weak at the compression limit
    double slope = 0.0;
    const bool secant = havePrev && J != Jprev && (f - fprev) / (J - Jprev) < 0.0;
    if (secant) slope = (f - fprev) / (J - Jprev);
    else slope = (hydroTarget(J * (1.0 + 1e-7)) - hydroTarget(J * (1.0 - 1e-7))) / (2e-7 * J);
    double Jn = slope < 0.0 ? J - f / slope : 0.5 * (Jlo + Jhi);
    if (haveLo) {
      const double mid = 0.5 * (Jlo + Jhi);
      if (!(Jn > std::min(J, mid) && Jn < std::max(J, mid))) Jn = mid;
    } else {
      Jn = std::clamp(Jn, Jmin, std::min(Jtop, Jhi));
      if (Jn >= Jhi) Jn = 0.5 * (Jmin + Jhi);
    }
    // The last step without a rise: when the secant's J1 is close to both trials (the product of its
    // distances from them, in units of the compression, below kInterpolateDistance2), the closed end
    // state there is the two trials' interpolated linearly (its error is of that product's order),
    // closed exactly and accepted if it meets the target.
    const double c = J0 - Jn;
    if (secant && std::abs((Jn - J) * (Jn - Jprev)) <= kInterpolateDistance2 * c * c) {
      PointState mid = interpolatedEnd(end, endPrev, (Jn - J) / (Jprev - J), Jn);
      const double sL = close(Jn, mid);
      const double fn = frame.targetResidual(seg.shockBy, seg.shockValue, Jn, sL);
      if (std::abs(fn) <= kTargetTolRel * std::abs(seg.shockValue)) return finish(Jn, mid, sL);
    }
    Jprev = J;
    fprev = f;
    endPrev = end;
    havePrev = true;
    J = Jn;
  }
  if (!haveLo) {
    std::ostringstream o;
    o << "the target is beyond what the material reaches before the compression limit (eta = " << 1.0 - Jmin << ")";
    return failed(o.str());
  }
  if (std::abs(bestF) <= kTargetAcceptRel * std::abs(seg.shockValue)) return finish(bestJ, bestEnd, bestSig);
  return failed("the search for the shocked volume did not converge");
}

/// The same material state seen at time t instead of state.t (a rigid rotation of the path frame).
PointState movedTo(const PointState& s, const RigidRotation& rot, double t) {
  PointState m = s;
  const Mat3 Q = rot.R(t) * rot.R(s.t).transpose();
  m.F = Q * s.F;
  m.s = Q * s.s * Q.transpose();
  m.plasticStrain = Q * s.plasticStrain * Q.transpose();
  m.Be = Q * s.Be * Q.transpose();
  m.t = t;
  return m;
}

double longitudinalStress(const RigidRotation& rot, const PointState& s) {
  const Mat3 R = rot.R(s.t);
  return -(R.transpose() * s.sigma() * R)(0, 0);
}

double baseJ(const RigidRotation& rot, const PointState& s) { return (rot.R(s.t).transpose() * s.F).determinant(); }

}  // namespace

bool isAlgebraicJump(const MGEOSModel& model, const PointState& ahead) {
  return !model.deviatoricActive() && ahead.s == Mat3::Zero();
}

AlgebraicJump algebraicJump(const MGEOSModel& model, ShockTarget by, double value, const RigidRotation& rot,
                            const PointState& ahead, double upAhead, double J1) {
  const MieGruneisen& e = model.eos();
  const double J0 = baseJ(rot, ahead), sigL0 = longitudinalStress(rot, ahead);
  const double sigL1 = e.pressure(J1, jumpEnergy(e, J0, sigL0, ahead.U, J1, 0.0));  // no deviator behind either
  const double UL = std::sqrt((sigL1 - sigL0) / (e.rho0 * (J0 - J1)));  // mass and momentum
  AlgebraicJump j;
  j.Us = upAhead + UL * J0;
  j.up = upAhead + UL * (J0 - J1);
  j.residual = by == ShockTarget::Eta ? (1.0 - J1) - value : by == ShockTarget::ParticleVelocity ? j.up - value : sigL1 - value;
  return j;
}

double jumpUnknown(ShockTarget by, const RigidRotation& rot, const ShockResult& r) {
  return by == ShockTarget::Eta ? longitudinalStress(rot, r.state) : baseJ(rot, r.state);
}

double jumpUnknownScale(ShockTarget by, const RigidRotation& rot, const PointState& ahead, const ShockResult& r) {
  return std::abs(jumpUnknown(by, rot, r) - (by == ShockTarget::Eta ? longitudinalStress(rot, ahead) : baseJ(rot, ahead)));
}

JumpAt jumpAt(const MGEOSModel& model, ShockTarget by, double value, const RigidRotation& rot, const PointState& ahead,
              double upAhead, double t0, double t1, const RiseRunner& rise, double z) {
  const JumpFrame frame(model, rot, ahead, upAhead, t0, t1);
  JumpAt j;
  const double J1 = by == ShockTarget::Eta ? 1.0 - value : z;
  const double sR = by == ShockTarget::Eta ? z : frame.lineEnd(by, value, J1);
  j.ok = rise(ahead, t0, t1, J1, RayleighLine{frame.J0, J1, frame.sigL0, sR}, j.state, j.message);
  if (!j.ok) return j;
  const double riseEnd = frame.longitudinal(j.state);  // before the closure: the line's residual (singleJump's jump)
  const double sigL1 = frame.close(J1, j.state);
  j.residual = by == ShockTarget::Eta ? riseEnd - z : frame.targetResidual(by, value, J1, sigL1);
  frame.speeds(J1, sigL1, j.Us, j.up);
  return j;
}

ElasticPrecursor elasticPrecursor(const MGEOSModel& model, const RigidRotation& rot, const PointState& s0, double up0,
                                  double t0, double t1, const RiseRunner& rise, double yieldTol) {
  ElasticPrecursor h;
  if (!(model.spec().G > 0.0) || isElasticOnly(model.hardening())) return h;
  const double rho0 = model.eos().rho0;
  const double J0 = baseJ(rot, s0), sigL0 = longitudinalStress(rot, s0);
  const double Jmin = std::max(J0 * (1.0 - 0.999 * model.eos().etaMax()), 1e-3);
  // Does the adiabatic uniaxial-strain rise from s0 to J flow plastically?  The elastic part of the
  // rise does not depend on its duration (the yield test of an elastic state has no plastic rate).
  bool failed = false;
  auto flows = [&](double J) {
    PointState e;
    std::string why;
    if (!rise(s0, t0, t1, J, std::nullopt, e, why)) failed = true;
    return e.alpha > s0.alpha;
  };
  double Jel = J0, Jpl = 0.0, dJ = 1e-6 * J0;
  for (int i = 0; i < 30 && Jpl == 0.0; ++i, dJ *= 3.0) {
    const double J = std::max(Jmin, J0 - dJ);
    if (flows(J)) Jpl = J;
    else Jel = J;
    if (failed || J == Jmin) break;
  }
  if (failed || Jpl == 0.0) return h;  // elastic up to the compression limit: one wave
  while (Jel - Jpl > 1e-13 * J0 && !failed) {
    const double mid = 0.5 * (Jel + Jpl);
    (flows(mid) ? Jpl : Jel) = mid;
  }
  if (failed || J0 - Jel <= 1e-10 * J0) return h;  // at yield already (a shocked state): no elastic range
  // The precursor: the Rankine-Hugoniot jump to the last elastic compression.  Its Rayleigh-line heat
  // raises T a little above the adiabat's; if that makes a temperature-dependent yield flow, back off.
  for (int k = 0; k < 8; ++k) {
    const ShockResult r = singleJump(model, Target{ShockTarget::Eta, 1.0 - Jel}, rot, s0, up0, t0, t1, rise);
    if (!r.ok) return h;
    if (r.state.alpha <= s0.alpha) {
      if (vonMises(r.state.s - s0.s) <= yieldTol * vonMises(r.state.s)) return h;  // at yield to the tolerance
      h.ok = true;
      h.state = r.state;
      h.J = Jel;
      h.sigL = longitudinalStress(rot, r.state);
      h.UL = std::sqrt((h.sigL - sigL0) / (rho0 * (J0 - Jel)));
      h.Us = r.Us;
      h.up = r.up;
      return h;
    }
    Jel = J0 - (J0 - Jel) * (1.0 - 1e-6 * std::pow(10.0, k));
  }
  return h;
}

ShockResult shockJump(const MGEOSModel& model, const SegmentPlan& plan, const RigidRotation& rot, const PointState& s0,
                      double up0, const RiseRunner& rise, PrecursorCache* cache, double yieldTol) {
  const Segment& seg = plan.segment();
  const Target target{seg.shockBy, seg.shockValue};
  const double t0 = plan.tStart(), t1 = plan.tEnd();
  auto single = [&] { return singleJump(model, target, rot, s0, up0, t0, t1, rise); };
  if (seg.shockSingle) return single();
  std::optional<ElasticPrecursor> known = cache ? cache->find(s0, up0, t0, t1, rot.rate != 0.0) : std::nullopt;
  if (!known) {
    known = elasticPrecursor(model, rot, s0, up0, t0, t1, rise, yieldTol);
    if (cache) cache->store(s0, up0, t0, t1, *known);
  }
  const ElasticPrecursor& H = *known;
  if (!H.ok) return single();
  const double rho0 = model.eos().rho0;
  const double J0 = baseJ(rot, s0), sigL0 = longitudinalStress(rot, s0);
  const bool elastic = (target.by == ShockTarget::Eta && 1.0 - target.value >= H.J) ||
                       (target.by == ShockTarget::ParticleVelocity && target.value <= H.up) ||
                       (target.by == ShockTarget::LongitudinalStress && target.value <= H.sigL);
  if (elastic) {  // within the elastic range: the precursor alone
    ShockResult r = single();
    r.UsElastic = H.Us;
    return r;
  }
  const double etaEst = hydroEtaEstimate(model.eos(), target.by, target.value, J0, sigL0, up0);
  // A single jump is the solution when its Lagrangian speed reaches the precursor's (overdriven).
  auto overdriven = [&](const ShockResult& r) {
    const double J1 = baseJ(rot, r.state), sL1 = longitudinalStress(rot, r.state);
    return std::sqrt((sL1 - sigL0) / (rho0 * (J0 - J1))) >= H.UL;
  };
  auto twoWaves = [&]() {
    // The rise time shared in proportion to the compressions (the single jump's strain rate): the
    // plastic wave's share depends on J1, so iterate (J1 moves little from the estimate's).
    double frac = std::clamp((J0 - H.J) / (J0 * etaEst), 1e-6, 1.0 - 1e-6);
    ShockResult out;
    std::optional<double> guessJ;  // each pass after the first starts from the last pass's J1
    for (int pass = 0; pass < 4; ++pass) {
      const double tP = t0 + frac * (t1 - t0);
      const PointState ahead = movedTo(H.state, rot, tP);
      out = singleJump(model, target, rot, ahead, H.up, tP, t1, rise, guessJ);
      if (!out.ok) return out;
      out.precursor = ahead;
      guessJ = baseJ(rot, out.state);
      const double fracNew = std::clamp((J0 - H.J) / (J0 - *guessJ), 1e-6, 1.0 - 1e-6);
      if (std::abs(fracNew - frac) <= 1e-4 * frac) break;  // the rate differs by < 1e-4 of the single jump's
      frac = fracNew;
    }
    out.split = true;
    out.UsPrecursor = H.Us;
    out.upPrecursor = H.up;
    out.UsElastic = H.Us;
    return out;
  };
  auto splitValid = [&](const ShockResult& r) {
    const double J1 = baseJ(rot, r.state), sL1 = longitudinalStress(rot, r.state);
    return std::sqrt((sL1 - H.sigL) / (rho0 * (H.J - J1))) < H.UL;
  };
  // Try first what the hydrodynamic estimate suggests, then the other.
  const double ULest = std::sqrt(std::max(0.0, model.eos().hugoniotPressure(etaEst)) / (rho0 * etaEst));
  if (ULest < H.UL) {
    ShockResult r = twoWaves();
    if (!r.ok || splitValid(r)) return r;
    r = single();
    r.UsElastic = H.Us;
    return r;
  }
  ShockResult r = single();
  r.UsElastic = H.Us;
  if (!r.ok || overdriven(r)) return r;
  return twoWaves();
}

namespace {
bool sameState(const PointState& a, const PointState& b) {
  return a.F == b.F && a.s == b.s && a.p == b.p && a.U == b.U && a.T == b.T && a.alpha == b.alpha &&
         a.alphaRate == b.alphaRate && a.plasticStrain == b.plasticStrain && a.phi == b.phi && a.q == b.q &&
         a.Be == b.Be && a.t == b.t;
}
}  // namespace

std::optional<ElasticPrecursor> PrecursorCache::find(const PointState& ahead, double up, double t0, double t1,
                                                     bool timeMatters) const {
  std::lock_guard<std::mutex> lock(mutex_);
  PointState a = ahead;
  for (const auto& e : entries_) {
    if (!timeMatters) a.t = e.ahead.t;  // no rotation: the same state at another time has the same precursor
    if (e.up == up && e.t1 - e.t0 == t1 - t0 && (!timeMatters || e.t0 == t0) && sameState(e.ahead, a)) {
      ElasticPrecursor p = e.p;
      p.state.t += t0 - e.t0;
      return p;
    }
  }
  return std::nullopt;
}

void PrecursorCache::store(const PointState& ahead, double up, double t0, double t1, const ElasticPrecursor& p) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (entries_.size() < 64) entries_.push_back({ahead, up, t0, t1, p});
}

std::string splitNote(const PathSpec& path, std::size_t k, const ShockResult& sr) {
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "shock split: %s: an elastic precursor to the Hugoniot elastic limit (Us %.10g m/s, up %.10g m/s, "
                "sigma_L %.10g MPa, eta %.10g) and a plastic shock from it (Us %.10g m/s, up %.10g m/s); "
                "'Shock ... single' makes it one jump",
                segmentLabel(path, k).c_str(), sr.UsPrecursor, sr.upPrecursor,
                -(sr.precursor.sigma()(0, 0)) * 1e-6, 1.0 - sr.precursor.J(), sr.Us, sr.up);
  return buf;
}

void appendShockRows(std::vector<OutputRow>& rows, const ShockResult& sr, std::size_t k, double tEnd) {
  if (sr.split) rows.push_back({sr.precursor, k, true, sr.UsPrecursor, sr.upPrecursor});
  PointState end = sr.state;
  end.t = tEnd;
  rows.push_back({end, k, true, sr.Us, sr.up});
}

}  // namespace mgd
